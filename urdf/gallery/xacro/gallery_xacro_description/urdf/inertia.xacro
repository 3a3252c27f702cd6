<?xml version="1.0"?>
<!-- Solid-body inertia macros, in the manner of published description packages. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="box_inertia" params="m x y z xyz">
    <inertial>
      <origin xyz="${xyz}"/>
      <mass value="${m}"/>
      <inertia ixx="${m * (y*y + z*z) / 12}" ixy="0" ixz="0" iyy="${m * (x*x + z*z) / 12}" iyz="0" izz="${m * (x*x + y*y) / 12}"/>
    </inertial>
  </xacro:macro>
  <!-- a cylinder along its local z -->
  <xacro:macro name="cylinder_inertia" params="m r h xyz">
    <inertial>
      <origin xyz="${xyz}"/>
      <mass value="${m}"/>
      <inertia ixx="${m * (3*r*r + h*h) / 12}" ixy="0" ixz="0" iyy="${m * (3*r*r + h*h) / 12}" iyz="0" izz="${m * r*r / 2}"/>
    </inertial>
  </xacro:macro>
  <xacro:macro name="sphere_inertia" params="m r">
    <inertial>
      <mass value="${m}"/>
      <inertia ixx="${2 * m * r*r / 5}" ixy="0" ixz="0" iyy="${2 * m * r*r / 5}" iyz="0" izz="${2 * m * r*r / 5}"/>
    </inertial>
  </xacro:macro>
</robot>
