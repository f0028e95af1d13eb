#!/usr/bin/env bash
# Builds the libFuzzer harnesses (tests/fuzz, clang 14 + libc++ 14, ASan + UBSan) in build-fuzz/
# and runs each for SECONDS (default 30) on a copy of its checked-in seed corpus, JOBS at a time.
# Exits non-zero if a harness fails to build or any fuzzer finds a crash, leak, timeout or
# out-of-memory input; the reproducer is left in build-fuzz/artifacts/<harness>/.
#
#   scripts/run_fuzzers.sh [SECONDS]
#
# Environment: FUZZ_CXX (default clang++-14), FUZZERS (default: all eleven, "fuzz_csv
# fuzz_task_json fuzz_model fuzz_goals fuzz_tsv fuzz_scene fuzz_demo_set fuzz_replay fuzz_options fuzz_import fuzz_topic_map"), JOBS (build parallelism, default 2),
# FUZZ_BUILD_DIR (default <repo>/build-fuzz).
# Reproduce a crash:  build-fuzz/fuzz_model build-fuzz/artifacts/fuzz_model/crash-...
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
duration="${1:-30}"
if ! [[ "$duration" =~ ^[0-9]+$ ]] || [[ "$duration" -lt 1 ]]; then
  echo "usage: $0 [SECONDS]   (SECONDS: a positive integer, default 30)" >&2
  exit 2
fi
cxx="${FUZZ_CXX:-clang++-14}"
fuzzers="${FUZZERS:-fuzz_csv fuzz_task_json fuzz_model fuzz_goals fuzz_tsv fuzz_scene fuzz_demo_set fuzz_replay fuzz_options fuzz_import fuzz_topic_map}"
jobs="${JOBS:-2}"
build="${FUZZ_BUILD_DIR:-$root/build-fuzz}"

if ! command -v "$cxx" >/dev/null 2>&1; then
  echo "run_fuzzers: $cxx not found (install clang-14 libc++-14-dev libc++abi-14-dev libclang-rt-14-dev: scripts/install_deps.sh)" >&2
  exit 1
fi

echo "run_fuzzers: building the harnesses in $build with $cxx" >&2
mkdir -p "$build"
# A build folder configured with another compiler cannot be switched in place: start it afresh.
if [[ -f "$build/CMakeCache.txt" ]] &&
  ! grep -qx "CMAKE_CXX_COMPILER:[A-Z]*=$(command -v "$cxx")" "$build/CMakeCache.txt"; then
  rm -rf "$build/CMakeCache.txt" "$build/CMakeFiles"
fi
CXX="$cxx" cmake -S "$root/tests/fuzz" -B "$build" >"$build/configure.log" 2>&1 || {
  cat "$build/configure.log" >&2
  echo "run_fuzzers: configuring the fuzz build failed" >&2
  exit 1
}
cmake --build "$build" -j"$jobs"

# Every sanitizer finding must end the run as a crash, with a symbolised stack.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1:abort_on_error=1}"
if [[ -z "${ASAN_SYMBOLIZER_PATH:-}" ]] && command -v llvm-symbolizer-14 >/dev/null 2>&1; then
  ASAN_SYMBOLIZER_PATH="$(command -v llvm-symbolizer-14)"
  export ASAN_SYMBOLIZER_PATH
fi

mkdir -p "$build/corpus" "$build/artifacts" "$build/logs" "$build/results"
# One harness: its result line goes to $build/results/NAME ("ok ..." or "FAILED ...").
run_one() {
  local name="$1"
  local seeds="$root/tests/fuzz/corpus/$name"
  local corpus="$build/corpus/$name"
  local artifacts="$build/artifacts/$name"
  local log="$build/logs/$name.log"
  local result="$build/results/$name"
  if [[ ! -x "$build/$name" ]]; then
    echo "FAILED: no harness $build/$name" >"$result"
    return
  fi
  # Work on a copy, so new inputs never land in the checked-in seed corpus.
  rm -rf "$corpus" "$artifacts"
  mkdir -p "$corpus" "$artifacts"
  if [[ -d "$seeds" ]]; then cp -R "$seeds/." "$corpus/"; fi
  local dict=()
  case "$name" in
    fuzz_csv) dict=(-dict="$root/tests/fuzz/csv.dict") ;;
    fuzz_task_json | fuzz_model | fuzz_goals | fuzz_scene | fuzz_replay | fuzz_topic_map) dict=(-dict="$root/tests/fuzz/json.dict") ;;
  esac
  echo "run_fuzzers: $name for ${duration}s (log: $log)" >&2
  local start status=0 elapsed runs
  start=$(date +%s)
  "$build/$name" -max_total_time="$duration" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "${dict[@]}" "$corpus" >"$log" 2>&1 || status=$?
  elapsed=$(($(date +%s) - start))
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  if [[ $status -ne 0 ]] || [[ -n "$(ls -A "$artifacts")" ]]; then
    echo "FAILED after ${elapsed}s (exit $status, ${runs:-?} runs); artifacts in $artifacts" >"$result"
    echo "---- $name: last lines of $log" >&2
    tail -n 60 "$log" >&2
  else
    echo "ok, ${runs:-?} runs in ${elapsed}s, corpus $(find "$corpus" -type f | wc -l) files" >"$result"
  fi
}

# The harnesses are single-threaded: JOBS of them run at once, each for its full SECONDS.
rm -f "$build/results/"*
running=0
for name in $fuzzers; do
  run_one "$name" &
  running=$((running + 1))
  if [[ $running -ge $jobs ]]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

failed=()
echo "run_fuzzers: summary" >&2
for name in $fuzzers; do
  line="$(cat "$build/results/$name" 2>/dev/null || echo "FAILED: no result")"
  echo "  $name: $line" >&2
  if [[ "$line" != ok* ]]; then failed+=("$name"); fi
done
if [[ ${#failed[@]} -gt 0 ]]; then
  echo "run_fuzzers: crashes found in: ${failed[*]}" >&2
  exit 1
fi
