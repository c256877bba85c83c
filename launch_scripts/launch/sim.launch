<launch>
  <!-- The Move environment on the ROS graph: sim_node, robot_state_publisher on the URDF and, with
       rviz:=true, rviz. mode:=lockstep waits for an action per step (driver:=true answers with a
       seeded random sequence); mode:=paced runs at pace steps per second holding the latest action. -->
  <arg name="task" default="walk"/>                 <!-- walk | run -->
  <arg name="seed" default="0"/>                    <!-- base of the episode seed sequence -->
  <arg name="mode" default="lockstep"/>             <!-- lockstep | paced -->
  <arg name="pace" default="33.333"/>               <!-- paced: steps per second (1000 steps per 30 s) -->
  <arg name="episode_steps" default="1000"/>
  <arg name="action_space" default="canonical" doc="canonical: actions in [-1, 1] span each actuator's range | raw: clipped to it"/>
  <arg name="publish_rate" default="0"/>            <!-- Hz of joint_states, tf, imu, feet; 0: every step -->
  <arg name="rviz" default="false"/>
  <arg name="driver" default="false"/>              <!-- lockstep_driver answers every step -->
  <arg name="driver_seed" default="0"/>
  <arg name="driver_rate" default="0"/>             <!-- driver: answers per second at most; 0: no limit -->
  <arg name="ns" default=""/>                       <!-- namespace of this sim (side-by-side sims); global -->
  <arg name="frame_prefix" default=""/>             <!-- prefix of the robot's tf frames, e.g. a/ -->
  <arg name="use_sim_time" default="true"/>         <!-- rviz and robot_state_publisher follow /clock -->
  <arg name="publish_clock" default="true"/>        <!-- only one sim per master should publish /clock -->
  <arg name="wait_for_subscribers" default="0"/>    <!-- hold the first step until this many listen -->
  <arg name="respawn" default="false"/>             <!-- restart a sim that dies (else the launch ends with it) -->

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <group ns="/$(arg ns)">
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
      <param name="frame_prefix" value="$(arg frame_prefix)"/>
      <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
    </node>

    <node name="robot_state_publisher" pkg="robot_state_publisher" type="robot_state_publisher">
      <!-- Debian's robot_state_publisher 1.15 prefixes with tf_prefix + "/" -->
      <param name="tf_prefix" value="$(eval arg('frame_prefix').rstrip('/'))"/>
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
