<launch>
  <!-- The robot and its sagittal mirror image side by side: the sim bring-up (sim.launch), the
       symmetry_node (mirror map on mirror_map, mirrored joint states, odom -> mirrored/base_link: the
       twin beside the robot wherever it goes) and a second robot_state_publisher that draws the
       mirrored twin under the tf prefix mirrored/.
       rviz:=true opens rviz/mirror.rviz (both robots, fixed frame odom). twin:=false keeps only
       the mirror map (headless training). -->
  <arg name="task" default="walk" doc="walk | run"/>
  <arg name="seed" default="0" doc="base of the sim's episode seed sequence"/>
  <arg name="mode" default="paced" doc="the sim's mode: paced (moves in real time with no learner attached) | lockstep"/>
  <arg name="driver" default="false" doc="lockstep: answer every step with random actions"/>
  <arg name="rviz" default="false" doc="open rviz on both robots (rviz/mirror.rviz)"/>
  <arg name="offset_y" default="1.5" doc="m: the twin's torso stands this far beside the robot's along +y (the mirror plane goes through the robot's torso); further while the robot reaches toward it, so the two never meet"/>
  <arg name="sim" default="true" doc="start a sim (sim.launch); false: robot_description and joint_states come from elsewhere"/>
  <arg name="twin" default="true" doc="publish the mirrored twin (mirrored joint states, tf, its robot_state_publisher); false: the mirror map only"/>

  <include if="$(arg sim)" file="$(find quadruped_launch)/launch/sim.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="driver" value="$(arg driver)"/>
    <arg name="rviz" value="false"/>
  </include>

  <node name="symmetry" pkg="quadruped_symmetry" type="symmetry_node" output="screen" required="true">
    <param name="offset_y" value="$(arg offset_y)"/>
    <param name="publish_twin" value="$(arg twin)"/>
  </node>

  <!-- Robot_state_publisher 1.15 (Debian's) prefixes its frames with the tf_prefix parameter. -->
  <node if="$(arg twin)" name="mirrored_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
    <remap from="joint_states" to="mirrored/joint_states"/>
    <param name="tf_prefix" value="mirrored"/>
  </node>

  <node if="$(arg rviz)" name="rviz_mirror" pkg="rviz" type="rviz" args="-d $(find quadruped_launch)/rviz/mirror.rviz"/>
</launch>
