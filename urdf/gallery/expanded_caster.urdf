<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): a classic research base with a rear swivel caster,
  already expanded from xacro. Like many expanded files it keeps the xacro namespace on <robot>
  and the xacro calls in comments, e.g.
    <xacro:include filename="$(find p3dx_description)/urdf/wheel.xacro"/>
  which need no expansion: cosim reads it as it is.
  Wheel radius 0.09 m, track 0.316 m. [design] numbers.
-->
<robot name="gallery_expanded_caster" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <!-- <xacro:property name="wheel_radius" value="0.09"/> -->
  <link name="base_link"/>

  <joint name="chassis_joint" type="fixed">
    <parent link="base_link"/>
    <child link="chassis"/>
    <origin xyz="-0.045 0 0.148" rpy="0 0 0"/>
  </joint>

  <link name="chassis">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.42 0.3 0.18"/></geometry>
      <material name="red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.42 0.3 0.18"/></geometry>
    </collision>
    <inertial>
      <mass value="5.67"/>
      <inertia ixx="0.07" ixy="0" ixz="0" iyy="0.07" iyz="0" izz="0.07"/>
    </inertial>
  </link>

  <joint name="top_plate_joint" type="fixed">
    <parent link="chassis"/>
    <child link="top_plate"/>
    <origin xyz="0.003 0 0.1" rpy="0 0 0"/>
  </joint>

  <link name="top_plate">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.45 0.38 0.01"/></geometry>
      <material name="red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.45 0.38 0.01"/></geometry>
    </collision>
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.005"/>
    </inertial>
  </link>

  <joint name="front_sonar_joint" type="fixed">
    <parent link="chassis"/>
    <child link="front_sonar"/>
    <origin xyz="0.17 0 0.05" rpy="0 0 0"/>
  </joint>

  <link name="front_sonar">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.26 0.05"/></geometry>
      <material name="red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.26 0.05"/></geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0012"/>
    </inertial>
  </link>

  <joint name="rear_sonar_joint" type="fixed">
    <parent link="chassis"/>
    <child link="rear_sonar"/>
    <origin xyz="-0.19 0 0.05" rpy="0 0 0"/>
  </joint>

  <link name="rear_sonar">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.26 0.05"/></geometry>
      <material name="red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.04 0.26 0.05"/></geometry>
    </collision>
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0012"/>
    </inertial>
  </link>

  <!-- <xacro:p3dx_wheel suffix="left" parent="base_link" reflect="${reflect}"/> -->
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.158 0.09" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.00108" ixy="0" ixz="0" iyy="0.002025" iyz="0" izz="0.00108"/>
    </inertial>
  </link>

  <!-- <xacro:p3dx_wheel suffix="right" parent="base_link" reflect="${reflect}"/> -->
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.158 0.09" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.00108" ixy="0" ixz="0" iyy="0.002025" iyz="0" izz="0.00108"/>
    </inertial>
  </link>

  <!-- <xacro:p3dx_caster parent="base_link"/> -->
  <joint name="swivel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="swivel"/>
    <origin xyz="-0.2 0 0.06" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="swivel">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.02"/></geometry>
      <material name="red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.02 0.02"/></geometry>
    </collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>

  <joint name="caster_wheel_joint" type="continuous">
    <parent link="swivel"/>
    <child link="caster_wheel"/>
    <origin xyz="-0.025 0 -0.0225" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="caster_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.02"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.02"/></geometry>
    </collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="3.85e-5" ixy="0" ixz="0" iyy="7.03e-5" iyz="0" izz="3.85e-5"/>
    </inertial>
  </link>
</robot>
