// The MP attractor: a critically damped point attractor with a speed bound.
#include "seqsync/sim/primitive.hpp"

#include <algorithm>
#include <cmath>

namespace seqsync::sim {

std::string check(const AttractorConfig& config) {
  if (!(config.omega > 0.0 && config.omega <= 200.0)) return "attractor omega must be in (0, 200] rad/s";
  if (!(config.max_speed > 0.0 && config.max_speed <= 10.0)) return "attractor max speed must be in (0, 10] m/s";
  if (!(config.substep > 0.0 && config.substep <= 0.01)) return "attractor substep must be in (0, 0.01] s";
  return "";
}

void Attractor::advance(const Eigen::Vector3d& goal, double dt, double omega, double max_speed, double substep) {
  const int n = std::max(1, static_cast<int>(std::ceil(dt / substep - 1e-9)));
  const double h = dt / n;
  for (int i = 0; i < n; ++i) {
    // Semi-implicit Euler: stable for omega * h well below 1 (omega 6 rad/s, h 2 ms).
    const Eigen::Vector3d a = omega * omega * (goal - x) - 2.0 * omega * v;
    v += h * a;
    const double speed = v.norm();
    if (speed > max_speed) v *= max_speed / speed;
    x += h * v;
  }
}

bool Attractor::converged(const Eigen::Vector3d& goal, double tol) const {
  return (x - goal).norm() < tol && v.norm() < 0.01;
}

}  // namespace seqsync::sim
