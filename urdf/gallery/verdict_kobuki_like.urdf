<?xml version="1.0"?>
<!--
  Gallery robot for cosim's verdict tests: a Kobuki-like base (the TurtleBot 2's), from the
  published figures (Yujin Robot's Kobuki user guide): 2.35 kg, wheels of 70 mm diameter, wheel
  separation (track) 0.230 m, a 351 mm round body, two small casters (front and back).
    - base_link at the axle midpoint, at axle height (ground at z = -0.035);
    - body 2.05 kg, a solid cylinder of radius 0.175 m and height 0.09 m (ixx = iyy =
      m (3 r^2 + h^2) / 12 = 0.01708, izz = m r^2 / 2 = 0.0314 kg m^2), its CoM over the axle,
      2 cm above it;
    - wheels 0.15 kg each, solid cylinders 20 mm wide: axial 9.19e-5, radial 5.09e-5 kg m^2;
    - casters: balls of 10 mm radius, 0.115 m ahead and 0.135 m behind the axle.
-->
<robot name="verdict_kobuki_like">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="2.05"/>
      <inertia ixx="0.01708" ixy="0" ixz="0" iyy="0.01708" iyz="0" izz="0.0314"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.175" length="0.09"/></geometry>
      <material name="deck"><color rgba="0.2 0.2 0.25 1"/></material>
    </visual>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <origin xyz="0 0.115 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_left_link">
    <inertial>
      <mass value="0.15"/>
      <inertia ixx="5.09e-5" ixy="0" ixz="0" iyy="9.19e-5" iyz="0" izz="5.09e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <origin xyz="0 -0.115 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_right_link">
    <inertial>
      <mass value="0.15"/>
      <inertia ixx="5.09e-5" ixy="0" ixz="0" iyy="9.19e-5" iyz="0" izz="5.09e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="caster_front_joint" type="fixed">
    <origin xyz="0.115 0 -0.025" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster_front_link"/>
  </joint>
  <link name="caster_front_link">
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="ball"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>

  <joint name="caster_back_joint" type="fixed">
    <origin xyz="-0.135 0 -0.025" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster_back_link"/>
  </joint>
  <link name="caster_back_link">
    <visual>
      <geometry><sphere radius="0.01"/></geometry>
      <material name="ball"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
