<?xml version="1.0"?>
<!-- The quadruped of the Move tasks, the same robot as quadruped_sim/models/quadruped.xml (MJCF), for rviz
     and for deriving the sagittal mirror from joint names and axes. URDF has one joint per link, so each hip
     is split in two links at the same place: hip_L (after the yaw joint) and thigh_L (after the pitch joint).
     Inertials are MuJoCo's compiled body inertias (mass, centre of mass and full inertia tensor in the body
     frame); the torso ellipsoid is drawn with a scaled unit-sphere mesh and collides as a sphere of equal volume.
     The root link base_link (REP 105's base frame, the sim's odom -> base_link) is massless and fixed to the
     torso where MuJoCo's free joint is: KDL (robot_state_publisher) takes no inertia on the root link.
     test_model_consistency checks joints, limits, link positions and inertials against the MJCF. -->
<robot name="quadruped">
  <material name="body"><color rgba="0.7 0.5 0.3 1"/></material>
  <material name="toe"><color rgba="0.7 0.4 0.2 1"/></material>
  <material name="eye"><color rgba="1 1 1 1"/></material>

  <link name="base_link"/>
  <joint name="base_link_to_torso" type="fixed">
    <parent link="base_link"/>
    <child link="torso"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>

  <link name="torso">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="67.85840131753953"/>
      <inertia ixx="1.5322427017500437" ixy="0" ixz="0" iyy="1.7643184342560287" iyz="0" izz="2.210826714925439"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://quadruped_sim/urdf/meshes/unit_sphere.stl" scale="0.3 0.27 0.2"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.25303"/></geometry>
    </collision>
    <visual>
      <origin xyz="0.20500000000000002 0.07 0.1" rpy="0 1.7590178320996674 0"/>
      <geometry><cylinder radius="0.05" length="0.21377558326431947"/></geometry>
      <material name="eye"/>
    </visual>
    <visual>
      <origin xyz="0.20500000000000002 -0.07 0.1" rpy="0 1.7590178320996674 0"/>
      <geometry><cylinder radius="0.05" length="0.21377558326431947"/></geometry>
      <material name="eye"/>
    </visual>
  </link>

  <!-- leg front_left: hip at 0.2 0.2 0, turned 45 deg about z -->
  <joint name="yaw_front_left" type="revolute">
    <parent link="torso"/>
    <child link="hip_front_left"/>
    <origin xyz="0.2 0.2 0" rpy="0 0 0.7853981633974483"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="hip_front_left"/>
  <joint name="pitch_front_left" type="revolute">
    <parent link="hip_front_left"/>
    <child link="thigh_front_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658503988659" upper="1.0471975511965976" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="thigh_front_left">
    <inertial>
      <origin xyz="0.15 0 0.055" rpy="0 0 0"/>
      <mass value="4.284605324198986"/>
      <inertia ixx="0.020116394011434276" ixy="0" ixz="-0.019341677348590165" iyy="0.07286642314395292" iyz="0" izz="0.0657744747828032"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_front_left" type="revolute">
    <parent link="thigh_front_left"/>
    <child link="knee_front_left"/>
    <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="knee_front_left">
    <inertial>
      <origin xyz="0.125 0 -0.125" rpy="0 0 0"/>
      <mass value="2.9215708067096187"/>
      <inertia ixx="0.028375901527079268" ixy="0" ixz="0.02244709389814048" iyy="0.05082299542521975" iyz="0" izz="0.028375901527079278"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="ankle_front_left" type="revolute">
    <parent link="knee_front_left"/>
    <child link="ankle_front_left"/>
    <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7853981633974483" upper="0.9599310885968813" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="ankle_front_left">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.5363697072993086"/>
      <inertia ixx="0.014748377045503972" ixy="0" ixz="0" iyy="0.014748377045503972" iyz="0" izz="0.002218351549279102"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <joint name="toe_mount_front_left" type="fixed">
    <parent link="ankle_front_left"/>
    <child link="toe_front_left"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
  </joint>
  <link name="toe_front_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0723302924253162"/>
      <inertia ixx="0.0027451655486088094" ixy="0" ixz="0" iyy="0.0027451655486088094" iyz="0" izz="0.0027451655486088094"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="toe"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <!-- leg front_right: hip at 0.2 -0.2 0, turned -45 deg about z -->
  <joint name="yaw_front_right" type="revolute">
    <parent link="torso"/>
    <child link="hip_front_right"/>
    <origin xyz="0.2 -0.2 0" rpy="0 0 -0.7853981633974483"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="hip_front_right"/>
  <joint name="pitch_front_right" type="revolute">
    <parent link="hip_front_right"/>
    <child link="thigh_front_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658503988659" upper="1.0471975511965976" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="thigh_front_right">
    <inertial>
      <origin xyz="0.15 0 0.055" rpy="0 0 0"/>
      <mass value="4.284605324198986"/>
      <inertia ixx="0.020116394011434276" ixy="0" ixz="-0.019341677348590165" iyy="0.07286642314395292" iyz="0" izz="0.0657744747828032"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_front_right" type="revolute">
    <parent link="thigh_front_right"/>
    <child link="knee_front_right"/>
    <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="knee_front_right">
    <inertial>
      <origin xyz="0.125 0 -0.125" rpy="0 0 0"/>
      <mass value="2.9215708067096187"/>
      <inertia ixx="0.028375901527079268" ixy="0" ixz="0.02244709389814048" iyy="0.05082299542521975" iyz="0" izz="0.028375901527079278"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="ankle_front_right" type="revolute">
    <parent link="knee_front_right"/>
    <child link="ankle_front_right"/>
    <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7853981633974483" upper="0.9599310885968813" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="ankle_front_right">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.5363697072993086"/>
      <inertia ixx="0.014748377045503972" ixy="0" ixz="0" iyy="0.014748377045503972" iyz="0" izz="0.002218351549279102"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <joint name="toe_mount_front_right" type="fixed">
    <parent link="ankle_front_right"/>
    <child link="toe_front_right"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
  </joint>
  <link name="toe_front_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0723302924253162"/>
      <inertia ixx="0.0027451655486088094" ixy="0" ixz="0" iyy="0.0027451655486088094" iyz="0" izz="0.0027451655486088094"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="toe"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <!-- leg back_right: hip at -0.2 -0.2 0, turned -135 deg about z -->
  <joint name="yaw_back_right" type="revolute">
    <parent link="torso"/>
    <child link="hip_back_right"/>
    <origin xyz="-0.2 -0.2 0" rpy="0 0 -2.356194490192345"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="hip_back_right"/>
  <joint name="pitch_back_right" type="revolute">
    <parent link="hip_back_right"/>
    <child link="thigh_back_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658503988659" upper="1.0471975511965976" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="thigh_back_right">
    <inertial>
      <origin xyz="0.15 0 0.055" rpy="0 0 0"/>
      <mass value="4.284605324198986"/>
      <inertia ixx="0.020116394011434276" ixy="0" ixz="-0.019341677348590165" iyy="0.07286642314395292" iyz="0" izz="0.0657744747828032"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_back_right" type="revolute">
    <parent link="thigh_back_right"/>
    <child link="knee_back_right"/>
    <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="knee_back_right">
    <inertial>
      <origin xyz="0.125 0 -0.125" rpy="0 0 0"/>
      <mass value="2.9215708067096187"/>
      <inertia ixx="0.028375901527079268" ixy="0" ixz="0.02244709389814048" iyy="0.05082299542521975" iyz="0" izz="0.028375901527079278"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="ankle_back_right" type="revolute">
    <parent link="knee_back_right"/>
    <child link="ankle_back_right"/>
    <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7853981633974483" upper="0.9599310885968813" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="ankle_back_right">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.5363697072993086"/>
      <inertia ixx="0.014748377045503972" ixy="0" ixz="0" iyy="0.014748377045503972" iyz="0" izz="0.002218351549279102"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <joint name="toe_mount_back_right" type="fixed">
    <parent link="ankle_back_right"/>
    <child link="toe_back_right"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
  </joint>
  <link name="toe_back_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0723302924253162"/>
      <inertia ixx="0.0027451655486088094" ixy="0" ixz="0" iyy="0.0027451655486088094" iyz="0" izz="0.0027451655486088094"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="toe"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

  <!-- leg back_left: hip at -0.2 0.2 0, turned 135 deg about z -->
  <joint name="yaw_back_left" type="revolute">
    <parent link="torso"/>
    <child link="hip_back_left"/>
    <origin xyz="-0.2 0.2 0" rpy="0 0 2.356194490192345"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="hip_back_left"/>
  <joint name="pitch_back_left" type="revolute">
    <parent link="hip_back_left"/>
    <child link="thigh_back_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658503988659" upper="1.0471975511965976" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="thigh_back_left">
    <inertial>
      <origin xyz="0.15 0 0.055" rpy="0 0 0"/>
      <mass value="4.284605324198986"/>
      <inertia ixx="0.020116394011434276" ixy="0" ixz="-0.019341677348590165" iyy="0.07286642314395292" iyz="0" izz="0.0657744747828032"/>
    </inertial>
    <visual>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0.055" rpy="0 1.219351532791345 0"/>
      <geometry><cylinder radius="0.08" length="0.3195309061734091"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>
  <joint name="knee_back_left" type="revolute">
    <parent link="thigh_back_left"/>
    <child link="knee_back_left"/>
    <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="knee_back_left">
    <inertial>
      <origin xyz="0.125 0 -0.125" rpy="0 0 0"/>
      <mass value="2.9215708067096187"/>
      <inertia ixx="0.028375901527079268" ixy="0" ixz="0.02244709389814048" iyy="0.05082299542521975" iyz="0" izz="0.028375901527079278"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0.125 0 -0.125" rpy="0 2.356194490192345 0"/>
      <geometry><cylinder radius="0.065" length="0.3535533905932738"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.065"/></geometry>
    </collision>
  </link>
  <joint name="ankle_back_left" type="revolute">
    <parent link="knee_back_left"/>
    <child link="ankle_back_left"/>
    <origin xyz="0.25 0 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7853981633974483" upper="0.9599310885968813" effort="2000" velocity="30"/>
    <dynamics damping="30"/>
  </joint>
  <link name="ankle_back_left">
    <inertial>
      <origin xyz="0 0 -0.125" rpy="0 0 0"/>
      <mass value="1.5363697072993086"/>
      <inertia ixx="0.014748377045503972" ixy="0" ixz="0" iyy="0.014748377045503972" iyz="0" izz="0.002218351549279102"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.125" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.055" length="0.25"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <joint name="toe_mount_back_left" type="fixed">
    <parent link="ankle_back_left"/>
    <child link="toe_back_left"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
  </joint>
  <link name="toe_back_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0723302924253162"/>
      <inertia ixx="0.0027451655486088094" ixy="0" ixz="0" iyy="0.0027451655486088094" iyz="0" izz="0.0027451655486088094"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
      <material name="toe"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.08"/></geometry>
    </collision>
  </link>

</robot>
