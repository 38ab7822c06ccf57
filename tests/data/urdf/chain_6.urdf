<?xml version="1.0"?>
<robot name="chain_6">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="-0.4841564702090775 -0.06356634186699694 0.6157505633438909" rpy="-1.4635619813779401 -2.0935950226593793e-17 1.5707963267948968"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-1.5225656097798754" upper="1.6681601902813672" effort="10" velocity="10"/>
    <dynamics damping="0.40327298197463074" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.02487745581513764 -0.06642859195170547 -0.5109904476492417" rpy="0.003647943639879969 -0.004194568850926839 -0.0070607975292062974"/>
      <mass value="0.4491007232564981"/>
      <inertia ixx="0.01989026266327121" ixy="0" ixz="0" iyy="0.01911107316752066" iyz="0" izz="0.03134037134494082"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.03066836882418269 -0.1109079787756058 -0.8531404333185534" rpy="3.141592653589793 -0.06895211286423297 -1.5707963267948966"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-2.841987367718875" upper="1.0782605023865133" effort="10" velocity="10"/>
    <dynamics damping="0.07451956874959015" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="-0.11363055275722501 0.01051883024853138 0.22514155770011385" rpy="-2.2099560965114042 -1.2966139230661655 -0.1960598522118464"/>
      <mass value="0.9531903572760987"/>
      <inertia ixx="0.046539686689737236" ixy="0" ixz="0" iyy="0.010307522430871977" iyz="0" izz="0.05152836128074113"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.1982865412684818 0.07429646500776704 0.39287444871921007" rpy="-1.5707963267948966 -1.2737400923271327 -3.141592653589793"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <limit lower="-2.43031511921018" upper="2.894659603415195" effort="10" velocity="10"/>
    <dynamics damping="0.4060396868200485" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.19023076041102877 -0.30780547214210585 0.017427778050916748" rpy="0.17875165874471044 -0.30279493424288084 -1.904340867631685"/>
      <mass value="0.587010822769688"/>
      <inertia ixx="0.005093198231273054" ixy="0" ixz="0" iyy="0.01691158969586575" iyz="0" izz="0.01682168645594949"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.48577172952876047 -0.786009561428524 0.015544354107241922" rpy="-1.5707963267948963 0.0 -2.965740185965093"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <limit lower="-0.45838006016051436" upper="0.9649045845668816" effort="10" velocity="10"/>
    <dynamics damping="0.35994941495120475" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.40758560720799497 -0.04047891610637499 0.2196533659488913" rpy="-0.17074183978455304 -0.0005028668801236869 -0.08264116126148435"/>
      <mass value="0.9827850520954473"/>
      <inertia ixx="0.011671810721005198" ixy="0" ixz="0" iyy="0.02870331205813596" iyz="0" izz="0.025013457265698757"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.729814639322753 0.07526729563476248 0.39330692549261903" rpy="3.141592653589793 -0.6234568013186716 1.1508663026135243e-16"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.8131566302067619" upper="0.5187636811018759" effort="10" velocity="10"/>
    <dynamics damping="0.20368455158389964" friction="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="-0.13595397825975591 0.0462385004348477 0.29134317219500644" rpy="-0.42458163094554646 -0.40663863978939035 0.2914530776454726"/>
      <mass value="0.20995547950430973"/>
      <inertia ixx="0.007610678634708327" ixy="0" ixz="0" iyy="0.0036097716326256232" iyz="0" izz="0.00943160446220986"/>
    </inertial>
  </link>
  <joint name="fixed5" type="fixed">
    <parent link="link5"/>
    <child link="mid5"/>
    <origin xyz="-0.10068842472369102 -0.01642301565295337 0.21577070003991025" rpy="-1.632673385597806 0.22865246076077694 -0.7622492824746203"/>
  </joint>
  <link name="mid5">
    <inertial>
      <origin xyz="-0.0263669028862438 -0.02232929581235733 0.0016114680322523497" rpy="-1.4496846659143023 -0.2558131791527023 -0.4718452667580464"/>
      <mass value="0.8050217335585018"/>
      <inertia ixx="0.015257026288750487" ixy="0" ixz="0" iyy="0.013316601117918271" iyz="0" izz="0.006476743221411258"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="mid5"/>
    <child link="tip"/>
    <origin xyz="-0.14368152533396816 -0.12391080278705432 0.0065191602650127994" rpy="0.6058170505574935 -0.5045963806833845 0.8826180816300245"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="-2.099641958119333e-17 2.4752107823505723e-17 1.995097168488593e-17"/>
      <mass value="0.04221082363520856"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
</robot>
