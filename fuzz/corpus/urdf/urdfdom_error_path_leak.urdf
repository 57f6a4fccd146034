<?xml version="1.0"?>
<!-- Written by tools/gen_pr2_urdf.py from the published pr2_description figures; do not edit by hand. -->
<!-- Units: metres, radians, kg; effort N*m (revolute) or N (prismatic). Velocities include the 0.6 scale. -->
<robot name="pr2">
  <material name="white"><color rgba="0.9 0.9 0.9 1"/></material>
  <material name="grey"><color rgba="0.45 0.45 0.5 1"/></material>
  <material name="dark"><color rgba="0.15 0.15 0.17 1"/></material>
  <material name="base"><color rgba="0.25 0.25 0.3 1"/></material>
  <material name="kinect"><color rgba="0.05 0.05 0.05 1"/></material>
  <link name="base_footprint">
  </link>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.051" rpy="0 0 0"/>
  </joint>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="116"/>
      <inertia ixx="4.73763" ixy="0" ixz="0" iyy="4.73763" iyz="0" izz="8.16833"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.26"/></geometry>
      <material name="base"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><box size="0.65 0.65 0.26"/></geometry>
    </collision>
  </link>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="-0.05 0 0.739675" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.33" effort="10000" velocity="0.013"/>
    <dynamics damping="10" friction="0"/>
  </joint>
  <link name="torso_lift_link">
    <inertial>
      <origin xyz="-0.08 0 -0.06" rpy="0 0 0"/>
      <mass value="36.2"/>
      <inertia ixx="2.86825" ixy="0" ixz="0" iyy="2.72707" iyz="0" izz="0.9231"/>
    </inertial>
    <visual>
      <origin xyz="-0.08 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.36 0.42 0.88"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="-0.08 0 -0.06" rpy="0 0 0"/>
      <geometry><box size="0.36 0.42 0.88"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
 `  <child link="r_shoulder_pan_link"/>
    <origin xyz="0 -0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2854" upper="0.7146" effort="30" velocity="2.088"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_shoulder_pan_link">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="25.8"/>
      <inertia ixx="0.245745" ixy="0" ixz="0" iyy="0.245745" iyz="0" izz="0.10449"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.3"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_lift_joint" type="revolute">
    <parent link="r_shoulder_pan_link"/>
    <child link="r_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_shoulder_lift_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.75"/>
      <inertia ixx="0.00539" ixy="0" ixz="0" iyy="0.00539" iyz="0" izz="0.00539"/>
    </inertial>
    <visual>
      <origin xyz="0 0 (" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="r_upper_arm_roll_joint" type="revolute">
    <parent link="r_shoulder_lift_link"/>
    <child link="r_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.9" upper="0.8" effort="30" velocity="3.27"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_upper_arm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </visual>
  </link>
  <joint name="r_upper_arm_joint" type="fixed">
    <parent link="r_upper_arm_roll_link"/>
    <child link="r_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_upper_arm_link">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 1.570796327 0"/>
      <mass value="6"/>
      <inertia ixx="0.0504" ixy="0" ixz="0" iyy="0.0504" iyz="0" izz="0.0108"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.06" length="0.3"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.06" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow_flex_joint" type="revolute">
    <parent link="r_upper_arm_link"/>
    <child link="r_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0" effort="30" velocity="3.3"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_elbow_flex_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.002299" ixy="0" ixz="0" iyy="0.002299" iyz="0" izz="0.002299"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <joint name="r_forearm_roll_joint" type="continuous">
    <parent link="r_elbow_flex_link"/>
    <child link="r_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </visual>
  </link>
  <joint name="r_forearm_joint" type="fixed">
    <parent link="r_forearm_roll_link"/>
    <child link="r_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_forearm_link">
    <inertial>
      <origin xyz="0.16 0 0" rpy="0 1.570796327 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.0121117" ixy="0" ixz="0" iyy="0.0121117" iyz="0" izz="0.00325"/>
    </inertial>
    <visual>
      <origin xyz="0.16 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
      <material name="wh+te"/>
    </visual>
    <collision>
      <origin xyz="0.16 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_flex_joint" type="revolute">
    <parent link="r_forearm_link"/>
    <child link="r_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0" effort="10" velocity="3.078"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_wrist_flex_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.61"/>
      <inertia ixx="0.0003904" ixy="0" ixz="0" iyy="0.0003904" iyz="0" izz="0.0003904"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_roll_joint" type="continuous">
    <parent link="r_wrist_flex_link"/>
    <child link="r_wrist_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </visual>
  </link>
  <joint name="r_gripper_palm_joint" type="fixed">
    <parent link="r_wrist_roll_link"/>
    <child link="r_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_palm_link">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.58"/>
      <inertia ixx="0.000430167" ixy="0" ixz="0" iyy="0.000604167" iyz="0" izz="0.000792667"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.05"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_tool_joint" type="fixed">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
  <link name="r_gripper_tool_frame">
  </link>
  <joint name="r_gripper_l_finger_joint" type="prismatic">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_l_finger_link"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" effort="1000" velocity="0.1"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_gripper_l_finger_link">
    <inertial>
      <origin xyz="0 0.005 0" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.000182" iyz="0" izz="0.00017675"/>
    </inertial>
    <visual>
      <origin xyz="0 0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper_r_finger_joint" type="prismatic">
    <parent link="r_gripper_palm_link"/>
    <child link="r_gripper_r_finger_link"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" effort="1000" velocity="0.1"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="r_gripper_r_finger_link">
    <inertial>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.000182" iyz="0" izz="0.00017675"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="l_shoulder_pan_link"/>
    <origin xyz="0 0.188 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7146" upper="2.2854" effort="30" velocity="2.088"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_shoulder_pan_link">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="25.8"/>
      <inertia ixx="0.245745" ixy="0" ixz="0" iyy="0.245745" iyz="0" izz="0.10449"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.3"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="l_shoulder_lift_joint" type="revolute">
    <parent link="l_shoulder_pan_link"/>
    <child link="l_shoulder_lift_link"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5236" upper="1.3963" effort="30" velocity="2.082"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_shoulder_lift_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="2.75"/>
      <inertia ixx="0.00539" ixy="0" ixz="0" iyy="0.00539" iyz="0" izz="0.00539"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><spheÿe radius="0.07"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="l_upper_arm_roll_joint" type="revolute">
    <parent link="l_shoulder_lift_link"/>
    <child link="l_upper_arm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="3.9" effort="30" velocity="3.27"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_upper_arm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </visual>
  </link>
  <joint name="l_upper_arm_joint" type="fixed">
    <parent link="l_upper_arm_roll_link"/>
    <child link="l_upper_arm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_upper_arm_link">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 1.570796327 0"/>
      <mass value="6"/>
      <inertia ixx="0.0504" ixy="0" ixz="0" iyy="0.0504" iyz="0" izz="0.0108"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.06" length="0.3"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.2 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.06" length="0.3"/></geometry>
    </collision>
  </link>
  <joint name="l_elbow_flex_joint" type="revolute">
    <parent link="l_upper_arm_link"/>
    <child link="l_elbow_flex_link"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3213" upper="0" effort="30" velocity="3.3"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_elbow_flex_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.9"/>
      <inertia ixx="0.002299" ixy="0" ixz="0" iyy="0.002299" iyz="0" izz="0.002299"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <joint name="l_forearm_roll_joint" type="continuous">
    <parent link="l_elbow_flex_link"/>
    <child link="l_forearm_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.6"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </visual>
  </link>
  <joint name="l_forearm_joint" type="fixed">
    <parent link="l_forearm_roll_link"/>
    <child link="l_forearm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_forearm_link">
  ` <inertial>
      <origin xyz="0.16 0 0" rpy="0 1.570796327 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.0121117" ixy="0" ixz="0" iyy="0.0121117" iyz="0" izz="0.00325"/>
    </inertial>
    <visual>
      <origin xyz="0.16 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0.16 0 0" rpy="0 1.570796327 0"/>
      <geometry><cylinder radius="0.05" length="0.22"/></geometry>
    </collision>
  </link>
  <joint name="l_wrist_flex_joint" type="revolute">
    <parent link="l_forearm_link"/>
    <child link="l_wrist_flex_link"/>
    <origin xyz="0.321 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.18" upper="0" effort="10" velocity="3.078"/>
    adynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_wrist_flex_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.61"/>
      <inertia ixx="0.0003904" ixy="0" ixz="0" iyy="0.0003904" iyz="0" izz="0.0003904"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <joint name="l_wrist_roll_joint" type="continuous">
    <parent link="l_wrist_flex_link"/>
    <child link="l_wrist_flex_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="10" velocity="3.6"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </visual>
  </link>
  <joint name="l_gripper_palm_joint" type="fixed">
    <parent link="l_wrist_roll_link"/>
    <child link="l_gripper_palm_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_palm_link">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.58"/>
      <inertia ixx="0.000430167" ixy="0" ixz="0" iyy="0.000604167" iyz="0" izz="0.000792667"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.08 0.05"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 0 0"   
/>   <geometry><box size="0.1 0.08 0.05"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_tool_joint" type="fixed">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_tool_frame"/>
    <origin xyz="0.18 0 0" rpy="0 0 0"/>
  </joint>
  <link name="l_gripper_tool_frame">
  </link>
  <joint name="l_gripper_l_finger_joint" type="prismatic">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_l_finger_link"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.045" effort="1000" velocity="0.1"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_gripper_l_finger_link">
    <inertial>
      <origin xyz="0 0.005 0" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.000182" iyz="0" izz="0.00017675"/>
    </inertial>
    <visual>
      <origin xyz="0 0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
    </collision>
  </link>
  <joint name="l_gripper_r_finger_joint" type="prismatic">
    <parent link="l_gripper_palm_link"/>
    <child link="l_gripper_r_finger_link"/>
    <origin xyz="0.14 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.045" effort="1000" velocity="0.1"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="l_gripper_r_finger_link">
    <inertial>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <mass value="0.21"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.000182" iyz="0" izz="0.00017675"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.01 0.02"/></geometry>
    </collision>
  </link>
  <joint name="head_pan_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="head_pan_link"/>
    <origin xyz="-0.01707 0 0.38145" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.007" upper="3.007" effort="2.645" velocity="6"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="head_pan_link">
    <inertial>
      <origin xyz="0 0 0.0685" rpy="0 0 0"/>
      <mass value="6.3"/>
      <inertia ixx="0.0350332" ixy="0" ixz="0" iyy="0.0284093" iyz="0" izz="0.0437351"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0685" rpy="0 0 0"/>
      <geometry><box size="0.188 0.219 0.137"/></geometry>
      <material name="grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.0685" rpy="0 0 0"/>
      <geometry><box size="0.188 0.219 0.137"/></geometry>
    </collision>
  </link>
  <joint name="head_tilt_joint" type="revolute">
    <parent link="head_pan_link"/>
    <child link="head_tilt_link"/>
    <origin xyz="0.068 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.471238" upper="1.39626" effort="18" velocity="5"/>
    <dynamics damping="0.5" friction="0"/>
  </joint>
  <link name="head_tilt_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.0362888" ixy="0" ixz="0" iyy="0.0138214" iyz="0" izz="0.0255394"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.064 0.253 0.181"/></geometry>
      <material name="white"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.064 0.253 0.181"/></geometry>
    </collision>
  </link>
  <joint name="head_plate_frame_joint" type="fixed">
    <parent link="head_tilt_link"/>
    <child link="head_plate_frame"/>
    <origin xyz="0.0232 0 0.0645" rpy="0 0 0"/>
  </joint>
  <link name="head_plate_frame">
  </link>
  <joint name="head_mount_joint" type="fixed">
    <parent link="head_plate_frame"/>
    <child link="head_mount_link"/>
    <origin xyz="-0.138 0 0.091" rpy="0 0 0"/>
  </joint>
  <link name="head_mount_link">
  </link>
  <joint name="head_mount_kinect_ir_joint" type="fixed">
    <parent link="head_mount_link"/>
    <child link="head_mount_kinect_ir_link"/>
    <origin xyz="-0.032267 0.0125 0.136453" rpy="0 0 0"/>
  </joint>
  <link name="head_mount_kinect_ir_link">
    <inertial>
      <origin xyz="-0.04 -0.015 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.00133333" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.00136667"/>
    </inertial>
    <visual>
      <origin xyz="-0.04 -0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.06 0.28 0.04"/></geometry>
      <material name="kinect"/>
    </visual>
  </link>
  <joint name="head_mount_kinect_ir_optical_frame_joint" type="fixed">
    <parent link="head_mount_kinect_ir_link"/>
    <child link="head_mount_kinect_ir_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 -1.570796327"/>
  </joint>
  <link name="head_mount_kinect_ir_optical_frame">
  </link>
  <joint name="head_mount_kinect_rgb_joint" type="fixed">
    <parent link="head_mount_kinect_ir_link"/>
    <child link="head_mount_kinect_rgb_link"/>
    <origin xyz="0 -0.03 0" rpy="0 0 0"/>
  </joint>
  <link name="head_mount_kinect_rgb_link">
  </link>
  <joint name="head_mount_kinect_rgb_optical_frame_joint" type="fixed">
    <parent link="head_mount_kinect_rgb_link"/>
    <child link="head_mount_kinect_rgb_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.570796327 0 -1.570796327"/>
  </joint>
  <link name="head_mount_kinect_rgb_optical_frame">
  </link>
</robot>
