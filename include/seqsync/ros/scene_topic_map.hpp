// The topic map of a simulated scene (docs/ros.md's topic conventions): what `ros sim` publishes
// and `ros teach` records, as `import rosbag --map` and `ros executor --map` read it. In the sim
// library, beside the scene types it reads.
#pragma once

#include "seqsync/ros/topic_map.hpp"
#include "seqsync/sim/scene.hpp"

namespace seqsync {

// The names of the topics and frames of a scene, one function each so every node agrees.
std::string hand_frame(const std::string& flow);           // "<flow>_hand": the tf child of a flow's hand site
std::string object_pose_topic(const std::string& object);  // "/<obj>/pose" (PoseStamped)
std::string joint_states_topic(const std::string& flow);   // "/<flow>/joint_states" (JointState)
std::string label_topic(const std::string& flow);          // "/seqsync/<flow>/label" (String)
std::string grip_topic(const std::string& flow);           // "/seqsync/<flow>/grip" (Float64)

// The map of scene_task(spec, rate_hz): per flow its hand position from tf world_frame ->
// hand_frame(flow) and, with a gripper, its command <flow>.grip from grip_topic(flow) (Float64;
// the executor publishes it, ros teach records the teacher's); per object its position (and
// orientation when the scene asks) from object_pose_topic; per contact feature a std_msgs/Bool on
// feature_topic(feature); labels on label_topic(flow).
TopicMap scene_topic_map(const sim::SceneSpec& spec, double rate_hz, const std::string& world_frame = "world");

}  // namespace seqsync
