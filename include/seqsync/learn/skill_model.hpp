// The learned skill: what the Learner produces and the Executor runs. Immutable once learned;
// saved as a versioned JSON model file (docs/formats.md), the contract between learning and
// execution.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/learn/classifier.hpp"
#include "seqsync/sequence/sequence_graph.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync {

// How transitions are learned (thesis 5 and 6.5):
//   sync:     synchronisation points, classifiers on the global state (the thesis approach)
//   implicit: no synchronisation points, classifiers on the global state (concurrent baseline)
//   local:    no synchronisation points, each flow sees only its own controls and contacts
//   mixed:    synchronisation-point classifiers on the global state, the others local
//   hierarchical: the thesis's second baseline (after Manschitz et al. 2017): a higher-level
//             graph over phases (stretches of one contact state) switches between concurrent
//             per-flow sequence graphs, whose classifiers (global state) switch each flow alone
//   combination: a higher-level graph over the combinations of MPs active together, one
//             classifier per combination switching all flows at once (seqsync's earlier reading
//             of the hierarchical baseline, kept as a further baseline)
enum class Approach { sync, implicit, local, mixed, hierarchical, combination };

// Every approach, in the order choices are listed (CLI, messages).
const std::vector<Approach>& all_approaches();
// "sync, implicit, ...": the approach names joined by `separator`.
std::string approach_choices(const char* separator = ", ");
// Whether a higher-level graph decides, so the flows' own node classifiers are terminal.
inline bool has_higher_level(Approach a) { return a == Approach::hierarchical || a == Approach::combination; }
const char* to_string(Approach a);
const char* to_string(ClassifierType c);
const char* to_string(ClassifierKind k);
// Parse a name; return false when unknown.
bool parse_approach(const std::string& s, Approach& out);
bool parse_classifier_type(const std::string& s, ClassifierType& out);
inline bool uses_sync_points(Approach a) { return a == Approach::sync || a == Approach::mixed; }
// Whether the flows can start at different times (per-flow start offsets): not with the
// combination approach, whose one classifier per MP combination starts all flows together.
inline bool starts_flows_apart(Approach a) { return a != Approach::combination; }

struct ModelTransition {
  TransitionId id;
  int demonstrations = 0;  // how many demonstrations show it
  double mean_time = 0.0;  // s, mean over its occurrences
  int max_per_demo = 1;    // the most occurrences in one demonstration; > 1 for a loop
  bool repeats() const { return max_per_demo > 1; }
};

// One node of a flow's sequence graph: its MP, goal, successors and classifier.
struct ModelNode {
  std::string mp;
  // The MP's attractor goal in the flow's controls: from the set's goals.json when it has one,
  // else the mean end point of the MP's segments in the world frame.
  Eigen::VectorXd goal;
  std::string goal_frame = "world";  // "world" or an object (feature prefix, e.g. "box")
  // m/s: the attractor's speed limit, the median over the MP's segments of the hand's peak speed
  // (estimate_speed); 0: not learned (the executor's default).
  double max_speed = 0.0;
  int initial_count = 0;        // demonstrations starting in it
  std::vector<int> successors;  // node indices; classifier class k >= 1 is successors[k-1]
  TransitionClassifier classifier;
};

struct ModelFlow {
  std::string name;
  std::vector<ModelNode> nodes;              // node index = MP id
  int initial_node = 0;                      // the most frequent first MP (ties: lowest id)
  std::vector<ModelTransition> transitions;  // as in the sequence graph
  int node_index(const std::string& mp) const;
};

// A node of the combination approach's higher-level graph: one combination of MPs active together
// in the demonstrations. Its classifier (global state) picks stay or the next combination.
struct CombinationNode {
  std::vector<int> mps;         // per flow: its node index
  int initial_count = 0;        // demonstrations starting in this combination
  std::vector<int> successors;  // combination node indices; class k >= 1 is successors[k-1]
  TransitionClassifier classifier;
};

// The hierarchical approach's lower level: one MP of a flow within a phase, with the successors
// the flow took from it inside the phase and the classifier (global state) that picks among them.
struct PhaseMp {
  int mp = 0;                   // the flow's node index
  std::vector<int> successors;  // node indices, all MPs of the phase; class k >= 1 is successors[k-1]
  TransitionClassifier classifier;
};

// A flow's concurrent sequence graph within a phase.
struct PhaseFlow {
  int entry = 0;                      // node index the flow enters when the phase begins
  std::vector<PhaseMp> mps;           // the MPs the flow ran in the phase, ascending node index; has `entry`
  const PhaseMp* find(int mp) const;  // nullptr when `mp` is not one of the phase's
};

// A node of the hierarchical approach's higher-level graph: a phase, a stretch of the task over
// which the contact features keep one value (learn/hierarchy.hpp). Its classifier (global state)
// picks stay or the next phase; while it stays, the flows switch on their own within the phase.
struct PhaseNode {
  std::vector<int> contacts;    // per contact feature (contact_features(task) order): 0 or 1
  int visit = 0;                // earlier phases of a demonstration with the same contacts
  int initial_count = 0;        // demonstrations starting in this phase
  std::vector<int> successors;  // phase indices; class k >= 1 is successors[k-1]
  TransitionClassifier classifier;
  std::vector<PhaseFlow> flows;  // per flow, task order
};

struct Provenance {
  std::string seqsync_version;
  std::string input_hash;  // hex content_hash() of the demonstration set
  int demonstrations = 0;
};

struct SkillModel {
  Task task;
  Approach approach = Approach::sync;
  ClassifierConfig classifier;
  SyncConfig sync;
  bool joint_gate = true;        // members of a sync group switch together on one tick
  double quiet_tolerance = 0.0;  // the learner's (LearnerConfig::quiet_tolerance), for provenance
  // s: a flow at a sync group (in the MP before one of the group's transitions) for longer than
  // this has status `stalled` (0: never).
  double stall_after = 0.0;
  std::uint64_t seed = 1;
  std::vector<ModelFlow> flows;                        // task order
  std::vector<std::vector<TransitionId>> sync_groups;  // empty unless uses_sync_points(approach)
  // Transitions of one flow that wait for another flow's earlier transition (thesis 6.4): the
  // executor holds a flow that chose `after` until `before` happened at least `min_lag` ago in
  // this run. Empty unless uses_sync_points(approach) and the learner's order_constraints is on.
  std::vector<OrderConstraint> order_constraints;
  // Only for Approach::hierarchical: the phases and the phase a run starts in. The flows' own
  // node classifiers are terminal; the phases' lower level decides.
  std::vector<PhaseNode> phases;
  int phase_initial = 0;
  // Only for Approach::combination (then the flows' own node classifiers are terminal: the
  // higher level decides).
  std::vector<CombinationNode> combinations;
  int combination_initial = 0;
  // Per feature (task order) the smallest and largest value in the training demonstrations
  // (finite ones); empty in models written before seqsync 0.2, which have no such record.
  std::vector<double> feature_min, feature_max;
  Provenance provenance;

  // "flow: from -> to".
  std::string describe(const TransitionId& id) const;
  // Whether `id` is a loop (a repeating transition of its flow).
  bool repeats(const TransitionId& id) const;
  // MP names per flow, in node order.
  std::vector<std::vector<std::string>> mp_names() const;
};

// ---- model file (JSON) ----

// Serialises a model; the output depends only on the model (byte-identical for equal models).
std::string model_to_json(const SkillModel& model);
// Parses and checks a model file: format, version, every field, indices in range, shapes
// consistent. Throws InputError naming `file` on any defect; unknown fields are errors.
SkillModel parse_model_json(const std::string& text, const std::string& file);
SkillModel load_model(const std::filesystem::path& path);

// Checks that a caller's feature names match the model's, in order. Returns "" when they do.
std::string check_feature_names(const SkillModel& model, const std::vector<std::string>& names);

// Checks that a caller's task (a demonstration set's task.json, a scene's task) is the task the
// model was learned for, by name. Returns "" when it is, else a message naming both tasks.
std::string check_task_name(const SkillModel& model, const std::string& task_name);

// How far a value may leave a feature's training range before out_of_training_range() reports it:
// this fraction of the range's width, at least kTrainingRangeMinMargin (metres, or the feature's unit).
inline constexpr double kTrainingRangeMargin = 0.25;
inline constexpr double kTrainingRangeMinMargin = 0.05;

// The first feature of `x` (model feature order) outside the model's training range by more than
// the margin above, or -1 (also when the model records no ranges). Non-finite values are not
// reported here (the executor rejects them).
int out_of_training_range(const SkillModel& model, const Eigen::Ref<const Eigen::VectorXd>& x);
// "feature 'box.x' = 1.52 is outside the training range [0.2, 0.9] by more than the margin".
std::string training_range_message(const SkillModel& model, int feature, double value);

}  // namespace seqsync
