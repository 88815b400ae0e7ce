<?xml version="1.0"?>
<!-- A 3-DOF arm written for kinodyn's tests: an empty root link, a base welded to it,
     a continuous joint, a revolute joint with a signed axis and an rpy origin, a
     massless link, a prismatic joint, full inertia tensors with inertial rpy, a tool
     welded by a fixed joint (merged on import), visual meshes and a transmission. -->
<robot name="arm3">
  <link name="world"/>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
    <visual><geometry><mesh filename="package://arm3/meshes/base.stl"/></geometry></visual>
  </link>
  <link name="shoulder">
    <inertial>
      <origin xyz="0.01 -0.02 0.1" rpy="0.1 -0.2 0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.011" ixy="0.0012" ixz="-0.0008" iyy="0.009" iyz="0.0005" izz="0.007"/>
    </inertial>
    <visual><geometry><mesh filename="package://arm3/meshes/shoulder.stl" scale="1 1 1"/></geometry></visual>
  </link>
  <link name="elbow"/>
  <link name="forearm">
    <inertial>
      <origin xyz="0.0 0.01 0.15" rpy="0 0.4 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.008" ixy="-0.0004" ixz="0.0003" iyy="0.0075" iyz="-0.0002" izz="0.0011"/>
    </inertial>
  </link>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.02"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
  </joint>
  <joint name="waist" type="continuous">
    <parent link="base_link"/>
    <child link="shoulder"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <dynamics damping="0.05" friction="0.1"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder"/>
    <child link="elbow"/>
    <origin xyz="0.05 0.0 0.2" rpy="0 1.5707963267948966 0.3"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="2.0" effort="40" velocity="3.0"/>
  </joint>
  <joint name="extend" type="prismatic">
    <parent link="elbow"/>
    <child link="forearm"/>
    <origin xyz="0 0.02 0.05" rpy="-0.3 0 0.2"/>
    <axis xyz="0 0 2"/>
    <limit lower="0" upper="0.3" effort="100" velocity="0.5"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="forearm"/>
    <child link="tool"/>
    <origin xyz="0 0 0.3" rpy="0.2 0 0"/>
  </joint>
  <transmission name="waist_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="waist"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="waist_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
</robot>
