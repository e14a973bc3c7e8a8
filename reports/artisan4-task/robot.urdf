<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.4683175408734632 m, l3 = 0.227740299954287 m, l4 = 0.16884215917224976 m, d2 = 0.05816713136442474 m, d3 = 0.030000000095693497 m, d4 = 0.030000000024434828 m, tau1 = 62.835735405383424 N·m, tau2 = 211.46309103763545 N·m, tau3 = 71.10117354400168 N·m, tau4 = 28.00000000122115 N·m -->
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
      <origin xyz="0.4193140027714677 0.0 0.0" rpy="0 0 0"/>
      <mass value="5.052874054935027"/>
      <inertia ixx="0.0005016940301947996" ixy="0.0" ixz="0.0" iyy="0.0800448992299504" iyz="0.0" izz="0.0800448992299504"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.20815880821101165 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.65447669771572"/>
      <inertia ixx="2.886921129369842e-5" ixy="0.0" ixz="0.0" iyy="0.009481648050694234" iyz="0.0" izz="0.009481648050694234"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.08442107958612488 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.3160057599438424"/>
      <inertia ixx="2.1403062747905763e-5" ixy="0.0" ixz="0.0" iyy="0.0017116731395232627" iyz="0.0" izz="0.0017116731395232627"/>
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
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="62.835735405383424" velocity="7.212661238820653"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="211.46309103763545" velocity="5.3743322116073475"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4683175408734632 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="71.10117354400168" velocity="6.999772545722956"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.227740299954287 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.00000000122115" velocity="8.774102454252278"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.16884215917224976 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
