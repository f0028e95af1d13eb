<?xml version="1.0"?>
<!-- A minimal ROS package so roslaunch finds seqsync_node (docs/ros.md, "Launch example"). -->
<package format="2">
  <name>seqsync_ros_example</name>
  <version>0.1.0</version>
  <description>seqsync's ROS nodes (seqsync ros sim, seqsync ros executor) for roslaunch</description>
  <maintainer email="seqsync@example.invalid">seqsync</maintainer>
  <license>MIT</license>
</package>
