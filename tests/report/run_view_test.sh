#!/usr/bin/env bash
# ViewTest.ReplaysInChromium: a box run (teach 3 demonstrations, learn the sync model, reproduce with
# the schunk starting late) becomes a replay with `seqsync view`, which check_view.py opens from
# file:// in headless Chromium without a network: play, scrub, the canvas drawn and changing, no
# console errors, two screenshots that differ. Usage: run_view_test.sh SEQSYNC_CLI [SANITIZED]
# With SANITIZED=1 (the ASan+UBSan build) the browser part is left out: it does not run seqsync's
# code, and the plain build's run of this test checks it (CI's time budget).
# Exit 77 (skipped) when Chromium is not installed, unless CI=true (then 1). On failure the
# temporary folder (run, page, screenshots) is kept and named.
set -euo pipefail
cli="$1"
sanitized="${2:-0}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
python=/usr/bin/python3

rc=0
"$python" "$here/check_report.py" --find-chromium > /dev/null || rc=$?
if [[ $rc -ne 0 ]]; then exit "$rc"; fi

work="$(mktemp -d "${TMPDIR:-/tmp}/seqsync_view_test.XXXXXX")"
keep=1
trap 'if [[ $keep -eq 0 ]]; then rm -rf "$work"; else echo "run_view_test: kept $work" >&2; fi' EXIT

"$cli" teach box -o "$work/demos" --demos 3 --seed 2
"$cli" learn "$work/demos" -o "$work/sync.json"
"$cli" reproduce "$work/sync.json" --scene box --start schunk=0.5 -o "$work/run" > /dev/null
"$cli" view "$work/run" -o "$work/view.html"
if [[ "$sanitized" != 1 ]]; then
  "$python" "$here/check_view.py" "$work/view.html" --screenshots "$work/screenshots"
fi
keep=0
