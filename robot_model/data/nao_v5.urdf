<?xml version="1.0"?>
<!-- NAO V5 (H25), written by robot_model/tools/make_nao_urdf.py: do not edit by hand. -->
<robot name="nao_v5">
  <link name="torso">
    <inertial>
      <origin xyz="-0.00413 0 0.04342" rpy="0 0 0"/>
      <mass value="1.04956"/>
      <inertia ixx="0.00308361" iyy="0.0028835" izz="0.0015924" ixy="1.43116e-05" ixz="-3.30211e-05" iyz="-2.70793e-05"/>
    </inertial>
    <collision>
      <origin xyz="-0.01 0 0.04" rpy="0 0 0"/>
      <geometry><box size="0.08 0.13 0.17"/></geometry>
    </collision>
  </link>
  <link name="Neck">
    <inertial>
      <origin xyz="-1e-05 0 -0.02742" rpy="0 0 0"/>
      <mass value="0.07842"/>
      <inertia ixx="1.60324e-05" iyy="1.70394e-05" izz="5.53372e-06" ixy="1.57e-09" ixz="3.16e-09" iyz="-5.295e-08"/>
    </inertial>
  </link>
  <link name="Head">
    <inertial>
      <origin xyz="-0.00112 0 0.05258" rpy="0 0 0"/>
      <mass value="0.60533"/>
      <inertia ixx="0.000957766" iyy="0.000816836" izz="0.000984976" ixy="8.78814e-06" ixz="5.33702e-06" iyz="-2.99579e-05"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <link name="LShoulder">
    <inertial>
      <origin xyz="-0.00165 -0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.83025e-05" iyy="1.39005e-05" izz="2.01862e-05" ixy="2.06011e-06" ixz="1.9e-09" iyz="-3.66592e-07"/>
    </inertial>
  </link>
  <link name="LBicep">
    <inertial>
      <origin xyz="0.02455 0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="8.7181e-05" iyy="0.000274712" izz="0.000241812" ixy="-2.53381e-05" ixz="-1.4213e-05" iyz="4.71439e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.028" length="0.09"/></geometry>
    </collision>
  </link>
  <link name="LElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.59588e-06" iyy="2.66179e-05" izz="2.76294e-05" ixy="4.2e-09" ixz="2.92241e-07" iyz="-1.8e-09"/>
    </inertial>
  </link>
  <link name="LForeArm">
    <inertial>
      <origin xyz="0.02556 0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.46746e-05" iyy="3.83837e-05" izz="3.59708e-05" ixy="3.23152e-06" ixz="1.58221e-06" iyz="1.39194e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.025" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="LWrist">
    <inertial>
      <origin xyz="0.0342129995 -0.000884774047 0.00302992676" rpy="0 0 0"/>
      <mass value="0.18433"/>
      <inertia ixx="6.86477e-05" iyy="0.000135756" izz="0.000133228" ixy="1.15465e-07" ixz="-2.87254e-06" iyz="2.67539e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0.005" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.025" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="LGripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-07" iyy="1e-07" izz="1e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="RShoulder">
    <inertial>
      <origin xyz="-0.00165 0.02663 0.00014" rpy="0 0 0"/>
      <mass value="0.09304"/>
      <inertia ixx="1.83025e-05" iyy="1.39005e-05" izz="2.01862e-05" ixy="-2.06011e-06" ixz="1.9e-09" iyz="3.66592e-07"/>
    </inertial>
  </link>
  <link name="RBicep">
    <inertial>
      <origin xyz="0.02455 -0.00563 0.0033" rpy="0 0 0"/>
      <mass value="0.15777"/>
      <inertia ixx="8.7181e-05" iyy="0.000274712" izz="0.000241812" ixy="2.53381e-05" ixz="-1.4213e-05" iyz="-4.71439e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.028" length="0.09"/></geometry>
    </collision>
  </link>
  <link name="RElbow">
    <inertial>
      <origin xyz="-0.02744 0 -0.00014" rpy="0 0 0"/>
      <mass value="0.06483"/>
      <inertia ixx="5.59588e-06" iyy="2.66179e-05" izz="2.76294e-05" ixy="-4.2e-09" ixz="2.92241e-07" iyz="1.8e-09"/>
    </inertial>
  </link>
  <link name="RForeArm">
    <inertial>
      <origin xyz="0.02556 -0.00281 0.00076" rpy="0 0 0"/>
      <mass value="0.07761"/>
      <inertia ixx="2.46746e-05" iyy="3.83837e-05" izz="3.59708e-05" ixy="-3.23152e-06" ixz="1.58221e-06" iyz="-1.39194e-07"/>
    </inertial>
    <collision>
      <origin xyz="0.03 0 0" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.025" length="0.05"/></geometry>
    </collision>
  </link>
  <link name="RWrist">
    <inertial>
      <origin xyz="0.0342129995 0.000884774047 0.00302992676" rpy="0 0 0"/>
      <mass value="0.18433"/>
      <inertia ixx="6.86477e-05" iyy="0.000135756" izz="0.000133228" ixy="-1.15465e-07" ixz="-2.87254e-06" iyz="-2.67539e-06"/>
    </inertial>
    <collision>
      <origin xyz="0.04 0 0.005" rpy="0 1.57079633 0"/>
      <geometry><cylinder radius="0.025" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="RGripper">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-07" iyy="1e-07" izz="1e-07" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <link name="LPelvis">
    <inertial>
      <origin xyz="-0.00781 -0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="2.3407e-05" iyy="4.76355e-05" izz="4.97021e-05" ixy="1.07922e-06" ixz="-1.76003e-06" iyz="2.76058e-06"/>
    </inertial>
  </link>
  <link name="LHip">
    <inertial>
      <origin xyz="-0.01549 0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.38445e-05" iyy="6.08246e-05" izz="5.43691e-05" ixy="-6.53605e-07" ixz="7.12893e-06" iyz="-2.14072e-07"/>
    </inertial>
  </link>
  <link name="LThigh">
    <inertial>
      <origin xyz="0.00138 0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.000509844" iyy="0.000465358" izz="0.000301098" ixy="2.11296e-06" ixz="5.64129e-05" iyz="-7.91029e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="LTibia">
    <inertial>
      <origin xyz="0.00453 0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.000446171" iyy="0.000388084" izz="0.000185516" ixy="3.70584e-06" ixz="-3.09008e-05" iyz="6.01953e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="LAnklePitchLink">
    <inertial>
      <origin xyz="0.00045 0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.22034e-05" iyy="6.7943e-05" izz="5.48269e-05" ixy="-8.8e-09" ixz="4.27549e-06" iyz="2.84849e-07"/>
    </inertial>
  </link>
  <link name="LFoot">
    <inertial>
      <origin xyz="0.02542 0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.72911e-05" iyy="0.000353024" izz="0.000412846" ixy="8.71925e-06" ixz="-2.10563e-06" iyz="3.73459e-07"/>
    </inertial>
    <collision name="sole_floor">
      <origin xyz="0.02329 0.005625 -0.03519" rpy="0 0 0"/>
      <geometry><box size="0.14802 0.08879 0.02"/></geometry>
    </collision>
    <collision name="sole_rear_ball">
      <origin xyz="0.00384 0.005625 -0.03519" rpy="0 0 0"/>
      <geometry><box size="0.10912 0.08879 0.02"/></geometry>
    </collision>
    <collision name="toe_nose_ball">
      <origin xyz="0.0584 0.0025 -0.03819" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04365" length="0.014"/></geometry>
    </collision>
    <collision name="toe_cap_ball">
      <origin xyz="0.0584 0.0025 -0.02819" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.006"/></geometry>
    </collision>
  </link>
  <link name="LSole">
  </link>
  <link name="RPelvis">
    <inertial>
      <origin xyz="-0.00781 0.01114 0.02661" rpy="0 0 0"/>
      <mass value="0.06981"/>
      <inertia ixx="2.3407e-05" iyy="4.76355e-05" izz="4.97021e-05" ixy="-1.07922e-06" ixz="-1.76003e-06" iyz="-2.76058e-06"/>
    </inertial>
  </link>
  <link name="RHip">
    <inertial>
      <origin xyz="-0.01549 -0.00029 -0.00515" rpy="0 0 0"/>
      <mass value="0.14053"/>
      <inertia ixx="2.38445e-05" iyy="6.08246e-05" izz="5.43691e-05" ixy="6.53605e-07" ixz="7.12893e-06" iyz="2.14072e-07"/>
    </inertial>
  </link>
  <link name="RThigh">
    <inertial>
      <origin xyz="0.00138 -0.00221 -0.05373" rpy="0 0 0"/>
      <mass value="0.38968"/>
      <inertia ixx="0.000509844" iyy="0.000465358" izz="0.000301098" ixy="-2.11296e-06" ixz="5.64129e-05" iyz="7.91029e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="RTibia">
    <inertial>
      <origin xyz="0.00453 -0.00225 -0.04936" rpy="0 0 0"/>
      <mass value="0.30142"/>
      <inertia ixx="0.000446171" iyy="0.000388084" izz="0.000185516" ixy="-3.70584e-06" ixz="-3.09008e-05" iyz="-6.01953e-06"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.07"/></geometry>
    </collision>
  </link>
  <link name="RAnklePitchLink">
    <inertial>
      <origin xyz="0.00045 -0.00029 0.00685" rpy="0 0 0"/>
      <mass value="0.13416"/>
      <inertia ixx="3.22034e-05" iyy="6.7943e-05" izz="5.48269e-05" ixy="8.8e-09" ixz="4.27549e-06" iyz="-2.84849e-07"/>
    </inertial>
  </link>
  <link name="RFoot">
    <inertial>
      <origin xyz="0.02542 -0.0033 -0.03239" rpy="0 0 0"/>
      <mass value="0.17184"/>
      <inertia ixx="8.72911e-05" iyy="0.000353024" izz="0.000412846" ixy="-8.71925e-06" ixz="-2.10563e-06" iyz="-3.73459e-07"/>
    </inertial>
    <collision name="sole_floor">
      <origin xyz="0.02329 -0.005625 -0.03519" rpy="0 0 0"/>
      <geometry><box size="0.14802 0.08879 0.02"/></geometry>
    </collision>
    <collision name="sole_rear_ball">
      <origin xyz="0.00384 -0.005625 -0.03519" rpy="0 0 0"/>
      <geometry><box size="0.10912 0.08879 0.02"/></geometry>
    </collision>
    <collision name="toe_nose_ball">
      <origin xyz="0.0584 -0.0025 -0.03819" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04365" length="0.014"/></geometry>
    </collision>
    <collision name="toe_cap_ball">
      <origin xyz="0.0584 -0.0025 -0.02819" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.006"/></geometry>
    </collision>
  </link>
  <link name="RSole">
  </link>
  <joint name="HeadYaw" type="revolute">
    <parent link="torso"/>
    <child link="Neck"/>
    <origin xyz="0 0 0.1265" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.08567" upper="2.08567" effort="2.148861" velocity="7.45658734"/>
  </joint>
  <joint name="HeadPitch" type="revolute">
    <parent link="Neck"/>
    <child link="Head"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.671952" upper="0.514872" effort="2.477046" velocity="6.46866055"/>
  </joint>
  <joint name="LShoulderPitch" type="revolute">
    <parent link="torso"/>
    <child link="LShoulder"/>
    <origin xyz="0 0.098 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="2.148861" velocity="7.45658734"/>
  </joint>
  <joint name="LShoulderRoll" type="revolute">
    <parent link="LShoulder"/>
    <child link="LBicep"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.314159" upper="1.32645" effort="2.477046" velocity="6.46866055"/>
  </joint>
  <joint name="LElbowYaw" type="revolute">
    <parent link="LBicep"/>
    <child link="LElbow"/>
    <origin xyz="0.105 0.015 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="2.148861" velocity="7.45658734"/>
  </joint>
  <joint name="LElbowRoll" type="revolute">
    <parent link="LElbow"/>
    <child link="LForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.54462" upper="-0.0349066" effort="2.477046" velocity="6.46866055"/>
  </joint>
  <joint name="LWristYaw" type="revolute">
    <parent link="LForeArm"/>
    <child link="LWrist"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" effort="0.475734" velocity="17.3808722"/>
  </joint>
  <joint name="LHand" type="revolute">
    <parent link="LWrist"/>
    <child link="LGripper"/>
    <origin xyz="0.05775 0 0.01231" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="0.1" velocity="2"/>
  </joint>
  <joint name="RShoulderPitch" type="revolute">
    <parent link="torso"/>
    <child link="RShoulder"/>
    <origin xyz="0 -0.098 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="2.148861" velocity="7.45658734"/>
  </joint>
  <joint name="RShoulderRoll" type="revolute">
    <parent link="RShoulder"/>
    <child link="RBicep"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.32645" upper="0.314159" effort="2.477046" velocity="6.46866055"/>
  </joint>
  <joint name="RElbowYaw" type="revolute">
    <parent link="RBicep"/>
    <child link="RElbow"/>
    <origin xyz="0.105 -0.015 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-2.08567" upper="2.08567" effort="2.148861" velocity="7.45658734"/>
  </joint>
  <joint name="RElbowRoll" type="revolute">
    <parent link="RElbow"/>
    <child link="RForeArm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.0349066" upper="1.54462" effort="2.477046" velocity="6.46866055"/>
  </joint>
  <joint name="RWristYaw" type="revolute">
    <parent link="RForeArm"/>
    <child link="RWrist"/>
    <origin xyz="0.05595 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.82387" upper="1.82387" effort="0.475734" velocity="17.3808722"/>
  </joint>
  <joint name="RHand" type="revolute">
    <parent link="RWrist"/>
    <child link="RGripper"/>
    <origin xyz="0.05775 -0 0.01231" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="1" effort="0.1" velocity="2"/>
  </joint>
  <joint name="LHipYawPitch" type="revolute">
    <parent link="torso"/>
    <child link="LPelvis"/>
    <origin xyz="0 0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.707106781 -0.707106781"/>
    <limit lower="-1.14529" upper="0.740718" effort="13.6884" velocity="4.31780411"/>
  </joint>
  <joint name="LHipRoll" type="revolute">
    <parent link="LPelvis"/>
    <child link="LHip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.379435" upper="0.79046" effort="13.6884" velocity="4.31780411"/>
  </joint>
  <joint name="LHipPitch" type="revolute">
    <parent link="LHip"/>
    <child link="LThigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" effort="8.8978" velocity="6.64252172"/>
  </joint>
  <joint name="LKneePitch" type="revolute">
    <parent link="LThigh"/>
    <child link="LTibia"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" effort="8.8978" velocity="6.64252172"/>
  </joint>
  <joint name="LAnklePitch" type="revolute">
    <parent link="LTibia"/>
    <child link="LAnklePitchLink"/>
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.18944" upper="0.922581" effort="8.8978" velocity="6.64252172"/>
  </joint>
  <joint name="LAnkleRoll" type="revolute">
    <parent link="LAnklePitchLink"/>
    <child link="LFoot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.397761" upper="0.768992" effort="13.6884" velocity="4.31780411"/>
  </joint>
  <joint name="LSoleFrame" type="fixed">
    <parent link="LFoot"/>
    <child link="LSole"/>
    <origin xyz="0 0 -0.04519" rpy="0 0 0"/>
  </joint>
  <joint name="RHipYawPitch" type="revolute">
    <parent link="torso"/>
    <child link="RPelvis"/>
    <origin xyz="0 -0.05 -0.085" rpy="0 0 0"/>
    <axis xyz="0 0.707106781 0.707106781"/>
    <limit lower="-1.14529" upper="0.740718" effort="13.6884" velocity="4.31780411"/>
    <mimic joint="LHipYawPitch" multiplier="1" offset="0"/>
  </joint>
  <joint name="RHipRoll" type="revolute">
    <parent link="RPelvis"/>
    <child link="RHip"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.79046" upper="0.379435" effort="13.6884" velocity="4.31780411"/>
  </joint>
  <joint name="RHipPitch" type="revolute">
    <parent link="RHip"/>
    <child link="RThigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.53589" upper="0.48398" effort="8.8978" velocity="6.64252172"/>
  </joint>
  <joint name="RKneePitch" type="revolute">
    <parent link="RThigh"/>
    <child link="RTibia"/>
    <origin xyz="0 0 -0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.0923279" upper="2.11255" effort="8.8978" velocity="6.64252172"/>
  </joint>
  <joint name="RAnklePitch" type="revolute">
    <parent link="RTibia"/>
    <child link="RAnklePitchLink"/>
    <origin xyz="0 0 -0.1029" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.1863" upper="0.932006" effort="8.8978" velocity="6.64252172"/>
  </joint>
  <joint name="RAnkleRoll" type="revolute">
    <parent link="RAnklePitchLink"/>
    <child link="RFoot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.768992" upper="0.397761" effort="13.6884" velocity="4.31780411"/>
  </joint>
  <joint name="RSoleFrame" type="fixed">
    <parent link="RFoot"/>
    <child link="RSole"/>
    <origin xyz="0 0 -0.04519" rpy="0 0 0"/>
  </joint>
</robot>
