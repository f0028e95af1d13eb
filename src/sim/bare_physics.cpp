#include "seqsync/sim/bare_physics.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "seqsync/data/error.hpp"

namespace seqsync::sim {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }
}  // namespace

double bare_physics_realtime_factor(Simulation& sim, const Eigen::MatrixXd& controls) {
  const int nu = sim.mujoco_model()->nu;
  if (controls.rows() != nu || controls.cols() == 0)
    throw ConfigError("bare physics: expected the controls of at least one tick, " + std::to_string(nu) +
                      " per tick (the scene's actuators)");
  sim.reset();
  mjData* d = sim.mujoco_data();
  Eigen::Index ticks = 0;
  const auto start = Clock::now();
  for (; ticks < controls.cols(); ++ticks) {
    std::copy_n(controls.col(ticks).data(), nu, d->ctrl);
    if (sim.physics_tick() != SimStatus::ok) break;
  }
  const double wall = seconds_since(start);
  if (ticks < controls.cols()) throw ConfigError("bare physics: the replay stopped: " + sim.error());
  return static_cast<double>(ticks) * sim.control_period() / std::max(wall, 1e-9);
}

double bare_physics_at_rest_realtime_factor(Simulation& sim, double simulated_seconds) {
  if (!(simulated_seconds > 0.0) || !std::isfinite(simulated_seconds))
    throw ConfigError("bare physics: the simulated time must be a positive number of seconds");
  const long ticks = std::max(1L, std::lround(simulated_seconds / sim.control_period()));
  const long per_run = std::max(1L, std::lround(10.0 / sim.control_period()));
  double wall = 0.0;
  for (long k = 0; k < ticks; ++k) {
    if (k % per_run == 0) sim.reset();  // not timed
    const auto start = Clock::now();
    if (sim.physics_tick() != SimStatus::ok)
      throw ConfigError("bare physics: the scene at rest stopped: " + sim.error());
    wall += seconds_since(start);
  }
  sim.reset();
  return static_cast<double>(ticks) * sim.control_period() / std::max(wall, 1e-9);
}

}  // namespace seqsync::sim
