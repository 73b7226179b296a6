<?xml version="1.0"?>
<!-- A TurtleBot-sized differential drive: a 0.16 m disc body, two driven wheels on a
     0.14 m axle, two frictionless casters 0.5 mm above the floor (the wheels carry the
     weight). Its origin is the ground point under the middle of the axle, x forward. -->
<robot name="diffbot">
  <link name="base">
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/>
      <spinning_friction value="0.0"/></contact>
    <inertial><origin xyz="0 0 0.045"/><mass value="1.0"/>
      <inertia ixx="0.0018" iyy="0.0018" izz="0.0032" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.045"/>
      <geometry><cylinder radius="0.08" length="0.05"/></geometry>
      <material name="grey"><color rgba="0.35 0.35 0.4 1"/></material></visual>
    <collision><origin xyz="0 0 0.045"/>
      <geometry><cylinder radius="0.08" length="0.05"/></geometry></collision>
    <visual><origin xyz="0 0 0.08"/>
      <geometry><cylinder radius="0.03" length="0.02"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material></visual>
    <collision><origin xyz="0.06 0 0.0105"/><geometry><sphere radius="0.01"/></geometry></collision>
    <collision><origin xyz="-0.06 0 0.0105"/><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <link name="left_wheel">
    <contact><lateral_friction value="1.0"/><rolling_friction value="0.0"/>
      <spinning_friction value="0.0"/></contact>
    <inertial><origin rpy="1.5707963267948966 0 0"/><mass value="0.1"/>
      <inertia ixx="0.000025" iyy="0.000025" izz="0.000045" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
      <material name="black"/></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry></collision>
  </link>
  <link name="right_wheel">
    <contact><lateral_friction value="1.0"/><rolling_friction value="0.0"/>
      <spinning_friction value="0.0"/></contact>
    <inertial><origin rpy="1.5707963267948966 0 0"/><mass value="0.1"/>
      <inertia ixx="0.000025" iyy="0.000025" izz="0.000045" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry>
      <material name="black"/></visual>
    <collision><origin rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.03" length="0.015"/></geometry></collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base"/><child link="left_wheel"/>
    <origin xyz="0 0.07 0.03"/><axis xyz="0 1 0"/>
    <limit effort="1.0" velocity="10.0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base"/><child link="right_wheel"/>
    <origin xyz="0 -0.07 0.03"/><axis xyz="0 1 0"/>
    <limit effort="1.0" velocity="10.0"/>
  </joint>
</robot>
