// Reader and writer of task.json (format: docs/formats.md).
#include <algorithm>
#include <nlohmann/json.hpp>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace {

using FeatureIndex = std::unordered_map<std::string, int>;

// flows[i].controls, .contacts or .commands: feature names, each known and listed once.
std::vector<int> parse_feature_list(const JsonField& flow, const char* key, const FeatureIndex& index_of,
                                    bool required) {
  std::vector<int> out;
  if (!flow.has(key)) {
    if (required) flow.fail(std::string("missing \"") + key + "\"");
    return out;
  }
  const JsonField list = flow[key];
  std::unordered_set<int> seen;
  for (const JsonField& item : list.items()) {
    const std::string name = item.string();
    const auto it = index_of.find(name);
    if (it == index_of.end()) item.fail("unknown feature " + quoted_value(name));
    if (!seen.insert(it->second).second) item.fail("feature " + quoted_value(name) + " is listed twice");
    out.push_back(it->second);
  }
  if (required && out.empty()) list.fail("must not be empty");
  return out;
}

}  // namespace

Task task_from_json(const JsonField& j, const char* expected_format) {
  if (!j.value().is_object()) j.fail("expected a JSON object");
  j.check_format(expected_format, /*required=*/false);
  Task task;
  task.name = j["name"].string();
  task.rate_hz = j["rate_hz"].positive();
  if (!j.has("features")) j.fail("missing \"features\": an array of feature names");
  const JsonField features = j["features"];
  // Names looked up through hash maps: a task of 100,000 features is read in linear time.
  FeatureIndex index_of;
  std::unordered_set<std::string> flow_names;
  for (const JsonField& f : features.items()) {
    const std::string name = f.string();
    if (!valid_feature_name(name))
      f.fail("invalid feature name " + quoted_value(name) + " (non-empty, no comma, double quote or newline)");
    if (name == "t" || name.rfind("label:", 0) == 0) f.fail("feature name " + quoted_value(name) + " is reserved");
    if (!index_of.emplace(name, static_cast<int>(task.features.size())).second)
      f.fail("feature " + quoted_value(name) + " is listed twice");
    task.features.push_back(name);
  }
  if (task.features.empty()) features.fail("must not be empty");
  if (!j.has("flows")) j.fail("missing \"flows\": a non-empty array of flows");
  const JsonField flows = j["flows"];
  if (flows.size() == 0) flows.fail("expected a non-empty array of flows");
  for (const JsonField& f : flows.items()) {
    FlowSpec flow;
    const JsonField name = f["name"];
    flow.name = name.string();
    if (!valid_flow_name(flow.name))
      name.fail("invalid flow name " + quoted_value(flow.name) + " (must match [A-Za-z0-9_]+)");
    if (!flow_names.insert(flow.name).second) name.fail("flow " + quoted_value(flow.name) + " is listed twice");
    flow.controls = parse_feature_list(f, "controls", index_of, true);
    flow.contacts = parse_feature_list(f, "contacts", index_of, false);
    flow.commands = parse_feature_list(f, "commands", index_of, false);
    if (f.has("commands")) {
      const std::unordered_set<int> controls(flow.controls.begin(), flow.controls.end());
      const std::vector<JsonField> items = f["commands"].items();
      for (size_t i = 0; i < flow.commands.size(); ++i)
        if (controls.count(flow.commands[i]) == 0)
          items[i].fail("command '" + task.features[flow.commands[i]] + "' is not one of the flow's controls");
    }
    task.flows.push_back(std::move(flow));
  }
  return task;
}

Task task_from_json(const nlohmann::json& j, const std::string& file, const char* expected_format) {
  return task_from_json(JsonField(j, file), expected_format);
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
    if (!flow.commands.empty()) {
      nlohmann::json commands = nlohmann::json::array();
      for (int i : flow.commands) commands.push_back(task.features[i]);
      f["commands"] = commands;
    }
    flows.push_back(f);
  }
  j["flows"] = flows;
  return j;
}

std::string task_to_json(const Task& task) { return task_to_json_value(task, true).dump(2) + "\n"; }

}  // namespace seqsync
