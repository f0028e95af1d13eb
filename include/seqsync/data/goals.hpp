// MP goals learned by the Segmenter (goals.json, format in docs/formats.md): per flow and MP, the
// attractor goal in the world frame or relative to an object's position when the MP starts.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>

namespace seqsync {

struct Task;

struct MpGoal {
  std::string frame = "world";  // "world", or an object: a feature prefix such as "box"
  Eigen::VectorXd goal;         // one value per control of the flow
};

// goals[flow][mp].
struct GoalSet {
  std::map<std::string, std::map<std::string, MpGoal>> flows;
  const MpGoal* find(const std::string& flow, const std::string& mp) const;
};

// The object frames a task offers: prefixes P such that P.x, P.y and P.z are features (and
// are not the controls of any flow).
bool valid_goal_frame(const Task& task, const std::string& frame);

// Parses goals.json; when `task` is given, checks flows, goal sizes and frames against it.
// Throws InputError naming `file`.
GoalSet parse_goals_json(const std::string& text, const std::string& file, const Task* task);
std::string goals_to_json(const GoalSet& goals);

}  // namespace seqsync
