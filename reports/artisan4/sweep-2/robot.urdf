<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.5268886208504712 m, l3 = 0.22869302234865252 m, l4 = 0.10931835680087634 m, d2 = 0.05771390240344661 m, d3 = 0.030000000010783245 m, d4 = 0.030000000000885586 m, tau1 = 45.45371351880142 N·m, tau2 = 192.5006137452797 N·m, tau3 = 43.818681295624835 N·m, tau4 = 28.000000000002984 N·m -->
<robot name="artisan4">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.0 -0.075 -0.0625" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.091112" ixy="0.0" ixz="0.0" iyy="0.053612" iyz="0.028125" izz="0.06285"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.4564436540223715 0.0 0.0" rpy="0 0 0"/>
      <mass value="4.239294291209841"/>
      <inertia ixx="0.0005506688358503709" ixy="0.0" ixz="0.0" iyy="0.1026442449117587" iyz="0.0" izz="0.1026442449117587"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.209006271235504 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.6551312806361795"/>
      <inertia ixx="2.8989981672638614e-5" ixy="0.0" ixz="0.0" iyy="0.009569803604643982" iyz="0.0" izz="0.009569803604643982"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.05465917840043817 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.27510896039003796"/>
      <inertia ixx="1.385760319285996e-5" ixy="0.0" ixz="0.0" iyy="0.0006792531138207713" iyz="0.0" izz="0.0006792531138207713"/>
    </inertial>
  </link>
  <link name="wrist">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="3.75"/>
      <inertia ixx="0.00375" ixy="0.0" ixz="0.0" iyy="0.00375" iyz="0.0" izz="0.00375"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="45.45371351880142" velocity="7.801735449154816"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="192.5006137452797" velocity="5.498149337228451"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5268886208504712 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="43.818681295624835" velocity="7.871335207693928"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.22869302234865252 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.000000000002984" velocity="8.774102454344824"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.10931835680087634 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
