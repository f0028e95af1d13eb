#!/usr/bin/env bash
# ReportTest.RendersInChromium: `seqsync demo` writes its HTML report into a temporary folder, then
# check_report.py opens it in headless Chromium, and check_view.py drives its 3D replays.
# Usage: run_report_test.sh SEQSYNC_CLI [SANITIZED] (SANITIZED=1: the replays are not driven, as in
# run_view_test.sh).
# Exit 77 (skipped) when Chromium is not installed, unless CI=true (then 1). On failure the
# temporary folder (report and screenshot) is kept and named.
set -euo pipefail
cli="$1"
sanitized="${2:-0}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
python=/usr/bin/python3

rc=0
"$python" "$here/check_report.py" --find-chromium > /dev/null || rc=$?
if [[ $rc -ne 0 ]]; then exit "$rc"; fi  # 77: skipped; 1: CI=true and no Chromium

work="$(mktemp -d "${TMPDIR:-/tmp}/seqsync_report_test.XXXXXX")"
keep=1
trap 'if [[ $keep -eq 0 ]]; then rm -rf "$work"; else echo "run_report_test: kept $work" >&2; fi' EXIT

# Two of the demo's four scenes, one with grippers, and fewer demonstrations: this test also runs
# under the sanitizers, several times slower; the full demo is `make demo`.
"$cli" demo -o "$work/demo" --scene simple --scene handover --demos 4 --trials 2 --force
"$python" "$here/check_report.py" "$work/demo/report.html" --screenshot "$work/screenshot.png"
# The report's 3D replays (one per scene, three.js inlined once) play and scrub as seqsync view's do.
if [[ "$sanitized" != 1 ]]; then
  "$python" "$here/check_view.py" "$work/demo/report.html"
fi
keep=0
