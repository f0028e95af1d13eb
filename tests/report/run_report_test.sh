#!/usr/bin/env bash
# ReportTest.RendersInChromium: `seqsync demo` writes its HTML report into a temporary folder, then
# check_report.py opens it in headless Chromium. Usage: run_report_test.sh SEQSYNC_CLI
# Exit 77 (skipped) when Chromium is not installed, unless CI=true (then 1). On failure the
# temporary folder (report and screenshot) is kept and named.
set -euo pipefail
cli="$1"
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
keep=0
