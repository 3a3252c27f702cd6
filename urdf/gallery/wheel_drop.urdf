<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): a round home robot whose wheels hang from sprung
  wheel-drop joints, in the manner of the educational vacuum-style bases.
    - base_link is the root, on the ground plane (z = 0);
    - each wheel hangs from a prismatic wheel-drop joint (rpy="-1.5707963 0 0", axis="0 1 0":
      down in base_link), limits [0, 30] mm; 0 is the retracted position, where the wheels'
      lowest points are 2.25 mm above the caster's;
    - one fixed ball caster in front, touching z = 0.
  cosim holds the wheel drops at +2.25 mm, where the wheels come down to the caster's plane.
  Wheel radius 0.036 m, track 0.233 m. [design] numbers.
-->
<robot name="gallery_wheel_drop">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.164" length="0.06"/></geometry>
      <material name="slate"><color rgba="0.3 0.32 0.35 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.164" length="0.06"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.02 0 0.05" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0.016155" ixy="0" ixz="0" iyy="0.016155" iyz="0" izz="0.03093"/>
    </inertial>
  </link>

  <joint name="wheel_drop_left_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="wheel_drop_left"/>
    <origin xyz="0 0.1165 0.03825" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="0" velocity="0"/>
  </joint>
  <link name="wheel_drop_left">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="2.083e-5" ixy="0" ixz="0" iyy="2.083e-5" iyz="0" izz="2.083e-5"/>
    </inertial>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="wheel_drop_left"/>
    <child link="left_wheel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="left_wheel">
    <visual>
      <geometry><cylinder radius="0.036" length="0.015"/></geometry>
      <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.036" length="0.015"/></geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="6.855e-5" ixy="0" ixz="0" iyy="6.855e-5" iyz="0" izz="1.296e-4"/>
    </inertial>
  </link>

  <joint name="wheel_drop_right_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="wheel_drop_right"/>
    <origin xyz="0 -0.1165 0.03825" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.03" effort="0" velocity="0"/>
  </joint>
  <link name="wheel_drop_right">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="2.083e-5" ixy="0" ixz="0" iyy="2.083e-5" iyz="0" izz="2.083e-5"/>
    </inertial>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="wheel_drop_right"/>
    <child link="right_wheel"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="right_wheel">
    <visual>
      <geometry><cylinder radius="0.036" length="0.015"/></geometry>
      <material name="black"><color rgba="0.05 0.05 0.05 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.036" length="0.015"/></geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="6.855e-5" ixy="0" ixz="0" iyy="6.855e-5" iyz="0" izz="1.296e-4"/>
    </inertial>
  </link>

  <joint name="front_caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_caster_link"/>
    <origin xyz="0.125 0 0.01" rpy="0 0 0"/>
  </joint>
  <link name="front_caster_link">
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
    </visual>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <inertial>
      <mass value="0.02"/>
      <inertia ixx="8e-7" ixy="0" ixz="0" iyy="8e-7" iyz="0" izz="8e-7"/>
    </inertial>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0.05 0.04 0.08" rpy="0 0 0"/>
  </joint>
  <link name="imu_link"/>
</robot>
