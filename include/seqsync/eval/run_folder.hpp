// A run folder: what `seqsync reproduce` writes for one closed-loop run, and `eval --keep-runs`
// for every trial and approach (docs/formats.md, "seqsync reproduce").
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "seqsync/eval/activation_chart.hpp"
#include "seqsync/eval/reproduce.hpp"
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/sim/scene.hpp"

namespace seqsync::eval {

// One activation row per flow of `model`: its MP names and per tick of `run` its active node.
std::vector<ActivationRow> activation_rows(const SkillModel& model, const ReproduceRun& run);

// Writes into the existing folder `dir`: activations.csv (t, then one column per flow with its
// active MP, empty before its start), features.csv (the demonstration-set CSV layout, labelled with
// the active MPs), activations.svg (titled "<approach> on <scene's name>"), result.json (run_json),
// and for seqsync view qpos.csv (the poses per tick) and scene.txt (`scene_given`, a built-in
// scene's name or a scene file's path, as scene_reference writes it, so the folder can be viewed
// from anywhere). Throws MachineError naming the file that cannot be written.
void write_run_files(const std::filesystem::path& dir, const SkillModel& model, const ReproduceRun& run,
                     const sim::SceneModel& scene, const std::string& scene_given);

}  // namespace seqsync::eval
