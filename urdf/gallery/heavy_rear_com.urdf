<?xml version="1.0"?>
<!--
  Gallery robot for cosim's drive tests (issue 33), written for cosim like a MiR250's published
  description (Mobile Industrial Robots' datasheet: 800 x 580 x 300 mm, about 100 kg, top speed
  2 m/s; the ROS description mir_250: drive wheels of 125 mm diameter on a 0.445 m track at mid
  length, four swivel casters at the corners, the wheel joints limited to effort 250 N m and
  velocity 20 rad/s). Numbers chosen here:
    - base_link at the axle midpoint, at axle height (ground at z = -0.0625);
    - chassis 107 kg, its CoM 5 cm behind the axle and 10 cm above it (the battery sits behind
      the axle); the mass is taken as concentrated in a 0.45 x 0.35 x 0.20 m block of batteries
      and drives (inertia m (b^2 + c^2) / 12 ...: 1.449, 2.162, 2.898 kg m^2), the shell
      0.80 x 0.58 x 0.25 m drawn only;
    - drive wheels 1 kg each, r = 0.0625 m, 0.04 m wide, solid cylinders: axial
      m r^2 / 2 = 1.953e-3, radial m (3 r^2 + w^2) / 12 = 1.110e-3 kg m^2; joints limited to
      effort 250 N m, velocity 20 rad/s (1.25 m/s);
    - four swivel casters at x = +-0.30 m, y = +-0.20 m: a continuous swivel about the vertical
      50 mm above the ground carrying a fork (0.2 kg) with a 30 mm-radius wheel (0.2 kg) on its
      own continuous joint, 20 mm trailing.
-->
<robot name="heavy_rear_com">
  <link name="base_link">
    <inertial>
      <origin xyz="-0.05 0 0.10" rpy="0 0 0"/>
      <mass value="107.0"/>
      <inertia ixx="1.449" ixy="0" ixz="0" iyy="2.162" iyz="0" izz="2.898"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.10" rpy="0 0 0"/>
      <geometry><box size="0.80 0.58 0.25"/></geometry>
      <material name="deck"><color rgba="0.85 0.85 0.8 1"/></material>
    </visual>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <origin xyz="0 0.2226 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_wheel_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="250" velocity="20.0"/>
  </joint>
  <link name="left_wheel_link">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="1.110e-3" ixy="0" ixz="0" iyy="1.953e-3" iyz="0" izz="1.110e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0625" length="0.04"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0625" length="0.04"/></geometry>
    </collision>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <origin xyz="0 -0.2226 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_wheel_link"/>
    <axis xyz="0 1 0"/>
    <limit effort="250" velocity="20.0"/>
  </joint>
  <link name="right_wheel_link">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="1.110e-3" ixy="0" ixz="0" iyy="1.953e-3" iyz="0" izz="1.110e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0625" length="0.04"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0625" length="0.04"/></geometry>
    </collision>
  </link>

  <joint name="front_left_caster_swivel_joint" type="continuous">
    <origin xyz="0.3 0.2 -0.0125" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="front_left_caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="front_left_caster_fork">
    <inertial>
      <origin xyz="-0.01 0 -0.01"/>
      <mass value="0.2"/>
      <inertia ixx="4e-5" ixy="0" ixz="0" iyy="4e-5" iyz="0" izz="4e-5"/>
    </inertial>
  </link>
  <joint name="front_left_caster_wheel_joint" type="continuous">
    <origin xyz="-0.02 0 -0.02" rpy="0 0 0"/>
    <parent link="front_left_caster_fork"/>
    <child link="front_left_caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="front_left_caster_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="5e-5" ixy="0" ixz="0" iyy="9e-5" iyz="0" izz="5e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
    </collision>
  </link>

  <joint name="front_right_caster_swivel_joint" type="continuous">
    <origin xyz="0.3 -0.2 -0.0125" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="front_right_caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="front_right_caster_fork">
    <inertial>
      <origin xyz="-0.01 0 -0.01"/>
      <mass value="0.2"/>
      <inertia ixx="4e-5" ixy="0" ixz="0" iyy="4e-5" iyz="0" izz="4e-5"/>
    </inertial>
  </link>
  <joint name="front_right_caster_wheel_joint" type="continuous">
    <origin xyz="-0.02 0 -0.02" rpy="0 0 0"/>
    <parent link="front_right_caster_fork"/>
    <child link="front_right_caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="front_right_caster_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="5e-5" ixy="0" ixz="0" iyy="9e-5" iyz="0" izz="5e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
    </collision>
  </link>

  <joint name="rear_left_caster_swivel_joint" type="continuous">
    <origin xyz="-0.3 0.2 -0.0125" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="rear_left_caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rear_left_caster_fork">
    <inertial>
      <origin xyz="-0.01 0 -0.01"/>
      <mass value="0.2"/>
      <inertia ixx="4e-5" ixy="0" ixz="0" iyy="4e-5" iyz="0" izz="4e-5"/>
    </inertial>
  </link>
  <joint name="rear_left_caster_wheel_joint" type="continuous">
    <origin xyz="-0.02 0 -0.02" rpy="0 0 0"/>
    <parent link="rear_left_caster_fork"/>
    <child link="rear_left_caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="rear_left_caster_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="5e-5" ixy="0" ixz="0" iyy="9e-5" iyz="0" izz="5e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
    </collision>
  </link>

  <joint name="rear_right_caster_swivel_joint" type="continuous">
    <origin xyz="-0.3 -0.2 -0.0125" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="rear_right_caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rear_right_caster_fork">
    <inertial>
      <origin xyz="-0.01 0 -0.01"/>
      <mass value="0.2"/>
      <inertia ixx="4e-5" ixy="0" ixz="0" iyy="4e-5" iyz="0" izz="4e-5"/>
    </inertial>
  </link>
  <joint name="rear_right_caster_wheel_joint" type="continuous">
    <origin xyz="-0.02 0 -0.02" rpy="0 0 0"/>
    <parent link="rear_right_caster_fork"/>
    <child link="rear_right_caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="rear_right_caster_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="5e-5" ixy="0" ixz="0" iyy="9e-5" iyz="0" izz="5e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.025"/></geometry>
    </collision>
  </link>
</robot>
