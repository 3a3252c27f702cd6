<?xml version="1.0"?>
<!--
  Gallery robot 1 (written for cosim's tests): a small ROS-style differential-drive robot in the
  manner of the widely used educational robots. What it exercises:
    - a massless root link base_footprint with no <inertial> (REP-120), base_link on a fixed joint;
    - wheel joints named wheel_left_joint / wheel_right_joint (not cosim's defaults), rotated
      rpy="-1.57 0 0" with axis="0 0 1" (the wheel's local z is the axle);
    - one rear caster whose collision is a small box (0.5 mm above the ground plane at rest, as in
      the original: the box stands in for a ball transfer unit);
    - a fixed-joint chain (imu_link, base_scan) folded into the chassis;
    - visuals as package:// STL meshes that are not shipped, so they are drawn as the links'
      collision primitives with one warning.
  Ground at z = 0 of base_footprint; wheel radius 0.033 m; track 0.160 m.
  Numbers are [design] values of this test robot (the CoM is behind the axle, towards the caster).
-->
<robot name="gallery_ros_box_caster">
  <!-- materials defined once and used by name, as in ROS description packages -->
  <material name="light_black"><color rgba="0.4 0.4 0.4 1"/></material>
  <material name="dark"><color rgba="0.1 0.1 0.1 1"/></material>

  <link name="base_footprint"/>

  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.010" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <visual>
      <origin xyz="-0.032 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://gallery_description/meshes/base.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="light_black"/>
    </visual>
    <collision>
      <origin xyz="-0.032 0 0.070" rpy="0 0 0"/>
      <geometry><box size="0.140 0.140 0.143"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.032 0 0.070" rpy="0 0 0"/>
      <mass value="0.8257"/>
      <inertia ixx="2.2e-3" ixy="0" ixz="0" iyy="2.2e-3" iyz="0" izz="2.0e-3"/>
    </inertial>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0.0 0.08 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_left_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.57 0 0"/>
      <geometry><mesh filename="package://gallery_description/meshes/left_tire.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
    <!-- solid disc: axial (local z) 1/2 m r^2 = 1.552e-5; diametral m r^2/4 + m w^2/12 = 8.53e-6 -->
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.0285"/>
      <inertia ixx="8.53e-6" ixy="0" ixz="0" iyy="8.53e-6" iyz="0" izz="1.552e-5"/>
    </inertial>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0.0 -0.08 0.023" rpy="-1.57 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="wheel_right_link">
    <visual>
      <origin xyz="0 0 0" rpy="1.57 0 0"/>
      <geometry><mesh filename="package://gallery_description/meshes/right_tire.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder length="0.018" radius="0.033"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.0285"/>
      <inertia ixx="8.53e-6" ixy="0" ixz="0" iyy="8.53e-6" iyz="0" izz="1.552e-5"/>
    </inertial>
  </link>

  <joint name="caster_back_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_link"/>
    <origin xyz="-0.081 0 -0.004" rpy="-1.57 0 0"/>
  </joint>

  <link name="caster_back_link">
    <collision>
      <origin xyz="0 0.001 0" rpy="0 0 0"/>
      <geometry><box size="0.030 0.009 0.020"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="-0.032 0 0.068" rpy="0 0 0"/>
  </joint>
  <link name="imu_link"/>

  <joint name="scan_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_scan"/>
    <origin xyz="-0.032 0 0.172" rpy="0 0 0"/>
  </joint>

  <link name="base_scan">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://gallery_description/meshes/lds.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.015 0 -0.0065" rpy="0 0 0"/>
      <geometry><cylinder length="0.0315" radius="0.055"/></geometry>
    </collision>
    <inertial>
      <mass value="0.114"/>
      <origin xyz="0 0 0"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/>
    </inertial>
  </link>
</robot>
