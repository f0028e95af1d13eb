// seqsync-hdf5: the program behind `seqsync import hdf5` (app/import_hdf5.hpp). seqsync parses and
// checks its options, then runs this program with the same arguments; it is a program of its own
// so that only it loads libhdf5. Exit codes as seqsync's (main.cpp).
#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "import_hdf5.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/version.hpp"

namespace {

void import(const seqsync::cli::Hdf5Command& command) {
  using namespace seqsync;
  Hdf5ImportConfig config = command.config;
  config.layout = command.layout == "aloha" ? Hdf5Layout::aloha : Hdf5Layout::robomimic;
  config.gripper_closed = command.gripper_closed == "low" ? GripperClosed::low : GripperClosed::high;
  if (command.gripper_threshold_given) config.gripper_threshold = command.gripper_threshold;
  if (std::string s = check(config); !s.empty()) throw ConfigError(s);
  const std::vector<std::filesystem::path> files(command.files.begin(), command.files.end());
  const DemoSet set = import_hdf5(files, config);
  char rate[64];
  std::snprintf(rate, sizeof(rate), " at %g Hz", set.task.rate_hz);
  cli::save_imported(set, command.dir, command.force, std::string(layout_name(config.layout)) + " episode");
  cli::log(std::string(layout_name(config.layout)) + ": " +
           counted(static_cast<long long>(set.task.flows.size()), "flow") + rate +
           (set.task.flows.size() == 1 ? " (one robot: no synchronisation points between flows)" : ""));
}

}  // namespace

int main(int argc, char** argv) {
  using namespace seqsync;
  install_interrupt_handling();
  CLI::App app{"seqsync-hdf5: seqsync's import of HDF5 episodes (run as seqsync import hdf5)"};
  app.set_version_flag("--version", std::string("seqsync-hdf5 ") + kVersion);
  app.require_subcommand(1);
  app.formatter(std::make_shared<cli::HelpFormatter>());
  const cli::Runner run = cli::add_import_hdf5(app, import);
  if (const std::optional<int> done = cli::parse_command_line(app, argc, argv)) return *done;
  return cli::run_reporting_errors(run);
}
