// Pieces both nodes share: connecting to the master, the spin loop, the live tf frame chain.
#pragma once

#include <Eigen/Geometry>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "seqsync/ros/topic_map.hpp"

namespace seqsync::rosnode {

// ros::init without ROS's own SIGINT handler (the CLI's interrupt handling owns the signals), then
// waits up to 10 s for the master of ROS_MASTER_URI; throws MachineError naming it when it does
// not answer.
void init_ros(const std::string& node_name);

// Runs the callbacks (one thread) until `done()`, ros shutdown, or SIGINT/SIGTERM (then shuts
// ROS down cleanly: the master forgets the node, its connections close).
void spin_until(const std::function<bool()>& done);

// The latest transforms of /tf and /tf_static, chained for the map's tf sources.
class LiveTf {
 public:
  explicit LiveTf(const TopicMap& map);
  bool needed() const { return needed_; }
  // Edge parent -> child: translation x, y, z and rotation qw, qx, qy, qz; arrival < 0 for static.
  void update(const std::string& parent, const std::string& child, const std::array<double, 7>& v, double arrival);
  // The pose of `child` in `parent`, through intermediate frames: x, y, z, qw, qx, qy, qz in out;
  // arrival: the oldest moving edge's (-1: all static). False while the chain is incomplete.
  bool lookup(const std::string& parent, const std::string& child, double* out, double& arrival) const;

 private:
  struct Edge {
    std::string parent;
    Eigen::Isometry3d pose;
    double arrival = -1.0;
  };
  std::map<std::string, Edge> edges_;  // by child frame (a tf tree: one parent per frame)
  bool needed_ = false;
};

}  // namespace seqsync::rosnode
