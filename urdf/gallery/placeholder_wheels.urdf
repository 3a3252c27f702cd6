<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): a round vacuum-style base with placeholder wheel
  masses, in the manner of published descriptions of such bases (issue 35). What it exercises:
    - 0.01 kg drive wheels of radius 0.036 m and width 0.024 m: a tenth of a solid disc of their
      size at 1000 kg/m^3 (a placeholder: hubs, tyres and rotors weigh more), whose inertias
      are consistent with that mass (the radius-of-gyration rule does not catch them);
    - a 2.2 kg base_link and a front ball caster.
  Ground at z = 0 of base_footprint; wheel radius 0.036 m; track 0.235 m.
  [design] values of this test robot.
-->
<robot name="gallery_placeholder_wheels">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.036"/>
  </joint>

  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.025"/>
      <geometry><cylinder radius="0.165" length="0.07"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.02 0 0.025"/>
      <mass value="2.2"/>
      <!-- solid cylinder r 0.165 m, h 0.07 m -->
      <inertia ixx="0.01587" ixy="0" ixz="0" iyy="0.01587" iyz="0" izz="0.02995"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.1175 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_left_link">
    <collision><geometry><cylinder radius="0.036" length="0.024"/></geometry></collision>
    <inertial>
      <mass value="0.01"/>
      <!-- a solid disc of 0.01 kg -->
      <inertia ixx="3.72e-6" ixy="0" ixz="0" iyy="3.72e-6" iyz="0" izz="6.48e-6"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.1175 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_right_link">
    <collision><geometry><cylinder radius="0.036" length="0.024"/></geometry></collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="3.72e-6" ixy="0" ixz="0" iyy="3.72e-6" iyz="0" izz="6.48e-6"/>
    </inertial>
  </link>

  <joint name="caster_front_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_front_link"/>
    <origin xyz="0.13 0 -0.021"/>
  </joint>
  <link name="caster_front_link">
    <collision><geometry><sphere radius="0.015"/></geometry></collision>
    <inertial>
      <mass value="0.01"/>
      <inertia ixx="9e-7" ixy="0" ixz="0" iyy="9e-7" iyz="0" izz="9e-7"/>
    </inertial>
  </link>
</robot>
