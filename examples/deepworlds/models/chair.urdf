<?xml version="1.0"?>
<!-- A wooden chair for find_and_avoid_v2.toml, zenbots' own stand-in for Webots'
     WoodenChair: four 3 cm legs on a 0.4 m square, a seat at 0.45 m and a back. The origin
     is the floor under its centre. -->
<robot name="chair">
  <link name="base">
    <inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><origin xyz="0.18 0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></collision>
    <visual><origin xyz="0.18 0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></visual>
    <collision><origin xyz="0.18 -0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></collision>
    <visual><origin xyz="0.18 -0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></visual>
    <collision><origin xyz="-0.18 0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></collision>
    <visual><origin xyz="-0.18 0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></visual>
    <collision><origin xyz="-0.18 -0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></collision>
    <visual><origin xyz="-0.18 -0.18 0.225"/><geometry><box size="0.03 0.03 0.45"/></geometry></visual>
    <collision><origin xyz="0 0 0.465"/><geometry><box size="0.4 0.4 0.03"/></geometry></collision>
    <visual><origin xyz="0 0 0.465"/><geometry><box size="0.4 0.4 0.03"/></geometry></visual>
    <collision><origin xyz="-0.185 0 0.7"/><geometry><box size="0.03 0.4 0.45"/></geometry></collision>
    <visual><origin xyz="-0.185 0 0.7"/><geometry><box size="0.03 0.4 0.45"/></geometry></visual>
  </link>
</robot>
