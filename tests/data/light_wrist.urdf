<?xml version="1.0"?>
<!-- A 7-joint arm with a light wrist and no armature, for tests/generate_cli.rs (`tvsmc
     generate` on its `tvsmc config - -robot` defaults). Link i = 1..7: mass 4 kg * 10^(-3(i-1)/6)
     (4 kg down to 4 g, 1000x lighter), length 0.3 m * 0.25^((i-1)/6), centre of mass at mid
     length, ixx = iyy = m L^2 / 12, izz a tenth of that; axes z, y, z, y, z, y, z. -->
<robot name="light_wrist">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0 0 0.15"/><mass value="4"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.003"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0 0 0.119055"/><mass value="1.26491"/>
      <inertia ixx="0.00597633" ixy="0" ixz="0" iyy="0.00597633" iyz="0" izz="0.000597633"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0 0 0.0944941"/><mass value="0.4"/>
      <inertia ixx="0.00119055" ixy="0" ixz="0" iyy="0.00119055" iyz="0" izz="0.000119055"/></inertial>
  </link>
  <link name="l4">
    <inertial><origin xyz="0 0 0.075"/><mass value="0.126491"/>
      <inertia ixx="0.000237171" ixy="0" ixz="0" iyy="0.000237171" iyz="0" izz="2.37171e-05"/></inertial>
  </link>
  <link name="l5">
    <inertial><origin xyz="0 0 0.0595275"/><mass value="0.04"/>
      <inertia ixx="4.7247e-05" ixy="0" ixz="0" iyy="4.7247e-05" iyz="0" izz="4.7247e-06"/></inertial>
  </link>
  <link name="l6">
    <inertial><origin xyz="0 0 0.047247"/><mass value="0.0126491"/>
      <inertia ixx="9.41213e-06" ixy="0" ixz="0" iyy="9.41213e-06" iyz="0" izz="9.41213e-07"/></inertial>
  </link>
  <link name="l7">
    <inertial><origin xyz="0 0 0.0375"/><mass value="0.004"/>
      <inertia ixx="1.875e-06" ixy="0" ixz="0" iyy="1.875e-06" iyz="0" izz="1.875e-07"/></inertial>
  </link>
  <link name="end"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/><origin xyz="0 0 0.23811"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="l3"/><child link="l4"/><origin xyz="0 0 0.188988"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="l4"/><child link="l5"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="l5"/><child link="l6"/><origin xyz="0 0 0.119055"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j7" type="revolute">
    <parent link="l6"/><child link="l7"/><origin xyz="0 0 0.0944941"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="tip" type="fixed"><parent link="l7"/><child link="end"/><origin xyz="0 0 0.075"/></joint>
</robot>
