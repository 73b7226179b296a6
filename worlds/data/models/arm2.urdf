<?xml version="1.0"?>
<!-- A planar two-joint arm lying 3 cm above the floor: a base post, a 0.12 m upper link,
     a 0.10 m forearm, and a fingertip frame "tip" at its end. Both joints turn about z. -->
<robot name="arm2">
  <link name="base">
    <inertial><origin xyz="0 0 0.015"/><mass value="1.0"/>
      <inertia ixx="0.0003" iyy="0.0003" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.015"/><geometry><cylinder radius="0.03" length="0.03"/></geometry>
      <material name="grey"><color rgba="0.35 0.35 0.4 1"/></material></visual>
    <collision><origin xyz="0 0 0.015"/>
      <geometry><cylinder radius="0.03" length="0.03"/></geometry></collision>
  </link>
  <link name="upper">
    <inertial><origin xyz="0.06 0 0"/><mass value="0.1"/>
      <inertia ixx="0.00001" iyy="0.00013" izz="0.00013" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.06 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry>
      <material name="blue"><color rgba="0.2 0.4 0.9 1"/></material></visual>
    <collision><origin xyz="0.06 0 0"/><geometry><box size="0.12 0.02 0.02"/></geometry></collision>
  </link>
  <link name="forearm">
    <inertial><origin xyz="0.05 0 0"/><mass value="0.08"/>
      <inertia ixx="0.00001" iyy="0.00007" izz="0.00007" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0.05 0 0"/><geometry><box size="0.10 0.016 0.016"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material></visual>
    <collision><origin xyz="0.05 0 0"/><geometry><box size="0.10 0.016 0.016"/></geometry></collision>
  </link>
  <link name="tip">
    <inertial><mass value="0.001"/>
      <inertia ixx="1e-8" iyy="1e-8" izz="1e-8" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><sphere radius="0.008"/></geometry>
      <material name="white"><color rgba="1 1 1 1"/></material></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.04"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="2.0" velocity="3.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="forearm"/>
    <origin xyz="0.12 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.6" upper="2.6" effort="1.0" velocity="3.0"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="forearm"/><child link="tip"/>
    <origin xyz="0.10 0 0"/>
  </joint>
</robot>
