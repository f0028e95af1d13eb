// Movement primitives (thesis 2.2, the RCS layer of 4.1): an MP of a flow is a point attractor in
// that flow's task space (the hand position). A critically damped second-order system with a
// bounded speed pulls a reference toward the MP's goal; the task-space controller tracks it.
#pragma once

#include <Eigen/Core>
#include <string>

namespace seqsync::sim {

// Goal frames: "world", or an object of the scene ("box"): then the goal is an offset from the
// object's position at the moment the MP is activated (so the box's start position may vary).
inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kBoxFrame = "box";

struct MovementPrimitive {
  std::string name;                                // the MP name of the task (e.g. "Lift")
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();  // m, in `frame`
  std::string frame = kWorldFrame;
  // Optional per-MP attractor settings (0: the simulation's defaults), e.g. a human teacher's speed.
  double omega = 0.0;      // rad/s
  double max_speed = 0.0;  // m/s
  // Whether the flow's gripper is closed while the MP runs (flows with a gripper only).
  bool grip = false;
};

struct AttractorConfig {
  double omega = 6.0;      // rad/s: natural frequency; settles in about 5/omega s
  double max_speed = 0.5;  // m/s: bound on the reference speed
  double substep = 0.002;  // s: integration step (the attractor is advanced in steps of at most this)
};

// Returns "" when valid, otherwise what is wrong.
std::string check(const AttractorConfig& config);

// The reference of one flow: x'' = omega^2 (goal - x) - 2 omega x', |x'| <= max_speed.
struct Attractor {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // reference position (world, m)
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // reference velocity (m/s)

  void reset(const Eigen::Vector3d& position) {
    x = position;
    v.setZero();
  }
  // Advances by dt seconds toward `goal` (world). Allocation-free.
  void advance(const Eigen::Vector3d& goal, double dt, double omega, double max_speed, double substep);
  // The reference is within `tol` of `goal` and (almost) at rest.
  bool converged(const Eigen::Vector3d& goal, double tol) const;
};

}  // namespace seqsync::sim
