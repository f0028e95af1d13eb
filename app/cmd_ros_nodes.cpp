// seqsync ros executor MODEL.json --map MAP.json [--max-age S] [--start FLOW=SECONDS]... [--wait-start]
//   [--rate HZ] [--tick-on TOPIC] [--duration S] [--node-name NAME]
// seqsync ros sim --scene NAME|FILE [--seed S] [--rate X] [--start-jitter] [--model MODEL.json]
//   [--max-speed V] [--omega W] [--wait S] [--json]: exit 3 when the task failed.
// The ROS 1 nodes (src/rosnode/, docs/ros.md); built with SEQSYNC_BUILD_ROS.

#include <algorithm>
#include <cstring>

#include "ros_nodes.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"

namespace seqsync::cli {

namespace {
constexpr const char* kExecutorCommand = "executor";
constexpr const char* kSimCommand = "sim";
constexpr const char* kRosArgumentsHelp =
    "ROS arguments (every argument with :=), as rosrun and roslaunch give them, go to ros::init:\n"
    "  FROM:=TO         remaps a topic: a map's source (/box/pose:=/vrpn/box/pose) or an output\n"
    "  __name:=NAME     the node's name (over --node-name); __ns:=, __log:=, __master:= likewise\n"
    "  _PARAM:=VALUE    a private parameter (_max_age:=0.3); an option given wins over it";
}  // namespace

std::vector<Runner> add_ros_nodes(CLI::App& group, const RosNodeRunners& run) {
  CLI::App* ros = &group;
  std::vector<Runner> commands;
  {
    auto opt = std::make_shared<rosnode::ExecutorNodeOptions>();
    CLI::App* sub = ros->add_subcommand(
        kExecutorCommand, "Run a model as a ROS node: the map's topics in, each flow's MP, goal and status out");
    sub->add_option("MODEL", opt->model, "Model file (from seqsync learn)")->required();
    sub->add_option("--map", opt->map, "Topic map file (seqsync-topic-map; ros teach writes one)")
        ->type_name("MAP.json")
        ->required();
    CLI::Option* age = sub->add_option("--max-age", opt->max_age,
                                       "Inputs older than this (s) hold every flow with status stale [param ~max_age]")
                           ->check(positive_number())
                           ->capture_default_str();
    sub->add_option("--start", opt->starts, "Delay a flow's start: FLOW=SECONDS [param ~start/FLOW]")
        ->type_name("FLOW=SECONDS");
    sub->add_flag("--wait-start", opt->wait_start,
                  "Start the flows at the first /seqsync/start message, not at once [param ~wait_start]");
    sub->add_option("--rate", opt->rate, "Tick rate (Hz; default: the model's) [param ~rate]")
        ->check(positive_number());
    sub->add_option("--tick-on", opt->tick_on,
                    "Step on each message of this source topic instead of the timer [param ~tick_on]")
        ->type_name("TOPIC");
    sub->add_option("--duration", opt->duration, "Exit after this many seconds of ROS time since the start (0: run on)")
        ->check(in_range(0.0, 86400.0));
    sub->add_option("--node-name", opt->node_name, "The node's name (__name:= overrides it)")
        ->type_name("NAME")
        ->capture_default_str();
    sub->footer(kRosArgumentsHelp);
    commands.emplace_back([sub, opt, age, run]() {
      if (!sub->parsed()) return;
      opt->max_age_given = age->count() > 0;
      opt->ros_arguments = run.ros_arguments;
      const CooperativeInterrupt cooperative;  // a signal ends the node cleanly (unregistered)
      run.executor(*opt);
      if (interrupt_requested()) throw Interrupted(interrupt_signal(), "ros executor: stopped");
    });
  }
  {
    auto opt = std::make_shared<rosnode::SimNodeOptions>();
    CLI::App* sub = ros->add_subcommand(
        kSimCommand,
        "Run a simulated scene as a ROS node (/clock, /tf, poses, contacts) driven by /seqsync/<flow>/goal");
    sub->add_option("--scene", opt->scene, scene_option_help())->required();
    sub->add_option("--seed", opt->seed, "Seed of the objects' start jitter")
        ->check(non_negative_integer())
        ->capture_default_str();
    sub->add_option("--rate", opt->rate, "Pace: this many times real time")
        ->check(in_range(0.01, 100))
        ->capture_default_str();
    sub->add_flag("--start-jitter", opt->start_jitter, "Start each object uniformly within its scene jitter (seeded)");
    sub->add_option("--model", opt->model, "Model file: use its learned per-MP speed limits (by MP name)");
    sub->add_option("--max-speed", opt->max_speed, "Attractor speed limit (m/s; 0: the model's or the simulation's)")
        ->check(in_range(0.0, 10.0));
    sub->add_option("--omega", opt->omega, "Attractor natural frequency (rad/s; 0: the simulation's)")
        ->check(in_range(0.0, 100.0));
    sub->add_option("--wait", opt->wait, "Seconds to wait for the executor's publishers")
        ->check(positive_number())
        ->capture_default_str();
    sub->add_option("--node-name", opt->node_name, "The node's name (__name:= overrides it)")
        ->type_name("NAME")
        ->capture_default_str();
    sub->footer(kRosArgumentsHelp);
    sub->add_flag("--json", opt->json, "Print the outcome as JSON");
    commands.emplace_back([sub, opt, run]() {
      if (!sub->parsed()) return;
      opt->ros_arguments = run.ros_arguments;
      const CooperativeInterrupt cooperative;
      const bool success = run.sim(*opt);
      if (interrupt_requested()) throw Interrupted(interrupt_signal(), "ros sim: stopped before the outcome");
      if (!success) throw TaskFailed("ros sim: the task failed (outcome above)");
    });
  }
  return commands;
}

std::vector<std::string> take_ros_arguments(std::vector<char*>& args, size_t at) {
  std::vector<std::string> taken;
  if (at >= args.size() || (std::strcmp(args[at], kExecutorCommand) != 0 && std::strcmp(args[at], kSimCommand) != 0))
    return taken;
  const auto ros = [](const char* a) { return std::strstr(a, ":=") != nullptr; };
  for (size_t k = at + 1; k < args.size(); ++k)
    if (ros(args[k])) taken.emplace_back(args[k]);
  args.erase(std::remove_if(args.begin() + static_cast<std::ptrdiff_t>(at) + 1, args.end(), ros), args.end());
  return taken;
}

RosNodeRunners ros_program_runners() {
  return {[](const rosnode::ExecutorNodeOptions&) { run_companion_program("seqsync-ros", "ros"); },
          [](const rosnode::SimNodeOptions&) -> bool { run_companion_program("seqsync-ros", "ros"); },
          {}};  // seqsync-ros takes the ROS arguments from the same command line
}

}  // namespace seqsync::cli
