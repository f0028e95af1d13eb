#include "seqsync/sim/bare_physics.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "seqsync/data/error.hpp"

namespace seqsync::sim {

double bare_physics_realtime_factor(Simulation& sim, double simulated_seconds) {
  if (!(simulated_seconds > 0.0) || !std::isfinite(simulated_seconds))
    throw ConfigError("bare physics: the simulated time must be a positive number of seconds");
  sim.reset();
  const mjModel* m = sim.mujoco_model();
  const mjData* start = sim.mujoco_data();
  mjData* d = mj_makeData(m);
  if (d == nullptr) throw MachineError("MuJoCo: cannot allocate the scene's data");
  const long steps = std::max(1L, std::lround(simulated_seconds / m->opt.timestep));
  const long per_run = std::max(1L, std::lround(10.0 / m->opt.timestep));
  const auto t0 = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    if (k % per_run == 0) mj_copyData(d, m, start);
    mj_step(m, d);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mj_deleteData(d);
  return static_cast<double>(steps) * m->opt.timestep / std::max(wall, 1e-9);
}

}  // namespace seqsync::sim
