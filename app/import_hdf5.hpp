// `seqsync import hdf5` (app/cmd_import_hdf5.cpp), one definition for both programs that have it:
// seqsync, which parses and checks the options, then runs seqsync-hdf5 with the same arguments
// (so the seqsync executable does not link libhdf5, which with its own dependencies, curl and
// Kerberos among them, would cost every seqsync process about 12 ms of loading before main), and
// seqsync-hdf5, which imports (app/hdf5_main.cpp).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "seqsync/segment/hdf5_import.hpp"

namespace seqsync::cli {

// The parsed command line of `import hdf5`.
struct Hdf5Command {
  std::vector<std::string> files;
  std::string dir, layout = "aloha", gripper_closed = "low";
  double gripper_threshold = 0.0;
  bool gripper_threshold_given = false;
  Hdf5ImportConfig config;  // rate and hysteresis as given; the rest from the fields above
  bool force = false;
};

// Adds `hdf5` to the `import` group; its runner calls run(command) when the subcommand was given.
Runner add_import_hdf5(CLI::App& group, std::function<void(const Hdf5Command&)> run);

}  // namespace seqsync::cli
