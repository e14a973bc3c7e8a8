<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.4683175756067438 m, l3 = 0.22774026405783668 m, l4 = 0.1688421603354194 m, d2 = 0.058167126171086145 m, d3 = 0.0300000001655816 m, d4 = 0.03000000001867182 m, tau1 = 62.8357180410141 N·m, tau2 = 211.46312995523888 N·m, tau3 = 71.10115199855039 N·m, tau4 = 28.00000000005507 N·m -->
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
      <origin xyz="0.4193140280552086 0.0 0.0" rpy="0 0 0"/>
      <mass value="5.052873392579141"/>
      <inertia ixx="0.0005016939259961605" ixy="0.0" ixz="0.0" iyy="0.08004490876473197" iyz="0.0" izz="0.08004490876473197"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.20815877626230597 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.6544766734088174"/>
      <inertia ixx="2.8869206965687008e-5" ixy="0.0" ixz="0.0" iyy="0.009481644743554063" iyz="0.0" izz="0.009481644743554063"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.0844210801677097 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.31600576071825626"/>
      <inertia ixx="2.14030628817598e-5" ixy="0.0" ixz="0.0" iyy="0.0017116731648662272" iyz="0.0" izz="0.0017116731648662272"/>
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
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="62.8357180410141" velocity="7.212661722042675"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="211.46312995523888" velocity="5.374331971815304"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4683175756067438 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="71.10115199855039" velocity="6.999773059957959"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.22774026405783668 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.00000000005507" velocity="8.774102454340866"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.1688421603354194 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
