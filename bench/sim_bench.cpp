// Speed of the simulation stage: simulated seconds per wall-clock second (counter sim_rate),
// for whole scripted demonstrations and for the bare control loop. Results and the machine they
// ran on are in docs/simulation.md. Run single-threaded: MuJoCo steps one model per thread.
#include <benchmark/benchmark.h>

#include "seqsync/sim/simulation.hpp"
#include "seqsync/sim/teacher.hpp"

namespace {

using namespace seqsync::sim;

// One scripted demonstration per iteration (MuJoCo physics at 500 Hz, control at 100 Hz, the
// teacher's state machine, recording), seed = iteration index.
void BM_TeachDemonstration(benchmark::State& state) {
  const std::string kind = state.range(0) == 0 ? "box" : "simple";
  TeacherConfig config;
  config.scene = load_scene(kind);
  config.demonstrations = 1;
  double simulated = 0.0;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    config.seed = seed++;
    const TeacherRun run = teach(config);
    const auto& d = run.set.demos[0];
    simulated += d.t[d.num_samples() - 1] + 1.0 / config.control_rate_hz;
    benchmark::DoNotOptimize(run.outcomes[0].status);
  }
  state.counters["sim_rate"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.SetLabel(kind);
}
BENCHMARK(BM_TeachDemonstration)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The closed loop's cost without the teacher: every control tick reads the features and runs
// MPs, IK and 5 physics steps. The box scene carries the box (the contact-heaviest phase).
void BM_BoxControlTick(benchmark::State& state) {
  const auto scene = load_scene("box");
  Simulation sim(scene);
  std::vector<std::vector<MovementPrimitive>> plan;
  for (const auto& arm : scene->spec().arms) plan.push_back(arm.mps);
  double features[11];
  auto setup = [&] {
    sim.reset();
    sim.set_primitive(0, plan[0][0]);
    sim.set_primitive(1, plan[1][0]);
    for (int k = 0; k < 250; ++k) sim.control_tick();
    sim.set_primitive(0, plan[0][1]);
    for (int k = 0; k < 250; ++k) sim.control_tick();
    sim.set_primitive(0, plan[0][2]);
    sim.set_primitive(1, plan[1][1]);
  };
  setup();
  long ticks = 0;
  for (auto _ : state) {
    sim.features(features, 11);
    if (sim.control_tick() != SimStatus::ok || sim.ticks() > 1500) {
      state.PauseTiming();
      setup();
      state.ResumeTiming();
    }
    ++ticks;
  }
  state.counters["sim_rate"] = benchmark::Counter(ticks * sim.control_period(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BoxControlTick);

}  // namespace

BENCHMARK_MAIN();
