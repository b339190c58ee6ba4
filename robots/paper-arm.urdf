<?xml version="1.0"?>
<!-- The 2-link planar arm of Mutoh et al., Table 1 (m = 3.43, 1.55 kg; l = 0.2, 0.2 m;
     r = 0.1, 0.1 m, joint to centre of mass; J = 0.208, 0.03 kg m^2 about the centre of mass).
     Planar in the root XY plane, both axes along z, theta1 from the X axis, theta2 relative to
     link 1 (docs/conventions.md section 1). Link i's frame is at joint i, its centre of mass at (r_i, 0, 0);
     joint 2 is at (l1, 0, 0) of link 1; "end" is the end point, (l2, 0, 0) of link 2.
     The paper gives one inertia per link: only izz acts in the plane, and ixx = iyy = izz is a
     valid body. Gravity along -z does no work in the plane, as in (56)-(57). As a rigid-body
     model this arm has M11 = J1 + J2 + 2h cos(theta2) + m2 l1^2, the m2 l1^2 that (57) leaves out
     (docs/conventions.md section 3, `rigid_body`).
     Limits: the paper gives none. The joints turn freely (continuous); effort 20 N m is the
     torque limit of the shipped scenarios (configs/s1-pp-csmc.toml), velocity 10 rad/s a loose
     bound (the circle (60)-(61) needs at most 0.4 rad/s). -->
<robot name="paper-arm">
  <link name="base"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="3.43"/>
      <inertia ixx="0.208" ixy="0" ixz="0" iyy="0.208" iyz="0" izz="0.208"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="1.55"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <link name="end"/>
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="10"/>
  </joint>
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="10"/>
  </joint>
  <joint name="end_joint" type="fixed">
    <parent link="link2"/>
    <child link="end"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
</robot>
