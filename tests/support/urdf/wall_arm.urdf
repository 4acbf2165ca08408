<?xml version="1.0"?>
<!-- A made-up 6-joint arm mounted on a wall: its first axis is not the base's z axis (a base transform),
     a fixed joint sits inside the chain, axes run along -y, x and tilted directions, two consecutive axes are
     parallel and two intersect, and the tool is rotated. Nothing here is a DH table. -->
<robot name="wall arm">
  <link name="world"/>
  <link name="mount"/>
  <joint name="mount_joint" type="fixed">
    <parent link="world"/>
    <child link="mount"/>
    <origin xyz="0.5 -0.2 1.1" rpy="0.3 -1.2 0.4"/>
  </joint>
  <link name="l1"/>
  <joint name="shoulder_yaw" type="revolute">
    <parent link="mount"/>
    <child link="l1"/>
    <origin xyz="0.05 0.02 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.0" effort="0" velocity="1.2"/>
  </joint>
  <link name="l2"/>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.5" upper="1.5" effort="0" velocity="1.2"/>
  </joint>
  <link name="l3"/>
  <joint name="elbow" type="revolute">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="0.35 0.07 0.01" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.6" upper="0.1" effort="0" velocity="1.5"/>
  </joint>
  <link name="l3b"/>
  <joint name="forearm_fixed" type="fixed">
    <parent link="l3"/>
    <child link="l3b"/>
    <origin xyz="0.1 0 0" rpy="0.2 0.1 -0.3"/>
  </joint>
  <link name="l4"/>
  <joint name="wrist_roll" type="revolute">
    <parent link="l3b"/>
    <child link="l4"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="0" velocity="2"/>
  </joint>
  <link name="l5"/>
  <joint name="wrist_pitch" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="0.05 0 0" rpy="0 0 0"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-2" upper="2" effort="0" velocity="2"/>
  </joint>
  <link name="l6"/>
  <joint name="wrist_twist" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.08 0.01 0" rpy="0 0.5 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="0" velocity="2.5"/>
  </joint>
  <link name="gripper"/>
  <joint name="gripper_joint" type="fixed">
    <parent link="l6"/>
    <child link="gripper"/>
    <origin xyz="0.01 0.02 0.12" rpy="0.7 0 1.0"/>
  </joint>
</robot>
