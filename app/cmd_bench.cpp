// seqsync bench [--json] [--repeats N] [--steps N] [--seed N]
// The shipped CLI is not a benchmark harness: counting allocations needs a replaced malloc, which
// only the separate seqsync-bench program has (bench/seqsync_bench.cpp). This subcommand checks
// the options and then runs seqsync-bench from the folder of the running executable (installed and
// build trees both keep the two side by side), so output, --json contract and exit code are
// seqsync-bench's own.
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "bench_options.hpp"
#include "cli_common.hpp"
#include "seqsync/data/error.hpp"

namespace seqsync::cli {

namespace {

namespace fs = std::filesystem;

// seqsync-bench next to the running executable.
fs::path bench_program() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw MachineError("cannot find the running executable (/proc/self/exe): " + ec.message());
  return exe.parent_path() / "seqsync-bench";
}

}  // namespace

Runner add_bench(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", kBenchDescription);
  add_bench_options(sub, *opt);
  return [opt]() {
    const fs::path program = bench_program();
    std::string name = program.string();
    std::vector<std::string> args = bench_arguments(*opt);
    std::vector<char*> argv{name.data()};
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::cout.flush();
    std::cerr.flush();
    ::execv(name.c_str(), argv.data());
    // Only reached when the program could not be started.
    throw MachineError("cannot run " + name + ": " + std::strerror(errno) +
                       " (seqsync bench needs the seqsync-bench program installed next to seqsync)");
  };
}

}  // namespace seqsync::cli
