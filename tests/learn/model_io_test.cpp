#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "seqsync/data/error.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

const SkillModel& box_model(ClassifierType type) {
  static const auto make = [](ClassifierType t) {
    KinematicTeacherConfig tc;
    tc.demonstrations = 4;
    tc.rate_hz = 25;
    LearnerConfig lc;
    lc.classifier.type = t;
    return learn(teach_kinematic(tc), lc);
  };
  static const SkillModel svm = make(ClassifierType::svm);
  static const SkillModel lr = make(ClassifierType::sparse_lr);
  static const SkillModel progress = make(ClassifierType::progress);
  return type == ClassifierType::svm ? svm : type == ClassifierType::sparse_lr ? lr : progress;
}

std::string message_of(const std::string& text) {
  try {
    parse_model_json(text, "model.json");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "model.json");
    return e.what();
  }
  return "";
}

TEST(ModelFile, RoundTripIsByteIdentical) {
  for (ClassifierType type : {ClassifierType::svm, ClassifierType::sparse_lr, ClassifierType::progress}) {
    const std::string text = model_to_json(box_model(type));
    const SkillModel back = parse_model_json(text, "model.json");
    EXPECT_EQ(model_to_json(back), text);
    // Numbers come back exactly (shortest round-trip formatting).
    const auto& a = box_model(type).flows[0].nodes[0].classifier;
    const auto& b = back.flows[0].nodes[0].classifier;
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.scale, b.scale);
    EXPECT_EQ(a.sv, b.sv);
    EXPECT_EQ(a.w, b.w);
    EXPECT_EQ(a.sv_coef, b.sv_coef);
    EXPECT_EQ(a.threshold, b.threshold);
    EXPECT_EQ(back.sync_groups, box_model(type).sync_groups);
    EXPECT_EQ(back.approach, Approach::sync);
    EXPECT_TRUE(back.joint_gate);
  }
}

// A looped set (the sawing task): repeating transitions are written with "repeats" / "max_per_demo"
// and read back; the model file of a once-per-demonstration set keeps "occurrence": 1.
TEST(ModelFile, LoopedModelRoundTrips) {
  KinematicTeacherConfig tc;
  tc.task = KinematicTask::sawing;
  tc.demonstrations = 4;
  const SkillModel model = learn(teach_kinematic(tc), LearnerConfig{});
  const std::string text = model_to_json(model);
  const SkillModel back = parse_model_json(text, "model.json");
  EXPECT_EQ(model_to_json(back), text);
  const auto j = nlohmann::json::parse(text);
  int repeating = 0;
  for (size_t g = 0; g < model.sync_groups.size(); ++g)
    for (size_t k = 0; k < model.sync_groups[g].size(); ++k) {
      const auto& m = j["sync_groups"][g][k];
      EXPECT_NE(m.contains("repeats"), m.contains("occurrence")) << m;
      EXPECT_EQ(m.contains("repeats"), model.repeats(model.sync_groups[g][k])) << m;
      repeating += m.contains("repeats") ? 1 : 0;
    }
  EXPECT_GE(repeating, 2);  // at least Push -> Pull of both hands: every demonstration strokes twice
  // Push -> Pull is taken 2-5 times per demonstration; Grasp -> Push once.
  for (const ModelTransition& t : back.flows[0].transitions) {
    const std::string from = t.id.is_start() ? "start" : back.flows[0].nodes[t.id.from].mp;
    const std::string to = back.flows[0].nodes[t.id.to].mp;
    if (from == "Push" && to == "Pull") {
      EXPECT_TRUE(t.repeats());
      EXPECT_GE(t.max_per_demo, 2);
    }
    if (from == "Grasp" || to == "Release" || from == "start") {
      EXPECT_FALSE(t.repeats()) << from << " -> " << to;
    }
  }
  const auto box = nlohmann::json::parse(model_to_json(box_model(ClassifierType::svm)));
  for (const auto& t : box["flows"][0]["transitions"]) EXPECT_EQ(t.at("occurrence"), 1);
}

TEST(ModelFile, HierarchicalModelRoundTrips) {
  KinematicTeacherConfig tc;
  tc.demonstrations = 3;
  tc.rate_hz = 20;
  LearnerConfig lc;
  lc.approach = Approach::hierarchical;
  lc.classifier.type = ClassifierType::sparse_lr;
  const SkillModel model = learn(teach_kinematic(tc), lc);
  const std::string text = model_to_json(model);
  const SkillModel back = parse_model_json(text, "h.json");
  EXPECT_EQ(model_to_json(back), text);
  ASSERT_EQ(back.hierarchy.size(), model.hierarchy.size());
  for (size_t h = 0; h < model.hierarchy.size(); ++h) {
    EXPECT_EQ(back.hierarchy[h].mps, model.hierarchy[h].mps);
    EXPECT_EQ(back.hierarchy[h].successors, model.hierarchy[h].successors);
  }
  // A hierarchical model relabelled as sync has flows that cannot decide; a hierarchy on another
  // approach, or none on a hierarchical model, is refused.
  auto j = nlohmann::json::parse(text);
  j["approach"] = "sync";
  EXPECT_NE(message_of(j.dump()).find("terminal classifier on a node with successors"), std::string::npos);
  const auto sync = nlohmann::json::parse(model_to_json(box_model(ClassifierType::sparse_lr)));
  j = sync;
  j["hierarchy"] = nlohmann::json::parse(text)["hierarchy"];
  EXPECT_NE(message_of(j.dump()).find("only a model of approach hierarchical"), std::string::npos);
  j = nlohmann::json::parse(text);
  j.erase("hierarchy");
  EXPECT_NE(message_of(j.dump()).find("missing \"hierarchy\""), std::string::npos);
}

TEST(ModelFile, HeaderIsVersioned) {
  const auto j = nlohmann::json::parse(model_to_json(box_model(ClassifierType::sparse_lr)));
  EXPECT_EQ(j["format"], "seqsync-model");
  EXPECT_EQ(j["version"], 1);
  for (const char* key : {"task", "approach", "options", "provenance", "flows", "sync_groups"})
    EXPECT_TRUE(j.contains(key)) << key;
}

// Each mutation of a valid model file must be refused with a message naming the problem.
TEST(ModelFile, DefectsAreRefusedClearly) {
  const auto good = nlohmann::json::parse(model_to_json(box_model(ClassifierType::svm)));
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> mutate;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"version", [](auto& j) { j["version"] = 2; }, "unsupported version 2"},
      {"format", [](auto& j) { j["format"] = "seqsync-demoset"; }, "expected 'seqsync-model'"},
      {"no format", [](auto& j) { j.erase("format"); }, "missing \"format\""},
      {"unknown field", [](auto& j) { j["extra"] = 1; }, "unknown field \"extra\""},
      {"unknown node field", [](auto& j) { j["flows"][0]["nodes"][0]["x"] = 1; },
       "flows[0].nodes[0]: unknown field \"x\""},
      {"approach", [](auto& j) { j["approach"] = "magic"; }, "unknown approach 'magic'"},
      {"classifier", [](auto& j) { j["options"]["classifier"] = "tree"; }, "unknown classifier 'tree'"},
      {"flow name", [](auto& j) { j["flows"][0]["name"] = "left"; }, "does not match task flow"},
      {"successor", [](auto& j) { j["flows"][0]["nodes"][0]["successors"][0] = "Nope"; }, "unknown MP 'Nope'"},
      {"goal size", [](auto& j) { j["flows"][0]["nodes"][0]["goal"].push_back(1.0); }, "goal: expected 3 values"},
      {"sv shape", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["sv"][0].push_back(0.0); },
       "expected 11 values"},
      {"rho size", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["rho"].push_back(0.0); },
       "rho: expected 1 values"},
      {"n_sv", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["n_sv"][0] = 100000; }, "sv: expected"},
      {"scale", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["scale"][0] = 0.0; }, "scales must be positive"},
      {"feature", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["features"][0] = "nope"; },
       "unknown feature 'nope'"},
      {"label range", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["labels"][0] = 7; }, "out of range"},
      {"terminal",
       [](auto& j) {
         j["flows"][0]["nodes"][4]["classifier"] = {{"kind", "svm"}};
       },
       ""},
      {"group flow",
       [](auto& j) {
         j["sync_groups"][0][1] = {{"flow", "wam"}, {"from", "Init"}, {"to", "Push"}, {"occurrence", 1}};
       },
       "two transitions of flow wam"},
      {"group edge", [](auto& j) { j["sync_groups"][0][0]["to"] = "LetGo"; }, "no edge Push -> LetGo"},
      {"old occurrence index", [](auto& j) { j["sync_groups"][0][0]["occurrence"] = 2; }, "learn it again"},
      {"occurrence and repeats", [](auto& j) { j["sync_groups"][0][0]["repeats"] = true; },
       "needs exactly one of 'occurrence' (1) and 'repeats'"},
      {"repeats false",
       [](auto& j) {
         j["sync_groups"][0][0].erase("occurrence");
         j["sync_groups"][0][0]["repeats"] = false;
       },
       "must be true"},
      {"transition occurrence", [](auto& j) { j["flows"][0]["transitions"][1]["occurrence"] = 3; }, "learn it again"},
      {"min support", [](auto& j) { j["options"]["min_support"] = 0.0; }, "minimum support"},
      {"threshold method", [](auto& j) { j["options"]["thresholds"] = "sometimes"; }, "expected \"fixed\" or \"auto\""},
      {"group twice", [](auto& j) { j["sync_groups"][1] = j["sync_groups"][0]; }, "in two sync groups"},
      {"nan", [](auto& j) { j["options"]["eps"] = "nan"; }, "options.eps: expected a number"},
      {"not json", [](auto& j) { j = "[1, 2"; }, ""},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    c.mutate(j);
    const std::string text = c.what == std::string("not json") ? std::string("{\"format\": [1, 2") : j.dump();
    const std::string msg = message_of(text);
    EXPECT_FALSE(msg.empty()) << c.what;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.what << ": " << msg;
  }
}

// Every field the writer writes is one the reader needs: without it the file is refused, naming
// the field and where it was missing; only the documented optional fields may be left out, and
// they read back as the thesis's defaults (docs/formats.md, "Model file").
TEST(ModelFile, EveryWrittenFieldIsReadBack) {
  const auto good = nlohmann::json::parse(model_to_json(box_model(ClassifierType::svm)));
  const std::vector<std::pair<std::string, std::string>> objects = {
      {"", ""},
      {"options", "options: "},
      {"provenance", "provenance: "},
      {"flows/0", "flows[0]: "},
      {"flows/0/nodes/0", "flows[0].nodes[0]: "},
      {"flows/0/transitions/0", "flows[0].transitions[0]: "},
      {"sync_groups/0/0", "sync_groups[0][0]: "}};
  const std::set<std::string> optional = {"options/min_support", "options/thresholds", "order_constraints",
                                          "flows/0/nodes/0/max_speed"};
  // A transition is either a single one ("occurrence": 1) or a loop: one of the two must be there.
  const std::set<std::string> one_of = {"flows/0/transitions/0/occurrence", "sync_groups/0/0/occurrence"};
  int checked = 0;
  for (const auto& [pointer, where] : objects) {
    const nlohmann::json::json_pointer ptr(pointer.empty() ? "" : "/" + pointer);
    for (const auto& item : good[ptr].items()) {
      const std::string key = pointer.empty() ? item.key() : pointer + "/" + item.key();
      nlohmann::json j = good;
      j[ptr].erase(item.key());
      const std::string msg = message_of(j.dump());
      ++checked;
      if (optional.count(key) != 0) {
        EXPECT_EQ(msg, "") << key;
        continue;
      }
      if (one_of.count(key) != 0) {
        EXPECT_NE(msg.find(where + "needs exactly one of 'occurrence'"), std::string::npos) << key << ": " << msg;
        continue;
      }
      EXPECT_NE(msg.find(where + "missing \"" + item.key() + "\""), std::string::npos) << key << ": " << msg;
    }
  }
  EXPECT_GT(checked, 30);
  // An optional option left out reads as its documented default.
  nlohmann::json j = good;
  j["options"]["min_support"] = 0.5;
  j["options"]["thresholds"] = "auto";
  EXPECT_EQ(parse_model_json(j.dump(), "m.json").sync.min_support, 0.5);
  j["options"].erase("min_support");
  j["options"].erase("thresholds");
  const SkillModel defaults = parse_model_json(j.dump(), "m.json");
  EXPECT_EQ(defaults.sync.min_support, 1.0);
  EXPECT_EQ(defaults.sync.method, ThresholdMethod::fixed);
}

// The box model with one order constraint: the schunk's Lift -> MoveLeft after the wam's Push -> Lift.
SkillModel ordered_model() {
  SkillModel m = box_model(ClassifierType::sparse_lr);
  const ModelFlow& wam = m.flows[0];
  const ModelFlow& schunk = m.flows[1];
  OrderConstraint c;
  c.before = {0, wam.node_index("Push"), wam.node_index("Lift")};
  c.after = {1, schunk.node_index("Lift"), schunk.node_index("MoveLeft")};
  c.min_lag = 0.25;
  c.support = 0.75;
  c.demonstrations = 3;
  m.order_constraints = {c};
  return m;
}

TEST(ModelFile, OrderConstraintsRoundTrip) {
  const SkillModel m = ordered_model();
  const std::string text = model_to_json(m);
  const auto j = nlohmann::json::parse(text);
  ASSERT_EQ(j.at("order_constraints").size(), 1u);
  EXPECT_EQ(j.at("order_constraints")[0].at("before"),
            nlohmann::json({{"flow", "wam"}, {"from", "Push"}, {"to", "Lift"}, {"occurrence", 1}}));
  EXPECT_EQ(j.at("order_constraints")[0].at("min_lag"), 0.25);
  const SkillModel back = parse_model_json(text, "model.json");
  ASSERT_EQ(back.order_constraints.size(), 1u);
  EXPECT_EQ(back.order_constraints[0].before, m.order_constraints[0].before);
  EXPECT_EQ(back.order_constraints[0].after, m.order_constraints[0].after);
  EXPECT_EQ(back.order_constraints[0].min_lag, 0.25);
  EXPECT_EQ(back.order_constraints[0].support, 0.75);
  EXPECT_EQ(back.order_constraints[0].demonstrations, 3);
  EXPECT_EQ(model_to_json(back), text);
  // A model file from before order constraints has none.
  auto old = j;
  old.erase("order_constraints");
  EXPECT_TRUE(parse_model_json(old.dump(), "m.json").order_constraints.empty());
}

TEST(ModelFile, OrderConstraintDefectsAreRefused) {
  const auto good = nlohmann::json::parse(model_to_json(ordered_model()));
  for (const char* key : {"before", "after", "min_lag", "support", "demonstrations"}) {
    auto j = good;
    j["order_constraints"][0].erase(key);
    EXPECT_NE(message_of(j.dump()).find(std::string("order_constraints[0]: missing \"") + key + "\""),
              std::string::npos)
        << key;
  }
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> defects = {
      {[](nlohmann::json& c) { c["before"]["from"] = nullptr; }, "order_constraints[0]: a flow's start cannot"},
      {[](nlohmann::json& c) { c["after"] = c["before"]; }, "must be transitions of different flows"},
      {[](nlohmann::json& c) { c["after"]["to"] = "Lfit"; }, "order_constraints[0].after.to: unknown MP"},
      {[](nlohmann::json& c) { c["after"]["to"] = "Init"; }, "no edge Lift -> Init in flow schunk"},
      {[](nlohmann::json& c) { c["min_lag"] = -0.1; }, "order_constraints[0].min_lag: expected a lag"},
      {[](nlohmann::json& c) { c["support"] = 0; }, "order_constraints[0].support: expected a fraction"},
      {[](nlohmann::json& c) { c["support"] = 1.5; }, "order_constraints[0].support: expected a fraction"},
      {[](nlohmann::json& c) { c["extra"] = 1; }, "order_constraints[0]: unknown field \"extra\""},
  };
  for (const auto& [edit, expected] : defects) {
    auto j = good;
    edit(j["order_constraints"][0]);
    const std::string msg = message_of(j.dump());
    EXPECT_NE(msg.find(expected), std::string::npos) << expected << " | " << msg;
  }
  auto j = good;
  j["order_constraints"] = nlohmann::json::object();
  EXPECT_NE(message_of(j.dump()).find("order_constraints: expected an array"), std::string::npos);
}

TEST(ModelFile, MpSpeedsRoundTripAndAreChecked) {
  const SkillModel& m = box_model(ClassifierType::svm);
  const double v = m.flows[0].nodes[0].max_speed;
  EXPECT_GT(v, 0.0);
  const auto good = nlohmann::json::parse(model_to_json(m));
  EXPECT_EQ(good["flows"][0]["nodes"][0]["max_speed"], v);
  EXPECT_EQ(parse_model_json(good.dump(), "m.json").flows[0].nodes[0].max_speed, v);
  auto j = good;
  j["flows"][0]["nodes"][0].erase("max_speed");  // an older model file: the executor's default
  EXPECT_EQ(parse_model_json(j.dump(), "m.json").flows[0].nodes[0].max_speed, 0.0);
  for (double bad : {0.0, -1.0, 1e9}) {
    j = good;
    j["flows"][0]["nodes"][0]["max_speed"] = bad;
    EXPECT_NE(message_of(j.dump()).find("flows[0].nodes[0].max_speed: expected a speed"), std::string::npos) << bad;
  }
}

TEST(ModelFile, SyntaxErrorsNameTheLine) {
  try {
    parse_model_json("{\n  \"format\": \"seqsync-model\",\n  oops\n}", "m.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("m.json:3: invalid JSON"), std::string::npos);
  }
}

TEST(ModelFile, FeatureNamesAreChecked) {
  const SkillModel& m = box_model(ClassifierType::sparse_lr);
  EXPECT_EQ(check_feature_names(m, m.task.features), "");
  std::vector<std::string> swapped = m.task.features;
  std::swap(swapped[0], swapped[1]);
  EXPECT_NE(check_feature_names(m, swapped).find("feature 0 is 'wam.y'"), std::string::npos);
  EXPECT_NE(check_feature_names(m, {"a"}), "");
}

}  // namespace
}  // namespace seqsync
