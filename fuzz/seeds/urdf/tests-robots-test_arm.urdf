<?xml version="1.0"?>
<!-- A test arm for tests/robot_urdf.rs: a massless root, revolute, continuous, prismatic and fixed joints, origins
     with rotations, inertials off the link origins with rotated axes and products of inertia, and damping. -->
<robot name="test_arm">
  <link name="base"/>
  <joint name="yaw" type="revolute">
    <parent link="base"/>
    <child link="upper"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="87" velocity="2.1"/>
    <dynamics damping="0.1"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0.1 0.2 0.3"/>
      <mass value="2.0"/>
      <inertia ixx="0.03" ixy="0.001" ixz="0.002" iyy="0.04" iyz="0.003" izz="0.02"/>
    </inertial>
  </link>
  <joint name="pitch" type="continuous">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0 0.05 0.2" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.05"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.2 0 0.01" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="fore"/>
    <child link="rod"/>
    <origin xyz="0.4 0 0" rpy="0 0.3 0"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="0" upper="0.3" effort="100" velocity="0.5"/>
  </joint>
  <link name="rod">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="rod"/>
    <child link="tool"/>
    <origin xyz="0.1 0 0" rpy="0 0 0.5"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0.00001" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
</robot>
