// A kinematic scripted teacher: generates labelled demonstration sets of the thesis's two tasks
// (box picking, 5.2; the simple ROBOTIS-OP2 task, 5.1) from a state machine with random timing,
// with the hands as critically damped point attractors. No physics: for examples, tests and
// benchmarks of the learning pipeline. (The MuJoCo teacher lives in the sim stage.)
#pragma once

#include <cstdint>
#include <string>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

enum class KinematicTask { box, simple };

struct KinematicTeacherConfig {
  KinematicTask task = KinematicTask::box;
  int demonstrations = 8;
  double rate_hz = 50.0;
  double noise = 0.0005;   // m: Gaussian sensor noise on the positions
  std::uint64_t seed = 1;
};

std::string check(const KinematicTeacherConfig& config);

// Box task: flows wam (Init, Push, Lift, MoveLeft, LetGo) and schunk (Init, Lift, MoveLeft,
// LetGo); features wam.x/y/z, schunk.x/y/z, box.x/y/z, wam.contact, schunk.contact. Lift, MoveLeft
// and LetGo start simultaneously in both flows; the rest have random delays.
// Simple task: flows left and right (Init, FrontOfChest, AboveHead, Sideways); half of the
// demonstrations move the left hand to the chest first, half the right; AboveHead is simultaneous;
// the right hand goes sideways before the left.
// Demonstrations are named demo_01.csv, ...; labelled at the MP onsets.
DemoSet teach_kinematic(const KinematicTeacherConfig& config);

}  // namespace seqsync
