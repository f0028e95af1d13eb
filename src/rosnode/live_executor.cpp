#include "seqsync/rosnode/live_executor.hpp"

#include <cmath>
#include <limits>

#include "seqsync/data/error.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/skill_model.hpp"

namespace seqsync {

const char* to_string(LiveStatus s) {
  switch (s) {
    case LiveStatus::not_started:
      return "not_started";
    case LiveStatus::running:
      return "running";
    case LiveStatus::waiting:
      return "waiting";
    case LiveStatus::rejected:
      return "rejected";
    case LiveStatus::stale:
      return "stale";
    case LiveStatus::stalled:
      return "stalled";
  }
  return "?";
}

const char* to_string(TickResult r) {
  switch (r) {
    case TickResult::stepped:
      return "stepped";
    case TickResult::not_started:
      return "not_started";
    case TickResult::stale:
      return "stale";
    case TickResult::same_time:
      return "same_time";
  }
  return "?";
}

std::string check(const LiveConfig& config, const SkillModel& model) {
  if (!(config.max_age > 0.0) || !std::isfinite(config.max_age))
    return "the maximum input age must be a positive number of seconds";
  if (config.start_offsets.size() > model.flows.size()) return "more start offsets than flows";
  for (double s : config.start_offsets)
    if (!std::isfinite(s) || s < 0.0) return "start offsets must be finite and non-negative";
  return "";
}

namespace {

LiveStatus live_status(FlowStatus s) {
  switch (s) {
    case FlowStatus::not_started:
      return LiveStatus::not_started;
    case FlowStatus::running:
      return LiveStatus::running;
    case FlowStatus::waiting:
      return LiveStatus::waiting;
    case FlowStatus::rejected:
      return LiveStatus::rejected;
    case FlowStatus::stalled:
      return LiveStatus::stalled;
  }
  return LiveStatus::running;
}

}  // namespace

struct LiveExecutor::Impl {
  std::shared_ptr<const SkillModel> owned;
  const SkillModel* model = nullptr;
  LiveConfig config;
  ExecutorState state;
  std::vector<std::uint8_t> fed;
  std::vector<double> features, arrival;
  std::vector<double> starts;  // scratch for reset()
  // Per flow and node: the MP the node stands for (eval::primitive_of, reproduce's) and, for an
  // object-frame goal, the index of the object's x feature (-1: world frame).
  std::vector<std::vector<sim::MovementPrimitive>> primitives;
  std::vector<std::vector<int>> frame_feature;
  std::vector<int> grip_feature;  // per flow: its `<flow>.grip` feature, -1 without a gripper
  std::vector<Eigen::Vector3d> goal;
  std::vector<std::uint8_t> switched;
  std::vector<LiveStatus> status;
  bool rejected = false;
  int stale_feature = -1;
  double stale_age = 0.0;
  double last_t = 0.0;
  bool has_last_t = false;
  bool started = false;

  Impl(const SkillModel& m, const LiveConfig& c, const std::vector<bool>& fed_mask);
  double grip_of(int flow) const {
    const int n = state.flows[static_cast<size_t>(flow)].node;
    return n >= 0 && primitives[static_cast<size_t>(flow)][static_cast<size_t>(n)].grip ? 1.0 : 0.0;
  }
};

LiveExecutor::Impl::Impl(const SkillModel& m, const LiveConfig& c, const std::vector<bool>& fed_mask)
    : model(&m), config(c), state(m) {
  const SkillModel& model = m;
  if (const std::string s = check(c, model); !s.empty()) throw ConfigError(s);
  const int d = static_cast<int>(model.task.features.size());
  if (static_cast<int>(fed_mask.size()) != d)
    throw ConfigError("the fed-feature mask does not have the model's features");
  fed.assign(fed_mask.begin(), fed_mask.end());
  features.assign(static_cast<size_t>(d), 0.0);
  arrival.assign(static_cast<size_t>(d), -std::numeric_limits<double>::infinity());
  starts.assign(model.flows.size(), 0.0);
  const int flows = static_cast<int>(model.flows.size());
  primitives.resize(static_cast<size_t>(flows));
  frame_feature.resize(static_cast<size_t>(flows));
  grip_feature.assign(static_cast<size_t>(flows), -1);
  for (int k = 0; k < flows; ++k) {
    const ModelFlow& f = model.flows[static_cast<size_t>(k)];
    for (int n = 0; n < static_cast<int>(f.nodes.size()); ++n) {
      primitives[static_cast<size_t>(k)].push_back(eval::primitive_of(model, k, n));
      const sim::MovementPrimitive& mp = primitives[static_cast<size_t>(k)].back();
      int x = -1;
      if (mp.frame != sim::kWorldFrame) {
        x = model.task.feature_index(mp.frame + ".x");
        if (x < 0 || model.task.feature_index(mp.frame + ".y") != x + 1 ||
            model.task.feature_index(mp.frame + ".z") != x + 2)
          throw ConfigError("flow " + f.name + ", MP " + mp.name + ": its goal frame '" + mp.frame +
                            "' has no position features " + mp.frame + ".x, .y, .z in the model's task");
      }
      frame_feature[static_cast<size_t>(k)].push_back(x);
    }
    const int g = model.task.feature_index(f.name + ".grip");
    if (g >= 0 && !fed[static_cast<size_t>(g)]) grip_feature[static_cast<size_t>(k)] = g;
  }
  goal.assign(static_cast<size_t>(flows), Eigen::Vector3d::Zero());
  switched.assign(static_cast<size_t>(flows), 0);
  status.assign(static_cast<size_t>(flows), LiveStatus::not_started);
}

LiveExecutor::LiveExecutor(const SkillModel& model, const LiveConfig& config, const std::vector<bool>& fed)
    : impl_(std::make_unique<Impl>(model, config, fed)) {}

LiveExecutor::LiveExecutor(const std::string& model_file, const std::vector<std::string>& features,
                           const LiveConfig& config, const std::vector<bool>& fed) {
  auto model = std::make_shared<const SkillModel>(load_model(model_file));
  if (const std::string s = check_feature_names(*model, features); !s.empty())
    throw InputError(model_file, 0, "the model does not fit the topic map's task: " + s);
  impl_ = std::make_unique<Impl>(*model, config, fed);
  impl_->owned = std::move(model);
}

LiveExecutor::~LiveExecutor() = default;

const SkillModel& LiveExecutor::model() const { return *impl_->model; }
int LiveExecutor::num_flows() const { return static_cast<int>(impl_->model->flows.size()); }
int LiveExecutor::num_features() const { return static_cast<int>(impl_->features.size()); }
const std::string& LiveExecutor::flow_name(int flow) const {
  return impl_->model->flows[static_cast<size_t>(flow)].name;
}
const std::string& LiveExecutor::feature_name(int feature) const {
  return impl_->model->task.features[static_cast<size_t>(feature)];
}
double LiveExecutor::rate_hz() const { return impl_->model->task.rate_hz; }

void LiveExecutor::set_feature(int i, double value, double arrival) {
  impl_->features[static_cast<size_t>(i)] = value;
  impl_->arrival[static_cast<size_t>(i)] = arrival;
}
bool LiveExecutor::started() const { return impl_->started; }
int LiveExecutor::node(int flow) const { return impl_->state.flows[static_cast<size_t>(flow)].node; }
bool LiveExecutor::switched(int flow) const { return impl_->switched[static_cast<size_t>(flow)] != 0; }
const Eigen::Vector3d& LiveExecutor::goal(int flow) const { return impl_->goal[static_cast<size_t>(flow)]; }
bool LiveExecutor::has_grip(int flow) const { return impl_->grip_feature[static_cast<size_t>(flow)] >= 0; }
double LiveExecutor::grip(int flow) const { return impl_->grip_of(flow); }
LiveStatus LiveExecutor::status(int flow) const { return impl_->status[static_cast<size_t>(flow)]; }
bool LiveExecutor::rejected() const { return impl_->rejected; }
int LiveExecutor::stale_feature() const { return impl_->stale_feature; }
double LiveExecutor::stale_age() const { return impl_->stale_age; }
const ExecutorState& LiveExecutor::state() const { return impl_->state; }
const std::vector<double>& LiveExecutor::features() const { return impl_->features; }

const std::string& LiveExecutor::mp_name(int flow) const {
  static const std::string none;
  const int n = node(flow);
  return n < 0 ? none : impl_->primitives[static_cast<size_t>(flow)][static_cast<size_t>(n)].name;
}

void LiveExecutor::configure(const LiveConfig& config) {
  if (const std::string s = check(config, *impl_->model); !s.empty()) throw ConfigError(s);
  impl_->config = config;
}

void LiveExecutor::start(double t0) {
  Impl& m = *impl_;
  for (size_t c = 0; c < m.starts.size(); ++c)
    m.starts[c] = t0 + (c < m.config.start_offsets.size() ? m.config.start_offsets[c] : 0.0);
  reset(*m.model, m.state, m.starts);
  for (size_t c = 0; c < m.status.size(); ++c) {
    m.status[c] = LiveStatus::not_started;
    m.switched[c] = 0;
  }
  m.has_last_t = false;
  m.rejected = false;
  m.started = true;
}

TickResult LiveExecutor::tick(double t) {
  Impl& m = *impl_;
  for (auto& s : m.switched) s = 0;
  if (!m.started) return TickResult::not_started;
  if (m.has_last_t && !(t > m.last_t)) return TickResult::same_time;
  m.last_t = t;
  m.has_last_t = true;
  // Staleness first: a too-old input holds every flow (the Executor does not see the tick, so
  // nothing can switch on values that no longer describe the robot).
  m.stale_feature = -1;
  for (size_t i = 0; i < m.fed.size(); ++i) {
    if (m.fed[i] == 0 || t - m.arrival[i] <= m.config.max_age) continue;
    m.stale_feature = static_cast<int>(i);
    m.stale_age = t - m.arrival[i];
    break;
  }
  if (m.stale_feature >= 0) {
    for (size_t c = 0; c < m.status.size(); ++c)
      m.status[c] =
          m.state.flows[c].node >= 0 || t >= m.state.flows[c].start_time ? LiveStatus::stale : LiveStatus::not_started;
    return TickResult::stale;
  }
  // The commands (grip) are the executor's own: the active MP's, as the simulation reports them.
  for (size_t c = 0; c < m.grip_feature.size(); ++c)
    if (m.grip_feature[c] >= 0) m.features[static_cast<size_t>(m.grip_feature[c])] = m.grip_of(static_cast<int>(c));
  const StepResult r = step(*m.model, m.state, t, m.features.data(), static_cast<int>(m.features.size()));
  m.rejected = r == StepResult::input_rejected;
  for (size_t c = 0; c < m.status.size(); ++c) {
    const FlowState& f = m.state.flows[c];
    m.status[c] = live_status(f.status);
    if (!f.switched) continue;
    m.switched[c] = 1;
    // Resolve the new MP's goal now, as Simulation::set_primitive does for reproduce.
    const sim::MovementPrimitive& mp = m.primitives[c][static_cast<size_t>(f.node)];
    const int x = m.frame_feature[c][static_cast<size_t>(f.node)];
    m.goal[c] = mp.goal;
    if (x >= 0)
      m.goal[c] += Eigen::Vector3d(m.features[static_cast<size_t>(x)], m.features[static_cast<size_t>(x + 1)],
                                   m.features[static_cast<size_t>(x + 2)]);
  }
  return TickResult::stepped;
}

std::vector<std::vector<std::pair<std::string, double>>> model_mp_speeds(const std::string& model_file,
                                                                         const std::vector<std::string>& features) {
  const SkillModel model = load_model(model_file);
  if (const std::string s = check_feature_names(model, features); !s.empty())
    throw InputError(model_file, 0, "the model does not fit: " + s);
  std::vector<std::vector<std::pair<std::string, double>>> speeds(model.flows.size());
  for (int c = 0; c < static_cast<int>(model.flows.size()); ++c)
    for (int n = 0; n < static_cast<int>(model.flows[static_cast<size_t>(c)].nodes.size()); ++n) {
      const sim::MovementPrimitive mp = eval::primitive_of(model, c, n);
      speeds[static_cast<size_t>(c)].emplace_back(mp.name, mp.max_speed);
    }
  return speeds;
}

}  // namespace seqsync
