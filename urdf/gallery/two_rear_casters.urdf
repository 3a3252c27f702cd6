<?xml version="1.0"?>
<!--
  Gallery robot 2 (written for cosim's tests): a ROS-style robot with two rear casters side by side,
  in the manner of the larger sibling of the educational robots. Four supports: statically
  indeterminate in roll (how a lateral load transfer is shared between the wheel pair and the
  caster pair), which cosim fixes with its equal-stiffness rule on both sides.
    - base_footprint root without <inertial>; wheels rotated rpy="-1.57 0 0", axis="0 0 1";
    - casters: horizontal capsules (radius 5 mm) touching the ground at rest;
  Ground at z = 0 of base_footprint; wheel radius 0.033 m; track 0.288 m. [design] numbers.
-->
<robot name="gallery_two_rear_casters">
  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <visual>
      <origin xyz="-0.064 0 0.047" rpy="0 0 0"/>
      <geometry><box size="0.266 0.266 0.094"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.55 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.064 0 0.047" rpy="0 0 0"/>
      <geometry><box size="0.266 0.266 0.094"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.064 0 0.048" rpy="0 0 0"/>
      <mass value="1.3729"/>
      <inertia ixx="8.7e-3" ixy="0" ixz="0" iyy="8.7e-3" iyz="0" izz="1.5e-2"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0.0 0.144 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_left_link">
    <visual>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0285"/>
      <inertia ixx="8.53e-6" ixy="0" ixz="0" iyy="8.53e-6" iyz="0" izz="1.552e-5"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0.0 -0.144 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_right_link">
    <visual>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0285"/>
      <inertia ixx="8.53e-6" ixy="0" ixz="0" iyy="8.53e-6" iyz="0" izz="1.552e-5"/>
    </inertial>
  </link>

  <joint name="caster_back_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_right_link"/>
    <origin xyz="-0.177 -0.064 -0.005" rpy="0 0 0"/>
  </joint>
  <link name="caster_back_right_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.005" length="0.020"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.005" length="0.020"/></geometry>
    </collision>
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <joint name="caster_back_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_left_link"/>
    <origin xyz="-0.177 0.064 -0.005" rpy="0 0 0"/>
  </joint>
  <link name="caster_back_left_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.005" length="0.020"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><capsule radius="0.005" length="0.020"/></geometry>
    </collision>
    <inertial>
      <mass value="0.005"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
</robot>
