<?xml version="1.0"?>
<robot name="chain_9">
  <link name="base"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0.4966813853607954 0.273798173559217 0.3233353570043309" rpy="-1.0223221085247696 0.0 -1.5707963267948968"/>
    <axis xyz="-1.0 -0.0 -0.0"/>
    <limit lower="-0.8128468494059258" upper="1.5821224223786348" effort="10" velocity="10"/>
    <dynamics damping="0.1301456706249281" friction="0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="-0.019995569744269404 -0.24955686146378842 0.10773796268480712" rpy="1.837334229482257 -0.415663134677986 2.246403664959868"/>
      <mass value="0.48449111481892204"/>
      <inertia ixx="0.01570538875738892" ixy="0" ixz="0" iyy="0.007531604351165606" iyz="0" izz="0.01794645569452029"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="-0.08685314105524299 -0.2856834081795074 0.1233344104008073" rpy="-1.5707963267948966 1.3821905063453963 -1.5707963267948966"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-2.7474966088453394" upper="0.6128696476783895" effort="10" velocity="10"/>
    <dynamics damping="0.15129156851818748" friction="0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="-0.33182946068141794 0.09523983650501282 0.0469288906830935" rpy="1.0443202025835618 -0.2550193659979323 -0.21096293362540042"/>
      <mass value="0.7829926832008669"/>
      <inertia ixx="0.030309314709649197" ixy="0" ixz="0" iyy="0.0023097610043152686" iyz="0" izz="0.028104306149826737"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="-0.7348128210298778 0.21090186746216102 0.09675505894427044" rpy="-8.785767565349577e-17 4.0177234836874417e-17 1.8508115452473084"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <limit lower="-2.860645033436509" upper="1.8708251749070375" effort="10" velocity="10"/>
    <dynamics damping="0.0757244064416967" friction="0"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="-0.2543261716414855 -0.08949355136976749 -0.01738792470134243" rpy="-1.420486307542829 0.49680106375696237 0.9654432714992375"/>
      <mass value="1.6669242262071409"/>
      <inertia ixx="0.08084146373636206" ixy="0" ixz="0" iyy="0.006181057914013675" iyz="0" izz="0.0837338529927936"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.6017951976824851 -0.21176267110172545 -0.08000368267750547" rpy="-3.141592653589793 0.0 -0.6590538799590728"/>
    <axis xyz="-0.0 -0.0 -1.0"/>
    <limit lower="-2.3764706191195453" upper="1.5954050610748594" effort="10" velocity="10"/>
    <dynamics damping="0.02571724089489169" friction="0"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.4312270452067498 -0.19827903331113186 -0.048891051286884896" rpy="-0.5689346408041858 0.3611471574828657 0.024489187898714397"/>
      <mass value="0.7715930000244038"/>
      <inertia ixx="0.03267948842251937" ixy="0" ixz="0" iyy="0.0336106701114309" iyz="0" izz="0.03938779955826768"/>
    </inertial>
  </link>
  <joint name="tool" type="fixed">
    <parent link="link4"/>
    <child link="tip"/>
    <origin xyz="0.5848646117039411 -0.2689218849224738 -0.06721824446314009" rpy="1.6232084430280007 -0.02439154883412087 -1.5617645468727666"/>
  </joint>
  <link name="tip">
  </link>
</robot>
