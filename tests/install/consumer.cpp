// Learns a model of generated demonstrations and runs the executor, through the installed package.
#include <cstdio>
#include <seqsync/execute/executor.hpp>
#include <seqsync/learn/learner.hpp>
#include <seqsync/teach/kinematic_teacher.hpp>
#include <seqsync/version.hpp>

int main() {
  seqsync::KinematicTeacherConfig tc;
  tc.demonstrations = 3;
  tc.rate_hz = 20;
  const seqsync::DemoSet set = seqsync::teach_kinematic(tc);
  seqsync::LearnerConfig lc;
  lc.classifier.type = seqsync::ClassifierType::sparse_lr;
  const seqsync::SkillModel model = seqsync::learn(set, lc);
  seqsync::ExecutorState state(model);
  const auto& d = set.demos[0];
  for (int i = 0; i < d.num_samples(); ++i)
    seqsync::step(model, state, d.t[i], d.F.col(i).data(), static_cast<int>(d.F.rows()));
  std::printf("seqsync %s: %zu sync groups, wam ends in %s\n", seqsync::kVersion, model.sync_groups.size(),
              model.flows[0].nodes[state.flows[0].node].mp.c_str());
  return model.sync_groups.size() == 3 ? 0 : 1;
}
