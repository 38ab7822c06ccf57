<?xml version="1.0"?>
<robot name="chain_1">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="-0.10846144398999824 0.4565555031861199 0.8629483091491177" rpy="0.0 0.6984736822130371 -2.9065259494755677"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.8419915738528845" upper="1.3318819796680736" effort="10" velocity="10"/>
    <dynamics damping="0.09892333945927306" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.16245317603762943 0.0020668645793739423 0.4645122783742909" rpy="0.03630558709046294 -0.8055479524461076 -1.4020190061739648"/>
      <mass value="0.23749060022295135"/>
      <inertia ixx="0.011620851326849478" ixy="0" ixz="0" iyy="0.010842350577405324" iyz="0" izz="0.021577755984836904"/>
    </inertial>
  </link>
  <joint name="fixed1" type="fixed">
    <parent link="link1"/>
    <child link="mid1"/>
    <origin xyz="0.15255099400624 -0.04396572510001578 0.43619836510729376" rpy="2.840289773277683 0.7208381084488651 -2.270639829855056"/>
  </joint>
  <link name="mid1">
    <inertial>
      <origin xyz="0.1625268855699028 0.03781283547975446 0.17789436734581454" rpy="0.917931146467085 -0.8188239590724721 2.4654569078451813"/>
      <mass value="0.6216906414976573"/>
      <inertia ixx="0.024153347847578697" ixy="0" ixz="0" iyy="0.008000479768688862" iyz="0" izz="0.02632137360164507"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="mid1"/>
    <child link="tip"/>
    <origin xyz="-0.07858381498607608 -0.01913181935179554 -0.08785976878815141" rpy="0.46086094898057084 -1.383683033739512 -2.7918262065043713"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.09549402389493655"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
</robot>
