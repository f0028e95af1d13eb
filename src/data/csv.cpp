// Reader of demonstration CSV files (format: docs/formats.md).
//
// Every data row is read by a one-pass fast path (fast_row): each number by read_decimal_prefix
// straight from the text, each label checked while it is scanned, nothing allocated per field.
// A row it does not accept as it stands (any defect, or a spelling it leaves to strtod) goes to
// reference_row, the reader as it was before the fast path: it either throws the defect's message
// or, for a valid row, reads it. So the accepted language and every message stay the reference's.
#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace {

// What a column holds: t (column 0), a feature, or a flow's labels.
struct Columns {
  int count = 0;
  std::vector<int> feature_of_column;  // -1: not a feature
  std::vector<int> flow_of_column;     // -1: not a label column
  bool labelled = false;
};

// The rows read so far, and the file's own MP names.
struct Rows {
  std::vector<double> times;
  std::vector<double> values;  // row-major n x d: column-major d x n, the layout of Demonstration::F
  std::vector<std::vector<int>> labels;
  std::vector<std::vector<std::string>> mp_names;
  std::vector<int> last_id;  // per flow: the id of the previous row's label (labels repeat)

  int intern(int flow, std::string_view mp) {
    auto& names = mp_names[static_cast<size_t>(flow)];
    int& last = last_id[static_cast<size_t>(flow)];
    if (last >= 0 && names[static_cast<size_t>(last)] == mp) return last;
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == mp) return last = static_cast<int>(i);
    names.emplace_back(mp);
    return last = static_cast<int>(names.size()) - 1;
  }
};

bool mp_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
}

bool storable(double v) { return std::abs(v) <= kMaxValueMagnitude; }  // value_range_problem(v) == ""

// Reads the row starting at `p` (before `end`) when it is valid as it stands and ends with a
// newline; returns the position after that newline, or nullptr with nothing stored.
const char* fast_row(const char* p, const char* end, const Columns& columns, int d, Rows& rows,
                     std::vector<std::string_view>& label_text) {
  double t = 0.0;
  const char* q = read_decimal_prefix(p, end, t);
  if (q == nullptr || !storable(t) || (!rows.times.empty() && !(t > rows.times.back()))) return nullptr;
  p = q;
  const size_t row = rows.values.size();
  rows.values.resize(row + static_cast<size_t>(d));
  double* const out = rows.values.data() + row;
  for (int c = 1; c < columns.count; ++c) {
    if (p == end || *p != ',') break;
    ++p;
    const int feature = columns.feature_of_column[static_cast<size_t>(c)];
    if (feature >= 0) {
      double v = 0.0;
      q = read_decimal_prefix(p, end, v);
      if (q == nullptr || !storable(v)) break;
      out[feature] = v;
    } else {
      q = p;
      while (q != end && mp_char(*q)) ++q;
      if (q == p) break;
      label_text[static_cast<size_t>(columns.flow_of_column[static_cast<size_t>(c)])] = std::string_view(p, q - p);
    }
    p = q;
    if (c == columns.count - 1) {
      if (p != end && *p == '\r') ++p;
      if (p == end || *p != '\n') break;
      rows.times.push_back(t);
      for (size_t k = 0; k < rows.labels.size(); ++k)
        rows.labels[k].push_back(rows.intern(static_cast<int>(k), label_text[k]));
      return p + 1;
    }
  }
  if (columns.count == 1 && p != end) {  // a task without features: the row is t alone
    if (*p == '\r') ++p;
    if (p != end && *p == '\n') {
      rows.times.push_back(t);
      return p + 1;
    }
  }
  rows.values.resize(row);
  return nullptr;
}

// Reads one non-empty row (its line without the line ending) or throws what is wrong with it.
void reference_row(std::string_view line, int line_no, const std::string& file, const Task& task,
                   const Columns& columns, Rows& rows, std::vector<std::string_view>& fields) {
  const int d = static_cast<int>(task.features.size());
  if (!split_fields(line, ',', fields, static_cast<size_t>(columns.count)) ||
      static_cast<int>(fields.size()) != columns.count) {
    throw InputError(
        file, line_no,
        "expected " + std::to_string(columns.count) + " fields, found " + std::to_string(field_count(line, ',')));
  }
  double t = 0.0;
  if (!parse_decimal(fields[0], t))
    throw InputError(file, line_no, "column 't': " + quoted_value(fields[0]) + " is not a finite number");
  if (const std::string p = value_range_problem(t); !p.empty())
    throw InputError(file, line_no, "column 't': " + quoted_value(fields[0]) + " " + p);
  if (!rows.times.empty() && !(t > rows.times.back())) {
    throw InputError(
        file, line_no,
        "t is not strictly increasing (" + std::string(fields[0]) + " after " + number_text(rows.times.back()) + ")");
  }
  std::vector<double> values(static_cast<size_t>(d));
  std::vector<std::string> labels(rows.labels.size());
  for (int c = 1; c < columns.count; ++c) {
    const int feature = columns.feature_of_column[static_cast<size_t>(c)];
    if (feature >= 0) {
      double v = 0.0;
      if (!parse_decimal(fields[c], v)) {
        throw InputError(file, line_no,
                         "column " + quoted_value(task.features[feature]) + ": " + quoted_value(fields[c]) +
                             " is not a finite number");
      }
      if (const std::string p = value_range_problem(v); !p.empty())
        throw InputError(file, line_no,
                         "column " + quoted_value(task.features[feature]) + ": " + quoted_value(fields[c]) + " " + p);
      values[static_cast<size_t>(feature)] = v;
    } else {
      const int flow = columns.flow_of_column[static_cast<size_t>(c)];
      const std::string mp(fields[c]);
      if (mp.empty()) throw InputError(file, line_no, "empty label for flow " + quoted_value(task.flows[flow].name));
      if (!valid_mp_name(mp)) {
        throw InputError(file, line_no,
                         "label " + quoted_value(mp) + " for flow " + quoted_value(task.flows[flow].name) +
                             " is not a valid MP name ([A-Za-z0-9_-]+)");
      }
      labels[static_cast<size_t>(flow)] = mp;
    }
  }
  // Valid: stored as the fast path would (a row it left to this one, such as "+.5e1").
  rows.times.push_back(t);
  rows.values.insert(rows.values.end(), values.begin(), values.end());
  for (size_t k = 0; k < labels.size(); ++k) rows.labels[k].push_back(rows.intern(static_cast<int>(k), labels[k]));
}

// Maps the header's columns to t, features and label columns, or throws what is wrong with it.
Columns read_header(std::string_view line, const std::string& file, const Task& task) {
  const int d = static_cast<int>(task.features.size());
  const int num_flows = static_cast<int>(task.flows.size());
  std::vector<std::string_view> fields;
  // t, every feature, a label column per flow: more than that is refused before it is split.
  if (!split_fields(line, ',', fields, 1 + task.features.size() + task.flows.size())) {
    throw InputError(file, 1,
                     std::to_string(field_count(line, ',')) + " columns, more than t, the task's " + std::to_string(d) +
                         " features and " + std::to_string(num_flows) + " label columns");
  }
  Columns columns;
  columns.count = static_cast<int>(fields.size());
  columns.feature_of_column.assign(static_cast<size_t>(columns.count), -1);
  columns.flow_of_column.assign(static_cast<size_t>(columns.count), -1);
  std::vector<int> column_of_feature(d, -1);
  std::vector<int> column_of_flow(num_flows, -1);
  // Column names looked up through a hash map: linear in the number of columns.
  std::unordered_map<std::string_view, int> feature_of_name;
  feature_of_name.reserve(task.features.size());
  for (int f = 0; f < d; ++f) feature_of_name.emplace(task.features[f], f);
  std::unordered_map<std::string_view, int> flow_of_name;
  for (int k = 0; k < num_flows; ++k) flow_of_name.emplace(task.flows[k].name, k);
  if (fields[0] != "t") throw InputError(file, 1, "first column must be 't', found " + quoted_value(fields[0]));
  for (int c = 1; c < columns.count; ++c) {
    const std::string name(fields[c]);
    if (name.rfind("label:", 0) == 0) {
      const auto known = flow_of_name.find(std::string_view(name).substr(6));
      const int flow = known == flow_of_name.end() ? -1 : known->second;
      if (flow < 0) throw InputError(file, 1, "unknown column " + quoted_value(name) + " (no such flow)");
      if (column_of_flow[flow] >= 0) throw InputError(file, 1, "duplicate column " + quoted_value(name));
      column_of_flow[flow] = c;
      columns.flow_of_column[static_cast<size_t>(c)] = flow;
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
    columns.feature_of_column[static_cast<size_t>(c)] = feature;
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
  columns.labelled = labelled_flows == num_flows && num_flows > 0;
  return columns;
}

}  // namespace

ParsedDemo parse_demo_csv(const std::string& text, const std::string& file, const Task& task) {
  const int d = static_cast<int>(task.features.size());
  const int num_flows = static_cast<int>(task.flows.size());
  if (text.find('\0') != std::string::npos) throw InputError(file, 0, "file contains a NUL byte");

  // A UTF-8 byte-order mark (spreadsheet exports) is not part of the first column's name.
  const size_t start = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  if (start >= text.size()) throw InputError(file, 1, "empty file: expected a header line");
  size_t pos = text.find('\n', start);
  std::string_view header = std::string_view(text).substr(start, pos == std::string::npos ? pos : pos - start);
  if (!header.empty() && header.back() == '\r') header.remove_suffix(1);
  const Columns columns = read_header(header, file, task);
  pos = pos == std::string::npos ? text.size() : pos + 1;

  Rows rows;
  rows.labels.resize(columns.labelled ? static_cast<size_t>(num_flows) : 0);
  rows.mp_names.resize(static_cast<size_t>(num_flows));
  rows.last_id.assign(static_cast<size_t>(num_flows), -1);
  // Room for every row at once, from the number of lines; a row takes at least two bytes per
  // column, so a file of empty lines reserves no more than a file of rows would need.
  const auto lines = static_cast<size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(pos), text.end(), '\n'));
  const size_t expected = std::min(lines, (text.size() - pos) / (2 * static_cast<size_t>(columns.count)) + 1);
  rows.times.reserve(expected);
  rows.values.reserve(expected * static_cast<size_t>(d));
  for (auto& l : rows.labels) l.reserve(expected);

  std::vector<std::string_view> label_text(static_cast<size_t>(num_flows));
  std::vector<std::string_view> fields;
  const char* const begin = text.data();
  const char* const end = begin + text.size();
  int line_no = 1;
  while (pos < text.size()) {
    ++line_no;
    if (const char* next = fast_row(begin + pos, end, columns, d, rows, label_text)) {
      pos = static_cast<size_t>(next - begin);
      continue;
    }
    size_t nl = text.find('\n', pos);
    const bool terminated = nl != std::string::npos;
    if (!terminated) nl = text.size();
    std::string_view line = std::string_view(text).substr(pos, nl - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = nl + 1;
    if (!terminated) throw InputError(file, line_no, "the last line has no newline (truncated file?)");
    if (line.empty()) {
      // Only the very end of the file may hold an empty line ("\n\n" at the end is one empty row).
      if (pos >= text.size()) break;
      throw InputError(file, line_no, "empty line");
    }
    reference_row(line, line_no, file, task, columns, rows, fields);
  }
  if (rows.times.empty()) throw InputError(file, 2, "no samples: the file has a header only");

  ParsedDemo parsed;
  Demonstration& demo = parsed.demo;
  demo.name = file;
  const int n = static_cast<int>(rows.times.size());
  demo.t = Eigen::Map<const Eigen::VectorXd>(rows.times.data(), n);
  demo.F = Eigen::Map<const Eigen::MatrixXd>(rows.values.data(), d, n);
  demo.labels = std::move(rows.labels);
  parsed.mp_names = std::move(rows.mp_names);
  return parsed;
}

Demonstration number_labels(ParsedDemo parsed, DemoSet& set) {
  if (set.mp_names.size() < set.task.flows.size()) set.mp_names.resize(set.task.flows.size());
  Demonstration& demo = parsed.demo;
  for (size_t c = 0; c < demo.labels.size(); ++c) {
    std::vector<int> id_in_set;
    id_in_set.reserve(parsed.mp_names[c].size());
    for (const std::string& mp : parsed.mp_names[c]) id_in_set.push_back(set.intern_mp(static_cast<int>(c), mp));
    for (int& id : demo.labels[c]) id = id_in_set[static_cast<size_t>(id)];
  }
  return std::move(demo);
}

Demonstration parse_demo_csv(const std::string& text, const std::string& file, DemoSet& set) {
  // Parsed on its own first, so a file that fails leaves the set unchanged.
  return number_labels(parse_demo_csv(text, file, set.task), set);
}

}  // namespace seqsync
