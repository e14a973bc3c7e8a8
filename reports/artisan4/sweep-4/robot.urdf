<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.3619269208781071 m, l3 = 0.275750814423488 m, l4 = 0.2272222646984049 m, d2 = 0.07082027196326057 m, d3 = 0.03646926950645662 m, d4 = 0.03000000000741233 m, tau1 = 91.63959649497542 N·m, tau2 = 167.88657120873546 N·m, tau3 = 74.6192314963937 N·m, tau4 = 39.254600798235714 N·m -->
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
      <origin xyz="0.32574884181291186 0.0 0.0" rpy="0 0 0"/>
      <mass value="5.125165150506239"/>
      <inertia ixx="0.0007196533003596212" ixy="0.0" ixz="0.0" iyy="0.047123139091487645" iyz="0.0" izz="0.047123139091487645"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.2525212241185087 0.0 0.0" rpy="0 0 0"/>
      <mass value="3.1745377194919224"/>
      <inertia ixx="6.629880961863389e-5" ixy="0.0" ixz="0.0" iyy="0.01567855067671937" iyz="0.0" izz="0.01567855067671937"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.11361113234920246 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.3561167637579775"/>
      <inertia ixx="2.8803542928968902e-5" ixy="0.0" ixz="0.0" iyy="0.003267591474324706" iyz="0.0" izz="0.003267591474324706"/>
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
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="91.63959649497542" velocity="6.582120452081312"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="167.88657120873546" velocity="5.683569874265231"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.3619269208781071 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="74.6192314963937" velocity="6.9182946537091095"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.275750814423488 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="39.254600798235714" velocity="8.08405602175069"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.2272222646984049 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
