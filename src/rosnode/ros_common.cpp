#include "ros_common.hpp"

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync::rosnode {

void init_ros(const std::string& node_name, const std::vector<std::string>& ros_arguments) {
  // ros::init parses the arguments as rosrun's: a private parameter is set on the master at once,
  // which waits for the master; the retry timeout bounds that wait like the check below.
  ros::master::setRetryTimeout(ros::WallDuration(10.0));
  std::vector<std::string> storage{"seqsync-ros"};
  storage.insert(storage.end(), ros_arguments.begin(), ros_arguments.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  int argc = static_cast<int>(argv.size());
  try {
    // NoSigintHandler: main's interrupt handling receives the signals.
    ros::init(argc, argv.data(), node_name, ros::init_options::NoSigintHandler);
  } catch (const ros::Exception& e) {  // InvalidNameException: a remapping or name ROS refuses
    std::string given;
    for (const std::string& a : ros_arguments) given += (given.empty() ? "" : " ") + quoted_value(a);
    throw ConfigError("ROS arguments " + given + ": " + e.what());
  }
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
  for (const TopicSource& s : map.sources)
    if (s.kind == SourceKind::tf) sources_.push_back(&s);
  chains_.resize(sources_.size());
  complete_.assign(sources_.size(), 0);
}

void LiveTf::find_chains() {
  for (size_t k = 0; k < sources_.size(); ++k) {
    try {
      chains_[k] = tf_chain(tree_, sources_[k]->parent, sources_[k]->child, "/tf");
      complete_[k] = 1;
    } catch (const InputError&) {  // a frame not seen yet, or not connected yet: keep waiting
      complete_[k] = 0;
    }
  }
}

void LiveTf::update(const std::string& parent, const std::string& child, const std::array<double, 7>& v,
                    double arrival) {
  size_t e = 0;
  while (e < tree_.child.size() && tree_.child[e] != child) ++e;
  if (e == tree_.child.size() || tree_.parent[e] != parent) {
    // A new edge (or a frame that changed its parent): the tree, then every chain, anew.
    if (e == tree_.child.size()) {
      tree_.child.push_back(child);
      tree_.parent.push_back(parent);
      tree_.edges.emplace_back();
      pose_.emplace_back();
      arrival_.push_back(0.0);
    }
    tree_.parent[e] = parent;
    for (const std::string& f : {parent, child}) {
      const auto at = std::lower_bound(tree_.frames.begin(), tree_.frames.end(), f);
      if (at == tree_.frames.end() || *at != f) tree_.frames.insert(at, f);
    }
    find_chains();
  }
  pose_[e].p = Eigen::Vector3d(v[0], v[1], v[2]);
  pose_[e].q = Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized();
  arrival_[e] = arrival;
}

bool LiveTf::lookup(int k, double* out, double& arrival) const {
  if (complete_[static_cast<size_t>(k)] == 0) return false;
  Transform pose;
  double oldest = -1.0;
  for (const TfLink& link : chains_[static_cast<size_t>(k)]) {
    const size_t e = static_cast<size_t>(link.edge);
    pose = compose(pose, link.inverted ? inverse(pose_[e]) : pose_[e]);
    if (arrival_[e] >= 0.0 && (oldest < 0.0 || arrival_[e] < oldest)) oldest = arrival_[e];
  }
  out[0] = pose.p.x();
  out[1] = pose.p.y();
  out[2] = pose.p.z();
  out[3] = pose.q.w();
  out[4] = pose.q.x();
  out[5] = pose.q.y();
  out[6] = pose.q.z();
  arrival = oldest;
  return true;
}

}  // namespace seqsync::rosnode
