<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): heavy wheels on a light chassis, the structure of
  Ubiquity's Magni. A massless base_footprint root on the ground; base_link 10 kg (a solid box
  0.42 x 0.36 x 0.16 m, CoM 12 cm ahead of the axle); two 3.34 kg drive wheels (r = 0.1016 m,
  solid discs) on joints rotated -90 deg about x (axis 0 0 1); two swivel casters side by side
  in front (a fork on a vertical continuous joint carrying a small wheel).
  The wheels together weigh 2/3 of the chassis: a caster stand-in of a full wheel's mass would
  leave the chassis with a third of its mass and a negative second moment.
-->
<robot name="gallery_heavy_wheels">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0.12 0 0.17" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.12933" ixy="0" ixz="0" iyy="0.16833" iyz="0" izz="0.25500"/>
    </inertial>
    <visual>
      <origin xyz="0.12 0 0.17"/>
      <geometry><box size="0.42 0.36 0.16"/></geometry>
      <material name="shell"><color rgba="0.35 0.45 0.6 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.12 0 0.17"/>
      <geometry><box size="0.42 0.36 0.16"/></geometry>
    </collision>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <origin xyz="0 0.165 0.1016" rpy="-1.5707963267948966 0 0"/>
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="left_wheel">
    <inertial>
      <mass value="3.34"/>
      <!-- solid disc r = 0.1016 m, width 0.05 m, axle along the link's z -->
      <inertia ixx="9.31517e-03" ixy="0" ixz="0" iyy="9.31517e-03" iyz="0" izz="1.72387e-02"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.1016" length="0.05"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.1016" length="0.05"/></geometry>
    </collision>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <origin xyz="0 -0.165 0.1016" rpy="-1.5707963267948966 0 0"/>
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="right_wheel">
    <inertial>
      <mass value="3.34"/>
      <!-- solid disc r = 0.1016 m, width 0.05 m, axle along the link's z -->
      <inertia ixx="9.31517e-03" ixy="0" ixz="0" iyy="9.31517e-03" iyz="0" izz="1.72387e-02"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.1016" length="0.05"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <geometry><cylinder radius="0.1016" length="0.05"/></geometry>
    </collision>
  </link>

  <joint name="left_caster_swivel" type="continuous">
    <origin xyz="0.30 0.13 0.075" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="left_caster_fork">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01"/>
      <geometry><box size="0.04 0.04 0.02"/></geometry>
    </visual>
  </link>
  <joint name="left_caster_wheel_joint" type="continuous">
    <origin xyz="-0.02 0 -0.04" rpy="0 0 0"/>
    <parent link="left_caster_fork"/>
    <child link="left_caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_caster_wheel">
    <inertial>
      <mass value="0.15"/>
      <inertia ixx="6e-5" ixy="0" ixz="0" iyy="9e-5" iyz="0" izz="6e-5"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.025"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.025"/></geometry>
    </collision>
  </link>

  <joint name="right_caster_swivel" type="continuous">
    <origin xyz="0.30 -0.13 0.075" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_caster_fork"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="right_caster_fork">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.01"/>
      <geometry><box size="0.04 0.04 0.02"/></geometry>
    </visual>
  </link>
  <joint name="right_caster_wheel_joint" type="continuous">
    <origin xyz="-0.02 0 -0.04" rpy="0 0 0"/>
    <parent link="right_caster_fork"/>
    <child link="right_caster_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_caster_wheel">
    <inertial>
      <mass value="0.15"/>
      <inertia ixx="6e-5" ixy="0" ixz="0" iyy="9e-5" iyz="0" izz="6e-5"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.025"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.035" length="0.025"/></geometry>
    </collision>
  </link>
</robot>
