#include "seqsync/eval/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/data/memory.hpp"
#include "seqsync/data/parallel.hpp"
#include "seqsync/data/random.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/eval/trial_runs.hpp"
#include "seqsync/segment/score.hpp"
#include "seqsync/segment/segmenter.hpp"

namespace seqsync::eval {

// The evaluation's variants of sync and mixed; every other name is one of the learner's approaches.
constexpr const char* kSyncVariants[] = {"sync-nogate", "sync-noorder"};
constexpr const char* kMixedVariants[] = {"mixed-noorder"};

const std::vector<std::string>& approach_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (Approach a : all_approaches()) {
      out.push_back(to_string(a));
      if (a == Approach::sync) out.insert(out.end(), std::begin(kSyncVariants), std::end(kSyncVariants));
      if (a == Approach::mixed) out.insert(out.end(), std::begin(kMixedVariants), std::end(kMixedVariants));
    }
    return out;
  }();
  return names;
}

bool approach_config(const std::string& name, LearnerConfig& out) {
  out.joint_gate = true;
  out.order_constraints = true;
  if (name == "sync-nogate" || name == "sync-noorder") {
    out.approach = Approach::sync;
    out.joint_gate = name != "sync-nogate";
    out.order_constraints = name != "sync-noorder";
    return true;
  }
  if (name == "mixed-noorder") {
    out.approach = Approach::mixed;
    out.order_constraints = false;
    return true;
  }
  return parse_approach(name, out.approach);
}

std::string check_approach_names(const std::vector<std::string>& names) {
  if (names.empty()) return "no approaches to evaluate";
  for (const auto& a : names) {
    LearnerConfig lc;
    if (approach_config(a, lc)) continue;
    std::string valid;
    for (const auto& n : approach_names()) valid += (valid.empty() ? "" : ", ") + n;
    return "unknown approach " + quoted_value(a) + " (approaches: " + valid + ")";
  }
  return "";
}

std::string check(const EvalConfig& config) {
  if (config.trials < 1 || config.trials > 100000) return "trials must be in [1, 100000]";
  if (config.demos < 2 || config.demos > 1000) return "demos must be in [2, 1000]";
  if (config.threads < 0) return "threads must be >= 0";
  if (std::string s = check_approach_names(config.approaches); !s.empty()) return s;
  if (!(config.noise >= 0.0) || !std::isfinite(config.noise)) return "noise must be a non-negative number";
  if (!(config.max_start_offset >= 0.0) || !std::isfinite(config.max_start_offset))
    return "the start offset bound must be non-negative";
  if (const std::string s = seqsync::check(config.sync); !s.empty()) return s;
  for (double c : config.classifier_C)
    if (!(c > 0.0) || !std::isfinite(c)) return "the classifier's C values must be positive numbers";
  return "";
}

std::uint64_t eval_bytes(const EvalConfig& config) {
  sim::TeacherConfig tc;
  tc.scene = sim::SceneModel::load(config.scene);
  tc.demonstrations = config.demos;
  const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int parallel = std::min(config.trials, config.threads > 0 ? config.threads : cores);
  return saturated_bytes(2.0 * static_cast<double>(sim::teaching_bytes(tc)) * parallel);
}

std::uint64_t trial_seed(std::uint64_t seed, int trial) {
  constexpr std::uint64_t kTrialStream = 0x747269616cULL;                                         // "trial"
  return derive_seed(seed, kTrialStream, static_cast<std::uint64_t>(trial)) & 0x7FFFFFFFFFFFULL;  // readable in reports
}

std::pair<double, double> wilson95(int k, int n) {
  if (n <= 0) return {0.0, 1.0};
  const double z = 1.959963984540054;
  const double p = static_cast<double>(k) / n;
  const double denom = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double fisher_exact_p(int k1, int n1, int k2, int n2) {
  if (n1 < 0 || n2 < 0 || k1 < 0 || k2 < 0 || k1 > n1 || k2 > n2) return std::numeric_limits<double>::quiet_NaN();
  // Margins: the first row (n1), the successes (k1 + k2), the total; x = the first row's successes.
  const int successes = k1 + k2, total = n1 + n2;
  auto log_choose = [](int n, int k) { return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0); };
  auto log_p = [&](int x) { return log_choose(n1, x) + log_choose(n2, successes - x) - log_choose(total, successes); };
  const int lo = std::max(0, successes - n2), hi = std::min(n1, successes);
  const double observed = log_p(k1);
  // Tables as probable as the observed one up to rounding count as no more probable (R's 1e-7).
  const double bound = observed + std::log1p(1e-7);
  double p = 0.0;
  for (int x = lo; x <= hi; ++x) {
    const double lp = log_p(x);
    if (lp <= bound) p += std::exp(lp);
  }
  return std::min(1.0, p);
}

std::map<std::string, double> versus_sync(const EvalResult& result) {
  std::map<std::string, double> out;
  const auto sync = result.approaches.find("sync");
  if (sync == result.approaches.end()) return out;
  for (const auto& [name, s] : result.approaches)
    if (name != "sync") out[name] = fisher_exact_p(sync->second.successes, sync->second.trials, s.successes, s.trials);
  return out;
}

namespace {

// A trial's demonstrations and start offsets, from its seed alone.
struct TrialData {
  std::uint64_t seed = 0;
  DemoSet set;
  std::vector<SequenceGraph> graphs;
  std::vector<double> offsets;
};

TrialData trial_data(const EvalConfig& config, int trial, const std::shared_ptr<const sim::SceneModel>& scene) {
  TrialData d;
  d.seed = trial_seed(config.seed, trial);
  sim::TeacherConfig tc;
  tc.scene = scene;
  tc.kind = config.teacher;
  tc.demonstrations = config.demos;
  tc.seed = d.seed;
  d.set = sim::teach(tc).set;
  if (config.segmented) {
    SegmenterConfig sc;
    sc.hmm.seed = d.seed;
    const DemoSet found = apply_segmentation(d.set, segment(d.set, sc));
    d.set = named_after(found, d.set, score_segmentation(found, d.set, ScoreConfig{}));
  }
  // The start offset: one flow (in turn, so each start order gets its share of the trials) starts
  // up to max_start_offset later.
  SeededRandom rng(d.seed);
  const int late_flow = trial % static_cast<int>(d.set.task.flows.size());
  d.offsets.assign(d.set.task.flows.size(), 0.0);
  d.offsets[static_cast<size_t>(late_flow)] = rng.uniform(0.0, config.max_start_offset);
  d.graphs = build_sequence_graphs(d.set);
  return d;
}

// Learns approach `name` from the trial's data (into `model`) and reproduces it in `simulation`.
ReproduceRun run_approach(const EvalConfig& config, const TrialData& d, const std::string& name,
                          sim::Simulation& simulation, ReproduceConfig& rc, SkillModel& model) {
  LearnerConfig lc;
  approach_config(name, lc);
  lc.classifier.type = config.classifier;
  lc.seed = d.seed;
  lc.threads = 1;  // trials are the parallel unit
  lc.sync = config.sync;
  if (!config.classifier_C.empty()) lc.classifier.svm_C = lc.classifier.lr_C = config.classifier_C;
  if (config.thesis_labelling) lc.quiet_tolerance = 0.0;
  const SyncAnalysis analysis = find_sync_points(d.graphs, static_cast<int>(d.set.demos.size()), lc.sync);
  model = learn(d.set, d.graphs, analysis, lc);
  rc.noise = config.noise;
  rc.seed = d.seed;
  if (starts_flows_apart(lc.approach)) rc.start_offsets = d.offsets;
  return reproduce(model, simulation, rc);
}

// The faults of every reproduction, parsed once against the scene's task (a bad one is refused
// before the first trial).
std::vector<Fault> parse_faults(const EvalConfig& config, const sim::SceneModel& scene) {
  const Task task = sim::scene_task(scene.spec(), sim::SimConfig{}.control_rate_hz);
  std::vector<Fault> faults;
  for (const std::string& f : config.faults) faults.push_back(parse_fault(f, task));
  return faults;
}

// One trial: teach, (segment,) learn every approach, reproduce each.
std::vector<TrialRun> run_trial(const EvalConfig& config, int trial,
                                const std::shared_ptr<const sim::SceneModel>& scene, const std::vector<Fault>& faults) {
  const TrialData d = trial_data(config, trial, scene);
  std::vector<TrialRun> runs;
  sim::Simulation simulation(scene);
  for (const std::string& name : config.approaches) {
    if (interrupt_requested()) return {};  // an unfinished trial is not counted
    ReproduceConfig rc;
    rc.faults = faults;
    SkillModel model;
    const ReproduceRun r = run_approach(config, d, name, simulation, rc, model);
    if (config.on_run) config.on_run(trial, name, model, r);
    TrialRun out;
    out.trial = trial;
    out.approach = name;
    out.start_offsets = rc.start_offsets;
    out.success = r.outcome.success();
    out.reason = failure_reason(r);
    out.time = r.outcome.time;
    out.error_cases = r.error_cases;
    out.sync_gaps = r.sync_gaps;
    out.sync_group_violations = r.sync_group_violations;
    out.switches = static_cast<int>(
        std::count_if(r.switches.begin(), r.switches.end(), [](const SwitchRecord& s) { return s.from >= 0; }));
    out.stalled = std::any_of(r.stalled_at.begin(), r.stalled_at.end(), [](double s) { return !std::isnan(s); });
    runs.push_back(std::move(out));
  }
  return runs;
}

}  // namespace

struct TrialRunner::State {
  EvalConfig config;
  std::shared_ptr<const sim::SceneModel> scene;
  std::vector<Fault> faults;
};

TrialRunner::TrialRunner(const EvalConfig& config) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  auto state = std::make_unique<State>();
  state->config = config;
  state->scene = sim::SceneModel::load(config.scene);
  state->faults = parse_faults(config, *state->scene);
  state_ = std::move(state);
}

TrialRunner::~TrialRunner() = default;

std::vector<TrialRun> TrialRunner::run(int trial) const {
  return run_trial(state_->config, trial, state_->scene, state_->faults);
}

const std::string& TrialRunner::scene_name() const { return state_->scene->name(); }
const EvalConfig& TrialRunner::config() const { return state_->config; }

EvalResult evaluate(const EvalConfig& config) {
  const TrialRunner runner(config);
  std::vector<std::vector<TrialRun>> per_trial(config.trials);
  int done = 0;
  std::mutex progress_mutex;
  run_parallel(config.trials, config.threads, [&](int t) {
    if (interrupt_requested()) return;
    std::exception_ptr failure;
    try {
      per_trial[t] = runner.run(t);
    } catch (...) {
      failure = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++done;
      if (config.progress) config.progress(done, config.trials);
    }
    if (failure) std::rethrow_exception(failure);
  });
  return summarise_trials(config, runner.scene_name(), std::move(per_trial));
}

EvalResult summarise_trials(const EvalConfig& config, const std::string& scene_name,
                            std::vector<std::vector<TrialRun>> per_trial) {
  EvalResult result;
  result.config = config;
  result.scene = scene_name;
  for (const auto& name : config.approaches) result.approaches[name];
  for (auto& runs : per_trial) {
    result.finished_trials += runs.empty() ? 0 : 1;
    for (TrialRun& r : runs) {
      ApproachSummary& s = result.approaches[r.approach];
      ++s.trials;
      if (r.success)
        ++s.successes;
      else
        ++s.failures[r.reason];
      s.error_cases += r.error_cases;
      s.sync_group_violations += r.sync_group_violations;
      s.stalled_trials += r.stalled ? 1 : 0;
      for (const auto& g : r.sync_gaps) {
        if (!g) {
          ++s.sync_gaps_missing;
          continue;
        }
        s.sync_gap_max = std::max(s.sync_gap_max, *g);
        s.sync_gap_mean += static_cast<double>(*g);
        ++s.sync_gaps_measured;
      }
      result.runs.push_back(std::move(r));
    }
  }
  for (auto& [name, s] : result.approaches)
    if (s.sync_gaps_measured > 0) s.sync_gap_mean /= s.sync_gaps_measured;
  result.interrupted = result.finished_trials < config.trials;
  return result;
}

namespace {

// The wire form of a trial's runs: fixed-size integers and doubles as their bytes, strings and
// vectors with a 64-bit length first.
class ByteWriter {
 public:
  template <typename T>
  void raw(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void text(const std::string& s) {
    raw<std::uint64_t>(s.size());
    out_ += s;
  }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class ByteReader {
 public:
  explicit ByteReader(std::string_view in) : in_(in) {}
  template <typename T>
  T raw() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  // A count of items of at least `item_bytes` each, checked against the bytes left.
  size_t count(size_t item_bytes) {
    const auto n = raw<std::uint64_t>();
    if (n > (in_.size() - at_) / std::max<size_t>(item_bytes, 1)) fail();
    return static_cast<size_t>(n);
  }
  std::string text() {
    const size_t n = count(1);
    std::string s(in_.substr(at_, n));
    at_ += n;
    return s;
  }
  bool done() const { return at_ == in_.size(); }
  [[noreturn]] static void fail() { throw MachineError("a trial's results arrived damaged (truncated or malformed)"); }

 private:
  void need(size_t n) const {
    if (in_.size() - at_ < n) fail();
  }
  std::string_view in_;
  size_t at_ = 0;
};

constexpr std::uint32_t kTrialRunsMagic = 0x53515452;  // "SQTR"

}  // namespace

std::string serialise_trial_runs(const std::vector<TrialRun>& runs) {
  ByteWriter w;
  w.raw(kTrialRunsMagic);
  w.raw<std::uint64_t>(runs.size());
  for (const TrialRun& r : runs) {
    w.raw<std::int64_t>(r.trial);
    w.text(r.approach);
    w.raw<std::uint64_t>(r.start_offsets.size());
    for (double v : r.start_offsets) w.raw(v);
    w.raw<std::uint8_t>(r.success ? 1 : 0);
    w.text(r.reason);
    w.raw(r.time);
    const ErrorCases& e = r.error_cases;
    for (int v : {e.early, e.late, e.wrong_successor, e.async_sync_point, e.stuck}) w.raw<std::int64_t>(v);
    w.raw<std::uint64_t>(r.sync_gaps.size());
    for (const auto& g : r.sync_gaps) {
      w.raw<std::uint8_t>(g ? 1 : 0);
      w.raw<std::int64_t>(g ? *g : 0);
    }
    w.raw<std::int64_t>(r.sync_group_violations);
    w.raw<std::int64_t>(r.switches);
    w.raw<std::uint8_t>(r.stalled ? 1 : 0);
  }
  return w.take();
}

std::vector<TrialRun> parse_trial_runs(std::string_view bytes) {
  ByteReader in(bytes);
  if (in.raw<std::uint32_t>() != kTrialRunsMagic) ByteReader::fail();
  auto integer = [&]() {
    const auto v = in.raw<std::int64_t>();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) ByteReader::fail();
    return static_cast<int>(v);
  };
  auto flag = [&]() {
    const auto v = in.raw<std::uint8_t>();
    if (v > 1) ByteReader::fail();
    return v == 1;
  };
  std::vector<TrialRun> runs(in.count(1));
  for (TrialRun& r : runs) {
    r.trial = integer();
    r.approach = in.text();
    r.start_offsets.resize(in.count(sizeof(double)));
    for (double& v : r.start_offsets) v = in.raw<double>();
    r.success = flag();
    r.reason = in.text();
    r.time = in.raw<double>();
    ErrorCases& e = r.error_cases;
    for (int* v : {&e.early, &e.late, &e.wrong_successor, &e.async_sync_point, &e.stuck}) *v = integer();
    r.sync_gaps.resize(in.count(9));
    for (auto& g : r.sync_gaps) {
      const bool measured = flag();
      const auto v = in.raw<std::int64_t>();
      if (measured) g = static_cast<long>(v);
    }
    r.sync_group_violations = integer();
    r.switches = integer();
    r.stalled = flag();
  }
  if (!in.done()) ByteReader::fail();
  return runs;
}

ReproduceRun rerun_trial(const EvalConfig& config, int trial, const std::string& approach, sim::Simulation& simulation,
                         const ReproduceConfig::SwitchCallback& on_switch, SkillModel* model) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  if (std::find(config.approaches.begin(), config.approaches.end(), approach) == config.approaches.end())
    throw ConfigError("approach '" + approach + "' is not one of the evaluated ones");
  if (trial < 0 || trial >= config.trials) throw ConfigError("no trial " + std::to_string(trial));
  const TrialData d = trial_data(config, trial, simulation.scene_ptr());
  ReproduceConfig rc;
  rc.on_switch = on_switch;
  rc.faults = parse_faults(config, simulation.scene());
  SkillModel learned;
  ReproduceRun run = run_approach(config, d, approach, simulation, rc, learned);
  if (model != nullptr) *model = std::move(learned);
  return run;
}

}  // namespace seqsync::eval
