<?xml version="1.0"?>
<!-- Universal Robots UR5e typed from UR's published joint origins (Universal_Robots_ROS2_Description, base_link_inertia to wrist_3_link; wrist_3_tip is wrist_3_link's frame, which is DH frame 6 and not UR's rotated flange frame). -->
<robot name="ur5e">
  <link name="base_link_inertia"/>
  <link name="link1"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link_inertia"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1625" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="link2"/>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="link3"/>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="link4"/>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.3922 0 0.1333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="link5"/>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 -0.0997 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="link6"/>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0.0996 0" rpy="1.5707963267948966 3.141592653589793 3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="0" velocity="3.141592653589793"/>
  </joint>
  <link name="wrist_3_tip"/>
  <joint name="wrist_3_tip_joint" type="fixed">
    <parent link="link6"/>
    <child link="wrist_3_tip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
