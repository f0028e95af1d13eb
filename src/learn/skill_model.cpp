#include "seqsync/learn/skill_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "seqsync/data/text_fields.hpp"
#include "seqsync/learn/classifier_registry.hpp"

namespace seqsync {

const char* to_string(Approach a) {
  switch (a) {
    case Approach::sync:
      return "sync";
    case Approach::implicit:
      return "implicit";
    case Approach::local:
      return "local";
    case Approach::mixed:
      return "mixed";
    case Approach::hierarchical:
      return "hierarchical";
    case Approach::combination:
      return "combination";
  }
  return "?";
}

const char* to_string(ClassifierType c) { return classifier_row(c).name; }

const char* to_string(ClassifierKind k) {
  if (k == ClassifierKind::terminal) return "terminal";
  if (k == ClassifierKind::constant) return "constant";
  const ClassifierRow* row = classifier_row(k);
  return row != nullptr ? row->name : "?";
}

const std::vector<Approach>& all_approaches() {
  static const std::vector<Approach> all = {Approach::sync,  Approach::implicit,     Approach::local,
                                            Approach::mixed, Approach::hierarchical, Approach::combination};
  return all;
}

std::string approach_choices(const char* separator) {
  std::string out;
  for (Approach a : all_approaches()) out += (out.empty() ? "" : separator) + std::string(to_string(a));
  return out;
}

bool parse_approach(const std::string& s, Approach& out) {
  for (Approach a : all_approaches()) {
    if (s == to_string(a)) {
      out = a;
      return true;
    }
  }
  return false;
}

bool parse_classifier_type(const std::string& s, ClassifierType& out) {
  const ClassifierRow* row = find_classifier(s);
  if (row != nullptr) out = row->type;
  return row != nullptr;
}

const PhaseMp* PhaseFlow::find(int mp) const {
  for (const PhaseMp& m : mps)
    if (m.mp == mp) return &m;
  return nullptr;
}

int ModelFlow::node_index(const std::string& mp) const {
  for (size_t i = 0; i < nodes.size(); ++i)
    if (nodes[i].mp == mp) return static_cast<int>(i);
  return -1;
}

std::string SkillModel::describe(const TransitionId& id) const {
  const ModelFlow& f = flows[id.flow];
  return f.name + ": " + (id.is_start() ? std::string("start") : f.nodes[id.from].mp) + " -> " + f.nodes[id.to].mp;
}

bool SkillModel::repeats(const TransitionId& id) const {
  for (const ModelTransition& t : flows[id.flow].transitions)
    if (t.id == id) return t.repeats();
  return false;
}

std::string check_feature_names(const SkillModel& model, const std::vector<std::string>& names) {
  const auto& expected = model.task.features;
  if (names.size() != expected.size()) {
    return "the model expects " + std::to_string(expected.size()) + " features, got " + std::to_string(names.size());
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (names[i] != expected[i]) {
      return "feature " + std::to_string(i) + " is '" + names[i] + "', the model expects '" + expected[i] + "'";
    }
  }
  return "";
}

std::string check_task_name(const SkillModel& model, const std::string& task_name) {
  if (task_name == model.task.name) return "";
  return "the model was learned for the task " + quoted_value(model.task.name) + ", not " + quoted_value(task_name) +
         " (--allow-task-mismatch runs it all the same)";
}

namespace {

double training_range_margin(const SkillModel& model, size_t feature) {
  return std::max(kTrainingRangeMargin * (model.feature_max[feature] - model.feature_min[feature]),
                  kTrainingRangeMinMargin);
}

}  // namespace

int out_of_training_range(const SkillModel& model, const Eigen::Ref<const Eigen::VectorXd>& x) {
  const size_t d = model.feature_min.size();
  if (d == 0 || model.feature_max.size() != d || static_cast<size_t>(x.size()) != d) return -1;
  for (size_t i = 0; i < d; ++i) {
    const double lo = model.feature_min[i], hi = model.feature_max[i], margin = training_range_margin(model, i);
    const double v = x[static_cast<Eigen::Index>(i)];
    if (std::isfinite(v) && (v < lo - margin || v > hi + margin)) return static_cast<int>(i);
  }
  return -1;
}

std::string training_range_message(const SkillModel& model, int feature, double value) {
  char text[160];
  std::snprintf(text, sizeof(text), " = %.4g is outside the training range [%.4g, %.4g] by more than %.4g", value,
                model.feature_min[feature], model.feature_max[feature],
                training_range_margin(model, static_cast<size_t>(feature)));
  return "feature " + quoted_value(model.task.features[feature]) + text +
         " (the model has not seen this situation; docs/formats.md, \"Training range\")";
}

std::vector<std::vector<std::string>> SkillModel::mp_names() const {
  std::vector<std::vector<std::string>> names;
  for (const auto& f : flows) {
    names.emplace_back();
    for (const auto& n : f.nodes) names.back().push_back(n.mp);
  }
  return names;
}

}  // namespace seqsync
