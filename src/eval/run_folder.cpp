#include "seqsync/eval/run_folder.hpp"

#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/demo_set.hpp"
#include "seqsync/eval/results_json.hpp"
#include "seqsync/eval/view.hpp"

namespace seqsync::eval {

std::vector<ActivationRow> activation_rows(const SkillModel& model, const ReproduceRun& run) {
  std::vector<ActivationRow> rows;
  for (size_t c = 0; c < model.flows.size(); ++c) {
    ActivationRow row;
    row.flow = model.flows[c].name;
    for (const auto& n : model.flows[c].nodes) row.mps.push_back(n.mp);
    row.nodes = run.nodes[c];
    rows.push_back(std::move(row));
  }
  return rows;
}

void write_run_files(const std::filesystem::path& dir, const SkillModel& model, const ReproduceRun& run,
                     const sim::SceneModel& scene, const std::string& scene_given) {
  std::string csv = "t";
  for (const auto& f : model.flows) csv += "," + f.name;
  csv += "\n";
  for (size_t i = 0; i < run.t.size(); ++i) {
    csv += std::to_string(run.t[i]);
    for (size_t c = 0; c < model.flows.size(); ++c) {
      csv += ",";
      if (run.nodes[c][i] >= 0) csv += model.flows[c].nodes[run.nodes[c][i]].mp;
    }
    csv += "\n";
  }
  write_text_file(dir / "activations.csv", csv);
  DemoSet recorded;
  recorded.task = model.task;
  recorded.mp_names = model.mp_names();
  write_text_file(dir / "features.csv", demo_to_csv(recorded, run.features));
  write_text_file(dir / "activations.svg",
                  activation_svg(run.t, activation_rows(model, run),
                                 std::string(to_string(model.approach)) + " on " + scene.name()));
  write_text_file(dir / "result.json", run_json(model, run).dump(2) + "\n");
  write_text_file(dir / "qpos.csv", qpos_csv(scene, run.t, run.qpos));
  write_text_file(dir / "scene.txt", scene_reference(scene_given) + "\n");
}

}  // namespace seqsync::eval
