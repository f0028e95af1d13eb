// Import of ROS bags: streams, resampling, tf chains, and the demonstration of one bag.
#include "seqsync/ros/bag_import.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace fs = std::filesystem;

namespace {

constexpr const char* kTfTopic = "/tf";
constexpr const char* kTfStaticTopic = "/tf_static";
constexpr const char* kStringType = "std_msgs/String";

// Seconds with up to 3 decimals, trailing zeros cut ("4.21", "0.8", "12").
std::string seconds(double s) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3f", s);
  std::string out = buf;
  while (!out.empty() && out.back() == '0') out.pop_back();
  if (!out.empty() && out.back() == '.') out.pop_back();
  return out == "-0" ? "0" : out;
}

std::string joined(const std::vector<std::string>& items, size_t max_items = 20) {
  std::string out;
  for (size_t i = 0; i < items.size() && i < max_items; ++i) out += (i ? ", " : "") + items[i];
  if (items.size() > max_items) out += ", ... (" + std::to_string(items.size()) + " in all)";
  return out.empty() ? "none" : out;
}

Eigen::Quaterniond quaternion_at(const Eigen::MatrixXd& v, Eigen::Index col) {
  return Eigen::Quaterniond(v(3, col), v(4, col), v(5, col), v(6, col));
}

void set_quaternion(Eigen::MatrixXd& v, Eigen::Index col, const Eigen::Quaterniond& q) {
  v(3, col) = q.w();
  v(4, col) = q.x();
  v(5, col) = q.y();
  v(6, col) = q.z();
}

// Each quaternion column takes the sign nearer the previous column's (q and -q are one rotation).
void make_sign_continuous(Eigen::MatrixXd& v) {
  for (Eigen::Index i = 1; i < v.cols(); ++i)
    if (v.block<4, 1>(3, i).dot(v.block<4, 1>(3, i - 1)) < 0.0) v.block<4, 1>(3, i) *= -1.0;
}

// The stamp seqsync uses for a message or transform: the header's, unless it is ROS's unset 0.
std::int64_t stamp_of(const BagMessage& m) { return m.has_header && m.stamp != 0 ? m.stamp : m.receive; }

}  // namespace

// ---- streams ----

Stream make_stream(std::string name, const std::vector<std::int64_t>& stamps, const Eigen::MatrixXd& values,
                   Interpolation interpolation) {
  Stream s;
  s.name = std::move(name);
  s.interpolation = interpolation;
  std::vector<size_t> order(stamps.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return stamps[a] < stamps[b]; });
  std::vector<size_t> kept;
  for (size_t i : order) {
    if (!kept.empty() && stamps[kept.back()] == stamps[i])
      kept.back() = i;  // a later message at the same stamp replaces the earlier
    else
      kept.push_back(i);
  }
  s.stamps.reserve(kept.size());
  s.values.resize(values.rows(), static_cast<Eigen::Index>(kept.size()));
  for (size_t k = 0; k < kept.size(); ++k) {
    s.stamps.push_back(stamps[kept[k]]);
    s.values.col(static_cast<Eigen::Index>(k)) = values.col(static_cast<Eigen::Index>(kept[k]));
  }
  if (interpolation == Interpolation::pose) {
    for (Eigen::Index i = 0; i < s.values.cols(); ++i) {
      const double norm = s.values.block<4, 1>(3, i).norm();
      if (std::isfinite(norm) && std::abs(norm - 1.0) > kQuaternionNormTolerance && s.first_bad_rotation < 0)
        s.first_bad_rotation = s.stamps[static_cast<size_t>(i)];
      if (norm > 0.0 && std::isfinite(norm)) s.values.block<4, 1>(3, i) /= norm;
    }
    make_sign_continuous(s.values);
  }
  return s;
}

std::vector<std::int64_t> sample_grid(std::int64_t start, std::int64_t end, double rate_hz) {
  std::vector<std::int64_t> grid;
  if (!(rate_hz > 0.0) || end < start) return grid;
  for (long long k = 0;; ++k) {
    const std::int64_t t = start + std::llround(static_cast<double>(k) * 1e9 / rate_hz);
    if (t > end + kHoldToleranceNs) break;
    grid.push_back(t);
  }
  return grid;
}

Eigen::MatrixXd resample(const Stream& s, const std::vector<std::int64_t>& times) {
  const Eigen::Index k = s.values.rows();
  const Eigen::Index n = s.values.cols();
  Eigen::MatrixXd out(k, static_cast<Eigen::Index>(times.size()));
  if (n == 0) {
    out.setConstant(std::numeric_limits<double>::quiet_NaN());
    return out;
  }
  for (size_t j = 0; j < times.size(); ++j) {
    const Eigen::Index col = static_cast<Eigen::Index>(j);
    const std::int64_t t = times[j];
    if (s.constant || n == 1) {
      out.col(col) = s.values.col(0);
      continue;
    }
    if (s.interpolation == Interpolation::hold) {
      // The last sample at or before t (within the tolerance); the first before the stream starts.
      auto it = std::upper_bound(s.stamps.begin(), s.stamps.end(), t + kHoldToleranceNs);
      const Eigen::Index i = it == s.stamps.begin() ? 0 : static_cast<Eigen::Index>(it - s.stamps.begin()) - 1;
      out.col(col) = s.values.col(i);
      continue;
    }
    auto it = std::upper_bound(s.stamps.begin(), s.stamps.end(), t);
    Eigen::Index i = static_cast<Eigen::Index>(it - s.stamps.begin()) - 1;
    if (i < 0) {
      out.col(col) = s.values.col(0);
      continue;
    }
    if (i >= n - 1 || s.stamps[static_cast<size_t>(i)] == t) {
      out.col(col) = s.values.col(i);
      continue;
    }
    const std::int64_t t0 = s.stamps[static_cast<size_t>(i)], t1 = s.stamps[static_cast<size_t>(i) + 1];
    const double w = static_cast<double>(t - t0) / static_cast<double>(t1 - t0);
    out.col(col) = s.values.col(i) + w * (s.values.col(i + 1) - s.values.col(i));
    if (s.interpolation == Interpolation::pose)
      set_quaternion(out, col, quaternion_at(s.values, i).slerp(w, quaternion_at(s.values, i + 1)));
  }
  return out;
}

std::optional<Gap> find_gap(const Stream& s, std::int64_t from, std::int64_t to, std::int64_t limit) {
  if (s.constant) return std::nullopt;
  for (size_t i = 0; i + 1 < s.stamps.size(); ++i) {
    if (s.stamps[i + 1] < from || s.stamps[i] > to) continue;
    const std::int64_t length = s.stamps[i + 1] - s.stamps[i];
    if (length > limit) return Gap{s.stamps[i], length};
  }
  return std::nullopt;
}

// ---- tf ----

Transform compose(const Transform& a, const Transform& b) { return {a.p + a.q * b.p, a.q * b.q}; }

Transform inverse(const Transform& t) {
  const Eigen::Quaterniond qi = t.q.conjugate();
  return {-(qi * t.p), qi};
}

TfTree build_tf_tree(const std::vector<BagMessage>& messages, const std::string& static_topic, const std::string& bag) {
  struct Edge {
    std::string parent;
    std::vector<std::int64_t> stamps;
    std::vector<Eigen::Matrix<double, 7, 1>> poses;
    bool all_static = true;
  };
  std::map<std::string, Edge> edges;  // by child frame
  std::set<std::string> frames;
  for (const BagMessage& m : messages) {
    if (m.type != "tf2_msgs/TFMessage") continue;
    const bool is_static = m.topic == static_topic;
    for (const BagTransform& tr : m.transforms) {
      // tf2 ignores a leading '/' in frame ids (tf1 style).
      const std::string parent = !tr.parent.empty() && tr.parent[0] == '/' ? tr.parent.substr(1) : tr.parent;
      const std::string child = !tr.child.empty() && tr.child[0] == '/' ? tr.child.substr(1) : tr.child;
      frames.insert(parent);
      frames.insert(child);
      auto [it, inserted] = edges.try_emplace(child);
      Edge& e = it->second;
      if (inserted) e.parent = parent;
      if (e.parent != parent)
        throw InputError(bag, 0,
                         m.topic + ": frame " + quoted_value(child) + " has two parents (" + quoted_value(e.parent) +
                             " and " + quoted_value(parent) + "); tf frames form a tree");
      e.stamps.push_back(tr.stamp != 0 ? tr.stamp : m.receive);
      e.poses.push_back(tr.pose);
      e.all_static = e.all_static && is_static;
    }
  }
  TfTree tree;
  tree.frames.assign(frames.begin(), frames.end());
  for (auto& [child, e] : edges) {
    Eigen::MatrixXd values(7, static_cast<Eigen::Index>(e.poses.size()));
    for (size_t i = 0; i < e.poses.size(); ++i) values.col(static_cast<Eigen::Index>(i)) = e.poses[i];
    Stream s = make_stream("/tf " + e.parent + " -> " + child, e.stamps, values, Interpolation::pose);
    if (e.all_static) {
      // A static transform holds its latest value (by stamp; of equal stamps the later message) for all time.
      size_t latest = 0;
      for (size_t i = 1; i < e.stamps.size(); ++i)
        if (e.stamps[i] >= e.stamps[latest]) latest = i;
      s = make_stream("/tf_static " + e.parent + " -> " + child, {e.stamps[latest]},
                      values.col(static_cast<Eigen::Index>(latest)), Interpolation::pose);
      s.constant = true;
    }
    tree.edges.push_back(std::move(s));
    tree.parent.push_back(e.parent);
    tree.child.push_back(child);
  }
  return tree;
}

std::vector<TfLink> tf_chain(const TfTree& tree, const std::string& parent, const std::string& child,
                             const std::string& bag) {
  for (const std::string& f : {parent, child})
    if (!std::binary_search(tree.frames.begin(), tree.frames.end(), f))
      throw InputError(bag, 0,
                       "/tf: unknown frame " + quoted_value(f) +
                           " (frames seen in /tf and /tf_static: " + joined(tree.frames) + ")");
  std::unordered_map<std::string, int> edge_of;
  for (size_t e = 0; e < tree.child.size(); ++e) edge_of[tree.child[e]] = static_cast<int>(e);
  // The path of a frame up to its root: (frame, edge into it) pairs, the root last with edge -1.
  auto path_up = [&](const std::string& frame) {
    std::vector<std::pair<std::string, int>> path;
    std::string f = frame;
    for (size_t guard = 0; guard <= tree.child.size(); ++guard) {
      const auto it = edge_of.find(f);
      path.emplace_back(f, it == edge_of.end() ? -1 : it->second);
      if (it == edge_of.end()) return path;
      f = tree.parent[static_cast<size_t>(it->second)];
    }
    throw InputError(bag, 0, "/tf: the frames above " + quoted_value(frame) + " form a loop");
  };
  const auto up = path_up(parent);
  const auto down = path_up(child);
  std::unordered_map<std::string, size_t> depth_in_up;
  for (size_t i = 0; i < up.size(); ++i) depth_in_up[up[i].first] = i;
  size_t j = 0;
  while (j < down.size() && depth_in_up.count(down[j].first) == 0) ++j;
  if (j == down.size())
    throw InputError(bag, 0,
                     "/tf: no chain of transforms from " + quoted_value(parent) + " to " + quoted_value(child) +
                         " (their roots are " + quoted_value(up.back().first) + " and " +
                         quoted_value(down.back().first) + ")");
  const size_t common = depth_in_up[down[j].first];
  std::vector<TfLink> chain;
  for (size_t i = 0; i < common; ++i) chain.push_back({up[i].second, true});
  for (size_t i = j; i-- > 0;) chain.push_back({down[i].second, false});
  return chain;
}

Eigen::MatrixXd chain_poses(const TfTree& tree, const std::vector<TfLink>& chain,
                            const std::vector<std::int64_t>& times) {
  const Eigen::Index n = static_cast<Eigen::Index>(times.size());
  std::vector<Eigen::MatrixXd> edge_values;
  for (const TfLink& link : chain) edge_values.push_back(resample(tree.edges[static_cast<size_t>(link.edge)], times));
  Eigen::MatrixXd out(7, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    Transform total;
    for (size_t l = 0; l < chain.size(); ++l) {
      const Eigen::MatrixXd& v = edge_values[l];
      Transform t{v.block<3, 1>(0, i), quaternion_at(v, i)};
      total = compose(total, chain[l].inverted ? inverse(t) : t);
    }
    // A single edge is copied, so a chain of one transform gives the bag's values exactly.
    if (chain.size() == 1 && !chain[0].inverted) {
      out.col(i) = edge_values[0].col(i);
      continue;
    }
    out.block<3, 1>(0, i) = total.p;
    set_quaternion(out, i, total.q.normalized());
  }
  make_sign_continuous(out);
  return out;
}

// ---- the import ----

std::vector<std::string> label_topics(const TopicMap& map, const BagImportConfig& config) {
  std::vector<std::string> topics = map.labels;
  topics.resize(map.task.flows.size());
  for (const auto& [flow, topic] : config.labels) {
    const int c = map.task.flow_index(flow);
    if (c >= 0) topics[static_cast<size_t>(c)] = topic;
  }
  return topics;
}

std::string check(const BagImportConfig& config, const TopicMap& map) {
  if (!(config.rate_hz >= 0.0 && config.rate_hz <= 1e5)) return "--rate must be positive and at most 100000 Hz";
  if (!(config.max_gap > 0.0 && config.max_gap <= 1e6)) return "--max-gap must be positive (s)";
  std::vector<std::string> flows;
  for (const FlowSpec& f : map.task.flows) flows.push_back(f.name);
  for (const auto& [flow, topic] : config.labels) {
    if (map.task.flow_index(flow) < 0)
      return "--labels: unknown flow " + quoted_value(flow) + " (the map's flows: " + joined(flows) + ")";
    if (topic.size() < 2 || topic[0] != '/') return "--labels " + flow + "=...: the topic must be an absolute ROS name";
  }
  const std::vector<std::string> labels = label_topics(map, config);
  std::vector<std::string> with, without;
  for (size_t c = 0; c < labels.size(); ++c) (labels[c].empty() ? without : with).push_back(map.task.flows[c].name);
  if (!with.empty() && !without.empty())
    return "labels for flow(s) " + joined(with) + " but not " + joined(without) +
           ": a demonstration is labelled for every flow or for none (--labels FLOW=TOPIC)";
  for (const FlowSpec& f : map.task.flows)
    for (int c : f.commands)
      if (map.source_of(c) < 0)
        return "feature " + quoted_value(map.task.features[static_cast<size_t>(c)]) + " (a command of flow '" + f.name +
               "') has no source in the map: the import needs one (ros teach records it on /seqsync/" + f.name +
               "/grip)";
  return "";
}

std::vector<std::string> import_topics(const TopicMap& map, const BagImportConfig& config) {
  std::set<std::string> topics;
  for (const TopicSource& s : map.sources) {
    if (s.kind == SourceKind::tf) {
      topics.insert(kTfTopic);
      topics.insert(kTfStaticTopic);
    } else {
      topics.insert(s.topic);
    }
  }
  for (const std::string& t : label_topics(map, config))
    if (!t.empty()) topics.insert(t);
  return {topics.begin(), topics.end()};
}

namespace {

// One stream of the import with what it counts for.
struct ImportStream {
  Stream stream;
  std::string topic;            // for messages
  bool label = false;           // a label stream counts for the start only (labels are sent on change)
  std::int64_t first_bad = -1;  // the stamp of its first non-finite value, -1 when none
  bool rotation_used = false;   // its quaternions matter (tf edges, 7-feature poses)
};

// Every stream value finite? Records the first bad stamp.
std::int64_t first_non_finite(const Stream& s) {
  for (Eigen::Index i = 0; i < s.values.cols(); ++i)
    if (!s.values.col(i).allFinite()) return s.stamps[static_cast<size_t>(i)];
  return -1;
}

}  // namespace

ParsedDemo demo_from_bag(const TopicMap& map, const BagContents& contents, const std::string& bag,
                         const BagImportConfig& config) {
  if (const std::string s = check(config, map); !s.empty()) throw ConfigError(s);
  const Task& task = map.task;
  const double rate = config.rate_hz > 0.0 ? config.rate_hz : task.rate_hz;
  std::vector<std::string> bag_topics;
  for (const auto& [topic, type] : contents.topic_types) bag_topics.push_back(topic + " (" + type + ")");
  auto require_topic = [&](const std::string& topic, const std::string& type) {
    const auto it = contents.topic_types.find(topic);
    if (it == contents.topic_types.end())
      throw InputError(bag, 0, topic + ": no such topic in the bag (topics: " + joined(bag_topics) + ")");
    if (it->second != type)
      throw InputError(bag, 0, topic + ": messages of type " + it->second + ", the map reads " + type);
  };
  std::map<std::string, std::vector<const BagMessage*>> by_topic;
  for (const BagMessage& m : contents.messages) by_topic[m.topic].push_back(&m);
  auto messages_of = [&](const std::string& topic) -> const std::vector<const BagMessage*>& {
    const auto it = by_topic.find(topic);
    if (it == by_topic.end() || it->second.empty()) throw InputError(bag, 0, topic + ": no message in the bag");
    return it->second;
  };

  // Per source: the streams its features come from. A tf source's values are composed from its
  // chain's edges; the dynamic edges are its streams for the time range and the gaps.
  std::vector<ImportStream> streams;
  struct SourcePlan {
    std::vector<int> streams;   // indices into `streams` (joint_state: one per joint)
    std::vector<TfLink> chain;  // tf
  };
  std::vector<SourcePlan> plans(map.sources.size());
  std::optional<TfTree> tree;
  std::vector<int> edge_stream;  // per tf edge, its index in `streams` once used (-1)
  for (size_t si = 0; si < map.sources.size(); ++si) {
    const TopicSource& src = map.sources[si];
    SourcePlan& plan = plans[si];
    if (src.kind == SourceKind::tf) {
      if (!tree) {
        if (contents.topic_types.count(kTfTopic) == 0 && contents.topic_types.count(kTfStaticTopic) == 0)
          throw InputError(bag, 0, "/tf: no such topic in the bag (topics: " + joined(bag_topics) + ")");
        for (const char* t : {kTfTopic, kTfStaticTopic})
          if (contents.topic_types.count(t)) require_topic(t, message_type(SourceKind::tf));
        tree = build_tf_tree(contents.messages, kTfStaticTopic, bag);
        edge_stream.assign(tree->edges.size(), -1);
      }
      plan.chain = tf_chain(*tree, src.parent, src.child, bag);
      for (const TfLink& link : plan.chain) {
        const Stream& edge = tree->edges[static_cast<size_t>(link.edge)];
        if (edge.constant && edge.first_bad_rotation >= 0)
          throw InputError(bag, 0, edge.name + ": the quaternion's norm is not 1: not a rotation");
        if (edge.constant && !edge.values.allFinite())
          throw InputError(bag, 0, edge.name + ": a non-finite value (NaN or infinity)");
        if (edge.constant || edge_stream[static_cast<size_t>(link.edge)] >= 0) continue;
        edge_stream[static_cast<size_t>(link.edge)] = static_cast<int>(streams.size());
        streams.push_back({edge, kTfTopic, false, first_non_finite(edge), true});
      }
      continue;
    }
    require_topic(src.topic, message_type(src.kind));
    const std::vector<const BagMessage*>& ms = messages_of(src.topic);
    std::vector<std::int64_t> stamps;
    if (src.kind == SourceKind::joint_state) {
      std::set<std::string> seen;
      for (size_t j = 0; j < src.joints.size(); ++j) {
        stamps.clear();
        std::vector<double> v;
        for (const BagMessage* m : ms) {
          if (m->values.size() != m->names.size())
            throw InputError(bag, 0,
                             src.topic + ": a message with " + std::to_string(m->names.size()) + " joint names and " +
                                 std::to_string(m->values.size()) + " positions");
          for (size_t k = 0; k < m->names.size(); ++k) {
            seen.insert(m->names[k]);
            if (m->names[k] == src.joints[j]) {
              stamps.push_back(stamp_of(*m));
              v.push_back(m->values[k]);
            }
          }
        }
        if (stamps.empty())
          throw InputError(bag, 0,
                           src.topic + ": unknown joint " + quoted_value(src.joints[j]) +
                               " (joints seen: " + joined({seen.begin(), seen.end()}) + ")");
        const Eigen::MatrixXd values =
            Eigen::Map<const Eigen::RowVectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
        Stream s = make_stream(src.topic + " " + src.joints[j], stamps, values, Interpolation::linear);
        plan.streams.push_back(static_cast<int>(streams.size()));
        const std::int64_t bad = first_non_finite(s);
        streams.push_back({std::move(s), src.topic, false, bad});
      }
      continue;
    }
    const Eigen::Index k = src.kind == SourceKind::pose ? 7 : static_cast<Eigen::Index>(src.features.size());
    Eigen::MatrixXd values(k, static_cast<Eigen::Index>(ms.size()));
    for (size_t i = 0; i < ms.size(); ++i) {
      const BagMessage& m = *ms[i];
      if (static_cast<Eigen::Index>(m.values.size()) != k)
        throw InputError(bag, 0, src.topic + ": a message with " + std::to_string(m.values.size()) + " values");
      if (m.has_header && !m.frame.empty() && m.frame != map.world_frame && m.frame != "/" + map.world_frame)
        throw InputError(bag, 0,
                         src.topic + ": the message's frame is " + quoted_value(m.frame) +
                             ", not the map's world_frame " + quoted_value(map.world_frame));
      stamps.push_back(stamp_of(m));
      for (Eigen::Index r = 0; r < k; ++r) values(r, static_cast<Eigen::Index>(i)) = m.values[static_cast<size_t>(r)];
    }
    const Interpolation how = src.kind == SourceKind::pose ? Interpolation::pose
                              : src.kind == SourceKind::boolean || src.kind == SourceKind::float64
                                  ? Interpolation::hold
                                  : Interpolation::linear;
    Stream s = make_stream(src.topic, stamps, values, how);
    plan.streams.push_back(static_cast<int>(streams.size()));
    const std::int64_t bad = first_non_finite(s);
    streams.push_back({std::move(s), src.topic, false, bad, src.kind == SourceKind::pose && src.orientation()});
  }

  // Labels: per flow a hold stream of MP ids (its own numbering, ParsedDemo's).
  const std::vector<std::string> labels = label_topics(map, config);
  const bool labelled = !labels.empty() && !labels.front().empty();
  ParsedDemo out;
  out.mp_names.resize(task.flows.size());
  std::vector<int> label_stream(task.flows.size(), -1);
  if (labelled) {
    for (size_t c = 0; c < labels.size(); ++c) {
      require_topic(labels[c], kStringType);
      const std::vector<const BagMessage*>& ms = messages_of(labels[c]);
      std::vector<std::int64_t> stamps;
      Eigen::MatrixXd ids(1, static_cast<Eigen::Index>(ms.size()));
      for (size_t i = 0; i < ms.size(); ++i) {
        const std::string& name = ms[i]->text;
        if (!valid_mp_name(name))
          throw InputError(bag, 0, labels[c] + ": label " + quoted_value(name) + " is not an MP name ([A-Za-z0-9_-]+)");
        auto& names = out.mp_names[c];
        auto it = std::find(names.begin(), names.end(), name);
        if (it == names.end()) it = names.insert(names.end(), name);
        ids(0, static_cast<Eigen::Index>(i)) = static_cast<double>(it - names.begin());
        stamps.push_back(stamp_of(*ms[i]));
      }
      label_stream[c] = static_cast<int>(streams.size());
      streams.push_back({make_stream(labels[c], stamps, ids, Interpolation::hold), labels[c], true, -1});
    }
  }

  // The time range: from the latest start to the earliest end of all sources.
  const ImportStream* latest_start = nullptr;
  const ImportStream* earliest_end = nullptr;
  for (const ImportStream& s : streams) {
    if (s.stream.constant) continue;
    if (!latest_start || s.stream.stamps.front() > latest_start->stream.stamps.front()) latest_start = &s;
    if (!s.label && (!earliest_end || s.stream.stamps.back() < earliest_end->stream.stamps.back())) earliest_end = &s;
  }
  if (!earliest_end)
    throw InputError(bag, 0, "/tf_static: every source is a static transform; nothing changes over time to import");
  const std::int64_t start = latest_start->stream.stamps.front();
  const std::int64_t end = earliest_end->stream.stamps.back();
  auto since_start = [&](std::int64_t t) { return seconds(static_cast<double>(t - start) * 1e-9); };
  if (end < start)
    throw InputError(bag, 0,
                     "the sources do not overlap in time: " + earliest_end->stream.name + " ends " +
                         seconds(static_cast<double>(start - end) * 1e-9) + " s before " + latest_start->stream.name +
                         " starts");
  for (const ImportStream& s : streams) {
    if (s.first_bad >= 0 && s.first_bad >= start && s.first_bad <= end)
      throw InputError(
          bag, 0, s.stream.name + ": a non-finite value (NaN or infinity) at t=" + since_start(s.first_bad) + " s");
    const std::int64_t r = s.stream.first_bad_rotation;
    if (s.rotation_used && r >= 0 && r >= start && r <= end)
      throw InputError(bag, 0,
                       s.stream.name + ": a quaternion whose norm is not 1 (off by more than " +
                           seconds(kQuaternionNormTolerance) + ") at t=" + since_start(r) + " s: not a rotation");
  }
  if (!config.fill_gaps) {
    const std::int64_t limit = std::llround(config.max_gap * 1e9);
    for (const ImportStream& s : streams) {
      if (s.label) continue;
      if (const std::optional<Gap> gap = find_gap(s.stream, start, end, limit))
        throw InputError(bag, 0,
                         s.stream.name + ": no message for " + seconds(static_cast<double>(gap->length) * 1e-9) +
                             " s after t=" + since_start(gap->after) + " s (limit " + seconds(config.max_gap) +
                             " s; --fill-gaps interpolates)");
    }
  }
  if (static_cast<double>(end - start) * 1e-9 * rate >= static_cast<double>(kMaxImportSamples))
    throw InputError(bag, 0,
                     "the sources overlap for " + seconds(static_cast<double>(end - start) * 1e-9) + " s, more than " +
                         std::to_string(kMaxImportSamples) + " samples at " + seconds(rate) +
                         " Hz, the limit of one demonstration (docs/formats.md, \"Limits\"); lower --rate");
  const std::vector<std::int64_t> grid = sample_grid(start, end, rate);
  if (grid.size() < 2)
    throw InputError(bag, 0,
                     "the sources overlap for only " + seconds(static_cast<double>(end - start) * 1e-9) +
                         " s, less than two samples at " + seconds(rate) + " Hz (from " + latest_start->stream.name +
                         "'s first message to " + earliest_end->stream.name + "'s last)");

  Demonstration& demo = out.demo;
  demo.name = fs::path(bag).stem().string() + ".csv";
  if (!valid_demo_file_name(demo.name))
    throw InputError(bag, 0,
                     "the bag's name gives the demonstration " + quoted_value(demo.name) + ", not a valid name (" +
                         kDemoFileNameRule + ")");
  const Eigen::Index n = static_cast<Eigen::Index>(grid.size());
  demo.t.resize(n);
  for (Eigen::Index i = 0; i < n; ++i)
    demo.t[i] = static_cast<double>(grid[static_cast<size_t>(i)] - start) / 1e9;  // k / rate, correctly rounded
  demo.F.setZero(static_cast<Eigen::Index>(task.features.size()), n);
  for (size_t si = 0; si < map.sources.size(); ++si) {
    const TopicSource& src = map.sources[si];
    const SourcePlan& plan = plans[si];
    Eigen::MatrixXd v;
    if (src.kind == SourceKind::tf) {
      v = chain_poses(*tree, plan.chain, grid);
    } else if (src.kind == SourceKind::joint_state) {
      v.resize(static_cast<Eigen::Index>(plan.streams.size()), n);
      for (size_t j = 0; j < plan.streams.size(); ++j)
        v.row(static_cast<Eigen::Index>(j)) = resample(streams[static_cast<size_t>(plan.streams[j])].stream, grid);
    } else {
      v = resample(streams[static_cast<size_t>(plan.streams[0])].stream, grid);
    }
    for (size_t r = 0; r < src.features.size(); ++r) demo.F.row(src.features[r]) = v.row(static_cast<Eigen::Index>(r));
    // A non-finite message just outside the range still reaches the first or last sample through
    // the interpolation.
    for (Eigen::Index i = 0; i < n; ++i)
      if (!v.col(i).allFinite())
        throw InputError(bag, 0,
                         (src.kind == SourceKind::tf ? "/tf " + src.parent + " -> " + src.child : src.topic) +
                             ": a non-finite value (NaN or infinity) reaches the sample at t=" +
                             since_start(grid[static_cast<size_t>(i)]) + " s");
  }
  if (labelled) {
    demo.labels.resize(task.flows.size());
    for (size_t c = 0; c < task.flows.size(); ++c) {
      const Eigen::MatrixXd ids = resample(streams[static_cast<size_t>(label_stream[c])].stream, grid);
      demo.labels[c].resize(static_cast<size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) demo.labels[c][static_cast<size_t>(i)] = static_cast<int>(ids(0, i));
    }
  }
  return out;
}

DemoSet import_rosbags(const std::vector<fs::path>& bags, const TopicMap& map, const BagImportConfig& config) {
  if (bags.empty()) throw ConfigError("no bag files given");
  if (const std::string s = check(config, map); !s.empty()) throw ConfigError(s);
  const BagScript script = find_bag_script(config.python);
  const std::vector<std::string> topics = import_topics(map, config);
  std::vector<ParsedDemo> parsed;
  std::map<std::string, std::string> bag_of;  // demonstration name -> bag
  const std::vector<BagContents> contents = read_bags(script, bags, topics);
  for (size_t b = 0; b < bags.size(); ++b) {
    const fs::path& bag = bags[b];
    ParsedDemo demo = demo_from_bag(map, contents[b], bag.string(), config);
    const auto [it, inserted] = bag_of.emplace(demo.demo.name, bag.string());
    if (!inserted)
      throw InputError(bag.string(), 0,
                       "gives the demonstration " + demo.demo.name + " as " + it->second +
                           " does (one CSV per bag, named by its stem)");
    parsed.push_back(std::move(demo));
  }
  std::sort(parsed.begin(), parsed.end(),
            [](const ParsedDemo& a, const ParsedDemo& b) { return a.demo.name < b.demo.name; });
  DemoSet set;
  set.task = map.task;
  if (config.rate_hz > 0.0) set.task.rate_hz = config.rate_hz;
  set.mp_names.resize(set.task.flows.size());
  for (ParsedDemo& p : parsed) set.demos.push_back(number_labels(std::move(p), set));
  return set;
}

}  // namespace seqsync
