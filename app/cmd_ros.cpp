// seqsync ros ...: the ROS command group. `ros teach` (app/cmd_ros_teach.cpp, with the simulator)
// writes bags and needs no ROS master; the nodes (`ros executor`, `ros sim`) register through
// add_ros_nodes when seqsync is built with SEQSYNC_BUILD_ROS, and run in the seqsync-ros program.
#include "cli_common.hpp"
#ifdef SEQSYNC_WITH_ROS
#include "ros_nodes.hpp"
#endif

namespace seqsync::cli {

#ifdef SEQSYNC_WITH_SIM
Runner add_ros_teach(CLI::App& ros);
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
  // Parsed and checked here, run by seqsync-ros (app/ros_nodes.hpp).
  for (Runner& r : add_ros_nodes(*ros, ros_program_runners())) runners.push_back(std::move(r));
#endif
  return [runners]() {
    for (const Runner& run : runners) run();
  };
}

}  // namespace seqsync::cli
