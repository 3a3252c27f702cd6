<?xml version="1.0"?>
<!-- A ball caster on a fixed joint, its ball touching the wheels' ground plane. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="ball_caster" params="name x radius">
    <joint name="${name}_joint" type="fixed">
      <parent link="base_link"/>
      <child link="${name}_link"/>
      <origin xyz="${x} 0 ${radius - wheel_radius}"/>
    </joint>
    <link name="${name}_link">
      <collision><geometry><sphere radius="${radius}"/></geometry></collision>
      <xacro:sphere_inertia m="0.05" r="${radius}"/>
    </link>
  </xacro:macro>
</robot>
