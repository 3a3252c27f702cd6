<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): wheels that collide as meshes, the structure of
  Fetch's base. Root base_link on the ground; the wheels' collision and visual are
  meshes/tyre.stl (a binary STL: a 72-segment cylinder r = 0.06 m, width 0.04 m along the mesh's
  z, turned onto the joint axis y by the collision's rpy); a 12 kg box chassis; one ball caster
  in front (r = 0.03 m).
-->
<robot name="gallery_mesh_wheels">
  <link name="base_link">
    <inertial>
      <origin xyz="0.03 0 0.18" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.2336" ixy="0" ixz="0" iyy="0.29" iyz="0" izz="0.4436"/>
    </inertial>
    <visual>
      <origin xyz="0.03 0 0.18"/>
      <geometry><box size="0.5 0.44 0.2"/></geometry>
      <material name="grey"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.03 0 0.18"/>
      <geometry><box size="0.5 0.44 0.2"/></geometry>
    </collision>
  </link>
  <joint name="l_wheel_joint" type="continuous">
    <origin xyz="0 0.1875 0.06" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="l_wheel_link"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="l_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00103333" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.00103333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><mesh filename="meshes/tyre.stl"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><mesh filename="meshes/tyre.stl"/></geometry>
    </collision>
  </link>
  <joint name="r_wheel_joint" type="continuous">
    <origin xyz="0 -0.1875 0.06" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="r_wheel_link"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="r_wheel_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.00103333" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.00103333"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><mesh filename="meshes/tyre.stl"/></geometry>
      <material name="tyre"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><mesh filename="meshes/tyre.stl"/></geometry>
    </collision>
  </link>
  <joint name="caster_joint" type="fixed">
    <origin xyz="0.2 0 0.03" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster_link"/>
  </joint>
  <link name="caster_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="3.6e-05" ixy="0" ixz="0" iyy="3.6e-05" iyz="0" izz="3.6e-05"/>
    </inertial>
    <visual><geometry><sphere radius="0.03"/></geometry></visual>
    <collision><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
</robot>
