<?xml version="1.0"?>
<!--
  Branched test robot (parser test; numbers are arbitrary choices, no published source).
  Tree:
    world (dummy, no inertial)
      world_joint (fixed) -> base_link
        joint1 (revolute, z)  -> l1
          joint2 (revolute, y) -> l2
            sensor_joint (fixed) -> sensor_link          (mass on l2, off the chain)
            joint3 (revolute, y) -> l3
              palm_joint (fixed) -> palm
                finger_left_joint  (prismatic, +y) -> finger_left
                finger_right_joint (prismatic, -y) -> finger_right
                tool_joint (fixed) -> tool0              (no <inertial>)
  Active chain for tip l3 or tip tool0: joint1, joint2, joint3 (3 joints). The finger joints are
  on a branch off the base-to-tip path: they are held at q = 0 and their links merge into the
  body of l3 (SPEC 1), as do sensor_link (into l2) and palm (into l3).
  Contains on purpose: a world dummy link, fixed joints, a branch with two prismatic joints,
  <transmission>, <gazebo>, package:// meshes in <visual>/<collision>, <material>, links without
  <inertial> (world, tool0), a <dynamics> tag and <safety_controller>.

  TOTAL MASS of all links = 10.4 kg:
    world 0 (no inertial) + base_link 5.0 + l1 2.0 + l2 1.5 + sensor_link 0.3 + l3 1.0
    + palm 0.4 + finger_left 0.1 + finger_right 0.1 + tool0 0 (no inertial) = 10.4 kg
  Mass moved by joint1 = 5.4 kg, by joint2 = 3.4 kg, by joint3 = 1.6 kg.
  (A(q), g(q) at reference configurations, computed with an independent Python script from this
  file, gravity 9.81 along -z, fingers at 0, no rotor inertia: see the end of this file.)
-->
<robot name="branched">

  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>
  <material name="orange"><color rgba="1.0 0.5 0.0 1"/></material>

  <link name="world"/>

  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://branched_description/meshes/base_link.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.1"/></geometry>
    </collision>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="60" velocity="2.0"/>
    <dynamics damping="0.1" friction="0.0"/>
    <safety_controller soft_lower_limit="-2.8" soft_upper_limit="2.8" k_position="100" k_velocity="10"/>
  </joint>

  <link name="l1">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.004"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://branched_description/meshes/l1.dae"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <geometry><mesh filename="package://branched_description/meshes/l1_collision.stl"/></geometry>
    </collision>
  </link>

  <joint name="joint2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="40" velocity="2.0"/>
  </joint>

  <link name="l2">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="package://branched_description/meshes/l2.stl"/></geometry>
      <material name="orange"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="package://branched_description/meshes/l2.stl"/></geometry>
    </collision>
  </link>

  <!-- A sensor (e.g. a camera) bolted on l2: its mass counts in l2's body. -->
  <joint name="sensor_joint" type="fixed">
    <parent link="l2"/>
    <child link="sensor_link"/>
    <origin xyz="0.15 0 0.05" rpy="0 0 0"/>
  </joint>

  <link name="sensor_link">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="2.0e-4" ixy="0" ixz="0" iyy="2.0e-4" iyz="0" izz="3.0e-4"/>
    </inertial>
    <visual>
      <geometry><box size="0.04 0.08 0.03"/></geometry>
    </visual>
  </link>

  <joint name="joint3" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="20" velocity="3.0"/>
  </joint>

  <link name="l3">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="5.0e-4" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://branched_description/meshes/l3.stl"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://branched_description/meshes/l3.stl"/></geometry>
    </collision>
  </link>

  <joint name="palm_joint" type="fixed">
    <parent link="l3"/>
    <child link="palm"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>

  <link name="palm">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="3.0e-4" ixy="0" ixz="0" iyy="2.0e-4" iyz="0" izz="2.0e-4"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://branched_description/meshes/gripper_palm.stl"/></geometry>
    </visual>
  </link>

  <joint name="finger_left_joint" type="prismatic">
    <parent link="palm"/>
    <child link="finger_left"/>
    <origin xyz="0.05 0.02 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>

  <link name="finger_left">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.0e-5" ixy="0" ixz="0" iyy="2.0e-5" iyz="0" izz="2.0e-5"/>
    </inertial>
    <visual>
      <geometry><mesh filename="package://branched_description/meshes/finger.stl"/></geometry>
    </visual>
    <collision>
      <geometry><mesh filename="package://branched_description/meshes/finger.stl"/></geometry>
    </collision>
  </link>

  <joint name="finger_right_joint" type="prismatic">
    <parent link="palm"/>
    <child link="finger_right"/>
    <origin xyz="0.05 -0.02 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="0.1"/>
  </joint>

  <link name="finger_right">
    <inertial>
      <origin xyz="0.02 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1.0e-5" ixy="0" ixz="0" iyy="2.0e-5" iyz="0" izz="2.0e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
      <geometry><mesh filename="package://branched_description/meshes/finger.stl"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="3.141592653589793 0 0"/>
      <geometry><mesh filename="package://branched_description/meshes/finger.stl"/></geometry>
    </collision>
  </link>

  <joint name="tool_joint" type="fixed">
    <parent link="palm"/>
    <child link="tool0"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
  </joint>

  <!-- A frame with no <inertial>: massless. -->
  <link name="tool0"/>

  <transmission name="trans_joint1">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="joint1">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="motor1">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>50</mechanicalReduction>
    </actuator>
  </transmission>

  <gazebo>
    <plugin name="gazebo_ros_control" filename="libgazebo_ros_control.so">
      <robotNamespace>/branched</robotNamespace>
    </plugin>
  </gazebo>

  <gazebo reference="l2">
    <material>Gazebo/Orange</material>
    <mu1>0.2</mu1>
  </gazebo>

</robot>
<!--
  Reference values (independent Python composite-rigid-body computation from this file;
  active joints joint1..joint3, fingers at 0, gravity 9.81 along -z, no rotor inertia;
  g = torque that holds the arm still). Same for tip l3 and tip tool0.
  q = [0.0, 0.0, 0.0]
    A:  0.394260000   0.000000000   0.000000000
    A:  0.000000000   0.391160000   0.120780000
    A:  0.000000000   0.120780000   0.048180000
    g:  0.000000000  -9.731520000  -2.374020000
    tool0 origin:  0.600000000   0.000000000   0.300000000
  q = [0.3, -0.7, 0.9]
    A:  0.272642392   0.000000000   0.000000000
    A:  0.000000000   0.336217767   0.093308884
    A:  0.000000000   0.093308884   0.048180000
    g:  0.000000000  -7.840268091  -2.326697657
    tool0 origin:  0.500092504   0.154696740   0.433664507
-->
