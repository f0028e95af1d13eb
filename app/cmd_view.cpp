// seqsync view RUN_DIR|DEMO.csv -o VIEW.html [--fps HZ] [--force]: a self-contained 3D replay of a
// reproduction (eval/view.hpp): the run folder's qpos.csv on its scene (scene.txt), with the
// activations and sync events as a timeline; or of a taught demonstration (its qpos/ poses and
// labels). One HTML file, three.js inlined: no network needed.
#include <iostream>

#include "cli_common.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/eval/view.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string run, output;
  eval::ViewConfig config;
  bool force = false;
};
}  // namespace

Runner add_view(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "view", "Write a self-contained 3D replay (HTML, three.js inlined) of a reproduction or a demonstration");
  sub->add_option("RUN_DIR", opt->run,
                  "Run folder of seqsync reproduce (qpos.csv, scene.txt, activations.csv, "
                  "result.json)")
      ->required();
  sub->add_option("-o,--output", opt->output, "HTML file to write")->required();
  sub->add_option("--fps", opt->config.frame_rate, "Frames per second of the replay (the ticks, subsampled)")
      ->capture_default_str();
  sub->add_option("--width", opt->config.width, "Width of the 3D view (pixels)")->capture_default_str();
  sub->add_option("--height", opt->config.height, "Height of the 3D view (pixels)")->capture_default_str();
  sub->add_flag("--force", opt->force, "Replace an existing file");
  return [opt]() {
    if (const std::string s = eval::check(opt->config); !s.empty()) throw ConfigError(s);
    std::error_code ec;
    const eval::RunFolder run = std::filesystem::is_regular_file(opt->run, ec) ? eval::read_demonstration(opt->run)
                                                                               : eval::read_run_folder(opt->run);
    const std::string page = eval::view_page(*run.scene, run.replay, opt->config);
    write_file_atomically(opt->output, page, opt->force);
    log("wrote the replay of " + opt->run + " (" + run.replay.title + ", " +
        seconds_text(run.replay.t.back() - run.replay.t.front()) + ") to " + opt->output + " (" +
        std::to_string(page.size() / 1024) + " KiB)");
  };
}

}  // namespace seqsync::cli
