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
# --json: the report's path and each scene's eval object on stdout; on stderr a progress line while
# each scene evaluates (issue 16: demo printed nothing for a minute).
"$cli" demo -o "$work/demo" --scene simple --scene handover --demos 4 --trials 2 --force --json \
  > "$work/demo.json" 2> "$work/demo.err"
"$python" - "$work/demo.json" "$work/demo.err" "$work/demo/report.html" <<'PY'
import json, sys
out = json.load(open(sys.argv[1]))
err = open(sys.argv[2]).read()
assert out["report"] == sys.argv[3], out["report"]
assert [s["scene"] for s in out["scenes"]] == ["simple", "handover"], out
assert all(s["trials"] == 2 for s in out["scenes"]), out
for scene in ("simple", "handover"):
    assert f"seqsync: {scene}: evaluating: 2 of 2 trials done" in err, err
PY
"$python" "$here/check_report.py" "$work/demo/report.html" --screenshot "$work/screenshot.png"
# The report's 3D replays (one per scene, three.js inlined once) play and scrub as seqsync view's do.
if [[ "$sanitized" != 1 ]]; then
  "$python" "$here/check_view.py" "$work/demo/report.html"
fi
keep=0
