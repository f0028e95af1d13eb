// Pieces both nodes share: connecting to the master, the spin loop, the live tf frame chain.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "seqsync/ros/bag_import.hpp"
#include "seqsync/ros/topic_map.hpp"

namespace seqsync::rosnode {

// ros::init with ROS's own command-line arguments (FROM:=TO remappings, __name:=, __ns:=, __log:=,
// _PARAM:=VALUE private parameters, as rosrun gives them) and without ROS's own SIGINT handler (the
// CLI's interrupt handling owns the signals), then waits up to 10 s for the master of
// ROS_MASTER_URI; throws MachineError naming it when it does not answer, ConfigError naming a
// ROS argument that ROS refuses.
void init_ros(const std::string& node_name, const std::vector<std::string>& ros_arguments = {});

// Runs the callbacks (one thread) until `done()`, ros shutdown, or SIGINT/SIGTERM (then shuts
// ROS down cleanly: the master forgets the node, its connections close).
void spin_until(const std::function<bool()>& done);

// The latest transforms of /tf and /tf_static, chained for the map's tf sources with the import's
// chaining (ros/bag_import.hpp: tf_chain, compose, inverse): the chains are found again only when
// a frame appears or changes parent; an update then composes the cached chain (no allocation).
class LiveTf {
 public:
  explicit LiveTf(const TopicMap& map);
  bool needed() const { return !sources_.empty(); }
  // Edge parent -> child: translation x, y, z and rotation qw, qx, qy, qz; arrival < 0 for static.
  void update(const std::string& parent, const std::string& child, const std::array<double, 7>& v, double arrival);
  // The pose of the k-th tf source's child in its parent (x, y, z, qw, qx, qy, qz into out) and
  // the arrival of its oldest moving edge (-1: all static). False while its chain is incomplete.
  bool lookup(int k, double* out, double& arrival) const;
  int num_sources() const { return static_cast<int>(sources_.size()); }
  const TopicSource& source(int k) const { return *sources_[static_cast<size_t>(k)]; }

 private:
  void find_chains();
  std::vector<const TopicSource*> sources_;
  TfTree tree_;  // frames, parent and child per edge (the values live here:)
  std::vector<Transform> pose_;
  std::vector<double> arrival_;
  std::vector<std::vector<TfLink>> chains_;  // per source
  std::vector<char> complete_;               // per source
};

}  // namespace seqsync::rosnode
