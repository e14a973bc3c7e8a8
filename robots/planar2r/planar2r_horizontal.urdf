<?xml version="1.0"?>
<!--
  Planar 2R arm in the HORIZONTAL x-y plane: both joint axes along +z, parallel to gravity
  (-9.81 m/s^2 along world z), so g(q) = 0 everywhere: for zero-gravity tests.
  At q = 0: A = [[3.6866666666666665, 0.92], [0.92, 0.32]], g = [0, 0].
  Same arm as planar2r.urdf (l1 = 1.0 m, l2 = 0.8 m, m1 = 2.0 kg, m2 = 1.5 kg, COM mid-link,
  same joint names, same actuators.toml), with the link axes turned accordingly:
  x along the link, z = plane normal (joint axis), y in the plane, normal to the link.
  - Positive q turns +x toward +y. Tip: x = l1 cos q1 + l2 cos(q1+q2),
    y = l1 sin q1 + l2 sin(q1+q2), z = 0. A(q) is the same as for planar2r.urdf (formulas there),
    g = 0, and joint 1 is a first joint parallel to gravity (SPEC 5).
  Inertia about the COM: izz = m l^2/12 (0.16666666666666666, 0.08), iyy = m l^2/12 too
  (thin rod, other transverse axis), ixx = m r^2/2 with r = 0.02 m (4.0e-4, 3.0e-4).
-->
<robot name="planar2r_horizontal">

  <link name="base_link"/>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="50" velocity="3"/>
  </joint>

  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="4.0e-4" ixy="0" ixz="0" iyy="0.16666666666666666" iyz="0" izz="0.16666666666666666"/>
    </inertial>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="30" velocity="3"/>
  </joint>

  <link name="link2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="3.0e-4" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/>
    </inertial>
  </link>

  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tip"/>

</robot>
