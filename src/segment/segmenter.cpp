// The Segmenter: cut candidates -> segments -> goal HMM -> merged, relabelled segments and goals.
#include "seqsync/segment/segmenter.hpp"

#include <algorithm>

#include "seqsync/data/error.hpp"
#include "seqsync/data/parallel.hpp"
#include "seqsync/data/speed.hpp"

namespace seqsync {

std::string check(const SegmenterConfig& config) {
  if (std::string s = check(config.cuts); !s.empty()) return s;
  if (std::string s = check(config.hmm); !s.empty()) return s;
  for (const auto& [flow, k] : config.num_mps)
    if (k < 1 || k > 100) return "number of MPs of flow '" + flow + "' must be in [1, 100]";
  if (config.threads < 0) return "threads must be >= 0";
  return "";
}

std::vector<std::string> object_frames(const Task& task, int flow) {
  std::vector<std::string> frames;
  if (task.flows[static_cast<size_t>(flow)].controls.size() != 3) return frames;
  for (const auto& f : task.features) {
    if (f.size() < 3 || f.compare(f.size() - 2, 2, ".x") != 0) continue;
    const std::string prefix = f.substr(0, f.size() - 2);
    if (valid_goal_frame(task, prefix) && std::find(frames.begin(), frames.end(), prefix) == frames.end())
      frames.push_back(prefix);
  }
  return frames;
}

namespace {

// Samples [begin, end) of demonstration `demo`.
struct Piece {
  int demo = 0, begin = 0, end = 0;
};

// Where the hand came to rest in each of `pieces` (settled_position: usually its end point), in
// every frame: world, then relative to each object's position at the piece's first sample.
// times[m]: demonstration m's sample times; objects[m][f]: 3 x n positions of frame f + 1 in it.
GoalData observe(const std::vector<Piece>& pieces, const std::vector<Eigen::VectorXd>& times,
                 const std::vector<Eigen::MatrixXd>& controls,
                 const std::vector<std::vector<Eigen::MatrixXd>>& objects, const std::vector<std::string>& frames) {
  GoalData data;
  data.frames = {"world"};
  data.frames.insert(data.frames.end(), frames.begin(), frames.end());
  const auto D = controls.empty() ? 0 : controls.front().rows();
  const auto N = static_cast<Eigen::Index>(pieces.size());
  data.points.assign(data.frames.size(), Eigen::MatrixXd(D, N));
  for (Eigen::Index j = 0; j < N; ++j) {
    const Piece& p = pieces[static_cast<size_t>(j)];
    const Eigen::VectorXd end = settled_position(times[static_cast<size_t>(p.demo)].segment(p.begin, p.end - p.begin),
                                                 controls[static_cast<size_t>(p.demo)].middleCols(p.begin, p.end - p.begin));
    data.points[0].col(j) = end;
    for (size_t f = 0; f < frames.size(); ++f)
      data.points[f + 1].col(j) = end - objects[static_cast<size_t>(p.demo)][f].col(p.begin);
  }
  return data;
}

FlowSegmentation segment_flow(const DemoSet& set, int c, const SegmenterConfig& config) {
  const Task& task = set.task;
  const FlowSpec& spec = task.flows[static_cast<size_t>(c)];
  const int M = static_cast<int>(set.demos.size());
  FlowSegmentation out;
  out.flow = spec.name;

  // Speeds, thresholds from all demonstrations together, cut candidates.
  std::vector<Eigen::MatrixXd> controls(M);
  std::vector<Eigen::VectorXd> speeds, times(M);
  for (int m = 0; m < M; ++m) {
    const Demonstration& d = set.demos[static_cast<size_t>(m)];
    controls[m] = feature_rows(d.F, spec.controls);
    times[m] = d.t;
  }
  out.thresholds = flow_speeds(times, controls, config.cuts, speeds);
  std::vector<Piece> pieces;
  std::vector<int> sequence_begin = {0};
  for (int m = 0; m < M; ++m) {
    const Demonstration& d = set.demos[static_cast<size_t>(m)];
    out.candidates.push_back(
        find_cut_candidates(d.t, controls[m], speeds[m], feature_rows(d.F, spec.contacts), out.thresholds, config.cuts));
    int begin = 0;
    for (int cut : out.candidates.back()) {
      pieces.push_back({m, begin, cut});
      begin = cut;
    }
    pieces.push_back({m, begin, d.num_samples()});
    sequence_begin.push_back(static_cast<int>(pieces.size()));
  }

  // Assignment: the goal HMM over all segments, its number of states given or by BIC.
  const std::vector<std::string> frames = object_frames(task, c);
  std::vector<std::vector<Eigen::MatrixXd>> objects(M);
  for (int m = 0; m < M; ++m) {
    for (const auto& frame : frames) {
      objects[m].push_back(feature_rows(
          set.demos[static_cast<size_t>(m)].F,
          {task.feature_index(frame + ".x"), task.feature_index(frame + ".y"), task.feature_index(frame + ".z")}));
    }
  }
  GoalData data = observe(pieces, times, controls, objects, frames);
  data.sequence_begin = sequence_begin;
  GoalHmm hmm;
  if (const auto given = config.num_mps.find(spec.name); given != config.num_mps.end()) {
    hmm = fit_goal_hmm(data, given->second, config.hmm);
  } else {
    hmm = select_goal_hmm(data, config.hmm, &out.bic);
  }
  out.num_states = static_cast<int>(hmm.states.size());
  out.log_likelihood = hmm.log_likelihood;
  const std::vector<int> state = decode_goal_hmm(hmm, data);

  // Merge consecutive segments of one state; name states by first appearance.
  std::vector<int> id_of_state(hmm.states.size(), -1);
  std::vector<Piece> merged;
  std::vector<int> merged_mp;
  for (size_t j = 0; j < pieces.size(); ++j) {
    const Piece& p = pieces[j];
    int& id = id_of_state[static_cast<size_t>(state[j])];
    if (id < 0) {
      id = static_cast<int>(out.mp_names.size());
      out.mp_names.push_back(spec.name + "_mp" + std::to_string(id));
    }
    if (!merged.empty() && merged.back().demo == p.demo && merged_mp.back() == id) {
      merged.back().end = p.end;
    } else {
      merged.push_back(p);
      merged_mp.push_back(id);
    }
  }
  out.labels.resize(static_cast<size_t>(M));
  for (int m = 0; m < M; ++m)
    out.labels[static_cast<size_t>(m)].resize(static_cast<size_t>(set.demos[static_cast<size_t>(m)].num_samples()));
  for (size_t j = 0; j < merged.size(); ++j) {
    auto& labels = out.labels[static_cast<size_t>(merged[j].demo)];
    std::fill(labels.begin() + merged[j].begin, labels.begin() + merged[j].end, merged_mp[j]);
  }

  // Each MP's goal from its merged segments, in the frame that explains them best.
  const GoalData final_points = observe(merged, times, controls, objects, frames);
  for (size_t id = 0; id < out.mp_names.size(); ++id) {
    Eigen::VectorXd w(static_cast<Eigen::Index>(merged.size()));
    for (size_t j = 0; j < merged.size(); ++j)
      w[static_cast<Eigen::Index>(j)] = merged_mp[j] == static_cast<int>(id) ? 1.0 : 0.0;
    MpGoal goal;
    Eigen::MatrixXd covariance;
    goal.frame =
        final_points
            .frames[static_cast<size_t>(fit_goal(final_points, w, config.hmm.frame_margin, goal.goal, covariance))];
    out.goals.push_back(goal);
  }
  return out;
}

}  // namespace

Segmentation segment(const DemoSet& set, const SegmenterConfig& config) {
  if (set.demos.empty()) throw InputError("", 0, "no demonstrations to segment");
  for (const auto& entry : config.num_mps)
    if (set.task.flow_index(entry.first) < 0)
      throw InputError("", 0, "number of MPs given for unknown flow '" + entry.first + "'");
  Segmentation out;
  const int flows = static_cast<int>(set.task.flows.size());
  out.flows.resize(static_cast<size_t>(flows));
  run_parallel(flows, config.threads, [&](int c) { out.flows[static_cast<size_t>(c)] = segment_flow(set, c, config); });
  return out;
}

DemoSet apply_segmentation(const DemoSet& set, const Segmentation& segmentation) {
  DemoSet out = set;
  out.mp_names.resize(set.task.flows.size());
  GoalSet goals;
  for (size_t c = 0; c < segmentation.flows.size(); ++c) {
    const FlowSegmentation& f = segmentation.flows[c];
    out.mp_names[c] = f.mp_names;
    for (size_t k = 0; k < f.mp_names.size(); ++k) goals.flows[f.flow][f.mp_names[k]] = f.goals[k];
  }
  for (size_t m = 0; m < out.demos.size(); ++m) {
    out.demos[m].labels.clear();
    for (const auto& f : segmentation.flows) out.demos[m].labels.push_back(f.labels[m]);
  }
  out.goals = goals;
  return out;
}

}  // namespace seqsync
