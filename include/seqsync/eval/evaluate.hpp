// The evaluation harness (thesis 5, with many trials instead of one): each trial teaches a fresh
// demonstration set, learns every approach from the same data, reproduces each in closed loop with
// a random start offset and sensor noise, and judges the runs against the scene's ground truth.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "seqsync/eval/reproduce.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::eval {

// The approaches compared: the thesis's (sync), the same without the joint gate (sync-nogate) or
// without order constraints (sync-noorder), and the baselines implicit, local, hierarchical, mixed
// (and mixed without order constraints, mixed-noorder: local classifiers cannot see the other flow,
// so there the constraints carry the order alone).
const std::vector<std::string>& approach_names();
// The learner config of an approach name; false when unknown.
bool approach_config(const std::string& name, LearnerConfig& out);
// "" when every name is an approach, else a message for the first that is not, with the valid
// names: "unknown approach 'implicitt' (approaches: sync, sync-nogate, ...)"; "no approaches" when
// `names` is empty.
std::string check_approach_names(const std::vector<std::string>& names);

struct EvalConfig {
  std::string scene = "box";  // a built-in scene's name or a scene file's path
  int trials = 10;
  std::vector<std::string> approaches = {"sync", "sync-noorder", "sync-nogate", "implicit", "local", "hierarchical"};
  bool segmented = false;                                 // learn from the Segmenter's labels instead of the teacher's
  sim::TeacherKind teacher = sim::TeacherKind::scripted;  // the teacher of every trial's demonstrations
  bool thesis_labelling = false;  // learn without seqsync's two labelling rules (LearnerConfig::quiet_tolerance 0)
  int demos = 10;                 // demonstrations per trial
  int threads = 0;                // trials in parallel (0: hardware concurrency)
  std::uint64_t seed = 1;
  double noise = 0.002;           // m: sensor noise on the executor's position features
  double max_start_offset = 2.0;  // s: one flow starts uniformly within [0, this] later
  ClassifierType classifier = ClassifierType::svm;
  // The learner's synchronisation-point settings for every approach (LearnerConfig::sync).
  SyncConfig sync;
  // The classifier's C: the values its cross-validation chooses from (ClassifierConfig::svm_C or
  // lr_C); empty: the classifier's own grid.
  std::vector<double> classifier_C;
  // Faults injected in every trial's reproductions (parse_fault's forms, reproduce.hpp).
  std::vector<std::string> faults;
  // Called after every finished trial (from worker threads, serialised): done, total.
  std::function<void(int, int)> progress;
  // Called after every reproduction with the model it ran (from worker threads, concurrently: the
  // callee serialises what it shares): trial, approach, model, run. eval --keep-runs writes them.
  std::function<void(int, const std::string&, const SkillModel&, const ReproduceRun&)> on_run;
};

std::string check(const EvalConfig& config);
// The memory evaluate(config) needs at most: per trial running at once, its demonstrations (as
// sim::teaching_bytes) twice (the teacher's and the Segmenter's labels).
std::uint64_t eval_bytes(const EvalConfig& config);

// One reproduction of one approach in one trial.
struct TrialRun {
  int trial = 0;
  std::string approach;
  std::vector<double> start_offsets;
  bool success = false;
  std::string reason;  // failure reason identifier, "" on success
  double time = 0.0;
  ErrorCases error_cases;
  std::vector<std::optional<long>> sync_gaps;
  int sync_group_violations = 0;  // ReproduceRun::sync_group_violations
  bool stalled = false;           // a flow's status was `stalled` at some tick
  int switches = 0;               // MP switches of all flows (starts not counted)
};

struct ApproachSummary {
  int successes = 0;
  int trials = 0;
  std::map<std::string, int> failures;  // reason -> count
  ErrorCases error_cases;
  long sync_gap_max = 0;  // ticks, over every measured gap
  double sync_gap_mean = 0.0;
  int sync_gaps_measured = 0;
  int sync_gaps_missing = 0;      // a member never switched
  int sync_group_violations = 0;  // summed over the trials (0 whenever the joint gate is on)
  int stalled_trials = 0;         // trials in which a flow was stalled
  double rate() const { return trials > 0 ? static_cast<double>(successes) / trials : 0.0; }
};

struct EvalResult {
  EvalConfig config;
  std::string scene;  // the scene's name
  std::map<std::string, ApproachSummary> approaches;
  std::vector<TrialRun> runs;  // by trial, then approach order
  // Stopped by an interrupt (interrupt_requested(), data/interrupt.hpp): only the trials that
  // finished every approach are counted, in runs and in the summaries.
  bool interrupted = false;
  int finished_trials = 0;
};

// Runs the evaluation. Trials run in parallel and the result depends only on the config (and
// not on the number of threads). Throws InputError on an invalid config. Once an interrupt is
// requested no trial starts and a trial under way stops before its next approach: the result holds
// the finished trials and says it was interrupted.
EvalResult evaluate(const EvalConfig& config);

// Runs trial `trial` of `config` again for one of its approaches, in `simulation` (of the config's
// scene), calling `on_switch` at its switches: the same demonstrations, model, offsets and noise,
// so the same run as in evaluate(config) (for pictures of a failed trial). Throws ConfigError on
// a bad config, trial or approach.
// `model`, when given, receives the model the run learned.
ReproduceRun rerun_trial(const EvalConfig& config, int trial, const std::string& approach, sim::Simulation& simulation,
                         const ReproduceConfig::SwitchCallback& on_switch = {}, SkillModel* model = nullptr);

// The 95% Wilson score interval of k successes in n trials.
std::pair<double, double> wilson95(int k, int n);

// The two-sided p-value of Fisher's exact test on the 2x2 table (k1 of n1 successes against k2 of
// n2): the probability, under the hypergeometric law of the table with its margins fixed, of the
// tables no more probable than the observed one (R's fisher.test, scipy's fisher_exact).
double fisher_exact_p(int k1, int n1, int k2, int n2);

// Per approach other than sync, Fisher's p of its successes against sync's (empty without sync).
std::map<std::string, double> versus_sync(const EvalResult& result);

// The seed of trial `trial` (its teacher, segmenter, learner folds and noise).
std::uint64_t trial_seed(std::uint64_t seed, int trial);

}  // namespace seqsync::eval
