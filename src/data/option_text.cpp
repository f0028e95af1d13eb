#include "seqsync/data/option_text.hpp"

#include <cmath>
#include <cstdlib>

#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace {

// FLOW=VALUE: the flow's index and the value's text; the flow known and given once.
std::pair<int, std::string> flow_value(const std::string& entry, const Task& task, std::vector<bool>& given,
                                       const std::string& option, const char* form) {
  const size_t eq = entry.find('=');
  if (eq == std::string::npos) throw ConfigError(option + ": " + quoted_value(entry) + " is not " + form);
  const std::string flow = entry.substr(0, eq);
  const int c = flow_named(task, flow, option);
  if (given[static_cast<size_t>(c)]) throw ConfigError(option + ": flow " + quoted_value(flow) + " given twice");
  given[static_cast<size_t>(c)] = true;
  return {c, entry.substr(eq + 1)};
}

}  // namespace

std::string flow_list(const Task& task) {
  std::string names;
  for (const auto& f : task.flows) names += (names.empty() ? "" : ", ") + f.name;
  return names;
}

int flow_named(const Task& task, const std::string& name, const std::string& option) {
  const int c = task.flow_index(name);
  if (c >= 0) return c;
  throw ConfigError(option + ": unknown flow " + quoted_value(name) + " (flows: " + flow_list(task) + ")");
}

void check_start_offsets(const std::vector<double>& offsets, const Task& task, double limit,
                         const std::string& limit_what, const std::string& option) {
  if (offsets.size() != task.flows.size())
    throw ConfigError(option + ": " + counted(static_cast<long long>(offsets.size()), "start offset") + " for " +
                      counted(static_cast<long long>(task.flows.size()), "flow") + " (" + flow_list(task) + ")");
  for (size_t c = 0; c < offsets.size(); ++c) {
    const std::string flow = "flow " + quoted_value(task.flows[c].name);
    if (!std::isfinite(offsets[c]) || offsets[c] < 0.0)
      throw ConfigError(option + ": " + flow + ": " + quoted_value(number_text(offsets[c])) +
                        " is not a non-negative number of seconds");
    if (offsets[c] > limit)
      throw ConfigError(option + ": " + flow + " would start at " + number_text(offsets[c]) + " s, after " +
                        limit_what + " (" + number_text(limit) + " s): it would never run");
  }
}

std::vector<double> parse_start_offsets(const std::vector<std::string>& entries, const Task& task, double limit,
                                        const std::string& limit_what) {
  std::vector<double> offsets(task.flows.size(), 0.0);
  std::vector<bool> given(task.flows.size(), false);
  for (const std::string& e : entries) {
    const auto [c, value] = flow_value(e, task, given, "--start", "FLOW=SECONDS");
    char* end = nullptr;
    const double s = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size())
      throw ConfigError("--start: flow " + quoted_value(task.flows[static_cast<size_t>(c)].name) + ": " +
                        quoted_value(value) + " is not a non-negative number of seconds");
    offsets[static_cast<size_t>(c)] = s;  // a negative or non-finite one: check_start_offsets says so
  }
  check_start_offsets(offsets, task, limit, limit_what, "--start");
  return offsets;
}

std::map<std::string, int> parse_num_mps(const std::vector<std::string>& entries, const Task& task) {
  std::map<std::string, int> out;
  std::vector<bool> given(task.flows.size(), false);
  for (const std::string& e : entries) {
    const auto [c, value] = flow_value(e, task, given, "--num-mps", "FLOW=K");
    char* end = nullptr;
    const long k = std::strtol(value.c_str(), &end, 10);
    if (value.empty() || end != value.c_str() + value.size() || k < 1 || k > 100)
      throw ConfigError("--num-mps: " + quoted_value(value) + " is not a number of MPs in [1, 100]");
    out[task.flows[static_cast<size_t>(c)].name] = static_cast<int>(k);
  }
  return out;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  size_t begin = 0;
  while (begin <= text.size()) {
    const size_t comma = text.find(',', begin);
    const std::string item = text.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (!item.empty()) out.push_back(item);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

}  // namespace seqsync
