<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.5267700835899596 m, l3 = 0.18787869608623053 m, l4 = 0.1502512203238099 m, d2 = 0.10896735567773054 m, d3 = 0.0576618781294185 m, d4 = 0.1199999997002201 m, tau1 = 28.00000000001447 N·m, tau2 = 104.53107956189525 N·m, tau3 = 28.00000000004245 N·m, tau4 = 28.000000000019103 N·m -->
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
      <origin xyz="0.41573952387660695 0.0 0.0" rpy="0 0 0"/>
      <mass value="4.318461008029091"/>
      <inertia ixx="0.003990802515074424" ixy="0.0" ixz="0.0" iyy="0.13564167078508238" iyz="0.0" izz="0.13564167078508238"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.16876853354822094 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.75933864829843"/>
      <inertia ixx="0.0001957998120831004" ixy="0.0" ixz="0.0" iyy="0.007459853355009132" iyz="0.0" izz="0.007459853355009132"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.07512561016190494 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.6473410576189739"/>
      <inertia ixx="0.0015319194439711006" ixy="0.0" ixz="0.0" iyy="0.002736307547297271" iyz="0.0" izz="0.002736307547297271"/>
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
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="28.00000000001447" velocity="8.77410245434395"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="104.53107956189525" velocity="6.375402086593312"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5267700835899596 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.00000000004245" velocity="8.774102454341824"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.18787869608623053 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.000000000019103" velocity="8.774102454343598"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.1502512203238099 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
