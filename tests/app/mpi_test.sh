#!/usr/bin/env bash
# `mpirun -n 4 seqsync eval|sweep` on this machine gives the single process's output byte for byte
# (issue 17 part 3), and an error ends the whole job with the command's exit code, not a hang.
#
#   mpi_test.sh SEQSYNC MPIEXEC eval|sweep|errors
#
# Open MPI refuses root (CI runs as root) unless told; the job stays on this machine: shared memory
# between the ranks (btl self,vader) and the launcher's own traffic on loopback. Every mpirun runs
# under `timeout`, which ends it (and its ranks) should it hang.
set -euo pipefail
seqsync="$1"
mpiexec="$2"
what="$3"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_btl=self,vader OMPI_MCA_oob_tcp_if_include=lo OMPI_MCA_btl_tcp_if_include=lo
tmp="$(mktemp -d "${TMPDIR:-/tmp}/seqsync_mpi_test.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
export TMPDIR="$tmp"  # Open MPI's session files too

fail() {
  echo "mpi_test: $*" >&2
  exit 1
}
mpi() { timeout --kill-after=10 300 "$mpiexec" -n 4 --oversubscribe "$@"; }

case "$what" in
eval)
  # The contract of the issue, plus -o: trials.csv has every trial's runs (times, start offsets), so
  # a trial gathered into the wrong place shows there even when the sums agree.
  "$seqsync" eval --scene box --trials 20 --seed 3 --json -o "$tmp/one" >"$tmp/one.json"
  mpi "$seqsync" eval --scene box --trials 20 --seed 3 --json -o "$tmp/four" >"$tmp/four.json" 2>"$tmp/four.err"
  cmp "$tmp/one.json" "$tmp/four.json" || fail "eval under mpirun -n 4 differs from one process"
  for f in results.json trials.csv; do
    cmp "$tmp/one/$f" "$tmp/four/$f" || fail "eval -o: $f under mpirun -n 4 differs from one process"
  done
  # One progress line per trial, from rank 0 only.
  n="$(grep -c '^seqsync: eval: trial [0-9]*/20 done$' "$tmp/four.err" || true)"
  [[ "$n" == 20 ]] || fail "expected 20 progress lines on stderr, got $n: $(cat "$tmp/four.err")"
  ;;
sweep)
  cat >"$tmp/grid.json" <<'GRID'
{"format": "seqsync-sweep", "version": 1, "scene": "simple", "trials": 2, "seed": 4,
 "approaches": ["sync", "local"],
 "axes": [{"parameter": "demos", "values": [2, 3]}, {"parameter": "labelling", "values": ["seqsync", "thesis"]}]}
GRID
  "$seqsync" sweep "$tmp/grid.json" --json -o "$tmp/one" >"$tmp/one.json" 2>/dev/null
  mpi "$seqsync" sweep "$tmp/grid.json" --json -o "$tmp/four" >"$tmp/four.json" 2>"$tmp/four.err"
  cmp "$tmp/one.json" "$tmp/four.json" || fail "sweep --json under mpirun -n 4 differs from one process"
  for f in results.json sweep.csv; do
    cmp "$tmp/one/$f" "$tmp/four/$f" || fail "sweep -o: $f under mpirun -n 4 differs from one process"
  done
  # A progress line per finished cell, each cell once, from rank 0 only.
  for cell in 1 2 3 4; do
    n="$(grep -c "^seqsync: sweep: [1-4]/4 cells done: cell $cell (" "$tmp/four.err" || true)"
    [[ "$n" == 1 ]] || fail "cell $cell: expected one progress line, got $n: $(cat "$tmp/four.err")"
  done
  ;;
errors)
  # A configuration error: exit 2 and one message (rank 0's), not one per rank.
  status=0
  mpi "$seqsync" eval --scene box --trials 0 >/dev/null 2>"$tmp/err" || status=$?
  [[ $status == 2 ]] || fail "eval --trials 0 under mpirun: exit $status, expected 2"
  n="$(grep -c "^seqsync: error: --trials: must be an integer from 1 to 100000, got '0'" "$tmp/err" || true)"
  [[ "$n" == 1 ]] || fail "expected the error once, got $n: $(cat "$tmp/err")"
  # A grid error names the file and key, once.
  echo '{"format": "seqsync-sweep", "version": 1, "trials": 2, "axes": [{"parameter": "nois", "values": [0]}]}' \
    >"$tmp/bad.json"
  status=0
  mpi "$seqsync" sweep "$tmp/bad.json" >/dev/null 2>"$tmp/err" || status=$?
  [[ $status == 2 ]] || fail "sweep of a bad grid under mpirun: exit $status, expected 2"
  n="$(grep -c "^seqsync: error: $tmp/bad.json: axes\[0\].parameter: unknown parameter 'nois'" "$tmp/err" || true)"
  [[ "$n" == 1 ]] || fail "expected the grid error once, got $n: $(cat "$tmp/err")"
  # Open MPI is loaded only under a launcher, from seqsync's MPI module (app/mpi_transport.hpp):
  # the executable itself needs no MPI library, and without its module an MPI launch says so.
  if readelf -d "$seqsync" | grep NEEDED | grep -i -E 'mpi|open-(rte|pal)'; then
    fail "$seqsync links an MPI library: every process would load it"
  fi
  mkdir "$tmp/alone"
  cp "$seqsync" "$tmp/alone/seqsync"
  status=0
  mpi "$tmp/alone/seqsync" eval --scene box --trials 2 --approaches sync >/dev/null 2>"$tmp/err" || status=$?
  [[ $status == 1 ]] || fail "an MPI launch without the module: exit $status, expected 1"
  n="$(grep -c "^seqsync: machine error: seqsync's MPI module is missing (looked for $tmp/alone/libseqsync_mpi.so" \
    "$tmp/err" || true)"
  [[ "$n" == 1 ]] || fail "expected the missing module's message once, got $n: $(cat "$tmp/err")"
  ;;
*) fail "unknown test '$what'" ;;
esac
