// The executor as a robot runs it (`seqsync ros executor`, docs/ros.md): feature values arrive one
// source at a time, each with its arrival time; every control tick runs the Executor's step on the
// latest values, unless an input is too old (every flow holds its MP, status `stale`). It resolves
// the active MPs' goals to the world frame (an object-frame goal: the object's position at the
// MP's activation plus the offset, as the simulation does for reproduce) and keeps one status per
// flow. ROS-free: the node (src/rosnode/executor_node.cpp) feeds it from subscriptions; tests and
// the benchmark feed it directly. Sized once for a model: set_feature, start and tick allocate nothing.
// This header is C++17 and includes no learning-stage header, so the ROS 1 sources (which must be
// C++17: ROS's generated messages use std::allocator<void>::rebind, gone in C++20) can include it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace seqsync {

struct SkillModel;
struct ExecutorState;

// What a flow does, as /seqsync/status reports it: the Executor's FlowStatus, plus `stale`.
enum class LiveStatus : std::uint8_t {
  not_started,  // before its start time (or before the start signal)
  running,
  waiting,   // at a sync group or an order constraint, for the partner flows
  rejected,  // this tick's input was non-finite: the MP is held (the Executor's rule)
  stale,     // an input is older than max_age (or never came): the MP is held, step not called
  stalled,   // at a sync group for longer than the model's stall_after
};
const char* to_string(LiveStatus s);

struct LiveConfig {
  // s: a fed feature whose latest value arrived longer ago than this holds every flow (stale).
  double max_age = 0.5;
  // s, per flow (missing: 0): each flow starts this long after start(t0).
  std::vector<double> start_offsets;
};
// "" when valid for `model`, else what is wrong.
std::string check(const LiveConfig& config, const SkillModel& model);

// What one tick did.
enum class TickResult : std::uint8_t {
  stepped,      // the Executor stepped on the latest inputs (rejected(): it refused them)
  not_started,  // start() not called yet: nothing ran
  stale,        // an input was too old: every flow held its MP, step not called
  same_time,    // t is not after the previous tick's: nothing ran (e.g. sim time not advanced)
};
const char* to_string(TickResult r);

class LiveExecutor {
 public:
  // `fed[i]` true for the features that arrive from the robot (have a source); the others are
  // the flows' commands (`<flow>.grip`), filled from the active MP (its grip: 1 closed, 0 open).
  // The model must outlive the executor. Throws ConfigError when the config does not fit the model.
  LiveExecutor(const SkillModel& model, const LiveConfig& config, const std::vector<bool>& fed);
  // The same owning its model, read from a model file whose features must be `features` (the
  // topic map's task; throws InputError naming the file when it cannot be read or does not fit).
  LiveExecutor(const std::string& model_file, const std::vector<std::string>& features, const LiveConfig& config,
               const std::vector<bool>& fed);
  ~LiveExecutor();
  LiveExecutor(const LiveExecutor&) = delete;
  LiveExecutor& operator=(const LiveExecutor&) = delete;

  const SkillModel& model() const;
  int num_flows() const;
  int num_features() const;
  const std::string& flow_name(int flow) const;
  const std::string& feature_name(int feature) const;
  double rate_hz() const;  // the model's control rate

  // The latest value of feature i, arrived at time `arrival` (s, the tick clock). Values are kept
  // as given (non-finite ones too: the next step rejects them).
  void set_feature(int i, double value, double arrival);
  // Replaces the config (before start(); throws ConfigError when it does not fit the model).
  void configure(const LiveConfig& config);
  // Starts (or restarts) the run: flow c starts at t0 + start_offsets[c].
  void start(double t0);
  bool started() const;

  // One control tick at time t (s, the clock of the arrivals).
  TickResult tick(double t);

  // ---- outputs of the last tick ----
  int node(int flow) const;                    // -1 before the flow's start
  const std::string& mp_name(int flow) const;  // "" before the start
  bool switched(int flow) const;               // started or switched in the last tick
  // The active MP's goal in the world frame (resolved when the MP became active).
  const Eigen::Vector3d& goal(int flow) const;
  bool has_grip(int flow) const;  // the flow has a grip command feature <flow>.grip
  double grip(int flow) const;    // 1 closed, 0 open (the active MP's; 0 before the start)
  LiveStatus status(int flow) const;
  bool rejected() const;  // the last step refused its input (non-finite)
  // The first fed feature that was too old at the last stale tick (-1: none), and its age (s;
  // infinite when it never arrived).
  int stale_feature() const;
  double stale_age() const;
  const ExecutorState& state() const;
  const std::vector<double>& features() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Per flow of the model file's task, its MPs' learned attractor speed limits (m/s; 0: not learned)
// by MP name, checked against `features` (the caller's feature names; throws InputError naming
// the file when they differ).
std::vector<std::vector<std::pair<std::string, double>>> model_mp_speeds(const std::string& model_file,
                                                                         const std::vector<std::string>& features);

}  // namespace seqsync
