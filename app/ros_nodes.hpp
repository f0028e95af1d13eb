// The `ros executor` and `ros sim` subcommands (app/cmd_ros_nodes.cpp), one definition for both
// programs that have them: `seqsync`, which parses and checks them, then runs the seqsync-ros
// program with the same arguments (so the seqsync executable does not link roscpp, whose libraries
// would cost every seqsync process about 25 ms of loading before main), and seqsync-ros, which
// runs the nodes (app/ros_main.cpp). Includes no ROS.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "cli_common.hpp"
#include "seqsync/rosnode/nodes.hpp"

namespace seqsync::cli {

// What runs a node once its options are parsed: the node itself (seqsync-ros), or seqsync-ros.
struct RosNodeRunners {
  std::function<void(const rosnode::ExecutorNodeOptions&)> executor;
  std::function<bool(const rosnode::SimNodeOptions&)> sim;  // true: the task succeeded
  std::vector<std::string> ros_arguments;                   // ROS's own (take_ros_arguments), into the options
};

// Adds `executor` and `sim` to `group`; returns their runners (each runs only when its subcommand
// was given): a signal ends a node cleanly (exit 130 or 143), a failed task is exit 3.
std::vector<Runner> add_ros_nodes(CLI::App& group, const RosNodeRunners& run);

// ROS's own arguments on a node's command line, as rosrun and roslaunch give them: every argument
// with ":=" (a remapping FROM:=TO, __name:=, __ns:=, __log:=, a private parameter _NAME:=VALUE), as
// ros::init takes them. When args[at] is one of the subcommands above (`executor`, `sim`), they are
// moved out of the arguments after it and returned in their order; otherwise nothing changes.
std::vector<std::string> take_ros_arguments(std::vector<char*>& args, size_t at);

// seqsync's runners: replace this process by seqsync-ros (next to the running executable) with
// the arguments that followed `ros` on this process's command line (/proc/self/cmdline). Throws MachineError when it
// cannot be started.
RosNodeRunners ros_program_runners();

}  // namespace seqsync::cli
