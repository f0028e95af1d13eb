// libFuzzer harness: replay of accepted models (issue 15). The input is a model file, a line
// "---replay---", then bytes that drive a replay: the flows' start offsets (the CLI's --start) and
// a stream of samples, each feature a value near the unit cube, a huge one, NaN or infinity, with
// times that mostly increase and sometimes do not.
//
// For a model parse_model_json accepts, reset() and every step() must return: each step a
// documented StepResult, every flow's node -1 or one of its nodes, its status a documented one,
// and with the joint gate on no sync group may switch with a member missing (a member flow took
// its member transition while another took none of its own). Anything else is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "seqsync/data/error.hpp"
#include "seqsync/execute/executor.hpp"
#include "seqsync/learn/skill_model.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_replay: %s\n", what);
  std::abort();
}

// Reads the bytes after the model, cycling; 0 when there are none.
struct Bytes {
  const std::string& s;
  size_t pos = 0;
  unsigned next() { return s.empty() ? 0u : static_cast<unsigned char>(s[pos++ % s.size()]); }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string marker = "\n---replay---\n";
  const size_t at = text.find(marker);
  const std::string model_text = text.substr(0, at);
  const std::string drive = at == std::string::npos ? std::string() : text.substr(at + marker.size());
  seqsync::SkillModel model;
  try {
    model = seqsync::parse_model_json(model_text, "fuzz.json");
  } catch (const seqsync::InputError&) {
    return 0;
  }
  Bytes bytes{drive};
  std::vector<double> starts(model.flows.size());
  for (double& s : starts) s = bytes.next() / 16.0;  // 0 to 16 s, as --start gives
  seqsync::ExecutorState state(model);
  seqsync::reset(model, state, starts);
  const int d = static_cast<int>(model.task.features.size());
  std::vector<double> x(static_cast<size_t>(d));
  double t = 0.0;
  const int steps = drive.empty() ? 50 : 50 + static_cast<int>(drive.size() % 1000);
  for (int k = 0; k < steps; ++k) {
    for (double& v : x) {
      const unsigned b = bytes.next();
      v = b == 255 ? std::nan("") : b == 254 ? INFINITY : b == 253 ? -1e300 : b / 127.0 - 1.0;
    }
    const unsigned dt = bytes.next();
    t += dt == 0 ? 0.0 : dt / 100.0;  // sometimes the same time again
    const seqsync::StepResult r = seqsync::step(model, state, t, x.data(), d);
    if (static_cast<int>(r) > static_cast<int>(seqsync::StepResult::time_not_increasing)) fail("unknown StepResult");
    for (size_t c = 0; c < state.flows.size(); ++c) {
      const seqsync::FlowState& f = state.flows[c];
      if (f.node < -1 || f.node >= static_cast<int>(model.flows[c].nodes.size())) fail("a flow's node is out of range");
      if (static_cast<int>(f.status) > static_cast<int>(seqsync::FlowStatus::stalled)) fail("unknown FlowStatus");
    }
    if (model.joint_gate && seqsync::group_switched_incomplete(model, state))
      fail("a sync group switched with a member missing");
  }
  return 0;
}
