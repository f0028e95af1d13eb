<!-- One trial of the closed loop over ROS (docs/ros.md): the simulated box scene and the executor.
     ROS_PACKAGE_PATH=$PWD/examples/ros:$ROS_PACKAGE_PATH SEQSYNC=$PWD/build/seqsync \
       roslaunch examples/ros/closed_loop.launch model:=$PWD/model.json map:=$PWD/bags/map.json -->
<launch>
  <arg name="model"/>
  <arg name="map"/>
  <arg name="scene" default="box"/>
  <arg name="rate" default="1.0"/>
  <param name="use_sim_time" value="true"/>
  <!-- The trial ends when the sim has decided it (required: roslaunch then stops the executor). -->
  <node name="seqsync_sim" pkg="seqsync_ros_example" type="seqsync_node" required="true" output="screen"
        args="ros sim --scene $(arg scene) --rate $(arg rate) --model $(arg model) --start-jitter"/>
  <node name="seqsync_executor" pkg="seqsync_ros_example" type="seqsync_node" output="screen"
        args="ros executor $(arg model) --map $(arg map)">
    <!-- A driver's topic under another name: <remap from="/box/pose" to="/vrpn/box/pose"/> -->
    <param name="wait_start" value="true"/>
    <param name="max_age" value="0.5"/>
    <param name="start/schunk" value="0.3"/>
  </node>
</launch>
