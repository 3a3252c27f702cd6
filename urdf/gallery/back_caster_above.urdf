<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): a round base with a front and a back caster, in the
  manner of the research turtle-style bases, whose back caster clears the ground.
    - base_footprint root on the ground; base_link 10.2 mm above it;
    - wheels on rotated frames (rpy="-1.5707963 0 0", axis="0 0 1"), radius 0.0352 m;
    - front caster: a cylinder across the robot whose lowest line is 0.2 mm above the ground
      (taken on the plane); back caster: the same, 2.2 mm above the ground (left out, named).
  Track 0.23 m. [design] numbers.
-->
<robot name="gallery_back_caster_above">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.0102" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <visual>
      <origin xyz="0.001 0 0.05949" rpy="0 0 0"/>
      <geometry><cylinder radius="0.178" length="0.10938"/></geometry>
      <material name="white"><color rgba="0.85 0.85 0.85 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.001 0 0.05949" rpy="0 0 0"/>
      <geometry><cylinder radius="0.178" length="0.10938"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.01 0 0.04" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.0213" ixy="0" ixz="0" iyy="0.0213" iyz="0" izz="0.038"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.115 0.025" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_left_link">
    <visual>
      <geometry><cylinder radius="0.0352" length="0.0206"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0352" length="0.0206"/></geometry>
    </collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="3.45e-5" ixy="0" ixz="0" iyy="3.45e-5" iyz="0" izz="6.2e-5"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.115 0.025" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_right_link">
    <visual>
      <geometry><cylinder radius="0.0352" length="0.0206"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0352" length="0.0206"/></geometry>
    </collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="3.45e-5" ixy="0" ixz="0" iyy="3.45e-5" iyz="0" izz="6.2e-5"/>
    </inertial>
  </link>

  <joint name="caster_front_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_front_link"/>
    <origin xyz="0.115 0 0.007" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="caster_front_link">
    <collision>
      <geometry><cylinder radius="0.017" length="0.0176"/></geometry>
    </collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <joint name="caster_back_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_link"/>
    <origin xyz="-0.135 0 0.009" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="caster_back_link">
    <collision>
      <geometry><cylinder radius="0.017" length="0.0176"/></geometry>
    </collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
</robot>
