// A kinematic scripted teacher: generates labelled demonstration sets of the thesis's two tasks
// (box picking, 5.2; the simple ROBOTIS-OP2 task, 5.1) and of a looped two-hand sawing task, from a
// state machine with random timing, with the hands as critically damped point attractors. No
// physics: for examples, tests and benchmarks of the learning pipeline. (The MuJoCo teacher lives
// in the sim stage.)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "seqsync/data/demo_set.hpp"

namespace seqsync {

enum class KinematicTask { box, simple, sawing };

// The tasks by name: the one list the CLI's --task choices, the Python module's `task` argument
// and the generated set's task name come from.
struct KinematicTaskInfo {
  KinematicTask task;
  const char* name;         // "box", "simple", "sawing" (seqsync generate --task NAME)
  const char* set_name;     // Task::name of the generated set, e.g. "box_picking_kinematic"
  const char* description;  // one line for help texts
};
const std::vector<KinematicTaskInfo>& kinematic_tasks();  // in the enum's order
// The entry named `name`, or nullptr if there is none.
const KinematicTaskInfo* find_kinematic_task(const std::string& name);
const KinematicTaskInfo& kinematic_task_info(KinematicTask task);

struct KinematicTeacherConfig {
  KinematicTask task = KinematicTask::box;
  int demonstrations = 8;
  double rate_hz = 50.0;
  double noise = 0.0005;  // m: Gaussian sensor noise on the positions (and the saw's cut depth)
  std::uint64_t seed = 1;
  // Box task only: optional and missing MPs. Off, the set is exactly the one without the fields.
  bool variants = false;
  double regrasp_probability = 0.3;     // per demonstration: the wam runs Regrasp between Push and Lift
  double cut_short_probability = 0.15;  // per demonstration from the third on: recording ends in MoveLeft
};

// "" if the config is usable, else what is wrong (ranges; variants with a task other than box).
std::string check(const KinematicTeacherConfig& config);

// Box task: flows wam (Init, Push, Lift, MoveLeft, LetGo) and schunk (Init, Lift, MoveLeft,
// LetGo); features wam.x/y/z, schunk.x/y/z, box.x/y/z, wam.contact, schunk.contact. Lift, MoveLeft
// and LetGo start simultaneously in both flows; the rest have random delays.
//   With `variants`, a random choice of demonstrations (each with regrasp_probability; in a set of
// 4 or more at least one and at least one without, when the probability is strictly between 0 and
// 1) has the wam run Regrasp (move back 4 cm and up 2 cm, then return; 1.2-2 s) between Push and
// Lift while the schunk stays in Init; Lift is still simultaneous. Each demonstration after the
// second is cut short with cut_short_probability: the recording ends 0.4 s or more after MoveLeft
// starts and before LetGo. The choices come from a second random stream of the seed, so the main
// stream's draws are those of the set without variants.
// Simple task: flows left and right (Init, FrontOfChest, AboveHead, Sideways); half of the
// demonstrations move the left hand to the chest first, half the right; AboveHead is simultaneous;
// the right hand goes sideways before the left.
// Sawing task: flows right and left (Init, Grasp, then Push, Pull repeated, then Release);
// features right.x/y/z, left.x/y/z, saw.x/y/z, saw.depth (m, the depth of the cut: the progress),
// right.contact, left.contact (1 while the hand holds the saw). Each hand starts Grasp at its own
// random time (U(0.5, 3.5) s); the first Push starts in both flows on the same sample, 1.5 s after
// the later Grasp onset (both hands at their handles) plus U(0.3, 1.0) s. A stroke is Push (the saw
// 0.25 m forward along x) then Pull (back), each U(1.2, 1.8) s, the same in both flows. Every stroke
// cuts rate * U(0.6, 1.4), the rate U(5, 17) mm per stroke per demonstration, deepening smoothly
// over the stroke; the strokes stop once the depth reaches the 30 mm target, which happens in
// stroke 2 to 5 (clamped). After the last Pull each hand waits its own U(0.3, 2.5) s (at least
// 0.2 s apart) and starts Release (up and away, contact 0).
// Demonstrations are named demo_01.csv, ... (demo_file_name); labelled at the MP onsets.
DemoSet teach_kinematic(const KinematicTeacherConfig& config);

}  // namespace seqsync
