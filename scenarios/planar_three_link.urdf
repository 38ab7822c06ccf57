<?xml version="1.0"?>
<!-- A planar 3-link arm written for armsim (scenarios/urdf_three_link.toml): aluminium
     rods of 0.4, 0.3 and 0.2 m (1.2, 0.8 and 0.4 kg, each a uniform rod, I = m L²/12
     about its centre) and a 0.3 kg gripper at the tip. The links lie along x at the zero
     pose; the joints turn about -y, so that a positive angle lifts the link (the arm moves
     in the x-z plane, gravity along -z). The shoulder turns freely; the elbow and the wrist
     stop at ±120° (restitution is the scenario's: URDF has none). -->
<robot name="planar_three_link">
  <link name="base"/>

  <joint name="shoulder" type="continuous">
    <parent link="base"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <dynamics damping="0.05" friction="0.0"/>
  </joint>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.016"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.02" length="0.4"/></geometry>
    </visual>
  </link>

  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="20" velocity="10"/>
    <dynamics damping="0.05" friction="0.01"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00005" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.015" length="0.3"/></geometry>
    </visual>
  </link>

  <joint name="wrist" type="revolute">
    <parent link="forearm"/>
    <child link="hand"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0943951" upper="2.0943951" effort="5" velocity="10"/>
    <dynamics damping="0.02" friction="0.01"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.1 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.0013333" iyz="0" izz="0.0013333"/>
    </inertial>
    <visual>
      <origin xyz="0.1 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.012" length="0.2"/></geometry>
    </visual>
  </link>

  <!-- The gripper, a payload at the tip: its mass joins the hand's. -->
  <joint name="tool" type="fixed">
    <parent link="hand"/>
    <child link="gripper"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
  </joint>
  <link name="gripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
</robot>
