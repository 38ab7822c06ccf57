<?xml version="1.0"?>
<robot name="chain_10">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="-0.5360173464695968 0.7829999569831707 0.39194052620540476" rpy="-3.141592653589793 0.678943913804419 1.6168018445782613"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.7378112084776087" upper="0.36486011693588605" effort="10" velocity="10"/>
    <dynamics damping="0.019446034854195715" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="-0.5380888575895088 -0.0026579238168668758 0.137507124999151" rpy="-1.3555662946591656 -0.06688732837911804 -1.1618774203487048"/>
      <mass value="1.4090557054989747"/>
      <inertia ixx="0.06599313472720225" ixy="0" ixz="0" iyy="0.06451074577881148" iyz="0" izz="0.12059000749874024"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="-0.931890707696545 -0.09164636870467015 0.23814210277985587" rpy="-3.141592653589793 0.09957834401409008 3.141592653589793"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <limit lower="-1.8702790109177618" upper="0.8743790997192702" effort="10" velocity="10"/>
    <dynamics damping="0.2371276999169613" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.08210267581838976 0.016531230135928804 -0.31109502859387445" rpy="1.2699563647608656 0.20685434161377847 -0.8826400618023618"/>
      <mass value="0.8569253245265982"/>
      <inertia ixx="0.035751863615558294" ixy="0" ixz="0" iyy="0.025881362417749278" iyz="0" izz="0.013836146277930783"/>
    </inertial>
  </link>
  <joint name="fixed2" type="fixed">
    <parent link="link2"/>
    <child link="mid2"/>
    <origin xyz="0.09540036088057474 -0.026321765881730037 -0.3614812513742798" rpy="0.28464682340554043 -0.43819611086844984 0.04878308427930486"/>
  </joint>
  <link name="mid2">
    <inertial>
      <origin xyz="-0.013805492645755785 0.001044948179840534 -0.08635381569734987" rpy="0.47076676275698975 -0.5994855097218096 1.5245919593679667"/>
      <mass value="0.7400493742899313"/>
      <inertia ixx="0.027462494779023485" ixy="0" ixz="0" iyy="0.03402217532999626" iyz="0" izz="0.04167703300773408"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="mid2"/>
    <child link="tip"/>
    <origin xyz="-0.028187004843187827 -0.027523910925741944 -0.15842774029818404" rpy="-2.5220210406673744 -0.427900401750713 0.25663057063051337"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.057270854990029485"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
</robot>
