<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): a differential-drive base described the way
  published ROS description packages are, with xacro:
    - xacro:arg (wheel_mass, caster_x) with defaults, given with `name:=value` or
      [robot] xacro_args;
    - xacro:property for the dimensions, with ${...} arithmetic;
    - xacro:include of "$(find gallery_xacro_description)/urdf/..." files (the package is
      looked up in cosim's package roots);
    - xacro:macro for a wheel (called twice with a reflect parameter), an inertia macro and
      a caster macro; xacro:if for an optional sensor mast.
  Ground at z = 0 of base_footprint; wheel radius 0.05 m; track 0.30 m.
  [design] values of this test robot.
-->
<robot name="gallery_xacro" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="wheel_mass" default="0.4"/>
  <xacro:arg name="caster_x" default="-0.18"/>
  <xacro:arg name="with_mast" default="true"/>

  <xacro:property name="wheel_radius" value="0.05"/>
  <xacro:property name="wheel_width" value="0.03"/>
  <xacro:property name="track" value="0.30"/>
  <xacro:property name="base_mass" value="4.0"/>
  <xacro:property name="base_size" value="${[0.40, 0.26, 0.10]}"/>

  <xacro:include filename="$(find gallery_xacro_description)/urdf/inertia.xacro"/>
  <xacro:include filename="$(find gallery_xacro_description)/urdf/wheel.xacro"/>
  <xacro:include filename="$(find gallery_xacro_description)/urdf/caster.xacro"/>

  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 ${wheel_radius}"/>
  </joint>

  <link name="base_link">
    <collision>
      <origin xyz="-0.05 0 0.06"/>
      <geometry><box size="${base_size[0]} ${base_size[1]} ${base_size[2]}"/></geometry>
    </collision>
    <xacro:box_inertia m="${base_mass}" x="${base_size[0]}" y="${base_size[1]}" z="${base_size[2]}" xyz="-0.05 0 0.06"/>
  </link>

  <xacro:wheel prefix="left" reflect="1" mass="$(arg wheel_mass)"/>
  <xacro:wheel prefix="right" reflect="-1" mass="$(arg wheel_mass)"/>
  <xacro:ball_caster name="rear_caster" x="$(arg caster_x)" radius="0.02"/>

  <xacro:if value="$(arg with_mast)">
    <joint name="mast_joint" type="fixed">
      <parent link="base_link"/>
      <child link="mast_link"/>
      <origin xyz="-0.05 0 0.20"/>
    </joint>
    <link name="mast_link">
      <collision><geometry><cylinder radius="0.02" length="0.18"/></geometry></collision>
      <xacro:cylinder_inertia m="0.3" r="0.02" h="0.18" xyz="0 0 0"/>
    </link>
  </xacro:if>
</robot>
