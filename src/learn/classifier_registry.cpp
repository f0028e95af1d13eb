// The classifier table, built from SEQSYNC_CLASSIFIERS: nothing here changes when a classifier
// is added.
#include "seqsync/learn/classifier_registry.hpp"

namespace seqsync {

const std::vector<const ClassifierRow*>& classifier_rows() {
#define SEQSYNC_CLASSIFIER_ROW_PTR(id) &classifier_row_##id(),
  static const std::vector<const ClassifierRow*> rows{SEQSYNC_CLASSIFIERS(SEQSYNC_CLASSIFIER_ROW_PTR)};
#undef SEQSYNC_CLASSIFIER_ROW_PTR
  return rows;
}

const ClassifierRow& classifier_row(ClassifierType type) { return *classifier_rows()[static_cast<size_t>(type)]; }

const ClassifierRow* classifier_row(ClassifierKind kind) noexcept {
  const int i = static_cast<int>(kind) - static_cast<int>(kind_of(static_cast<ClassifierType>(0)));
  const auto& rows = classifier_rows();
  return i >= 0 && i < static_cast<int>(rows.size()) ? rows[static_cast<size_t>(i)] : nullptr;
}

const ClassifierRow* find_classifier(const std::string& name) {
  for (const ClassifierRow* row : classifier_rows())
    if (name == row->name) return row;
  return nullptr;
}

std::vector<std::string> classifier_names() {
  std::vector<std::string> names;
  for (const ClassifierRow* row : classifier_rows()) names.emplace_back(row->name);
  return names;
}

std::string classifier_choices() {
  std::string out;
  for (const ClassifierRow* row : classifier_rows()) out += (out.empty() ? "" : " | ") + std::string(row->name);
  return out;
}

std::string classifier_choices_quoted() {
  const auto& rows = classifier_rows();
  std::string out;
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i > 0) out += i + 1 == rows.size() ? " or " : ", ";
    out += "'" + std::string(rows[i]->name) + "'";
  }
  return out;
}

std::string classifier_help() {
  std::string out;
  for (const ClassifierRow* row : classifier_rows())
    out += (out.empty() ? "" : " | ") + std::string(row->name) + " (" + row->help + ")";
  return out;
}

}  // namespace seqsync
