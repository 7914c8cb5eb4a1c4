<?xml version="1.0"?>
<!-- A chain whose frames are not DH frames: xyz and rpy on every joint, axes off z. -->
<robot name="twisted">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
  </joint>
  <link name="base">
    <inertial><origin xyz="0 0 0.05"/><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0.02 0.03 0.2" rpy="0.3 -0.2 0.5"/>
    <axis xyz="0.2 0.3 0.9"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <link name="l1">
    <inertial><origin xyz="0.05 0.01 0.1" rpy="0.4 0.1 -0.3"/><mass value="3"/><inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.04" iyz="0.003" izz="0.02"/></inertial>
  </link>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0.05 0.25" rpy="1.2 0.3 -0.4"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="l2">
    <inertial><origin xyz="0.2 0 0.02" rpy="0 0.5 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0.001" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="bracket" type="fixed">
    <parent link="l2"/><child link="l2b"/>
    <origin xyz="0.3 0.01 0" rpy="0.2 0.1 0.7"/>
  </joint>
  <link name="l2b">
    <inertial><origin xyz="0.01 0.02 0.03" rpy="0.3 0.3 0.3"/><mass value="0.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="j3" type="revolute">
    <parent link="l2b"/><child link="l3"/>
    <origin xyz="0.05 0.02 0.01" rpy="-0.6 0.2 0.9"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.7" effort="10" velocity="1"/>
  </joint>
  <link name="l3">
    <inertial><origin xyz="0.1 0.05 0" rpy="0.2 0 0.1"/><mass value="1.5"/><inertia ixx="0.004" ixy="0.0005" ixz="0" iyy="0.02" iyz="0.0002" izz="0.02"/></inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0.2 0 0.05" rpy="0.5 0.5 0.5"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-0.1" upper="0.3" effort="10" velocity="1"/>
  </joint>
  <link name="l4">
    <inertial><origin xyz="0.03 0.01 0.02" rpy="0.1 0.2 0.3"/><mass value="0.8"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0025"/></inertial>
  </link>
  <joint name="j5" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0 0.04 0.1" rpy="0.7 -0.4 0.2"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <link name="l5">
    <inertial><origin xyz="0.01 0 0.03" rpy="0 0 0"/><mass value="0.4"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/></inertial>
  </link>
  <joint name="flange" type="fixed">
    <parent link="l5"/><child link="tool0"/>
    <origin xyz="0.02 0.03 0.08" rpy="0.3 0.6 -0.2"/>
  </joint>
  <link name="tool0"/>
</robot>
