// seqsync import qualisys FILE.tsv... -o DIR --flow NAME=MARKER[,MARKER]... [--segmentation] [--fill-gaps] [--force]
// seqsync import hdf5 FILE.hdf5... -o DIR [--layout aloha|robomimic] [--rate HZ] [--gripper-threshold X] [--force]
// seqsync import rosbag BAG... -o DIR --map MAP.json [--rate HZ] [--fill-gaps] [--max-gap S]
//                      [--labels FLOW=TOPIC]... [--python PATH] [--force]
#include "cli_common.hpp"
#include "import_hdf5.hpp"
#include "seqsync/data/atomic_output.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"
#include "seqsync/ros/bag_import.hpp"
#include "seqsync/segment/qualisys.hpp"

namespace seqsync::cli {

namespace {

struct Options {
  std::vector<std::string> files, flows;
  std::string dir;
  QualisysImportConfig config;
  bool force = false;
};

struct RosbagOptions {
  std::vector<std::string> bags, labels;
  std::string dir, map;
  BagImportConfig config;
  bool force = false;
};

// --labels FLOW=TOPIC.
std::pair<std::string, std::string> parse_label_option(const std::string& entry) {
  const size_t eq = entry.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == entry.size())
    throw ConfigError("--labels: expected FLOW=TOPIC, got " + quoted_value(entry));
  return {entry.substr(0, eq), entry.substr(eq + 1)};
}

// `import rosbag`: the map's sources resampled from each bag (seqsync/ros/bag_import.hpp).
Runner add_import_rosbag(CLI::App* sub) {
  auto opt = std::make_shared<RosbagOptions>();
  CLI::App* rosbag = sub->add_subcommand(
      "rosbag",
      "ROS 1 bags: one CSV per bag (same stem), the map's sources resampled to a fixed rate (read with Debian's "
      "python3-rosbag; docs/ros_bags.md)");
  rosbag->add_option("BAG", opt->bags, "Bag files (BAG.bag ...)")->required();
  rosbag->add_option("-o,--output", opt->dir, "Folder to write (task.json + CSVs)")->type_name("DIR")->required();
  rosbag->add_option("--map", opt->map, "Topic map (seqsync-topic-map JSON; docs/formats.md, \"Topic map\")")
      ->required();
  rosbag->add_option("--rate", opt->config.rate_hz, "Resampling rate, Hz (default: the map's task rate_hz)")
      ->type_name("HZ");
  rosbag->add_flag("--fill-gaps", opt->config.fill_gaps,
                   "Interpolate across gaps between a source's messages instead of refusing them");
  rosbag->add_option("--max-gap", opt->config.max_gap, "Longest gap between two messages of a source (s)")
      ->capture_default_str();
  rosbag
      ->add_option("--labels", opt->labels,
                   "FLOW=TOPIC: a std_msgs/String topic of the flow's MP labels, over the map's labels (repeatable; "
                   "every flow or none)")
      ->type_name("FLOW=TOPIC");
  rosbag->add_option("--python", opt->config.python,
                     "Interpreter with python3-rosbag (default: $SEQSYNC_PYTHON, else /usr/bin/python3)");
  rosbag->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  return [opt, rosbag]() {
    if (!rosbag->parsed()) return;
    for (const auto& l : opt->labels) opt->config.labels.push_back(parse_label_option(l));
    const TopicMap map = read_topic_map(opt->map);
    if (std::string s = check(opt->config, map); !s.empty()) throw ConfigError(opt->map + ": " + s);
    const std::vector<std::filesystem::path> bags(opt->bags.begin(), opt->bags.end());
    check_folder_output(opt->dir, opt->force);  // before the bags are read
    const DemoSet set = import_rosbags(bags, map, opt->config);
    save_demo_set(set, opt->dir, opt->force);
    log("imported " + counted(static_cast<long long>(set.demos.size()), "bag") + " (" +
        counted(static_cast<long long>(set.task.features.size()), "feature") + " at " + number_text(set.task.rate_hz) +
        " Hz, " + (set.labelled() ? "labelled" : "unlabelled") + ") to " + opt->dir);
  };
}

}  // namespace

Runner add_import(CLI::App& app) {
  auto opt = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("import", "Import real recordings into a demonstration set");
  sub->require_subcommand(1);
  CLI::App* qualisys = sub->add_subcommand(
      "qualisys", "Qualisys motion-capture TSV exports: one CSV per TSV; markers become <marker>.x/.y/.z in metres");
  qualisys->add_option("FILE", opt->files, "TSV files (FILE.tsv ...)")->required();
  qualisys->add_option("-o,--output", opt->dir, "Folder to write (task.json + CSVs)")->required();
  qualisys
      ->add_option(
          "--flow", opt->flows,
          "NAME=MARKER[,MARKER]...: a flow whose controls NAME.x/.y/.z are the mean of the markers (repeatable)")
      ->type_name("NAME=MARKERS")
      ->required();
  qualisys->add_flag("--segmentation", opt->config.segmentation,
                     "Label every flow from <stem>_manually_segmented.json beside each TSV (vMCI style; frames outside "
                     "all segments are 'rest')");
  qualisys->add_flag("--fill-gaps", opt->config.fill_gaps,
                     "Interpolate missing marker samples (empty fields, 0 0 0) instead of refusing them");
  qualisys->add_flag("--force", opt->force, "Replace an existing non-empty output folder");
  const auto run_qualisys = [opt]() {
    for (const auto& f : opt->flows) opt->config.flows.push_back(parse_qualisys_flow(f));
    if (std::string s = check(opt->config); !s.empty()) throw ConfigError("--flow: " + s);
    const std::vector<std::filesystem::path> files(opt->files.begin(), opt->files.end());
    save_imported(import_qualisys(files, opt->config), opt->dir, opt->force, "recording");
  };
  // Parsed and checked here, run by seqsync-hdf5, the one program that links libhdf5 (import_hdf5.hpp).
  const Runner run_hdf5 =
      add_import_hdf5(*sub, [](const Hdf5Command&) { run_companion_program("seqsync-hdf5", "import"); });
  Runner run_rosbag = add_import_rosbag(sub);
  return [run_qualisys, qualisys, run_hdf5, run_rosbag]() {
    run_rosbag();
    run_hdf5();
    if (qualisys->parsed()) run_qualisys();
  };
}

}  // namespace seqsync::cli
