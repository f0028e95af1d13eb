// Scoring a segmentation against a reference labelling of the same demonstrations (ground truth of
// a simulated teacher, or a human's segmentation): label accuracy after optimally matching MP
// names, transition timing errors, and boundary precision/recall/F1 within a tolerance.
#pragma once

#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

struct ScoreConfig {
  double tolerance = 0.25;  // s: a found boundary this close to a reference boundary matches it
  // When set, the reference is first relabelled by the core label rule (merge_rest): samples with
  // this label (e.g. "rest" of an imported human segmentation) join the MP before them.
  std::string rest_label;
};

// Returns an empty string when valid, otherwise what is wrong.
std::string check(const ScoreConfig& config);

struct TimingError {
  double mean = 0.0, median = 0.0, max = 0.0;  // s; 0 when there are no reference transitions
  int count = 0;                               // reference transitions
};

struct FlowScore {
  std::string flow;
  // match[k]: the reference MP id matched to found MP k (-1: none), maximising matching samples.
  std::vector<int> match;
  double accuracy = 0.0;  // fraction of samples whose found label maps to the reference label
  // For each reference transition (label change), the distance to the nearest found one in the
  // same demonstration (the demonstration's duration when it has none).
  TimingError timing;
  // Boundaries matched one to one, nearest pairs first, when within the tolerance.
  int reference_boundaries = 0, found_boundaries = 0, matched_boundaries = 0;
  // precision = matched / found (1 when nothing was found), recall = matched / reference (1 when
  // there is nothing to find), f1 their harmonic mean (0 when either is 0).
  double precision = 1.0, recall = 1.0, f1 = 1.0;
};

struct SegmentationScore {
  double tolerance = 0.0;
  std::vector<FlowScore> flows;  // in the found set's task order
};

// Pairs demonstrations by name; both sets must be labelled, hold the same demonstration names,
// flows and sample times. Throws InputError naming `found_where` or `reference_where` otherwise.
SegmentationScore score_segmentation(const DemoSet& found, const DemoSet& reference, const ScoreConfig& config,
                                     const std::string& found_where = "", const std::string& reference_where = "");

// `set` with every run of `rest_label` samples relabelled as the MP before it (the label rule of
// demonstration sets: a flow waiting at a goal is still in the MP that brought it there); a run
// at the very start takes the MP after it. Flows whose labels are all `rest_label` keep them.
DemoSet merge_rest(const DemoSet& set, const std::string& rest_label);

// The matched name of found MP k of a flow in the reference ("" when unmatched).
std::string matched_name(const DemoSet& reference, const FlowScore& score, int k);

// `found` with its MPs renamed to the reference MPs they match (`score`, from score_segmentation of
// the two; goals renamed with them; label ids unchanged). Used by eval --labels segmented, so the
// scene's outcome rules, which name MPs ("reached left.Retreat"), judge a model learned from the
// Segmenter's labels as one learned from the teacher's, and by segment-score -o. An MP that matches
// nothing keeps its name; a flow whose renaming would merge two MPs keeps all its found names.
DemoSet named_after(const DemoSet& found, const DemoSet& reference, const SegmentationScore& score);

}  // namespace seqsync
