#include "seqsync/teach/kinematic_teacher.hpp"

#include <gtest/gtest.h>

#include "seqsync/sequence/sequence_graph.hpp"
#include "../test_util.hpp"

namespace seqsync {
namespace {

using seqsync::test::mp_order;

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
}

}  // namespace
}  // namespace seqsync
