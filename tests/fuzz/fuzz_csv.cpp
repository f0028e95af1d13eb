// libFuzzer harness: the demonstration CSV reader against a fixed small task.
//
// parse_decimal and its fast path (read_decimal_prefix) must agree with strtod on the input's first
// line. parse_demo_csv must either throw seqsync::InputError, leaving the set's MP names unchanged, or
// return a demonstration that satisfies the reader's guarantees (shapes, finite and strictly
// increasing times, label ids in range, known MP ids kept), and writing it back with demo_to_csv
// and reading that again must give the same demonstration bit for bit. Anything else (another
// exception, a sanitizer report, an abort) is a bug.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "seqsync/data/demo_set.hpp"
#include "seqsync/data/error.hpp"
#include "seqsync/data/text_fields.hpp"

namespace {

// SEQSYNC_FUZZ_VERBOSE=1 prints whether each input was accepted (for checking seed corpora:
// build-fuzz/fuzz_csv corpus/fuzz_csv/*).
bool verbose() {
  static const bool on = std::getenv("SEQSYNC_FUZZ_VERBOSE") != nullptr;
  return on;
}

// features a, b, c; flow f1 moves a and b, flow f2 moves c.
seqsync::DemoSet make_set_template() {
  seqsync::DemoSet set;
  set.task.name = "fuzz";
  set.task.rate_hz = 100.0;
  set.task.features = {"a", "b", "c"};
  set.task.flows = {seqsync::FlowSpec{"f1", {0, 1}, {}}, seqsync::FlowSpec{"f2", {2}, {}}};
  // MPs known from earlier files of the set: new labels are appended, known ones reused.
  set.mp_names = {{"Reach", "Grasp"}, {"Wait"}};
  return set;
}

const seqsync::DemoSet& set_template() {
  static const seqsync::DemoSet set = make_set_template();
  return set;
}

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_csv: %s\n", what);
  std::abort();
}

bool same_bits(double x, double y) { return std::memcmp(&x, &y, sizeof x) == 0; }

void check_demo(const seqsync::DemoSet& set, const seqsync::Demonstration& demo) {
  const int n = demo.num_samples();
  const auto d = static_cast<Eigen::Index>(set.task.features.size());
  if (n < 1) fail("a demonstration without samples was accepted");
  if (demo.F.rows() != d || demo.F.cols() != n) fail("F has the wrong shape");
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(demo.t[i])) fail("non-finite time accepted");
    if (i > 0 && !(demo.t[i] > demo.t[i - 1])) fail("times not strictly increasing");
  }
  if (!demo.F.allFinite()) fail("non-finite feature value accepted");
  for (size_t c = 0; c < set.mp_names.size(); ++c) {
    const auto& before = set_template().mp_names[c];
    if (set.mp_names[c].size() < before.size() || !std::equal(before.begin(), before.end(), set.mp_names[c].begin()))
      fail("known MP ids were renumbered");
  }
  if (demo.labelled()) {
    if (demo.labels.size() != set.task.flows.size()) fail("labels for the wrong number of flows");
    for (size_t c = 0; c < demo.labels.size(); ++c) {
      if (demo.labels[c].size() != static_cast<size_t>(n)) fail("label count differs from sample count");
      for (int id : demo.labels[c]) {
        if (id < 0 || static_cast<size_t>(id) >= set.mp_names[c].size()) fail("label id out of range");
        if (!seqsync::valid_mp_name(set.mp_names[c][id])) fail("invalid MP name accepted");
      }
    }
  }
}

// The number reader's fast path against strtod (parse_decimal's language since before it had
// one): the input's first line, and every prefix the fast path reads of it, must be accepted or
// refused alike, with the same bits.
void check_decimal(const std::string& text) {
  const std::string field = text.substr(0, std::min(text.find('\n'), size_t{200}));
  if (field.find('\0') != std::string::npos) return;
  auto reference = [](const std::string& f, double& v) {
    if (f.empty() || std::isspace(static_cast<unsigned char>(f[0])) != 0) return false;
    if (f.find_first_of("xX") != std::string::npos) return false;
    char* end = nullptr;
    v = std::strtod(f.c_str(), &end);
    return end == f.c_str() + f.size() && std::isfinite(v);
  };
  double expected = 0.0, got = 0.0;
  const bool want = reference(field, expected);
  if (seqsync::parse_decimal(field, got) != want) fail("parse_decimal and strtod disagree on acceptance");
  if (want && !same_bits(got, expected)) fail("parse_decimal and strtod disagree on a value");
  double prefix_value = 0.0;
  if (const char* end = seqsync::read_decimal_prefix(field.data(), field.data() + field.size(), prefix_value)) {
    double v = 0.0;
    if (!reference(std::string(field.data(), end), v) || !same_bits(v, prefix_value))
      fail("read_decimal_prefix read a prefix strtod does not read alike");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  check_decimal(text);
  seqsync::DemoSet set = set_template();
  seqsync::Demonstration demo;
  try {
    demo = seqsync::parse_demo_csv(text, "fuzz.csv", set);
  } catch (const seqsync::InputError& e) {
    if (verbose()) std::fprintf(stderr, "fuzz_csv: refused: %s\n", e.what());
    // Refused with a proper error: fine, but a refused file must leave the set unchanged.
    if (set.mp_names != set_template().mp_names) fail("a refused file changed the set's MP names");
    return 0;
  }
  check_demo(set, demo);

  // Round trip: the writer's output must read back as the same demonstration.
  const std::string csv = seqsync::demo_to_csv(set, demo);
  seqsync::Demonstration again;
  try {
    again = seqsync::parse_demo_csv(csv, "fuzz.csv", set);
  } catch (const seqsync::InputError& e) {
    std::fprintf(stderr, "fuzz_csv: demo_to_csv output does not read back: %s\n", e.what());
    std::abort();
  }
  if (again.t.size() != demo.t.size() || again.F.rows() != demo.F.rows() || again.F.cols() != demo.F.cols())
    fail("round trip changed the shape");
  for (Eigen::Index i = 0; i < demo.t.size(); ++i)
    if (!same_bits(again.t[i], demo.t[i])) fail("round trip changed a time");
  for (Eigen::Index i = 0; i < demo.F.size(); ++i)
    if (!same_bits(again.F.data()[i], demo.F.data()[i])) fail("round trip changed a feature value");
  if (again.labels != demo.labels) fail("round trip changed the labels");
  if (verbose()) std::fprintf(stderr, "fuzz_csv: accepted\n");
  return 0;
}
