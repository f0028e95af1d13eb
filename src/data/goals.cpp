#include "seqsync/data/goals.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/data/text_fields.hpp"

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

std::vector<std::string> object_frames(const Task& task, int flow) {
  std::vector<std::string> frames;
  // A goal relative to an object moves the hand position: three controls, or a hand position
  // `<prefix>.x/.y/.z` and one more control (a grip command, which no frame changes).
  const auto& controls = task.flows[static_cast<size_t>(flow)].controls;
  if (controls.size() == 4) {
    const std::string& first = task.features[static_cast<size_t>(controls[0])];
    if (first.size() < 3 || first.compare(first.size() - 2, 2, ".x") != 0) return frames;
    const std::string hand = first.substr(0, first.size() - 2);
    if (task.features[static_cast<size_t>(controls[1])] != hand + ".y" ||
        task.features[static_cast<size_t>(controls[2])] != hand + ".z")
      return frames;
  } else if (controls.size() != 3) {
    return frames;
  }
  for (const auto& f : task.features) {
    if (f.size() < 3 || f.compare(f.size() - 2, 2, ".x") != 0) continue;
    const std::string prefix = f.substr(0, f.size() - 2);
    if (valid_goal_frame(task, prefix) && std::find(frames.begin(), frames.end(), prefix) == frames.end())
      frames.push_back(prefix);
  }
  return frames;
}

int choose_frame(const std::vector<double>& spread, double margin) {
  int best = 0;
  for (int f = 1; f < static_cast<int>(spread.size()); ++f) {
    if (spread[f] < margin * spread[0] && (best == 0 || spread[f] < spread[best])) best = f;
  }
  return best;
}

GoalSet parse_goals_json(const std::string& text, const std::string& file, const Task* task) {
  const nlohmann::json j = parse_json_text(text, file);
  const JsonField doc(j, file);
  if (!j.is_object()) doc.fail("expected a JSON object");
  doc.check_format("seqsync-goals");
  doc.allow_only({"format", "version", "flows"});
  const JsonField flows = doc["flows"];
  if (!flows.value().is_object()) flows.fail("must be an object: {FLOW: {MP: goal}}");
  GoalSet out;
  for (const auto& [name, flow] : flows.members()) {  // flows.FLOW
    int controls = -1;
    if (task != nullptr) {
      const int c = task->flow_index(name);
      if (c < 0) flows.fail("unknown flow " + quoted_value(name));
      controls = static_cast<int>(task->flows[c].controls.size());
    }
    if (!flow.value().is_object()) flow.fail("must be an object {MP: goal}");
    for (const auto& [mp, g] : flow.members()) {  // flows.FLOW.MP
      if (!valid_mp_name(mp)) g.fail("invalid MP name");
      if (!g.value().is_object()) g.fail("expected {\"frame\": ..., \"goal\": [...]}");
      g.allow_only({"frame", "goal"});
      MpGoal goal;
      goal.frame = g["frame"].string();
      if (task != nullptr && !valid_goal_frame(*task, goal.frame))
        g["frame"].fail(quoted_value(goal.frame) + " is neither \"world\" nor an object with .x/.y/.z features");
      const JsonField v = g["goal"];
      if (!v.value().is_array() || v.value().empty()) v.fail("must be a non-empty array of numbers");
      const std::vector<JsonField> values = v.items();
      goal.goal.resize(static_cast<Eigen::Index>(values.size()));
      for (size_t i = 0; i < values.size(); ++i) goal.goal[static_cast<Eigen::Index>(i)] = values[i].number();
      if (controls >= 0 && goal.goal.size() != controls) {
        v.fail("goal has " + std::to_string(goal.goal.size()) + " values, the flow has " + std::to_string(controls) +
               " controls");
      }
      out.flows[name][mp] = goal;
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
