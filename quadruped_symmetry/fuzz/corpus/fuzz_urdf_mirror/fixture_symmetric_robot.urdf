<?xml version="1.0"?>
<!-- A small mirror-symmetric robot: two yawed legs (yaw, pitch, knee), a tail that pitches and
     rolls, a neck that slides up and a pair of sliders along y, fixed eyes. Expected signs:
     yaw -1, pitch +1, knee +1, tail_pitch +1, tail_roll -1, neck_lift +1, slide (polar, along y) -1. -->
<robot name="symmetric_robot">
  <link name="torso"/>
  <link name="hip_front_left"/>
  <link name="thigh_front_left"/>
  <link name="shin_front_left"/>
  <link name="hip_front_right"/>
  <link name="thigh_front_right"/>
  <link name="shin_front_right"/>
  <link name="tail"/>
  <link name="tail_tip"/>
  <link name="neck"/>
  <link name="eye_left"/>
  <link name="eye_right"/>
  <link name="slider_left"/>
  <link name="slider_right"/>

  <joint name="yaw_front_left" type="revolute">
    <parent link="torso"/><child link="hip_front_left"/>
    <origin xyz="0.2 0.2 0" rpy="0 0 0.7853981633974483"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="0.8726646259971648" effort="100" velocity="10"/>
  </joint>
  <joint name="pitch_front_left" type="revolute">
    <parent link="hip_front_left"/><child link="thigh_front_left"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658503988659" upper="1.0471975511965976" effort="100" velocity="10"/>
  </joint>
  <joint name="knee_front_left" type="revolute">
    <parent link="thigh_front_left"/><child link="shin_front_left"/>
    <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="100" velocity="10"/>
  </joint>

  <joint name="yaw_front_right" type="revolute">
    <parent link="torso"/><child link="hip_front_right"/>
    <origin xyz="0.2 -0.2 0" rpy="0 0 -0.7853981633974483"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8726646259971648" upper="0.8726646259971648" effort="100" velocity="10"/>
  </joint>
  <joint name="pitch_front_right" type="revolute">
    <parent link="hip_front_right"/><child link="thigh_front_right"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658503988659" upper="1.0471975511965976" effort="100" velocity="10"/>
  </joint>
  <joint name="knee_front_right" type="revolute">
    <parent link="thigh_front_right"/><child link="shin_front_right"/>
    <origin xyz="0.3 0 0.11" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0471975511965976" upper="0.8726646259971648" effort="100" velocity="10"/>
  </joint>

  <joint name="tail_pitch" type="revolute">
    <parent link="torso"/><child link="tail"/>
    <origin xyz="-0.3 0 0.05" rpy="0 0 3.141592653589793"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.5" upper="0.9" effort="10" velocity="5"/>
  </joint>
  <joint name="tail_roll" type="continuous">
    <parent link="tail"/><child link="tail_tip"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="neck_lift" type="prismatic">
    <parent link="torso"/><child link="neck"/>
    <origin xyz="0.3 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.05" effort="50" velocity="1"/>
  </joint>
  <joint name="slide_left" type="prismatic">
    <parent link="torso"/><child link="slider_left"/>
    <origin xyz="0 0.25 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.02" upper="0.04" effort="50" velocity="1"/>
  </joint>
  <joint name="slide_right" type="prismatic">
    <parent link="torso"/><child link="slider_right"/>
    <origin xyz="0 -0.25 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0.02" effort="50" velocity="1"/>
  </joint>
  <joint name="eye_left_mount" type="fixed">
    <parent link="neck"/><child link="eye_left"/>
    <origin xyz="0.05 0.07 0.02" rpy="0 0 0"/>
  </joint>
  <joint name="eye_right_mount" type="fixed">
    <parent link="neck"/><child link="eye_right"/>
    <origin xyz="0.05 -0.07 0.02" rpy="0 0 0"/>
  </joint>
</robot>
