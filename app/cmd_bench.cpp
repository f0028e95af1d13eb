// seqsync bench [--json] [--repeats N] [--steps N] [--seed N]
// The shipped CLI is not a benchmark harness: counting allocations needs a replaced malloc, which
// only the separate seqsync-bench program has (bench/seqsync_bench.cpp). This subcommand checks
// the options and then runs seqsync-bench from the folder of the running executable (installed and
// build trees both keep the two side by side), so output, --json contract and exit code are
// seqsync-bench's own.
#include "bench_options.hpp"
#include "cli_common.hpp"

namespace seqsync::cli {

Runner add_bench(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", kBenchDescription);
  add_bench_options(sub, *opt);
  return [opt]() { run_beside("seqsync-bench", bench_arguments(*opt)); };
}

}  // namespace seqsync::cli
