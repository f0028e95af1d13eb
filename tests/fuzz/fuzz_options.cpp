// libFuzzer harness: the CLI's per-flow option values (issue 15): --start FLOW=SECONDS,
// --num-mps FLOW=K and comma lists (--approaches). The input's first byte picks the parser, the
// rest is one entry per line. Each must throw seqsync::ConfigError or return what it promises:
// one finite non-negative offset per flow; K in [1, 100] for flows of the task; no empty item and
// no comma in one. Anything else is a bug.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "seqsync/data/error.hpp"
#include "seqsync/data/option_text.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_options: %s\n", what);
  std::abort();
}

seqsync::Task make_task() {
  seqsync::Task task;
  task.name = "fuzz";
  task.rate_hz = 50.0;
  task.features = {"wam.x", "schunk.x"};
  task.flows = {seqsync::FlowSpec{"wam", {0}, {}}, seqsync::FlowSpec{"schunk", {1}, {}}};
  return task;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  static const seqsync::Task task = make_task();
  const char which = static_cast<char>(data[0]);
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  std::vector<std::string> entries;
  std::stringstream lines(text);
  for (std::string line; std::getline(lines, line);) entries.push_back(line);
  try {
    if (which == 's') {
      const double limit = 60.0;
      const std::vector<double> offsets = seqsync::parse_start_offsets(entries, task, limit, "the time limit");
      if (offsets.size() != task.flows.size()) fail("--start: not one offset per flow");
      for (double s : offsets)
        if (!std::isfinite(s) || s < 0.0 || s > limit) fail("--start: an offset outside [0, limit] accepted");
    } else if (which == 'n') {
      for (const auto& [flow, k] : seqsync::parse_num_mps(entries, task)) {
        if (task.flow_index(flow) < 0) fail("--num-mps: an unknown flow accepted");
        if (k < 1 || k > 100) fail("--num-mps: K out of [1, 100]");
      }
    } else {
      for (const std::string& item : seqsync::split_list(text))
        if (item.empty() || item.find(',') != std::string::npos) fail("a list item is empty or holds a comma");
    }
  } catch (const seqsync::ConfigError&) {
    return 0;
  }
  return 0;
}
