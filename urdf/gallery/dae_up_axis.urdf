<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): the base of covered_base with its two covers lower
  and drawn as published service-robot descriptions draw them (issue 35): each cover's visual
  is an STL (meshes/cover.stl) and its collision a COLLADA file (meshes/cover_y_up.dae) whose
  vertices are the same, written Z up, while the file declares Y_UP. Turned by the declared
  axis (as assimp and RViz read it), the collision would reach 44 mm below the wheels' ground
  plane; as written it matches the visual and stays 46 mm above it.
  Ground at z = 0 of base_footprint; wheel radius 0.076 m; track 0.434 m.
  [design] values of this test robot.
-->
<robot name="gallery_dae_up_axis">
  <link name="base_footprint"/>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.076"/>
  </joint>

  <link name="base_link">
    <collision>
      <origin xyz="-0.05 0 0.10"/>
      <geometry><box size="0.50 0.36 0.20"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.05 0 0.10"/>
      <mass value="25.0"/>
      <!-- solid box 0.50 x 0.36 x 0.20 m -->
      <inertia ixx="0.3533" ixy="0" ixz="0" iyy="0.6042" iyz="0" izz="0.7908"/>
    </inertial>
  </link>

  <joint name="front_cover_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_cover_link"/>
    <origin xyz="0.20 0 0.05"/>
  </joint>
  <link name="front_cover_link">
    <visual><geometry><mesh filename="meshes/cover.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/cover_y_up.dae"/></geometry></collision>
    <inertial>
      <mass value="0.25"/>
      <!-- a placeholder: izz 5e-3 > ixx + iyy = 2e-4 -->
      <inertia ixx="2.94e-3" ixy="0" ixz="0" iyy="5.42e-4" iyz="0" izz="2.42e-3"/>
    </inertial>
  </link>

  <joint name="rear_cover_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rear_cover_link"/>
    <origin xyz="-0.30 0 0.05"/>
  </joint>
  <link name="rear_cover_link">
    <visual><geometry><mesh filename="meshes/cover.stl"/></geometry></visual>
    <collision><geometry><mesh filename="meshes/cover_y_up.dae"/></geometry></collision>
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="2.94e-3" ixy="0" ixz="0" iyy="5.42e-4" iyz="0" izz="2.42e-3"/>
    </inertial>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel_link"/>
    <origin xyz="0 0.217 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="left_wheel_link">
    <collision><geometry><cylinder radius="0.076" length="0.04"/></geometry></collision>
    <inertial>
      <mass value="1.5"/>
      <inertia ixx="2.366e-3" ixy="0" ixz="0" iyy="2.366e-3" iyz="0" izz="4.332e-3"/>
    </inertial>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel_link"/>
    <origin xyz="0 -0.217 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="right_wheel_link">
    <collision><geometry><cylinder radius="0.076" length="0.04"/></geometry></collision>
    <inertial>
      <mass value="1.5"/>
      <inertia ixx="2.366e-3" ixy="0" ixz="0" iyy="2.366e-3" iyz="0" izz="4.332e-3"/>
    </inertial>
  </link>

  <joint name="caster_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_left_link"/>
    <origin xyz="-0.24 0.12 -0.051"/>
  </joint>
  <link name="caster_left_link">
    <collision><geometry><sphere radius="0.025"/></geometry></collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="2.5e-5" ixy="0" ixz="0" iyy="2.5e-5" iyz="0" izz="2.5e-5"/>
    </inertial>
  </link>

  <joint name="caster_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_right_link"/>
    <origin xyz="-0.24 -0.12 -0.051"/>
  </joint>
  <link name="caster_right_link">
    <collision><geometry><sphere radius="0.025"/></geometry></collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="2.5e-5" ixy="0" ixz="0" iyy="2.5e-5" iyz="0" izz="2.5e-5"/>
    </inertial>
  </link>
</robot>
