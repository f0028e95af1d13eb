#include "seqsync/eval/evaluate.hpp"

#include <gtest/gtest.h>

#include <set>

#include "../test_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/eval/results_json.hpp"

namespace seqsync::eval {
namespace {

#ifdef SEQSYNC_SANITIZED
constexpr int kTrials = 2;
#else
constexpr int kTrials = 10;
#endif

// The thesis's claim on the box scene: sync reproduces the task; over 10 trials the 95% Wilson
// interval must reach 95% (9 or more successes), and no SP ever switches on two ticks.
TEST(Evaluate, SyncSucceedsOnTheBoxSceneAndKeepsItsSyncPoints) {
  EvalConfig config;
  config.trials = kTrials;
  config.approaches = {"sync", "implicit"};
  config.seed = 11;
  const EvalResult r = evaluate(config);
  const ApproachSummary& sync = r.approaches.at("sync");
  EXPECT_EQ(sync.trials, kTrials);
  EXPECT_GE(wilson95(sync.successes, sync.trials).second, 0.95) << sync.successes << "/" << sync.trials;
  EXPECT_EQ(sync.error_cases.async_sync_point, 0);
  for (const TrialRun& run : r.runs) {
    if (run.approach != "sync") continue;
    EXPECT_EQ(run.error_cases.async_sync_point, 0) << "trial " << run.trial;
    for (const auto& g : run.sync_gaps)
      if (g) {
        EXPECT_EQ(*g, 0) << "trial " << run.trial;
      }
  }
  EXPECT_EQ(r.approaches.at("implicit").trials, kTrials);
}

TEST(Evaluate, SimpleSceneKeepsAboveHeadOnOneTickInBothStartOrders) {
  EvalConfig config;
  config.scene = "simple";
  config.trials = kTrials >= 4 ? 4 : 2;
  config.approaches = {"sync"};
  const EvalResult r = evaluate(config);
  std::set<int> late_flows;
  for (const TrialRun& run : r.runs) {
    ASSERT_EQ(run.sync_gaps.size(), 1u);
    ASSERT_TRUE(run.sync_gaps[0].has_value()) << "trial " << run.trial;
    EXPECT_EQ(*run.sync_gaps[0], 0);
    late_flows.insert(run.start_offsets[0] > 0.0 ? 0 : 1);
  }
  EXPECT_EQ(late_flows.size(), 2u);  // both start orders
}

TEST(Evaluate, ResultDependsOnlyOnTheSeed) {
  EvalConfig config;
  config.trials = 2;
  config.approaches = {"sync", "local"};
  config.threads = 1;
  const EvalResult a = evaluate(config);
  config.threads = 2;
  const EvalResult b = evaluate(config);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (size_t i = 0; i < a.runs.size(); ++i) {
    EXPECT_EQ(a.runs[i].success, b.runs[i].success);
    EXPECT_EQ(a.runs[i].time, b.runs[i].time);
    EXPECT_EQ(a.runs[i].start_offsets, b.runs[i].start_offsets);
  }
}

// A trial run again (for the report's pictures of a failure) is the very run of the evaluation:
// local fails on the simple task in most trials, sync succeeds.
TEST(Evaluate, RerunTrialRepeatsTheEvaluatedRun) {
  EvalConfig config;
  config.scene = "simple";
  config.trials = 2;
  config.approaches = {"sync", "local"};
  config.teacher = sim::TeacherKind::human;
  const EvalResult r = evaluate(config);
  const auto scene = sim::SceneModel::load("simple");
  sim::Simulation simulation(scene);
  for (const TrialRun& run : r.runs) {
    int switches = 0;
    const ReproduceRun again = rerun_trial(config, run.trial, run.approach, simulation,
                                           [&](const sim::Simulation&, const std::string&) { ++switches; });
    EXPECT_EQ(again.outcome.success(), run.success) << run.approach << " " << run.trial;
    EXPECT_EQ(failure_reason(again), run.reason);
    EXPECT_EQ(again.outcome.time, run.time);
    EXPECT_GT(switches, 0);
  }
  EXPECT_THROW(rerun_trial(config, 2, "sync", simulation), ConfigError);
  EXPECT_THROW(rerun_trial(config, 0, "implicit", simulation), ConfigError);
}

// The teacher and the labelling of an evaluation are part of its result (eval --json).
TEST(Evaluate, TeacherAndLabellingAreRecorded) {
  EvalConfig config;
  config.scene = "simple";
  config.trials = 2;
  config.approaches = {"sync"};
  config.teacher = sim::TeacherKind::human;
  config.thesis_labelling = true;
  const nlohmann::json j = eval_json(evaluate(config));
  EXPECT_EQ(j.at("teacher"), "human");
  EXPECT_EQ(j.at("labelling"), "thesis");
  EXPECT_EQ(j.at("approaches").at("sync").at("trials"), 2);
  config.teacher = sim::TeacherKind::scripted;
  config.thesis_labelling = false;
  config.trials = 1;
  const nlohmann::json k = eval_json(evaluate(config));
  EXPECT_EQ(k.at("teacher"), "scripted");
  EXPECT_EQ(k.at("labelling"), "seqsync");
}

TEST(Evaluate, ConfigIsChecked) {
  EvalConfig config;
  config.approaches = {"sync", "magic"};
  EXPECT_NE(check(config).find("unknown approach 'magic'"), std::string::npos);
  EXPECT_THROW(evaluate(config), ConfigError);
  config = EvalConfig{};
  config.trials = 0;
  EXPECT_NE(check(config), "");
  // Every listed name is an approach; the default list is the thesis's comparison.
  config = EvalConfig{};
  config.approaches = approach_names();
  EXPECT_EQ(check(config), "");
  LearnerConfig lc;
  ASSERT_TRUE(approach_config("combination", lc));
  EXPECT_EQ(lc.approach, Approach::combination);
  ASSERT_TRUE(approach_config("hierarchical", lc));
  EXPECT_EQ(lc.approach, Approach::hierarchical);
  ASSERT_TRUE(approach_config("mixed-noorder", lc));
  EXPECT_EQ(lc.approach, Approach::mixed);
  EXPECT_FALSE(lc.order_constraints);
  ASSERT_TRUE(approach_config("mixed", lc));
  EXPECT_TRUE(lc.order_constraints);
  EXPECT_EQ(EvalConfig{}.approaches,
            (std::vector<std::string>{"sync", "sync-noorder", "sync-nogate", "implicit", "local", "hierarchical"}));
}

// Faults through the evaluation (issue 15): every trial's reproductions get them; the summaries
// count sync-group violations (none with the joint gate) and trials with a stalled flow, and
// results.json says which faults ran. A blocked partner stalls the other flow in every trial.
TEST(Evaluate, FaultsRunInEveryTrialAndAreCounted) {
  EvalConfig config;
  config.scene = "simple";
  config.trials = 2;
  config.demos = 4;
  config.approaches = {"sync"};
  config.faults = {"block:right:0:20"};
  const EvalResult r = evaluate(config);
  const ApproachSummary& sync = r.approaches.at("sync");
  EXPECT_EQ(sync.sync_group_violations, 0);
  EXPECT_EQ(sync.stalled_trials, config.trials);
  const nlohmann::json j = eval_json(r);
  EXPECT_EQ(j.at("faults"), nlohmann::json::array({"block:right:0:20"}));
  EXPECT_EQ(j.at("approaches").at("sync").at("stalled_trials"), config.trials);
  EXPECT_EQ(j.at("approaches").at("sync").at("sync_group_violations"), 0);

  config.faults = {"block:nobody:0:20"};
  EXPECT_THROW(evaluate(config), ConfigError);  // before the first trial
}

}  // namespace
}  // namespace seqsync::eval
