// libFuzzer harness: the Qualisys TSV reader (seqsync import qualisys).
//
// parse_qualisys_tsv must either throw seqsync::InputError or return a recording that keeps the
// reader's promises: a positive frequency, at least one marker, consistent shapes, finite
// positions, strictly increasing frames, times and line numbers, and (without --fill-gaps) no
// 0 0 0 occlusion left in. Every input is read both without and with gap filling; when the strict
// read succeeds, filling has nothing to fill and must return the very same recording. Anything
// else (another exception, a sanitizer report, an Eigen assertion) is a bug.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "seqsync/data/error.hpp"
#include "seqsync/segment/qualisys.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_tsv: %s\n", what);
  std::abort();
}

void check_recording(const seqsync::QualisysRecording& r, bool filled) {
  const auto n = static_cast<Eigen::Index>(r.frames.size());
  const auto M = static_cast<Eigen::Index>(r.markers.size());
  if (!(r.frequency > 0.0) || !std::isfinite(r.frequency)) fail("non-positive frequency accepted");
  if (M == 0) fail("a recording without markers was accepted");
  if (n == 0) fail("a recording without frames was accepted");
  if (r.time.size() != n || r.positions.rows() != 3 * M || r.positions.cols() != n ||
      r.lines.size() != static_cast<size_t>(n))
    fail("inconsistent shapes");
  if (!r.positions.allFinite() || !r.time.allFinite()) fail("non-finite value accepted");
  for (Eigen::Index i = 1; i < n; ++i) {
    if (!(r.frames[static_cast<size_t>(i)] > r.frames[static_cast<size_t>(i) - 1])) fail("frames not increasing");
    if (!(r.time[i] > r.time[i - 1])) fail("times not increasing");
    if (!(r.lines[static_cast<size_t>(i)] > r.lines[static_cast<size_t>(i) - 1])) fail("line numbers not increasing");
  }
  for (const auto& m : r.markers)
    if (!seqsync::valid_feature_name(m + ".x")) fail("a marker name that cannot be a feature was accepted");
  if (!filled) {
    for (Eigen::Index j = 0; j < M; ++j)
      for (Eigen::Index i = 0; i < n; ++i)
        if (r.positions.block(3 * j, i, 3, 1).isZero(0.0))
          fail("an occlusion (0 0 0) was accepted without --fill-gaps");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  bool strict_ok = false;
  seqsync::QualisysRecording strict, filled;
  try {
    strict = seqsync::parse_qualisys_tsv(text, "fuzz.tsv", false);
    strict_ok = true;
    check_recording(strict, false);
  } catch (const seqsync::InputError&) {
  }
  try {
    filled = seqsync::parse_qualisys_tsv(text, "fuzz.tsv", true);
    check_recording(filled, true);
  } catch (const seqsync::InputError& e) {
    if (strict_ok) {
      std::fprintf(stderr, "fuzz_tsv: accepted without --fill-gaps but refused with it: %s\n", e.what());
      std::abort();
    }
    return 0;
  }
  if (strict_ok && (strict.positions != filled.positions || strict.frames != filled.frames ||
                    strict.time != filled.time || strict.markers != filled.markers))
    fail("--fill-gaps changed a recording without gaps");
  return 0;
}
