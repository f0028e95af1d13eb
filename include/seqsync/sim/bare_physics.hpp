// Bare MuJoCo on a scene: the physics alone (Simulation::physics_tick: mj_step with the arms'
// gravity compensation; no MPs, IK, features, executor or outcome rules), the reference of
// `seqsync bench`'s sim_vs_bare_mujoco: closed-loop simulated seconds per wall second divided by
// the physics' own on the same scene file in the same run (issue 17, docs/performance.md).
#pragma once

#include <Eigen/Core>

#include "seqsync/sim/simulation.hpp"

namespace seqsync::sim {

// Simulated seconds per wall-clock second of the scene's physics replaying `controls` (nu x
// ticks: MuJoCo's ctrl of every control tick, as a closed-loop run recorded them,
// eval::ReproduceRun::controls) from the state sim.reset() gives: the same motion, contacts and
// all, as the run that recorded them, without the control layer. `sim` must be configured as it
// was for that run; it is reset and left at the replay's end. Throws ConfigError on controls that
// are not nu rows or hold no tick.
double bare_physics_realtime_factor(Simulation& sim, const Eigen::MatrixXd& controls);

// The same at rest: `simulated_seconds` (> 0) of physics from sim.reset() with the controls it
// sets (the arms holding their start postures, the objects in place), restarted every 10 s of
// simulated time. Cheaper per second than a task's physics (no grasp contacts); reported beside
// the replay for comparison. `sim` is reset and left so.
double bare_physics_at_rest_realtime_factor(Simulation& sim, double simulated_seconds);

}  // namespace seqsync::sim
