<launch>
  <!-- Records a sim's bundled steps, actions, robot state, /clock and tf to a bag (a training run's
       own recording is the learner's: train.launch record:=true); rosbag play with its clock option
       and rviz replay it. Start it before the
       steps to keep: sim.launch wait_for_subscribers:=2 driver:=true holds the first step until
       the driver and this recorder listen. rosbag record queues 100 messages per topic, so a
       lockstep run being recorded should not outrun it: driver_rate:=200 or so. -->
  <arg name="bag" default="$(eval (optenv('ROS_HOME', '') or env('HOME') + '/.ros') + '/quadruped_sim.bag')" doc="the bag's path; default: quadruped_sim.bag under ROS_HOME (~/.ros when unset)"/>
  <arg name="ns" default="root" doc="the sim's namespace (root: the root namespace)"/>
  <!-- Absolute topic names, so that the bag says which sim they came from. -->
  <arg name="prefix" value="$(eval '/' if arg('ns') in ('', 'root') else '/' + arg('ns').strip('/') + '/')"/>

  <node name="record" ns="$(eval '/' if arg('ns') in ('', 'root') else '/' + arg('ns').strip('/'))" pkg="rosbag" type="record" output="screen"
        args="--tcpnodelay -O $(arg bag)
              $(arg prefix)step $(arg prefix)action $(arg prefix)joint_states $(arg prefix)refused_actions
              /tf /tf_static /clock"/>
</launch>
