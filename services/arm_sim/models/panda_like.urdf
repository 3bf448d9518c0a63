<?xml version="1.0"?>
<!-- Panda-like 7-DOF arm with a parallel-jaw hand and a wrist camera, primitive geometry only.
     Kinematics follow franka_description (panda_arm.xacro); masses follow the identified values of
     Gaz et al.; inertias are those of the collision primitives (solid, uniform), which is enough for
     a position-controlled arm. Gripper frame convention: approach axis z, closing axis x.
     The world frame of the scene has the table top at z = 0 and the robot base at the origin. -->
<robot name="panda_like">
  <material name="arm"><color rgba="0.92 0.92 0.92 1"/></material>
  <material name="joint"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="hand"><color rgba="0.3 0.3 0.33 1"/></material>
  <material name="finger"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="camera"><color rgba="0.1 0.1 0.4 1"/></material>
  <link name="panda_link0">
    <inertial><origin xyz="0 0 0.07" rpy="0 0 0"/><mass value="2.8"/>
      <inertia ixx="0.00905333" ixy="0" ixz="0" iyy="0.00905333" iyz="0" izz="0.00896"/></inertial>
    <visual><origin xyz="0 0 0.07" rpy="0 0 0"/><geometry><cylinder radius="0.08" length="0.14"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="0 0 0.07" rpy="0 0 0"/><geometry><cylinder radius="0.08" length="0.14"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <inertial><origin xyz="0 0 -0.1" rpy="0 0 0"/><mass value="4.97"/>
      <inertia ixx="0.0218162" ixy="0" ixz="0" iyy="0.0218162" iyz="0" izz="0.0104991"/></inertial>
    <visual><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.19"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><cylinder radius="0.065" length="0.19"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry></collision>
  </link>
  <link name="panda_link2">
    <inertial><origin xyz="0 -0.16 0" rpy="0 0 0"/><mass value="0.646"/>
      <inertia ixx="0.00318693" ixy="0" ixz="0" iyy="0.0011628" iyz="0" izz="0.00318693"/></inertial>
    <visual><origin xyz="0 -0.16 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.06" length="0.22"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="0 -0.16 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.06" length="0.22"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.065"/></geometry></collision>
  </link>
  <link name="panda_link3">
    <inertial><origin xyz="0.04 0 -0.05" rpy="0 0 0"/><mass value="3.228"/>
      <inertia ixx="0.0067788" ixy="0" ixz="0" iyy="0.0067788" iyz="0" izz="0.0058104"/></inertial>
    <visual><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
    <visual><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="0.0825 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link4">
    <inertial><origin xyz="-0.04 0.12 0" rpy="0 0 0"/><mass value="3.587"/>
      <inertia ixx="0.0199303" ixy="0" ixz="0" iyy="0.00542534" iyz="0" izz="0.0199303"/></inertial>
    <visual><origin xyz="-0.0825 0.19 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.055" length="0.24"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="-0.0825 0.19 0" rpy="1.57079632679 0 0"/><geometry><cylinder radius="0.055" length="0.24"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link5">
    <inertial><origin xyz="0 0.04 -0.1" rpy="0 0 0"/><mass value="1.226"/>
      <inertia ixx="0.00262313" ixy="0" ixz="0" iyy="0.00262313" iyz="0" izz="0.00124132"/></inertial>
    <visual><origin xyz="0 0.03 -0.12" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.14"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="0 0.03 -0.12" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.14"/></geometry></collision>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.06"/></geometry></collision>
  </link>
  <link name="panda_link6">
    <inertial><origin xyz="0.04 0 0" rpy="0 0 0"/><mass value="1.666"/>
      <inertia ixx="0.00242958" ixy="0" ixz="0" iyy="0.00242958" iyz="0" izz="0.0020825"/></inertial>
    <visual><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="0 0 -0.01" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision>
    <visual><origin xyz="0.088 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry><material name="joint"/></visual>
    <collision><origin xyz="0.088 0 0" rpy="0 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="panda_link7">
    <inertial><origin xyz="0 0 0.06" rpy="0 0 0"/><mass value="0.735"/>
      <inertia ixx="0.000984594" ixy="0" ixz="0" iyy="0.000984594" iyz="0" izz="0.000744187"/></inertial>
    <visual><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry><material name="arm"/></visual>
    <collision><origin xyz="0 0 0.06" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.08"/></geometry></collision>
  </link>
  <link name="panda_link8">
  </link>
  <link name="panda_hand">
    <inertial><origin xyz="0 0 0.03" rpy="0 0 0"/><mass value="0.73"/>
      <inertia ixx="0.000423643" ixy="0" ixz="0" iyy="0.00263798" iyz="0" izz="0.00265233"/></inertial>
    <visual><origin xyz="0 0 0.0324" rpy="0 0 0"/><geometry><box size="0.2 0.06 0.052"/></geometry><material name="hand"/></visual>
    <collision><origin xyz="0 0 0.0324" rpy="0 0 0"/><geometry><box size="0.2 0.06 0.052"/></geometry></collision>
    <visual><origin xyz="0 0.0475 0.03" rpy="0 0 0"/><geometry><box size="0.03 0.035 0.006"/></geometry><material name="hand"/></visual>
    <collision><origin xyz="0 0.0475 0.03" rpy="0 0 0"/><geometry><box size="0.03 0.035 0.006"/></geometry></collision>
  </link>
  <link name="panda_leftfinger">
    <inertial><origin xyz="0.006 0 0.027" rpy="0 0 0"/><mass value="0.015"/>
      <inertia ixx="4.145e-06" ixy="0" ixz="0" iyy="3.825e-06" iyz="0" izz="6.8e-07"/></inertial>
    <visual><origin xyz="0.006 0 0.027" rpy="0 0 0"/><geometry><box size="0.012 0.02 0.054"/></geometry><material name="finger"/></visual>
    <collision><origin xyz="0.006 0 0.027" rpy="0 0 0"/><geometry><box size="0.012 0.02 0.054"/></geometry></collision>
  </link>
  <link name="panda_rightfinger">
    <inertial><origin xyz="-0.006 0 0.027" rpy="0 0 0"/><mass value="0.015"/>
      <inertia ixx="4.145e-06" ixy="0" ixz="0" iyy="3.825e-06" iyz="0" izz="6.8e-07"/></inertial>
    <visual><origin xyz="-0.006 0 0.027" rpy="0 0 0"/><geometry><box size="0.012 0.02 0.054"/></geometry><material name="finger"/></visual>
    <collision><origin xyz="-0.006 0 0.027" rpy="0 0 0"/><geometry><box size="0.012 0.02 0.054"/></geometry></collision>
  </link>
  <link name="panda_tcp">
  </link>
  <link name="camera_link">
    <inertial><origin xyz="0 0 -0.01" rpy="0 0 0"/><mass value="0.05"/>
      <inertia ixx="5.20833e-06" ixy="0" ixz="0" iyy="3.63542e-05" iyz="0" izz="3.63542e-05"/></inertial>
    <visual><origin xyz="0 0 -0.0125" rpy="0 0 0"/><geometry><box size="0.09 0.025 0.025"/></geometry><material name="camera"/></visual>
    <collision><origin xyz="0 0 -0.0125" rpy="0 0 0"/><geometry><box size="0.09 0.025 0.025"/></geometry></collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/><child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <!-- The hand is turned -45 deg about the flange z axis as on the Panda. -->
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/><child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.785398163397"/>
  </joint>
  <!-- Finger joints: 0 = closed (inner faces meet on the hand z axis), 0.04 = fully open;
       the opening width is the sum of the two joint values. -->
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/><child link="panda_leftfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0.0" upper="0.04" effort="100" velocity="0.2"/>
    <dynamics damping="5" friction="0"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/><child link="panda_rightfinger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0.0" upper="0.04" effort="100" velocity="0.2"/>
    <dynamics damping="5" friction="0"/>
  </joint>
  <joint name="panda_tcp_joint" type="fixed">
    <parent link="panda_hand"/><child link="panda_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <!-- Wrist camera: optical frame (x right, y down, z forward) parallel to the hand, on the +y side
       of the palm, looking along the approach axis. -->
  <joint name="camera_joint" type="fixed">
    <parent link="panda_hand"/><child link="camera_link"/>
    <origin xyz="0 0.0475 0.058" rpy="0 0 0"/>
  </joint>
</robot>
