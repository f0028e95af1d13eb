// Segmentation time (cut candidates, goal HMM with BIC over the number of MPs, Viterbi) against
// the number of demonstrations and their sample rate, on the kinematic box task.
#include <benchmark/benchmark.h>

#include "seqsync/segment/segmenter.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace {

using namespace seqsync;

void BM_Segment(benchmark::State& st) {
  KinematicTeacherConfig tc;
  tc.demonstrations = static_cast<int>(st.range(0));
  tc.rate_hz = static_cast<double>(st.range(1));
  const DemoSet set = teach_kinematic(tc);
  long samples = 0;
  for (const auto& d : set.demos) samples += d.num_samples();
  for (auto _ : st) benchmark::DoNotOptimize(segment(set, SegmenterConfig{}));
  st.counters["samples"] = static_cast<double>(samples);
}

void grid(benchmark::internal::Benchmark* b) {
  for (int demos : {5, 10, 20, 50, 100}) b->Args({demos, 100});
  for (int rate : {50, 200, 400}) b->Args({20, rate});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Segment)->Apply(grid);

}  // namespace

BENCHMARK_MAIN();
