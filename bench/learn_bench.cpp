// Learning time (approach sync, hyper-parameter search included) against the number of
// demonstrations and their sample rate, for both classifiers.
#include <benchmark/benchmark.h>

#include "seqsync/learn/learner.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace {

using namespace seqsync;

void BM_Learn(benchmark::State& st, ClassifierType type) {
  KinematicTeacherConfig tc;
  tc.demonstrations = static_cast<int>(st.range(0));
  tc.rate_hz = static_cast<double>(st.range(1));
  const DemoSet set = teach_kinematic(tc);
  long samples = 0;
  for (const auto& d : set.demos) samples += d.num_samples();
  LearnerConfig lc;
  lc.classifier.type = type;
  for (auto _ : st) benchmark::DoNotOptimize(learn(set, lc));
  st.counters["samples"] = static_cast<double>(samples);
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
