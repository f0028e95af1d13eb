#!/usr/bin/env bash
# The README's demo (make demo runs it after installing the dependencies and building build/):
# generate a labelled box-picking demonstration set, find its synchronisation points, learn a
# model and replay one demonstration through the executor. Outputs go to build/demo/.
#
# Environment: SEQSYNC (default build/seqsync), DEMO_DIR (default build/demo).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
seqsync="${SEQSYNC:-build/seqsync}"
out="${DEMO_DIR:-build/demo}"

if [[ ! -x "$seqsync" ]]; then
  echo "demo: $seqsync not found; build first (make build)" >&2
  exit 1
fi
mkdir -p "$out"

run() {
  echo "+ $*" >&2
  "$@"
}

# When `seqsync demo` lands, the steps below become:  run "$seqsync" demo "$out" --force
run "$seqsync" generate "$out/demos" --task box --demos 8 --force
run "$seqsync" sync-points "$out/demos"
run "$seqsync" learn "$out/demos" -o "$out/model.json" --force
run "$seqsync" replay "$out/model.json" "$out/demos/demo_01.csv"
