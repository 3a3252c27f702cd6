<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests), built like a TurtleBot 4 on its Create 3 base:
    - the Create 3 base as urdf/gallery/wheel_drop.urdf: base_link on the ground plane, each wheel
      (r 36 mm, track 233 mm) on a prismatic wheel-drop joint, one fixed ball caster 125 mm ahead;
    - the TurtleBot 4's top on fixed joints: a shell, a sensor plate on standoffs, an RPLIDAR
      behind the centre and an OAK-D camera in front, each with its inertial;
    - 5.40 kg in all (53 N), its CoM 3.8 mm ahead of the axle and 89 mm up: the caster carries
      1.6 N at rest, so a launch above about g (3.8 mm) / (89 mm) = 0.42 m/s^2 lifts it and the
      robot pitches back onto its wheels.
  [design] numbers chosen to those figures; no vendor file copied.
-->
<robot name="gallery_turtlebot4_like">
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
      <origin xyz="0.01 0 0.05" rpy="0 0 0"/>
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

  <joint name="shell_link_joint" type="fixed">
    <parent link="base_link"/>
    <child link="shell_link"/>
    <origin xyz="0.0009 0 0.09" rpy="0 0 0"/>
  </joint>
  <link name="shell_link">
    <visual>
      <geometry><cylinder radius="0.17" length="0.04"/></geometry>
    </visual>
    <inertial>
      <mass value="1.67"/>
      <inertia ixx="1.2748e-02" ixy="0" ixz="0" iyy="1.2748e-02" iyz="0" izz="2.5050e-02"/>
    </inertial>
  </link>

  <joint name="tower_sensor_plate_joint" type="fixed">
    <parent link="base_link"/>
    <child link="tower_sensor_plate"/>
    <origin xyz="-0.01 0 0.2" rpy="0 0 0"/>
  </joint>
  <link name="tower_sensor_plate">
    <visual>
      <geometry><box size="0.25 0.25 0.01"/></geometry>
    </visual>
    <inertial>
      <mass value="0.6"/>
      <inertia ixx="3.1300e-03" ixy="0" ixz="0" iyy="3.1300e-03" iyz="0" izz="6.2500e-03"/>
    </inertial>
  </link>

  <joint name="rplidar_link_joint" type="fixed">
    <parent link="tower_sensor_plate"/>
    <child link="rplidar_link"/>
    <origin xyz="-0.03 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="rplidar_link">
    <visual>
      <geometry><cylinder radius="0.035" length="0.04"/></geometry>
    </visual>
    <inertial>
      <mass value="0.19"/>
      <inertia ixx="1.0292e-04" ixy="0" ixz="0" iyy="1.0292e-04" iyz="0" izz="1.5517e-04"/>
    </inertial>
  </link>

  <joint name="oakd_link_joint" type="fixed">
    <parent link="tower_sensor_plate"/>
    <child link="oakd_link"/>
    <origin xyz="0.07 0 0.04" rpy="0 0 0"/>
  </joint>
  <link name="oakd_link">
    <visual>
      <geometry><box size="0.03 0.1 0.03"/></geometry>
    </visual>
    <inertial>
      <mass value="0.12"/>
      <inertia ixx="1.0900e-04" ixy="0" ixz="0" iyy="1.8000e-05" iyz="0" izz="1.0900e-04"/>
    </inertial>
  </link>
</robot>
