#!/usr/bin/env bash
# The example scene written only as data (examples/lid_placing) works end to end through the CLI:
# teach, sync-points, learn, reproduce ("success") and a small eval of the sync approach.
# Usage: example_scene_test.sh SEQSYNC_EXECUTABLE EXAMPLE_DIR [SANITIZED]
# SANITIZED=1 (the ASan build, several times slower) skips the eval trials.
set -euo pipefail

seqsync=${1:?usage: example_scene_test.sh SEQSYNC_EXECUTABLE EXAMPLE_DIR}
example=${2:?usage: example_scene_test.sh SEQSYNC_EXECUTABLE EXAMPLE_DIR}
sanitized=${3:-0}
scene="$example/scene.json"
[[ -x "$seqsync" ]] || { echo "FAIL: $seqsync is not executable" >&2; exit 1; }
[[ -f "$scene" ]] || { echo "FAIL: no scene file $scene" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# Every demonstration succeeds (teach writes nothing and fails otherwise).
"$seqsync" teach "$scene" --demos 6 --seed 1 -o "$tmp/demos" || fail "teach"
[[ -f "$tmp/demos/task.json" ]] || fail "teach wrote no task.json"
n=$(find "$tmp/demos" -name 'demo_*.csv' | wc -l)
[[ "$n" -eq 6 ]] || fail "teach wrote $n demonstrations, expected 6"

# The synchronisation points the teacher demonstrates: both arms start Lift, Carry and Lower together.
"$seqsync" sync-points "$tmp/demos" > "$tmp/sync.txt" || fail "sync-points"
cat "$tmp/sync.txt"
awk '/^synchronisation points:/ { on = 1; next } /^sync groups:/ { on = 0 } on' "$tmp/sync.txt" > "$tmp/points.txt"
for mp in Lift Carry Lower; do
  grep -q "$mp" "$tmp/points.txt" || fail "sync-points did not find the synchronisation point at $mp"
done

"$seqsync" learn "$tmp/demos" -o "$tmp/model.json" || fail "learn"
[[ -s "$tmp/model.json" ]] || fail "learn wrote no model"

"$seqsync" reproduce "$tmp/model.json" --scene "$scene" -o "$tmp/run" --json > "$tmp/run.json" || fail "reproduce"
grep -q '"outcome": "success"' "$tmp/run.json" || { cat "$tmp/run.json" >&2; fail "reproduce did not succeed"; }
echo "reproduce: success"

if [[ "$sanitized" == 1 ]]; then
  echo "PASS (sanitized build: no eval trials)"
  exit 0
fi

# A small evaluation of the sync approach: at least 3 of 4 trials succeed.
"$seqsync" eval --scene "$scene" --trials 4 --demos 6 --approaches sync --threads 2 > "$tmp/eval.txt" 2> "$tmp/eval.log" ||
  { cat "$tmp/eval.log" >&2; fail "eval"; }
cat "$tmp/eval.txt"
successes=$(awk '$1 == "sync" { split($2, a, "/"); print a[1] }' "$tmp/eval.txt")
[[ -n "$successes" ]] || fail "eval printed no row for the sync approach"
(( successes >= 3 )) || fail "the sync approach succeeded in $successes of 4 trials, expected at least 3"
echo "PASS"
