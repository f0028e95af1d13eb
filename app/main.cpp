// seqsync: the command-line tool, a thin layer over the library.
// Exit codes: 0 success, 2 bad input or configuration, 1 a failing machine or any other failure
// (run_reporting_errors, cli_common.hpp), 130 and 143 interrupted by SIGINT and SIGTERM.
#include <malloc.h>

#include <iostream>

#include "cli_common.hpp"
#include "distributed.hpp"
#ifdef SEQSYNC_WITH_ROS
#include "ros_nodes.hpp"
#endif
#include "seqsync/data/error.hpp"
#include "seqsync/data/interrupt.hpp"
#include "seqsync/learn/classifier.hpp"
#include "seqsync/version.hpp"

int main(int argc, char** argv) {
  using namespace seqsync;
  // Blocks up to 32 MiB come from the heap, and freed memory stays in the process for the next
  // block: learn, eval and demo allocate and free blocks of that size all along, and a fresh page
  // costs a fault (about 10 us each on the CI's virtual machines; docs/performance.md).
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // First, before any thread starts: SIGINT and SIGTERM remove temporary outputs (exit 130, 143).
  install_interrupt_handling();
  seqsync::silence_libraries();
  // Under mpirun or srun: ranks > 0 leave the command line's errors to rank 0 (distributed.hpp).
  cli::prepare_distribution();
  CLI::App app{"seqsync: learn sequential bimanual skills from demonstrations, with synchronisation points"};
  app.set_version_flag("--version", std::string("seqsync ") + kVersion);
  app.require_subcommand(1);
  app.formatter(std::make_shared<cli::HelpFormatter>());  // before the subcommands, which take it
  std::vector<std::pair<CLI::App*, cli::Runner>> commands;
  auto add = [&](cli::Runner (*register_fn)(CLI::App&)) {
    const size_t before = app.get_subcommands({}).size();
    cli::Runner run = register_fn(app);
    commands.emplace_back(app.get_subcommands({})[before], std::move(run));
  };
  add(cli::add_sync_points);
  add(cli::add_learn);
  add(cli::add_replay);
  add(cli::add_graph);
  add(cli::add_generate);
  // Subcommands of later stages register here.
#ifdef SEQSYNC_WITH_SIM
  add(cli::add_teach);
  add(cli::add_reproduce);
  add(cli::add_eval);
  add(cli::add_demo);
  add(cli::add_sweep);
  add(cli::add_view);
#endif
  add(cli::add_segment);
  add(cli::add_segment_score);
  add(cli::add_import);
  add(cli::add_bench);
#if defined(SEQSYNC_WITH_SIM) || defined(SEQSYNC_WITH_ROS)
  add(cli::add_ros);
#endif
  // `ros executor|sim` take ROS's own arguments (FROM:=TO, __name:=...); seqsync-ros passes them on.
  std::vector<char*> args(argv, argv + argc);
#ifdef SEQSYNC_WITH_ROS
  if (args.size() > 1 && std::string(args[1]) == "ros") cli::take_ros_arguments(args, 2);
#endif
  if (const std::optional<int> done = cli::parse_command_line(app, static_cast<int>(args.size()), args.data()))
    return *done;
  const int code = cli::run_reporting_errors([&]() {
    for (auto& [sub, run] : commands)
      if (sub->parsed()) run();
  });
  return cli::finish_distribution(code);
}
