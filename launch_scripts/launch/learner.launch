<launch>
  <!-- The MPO learner alone (quadruped_mpo learner_node), for a learner machine of a scale-out
       (the sims run elsewhere under the same master) or under train.launch. Every private
       parameter of the node has the reference default; the arguments below set the common ones,
       config:=FILE.yaml any others (e.g. num_samples: 20, epsilon: 0.1, target_update_period: 250). -->
  <arg name="seed" default="0"/>
  <arg name="condition" default="augmented"/>       <!-- normal | augmented -->
  <arg name="batch" default="256"/>
  <arg name="mode" default="lockstep"/>             <!-- lockstep | free (learner thread) -->
  <arg name="sim_namespaces" default=""/>           <!-- comma-separated; "" is the root namespace's sim -->
  <arg name="max_environment_steps" default="0"/>   <!-- 0: until Ctrl-C -->
  <arg name="max_gradient_steps" default="0"/>
  <arg name="output_dir" default="$(env HOME)/.ros/quadruped_train"/>
  <arg name="resume" default=""/>                   <!-- "" | auto | a checkpoint file -->
  <arg name="checkpoint_every_steps" default="10000"/>
  <arg name="policy_layers" default="256,256,256"/>
  <arg name="critic_layers" default="512,512,256"/>
  <arg name="min_replay_size" default="1000"/>
  <arg name="evaluation_interval" default="10"/>
  <arg name="evaluation_episodes" default="1"/>     <!-- evaluation episodes each time -->
  <arg name="learning_rate" default="1e-4"/>        <!-- Adam rate of policy and critic -->
  <arg name="learning" default="true"/>
  <arg name="threads" default="1"/>
  <arg name="statistics_period" default="1.0"/>
  <arg name="required" default="true"/>
  <arg name="wait_for_subscribers" default="0"/>    <!-- hold the first episode until this many listen to statistics -->
  <arg name="action_subscribers" default="1"/>      <!-- ... and this many to each sim's actions (2: the sim and a recorder) -->
  <arg name="config" default=""/>                   <!-- YAML of further learner parameters -->

  <node name="learner" pkg="quadruped_mpo" type="learner_node" output="screen" required="$(arg required)">
    <rosparam if="$(eval arg('config') != '')" command="load" file="$(arg config)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="condition" value="$(arg condition)"/>
    <param name="batch_size" value="$(arg batch)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="sim_namespaces" type="str" value="$(arg sim_namespaces)"/>
    <param name="max_environment_steps" value="$(arg max_environment_steps)"/>
    <param name="max_gradient_steps" value="$(arg max_gradient_steps)"/>
    <param name="checkpoint_dir" value="$(arg output_dir)"/>
    <param name="resume" type="str" value="$(arg resume)"/>
    <param name="checkpoint_every_steps" value="$(arg checkpoint_every_steps)"/>
    <param name="policy_layers" type="str" value="$(arg policy_layers)"/>
    <param name="critic_layers" type="str" value="$(arg critic_layers)"/>
    <param name="min_replay_size" value="$(arg min_replay_size)"/>
    <param name="evaluation_interval" value="$(arg evaluation_interval)"/>
    <param name="evaluation_episodes" value="$(arg evaluation_episodes)"/>
    <param name="policy_learning_rate" type="double" value="$(arg learning_rate)"/>
    <param name="critic_learning_rate" type="double" value="$(arg learning_rate)"/>
    <param name="learning" value="$(arg learning)"/>
    <param name="threads" value="$(arg threads)"/>
    <param name="statistics_period" type="double" value="$(arg statistics_period)"/>
    <param name="wait_for_subscribers" value="$(arg wait_for_subscribers)"/>
    <param name="action_subscribers" value="$(arg action_subscribers)"/>
  </node>
</launch>
