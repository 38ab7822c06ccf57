<?xml version="1.0"?>
<robot name="chain_0">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="-0.8647844836153478 0.4257164077642275 0.8131152013694403" rpy="0.0 1.23459112323917 0.0"/>
    <axis xyz="-0.0 -1.0 -0.0"/>
    <limit lower="-1.2234155825150357" upper="2.8985286760734605" effort="10" velocity="10"/>
    <dynamics damping="0.2598924221174939" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.1367805557587803 -0.005039426060165053 -0.1414961837142224" rpy="-0.5353173106699316 -0.5591393901108868 0.20255475176769241"/>
      <mass value="0.564250122829721"/>
      <inertia ixx="0.02592531719943472" ixy="0" ixz="0" iyy="0.020719029338145036" iyz="0" izz="0.04382600830042475"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.44722421239747473 -0.0013137033162317069 -0.4626426539049895" rpy="-0.31467572426839746 2.3876649512440624e-17 1.5707963267948966"/>
    <axis xyz="-1.0 -0.0 -0.0"/>
    <limit lower="-0.4751461267775059" upper="1.9909354731763527" effort="10" velocity="10"/>
    <dynamics damping="0.3379582901211772" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.03088327328897439 -0.21165977224950364 0.1693718631155248" rpy="0.3337923270209823 0.03290940749038547 0.04330098724641469"/>
      <mass value="1.7828780097805887"/>
      <inertia ixx="0.007188129074801652" ixy="0" ixz="0" iyy="0.07101213986685416" iyz="0" izz="0.0682492120837283"/>
    </inertial>
  </link>
  <joint name="fixed2" type="fixed">
    <parent link="link2"/>
    <child link="mid2"/>
    <origin xyz="0.0014631431512467956 -0.19255649244517706 0.1540852639772535" rpy="-0.8512656396739676 -0.14768366235181588 2.303188613812479"/>
  </joint>
  <link name="mid2">
    <inertial>
      <origin xyz="0.010751749962794752 0.004577895688292914 -0.016645763463629008" rpy="0.418606370756783 1.1329137602321395 1.4338361169532159"/>
      <mass value="0.9343871198575909"/>
      <inertia ixx="0.012564806160291405" ixy="0" ixz="0" iyy="0.024434681316583245" iyz="0" izz="0.032877084570225375"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="mid2"/>
    <child link="link3"/>
    <origin xyz="-0.08930370470166751 -0.040455811163824594 0.12518557994501023" rpy="-1.0521045509191804 0.07330074336545334 -0.8228780870279704"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <limit lower="-2.279927750600002" upper="2.1842874668807646" effort="10" velocity="10"/>
    <dynamics damping="0.10220898631719044" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.12167705977067994 0.10546425489307448 -0.0005964274403597114" rpy="2.686727357997386 1.2624017443625262 0.578064020215164"/>
      <mass value="0.3488615537504929"/>
      <inertia ixx="0.0008963336110203978" ixy="0" ixz="0" iyy="0.011296972180355996" iyz="0" izz="0.012076293353876083"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.41880869421355615 0.3630047188945755 -0.02806780565550234" rpy="3.141592653589793 0.0 -0.2938174542295111"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-1.2065859401430985" upper="2.3958864865991942" effort="10" velocity="10"/>
    <dynamics damping="0.19768193909883136" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="-0.3183114830694326 0.023129270088619563 0.020620459058739365" rpy="0.8831135805548622 0.3999126728658724 0.6570163671853723"/>
      <mass value="1.3259033409299086"/>
      <inertia ixx="0.009560603752527836" ixy="0" ixz="0" iyy="0.016509052703207377" iyz="0" izz="0.010150395482397245"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.9070375343723234 0.06590750641702994 0.046143184359816014" rpy="1.3674660114966888 1.5707963267948966 1.5578369545020687"/>
    <axis xyz="1.0 0.0 0.0"/>
    <limit lower="-0.49208572397946304" upper="0.8828092604827564" effort="10" velocity="10"/>
    <dynamics damping="0.004461281610230072" friction="0"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="-0.01282605296374484 0.13649080133363165 0.07939214127722839" rpy="-2.322482189242758 -0.7892860837546719 1.4150934917420175"/>
      <mass value="0.32220013586716956"/>
      <inertia ixx="0.01357876448141937" ixy="0" ixz="0" iyy="0.007792068395621434" iyz="0" izz="0.015490749774571152"/>
    </inertial>
  </link>
  <joint name="fixed5" type="fixed">
    <parent link="link5"/>
    <child link="mid5"/>
    <origin xyz="0.007030249411955174 0.3087373197543589 0.17958218918780178" rpy="-0.034390293159597095 -0.46186432041190184 0.7371911435054622"/>
  </joint>
  <link name="mid5">
    <inertial>
      <origin xyz="-0.11029883521436917 -0.08520952722472416 -0.02776389133927082" rpy="0.45812209471849163 0.29823398019618397 -0.6810801126230688"/>
      <mass value="0.4085490970329204"/>
      <inertia ixx="0.012563386690797757" ixy="0" ixz="0" iyy="0.0078014677285681445" iyz="0" izz="0.019444750633576077"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="mid5"/>
    <child link="tip"/>
    <origin xyz="0.05930095281037198 0.11255987877229834 0.044510718564079316" rpy="-0.32674585556075164 -0.13679869021314384 1.2444238239603433"/>
  </joint>
  <link name="tip">
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
      <mass value="0.08310230430696952"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
</robot>
