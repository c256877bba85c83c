<launch>
  <!-- The MPO learner alone (quadruped_mpo learner_node), for a learner machine of a scale-out
       (the sims run elsewhere under the same master) or under train.launch. The arguments are the
       graph's and the run's; every other private parameter of the node (the hyper-parameters, the
       batch size, threads, the statistics period, ...) comes from config:=FILE.yaml, loaded into
       the learner's private namespace, or keeps the node's default: `rosrun quadruped_mpo
       learner_node -h` lists them all with their defaults; the presets are
       $(find quadruped_launch)/config/{default,paper}.yaml. The arguments win over the file. -->
  <arg name="seed" default="0" doc="learner and episode seeds"/>
  <arg name="condition" default="normal" doc="normal (MPO) | augmented (mirrored data, the paper's) | mirror_loss (a mirror penalty on the policy mean) | equivariant (a symmetrised policy and critic)"/>
  <arg name="mode" default="lockstep" doc="lockstep (gradient steps between step and action) | pipelined (the same gradient steps on a worker, overlapping the sim's next steps) | free (a learner thread beside paced sims)"/>
  <arg name="sim_namespaces" default="root" doc="comma-separated namespaces of the sims; root: the root namespace's sim (e.g. root,sim1)"/>
  <arg name="max_environment_steps" default="0" doc="stop after the episode that reaches this many env steps; 0: until Ctrl-C"/>
  <arg name="output_dir" default="$(eval (optenv('ROS_HOME', '') or env('HOME') + '/.ros') + '/quadruped_train')" doc="checkpoint, learning curve, settings and done file; default: quadruped_train under ROS_HOME (~/.ros when unset)"/>
  <arg name="resume" default="none" doc="none: afresh | auto: output_dir's checkpoint if any | a checkpoint file"/>
  <arg name="overwrite" default="false" doc="resume none: replace the run output_dir holds (false: such a directory is refused)"/>
  <arg name="config" default="none" doc="YAML file of learner parameters (a preset such as quadruped_launch config/paper.yaml, or your own), loaded into ~ (none: no file)"/>
  <arg name="required" default="true" doc="the learner's exit ends the launch (roslaunch itself exits 0 then; roslaunch_checked.py exits 1 when the learner failed)"/>
  <arg name="record_bag" default="none" doc="the learner records every step and action it handles to this bag (none: no recording)"/>
  <arg name="record_topics" default="none" doc="record_bag: comma-separated topics the learner records too, as they arrive (any type, e.g. /clock,/tf,/tf_static,joint_states for a replay in rviz); none: no others"/>

  <node name="learner" pkg="quadruped_mpo" type="learner_node" output="screen" required="$(arg required)">
    <rosparam if="$(eval arg('config') not in ('', 'none'))" command="load" file="$(arg config)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="condition" value="$(arg condition)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="sim_namespaces" type="str" value="$(eval ','.join(['' if s == 'root' else s for s in arg('sim_namespaces').split(',')]))"/>
    <param name="max_environment_steps" value="$(arg max_environment_steps)"/>
    <param name="checkpoint_dir" value="$(arg output_dir)"/>
    <param name="resume" type="str" value="$(eval '' if arg('resume') in ('', 'none') else arg('resume'))"/>
    <param name="overwrite" value="$(arg overwrite)"/>
    <param name="record_bag" value="$(eval '' if arg('record_bag') == 'none' else arg('record_bag'))"/>
    <param name="record_topics" type="str" value="$(eval '' if arg('record_topics') == 'none' else arg('record_topics'))"/>
  </node>
</launch>
