// The evaluation as independent work items, one trial each, for spreading them over processes
// (`mpirun seqsync eval`, `seqsync sweep`): run any trial on its own, pass its plain results
// between processes as exact bytes, and summarise the gathered trials with evaluate()'s own code,
// so the result equals evaluate(config) bit for bit.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "seqsync/eval/evaluate.hpp"

namespace seqsync::eval {

// An evaluation ready to run trials: its config checked, the scene loaded and the faults parsed
// once (a bad config or fault throws ConfigError here, before the first trial). run() may be
// called from several threads at once.
class TrialRunner {
 public:
  explicit TrialRunner(const EvalConfig& config);
  ~TrialRunner();
  // Trial `trial` (0 .. trials - 1) of every approach, in config.approaches order; empty when an
  // interrupt was requested before its last approach finished (the trial is not counted).
  std::vector<TrialRun> run(int trial) const;
  const std::string& scene_name() const;
  const EvalConfig& config() const;

 private:
  struct State;
  std::unique_ptr<const State> state_;
};

// The evaluation's result from its trials' runs: per_trial[t] the runs of trial t (config.trials
// entries; an empty one is an unfinished trial). evaluate(config) is
// summarise_trials(config, scene, {run(0), ..., run(trials - 1)}).
EvalResult summarise_trials(const EvalConfig& config, const std::string& scene_name,
                            std::vector<std::vector<TrialRun>> per_trial);

// A trial's runs as bytes and back: every double bit for bit (its IEEE 754 bytes), so the results
// a process gathers are the ones computed. Host byte order: the processes of one job run the same
// build on machines of one architecture. parse_trial_runs throws MachineError on bytes that are
// not such a message (a transport fault).
std::string serialise_trial_runs(const std::vector<TrialRun>& runs);
std::vector<TrialRun> parse_trial_runs(std::string_view bytes);

}  // namespace seqsync::eval
