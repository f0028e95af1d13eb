// The main job (`seqsync demo`, Python's seqsync.demo): on each scene, teach, segment, find the
// synchronisation points, learn every approach, reproduce each (with pictures of the sync run),
// evaluate over many trials, and write one self-contained HTML report.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "seqsync/eval/evaluate.hpp"
#include "seqsync/eval/report.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::eval {

struct DemoConfig {
  std::vector<std::string> scenes = {"box", "simple", "tray", "handover"};  // built-in names or scene files
  int trials = 10;                                                          // evaluation trials per scene
  int demos = 10;                                                           // demonstrations per set
  int threads = 0;                                                          // trials in parallel (0: all cores)
  std::uint64_t seed = 1;
  // The teacher of every demonstration: human-like reaction times, so synchronised switches
  // differ as a person's do (docs/simulation.md).
  sim::TeacherKind teacher = sim::TeacherKind::human;
  std::vector<std::string> approaches = EvalConfig{}.approaches;
  // Progress lines ("box: taught 10 demonstrations (2.1 s)"); may be empty.
  std::function<void(const std::string&)> log;
};

// Returns "" when valid, otherwise what is wrong.
std::string check(const DemoConfig& config);
// The evaluation the demo runs on `scene` (and whose memory `seqsync demo` estimates first).
EvalConfig scene_eval_config(const DemoConfig& config, const std::string& scene);

struct DemoResult {
  std::vector<SceneReport> scenes;
  std::filesystem::path report;  // output / "report.html"
};

// Runs the main job into the folder `output`, written atomically (docs/formats.md): per scene
// <scene>/demos, <scene>/segmented (demonstration sets) and <scene>/models/<approach>.json, and
// report.html. An existing non-empty folder is replaced only with `force`. Throws ConfigError on
// an invalid config, InputError on a bad scene file.
DemoResult run_demo(const DemoConfig& config, const std::filesystem::path& output, bool force);

}  // namespace seqsync::eval
