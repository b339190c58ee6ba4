<?xml version="1.0"?>
<!-- A 4-joint finger with gram-scale links and stiff joint damping, for tests/robot_cli.rs
     (issue 25: the sweep's Allegro hand, allegro_hand_description in example-robot-data, failed
     to simulate at t = 0.3 ms). Written for the test, not copied: the masses (11.9, 65, 35.5,
     26.4 g), lengths (16.4, 54, 38.4, 26.7 mm) and <dynamics damping> (3, 3, 8, 10 N m s/rad)
     are those of Allegro's index finger, the links are uniform rods along z (centre of mass at
     mid-length, ixx = iyy = m L^2 / 12, izz = m (8 mm)^2 / 2), with Allegro's fingertip (16.8 g,
     9.68e-7 kg m^2, fixed 26.7 mm beyond the last joint: merged into l4), and a small friction
     (0.01 N m). The damping over the inertia the last joint moves (about 1.7e-5 kg m^2) decays at
     ~6e5 1/s: RK4 at the former default step 0.1 ms is unstable for it (step x rate >> 2.785). -->
<robot name="gram_finger">
  <link name="palm"/>
  <link name="l1">
    <inertial><origin xyz="0 0 0.0082"/><mass value="0.0119"/>
      <inertia ixx="2.66719e-07" ixy="0" ixz="0" iyy="2.66719e-07" iyz="0" izz="3.808e-07"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0 0 0.027"/><mass value="0.065"/>
      <inertia ixx="1.5795e-05" ixy="0" ixz="0" iyy="1.5795e-05" iyz="0" izz="2.08e-06"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0 0 0.0192"/><mass value="0.0355"/>
      <inertia ixx="4.36224e-06" ixy="0" ixz="0" iyy="4.36224e-06" iyz="0" izz="1.136e-06"/></inertial>
  </link>
  <link name="l4">
    <inertial><origin xyz="0 0 0.01335"/><mass value="0.0264"/>
      <inertia ixx="1.56836e-06" ixy="0" ixz="0" iyy="1.56836e-06" iyz="0" izz="8.448e-07"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="palm"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="1.6" effort="1" velocity="7"/>
    <dynamics damping="3" friction="0.01"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.0164"/><axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1" velocity="7"/>
    <dynamics damping="3" friction="0.01"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.054"/><axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1" velocity="7"/>
    <dynamics damping="8" friction="0.01"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.0384"/><axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="1.6" effort="1" velocity="7"/>
    <dynamics damping="10" friction="0.01"/>
  </joint>
  <link name="tip">
    <inertial><mass value="0.0168"/>
      <inertia ixx="9.68e-07" ixy="0" ixz="0" iyy="9.68e-07" iyz="0" izz="9.68e-07"/></inertial>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="l4"/><child link="tip"/><origin xyz="0 0 0.0267"/>
  </joint>
</robot>
