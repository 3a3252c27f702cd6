<?xml version="1.0"?>
<!--
  Gallery robot 4 (written for cosim's tests): mesh files shipped in the repo.
    - the deck's visual is package://gallery/meshes/deck.stl: it resolves when the folder that holds
      gallery/ (cosim's urdf/) is given as a package path (cosim inspect option package-path) or in ROS_PACKAGE_PATH, and is
      drawn as its collision box (one warning) when not;
    - the caster's collision and visual are a relative STL mesh, meshes/caster_cone.stl (a square
      pyramid standing on its apex): the contact point is the mesh's lowest vertex.
  Root base_link at axle height (ground at z = -0.04); wheel radius 0.04 m; track 0.24 m.
-->
<robot name="gallery_stl_visual">
  <link name="base_link">
    <visual>
      <origin xyz="0.04 0 0.03" rpy="0 0 0"/>
      <geometry><mesh filename="package://gallery/meshes/deck.stl"/></geometry>
      <material name="deck"><color rgba="0.3 0.5 0.7 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.04 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.24 0.18 0.04"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.03 0 0.02" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.02"/>
    </inertial>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <origin xyz="0 0.12 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="8.5e-5" ixy="0" ixz="0" iyy="1.6e-4" iyz="0" izz="8.5e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.015"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.015"/></geometry>
    </collision>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <origin xyz="0 -0.12 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_wheel">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="8.5e-5" ixy="0" ixz="0" iyy="1.6e-4" iyz="0" izz="8.5e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.015"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.015"/></geometry>
    </collision>
  </link>

  <joint name="caster_joint" type="fixed">
    <origin xyz="0.16 0 -0.04" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster_link"/>
  </joint>
  <link name="caster_link">
    <visual>
      <geometry><mesh filename="meshes/caster_cone.stl"/></geometry>
      <material name="caster"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
    <collision>
      <geometry><mesh filename="meshes/caster_cone.stl"/></geometry>
    </collision>
  </link>
</robot>
