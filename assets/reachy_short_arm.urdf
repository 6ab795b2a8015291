<?xml version="1.0"?>
<!-- The Reachy-like upper body of reachy_arm.urdf with a shorter right arm, for robots of
     other proportions in one population: the upper arm 0.19 m instead of 0.28 m and the
     forearm 0.16 m instead of 0.25 m, their collision cylinders and inertias to match (same
     masses). Everything else, joints and limits included, is as in reachy_arm.urdf. -->
<robot name="reachy_like_short_arm">
  <link name="pedestal"/>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <mass value="0.527"/>
      <inertia ixx="0.00625373" ixy="0" ixz="0" iyy="0.00502846" iyz="0" izz="0.00228806"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.1" rpy="0 0 0"/>
      <geometry><box size="0.11 0.2 0.32"/></geometry>
    </collision>
  </link>
  <joint name="pedestal_to_torso" type="fixed">
    <parent link="pedestal"/>
    <child link="torso"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
  </joint>
  <link name="r_shoulder">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.053"/>
      <inertia ixx="1.89917e-05" ixy="0" ixz="0" iyy="1.89917e-05" iyz="0" izz="2.385e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="r_shoulder"/>
    <origin xyz="0 -0.19 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.618" upper="1.57" effort="10" velocity="5"/>
  </joint>
  <link name="r_shoulder_x">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.158"/>
      <inertia ixx="6.84667e-05" ixy="0" ixz="0" iyy="6.84667e-05" iyz="0" izz="7.11e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="r_shoulder_roll" type="revolute">
    <parent link="r_shoulder"/>
    <child link="r_shoulder_x"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="0.174" effort="10" velocity="5"/>
  </joint>
  <link name="r_upper_arm">
    <inertial>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <mass value="0.43"/>
      <inertia ixx="0.00142527" ixy="0" ixz="0" iyy="0.00142527" iyz="0" izz="0.000263375"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.19"/></geometry>
    </collision>
  </link>
  <joint name="r_arm_yaw" type="revolute">
    <parent link="r_shoulder_x"/>
    <child link="r_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57" upper="1.57" effort="10" velocity="5"/>
  </joint>
  <link name="r_forearm">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.162"/>
      <inertia ixx="7.02e-05" ixy="0" ixz="0" iyy="7.02e-05" iyz="0" izz="7.29e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="r_elbow_pitch" type="revolute">
    <parent link="r_upper_arm"/>
    <child link="r_forearm"/>
    <origin xyz="0 0 -0.19" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.182" upper="0" effort="10" velocity="5"/>
  </joint>
  <link name="r_wrist">
    <inertial>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <mass value="0.197"/>
      <inertia ixx="0.000464592" ixy="0" ixz="0" iyy="0.000464592" iyz="0" izz="8.865e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.16"/></geometry>
    </collision>
  </link>
  <joint name="r_forearm_yaw" type="revolute">
    <parent link="r_forearm"/>
    <child link="r_wrist"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.745" upper="1.745" effort="10" velocity="5"/>
  </joint>
  <link name="r_wrist2hand">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1.75e-06" ixy="0" ixz="0" iyy="1.75e-06" iyz="0" izz="2e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_pitch" type="revolute">
    <parent link="r_wrist"/>
    <child link="r_wrist2hand"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.785" upper="0.785" effort="10" velocity="5"/>
  </joint>
  <link name="r_gripper_thumb">
    <inertial>
      <origin xyz="0 0 -0.0425" rpy="0 0 0"/>
      <mass value="0.173"/>
      <inertia ixx="0.000117135" ixy="0" ixz="0" iyy="0.000117135" iyz="0" izz="2.595e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.0425" rpy="0 0 0"/>
      <geometry><box size="0.03 0.03 0.085"/></geometry>
    </collision>
  </link>
  <joint name="r_wrist_roll" type="revolute">
    <parent link="r_wrist2hand"/>
    <child link="r_gripper_thumb"/>
    <origin xyz="0 0 -0.0325" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.785" upper="0.785" effort="10" velocity="5"/>
  </joint>
  <link name="r_gripper_finger">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.035"/>
      <inertia ixx="1.11563e-05" ixy="0" ixz="0" iyy="1.11563e-05" iyz="0" izz="1.3125e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.015 0.015 0.06"/></geometry>
    </collision>
  </link>
  <joint name="r_gripper" type="revolute">
    <parent link="r_gripper_thumb"/>
    <child link="r_gripper_finger"/>
    <origin xyz="0 -0.037 -0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.2" upper="0.35" effort="10" velocity="5"/>
  </joint>
  <link name="right_tip"/>
  <joint name="r_tip" type="fixed">
    <parent link="r_gripper_thumb"/>
    <child link="right_tip"/>
    <origin xyz="0 -0.012 -0.085" rpy="0 0 0"/>
  </joint>
  <link name="neck_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.66667e-06" ixy="0" ixz="0" iyy="2.66667e-06" iyz="0" izz="4e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="neck_roll" type="revolute">
    <parent link="torso"/>
    <child link="neck_roll_link"/>
    <origin xyz="0.015 0 0.095" rpy="0 0.174 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.8" upper="0.8" effort="10" velocity="5"/>
  </joint>
  <link name="neck_pitch_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2.66667e-06" ixy="0" ixz="0" iyy="2.66667e-06" iyz="0" izz="4e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="neck_pitch" type="revolute">
    <parent link="neck_roll_link"/>
    <child link="neck_pitch_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="1.13" effort="10" velocity="5"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="-0.009 -0.002 0.059" rpy="1.5708 0 0"/>
      <mass value="0.237"/>
      <inertia ixx="0.000657675" ixy="0" ixz="0" iyy="0.000657675" iyz="0" izz="0.0004266"/>
    </inertial>
    <collision>
      <origin xyz="-0.009 -0.002 0.059" rpy="1.5708 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="neck_yaw" type="revolute">
    <parent link="neck_pitch_link"/>
    <child link="head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.79" upper="2.79" effort="10" velocity="5"/>
  </joint>
  <link name="left_camera"/>
  <joint name="left_camera_fixed" type="fixed">
    <parent link="head"/>
    <child link="left_camera"/>
    <origin xyz="0.0033 0.03625 0.061" rpy="0 0 0"/>
  </joint>
  <link name="right_camera"/>
  <joint name="right_camera_fixed" type="fixed">
    <parent link="head"/>
    <child link="right_camera"/>
    <origin xyz="0.0033 -0.03625 0.061" rpy="0 0 0"/>
  </joint>
  <link name="l_antenna">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="5.35417e-06" ixy="0" ixz="0" iyy="5.35417e-06" iyz="0" izz="4.16667e-08"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.005 0.005 0.08"/></geometry>
    </collision>
  </link>
  <joint name="l_antenna_joint" type="revolute">
    <parent link="head"/>
    <child link="l_antenna"/>
    <origin xyz="-0.052 0.057 0.086" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="10" velocity="5"/>
  </joint>
  <link name="r_antenna">
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="5.35417e-06" ixy="0" ixz="0" iyy="5.35417e-06" iyz="0" izz="4.16667e-08"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.005 0.005 0.08"/></geometry>
    </collision>
  </link>
  <joint name="r_antenna_joint" type="revolute">
    <parent link="head"/>
    <child link="r_antenna"/>
    <origin xyz="-0.052 -0.057 0.086" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.618" upper="2.618" effort="10" velocity="5"/>
  </joint>
</robot>
