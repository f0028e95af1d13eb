// Reader and writer of the topic map (format: docs/formats.md, "Topic map").
#include "seqsync/ros/topic_map.hpp"

#include <nlohmann/json.hpp>
#include <unordered_map>

#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/data/text_fields.hpp"

namespace seqsync {

namespace {

// The source kinds in one table: message type and the feature counts it gives.
struct KindRow {
  SourceKind kind;
  const char* type;
};
constexpr KindRow kKinds[] = {
    {SourceKind::tf, "tf2_msgs/TFMessage"},
    {SourceKind::pose, "geometry_msgs/PoseStamped"},
    {SourceKind::point, "geometry_msgs/PointStamped"},
    {SourceKind::joint_state, "sensor_msgs/JointState"},
    {SourceKind::boolean, "std_msgs/Bool"},
    {SourceKind::float64, "std_msgs/Float64"},
};

// A ROS graph resource name as bags record them: absolute, [A-Za-z0-9_/~]-ish, no empty parts.
bool valid_topic(const std::string& s) {
  if (s.size() < 2 || s[0] != '/' || s.back() == '/') return false;
  char prev = 0;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '/';
    if (!ok || (c == '/' && prev == '/')) return false;
    prev = c;
  }
  return true;
}

// A tf frame id: non-empty, no whitespace or control characters (tf2 strips a leading '/').
bool valid_frame(const std::string& s) {
  if (s.empty() || s[0] == '/') return false;
  for (unsigned char c : s)
    if (c <= ' ' || c == 0x7f) return false;
  return true;
}

std::string topic_of(const JsonField& f) {
  const std::string topic = f.string();
  if (!valid_topic(topic))
    f.fail("invalid topic " + quoted_value(topic) +
           " (an absolute ROS name such as /box/pose: letters, digits, _ and /)");
  return topic;
}

std::string frame_of(const JsonField& f) {
  const std::string frame = f.string();
  if (!valid_frame(frame)) f.fail("invalid frame id " + quoted_value(frame) + " (non-empty, no '/' first, no spaces)");
  return frame;
}

TopicSource parse_source(const JsonField& s, const std::unordered_map<std::string, int>& index_of) {
  if (!s.value().is_object()) s.fail("expected an object");
  s.allow_only({"features", "tf", "topic", "type", "joints"});
  TopicSource src;
  const JsonField features = s["features"];
  if (features.size() == 0) features.fail("must not be empty");
  for (const JsonField& f : features.items()) {
    const std::string name = f.string();
    const auto it = index_of.find(name);
    if (it == index_of.end()) f.fail("unknown feature " + quoted_value(name) + " (not in task.features)");
    for (int g : src.features)
      if (g == it->second) f.fail("feature " + quoted_value(name) + " is listed twice");
    src.features.push_back(it->second);
  }
  const size_t n = src.features.size();
  if (s.has("tf")) {
    if (s.has("topic") || s.has("type"))
      s.fail("a source has either \"tf\" (a frame pair) or \"topic\" and \"type\", not both");
    const JsonField tf = s["tf"];
    tf.allow_only({"parent", "child"});
    src.kind = SourceKind::tf;
    src.parent = frame_of(tf["parent"]);
    src.child = frame_of(tf["child"]);
    if (src.parent == src.child) tf["child"].fail("is the parent frame itself");
  } else {
    if (!s.has("topic")) s.fail("missing \"topic\" (or \"tf\": {\"parent\": ..., \"child\": ...})");
    src.topic = topic_of(s["topic"]);
    const JsonField type = s["type"];
    const std::string t = type.string();
    bool found = false;
    for (const KindRow& row : kKinds)
      if (row.kind != SourceKind::tf && t == row.type) {
        src.kind = row.kind;
        found = true;
      }
    if (!found) {
      if (t == message_type(SourceKind::tf))
        type.fail("tf2_msgs/TFMessage is read through \"tf\": {\"parent\", \"child\"}");
      type.fail("unknown message type " + quoted_value(t) + " (types: " + message_type_list() + ")");
    }
  }
  if (s.has("joints") && src.kind != SourceKind::joint_state)
    s["joints"].fail("only a sensor_msgs/JointState source has joints");
  switch (src.kind) {
    case SourceKind::tf:
    case SourceKind::pose:
      if (n != 3 && n != 7)
        features.fail("a " + std::string(message_type(src.kind)) +
                      " source gives 3 features (x, y, z) or 7 (x, y, z, qw, qx, qy, qz), not " + std::to_string(n));
      break;
    case SourceKind::point:
      if (n != 3)
        features.fail("a geometry_msgs/PointStamped source gives 3 features (x, y, z), not " + std::to_string(n));
      break;
    case SourceKind::joint_state: {
      if (!s.has("joints")) s.fail("missing \"joints\": one joint name per feature");
      const JsonField joints = s["joints"];
      src.joints = joints.names();
      if (src.joints.size() != n)
        joints.fail(std::to_string(src.joints.size()) + " joints for " + std::to_string(n) +
                    " features (one joint per feature)");
      for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < i; ++k)
          if (src.joints[i] == src.joints[k])
            joints.items()[i].fail("joint " + quoted_value(src.joints[i]) + " is listed twice");
      break;
    }
    case SourceKind::boolean:
    case SourceKind::float64:
      if (n != 1)
        features.fail("a " + std::string(message_type(src.kind)) + " source gives 1 feature, not " + std::to_string(n));
      break;
  }
  return src;
}

}  // namespace

const char* message_type(SourceKind kind) {
  for (const KindRow& row : kKinds)
    if (row.kind == kind) return row.type;
  return "?";
}

std::string message_type_list() {
  std::string out;
  for (const KindRow& row : kKinds)
    if (row.kind != SourceKind::tf) out += std::string(out.empty() ? "" : ", ") + row.type;
  return out;
}

int TopicMap::source_of(int feature) const {
  for (size_t s = 0; s < sources.size(); ++s)
    for (int f : sources[s].features)
      if (f == feature) return static_cast<int>(s);
  return -1;
}

std::string feature_topic(const std::string& name) {
  std::string topic = "/" + name;
  for (char& c : topic) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '/';
    if (c == '.')
      c = '/';
    else if (!ok)
      c = '_';
  }
  return topic;
}

TopicMap parse_topic_map(const std::string& text, const std::string& path) {
  const nlohmann::json doc = parse_json_text(text, path);
  const JsonField j(doc, path);
  if (!doc.is_object()) j.fail("expected a JSON object");
  j.check_format("seqsync-topic-map");
  j.allow_only({"format", "version", "world_frame", "task", "sources", "labels"});
  TopicMap map;
  map.world_frame = j.has("world_frame") ? frame_of(j["world_frame"]) : "world";
  map.task = task_from_json(j["task"], "seqsync-demoset");
  const Task& task = map.task;
  std::unordered_map<std::string, int> index_of;
  for (size_t f = 0; f < task.features.size(); ++f) index_of.emplace(task.features[f], static_cast<int>(f));

  // Each feature in one source (commands: at most one; the executor fills them itself).
  std::vector<int> owner(task.features.size(), -1);
  const JsonField sources = j["sources"];
  for (const JsonField& s : sources.items()) {
    TopicSource src = parse_source(s, index_of);
    const std::vector<JsonField> names = s["features"].items();
    for (size_t i = 0; i < src.features.size(); ++i) {
      const int f = src.features[i];
      if (owner[f] >= 0)
        names[i].fail("feature " + quoted_value(task.features[f]) + " already has a source (sources[" +
                      std::to_string(owner[f]) + "])");
      owner[f] = static_cast<int>(map.sources.size());
    }
    map.sources.push_back(std::move(src));
  }
  std::vector<bool> command(task.features.size(), false);
  for (const FlowSpec& flow : task.flows)
    for (int c : flow.commands) command[c] = true;
  for (size_t f = 0; f < task.features.size(); ++f)
    if (owner[f] < 0 && !command[f])
      sources.fail("feature " + quoted_value(task.features[f]) +
                   " has no source (every task feature but the flows' commands needs one)");

  map.labels.assign(task.flows.size(), "");
  if (j.has("labels")) {
    const JsonField labels = j["labels"];
    for (const auto& [flow, topic] : labels.members()) {
      const int c = task.flow_index(flow);
      if (c < 0) topic.fail("unknown flow " + quoted_value(flow) + " (not in task.flows)");
      map.labels[c] = topic_of(topic);
    }
  }
  return map;
}

TopicMap read_topic_map(const std::string& path) { return parse_topic_map(read_file(path), path); }

std::string topic_map_json(const TopicMap& map) {
  nlohmann::ordered_json j;
  j["format"] = "seqsync-topic-map";
  j["version"] = 1;
  j["world_frame"] = map.world_frame;
  j["task"] = nlohmann::ordered_json::parse(task_to_json_value(map.task, false).dump());
  nlohmann::ordered_json sources = nlohmann::ordered_json::array();
  for (const TopicSource& src : map.sources) {
    nlohmann::ordered_json s;
    nlohmann::ordered_json features = nlohmann::ordered_json::array();
    for (int f : src.features) features.push_back(map.task.features[f]);
    s["features"] = features;
    if (src.kind == SourceKind::tf) {
      s["tf"] = {{"parent", src.parent}, {"child", src.child}};
    } else {
      s["topic"] = src.topic;
      s["type"] = message_type(src.kind);
    }
    if (src.kind == SourceKind::joint_state) s["joints"] = src.joints;
    sources.push_back(s);
  }
  j["sources"] = sources;
  nlohmann::ordered_json labels = nlohmann::ordered_json::object();
  for (size_t c = 0; c < map.labels.size() && c < map.task.flows.size(); ++c)
    if (!map.labels[c].empty()) labels[map.task.flows[c].name] = map.labels[c];
  if (!labels.empty()) j["labels"] = labels;
  return j.dump(2) + "\n";
}

}  // namespace seqsync
