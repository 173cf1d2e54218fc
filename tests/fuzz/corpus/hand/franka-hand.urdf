<?xml version="1.0"?>
<!-- Franka Hand (Franka Emika / Franka Robotics parallel-jaw gripper) for prehend
     (docs/barrett-hand.md, "The parallel-jaw gripper"). Written for this project from published
     figures, not copied from another model:
       fingers 58.4 mm above the flange, each travelling 0-40 mm (80 mm stroke), 20 N joint
         effort: franka_description's hand model (panda_finger_joint1/2: origin z = 0.0584,
         prismatic along y, limit 0-0.04 m, effort 20) and the Franka Hand datasheet (80 mm
         stroke, 70 N continuous / 140 N maximum grasp force);
       finger speed 0.2 m/s: franka_description's finger joints (limit velocity 0.2); the
         simulator closes the pads no faster (session 8);
       pad centre 103.4 mm above the flange: Franka's default flange-to-TCP distance (libfranka /
         Franka Control Interface docs, F_T_EE translation 0.1034 m).
     Our own shapes, not Franka's: the hand body as a box 63 x 204 x 58.4 mm (about the hand's
     outline), each finger as a box 18 mm wide (x) and 8 mm thick (y) from the joint to the pad,
     the pad as a box 18 x 8 x 20 mm round the TCP height.
     Layout the loader (src/robot/hand_file.cpp) requires: joints left_finger (prismatic along
     +y), right_finger (prismatic, mimic of left_finger, turned 180 deg about z), left_pad and
     right_pad (fixed, origin z = pad centre above the finger joint). -->
<robot name="franka-hand">
  <link name="hand">
    <collision>
      <origin xyz="0 0 0.0292" rpy="0 0 0"/>
      <geometry><box size="0.063 0.204 0.0584"/></geometry>
    </collision>
  </link>
  <joint name="left_finger" type="prismatic">
    <parent link="hand"/><child link="left_finger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <link name="left_finger">
    <collision>
      <origin xyz="0 0.004 0.0225" rpy="0 0 0"/>
      <geometry><box size="0.018 0.008 0.045"/></geometry>
    </collision>
  </link>
  <joint name="right_finger" type="prismatic">
    <parent link="hand"/><child link="right_finger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 3.1415926536"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="left_finger" multiplier="1" offset="0"/>
  </joint>
  <link name="right_finger">
    <collision>
      <origin xyz="0 0.004 0.0225" rpy="0 0 0"/>
      <geometry><box size="0.018 0.008 0.045"/></geometry>
    </collision>
  </link>
  <joint name="left_pad" type="fixed">
    <parent link="left_finger"/><child link="left_pad"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="left_pad">
    <collision>
      <origin xyz="0 0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.008 0.02"/></geometry>
    </collision>
  </link>
  <joint name="right_pad" type="fixed">
    <parent link="right_finger"/><child link="right_pad"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="right_pad">
    <collision>
      <origin xyz="0 0.004 0" rpy="0 0 0"/>
      <geometry><box size="0.018 0.008 0.02"/></geometry>
    </collision>
  </link>
</robot>
