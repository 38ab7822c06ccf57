<?xml version="1.0"?>
<robot name="chain_4">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.5869943772920339 0.5197631172833421 0.7208550571222374" rpy="-1.5707963267948966 0.39649172326910886 1.770676237873269"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.3480515441282126" upper="2.461745637549665" effort="10" velocity="10"/>
    <dynamics damping="0.45760290086848876" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="-0.09069436508454924 0.11261565374775308 0.03267904452709693" rpy="0.08345639296290334 -0.6276587403813687 0.07569647258414988"/>
      <mass value="0.44852055093376664"/>
      <inertia ixx="0.003697650851764917" ixy="0" ixz="0" iyy="0.012513363434040655" iyz="0" izz="0.011035647440571445"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="-0.28069042064353045 0.34853472089511467 0.05390016976622894" rpy="-1.5707963267948966 8.286015425332418e-17 1.0141774978907703"/>
    <axis xyz="0.0 1.0 0.0"/>
    <limit lower="-0.7395612986570013" upper="2.2900770973532105" effort="10" velocity="10"/>
    <dynamics damping="0.21265273759445907" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.11896208776025737 0.011870304357685428 0.2574272964100436" rpy="-0.8798187433905005 0.2946175833959601 -1.513285813033225"/>
      <mass value="1.3047354068044248"/>
      <inertia ixx="0.01733821107699786" ixy="0" ixz="0" iyy="0.038008188193050914" iyz="0" izz="0.03895474939555804"/>
    </inertial>
  </link>
  <joint name="fixed2" type="fixed">
    <parent link="link2"/>
    <child link="mid2"/>
    <origin xyz="0.21864692615234138 -0.04772971666853209 0.4731397046527585" rpy="0.017400562424723987 -0.02724104311719122 -0.028292130732861853"/>
  </joint>
  <link name="mid2">
    <inertial>
      <origin xyz="-0.019145121738491762 0.0466033768306403 -0.03669971303827757" rpy="0.017234645155012274 0.04530342546200217 -0.12490691401817866"/>
      <mass value="0.5568240103343933"/>
      <inertia ixx="0.017928402407646284" ixy="0" ixz="0" iyy="0.015122878391799011" iyz="0" izz="0.02145184206458242"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="mid2"/>
    <child link="link3"/>
    <origin xyz="0.08207216132363052 0.029067795986335538 0.16656822592192996" rpy="1.5980366088546785 -0.9143737472760778 -3.1348883230241964"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <limit lower="-0.9813396274734076" upper="1.4809500301346041" effort="10" velocity="10"/>
    <dynamics damping="0.25519499074476726" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.19238942980965046 -0.21661574502158604 -0.04311376468729792" rpy="0.6595890979251546 0.6889940619045158 -0.04258770300321135"/>
      <mass value="0.5592625419375683"/>
      <inertia ixx="0.02200877783417676" ixy="0" ixz="0" iyy="0.016070811907110467" iyz="0" izz="0.0143784297331026"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.5704258335508376 -0.6422557467758339 -0.08380863478451042" rpy="0.0 0.0 -0.48617885150045437"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-0.9786062276184209" upper="2.6458895687831716" effort="10" velocity="10"/>
    <dynamics damping="0.27835597795389205" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="-0.06698136320415651 -0.3830273482696484 0.019728948886520797" rpy="-3.1156369507658392 1.0034799953185538 -0.6835996500871384"/>
      <mass value="0.5500476040461996"/>
      <inertia ixx="0.009118756543691256" ixy="0" ixz="0" iyy="0.005859981844259659" iyz="0" izz="0.010068567444321254"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.09024206370258736 -0.5160417272641854 0.016967070564926967" rpy="0.0 0.0 -0.8635329796096243"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-1.6689526123991527" upper="2.9861655828682596" effort="10" velocity="10"/>
    <dynamics damping="0.15733944897456076" friction="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0.028993195027207378 -0.15070824657240153 0.032615542506257644" rpy="0.45809602693182994 -0.1815313291349785 -0.41976961382304445"/>
      <mass value="1.5151978980663499"/>
      <inertia ixx="0.019716773398641998" ixy="0" ixz="0" iyy="0.030151520649335475" iyz="0" izz="0.028434657823559906"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="link5"/>
    <child link="tip"/>
    <origin xyz="0.10767084195518108 -0.5596790482322523 -0.09935651371094965" rpy="-1.3728514311727005 0.6749213253372738 0.5987806521304354"/>
  </joint>
  <link name="tip">
  </link>
</robot>
