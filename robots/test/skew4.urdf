<?xml version="1.0"?>
<!-- A spatial 4-joint test arm (revolute, revolute, prismatic, continuous) with tilted joint
     frames, skewed axes and off-axis centres of mass, so that no identity holds by symmetry.
     All numbers are arbitrary test values (no source). -->
<robot name="skew">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.1 0.05 0.2" rpy="0.3 -0.2 0.1"/><mass value="3.0"/>
    <inertia ixx="0.05" ixy="0.004" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.03"/></inertial></link>
  <link name="b"><inertial><origin xyz="0.2 -0.03 0.01" rpy="0 0.4 0"/><mass value="2.0"/>
    <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.025"/></inertial></link>
  <link name="c"><inertial><origin xyz="0.0 0.02 -0.1"/><mass value="1.2"/>
    <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.012" iyz="0.0005" izz="0.008"/></inertial></link>
  <link name="d"><inertial><origin xyz="0.05 0.05 0.05"/><mass value="0.7"/>
    <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/></inertial></link>
  <link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="a"/><child link="b"/>
    <origin xyz="0.05 0.1 0.2" rpy="1.2 0.1 -0.3"/><axis xyz="0.2 1 0.1"/><limit lower="-2" upper="2" effort="40" velocity="2"/></joint>
  <joint name="j3" type="prismatic"><parent link="b"/><child link="c"/>
    <origin xyz="0.3 0 0" rpy="0 0.5 0"/><axis xyz="1 0 0"/><limit lower="-0.2" upper="0.4" effort="100" velocity="1"/></joint>
  <joint name="j4" type="continuous"><parent link="c"/><child link="d"/>
    <origin xyz="0 0.1 -0.2" rpy="-0.4 0 0.7"/><axis xyz="0 1 1"/></joint>
  <joint name="tip_joint" type="fixed"><parent link="d"/><child link="tip"/>
    <origin xyz="0.1 0.0 0.15" rpy="0.1 0.2 0.3"/></joint>
</robot>
