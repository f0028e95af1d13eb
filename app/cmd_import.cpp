// seqsync import qualisys FILE.tsv... -o DIR --flow NAME=MARKER[,MARKER]... [--segmentation] [--fill-gaps] [--force]
#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/segment/qualisys.hpp"

namespace seqsync::cli {

namespace {

struct Options {
  std::vector<std::string> files, flows;
  std::string dir;
  QualisysImportConfig config;
  bool force = false;
};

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
  return [opt, qualisys]() {
    if (!qualisys->parsed()) return;
    for (const auto& f : opt->flows) opt->config.flows.push_back(parse_qualisys_flow(f));
    if (std::string s = check(opt->config); !s.empty()) throw ConfigError("--flow: " + s);
    const std::vector<std::filesystem::path> files(opt->files.begin(), opt->files.end());
    const DemoSet set = import_qualisys(files, opt->config);
    save_demo_set(set, opt->dir, opt->force);
    log("imported " + counted(static_cast<long long>(set.demos.size()), "recording") + " (" +
        counted(static_cast<long long>(set.task.features.size()), "feature") + ", " +
        (set.labelled() ? "labelled from the manual segmentations" : "unlabelled") + ") to " + opt->dir);
  };
}

}  // namespace seqsync::cli
