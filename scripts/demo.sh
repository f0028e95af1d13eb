#!/usr/bin/env bash
# The README's demo (make demo runs it after installing the dependencies and building build/):
# `seqsync demo`, the whole pipeline on both MuJoCo scenes; the report is build/demo/report.html.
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

run() {
  echo "+ $*" >&2
  "$@"
}

# The main job: both MuJoCo scenes, every approach, an HTML report.
run "$seqsync" demo -o "$out" --force
