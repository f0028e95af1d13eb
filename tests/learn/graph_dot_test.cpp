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

// The DOT label of node `mp` of `flow`: the text between `"flow.mp" [label="` and `"]`.
std::string node_label(const std::string& dot, const std::string& flow, const std::string& mp) {
  const std::string key = "\"" + flow + "." + mp + "\" [label=\"";
  const size_t at = dot.find(key);
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size();
  return dot.substr(begin, dot.find("\"]", begin) - begin);
}

// In a hierarchical model the flows' own classifiers are terminal (the phases decide): the graph
// names, per MP, the classifiers it has within its phases instead of "(terminal)" (issue: every
// node of `graph hier.json` read "(terminal)"), and each phase node its own classifier.
TEST(GraphDot, HierarchicalNodesShowTheirPhaseClassifiers) {
  const SkillModel model = box_model(Approach::hierarchical);
  const std::string dot = graph_dot(model);
  int trained_mps = 0;
  for (size_t c = 0; c < model.flows.size(); ++c) {
    const ModelFlow& f = model.flows[c];
    for (size_t n = 0; n < f.nodes.size(); ++n) {
      EXPECT_EQ(f.nodes[n].classifier.kind, ClassifierKind::terminal);
      std::vector<size_t> phases;  // where this MP has a classifier of its own
      for (size_t h = 0; h < model.phases.size(); ++h)
        for (const PhaseMp& mp : model.phases[h].flows[c].mps)
          if (mp.mp == static_cast<int>(n) && mp.classifier.kind != ClassifierKind::terminal) phases.push_back(h);
      const std::string label = node_label(dot, f.name, f.nodes[n].mp);
      ASSERT_FALSE(label.empty()) << f.name << "." << f.nodes[n].mp;
      EXPECT_EQ(label.find("(terminal)"), std::string::npos) << label;
      if (phases.empty()) {
        EXPECT_NE(label.find("phases decide"), std::string::npos) << label;
      } else {
        ++trained_mps;
      }
      for (size_t h : phases)  // every phase it switches in is named
        EXPECT_NE(label.find(std::to_string(h)), std::string::npos) << label;
    }
  }
  EXPECT_GT(trained_mps, 0);
  for (size_t h = 0; h < model.phases.size(); ++h) {
    const std::string key = "\"phase." + std::to_string(h) + "\" [label=\"";
    const size_t at = dot.find(key);
    ASSERT_NE(at, std::string::npos);
    const std::string label = dot.substr(at, dot.find("\"]", at) - at);
    EXPECT_NE(label.find(std::string("(") + to_string(model.phases[h].classifier.kind) + ")"), std::string::npos)
        << label;
  }
  const SkillModel combination = box_model(Approach::combination);
  EXPECT_EQ(node_label(graph_dot(combination), "wam", "Init"), "Init\\n(combinations decide)");
  const SkillModel sync = box_model(Approach::sync);
  EXPECT_EQ(node_label(graph_dot(sync), "wam", "Init"),
            "Init\\n(" + std::string(to_string(sync.flows[0].nodes[sync.flows[0].initial_node].classifier.kind)) + ")");
}

}  // namespace
}  // namespace seqsync
