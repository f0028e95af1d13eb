#include "seqsync/data/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace seqsync {

int parallel_workers(int count, int threads) {
  if (threads <= 0) threads = static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min(threads, count));
}

void run_parallel(int count, int threads, const std::function<void(int)>& job) {
  run_parallel_with_worker(count, threads, [&](int j, int) { job(j); });
}

void run_parallel_with_worker(int count, int threads, const std::function<void(int job, int worker)>& job) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto worker = [&](int id) {
    for (int j = next++; j < count; j = next++) {
      try {
        job(j, id);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  threads = parallel_workers(count, threads);
  // A thread the machine cannot start (a process or memory limit: `--threads 600`) is not an error:
  // the jobs run on the threads that did start, the calling thread at least. An exception escaping
  // here with threads still joinable would std::terminate the program.
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(threads - 1));
  for (int i = 1; i < threads; ++i) {
    try {
      pool.emplace_back(worker, i);
    } catch (const std::system_error&) {
      break;
    }
  }
  worker(0);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace seqsync
