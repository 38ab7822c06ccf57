<?xml version="1.0"?>
<robot name="chain_13">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="-0.9768368683227056 -0.755062370543913 0.010679096667675969" rpy="2.2235388549113067 0.0 -0.27385407749711854"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-2.691487445632375" upper="0.4825019962375709" effort="10" velocity="10"/>
    <dynamics damping="0.19263284072718279" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="-0.006641184931704855 -0.20386073411043742 0.15565930824052762" rpy="0.02877878813588189 0.10039297614188596 0.44106036935689374"/>
      <mass value="0.7776186891975658"/>
      <inertia ixx="0.031525113544024055" ixy="0" ixz="0" iyy="0.016689883084542306" iyz="0" izz="0.046038994047771245"/>
    </inertial>
  </link>
  <joint name="fixed1" type="fixed">
    <parent link="link1"/>
    <child link="mid1"/>
    <origin xyz="0.020159554906637962 -0.22518880313460612 0.17194450649067147" rpy="0.22523252849047237 0.0279896636376753 -0.628894587851236"/>
  </joint>
  <link name="mid1">
    <inertial>
      <origin xyz="-0.1385686421665845 0.12085289635302655 -0.20076615969995917" rpy="-0.21799655682687 0.5039381729235217 0.7413084129959726"/>
      <mass value="0.6439150460172929"/>
      <inertia ixx="0.014843637743989177" ixy="0" ixz="0" iyy="0.022229470135075452" iyz="0" izz="0.007495237581158296"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="mid1"/>
    <child link="link2"/>
    <origin xyz="0.18198160409221534 -0.16063248318698942 0.2655778304148377" rpy="0.776776860417713 -0.1095347661708268 -2.520486392726723"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-2.096121385282673" upper="1.3667037615161797" effort="10" velocity="10"/>
    <dynamics damping="0.38169784066301743" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.018914703236553365 0.027019642578542818 0.024146828463958984" rpy="0.29049834905696337 0.6283488876498291 2.1811848977051103"/>
      <mass value="0.5704728524046221"/>
      <inertia ixx="0.022493851610037332" ixy="0" ixz="0" iyy="0.02342416942395409" iyz="0" izz="0.022483559083300148"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.024686984884815074 0.21925033329753096 0.19593894232359702" rpy="1.1943460585574923 0.0 0.0"/>
    <axis xyz="-1.0 -0.0 -0.0"/>
    <limit lower="-2.085339307553657" upper="0.901295520439761" effort="10" velocity="10"/>
    <dynamics damping="0.01572283437540445" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.02474994770199487 -0.37248701036030196 -0.007963085358597632" rpy="2.0035128760614644 1.0391337061872752 2.11650484907621"/>
      <mass value="0.40129006320904814"/>
      <inertia ixx="0.014955739677477748" ixy="0" ixz="0" iyy="0.0008360978977721013" iyz="0" izz="0.014462765546697662"/>
    </inertial>
  </link>
  <joint name="fixed3" type="fixed">
    <parent link="link3"/>
    <child link="mid3"/>
    <origin xyz="-0.009440962748120446 -0.5219219553852692 -0.011157728902382341" rpy="-0.4623747841184078 -0.01005346593000262 0.4260980694358825"/>
  </joint>
  <link name="mid3">
    <inertial>
      <origin xyz="0.18212054706928854 0.33531008613986 0.17510004460583345" rpy="-0.12517569664088826 -0.5000642790063042 0.4050061962273714"/>
      <mass value="0.7920033420964363"/>
      <inertia ixx="0.01644962257797777" ixy="0" ixz="0" iyy="0.008084941003114549" iyz="0" izz="0.009538930768527326"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="mid3"/>
    <child link="tip"/>
    <origin xyz="-0.023384508618715442 -0.2243903497448339 -0.11731270012148723" rpy="-0.6946233425639555 -0.4044198618891823 2.417850283205012"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="-1.0356623050236397e-18 -3.1761316186792934e-18 7.916732063477062e-17"/>
      <mass value="0.26796638665025085"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
</robot>
