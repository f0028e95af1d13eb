// The ROS 1 nodes of `seqsync ros executor` and `seqsync ros sim` (docs/ros.md): the topic
// conventions of the shared interface, over roscpp. Built with SEQSYNC_BUILD_ROS only; this header
// does not include ROS. Each run function connects to the master of ROS_MASTER_URI, runs until its
// end (the sim: the outcome; the executor: ROS shutdown, SIGINT or SIGTERM) and returns.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace seqsync::rosnode {

struct ExecutorNodeOptions {
  std::string model;  // model file (seqsync learn)
  std::string map;    // topic map file (seqsync-topic-map)
  // Each one is used when given; otherwise the node's private parameter (~max_age, ~start/<flow>,
  // ~wait_start, ~rate, ~tick_on), otherwise the default.
  double max_age = 0.5;  // s
  bool max_age_given = false;
  std::vector<std::string> starts;  // FLOW=SECONDS
  bool wait_start = false;          // flows start at the first /seqsync/start message
  double rate = 0.0;                // Hz, 0: the model's rate
  std::string tick_on;              // a source topic: step on its messages instead of the timer
  std::string node_name = "seqsync_executor";
  // ROS's own arguments (FROM:=TO, __name:=, __ns:=, _PARAM:=VALUE) for ros::init, as rosrun gives
  // them; a bad one is a ConfigError naming it.
  std::vector<std::string> ros_arguments;
  // s of ROS time (0: run until shut down): the node exits on its own after this long since it
  // started the run (tests and the benchmark).
  double duration = 0.0;
};
// Runs the executor node. Throws InputError / ConfigError before connecting (bad files, a model
// that does not fit the map), MachineError when the master cannot be reached.
void run_executor_node(const ExecutorNodeOptions& options);

struct SimNodeOptions {
  std::string scene;                    // a built-in scene name or a scene file
  std::uint64_t seed = 1;               // of the objects' start jitter
  double rate = 1.0;                    // x real time
  bool start_jitter = false;            // each object starts uniformly within its scene jitter
  std::string model;                    // optional: the learned per-MP speed limits, by MP name
  double max_speed = 0.0, omega = 0.0;  // attractor settings (0: the simulation's defaults)
  double wait = 30.0;                   // s: how long to wait for the executor's goal publishers
  std::string node_name = "seqsync_sim";
  std::vector<std::string> ros_arguments;  // as the executor's
  bool json = false;                       // print the outcome as JSON
};
// Runs the simulated scene as a node until its outcome is decided (or its time limit). Returns
// true on success. Throws InputError / ConfigError on bad input, MachineError when the master
// cannot be reached or no executor appears within `wait`.
bool run_sim_node(const SimNodeOptions& options);

}  // namespace seqsync::rosnode
