#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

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

// A task with commands (a gripper flow's <flow>.grip, as the handover and tray scenes have) is
// written into the model file's task and read back (seqsync reproduce and ros executor read it).
TEST(ModelFile, TaskCommandsRoundTrip) {
  SkillModel model = box_model(ClassifierType::sparse_lr);
  model.task.flows[0].commands = {model.task.flows[0].controls.back()};
  const std::string text = model_to_json(model);
  const SkillModel back = parse_model_json(text, "model.json");
  EXPECT_EQ(back.task.flows[0].commands, model.task.flows[0].commands);
  EXPECT_TRUE(back.task.flows[1].commands.empty());
  EXPECT_EQ(model_to_json(back), text);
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

SkillModel higher_level_model(Approach approach) {
  KinematicTeacherConfig tc;
  tc.demonstrations = 3;
  tc.rate_hz = 20;
  LearnerConfig lc;
  lc.approach = approach;
  lc.classifier.type = ClassifierType::sparse_lr;
  return learn(teach_kinematic(tc), lc);
}

const SkillModel& hierarchical_model() {
  static const SkillModel m = higher_level_model(Approach::hierarchical);
  return m;
}

TEST(ModelFile, CombinationModelRoundTrips) {
  const SkillModel model = higher_level_model(Approach::combination);
  const std::string text = model_to_json(model);
  const SkillModel back = parse_model_json(text, "h.json");
  EXPECT_EQ(model_to_json(back), text);
  EXPECT_EQ(back.approach, Approach::combination);
  ASSERT_EQ(back.combinations.size(), model.combinations.size());
  for (size_t h = 0; h < model.combinations.size(); ++h) {
    EXPECT_EQ(back.combinations[h].mps, model.combinations[h].mps);
    EXPECT_EQ(back.combinations[h].successors, model.combinations[h].successors);
  }
  // A combination model relabelled as sync has flows that cannot decide; a hierarchy on another
  // approach, or none on a combination model, is refused.
  auto j = nlohmann::json::parse(text);
  j["approach"] = "sync";
  EXPECT_NE(message_of(j.dump()).find("terminal classifier on a node with successors"), std::string::npos);
  const auto sync = nlohmann::json::parse(model_to_json(box_model(ClassifierType::sparse_lr)));
  j = sync;
  j["hierarchy"] = nlohmann::json::parse(text)["hierarchy"];
  EXPECT_NE(message_of(j.dump()).find("only a model of approach hierarchical or combination"), std::string::npos);
  j = nlohmann::json::parse(text);
  j.erase("hierarchy");
  EXPECT_NE(message_of(j.dump()).find("missing \"hierarchy\" (approach combination)"), std::string::npos);
  // A model of an older seqsync: approach "hierarchical" with combination nodes. It loads as the
  // combination model it is, and runs as it ran then.
  j = nlohmann::json::parse(text);
  j["approach"] = "hierarchical";
  const SkillModel old = parse_model_json(j.dump(), "old.json");
  EXPECT_EQ(old.approach, Approach::combination);
  EXPECT_EQ(model_to_json(old), text);
}

TEST(ModelFile, HierarchicalModelRoundTrips) {
  const SkillModel& model = hierarchical_model();
  const std::string text = model_to_json(model);
  const SkillModel back = parse_model_json(text, "h.json");
  EXPECT_EQ(model_to_json(back), text);
  EXPECT_EQ(back.approach, Approach::hierarchical);
  EXPECT_TRUE(back.combinations.empty());
  ASSERT_EQ(back.phases.size(), model.phases.size());
  ASSERT_GE(model.phases.size(), 2u);
  for (size_t p = 0; p < model.phases.size(); ++p) {
    EXPECT_EQ(back.phases[p].contacts, model.phases[p].contacts);
    EXPECT_EQ(back.phases[p].visit, model.phases[p].visit);
    EXPECT_EQ(back.phases[p].successors, model.phases[p].successors);
    for (size_t c = 0; c < model.flows.size(); ++c) {
      EXPECT_EQ(back.phases[p].flows[c].entry, model.phases[p].flows[c].entry);
      ASSERT_EQ(back.phases[p].flows[c].mps.size(), model.phases[p].flows[c].mps.size());
      for (size_t k = 0; k < model.phases[p].flows[c].mps.size(); ++k) {
        EXPECT_EQ(back.phases[p].flows[c].mps[k].mp, model.phases[p].flows[c].mps[k].mp);
        EXPECT_EQ(back.phases[p].flows[c].mps[k].successors, model.phases[p].flows[c].mps[k].successors);
        EXPECT_EQ(back.phases[p].flows[c].mps[k].classifier.w, model.phases[p].flows[c].mps[k].classifier.w);
      }
    }
  }
  // The file names contacts by feature and MPs by name.
  const auto j = nlohmann::json::parse(text);
  const auto& first = j["hierarchy"]["phases"][0];
  EXPECT_EQ(first["contacts"].size(), 2u);
  EXPECT_TRUE(first["contacts"].contains("wam.contact"));
  EXPECT_EQ(first["flows"][0]["name"], "wam");
  EXPECT_EQ(first["flows"][0]["entry"], "Init");
  auto sync = j;
  sync["approach"] = "sync";
  sync.erase("hierarchy");
  EXPECT_NE(message_of(sync.dump()).find("terminal classifier on a node with successors"), std::string::npos);
  auto none = j;
  none.erase("hierarchy");
  EXPECT_NE(message_of(none.dump()).find("missing \"hierarchy\" (approach hierarchical)"), std::string::npos);
}

// Defects of the phases of a hierarchical model, each refused naming its field.
TEST(ModelFile, PhaseDefectsAreRefusedClearly) {
  const auto good = nlohmann::json::parse(model_to_json(hierarchical_model()));
  // A phase with a trained lower-level MP (its position in the phase's flow).
  int phase = -1, flow = -1, mp = -1;
  for (size_t p = 0; p < good["hierarchy"]["phases"].size() && phase < 0; ++p)
    for (size_t c = 0; c < 2 && phase < 0; ++c)
      for (size_t k = 0; k < good["hierarchy"]["phases"][p]["flows"][c]["mps"].size(); ++k)
        if (!good["hierarchy"]["phases"][p]["flows"][c]["mps"][k]["successors"].empty() && phase < 0) {
          phase = static_cast<int>(p);
          flow = static_cast<int>(c);
          mp = static_cast<int>(k);
        }
  ASSERT_GE(phase, 0);
  const std::string at = "hierarchy.phases[" + std::to_string(phase) + "].flows[" + std::to_string(flow) + "]";
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> mutate;
    std::string expected;
  };
  const auto lower = [=](nlohmann::json& j) -> nlohmann::json& {
    return j["hierarchy"]["phases"][phase]["flows"][flow];
  };
  const std::vector<Case> cases = {
      {"old and new", [](auto& j) { j["hierarchy"]["nodes"] = nlohmann::json::array(); }, "unknown field \"nodes\""},
      {"no phases", [](auto& j) { j["hierarchy"]["phases"] = nlohmann::json::array(); }, "needs at least one node"},
      {"initial", [](auto& j) { j["hierarchy"]["initial"] = 99; }, "hierarchy.initial"},
      {"contact value", [](auto& j) { j["hierarchy"]["phases"][0]["contacts"]["wam.contact"] = 2; },
       "hierarchy.phases[0].contacts.wam.contact"},
      {"contact feature", [](auto& j) { j["hierarchy"]["phases"][0]["contacts"]["wam.x"] = 0; },
       "not a contact feature"},
      {"missing contact", [](auto& j) { j["hierarchy"]["phases"][0]["contacts"].erase("schunk.contact"); },
       "missing contact feature 'schunk.contact'"},
      {"twice",
       [](auto& j) {
         j["hierarchy"]["phases"][1]["contacts"] = j["hierarchy"]["phases"][0]["contacts"];
         j["hierarchy"]["phases"][1]["visit"] = j["hierarchy"]["phases"][0]["visit"];
       },
       "hierarchy.phases[1]: another phase has the same contacts and visit"},
      {"self successor", [](auto& j) { j["hierarchy"]["phases"][0]["successors"] = {0}; }, "cannot succeed itself"},
      {"successor range", [](auto& j) { j["hierarchy"]["phases"][0]["successors"] = {99}; }, "out of range"},
      {"phase classifier",
       [](auto& j) {
         j["hierarchy"]["phases"][0]["classifier"] = {{"kind", "terminal"}};
       },
       "a terminal classifier on a node with successors"},
      {"flow count", [](auto& j) { j["hierarchy"]["phases"][0]["flows"].erase(1); }, "one entry per task flow"},
      {"flow name", [=](auto& j) { lower(j)["name"] = "left"; }, at + ".name: 'left' does not match"},
      {"entry", [=](auto& j) { lower(j)["entry"] = "Nope"; }, at + ".entry: unknown MP"},
      {"entry outside",
       [=](auto& j) {
         std::set<std::string> in_phase;
         for (const auto& m : lower(j)["mps"]) in_phase.insert(m["mp"].template get<std::string>());
         for (const auto& n : j["flows"][flow]["nodes"])
           if (in_phase.count(n["mp"].template get<std::string>()) == 0) lower(j)["entry"] = n["mp"];
       },
       at + ".entry: the entry MP is not one of the phase's"},
      {"mp twice", [=](auto& j) { lower(j)["mps"].push_back(lower(j)["mps"][mp]); }, "listed twice"},
      {"successor outside",
       [=](auto& j) {
         lower(j)["mps"] = {lower(j)["mps"][mp]};
         lower(j)["entry"] = lower(j)["mps"][0]["mp"];
       },
       "is not one of the phase's"},
      {"mp field", [=](auto& j) { lower(j)["mps"][mp]["x"] = 1; },
       at + ".mps[" + std::to_string(mp) + "]: unknown field"},
      {"mp classifier",
       [=](auto& j) {
         lower(j)["mps"][mp]["classifier"] = {{"kind", "terminal"}};
       },
       "a terminal classifier on a node with successors"},
  };
  for (const Case& c : cases) {
    nlohmann::json j = good;
    c.mutate(j);
    const std::string msg = message_of(j.dump());
    EXPECT_FALSE(msg.empty()) << c.what;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << c.what << ": " << msg;
  }
}

// Every field of the hierarchy objects is required, and a missing one is named where it was.
TEST(ModelFile, EveryWrittenHierarchyFieldIsReadBack) {
  const auto hierarchical = nlohmann::json::parse(model_to_json(hierarchical_model()));
  const auto combination = nlohmann::json::parse(model_to_json(higher_level_model(Approach::combination)));
  const std::vector<std::tuple<const nlohmann::json*, std::string, std::string>> objects = {
      {&hierarchical, "hierarchy", "hierarchy: "},
      {&hierarchical, "hierarchy/phases/0", "hierarchy.phases[0]: "},
      {&hierarchical, "hierarchy/phases/0/flows/0", "hierarchy.phases[0].flows[0]: "},
      {&hierarchical, "hierarchy/phases/0/flows/0/mps/0", "hierarchy.phases[0].flows[0].mps[0]: "},
      {&combination, "hierarchy", "hierarchy: "},
      {&combination, "hierarchy/nodes/0", "hierarchy.nodes[0]: "}};
  int checked = 0;
  for (const auto& [good, pointer, where] : objects) {
    const nlohmann::json::json_pointer ptr("/" + pointer);
    for (const auto& item : (*good)[ptr].items()) {
      nlohmann::json j = *good;
      j[ptr].erase(item.key());
      const std::string msg = message_of(j.dump());
      ++checked;
      EXPECT_NE(msg.find(where + "missing \"" + item.key() + "\""), std::string::npos)
          << pointer << "/" << item.key() << ": " << msg;
    }
  }
  EXPECT_EQ(checked, 2 + 6 + 3 + 3 + 2 + 4);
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
      // Issue 15, finding 11: values out of their documented ranges were accepted.
      {"cv_accuracy 7", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["cv_accuracy"] = 7; },
       "flows[0].nodes[0].classifier.cv_accuracy: expected a number in [0, 1]"},
      {"cv_accuracy -1", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["cv_accuracy"] = -1; },
       "cv_accuracy: expected a number in [0, 1]"},
      {"negative C", [](auto& j) { j["flows"][0]["nodes"][0]["classifier"]["C"] = -1; },
       "classifier.C: expected a positive number"},
      {"negative quiet_tolerance", [](auto& j) { j["options"]["quiet_tolerance"] = -0.1; },
       "options.quiet_tolerance: expected a number in [0, 10]"},
      {"negative mean_time", [](auto& j) { j["flows"][0]["transitions"][1]["mean_time"] = -2; },
       "transitions[1].mean_time: expected a non-negative number"},
      {"input hash", [](auto& j) { j["provenance"]["input_hash"] = "zz"; },
       "provenance.input_hash: expected 16 lowercase hexadecimal digits"},
      {"emptied transitions", [](auto& j) { j["flows"][0]["transitions"] = nlohmann::json::array(); },
       "flows[0].transitions: no transition Init -> Push for the edge of nodes[0].successors"},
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
  const std::set<std::string> optional = {"options/min_support", "options/thresholds",        "options/stall_after",
                                          "order_constraints",   "flows/0/nodes/0/max_speed", "training_range"};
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
  j["options"].erase("stall_after");  // written before the stalled status: never stalled
  EXPECT_EQ(parse_model_json(j.dump(), "m.json").stall_after, 0.0);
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

// Issue 15, finding 11: with a key given twice the last value won, silently.
TEST(ModelFile, DuplicateKeysAreRefused) {
  std::string text = model_to_json(box_model(ClassifierType::svm));
  const size_t at = text.find("\"approach\"");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"approach\": \"local\", ");
  EXPECT_EQ(message_of(text), "model.json: invalid JSON: the key 'approach' is given twice in one object");
  // The same key in two different objects is fine.
  EXPECT_EQ(message_of(model_to_json(box_model(ClassifierType::svm))), "");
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

namespace seqsync {
namespace {

// A classifier may list every feature of the task: its names are looked up through one hash map
// per model read, so 4x the features read in about 4x the time (a lookup in the task per name:
// 16x; measured before the lookup: 0.05 s for 5,000, 1.16 s for 20,000, 22x; after: 4.5x).
TEST(ModelFile, ManyClassifierFeaturesAreReadInLinearTime) {
  // The box model (sparse-lr), its task widened by `features` extra features, and its first
  // classifier given all of them, listed backwards (no order to exploit).
  const auto seconds_for = [](int features) {
    nlohmann::json model = nlohmann::json::parse(model_to_json(box_model(ClassifierType::sparse_lr)));
    nlohmann::json* classifier = nullptr;
    for (auto& flow : model["flows"])
      for (auto& node : flow["nodes"])
        if (classifier == nullptr && node["classifier"]["kind"] == "sparse-lr") classifier = &node["classifier"];
    EXPECT_NE(classifier, nullptr);
    if (classifier == nullptr) return 0.0;
    for (int i = features - 1; i >= 0; --i) {
      const std::string name = "wide" + std::to_string(i);
      model["task"]["features"].push_back(name);
      model["training_range"]["min"].push_back(0.0);
      model["training_range"]["max"].push_back(1.0);
      (*classifier)["features"].push_back(name);
      (*classifier)["mean"].push_back(0.0);
      (*classifier)["scale"].push_back(1.0);
      for (auto& row : (*classifier)["w"]) row.push_back(0.0);
    }
    const size_t listed = (*classifier)["features"].size();
    const std::string text = model.dump();
    double best = 1e9;
    for (int run = 0; run < 3; ++run) {
      const auto start = std::chrono::steady_clock::now();
      const SkillModel m = parse_model_json(text, "wide.json");
      EXPECT_EQ(m.task.features.size(), box_model(ClassifierType::sparse_lr).task.features.size() + features);
      size_t longest = 0;
      for (const auto& flow : m.flows)
        for (const auto& node : flow.nodes) longest = std::max(longest, node.classifier.features.size());
      EXPECT_EQ(longest, listed);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
  };
  const double small = seconds_for(5000), large = seconds_for(20000);
  EXPECT_LT(large / small, 9.0) << "5,000 features: " << small << " s, 20,000: " << large << " s";
}

// The training range: per feature the smallest and largest value of the training set (checked
// here against the set itself), and its defects refused with the field's path.
TEST(ModelFile, TrainingRangeIsTheSetsAndItsDefectsAreRefused) {
  const SkillModel& model = box_model(ClassifierType::sparse_lr);
  KinematicTeacherConfig tc;
  tc.demonstrations = 4;
  tc.rate_hz = 25;
  const DemoSet set = teach_kinematic(tc);
  ASSERT_EQ(model.feature_min.size(), set.task.features.size());
  for (size_t f = 0; f < set.task.features.size(); ++f) {
    double lo = set.demos[0].F(static_cast<Eigen::Index>(f), 0), hi = lo;
    for (const auto& d : set.demos) {
      lo = std::min(lo, d.F.row(static_cast<Eigen::Index>(f)).minCoeff());
      hi = std::max(hi, d.F.row(static_cast<Eigen::Index>(f)).maxCoeff());
    }
    EXPECT_EQ(model.feature_min[f], lo) << set.task.features[f];
    EXPECT_EQ(model.feature_max[f], hi) << set.task.features[f];
  }
  const nlohmann::json good = nlohmann::json::parse(model_to_json(model));
  nlohmann::json j = good;
  j["training_range"]["min"].erase(0);
  EXPECT_NE(message_of(j.dump()).find("training_range.min: expected one value per feature"), std::string::npos);
  j = good;
  j["training_range"]["min"][0] = 1e9;
  EXPECT_NE(message_of(j.dump()).find("training_range.min[0]: is above max of feature"), std::string::npos);
  j = good;
  j["training_range"]["mean"] = 0;
  EXPECT_NE(message_of(j.dump()), "");
  // In range, at the margin and beyond it.
  Eigen::VectorXd x =
      Eigen::Map<const Eigen::VectorXd>(model.feature_min.data(), static_cast<Eigen::Index>(model.feature_min.size()));
  EXPECT_EQ(out_of_training_range(model, x), -1);
  const double width = model.feature_max[2] - model.feature_min[2];
  const double margin = std::max(kTrainingRangeMargin * width, kTrainingRangeMinMargin);
  x[2] = model.feature_max[2] + 0.99 * margin;
  EXPECT_EQ(out_of_training_range(model, x), -1);
  x[2] = model.feature_max[2] + 1.01 * margin;
  EXPECT_EQ(out_of_training_range(model, x), 2);
  x[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(out_of_training_range(model, x), -1);  // the executor rejects it; not a range question
}

}  // namespace
}  // namespace seqsync
