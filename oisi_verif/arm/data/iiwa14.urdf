<?xml version="1.0"?>
<!-- KUKA LBR iiwa 14 R820 + 6-axis F/T sensor + OISI active interface.
     Written by oisi_verif.arm.urdf from oisi_verif.arm.iiwa14_data (published
     kinematics and limits; link masses: "identified" set; inertias ASSUMED:
     solid cylinders of the link size on the arm axis, see iiwa14_data). -->
<robot name="iiwa14_oisi">
  <link name="link_0"/>  <!-- base, fixed to the floor: no dynamics -->
  <joint name="A1" type="revolute">
    <parent link="link_0"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.1575" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="320" velocity="1.483529864"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0 0 0.10125" rpy="0 0 0"/>
      <mass value="3.948"/>
      <inertia ixx="0.01766113125" ixy="0" ixz="0" iyy="0.01766113125" iyz="0" izz="0.00834015"/>
    </inertial>
  </link>
  <joint name="A2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.2025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="320" velocity="1.483529864"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0 0 0.10225" rpy="0 0 0"/>
      <mass value="4.503"/>
      <inertia ixx="0.02044934256" ixy="0" ixz="0" iyy="0.02044934256" iyz="0" izz="0.0095125875"/>
    </inertial>
  </link>
  <joint name="A3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 0 0.2045" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="176" velocity="1.745329252"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0 0 0.10775" rpy="0 0 0"/>
      <mass value="2.455"/>
      <inertia ixx="0.0120939949" ixy="0" ixz="0" iyy="0.0120939949" iyz="0" izz="0.0051861875"/>
    </inertial>
  </link>
  <joint name="A4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0 0.2155" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="176" velocity="1.308996939"/>
  </joint>
  <link name="link_4">
    <inertial>
      <origin xyz="0 0 0.09225" rpy="0 0 0"/>
      <mass value="2.612"/>
      <inertia ixx="0.01016835275" ixy="0" ixz="0" iyy="0.01016835275" iyz="0" izz="0.00551785"/>
    </inertial>
  </link>
  <joint name="A5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.1845" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.967059728" upper="2.967059728" effort="110" velocity="2.268928028"/>
  </joint>
  <link name="link_5">
    <inertial>
      <origin xyz="0 0 0.10775" rpy="0 0 0"/>
      <mass value="3.41"/>
      <inertia ixx="0.01626577104" ixy="0" ixz="0" iyy="0.01626577104" iyz="0" izz="0.006138"/>
    </inertial>
  </link>
  <joint name="A6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0.2155" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102" upper="2.094395102" effort="40" velocity="2.35619449"/>
  </joint>
  <link name="link_6">
    <inertial>
      <origin xyz="0 0 0.0405" rpy="0 0 0"/>
      <mass value="3.388"/>
      <inertia ixx="0.004901589" ixy="0" ixz="0" iyy="0.004901589" iyz="0" izz="0.0060984"/>
    </inertial>
  </link>
  <joint name="A7" type="revolute">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0 0 0.081" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326191" upper="3.054326191" effort="40" velocity="2.35619449"/>
  </joint>
  <link name="link_7">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.354"/>
      <inertia ixx="0.00023895" ixy="0" ixz="0" iyy="0.00023895" iyz="0" izz="0.000358425"/>
    </inertial>
  </link>
  <joint name="flange_joint" type="fixed">
    <parent link="link_7"/>
    <child link="flange"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
  </joint>
  <link name="flange"/>
  <joint name="ft_sensor_mount" type="fixed">
    <parent link="flange"/>
    <child link="ft_sensor_body"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ft_sensor_body">
    <inertial>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000150625" ixy="0" ixz="0" iyy="0.000150625" iyz="0" izz="0.00024"/>
    </inertial>
  </link>
  <joint name="ft_sensor_joint" type="fixed">
    <parent link="ft_sensor_body"/>
    <child link="ft_sensor"/>
    <origin xyz="0 0 0.035" rpy="0 0 0"/>
  </joint>
  <link name="ft_sensor"/>  <!-- measuring plane of the F/T sensor -->
  <joint name="interface_mount" type="fixed">
    <parent link="ft_sensor"/>
    <child link="active_interface"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="active_interface">
    <inertial>
      <origin xyz="0 0 0.043" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.001180395833" ixy="0" ixz="0" iyy="0.001180395833" iyz="0" izz="0.001128125"/>
    </inertial>
  </link>
  <joint name="tool_joint" type="fixed">
    <parent link="active_interface"/>
    <child link="tool"/>
    <origin xyz="0 0 0.086" rpy="0 0 0"/>
  </joint>
  <link name="tool"/>  <!-- mating face of the active interface, z out -->
</robot>
