<launch>
  <!-- The Move environment on the ROS graph: sim_node, robot_state_publisher on the URDF and, with
       rviz:=true, rviz. mode:=lockstep waits for an action per step (driver:=true answers with a
       seeded random sequence); mode:=paced runs at pace steps per second holding the latest action
       (by hand: rostopic pub /command std_msgs/Float64MultiArray "data: [0.5, ...12 values]"; refused
       while a node answers the steps by Action, e.g. a learner). Each step says what was applied to
       reach it (EnvStep.applied_by, applied_action). Frames (REP 105): the sim sends odom -> base_link,
       robot_state_publisher the rest; odom is the world-fixed frame (quadruped_sim/doc/ros.md).
       While it runs, rosrun dynamic_reconfigure dynparam set /sim pace 100 (pace, publish_rate at
       once; episode_steps from the next episode on, refused while a node drives it by Action).
       The arguments below, each with its doc: roslaunch with the ros-args option, e.g. on this file. -->
  <arg name="task" default="walk" doc="walk | run"/>
  <arg name="seed" default="0" doc="base of the episode seed sequence"/>
  <arg name="mode" default="lockstep" doc="lockstep (one step per action) | paced (pace steps per second, the latest action held)"/>
  <arg name="pace" default="33.333" doc="paced: environment steps per second (the paper's 1000 per 30 s)"/>
  <arg name="episode_steps" default="1000" doc="environment steps per episode"/>
  <arg name="action_space" default="canonical" doc="canonical: actions in [-1, 1] span each actuator's range | raw: clipped to it"/>
  <arg name="publish_rate" default="0" doc="Hz (wall) of joint_states, tf, odom, imu, feet; 0: every step"/>
  <arg name="visual" default="true" doc="the robot topics (joint_states, tf, odom, imu, feet) and robot_state_publisher; false: only step and /clock (headless training)"/>
  <arg name="idle_rate" default="5" doc="Hz (wall): while a lockstep sim waits for an action, /clock, joint_states and tf again (the clock moved on), so rviz draws the robot; while paused, /clock again at the paused step; 0: never"/>
  <arg name="clock_runs_while_paused" default="false" doc="false: sim time stands still while paused (/clock at the paused step, the frozen robot sent to a viewer that connects then); true: it moves on at idle_rate as while waiting"/>
  <arg name="rviz" default="false" doc="open rviz on the robot (rviz/sim.rviz)"/>
  <arg name="driver" default="false" doc="lockstep: lockstep_driver answers every step with seeded random actions"/>
  <arg name="driver_seed" default="0" doc="driver: seed of its action sequence"/>
  <arg name="driver_rate" default="0" doc="driver: answers per second at most; 0: no limit"/>
  <arg name="ns" default="/" doc="namespace of this sim, global (side-by-side sims, e.g. a); /: the root namespace"/>
  <arg name="frame_prefix" default="none" doc="prefix of the robot's tf frames, e.g. a/; none: no prefix"/>
  <arg name="use_sim_time" default="true" doc="rviz and robot_state_publisher follow /clock"/>
  <arg name="publish_clock" default="true" doc="publish /clock (only one sim per master should)"/>
  <arg name="wait_for_subscribers" default="0" doc="hold the first step until this many listen to step (a recorder)"/>
  <arg name="respawn" default="false" doc="restart a sim that dies (else the launch ends with it)"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group ns="$(eval '/' + arg('ns').strip('/'))">
    <param name="robot_description" textfile="$(find quadruped_sim)/urdf/quadruped.urdf"/>

    <node name="sim" pkg="quadruped_sim" type="sim_node" output="screen"
          required="$(eval not arg('respawn'))" respawn="$(arg respawn)">
      <param name="task" value="$(arg task)"/>
      <param name="seed" value="$(arg seed)"/>
      <param name="mode" value="$(arg mode)"/>
      <param name="pace" value="$(arg pace)"/>
      <param name="episode_steps" value="$(arg episode_steps)"/>
      <param name="action_space" value="$(arg action_space)"/>
      <param name="publish_rate" value="$(arg publish_rate)"/>
      <param name="publish_clock" value="$(arg publish_clock)"/>
      <param name="publish_robot" value="$(arg visual)"/>
      <param name="idle_rate" type="double" value="$(eval arg('idle_rate') if arg('visual') else 0)"/>
      <param name="clock_runs_while_paused" value="$(arg clock_runs_while_paused)"/>
      <param name="frame_prefix" type="str" value="$(eval '' if arg('frame_prefix') == 'none' else arg('frame_prefix'))"/>
      <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
    </node>

    <node if="$(arg visual)" name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
      <!-- Debian's robot_state_publisher 1.15 prefixes with tf_prefix + "/" -->
      <param name="tf_prefix" type="str" value="$(eval '' if arg('frame_prefix') == 'none' else arg('frame_prefix').rstrip('/'))"/>
    </node>

    <node if="$(arg driver)" name="driver" pkg="quadruped_sim" type="lockstep_driver" output="screen">
      <param name="seed" value="$(arg driver_seed)"/>
      <param name="max_rate" value="$(arg driver_rate)"/>
      <!-- the sim and, when the sim waits for a recorder too, the recorder -->
      <param name="wait_for_subscribers" value="$(eval max(1, int(arg('wait_for_subscribers'))))"/>
    </node>

    <node if="$(arg rviz)" name="rviz" pkg="rviz" type="rviz" args="-d $(find quadruped_launch)/rviz/sim.rviz"/>
  </group>
</launch>
