// seqsync demo [-o DIR] [--scene S]... [--trials N] [--demos K] [--seed S] [--force]: the main job.
// On the box and the simple scene (or the scenes given): teach, segment, find synchronisation points, learn every approach, reproduce,
// evaluate, and write one self-contained HTML report.
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/eval/report.hpp"
#include "seqsync/segment/segmenter.hpp"
#include "seqsync/sim/render.hpp"

namespace seqsync::cli {

std::string eval_table(const eval::EvalResult& r);  // cmd_eval.cpp

namespace {
struct Options {
  std::string output = "seqsync-demo";
  int trials = 10, demos = 10, threads = 0;
  std::uint64_t seed = 1;
  bool force = false;
  std::vector<std::string> scenes = {"box", "simple"};
};


// One scene of the demo; writes its sets and models under dir/<scene>.
eval::SceneReport demo_scene(const std::string& scene_name, const Options& opt, const std::filesystem::path& dir) {
  const auto scene = sim::SceneModel::load(scene_name);
  const std::string name = scene->name();
  eval::SceneReport report;
  report.scene = name;
  report.approaches = {"sync", "sync-nogate", "implicit", "local", "hierarchical"};
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&]() { return std::to_string(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()).substr(0, 5) + " s"; };

  sim::TeacherConfig tc;
  tc.scene = scene;
  tc.demonstrations = opt.demos;
  tc.seed = opt.seed;
  const DemoSet truth = sim::teach(tc).set;
  report.demonstrations = static_cast<int>(truth.demos.size());
  save_demo_set(truth, dir / name / "demos", false);
  log(name + ": taught " + std::to_string(truth.demos.size()) + " demonstrations (" + elapsed() + ")");

  SegmenterConfig sc;
  sc.hmm.seed = opt.seed;
  const DemoSet segmented = apply_segmentation(truth, segment(truth, sc));
  save_demo_set(segmented, dir / name / "segmented", false);
  report.segmentation = score_segmentation(segmented, truth, ScoreConfig{});
  log(name + ": segmented (" + elapsed() + ")");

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
  } catch (const InputError& e) {
    log(name + ": no scene pictures: " + e.what());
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
  report.run_offsets = {0.0, 1.0};  // the second flow starts a second later
  for (const std::string& approach : report.approaches) {
    LearnerConfig lc;
    eval::approach_config(approach, lc);
    lc.seed = opt.seed;
    const SkillModel model = learn(truth, report.graphs, report.analysis, lc);
    write_text(dir / name / "models" / (approach + ".json"), model_to_json(model));
    eval::ReproduceConfig rc;
    rc.noise = 0.002;
    rc.seed = opt.seed;
    if (lc.approach != Approach::hierarchical) rc.start_offsets = report.run_offsets;
    if (approach == "sync") rc.on_switch = picture;
    report.runs.emplace(approach, eval::reproduce(model, simulation, rc));
    if (approach == "sync") picture(simulation, report.runs.at(approach).outcome.detail);
    report.models.emplace(approach, model);
  }
  log(name + ": learned and reproduced " + std::to_string(report.approaches.size()) + " approaches (" + elapsed() + ")");

  eval::EvalConfig ec;
  ec.scene = scene_name;
  ec.trials = opt.trials;
  ec.demos = opt.demos;
  ec.seed = opt.seed;
  ec.threads = opt.threads;
  ec.approaches = report.approaches;
  report.eval = eval::evaluate(ec);
  log(name + ": evaluated " + std::to_string(opt.trials) + " trials (" + elapsed() + ")");
  return report;
}
}  // namespace

Runner add_demo(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "demo", "The whole pipeline on the box and simple scenes (or others), with an HTML report (the main job)");
  sub->add_option("--scene", opt->scenes, "Scenes to run, in order: " + scene_option_help())->capture_default_str();
  sub->add_option("-o,--output", opt->output, "Folder to write (demonstrations, models, report.html)")->capture_default_str();
  sub->add_option("--trials", opt->trials, "Evaluation trials per scene")->check(CLI::Range(1, 10000))->capture_default_str();
  sub->add_option("--demos", opt->demos, "Demonstrations per set")->check(CLI::Range(2, 1000))->capture_default_str();
  sub->add_option("--threads", opt->threads, "Trials in parallel (0: all cores)")->check(non_negative_integer())->capture_default_str();
  sub->add_option("--seed", opt->seed, "Seed of everything")->check(non_negative_integer())->capture_default_str();
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  return [opt]() {
    std::vector<eval::SceneReport> scenes;
    write_folder_atomically(opt->output, opt->force, [&](const std::filesystem::path& dir) {
      for (const std::string& name : opt->scenes) scenes.push_back(demo_scene(name, *opt, dir));
      write_text(dir / "report.html", eval::report_html(scenes, "seqsync: synchronisation points for bimanual skills"));
    });
    for (const auto& s : scenes) {
      std::cout << "\n" << s.scene << " scene, " << s.eval.config.trials << " trials:\n" << eval_table(s.eval);
    }
    std::cout << "\nreport: " << (std::filesystem::absolute(opt->output) / "report.html").string() << "\n";
  };
}

}  // namespace seqsync::cli
