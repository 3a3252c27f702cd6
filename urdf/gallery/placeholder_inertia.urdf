<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): placeholder inertias, the numbers of a published
  Pioneer 3-DX description and the dummy links of PAL's PMB2. 4.7 kg in all: base_link 3.1 kg
  with a yaw inertia izz = 3.1 kg m^2 (a radius of gyration of about 1 m on a 0.45 x 0.38 m
  robot); wheels of 0.51 kg, r = 0.09 m with 0.030 kg m^2 about every axis (radius of gyration
  0.24 m, larger than the wheel); two 0.2 kg sonar mounts with mass and no geometry; a swivel
  caster behind. Root base_link at axle height.
-->
<robot name="gallery_placeholder_inertia">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.04 0 0.08" rpy="0 0 0"/>
      <mass value="3.1"/>
      <inertia ixx="1.6" ixy="0" ixz="0" iyy="1.6" iyz="0" izz="3.1"/>
    </inertial>
    <visual>
      <origin xyz="-0.04 0 0.08"/>
      <geometry><box size="0.445 0.38 0.17"/></geometry>
      <material name="red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.04 0 0.08"/>
      <geometry><box size="0.445 0.38 0.17"/></geometry>
    </collision>
  </link>
  <joint name="left_hub_joint" type="continuous">
    <origin xyz="0 0.165 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_hub"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_hub">
    <!-- placeholder: 0.030 kg m^2 about every axis on a 0.51 kg, r = 0.09 m wheel -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.51"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.037"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.037"/></geometry>
    </collision>
  </link>
  <joint name="right_hub_joint" type="continuous">
    <origin xyz="0 -0.165 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_hub"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_hub">
    <!-- placeholder: 0.030 kg m^2 about every axis on a 0.51 kg, r = 0.09 m wheel -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.51"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.037"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.037"/></geometry>
    </collision>
  </link>
  <joint name="left_mount_joint" type="fixed">
    <origin xyz="0.1 0.1 0.1" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_sonar_mount"/>
  </joint>
  <link name="left_sonar_mount">
    <!-- mass, no geometry -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="right_mount_joint" type="fixed">
    <origin xyz="0.1 -0.1 0.1" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_sonar_mount"/>
  </joint>
  <link name="right_sonar_mount">
    <!-- mass, no geometry -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="caster_swivel" type="continuous">
    <origin xyz="-0.2 0 -0.03" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="caster_fork">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2e-05" ixy="0" ixz="0" iyy="2e-05" iyz="0" izz="2e-05"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 -0.01"/>
      <geometry><box size="0.04 0.04 0.02"/></geometry>
    </visual>
  </link>
  <joint name="caster_wheel_joint" type="continuous">
    <origin xyz="-0.02 0 -0.0225" rpy="0 0 0"/>
    <parent link="caster_fork"/>
    <child link="caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="caster_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="4e-05" ixy="0" ixz="0" iyy="7e-05" iyz="0" izz="4e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.03"/></geometry>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.03"/></geometry>
    </collision>
  </link>
</robot>
