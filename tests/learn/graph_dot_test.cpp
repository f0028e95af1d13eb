#include "seqsync/learn/graph_dot.hpp"

#include <gtest/gtest.h>

#include "seqsync/learn/learner.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync {
namespace {

SkillModel box_model(Approach approach) {
  KinematicTeacherConfig tc;
  tc.demonstrations = 3;
  tc.rate_hz = 20;
  LearnerConfig lc;
  lc.approach = approach;
  lc.classifier.type = ClassifierType::sparse_lr;
  return learn(teach_kinematic(tc), lc);
}

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The higher-level graph is one more cluster: a node per phase (or combination), the start edge
// and one edge per successor; a graph of one flow leaves it out, as does a model without it.
TEST(GraphDot, HigherLevelGraphIsACluster) {
  const SkillModel phases = box_model(Approach::hierarchical);
  const std::string dot = graph_dot(phases);
  EXPECT_EQ(count(dot, "cluster_phases"), 1);
  size_t edges = 1;
  for (const PhaseNode& p : phases.phases) edges += p.successors.size();
  EXPECT_EQ(count(dot, "\"phase."), static_cast<int>(2 * edges + phases.phases.size() + 1));
  EXPECT_NE(dot.find("\"phase.start\" -> \"phase." + std::to_string(phases.phase_initial) + "\""), std::string::npos);
  EXPECT_NE(dot.find("wam enters Init"), std::string::npos);
  EXPECT_EQ(graph_dot(phases, "wam").find("cluster_phases"), std::string::npos);
  const SkillModel combinations = box_model(Approach::combination);
  EXPECT_EQ(count(graph_dot(combinations), "cluster_combinations"), 1);
  EXPECT_EQ(count(graph_dot(box_model(Approach::implicit)), "cluster_"), 2);
}

}  // namespace
}  // namespace seqsync
