// What `teach` and `ros teach` share: running a scene's teacher as the CLI does (cmd_teach.cpp).
#pragma once

#include <cstdint>
#include <string>

#include "cli_common.hpp"
#include "seqsync/sim/teacher.hpp"

namespace seqsync::cli {

// Runs the teacher (`teacher`: --teacher's value; config.scene set): checks the config and the
// memory against `max_memory` (--max-memory), teaches, and refuses a run in which the teacher
// failed its own task (nothing is written then). `mean_seconds`: the demonstrations' mean length.
sim::TeacherRun run_teacher(sim::TeacherConfig& config, const std::string& teacher, std::uint64_t max_memory,
                            double& mean_seconds);

}  // namespace seqsync::cli
