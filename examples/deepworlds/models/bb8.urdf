<?xml version="1.0"?>
<!-- A BB-8 for deepworlds' pit_escape, zenbots' own model after the dimensions Webots'
     BB-8 documents: a 0.25 m, 5 kg ball shell rolled by a pitch motor against a 20 kg
     counterweight hanging inside it (the robot's base), turned by a yaw motor; a 0.15 m,
     1 kg head on a head yaw motor. All motors 8.72 rad/s, 10 N m. The origin is the ground
     point under the ball's centre. -->
<robot name="bb8">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.125"/>
      <mass value="20.0"/>
      <inertia ixx="0.03125" iyy="0.03125" izz="0.03125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.125"/>
      <geometry><sphere radius="0.0625"/></geometry>
    </visual>
  </link>
  <link name="body">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="shell">
    <inertial>
      <mass value="5.0"/>
      <inertia ixx="0.125" iyy="0.125" izz="0.125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.25"/></geometry>
      <material name="white"><color rgba="0.95 0.95 0.9 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.25"/></geometry>
    </collision>
  </link>
  <link name="head">
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.009" iyy="0.009" izz="0.009" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.15"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.2 1"/></material>
    </visual>
    <collision>
      <geometry><sphere radius="0.15"/></geometry>
    </collision>
  </link>
  <joint name="body_yaw" type="continuous">
    <parent link="base"/>
    <child link="body"/>
    <origin xyz="0 0 0.25"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="8.72"/>
  </joint>
  <joint name="body_pitch" type="continuous">
    <parent link="body"/>
    <child link="shell"/>
    <axis xyz="0 1 0"/>
    <limit effort="10" velocity="8.72"/>
  </joint>
  <joint name="head_yaw" type="continuous">
    <parent link="base"/>
    <child link="head"/>
    <origin xyz="0 0 0.525"/>
    <axis xyz="0 0 1"/>
    <limit effort="10" velocity="8.72"/>
  </joint>
</robot>
