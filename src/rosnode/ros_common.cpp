#include "ros_common.hpp"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <chrono>
#include <thread>

#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"

namespace seqsync::rosnode {

void init_ros(const std::string& node_name) {
  // No remapping arguments: the command line is seqsync's (CLI11); names are set by options and
  // parameters (docs/ros.md). NoSigintHandler: main's interrupt handling receives the signals.
  ros::M_string remappings;
  ros::init(remappings, node_name, ros::init_options::NoSigintHandler);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() > until || interrupt_requested())
      throw MachineError("no ROS master answers at " + ros::master::getURI() +
                         " (start one with `roscore` or `rosmaster --core`, or set ROS_MASTER_URI)");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

void spin_until(const std::function<bool()>& done) {
  ros::CallbackQueue* queue = ros::getGlobalCallbackQueue();
  while (ros::ok() && !interrupt_requested() && !done()) queue->callAvailable(ros::WallDuration(0.01));
  ros::shutdown();
}

LiveTf::LiveTf(const TopicMap& map) {
  for (const TopicSource& s : map.sources) needed_ = needed_ || s.kind == SourceKind::tf;
}

void LiveTf::update(const std::string& parent, const std::string& child, const std::array<double, 7>& v,
                    double arrival) {
  Edge& e = edges_[child];
  e.parent = parent;
  e.pose = Eigen::Translation3d(v[0], v[1], v[2]) * Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();
  e.arrival = arrival;
}

bool LiveTf::lookup(const std::string& parent, const std::string& child, double* out, double& arrival) const {
  // child's pose in the root of its tree, and parent's; both must reach the same root.
  const auto to_root = [&](const std::string& frame, Eigen::Isometry3d& pose, double& oldest,
                           const std::string*& root) {
    pose.setIdentity();
    const std::string* f = &frame;
    for (int depth = 0; depth < 64; ++depth) {
      const auto it = edges_.find(*f);
      if (it == edges_.end()) {
        root = f;
        return true;
      }
      pose = it->second.pose * pose;
      if (it->second.arrival >= 0.0 && (oldest < 0.0 || it->second.arrival < oldest)) oldest = it->second.arrival;
      f = &it->second.parent;
    }
    return false;  // a cycle
  };
  Eigen::Isometry3d child_pose, parent_pose;
  double oldest = -1.0;
  const std::string* child_root = nullptr;
  const std::string* parent_root = nullptr;
  if (!to_root(child, child_pose, oldest, child_root) || !to_root(parent, parent_pose, oldest, parent_root))
    return false;
  if (*child_root != *parent_root) return false;  // not (yet) connected
  const Eigen::Isometry3d rel = parent_pose.inverse() * child_pose;
  const Eigen::Quaterniond q(rel.rotation());
  out[0] = rel.translation().x();
  out[1] = rel.translation().y();
  out[2] = rel.translation().z();
  out[3] = q.w();
  out[4] = q.x();
  out[5] = q.y();
  out[6] = q.z();
  arrival = oldest;
  return true;
}

}  // namespace seqsync::rosnode
