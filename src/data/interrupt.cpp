// The CLI's signal handling: a thread waits for SIGINT and SIGTERM with sigwait (the signals are
// blocked everywhere else), so its work is ordinary code, not a signal handler's async-signal-safe
// subset: it removes the registered temporaries and exits, or, inside a CooperativeInterrupt, asks
// the command to stop.
#include "seqsync/data/interrupt.hpp"

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <mutex>
#include <set>
#include <system_error>
#include <thread>

namespace seqsync {

namespace fs = std::filesystem;

namespace {

std::mutex registry_mutex;
std::set<fs::path>& registry() {
  static std::set<fs::path> paths;
  return paths;
}
std::atomic<int> cooperative{0};
std::atomic<int> requested{0};

void remove_temporaries() {
  std::lock_guard<std::mutex> lock(registry_mutex);
  for (const fs::path& p : registry()) {
    // A writer may still be adding files: a few tries.
    for (int attempt = 0; attempt < 5; ++attempt) {
      std::error_code ec;
      fs::remove_all(p, ec);
      if (!fs::exists(fs::symlink_status(p, ec))) break;
    }
  }
}

[[noreturn]] void exit_interrupted(int sig) {
  remove_temporaries();
  const char* name = sig == SIGINT ? "SIGINT" : "SIGTERM";
  std::fprintf(stderr, "\nseqsync: interrupted (%s): stopped; no output written, temporary files removed\n", name);
  std::fflush(stderr);
  ::_exit(128 + sig);
}

void wait_for_signals(sigset_t set) {
  while (true) {
    int sig = 0;
    if (sigwait(&set, &sig) != 0) continue;
    if (cooperative.load() > 0 && requested.load() == 0) {
      requested.store(sig);
      std::fprintf(stderr,
                   "\nseqsync: interrupted (%s): finishing what is under way to save it; interrupt again to stop "
                   "at once\n",
                   sig == SIGINT ? "SIGINT" : "SIGTERM");
      continue;
    }
    exit_interrupted(sig);
  }
}

}  // namespace

void install_interrupt_handling() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    if (pthread_sigmask(SIG_BLOCK, &set, nullptr) != 0) return;
    try {
      std::thread(wait_for_signals, set).detach();
    } catch (const std::system_error&) {
      pthread_sigmask(SIG_UNBLOCK, &set, nullptr);  // no waiter: the default action, as before
    }
  });
}

void register_temporary(const fs::path& path) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  registry().insert(path);
}

void unregister_temporary(const fs::path& path) {
  std::lock_guard<std::mutex> lock(registry_mutex);
  registry().erase(path);
}

CooperativeInterrupt::CooperativeInterrupt() { ++cooperative; }
CooperativeInterrupt::~CooperativeInterrupt() { --cooperative; }
bool interrupt_requested() { return requested.load() != 0; }
int interrupt_signal() { return requested.load(); }

}  // namespace seqsync
