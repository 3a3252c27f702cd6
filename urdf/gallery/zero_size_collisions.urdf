<?xml version="1.0"?>
<!--
  Gallery robot (written for cosim's tests): a small research base in the manner of published
  Pioneer-style descriptions (issue 35), whose authors gave several links an empty placeholder
  collision `<box size="0 0 0"/>`:
    - the swivel of the rear caster (0.1 kg, about 2 % of the robot) on a continuous joint, with
      the caster wheel below it on another continuous joint;
    - the top plate and the front sonar ring, fixed to the chassis.
  A zero-size collision collides with nothing: each is left out, with a warning.
  Ground at z = 0 of base_link's parent; wheel radius 0.0925 m; track 0.33 m.
  [design] values of this test robot.
-->
<robot name="gallery_zero_size_collisions">
  <link name="base_link"/>
  <joint name="base_chassis_joint" type="fixed">
    <parent link="base_link"/>
    <child link="chassis"/>
    <origin xyz="0 0 0.0925"/>
  </joint>
  <link name="chassis">
    <collision>
      <origin xyz="-0.045 0 0.06"/>
      <geometry><box size="0.42 0.30 0.18"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.045 0 0.06"/>
      <mass value="3.6"/>
      <inertia ixx="0.0367" ixy="0" ixz="0" iyy="0.0626" iyz="0" izz="0.0799"/>
    </inertial>
  </link>

  <joint name="top_plate_joint" type="fixed">
    <parent link="chassis"/>
    <child link="top_plate"/>
    <origin xyz="-0.045 0 0.155"/>
  </joint>
  <link name="top_plate">
    <collision><geometry><box size="0 0 0"/></geometry></collision>
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="2.3e-3" ixy="0" ixz="0" iyy="3.1e-3" iyz="0" izz="5.4e-3"/>
    </inertial>
  </link>

  <joint name="front_sonar_joint" type="fixed">
    <parent link="chassis"/>
    <child link="front_sonar"/>
    <origin xyz="0.17 0 0.08"/>
  </joint>
  <link name="front_sonar">
    <collision><geometry><box size="0 0 0"/></geometry></collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="5.6e-4" ixy="0" ixz="0" iyy="2.3e-5" iyz="0" izz="5.8e-4"/>
    </inertial>
  </link>

  <joint name="left_hub_joint" type="continuous">
    <parent link="chassis"/>
    <child link="left_hub"/>
    <origin xyz="0 0.165 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_hub">
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0925" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="5.68e-4" ixy="0" ixz="0" iyy="1.07e-3" iyz="0" izz="5.68e-4"/>
    </inertial>
  </link>

  <joint name="right_hub_joint" type="continuous">
    <parent link="chassis"/>
    <child link="right_hub"/>
    <origin xyz="0 -0.165 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="right_hub">
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.0925" length="0.04"/></geometry>
    </collision>
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="5.68e-4" ixy="0" ixz="0" iyy="1.07e-3" iyz="0" izz="5.68e-4"/>
    </inertial>
  </link>

  <joint name="swivel_joint" type="continuous">
    <parent link="chassis"/>
    <child link="swivel"/>
    <origin xyz="-0.185 0 -0.02"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="swivel">
    <collision><geometry><box size="0 0 0"/></geometry></collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
  </link>

  <joint name="caster_wheel_joint" type="continuous">
    <parent link="swivel"/>
    <child link="caster_wheel"/>
    <origin xyz="-0.026 0 -0.0345"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="caster_wheel">
    <collision>
      <origin rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.038" length="0.02"/></geometry>
    </collision>
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="3.9e-5" ixy="0" ixz="0" iyy="7.2e-5" iyz="0" izz="3.9e-5"/>
    </inertial>
  </link>
</robot>
