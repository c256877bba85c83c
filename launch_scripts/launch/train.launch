<launch>
  <!-- MPO training through the ROS graph: the sim(s) (sim.launch), the symmetry node
       (symmetry.launch: the mirror map, and the mirrored twin for rviz) and the learner
       (quadruped_mpo learner_node, the same Agent as the in-process runner train_move).
       mode:=lockstep  the sim waits for each action; the learner runs its gradient steps between
                       step and action (deterministic: same seed, same curve as train_move).
       mode:=pipelined the sim waits for each action as in lockstep; the learner answers at once and
                       runs the gradient steps due on a worker while the sim steps on (its policy one
                       round of updates behind lockstep's; deterministic, its own curve).
       mode:=free      the sim runs paced at `pace` steps per second; a learner thread steps
                       continuously (the paper's data-limited regime).
       The default is a short run that ends on its own: after max_environment_steps the learner
       saves its checkpoint and curve and exits, and (required) roslaunch with it.
       Scale-out: num_sims sims here (sim 0 in the root namespace, sim1.. in namespaces), plus
       remote_sims: namespaces of sims launched on other machines under this master, e.g.
       remote_sims:=sim4,sim5 and there `roslaunch quadruped_launch sim.launch ns:=sim4 publish_clock:=false`.
       Headless (the default) starts only what the learner needs: the sims' bundled steps and
       /clock and the mirror map; rviz:=true (or visual:=true) adds the robot topics, the
       robot_state_publishers and the mirrored twin.
       The arguments are the graph's and the run's; the learner's hyper-parameters and its other
       private parameters come from config:=FILE.yaml (learner.launch). -->
  <arg name="task" default="walk" doc="walk | run"/>
  <arg name="seed" default="0" doc="learner and episode seeds (sim k: seed + k)"/>
  <arg name="condition" default="normal" doc="normal (MPO) | augmented (mirrored data, the paper's) | mirror_loss (a mirror penalty on the policy mean) | equivariant (a symmetrised policy and critic)"/>
  <arg name="mode" default="lockstep" doc="lockstep (the sim waits for each action: deterministic) | pipelined (lockstep, the updates overlapping the sim's steps: deterministic) | free (paced sims, a learner thread)"/>
  <arg name="pace" default="33.333" doc="free: sim steps per second (1000 per 30 s)"/>
  <arg name="rviz" default="false" doc="open rviz on the robot and its mirror image as they learn (implies visual)"/>
  <arg name="num_sims" default="1" doc="1 to 4 sims on this machine (more: remote_sims)"/>
  <arg name="remote_sims" default="none" doc="comma-separated namespaces of sims launched elsewhere under this master; none: no remote sims"/>
  <arg name="episode_steps" default="1000" doc="environment steps per episode"/>
  <arg name="max_environment_steps" default="20000" doc="stop after the episode that reaches this many env steps; 0: until Ctrl-C"/>
  <arg name="output_dir" default="$(eval (optenv('ROS_HOME', '') or env('HOME') + '/.ros') + '/quadruped_train')" doc="checkpoint, learning curve, configuration and done file; default: quadruped_train under ROS_HOME (~/.ros when unset)"/>
  <arg name="resume" default="none" doc="none: afresh | auto: output_dir's checkpoint if any | a checkpoint file"/>
  <arg name="overwrite" default="false" doc="resume none: replace the run output_dir holds (false: such a directory is refused)"/>
  <arg name="config" default="none" doc="YAML file of learner parameters (a preset such as quadruped_launch config/paper.yaml, or your own), loaded into the learner's private namespace (none: no file)"/>
  <arg name="action_space" default="canonical" doc="canonical: the policy's [-1, 1] spans each actuator's range | raw: clipped"/>
  <arg name="publish_rate" default="30" doc="visual: Hz (wall) of the sims' robot topics and tf"/>
  <arg name="required" default="true" doc="the learner's exit ends the launch (roslaunch itself exits 0 then; roslaunch_checked.py exits 1 when the learner failed)"/>
  <!-- record:=true: the learner itself writes every step it trains on and every action it sends to
       the bag (lossless under load), with its options and robot_description, for train_from_bag
       (offline training: rosrun quadruped_mpo train_from_bag with the bag and an output directory). -->
  <arg name="record" default="false" doc="the learner records every step it trains on and every action it sends to bag, with its options"/>
  <arg name="bag" default="$(arg output_dir)/training.bag" doc="record: the bag's path"/>
  <arg name="visual" default="$(arg rviz)" doc="the sims' robot topics (joint_states, tf, odom, ...), the robot_state_publishers and the mirrored twin; default: with rviz"/>
  <!-- record_viz: the bag also holds /clock, tf (the robot and its twin) and the joint states, so
       that rosbag play with its clock option and rviz (use_sim_time) replay the run. Default: with
       visual, whose robot topics are published anyway; a headless run's bag stays the training data
       alone (record_viz:=true turns the robot topics on for it). -->
  <arg name="record_viz" default="$(arg visual)" doc="record: the bag also holds /clock, /tf, /tf_static and joint_states for a replay in rviz (turns visual on); default: with visual"/>
  <arg name="visual_on" value="$(eval arg('visual') or (arg('record') and arg('record_viz')))"/>

  <!-- Refused at start-up in one line, naming the argument: this file starts sims 1 to 4 only. (An
       exception raised in a group's condition reaches roslaunch as a plain "Value error: <message>";
       one raised in an arg's value would come wrapped in that tag's XML.) -->
  <group if="$(eval str(arg('num_sims')).isdigit() and 1 &lt;= int(arg('num_sims')) &lt;= 4 or (x for x in ()).throw(ValueError('num_sims:=%s is not supported: train.launch starts 1 to 4 sims on this machine (more: remote_sims)' % arg('num_sims'))))"/>

  <arg name="sim_mode" value="$(eval 'paced' if arg('mode') == 'free' else 'lockstep')"/>
  <!-- sim 0 is in the root namespace (drawn with its mirror image); sim1, sim2, sim3 beside it
       (root: the root namespace, as learner.launch's sim_namespaces has it) -->
  <arg name="sim_namespaces" value="$(eval ','.join(['root'] + ['sim%d' % i for i in range(1, int(arg('num_sims')))] + [s for s in str(arg('remote_sims')).split(',') if s and s != 'none']))"/>

  <include file="$(find quadruped_launch)/launch/sim.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="mode" value="$(arg sim_mode)"/>
    <arg name="pace" value="$(arg pace)"/>
    <arg name="episode_steps" value="$(arg episode_steps)"/>
    <arg name="action_space" value="$(arg action_space)"/>
    <arg name="publish_rate" value="$(arg publish_rate)"/>
    <arg name="visual" value="$(arg visual_on)"/>
  </include>
  <include if="$(eval int(arg('num_sims')) >= 2)" file="$(find quadruped_launch)/launch/sim.launch">
    <arg name="ns" value="sim1"/> <arg name="frame_prefix" value="sim1/"/> <arg name="publish_clock" value="false"/>
    <arg name="task" value="$(arg task)"/> <arg name="seed" value="$(eval int(arg('seed')) + 1)"/>
    <arg name="mode" value="$(arg sim_mode)"/> <arg name="pace" value="$(arg pace)"/>
    <arg name="episode_steps" value="$(arg episode_steps)"/> <arg name="publish_rate" value="$(arg publish_rate)"/>
    <arg name="action_space" value="$(arg action_space)"/> <arg name="visual" value="$(arg visual_on)"/>
  </include>
  <include if="$(eval int(arg('num_sims')) >= 3)" file="$(find quadruped_launch)/launch/sim.launch">
    <arg name="ns" value="sim2"/> <arg name="frame_prefix" value="sim2/"/> <arg name="publish_clock" value="false"/>
    <arg name="task" value="$(arg task)"/> <arg name="seed" value="$(eval int(arg('seed')) + 2)"/>
    <arg name="mode" value="$(arg sim_mode)"/> <arg name="pace" value="$(arg pace)"/>
    <arg name="episode_steps" value="$(arg episode_steps)"/> <arg name="publish_rate" value="$(arg publish_rate)"/>
    <arg name="action_space" value="$(arg action_space)"/> <arg name="visual" value="$(arg visual_on)"/>
  </include>
  <include if="$(eval int(arg('num_sims')) >= 4)" file="$(find quadruped_launch)/launch/sim.launch">
    <arg name="ns" value="sim3"/> <arg name="frame_prefix" value="sim3/"/> <arg name="publish_clock" value="false"/>
    <arg name="task" value="$(arg task)"/> <arg name="seed" value="$(eval int(arg('seed')) + 3)"/>
    <arg name="mode" value="$(arg sim_mode)"/> <arg name="pace" value="$(arg pace)"/>
    <arg name="episode_steps" value="$(arg episode_steps)"/> <arg name="publish_rate" value="$(arg publish_rate)"/>
    <arg name="action_space" value="$(arg action_space)"/> <arg name="visual" value="$(arg visual_on)"/>
  </include>

  <!-- The mirror map for the learner; visual: the mirrored twin of sim 0 beside it. -->
  <include file="$(find quadruped_launch)/launch/symmetry.launch">
    <arg name="sim" value="false"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="twin" value="$(arg visual_on)"/>
  </include>

  <include file="$(find quadruped_launch)/launch/learner.launch">
    <arg name="seed" value="$(arg seed)"/>
    <arg name="condition" value="$(arg condition)"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="sim_namespaces" value="$(arg sim_namespaces)"/>
    <arg name="max_environment_steps" value="$(arg max_environment_steps)"/>
    <arg name="output_dir" value="$(arg output_dir)"/>
    <arg name="resume" value="$(arg resume)"/>
    <arg name="overwrite" value="$(arg overwrite)"/>
    <arg name="config" value="$(arg config)"/>
    <arg name="required" value="$(arg required)"/>
    <arg name="record_bag" value="$(eval arg('bag') if arg('record') else 'none')"/>
    <arg name="record_topics" value="$(eval '/clock,/tf,/tf_static,joint_states,mirrored/joint_states' if arg('record') and arg('record_viz') else 'none')"/>
  </include>
</launch>
