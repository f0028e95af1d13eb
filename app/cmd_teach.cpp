// seqsync teach SCENE OUT_DIR|-o OUT_DIR [--teacher scripted|human] [--demos N] [--seed S]
//               [--rate HZ] [--poses] [--force]
// Records labelled demonstrations with a scene's scripted teacher (thesis 4.2.1, 5.1, 5.2). SCENE
// is a built-in scene's name (box, simple, ...) or a scene file's path.
#include "cmd_teach.hpp"

#include <cstdio>

#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/eval/view.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::cli {

std::string scene_option_help() {
  std::string names;
  try {
    for (const auto& n : sim::builtin_scenes()) names += (names.empty() ? "" : ", ") + n;
  } catch (const std::exception&) {
    names = "none found";
  }
  return "A built-in scene (" + names + ") or a scene file's path (docs/formats.md, \"Scene file\")";
}

std::string teacher_option_help() {
  return "scripted: steps fire when their condition has held for their wait | human: each switch a random "
         "reaction time later, drawn per flow (the scene file's teacher.reaction; docs/simulation.md)";
}

sim::TeacherRun run_teacher(sim::TeacherConfig& config, const std::string& teacher, std::uint64_t max_memory,
                            double& mean_seconds) {
  sim::parse_teacher_kind(teacher, config.kind);
  if (const std::string s = sim::check(config); !s.empty()) throw ConfigError(s);
  check_memory(sim::teaching_bytes(config), max_memory, "teach", "--demos x --rate x the scene's longest demonstration",
               "lower --demos or --rate");
  sim::TeacherRun run = sim::teach(config);
  double seconds = 0.0;
  for (size_t m = 0; m < run.outcomes.size(); ++m) {
    const sim::Outcome& o = run.outcomes[m];
    // A teacher that fails its own task would teach the failure: write nothing.
    if (!o.success())
      throw std::runtime_error("demonstration " + run.set.demos[m].name + " failed: " + o.reason + " at " +
                               std::to_string(o.time) + " s (" + o.detail + "); nothing written");
    seconds += run.set.demos[m].t[run.set.demos[m].num_samples() - 1];
  }
  mean_seconds = seconds / static_cast<double>(std::max<size_t>(run.outcomes.size(), 1));
  return run;
}

namespace {
struct Options {
  std::string scene, dir, teacher = "scripted";
  OutputFolder out;
  sim::TeacherConfig config;
  bool force = false, poses = false;
  std::uint64_t max_memory = 0;
};
}  // namespace

Runner add_teach(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("teach", "Record labelled demonstrations in MuJoCo with a scene's teacher");
  sub->add_option("SCENE", opt->scene, scene_option_help())->required();
  add_output_folder(sub, opt->out, "OUT_DIR", "Folder to write (task.json + demo_01.csv, ...)");
  sub->add_option("--teacher", opt->teacher, teacher_option_help())
      ->check(CLI::IsMember({"scripted", "human"}))
      ->capture_default_str();
  sub->add_option("--demos", opt->config.demonstrations, "Number of demonstrations")->capture_default_str();
  sub->add_option("--seed", opt->config.seed, "Seed of the random delays, jitter and scatter")->capture_default_str();
  sub->add_option("--rate", opt->config.control_rate_hz, "Control and recording rate (Hz)")->capture_default_str();
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  sub->add_flag("--poses", opt->poses,
                "Also write every demonstration's MuJoCo qpos (qpos/DEMO.csv) and the scene (scene.txt), for "
                "seqsync view DIR/DEMO.csv");
  add_max_memory_option(sub, opt->max_memory);
  return [opt]() {
    opt->dir = opt->out.resolve();
    opt->config.scene = sim::load_scene(opt->scene);
    opt->config.record_qpos = opt->poses;
    double seconds = 0.0;
    const sim::TeacherRun run = run_teacher(opt->config, opt->teacher, opt->max_memory, seconds);
    if (!opt->poses) {
      save_demo_set(run.set, opt->dir, opt->force);
    } else {
      // The set, and for seqsync view its poses (qpos/DEMO.csv, as a run folder's qpos.csv) and
      // its scene (scene.txt); the set's readers ignore both.
      write_folder_atomically(opt->dir, opt->force, [&](const std::filesystem::path& dir) {
        save_demo_set(run.set, dir, false);  // into the fresh, empty temporary folder
        std::filesystem::create_directory(dir / "qpos");
        for (size_t m = 0; m < run.set.demos.size(); ++m) {
          const Demonstration& demo = run.set.demos[m];
          const std::vector<double> t(demo.t.data(), demo.t.data() + demo.t.size());
          write_text(dir / "qpos" / demo.name, eval::qpos_csv(*opt->config.scene, t, run.qpos[m]));
        }
        write_text(dir / "scene.txt", eval::scene_reference(opt->scene) + "\n");
      });
    }
    char mean[32];
    std::snprintf(mean, sizeof(mean), "%.1f", seconds);
    log("wrote " + counted(static_cast<long long>(run.set.demos.size()), "demonstration") + " of the " +
        opt->config.scene->name() + " scene (" + sim::to_string(opt->config.kind) + " teacher) to " + opt->dir +
        " (all succeeded, " + mean + " s of simulated time each on average)");
  };
}

}  // namespace seqsync::cli
