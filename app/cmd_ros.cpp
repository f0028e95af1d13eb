// seqsync ros ...: the ROS command group. `ros teach` (app/cmd_ros_teach.cpp, with the simulator)
// writes bags and needs no ROS master; the nodes (`ros executor`, `ros sim`) register through
// add_ros_nodes when seqsync is built with SEQSYNC_BUILD_ROS.
#include "cli_common.hpp"

namespace seqsync::cli {

#ifdef SEQSYNC_WITH_SIM
Runner add_ros_teach(CLI::App& ros);
#endif
#ifdef SEQSYNC_WITH_ROS
// Adds the ROS nodes' subcommands to the group; returns their runners (each runs only when its
// subcommand was given).
std::vector<Runner> add_ros_nodes(CLI::App& ros);
#endif

Runner add_ros(CLI::App& app) {
  CLI::App* ros =
      app.add_subcommand("ros", "ROS 1: demonstrations as rosbags, and the executor and the simulator as nodes");
  ros->require_subcommand(1);
  std::vector<Runner> runners;
#ifdef SEQSYNC_WITH_SIM
  runners.push_back(add_ros_teach(*ros));
#endif
#ifdef SEQSYNC_WITH_ROS
  for (Runner& r : add_ros_nodes(*ros)) runners.push_back(std::move(r));
#endif
  return [runners]() {
    for (const Runner& run : runners) run();
  };
}

}  // namespace seqsync::cli
