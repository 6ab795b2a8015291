<?xml version="1.0"?>
<!-- A Reachy-like upper body for motorlex, written from the published figures of Reachy
     (2021): torso, 7-DoF right arm with gripper and tip, head with two cameras and two
     antennas. Frames: x forward, y left, z up; the torso origin is 1.0 m above the floor; at
     zero joint angles the arm hangs straight down. Collision shapes are boxes and cylinders;
     inertias are those of these solids with the published masses. -->
<robot name="reachy_like">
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
