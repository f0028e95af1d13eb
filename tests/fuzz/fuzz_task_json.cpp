// libFuzzer harness: the task.json reader.
//
// parse_task_json must either throw seqsync::InputError or return a task that satisfies the
// reader's guarantees (valid names, feature indices in range) and survives a round trip:
// task_to_json, read again, task_to_json again gives the same text. Anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"

namespace {

// SEQSYNC_FUZZ_VERBOSE=1 prints whether each input was accepted (for checking seed corpora:
// build-fuzz/fuzz_task_json corpus/fuzz_task_json/*).
bool verbose() {
  static const bool on = std::getenv("SEQSYNC_FUZZ_VERBOSE") != nullptr;
  return on;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_task_json: %s\n", what);
  std::abort();
}

void check_task(const seqsync::Task& task) {
  if (task.features.empty()) fail("a task without features was accepted");
  if (task.flows.empty()) fail("a task without flows was accepted");
  if (!(task.rate_hz > 0.0)) fail("a non-positive rate was accepted");
  const auto d = static_cast<int>(task.features.size());
  for (const auto& f : task.features)
    if (!seqsync::valid_feature_name(f)) fail("invalid feature name accepted");
  for (const auto& flow : task.flows) {
    if (!seqsync::valid_flow_name(flow.name)) fail("invalid flow name accepted");
    if (flow.controls.empty()) fail("a flow without controls was accepted");
    for (int i : flow.controls)
      if (i < 0 || i >= d) fail("control index out of range");
    for (int i : flow.contacts)
      if (i < 0 || i >= d) fail("contact index out of range");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  seqsync::Task task;
  try {
    task = seqsync::parse_task_json(text, "task.json");
  } catch (const seqsync::InputError& e) {
    if (verbose()) std::fprintf(stderr, "fuzz_task_json: refused: %s\n", e.what());
    return 0;  // refused with a proper error: fine
  }
  check_task(task);

  const std::string first = seqsync::task_to_json(task);
  std::string second;
  try {
    second = seqsync::task_to_json(seqsync::parse_task_json(first, "task.json"));
  } catch (const seqsync::InputError& e) {
    std::fprintf(stderr, "fuzz_task_json: task_to_json output does not read back: %s\n", e.what());
    std::abort();
  }
  if (first != second) {
    std::fprintf(stderr, "fuzz_task_json: round trip changed the task:\n--- first\n%s--- second\n%s", first.c_str(),
                 second.c_str());
    std::abort();
  }
  if (verbose()) std::fprintf(stderr, "fuzz_task_json: accepted\n");
  return 0;
}
