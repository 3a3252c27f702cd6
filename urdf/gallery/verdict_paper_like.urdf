<?xml version="1.0"?>
<!--
  Gallery robot for cosim's verdict tests: the paper's robot (urdf/ddmr.urdf) with the platform's
  CoM moved back to 2.11 cm ahead of the axle, so the whole robot's CoM is 2 cm ahead of it
  (9.870 * 0.0211 / 10.4 = 0.0200 m); everything else as in ddmr.urdf. The comments below are
  ddmr.urdf's (its "5 cm" is 2.11 cm here).

  The differential-drive mobile robot of Ly et al., "Dynamic Simulation of Differential-Driven
  Mobile Robot Taking into Account the Friction Between the Wheel and the Road Surface".

  Frames (REP-103): base_link has its origin at the midpoint of the driving-wheel axle, at axle
  height (z = 0 is the axle; the ground is at z = -r = -0.0475 m); x forward, y left, z up.
  Wheel 1 = left (+y), wheel 2 = right (-y), as in the paper.

  Where each number comes from:
    [paper]  stated in the paper (Sect. 3.1, Eq. 6);
    [derived] computed from paper numbers, the derivation is in the comment;
    [design] not given by the paper; a choice of this model, explained in the comment.
  The paper's total mass m = 10.4 kg is platform + both wheels:
    m_chassis = 10.4 - 2 * 0.2650 = 9.870 kg.
-->
<robot name="verdict_paper_like">

  <link name="base_link">
    <inertial>
      <!-- [design] CoM of the platform 5 cm ahead of the axle and 3 cm above it. The paper gives no
           CoM. Ahead of the axle (with the caster further ahead) makes open-loop driving stable
           (the m*d*V*Omega term damps yaw instead of amplifying it) and forward acceleration moves
           load from the caster onto the driven wheels. Whole-robot CoM: 9.870*0.05/10.4 = 0.0475 m. -->
      <origin xyz="0.0211 0 0.03" rpy="0 0 0"/>
      <!-- [derived] 10.4 kg [paper] minus two wheels of 0.2650 kg [derived below] = 9.870 kg -->
      <mass value="9.870"/>
      <!-- [paper] frame inertia It (Eq. 6), about the frame's CoM, kg m^2; URDF tensor elements -->
      <inertia ixx="0.114" ixy="-0.001" ixz="-0.004" iyy="0.126" iyz="0.007" izz="0.131"/>
    </inertial>
    <visual>
      <!-- [design] drawing only: a 0.34 x 0.26 x 0.08 m deck -->
      <origin xyz="0.06 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.34 0.26 0.08"/></geometry>
      <material name="deck"><color rgba="0.55 0.6 0.7 1"/></material>
    </visual>
  </link>

  <link name="left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <!-- [derived] solid disk: Iw = 1/2 mw r^2  =>  mw = 2 * 0.299e-3 / 0.0475^2 = 0.2650 kg.
           (The alternative, Ir_zz - It_zz = 2 mw l^2 + 2 Im, gives 0.24 kg; the disk reading is
           kept because it is consistent with Im: a disk of 12.6 mm width has
           Im = mw r^2 / 4 + mw w^2 / 12 = 0.153e-3.) -->
      <mass value="0.2650"/>
      <!-- [paper] wheel inertia Ib (Eq. 6): Iw = 0.299e-3 about the axle (y), Im = 0.153e-3 about a
           diameter (x, z) -->
      <inertia ixx="0.153e-3" ixy="0" ixz="0" iyy="0.299e-3" iyz="0" izz="0.153e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0475" length="0.0126"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <!-- [paper] r = 0.0475 m; [derived] width 12.6 mm (see the mass) -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0475" length="0.0126"/></geometry>
    </collision>
  </link>

  <link name="right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <!-- [derived] as the left wheel -->
      <mass value="0.2650"/>
      <!-- [paper] Ib (Eq. 6) -->
      <inertia ixx="0.153e-3" ixy="0" ixz="0" iyy="0.299e-3" iyz="0" izz="0.153e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0475" length="0.0126"/></geometry>
      <material name="tyre"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <!-- [paper] r = 0.0475 m -->
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0475" length="0.0126"/></geometry>
    </collision>
  </link>

  <link name="caster_link">
    <!-- [design] the caster's mass is part of the platform's 9.870 kg: no inertial here. -->
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="caster"><color rgba="0.8 0.8 0.8 1"/></material>
    </visual>
    <collision>
      <!-- [design] one frictionless ball caster of radius 0.02 m (the paper shows none; one caster
           keeps the three-point support statically determinate) -->
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <!-- [paper] 2l = 0.3 m, so the wheel centres are at y = +-0.15 m -->
    <origin xyz="0 0.15 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <!-- positive rotation about +y rolls the robot forward -->
    <axis xyz="0 1 0"/>
  </joint>

  <joint name="right_wheel_joint" type="continuous">
    <!-- [paper] 2l = 0.3 m -->
    <origin xyz="0 -0.15 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <axis xyz="0 1 0"/>
  </joint>

  <joint name="caster_joint" type="fixed">
    <!-- [design] 0.20 m ahead of the axle; centre at z = -0.0475 + 0.02 = -0.0275 m so that the
         ball touches the ground plane of the wheels -->
    <origin xyz="0.20 0 -0.0275" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="caster_link"/>
  </joint>

</robot>
