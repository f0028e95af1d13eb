#include "seqsync/data/goals.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/json_util.hpp"

namespace seqsync {

const MpGoal* GoalSet::find(const std::string& flow, const std::string& mp) const {
  const auto f = flows.find(flow);
  if (f == flows.end()) return nullptr;
  const auto g = f->second.find(mp);
  return g == f->second.end() ? nullptr : &g->second;
}

bool valid_goal_frame(const Task& task, const std::string& frame) {
  if (frame == "world") return true;
  if (frame.empty()) return false;
  for (const char* axis : {".x", ".y", ".z"}) {
    const int f = task.feature_index(frame + axis);
    if (f < 0) return false;
    for (const auto& flow : task.flows)
      for (int c : flow.controls)
        if (c == f) return false;
  }
  return true;
}

GoalSet parse_goals_json(const std::string& text, const std::string& file, const Task* task) {
  const nlohmann::json j = parse_json_text(text, file);
  if (!j.is_object()) throw InputError(file, 0, "expected a JSON object");
  check_format_and_version(j, file, "seqsync-goals", /*required=*/true);
  for (const auto& item : j.items())
    if (item.key() != "format" && item.key() != "version" && item.key() != "flows")
      throw InputError(file, 0, "unknown field \"" + item.key() + "\"");
  const nlohmann::json& flows = get_member(j, "flows", file);
  if (!flows.is_object()) throw InputError(file, 0, "\"flows\" must be an object: {FLOW: {MP: goal}}");
  GoalSet out;
  for (const auto& flow : flows.items()) {
    const std::string& name = flow.key();
    int controls = -1;
    if (task != nullptr) {
      const int c = task->flow_index(name);
      if (c < 0) throw InputError(file, 0, "flows: unknown flow '" + name + "'");
      controls = static_cast<int>(task->flows[c].controls.size());
    }
    if (!flow.value().is_object()) throw InputError(file, 0, "flows." + name + ": must be an object {MP: goal}");
    for (const auto& mp : flow.value().items()) {
      const std::string where = "flows." + name + "." + mp.key();
      if (!valid_mp_name(mp.key())) throw InputError(file, 0, where + ": invalid MP name");
      const nlohmann::json& g = mp.value();
      if (!g.is_object()) throw InputError(file, 0, where + ": expected {\"frame\": ..., \"goal\": [...]}");
      for (const auto& item : g.items())
        if (item.key() != "frame" && item.key() != "goal")
          throw InputError(file, 0, where + ": unknown field \"" + item.key() + "\"");
      MpGoal goal;
      goal.frame = get_string(g, "frame", file);
      if (task != nullptr && !valid_goal_frame(*task, goal.frame))
        throw InputError(file, 0, where + ": frame '" + goal.frame + "' is neither \"world\" nor an object with .x/.y/.z features");
      const nlohmann::json& v = get_member(g, "goal", file);
      if (!v.is_array() || v.empty()) throw InputError(file, 0, where + ": \"goal\" must be a non-empty array of numbers");
      goal.goal.resize(static_cast<Eigen::Index>(v.size()));
      for (size_t i = 0; i < v.size(); ++i) {
        if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
          throw InputError(file, 0, where + ": goal values must be finite numbers");
        goal.goal[static_cast<Eigen::Index>(i)] = v[i].get<double>();
      }
      if (controls >= 0 && goal.goal.size() != controls) {
        throw InputError(file, 0, where + ": goal has " + std::to_string(goal.goal.size()) + " values, the flow has " +
                                      std::to_string(controls) + " controls");
      }
      out.flows[name][mp.key()] = goal;
    }
  }
  return out;
}

std::string goals_to_json(const GoalSet& goals) {
  nlohmann::json flows = nlohmann::json::object();
  for (const auto& [flow, mps] : goals.flows) {
    nlohmann::json f = nlohmann::json::object();
    for (const auto& [mp, g] : mps) {
      nlohmann::json v = nlohmann::json::array();
      for (Eigen::Index i = 0; i < g.goal.size(); ++i) v.push_back(g.goal[i]);
      f[mp] = {{"frame", g.frame}, {"goal", v}};
    }
    flows[flow] = f;
  }
  const nlohmann::json j = {{"format", "seqsync-goals"}, {"version", 1}, {"flows", flows}};
  return j.dump(2) + "\n";
}

}  // namespace seqsync
