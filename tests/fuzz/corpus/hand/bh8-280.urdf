<?xml version="1.0"?>
<!-- BarrettHand BH8-280 for prehend (docs/barrett-hand.md, "The hand model and where its numbers
     come from"). Written for this project from published figures, not copied from another model:
       Aw 25 mm, A1 50 mm, A2 70 mm: GraspIt!'s BH8-280 model (graspit-simulator/graspit,
         models/robots/BarrettBH8_280/BarrettBH8_280.xml: chains at x = +-25 mm, DH a = 50, 70)
         and the D-H table layout of Barrett's BH8 manual (Table 9: joint 1 a = r Aw, d = Dw;
         joint 2 a = A1, alpha = 90 deg; joint 3 a = A2, theta + Phi2; joint 4 a = A3,
         alpha = -90 deg, d = D3, theta + Phi3; r = -1, 1, 0 and j = 1, 1, -1 for F1, F2, F3).
       Dw 75.4 mm (knuckle = proximal axes above the palm base): the BH8-280 URDF of
         RobotnikAutomation/barrett_hand_common (bh280.urdf.xacro: spread joint at z = 41.5 mm,
         proximal joint 33.9 mm above it).
       Phi2 = -2.46 deg, Phi3 = +42.46 deg (relative to the proximal link), distal = proximal / 3:
         GraspIt!'s BH8-280 (theta = d1 - 2.46; theta = d1 * 0.333333333 + 42.46).
       Joint limits spread 0-180 deg, proximal 0-140 deg: GraspIt!'s BH8-280 (minValue 0,
         maxValue 180 / 140); Robotnik's URDF 0-2.44 rad. Distal 0-46.67 deg = 140 deg / 3 (the
         coupling over the proximal range; Barrett quotes 0-48 deg, Robotnik 0-0.84 rad).
       Palm surface 78.7 mm above the base: GraspIt!'s palm frame has its origin on the palm
         surface and the finger chains 3.32 mm behind it (translation z = -3.32): 75.4 + 3.3.
       A3 50 mm, D3 9.5 mm: Barrett's kinematics table for the BH8 series as third-party models
         quote it (support.barrett.com/wiki/Hand/280/KinematicsJointRangesConversionFactors; that
         page's values table was not retrievable when this file was written, see the docs).
       Efforts: proximal 1.5 N m = Barrett's quoted fingertip force of about 15 N at a 0.1 m
         lever (our derivation, not a Barrett figure); spread 0.5 N m (ours). Velocities
         1.0 rad/s: ours, not a Barrett figure (not used: the simulator drives the BH8's fingers
         without a speed limit).
     Our own shapes, not Barrett's: the palm cylinder (radius 45 mm), the finger links as
     cylinders (capsules in prehend) of radius 9 mm about their axes, the fingertip pad as a box
     30 mm long back from the tip, from the distal axis out to D3, 18 mm wide (on fk_tip).
     Layout the loader (src/robot/hand_file.cpp) requires: joints f1_spread, f2_spread (mimic of
     f1_spread), f3_base (fixed), and per finger k: fk_proximal_frame (fixed, the A1 offset and
     the 90 deg twist), fk_proximal (revolute, origin yaw = Phi2), fk_distal (revolute, mimic of
     fk_proximal, origin x = A2, yaw = Phi3), fk_tip (fixed, origin x = A3, y = D3). -->
<robot name="bh8-280">
  <link name="palm">
    <collision>
      <origin xyz="0 0 0.03935" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.0787"/></geometry>
    </collision>
  </link>
  <!-- finger F1 -->
  <joint name="f1_spread" type="revolute">
    <parent link="palm"/><child link="f1_knuckle"/>
    <origin xyz="-0.025 0 0.0754" rpy="0 0 -1.5707963268"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="3.1415927" effort="0.5" velocity="1.0"/>
  </joint>
  <link name="f1_knuckle"/>
  <joint name="f1_proximal_frame" type="fixed">
    <parent link="f1_knuckle"/><child link="f1_proximal_axis"/>
    <origin xyz="0.05 0 0" rpy="1.5707963268 0 0"/>
  </joint>
  <link name="f1_proximal_axis"/>
  <joint name="f1_proximal" type="revolute">
    <parent link="f1_proximal_axis"/><child link="f1_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 -0.0429351"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4434610" effort="1.5" velocity="1.0"/>
  </joint>
  <link name="f1_proximal">
    <collision>
      <origin xyz="0.035 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.009" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="f1_distal" type="revolute">
    <parent link="f1_proximal"/><child link="f1_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0.7410668"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.8144870" effort="1.5" velocity="1.0"/>
    <mimic joint="f1_proximal" multiplier="0.3333333333" offset="0"/>
  </joint>
  <link name="f1_distal">
    <collision>
      <origin xyz="0.025 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.009" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="f1_tip" type="fixed">
    <parent link="f1_distal"/><child link="f1_tip"/>
    <origin xyz="0.05 0.0095 0" rpy="0 0 0"/>
  </joint>
  <link name="f1_tip">
    <collision>
      <origin xyz="-0.015 -0.00475 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.0095 0.018"/></geometry>
    </collision>
  </link>
  <!-- finger F2 -->
  <joint name="f2_spread" type="revolute">
    <parent link="palm"/><child link="f2_knuckle"/>
    <origin xyz="0.025 0 0.0754" rpy="0 0 -1.5707963268"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="3.1415927" effort="0.5" velocity="1.0"/>
    <mimic joint="f1_spread" multiplier="1" offset="0"/>
  </joint>
  <link name="f2_knuckle"/>
  <joint name="f2_proximal_frame" type="fixed">
    <parent link="f2_knuckle"/><child link="f2_proximal_axis"/>
    <origin xyz="0.05 0 0" rpy="1.5707963268 0 0"/>
  </joint>
  <link name="f2_proximal_axis"/>
  <joint name="f2_proximal" type="revolute">
    <parent link="f2_proximal_axis"/><child link="f2_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 -0.0429351"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4434610" effort="1.5" velocity="1.0"/>
  </joint>
  <link name="f2_proximal">
    <collision>
      <origin xyz="0.035 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.009" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="f2_distal" type="revolute">
    <parent link="f2_proximal"/><child link="f2_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0.7410668"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.8144870" effort="1.5" velocity="1.0"/>
    <mimic joint="f2_proximal" multiplier="0.3333333333" offset="0"/>
  </joint>
  <link name="f2_distal">
    <collision>
      <origin xyz="0.025 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.009" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="f2_tip" type="fixed">
    <parent link="f2_distal"/><child link="f2_tip"/>
    <origin xyz="0.05 0.0095 0" rpy="0 0 0"/>
  </joint>
  <link name="f2_tip">
    <collision>
      <origin xyz="-0.015 -0.00475 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.0095 0.018"/></geometry>
    </collision>
  </link>
  <!-- finger F3 -->
  <joint name="f3_base" type="fixed">
    <parent link="palm"/><child link="f3_knuckle"/>
    <origin xyz="0 0 0.0754" rpy="0 0 1.5707963268"/>
  </joint>
  <link name="f3_knuckle"/>
  <joint name="f3_proximal_frame" type="fixed">
    <parent link="f3_knuckle"/><child link="f3_proximal_axis"/>
    <origin xyz="0.05 0 0" rpy="1.5707963268 0 0"/>
  </joint>
  <link name="f3_proximal_axis"/>
  <joint name="f3_proximal" type="revolute">
    <parent link="f3_proximal_axis"/><child link="f3_proximal"/>
    <origin xyz="0 0 0" rpy="0 0 -0.0429351"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="2.4434610" effort="1.5" velocity="1.0"/>
  </joint>
  <link name="f3_proximal">
    <collision>
      <origin xyz="0.035 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.009" length="0.07"/></geometry>
    </collision>
  </link>
  <joint name="f3_distal" type="revolute">
    <parent link="f3_proximal"/><child link="f3_distal"/>
    <origin xyz="0.07 0 0" rpy="0 0 0.7410668"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.8144870" effort="1.5" velocity="1.0"/>
    <mimic joint="f3_proximal" multiplier="0.3333333333" offset="0"/>
  </joint>
  <link name="f3_distal">
    <collision>
      <origin xyz="0.025 0 0" rpy="0 1.5707963268 0"/>
      <geometry><cylinder radius="0.009" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="f3_tip" type="fixed">
    <parent link="f3_distal"/><child link="f3_tip"/>
    <origin xyz="0.05 0.0095 0" rpy="0 0 0"/>
  </joint>
  <link name="f3_tip">
    <collision>
      <origin xyz="-0.015 -0.00475 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.0095 0.018"/></geometry>
    </collision>
  </link>
</robot>
