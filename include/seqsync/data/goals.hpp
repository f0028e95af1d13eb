// MP goals learned by the Segmenter (goals.json, format in docs/formats.md): per flow and MP, the
// attractor goal in the world frame or relative to an object's position when the MP starts.
#pragma once

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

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

// The object frames a flow's goals may use: prefixes P with P.x/P.y/P.z features that are no
// flow's controls (valid_goal_frame), when the flow has three controls, or four whose first three
// are a hand position `<prefix>.x/.y/.z` (the fourth, e.g. a grip command, is not moved by a
// frame); otherwise none.
std::vector<std::string> object_frames(const Task& task, int flow);

// The frame rule of every learned goal (the Segmenter's and the learner's): the frame with the
// lowest spread (spread[f]: e.g. the trace of the covariance of the goal's end points in frame f;
// spread[0] is the world's), where an object frame must beat the world by `margin` (spread <
// margin * world spread).
int choose_frame(const std::vector<double>& spread, double margin);
inline constexpr double kFrameMargin = 0.5;

// Parses goals.json; when `task` is given, checks flows, goal sizes and frames against it.
// Throws InputError naming `file`.
GoalSet parse_goals_json(const std::string& text, const std::string& file, const Task* task);
std::string goals_to_json(const GoalSet& goals);

}  // namespace seqsync
