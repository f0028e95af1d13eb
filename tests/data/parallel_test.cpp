// run_parallel: every job runs exactly once whatever the number of threads, failures are rethrown
// after all jobs ran, and a machine that cannot start the threads asked for does not abort.
#include "seqsync/data/parallel.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace seqsync {
namespace {

// Runs `count` jobs on `threads` threads; true when each ran exactly once.
bool each_job_once(int count, int threads) {
  std::vector<std::atomic<int>> runs(static_cast<size_t>(count));
  run_parallel(count, threads, [&](int j) { runs[static_cast<size_t>(j)]++; });
  for (const auto& r : runs)
    if (r.load() != 1) return false;
  return true;
}

TEST(RunParallel, EveryJobOnceForAnyThreadCount) {
  for (int threads : {0, 1, 2, 7, 100})
    for (int count : {0, 1, 5, 64})
      EXPECT_TRUE(each_job_once(count, threads)) << threads << " threads, " << count << " jobs";
}

TEST(RunParallel, FirstFailureRethrownAfterAllJobs) {
  std::atomic<int> ran{0};
  EXPECT_THROW(run_parallel(20, 4,
                            [&](int j) {
                              ran++;
                              if (j % 5 == 0) throw std::runtime_error("job " + std::to_string(j));
                            }),
               std::runtime_error);
  EXPECT_EQ(ran.load(), 20);
}

// Worker ids name threads: below parallel_workers, and never two jobs at once on one id (each
// job marks its worker busy, and a second job on a busy worker would see the mark).
TEST(RunParallel, WorkerIdsAreBelowTheCountAndNeverShared) {
  EXPECT_EQ(parallel_workers(0, 4), 1);
  EXPECT_EQ(parallel_workers(3, 8), 3);
  EXPECT_EQ(parallel_workers(100, 2), 2);
  EXPECT_GE(parallel_workers(100, 0), 1);
  for (int threads : {0, 1, 2, 5}) {
    const int workers = parallel_workers(200, threads);
    std::vector<std::atomic<int>> busy(static_cast<size_t>(workers));
    std::vector<std::atomic<int>> runs(200);
    std::atomic<int> overlaps{0}, out_of_range{0};
    run_parallel_with_worker(200, threads, [&](int j, int worker) {
      if (worker < 0 || worker >= workers) {
        out_of_range++;
        return;
      }
      if (busy[static_cast<size_t>(worker)].exchange(1) != 0) overlaps++;
      runs[static_cast<size_t>(j)]++;
      volatile double x = 0.0;
      for (int k = 0; k < 2000; ++k) x = x + k;  // long enough for the threads to overlap
      busy[static_cast<size_t>(worker)] = 0;
    });
    EXPECT_EQ(out_of_range.load(), 0) << threads;
    EXPECT_EQ(overlaps.load(), 0) << threads;
    for (const auto& r : runs) EXPECT_EQ(r.load(), 1);
  }
}

// The address space of the process, in bytes (VmSize of /proc/self/status).
long address_space_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmSize:", 0) == 0) return std::stol(line.substr(7)) * 1024;
  return -1;
}

// `--threads 600` on a machine that cannot start 600 threads used to std::terminate ("terminate
// called without an active exception"). A child process with room for a few thread stacks only
// asks for 400 threads: it must run every job, on fewer threads, and exit normally.
TEST(RunParallel, FallsBackToFewerThreadsWhenTheMachineRefuses) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer reserves its shadow memory: an address-space limit does not fit";
#endif
  const long vm = address_space_bytes();
  ASSERT_GT(vm, 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // Room for a handful of 8 MiB thread stacks, not for 400.
    const rlim_t limit = static_cast<rlim_t>(vm) + 64L * 1024 * 1024;
    const rlimit lim{limit, limit};
    if (::setrlimit(RLIMIT_AS, &lim) != 0) ::_exit(3);
    bool ok = false;
    try {
      ok = each_job_once(2000, 400);
    } catch (...) {
      ::_exit(4);
    }
    ::_exit(ok ? 0 : 5);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace seqsync
