#include "seqsync/teach/kinematic_teacher.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

#include "../test_util.hpp"
#include "seqsync/sequence/sequence_graph.hpp"
#include "seqsync/sync/sync_points.hpp"

namespace seqsync {
namespace {

using seqsync::test::mp_order;

// Every MP onset of flow c in demonstration d: (MP name, first sample), in time order. Computed
// from the labels alone, independently of the sequence graphs.
std::vector<std::pair<std::string, int>> onsets(const DemoSet& set, const Demonstration& d, int c) {
  std::vector<std::pair<std::string, int>> out;
  for (int i = 0; i < d.num_samples(); ++i)
    if (i == 0 || d.labels[c][i] != d.labels[c][i - 1]) out.push_back({set.mp_names[c][d.labels[c][i]], i});
  return out;
}

// The first samples of the MP `mp` in flow c of demonstration d.
std::vector<int> onsets_of(const DemoSet& set, const Demonstration& d, int c, const std::string& mp) {
  std::vector<int> out;
  for (const auto& [name, i] : onsets(set, d, c))
    if (name == mp) out.push_back(i);
  return out;
}

KinematicTeacherConfig sawing(std::uint64_t seed, int demonstrations = 20) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::sawing;
  config.seed = seed;
  config.demonstrations = demonstrations;
  return config;
}

KinematicTeacherConfig box_variants(std::uint64_t seed, int demonstrations = 20) {
  KinematicTeacherConfig config;
  config.variants = true;
  config.seed = seed;
  config.demonstrations = demonstrations;
  return config;
}

TEST(KinematicTeacher, BoxTaskFollowsTheThesisScript) {
  KinematicTeacherConfig config;
  config.demonstrations = 5;
  const DemoSet set = teach_kinematic(config);
  ASSERT_EQ(set.demos.size(), 5u);
  EXPECT_EQ(set.task.flows[0].name, "wam");
  EXPECT_EQ(set.task.flows[1].name, "schunk");
  for (const auto& d : set.demos) {
    EXPECT_EQ(mp_order(set, d, 0), (std::vector<std::string>{"Init", "Push", "Lift", "MoveLeft", "LetGo"}));
    EXPECT_EQ(mp_order(set, d, 1), (std::vector<std::string>{"Init", "Lift", "MoveLeft", "LetGo"}));
  }
  // Lift, MoveLeft and LetGo start on the same sample in both flows.
  const auto graphs = build_sequence_graphs(set);
  for (const char* name : {"Lift", "MoveLeft", "LetGo"}) {
    const Transition* a = nullptr;
    const Transition* b = nullptr;
    for (const auto& t : graphs[0].transitions)
      if (graphs[0].mp_names[t.id.to] == name) a = &t;
    for (const auto& t : graphs[1].transitions)
      if (graphs[1].mp_names[t.id.to] == name) b = &t;
    ASSERT_TRUE(a && b);
    for (int m = 0; m < 5; ++m) EXPECT_EQ(a->in_demo(m)[0].sample, b->in_demo(m)[0].sample) << name;
  }
  // Contacts are 0/1 and the box rises while carried.
  const auto& d = set.demos[0];
  for (int i = 0; i < d.num_samples(); ++i) {
    EXPECT_TRUE(d.F(9, i) == 0.0 || d.F(9, i) == 1.0);
    EXPECT_TRUE(d.F(10, i) == 0.0 || d.F(10, i) == 1.0);
  }
  EXPECT_GT(d.F.row(8).maxCoeff() - d.F(8, 0), 0.25);
}

TEST(KinematicTeacher, SimpleTaskAlternatesTheFirstHand) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::simple;
  config.demonstrations = 4;
  const DemoSet set = teach_kinematic(config);
  const auto graphs = build_sequence_graphs(set);
  const Transition* left = graphs[0].find({0, 0, 1});
  const Transition* right = graphs[1].find({1, 0, 1});
  ASSERT_TRUE(left && right);
  for (int m = 0; m < 4; ++m) {
    const bool left_first = left->in_demo(m)[0].time < right->in_demo(m)[0].time;
    EXPECT_EQ(left_first, m % 2 == 0);
  }
}

TEST(KinematicTeacher, SeedDeterminesTheSet) {
  KinematicTeacherConfig config;
  config.demonstrations = 2;
  const DemoSet a = teach_kinematic(config);
  const DemoSet b = teach_kinematic(config);
  EXPECT_EQ(content_hash(a), content_hash(b));
  config.seed = 2;
  EXPECT_NE(content_hash(teach_kinematic(config)), content_hash(a));
}

TEST(KinematicTeacher, ConfigIsChecked) {
  KinematicTeacherConfig config;
  EXPECT_EQ(check(config), "");
  config.demonstrations = 0;
  EXPECT_NE(check(config), "");
  config.demonstrations = 1;
  config.rate_hz = 0;
  EXPECT_NE(check(config), "");
  config.rate_hz = 50;
  config.regrasp_probability = 1.5;
  EXPECT_NE(check(config), "");
  config.regrasp_probability = 0.3;
  config.cut_short_probability = -0.1;
  EXPECT_NE(check(config), "");
  config.cut_short_probability = 0.15;
  config.variants = true;
  EXPECT_EQ(check(config), "");
  for (KinematicTask task : {KinematicTask::simple, KinematicTask::sawing}) {
    config.task = task;
    EXPECT_NE(check(config).find("box task only"), std::string::npos) << check(config);
  }
}

TEST(KinematicTeacher, TaskTableNamesEveryTask) {
  std::set<std::string> names, set_names;
  for (const auto& info : kinematic_tasks()) {
    EXPECT_EQ(find_kinematic_task(info.name), &info);
    EXPECT_EQ(&kinematic_task_info(info.task), &info);
    names.insert(info.name);
    KinematicTeacherConfig config;
    config.task = info.task;
    config.demonstrations = 1;
    EXPECT_EQ(teach_kinematic(config).task.name, info.set_name);
    set_names.insert(info.set_name);
  }
  EXPECT_EQ(names, (std::set<std::string>{"box", "simple", "sawing"}));
  EXPECT_EQ(set_names.size(), 3u);
  EXPECT_EQ(find_kinematic_task("bogus"), nullptr);
}

// The box and simple sets are those of the teacher before the sawing task and the variants existed:
// content hashes computed with that code (seeds 1, 2, 7 at 50 and 20 Hz, 8 demonstrations).
TEST(KinematicTeacher, BoxAndSimpleSetsAreUnchanged) {
  struct Reference {
    KinematicTask task;
    std::uint64_t seed;
    double rate_hz;
    std::uint64_t hash;
  };
  const Reference references[] = {
      {KinematicTask::box, 1, 50, 0x29a3c7ceebae685bULL},    {KinematicTask::box, 1, 20, 0x25f8f605cfebd164ULL},
      {KinematicTask::box, 2, 50, 0xf6676473291fad8fULL},    {KinematicTask::box, 2, 20, 0xb3efcb6799985b73ULL},
      {KinematicTask::box, 7, 50, 0x9eb91ecc5dd891ccULL},    {KinematicTask::box, 7, 20, 0x90247066ef5132bcULL},
      {KinematicTask::simple, 1, 50, 0x0bfab560c35b7fb8ULL}, {KinematicTask::simple, 1, 20, 0x03b3320f38d49e8eULL},
      {KinematicTask::simple, 2, 50, 0xf1aec18e19fe3eefULL}, {KinematicTask::simple, 2, 20, 0x21e5b4cda5b0868aULL},
      {KinematicTask::simple, 7, 50, 0x652044562427b85aULL}, {KinematicTask::simple, 7, 20, 0x77b4ad95936f6bc1ULL},
  };
  for (const Reference& r : references) {
    KinematicTeacherConfig config;
    config.task = r.task;
    config.seed = r.seed;
    config.rate_hz = r.rate_hz;
    EXPECT_EQ(content_hash(teach_kinematic(config)), r.hash)
        << kinematic_task_info(r.task).name << " seed " << r.seed << " at " << r.rate_hz << " Hz";
  }
  // Without variants their probabilities change nothing.
  KinematicTeacherConfig config;
  config.regrasp_probability = 0.9;
  config.cut_short_probability = 0.9;
  EXPECT_EQ(content_hash(teach_kinematic(config)), 0x29a3c7ceebae685bULL);
}

TEST(KinematicTeacher, SawingTaskLayout) {
  const DemoSet set = teach_kinematic(sawing(1, 2));
  EXPECT_EQ(set.task.name, "sawing_kinematic");
  EXPECT_EQ(set.task.features,
            (std::vector<std::string>{"right.x", "right.y", "right.z", "left.x", "left.y", "left.z", "saw.x", "saw.y",
                                      "saw.z", "saw.depth", "right.contact", "left.contact"}));
  ASSERT_EQ(set.task.flows.size(), 2u);
  EXPECT_EQ(set.task.flows[0].name, "right");
  EXPECT_EQ(set.task.flows[0].controls, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(set.task.flows[0].contacts, (std::vector<int>{10}));
  EXPECT_EQ(set.task.flows[1].name, "left");
  EXPECT_EQ(set.task.flows[1].controls, (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(set.task.flows[1].contacts, (std::vector<int>{11}));
  EXPECT_EQ(content_hash(set), content_hash(teach_kinematic(sawing(1, 2))));
  EXPECT_NE(content_hash(set), content_hash(teach_kinematic(sawing(2, 2))));
}

// Init, Grasp, (Push, Pull) 2 to 5 times, Release in both flows; the number of strokes varies.
TEST(KinematicTeacher, SawingStrokesTwoToFiveTimes) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const DemoSet set = teach_kinematic(sawing(seed));
    std::set<int> counts;
    for (const auto& d : set.demos) {
      for (int c = 0; c < 2; ++c) {
        const auto order = mp_order(set, d, c);
        ASSERT_GE(order.size(), 5u);
        EXPECT_EQ(order[0], "Init");
        EXPECT_EQ(order[1], "Grasp");
        EXPECT_EQ(order.back(), "Release");
        const int strokes = static_cast<int>(order.size() - 3) / 2;
        EXPECT_EQ(order.size(), 3u + 2u * strokes) << d.name;
        for (int j = 0; j < strokes; ++j) {
          EXPECT_EQ(order[2 + 2 * j], "Push") << d.name;
          EXPECT_EQ(order[3 + 2 * j], "Pull") << d.name;
        }
        EXPECT_GE(strokes, 2) << "seed " << seed << " " << d.name;
        EXPECT_LE(strokes, 5) << "seed " << seed << " " << d.name;
        counts.insert(strokes);
      }
    }
    EXPECT_GE(counts.size(), 3u) << "seed " << seed;
  }
}

// Push and Pull start on the same sample in both flows, at least 1.2 s apart; Release does not.
TEST(KinematicTeacher, SawingStrokesAreSimultaneousAndReleaseIsNot) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const DemoSet set = teach_kinematic(sawing(seed));
    for (const auto& d : set.demos) {
      for (const char* mp : {"Push", "Pull"})
        EXPECT_EQ(onsets_of(set, d, 0, mp), onsets_of(set, d, 1, mp)) << mp << " seed " << seed << " " << d.name;
      std::vector<int> switches;
      for (const auto& [name, i] : onsets(set, d, 0))
        if (name == "Push" || name == "Pull") switches.push_back(i);
      for (size_t k = 1; k < switches.size(); ++k)
        EXPECT_GE(d.t[switches[k]] - d.t[switches[k - 1]], 1.2 - 1.5 / set.task.rate_hz) << d.name;
      const auto right = onsets_of(set, d, 0, "Release"), left = onsets_of(set, d, 1, "Release");
      ASSERT_EQ(right.size(), 1u);
      ASSERT_EQ(left.size(), 1u);
      EXPECT_NE(right[0], left[0]) << "seed " << seed << " " << d.name;
    }
  }
  // What the synchronisation-point analysis makes of it: each stroke switch (a loop: one
  // transition with several occurrences per demonstration) is one SP with support 1; the Grasp
  // and Release onsets are not.
  const DemoSet set = teach_kinematic(sawing(3));
  const auto graphs = build_sequence_graphs(set);
  const SyncAnalysis analysis = find_sync_points(graphs, static_cast<int>(set.demos.size()), SyncConfig{});
  int same_stroke_sps = 0;
  for (const auto& p : analysis.pairs) {
    const std::string a_to = graphs[0].mp_names[p.a.to], b_to = graphs[1].mp_names[p.b.to];
    const bool same_switch = !p.a.is_start() && !p.b.is_start() && a_to == b_to &&
                             graphs[0].mp_names[p.a.from] == graphs[1].mp_names[p.b.from];
    if (same_switch && (a_to == "Push" || a_to == "Pull")) {
      EXPECT_TRUE(p.sync) << graphs[0].mp_names[p.a.from] << " -> " << a_to;
      EXPECT_DOUBLE_EQ(p.support, 1.0);
      ++same_stroke_sps;
    } else {
      EXPECT_FALSE(p.sync) << graphs[0].mp_names[p.a.to] << " / " << b_to;
    }
  }
  // Grasp -> Push, Push -> Pull and Pull -> Push.
  EXPECT_EQ(same_stroke_sps, 3);
  EXPECT_EQ(analysis.sync_points.size(), 3u);
}

// The depth (with the default sensor noise) stays below the 30 mm target until the last stroke
// starts and passes it during that stroke; it never decreases by more than the noise.
TEST(KinematicTeacher, SawingDepthPassesTheTargetInTheLastStrokeOnly) {
  constexpr double kTarget = 0.03;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const DemoSet set = teach_kinematic(sawing(seed));
    for (const auto& d : set.demos) {
      const int last_push = onsets_of(set, d, 0, "Push").back();
      const int release = std::min(onsets_of(set, d, 0, "Release")[0], onsets_of(set, d, 1, "Release")[0]);
      const auto depth = d.F.row(9);
      EXPECT_LT(depth.head(last_push).maxCoeff(), kTarget) << "seed " << seed << " " << d.name;
      EXPECT_GT(depth.segment(last_push, release - last_push).maxCoeff(), kTarget) << "seed " << seed << " " << d.name;
      EXPECT_GT(depth.tail(10).minCoeff(), kTarget) << "seed " << seed << " " << d.name;
      EXPECT_LT(depth.maxCoeff(), 0.05);
    }
  }
}

// The hands hold the saw (contact 1) from reaching their handles, before the first Push, until
// Release; the saw travels about 0.25 m forward in a Push and comes back in the Pull.
TEST(KinematicTeacher, SawingHandsHoldTheSawThroughTheStrokes) {
  const DemoSet set = teach_kinematic(sawing(2, 6));
  for (const auto& d : set.demos) {
    for (int c = 0; c < 2; ++c) {
      const int contact = set.task.flows[c].contacts[0];
      const int grasp = onsets_of(set, d, c, "Grasp")[0];
      const int first_push = onsets_of(set, d, c, "Push")[0];
      const int release = onsets_of(set, d, c, "Release")[0];
      EXPECT_EQ(d.F.row(contact).head(grasp).maxCoeff(), 0.0) << d.name;
      EXPECT_EQ(d.F(contact, first_push - 1), 1.0) << d.name << ": the hand is not at its handle when Push starts";
      EXPECT_EQ(d.F.row(contact).segment(first_push, release - first_push).minCoeff(), 1.0) << d.name;
      EXPECT_EQ(d.F.row(contact).tail(d.num_samples() - release).maxCoeff(), 0.0) << d.name;
    }
    const int push = onsets_of(set, d, 0, "Push")[0], pull = onsets_of(set, d, 0, "Pull")[0];
    const int next = onsets_of(set, d, 0, "Push")[1];
    EXPECT_NEAR(d.F(6, pull) - d.F(6, push), 0.25, 0.02) << d.name;
    EXPECT_NEAR(d.F(6, next) - d.F(6, push), 0.0, 0.02) << d.name;
  }
}

// With variants: some demonstrations Regrasp (Push -> Regrasp -> Lift in the wam, the schunk waits
// in Init), Lift stays simultaneous, and some recordings (never the first two) end in MoveLeft.
TEST(KinematicTeacher, BoxVariantsRegraspAndCutShort) {
  int demos = 0, regrasps = 0, cut_short = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const DemoSet set = teach_kinematic(box_variants(seed));
    int with = 0, without = 0;
    for (size_t m = 0; m < set.demos.size(); ++m) {
      const auto& d = set.demos[m];
      auto wam = mp_order(set, d, 0), schunk = mp_order(set, d, 1);
      const bool regrasp = wam.size() > 2 && wam[2] == "Regrasp";
      (regrasp ? with : without)++;
      const bool complete = wam.back() == "LetGo";
      if (!complete) {
        EXPECT_GE(m, 2u) << "seed " << seed << ": the first two demonstrations are never cut short";
        ++cut_short;
        EXPECT_EQ(wam.back(), "MoveLeft") << d.name;
        wam.push_back("LetGo");
        schunk.push_back("LetGo");
      }
      const std::vector<std::string> expected_wam =
          regrasp ? std::vector<std::string>{"Init", "Push", "Regrasp", "Lift", "MoveLeft", "LetGo"}
                  : std::vector<std::string>{"Init", "Push", "Lift", "MoveLeft", "LetGo"};
      EXPECT_EQ(wam, expected_wam) << "seed " << seed << " " << d.name;
      EXPECT_EQ(schunk, (std::vector<std::string>{"Init", "Lift", "MoveLeft", "LetGo"})) << d.name;
      EXPECT_EQ(onsets_of(set, d, 0, "Lift"), onsets_of(set, d, 1, "Lift")) << "seed " << seed << " " << d.name;
      EXPECT_EQ(onsets_of(set, d, 0, "MoveLeft"), onsets_of(set, d, 1, "MoveLeft")) << d.name;
      EXPECT_EQ(onsets_of(set, d, 0, "LetGo"), onsets_of(set, d, 1, "LetGo")) << d.name;
      if (regrasp) {
        // The wam lets go of the box and takes it again; the box stays against the schunk.
        const int begin = onsets_of(set, d, 0, "Regrasp")[0], end = onsets_of(set, d, 0, "Lift")[0];
        const double seconds = d.t[end] - d.t[begin];
        EXPECT_GE(seconds, 1.2 - 1.0 / set.task.rate_hz);
        EXPECT_LE(seconds, 2.0 + 1.0 / set.task.rate_hz);
        EXPECT_EQ(d.F.row(9).segment(begin, end - begin).minCoeff(), 0.0);
        EXPECT_EQ(d.F.row(10).segment(begin, end - begin).minCoeff(), 1.0);
        EXPECT_NEAR(d.F(6, end - 1), d.F(6, begin), 0.005);
        EXPECT_LT((d.F.col(end - 1).head(3) - d.F.col(begin - 1).head(3)).norm(), 0.008) << "back at the box";
      }
      ++demos;
      regrasps += regrasp;
    }
    EXPECT_GE(with, 1) << "seed " << seed;
    EXPECT_GE(without, 1) << "seed " << seed;
  }
  // The probabilities, statistically (200 demonstrations; 180 can be cut short).
  EXPECT_NEAR(regrasps / static_cast<double>(demos), 0.3, 0.1);
  EXPECT_NEAR(cut_short / 180.0, 0.15, 0.08);
  EXPECT_GT(cut_short, 0);
}

// Small sets have both kinds of demonstration too, and the variants are the seed's.
TEST(KinematicTeacher, BoxVariantsInSmallSetsAndDeterministic) {
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    const DemoSet set = teach_kinematic(box_variants(seed, 4));
    int with = 0;
    for (const auto& d : set.demos) with += !onsets_of(set, d, 0, "Regrasp").empty();
    EXPECT_GE(with, 1) << "seed " << seed;
    EXPECT_LE(with, 3) << "seed " << seed;
  }
  EXPECT_EQ(content_hash(teach_kinematic(box_variants(4))), content_hash(teach_kinematic(box_variants(4))));
  EXPECT_NE(content_hash(teach_kinematic(box_variants(4))), content_hash(teach_kinematic(box_variants(5))));
  // Probability 0 and no cut short: the set without variants.
  KinematicTeacherConfig none = box_variants(4);
  none.regrasp_probability = 0.0;
  none.cut_short_probability = 0.0;
  KinematicTeacherConfig plain = none;
  plain.variants = false;
  EXPECT_EQ(content_hash(teach_kinematic(none)), content_hash(teach_kinematic(plain)));
}

}  // namespace
}  // namespace seqsync
