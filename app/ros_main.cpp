// seqsync-ros: the program behind `seqsync ros executor` and `seqsync ros sim` (app/ros_nodes.hpp).
// seqsync parses and checks their options, then runs this program with the same arguments; it is
// a program of its own so that only it loads roscpp. Exit codes as seqsync's (main.cpp).
#include <iostream>

#include "cli_common.hpp"
#include "ros_nodes.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/learn/classifier.hpp"
#include "seqsync/version.hpp"

int main(int argc, char** argv) {
  using namespace seqsync;
  install_interrupt_handling();
  seqsync::silence_libraries();
  CLI::App app{"seqsync-ros: the ROS 1 nodes of seqsync (run as seqsync ros executor|sim)"};
  app.set_version_flag("--version", std::string("seqsync-ros ") + kVersion);
  app.require_subcommand(1);
  app.formatter(std::make_shared<cli::HelpFormatter>());
  std::vector<char*> args(argv, argv + argc);
  std::vector<std::string> ros_arguments = cli::take_ros_arguments(args, 1);  // for ros::init
  const std::vector<cli::Runner> commands =
      cli::add_ros_nodes(app, {rosnode::run_executor_node, rosnode::run_sim_node, std::move(ros_arguments)});
  if (const std::optional<int> done = cli::parse_command_line(app, static_cast<int>(args.size()), args.data()))
    return *done;
  return cli::run_reporting_errors([&]() {
    for (const cli::Runner& run : commands) run();
  });
}
