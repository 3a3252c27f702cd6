<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): a service base whose wheels hang from prismatic
  suspension links, with four swivel casters, in the manner of the larger indoor bases.
    - base_footprint root on the ground; base_link at the wheel radius above it;
    - each wheel: base_link -> suspension (prismatic along z, limits +-30 mm, a 10 kg link) ->
      wheel (continuous, rpy="-1.5707963 0 0", axis="0 0 1"); the suspension is at rest at 0;
    - four casters: a swivel (continuous, vertical axis) with a small wheel below it
      (continuous, across the robot, touching the ground), trailing 16 mm;
    - an antenna of 1e-6 kg whose inertia is not positive-definite (repaired, not refused).
  Wheel radius 0.0985 m, track 0.4044 m. [design] numbers.
-->
<robot name="gallery_suspension">
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.0985" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.27" length="0.2"/></geometry>
      <material name="grey"><color rgba="0.35 0.35 0.38 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.27" length="0.2"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.00144 0.00003 0.06711" rpy="0 0 0"/>
      <mass value="24.74"/>
      <inertia ixx="0.502" ixy="0.0001" ixz="-0.0085" iyy="0.4187" iyz="0" izz="0.6407"/>
    </inertial>
  </link>

  <joint name="suspension_right_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="suspension_right_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.03" upper="0.03" effort="10000" velocity="1"/>
  </joint>
  <link name="suspension_right_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="suspension_right_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.2022 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_right_link">
    <visual>
      <geometry><cylinder radius="0.0985" length="0.04"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0985" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="1.82"/>
      <inertia ixx="0.0050" ixy="0" ixz="0" iyy="0.0050" iyz="0" izz="0.0084"/>
    </inertial>
  </link>

  <joint name="suspension_left_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="suspension_left_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.03" upper="0.03" effort="10000" velocity="1"/>
  </joint>
  <link name="suspension_left_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="suspension_left_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.2022 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_left_link">
    <visual>
      <geometry><cylinder radius="0.0985" length="0.04"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.0985" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="1.82"/>
      <inertia ixx="0.0050" ixy="0" ixz="0" iyy="0.0050" iyz="0" izz="0.0084"/>
    </inertial>
  </link>

  <joint name="caster_front_right_1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_front_right_1_link"/>
    <origin xyz="0.18192 -0.1 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_front_right_1_link">
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.011 0 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.78e-5" ixy="0" ixz="0" iyy="2.77e-5" iyz="0" izz="1.73e-5"/>
    </inertial>
  </link>
  <joint name="caster_front_right_2_joint" type="continuous">
    <parent link="caster_front_right_1_link"/>
    <child link="caster_front_right_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_front_right_2_link">
    <visual>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0368"/>
      <inertia ixx="7.55e-6" ixy="0" ixz="0" iyy="7.55e-6" iyz="0" izz="1.28e-5"/>
    </inertial>
  </link>

  <joint name="caster_front_left_1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_front_left_1_link"/>
    <origin xyz="0.18192 0.1 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_front_left_1_link">
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.011 0 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.78e-5" ixy="0" ixz="0" iyy="2.77e-5" iyz="0" izz="1.73e-5"/>
    </inertial>
  </link>
  <joint name="caster_front_left_2_joint" type="continuous">
    <parent link="caster_front_left_1_link"/>
    <child link="caster_front_left_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_front_left_2_link">
    <visual>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0368"/>
      <inertia ixx="7.55e-6" ixy="0" ixz="0" iyy="7.55e-6" iyz="0" izz="1.28e-5"/>
    </inertial>
  </link>

  <joint name="caster_back_right_1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_back_right_1_link"/>
    <origin xyz="-0.18192 -0.1 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_back_right_1_link">
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.011 0 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.78e-5" ixy="0" ixz="0" iyy="2.77e-5" iyz="0" izz="1.73e-5"/>
    </inertial>
  </link>
  <joint name="caster_back_right_2_joint" type="continuous">
    <parent link="caster_back_right_1_link"/>
    <child link="caster_back_right_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_back_right_2_link">
    <visual>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0368"/>
      <inertia ixx="7.55e-6" ixy="0" ixz="0" iyy="7.55e-6" iyz="0" izz="1.28e-5"/>
    </inertial>
  </link>

  <joint name="caster_back_left_1_joint" type="continuous">
    <parent link="base_link"/>
    <child link="caster_back_left_1_link"/>
    <origin xyz="-0.18192 0.1 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_back_left_1_link">
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.011 0 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.78e-5" ixy="0" ixz="0" iyy="2.77e-5" iyz="0" izz="1.73e-5"/>
    </inertial>
  </link>
  <joint name="caster_back_left_2_joint" type="continuous">
    <parent link="caster_back_left_1_link"/>
    <child link="caster_back_left_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_back_left_2_link">
    <visual>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
      <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.025" length="0.015"/></geometry>
    </collision>
    <inertial>
      <mass value="0.0368"/>
      <inertia ixx="7.55e-6" ixy="0" ixz="0" iyy="7.55e-6" iyz="0" izz="1.28e-5"/>
    </inertial>
  </link>

  <joint name="antenna_joint" type="fixed">
    <parent link="base_link"/>
    <child link="antenna_link"/>
    <origin xyz="-0.2 0.1 0.25" rpy="0 0 0"/>
  </joint>
  <link name="antenna_link">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.004" length="0.1"/></geometry>
    </visual>
    <inertial>
      <mass value="1e-6"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
