<launch>
  <!-- The MPO learner alone (quadruped_mpo learner_node), for a learner machine of a scale-out
       (the sims run elsewhere under the same master) or under train.launch. Every private
       parameter of the node has the project's default (or preset:=paper's); the arguments below set
       the common ones, config:=FILE.yaml any of them (e.g. num_samples: 20, epsilon: 0.1), loaded
       into the learner's private namespace (the arguments win over it). The defaults are those of
       train.launch and train_move: rosrun quadruped_mpo train_move with its help option. -->
  <arg name="seed" default="0" doc="learner and episode seeds"/>
  <arg name="condition" default="normal" doc="normal (MPO) | augmented (mirrored data, the paper's) | mirror_loss (a mirror penalty on the policy mean) | equivariant (a symmetrised policy and critic)"/>
  <arg name="batch" default="preset" doc="learner batch size"/>
  <arg name="mode" default="lockstep" doc="lockstep (gradient steps between step and action) | free (a learner thread beside paced sims)"/>
  <arg name="sim_namespaces" default="root" doc="comma-separated namespaces of the sims; root: the root namespace's sim (e.g. root,sim1)"/>
  <arg name="max_environment_steps" default="0" doc="stop after the episode that reaches this many env steps; 0: until Ctrl-C"/>
  <arg name="max_gradient_steps" default="0" doc="stop after this many gradient steps; 0: no limit"/>
  <arg name="output_dir" default="$(eval (optenv('ROS_HOME', '') or env('HOME') + '/.ros') + '/quadruped_train')" doc="checkpoint, learning curve, configuration and done file; default: quadruped_train under ROS_HOME (~/.ros when unset)"/>
  <arg name="resume" default="none" doc="none: afresh | auto: output_dir's checkpoint if any | a checkpoint file"/>
  <arg name="overwrite" default="false" doc="resume none: replace the run output_dir holds (false: such a directory is refused)"/>
  <arg name="checkpoint_every_steps" default="20000" doc="env steps between periodic checkpoints (0: only at the end)"/>
  <!-- The learner's hyper-parameters: "preset" leaves a field at the preset's value (presets.h;
       the defaults are in MpoConfig / AgentConfig and the README). -->
  <arg name="preset" default="default" doc="default (what the walk ablation picked) | paper (the paper's MPO)"/>
  <arg name="policy_layers" default="preset" doc="policy hidden sizes A,B,..."/>
  <arg name="critic_layers" default="preset" doc="critic hidden sizes A,B,..."/>
  <arg name="learning_rate" default="preset" doc="Adam rate of policy and critic"/>
  <arg name="epsilon_mean" default="preset" doc="M-step mean KL bound of each action dimension"/>
  <arg name="divide_epsilon_mean" default="preset" doc="true: compare each dimension's KL with epsilon_mean / 12"/>
  <arg name="target_update_period" default="preset" doc="learner steps between target copies"/>
  <arg name="init_stddev" default="preset" doc="initial policy stddev"/>
  <arg name="n_step" default="preset" doc="n-step return length"/>
  <arg name="exploration_correlation" default="preset" doc="AR(1) correlation of the exploration noise in [0, 1) (0: white)"/>
  <arg name="learner_steps_per_env_step" default="preset" doc="gradient steps per env step (0: samples_per_insert / batch)"/>
  <arg name="min_replay_size" default="preset" doc="transitions before learning starts"/>
  <arg name="evaluation_interval" default="preset" doc="training episodes between evaluation blocks (0: none)"/>
  <arg name="evaluation_episodes" default="preset" doc="episodes of a block, the first of one fixed set of start states"/>
  <arg name="learning" default="true" doc="false: act and store only, no gradient steps (benchmarks)"/>
  <arg name="threads" default="1" doc="threads of the learner's matrix products"/>
  <arg name="matmul_precision" default="float32" doc="float32 | bfloat16: the learner's large matrix products (bfloat16 needs a CPU with avx512_bf16)"/>
  <arg name="statistics_period" default="1.0" doc="s (wall) between periodic statistics messages; 0: one per episode only"/>
  <arg name="required" default="true" doc="the learner's exit ends the launch (roslaunch itself exits 0 then; roslaunch_checked.py exits 1 when the learner failed)"/>
  <arg name="wait_for_subscribers" default="0" doc="hold the first episode until this many listen to statistics"/>
  <arg name="record_bag" default="none" doc="the learner records every step and action it handles to this bag (none: no recording)"/>
  <arg name="record_topics" default="none" doc="record_bag: comma-separated topics the learner records too, as they arrive (any type, e.g. /clock,/tf,/tf_static,joint_states for a replay in rviz); none: no others"/>
  <arg name="action_subscribers" default="1" doc="... and this many to each sim's action topic (2: the sim and a recorder)"/>
  <arg name="config" default="none" doc="YAML file of further learner parameters, loaded into ~ (none: no file)"/>

  <!-- ~condition also takes mirror_loss (a mirror penalty on the policy mean, weighted by
       mirror_loss_weight) and equivariant (symmetrised policy and critic): README, MPO section. -->
  <arg name="mirror_loss_weight" default="preset" doc="weight of the mirror_loss condition's penalty"/>
  <node name="learner" pkg="quadruped_mpo" type="learner_node" output="screen" required="$(arg required)">
    <rosparam if="$(eval arg('config') not in ('', 'none'))" command="load" file="$(arg config)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="condition" value="$(arg condition)"/>
    <param if="$(eval arg('batch') != 'preset')" name="batch_size" type="int" value="$(arg batch)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="sim_namespaces" type="str" value="$(eval ','.join(['' if s == 'root' else s for s in arg('sim_namespaces').split(',')]))"/>
    <param name="max_environment_steps" value="$(arg max_environment_steps)"/>
    <param name="max_gradient_steps" value="$(arg max_gradient_steps)"/>
    <param name="checkpoint_dir" value="$(arg output_dir)"/>
    <param name="resume" type="str" value="$(eval '' if arg('resume') in ('', 'none') else arg('resume'))"/>
    <param name="overwrite" value="$(arg overwrite)"/>
    <param name="checkpoint_every_steps" value="$(arg checkpoint_every_steps)"/>
    <param name="preset" value="$(arg preset)"/>
    <param if="$(eval arg('policy_layers') != 'preset')" name="policy_layers" type="str" value="$(arg policy_layers)"/>
    <param if="$(eval arg('critic_layers') != 'preset')" name="critic_layers" type="str" value="$(arg critic_layers)"/>
    <param if="$(eval arg('learning_rate') != 'preset')" name="policy_learning_rate" type="double" value="$(arg learning_rate)"/>
    <param if="$(eval arg('learning_rate') != 'preset')" name="critic_learning_rate" type="double" value="$(arg learning_rate)"/>
    <param if="$(eval arg('epsilon_mean') != 'preset')" name="epsilon_mean" type="double" value="$(arg epsilon_mean)"/>
    <param if="$(eval arg('divide_epsilon_mean') != 'preset')" name="divide_epsilon_mean_by_action_dim" value="$(arg divide_epsilon_mean)"/>
    <param if="$(eval arg('target_update_period') != 'preset')" name="target_update_period" value="$(arg target_update_period)"/>
    <param if="$(eval arg('init_stddev') != 'preset')" name="init_stddev" type="double" value="$(arg init_stddev)"/>
    <param if="$(eval arg('n_step') != 'preset')" name="n_step" value="$(arg n_step)"/>
    <param if="$(eval arg('exploration_correlation') != 'preset')" name="exploration_correlation" type="double" value="$(arg exploration_correlation)"/>
    <param if="$(eval arg('learner_steps_per_env_step') != 'preset')" name="learner_steps_per_env_step" type="double" value="$(arg learner_steps_per_env_step)"/>
    <param if="$(eval arg('min_replay_size') != 'preset')" name="min_replay_size" value="$(arg min_replay_size)"/>
    <param if="$(eval arg('evaluation_interval') != 'preset')" name="evaluation_interval" value="$(arg evaluation_interval)"/>
    <param if="$(eval arg('evaluation_episodes') != 'preset')" name="evaluation_episodes" value="$(arg evaluation_episodes)"/>
    <param if="$(eval arg('mirror_loss_weight') != 'preset')" name="mirror_loss_weight" type="double" value="$(arg mirror_loss_weight)"/>
    <param name="learning" value="$(arg learning)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="matmul_precision" value="$(arg matmul_precision)"/>
    <param name="statistics_period" type="double" value="$(arg statistics_period)"/>
    <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
    <param name="action_subscribers" value="$(arg action_subscribers)"/>
    <param name="record_bag" value="$(eval '' if arg('record_bag') == 'none' else arg('record_bag'))"/>
    <param name="record_topics" type="str" value="$(eval '' if arg('record_topics') == 'none' else arg('record_topics'))"/>
  </node>
</launch>
