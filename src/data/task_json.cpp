// Reader and writer of task.json (format: docs/formats.md).
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/json_util.hpp"

namespace seqsync {

namespace {

std::vector<int> parse_feature_list(const nlohmann::json& flow, const char* key, const Task& task,
                                    const std::string& flow_name, const std::string& file,
                                    bool required) {
  std::vector<int> out;
  if (!flow.contains(key)) {
    if (required) throw InputError(file, 0, "flow '" + flow_name + "': missing \"" + key + "\"");
    return out;
  }
  const auto& list = flow.at(key);
  if (!list.is_array()) throw InputError(file, 0, "flow '" + flow_name + "': \"" + key + "\" must be an array of feature names");
  std::set<int> seen;
  for (const auto& item : list) {
    if (!item.is_string()) throw InputError(file, 0, "flow '" + flow_name + "': \"" + key + "\" must hold feature names (strings)");
    const std::string name = item.get<std::string>();
    const int index = task.feature_index(name);
    if (index < 0) throw InputError(file, 0, "flow '" + flow_name + "': " + key + " names unknown feature '" + name + "'");
    if (!seen.insert(index).second) throw InputError(file, 0, "flow '" + flow_name + "': " + key + " names feature '" + name + "' twice");
    out.push_back(index);
  }
  if (required && out.empty()) throw InputError(file, 0, "flow '" + flow_name + "': \"" + key + "\" must not be empty");
  return out;
}

}  // namespace

Task task_from_json(const nlohmann::json& j, const std::string& file, const char* expected_format) {
  if (!j.is_object()) throw InputError(file, 0, "expected a JSON object");
  check_format_and_version(j, file, expected_format, /*required=*/false);
  Task task;
  task.name = get_string(j, "name", file);
  task.rate_hz = get_number(j, "rate_hz", file);
  if (!(task.rate_hz > 0.0)) throw InputError(file, 0, "\"rate_hz\" must be a positive number");
  if (!j.contains("features") || !j.at("features").is_array())
    throw InputError(file, 0, "missing \"features\": an array of feature names");
  for (const auto& f : j.at("features")) {
    if (!f.is_string()) throw InputError(file, 0, "\"features\" must hold strings");
    const std::string name = f.get<std::string>();
    if (!valid_feature_name(name))
      throw InputError(file, 0, "invalid feature name '" + name + "' (non-empty, no comma, double quote or newline)");
    if (name == "t" || name.rfind("label:", 0) == 0)
      throw InputError(file, 0, "feature name '" + name + "' is reserved");
    if (task.feature_index(name) >= 0) throw InputError(file, 0, "feature '" + name + "' is listed twice");
    task.features.push_back(name);
  }
  if (task.features.empty()) throw InputError(file, 0, "\"features\" must not be empty");
  if (!j.contains("flows") || !j.at("flows").is_array() || j.at("flows").empty())
    throw InputError(file, 0, "missing \"flows\": a non-empty array of flows");
  for (const auto& f : j.at("flows")) {
    if (!f.is_object()) throw InputError(file, 0, "each flow must be an object");
    FlowSpec flow;
    flow.name = get_string(f, "name", file);
    if (!valid_flow_name(flow.name)) throw InputError(file, 0, "invalid flow name '" + flow.name + "' (must match [A-Za-z0-9_]+)");
    if (task.flow_index(flow.name) >= 0) throw InputError(file, 0, "flow '" + flow.name + "' is listed twice");
    flow.controls = parse_feature_list(f, "controls", task, flow.name, file, true);
    flow.contacts = parse_feature_list(f, "contacts", task, flow.name, file, false);
    task.flows.push_back(std::move(flow));
  }
  return task;
}

Task parse_task_json(const std::string& text, const std::string& file) {
  return task_from_json(parse_json_text(text, file), file, "seqsync-demoset");
}

nlohmann::json task_to_json_value(const Task& task, bool with_format) {
  nlohmann::json j = nlohmann::json::object();
  if (with_format) {
    j["format"] = "seqsync-demoset";
    j["version"] = 1;
  }
  j["name"] = task.name;
  j["rate_hz"] = task.rate_hz;
  j["features"] = task.features;
  nlohmann::json flows = nlohmann::json::array();
  for (const auto& flow : task.flows) {
    nlohmann::json f;
    f["name"] = flow.name;
    nlohmann::json controls = nlohmann::json::array();
    for (int i : flow.controls) controls.push_back(task.features[i]);
    nlohmann::json contacts = nlohmann::json::array();
    for (int i : flow.contacts) contacts.push_back(task.features[i]);
    f["controls"] = controls;
    f["contacts"] = contacts;
    flows.push_back(f);
  }
  j["flows"] = flows;
  return j;
}

std::string task_to_json(const Task& task) { return task_to_json_value(task, true).dump(2) + "\n"; }

}  // namespace seqsync
