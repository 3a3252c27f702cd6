<?xml version="1.0"?>
<!--
  Gallery robot 3 (written for cosim's tests): four supports on a diamond, a swivel caster in front
  and a ball caster behind. Statically indeterminate in pitch (how the weight is shared between the
  wheel axle, the front and the rear caster), which cosim fixes with its equal-stiffness rule on
  both sides.
    - root base_link at axle height (ground at z = -0.05); wheel joints named left_drive /
      right_drive with axis 0 1 0;
    - front: a swivel caster, a continuous joint about the vertical (front_caster_swivel_joint)
      carrying a fork with a small wheel on its own continuous joint, 15 mm trailing: one free
      caster, its joints held fixed, its contact under the small wheel;
    - rear: a sphere caster of radius 0.02 m.
  Chassis: a 4 kg box 0.4 x 0.3 x 0.1 m, CoM 2 cm ahead of the axle and 3 cm above it.
-->
<robot name="gallery_front_rear_casters">
  <link name="base_link">
    <visual>
      <origin xyz="0.02 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.40 0.26 0.06"/></geometry>
      <material name="deck"><color rgba="0.6 0.55 0.4 1"/></material>
    </visual>
    <inertial>
      <origin xyz="0.02 0 0.03" rpy="0 0 0"/>
      <mass value="4.0"/>
      <!-- solid box 0.4 x 0.3 x 0.1 m: m (b^2 + c^2) / 12 etc. -->
      <inertia ixx="0.03333" ixy="0" ixz="0" iyy="0.05667" iyz="0" izz="0.08333"/>
    </inertial>
  </link>

  <joint name="left_drive" type="continuous">
    <origin xyz="0 0.15 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_tyre"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_tyre">
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="1.975e-4" ixy="0" ixz="0" iyy="3.75e-4" iyz="0" izz="1.975e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="right_drive" type="continuous">
    <origin xyz="0 -0.15 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_tyre"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_tyre">
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="1.975e-4" ixy="0" ixz="0" iyy="3.75e-4" iyz="0" izz="1.975e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
    </collision>
  </link>

  <joint name="front_caster_swivel_joint" type="continuous">
    <origin xyz="0.20 0 -0.01" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="front_caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="front_caster_fork">
    <inertial>
      <origin xyz="-0.0075 0 -0.01"/>
      <mass value="0.05"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
    <visual>
      <origin xyz="-0.0075 0 -0.005" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.01"/></geometry>
      <material name="fork"><color rgba="0.7 0.7 0.7 1"/></material>
    </visual>
  </link>

  <joint name="front_caster_wheel_joint" type="continuous">
    <origin xyz="-0.015 0 -0.02" rpy="0 0 0"/>
    <parent link="front_caster_fork"/>
    <child link="front_caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="front_caster_wheel">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="6e-6" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="6e-6"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.02" length="0.015"/></geometry>
    </collision>
  </link>

  <joint name="rear_caster_joint" type="fixed">
    <origin xyz="-0.18 0 -0.03" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="rear_caster"/>
  </joint>
  <link name="rear_caster">
    <visual>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="ball"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
</robot>
