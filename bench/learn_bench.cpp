// Learning time (approach sync, hyper-parameter search included) against the number of
// demonstrations and their sample rate, for both classifiers.
#include <benchmark/benchmark.h>

#include "box_sets.hpp"
#include "seqsync/learn/learner.hpp"

namespace {

using namespace seqsync;

void BM_Learn(benchmark::State& st, ClassifierType type) {
  const DemoSet set = bench::kinematic_box(static_cast<int>(st.range(0)), static_cast<double>(st.range(1)));
  LearnerConfig lc;
  lc.classifier.type = type;
  for (auto _ : st) benchmark::DoNotOptimize(learn(set, lc));
  st.counters["samples"] = static_cast<double>(bench::total_samples(set));
}

void grid(benchmark::internal::Benchmark* b) {
  for (int demos : {5, 10, 20, 50, 100}) b->Args({demos, 100});
  for (int rate : {50, 200, 400}) b->Args({20, rate});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK_CAPTURE(BM_Learn, svm, ClassifierType::svm)->Apply(grid);
BENCHMARK_CAPTURE(BM_Learn, sparse_lr, ClassifierType::sparse_lr)->Apply(grid);

}  // namespace

BENCHMARK_MAIN();
