<?xml version="1.0"?>
<!-- The deepbots CartPole tutorial's robot, as its Webots world builds it: a 2 kg cart
     (0.2 x 0.08 x 0.05 m) on four 4 cm wheels (motors wheel1..wheel4), a 1 m, 0.2 kg pole
     on a hinge 3 cm above the cart's centre (+-1.3 rad stops, sensor polePosSensor), and a
     20 g ball at its end (POLE_ENDPOINT). The origin is the cart's centre; x is the rail. -->
<robot name="cartpole">
  <link name="body">
    <inertial><mass value="2.0"/>
      <inertia ixx="0.00148" iyy="0.00708" izz="0.00773" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><box size="0.2 0.08 0.05"/></geometry>
      <material name="red"><color rgba="0.92 0.15 0.15 1"/></material></visual>
    <collision><geometry><box size="0.2 0.08 0.05"/></geometry></collision>
  </link>
  <link name="wheel1"><inertial><origin rpy="1.5707963267948966 0 0"/><mass value="0.1"/>
    <inertia ixx="0.000043" iyy="0.000043" izz="0.00008" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry>
      <material name="green"><color rgba="0.3 0.9 0.25 1"/></material></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry></collision></link>
  <link name="wheel2"><inertial><origin rpy="1.5707963267948966 0 0"/><mass value="0.1"/>
    <inertia ixx="0.000043" iyy="0.000043" izz="0.00008" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry><material name="green"/></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry></collision></link>
  <link name="wheel3"><inertial><origin rpy="1.5707963267948966 0 0"/><mass value="0.1"/>
    <inertia ixx="0.000043" iyy="0.000043" izz="0.00008" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry><material name="green"/></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry></collision></link>
  <link name="wheel4"><inertial><origin rpy="1.5707963267948966 0 0"/><mass value="0.1"/>
    <inertia ixx="0.000043" iyy="0.000043" izz="0.00008" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry><material name="green"/></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.02"/></geometry></collision></link>
  <link name="pole">
    <inertial><origin xyz="0 0 0.5"/><mass value="0.2"/>
      <inertia ixx="0.01668" iyy="0.01668" izz="0.0000133" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.5"/><geometry><box size="0.02 0.02 1.0"/></geometry>
      <material name="pink"><color rgba="1 0.16 0.16 1"/></material></visual>
    <collision><origin xyz="0 0 0.5"/><geometry><box size="0.02 0.02 1.0"/></geometry></collision>
  </link>
  <link name="pole_endpoint">
    <inertial><mass value="0.02"/>
      <inertia ixx="0.0000008" iyy="0.0000008" izz="0.0000008" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><sphere radius="0.01"/></geometry>
      <material name="blue"><color rgba="0.03 0.05 1 1"/></material></visual>
    <collision><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <!-- Webots' hinge axes (0 0 1) in the tutorial's robot frame point along world -y. -->
  <joint name="wheel1_joint" type="continuous"><parent link="body"/><child link="wheel1"/>
    <origin xyz="0.06 -0.05 0"/><axis xyz="0 -1 0"/><limit effort="10" velocity="10"/></joint>
  <joint name="wheel2_joint" type="continuous"><parent link="body"/><child link="wheel2"/>
    <origin xyz="-0.06 -0.05 0"/><axis xyz="0 -1 0"/><limit effort="10" velocity="10"/></joint>
  <joint name="wheel3_joint" type="continuous"><parent link="body"/><child link="wheel3"/>
    <origin xyz="0.06 0.05 0"/><axis xyz="0 -1 0"/><limit effort="10" velocity="10"/></joint>
  <joint name="wheel4_joint" type="continuous"><parent link="body"/><child link="wheel4"/>
    <origin xyz="-0.06 0.05 0"/><axis xyz="0 -1 0"/><limit effort="10" velocity="10"/></joint>
  <joint name="pole_hinge" type="revolute"><parent link="body"/><child link="pole"/>
    <origin xyz="0 0 0.03"/><axis xyz="0 -1 0"/>
    <limit lower="-1.3" upper="1.3" effort="0" velocity="100"/></joint>
  <joint name="pole_end" type="fixed"><parent link="pole"/><child link="pole_endpoint"/>
    <origin xyz="0 0 1.0"/></joint>
</robot>
