<?xml version="1.0"?>
<!-- The robot of deepworlds' find_and_avoid_v2, zenbots' own URDF after its world file's
     dimensions: a 0.1 x 0.1 x 0.05 m body, two 0.04 m wheels 0.12 m apart, two ball castors
     (frictionless spheres), and two capsule bumpers for its touch sensors. The origin is
     the body's centre, as the Robot node's in Webots; its 13 distance sensors are declared
     in the world file. -->
<robot name="find_and_avoid_v2_robot">
  <link name="body">
    <inertial><mass value="0.5"/><inertia ixx="0.0005" iyy="0.0005" izz="0.0008" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.1 0.05"/></geometry></collision>
    <visual><geometry><box size="0.1 0.1 0.05"/></geometry><material name="red"><color rgba="0.92 0.15 0.15 1"/></material></visual>
  </link>
  <link name="left_wheel">
    <inertial><mass value="0.05"/><inertia ixx="2e-5" iyy="4e-5" izz="2e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.02"/></geometry><material name="green"><color rgba="0.3 0.9 0.25 1"/></material></visual>
  </link>
  <link name="right_wheel">
    <inertial><mass value="0.05"/><inertia ixx="2e-5" iyy="4e-5" izz="2e-5" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.02"/></geometry></collision>
    <visual><origin rpy="1.5708 0 0"/><geometry><cylinder radius="0.04" length="0.02"/></geometry><material name="green"/></visual>
  </link>
  <link name="castor_front">
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/></contact>
    <inertial><mass value="0.01"/><inertia ixx="4e-7" iyy="4e-7" izz="4e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <link name="castor_back">
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/></contact>
    <inertial><mass value="0.01"/><inertia ixx="4e-7" iyy="4e-7" izz="4e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><sphere radius="0.01"/></geometry></collision>
  </link>
  <link name="touch_left">
    <inertial><mass value="0.005"/><inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><capsule radius="0.015" length="0.05"/></geometry></collision>
    <visual><origin rpy="1.5708 0 0"/><geometry><capsule radius="0.015" length="0.05"/></geometry></visual>
  </link>
  <link name="touch_right">
    <inertial><mass value="0.005"/><inertia ixx="1e-7" iyy="1e-7" izz="1e-7" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin rpy="1.5708 0 0"/><geometry><capsule radius="0.015" length="0.05"/></geometry></collision>
    <visual><origin rpy="1.5708 0 0"/><geometry><capsule radius="0.015" length="0.05"/></geometry></visual>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="body"/><child link="left_wheel"/><origin xyz="0 0.06 0"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="10"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="body"/><child link="right_wheel"/><origin xyz="0 -0.06 0"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="10"/>
  </joint>
  <joint name="castor_front_joint" type="fixed">
    <parent link="body"/><child link="castor_front"/><origin xyz="0.04 0 -0.03"/>
  </joint>
  <joint name="castor_back_joint" type="fixed">
    <parent link="body"/><child link="castor_back"/><origin xyz="-0.04 0 -0.03"/>
  </joint>
  <joint name="touch_left_joint" type="fixed">
    <parent link="body"/><child link="touch_left"/><origin xyz="0.0475 0.031 -0.01"/>
  </joint>
  <joint name="touch_right_joint" type="fixed">
    <parent link="body"/><child link="touch_right"/><origin xyz="0.0475 -0.031 -0.01"/>
  </joint>
</robot>
