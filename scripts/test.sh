#!/usr/bin/env bash
# Everything CI checks, in order, stopping at the first failure (make test runs this after
# installing the dependencies; .ci/run runs make test):
#   format   clang-format 14 --dry-run -Werror on every C++ source (.clang-format): no difference
#   release  Release build in build/, ctest
#   asan     ASan + UBSan build in build-asan/, ctest with leak detection and abort on error
#   fuzz     the libFuzzer harnesses, FUZZ_SECONDS (default 30) each (scripts/run_fuzzers.sh)
#   python   the Python module's tests (pytest, /usr/bin/python3) on the release build, and the examples
# Each stage is timed; a summary line per stage goes to stderr.
#
#   scripts/test.sh [STAGE...]    default: all stages, in the order above
#
# Environment: JOBS (default 2), FUZZ_SECONDS (default 30).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
jobs="${JOBS:-2}"
fuzz_seconds="${FUZZ_SECONDS:-30}"
all_stages=(format release asan fuzz python)

stage_format() {
  local clang_format
  clang_format="$(command -v clang-format-14 || command -v clang-format || true)"
  if [[ -z "$clang_format" ]]; then
    echo "format: clang-format-14 is not installed (scripts/install_deps.sh installs it)" >&2
    return 1
  fi
  # The files `make format` formats; a difference is an error naming file and line.
  local files
  mapfile -t files < <(find include src app tests bench examples python -type f \
    \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' \) -not -path 'tests/fuzz/corpus/*' | sort)
  "$clang_format" --dry-run -Werror --style=file "${files[@]}"
}

stage_release() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j"$jobs"
  ctest --test-dir build --output-on-failure -j"$jobs"
}

stage_asan() {
  # The benchmark programs and C++ examples are not tests (the Release stage builds and the python
  # stage runs them): the sanitizer build skips them, which keeps CI's longest stage short. -O1 and
  # line tables only (-g1: stack traces keep function, file and line) as the ASan documentation
  # advises: half the compile time of -O2 -g on this code, and the tests' time goes to MuJoCo and
  # libsvm, which are not rebuilt. Without MPI: Open MPI's own allocations are reported as leaks and
  # four sanitized ranks would oversubscribe two cores; trial_runs_test covers the serialisation
  # and gathering here, the release stage runs mpirun (tests/app/mpi_test.sh). Without ROS likewise:
  # roscpp's own threads and allocations are not ours to check, and its tests need real time; the
  # ROS-free LiveExecutor behind `ros executor` is tested there (live_executor_test).
  cmake -S . -B build-asan -DSEQSYNC_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
    -DSEQSYNC_BUILD_BENCH=OFF -DSEQSYNC_BUILD_EXAMPLES=OFF -DSEQSYNC_BUILD_MPI=OFF -DSEQSYNC_BUILD_ROS=OFF
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan --output-on-failure -j"$jobs"
}

stage_fuzz() {
  scripts/run_fuzzers.sh "$fuzz_seconds"
}

stage_python() {
  # The Python module and the C++ examples are part of the release build in build/ (both options
  # are on by default; set here so a build configured without them gets them). The tests compare
  # the module with build/seqsync and run every example pair (docs/python.md). The soak test runs
  # in the release stage's ctest (Python.SoakTenThousandStepsPerSecond).
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSEQSYNC_BUILD_PYTHON=ON -DSEQSYNC_BUILD_EXAMPLES=ON
  cmake --build build -j"$jobs"
  PYTHONDONTWRITEBYTECODE=1 SEQSYNC_PYTHON_DIR="$root/build/python" SEQSYNC_CLI="$root/build/seqsync" \
    SEQSYNC_EXAMPLES_DIR="$root/build/examples" /usr/bin/python3 -m pytest -q -p no:cacheprovider -m "not soak" python/tests
}

# Internal: run one stage in its own shell, so `set -e` applies inside it.
if [[ "${1:-}" == --run-stage ]]; then
  "stage_$2"
  exit 0
fi

stages=("$@")
if [[ ${#stages[@]} -eq 0 ]]; then stages=("${all_stages[@]}"); fi
for s in "${stages[@]}"; do
  if ! declare -F "stage_$s" >/dev/null; then
    echo "test: unknown stage '$s' (stages: ${all_stages[*]})" >&2
    exit 2
  fi
done

summary=()
print_summary() {
  echo "==== test summary" >&2
  for line in "${summary[@]}"; do echo "  $line" >&2; done
}

total_start=$(date +%s)
for s in "${stages[@]}"; do
  echo "==== test: stage $s" >&2
  start=$(date +%s)
  status=0
  "$root/scripts/test.sh" --run-stage "$s" || status=$?
  elapsed=$(($(date +%s) - start))
  if [[ $status -ne 0 ]]; then
    summary+=("$(printf '%-8s FAILED (exit %d) after %ds' "$s" "$status" "$elapsed")")
    print_summary
    echo "test: stage $s failed" >&2
    exit 1
  fi
  summary+=("$(printf '%-8s ok  %4ds' "$s" "$elapsed")")
done
summary+=("$(printf '%-8s ok  %4ds' total $(($(date +%s) - total_start)))")
print_summary
