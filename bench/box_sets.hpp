// The benchmark programs' demonstration sets: the kinematic box teacher at a given size and rate.
#pragma once

#include "seqsync/teach/kinematic_teacher.hpp"

namespace seqsync::bench {

inline DemoSet kinematic_box(int demonstrations, double rate_hz) {
  KinematicTeacherConfig c;
  c.demonstrations = demonstrations;
  c.rate_hz = rate_hz;
  return teach_kinematic(c);
}

inline long total_samples(const DemoSet& set) {
  long samples = 0;
  for (const auto& d : set.demos) samples += d.num_samples();
  return samples;
}

}  // namespace seqsync::bench
