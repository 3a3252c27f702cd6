<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): COLLADA visuals, the structure of iRobot's Create 3.
  Root base_link on the ground; the body's visual is meshes/body.dae (a 24-sided prism r = 0.17 m,
  0.06 m high, written in millimetres: <unit meter="0.001">), its collision a cylinder; the
  bumper (a fixed link) has meshes/bumper.dae as visual and collision (a front arc band, written
  Y_UP in metres), 2 cm above the ground; a ball caster in front.
-->
<robot name="gallery_dae_visuals">
  <link name="base_link">
    <inertial>
      <origin xyz="0.03 0 0.04" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.022575" ixy="0" ixz="0" iyy="0.022575" iyz="0" izz="0.04335"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01"/>
      <geometry><mesh filename="meshes/body.dae"/></geometry>
      <material name="shell"><color rgba="0.85 0.85 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.04"/>
      <geometry><cylinder radius="0.17" length="0.06"/></geometry>
    </collision>
  </link>
  <joint name="bumper_joint" type="fixed">
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="bumper"/>
  </joint>
  <link name="bumper">
    <inertial>
      <origin xyz="0.15 0 0.02" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <geometry><mesh filename="meshes/bumper.dae"/></geometry>
      <material name="bumper"><color rgba="0.1 0.3 0.9 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/bumper.dae"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <origin xyz="0 0.117 0.036" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.57333e-05" ixy="0" ixz="0" iyy="6.48e-05" iyz="0" izz="3.57333e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.036" length="0.02"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.036" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <origin xyz="0 -0.117 0.036" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.57333e-05" ixy="0" ixz="0" iyy="6.48e-05" iyz="0" izz="3.57333e-05"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.036" length="0.02"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.036" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="caster_joint" type="fixed">
    <origin xyz="0.13 0 0.015" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster"/>
  </joint>
  <link name="caster">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="1.8e-06" ixy="0" ixz="0" iyy="1.8e-06" iyz="0" izz="1.8e-06"/>
    </inertial>
    <visual><geometry><sphere radius="0.015"/></geometry></visual>
    <collision><geometry><sphere radius="0.015"/></geometry></collision>
  </link>
</robot>
