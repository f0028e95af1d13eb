// The classifier table: one row per classifier type (SEQSYNC_CLASSIFIERS in classifier.hpp), with
// everything seqsync needs to know about it: its name, how it trains, its allocation-free
// decision, its model-file fields and its help text. Training, the executor, the model-file
// reader and writer, the CLI choices and the Python checks all dispatch through this table (as
// BehaviorTree.CPP's factory and dmpbbo's "class" field do), so a classifier is one source file
// (src/learn/classifiers/<id>.cpp) and one registration line.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "seqsync/data/json_field.hpp"
#include "seqsync/learn/decision.hpp"

namespace seqsync {

// The training samples a row trains on: the kept samples, standardised, m rows of p values
// (row-major), their labels, and (for progress) their phase (SamplePhase, per kept sample).
struct TrainingSet {
  int p = 0;
  std::vector<double> z;
  std::vector<int> y;
  std::vector<double> progress;  // NaN where unknown
  std::vector<int> toward;       // kStay: towards no successor

  int size() const { return static_cast<int>(y.size()); }
  const double* row(int i) const { return z.data() + static_cast<std::size_t>(i) * p; }
};

struct ClassifierRow {
  ClassifierType type;
  const char* name;  // CLI value, options.classifier and the classifier's "kind" in a model file
  const char* help;  // one line: what it is (CLI help, docs)

  // Training: fills the type's fields, labels, C (and gamma), cv_accuracy and kind from the set
  // (at least two classes, p >= 1); `fold` is each sample's cross-validation fold (config.folds
  // folds); `seed` the node's seed for any randomness of the solver.
  void (*train)(const TrainingSet& set, const std::vector<int>& fold, const ClassifierConfig& config,
                std::uint64_t seed, TransitionClassifier& c);

  // Decision (real time, allocation-free): how many decision values the model has, the size of
  // the per-model work buffer (DecisionScratch::kernel), the decision values computed from the
  // standardised inputs scratch.z into scratch.dec, and the label chosen from them.
  int (*num_decision_values)(const TransitionClassifier& c) noexcept;
  Eigen::Index (*work_size)(const TransitionClassifier& c) noexcept;
  void (*values)(const TransitionClassifier& c, DecisionScratch& scratch) noexcept;
  int (*choose)(const TransitionClassifier& c, DecisionScratch& scratch) noexcept;
  // How strongly the decision values in scratch.dec favour switching: the margin of the best
  // switch over staying, > 0 where choose() switches (for two classes exactly; learn/switch_score.hpp).
  double (*switch_margin)(const TransitionClassifier& c, const DecisionScratch& scratch) noexcept;

  // Model file: the type's own fields (beside kind, features, mean, scale, labels, C and
  // cv_accuracy, which every trained classifier has), written and read. read() gets the
  // classifier with its common fields read (p = features.size(), k = labels.size() >= 2) and
  // names every error by its field path.
  std::vector<const char*> fields;
  void (*write)(const TransitionClassifier& c, nlohmann::json& out);
  void (*read)(const JsonField& in, TransitionClassifier& c);
};

// Every row, in SEQSYNC_CLASSIFIERS order (row i has type i).
const std::vector<const ClassifierRow*>& classifier_rows();
// The row of a type; of a kind (nullptr for terminal and constant); of a name (nullptr if none).
const ClassifierRow& classifier_row(ClassifierType type);
const ClassifierRow* classifier_row(ClassifierKind kind) noexcept;
const ClassifierRow* find_classifier(const std::string& name);

// The registered names, in table order: {"svm", "sparse-lr", "progress"}.
std::vector<std::string> classifier_names();
// "svm | sparse-lr | progress" (for help texts) and "'svm', 'sparse-lr' or 'progress'" (errors).
std::string classifier_choices();
std::string classifier_choices_quoted();
// "svm (...) | sparse-lr (...) | ...": the names with their help lines.
std::string classifier_help();

// The rows, one per classifier file (src/learn/classifiers/<id>.cpp).
#define SEQSYNC_CLASSIFIER_ROW_DECL(id) const ClassifierRow& classifier_row_##id();
SEQSYNC_CLASSIFIERS(SEQSYNC_CLASSIFIER_ROW_DECL)
#undef SEQSYNC_CLASSIFIER_ROW_DECL

}  // namespace seqsync
