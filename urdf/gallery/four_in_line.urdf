<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): four supports in a line with light wheels, in the
  manner of the ros2_control demos' differential-drive robot (issue 35). What it exercises:
    - a front and a rear ball caster on the centreline, fixed to base_link, and the two drive
      wheels: four supports, statically indeterminate in pitch (the CoM is on the axle);
    - light parts: a 0.3 kg base_link, 0.3 kg wheels, 0.1 kg casters (placeholder values of
      the kind such demos state as "arbitrary"): the chassis with its casters is 0.5 kg, less
      than the two wheel-mass caster stand-ins the engine would take out of it.
  Ground at z = 0 of base_footprint; wheel radius 0.05 m; track 0.24 m.
  [design] values of this test robot.
-->
<robot name="gallery_four_in_line">
  <link name="base_footprint"/>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.05"/>
  </joint>

  <link name="base_link">
    <collision>
      <origin xyz="0 0 0.03"/>
      <geometry><box size="0.30 0.20 0.06"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.03"/>
      <mass value="0.3"/>
      <inertia ixx="1.09e-3" ixy="0" ixz="0" iyy="2.34e-3" iyz="0" izz="3.25e-3"/>
    </inertial>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.12 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="left_wheel">
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="1.975e-4" ixy="0" ixz="0" iyy="1.975e-4" iyz="0" izz="3.75e-4"/>
    </inertial>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.12 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="right_wheel">
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="1.975e-4" ixy="0" ixz="0" iyy="1.975e-4" iyz="0" izz="3.75e-4"/>
    </inertial>
  </link>

  <joint name="caster_front_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_front"/>
    <origin xyz="0.12 0 -0.025"/>
  </joint>
  <link name="caster_front">
    <collision><geometry><sphere radius="0.025"/></geometry></collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="2.5e-5" ixy="0" ixz="0" iyy="2.5e-5" iyz="0" izz="2.5e-5"/>
    </inertial>
  </link>

  <joint name="caster_rear_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_rear"/>
    <origin xyz="-0.12 0 -0.025"/>
  </joint>
  <link name="caster_rear">
    <collision><geometry><sphere radius="0.025"/></geometry></collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="2.5e-5" ixy="0" ixz="0" iyy="2.5e-5" iyz="0" izz="2.5e-5"/>
    </inertial>
  </link>
</robot>
