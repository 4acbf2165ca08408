<?xml version="1.0"?>
<!-- Mitsubishi PA10-7C typed from the data sheet's dimensions (shoulder 317 mm, upper arm 450 mm, forearm 480 mm, wrist to flange 70 mm) with the paper's 0.20 m tool; straight up at zero, axes z, y, z, y, z, y, z. -->
<robot name="pa10">
  <link name="base_link"/>
  <link name="link1"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0892327760299634" upper="3.0892327760299634" effort="0" velocity="1.0"/>
  </joint>
  <link name="link2"/>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.317" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6406094968746698" upper="1.6406094968746698" effort="0" velocity="1.0"/>
  </joint>
  <link name="link3"/>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.036872898470133" upper="3.036872898470133" effort="0" velocity="2.0"/>
  </joint>
  <link name="link4"/>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.45" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3911010752322315" upper="2.3911010752322315" effort="0" velocity="2.0"/>
  </joint>
  <link name="link5"/>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.4505895925855405" upper="4.4505895925855405" effort="0" velocity="6.283185307179586"/>
  </joint>
  <link name="link6"/>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.48" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.8797932657906435" upper="2.8797932657906435" effort="0" velocity="6.283185307179586"/>
  </joint>
  <link name="link7"/>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.4505895925855405" upper="4.4505895925855405" effort="0" velocity="6.283185307179586"/>
  </joint>
  <link name="tool0"/>
  <joint name="tool0_joint" type="fixed">
    <parent link="link7"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.27" rpy="0 0 0"/>
  </joint>
</robot>
