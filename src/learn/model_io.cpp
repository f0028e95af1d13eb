// The model file: a versioned JSON document (format: docs/formats.md). The reader checks every
// field, refuses unknown ones, and checks indices and shapes, so the executor can trust a model.
#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "classifiers/cross_validation.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/json_field.hpp"
#include "seqsync/data/json_util.hpp"
#include "seqsync/learn/classifier_registry.hpp"
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sync/sync_json.hpp"

namespace seqsync {

using nlohmann::json;

namespace {

// ---------------------------------------------------------------- writing

using classifier_detail::matrix_json;
using classifier_detail::vector_json;

json mp_or_null(const ModelFlow& flow, int mp) { return mp == kNoMp ? json(nullptr) : json(flow.nodes[mp].mp); }

json model_transition_json(const SkillModel& model, const TransitionId& id) {
  const ModelFlow& flow = model.flows[id.flow];
  return transition_json(flow.name, id.is_start() ? std::nullopt : std::optional<std::string>(flow.nodes[id.from].mp),
                         flow.nodes[id.to].mp, model.repeats(id));
}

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

// ---- the options: one table for the writer and the reader ----

// A field of "options": its name, whether a model file must have it, how it is written from the
// model, read into it, and (optional fields) what a file without it means.
struct OptionField {
  const char* name;
  bool required;
  void (*write)(const SkillModel& m, json& out);
  void (*read)(const JsonField& in, SkillModel& m);
  void (*absent)(SkillModel& m);
};

using classifier_detail::read_int;
using classifier_detail::read_number;

std::string read_string(const JsonField& f) {
  if (!f.value().is_string()) f.fail("expected a string");
  return f.string();
}

std::vector<double> read_doubles(const JsonField& f) {
  const Eigen::VectorXd v = classifier_detail::read_vector(f, -1);
  return {v.data(), v.data() + v.size()};
}

// In reading order (which decides which of several defects is reported first).
const std::vector<OptionField>& option_fields() {
  static const std::vector<OptionField> fields = {
      {"classifier", true, [](const SkillModel& m, json& o) { o["classifier"] = to_string(m.classifier.type); },
       [](const JsonField& f, SkillModel& m) {
         const std::string name = read_string(f);
         if (!parse_classifier_type(name, m.classifier.type))
           f.fail("unknown classifier '" + name + "' (expected " + classifier_choices() + ")");
       },
       nullptr},
      {"joint_gate", true, [](const SkillModel& m, json& o) { o["joint_gate"] = m.joint_gate; },
       [](const JsonField& f, SkillModel& m) {
         if (!f.value().is_boolean()) f.fail("expected true or false");
         m.joint_gate = f.boolean();
       },
       nullptr},
      {"mean_threshold", true, [](const SkillModel& m, json& o) { o["mean_threshold"] = m.sync.mean_threshold; },
       [](const JsonField& f, SkillModel& m) { m.sync.mean_threshold = read_number(f); }, nullptr},
      {"var_threshold", true, [](const SkillModel& m, json& o) { o["var_threshold"] = m.sync.var_threshold; },
       [](const JsonField& f, SkillModel& m) { m.sync.var_threshold = read_number(f); }, nullptr},
      // Absent in model files written before partial support: the thesis's every-demonstration rule.
      {"min_support", false, [](const SkillModel& m, json& o) { o["min_support"] = m.sync.min_support; },
       [](const JsonField& f, SkillModel& m) { m.sync.min_support = read_number(f); },
       [](SkillModel& m) { m.sync.min_support = 1.0; }},
      {"thresholds", false, [](const SkillModel& m, json& o) { o["thresholds"] = to_string(m.sync.method); },
       [](const JsonField& f, SkillModel& m) {
         if (!parse_threshold_method(read_string(f), m.sync.method)) f.fail("expected \"fixed\" or \"auto\"");
       },
       [](SkillModel&) {}},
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
      {"scaling", true, [](const SkillModel& m, json& o) { o["scaling"] = m.classifier.set_scaling ? "set" : "node"; },
       [](const JsonField& f, SkillModel& m) {
         const std::string scaling = read_string(f);
         if (scaling != "set" && scaling != "node") f.fail("expected \"set\" or \"node\"");
         m.classifier.set_scaling = scaling == "set";
       },
       nullptr},
      {"quiet_tolerance", true, [](const SkillModel& m, json& o) { o["quiet_tolerance"] = m.quiet_tolerance; },
       [](const JsonField& f, SkillModel& m) { m.quiet_tolerance = read_number(f); }, nullptr},
  };
  return fields;
}

json options_json(const SkillModel& model) {
  json o = json::object();
  for (const OptionField& field : option_fields()) field.write(model, o);
  return o;
}

// Refuses a non-object, a missing required field and an unknown one, then reads every field.
void read_options(const JsonField& o, SkillModel& model) {
  if (!o.value().is_object()) o.fail("expected an object");
  const auto& fields = option_fields();
  for (const OptionField& field : fields)
    if (field.required && !o.has(field.name)) o.fail(std::string("missing \"") + field.name + "\"");
  for (const auto& item : o.value().items()) {
    const bool known =
        std::any_of(fields.begin(), fields.end(), [&](const OptionField& f) { return item.key() == f.name; });
    if (!known) o.fail("unknown field \"" + item.key() + "\"");
  }
  for (const OptionField& field : fields) {
    if (o.has(field.name))
      field.read(o[field.name], model);
    else
      field.absent(model);
  }
}

}  // namespace

std::string model_to_json(const SkillModel& model) {
  json j;
  j["format"] = "seqsync-model";
  j["version"] = 1;
  j["task"] = task_to_json_value(model.task, false);
  j["approach"] = to_string(model.approach);
  j["options"] = options_json(model);
  j["provenance"] = json{{"seqsync_version", model.provenance.seqsync_version},
                         {"input_hash", model.provenance.input_hash},
                         {"demonstrations", model.provenance.demonstrations}};
  json flows = json::array();
  for (const ModelFlow& flow : model.flows) {
    json f;
    f["name"] = flow.name;
    f["initial"] = flow.nodes[flow.initial_node].mp;
    json nodes = json::array();
    for (const ModelNode& node : flow.nodes) {
      json n;
      n["mp"] = node.mp;
      n["goal"] = vector_json(node.goal);
      n["goal_frame"] = node.goal_frame;
      n["initial_count"] = node.initial_count;
      json succ = json::array();
      for (int s : node.successors) succ.push_back(flow.nodes[s].mp);
      n["successors"] = succ;
      n["classifier"] = classifier_json(model.task, node.classifier);
      nodes.push_back(n);
    }
    f["nodes"] = nodes;
    json transitions = json::array();
    for (const ModelTransition& t : flow.transitions) {
      json tj{{"from", mp_or_null(flow, t.id.from)}, {"to", flow.nodes[t.id.to].mp}};
      if (t.repeats())
        tj["max_per_demo"] = t.max_per_demo;
      else
        tj["occurrence"] = 1;
      tj["demonstrations"] = t.demonstrations;
      tj["mean_time"] = t.mean_time;
      transitions.push_back(std::move(tj));
    }
    f["transitions"] = transitions;
    flows.push_back(f);
  }
  j["flows"] = flows;
  json groups = json::array();
  for (const auto& g : model.sync_groups) {
    json members = json::array();
    for (const auto& id : g) members.push_back(model_transition_json(model, id));
    groups.push_back(members);
  }
  j["sync_groups"] = groups;
  if (model.approach == Approach::hierarchical) {
    json nodes = json::array();
    for (const HierarchyNode& h : model.hierarchy) {
      json mps = json::object();
      for (size_t c = 0; c < model.flows.size(); ++c) mps[model.flows[c].name] = model.flows[c].nodes[h.mps[c]].mp;
      nodes.push_back(json{{"mps", mps},
                           {"initial_count", h.initial_count},
                           {"successors", h.successors},
                           {"classifier", classifier_json(model.task, h.classifier)}});
    }
    j["hierarchy"] = json{{"initial", model.hierarchy_initial}, {"nodes", nodes}};
  }
  return j.dump(1) + "\n";
}

// ---------------------------------------------------------------- reading

namespace {

// Reading context: the file and the JSON path of the value, for error messages.
struct Reader {
  const std::string& file;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw InputError(file, 0, where + ": " + what);
  }

  void keys(const json& j, const std::string& where, std::initializer_list<const char*> required,
            std::initializer_list<const char*> optional = {}) const {
    if (!j.is_object()) fail(where, "expected an object");
    for (const char* k : required)
      if (!j.contains(k)) fail(where, std::string("missing \"") + k + "\"");
    for (const auto& item : j.items()) {
      const bool known =
          std::any_of(required.begin(), required.end(), [&](const char* k) { return item.key() == k; }) ||
          std::any_of(optional.begin(), optional.end(), [&](const char* k) { return item.key() == k; });
      if (!known) fail(where, "unknown field \"" + item.key() + "\"");
    }
  }

  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "expected a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "expected a finite number");
    return v;
  }

  long long integer(const json& j, const std::string& where, long long lo, long long hi) const {
    if (!j.is_number_integer() && !j.is_number_unsigned()) fail(where, "expected an integer");
    if (j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi))
      fail(where, "out of range");
    const long long v = j.get<long long>();
    if (v < lo || v > hi) fail(where, "out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }

  std::string string(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "expected a string");
    return j.get<std::string>();
  }

  bool boolean(const json& j, const std::string& where) const {
    if (!j.is_boolean()) fail(where, "expected true or false");
    return j.get<bool>();
  }

  const json& array(const json& j, const std::string& where) const {
    if (!j.is_array()) fail(where, "expected an array");
    return j;
  }

  Eigen::VectorXd vector(const json& j, const std::string& where, long long size = -1) const {
    array(j, where);
    if (size >= 0 && static_cast<long long>(j.size()) != size)
      fail(where, "expected " + std::to_string(size) + " values, found " + std::to_string(j.size()));
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (size_t i = 0; i < j.size(); ++i)
      v[static_cast<Eigen::Index>(i)] = number(j[i], where + "[" + std::to_string(i) + "]");
    return v;
  }

  std::vector<double> doubles(const json& j, const std::string& where) const {
    const Eigen::VectorXd v = vector(j, where);
    return {v.data(), v.data() + v.size()};
  }

  Eigen::MatrixXd matrix(const json& j, const std::string& where, long long rows, long long cols) const {
    array(j, where);
    if (static_cast<long long>(j.size()) != rows)
      fail(where, "expected " + std::to_string(rows) + " rows, found " + std::to_string(j.size()));
    Eigen::MatrixXd m(rows, cols);
    for (long long r = 0; r < rows; ++r)
      m.row(r) = vector(j[r], where + "[" + std::to_string(r) + "]", cols).transpose();
    return m;
  }

  std::vector<int> ints(const json& j, const std::string& where, long long lo, long long hi) const {
    array(j, where);
    std::vector<int> v;
    for (size_t i = 0; i < j.size(); ++i)
      v.push_back(static_cast<int>(integer(j[i], where + "[" + std::to_string(i) + "]", lo, hi)));
    return v;
  }
};

// Refuses a value that is not an object, a missing required field and an unknown one.
void check_keys(const JsonField& f, const std::vector<const char*>& required) {
  if (!f.value().is_object()) f.fail("expected an object");
  for (const char* k : required)
    if (!f.has(k)) f.fail(std::string("missing \"") + k + "\"");
  for (const auto& item : f.value().items()) {
    const bool known = std::any_of(required.begin(), required.end(), [&](const char* k) { return item.key() == k; });
    if (!known) f.fail("unknown field \"" + item.key() + "\"");
  }
}

// The fields every trained classifier has, before its row's own.
const std::vector<const char*> kTrainedFields = {"kind", "features", "mean", "scale", "labels", "C", "cv_accuracy"};

// A node's classifier: terminal, constant, or a registered kind read by its row.
TransitionClassifier read_classifier(const JsonField& j, const Task& task, int num_successors) {
  TransitionClassifier c;
  if (!j.value().is_object() || !j.has("kind")) j.fail("missing \"kind\"");
  const JsonField kind_field = j["kind"];
  if (!kind_field.value().is_string()) kind_field.fail("expected a string");
  const std::string kind = kind_field.string();
  auto read_features = [&]() {
    const JsonField features = j["features"];
    if (!features.value().is_array()) features.fail("expected an array");
    std::set<int> seen;
    for (const JsonField& item : features.items()) {
      if (!item.value().is_string()) item.fail("expected a string");
      const std::string name = item.string();
      const int f = task.feature_index(name);
      if (f < 0) features.fail("unknown feature '" + name + "'");
      if (!seen.insert(f).second) features.fail("feature '" + name + "' listed twice");
      c.features.push_back(f);
    }
    if (c.features.empty()) features.fail("must not be empty");
  };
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
    read_features();
    c.constant_class = classifier_detail::read_int(j["class"], 0, num_successors);
    return c;
  }
  const ClassifierRow* row = find_classifier(kind);
  if (row == nullptr) kind_field.fail("unknown classifier kind '" + kind + "'");
  std::vector<const char*> fields = kTrainedFields;
  fields.insert(fields.end(), row->fields.begin(), row->fields.end());
  check_keys(j, fields);
  c.kind = kind_of(row->type);
  read_features();
  const long long p = static_cast<long long>(c.features.size());
  c.mean = classifier_detail::read_vector(j["mean"], p);
  const JsonField scale = j["scale"];
  c.scale = classifier_detail::read_vector(scale, p);
  for (Eigen::Index i = 0; i < c.scale.size(); ++i)
    if (!(c.scale[i] > 0.0)) scale.fail("scales must be positive");
  const JsonField labels = j["labels"];
  c.labels = classifier_detail::read_ints(labels, 0, num_successors);
  if (c.labels.size() < 2) labels.fail("a trained classifier needs at least two classes");
  if (std::set<int>(c.labels.begin(), c.labels.end()).size() != c.labels.size()) labels.fail("labels must be distinct");
  c.C = classifier_detail::read_number(j["C"]);
  c.cv_accuracy = classifier_detail::read_number(j["cv_accuracy"]);
  row->read(j, c);
  return c;
}

}  // namespace

SkillModel parse_model_json(const std::string& text, const std::string& file) {
  const json j = parse_json_text(text, file);
  const Reader rd{file};
  if (!j.is_object()) rd.fail("model", "expected a JSON object");
  check_format_and_version(j, file, "seqsync-model", /*required=*/true);
  rd.keys(j, "model", {"format", "version", "task", "approach", "options", "provenance", "flows", "sync_groups"},
          {"hierarchy"});

  SkillModel model;
  model.task = task_from_json(j["task"], file, "seqsync-demoset");
  rd.keys(j["task"], "task", {"name", "rate_hz", "features", "flows"});
  for (size_t i = 0; i < j["task"]["flows"].size(); ++i)
    rd.keys(j["task"]["flows"][i], "task.flows[" + std::to_string(i) + "]", {"name", "controls"}, {"contacts"});
  if (!parse_approach(rd.string(j["approach"], "approach"), model.approach))
    rd.fail("approach", "unknown approach '" + j["approach"].get<std::string>() + "'");

  read_options(JsonField(j["options"], file, "options"), model);
  if (const std::string s = check(model.classifier); !s.empty()) rd.fail("options", s);
  if (const std::string s = check(model.sync); !s.empty()) rd.fail("options", s);

  const json& pv = j["provenance"];
  rd.keys(pv, "provenance", {"seqsync_version", "input_hash", "demonstrations"});
  model.provenance.seqsync_version = rd.string(pv["seqsync_version"], "provenance.seqsync_version");
  model.provenance.input_hash = rd.string(pv["input_hash"], "provenance.input_hash");
  model.provenance.demonstrations =
      static_cast<int>(rd.integer(pv["demonstrations"], "provenance.demonstrations", 0, 100000000));

  const json& flows = rd.array(j["flows"], "flows");
  if (flows.size() != model.task.flows.size())
    rd.fail("flows", "expected one entry per task flow (" + std::to_string(model.task.flows.size()) + ")");
  for (size_t c = 0; c < flows.size(); ++c) {
    const std::string where = "flows[" + std::to_string(c) + "]";
    const json& f = flows[c];
    rd.keys(f, where, {"name", "initial", "nodes", "transitions"});
    ModelFlow flow;
    flow.name = rd.string(f["name"], where + ".name");
    if (flow.name != model.task.flows[c].name)
      rd.fail(where + ".name", "'" + flow.name + "' does not match task flow '" + model.task.flows[c].name + "'");
    const json& nodes = rd.array(f["nodes"], where + ".nodes");
    if (nodes.empty()) rd.fail(where + ".nodes", "a flow needs at least one node");
    // First pass: names, so successors can refer forward.
    for (size_t i = 0; i < nodes.size(); ++i) {
      const std::string nw = where + ".nodes[" + std::to_string(i) + "]";
      rd.keys(nodes[i], nw, {"mp", "goal", "goal_frame", "initial_count", "successors", "classifier"});
      ModelNode node;
      node.mp = rd.string(nodes[i]["mp"], nw + ".mp");
      if (!valid_mp_name(node.mp)) rd.fail(nw + ".mp", "invalid MP name '" + node.mp + "'");
      if (flow.node_index(node.mp) >= 0) rd.fail(nw + ".mp", "MP '" + node.mp + "' listed twice");
      flow.nodes.push_back(std::move(node));
    }
    for (size_t i = 0; i < nodes.size(); ++i) {
      const std::string nw = where + ".nodes[" + std::to_string(i) + "]";
      ModelNode& node = flow.nodes[i];
      node.goal =
          rd.vector(nodes[i]["goal"], nw + ".goal", static_cast<long long>(model.task.flows[c].controls.size()));
      node.goal_frame = rd.string(nodes[i]["goal_frame"], nw + ".goal_frame");
      if (!valid_goal_frame(model.task, node.goal_frame))
        rd.fail(nw + ".goal_frame", "'" + node.goal_frame + "' is neither \"world\" nor an object of the task");
      node.initial_count = static_cast<int>(rd.integer(nodes[i]["initial_count"], nw + ".initial_count", 0, 100000000));
      const json& succ = rd.array(nodes[i]["successors"], nw + ".successors");
      for (size_t s = 0; s < succ.size(); ++s) {
        const std::string name = rd.string(succ[s], nw + ".successors[" + std::to_string(s) + "]");
        const int idx = flow.node_index(name);
        if (idx < 0) rd.fail(nw + ".successors", "unknown MP '" + name + "'");
        if (std::find(node.successors.begin(), node.successors.end(), idx) != node.successors.end())
          rd.fail(nw + ".successors", "MP '" + name + "' listed twice");
        node.successors.push_back(idx);
      }
      // With the hierarchical approach the higher level decides: flow nodes are terminal.
      const bool hierarchical = model.approach == Approach::hierarchical;
      node.classifier = read_classifier(JsonField(nodes[i]["classifier"], file, nw + ".classifier"), model.task,
                                        hierarchical ? 0 : static_cast<int>(node.successors.size()));
    }
    const std::string initial = rd.string(f["initial"], where + ".initial");
    flow.initial_node = flow.node_index(initial);
    if (flow.initial_node < 0) rd.fail(where + ".initial", "unknown MP '" + initial + "'");
    const json& transitions = rd.array(f["transitions"], where + ".transitions");
    for (size_t i = 0; i < transitions.size(); ++i) {
      const std::string tw = where + ".transitions[" + std::to_string(i) + "]";
      const json& t = transitions[i];
      rd.keys(t, tw, {"from", "to", "demonstrations", "mean_time"}, {"occurrence", "max_per_demo"});
      ModelTransition mt;
      mt.id.flow = static_cast<int>(c);
      if (t["from"].is_null()) {
        mt.id.from = kNoMp;
      } else {
        mt.id.from = flow.node_index(rd.string(t["from"], tw + ".from"));
        if (mt.id.from < 0) rd.fail(tw + ".from", "unknown MP");
      }
      mt.id.to = flow.node_index(rd.string(t["to"], tw + ".to"));
      if (mt.id.to < 0) rd.fail(tw + ".to", "unknown MP");
      if (t.contains("max_per_demo") == t.contains("occurrence"))
        rd.fail(tw, "needs exactly one of 'occurrence' (1) and 'max_per_demo' (a loop)");
      if (t.contains("occurrence")) {
        if (rd.integer(t["occurrence"], tw + ".occurrence", 1, 100000000) != 1)
          rd.fail(tw + ".occurrence", "a model of an older seqsync numbered repeated transitions; learn it again");
      } else {
        mt.max_per_demo = static_cast<int>(rd.integer(t["max_per_demo"], tw + ".max_per_demo", 2, 100000000));
      }
      mt.demonstrations = static_cast<int>(rd.integer(t["demonstrations"], tw + ".demonstrations", 0, 100000000));
      mt.mean_time = rd.number(t["mean_time"], tw + ".mean_time");
      flow.transitions.push_back(mt);
    }
    model.flows.push_back(std::move(flow));
  }

  const json& groups = rd.array(j["sync_groups"], "sync_groups");
  std::set<TransitionId> used;
  for (size_t g = 0; g < groups.size(); ++g) {
    const std::string gw = "sync_groups[" + std::to_string(g) + "]";
    const json& members = rd.array(groups[g], gw);
    if (members.size() < 2) rd.fail(gw, "a sync group needs at least two transitions");
    std::vector<TransitionId> group;
    std::map<int, TransitionId> flows_seen;  // flow -> a member of it
    for (size_t i = 0; i < members.size(); ++i) {
      const std::string mw = gw + "[" + std::to_string(i) + "]";
      const json& m = members[i];
      rd.keys(m, mw, {"flow", "from", "to"}, {"occurrence", "repeats"});
      TransitionId id;
      id.flow = model.task.flow_index(rd.string(m["flow"], mw + ".flow"));
      if (id.flow < 0) rd.fail(mw + ".flow", "unknown flow");
      const ModelFlow& flow = model.flows[id.flow];
      id.from = m["from"].is_null() ? kNoMp : flow.node_index(rd.string(m["from"], mw + ".from"));
      if (!m["from"].is_null() && id.from < 0) rd.fail(mw + ".from", "unknown MP");
      id.to = flow.node_index(rd.string(m["to"], mw + ".to"));
      if (id.to < 0) rd.fail(mw + ".to", "unknown MP");
      if (m.contains("repeats") == m.contains("occurrence"))
        rd.fail(mw, "needs exactly one of 'occurrence' (1) and 'repeats' (true, a loop)");
      if (m.contains("occurrence") && rd.integer(m["occurrence"], mw + ".occurrence", 1, 100000000) != 1)
        rd.fail(mw + ".occurrence", "a model of an older seqsync numbered repeated transitions; learn it again");
      if (m.contains("repeats") && !rd.boolean(m["repeats"], mw + ".repeats"))
        rd.fail(mw + ".repeats", "must be true (write \"occurrence\": 1 for a transition that does not repeat)");
      if (id.from != kNoMp) {
        const auto& succ = flow.nodes[id.from].successors;
        if (std::find(succ.begin(), succ.end(), id.to) == succ.end())
          rd.fail(mw, "no edge " + flow.nodes[id.from].mp + " -> " + flow.nodes[id.to].mp + " in flow " + flow.name);
      }
      // Two members of one flow must be alternative entries into one MP.
      if (const auto [seen, added] = flows_seen.emplace(id.flow, id); !added) {
        if (seen->second.to != id.to || seen->second.is_start() || id.is_start())
          rd.fail(gw, "two transitions of flow " + flow.name + " that do not enter the same MP");
      }
      if (!used.insert(id).second) rd.fail(mw, "transition is in two sync groups");
      group.push_back(id);
    }
    model.sync_groups.push_back(std::move(group));
  }

  if (model.approach == Approach::hierarchical) {
    if (!j.contains("hierarchy")) rd.fail("model", "missing \"hierarchy\" (approach hierarchical)");
    const json& h = j["hierarchy"];
    rd.keys(h, "hierarchy", {"initial", "nodes"});
    const json& nodes = rd.array(h["nodes"], "hierarchy.nodes");
    if (nodes.empty()) rd.fail("hierarchy.nodes", "needs at least one node");
    const long long count = static_cast<long long>(nodes.size());
    for (size_t i = 0; i < nodes.size(); ++i) {
      const std::string hw = "hierarchy.nodes[" + std::to_string(i) + "]";
      rd.keys(nodes[i], hw, {"mps", "initial_count", "successors", "classifier"});
      HierarchyNode node;
      const json& mps = nodes[i]["mps"];
      if (!mps.is_object()) rd.fail(hw + ".mps", "expected an object {FLOW: MP}");
      for (const ModelFlow& flow : model.flows) {
        if (!mps.contains(flow.name)) rd.fail(hw + ".mps", "missing flow '" + flow.name + "'");
        const int idx = flow.node_index(rd.string(mps[flow.name], hw + ".mps." + flow.name));
        if (idx < 0) rd.fail(hw + ".mps." + flow.name, "unknown MP");
        node.mps.push_back(idx);
      }
      if (mps.size() != model.flows.size()) rd.fail(hw + ".mps", "unknown flow");
      node.initial_count = static_cast<int>(rd.integer(nodes[i]["initial_count"], hw + ".initial_count", 0, 100000000));
      node.successors = rd.ints(nodes[i]["successors"], hw + ".successors", 0, count - 1);
      if (std::set<int>(node.successors.begin(), node.successors.end()).size() != node.successors.size())
        rd.fail(hw + ".successors", "successors must be distinct");
      node.classifier = read_classifier(JsonField(nodes[i]["classifier"], file, hw + ".classifier"), model.task,
                                        static_cast<int>(node.successors.size()));
      model.hierarchy.push_back(std::move(node));
    }
    model.hierarchy_initial = static_cast<int>(rd.integer(h["initial"], "hierarchy.initial", 0, count - 1));
  } else if (j.contains("hierarchy")) {
    rd.fail("hierarchy", "only a model of approach hierarchical has a hierarchy");
  }
  return model;
}

SkillModel load_model(const std::filesystem::path& path) { return parse_model_json(read_file(path), path.string()); }

}  // namespace seqsync
