<?xml version="1.0"?>
<robot name="chain_2">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.8442379676252314 0.840214211432267 0.6308212998267128" rpy="-2.578534525296858 0.0 -1.2239026699831081"/>
    <axis xyz="-1.0 -0.0 -0.0"/>
    <limit lower="-1.6626639666362693" upper="1.4639265092856135" effort="10" velocity="10"/>
    <dynamics damping="0.29709205113419374" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="-0.031184929684991324 0.01826264040464417 0.08216000989895562" rpy="0.9223767139150424 0.5588975669614354 1.4364170098244757"/>
      <mass value="0.6184093258551895"/>
      <inertia ixx="0.012992654675824219" ixy="0" ixz="0" iyy="0.02476814497055657" iyz="0" izz="0.014878054091296125"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="link1"/>
    <child link="tip"/>
    <origin xyz="0.0705369368631931 0.069851806501842 0.31424947250189716" rpy="-1.5144550357194568 0.7316162994605966 -1.4042096957173347"/>
  </joint>
  <link name="tip">
  </link>
</robot>
