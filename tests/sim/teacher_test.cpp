#include "seqsync/sim/teacher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "../file_util.hpp"
#include "../test_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/sequence/sequence_graph.hpp"
#include "seqsync/sync/sync_points.hpp"
#include "sim_test_util.hpp"

namespace seqsync::sim {
namespace {

using seqsync::test::mp_order;

// The onset time of `mp` in flow c of demonstration d (-1 if absent).
double onset(const DemoSet& set, const Demonstration& d, int c, const std::string& mp) {
  for (int i = 0; i < d.num_samples(); ++i)
    if (set.mp_names[c][d.labels[c][i]] == mp) return d.t[i];
  return -1.0;
}

TeacherConfig config(const std::string& scene, int demos, std::uint64_t seed) {
  TeacherConfig c;
  c.scene = load_scene(scene);
  c.demonstrations = demos;
  c.seed = seed;
  return c;
}

// "Flow: From -> To" of every synchronisation point.
std::set<std::string> sync_point_names(const DemoSet& set) {
  const auto graphs = build_sequence_graphs(set);
  const SyncAnalysis an = find_sync_points(graphs, static_cast<int>(set.demos.size()), SyncConfig{});
  std::set<std::string> names;
  for (const auto& [a, b] : an.sync_points)
    names.insert(graphs[a.flow].mp_names[a.to] + "-" + graphs[b.flow].mp_names[b.to]);
  // Every other pair fails a threshold.
  for (const auto& p : an.pairs)
    if (!p.sync && !(p.a.is_start() && p.b.is_start())) {
      EXPECT_TRUE(std::abs(p.mean) >= 0.5 || p.variance >= 0.3)
          << graphs[p.a.flow].describe(p.a) << " / " << graphs[p.b.flow].describe(p.b);
    }
  return names;
}

TEST(BoxTeacher, EveryScriptedDemonstrationSucceedsOver20Seeds) {
  const int seeds = test::trials(20, 6);
  int successes = 0;
  for (int s = 1; s <= seeds; ++s) {
    const TeacherRun run = teach(config("box", 1, static_cast<std::uint64_t>(s)));
    const Outcome& o = run.outcomes[0];
    EXPECT_TRUE(o.success()) << "seed " << s << ": " << o.reason << " " << o.detail;
    successes += o.success();
    const Demonstration& d = run.set.demos[0];
    EXPECT_LE(d.t[d.num_samples() - 1], 30.0);
  }
  EXPECT_EQ(successes, seeds);
}

// The handover scene with its scene file edited: each `first` replaced by its `second`.
std::shared_ptr<const SceneModel> edited_handover(const std::vector<std::pair<std::string, std::string>>& edits) {
  const std::filesystem::path file = std::filesystem::path(SEQSYNC_MODELS_SOURCE_DIR) / "handover.json";
  std::string text = seqsync::test::read(file);
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return SceneModel::load(parse_scene_text(text, file));
}

TEST(HandoverTeacher, EveryScriptedDemonstrationSucceeds) {
  const int seeds = test::trials(10, 3);
  TeacherConfig c = config("handover", 1, 1);
  for (int s = 1; s <= seeds; ++s) {
    c.seed = static_cast<std::uint64_t>(s);
    const TeacherRun run = teach(c);
    const Outcome& o = run.outcomes[0];
    EXPECT_TRUE(o.success()) << "seed " << s << ": " << o.reason << " " << o.detail;
    // The giver lets go only after the receiver has started its grasp (an order, not a sync point).
    const Demonstration& d = run.set.demos[0];
    EXPECT_GT(onset(run.set, d, 0, "Release"), onset(run.set, d, 1, "Grasp") + 0.3) << "seed " << s;
  }
  EXPECT_TRUE(c.scene->spec().sync_points.empty());
}

// The order matters: a giver that lets go 0.3 s before the receiver closes its grasp (the two
// steps' conditions swapped, data only) drops the block (measured: 10 of 10, docs/simulation.md).
TEST(HandoverTeacher, ReleasingBeforeTheReceiverGraspsDropsTheBlock) {
  const std::string both_there =
      "{\"all\": [{\"reached\": \"giver.Bring\", \"hand_speed\": 0.02}, {\"reached\": \"receiver.Approach\", "
      "\"hand_speed\": 0.02}]}";
  TeacherConfig c = config("handover", 1, 1);
  c.scene =
      edited_handover({{"{\"mp\": \"Release\", \"when\": {\"all\": [{\"started\": \"receiver.Grasp\"}, {\"reached\": "
                        "\"receiver.Grasp\", \"hand_speed\": 0.02}, {\"contact\": [\"receiver_hand\", \"block\"]}]}, "
                        "\"wait\": [0.3, 1.5]}",
                        "{\"mp\": \"Release\", \"when\": " + both_there + ", \"wait\": [0.3, 1.0]}"},
                       {"{\"mp\": \"Grasp\", \"when\": " + both_there + ", \"wait\": [0.3, 1.0]}",
                        "{\"mp\": \"Grasp\", \"when\": {\"started\": \"giver.Release\"}, \"wait\": [0.3, 0.3]}"}});
  const int trials = test::trials(10, 3);
  int dropped = 0;
  for (int s = 1; s <= trials; ++s) {
    c.seed = static_cast<std::uint64_t>(s);
    const Outcome o = teach(c).outcomes[0];
    dropped += o.reason == "object_dropped";
  }
  EXPECT_GE(dropped, (trials * 7 + 9) / 10) << dropped << " of " << trials;
}

TEST(BoxTeacher, DemonstrationsFollowTheThesisScript) {
  const TeacherRun run = teach(config("box", 3, 7));
  const DemoSet& set = run.set;
  ASSERT_EQ(set.demos.size(), 3u);
  EXPECT_EQ(set.demos[0].name, "demo_01.csv");
  EXPECT_EQ(set.demos[2].name, "demo_03.csv");
  EXPECT_EQ(set.task.rate_hz, 100.0);
  for (const auto& d : set.demos) {
    EXPECT_EQ(mp_order(set, d, 0), (std::vector<std::string>{"Init", "Push", "Lift", "MoveLeft", "LetGo"}));
    EXPECT_EQ(mp_order(set, d, 1), (std::vector<std::string>{"Init", "Lift", "MoveLeft", "LetGo"}));
    // Recorded at the control rate.
    for (int i = 1; i < d.num_samples(); ++i) ASSERT_NEAR(d.t[i] - d.t[i - 1], 0.01, 1e-12);
    // Lift, MoveLeft and LetGo switch on the same tick in both arms.
    for (const char* mp : {"Lift", "MoveLeft", "LetGo"}) EXPECT_EQ(onset(set, d, 0, mp), onset(set, d, 1, mp)) << mp;
    // Contacts are 0/1; the wam touches the box while pushing, both while carrying.
    const int wam_c = 9, schunk_c = 10;
    for (int i = 0; i < d.num_samples(); ++i) {
      ASSERT_TRUE(d.F(wam_c, i) == 0.0 || d.F(wam_c, i) == 1.0);
      ASSERT_TRUE(d.F(schunk_c, i) == 0.0 || d.F(schunk_c, i) == 1.0);
    }
    const int mid_lift = static_cast<int>(std::lround((onset(set, d, 0, "MoveLeft") - 0.05) * 100.0));
    EXPECT_EQ(d.F(wam_c, mid_lift), 1.0);
    EXPECT_EQ(d.F(schunk_c, mid_lift), 1.0);
    EXPECT_EQ(d.F(wam_c, 0), 0.0);
    // The box ends in the drawer, below and to the left of its start.
    EXPECT_LT(d.F(6, d.num_samples() - 1), -0.35);
    EXPECT_LT(d.F(8, d.num_samples() - 1), 0.6);
  }
  for (const auto& o : run.outcomes) EXPECT_TRUE(o.success());
}

TEST(BoxTeacher, SyncPointsAreExactlyLiftMoveLeftLetGo) {
  const TeacherRun run = teach(config("box", 10, 1));
  EXPECT_EQ(sync_point_names(run.set), (std::set<std::string>{"Lift-Lift", "MoveLeft-MoveLeft", "LetGo-LetGo"}));
}

TEST(BoxTeacher, DesynchronisedMoveLeftDropsTheBoxInMostTrials) {
  // Thesis figs 5.9 and 5.11: one arm moves left, the other does not follow.
  const int n = test::trials(10, 3);
  for (int early : {0, 1}) {
    int failures = 0, drops = 0;
    for (int m = 0; m < n; ++m) {
      const Outcome o = run_trial(config("box", n, 21), m, {"MoveLeft", early, 0.5});
      failures += !o.success();
      drops += o.reason == "dropped_on_floor" || o.reason == "left_on_table" || o.reason == "outside_drawer";
    }
    EXPECT_GE(failures, (7 * n + 9) / 10) << (early == 0 ? "wam" : "schunk") << " early";
    EXPECT_EQ(drops, failures);  // the box falls, the arms do not jam
  }
  // The same trials in sync succeed.
  for (int m = 0; m < n; ++m) EXPECT_TRUE(run_trial(config("box", n, 21), m, {}).success());
}

TEST(BoxTeacher, LiftToleranceIsAsMeasured) {
  // docs/simulation.md: the grasp survives the wam lifting 0.3 s early, not 0.5 s; the schunk
  // lifting early (the box rides on its palm) survives 1 s.
  const int n = test::trials(6, 2);
  auto failures = [&](int early, double lead) {
    int f = 0;
    for (int m = 0; m < n; ++m) f += !run_trial(config("box", n, 33), m, {"Lift", early, lead}).success();
    return f;
  };
  EXPECT_EQ(failures(0, 0.3), 0);
  EXPECT_GE(failures(0, 0.5), n - n / 6);
  EXPECT_EQ(failures(1, 1.0), 0);
}

TEST(BoxTeacher, PerturbationsAreChecked) {
  EXPECT_THROW(run_trial(config("box", 1, 1), 0, {"Push", 0, 0.5}), ConfigError);  // the wam's alone
  EXPECT_THROW(run_trial(config("box", 1, 1), 0, {"Lift", 2, 0.5}), ConfigError);
  EXPECT_THROW(run_trial(config("box", 1, 1), 0, {"Lift", 0, -1.0}), ConfigError);
  EXPECT_TRUE(run_trial(config("simple", 1, 1), 0, {"AboveHead", 1, 0.0}).success());
}

TEST(SimpleTeacher, TwoVariationsInTheThesisOrder) {
  const TeacherRun run = teach(config("simple", 4, 3));
  const DemoSet& set = run.set;
  for (size_t m = 0; m < set.demos.size(); ++m) {
    const auto& d = set.demos[m];
    EXPECT_TRUE(run.outcomes[m].success()) << run.outcomes[m].detail;
    EXPECT_LE(d.t[d.num_samples() - 1], 20.0);
    for (int c = 0; c < 2; ++c)
      EXPECT_EQ(mp_order(set, d, c), (std::vector<std::string>{"Init", "FrontOfChest", "AboveHead", "Sideways"}));
    const double left_chest = onset(set, d, 0, "FrontOfChest"), right_chest = onset(set, d, 1, "FrontOfChest");
    EXPECT_EQ(left_chest < right_chest, m % 2 == 0) << "even demonstrations start with the left hand";
    EXPECT_GT(std::abs(left_chest - right_chest), 1.0);  // the first hand waits for the second
    EXPECT_LE(std::abs(onset(set, d, 0, "AboveHead") - onset(set, d, 1, "AboveHead")), 0.0101);
    EXPECT_GT(onset(set, d, 0, "Sideways"), onset(set, d, 1, "Sideways") + 1.0);
  }
}

TEST(SimpleTeacher, SyncPointIsExactlyAboveHead) {
  const TeacherRun run = teach(config("simple", 10, 1));
  for (const auto& o : run.outcomes) EXPECT_TRUE(o.success()) << o.detail;
  EXPECT_EQ(sync_point_names(run.set), (std::set<std::string>{"AboveHead-AboveHead"}));
}

TEST(SimpleTeacher, HumanLikeScatterAndTiming) {
  // Goals scatter by millimetres and the movements differ between demonstrations.
  const TeacherRun run = teach(config("simple", 2, 9));
  const auto& a = run.set.demos[0];
  const auto& b = run.set.demos[1];
  const Eigen::Vector3d end_a = a.F.col(a.num_samples() - 1).head<3>(), end_b = b.F.col(b.num_samples() - 1).head<3>();
  const double scatter = (end_a - end_b).norm();
  EXPECT_GT(scatter, 1e-4);
  EXPECT_LT(scatter, 0.02);
  EXPECT_NE(a.num_samples(), b.num_samples());
}

TeacherConfig human(const std::string& scene, int demos, std::uint64_t seed) {
  TeacherConfig c = config(scene, demos, seed);
  c.kind = TeacherKind::human;
  return c;
}

// The human-like teacher: a follower starts a shared MP its own reaction time after the leader,
// so the start differences of the box's synchronised switches are the reaction times: log-normal
// with the scene's mean 66 ms and variance 0.003 s^2 (thesis table 5.1), capped at 0.3 s, on ticks.
TEST(HumanTeacher, SynchronisedSwitchesDifferByReactionTimes) {
  const int demos = test::trials(16, 6);
  const TeacherRun run = teach(human("box", demos, 3));
  const DemoSet& set = run.set;
  std::vector<double> lags;
  for (size_t m = 0; m < set.demos.size(); ++m) {
    EXPECT_TRUE(run.outcomes[m].success()) << run.outcomes[m].reason << " " << run.outcomes[m].detail;
    for (const char* mp : {"Lift", "MoveLeft", "LetGo"})
      lags.push_back(onset(set, set.demos[m], 1, mp) - onset(set, set.demos[m], 0, mp));
  }
  double mean = 0.0, var = 0.0;
  for (double l : lags) mean += l / static_cast<double>(lags.size());
  for (double l : lags) var += (l - mean) * (l - mean) / static_cast<double>(lags.size() - 1);
  for (double l : lags) {
    EXPECT_GE(l, -1e-9);        // the schunk follows the wam's start
    EXPECT_LE(l, 0.3 + 0.005);  // the cap, on the nearest tick
  }
  // A sample mean of n draws has a standard deviation of 55 ms / sqrt(n) (n = 48: 8 ms; 18: 13 ms).
  const double bound = 3.5 * 0.055 / std::sqrt(static_cast<double>(lags.size()));
  EXPECT_NEAR(mean, 0.066, bound);
  EXPECT_GT(var, 0.0005);
  EXPECT_LT(var, 0.009);
  // Not all on one tick, as with the scripted teacher.
  EXPECT_GT(std::set<double>(lags.begin(), lags.end()).size(), lags.size() / 4);
  // With these lags the box's synchronisation points are still the thesis's three.
  if (demos >= 10) {
    EXPECT_EQ(sync_point_names(set), (std::set<std::string>{"Lift-Lift", "MoveLeft-MoveLeft", "LetGo-LetGo"}));
  }
}

TEST(HumanTeacher, SimpleTaskKeepsItsSyncPointAndTheScriptedWaits) {
  const TeacherRun run = teach(human("simple", 10, 1));
  for (const auto& o : run.outcomes) EXPECT_TRUE(o.success()) << o.detail;
  EXPECT_EQ(sync_point_names(run.set), (std::set<std::string>{"AboveHead-AboveHead"}));
  // The AboveHead pairs now differ by a reaction time, not by nothing.
  int apart = 0;
  for (const auto& d : run.set.demos) apart += onset(run.set, d, 0, "AboveHead") != onset(run.set, d, 1, "AboveHead");
  EXPECT_GE(apart, 8);
  // The reaction times come from a stream of their own: the flow that goes first (variant m % 2)
  // starts FrontOfChest after the scripted teacher's wait plus its reaction (at most 0.3 s).
  const TeacherRun scripted = teach(config("simple", 10, 1));
  for (size_t m = 0; m < run.set.demos.size(); ++m) {
    const int first = static_cast<int>(m % 2);
    const double a = onset(run.set, run.set.demos[m], first, "FrontOfChest");
    const double b = onset(scripted.set, scripted.set.demos[m], first, "FrontOfChest");
    EXPECT_GE(a, b - 1e-9) << m;
    EXPECT_LE(a, b + 0.3 + 0.005) << m;
  }
}

TEST(HumanTeacher, KindsAndReactionTimesOfTheSceneFile) {
  const auto scene = load_scene("box");
  EXPECT_DOUBLE_EQ(scene->spec().teacher.reaction_mean, 0.066);
  EXPECT_DOUBLE_EQ(scene->spec().teacher.reaction_std, 0.055);
  TeacherKind k = TeacherKind::scripted;
  EXPECT_TRUE(parse_teacher_kind("human", k));
  EXPECT_EQ(k, TeacherKind::human);
  EXPECT_FALSE(parse_teacher_kind("robot", k));
  EXPECT_STREQ(to_string(TeacherKind::scripted), "scripted");
}

TEST(Teacher, SameSeedSameFilesDifferentSeedDifferentFiles) {
  for (const char* kind : {"box", "simple"}) {
    const TeacherRun a = teach(config(kind, 2, 5));
    const TeacherRun b = teach(config(kind, 2, 5));
    ASSERT_EQ(a.set.demos.size(), b.set.demos.size());
    EXPECT_EQ(task_to_json(a.set.task), task_to_json(b.set.task));
    for (size_t m = 0; m < a.set.demos.size(); ++m)
      EXPECT_EQ(demo_to_csv(a.set, a.set.demos[m]), demo_to_csv(b.set, b.set.demos[m]));
    const TeacherRun c = teach(config(kind, 2, 6));
    EXPECT_NE(demo_to_csv(a.set, a.set.demos[0]), demo_to_csv(c.set, c.set.demos[0]));
    // Demonstration m depends on (seed, m) only: a longer run starts with the same ones.
    const TeacherRun longer = teach(config(kind, 3, 5));
    EXPECT_EQ(demo_to_csv(a.set, a.set.demos[1]), demo_to_csv(longer.set, longer.set.demos[1]));
  }
}

TEST(Teacher, SceneMpsNameTheTasksMps) {
  const auto scene = load_scene("box");
  const auto& box = scene->spec().arms;
  ASSERT_EQ(box.size(), 2u);
  std::vector<std::string> wam, schunk;
  for (const auto& p : box[0].mps) wam.push_back(p.name);
  for (const auto& p : box[1].mps) schunk.push_back(p.name);
  EXPECT_EQ(wam, (std::vector<std::string>{"Init", "Push", "Lift", "MoveLeft", "LetGo"}));
  EXPECT_EQ(schunk, (std::vector<std::string>{"Init", "Lift", "MoveLeft", "LetGo"}));
  EXPECT_EQ(box[0].mps[0].frame, "box");
  EXPECT_EQ(box[0].mps[2].frame, kWorldFrame);
  // LetGo: the wam moves up, the schunk sideways.
  EXPECT_GT(box[0].mps[4].goal.z(), box[0].mps[3].goal.z() + 0.1);
  EXPECT_GT(box[1].mps[3].goal.x(), box[1].mps[2].goal.x() + 0.1);
  const auto simple_scene = load_scene("simple");
  const auto& simple = simple_scene->spec().arms;
  for (int c = 0; c < 2; ++c) {
    ASSERT_EQ(simple[c].mps.size(), 4u);
    EXPECT_EQ(simple[c].mps[2].name, "AboveHead");
  }
  // Mirror images.
  EXPECT_DOUBLE_EQ(simple[0].mps[3].goal.y(), -simple[1].mps[3].goal.y());
}

TEST(Teacher, SceneGoalsAreAValidGoalSetOfTheTask) {
  for (const char* kind : {"box", "simple", "handover"}) {
    const auto scene = load_scene(kind);
    const GoalSet goals = scene_goals(scene->spec());
    const Task task = scene_task(scene->spec(), 100.0);
    // The core's own parser accepts them for the task (flows, sizes, frames).
    const GoalSet parsed = parse_goals_json(goals_to_json(goals), "goals.json", &task);
    for (size_t c = 0; c < scene->spec().arms.size(); ++c)
      for (const auto& mp : scene->spec().arms[c].mps) {
        const MpGoal* g = parsed.find(task.flows[c].name, mp.name);
        ASSERT_NE(g, nullptr) << mp.name;
        EXPECT_EQ(g->frame, mp.frame);
        ASSERT_EQ(g->goal.size(), static_cast<Eigen::Index>(task.flows[c].controls.size()));
        EXPECT_LT((g->goal.head<3>() - mp.goal).norm(), 1e-12);
        if (g->goal.size() == 4) {
          EXPECT_EQ(g->goal[3], mp.grip ? 1.0 : 0.0);
        }
      }
  }
}

TEST(Teacher, ConfigIsChecked) {
  TeacherConfig c;
  EXPECT_EQ(check(c), "no scene");
  c.scene = load_scene("simple");
  EXPECT_EQ(check(c), "");
  c.demonstrations = 0;
  EXPECT_NE(check(c), "");
  EXPECT_THROW(teach(c), ConfigError);
  c.demonstrations = 1;
  c.control_rate_hz = 1000.0;
  EXPECT_NE(check(c), "");
  c.control_rate_hz = 100.0;
  c.max_duration = -1.0;
  EXPECT_NE(check(c), "");
}

}  // namespace
}  // namespace seqsync::sim
