<?xml version="1.0"?>
<!--
  ARTISAN-like 4-joint redundant wrist-positioning arm: PRELIMINARY DESIGN eta0 (SPEC 7).

  *** These numbers are OUR PRELIMINARY-DESIGN ASSUMPTIONS, NOT PUBLISHED DATA. ***
  Khatib & Agrawal describe ARTISAN's wrist-positioning structure (joint 1 vertical, joint 2
  intersecting joint 1 at right angles, joints 3 and 4 parallel to joint 2; operational point =
  wrist point, m = 3, redundancy 1) but the dimensions, masses and actuators below are ours,
  chosen as a plausible starting point for the optimization and so as to make a fair comparison
  with the PUMA 560 (robots/puma560). How each number was chosen is stated where it is used.

  KINEMATICS
  - base_link = world, origin at the shoulder (intersection of the axes of joints 1 and 2), as
    for the PUMA model (whose base frame is also at its shoulder). Gravity -9.81 along z.
  - joint1: axis z (vertical), at the origin.
  - joint2: axis y (horizontal), also at the origin: it intersects joint 1 at right angles.
  - joint3, joint4: axis y, parallel to joint 2, at the ends of link2 and link3.
  - No origin has a rotation (rpy 0): every link frame is parallel to base_link at q = 0, with
    its link along +x. q = 0: arm stretched horizontally along +x, wrist at (0.865, 0, 0).
  - Axes along +y as the PUMA's joints 2 and 3 at q = 0: a positive angle turns +x toward -z
    (lowers the arm); q2 = -pi/2 points link2 straight up.
  - Link lengths (joint 2 -> joint 3 -> joint 4 -> wrist): l2 = 0.35, l3 = 0.30, l4 = 0.215 m.
    Chosen so that the reach from the shoulder with the arm stretched, 0.865 m, equals the
    PUMA's: |a2| + d4 = 0.4318 + 0.4331 = 0.8649 m (0.8651 m with the 0.0203 m elbow offset), with
    lengths decreasing outward (lighter distal links). No lateral offsets: the links are taken
    to lie in one plane (a real design needs side-by-side links for the +-150 deg elbows; that
    offset is left out of the preliminary design).
  - Wrist point = origin of the fixed link `wrist` (the operational point), at x = l4 in link4.

  MASSES (aluminium tubes, density 2700 kg/m^3, plus end fittings, plus the motors at the
  joints; each link's inertial element is the composite of these parts, about its COM, in link
  axes, computed with a short script by the parallel-axis theorem):
  - link1 (turret, turns about joint 1 only): 3.0 kg structure (solid cylinder r 0.12, h 0.25,
    below the shoulder, COM (0, 0, -0.125)) + 3.0 kg joint-2 motor and gearbox (cylinder
    r 0.05, length 0.15 along y, on the joint-2 axis beside the shoulder at y = -0.15).
    Only its inertia about the joint-1 axis enters the dynamics. Total 6.0 kg.
  - link2 (upper arm, 0.35 m): tube 80 x 3 mm (0.686 kg) + 0.2 kg fittings at each end + the
    joint-3 motor and gearbox at the elbow, coaxial with joint 3 (2.0 kg, cylinder r 0.045,
    length 0.12). Total 3.086 kg.
  - link3 (forearm, 0.30 m): tube 70 x 3 mm (0.512 kg) + 0.15 kg fittings at each end + the
    joint-4 motor and gearbox at its distal end, coaxial with joint 4 (1.2 kg, cylinder r 0.035,
    length 0.10). Total 2.012 kg.
  - link4 (0.215 m): tube 60 x 3 mm (0.312 kg) + 0.1 kg fittings at each end. Total 0.512 kg.
  - wrist: 1.25 kg at the wrist point = the mass the PUMA carries beyond its wrist point
    (its links 4 + 5 + 6: 0.82 + 0.34 + 0.09 kg, [AKB86]), so both arms position the same wrist;
    inertia of a 1.25 kg sphere of radius 0.05 m: 2/5 m r^2 = 1.25e-3 kg m^2.
  Motor 1 sits in the base and does not move.

  JOINT LIMITS (effort = peak torque, velocity = max joint speed, as in actuators.toml):
  - joint1 +-160 deg (= the PUMA's joint 1 range).
  - joint2 -225 .. +45 deg (= the PUMA's joint 2 range in robots/puma560, same axis sense:
    from 45 deg below horizontal forward, over the top, to 45 deg below horizontal backward).
  - joint3, joint4 +-150 deg (elbows; folding beyond that would need more than the assumed
    clearance).
  Peak torques joint1..3 = the PUMA's (97.6, 186.4, 89.4 N m), joint4 = 40 N m: same torque
  family for fairness (see actuators.toml).
-->
<robot name="artisan4">

  <link name="base_link"/>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <!-- +-160 deg; 97.6 N m, 1.92 rad/s (PUMA joint-1 actuator) -->
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="97.6" velocity="1.92"/>
  </joint>

  <!-- Turret: 3.0 kg structure + 3.0 kg joint-2 motor (see header). -->
  <link name="link1">
    <inertial>
      <origin xyz="0 -0.075 -0.0625" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.091112" ixy="0" ixz="0" iyy="0.053612" iyz="0.028125" izz="0.06285"/>
    </inertial>
  </link>

  <!-- Intersects joint 1 at right angles: same origin, horizontal axis. -->
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- -225 .. 45 deg; 186.4 N m, 1.51 rad/s (PUMA joint-2 actuator) -->
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="186.4" velocity="1.51"/>
  </joint>

  <!-- Upper arm, l2 = 0.35 m: tube 80x3 + fittings + joint-3 motor at the elbow. -->
  <link name="link2">
    <inertial>
      <origin xyz="0.28842 0 0" rpy="0 0 0"/>
      <mass value="3.0858"/>
      <inertia ixx="0.004431" ixy="0" ixz="0" iyy="0.043337" iyz="0" izz="0.044724"/>
    </inertial>
  </link>

  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- +-150 deg; 89.4 N m, 2.40 rad/s (PUMA joint-3 actuator) -->
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="89.4" velocity="2.40"/>
  </joint>

  <!-- Forearm, l3 = 0.30 m: tube 70x3 + fittings + joint-4 motor at its end. -->
  <link name="link3">
    <inertial>
      <origin xyz="0.23949 0 0" rpy="0 0 0"/>
      <mass value="2.0115"/>
      <inertia ixx="0.001943" ixy="0" ixz="0" iyy="0.022501" iyz="0" izz="0.023134"/>
    </inertial>
  </link>

  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.30 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- +-150 deg; 40 N m, 3.25 rad/s (PUMA wrist motor, 125:1, see actuators.toml) -->
    <limit lower="-2.6179938779914944" upper="2.6179938779914944" effort="40" velocity="3.25"/>
  </joint>

  <!-- Last link, l4 = 0.215 m: tube 60x3 + fittings. -->
  <link name="link4">
    <inertial>
      <origin xyz="0.1075 0 0" rpy="0 0 0"/>
      <mass value="0.5119"/>
      <inertia ixx="0.000254" ixy="0" ixz="0" iyy="0.00364" iyz="0" izz="0.00364"/>
    </inertial>
  </link>

  <!-- Wrist point = operational point, at the end of link4. -->
  <joint name="wrist_joint" type="fixed">
    <parent link="link4"/>
    <child link="wrist"/>
    <origin xyz="0.215 0 0" rpy="0 0 0"/>
  </joint>

  <!-- The wrist the arm carries: 1.25 kg = the PUMA's links 4-6 (see header). -->
  <link name="wrist">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.25"/>
      <inertia ixx="0.00125" ixy="0" ixz="0" iyy="0.00125" iyz="0" izz="0.00125"/>
    </inertial>
  </link>

</robot>
