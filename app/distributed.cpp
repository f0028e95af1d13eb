#include "distributed.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <climits>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "cli_common.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/parallel.hpp"

#ifdef SEQSYNC_WITH_MPI
#include <dlfcn.h>

#include <filesystem>

#include "mpi_transport.hpp"
#endif

namespace seqsync::cli {

namespace {

// The launchers' variables: Open MPI's mpirun (OMPI_*), PMIx launchers (Open MPI 4+, Slurm's
// srun --mpi=pmix), PMI-1/2 (MPICH's hydra, srun --mpi=pmi2).
const char* first_env(std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (const char* v = std::getenv(n); v != nullptr && *v != '\0') return v;
  return nullptr;
}

int env_number(std::initializer_list<const char*> names, int fallback) {
  const char* v = first_env(names);
  return v != nullptr ? std::atoi(v) : fallback;
}

struct Distribution {
  bool launched = false;
  bool started = false;   // MPI initialised
  bool gathered = false;  // rank 0 has every item's result: the other ranks have nothing left to send
  int rank = 0, size = 1;
  int quiet_stderr = -1;  // ranks > 0 before MPI starts: the real stderr, put aside (fd 2 is /dev/null)
};

Distribution& distribution() {
  static Distribution d;
  return d;
}

void speak_again() {
  Distribution& d = distribution();
  if (d.quiet_stderr < 0) return;
  std::fflush(stderr);
  ::dup2(d.quiet_stderr, STDERR_FILENO);
  ::close(d.quiet_stderr);
  d.quiet_stderr = -1;
}

// One finished item of this process, from the worker threads to the thread that talks to MPI.
struct Finished {
  int item = 0;
  std::string bytes;
};

// The items of this process (item i belongs to rank i mod size), run on its threads in the
// background; the calling thread takes their results from next() (MPI_THREAD_FUNNELED: only it
// calls MPI). The first failure stops the items not yet started.
class LocalItems {
 public:
  LocalItems(std::vector<int> items, int threads, const std::function<std::string(int)>& run)
      : items_(std::move(items)), run_(run), worker_([this, threads]() { work(threads); }) {}
  ~LocalItems() {
    stop_ = true;
    worker_.join();
  }
  size_t size() const { return items_.size(); }
  // Waits up to `wait` for results; returns those finished (empty on timeout). Rethrows an item's
  // failure (its item in failed_item()).
  std::deque<Finished> next(std::chrono::milliseconds wait) {
    std::unique_lock<std::mutex> lock(mutex_);
    ready_.wait_for(lock, wait, [&]() { return !finished_.empty() || failure_ || all_done_; });
    if (failure_) std::rethrow_exception(failure_);
    return std::exchange(finished_, {});
  }
  bool all_done() {
    std::lock_guard<std::mutex> lock(mutex_);
    return all_done_ && finished_.empty();
  }
  int failed_item() const { return failed_item_; }

 private:
  void work(int threads) {
    try {
      run_parallel(static_cast<int>(items_.size()), threads, [this](int k) {
        if (stop_) return;
        const int item = items_[static_cast<size_t>(k)];
        try {
          std::string bytes = run_(item);
          std::lock_guard<std::mutex> lock(mutex_);
          finished_.push_back({item, std::move(bytes)});
        } catch (...) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (!failure_) {
            failure_ = std::current_exception();
            failed_item_ = item;
          }
          stop_ = true;
        }
        ready_.notify_one();
      });
    } catch (...) {  // the pool itself (every item's own failure is caught above)
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    all_done_ = true;
    ready_.notify_one();
  }

  const std::vector<int> items_;
  const std::function<std::string(int)>& run_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<Finished> finished_;
  std::exception_ptr failure_;
  int failed_item_ = -1;
  bool all_done_ = false;
  std::atomic<bool> stop_{false};
  std::thread worker_;  // last: started once the members above exist
};

#ifdef SEQSYNC_WITH_MPI
constexpr int kResultTag = 17;

// The module with the MPI calls (mpi_transport.hpp): next to the executable in the build tree, in
// SEQSYNC_MPI_MODULE_DIR (relative to the executable's folder) once installed. Opened with
// RTLD_GLOBAL: Open MPI's own components, which it opens in turn, look for its symbols there.
const MpiTransport& mpi() {
  static const MpiTransport* const transport = []() {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw MachineError("cannot find the running executable (/proc/self/exe): " + ec.message());
    std::string tried;
    for (const fs::path& dir : {exe.parent_path(), exe.parent_path() / SEQSYNC_MPI_MODULE_DIR}) {
      const fs::path file = (dir / "libseqsync_mpi.so").lexically_normal();
      if (!fs::exists(file, ec)) {
        tried += (tried.empty() ? "" : ", ") + file.string();
        continue;
      }
      void* module = ::dlopen(file.c_str(), RTLD_NOW | RTLD_GLOBAL);
      if (module == nullptr) throw MachineError("cannot open " + file.string() + ": " + ::dlerror());
      using Entry = const MpiTransport* (*)();
      const auto entry = reinterpret_cast<Entry>(::dlsym(module, "seqsync_mpi_transport"));
      if (entry == nullptr)
        throw MachineError(file.string() + " is not seqsync's MPI module (no seqsync_mpi_transport)");
      return entry();
    }
    throw MachineError("seqsync's MPI module is missing (looked for " + tried +
                       "): it is built and installed with seqsync when SEQSYNC_BUILD_MPI is on");
  }();
  return *transport;
}

void start_mpi() {
  Distribution& d = distribution();
  const MpiTransport& transport = mpi();
  const int started = transport.start(&d.rank, &d.size);
  if (started == 1) throw MachineError("MPI_Init_thread failed");
  d.started = true;
  speak_again();
  if (started == 2) {
    log("machine error: this MPI library cannot be used from a program with threads (MPI_THREAD_FUNNELED)");
    transport.abort(1);
  }
}

// Rank > 0: an item failed. Its message, as the command would report it, then the job ends.
[[noreturn]] void abort_job(const Distribution& d, int item, const std::exception_ptr& failure) {
  log("rank " + std::to_string(d.rank) + " of " + std::to_string(d.size) + " failed" +
      (item >= 0 ? " at work item " + std::to_string(item) : std::string()));
  const int code = run_reporting_errors([&]() { std::rethrow_exception(failure); });
  std::cerr << std::flush;
  mpi().abort(code == 0 ? 1 : code);
  std::abort();  // MPI_Abort does not return
}

void send_result(const Finished& f) {
  std::string message(sizeof(std::int32_t), '\0');
  const auto item = static_cast<std::int32_t>(f.item);
  std::memcpy(message.data(), &item, sizeof(item));
  message += f.bytes;
  if (message.size() > static_cast<size_t>(INT_MAX)) throw MachineError("a work item's result exceeds 2 GiB");
  mpi().send(message.data(), static_cast<int>(message.size()), kResultTag);
}

// Rank 0: a result of another rank, if one has arrived.
bool receive_result(const Distribution& d, int count, std::vector<char>& seen,
                    const std::function<void(int, std::string)>& on_result) {
  int source = -1, bytes = 0;
  if (!mpi().probe(kResultTag, &source, &bytes)) return false;
  std::string message(static_cast<size_t>(bytes), '\0');
  mpi().receive(message.data(), bytes, source, kResultTag);
  std::int32_t item = -1;
  if (message.size() >= sizeof(item)) std::memcpy(&item, message.data(), sizeof(item));
  if (item < 0 || item >= count || item % d.size != source || seen[static_cast<size_t>(item)])
    throw MachineError("rank " + std::to_string(source) + " sent a result for no work item of its own");
  seen[static_cast<size_t>(item)] = 1;
  on_result(item, message.substr(sizeof(item)));
  return true;
}
#endif

}  // namespace

bool mpi_launched() { return first_env({"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) != nullptr; }

void prepare_distribution() {
  Distribution& d = distribution();
  d.launched = mpi_launched();
  if (!d.launched) return;
  d.rank = env_number({"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK"}, 0);
  d.size = env_number({"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}, 1);
  if (d.rank == 0) return;
  // Until MPI starts, this rank's stderr goes nowhere: its command-line and configuration errors
  // (and an interrupt's notice when mpirun ends the job) are rank 0's to report.
  const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null < 0) return;
  d.quiet_stderr = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 0);
  if (d.quiet_stderr >= 0) ::dup2(null, STDERR_FILENO);
  ::close(null);
}

bool reporting_process() { return distribution().rank == 0; }

bool run_work_items(int count, int threads, const std::function<std::string(int)>& run,
                    const std::function<void(int, std::string)>& on_result) {
  Distribution& d = distribution();
  if (!d.launched || d.size <= 1) {
    // One process: every item here, results passed on as they finish.
    std::mutex result_mutex;
    run_parallel(count, threads, [&](int item) {
      std::string bytes = run(item);
      std::lock_guard<std::mutex> lock(result_mutex);
      on_result(item, std::move(bytes));
    });
    return true;
  }
#ifndef SEQSYNC_WITH_MPI
  (void)run;
  (void)on_result;
  speak_again();
  throw ConfigError(
      "this seqsync was built without MPI (SEQSYNC_BUILD_MPI), so under mpirun or srun every one of the " +
      std::to_string(d.size) +
      " processes would run the whole command: run it as one process, or "
      "rebuild with libopenmpi-dev installed");
#else
  if (!d.started) start_mpi();
  std::vector<int> mine;
  for (int i = d.rank; i < count; i += d.size) mine.push_back(i);
  LocalItems local(std::move(mine), threads, run);
  constexpr std::chrono::milliseconds kPoll(1);
  if (d.rank != 0) {
    try {
      while (!local.all_done())
        for (const Finished& f : local.next(std::chrono::milliseconds(100))) send_result(f);
    } catch (...) {
      abort_job(d, local.failed_item(), std::current_exception());
    }
    return false;
  }
  const int remote = count - static_cast<int>(local.size());
  int received = 0;
  std::vector<char> seen(static_cast<size_t>(count), 0);
  while (received < remote || !local.all_done()) {
    // Local results wait at most kPoll while others' are due, so neither holds the other up.
    if (local.all_done())
      std::this_thread::sleep_for(kPoll);
    else
      for (Finished& f : local.next(received < remote ? kPoll : std::chrono::milliseconds(100)))
        on_result(f.item, std::move(f.bytes));
    while (received < remote && receive_result(d, count, seen, on_result)) ++received;
  }
  d.gathered = true;
  return true;
#endif
}

int finish_distribution(int exit_code) {
#ifdef SEQSYNC_WITH_MPI
  const Distribution& d = distribution();
  if (d.started) {
    std::cout << std::flush;
    std::cerr << std::flush;
    // A failure before rank 0 has every result ends the job at once (no rank is left waiting);
    // after (a failed task, exit 3: results printed) every rank finishes normally.
    if (exit_code != 0 && !(d.rank == 0 && d.gathered)) mpi().abort(exit_code);
    mpi().finalize();
  }
#endif
  return exit_code;
}

}  // namespace seqsync::cli
