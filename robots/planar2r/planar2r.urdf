<?xml version="1.0"?>
<!--
  Planar 2R arm in the VERTICAL x-z plane (gravity -9.81 m/s^2 along world z acts in the plane).
  A test robot with closed-form dynamics; all numbers are our choices (no published source).

  Convention (chosen and fixed here):
  - base_link = world. Joint 1 at the origin, joint 2 at the end of link 1, both axes along
    -y of their frames (axis xyz="0 -1 0"), no rotations in any origin (rpy 0), so every link
    frame stays parallel to the world frame at q = 0.
  - With the axis along -y, a positive joint angle turns +x toward +z (counter-clockwise in the
    x-z plane drawn with x to the right and z up). The textbook formulas then hold unchanged:
      tip x = l1 cos q1 + l2 cos(q1+q2),   tip z = l1 sin q1 + l2 sin(q1+q2),   tip y = 0
      A11 = I1 + I2 + m1 c1^2 + m2 (l1^2 + c2^2 + 2 l1 c2 cos q2)
      A12 = I2 + m2 (c2^2 + l1 c2 cos q2),   A22 = I2 + m2 c2^2
      g1  = (m1 c1 + m2 l1) g0 cos q1 + m2 c2 g0 cos(q1+q2),   g2 = m2 c2 g0 cos(q1+q2)
    with c_i = l_i/2, I_i = m_i l_i^2/12 (about the COM, axis normal to the plane), g0 = 9.81,
    g = torque that holds the arm still.
  - q = 0: both links horizontal along +x, tip at (1.8, 0, 0).
  Numbers: l1 = 1.0 m, l2 = 0.8 m, m1 = 2.0 kg, m2 = 1.5 kg, COM at mid-link.
  Inertia about the COM (link axes: x along the link, y normal to the plane of motion, z in
  the plane, normal to the link):
    iyy = m l^2/12 (thin rod about the plane normal): I1 = 2.0*1.0^2/12 = 0.16666666666666666,
          I2 = 1.5*0.8^2/12 = 0.08
    izz = m l^2/12 as well (a thin rod has the same inertia about both transverse axes; a
          small value here would violate the triangle inequality iyy <= ixx + izz)
    ixx = m r^2/2 with r = 0.02 m (a slender tube about its own axis): 4.0e-4 and 3.0e-4
  Only iyy enters the planar dynamics; ixx and izz are there so that the tensor is a physical,
  positive-definite one.
  Limits: +-pi (revolute), effort 50 / 30 N m, velocity 3 rad/s (same numbers in actuators.toml).
  Analytic check at q = 0: A = [[3.6866666666666665, 0.92], [0.92, 0.32]],
  g = [(2*0.5 + 1.5*1.0 + 1.5*0.4)*9.81, 1.5*0.4*9.81] = [30.411, 5.886] N m.
-->
<robot name="planar2r">

  <link name="base_link"/>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="50" velocity="3"/>
  </joint>

  <!-- l1 = 1.0 m, m1 = 2.0 kg, COM at mid-link (0.5, 0, 0). -->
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
    <axis xyz="0 -1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="30" velocity="3"/>
  </joint>

  <!-- l2 = 0.8 m, m2 = 1.5 kg, COM at mid-link (0.4, 0, 0). -->
  <link name="link2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="3.0e-4" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.08"/>
    </inertial>
  </link>

  <!-- Tip: end of link 2, massless frame for the operational point. -->
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/>
    <child link="tip"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/>
  </joint>

  <link name="tip"/>

</robot>
