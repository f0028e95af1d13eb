// Example 2: learn a skill model from a demonstration set (synchronisation points + RBF SVMs),
// save it, and replay the first demonstration through the Executor with the schunk arm starting
// 0.5 s late. Twin of 02_learn_and_replay.py: same model file, same output.
//   02_learn_and_replay DEMO_DIR MODEL_OUT
#include <cstdio>

#include "seqsync/data/atomic_output.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/learner.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DEMO_DIR MODEL_OUT\n", argv[0]);
    return 2;
  }
  const seqsync::DemoSet demos = seqsync::load_demo_set(argv[1]);
  const seqsync::SkillModel model = seqsync::learn(demos, seqsync::LearnerConfig{}, argv[1]);
  seqsync::write_file_atomically(argv[2], seqsync::model_to_json(model), /*force=*/true);
  std::printf("model: %s, %zu sync groups -> %s\n", seqsync::to_string(model.approach), model.sync_groups.size(),
              argv[2]);

  const seqsync::Demonstration& demo = demos.demos[0];
  seqsync::ExecutorState state(model);
  seqsync::reset(model, state, {demo.t[0], demo.t[0] + 0.5});  // schunk starts 0.5 s later
  for (int i = 0; i < demo.num_samples(); ++i) {
    const double t = demo.t[i];
    seqsync::step(model, state, t, demo.F.col(i).data(), static_cast<int>(demo.F.rows()));
    for (size_t c = 0; c < model.flows.size(); ++c)
      if (state.flows[c].switched)
        std::printf("%7.2f s  %-6s -> %s\n", t, model.flows[c].name.c_str(),
                    model.flows[c].nodes[state.flows[c].node].mp.c_str());
    for (int k = 0; k < state.num_fired; ++k)
      std::printf("%7.2f s  sync group %d switched together\n", t, state.fired_groups[k]);
  }
}
