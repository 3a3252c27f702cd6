<?xml version="1.0"?>
<!--
  Gallery robot for cosim's verdict tests: a Pioneer 3-DX-like robot, from the published
  figures (Adept MobileRobots' Pioneer 3-DX datasheet): 9 kg, drive wheels of 195 mm diameter
  and 47.5 mm width, wheel separation (track) 0.33 m, a rear swivel caster (here a ball of
  37.5 mm radius, 0.20 m behind the axle), top speed 1.2 m/s.
    - base_link at the axle midpoint, at axle height (ground at z = -0.0975);
    - chassis 8.0 kg, a solid box 0.44 x 0.33 x 0.18 m (inertia m (b^2 + c^2) / 12 ...), its CoM
      3 cm behind the axle and 8 cm above it (the battery bay sits over the axle, the caster
      carries the rest);
    - wheels 0.5 kg each, solid cylinders: axial m r^2 / 2 = 2.377e-3, radial
      m (3 r^2 + w^2) / 12 = 1.282e-3 kg m^2.
-->
<robot name="verdict_pioneer_like">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.03 0 0.08" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.0942" ixy="0" ixz="0" iyy="0.1507" iyz="0" izz="0.2017"/>
    </inertial>
    <visual>
      <origin xyz="-0.03 0 0.08" rpy="0 0 0"/>
      <geometry><box size="0.44 0.26 0.18"/></geometry>
      <material name="deck"><color rgba="0.75 0.15 0.1 1"/></material>
    </visual>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <origin xyz="0 0.165 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_wheel">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="1.282e-3" ixy="0" ixz="0" iyy="2.377e-3" iyz="0" izz="1.282e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
    </collision>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <origin xyz="0 -0.165 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_wheel">
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="1.282e-3" ixy="0" ixz="0" iyy="2.377e-3" iyz="0" izz="1.282e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.0475"/></geometry>
    </collision>
  </link>

  <joint name="caster_joint" type="fixed">
    <origin xyz="-0.2 0 -0.06" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster_link"/>
  </joint>
  <link name="caster_link">
    <visual>
      <geometry><sphere radius="0.0375"/></geometry>
      <material name="ball"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.0375"/></geometry>
    </collision>
  </link>
</robot>
