// Bare MuJoCo on a scene: the physics alone (mj_step; no control, no features, no executor), the
// reference of `seqsync bench`'s sim_vs_bare_mujoco: closed-loop simulated seconds per wall second
// divided by this, on the same scene file in the same run (issue 17, docs/performance.md).
#pragma once

#include "seqsync/sim/simulation.hpp"

namespace seqsync::sim {

// Simulated seconds per wall-clock second of mj_step over `simulated_seconds` (> 0) of the scene
// of `sim`, from the state sim.reset() gives (the closed loop's start: arms at their start
// postures, objects in place) with its controls as they are there; restarted from that state
// every 10 s of simulated time, as a closed-loop run would be. `sim` is reset and left so.
double bare_physics_realtime_factor(Simulation& sim, double simulated_seconds);

}  // namespace seqsync::sim
