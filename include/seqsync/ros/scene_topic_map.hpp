// The topic map of a simulated scene (docs/ros.md's topic conventions): what `ros sim` publishes
// and `ros teach` records, as `import rosbag --map` and `ros executor --map` read it. In the sim
// library, beside the scene types it reads.
#pragma once

#include <cstdint>

#include "seqsync/ros/bag.hpp"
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

// The time `ros teach` stamps a demonstration's first sample with: 1 s, so no stamp is ROS's
// "unset" 0 (sample i of a demonstration is stamped kTeachStartNs + round(t_i * 1e9)).
inline constexpr std::int64_t kTeachStartNs = 1000000000;

// One demonstration of the scene's teacher as the messages a robot's drivers would publish at its
// sample times (the topics of scene_topic_map(scene.spec(), ...), plus /<flow>/joint_states): per
// sample one /tf message (world_frame -> hand_frame(flow) for every flow: the hand position of the
// demonstration's features, the hand site's orientation from `qpos`), each object's PoseStamped
// (its position features, its orientation from qpos), each contact's Bool, each gripper's command
// (Float64), each flow's JointState (its joints' qpos), and each flow's label (String) at the
// first sample and whenever it changes. Header and bag times are equal, start + t_i. (The
// orientations are the kinematics of the recorded qpos, the positions the features, which MuJoCo
// computed before the last physics step's integration: the two are one step apart, < 0.1 mm.)
// `qpos`: nq x demo.num_samples() (TeacherConfig::record_qpos).
std::vector<BagMessage> demonstration_messages(const sim::SceneModel& scene, const DemoSet& set,
                                               const Demonstration& demo, const Eigen::MatrixXd& qpos,
                                               std::int64_t start = kTeachStartNs,
                                               const std::string& world_frame = "world");

}  // namespace seqsync
