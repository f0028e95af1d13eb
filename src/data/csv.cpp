// Reader of demonstration CSV files (format: docs/formats.md).
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

Demonstration parse_demo_csv(const std::string& text, const std::string& file, DemoSet& set) {
  const Task& task = set.task;
  const int d = static_cast<int>(task.features.size());
  const int num_flows = static_cast<int>(task.flows.size());
  if (set.mp_names.size() < task.flows.size()) set.mp_names.resize(task.flows.size());
  if (text.find('\0') != std::string::npos) throw InputError(file, 0, "file contains a NUL byte");

  LineReader reader(text);
  // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first column's name.
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) reader.skip(3);
  // Labels are interned into a copy, so a file that fails leaves the set unchanged.
  std::vector<std::vector<std::string>> mp_names = set.mp_names;
  auto intern = [&mp_names](int flow, const std::string& mp) {
    auto& names = mp_names[flow];
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == mp) return static_cast<int>(i);
    names.push_back(mp);
    return static_cast<int>(names.size()) - 1;
  };
  std::string_view line;
  if (!reader.next(line)) throw InputError(file, 1, "empty file: expected a header line");

  // Header: map every column to a feature row, a flow's labels, or t.
  std::vector<std::string_view> fields;
  // t, every feature, a label column per flow: more than that is refused before it is split.
  if (!split_fields(line, ',', fields, 1 + task.features.size() + task.flows.size())) {
    throw InputError(file, 1,
                     std::to_string(field_count(line, ',')) + " columns, more than t, the task's " + std::to_string(d) +
                         " features and " + std::to_string(num_flows) + " label columns");
  }
  const int num_columns = static_cast<int>(fields.size());
  std::vector<int> feature_of_column(num_columns, -1);
  std::vector<int> flow_of_column(num_columns, -1);
  std::vector<int> column_of_feature(d, -1);
  std::vector<int> column_of_flow(num_flows, -1);
  // Column names looked up through a hash map: linear in the number of columns.
  std::unordered_map<std::string_view, int> feature_of_name;
  feature_of_name.reserve(task.features.size());
  for (int f = 0; f < d; ++f) feature_of_name.emplace(task.features[f], f);
  std::unordered_map<std::string_view, int> flow_of_name;
  for (int k = 0; k < num_flows; ++k) flow_of_name.emplace(task.flows[k].name, k);
  if (fields[0] != "t") throw InputError(file, 1, "first column must be 't', found " + quoted_value(fields[0]));
  for (int c = 1; c < num_columns; ++c) {
    const std::string name(fields[c]);
    if (name.rfind("label:", 0) == 0) {
      const auto known = flow_of_name.find(std::string_view(name).substr(6));
      const int flow = known == flow_of_name.end() ? -1 : known->second;
      if (flow < 0) throw InputError(file, 1, "unknown column " + quoted_value(name) + " (no such flow)");
      if (column_of_flow[flow] >= 0) throw InputError(file, 1, "duplicate column " + quoted_value(name));
      column_of_flow[flow] = c;
      flow_of_column[c] = flow;
      continue;
    }
    const auto known = feature_of_name.find(name);
    const int feature = known == feature_of_name.end() ? -1 : known->second;
    if (feature < 0) {
      if (name == "t") throw InputError(file, 1, "duplicate column 't'");
      throw InputError(file, 1, "unknown column " + quoted_value(name));
    }
    if (column_of_feature[feature] >= 0) throw InputError(file, 1, "duplicate column " + quoted_value(name));
    column_of_feature[feature] = c;
    feature_of_column[c] = feature;
  }
  for (int f = 0; f < d; ++f) {
    if (column_of_feature[f] < 0) throw InputError(file, 1, "missing column " + quoted_value(task.features[f]));
  }
  int labelled_flows = 0;
  for (int k = 0; k < num_flows; ++k) labelled_flows += column_of_flow[k] >= 0 ? 1 : 0;
  if (labelled_flows != 0 && labelled_flows != num_flows) {
    for (int k = 0; k < num_flows; ++k) {
      if (column_of_flow[k] < 0)
        throw InputError(
            file, 1,
            "labels for some flows but not others: missing column " + quoted_value("label:" + task.flows[k].name));
    }
  }
  const bool labelled = labelled_flows == num_flows && num_flows > 0;

  // Rows: collected column-wise first, then packed into the d x n matrix.
  std::vector<double> times;
  std::vector<double> values;  // row-major n x d
  std::vector<std::vector<int>> labels(labelled ? num_flows : 0);
  while (reader.next(line)) {
    const int line_no = reader.number();
    if (!reader.terminated()) throw InputError(file, line_no, "the last line has no newline (truncated file?)");
    if (line.empty()) {
      // Only the very end of the file may hold an empty line ("\n\n" at the end is one empty row).
      std::string_view rest;
      if (!reader.next(rest)) {
        if (text.size() >= 1 && text.back() == '\n') break;
      }
      throw InputError(file, line_no, "empty line");
    }
    if (!split_fields(line, ',', fields, static_cast<size_t>(num_columns)) ||
        static_cast<int>(fields.size()) != num_columns) {
      throw InputError(
          file, line_no,
          "expected " + std::to_string(num_columns) + " fields, found " + std::to_string(field_count(line, ',')));
    }
    double t = 0.0;
    if (!parse_decimal(fields[0], t))
      throw InputError(file, line_no, "column 't': " + quoted_value(fields[0]) + " is not a finite number");
    if (const std::string p = value_range_problem(t); !p.empty())
      throw InputError(file, line_no, "column 't': " + quoted_value(fields[0]) + " " + p);
    if (!times.empty() && !(t > times.back())) {
      throw InputError(
          file, line_no,
          "t is not strictly increasing (" + std::string(fields[0]) + " after " + number_text(times.back()) + ")");
    }
    times.push_back(t);
    const size_t row = values.size();
    values.resize(row + d);
    for (int c = 1; c < num_columns; ++c) {
      if (feature_of_column[c] >= 0) {
        double v = 0.0;
        if (!parse_decimal(fields[c], v)) {
          throw InputError(file, line_no,
                           "column " + quoted_value(task.features[feature_of_column[c]]) + ": " +
                               quoted_value(fields[c]) + " is not a finite number");
        }
        if (const std::string p = value_range_problem(v); !p.empty())
          throw InputError(
              file, line_no,
              "column " + quoted_value(task.features[feature_of_column[c]]) + ": " + quoted_value(fields[c]) + " " + p);
        values[row + feature_of_column[c]] = v;
      } else {
        const int flow = flow_of_column[c];
        const std::string mp(fields[c]);
        if (mp.empty()) throw InputError(file, line_no, "empty label for flow " + quoted_value(task.flows[flow].name));
        if (!valid_mp_name(mp)) {
          throw InputError(file, line_no,
                           "label " + quoted_value(mp) + " for flow " + quoted_value(task.flows[flow].name) +
                               " is not a valid MP name ([A-Za-z0-9_-]+)");
        }
        labels[flow].push_back(intern(flow, mp));
      }
    }
  }
  if (times.empty()) throw InputError(file, 2, "no samples: the file has a header only");

  Demonstration demo;
  demo.name = file;
  const int n = static_cast<int>(times.size());
  demo.t = Eigen::Map<const Eigen::VectorXd>(times.data(), n);
  demo.F = Eigen::Map<const Eigen::MatrixXd>(values.data(), d, n);
  demo.labels = std::move(labels);
  set.mp_names = std::move(mp_names);
  return demo;
}

}  // namespace seqsync
