// A small pool for independent jobs (classifiers, flows, evaluation trials): each job writes its
// own result slot, so results do not depend on the schedule.
#pragma once

#include <functional>

namespace seqsync {

// Runs job(0) ... job(count - 1) on up to `threads` threads (0: hardware concurrency; never more
// threads than jobs; the calling thread is one of them). Every job runs even when one throws;
// the first failure is rethrown after all have finished. When the machine cannot start as many
// threads as asked, the jobs run on those that did start (at least the calling thread).
void run_parallel(int count, int threads, const std::function<void(int)>& job);

// The number of threads run_parallel(count, threads, ...) uses at most: worker ids are below it.
int parallel_workers(int count, int threads);

// run_parallel, telling each job which thread runs it (0 <= worker < parallel_workers(count,
// threads)): for scratch memory kept per thread from job to job, such as a read buffer.
void run_parallel_with_worker(int count, int threads, const std::function<void(int job, int worker)>& job);

}  // namespace seqsync
