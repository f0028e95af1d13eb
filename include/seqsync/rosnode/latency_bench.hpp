// The ROS section of `seqsync bench` (docs/performance.md): end-to-end latency over loopback from
// a feature message's arrival to the goal message it causes. C++17, includes no ROS header.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace seqsync::rosnode {

struct LatencyBenchConfig {
  std::string seqsync;                       // the seqsync binary (runs `seqsync ros executor`)
  std::string model;                         // model file
  std::string map;                           // topic map whose only source is `topic`, a sensor_msgs/JointState
  std::string topic;                         // carrying every fed feature, one joint per feature (named as the feature)
  std::vector<std::string> joints;           // that source's joint names, in feature order
  std::vector<std::vector<double>> samples;  // feature values (the fed ones, in `joints` order), fed in a cycle
  std::vector<int> demo_starts;              // sample indices where a demonstration starts (/seqsync/start)
  std::string goal_topic;                    // the goal topic timed (/seqsync/<flow>/goal)
  int ticks = 10000;
};

// Starts a private rosmaster (`rosmaster --core`, a free loopback port, ROS_HOME in a temporary
// folder) and `seqsync ros executor MODEL --map MAP --tick-on TOPIC`, then publishes `ticks`
// state messages one after the other, each once the goal of the previous one came back, and stops
// both processes (by PID). Returns {"ticks", "latency_us": {p50, p99, mean, max}, "lost",
// "publish_allocations_per_message" (this process's publish of a preallocated message; null when
// malloc is not counted), "target_p99_us"}. Throws MachineError when rosmaster is missing or a
// process fails. `count_allocations(true/false)` brackets the measured publish calls and returns
// the count so far (the bench's malloc counter), or -1 when malloc is not counted.
nlohmann::json ros_latency_bench(const LatencyBenchConfig& config, long (*count_allocations)(bool start));

}  // namespace seqsync::rosnode
