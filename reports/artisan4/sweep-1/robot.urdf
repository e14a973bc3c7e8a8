<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.4905079806581131 m, l3 = 0.21240593106221514 m, l4 = 0.16198608827967187 m, d2 = 0.07023772847875508 m, d3 = 0.035529306009335376 m, d4 = 0.030000000005480715 m, tau1 = 28.000000000425562 N·m, tau2 = 145.3763249621714 N·m, tau3 = 32.346805009199706 N·m, tau4 = 28.000000000035556 N·m -->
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
      <origin xyz="0.41285771482718403 0.0 0.0" rpy="0 0 0"/>
      <mass value="3.914117503777587"/>
      <inertia ixx="0.0009504379939468649" ixy="0.0" ixz="0.0" iyy="0.09230213738808504" iyz="0.0" izz="0.09230213738808504"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.19350648983781957 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.6738272691739278"/>
      <inertia ixx="4.690770079256431e-5" ixy="0.0" ixz="0.0" iyy="0.008479998207609973" iyz="0.0" izz="0.008479998207609973"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.08099304413983593 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.31129518450928795"/>
      <inertia ixx="2.053396155019831e-5" ixy="0.0" ixz="0.0" iyy="0.0015656023865973823" iyz="0.0" izz="0.0015656023865973823"/>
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
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="28.000000000425562" velocity="8.77410245431272"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="145.3763249621714" velocity="5.885439672965263"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4905079806581131 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="32.346805009199706" velocity="8.472437303867459"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.21240593106221514 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.000000000035556" velocity="8.774102454342348"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.16198608827967187 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
