// Tests of the classifier table: every row is reachable by its name from every front end (the CLI
// choices, the model file's options.classifier and classifier kind), and every row learns, saves,
// loads and decides the same, allocation-free, through the executor.
#include "seqsync/learn/classifier_registry.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "../../bench/malloc_counter.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

// stdout of a shell command.
std::string run(const std::string& command) {
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe.get()) != nullptr) out += buf.data();
  return out;
}

// The choices the help prints for an option: "--classifier svm|sparse-lr|progress [svm]".
std::vector<std::string> cli_choices(const std::string& subcommand) {
  const std::string help = run(std::string(SEQSYNC_CLI) + " " + subcommand + " --help");
  const std::string key = "--classifier ";
  const auto at = help.find(key);
  if (at == std::string::npos) return {};
  const auto begin = at + key.size(), end = help.find_first_of(" \n", begin);
  std::vector<std::string> out;
  std::string item;
  for (char ch : help.substr(begin, end - begin)) {
    if (ch == '|') {
      out.push_back(item);
      item.clear();
    } else {
      item += ch;
    }
  }
  out.push_back(item);
  return out;
}

const DemoSet& box_set() {
  static const DemoSet set = [] {
    KinematicTeacherConfig tc;
    tc.demonstrations = 6;
    tc.rate_hz = 25;
    return teach_kinematic(tc);
  }();
  return set;
}

TEST(ClassifierRegistry, RowsAreInEnumOrderWithDistinctNames) {
  const auto& rows = classifier_rows();
  ASSERT_EQ(rows.size(), 3u);
  std::set<std::string> names;
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(static_cast<size_t>(rows[i]->type), i);
    EXPECT_EQ(&classifier_row(rows[i]->type), rows[i]);
    EXPECT_EQ(classifier_row(kind_of(rows[i]->type)), rows[i]);
    EXPECT_EQ(find_classifier(rows[i]->name), rows[i]);
    EXPECT_STREQ(to_string(rows[i]->type), rows[i]->name);
    EXPECT_STREQ(to_string(kind_of(rows[i]->type)), rows[i]->name);
    ClassifierType parsed{};
    EXPECT_TRUE(parse_classifier_type(rows[i]->name, parsed));
    EXPECT_EQ(parsed, rows[i]->type);
    EXPECT_TRUE(names.insert(rows[i]->name).second);
  }
  EXPECT_EQ(classifier_names(), (std::vector<std::string>{"svm", "sparse-lr", "progress"}));
  EXPECT_EQ(classifier_row(ClassifierKind::terminal), nullptr);
  EXPECT_EQ(classifier_row(ClassifierKind::constant), nullptr);
  EXPECT_EQ(find_classifier("forest"), nullptr);
  ClassifierType untouched = ClassifierType::svm;
  EXPECT_FALSE(parse_classifier_type("forest", untouched));
  EXPECT_EQ(classifier_choices_quoted(), "'svm', 'sparse-lr' or 'progress'");
}

TEST(ClassifierRegistry, CliChoicesAreTheRegistryNames) {
  EXPECT_EQ(cli_choices("learn"), classifier_names());
  EXPECT_EQ(cli_choices("eval"), classifier_names());
}

// Every registered name is what the model file's writer puts and its reader accepts, as
// options.classifier and as a node's classifier kind; any other name is refused naming the field.
TEST(ClassifierRegistry, ModelReaderAcceptsExactlyTheRegistryNames) {
  std::set<std::string> kinds_seen;
  for (const ClassifierRow* row : classifier_rows()) {
    LearnerConfig lc;
    lc.classifier.type = row->type;
    const SkillModel model = learn(box_set(), lc);
    const std::string text = model_to_json(model);
    const auto j = nlohmann::json::parse(text);
    EXPECT_EQ(j["options"]["classifier"], row->name);
    for (const auto& flow : j["flows"])
      for (const auto& node : flow["nodes"]) kinds_seen.insert(node["classifier"]["kind"].get<std::string>());
    EXPECT_NO_THROW(parse_model_json(text, "m.json")) << row->name;
    auto bad = j;
    bad["options"]["classifier"] = "forest";
    try {
      parse_model_json(bad.dump(), "m.json");
      ADD_FAILURE() << "accepted options.classifier forest";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("options.classifier: unknown classifier 'forest' (expected " +
                                           classifier_choices() + ")"),
                std::string::npos)
          << e.what();
    }
    bad = j;
    bad["flows"][0]["nodes"][0]["classifier"]["kind"] = "forest";
    try {
      parse_model_json(bad.dump(), "m.json");
      ADD_FAILURE() << "accepted kind forest";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("flows[0].nodes[0].classifier.kind: unknown classifier kind 'forest'"),
                std::string::npos)
          << e.what();
    }
  }
  for (const std::string& name : classifier_names()) EXPECT_TRUE(kinds_seen.count(name)) << name;
}

// learn -> save -> load -> decide: the loaded model writes the same bytes and decides the same at
// every sample of every demonstration.
TEST(ClassifierRegistry, LearnSaveLoadDecideRoundTrip) {
  for (const ClassifierRow* row : classifier_rows()) {
    LearnerConfig lc;
    lc.classifier.type = row->type;
    const SkillModel model = learn(box_set(), lc);
    const std::string text = model_to_json(model);
    const SkillModel back = parse_model_json(text, "m.json");
    EXPECT_EQ(model_to_json(back), text) << row->name;
    DecisionScratch a, b;
    for (const ModelFlow& f : model.flows)
      for (const ModelNode& n : f.nodes) a.reserve(n.classifier);
    for (const ModelFlow& f : back.flows)
      for (const ModelNode& n : f.nodes) b.reserve(n.classifier);
    int trained = 0;
    for (size_t c = 0; c < model.flows.size(); ++c) {
      for (size_t k = 0; k < model.flows[c].nodes.size(); ++k) {
        const TransitionClassifier& ca = model.flows[c].nodes[k].classifier;
        const TransitionClassifier& cb = back.flows[c].nodes[k].classifier;
        ASSERT_EQ(ca.kind, cb.kind);
        trained += ca.kind == kind_of(row->type) ? 1 : 0;
        for (const Demonstration& d : box_set().demos)
          for (int i = 0; i < d.num_samples(); ++i)
            ASSERT_EQ(decide(ca, d.F.col(i).data(), a), decide(cb, d.F.col(i).data(), b)) << row->name;
      }
    }
    EXPECT_GE(trained, 3) << row->name;
  }
}

// The executor's step through every row allocates nothing (the decision runs in preallocated
// scratch), for the flow classifiers and the hierarchical and combination baselines'.
TEST(ClassifierRegistry, StepAllocatesNothingForEveryRow) {
#if !SEQSYNC_COUNT_MALLOC
  GTEST_SKIP() << "malloc is interposed by the sanitizer";
#else
  for (const ClassifierRow* row : classifier_rows()) {
    for (Approach approach : {Approach::sync, Approach::hierarchical, Approach::combination}) {
      LearnerConfig lc;
      lc.classifier.type = row->type;
      lc.approach = approach;
      const SkillModel model = learn(box_set(), lc);
      ExecutorState s(model);
      const std::vector<double> starts = {0.0, 0.5};
      reset(model, s, starts);
      const Demonstration& d = box_set().demos[0];
      long switches = 0;
      test::g_allocations = 0;
      test::g_counting = true;
      for (int i = 0; i < d.num_samples(); ++i) {
        step(model, s, d.t[i], d.F.col(i).data(), static_cast<int>(d.F.rows()));
        for (const auto& f : s.flows) switches += f.switched ? 1 : 0;
      }
      reset(model, s, starts);
      test::g_counting = false;
      EXPECT_EQ(test::g_allocations.load(), 0) << row->name << " " << to_string(approach);
      EXPECT_GE(switches, 5) << row->name << " " << to_string(approach);
    }
  }
#endif
}

}  // namespace
}  // namespace seqsync
