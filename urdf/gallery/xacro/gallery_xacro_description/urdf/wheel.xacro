<?xml version="1.0"?>
<!-- A drive wheel: a continuous joint rotated so that the wheel's local z is the axle. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="wheel" params="prefix reflect mass">
    <joint name="${prefix}_wheel_joint" type="continuous">
      <parent link="base_link"/>
      <child link="${prefix}_wheel_link"/>
      <origin xyz="0 ${reflect * track / 2} 0" rpy="${-pi/2} 0 0"/>
      <axis xyz="0 0 1"/>
    </joint>
    <link name="${prefix}_wheel_link">
      <collision><geometry><cylinder radius="${wheel_radius}" length="${wheel_width}"/></geometry></collision>
      <xacro:cylinder_inertia m="${mass}" r="${wheel_radius}" h="${wheel_width}" xyz="0 0 0"/>
    </link>
  </xacro:macro>
</robot>
