// Qualisys TSV reader, vMCI manual-segmentation reader, and the import into a demonstration set.
#include "seqsync/segment/qualisys.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>
#include <unordered_map>
#include <unordered_set>

#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace {

// Qualisys writes occluded samples as "nan" (or leaves the field empty, or writes 0 0 0).
bool is_nan_text(std::string_view f) {
  return f.size() == 3 && (f[0] == 'n' || f[0] == 'N') && (f[1] == 'a' || f[1] == 'A') && (f[2] == 'n' || f[2] == 'N');
}

bool parse_int(std::string_view field, int& value) {
  if (field.empty() || field.size() > 11) return false;
  char buf[16];
  field.copy(buf, field.size());
  buf[field.size()] = '\0';
  if (!(buf[0] == '-' || (buf[0] >= '0' && buf[0] <= '9'))) return false;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(buf, &end, 10);
  if (end != buf + field.size() || errno != 0 || v < INT_MIN || v > INT_MAX) return false;
  value = static_cast<int>(v);
  return true;
}

// Drops empty fields at the end of a row (exporters end the column row with a tab).
void trim_trailing_empty(std::vector<std::string_view>& fields) {
  while (fields.size() > 1 && fields.back().empty()) fields.pop_back();
}

// The markers for a message: the first ten, then how many in all.
std::string marker_list(const std::vector<std::string>& markers) {
  constexpr size_t kShown = 10;
  std::string list;
  constexpr size_t kNameShown = 80;  // bytes of one name, as quoted_value
  for (size_t j = 0; j < markers.size() && j < kShown; ++j) {
    list += j == 0 ? "" : ", ";
    list += markers[j].size() <= kNameShown ? markers[j] : markers[j].substr(0, kNameShown) + "...";
  }
  if (markers.size() > kShown) list += ", ... (" + std::to_string(markers.size()) + " in all)";
  return list;
}

}  // namespace

QualisysRecording parse_qualisys_tsv(const std::string& text, const std::string& file, bool fill_gaps) {
  if (text.find('\0') != std::string::npos) throw InputError(file, 0, "file contains a NUL byte");
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> fields;
  QualisysRecording rec;
  bool have_frequency = false;
  std::vector<std::string> marker_names_key;  // from MARKER_NAMES, when given
  int marker_names_line = 0;
  int no_of_markers = -1, no_of_markers_line = 0;

  // Header block, up to the column row.
  while (true) {
    if (!lines.next(line))
      throw InputError(file, lines.number(), "no 'Frame<TAB>Time<TAB>...' column row: not a Qualisys TSV export");
    if (line.empty()) continue;
    if (!split_fields(line, '\t', fields)) {
      throw InputError(file, lines.number(),
                       std::to_string(field_count(line, '\t')) + " fields, more than the limit of " +
                           std::to_string(kMaxLineFields) + " (docs/formats.md, \"Limits\")");
    }
    if (fields[0] == "Frame") break;
    if (fields.size() < 2 || fields[0].empty())
      throw InputError(file, lines.number(),
                       "expected a header line KEY<TAB>value, found " + quoted_value(line.substr(0, 40)));
    if (fields[0] == "FREQUENCY") {
      if (fields.size() != 2 || !parse_decimal(fields[1], rec.frequency) || !(rec.frequency > 0.0))
        throw InputError(file, lines.number(), "FREQUENCY must be one positive number");
      have_frequency = true;
    } else if (fields[0] == "MARKER_NAMES") {
      trim_trailing_empty(fields);
      marker_names_key.assign(fields.begin() + 1, fields.end());
      marker_names_line = lines.number();
    } else if (fields[0] == "NO_OF_MARKERS") {
      if (fields.size() != 2 || !parse_int(fields[1], no_of_markers) || no_of_markers < 0)
        throw InputError(file, lines.number(), "NO_OF_MARKERS must be one non-negative integer");
      no_of_markers_line = lines.number();
    }
    // Every other key (NO_OF_FRAMES included) is informational.
  }
  const int column_line = lines.number();
  if (!have_frequency) throw InputError(file, column_line, "no FREQUENCY line before the column row");

  // Column row: Frame, Time, then X/Y/Z of every marker.
  trim_trailing_empty(fields);
  if (fields.size() < 2 || fields[1] != "Time")
    throw InputError(file, column_line, "the column row must start with 'Frame<TAB>Time'");
  if ((fields.size() - 2) % 3 != 0)
    throw InputError(
        file, column_line,
        "expected three columns (X, Y, Z) per marker after Frame and Time, found " + std::to_string(fields.size() - 2));
  std::unordered_set<std::string> seen;  // duplicate markers found in linear time
  for (size_t c = 2; c < fields.size(); c += 3) {
    const std::string_view x = fields[c];
    if (x.size() < 3 || x.substr(x.size() - 2) != " X")
      throw InputError(file, column_line,
                       "column " + std::to_string(c + 1) + ": expected '<marker> X', found " + quoted_value(x));
    const std::string name(x.substr(0, x.size() - 2));
    if (fields[c + 1] != name + " Y" || fields[c + 2] != name + " Z")
      throw InputError(file, column_line,
                       "columns " + std::to_string(c + 2) + "-" + std::to_string(c + 3) + ": expected " +
                           quoted_value(name + " Y") + " and " + quoted_value(name + " Z"));
    if (!valid_feature_name(name + ".x") || name.rfind("label:", 0) == 0)
      throw InputError(
          file, column_line,
          "marker name " + quoted_value(name) + " cannot be a feature name (UTF-8, no comma, double quote or newline)");
    if (!seen.insert(name).second) throw InputError(file, column_line, "duplicate marker " + quoted_value(name));
    rec.markers.push_back(name);
  }
  const auto M = static_cast<int>(rec.markers.size());
  if (M == 0) throw InputError(file, column_line, "no marker columns");
  if (!marker_names_key.empty() && marker_names_key != rec.markers)
    throw InputError(file, marker_names_line,
                     "MARKER_NAMES does not match the marker columns of line " + std::to_string(column_line));
  if (no_of_markers >= 0 && no_of_markers != M)
    throw InputError(file, no_of_markers_line,
                     "NO_OF_MARKERS is " + std::to_string(no_of_markers) + " but there are " + std::to_string(M) +
                         " marker columns");

  // Rows.
  std::vector<double> times, values;  // values: row-major n x 3M, mm
  std::vector<char> missing;          // n x M
  while (lines.next(line)) {
    const int line_no = lines.number();
    if (line.empty()) {
      std::string_view rest;
      if (!lines.next(rest) && !text.empty() && text.back() == '\n') break;  // one empty line at the very end
      throw InputError(file, line_no, "empty line");
    }
    // A trailing tab is allowed: one empty field more.
    if (!split_fields(line, '\t', fields, static_cast<size_t>(3 * M + 3)))
      fields.clear();
    else if (fields.size() == static_cast<size_t>(3 * M + 3) && fields.back().empty())
      fields.pop_back();
    if (fields.size() != static_cast<size_t>(3 * M + 2))
      throw InputError(file, line_no,
                       "expected " + std::to_string(3 * M + 2) + " fields, found " +
                           std::to_string(fields.empty() ? field_count(line, '\t') : fields.size()));
    int frame = 0;
    double t = 0.0;
    if (!parse_int(fields[0], frame))
      throw InputError(file, line_no, "Frame " + quoted_value(fields[0]) + " is not an integer");
    if (!rec.frames.empty() && frame <= rec.frames.back())
      throw InputError(
          file, line_no,
          "Frame " + std::to_string(frame) + " does not increase (after " + std::to_string(rec.frames.back()) + ")");
    if (!parse_decimal(fields[1], t))
      throw InputError(file, line_no, "Time " + quoted_value(fields[1]) + " is not a finite number");
    if (const std::string p = value_range_problem(t); !p.empty())
      throw InputError(file, line_no, "Time " + quoted_value(fields[1]) + " " + p);
    if (!times.empty() && !(t > times.back()))
      throw InputError(file, line_no, "Time " + std::string(fields[1]) + " does not increase");
    rec.frames.push_back(frame);
    times.push_back(t);
    rec.lines.push_back(line_no);
    for (int j = 0; j < M; ++j) {
      double xyz[3] = {0, 0, 0};
      bool empty = false;
      for (int a = 0; a < 3; ++a) {
        const std::string_view f = fields[static_cast<size_t>(2 + 3 * j + a)];
        if (f.empty() || is_nan_text(f)) {
          empty = true;
        } else if (!parse_decimal(f, xyz[a])) {
          static const char* const kAxis[] = {"X", "Y", "Z"};
          throw InputError(file, line_no,
                           "marker " + quoted_value(rec.markers[static_cast<size_t>(j)]) + " " + kAxis[a] + ": " +
                               quoted_value(f) + " is not a finite number");
        } else if (const std::string p = value_range_problem(xyz[a]); !p.empty()) {
          static const char* const kAxis[] = {"X", "Y", "Z"};
          throw InputError(file, line_no,
                           "marker " + quoted_value(rec.markers[static_cast<size_t>(j)]) + " " + kAxis[a] + ": " +
                               quoted_value(f) + " " + p);
        }
      }
      const bool gap = empty || (xyz[0] == 0.0 && xyz[1] == 0.0 && xyz[2] == 0.0);
      if (gap && !fill_gaps)
        throw InputError(file, line_no,
                         "marker " + quoted_value(rec.markers[static_cast<size_t>(j)]) + " is missing at frame " +
                             std::to_string(frame) + " (" + (empty ? "empty or nan field" : "0 0 0, an occlusion") +
                             "); --fill-gaps interpolates such gaps");
      missing.push_back(gap ? 1 : 0);
      for (double v : xyz) values.push_back(v);
    }
  }
  const auto n = static_cast<int>(times.size());
  if (n == 0) throw InputError(file, column_line + 1, "no frames after the column row");
  rec.time = Eigen::Map<const Eigen::VectorXd>(times.data(), n);
  rec.positions = Eigen::Map<const Eigen::MatrixXd>(values.data(), 3 * M, n) / 1000.0;

  // Gaps: linear in time between the neighbouring samples of the marker.
  for (int j = 0; j < M; ++j) {
    int previous = -1;  // last valid sample
    for (int i = 0; i <= n; ++i) {
      if (i < n && missing[static_cast<size_t>(i) * M + j] != 0) continue;
      if (i == n && previous < 0)
        throw InputError(file, column_line,
                         "marker " + quoted_value(rec.markers[static_cast<size_t>(j)]) + " has no valid sample");
      for (int g = previous + 1; g < i; ++g) {
        Eigen::Vector3d v;
        if (previous < 0) {
          v = rec.positions.block<3, 1>(3 * j, i);
        } else if (i == n) {
          v = rec.positions.block<3, 1>(3 * j, previous);
        } else {
          const double w = (rec.time[g] - rec.time[previous]) / (rec.time[i] - rec.time[previous]);
          v = (1.0 - w) * rec.positions.block<3, 1>(3 * j, previous) + w * rec.positions.block<3, 1>(3 * j, i);
        }
        rec.positions.block<3, 1>(3 * j, g) = v;
      }
      previous = i;
    }
  }
  return rec;
}

std::vector<ManualSegment> parse_vmci_segmentation(const std::string& text, const std::string& file) {
  const nlohmann::json j = parse_json_text(text, file);
  const JsonField doc(j, file);
  if (!j.is_array()) doc.fail("expected a JSON list of {\"start index\", \"end index\", \"label\"}");
  std::vector<ManualSegment> out;
  for (const JsonField& item : doc.items()) {  // "[e]"
    if (!item.value().is_object()) item.fail("expected an object {\"start index\", \"end index\", \"label\"}");
    auto index = [&](const char* key) {
      const JsonField f = item[key];
      const nlohmann::json& v = f.value();
      const bool fits =
          (v.is_number_unsigned() && v.get<unsigned long long>() <= static_cast<unsigned long long>(INT_MAX)) ||
          (v.is_number_integer() && !v.is_number_unsigned() && v.get<long long>() >= INT_MIN &&
           v.get<long long>() <= INT_MAX);
      if (!fits) f.fail("must be an integer frame number");
      return static_cast<int>(v.get<long long>());
    };
    ManualSegment s;
    s.start = index("start index");
    s.end = index("end index");
    const JsonField label = item["label"];
    s.label = label.string();
    if (!valid_mp_name(s.label)) label.fail(quoted_value(s.label) + " is not a valid MP name ([A-Za-z0-9_-]+)");
    if (!(s.start < s.end))
      item.fail("segment " + quoted_value(s.label) + ": start index " + std::to_string(s.start) +
                " is not before end index " + std::to_string(s.end));
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<ManualSegment> movement_segments(const std::vector<ManualSegment>& segments, const std::string& file) {
  std::vector<ManualSegment> out;
  for (const auto& s : segments) {
    const bool part = s.label.size() >= 5 && s.label.compare(s.label.size() - 5, 5, "_part") == 0;
    if (!part) out.push_back(s);
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ManualSegment& a, const ManualSegment& b) { return a.start < b.start; });
  for (size_t k = 1; k < out.size(); ++k) {
    if (out[k].start < out[k - 1].end)
      throw InputError(file, 0,
                       "segments " + quoted_value(out[k - 1].label) + " [" + std::to_string(out[k - 1].start) + ", " +
                           std::to_string(out[k - 1].end) + ") and " + quoted_value(out[k].label) + " [" +
                           std::to_string(out[k].start) + ", " + std::to_string(out[k].end) + ") overlap");
  }
  return out;
}

std::vector<std::string> segment_labels(const std::vector<ManualSegment>& movement, const std::vector<int>& frames) {
  std::vector<std::string> labels(frames.size(), "rest");
  for (size_t i = 0; i < frames.size(); ++i)
    for (const auto& s : movement)
      if (frames[i] >= s.start && frames[i] < s.end) labels[i] = s.label;
  return labels;
}

std::string check(const QualisysImportConfig& config) {
  if (config.flows.empty()) return "at least one flow (--flow NAME=MARKER[,MARKER]...) is needed";
  std::set<std::string> names;
  for (const auto& f : config.flows) {
    if (!valid_flow_name(f.name)) return "flow name " + quoted_value(f.name) + " must match [A-Za-z0-9_]+";
    if (!names.insert(f.name).second) return "flow " + quoted_value(f.name) + " given twice";
    if (f.markers.empty()) return "flow " + quoted_value(f.name) + " has no markers";
  }
  return "";
}

QualisysFlow parse_qualisys_flow(const std::string& entry) {
  const size_t eq = entry.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--flow: " + quoted_value(entry) + " is not NAME=MARKER[,MARKER]...");
  QualisysFlow flow;
  flow.name = entry.substr(0, eq);
  size_t begin = eq + 1;
  while (true) {
    const size_t comma = entry.find(',', begin);
    const size_t end = comma == std::string::npos ? entry.size() : comma;
    if (end == begin) throw ConfigError("--flow: " + quoted_value(entry) + ": empty marker name");
    flow.markers.push_back(entry.substr(begin, end - begin));
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return flow;
}

DemoSet import_qualisys(const std::vector<std::filesystem::path>& files, const QualisysImportConfig& config) {
  if (std::string s = check(config); !s.empty()) throw ConfigError(s);
  if (files.empty()) throw ConfigError("no TSV files to import");
  std::vector<std::filesystem::path> sorted = files;
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.stem().string() + ".csv" < b.stem().string() + ".csv"; });
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].stem() == sorted[k - 1].stem())
      throw InputError(
          sorted[k].string(), 0,
          "same name as " + sorted[k - 1].string() + ": both would become " + sorted[k].stem().string() + ".csv");
  // Each TSV becomes <stem>.csv: a name the set's reader and writer take (found by fuzz_import: a
  // stem with control characters or invalid UTF-8 gave a set that could not be saved).
  for (const auto& path : sorted)
    if (const std::string name = path.stem().string() + ".csv"; !valid_demo_file_name(name))
      throw InputError(path.string(), 0,
                       "its demonstration would be named " + quoted_value(name) +
                           ", which is not a demonstration file name (UTF-8, no control characters or path "
                           "separators, not starting with '.'): rename the file");

  DemoSet set;
  Task& task = set.task;
  task.name = "qualisys";
  std::vector<std::string> markers;
  // Marker names looked up through a hash map: linear in the number of markers.
  std::unordered_map<std::string, int> marker_of_name;
  for (const auto& path : sorted) {
    const std::string file = path.string();
    const QualisysRecording rec = parse_qualisys_tsv(read_file(path), file, config.fill_gaps);
    if (markers.empty()) {
      // The task: every marker's x/y/z, then every flow's.
      markers = rec.markers;
      for (size_t j = 0; j < markers.size(); ++j) marker_of_name.emplace(markers[j], static_cast<int>(j));
      task.rate_hz = rec.frequency;
      for (const auto& m : markers)
        for (const char* axis : {".x", ".y", ".z"}) task.features.push_back(m + axis);
      std::unordered_map<std::string_view, int> feature_of_name;
      for (size_t i = 0; i < task.features.size(); ++i) feature_of_name.emplace(task.features[i], static_cast<int>(i));
      for (const auto& f : config.flows) {
        FlowSpec spec;
        spec.name = f.name;
        for (const char* axis : {".x", ".y", ".z"}) {
          if (feature_of_name.count(f.name + axis) != 0)
            throw InputError(file, 0,
                             "flow " + quoted_value(f.name) + " would add feature " + quoted_value(f.name + axis) +
                                 ", which a marker already has");
          spec.controls.push_back(static_cast<int>(task.features.size()));
          task.features.push_back(f.name + axis);
        }
        for (const auto& m : f.markers)
          if (marker_of_name.count(m) == 0)
            throw InputError(file, 0,
                             "flow " + quoted_value(f.name) + ": no marker " + quoted_value(m) +
                                 " (markers: " + marker_list(markers) + ")");
        task.flows.push_back(spec);
      }
      set.mp_names.resize(task.flows.size());
    }
    if (rec.frequency != task.rate_hz) {
      char what[96];
      std::snprintf(what, sizeof(what), "FREQUENCY %g differs from %g of ", rec.frequency, task.rate_hz);
      throw InputError(file, 0, what + sorted.front().string());
    }
    // This file's rows of every marker, in the task's marker order.
    if (rec.markers.size() != markers.size())
      throw InputError(file, 0,
                       std::to_string(rec.markers.size()) + " markers, but " + sorted.front().string() + " has " +
                           std::to_string(markers.size()));
    std::vector<int> row_of(markers.size(), -1);
    for (size_t i = 0; i < rec.markers.size(); ++i) {
      const auto it = marker_of_name.find(rec.markers[i]);
      if (it == marker_of_name.end())
        throw InputError(file, 0,
                         "marker " + quoted_value(rec.markers[i]) + " is not in " + sorted.front().string() +
                             " (markers: " + marker_list(markers) + ")");
      row_of[static_cast<size_t>(it->second)] = 3 * static_cast<int>(i);
    }
    Demonstration demo;
    demo.name = path.stem().string() + ".csv";
    demo.t = rec.time;
    const auto n = static_cast<Eigen::Index>(rec.frames.size());
    demo.F.resize(static_cast<Eigen::Index>(task.features.size()), n);
    for (size_t j = 0; j < markers.size(); ++j)
      demo.F.middleRows(static_cast<Eigen::Index>(3 * j), 3) = rec.positions.middleRows(row_of[j], 3);
    for (size_t c = 0; c < config.flows.size(); ++c) {
      Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(3, n);
      for (const auto& m : config.flows[c].markers) mean += demo.F.middleRows(3 * marker_of_name.at(m), 3);
      demo.F.middleRows(task.flows[c].controls[0], 3) = mean / static_cast<double>(config.flows[c].markers.size());
    }
    if (config.segmentation) {
      const std::filesystem::path json_path = path.parent_path() / (path.stem().string() + "_manually_segmented.json");
      const std::string json_file = json_path.string();
      const std::vector<std::string> labels = segment_labels(
          movement_segments(parse_vmci_segmentation(read_file(json_path), json_file), json_file), rec.frames);
      for (size_t c = 0; c < task.flows.size(); ++c) {
        demo.labels.emplace_back();
        for (const auto& l : labels) demo.labels.back().push_back(set.intern_mp(static_cast<int>(c), l));
      }
    }
    set.demos.push_back(std::move(demo));
  }
  return set;
}

}  // namespace seqsync
