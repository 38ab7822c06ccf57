<?xml version="1.0"?>
<robot name="chain_3">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.3957580835346488 0.2073166350211031 0.6916166242544196" rpy="3.141592653589793 1.0530171946717093 3.141592653589793"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <limit lower="-0.560822511807275" upper="1.1619244986370987" effort="10" velocity="10"/>
    <dynamics damping="0.1272182011262239" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.07381395947075133 -0.017555036513410727 0.02374019720155665" rpy="1.474384630986007 -0.12146055619144674 0.1252498357626105"/>
      <mass value="1.9952662513578392"/>
      <inertia ixx="0.09900573892502754" ixy="0" ixz="0" iyy="0.02052802822090101" iyz="0" izz="0.11360872518438665"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.22586935379608383 0.0952621015865589 0.07264456532821496" rpy="-1.5707963267948966 -0.4100630287312882 3.141592653589793"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.40670802141976886" upper="0.4029196351919354" effort="10" velocity="10"/>
    <dynamics damping="0.21156382208716978" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.05760620088330275 -0.05706668822295199 -0.0057267325493099925" rpy="2.5229455190367713 0.8240212380018804 0.48261664682710786"/>
      <mass value="1.5261040057319293"/>
      <inertia ixx="0.009103263001759922" ixy="0" ixz="0" iyy="0.054717963760722334" iyz="0" izz="0.061627531422340995"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.26087417461752077 -0.2584309494471988 0.07330393175886575" rpy="-1.5707963267948966 -4.6302283365720434e-17 0.16922766178463533"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.027194972189725" upper="2.973566728428114" effort="10" velocity="10"/>
    <dynamics damping="0.07735890144255064" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="-0.012655022674622068 -0.033675296070991456 -0.28591763296425754" rpy="0.7077797698927636 -0.7037427677527237 0.906203110263214"/>
      <mass value="1.9711315423069873"/>
      <inertia ixx="0.013707111439057564" ixy="0" ixz="0" iyy="0.011335280334770454" iyz="0" izz="0.006005372330152008"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="link3"/>
    <child link="tip"/>
    <origin xyz="-0.02456401996615115 -0.09585208749156979 -0.554980154946142" rpy="2.3703425727959466 0.36210749474153037 -1.3026108798625196"/>
  </joint>
  <link name="tip">
  </link>
</robot>
