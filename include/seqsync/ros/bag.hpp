// ROS bags without ROS in the build: a bag's messages as plain data, and the bag script
// (python/ros/seqsync_rosbag.py, Debian's python3-rosbag) that reads and writes them. Bookworm's
// C++ rosbag does not compile (docs/ros_bags.md), so bag files go through that script; every
// decision about the messages is C++ (bag_import.hpp).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace seqsync {

// One transform of a tf2_msgs/TFMessage: the child frame's pose in the parent frame.
struct BagTransform {
  std::int64_t stamp = 0;  // header stamp, ns
  std::string parent, child;
  Eigen::Matrix<double, 7, 1> pose = Eigen::Matrix<double, 7, 1>::Zero();  // x, y, z, qw, qx, qy, qz
};

// One message of a bag, of the types seqsync reads (topic_map.hpp's source kinds and std_msgs/String).
struct BagMessage {
  std::string topic, type;   // "/box/pose", "geometry_msgs/PoseStamped"
  std::int64_t receive = 0;  // the bag's time of the message, ns
  bool has_header = false;   // PoseStamped, PointStamped, JointState
  std::int64_t stamp = 0;    // its header stamp, ns (has_header)
  std::string frame;         // its header frame_id (has_header)
  // PoseStamped x, y, z, qw, qx, qy, qz; PointStamped x, y, z; JointState positions (one per
  // name); Bool 0/1; Float64 its value. May hold NaN and infinities, as a bag may.
  std::vector<double> values;
  std::vector<std::string> names;        // JointState joint names
  std::string text;                      // String
  std::vector<BagTransform> transforms;  // TFMessage
};

// What a bag holds: every topic with its type, and the messages of the topics asked for.
struct BagContents {
  std::map<std::string, std::string> topic_types;
  std::vector<BagMessage> messages;  // in the bag's order
};

// ---- the bag script's line format (one JSON object per line; the script's docstring) ----

// Parses the script's `read` output; `bag` names the bag in errors (InputError).
BagContents parse_bag_lines(const std::string& text, const std::string& bag);
// The script's `write` input for these messages.
std::string bag_lines(const std::vector<BagMessage>& messages);

// ---- running the script ----

struct BagScript {
  std::string python;  // the interpreter: $SEQSYNC_PYTHON, else /usr/bin/python3
  std::string script;  // seqsync_rosbag.py
};

// The script: $SEQSYNC_ROSBAG_SCRIPT when set; else <prefix>/share/seqsync/python/seqsync_rosbag.py
// next to the running executable (installed); else the source tree's python/ros/seqsync_rosbag.py.
// The interpreter: `python` when not empty, else $SEQSYNC_PYTHON, else /usr/bin/python3. Throws
// ConfigError when the script is not found.
BagScript find_bag_script(const std::string& python = "");

// Reads the messages of `topics` (and every topic's type) from each bag, in one run of the script
// (importing the rosbag module takes a second). Throws InputError naming the bag when it is not a
// readable bag, ConfigError when python3-rosbag is not installed (naming the packages),
// MachineError when the interpreter cannot run.
std::vector<BagContents> read_bags(const BagScript& script, const std::vector<std::filesystem::path>& bags,
                                   const std::vector<std::string>& topics);
BagContents read_bag(const BagScript& script, const std::filesystem::path& bag, const std::vector<std::string>& topics);

// Writes each (path, messages) as a bag, in one run of the script (each bag written to a
// temporary sibling and renamed). Errors as read_bags.
void write_bags(const BagScript& script,
                const std::vector<std::pair<std::filesystem::path, std::vector<BagMessage>>>& bags);
void write_bag(const BagScript& script, const std::filesystem::path& bag, const std::vector<BagMessage>& messages);

}  // namespace seqsync
