#include "seqsync/eval/demo.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <fstream>

#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/eval/view.hpp"
#include "seqsync/learn/skill_model.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/sim/render.hpp"

namespace seqsync::eval {

std::string check(const DemoConfig& config) {
  if (config.scenes.empty()) return "no scenes";
  if (config.trials < 1 || config.trials > 10000) return "trials must be in [1, 10000]";
  if (config.demos < 2 || config.demos > 1000) return "demos must be in [2, 1000]";
  if (config.threads < 0) return "threads must be >= 0";
  return check_approach_names(config.approaches);
}

namespace {

// One scene of the demo; writes its sets and models under dir/<scene>.
SceneReport demo_scene(const std::string& scene_name, const DemoConfig& config, const std::filesystem::path& dir) {
  const auto scene = sim::SceneModel::load(scene_name);
  const std::string name = scene->name();
  SceneReport report;
  report.scene = name;
  report.approaches = config.approaches;
  const auto t0 = std::chrono::steady_clock::now();
  auto log = [&](const std::string& what) {
    if (!config.log) return;
    char elapsed[32];
    std::snprintf(elapsed, sizeof(elapsed), " (%.1f s)",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    config.log(name + ": " + what + elapsed);
  };

  sim::TeacherConfig tc;
  tc.scene = scene;
  tc.kind = config.teacher;
  tc.demonstrations = config.demos;
  tc.seed = config.seed;
  const DemoSet truth = sim::teach(tc).set;
  report.demonstrations = static_cast<int>(truth.demos.size());
  save_demo_set(truth, dir / name / "demos", false);
  log("taught " + counted(static_cast<long long>(truth.demos.size()), "demonstration"));

  SegmenterConfig sc;
  sc.hmm.seed = config.seed;
  const DemoSet segmented = apply_segmentation(truth, segment(truth, sc));
  save_demo_set(segmented, dir / name / "segmented", false);
  report.segmentation = score_segmentation(segmented, truth, ScoreConfig{});
  for (size_t c = 0; c < segmented.mp_names.size(); ++c) {
    report.segmented_matched.emplace_back();
    for (size_t k = 0; k < segmented.mp_names[c].size(); ++k)
      report.segmented_matched.back().push_back(matched_name(truth, report.segmentation.flows[c], static_cast<int>(k)));
  }
  log("segmented");

  report.graphs = build_sequence_graphs(truth);
  report.analysis = find_sync_points(report.graphs, static_cast<int>(truth.demos.size()), SyncConfig{});
  report.segmented_graphs = build_sequence_graphs(segmented);
  report.segmented_analysis =
      find_sync_points(report.segmented_graphs, static_cast<int>(segmented.demos.size()), SyncConfig{});

  std::filesystem::create_directories(dir / name / "models");
  sim::Simulation simulation(scene);
  // Pictures of the sync run at its switches and at the end (software OpenGL; the report goes
  // without them when no off-screen context can be made).
  std::unique_ptr<sim::Renderer> renderer;
  try {
    renderer = std::make_unique<sim::Renderer>(*scene);
  } catch (const std::exception& e) {
    log(std::string("no scene pictures: ") + e.what());
  }
  sim::RenderConfig camera;
  camera.width = 360;
  camera.height = 270;
  if (const sim::CameraSpec& c = scene->spec().camera; c.set) {  // the scene file's camera
    camera.lookat = c.lookat;
    camera.distance = c.distance;
    camera.azimuth = c.azimuth;
    camera.elevation = c.elevation;
  }
  auto picture = [&](const sim::Simulation& s, const std::string& caption) {
    if (renderer && report.pictures.size() < 6) {
      char time[32];
      std::snprintf(time, sizeof(time), "%.2f s: ", s.time());
      report.pictures.push_back({time + caption, renderer->render_png(s, camera)});
    }
  };
  report.run_offsets.assign(truth.task.flows.size(), 0.0);
  report.run_offsets.back() = 1.0;  // the last flow starts a second later
  for (const std::string& approach : report.approaches) {
    LearnerConfig lc;
    approach_config(approach, lc);
    lc.seed = config.seed;
    const SkillModel model = learn(truth, report.graphs, report.analysis, lc);
    write_text_file(dir / name / "models" / (approach + ".json"), model_to_json(model));
    ReproduceConfig rc;
    rc.noise = 0.002;
    rc.seed = config.seed;
    if (starts_flows_apart(lc.approach)) rc.start_offsets = report.run_offsets;
    if (approach == "sync") {
      rc.on_switch = picture;
      rc.record_switch_scores = true;  // the report's classifier confidence
    }
    report.runs.emplace(approach, reproduce(model, simulation, rc));
    if (approach == "sync") {
      picture(simulation, report.runs.at(approach).outcome.detail);
      // The sync run as a 3D replay, at 20 frames per second (a smaller report).
      std::string id = "sync-" + name;
      for (char& ch : id)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '-';
      ViewConfig vc;
      vc.frame_rate = 20;
      report.replay = replay_html(*scene, replay_of(model, report.runs.at(approach), name + ": the sync run"), id, vc);
    }
    report.models.emplace(approach, model);
  }
  log("learned and reproduced " + std::to_string(report.approaches.size()) + " approaches");
  report.demos = truth;

  EvalConfig ec = scene_eval_config(config, scene_name);
  // A line about every tenth of the trials, so a long evaluation shows it is going on.
  const int every = std::max(1, (config.trials + 9) / 10);
  ec.progress = [&](int done, int total) {
    if (done % every == 0 || done == total)
      log("evaluating: " + std::to_string(done) + " of " + counted(total, "trial") + " done");
  };
  report.eval = evaluate(ec);
  log("evaluated " + counted(config.trials, "trial"));
  // The failures teach most: one failed trial of each approach, run again, as it ended.
  if (renderer) {
    for (const std::string& approach : report.approaches) {
      const auto failed = std::find_if(report.eval.runs.begin(), report.eval.runs.end(),
                                       [&](const TrialRun& r) { return r.approach == approach && !r.success; });
      if (failed == report.eval.runs.end()) continue;
      const ReproduceRun again = rerun_trial(ec, failed->trial, approach, simulation);
      char caption[160];
      std::snprintf(caption, sizeof(caption), "%s, trial %d (seed %llu), %.2f s: %s", approach.c_str(), failed->trial,
                    static_cast<unsigned long long>(trial_seed(ec.seed, failed->trial)), simulation.time(),
                    failure_reason(again).c_str());
      report.failure_pictures.push_back(
          {std::string(caption) + ", " + again.outcome.detail, renderer->render_png(simulation, camera)});
    }
  }
  return report;
}

}  // namespace

EvalConfig scene_eval_config(const DemoConfig& config, const std::string& scene) {
  EvalConfig ec;
  ec.scene = scene;
  ec.trials = config.trials;
  ec.demos = config.demos;
  ec.seed = config.seed;
  ec.threads = config.threads;
  ec.teacher = config.teacher;
  ec.approaches = config.approaches;
  return ec;
}

DemoResult run_demo(const DemoConfig& config, const std::filesystem::path& output, bool force) {
  if (const std::string s = check(config); !s.empty()) throw ConfigError(s);
  DemoResult result;
  write_folder_atomically(output, force, [&](const std::filesystem::path& dir) {
    for (const std::string& name : config.scenes) result.scenes.push_back(demo_scene(name, config, dir));
    write_text_file(dir / "report.html",
                    report_html(result.scenes, "seqsync: synchronisation points for bimanual skills",
                                current_provenance(config.seed)));
  });
  result.report = std::filesystem::absolute(output) / "report.html";
  return result;
}

}  // namespace seqsync::eval
