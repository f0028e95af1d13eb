// seqsync ros teach --scene NAME|FILE -o BAG_DIR [--demos N] [--seed S] [--teacher scripted|human]
//                   [--rate HZ] [--python PATH] [--force]
// Records the scene's teacher's demonstrations (the same as `seqsync teach` with the same options)
// as rosbags, BAG_DIR/demo_01.bag ..., with the topics a robot's drivers publish, and the scene's
// topic map BAG_DIR/map.json, for `seqsync import rosbag BAG_DIR/*.bag --map BAG_DIR/map.json`.
#include <cstdio>

#include "cmd_teach.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/ros/bag.hpp"
#include "seqsync/ros/scene_topic_map.hpp"

namespace seqsync::cli {

namespace {
struct Options {
  std::string scene, dir, teacher = "scripted", python;
  sim::TeacherConfig config;
  bool force = false;
  std::uint64_t max_memory = 0;
};
}  // namespace

Runner add_ros_teach(CLI::App& ros) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = ros.add_subcommand(
      "teach", "Record the scene teacher's demonstrations as rosbags (demo_01.bag, ...) with the topic map map.json");
  sub->add_option("--scene", opt->scene, scene_option_help())->required();
  sub->add_option("-o,--output", opt->dir, "Folder to write (demo_01.bag, ..., map.json)")
      ->type_name("BAG_DIR")
      ->required();
  sub->add_option("--teacher", opt->teacher, teacher_option_help())
      ->check(CLI::IsMember({"scripted", "human"}))
      ->capture_default_str();
  sub->add_option("--demos", opt->config.demonstrations, "Number of demonstrations")->capture_default_str();
  sub->add_option("--seed", opt->config.seed, "Seed of the random delays, jitter and scatter")->capture_default_str();
  sub->add_option("--rate", opt->config.control_rate_hz,
                  "Control and recording rate (Hz): one message per topic per tick")
      ->capture_default_str();
  sub->add_option("--python", opt->python,
                  "Interpreter with python3-rosbag (default: $SEQSYNC_PYTHON, else /usr/bin/python3)");
  sub->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  add_max_memory_option(sub, opt->max_memory);
  return [opt, sub]() {
    if (!sub->parsed()) return;
    const BagScript script = find_bag_script(opt->python);
    check_folder_output(opt->dir, opt->force);  // before the teacher runs
    opt->config.scene = sim::load_scene(opt->scene);
    opt->config.record_qpos = true;  // the joint states and hand orientations
    double seconds = 0.0;
    const sim::TeacherRun run = run_teacher(opt->config, opt->teacher, opt->max_memory, seconds);
    const sim::SceneModel& scene = *opt->config.scene;
    const TopicMap map = scene_topic_map(scene.spec(), opt->config.control_rate_hz);
    write_folder_atomically(opt->dir, opt->force, [&](const std::filesystem::path& dir) {
      std::vector<std::pair<std::filesystem::path, std::vector<BagMessage>>> bags;
      for (size_t m = 0; m < run.set.demos.size(); ++m) {
        const Demonstration& demo = run.set.demos[m];
        const std::string bag = std::filesystem::path(demo.name).stem().string() + ".bag";
        bags.emplace_back(dir / bag, demonstration_messages(scene, run.set, demo, run.qpos[m]));
      }
      write_bags(script, bags);
      write_text_file(dir / "map.json", topic_map_json(map));
    });
    char mean[32];
    std::snprintf(mean, sizeof(mean), "%.1f", seconds);
    log("wrote " + counted(static_cast<long long>(run.set.demos.size()), "bag") + " of the " + scene.name() +
        " scene (" + sim::to_string(opt->config.kind) + " teacher) and map.json to " + opt->dir + " (all succeeded, " +
        mean + " s each on average)");
  };
}

}  // namespace seqsync::cli
