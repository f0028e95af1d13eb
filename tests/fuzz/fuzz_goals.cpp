// libFuzzer harness: the Segmenter's JSON readers, goals.json and the vMCI manual segmentations
// (`<stem>_manually_segmented.json` of seqsync import qualisys --segmentation). Every input goes
// to both.
//
// parse_goals_json (without a task, and checked against a small fixed task) must either throw
// seqsync::InputError or return goals that keep its promises (valid MP names and frames, finite
// goals of the flow's size) and survive a round trip: goals_to_json, read again, goals_to_json
// again gives the same text. parse_vmci_segmentation must throw InputError or return entries with
// start < end and valid labels; movement_segments must then throw InputError or return sorted,
// disjoint segments without "_part" ones, and segment_labels one label per frame. Anything else is
// a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/goals.hpp"
#include "seqsync/segment/qualisys.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_goals: %s\n", what);
  std::abort();
}

// Flow "arm" moves arm.x/y/z, flow "grip" moves grip; "box" is an object frame.
seqsync::Task make_task() {
  seqsync::Task task;
  task.name = "fuzz";
  task.rate_hz = 100.0;
  task.features = {"arm.x", "arm.y", "arm.z", "grip", "box.x", "box.y", "box.z"};
  task.flows = {seqsync::FlowSpec{"arm", {0, 1, 2}, {}}, seqsync::FlowSpec{"grip", {3}, {}}};
  return task;
}

void check_goals(const seqsync::GoalSet& goals, const seqsync::Task* task) {
  for (const auto& [flow, mps] : goals.flows) {
    const int c = task != nullptr ? task->flow_index(flow) : -1;
    if (task != nullptr && c < 0) fail("goals for an unknown flow accepted");
    for (const auto& [mp, g] : mps) {
      if (!seqsync::valid_mp_name(mp)) fail("invalid MP name accepted");
      if (g.goal.size() == 0 || !g.goal.allFinite()) fail("empty or non-finite goal accepted");
      if (task != nullptr) {
        if (!seqsync::valid_goal_frame(*task, g.frame)) fail("invalid frame accepted");
        if (g.goal.size() != static_cast<Eigen::Index>(task->flows[static_cast<size_t>(c)].controls.size()))
          fail("goal of the wrong size accepted");
      }
    }
  }
}

void goals(const std::string& text, const seqsync::Task* task) {
  seqsync::GoalSet g;
  try {
    g = seqsync::parse_goals_json(text, "goals.json", task);
  } catch (const seqsync::InputError&) {
    return;
  }
  check_goals(g, task);
  const std::string first = seqsync::goals_to_json(g);
  std::string second;
  try {
    second = seqsync::goals_to_json(seqsync::parse_goals_json(first, "goals.json", task));
  } catch (const seqsync::InputError& e) {
    std::fprintf(stderr, "fuzz_goals: goals_to_json output does not read back: %s\n", e.what());
    std::abort();
  }
  if (first != second) {
    std::fprintf(stderr, "fuzz_goals: round trip changed the goals:\n--- first\n%s--- second\n%s", first.c_str(),
                 second.c_str());
    std::abort();
  }
}

void segmentation(const std::string& text) {
  std::vector<seqsync::ManualSegment> all;
  try {
    all = seqsync::parse_vmci_segmentation(text, "seg.json");
  } catch (const seqsync::InputError&) {
    return;
  }
  for (const auto& s : all) {
    if (!(s.start < s.end)) fail("a segment with start >= end accepted");
    if (!seqsync::valid_mp_name(s.label)) fail("an invalid label accepted");
  }
  std::vector<seqsync::ManualSegment> movement;
  try {
    movement = seqsync::movement_segments(all, "seg.json");
  } catch (const seqsync::InputError&) {
    return;
  }
  std::vector<int> frames;
  for (size_t k = 0; k < movement.size(); ++k) {
    const auto& s = movement[k];
    if (s.label.size() >= 5 && s.label.compare(s.label.size() - 5, 5, "_part") == 0) fail("a _part segment kept");
    if (k > 0 && s.start < movement[k - 1].end) fail("overlapping movement segments accepted");
    frames.push_back(s.start);
    frames.push_back(s.end - 1);
  }
  const auto labels = seqsync::segment_labels(movement, frames);
  if (labels.size() != frames.size()) fail("one label per frame expected");
  for (size_t i = 0; i < labels.size(); ++i)
    if (labels[i] != movement[i / 2].label) fail("a segment's first or last frame has another label");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const seqsync::Task kTask = make_task();
  const std::string text(reinterpret_cast<const char*>(data), size);
  goals(text, nullptr);
  goals(text, &kTask);
  segmentation(text);
  return 0;
}
