// The Learner (thesis Algorithm 3): trains one transition classifier per sequence-graph node.
// With synchronisation points, the classifiers of the transitions in one sync group are trained
// on the same data (the split taken at the latest member's time), so they switch together.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seqsync/learn/skill_model.hpp"

namespace seqsync {

struct LearnerConfig {
  Approach approach = Approach::sync;
  ClassifierConfig classifier;
  SyncConfig sync;
  bool joint_gate = true;
  // Store the analysis's order constraints (thesis 6.4) in the model, for the executor to enforce
  // (approaches with synchronisation points only; `learn --no-order-constraints` turns it off).
  bool order_constraints = true;
  std::uint64_t seed = 1;
  int threads = 0;  // classifiers trained in parallel; 0 = hardware concurrency
  // The quiet tail before a switch: the last samples before a transition whose state (the
  // classifier's features) stays within this many set standard deviations of the state at the
  // transition are labelled *switch*, not *stay*. A teacher that waits a random time at a goal
  // produces the same state for stay and switch; labelling that wait "switch" says "switch once
  // here", which a closed loop can act on (0: off, the thesis's labelling).
  double quiet_tolerance = 0.05;
  // s: how long a flow may be at a sync group (in the MP before one of its transitions) before its
  // status is `stalled` (SkillModel::stall_after). 0: three times the longest a flow was in such an
  // MP before a joint switch in the demonstrations, at least kMinStallAfter.
  double stall_after = 0.0;
};
inline constexpr double kMinStallAfter = 1.0;
// The default stall_after of a set: 3 x the longest time a member flow spent in the MP before a
// joint switch of a sync group (from entering it to the switch), at least kMinStallAfter; 0 when
// the analysis has no sync group.
double default_stall_after(const DemoSet& set, const SyncAnalysis& analysis);

std::string check(const LearnerConfig& config);

// The training data of one node's classifier: samples (columns of the demonstrations' F) and
// their classes (kStay or successor k >= 1).
struct NodeTrainingData {
  std::vector<SampleRange> ranges;  // sample ranges, each with one class
  std::vector<int> classes;         // class of each range
  // Per range (may be empty: all false): keep only its quiet head, the first sample and those
  // after it that stay within the quiet tolerance of it. Set on the data after a switch that
  // closes a loop, whose next MP covers the ground of this one (a Pull after a Push).
  std::vector<std::uint8_t> quiet_head;
  friend bool operator==(const NodeTrainingData&, const NodeTrainingData&) = default;
};

// Builds the training data of node `node` of graph `g` (Algorithm 3's replacement step when
// `analysis` is given: for every demonstration and sync group, each member's before/after data
// are those of the member that switches last).
NodeTrainingData node_training_data(const SequenceGraph& g, int node, const std::vector<SequenceGraph>& graphs,
                                    const SyncAnalysis* analysis);

// A node's training samples (whole feature vectors, one column each) and their classes, after the
// quiet-tail rule (LearnerConfig::quiet_tolerance): the last samples before a switch that are
// within the tolerance (in units of `spread`, the set's standard deviations, over `features`) of
// the state at the switch are labelled with the switch's class; and stay samples of another
// demonstration indistinguishable from such a quiet switch state are dropped (switching there
// was demonstrated).
// `phase` gives each sample's progress through its MP (0 at the range's first sample, 1 at the
// last before the switch) and the successor it leads to (kStay for a demonstration ending in the
// MP); samples after the switch have none (NaN). The progress classifier learns from it.
struct LabelledSamples {
  Eigen::MatrixXd X;
  std::vector<int> y;
  SamplePhase phase;
};
// `noise` (optional): per feature, the sensor noise (noise_levels()); the quiet tolerance of a feature
// is never below six times its noise, so noise alone does not end a quiet tail
// (two noisy samples differ by more with a probability of about 2e-5).
LabelledSamples node_samples(const DemoSet& set, const NodeTrainingData& data, const std::vector<int>& features,
                             const LearnerConfig& config, const FeatureScaling& spread,
                             const Eigen::VectorXd* noise = nullptr);

// Per feature, a robust estimate of the sensor noise of a set: the median absolute difference of
// successive samples over all demonstrations, scaled to a standard deviation (1.4826 / sqrt 2).
Eigen::VectorXd noise_levels(const DemoSet& set);

// The feature indices a node's classifier reads under an approach: the flow's controls and contacts,
// or every feature when `global`; never a command (FlowSpec::commands).
std::vector<int> classifier_features(const Task& task, int flow, bool global);

// ---- the stages of learn() ----

// Goal estimation: the attractor goal of node `n` of graph `g` in the flow's controls: the set's
// goals.json entry when it has one, else the mean settled end point of the MP's segments (world
// frame).
MpGoal estimate_goal(const DemoSet& set, const SequenceGraph& g, const SequenceNode& n);

// Speed estimation: the attractor's speed limit of node `n` (m/s): the median over the MP's segments
// of the peak speed of the flow's controls (flow_speed, +-kSpeedSmoothing_s), at least
// kMinMpSpeed; 0 when no segment has kMinSpeedSamples samples. A demonstration carried slowly (a
// tray with a loose ball) is reproduced as slowly, not at the executor's default speed.
inline constexpr double kSpeedSmoothing_s = 0.04, kMinMpSpeed = 0.05;
inline constexpr int kMinSpeedSamples = 3;
double estimate_speed(const DemoSet& set, const SequenceGraph& g, const SequenceNode& n);

// Feature choice: whether a node's classifier reads the global state (all features) under an
// approach, or only its flow's controls and contacts (local; mixed outside sync groups).
bool reads_global_state(Approach approach, bool leaves_through_sync_group);

// The named seed streams of the learner: derive_seed(config.seed, stream, a, b).
inline constexpr std::uint64_t kNodeSeeds = 1;       // (flow, node) of a node outside sync groups
inline constexpr std::uint64_t kSyncGroupSeeds = 2;  // (group): every member node trains alike
inline constexpr std::uint64_t kHierarchySeeds = 3;  // (combination node) of the combination approach
inline constexpr std::uint64_t kPhaseSeeds = 4;      // (phase) of the hierarchical approach
inline constexpr std::uint64_t kPhaseMpSeeds = 5;    // (phase, flow << 32 | MP): a flow's MP in a phase

// Training plan: one job per flow node with successors (none for hierarchical and combination,
// whose higher level and phases decide), with the sync group it leaves through (-1: none) and its seed.
struct TrainingJob {
  int flow = 0;
  int node = 0;
  int sync_group = -1;
  std::uint64_t seed = 0;
};
std::vector<TrainingJob> training_plan(const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis,
                                       const LearnerConfig& config);

// A probable label typo (a mistyped "Lfit" for "Lift" on one sample becomes an MP of its own): an
// MP whose every run is shorter than kMinMpSamples samples, or one that occurs in a single
// demonstration of a set of at least kMinDemosForRareMp. `line` is the CSV line of the MP's first
// sample (the header is line 1).
struct LabelWarning {
  std::string file;  // the demonstration's file name
  int line = 0;
  std::string flow, mp;
  std::string problem;  // "lasts 1 sample (every run shorter than 3)", "occurs in 1 of 8 demonstrations"
};
inline constexpr int kMinMpSamples = 3;
inline constexpr int kMinDemosForRareMp = 3;
// The warnings of a labelled set, by flow then MP id; empty for an unlabelled set.
std::vector<LabelWarning> suspicious_labels(const DemoSet& set);

// Learns a model from a labelled demonstration set (at least two demonstrations).
// `where` names the input in error messages. Throws InputError on bad input.
SkillModel learn(const DemoSet& set, const LearnerConfig& config, const std::string& where = "");

// The same, reusing graphs and a sync analysis already computed from `set`.
SkillModel learn(const DemoSet& set, const std::vector<SequenceGraph>& graphs, const SyncAnalysis& analysis,
                 const LearnerConfig& config);

}  // namespace seqsync
