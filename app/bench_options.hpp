// The options of `seqsync bench`, shared by the `seqsync` subcommand (which validates them and runs
// the seqsync-bench program) and by seqsync-bench itself (which measures): one definition, so the
// two cannot drift apart.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "cli_common.hpp"

namespace seqsync::cli {

struct BenchOptions {
  bool json = false;
  int repeats = 5;
  long steps = 500000;
  std::uint64_t seed = 1;
  std::string scene = "box";  // the scene whose teacher makes the data and whose closed loop is timed
};

// Registers --json, --repeats, --steps, --seed and --scene on `sub`, writing into `opt`.
inline void add_bench_options(CLI::App* sub, BenchOptions& opt) {
  sub->add_flag("--json", opt.json, "Print one JSON object");
  sub->add_option("--repeats", opt.repeats, "Timed repeats of learning and segmentation (median reported)")
      ->check(in_range(1, 100, true))
      ->capture_default_str();
  sub->add_option("--steps", opt.steps, "Executor steps timed per classifier")
      ->check(in_range(1000, 1e8, true))
      ->capture_default_str();
  sub->add_option("--seed", opt.seed, "Seed of the generated demonstrations")
      ->check(non_negative_integer())
      ->capture_default_str();
  sub->add_option("--scene", opt.scene,
                  "Scene (built-in name or scene file) of the data and the closed loop (built with the simulator)")
      ->capture_default_str();
}

// The command line that gives seqsync-bench the same options (program name excluded).
inline std::vector<std::string> bench_arguments(const BenchOptions& opt) {
  std::vector<std::string> args;
  if (opt.json) args.push_back("--json");
  for (const auto& [name, value] : {std::pair<const char*, std::string>{"--repeats", std::to_string(opt.repeats)},
                                    {"--steps", std::to_string(opt.steps)},
                                    {"--seed", std::to_string(opt.seed)},
                                    {"--scene", opt.scene}}) {
    args.push_back(name);
    args.push_back(value);
  }
  return args;
}

inline constexpr const char* kBenchDescription =
    "Measure the headline performance figures on generated box-task data (under a minute)";

}  // namespace seqsync::cli
