// Synchronisation from real demonstrations: loops, partial support, variants, automatic thresholds
// (docs/synchronisation.md). Hand-worked examples and independent brute-force computations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "../test_util.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/sync/sync_points.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

SyncAnalysis analyse(const DemoSet& set, SyncConfig config = {}) {
  return find_sync_points(build_sequence_graphs(set), static_cast<int>(set.demos.size()), config);
}

int mp(const DemoSet& set, int flow, const std::string& name) {
  const auto& names = set.mp_names[flow];
  return static_cast<int>(std::find(names.begin(), names.end(), name) - names.begin());
}

std::vector<std::string> entered(const DemoSet& set, const SyncAnalysis& an) {
  std::vector<std::string> out;
  for (const auto& [a, b] : an.sync_points)
    out.push_back(set.mp_names[a.flow][a.to] + "=" + set.mp_names[b.flow][b.to]);
  return out;
}

// Global greedy matching by brute force: repeatedly the nearest unmatched pair (ties: lower i, then j).
std::vector<std::pair<int, int>> brute_force_match(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<bool> ua(a.size(), false), ub(b.size(), false);
  std::vector<std::pair<int, int>> out;
  for (;;) {
    int bi = -1, bj = -1;
    double best = 0.0;
    for (size_t i = 0; i < a.size(); ++i)
      for (size_t j = 0; j < b.size(); ++j) {
        if (ua[i] || ub[j]) continue;
        const double d = std::abs(a[i] - b[j]);
        if (bi < 0 || d < best) best = d, bi = static_cast<int>(i), bj = static_cast<int>(j);
      }
    if (bi < 0) break;
    ua[bi] = ub[bj] = true;
    out.emplace_back(bi, bj);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(MatchNearest, AgreesWithBruteForceOnRandomSets) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 10.0);
  std::uniform_int_distribution<int> count(0, 7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<double> a(count(rng)), b(count(rng));
    for (double& x : a) x = u(rng);
    for (double& x : b) x = u(rng);
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ASSERT_EQ(match_nearest(a, b), brute_force_match(a, b)) << "trial " << trial;
  }
}

TEST(MatchNearest, HandWorked) {
  // a: 1, 4, 9; b: 4.5, 8, 20. Nearest first: (4, 4.5) 0.5, then (9, 8) 1, then (1, 20) 19.
  EXPECT_EQ(match_nearest({1, 4, 9}, {4.5, 8, 20}), (std::vector<std::pair<int, int>>{{0, 2}, {1, 0}, {2, 1}}));
  EXPECT_TRUE(match_nearest({}, {1.0}).empty());
}

// A loop is one transition. Flow a strokes X Y X Y, flow b P Q P Q, 0.1 s apart (dt 0.1 s):
// demo 0: a switches X->Y at 1.0 and 3.0, b P->Q at 1.1 and 2.9; demo 1: a at 2.0, b at 2.2
// (one stroke). Matched pairs: -0.1, +0.1, -0.2: mean -1/15, variance 0.07/3 (as the thesis's
// hand-worked example, whose times these are rearranged into loops).
TEST(SyncLoops, RepeatingTransitionIsOneTransitionMatchedNearestFirst) {
  const DemoSet set = test::labelled_set(
      {"a", "b"}, {{"XXXXXXXXXXYYYYYYYYYYXXXXXXXXXXYYYYYYYYYY", "PPPPPPPPPPPQQQQQQQQQPPPPPPPPPQQQQQQQQQQQ"},
                   {"XXXXXXXXXXXXXXXXXXXXYYYYYYYYYYYYYYYYYYYY", "PPPPPPPPPPPPPPPPPPPPPPQQQQQQQQQQQQQQQQQQ"}});
  const auto graphs = build_sequence_graphs(set);
  const Transition* xy = graphs[0].find({0, 0, 1});
  ASSERT_NE(xy, nullptr);
  EXPECT_EQ(xy->occurrences.size(), 3u);
  EXPECT_EQ(xy->demonstrations, 2);
  EXPECT_EQ(xy->max_per_demo, 2);
  EXPECT_TRUE(xy->repeats());
  EXPECT_EQ(xy->in_demo(0).size(), 2u);
  const SyncAnalysis an = find_sync_points(graphs, 2, SyncConfig{});
  const TransitionPair* p = an.find({0, 0, 1}, {1, 0, 1});
  ASSERT_NE(p, nullptr);
  ASSERT_EQ(p->occurrences.size(), 3u);
  EXPECT_NEAR(p->mean, -1.0 / 15.0, 1e-12);
  EXPECT_NEAR(p->variance, 0.07 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(p->support, 1.0);
  EXPECT_TRUE(p->sync);
  EXPECT_EQ(p->occurrences[1].demo, 0);
  EXPECT_NEAR(p->occurrences[1].a, 3.0, 1e-12);
  EXPECT_NEAR(p->occurrences[1].b, 2.9, 1e-12);
  // Y->X and Q->P: 2.0 against 2.0 in demo 0 only, one demonstration: not enough support.
  EXPECT_EQ(an.group_of({0, 1, 0}), -1);
  // The loop's group has one joint switch per stroke: three.
  const int g = an.group_of({0, 0, 1});
  ASSERT_GE(g, 0);
  EXPECT_EQ(an.joint_switches[static_cast<size_t>(g)].size(), 3u);
}

// The sawing task: one SP per stroke transition (Push -> Pull, Pull -> Push) with support 1, and
// the first Push's entry; every occurrence matched, on the same sample in both hands.
TEST(SyncLoops, SawingHasOneSyncPointPerStrokeTransition) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    KinematicTeacherConfig config;
    config.task = KinematicTask::sawing;
    config.demonstrations = 6;
    config.seed = seed;
    const DemoSet set = teach_kinematic(config);
    const auto graphs = build_sequence_graphs(set);
    const SyncAnalysis an = find_sync_points(graphs, 6, SyncConfig{});
    std::vector<std::string> sps;
    for (const auto& [a, b] : an.sync_points) {
      const TransitionPair* p = an.find(a, b);
      sps.push_back(set.mp_names[0][a.from] + ">" + set.mp_names[0][a.to] + "=" + set.mp_names[1][b.from] + ">" +
                    set.mp_names[1][b.to]);
      EXPECT_DOUBLE_EQ(p->support, 1.0);
      EXPECT_EQ(p->occurrences.size(), graphs[0].find(a)->occurrences.size());
      for (const auto& o : p->occurrences) EXPECT_EQ(o.a_sample, o.b_sample);
    }
    std::sort(sps.begin(), sps.end());
    EXPECT_EQ(sps, (std::vector<std::string>{"Grasp>Push=Grasp>Push", "Pull>Push=Pull>Push", "Push>Pull=Push>Pull"}))
        << "seed " << seed;
    EXPECT_EQ(an.groups.size(), 3u);
  }
}

// A set where every transition occurs once in every demonstration gives the thesis's numbers.
TEST(SyncLoops, OncePerDemonstrationIsTheThesisRule) {
  KinematicTeacherConfig config;
  config.demonstrations = 6;
  const DemoSet set = teach_kinematic(config);
  const auto graphs = build_sequence_graphs(set);
  const SyncAnalysis an = analyse(set);
  SyncConfig thesis;
  thesis.min_support = 1.0;
  const SyncAnalysis an1 = analyse(set, thesis);
  ASSERT_EQ(an.pairs.size(), an1.pairs.size());
  for (size_t k = 0; k < an.pairs.size(); ++k) {
    const TransitionPair& p = an.pairs[k];
    // Independently: mean and variance (M-1) of the per-demonstration differences.
    const Transition* a = graphs[p.a.flow].find(p.a);
    const Transition* b = graphs[p.b.flow].find(p.b);
    std::vector<double> d;
    for (int m = 0; m < 6; ++m) d.push_back(a->in_demo(m)[0].time - b->in_demo(m)[0].time);
    double mean = 0.0, var = 0.0;
    for (double x : d) mean += x / 6.0;
    for (double x : d) var += (x - mean) * (x - mean) / 5.0;
    EXPECT_NEAR(p.mean, mean, 1e-12);
    EXPECT_NEAR(p.variance, var, 1e-12);
    EXPECT_DOUBLE_EQ(p.support, 1.0);
    EXPECT_FALSE(p.pooled);
    EXPECT_EQ(p.sync, an1.pairs[k].sync);
  }
  EXPECT_EQ(an.groups, an1.groups);
}

// Partial support: b's Q->R happens in 3 of 4 demonstrations, with a's Y->Z at the same time.
TEST(SyncSupport, PairMatchedInEnoughDemonstrationsIsASyncPoint) {
  const DemoSet set = test::labelled_set({"a", "b"},
                                         {{"XXXYYYYZZZ", "PPPPPPPRRR"},
                                          {"XXYYYYYYZZ", "PPPPPPPPRR"},
                                          {"XXXXYYZZZZ", "PPPPPPRRRR"},
                                          {"XXXYYYYYYY", "PPPPPPPPPP"}},
                                         1.0);
  const TransitionId yz{0, 1, 2}, pr{1, 0, 1};
  const SyncAnalysis an = analyse(set);
  const TransitionPair* p = an.find(yz, pr);
  ASSERT_NE(p, nullptr);
  EXPECT_DOUBLE_EQ(p->support, 0.75);
  EXPECT_DOUBLE_EQ(p->mean, 0.0);
  EXPECT_TRUE(p->sync);
  ASSERT_EQ(p->occurrences.size(), 3u);
  EXPECT_EQ(p->occurrences[2].demo, 2);
  EXPECT_EQ(p->occurrences[2].a_sample, 6);
  // Support 0.75 is below 0.8: no SP, and both transitions are skipped.
  SyncConfig strict;
  strict.min_support = 0.8;
  const SyncAnalysis an8 = analyse(set, strict);
  EXPECT_TRUE(an8.sync_points.empty());
  ASSERT_EQ(an8.skipped.size(), 2u);
  EXPECT_EQ(an8.skipped[0].reason, "occurs in 3 of 4 demonstrations");
  // Two demonstrations are always needed, whatever the fraction.
  SyncConfig loose;
  loose.min_support = 0.01;
  const DemoSet once =
      test::labelled_set({"a", "b"}, {{"XXXYYY", "PPPQQQ"}, {"XXXXXX", "PPPPPP"}, {"XXXXXX", "PPPPPP"}}, 1.0);
  EXPECT_TRUE(analyse(once, loose).sync_points.empty());
}

// Variants: flow a sometimes passes through an optional MP O between X and Y; b enters Q with a's
// entry into Y every time. The entries into Y are one SP whichever MP they come from.
TEST(SyncVariants, AlternativePredecessorsStayOneSyncPoint) {
  const DemoSet set = test::labelled_set({"a", "b"},
                                         {{"XXXYYYY", "PPPQQQQ"},
                                          {"XXOOYYY", "PPPPQQQ"},
                                          {"XXXXYYY", "PPPPQQQ"},
                                          {"XOOOOYY", "PPPPPQQ"},
                                          {"XXXXXYY", "PPPPPQQ"}},
                                         1.0);
  const int X = mp(set, 0, "X"), Y = mp(set, 0, "Y"), O = mp(set, 0, "O");
  const TransitionId xy{0, X, Y}, oy{0, O, Y}, xo{0, X, O}, pq{1, 0, 1};
  const SyncAnalysis an = analyse(set);
  ASSERT_EQ(an.groups.size(), 1u);
  EXPECT_EQ(an.groups[0], (std::vector<TransitionId>{xy, oy, pq}));
  const TransitionPair* p = an.find(oy, pq);
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(p->pooled);
  EXPECT_DOUBLE_EQ(p->support, 0.4);        // O -> Y in 2 of 5
  EXPECT_DOUBLE_EQ(p->entry.support, 1.0);  // the entries into Y in all 5
  EXPECT_TRUE(p->entry.sync);
  // One SP for the entries into Y: the main path's X -> Y (X occurs in every demonstration, the
  // optional O in two); O -> Y is its alternative, in the group, not listed.
  EXPECT_FALSE(p->sync);
  ASSERT_EQ(an.sync_points.size(), 1u);
  EXPECT_EQ(an.sync_points[0], std::make_pair(xy, pq));
  // The optional MP's own entry is in no SP.
  EXPECT_EQ(an.group_of(xo), -1);
  // Each demonstration has one joint switch into Y.
  EXPECT_EQ(an.joint_switches[0].size(), 5u);
}

// The box task with variants (an optional Regrasp before Lift, recordings cut short before
// LetGo): the SPs are the entries into Lift, MoveLeft and LetGo, none entering or leaving the
// optional MP; Regrasp -> Lift joins the Lift group as an alternative entry.
TEST(SyncVariants, BoxVariantsKeepTheirThreeSyncPoints) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    KinematicTeacherConfig config;
    config.variants = true;
    config.demonstrations = 10;
    config.seed = seed;
    const DemoSet set = teach_kinematic(config);
    const SyncAnalysis an = analyse(set);
    EXPECT_EQ(entered(set, an), (std::vector<std::string>{"Lift=Lift", "MoveLeft=MoveLeft", "LetGo=LetGo"})) << seed;
    const int regrasp = mp(set, 0, "Regrasp");
    ASSERT_LT(regrasp, static_cast<int>(set.mp_names[0].size())) << "seed " << seed << " has no Regrasp";
    for (const auto& [a, b] : an.sync_points) {
      EXPECT_NE(a.from, regrasp);
      EXPECT_NE(a.to, regrasp);
    }
    const int lift = mp(set, 0, "Lift");
    EXPECT_EQ(an.group_of({0, regrasp, lift}), an.group_of({0, mp(set, 0, "Push"), lift})) << seed;
    EXPECT_GE(an.group_of({0, regrasp, lift}), 0);
  }
}

// Two members of one flow that enter different MPs still cannot switch as one.
TEST(SyncVariants, MembersEnteringDifferentMpsAreRejected) {
  std::vector<std::vector<std::string>> demos;
  for (int m = 0; m < 3; ++m) {
    const int s = 10 + 7 * m;
    demos.push_back({std::string(s, 'X') + "YY" + std::string(40 - s - 2, 'Z'), test::switch_at('P', 'Q', s + 1, 40)});
  }
  const SyncAnalysis an = analyse(test::labelled_set({"a", "b"}, demos));
  EXPECT_TRUE(an.groups.empty());
}

// The tempo: the median duration of the segments that end in a switch.
TEST(AutoThresholds, TempoIsTheMedianMpDuration) {
  // a: X 0-3, Y 3-5, Z 5-; b: P 0-4, Q 4-. Durations 3, 2 (a) and 4 (b): median 3.
  const DemoSet set = test::labelled_set({"a", "b"}, {{"XXXYYZZZ", "PPPPQQQQ"}, {"XXXYYZZZ", "PPPPQQQQ"}}, 1.0);
  EXPECT_DOUBLE_EQ(set_tempo(build_sequence_graphs(set)), 3.0);
  const AutoThresholds th = auto_thresholds(3.0);
  EXPECT_DOUBLE_EQ(th.mean, 3.0 / 8.0);
  EXPECT_DOUBLE_EQ(th.variance, 9.0 / 16.0);
}

// The rule on the thesis's own tables: the tempo is the median duration between consecutive
// mean transition times of a flow (the tables' start columns give each transition's mean time),
// and the thresholds select exactly the thesis's SPs.
struct Table {
  std::vector<std::vector<double>> mean, var;  // rows: flow a's transitions (start first), cols: b's
};

std::vector<std::pair<int, int>> select_with_auto_rule(const Table& t) {
  std::vector<double> ta, tb, gaps;
  for (const auto& row : t.mean) ta.push_back(row[0]);  // mean of t_a - 0 (b's start)
  for (double x : t.mean[0]) tb.push_back(-x);          // mean of 0 - t_b (a's start)
  for (auto* times : {&ta, &tb}) {
    std::sort(times->begin(), times->end());
    for (size_t k = 1; k < times->size(); ++k) gaps.push_back((*times)[k] - (*times)[k - 1]);
  }
  std::sort(gaps.begin(), gaps.end());
  const size_t n = gaps.size();
  const double tempo = n % 2 == 1 ? gaps[n / 2] : 0.5 * (gaps[n / 2 - 1] + gaps[n / 2]);
  const AutoThresholds th = auto_thresholds(tempo);
  std::vector<std::pair<int, int>> sps;
  for (size_t r = 0; r < t.mean.size(); ++r)
    for (size_t c = 0; c < t.mean[r].size(); ++c)
      if ((r > 0 || c > 0) && std::abs(t.mean[r][c]) < th.mean && t.var[r][c] < th.variance)
        sps.emplace_back(static_cast<int>(r), static_cast<int>(c));
  return sps;
}

TEST(AutoThresholds, ThesisTable51SelectsAboveHead) {
  const Table t51{{{0, -3.486, -5.816, -8.775},
                   {3.327, -0.159, -2.489, -5.447},
                   {5.882, 2.395, 0.066, -2.8932},
                   {9.188, 5.702, 3.372, 0.413}},
                  {{0, 2.823, 1.164, 1.344},
                   {0.466, 2.182, 0.720, 1.408},
                   {1.213, 0.541, 0.003, 0.588},
                   {2.739, 0.938, 0.744, 2.441}}};
  EXPECT_EQ(select_with_auto_rule(t51), (std::vector<std::pair<int, int>>{{2, 2}}));
}

TEST(AutoThresholds, ThesisTable52SelectsLiftMoveLeftLetGo) {
  // Rows: wam Init (start), Push, Lift, MoveLeft, LetGo; columns: schunk Init (start), Lift, MoveLeft, LetGo.
  const Table t52{{{0, -23.700, -35.570, -92.511},
                   {13.300, -10.400, -22.270, -79.212},
                   {23.605, -0.095, -11.965, -68.906},
                   {35.120, 11.420, -0.450, -57.391},
                   {92.829, 69.129, 57.259, 0.318}},
                  {{0, 0.404, 1.340, 6.951},
                   {0.109, 0.129, 1.011, 6.522},
                   {0.619, 0.121, 0.726, 7.135},
                   {0.893, 0.396, 0.054, 3.990},
                   {6.035, 4.611, 2.594, 0.253}}};
  EXPECT_EQ(select_with_auto_rule(t52), (std::vector<std::pair<int, int>>{{2, 1}, {3, 2}, {4, 3}}));
}

DemoSet time_scaled(DemoSet set, double factor) {
  for (auto& d : set.demos) d.t *= factor;
  set.task.rate_hz /= factor;
  return set;
}

// The box task demonstrated 25x faster and 10x slower: the same SPs with automatic thresholds,
// where the fixed ones fail.
TEST(AutoThresholds, BoxTaskAtOtherTemposKeepsItsSyncPoints) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    KinematicTeacherConfig config;
    config.demonstrations = 8;
    config.seed = seed;
    config.noise = 0.0;
    const DemoSet set = teach_kinematic(config);
    SyncConfig automatic;
    automatic.method = ThresholdMethod::auto_;
    const std::vector<std::string> truth{"Lift=Lift", "MoveLeft=MoveLeft", "LetGo=LetGo"};
    EXPECT_EQ(entered(set, analyse(set)), truth);
    for (double factor : {1.0 / 25.0, 1.0, 10.0}) {
      const DemoSet scaled = time_scaled(set, factor);
      const SyncAnalysis an = analyse(scaled, automatic);
      EXPECT_EQ(entered(scaled, an), truth) << "seed " << seed << " factor " << factor;
      EXPECT_EQ(an.config.method, ThresholdMethod::auto_);
      EXPECT_NEAR(an.tempo, factor * analyse(set, automatic).tempo, 1e-9 * factor);
    }
    // The fixed thresholds chain Push into the Lift group when everything is 25x faster.
    EXPECT_NE(entered(time_scaled(set, 1.0 / 25.0), analyse(time_scaled(set, 1.0 / 25.0))), truth);
  }
}

TEST(AutoThresholds, SimpleTaskKeepsOnlyAboveHead) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::simple;
  config.demonstrations = 8;
  const DemoSet set = teach_kinematic(config);
  SyncConfig automatic;
  automatic.method = ThresholdMethod::auto_;
  for (double factor : {1.0 / 25.0, 1.0, 10.0}) {
    const DemoSet scaled = time_scaled(set, factor);
    EXPECT_EQ(entered(scaled, analyse(scaled, automatic)), (std::vector<std::string>{"AboveHead=AboveHead"})) << factor;
  }
}

TEST(SyncConfigCheck, MinSupportIsAFraction) {
  SyncConfig c;
  c.min_support = 0.0;
  EXPECT_NE(check(c), "");
  c.min_support = 1.5;
  EXPECT_NE(check(c), "");
  c.min_support = 1.0;
  EXPECT_EQ(check(c), "");
  ThresholdMethod m;
  EXPECT_FALSE(parse_threshold_method("sometimes", m));
  EXPECT_TRUE(parse_threshold_method("auto", m));
  EXPECT_EQ(m, ThresholdMethod::auto_);
}

}  // namespace
}  // namespace seqsync
