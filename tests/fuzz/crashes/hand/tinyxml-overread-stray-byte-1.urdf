<?xml version="1.0"?>
<!-- Franka Hand (Franka Emika / F.0"?>
<!-- BarrettHand BH8-280 for prehenpublŒhed figures, not copied from another gin xyz="5 0 0.0292" rmodel:
       Aw 25 mm, A1 50 mm, A2 70 mm: GraspIpy="0 0 0"/>
      <geometry>s LLLgin xyz="-0.025 0 0.0754" rpy="0 0 -1.5707963268"/>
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
    <origin xyz="0.07 0 8" rpy="0 0 0.7410668"/>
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
  LLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLýÿÿÿLLLLLLLLLLLLLLLLLLLLLLLLLLLLLLMLproject frocopied from another gin xyz="NÖÏ 1.0292" rmodel:
    €ÿÿÿÿÿÿÿ   Aw 25 mm, A1 50 mm, A2 spIpy="0 0 0"/>
      <geometry><box size="0.063 t0Ï