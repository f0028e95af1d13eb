// The model file: a versioned JSON document (format: docs/formats.md). The reader checks every
// field, refuses unknown ones, and checks indices and shapes, so the executor can trust a model.
#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string_view>
#include <unordered_map>

#include "classifiers/cross_validation.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/learn/classifier_registry.hpp"
#include "seqsync/learn/hierarchy.hpp"
#include "seqsync/learn/model_json.hpp"
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sync/sync_json.hpp"

namespace seqsync {

using nlohmann::json;

namespace {

// ---- shared by the parts ----

using classifier_detail::vector_json;

json mp_or_null(const ModelFlow& flow, int mp) { return mp == kNoMp ? json(nullptr) : json(flow.nodes[mp].mp); }

// ---- one table per object: the writer writes its fields, the reader reads them ----

// A field of an object of the model file: its name, whether a file must have it, how it is written
// from the model, read into it, and what a file without it means (an optional field; the field's
// parent is given for the error). One table serves both directions, so they cannot drift apart.
template <class T>
struct Field {
  const char* name;
  bool required;
  void (*write)(const T& v, json& out);
  void (*read)(const JsonField& in, T& v);
  void (*absent)(const JsonField& parent, T& v);
};

template <class T>
json write_fields(const std::vector<Field<T>>& fields, const T& v) {
  json out = json::object();
  for (const Field<T>& field : fields) field.write(v, out);
  return out;
}

// Refuses a value that is not an object, a missing required field and an unknown one.
void check_keys(const JsonField& f, const std::vector<const char*>& required,
                const std::vector<const char*>& optional = {}) {
  if (!f.value().is_object()) f.fail("expected an object");
  for (const char* k : required)
    if (!f.has(k)) f.fail(std::string("missing \"") + k + "\"");
  auto listed = [](const std::vector<const char*>& keys, const std::string& key) {
    return std::any_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; });
  };
  for (const auto& item : f.value().items())
    if (!listed(required, item.key()) && !listed(optional, item.key())) f.fail("unknown field \"" + item.key() + "\"");
}

// Checks the keys against the table, then reads every field in table order (which decides which
// of several defects is reported first).
template <class T>
void read_fields(const JsonField& in, const std::vector<Field<T>>& fields, T& v) {
  std::vector<const char*> required, optional;
  for (const Field<T>& field : fields) (field.required ? required : optional).push_back(field.name);
  check_keys(in, required, optional);
  for (const Field<T>& field : fields) {
    if (in.has(field.name))
      field.read(in[field.name], v);
    else
      field.absent(in, v);
  }
}

using classifier_detail::read_int;
using classifier_detail::read_ints;
using classifier_detail::read_number;
using classifier_detail::read_vector;

std::string read_string(const JsonField& f) {
  if (!f.value().is_string()) f.fail("expected a string");
  return f.string();
}

bool read_boolean(const JsonField& f) {
  if (!f.value().is_boolean()) f.fail("expected true or false");
  return f.boolean();
}

std::vector<double> read_doubles(const JsonField& f) {
  const Eigen::VectorXd v = read_vector(f, -1);
  return {v.data(), v.data() + v.size()};
}

// A count in a model file (demonstrations, initial counts).
int read_count(const JsonField& f) { return read_int(f, 0, 100000000); }

// An MP of `flow` named by `f`.
int read_mp(const JsonField& f, const ModelFlow& flow) {
  const int index = flow.node_index(read_string(f));
  if (index < 0) f.fail("unknown MP");
  return index;
}

// ---- options ----

const std::vector<Field<SkillModel>>& option_fields() {
  static const std::vector<Field<SkillModel>> fields = {
      {"classifier", true, [](const SkillModel& m, json& o) { o["classifier"] = to_string(m.classifier.type); },
       [](const JsonField& f, SkillModel& m) {
         const std::string name = read_string(f);
         if (!parse_classifier_type(name, m.classifier.type))
           f.fail("unknown classifier " + quoted_value(name) + " (expected " + classifier_choices() + ")");
       },
       nullptr},
      {"joint_gate", true, [](const SkillModel& m, json& o) { o["joint_gate"] = m.joint_gate; },
       [](const JsonField& f, SkillModel& m) { m.joint_gate = read_boolean(f); }, nullptr},
      {"mean_threshold", true, [](const SkillModel& m, json& o) { o["mean_threshold"] = m.sync.mean_threshold; },
       [](const JsonField& f, SkillModel& m) { m.sync.mean_threshold = read_number(f); }, nullptr},
      {"var_threshold", true, [](const SkillModel& m, json& o) { o["var_threshold"] = m.sync.var_threshold; },
       [](const JsonField& f, SkillModel& m) { m.sync.var_threshold = read_number(f); }, nullptr},
      // Absent in model files written before partial support: the thesis's every-demonstration rule.
      {"min_support", false, [](const SkillModel& m, json& o) { o["min_support"] = m.sync.min_support; },
       [](const JsonField& f, SkillModel& m) { m.sync.min_support = read_number(f); },
       [](const JsonField&, SkillModel& m) { m.sync.min_support = 1.0; }},
      {"thresholds", false, [](const SkillModel& m, json& o) { o["thresholds"] = to_string(m.sync.method); },
       [](const JsonField& f, SkillModel& m) {
         if (!parse_threshold_method(read_string(f), m.sync.method)) f.fail("expected \"fixed\" or \"auto\"");
       },
       [](const JsonField&, SkillModel&) {}},
      {"seed", true, [](const SkillModel& m, json& o) { o["seed"] = m.seed; },
       [](const JsonField& f, SkillModel& m) {
         const json& v = f.value();
         if (!v.is_number_unsigned() && !(v.is_number_integer() && v.get<long long>() >= 0))
           f.fail("expected a non-negative integer");
         m.seed = v.get<std::uint64_t>();
       },
       nullptr},
      {"max_samples_per_class", true,
       [](const SkillModel& m, json& o) { o["max_samples_per_class"] = m.classifier.max_samples_per_class; },
       [](const JsonField& f, SkillModel& m) { m.classifier.max_samples_per_class = read_int(f, 2, 1000000000); },
       nullptr},
      {"folds", true, [](const SkillModel& m, json& o) { o["folds"] = m.classifier.folds; },
       [](const JsonField& f, SkillModel& m) { m.classifier.folds = read_int(f, 2, 1000); }, nullptr},
      {"svm_C", true, [](const SkillModel& m, json& o) { o["svm_C"] = m.classifier.svm_C; },
       [](const JsonField& f, SkillModel& m) { m.classifier.svm_C = read_doubles(f); }, nullptr},
      {"svm_gamma_scale", true,
       [](const SkillModel& m, json& o) { o["svm_gamma_scale"] = m.classifier.svm_gamma_scale; },
       [](const JsonField& f, SkillModel& m) { m.classifier.svm_gamma_scale = read_doubles(f); }, nullptr},
      {"lr_C", true, [](const SkillModel& m, json& o) { o["lr_C"] = m.classifier.lr_C; },
       [](const JsonField& f, SkillModel& m) { m.classifier.lr_C = read_doubles(f); }, nullptr},
      {"eps", true, [](const SkillModel& m, json& o) { o["eps"] = m.classifier.eps; },
       [](const JsonField& f, SkillModel& m) { m.classifier.eps = read_number(f); }, nullptr},
      {"scaling", true,
       [](const SkillModel& m, json& o) {
         o["scaling"] = !m.classifier.set_scaling ? "node" : m.classifier.metric_positions ? "metric" : "set";
       },
       [](const JsonField& f, SkillModel& m) {
         const std::string scaling = read_string(f);
         if (scaling != "set" && scaling != "node" && scaling != "metric")
           f.fail("expected \"metric\", \"set\" or \"node\"");
         m.classifier.set_scaling = scaling != "node";
         m.classifier.metric_positions = scaling == "metric";
       },
       nullptr},
      {"quiet_tolerance", true, [](const SkillModel& m, json& o) { o["quiet_tolerance"] = m.quiet_tolerance; },
       [](const JsonField& f, SkillModel& m) { m.quiet_tolerance = f.number(0.0, 10.0); }, nullptr},
      // Absent in model files written before the stalled status: never stalled.
      {"stall_after", false, [](const SkillModel& m, json& o) { o["stall_after"] = m.stall_after; },
       [](const JsonField& f, SkillModel& m) { m.stall_after = f.number(0.0, 3600.0); },
       [](const JsonField&, SkillModel& m) { m.stall_after = 0.0; }},
  };
  return fields;
}

void read_options(const JsonField& o, SkillModel& model) {
  read_fields(o, option_fields(), model);
  if (const std::string s = check(model.classifier); !s.empty()) o.fail(s);
  if (const std::string s = check(model.sync); !s.empty()) o.fail(s);
}

// ---- provenance ----

const std::vector<Field<Provenance>>& provenance_fields() {
  static const std::vector<Field<Provenance>> fields = {
      {"seqsync_version", true, [](const Provenance& p, json& o) { o["seqsync_version"] = p.seqsync_version; },
       [](const JsonField& f, Provenance& p) { p.seqsync_version = read_string(f); }, nullptr},
      {"input_hash", true, [](const Provenance& p, json& o) { o["input_hash"] = p.input_hash; },
       [](const JsonField& f, Provenance& p) {
         p.input_hash = read_string(f);
         if (p.input_hash.size() != 16 || p.input_hash.find_first_not_of("0123456789abcdef") != std::string::npos)
           f.fail("expected 16 lowercase hexadecimal digits (the set's content hash)");
       },
       nullptr},
      {"demonstrations", true, [](const Provenance& p, json& o) { o["demonstrations"] = p.demonstrations; },
       [](const JsonField& f, Provenance& p) { p.demonstrations = read_count(f); }, nullptr},
  };
  return fields;
}

// ---- classifiers ----

// The fields every trained classifier has, before its row's own.
const std::vector<const char*> kTrainedFields = {"kind", "features", "mean", "scale", "labels", "C", "cv_accuracy"};

// A classifier's fields: kind (and for constant its class), then what every trained classifier
// has, then its row's own fields (classifier_registry.hpp).
json classifier_json(const Task& task, const TransitionClassifier& c) {
  json j;
  j["kind"] = to_string(c.kind);
  if (c.kind == ClassifierKind::terminal) return j;
  json features = json::array();
  for (int f : c.features) features.push_back(task.features[f]);
  j["features"] = features;
  if (c.kind == ClassifierKind::constant) {
    j["class"] = c.constant_class;
    return j;
  }
  j["mean"] = vector_json(c.mean);
  j["scale"] = vector_json(c.scale);
  j["labels"] = c.labels;
  j["C"] = c.C;
  j["cv_accuracy"] = c.cv_accuracy;
  classifier_row(c.kind)->write(c, j);
  return j;
}

// Feature name -> index for the model parse_model_json is reading, built on first use: a classifier
// may list every feature, and looking each up in the task would make a model of F features read
// in O(F^2) per classifier.
struct FeatureLookup {
  const Task* task = nullptr;
  std::unordered_map<std::string_view, int> index;
};
thread_local FeatureLookup* current_feature_lookup = nullptr;

int feature_of_name(const Task& task, const std::string& name) {
  FeatureLookup* lookup = current_feature_lookup;
  if (lookup == nullptr) return task.feature_index(name);
  if (lookup->task != &task || lookup->index.size() > task.features.size()) {
    lookup->task = &task;
    lookup->index.clear();
    lookup->index.reserve(task.features.size());
    for (size_t i = 0; i < task.features.size(); ++i) lookup->index.emplace(task.features[i], static_cast<int>(i));
  }
  const auto it = lookup->index.find(name);
  return it == lookup->index.end() ? -1 : it->second;
}

std::vector<int> read_classifier_features(const JsonField& features, const Task& task) {
  if (!features.value().is_array()) features.fail("expected an array");
  std::vector<int> out;
  std::set<int> seen;
  for (const JsonField& item : features.items()) {
    const std::string name = read_string(item);
    const int f = feature_of_name(task, name);
    if (f < 0) features.fail("unknown feature " + quoted_value(name));
    if (!seen.insert(f).second) features.fail("feature " + quoted_value(name) + " listed twice");
    out.push_back(f);
  }
  if (out.empty()) features.fail("must not be empty");
  return out;
}

// A node's classifier: terminal, constant, or a registered kind read by its row.
TransitionClassifier read_classifier(const JsonField& j, const Task& task, int num_successors) {
  TransitionClassifier c;
  if (!j.value().is_object() || !j.has("kind")) j.fail("missing \"kind\"");
  const JsonField kind_field = j["kind"];
  const std::string kind = read_string(kind_field);
  if (kind == "terminal") {
    check_keys(j, {"kind"});
    c.kind = ClassifierKind::terminal;
    if (num_successors != 0) j.fail("a terminal classifier on a node with successors");
    return c;
  }
  if (num_successors == 0) j.fail("a node without successors must have a terminal classifier");
  if (kind == "constant") {
    check_keys(j, {"kind", "features", "class"});
    c.kind = ClassifierKind::constant;
    c.features = read_classifier_features(j["features"], task);
    c.constant_class = read_int(j["class"], 0, num_successors);
    return c;
  }
  const ClassifierRow* row = find_classifier(kind);
  if (row == nullptr) kind_field.fail("unknown classifier kind " + quoted_value(kind));
  std::vector<const char*> fields = kTrainedFields;
  fields.insert(fields.end(), row->fields.begin(), row->fields.end());
  check_keys(j, fields);
  c.kind = kind_of(row->type);
  c.features = read_classifier_features(j["features"], task);
  const long long p = static_cast<long long>(c.features.size());
  c.mean = read_vector(j["mean"], p);
  const JsonField scale = j["scale"];
  c.scale = read_vector(scale, p);
  for (Eigen::Index i = 0; i < c.scale.size(); ++i)
    if (!(c.scale[i] > 0.0)) scale.fail("scales must be positive");
  const JsonField labels = j["labels"];
  c.labels = read_ints(labels, 0, num_successors);
  if (c.labels.size() < 2) labels.fail("a trained classifier needs at least two classes");
  if (std::set<int>(c.labels.begin(), c.labels.end()).size() != c.labels.size()) labels.fail("labels must be distinct");
  c.C = j["C"].positive();
  c.cv_accuracy = j["cv_accuracy"].number(0.0, 1.0);
  row->read(j, c);
  return c;
}

// ---- flows: nodes and transitions ----

const std::vector<const char*> kNodeFields = {"mp", "goal", "goal_frame", "initial_count", "successors", "classifier"};

json node_json(const Task& task, const ModelFlow& flow, const ModelNode& node) {
  json n;
  n["mp"] = node.mp;
  n["goal"] = vector_json(node.goal);
  n["goal_frame"] = node.goal_frame;
  if (node.max_speed > 0.0) n["max_speed"] = node.max_speed;
  n["initial_count"] = node.initial_count;
  json succ = json::array();
  for (int s : node.successors) succ.push_back(flow.nodes[s].mp);
  n["successors"] = succ;
  n["classifier"] = classifier_json(task, node.classifier);
  return n;
}

// A node's fields but its name (read first, for all nodes, so successors can refer forward).
void read_node(const JsonField& n, const SkillModel& model, int flow_index, const ModelFlow& flow, ModelNode& node) {
  const Task& task = model.task;
  node.goal = read_vector(n["goal"], static_cast<long long>(task.flows[flow_index].controls.size()));
  const JsonField frame = n["goal_frame"];
  node.goal_frame = read_string(frame);
  if (!valid_goal_frame(task, node.goal_frame))
    frame.fail(quoted_value(node.goal_frame) + " is neither \"world\" nor an object of the task");
  // Absent in model files written before learned speeds (and for an MP seen at rest only): the
  // executor's default attractor speed.
  if (n.has("max_speed")) {
    node.max_speed = read_number(n["max_speed"]);
    if (!(node.max_speed > 0.0 && node.max_speed <= 100.0)) n["max_speed"].fail("expected a speed in (0, 100] m/s");
  }
  node.initial_count = read_count(n["initial_count"]);
  const JsonField successors = n["successors"];
  if (!successors.value().is_array()) successors.fail("expected an array");
  for (const JsonField& s : successors.items()) {
    const std::string name = read_string(s);
    const int idx = flow.node_index(name);
    if (idx < 0) successors.fail("unknown MP " + quoted_value(name));
    if (std::find(node.successors.begin(), node.successors.end(), idx) != node.successors.end())
      successors.fail("MP " + quoted_value(name) + " listed twice");
    node.successors.push_back(idx);
  }
  // With a higher level (hierarchical, combination) it decides: flow nodes are terminal.
  const bool higher = has_higher_level(model.approach);
  node.classifier = read_classifier(n["classifier"], task, higher ? 0 : static_cast<int>(node.successors.size()));
}

json flow_transition_json(const ModelFlow& flow, const ModelTransition& t) {
  json tj{{"from", mp_or_null(flow, t.id.from)}, {"to", flow.nodes[t.id.to].mp}};
  if (t.repeats())
    tj["max_per_demo"] = t.max_per_demo;
  else
    tj["occurrence"] = 1;
  tj["demonstrations"] = t.demonstrations;
  tj["mean_time"] = t.mean_time;
  return tj;
}

// A transition of a model file written by an older seqsync that numbered repeated transitions.
constexpr const char* kOldOccurrence = "a model of an older seqsync numbered repeated transitions; learn it again";

ModelTransition read_transition(const JsonField& t, int flow_index, const ModelFlow& flow) {
  check_keys(t, {"from", "to", "demonstrations", "mean_time"}, {"occurrence", "max_per_demo"});
  ModelTransition mt;
  mt.id.flow = flow_index;
  mt.id.from = t["from"].value().is_null() ? kNoMp : read_mp(t["from"], flow);
  mt.id.to = read_mp(t["to"], flow);
  if (t.has("max_per_demo") == t.has("occurrence"))
    t.fail("needs exactly one of 'occurrence' (1) and 'max_per_demo' (a loop)");
  if (t.has("occurrence")) {
    if (read_int(t["occurrence"], 1, 100000000) != 1) t["occurrence"].fail(kOldOccurrence);
  } else {
    mt.max_per_demo = read_int(t["max_per_demo"], 2, 100000000);
  }
  mt.demonstrations = read_count(t["demonstrations"]);
  mt.mean_time = t["mean_time"].non_negative();
  return mt;
}

json flow_json(const Task& task, const ModelFlow& flow) {
  json nodes = json::array();
  for (const ModelNode& node : flow.nodes) nodes.push_back(node_json(task, flow, node));
  json transitions = json::array();
  for (const ModelTransition& t : flow.transitions) transitions.push_back(flow_transition_json(flow, t));
  return json{{"name", flow.name},
              {"initial", flow.nodes[flow.initial_node].mp},
              {"nodes", std::move(nodes)},
              {"transitions", std::move(transitions)}};
}

ModelFlow read_flow(const JsonField& f, const SkillModel& model, int c) {
  check_keys(f, {"name", "initial", "nodes", "transitions"});
  ModelFlow flow;
  const JsonField name = f["name"];
  flow.name = read_string(name);
  const std::string& task_flow = model.task.flows[c].name;
  if (flow.name != task_flow)
    name.fail(quoted_value(flow.name) + " does not match task flow " + quoted_value(task_flow));
  const JsonField nodes = f["nodes"];
  if (!nodes.value().is_array()) nodes.fail("expected an array");
  if (nodes.size() == 0) nodes.fail("a flow needs at least one node");
  const std::vector<JsonField> items = nodes.items();
  for (const JsonField& n : items) {
    check_keys(n, kNodeFields, {"max_speed"});
    ModelNode node;
    const JsonField mp = n["mp"];
    node.mp = read_string(mp);
    if (!valid_mp_name(node.mp)) mp.fail("invalid MP name " + quoted_value(node.mp));
    if (flow.node_index(node.mp) >= 0) mp.fail("MP " + quoted_value(node.mp) + " listed twice");
    flow.nodes.push_back(std::move(node));
  }
  for (size_t i = 0; i < items.size(); ++i) read_node(items[i], model, c, flow, flow.nodes[i]);
  const JsonField initial = f["initial"];
  flow.initial_node = flow.node_index(read_string(initial));
  if (flow.initial_node < 0) initial.fail("unknown MP " + quoted_value(initial.string()));
  const JsonField transitions = f["transitions"];
  if (!transitions.value().is_array()) transitions.fail("expected an array");
  for (const JsonField& t : transitions.items()) flow.transitions.push_back(read_transition(t, c, flow));
  // Every edge of the graph is an observed transition, and every transition an edge.
  for (size_t i = 0; i < flow.nodes.size(); ++i)
    for (int to : flow.nodes[i].successors) {
      const auto observed =
          std::find_if(flow.transitions.begin(), flow.transitions.end(),
                       [&](const ModelTransition& t) { return t.id.from == static_cast<int>(i) && t.id.to == to; });
      if (observed == flow.transitions.end())
        transitions.fail("no transition " + flow.nodes[i].mp + " -> " + flow.nodes[static_cast<size_t>(to)].mp +
                         " for the edge of nodes[" + std::to_string(i) + "].successors");
    }
  for (const ModelTransition& t : flow.transitions) {
    if (t.id.from == kNoMp) continue;
    const auto& succ = flow.nodes[static_cast<size_t>(t.id.from)].successors;
    if (std::find(succ.begin(), succ.end(), t.id.to) == succ.end())
      transitions.fail("transition " + flow.nodes[static_cast<size_t>(t.id.from)].mp + " -> " +
                       flow.nodes[static_cast<size_t>(t.id.to)].mp +
                       " is no edge of the graph (the nodes' successors)");
  }
  return flow;
}

json flows_json(const SkillModel& model) {
  json flows = json::array();
  for (const ModelFlow& flow : model.flows) flows.push_back(flow_json(model.task, flow));
  return flows;
}

void read_flows(const JsonField& flows, SkillModel& model) {
  if (!flows.value().is_array()) flows.fail("expected an array");
  if (flows.size() != model.task.flows.size())
    flows.fail("expected one entry per task flow (" + std::to_string(model.task.flows.size()) + ")");
  const std::vector<JsonField> items = flows.items();
  for (size_t c = 0; c < items.size(); ++c) model.flows.push_back(read_flow(items[c], model, static_cast<int>(c)));
}

// ---- synchronisation groups ----

json sync_groups_json(const SkillModel& model) {
  json groups = json::array();
  for (const auto& g : model.sync_groups) {
    json members = json::array();
    for (const auto& id : g) members.push_back(model_transition_json(model, id));
    groups.push_back(members);
  }
  return groups;
}

// A transition of the model's flows, written by model_transition_json.
TransitionId read_model_transition(const JsonField& m, const SkillModel& model) {
  check_keys(m, {"flow", "from", "to"}, {"occurrence", "repeats"});
  TransitionId id;
  const JsonField flow_name = m["flow"];
  id.flow = model.task.flow_index(read_string(flow_name));
  if (id.flow < 0) flow_name.fail("unknown flow");
  const ModelFlow& flow = model.flows[id.flow];
  id.from = m["from"].value().is_null() ? kNoMp : read_mp(m["from"], flow);
  id.to = read_mp(m["to"], flow);
  if (m.has("repeats") == m.has("occurrence"))
    m.fail("needs exactly one of 'occurrence' (1) and 'repeats' (true, a loop)");
  if (m.has("occurrence") && read_int(m["occurrence"], 1, 100000000) != 1) m["occurrence"].fail(kOldOccurrence);
  if (m.has("repeats") && !read_boolean(m["repeats"]))
    m["repeats"].fail("must be true (write \"occurrence\": 1 for a transition that does not repeat)");
  if (id.from != kNoMp) {
    const auto& succ = flow.nodes[id.from].successors;
    if (std::find(succ.begin(), succ.end(), id.to) == succ.end())
      m.fail("no edge " + flow.nodes[id.from].mp + " -> " + flow.nodes[id.to].mp + " in flow " + flow.name);
  }
  return id;
}

void read_sync_groups(const JsonField& groups, SkillModel& model) {
  if (!groups.value().is_array()) groups.fail("expected an array");
  std::set<TransitionId> used;
  for (const JsonField& members : groups.items()) {
    if (!members.value().is_array()) members.fail("expected an array");
    if (members.size() < 2) members.fail("a sync group needs at least two transitions");
    std::vector<TransitionId> group;
    std::map<int, TransitionId> flows_seen;  // flow -> a member of it
    for (const JsonField& m : members.items()) {
      const TransitionId id = read_model_transition(m, model);
      // Two members of one flow must be alternative entries into one MP.
      if (const auto [seen, added] = flows_seen.emplace(id.flow, id); !added) {
        if (seen->second.to != id.to || seen->second.is_start() || id.is_start())
          members.fail("two transitions of flow " + model.flows[id.flow].name + " that do not enter the same MP");
      }
      if (!used.insert(id).second) m.fail("transition is in two sync groups");
      group.push_back(id);
    }
    model.sync_groups.push_back(std::move(group));
  }
}

// ---- order constraints ----

const std::vector<Field<OrderConstraint>>& order_constraint_numbers() {
  static const std::vector<Field<OrderConstraint>> fields = {
      {"min_lag", true, [](const OrderConstraint& c, json& o) { o["min_lag"] = c.min_lag; },
       [](const JsonField& f, OrderConstraint& c) {
         c.min_lag = read_number(f);
         if (!(c.min_lag >= 0.0) || c.min_lag > 1e6) f.fail("expected a lag in [0, 1e6] s");
       },
       nullptr},
      {"support", true, [](const OrderConstraint& c, json& o) { o["support"] = c.support; },
       [](const JsonField& f, OrderConstraint& c) {
         c.support = read_number(f);
         if (!(c.support > 0.0 && c.support <= 1.0)) f.fail("expected a fraction in (0, 1]");
       },
       nullptr},
      {"demonstrations", true, [](const OrderConstraint& c, json& o) { o["demonstrations"] = c.demonstrations; },
       [](const JsonField& f, OrderConstraint& c) { c.demonstrations = read_count(f); }, nullptr},
  };
  return fields;
}

json order_constraints_json(const SkillModel& model) {
  json out = json::array();
  for (const OrderConstraint& c : model.order_constraints) {
    json o = json{{"before", model_transition_json(model, c.before)}, {"after", model_transition_json(model, c.after)}};
    o.update(write_fields(order_constraint_numbers(), c));
    out.push_back(std::move(o));
  }
  return out;
}

void read_order_constraints(const JsonField& list, SkillModel& model) {
  if (!list.value().is_array()) list.fail("expected an array");
  for (const JsonField& item : list.items()) {
    check_keys(item, {"before", "after", "min_lag", "support", "demonstrations"});
    OrderConstraint c;
    c.before = read_model_transition(item["before"], model);
    c.after = read_model_transition(item["after"], model);
    if (c.before.is_start() || c.after.is_start()) item.fail("a flow's start cannot be ordered");
    if (c.before.flow == c.after.flow) item.fail("'before' and 'after' must be transitions of different flows");
    for (const Field<OrderConstraint>& field : order_constraint_numbers()) field.read(item[field.name], c);
    model.order_constraints.push_back(c);
  }
}

// ---- the higher levels: "hierarchy" (approaches hierarchical and combination) ----

// Successors of a higher-level node: distinct indices of the `count` nodes, not the node itself.
std::vector<int> read_higher_successors(const JsonField& successors, int count, int self) {
  std::vector<int> out = read_ints(successors, 0, count - 1);
  if (std::set<int>(out.begin(), out.end()).size() != out.size()) successors.fail("successors must be distinct");
  if (std::find(out.begin(), out.end(), self) != out.end()) successors.fail("a node cannot succeed itself");
  return out;
}

// The nodes array of the hierarchy object: a non-empty array, each item read by `read_node`.
template <class Node, class ReadNode>
void read_higher_nodes(const JsonField& nodes, std::vector<Node>& out, ReadNode read_node) {
  if (!nodes.value().is_array()) nodes.fail("expected an array");
  if (nodes.size() == 0) nodes.fail("needs at least one node");
  const int count = static_cast<int>(nodes.size());
  int index = 0;
  for (const JsonField& n : nodes.items()) out.push_back(read_node(n, count, index++));
}

// -- combinations --

json combination_hierarchy_json(const SkillModel& model) {
  json nodes = json::array();
  for (const CombinationNode& h : model.combinations) {
    json mps = json::object();
    for (size_t c = 0; c < model.flows.size(); ++c) mps[model.flows[c].name] = model.flows[c].nodes[h.mps[c]].mp;
    nodes.push_back(json{{"mps", mps},
                         {"initial_count", h.initial_count},
                         {"successors", h.successors},
                         {"classifier", classifier_json(model.task, h.classifier)}});
  }
  return json{{"initial", model.combination_initial}, {"nodes", nodes}};
}

CombinationNode read_combination_node(const JsonField& n, const SkillModel& model, int count, int self) {
  check_keys(n, {"mps", "initial_count", "successors", "classifier"});
  CombinationNode node;
  const JsonField mps = n["mps"];
  if (!mps.value().is_object()) mps.fail("expected an object {FLOW: MP}");
  for (const ModelFlow& flow : model.flows) {
    if (!mps.has(flow.name.c_str())) mps.fail("missing flow " + quoted_value(flow.name));
    node.mps.push_back(read_mp(mps[flow.name.c_str()], flow));
  }
  if (mps.value().size() != model.flows.size()) mps.fail("unknown flow");
  node.initial_count = read_count(n["initial_count"]);
  node.successors = read_higher_successors(n["successors"], count, self);
  node.classifier = read_classifier(n["classifier"], model.task, static_cast<int>(node.successors.size()));
  return node;
}

// -- phases --

json phase_hierarchy_json(const SkillModel& model) {
  const std::vector<int> contacts = contact_features(model.task);
  json phases = json::array();
  for (const PhaseNode& p : model.phases) {
    json values = json::object();
    for (size_t k = 0; k < contacts.size(); ++k) values[model.task.features[contacts[k]]] = p.contacts[k];
    json flows = json::array();
    for (size_t c = 0; c < model.flows.size(); ++c) {
      const ModelFlow& flow = model.flows[c];
      json mps = json::array();
      for (const PhaseMp& m : p.flows[c].mps) {
        json succ = json::array();
        for (int s : m.successors) succ.push_back(flow.nodes[s].mp);
        mps.push_back(json{{"mp", flow.nodes[m.mp].mp},
                           {"successors", succ},
                           {"classifier", classifier_json(model.task, m.classifier)}});
      }
      flows.push_back(json{{"name", flow.name}, {"entry", flow.nodes[p.flows[c].entry].mp}, {"mps", mps}});
    }
    phases.push_back(json{{"contacts", values},
                          {"visit", p.visit},
                          {"initial_count", p.initial_count},
                          {"successors", p.successors},
                          {"classifier", classifier_json(model.task, p.classifier)},
                          {"flows", flows}});
  }
  return json{{"initial", model.phase_initial}, {"phases", phases}};
}

// A flow's sequence graph within a phase: its name (the task flow's), entry MP and MPs.
PhaseFlow read_phase_flow(const JsonField& f, const SkillModel& model, int c) {
  check_keys(f, {"name", "entry", "mps"});
  const ModelFlow& flow = model.flows[c];
  const JsonField name = f["name"];
  if (read_string(name) != flow.name)
    name.fail(quoted_value(name.string()) + " does not match task flow " + quoted_value(flow.name));
  PhaseFlow out;
  const JsonField mps = f["mps"];
  if (!mps.value().is_array()) mps.fail("expected an array");
  if (mps.size() == 0) mps.fail("a flow runs at least one MP in a phase");
  const std::vector<JsonField> items = mps.items();
  for (const JsonField& m : items) {  // names first, so successors can refer forward
    check_keys(m, {"mp", "successors", "classifier"});
    PhaseMp mp;
    mp.mp = read_mp(m["mp"], flow);
    if (out.find(mp.mp) != nullptr) m["mp"].fail("MP '" + flow.nodes[mp.mp].mp + "' listed twice");
    if (!out.mps.empty() && mp.mp < out.mps.back().mp) m["mp"].fail("MPs must be in the flow's node order");
    out.mps.push_back(mp);
  }
  for (size_t i = 0; i < items.size(); ++i) {
    PhaseMp& mp = out.mps[i];
    const JsonField successors = items[i]["successors"];
    if (!successors.value().is_array()) successors.fail("expected an array");
    for (const JsonField& s : successors.items()) {
      const int to = read_mp(s, flow);
      if (out.find(to) == nullptr) successors.fail("MP '" + flow.nodes[to].mp + "' is not one of the phase's");
      if (to == mp.mp) successors.fail("an MP cannot succeed itself");
      if (std::find(mp.successors.begin(), mp.successors.end(), to) != mp.successors.end())
        successors.fail("MP '" + flow.nodes[to].mp + "' listed twice");
      mp.successors.push_back(to);
    }
    mp.classifier = read_classifier(items[i]["classifier"], model.task, static_cast<int>(mp.successors.size()));
  }
  const JsonField entry = f["entry"];
  out.entry = read_mp(entry, flow);
  if (out.find(out.entry) == nullptr) entry.fail("the entry MP is not one of the phase's");
  return out;
}

PhaseNode read_phase(const JsonField& n, const SkillModel& model, int count, int self) {
  check_keys(n, {"contacts", "visit", "initial_count", "successors", "classifier", "flows"});
  PhaseNode phase;
  const JsonField values = n["contacts"];
  if (!values.value().is_object()) values.fail("expected an object {FEATURE: 0 or 1}");
  const std::vector<int> contacts = contact_features(model.task);
  for (int f : contacts) {
    const std::string& feature = model.task.features[f];
    if (!values.has(feature.c_str())) values.fail("missing contact feature " + quoted_value(feature));
    phase.contacts.push_back(read_int(values[feature.c_str()], 0, 1));
  }
  if (values.value().size() != contacts.size()) values.fail("a feature that is not a contact feature of the task");
  phase.visit = read_count(n["visit"]);
  phase.initial_count = read_count(n["initial_count"]);
  phase.successors = read_higher_successors(n["successors"], count, self);
  phase.classifier = read_classifier(n["classifier"], model.task, static_cast<int>(phase.successors.size()));
  const JsonField flows = n["flows"];
  if (!flows.value().is_array()) flows.fail("expected an array");
  if (flows.size() != model.flows.size())
    flows.fail("expected one entry per task flow (" + std::to_string(model.flows.size()) + ")");
  const std::vector<JsonField> items = flows.items();
  for (size_t c = 0; c < items.size(); ++c)
    phase.flows.push_back(read_phase_flow(items[c], model, static_cast<int>(c)));
  return phase;
}

json hierarchy_json(const SkillModel& model) {
  return model.approach == Approach::hierarchical ? phase_hierarchy_json(model) : combination_hierarchy_json(model);
}

void read_hierarchy(const JsonField& h, SkillModel& model) {
  if (!has_higher_level(model.approach)) h.fail("only a model of approach hierarchical or combination has a hierarchy");
  if (!h.value().is_object()) h.fail("expected an object");
  // A model file of a seqsync before phases: its "hierarchical" approach was the combination
  // graph ("nodes" with "mps"), which is what approach combination runs today.
  if (model.approach == Approach::hierarchical && h.has("nodes") && !h.has("phases"))
    model.approach = Approach::combination;
  if (model.approach == Approach::combination) {
    check_keys(h, {"initial", "nodes"});
    read_higher_nodes(h["nodes"], model.combinations, [&](const JsonField& n, int count, int self) {
      return read_combination_node(n, model, count, self);
    });
    model.combination_initial = read_int(h["initial"], 0, static_cast<int>(model.combinations.size()) - 1);
    return;
  }
  check_keys(h, {"initial", "phases"});
  read_higher_nodes(h["phases"], model.phases,
                    [&](const JsonField& n, int count, int self) { return read_phase(n, model, count, self); });
  std::set<std::pair<std::vector<int>, int>> seen;
  for (size_t p = 0; p < model.phases.size(); ++p)
    if (!seen.insert({model.phases[p].contacts, model.phases[p].visit}).second)
      h["phases"].items()[p].fail("another phase has the same contacts and visit");
  model.phase_initial = read_int(h["initial"], 0, static_cast<int>(model.phases.size()) - 1);
}

// ---- training range ----

void read_training_range(const JsonField& r, SkillModel& model) {
  if (!r.value().is_object()) r.fail("expected an object with \"min\" and \"max\"");
  check_keys(r, {"min", "max"});
  const size_t d = model.task.features.size();
  model.feature_min = read_doubles(r["min"]);
  model.feature_max = read_doubles(r["max"]);
  if (model.feature_min.size() != d) r["min"].fail("expected one value per feature (" + std::to_string(d) + ")");
  if (model.feature_max.size() != d) r["max"].fail("expected one value per feature (" + std::to_string(d) + ")");
  for (size_t i = 0; i < d; ++i)
    if (!(model.feature_min[i] <= model.feature_max[i]))
      r["min"].items()[i].fail("is above max of feature " + quoted_value(model.task.features[i]));
}

// ---- the document ----

// The model file's parts, in reading order: a part is read after those it refers to (flows name
// the task's features, sync groups the flows' MPs, the hierarchy needs the approach).
const std::vector<Field<SkillModel>>& model_fields() {
  static const std::vector<Field<SkillModel>> fields = {
      // format and version: checked before the table is read (JsonField::check_format).
      {"format", true, [](const SkillModel&, json& o) { o["format"] = "seqsync-model"; },
       [](const JsonField&, SkillModel&) {}, nullptr},
      {"version", true, [](const SkillModel&, json& o) { o["version"] = 1; }, [](const JsonField&, SkillModel&) {},
       nullptr},
      {"task", true, [](const SkillModel& m, json& o) { o["task"] = task_to_json_value(m.task, false); },
       [](const JsonField& f, SkillModel& m) {
         m.task = task_from_json(f, "seqsync-demoset");
         check_keys(f, {"name", "rate_hz", "features", "flows"});
         for (const JsonField& flow : f["flows"].items())
           check_keys(flow, {"name", "controls"}, {"contacts", "commands"});
       },
       nullptr},
      {"approach", true, [](const SkillModel& m, json& o) { o["approach"] = to_string(m.approach); },
       [](const JsonField& f, SkillModel& m) {
         const std::string name = read_string(f);
         if (!parse_approach(name, m.approach)) f.fail("unknown approach " + quoted_value(name));
       },
       nullptr},
      {"options", true, [](const SkillModel& m, json& o) { o["options"] = write_fields(option_fields(), m); },
       read_options, nullptr},
      {"provenance", true,
       [](const SkillModel& m, json& o) { o["provenance"] = write_fields(provenance_fields(), m.provenance); },
       [](const JsonField& f, SkillModel& m) { read_fields(f, provenance_fields(), m.provenance); }, nullptr},
      {"flows", true, [](const SkillModel& m, json& o) { o["flows"] = flows_json(m); }, read_flows, nullptr},
      {"sync_groups", true, [](const SkillModel& m, json& o) { o["sync_groups"] = sync_groups_json(m); },
       read_sync_groups, nullptr},
      // Absent in model files written before order constraints: none.
      {"order_constraints", false,
       [](const SkillModel& m, json& o) { o["order_constraints"] = order_constraints_json(m); }, read_order_constraints,
       [](const JsonField&, SkillModel&) {}},
      // Absent in model files written before seqsync 0.2: no ranges, no out-of-range warnings.
      {"training_range", false,
       [](const SkillModel& m, json& o) {
         if (!m.feature_min.empty())
           o["training_range"] = {{"min", vector_json(Eigen::Map<const Eigen::VectorXd>(
                                              m.feature_min.data(), static_cast<Eigen::Index>(m.feature_min.size())))},
                                  {"max", vector_json(Eigen::Map<const Eigen::VectorXd>(
                                              m.feature_max.data(), static_cast<Eigen::Index>(m.feature_max.size())))}};
       },
       read_training_range, [](const JsonField&, SkillModel&) {}},
      {"hierarchy", false,
       [](const SkillModel& m, json& o) {
         if (has_higher_level(m.approach)) o["hierarchy"] = hierarchy_json(m);
       },
       read_hierarchy,
       [](const JsonField& doc, SkillModel& m) {
         if (has_higher_level(m.approach))
           doc.fail(std::string("missing \"hierarchy\" (approach ") + to_string(m.approach) + ")");
       }},
  };
  return fields;
}

}  // namespace

json model_transition_json(const SkillModel& model, const TransitionId& id) {
  const ModelFlow& flow = model.flows[id.flow];
  return transition_json(flow.name, id.is_start() ? std::nullopt : std::optional<std::string>(flow.nodes[id.from].mp),
                         flow.nodes[id.to].mp, model.repeats(id));
}

std::string model_to_json(const SkillModel& model) { return write_fields(model_fields(), model).dump(1) + "\n"; }

SkillModel parse_model_json(const std::string& text, const std::string& file) {
  const json j = parse_json_text(text, file);
  const JsonField doc(j, file);
  if (!j.is_object()) doc.fail("expected a JSON object");
  doc.check_format("seqsync-model");
  SkillModel model;
  FeatureLookup lookup;
  current_feature_lookup = &lookup;
  struct Reset {
    ~Reset() { current_feature_lookup = nullptr; }
  } reset;
  read_fields(doc, model_fields(), model);
  return model;
}

SkillModel load_model(const std::filesystem::path& path) { return parse_model_json(read_file(path), path.string()); }

}  // namespace seqsync
