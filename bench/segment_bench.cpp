// Segmentation time (cut candidates, goal HMM with BIC over the number of MPs, Viterbi) against
// the number of demonstrations and their sample rate, on the kinematic box task.
#include <benchmark/benchmark.h>

#include "box_sets.hpp"
#include "seqsync/segment/segmenter.hpp"

namespace {

using namespace seqsync;

void BM_Segment(benchmark::State& st) {
  const DemoSet set = bench::kinematic_box(static_cast<int>(st.range(0)), static_cast<double>(st.range(1)));
  for (auto _ : st) benchmark::DoNotOptimize(segment(set, SegmenterConfig{}));
  st.counters["samples"] = static_cast<double>(bench::total_samples(set));
}

void grid(benchmark::internal::Benchmark* b) {
  for (int demos : {5, 10, 20, 50, 100}) b->Args({demos, 100});
  for (int rate : {50, 200, 400}) b->Args({20, rate});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Segment)->Apply(grid);

}  // namespace

BENCHMARK_MAIN();
