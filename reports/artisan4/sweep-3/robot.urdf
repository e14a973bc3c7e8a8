<?xml version="1.0"?>
<!-- Written by `artisan-design optimize` for study `artisan4`: the preliminary robot with the
     optimized parameters; every tube, lumped mass, actuator and the payload is merged into the
     inertia of the link that carries it. Parameters: l2 = 0.5499999999997073 m, l3 = 0.17751162649582777 m, l4 = 0.13738837350446562 m, d2 = 0.05342708612504541 m, d3 = 0.030000000038518788 m, d4 = 0.03000000001267563 m, tau1 = 64.81387865547975 N·m, tau2 = 224.84657716347314 N·m, tau3 = 52.93719755162179 N·m, tau4 = 28.000000000772758 N·m -->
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
      <origin xyz="0.4828148272701838 0.0 0.0" rpy="0 0 0"/>
      <mass value="4.526087533510074"/>
      <inertia ixx="0.00045026022723113036" ixy="0.0" ixz="0.0" iyy="0.11145991817805752" iyz="0.0" izz="0.11145991817805752"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.1632169373181766 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.6199662678193567"/>
      <inertia ixx="2.2502036842552818e-5" ixy="0.0" ixz="0.0" iyy="0.005483474227608113" iyz="0.0" izz="0.005483474227608113"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.06869418675223281 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.29439492332381956"/>
      <inertia ixx="1.741586336939766e-5" ixy="0.0" ixz="0.0" iyy="0.0011009659843375435" iyz="0.0" izz="0.0011009659843375435"/>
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
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="64.81387865547975" velocity="7.158664616769707"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="224.84657716347314" velocity="5.294965696425464"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5499999999997073 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="52.93719755162179" velocity="7.5187204241431775"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.17751162649582777 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="28.000000000772758" velocity="8.774102454286343"/>
  </joint>
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.13738837350446562 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
