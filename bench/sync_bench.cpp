// Synchronisation-point analysis (Sequencer + Algorithm 2 with loops matched nearest first) on
// looped sets: the kinematic sawing task, 2-5 synchronous Push/Pull strokes per demonstration.
// Target (docs/performance.md): 1000 looped demonstrations in under 1 s.
#include <benchmark/benchmark.h>

#include "seqsync/sync/sync_points.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

namespace {

using namespace seqsync;

DemoSet sawing_set(int demos) {
  KinematicTeacherConfig config;
  config.task = KinematicTask::sawing;
  config.demonstrations = demos;
  config.seed = 1;
  return teach_kinematic(config);
}

// The whole analysis from labelled demonstrations: graphs, then pairs, groups, joint switches.
void BM_SyncPointsLooped(benchmark::State& st) {
  const DemoSet set = sawing_set(static_cast<int>(st.range(0)));
  long switches = 0;
  for (auto _ : st) {
    const auto graphs = build_sequence_graphs(set);
    const SyncAnalysis an = find_sync_points(graphs, static_cast<int>(set.demos.size()), SyncConfig{});
    switches = 0;
    for (const auto& p : an.pairs) switches += static_cast<long>(p.occurrences.size());
    benchmark::DoNotOptimize(an.groups.data());
  }
  st.counters["matched_switches"] = static_cast<double>(switches);
}

// The same with automatic thresholds (adds the tempo).
void BM_SyncPointsLoopedAuto(benchmark::State& st) {
  const DemoSet set = sawing_set(static_cast<int>(st.range(0)));
  SyncConfig config;
  config.method = ThresholdMethod::auto_;
  for (auto _ : st) {
    const auto graphs = build_sequence_graphs(set);
    benchmark::DoNotOptimize(find_sync_points(graphs, static_cast<int>(set.demos.size()), config).groups.data());
  }
}

// Nearest-first matching alone: two interleaved sequences of n switch times.
void BM_MatchNearest(benchmark::State& st) {
  const int n = static_cast<int>(st.range(0));
  std::vector<double> a(static_cast<size_t>(n)), b(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) a[static_cast<size_t>(i)] = i, b[static_cast<size_t>(i)] = i + 0.3 + 0.1 * (i % 3);
  for (auto _ : st) benchmark::DoNotOptimize(match_nearest(a, b).data());
  st.SetComplexityN(n);
}

BENCHMARK(BM_SyncPointsLooped)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SyncPointsLoopedAuto)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MatchNearest)->RangeMultiplier(10)->Range(10, 100000)->Unit(benchmark::kMicrosecond)->Complexity();

}  // namespace

BENCHMARK_MAIN();
