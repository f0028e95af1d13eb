// libFuzzer harness: the scene file reader (sim/scene.hpp, parse_scene_text), without MuJoCo: the
// input is read as if it were models/box.json, so its relative robot paths resolve to the real
// models. It must either throw seqsync::InputError or return a spec that keeps its promises: every
// index in range (MPs, flows, objects, geom groups, regions, conditions), the teacher's order one
// entry per step and the judge's switch conditions one per order position. Anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "seqsync/data/error.hpp"
#include "seqsync/sim/scene.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_scene: %s\n", what);
  std::abort();
}

void check_condition_index(const seqsync::sim::SceneSpec& s, int i) {
  if (i < -1 || i >= static_cast<int>(s.conditions.size())) fail("condition index out of range");
}

void check(const seqsync::sim::SceneSpec& s) {
  using seqsync::sim::ConditionKind;
  const int flows = static_cast<int>(s.arms.size());
  if (flows < 2) fail("fewer than two flows");
  for (const auto& c : s.conditions) {
    for (int k : c.children)
      if (k < 0 || k >= static_cast<int>(s.conditions.size())) fail("child out of range");
    const bool needs_flow = c.kind == ConditionKind::active || c.kind == ConditionKind::started ||
                            c.kind == ConditionKind::reached || c.kind == ConditionKind::started_apart;
    if (needs_flow && (c.flow < 0 || c.flow >= flows || c.mp < 0 ||
                       c.mp >= static_cast<int>(s.arms[static_cast<size_t>(c.flow)].mps.size())))
      fail("flow or MP out of range");
    if (c.kind == ConditionKind::contact && (c.a < 0 || c.b < 0 || c.a >= static_cast<int>(s.geom_groups.size()) ||
                                             c.b >= static_cast<int>(s.geom_groups.size())))
      fail("geom group out of range");
    if (c.kind == ConditionKind::inside && (c.region < 0 || c.region >= static_cast<int>(s.regions.size())))
      fail("region out of range");
  }
  if (s.order.size() != s.arms.size() || s.switch_conditions.size() != s.arms.size()) fail("derived tables");
  for (size_t c = 0; c < s.arms.size(); ++c) {
    if (s.switch_conditions[c].size() != s.order[c].size()) fail("one switch condition per order position");
    for (int i : s.switch_conditions[c]) check_condition_index(s, i);
  }
  for (const auto& v : s.teacher.variants)
    for (size_t c = 0; c < v.flows.size(); ++c)
      for (const auto& step : v.flows[c]) {
        check_condition_index(s, step.when);
        if (step.wait_min > step.wait_max) fail("wait interval");
      }
  for (const auto& r : s.outcome) check_condition_index(s, r.when);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check(seqsync::sim::parse_scene_text(text, SEQSYNC_FUZZ_MODELS_DIR "/box.json"));
  } catch (const seqsync::InputError&) {
  }
  return 0;
}
