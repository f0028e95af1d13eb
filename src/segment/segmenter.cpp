// The Segmenter: cut candidates -> segments -> goal HMM -> merged, relabelled segments and goals.
#include "seqsync/segment/segmenter.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>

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
  if (!(config.orientation_scale >= 0.0 && config.orientation_scale <= 100.0))
    return "orientation scale must be in [0, 100] m/rad";
  return check(config.sync);
}

std::vector<int> orientation_features(const Task& task, int flow) {
  const auto& controls = task.flows[static_cast<size_t>(flow)].controls;
  if (controls.size() != 3) return {};
  const std::string& x = task.features[static_cast<size_t>(controls[0])];
  if (x.size() < 3 || x.compare(x.size() - 2, 2, ".x") != 0) return {};
  const std::string prefix = x.substr(0, x.size() - 2);
  std::vector<int> out;
  for (const char* q : {".q0", ".q1", ".q2", ".q3"}) {
    const int i = task.feature_index(prefix + q);
    if (i < 0) return {};
    out.push_back(i);
  }
  return out;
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
                 const std::vector<Eigen::MatrixXd>& controls, const std::vector<std::vector<Eigen::MatrixXd>>& objects,
                 const std::vector<std::string>& frames) {
  GoalData data;
  data.frames = {"world"};
  data.frames.insert(data.frames.end(), frames.begin(), frames.end());
  const auto D = controls.empty() ? 0 : controls.front().rows();
  const auto N = static_cast<Eigen::Index>(pieces.size());
  data.points.assign(data.frames.size(), Eigen::MatrixXd(D, N));
  for (Eigen::Index j = 0; j < N; ++j) {
    const Piece& p = pieces[static_cast<size_t>(j)];
    const Eigen::VectorXd end =
        settled_position(times[static_cast<size_t>(p.demo)].segment(p.begin, p.end - p.begin),
                         controls[static_cast<size_t>(p.demo)].middleCols(p.begin, p.end - p.begin));
    data.points[0].col(j) = end;
    for (size_t f = 0; f < frames.size(); ++f) {
      data.points[f + 1].col(j) = end;
      data.points[f + 1].col(j).head<3>() -= objects[static_cast<size_t>(p.demo)][f].col(p.begin);
    }
  }
  // Only the position differs between frames: the frame rule compares the spreads of those rows.
  if (!frames.empty() && D > 3) data.frame_rows = 3;
  return data;
}

// Appends each piece's final orientation to its observations in every frame (orientation is the
// same in all of them), as 3 tangent coordinates of the unit quaternion at the flow's mean
// orientation: q and -q are one rotation, so every q is first turned into the hemisphere of the
// mean (the principal eigenvector of sum q q^T); then 2 B^T q, with B an orthonormal basis of the
// complement of the mean, is the rotation vector for small rotations (its norm 2 sin(angle / 2))
// and does not depend on the components' order. Scaled by `scale` (metres per radian).
void add_orientation(GoalData& data, const std::vector<Piece>& pieces, const DemoSet& set, const std::vector<int>& q,
                     double scale) {
  const auto N = static_cast<Eigen::Index>(pieces.size());
  Eigen::MatrixXd Q(4, N);
  for (Eigen::Index j = 0; j < N; ++j) {
    const Piece& p = pieces[static_cast<size_t>(j)];
    for (int k = 0; k < 4; ++k)
      Q(k, j) = set.demos[static_cast<size_t>(p.demo)].F(q[static_cast<size_t>(k)], p.end - 1);
    const double norm = Q.col(j).norm();
    Q.col(j) = norm > 0.0 ? Eigen::Vector4d(Q.col(j) / norm) : Eigen::Vector4d(1, 0, 0, 0);
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(Q * Q.transpose());
  const Eigen::Matrix4d V = eig.eigenvectors();  // ascending eigenvalues: column 3 is the mean
  const Eigen::Vector4d mean = V.col(3);
  const Eigen::Matrix<double, 4, 3> B = V.leftCols(3);
  Eigen::MatrixXd rows(3, N);
  for (Eigen::Index j = 0; j < N; ++j) {
    const Eigen::Vector4d aligned = Q.col(j).dot(mean) < 0.0 ? Eigen::Vector4d(-Q.col(j)) : Eigen::Vector4d(Q.col(j));
    rows.col(j) = 2.0 * scale * B.transpose() * aligned;
  }
  data.frame_rows = static_cast<int>(data.points[0].rows());
  for (auto& points : data.points) {
    Eigen::MatrixXd extended(points.rows() + 3, N);
    extended << points, rows;
    points = std::move(extended);
  }
}

// objects[m][f]: 3 x n positions of object frames[f] in demonstration m.
std::vector<std::vector<Eigen::MatrixXd>> object_positions(const DemoSet& set, const std::vector<std::string>& frames) {
  std::vector<std::vector<Eigen::MatrixXd>> objects(set.demos.size());
  for (size_t m = 0; m < set.demos.size(); ++m) {
    for (const auto& frame : frames) {
      objects[m].push_back(
          feature_rows(set.demos[m].F, {set.task.feature_index(frame + ".x"), set.task.feature_index(frame + ".y"),
                                        set.task.feature_index(frame + ".z")}));
    }
  }
  return objects;
}

// The first pass of one flow: cut candidates, the goal HMM, and per-sample HMM states as labels.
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
    out.candidates.push_back(find_cut_candidates(d.t, controls[m], speeds[m], feature_rows(d.F, spec.contacts),
                                                 out.thresholds, config.cuts));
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
  const std::vector<std::vector<Eigen::MatrixXd>> objects = object_positions(set, frames);
  GoalData data = observe(pieces, times, controls, objects, frames);
  data.sequence_begin = sequence_begin;
  if (const std::vector<int> q = orientation_features(task, c); !q.empty() && config.orientation_scale > 0.0)
    add_orientation(data, pieces, set, q, config.orientation_scale);
  GoalHmm hmm;
  if (const auto given = config.num_mps.find(spec.name); given != config.num_mps.end()) {
    hmm = fit_goal_hmm(data, given->second, config.hmm);
  } else {
    hmm = select_goal_hmm(data, config.hmm, &out.bic);
  }
  out.num_states = static_cast<int>(hmm.states.size());
  out.log_likelihood = hmm.log_likelihood;
  const std::vector<int> state = decode_goal_hmm(hmm, data);

  // Per-sample HMM states; consecutive segments of one state merge (name_mps_and_learn_goals names
  // them and learns their goals once every pass is done).
  out.labels.resize(static_cast<size_t>(M));
  for (size_t j = 0; j < pieces.size(); ++j) {
    auto& labels = out.labels[static_cast<size_t>(pieces[j].demo)];
    labels.resize(static_cast<size_t>(set.demos[static_cast<size_t>(pieces[j].demo)].num_samples()));
    std::fill(labels.begin() + pieces[j].begin, labels.begin() + pieces[j].end, state[j]);
  }
  return out;
}

}  // namespace

Segmentation segment(const DemoSet& set, const SegmenterConfig& config) {
  if (set.demos.empty()) throw ConfigError("no demonstrations to segment");
  for (const auto& entry : config.num_mps)
    if (set.task.flow_index(entry.first) < 0)
      throw ConfigError("number of MPs given for unknown flow '" + entry.first + "'");
  Segmentation out;
  const int flows = static_cast<int>(set.task.flows.size());
  out.flows.resize(static_cast<size_t>(flows));
  run_parallel(flows, config.threads, [&](int c) { out.flows[static_cast<size_t>(c)] = segment_flow(set, c, config); });
  out.sync = sync_pass(set, out, config.sync);
  for (int c = 0; c < flows; ++c) name_mps_and_learn_goals(set, c, out.flows[static_cast<size_t>(c)], config);
  return out;
}

void name_mps_and_learn_goals(const DemoSet& set, int flow, FlowSegmentation& out, const SegmenterConfig& config) {
  const FlowSpec& spec = set.task.flows[static_cast<size_t>(flow)];
  const int M = static_cast<int>(set.demos.size());
  // Ids by first appearance; runs of one MP become pieces.
  std::map<int, int> id_of;
  std::vector<Piece> runs;
  std::vector<int> run_mp;
  out.mp_names.clear();
  for (int m = 0; m < M; ++m) {
    auto& labels = out.labels[static_cast<size_t>(m)];
    for (size_t i = 0; i < labels.size(); ++i) {
      const auto [it, added] = id_of.emplace(labels[i], static_cast<int>(id_of.size()));
      if (added) out.mp_names.push_back(spec.name + "_mp" + std::to_string(it->second));
      if (i == 0 || labels[i] != labels[i - 1]) {
        runs.push_back({m, static_cast<int>(i), static_cast<int>(i) + 1});
        run_mp.push_back(it->second);
      } else {
        runs.back().end = static_cast<int>(i) + 1;
      }
    }
    for (int& l : labels) l = id_of.at(l);
  }

  // Each MP's goal from its runs, in the frame that explains them best.
  std::vector<Eigen::VectorXd> times(static_cast<size_t>(M));
  std::vector<Eigen::MatrixXd> controls(static_cast<size_t>(M));
  for (int m = 0; m < M; ++m) {
    times[static_cast<size_t>(m)] = set.demos[static_cast<size_t>(m)].t;
    controls[static_cast<size_t>(m)] = feature_rows(set.demos[static_cast<size_t>(m)].F, spec.controls);
  }
  const std::vector<std::string> frames = object_frames(set.task, flow);
  const GoalData final_points = observe(runs, times, controls, object_positions(set, frames), frames);
  out.goals.clear();
  for (size_t id = 0; id < out.mp_names.size(); ++id) {
    Eigen::VectorXd w(static_cast<Eigen::Index>(runs.size()));
    for (size_t j = 0; j < runs.size(); ++j)
      w[static_cast<Eigen::Index>(j)] = run_mp[j] == static_cast<int>(id) ? 1.0 : 0.0;
    MpGoal goal;
    Eigen::MatrixXd covariance;
    goal.frame =
        final_points
            .frames[static_cast<size_t>(fit_goal(final_points, w, config.hmm.frame_margin, goal.goal, covariance))];
    out.goals.push_back(goal);
  }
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

std::string segmentation_report_json(const DemoSet& labelled, const Segmentation& seg, const SegmenterConfig& config) {
  nlohmann::json flows = nlohmann::json::object();
  for (const FlowSegmentation& f : seg.flows) {
    int segments = 0, candidates = 0;
    for (size_t m = 0; m < f.labels.size(); ++m) {
      candidates += static_cast<int>(f.candidates[m].size()) + 1;
      segments += 1 + static_cast<int>(label_changes(f.labels[m]).size());
    }
    nlohmann::json goals = nlohmann::json::object();
    for (size_t k = 0; k < f.mp_names.size(); ++k)
      goals[f.mp_names[k]] = {
          {"frame", f.goals[k].frame},
          {"goal", std::vector<double>(f.goals[k].goal.data(), f.goals[k].goal.data() + f.goals[k].goal.size())}};
    flows[f.flow] = {{"mps", f.mp_names},
                     {"chosen_by", f.bic.empty() ? "given" : "bic"},
                     {"segments", segments},
                     {"segments_before_merging", candidates},
                     {"speed_scale", f.thresholds.scale},
                     {"rest_threshold", f.thresholds.rest},
                     {"goals", goals}};
  }
  const nlohmann::json sync = {{"enabled", config.sync.enabled && seg.flows.size() > 1},
                               {"coincident", seg.sync.coincident},
                               {"unified", seg.sync.unified},
                               {"snapped", seg.sync.snapped}};
  return nlohmann::json{{"flows", flows},
                        {"sync_pass", sync},
                        {"consistency", nlohmann::json::parse(consistency_to_json(
                                            measure_consistency(labelled, config.sync.window_s), labelled))}}
             .dump(2) +
         "\n";
}

}  // namespace seqsync
