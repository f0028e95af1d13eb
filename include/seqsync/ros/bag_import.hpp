// Import of ROS bags into a demonstration set (`seqsync import rosbag`; docs/ros_bags.md): the
// map's sources become streams of stamped samples (header stamps where the message has them),
// tf frame pairs are chained through intermediate frames, and every stream is resampled to a fixed
// rate from the latest start of all sources to the earliest end, with a limit on gaps. ROS-free:
// the bag's messages come from bag.hpp.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/ros/bag.hpp"
#include "seqsync/ros/topic_map.hpp"

namespace seqsync {

// ---- streams and resampling ----

// How a stream's values are read between its samples.
enum class Interpolation {
  linear,  // every value linearly
  pose,    // rows 0-2 linearly, rows 3-6 (qw, qx, qy, qz) by slerp
  hold,    // the last sample at or before the time (zero-order hold): 0/1 signals, labels
};

// The samples of one signal: one topic's values, one tf edge, one joint.
struct Stream {
  std::string name;                  // for messages: "/box/pose", "/tf wam_base -> wam_hand"
  std::vector<std::int64_t> stamps;  // n sample times, ns, strictly increasing
  Eigen::MatrixXd values;            // k x n, one column per sample
  Interpolation interpolation = Interpolation::linear;
  bool constant = false;  // one value for all time (a /tf_static transform): no start, end or gaps
  // pose: the stamp of the first quaternion whose norm is off 1 by more than kQuaternionNormTolerance
  // (not a rotation; tf2 refuses it too), -1 when none.
  std::int64_t first_bad_rotation = -1;
};

inline constexpr double kQuaternionNormTolerance = 0.01;

// A stream from samples in any order: sorted by stamp (stable), a later sample with the same stamp
// replaces the earlier (a republished message), pose quaternions normalised and made
// sign-continuous (q and -q are one rotation; each takes the sign nearer the previous). `values`: k x n.
Stream make_stream(std::string name, const std::vector<std::int64_t>& stamps, const Eigen::MatrixXd& values,
                   Interpolation interpolation);

// A message at most this long after a sample time counts as at it for the hold (stamps written
// from double seconds may round a nanosecond apart).
inline constexpr std::int64_t kHoldToleranceNs = 1000;

// The most samples one imported demonstration may have (docs/formats.md, "Limits"): 10,000,000,
// 28 hours at 100 Hz.
inline constexpr std::int64_t kMaxImportSamples = 10000000;

// The sample times from `start` to `end` (ns, inclusive within kHoldToleranceNs) at `rate_hz`:
// start + round(k * 1e9 / rate_hz).
std::vector<std::int64_t> sample_grid(std::int64_t start, std::int64_t end, double rate_hz);

// The stream's values at `times` (each within [first stamp, last stamp] unless constant or
// hold, which holds the first value before it): k x times.size().
Eigen::MatrixXd resample(const Stream& stream, const std::vector<std::int64_t>& times);

// The first pair of consecutive samples further apart than `limit` ns that overlaps [from, to].
struct Gap {
  std::int64_t after = 0;   // the stamp of the sample before it
  std::int64_t length = 0;  // ns to the next sample
};
std::optional<Gap> find_gap(const Stream& stream, std::int64_t from, std::int64_t to, std::int64_t limit);

// ---- tf ----

// A rigid transform: translation p and rotation q (the pose of a frame in another).
struct Transform {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
};
Transform compose(const Transform& a, const Transform& b);  // a * b: b's frame expressed through a's
Transform inverse(const Transform& t);

// The tf tree of a bag: one edge per child frame (its pose in its parent over time).
struct TfTree {
  std::vector<std::string> frames;         // every frame seen (parents and children), sorted
  std::vector<Stream> edges;               // per edge: 7 x n poses (x, y, z, qw, qx, qy, qz) of child in parent
  std::vector<std::string> parent, child;  // per edge
};
// Builds the tree from /tf and /tf_static messages (static ones: constant edges). A zero header
// stamp falls back to the message's receive time. Throws InputError(bag, ...) when a frame has two
// parents.
TfTree build_tf_tree(const std::vector<BagMessage>& messages, const std::string& static_topic, const std::string& bag);

// One step of a chain: edge `edge`, inverted or not.
struct TfLink {
  int edge = 0;
  bool inverted = false;
};
// The chain giving `child`'s pose in `parent`: up from parent to the common ancestor (inverted
// edges), then down to child. Throws InputError(bag, 0, "/tf: unknown frame 'x' (frames seen: ...)")
// for a frame never seen, and for frames in different trees.
std::vector<TfLink> tf_chain(const TfTree& tree, const std::string& parent, const std::string& child,
                             const std::string& bag);

// Composes a chain at every time of `times` (edge values resampled there): 7 x times.size().
Eigen::MatrixXd chain_poses(const TfTree& tree, const std::vector<TfLink>& chain,
                            const std::vector<std::int64_t>& times);

// ---- the import ----

struct BagImportConfig {
  double rate_hz = 0.0;    // resampling rate; 0: the map's task rate_hz
  bool fill_gaps = false;  // interpolate across gaps instead of refusing them
  double max_gap = 0.25;   // s: the longest gap between two messages of a source
  // --labels FLOW=TOPIC: per flow a std_msgs/String topic of its MP labels (over the map's labels).
  std::vector<std::pair<std::string, std::string>> labels;
  std::string python;  // the interpreter running the bag script ("" : find_bag_script's default)
};

// "" when valid, otherwise what is wrong (against the map: --labels flows, labels for every flow
// or none, a source for every feature including the flows' commands).
std::string check(const BagImportConfig& config, const TopicMap& map);

// Per flow the label topic of the import ("" when unlabelled): the map's, overridden by config.labels.
std::vector<std::string> label_topics(const TopicMap& map, const BagImportConfig& config);

// The topics the import reads: every source's topic, /tf and /tf_static for tf sources, label topics.
std::vector<std::string> import_topics(const TopicMap& map, const BagImportConfig& config);

// One bag's demonstration (name: the bag's stem + ".csv"), its labels numbered with its own MP
// names. `bag` names the bag in errors: InputError(bag, 0, "<topic>: what is wrong [at t=... s]"),
// times counted from the demonstration's first sample; ConfigError when `config` fails check().
ParsedDemo demo_from_bag(const TopicMap& map, const BagContents& contents, const std::string& bag,
                         const BagImportConfig& config);

// Reads every bag (with the bag script) and builds the set: the map's task at the import rate,
// one demonstration per bag in byte-wise name order. Throws ConfigError when the config fails
// check(), InputError naming the bag at fault (two bags with one stem: the second).
DemoSet import_rosbags(const std::vector<std::filesystem::path>& bags, const TopicMap& map,
                       const BagImportConfig& config);

}  // namespace seqsync
