// The topic map (`seqsync-topic-map`, version 1; docs/formats.md, "Topic map"): which ROS topic,
// tf frame pair or joint of a JointState topic each task feature comes from. Read by `import
// rosbag` and the ROS nodes; written by `ros teach`. ROS-free: plain data and JSON only.
#pragma once

#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

// The kinds of source a feature group can come from, one per supported message type.
enum class SourceKind {
  tf,           // a frame pair of /tf and /tf_static (tf2_msgs/TFMessage), chained through intermediate frames
  pose,         // geometry_msgs/PoseStamped
  point,        // geometry_msgs/PointStamped
  joint_state,  // sensor_msgs/JointState: named joints' positions
  boolean,      // std_msgs/Bool: 0/1
  float64,      // std_msgs/Float64
};

// The ROS message type of a kind ("tf2_msgs/TFMessage" for tf).
const char* message_type(SourceKind kind);
// The source kinds' message types, for messages ("geometry_msgs/PoseStamped, ...").
std::string message_type_list();

// One map entry: a group of task features and where their values come from.
struct TopicSource {
  SourceKind kind = SourceKind::pose;
  std::string topic;                // the topic ("" for tf: /tf and /tf_static)
  std::string parent, child;        // tf: the child frame's pose in the parent frame
  std::vector<std::string> joints;  // joint_state: one joint name per feature
  // Indices into TopicMap::task.features, in the source's value order: tf and pose give x, y, z
  // (3 features) or x, y, z, qw, qx, qy, qz (7); point x, y, z; joint_state one per joint;
  // boolean and float64 one.
  std::vector<int> features;

  bool orientation() const { return features.size() == 7; }  // tf and pose: with a quaternion
};

struct TopicMap {
  std::string world_frame = "world";  // the frame goals and poses are expressed in
  Task task;                          // exactly a task.json object
  std::vector<TopicSource> sources;   // every non-command feature in exactly one; commands in at most one
  // Per flow of the task (task.flows order): the std_msgs/String topic of its MP labels, "" when none.
  std::vector<std::string> labels;

  // The source of feature f (an index into task.features), -1 when it has none.
  int source_of(int feature) const;
};

// Reads a map file; throws InputError naming the file and the field path
// ("map.json: sources[2].type: unknown message type 'std_msgs/Int8' (types: ...)").
TopicMap read_topic_map(const std::string& path);
// The same on the file's text; `path` names it in error messages.
TopicMap parse_topic_map(const std::string& text, const std::string& path);
// The map file's text (format, version, world_frame, task, sources, labels when any), read back
// by parse_topic_map as the same map.
std::string topic_map_json(const TopicMap& map);

// The topic of feature-like name `name` by the interface's convention: "/" + name with '.' -> '/'
// ("wam.contact" -> "/wam/contact"); characters a ROS name cannot hold become '_'.
std::string feature_topic(const std::string& name);

}  // namespace seqsync
