<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.5081750755139597 m, l3 = 0.19648362020214385 m, l4 = 0.16024130428380906 m, d2 = 0.055433004291585895 m, d3 = 0.03000000002722288 m, d4 = 0.030000000002114533 m, tau1 = 66.23283699778264 N·m, tau2 = 214.82522964794106 N·m, tau3 = 64.3419333540296 N·m, tau4 = 28.000000000005322 N·m -->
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
      <origin xyz="0.45188628957861415 0.0 0.0" rpy="0 0 0"/>
      <mass value="4.866255401159691"/>
      <inertia ixx="0.0004675433634415236" ixy="0.0" ixz="0.0" iyy="0.09482957850138182" iyz="0.0" izz="0.09482957850138182"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.18025312305539273 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.633001285521945"/>
      <inertia ixx="2.4906997600783474e-5" ixy="0.0" ixz="0.0" iyy="0.006846942995515585" iyz="0.0" izz="0.006846942995515585"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.08012065214190453 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.3100964021877063"/>
      <inertia ixx="2.0312786206774635e-5" ixy="0.0" ixz="0.0" iyy="0.001529601478147654" iyz="0.0" izz="0.001529601478147654"/>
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
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="66.23283699778264" velocity="7.121177530533311"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="214.82522964794106" velocity="5.353818496500487"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5081750755139597 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="64.3419333540296" velocity="7.171359398791491"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.19648362020214385 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.000000000005322" velocity="8.774102454344645"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.16024130428380906 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
