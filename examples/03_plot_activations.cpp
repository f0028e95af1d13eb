// Example 3: the whole loop in MuJoCo. Teach box-picking demonstrations with the scripted teacher,
// learn, reproduce in closed loop with the schunk arm starting 1 s late and 2 mm of sensor noise,
// and write which MP each flow ran at every tick (activations.csv: t, then one column per flow).
// Twin of 03_plot_activations.py, which writes the same CSV and plots it with matplotlib.
//   03_plot_activations OUT_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "seqsync/eval/reproduce.hpp"
#include "seqsync/learn/learner.hpp"
#include "seqsync/sim/teacher.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const auto scene = seqsync::sim::load_scene("box");  // or a scene file's path
  seqsync::sim::TeacherConfig teacher;                 // 100 Hz
  teacher.scene = scene;
  teacher.demonstrations = 8;
  const seqsync::DemoSet demos = seqsync::sim::teach(teacher).set;
  const seqsync::SkillModel model = seqsync::learn(demos, seqsync::LearnerConfig{});

  seqsync::sim::Simulation simulation(scene);
  seqsync::eval::ReproduceConfig config;
  config.start_offsets = {0.0, 1.0};  // schunk starts 1 s late
  config.noise = 0.002;               // m of sensor noise, as in the evaluation
  const seqsync::eval::ReproduceRun run = seqsync::eval::reproduce(model, simulation, config);
  int switches = 0;  // run.switches also lists the flows' starts
  for (const auto& s : run.switches) switches += s.from >= 0 ? 1 : 0;
  std::printf("%s after %.2f s, %d switches\n", run.outcome.success() ? "success" : "failure", run.outcome.time,
              switches);

  std::filesystem::create_directories(argv[1]);
  std::ofstream csv(std::filesystem::path(argv[1]) / "activations.csv");
  csv << "t";
  for (const auto& f : model.flows) csv << "," << f.name;
  csv << "\n";
  char t[32];
  for (size_t i = 0; i < run.t.size(); ++i) {
    std::snprintf(t, sizeof(t), "%.2f", run.t[i]);
    csv << t;
    for (size_t c = 0; c < model.flows.size(); ++c)
      csv << "," << (run.nodes[c][i] >= 0 ? model.flows[c].nodes[run.nodes[c][i]].mp : "");
    csv << "\n";
  }
}
