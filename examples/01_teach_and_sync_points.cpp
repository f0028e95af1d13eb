// Example 1: teach a labelled box-picking set (kinematic scripted teacher), save it, and find its
// synchronisation points (thesis Algorithm 2). Twin of 01_teach_and_sync_points.py: same output.
//   01_teach_and_sync_points OUT_DIR
#include <cstdio>

#include "seqsync/sync/sync_points.hpp"
#include "seqsync/teach/kinematic_teacher.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  seqsync::KinematicTeacherConfig teacher;  // box task, 8 demonstrations at 50 Hz
  teacher.seed = 1;
  const seqsync::DemoSet demos = seqsync::teach_kinematic(teacher);
  seqsync::save_demo_set(demos, argv[1], /*force=*/true);
  std::printf("%zu demonstrations of '%s' in %s\n", demos.demos.size(), demos.task.name.c_str(), argv[1]);

  const auto graphs = seqsync::build_sequence_graphs(demos);
  const seqsync::SyncAnalysis analysis =
      seqsync::find_sync_points(graphs, static_cast<int>(demos.demos.size()), seqsync::SyncConfig{});
  std::printf("compared pairs (* = synchronisation point):\n");
  for (const auto& p : analysis.pairs)
    std::printf("  %-26s %-26s mean %8.4f s  variance %8.4f s^2 %s\n", graphs[p.a.flow].describe(p.a).c_str(),
                graphs[p.b.flow].describe(p.b).c_str(), p.mean, p.variance, p.sync ? "*" : "");
  std::printf("sync groups:\n");
  for (size_t g = 0; g < analysis.groups.size(); ++g) {
    std::printf("  %zu:", g);
    for (const auto& id : analysis.groups[g]) std::printf(" [%s]", graphs[id.flow].describe(id).c_str());
    std::printf("\n");
  }
}
