<launch>
  <!-- Plays a trained policy on the sim: the mean policy of any run's checkpoint (train_move, the
       learner node, train_from_bag), episode after episode from the fixed evaluation set's start
       states, each episode's return on screen; writes nothing into the run. rviz:=true draws the
       robot and its mirrored twin beside it (symmetry.launch, rviz/mirror.rviz).
         roslaunch quadruped_launch play.launch checkpoint:=DIR/checkpoint.bin rviz:=true -->
  <arg name="checkpoint" default="none" doc="a run's checkpoint.bin (its settings.yaml beside it gives the config); must be given"/>
  <arg name="task" default="none" doc="walk | run; none takes the run's (a learner node's run does not record its sim's task)"/>
  <arg name="episodes" default="0" doc="episodes to play, then stop (0: until Ctrl-C)"/>
  <arg name="mode" default="paced" doc="paced: at the pace below | lockstep: as fast as the player answers"/>
  <arg name="pace" default="50" doc="paced: steps per second; 50 is real time (the Move task's 0.02 s control step)"/>
  <arg name="episode_steps" default="1000" doc="steps per episode"/>
  <arg name="action_space" default="canonical" doc="the run's action space: canonical | raw"/>
  <arg name="rviz" default="false" doc="draw the robot and its mirrored twin beside it in rviz"/>
  <arg name="offset_y" default="1.5" doc="rviz: m, the twin stands this far beside the robot (further while the robot reaches toward it)"/>

  <include file="$(find quadruped_launch)/launch/sim.launch">
    <arg name="task" value="$(eval 'walk' if arg('task') == 'none' else arg('task'))"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="pace" value="$(arg pace)"/>
    <arg name="episode_steps" value="$(arg episode_steps)"/>
    <arg name="action_space" value="$(arg action_space)"/>
    <arg name="rviz" value="false"/>
  </include>
  <!-- rviz: the mirrored twin and rviz on both robots (the sim above is the one mirrored). -->
  <include if="$(arg rviz)" file="$(find quadruped_launch)/launch/symmetry.launch">
    <arg name="sim" value="false"/>
    <arg name="rviz" value="true"/>
    <arg name="twin" value="true"/>
    <arg name="offset_y" value="$(arg offset_y)"/>
  </include>
  <node name="policy_player" pkg="quadruped_mpo" type="policy_player" output="screen" required="true">
    <param name="checkpoint" value="$(eval '' if arg('checkpoint') == 'none' else arg('checkpoint'))"/>
    <param name="task" value="$(eval '' if arg('task') == 'none' else arg('task'))"/>
    <param name="episodes" value="$(arg episodes)"/>
  </node>
</launch>
