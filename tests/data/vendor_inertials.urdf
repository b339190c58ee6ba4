<?xml version="1.0"?>
<!-- A 2-joint arm with the inertials vendor URDFs ship (issue 25), for tests/robot_cli.rs: a
     placeholder inertial on the root link (mass 1e-6, every entry 1e-6: it violates the triangle
     inequality; welded to the root, so not used), an upper arm whose inertia violates the triangle
     inequality for real (1e-3, 1e-3, 1e-2 kg m^2, as ANYmal C's shank), and a massless foot frame
     with a tiny tensor fixed to it (as Bolt's FL_FOOT). -->
<robot name="vendor_inertials">
  <link name="base">
    <inertial><mass value="1e-6"/>
      <inertia ixx="1e-6" ixy="1e-6" ixz="1e-6" iyy="1e-6" iyz="1e-6" izz="1e-6"/></inertial>
  </link>
  <link name="upper">
    <inertial><origin xyz="0 0 0.15"/><mass value="2"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="lower">
    <inertial><origin xyz="0 0 0.1"/><mass value="1"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="foot">
    <inertial><mass value="0"/>
      <inertia ixx="1e-9" ixy="0" ixz="0" iyy="1e-9" iyz="0" izz="1e-9"/></inertial>
  </link>
  <joint name="hip" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="5"/>
  </joint>
  <joint name="knee" type="revolute">
    <parent link="upper"/><child link="lower"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="30" velocity="5"/>
  </joint>
  <joint name="ankle" type="fixed">
    <parent link="lower"/><child link="foot"/><origin xyz="0 0 0.2"/>
  </joint>
</robot>
