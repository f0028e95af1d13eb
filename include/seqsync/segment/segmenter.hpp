// The Segmenter (thesis 4.2.1): from raw demonstrations to MP labels. Per flow, cut candidates
// (speed minima of the controls, contact changes) split every demonstration into segments; a
// goal HMM fitted over all demonstrations assigns each segment to an MP; consecutive segments of
// the same MP merge. Output: per-sample labels `<flow>_mp<k>` and each MP's learned goal.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/goals.hpp"
#include "seqsync/segment/cut_candidates.hpp"
#include "seqsync/segment/goal_hmm.hpp"
#include "seqsync/segment/sync_pass.hpp"

namespace seqsync {

struct SegmenterConfig {
  CutConfig cuts;
  GoalHmmConfig hmm;                   // hmm.seed seeds the HMM's initialisations
  std::map<std::string, int> num_mps;  // flow -> number of MPs; flows not listed use BIC
  int threads = 0;                     // flows segmented in parallel (0: hardware concurrency)
  SyncPassConfig sync;                 // the second pass over all flows (sync.enabled: on by default)
  // Orientation in the goal HMM's observations, for flows with quaternion features <prefix>.q0..q3
  // beside controls <prefix>.x/.y/.z: metres one radian of rotation counts as (0: position only).
  double orientation_scale = 0.0;
};

// The quaternion features (4 indices, q0..q3) of flow `flow`: `<prefix>.q0..q3` where the flow's
// controls are `<prefix>.x/.y/.z`; empty when the task has none.
std::vector<int> orientation_features(const Task& task, int flow);

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const SegmenterConfig& config);

struct FlowSegmentation {
  std::string flow;
  std::vector<std::string> mp_names;         // "<flow>_mp<k>", k from 0 by first appearance
  std::vector<MpGoal> goals;                 // per MP: frame and goal (one value per control)
  std::vector<std::vector<int>> labels;      // [demo][sample]: MP id
  std::vector<std::vector<int>> candidates;  // [demo]: the cut candidates (first samples of segments)
  SpeedThresholds thresholds;
  int num_states = 0;           // HMM states fitted (some may end up unused)
  std::vector<double> bic;      // BIC of each number of MPs tried, from hmm.min_mps up; empty when given
  double log_likelihood = 0.0;  // of the chosen HMM
};

struct Segmentation {
  std::vector<FlowSegmentation> flows;  // in task order
  SyncPassReport sync;                  // what the second pass changed (zeros when off)
};

// Segments every flow of `set` (labels it may have are ignored): each flow on its own, then the
// synchronisation-aware second pass over all flows (config.sync, sync_pass.hpp), then each MP's
// goal from its final labels. Throws ConfigError when the set has no demonstrations or
// config.num_mps names an unknown flow.
Segmentation segment(const DemoSet& set, const SegmenterConfig& config);

// What `seqsync segment --json` prints (one serialiser for every front end; fields in
// docs/segmentation.md): per flow the MPs, segments, thresholds and goals, the second pass's
// report and the consistency of the labels (measure_consistency, window config.sync.window_s).
// `labelled`: apply_segmentation(set, seg).
std::string segmentation_report_json(const DemoSet& labelled, const Segmentation& seg, const SegmenterConfig& config);

// Renumbers flow `flow`'s MPs (`labels`, whatever ids they hold) as `<flow>_mp<k>`, k from 0 in
// order of first appearance (demonstrations in order, then time), dropping ids no sample has, and
// learns each MP's goal from its runs (fit_goal's frame rule, margin config.hmm.frame_margin):
// fills mp_names and goals of `out`.
void name_mps_and_learn_goals(const DemoSet& set, int flow, FlowSegmentation& out, const SegmenterConfig& config);

// `set` labelled by `segmentation` (replacing any labels), with its goals as set.goals.
DemoSet apply_segmentation(const DemoSet& set, const Segmentation& segmentation);

}  // namespace seqsync
