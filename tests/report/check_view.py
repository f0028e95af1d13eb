#!/usr/bin/python3
"""Opens a 3D replay (`seqsync view`'s page, or a report with replays) in headless Chromium from a
file:// address with every network lookup failing, and drives it as a user would.

Usage: check_view.py VIEW.html [--screenshots DIR]

Through the page's own controls, for every replay (<div class="seqsync-view">): press its play
button and check that time runs; pause; move the time scrubber to a quarter and to three quarters
of the run; at each, read the 3D canvas's pixels back. Fails (exit 1, one line per problem) when
the page has script errors, console.error calls, failed loads or fetches anything (the probe of
check_report.py), when a replay's canvas is blank (fewer than BLANK_PIXELS pixels differ from the
background) or does not change between the two times (fewer than CHANGED_PIXELS differ), or when
a timeline lacks its MP bars. For a page of one replay (seqsync view's), also takes two
screenshots with the address's #t=SECONDS set to those two times (the player shows that time at
load); they must be non-blank PNGs that differ. (A report's replays lie below the first screen.) Exits 77 (skipped) when Chromium is not installed, unless CI=true. Standard library only.
"""

import argparse
import json
import os
import pathlib
import re
import shutil
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_report as cr  # noqa: E402  (the shared Chromium driver and probe)

RESULT_ATTR = "data-view-check"
# Of the canvas's pixels: at least this many differ from the background colour (a drawn scene:
# tens of thousands at 720 x 420), and at least this many change between the two times (the
# arms and the object move by centimetres: thousands).
BLANK_PIXELS = 2000
CHANGED_PIXELS = 200
WINDOW = (1000, 900)
# Chromium draws WebGL in software here (SwiftShader); newer versions want it asked for.
BROWSER_FLAGS = ["--enable-unsafe-swiftshader"]
# The browser's virtual time for the driver: generous (a loaded machine parses the page's 700 kB of
# script slowly), and cheap once the driver is done, as the page is then idle (no timers, no
# animation frames) and virtual time runs out at once.
BUDGET_MS, BUDGET_PER_REPLAY_MS = 30000, 10000

# Runs after the page's scripts (a module script: after the player's). Drives each replay through
# its controls and writes what it saw into RESULT_ATTR of <html>, which --dump-dom prints.
DRIVER = """<script type="module">
const root = document.documentElement;
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
// The canvas's pixels, read back through a 2D canvas: how many differ from the background
// (the top-left pixel) and the pixels themselves.
function pixels(canvas) {
  const c = document.createElement("canvas");
  c.width = canvas.width; c.height = canvas.height;
  const g = c.getContext("2d");
  g.drawImage(canvas, 0, 0);
  return g.getImageData(0, 0, c.width, c.height).data;
}
function differing(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 4)
    if (Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]) > 24) n++;
  return n;
}
function nonBackground(a) {
  const bg = [a[0], a[1], a[2]];
  let n = 0;
  for (let i = 0; i < a.length; i += 4)
    if (Math.abs(a[i] - bg[0]) + Math.abs(a[i + 1] - bg[1]) + Math.abs(a[i + 2] - bg[2]) > 24) n++;
  return n;
}
async function check(div) {
  const id = div.id, el = (s) => document.getElementById(id + "-" + s);
  const out = {id};
  const scrub = el("scrub"), play = el("play"), canvas = el("canvas");
  const start = parseFloat(scrub.min), end = parseFloat(scrub.max);
  out.duration = end - start;
  out.bars = el("timeline").querySelectorAll("rect.mp").length;
  out.events = el("timeline").querySelectorAll("g.sync-event").length;
  const before = parseFloat(scrub.value);
  // Wait until playing has moved the scrubber: at most 200 times an animation frame or 50 ms
  // (headless Chromium under virtual time sometimes produces no frames for a while, and then the
  // timers make the browser's time go on).
  const frameOrTimeout = () => new Promise((resolve) => {
    requestAnimationFrame(resolve);
    setTimeout(resolve, 50);
  });
  play.click();
  for (let i = 0; i < 200 && parseFloat(scrub.value) === before; i++) await frameOrTimeout();
  out.played = parseFloat(scrub.value) - before;
  out.playLabel = play.textContent;
  play.click();  // pause
  const at = async (fraction) => {
    scrub.value = String(start + fraction * (end - start));
    scrub.dispatchEvent(new Event("input", {bubbles: true}));  // the player draws at once
    await sleep(0);
    return {time: parseFloat(div.dataset.time), readout: el("time").textContent, pixels: pixels(canvas)};
  };
  const a = await at(0.25), b = await at(0.75);
  out.times = [a.time, b.time];
  out.readouts = [a.readout, b.readout];
  out.drawn = [nonBackground(a.pixels), nonBackground(b.pixels)];
  out.changed = differing(a.pixels, b.pixels);
  out.pixels = a.pixels.length / 4;
  return out;
}
(async () => {
  const results = [];
  try {
    for (const div of document.querySelectorAll("div.seqsync-view")) results.push(await check(div));
  } catch (e) {
    results.push({error: String(e && e.stack || e)});
  }
  root.setAttribute("%(attr)s", JSON.stringify(results));
})();
</script>""" % {"attr": RESULT_ATTR}


def with_driver(page: bytes) -> bytes:
    """The page with the probe (first) and the driver (last, before </body>)."""
    page = cr.with_probe(page)
    at = page.rfind(b"</body>")
    return page[:at] + DRIVER.encode() + page[at:] if at >= 0 else page + DRIVER.encode()


def check_results(dom: str, problems: list):
    parsed = cr.ReportDom()
    parsed.feed(dom)
    parsed.close()
    root = parsed.root_attrs or {}
    if root.get(cr.CHECKED_ATTR) != "1":
        problems.append("the page did not finish loading within the virtual time budget")
    for error in json.loads(root.get(cr.ERRORS_ATTR) or "[]"):
        problems.append("page: " + error)
    results = json.loads(root.get(RESULT_ATTR) or "null")
    if results is None:
        problems.append("the driver script did not finish (no %s on <html>)" % RESULT_ATTR)
        return []
    if not results:
        problems.append('no <div class="seqsync-view"> replay in the page')
    for r in results:
        if "error" in r:
            problems.append("driver: " + r["error"])
            continue
        name = r["id"]
        if r["bars"] == 0:
            problems.append("%s: the timeline has no MP bars" % name)
        if not r["played"] > 0:
            problems.append("%s: pressing play did not advance the time (scrubber moved by %s s)" % (name, r["played"]))
        for when, n in zip(("a quarter", "three quarters"), r["drawn"]):
            if n < BLANK_PIXELS:
                problems.append("%s: the canvas is blank at %s of the run (%d of %d pixels drawn)" % (name, when, n, r["pixels"]))
        if r["changed"] < CHANGED_PIXELS:
            problems.append("%s: the canvas hardly changes between %.2f s and %.2f s (%d pixels)"
                            % (name, r["times"][0], r["times"][1], r["changed"]))
        if abs(r["times"][0] - r["times"][1]) < 1e-6:
            problems.append("%s: scrubbing did not change the time" % name)
    return results


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("page", help="the HTML file")
    parser.add_argument("--screenshots", help="keep the two screenshots in this folder")
    args = parser.parse_args(argv)
    name = "check_view: " + args.page
    chromium = cr.find_chromium()
    if chromium is None:
        if os.environ.get("CI") == "true":
            print("%s: FAIL: chromium is not installed (CI=true: required)" % name, file=sys.stderr)
            return 1
        print("%s: SKIP: chromium is not installed" % name, file=sys.stderr)
        return cr.SKIP
    with open(args.page, "rb") as f:
        page = f.read()

    problems = []
    results = []
    budget = BUDGET_MS + BUDGET_PER_REPLAY_MS * page.count(b'<div class="seqsync-view"')
    with tempfile.TemporaryDirectory(prefix="check_view-") as work:
        driven = os.path.join(work, "view.html")
        with open(driven, "wb") as f:
            f.write(with_driver(page))
        plain = os.path.join(work, "plain.html")
        with open(plain, "wb") as f:
            f.write(page)
        try:
            rc, dom, log = cr.run_chromium(chromium, os.path.join(work, "profile-dom"),
                                           BROWSER_FLAGS + ["--virtual-time-budget=%d" % budget, "--dump-dom", pathlib.Path(driven).as_uri()])
            if rc != 0 or "<html" not in dom:
                problems.append("chromium --dump-dom failed (exit code %d); its log:\n%s" % (rc, log))
            else:
                results = check_results(dom, problems)
                cr.check_log(log, problems)
            # Screenshots at the two times the driver looked at, through the page's #t=SECONDS.
            shots = []
            for r in results if len(results) == 1 and "times" in results[0] else []:
                for i, t in enumerate(r["times"]):
                    shot = os.path.join(work, "shot%d.png" % i)
                    url = pathlib.Path(plain).as_uri() + "#t=%.3f" % t
                    rc, _, shot_log = cr.run_chromium(chromium, os.path.join(work, "profile-shot%d" % i), BROWSER_FLAGS + [
                        "--screenshot=" + shot, "--window-size=%d,%d" % WINDOW, "--hide-scrollbars", url])
                    if rc != 0 or not os.path.isfile(shot):
                        problems.append("chromium --screenshot failed (exit code %d); its log:\n%s" % (rc, shot_log))
                        continue
                    with open(shot, "rb") as f:
                        data = f.read()
                    fraction = cr.png_nonblank_fraction(data) if cr.png_size(data) else None
                    if fraction is None or fraction < cr.BLANK_FRACTION:
                        problems.append("the screenshot at %.2f s is blank or not a PNG" % t)
                    shots.append(data)
                    if args.screenshots:
                        os.makedirs(args.screenshots, exist_ok=True)
                        shutil.copyfile(shot, os.path.join(args.screenshots, "view-%.2fs.png" % t))
            if len(shots) == 2 and shots[0] == shots[1]:
                problems.append("the screenshots at the two times are identical")
        except (RuntimeError, OSError) as e:
            problems.append(str(e))

    if problems:
        print("%s: FAIL:" % name, file=sys.stderr)
        for p in problems:
            print("  - " + p, file=sys.stderr)
        return 1
    for r in results:
        print("%s: OK: %s: played %.2f s, %d MP bars, %d sync events, canvas %d/%d pixels drawn at %.2f/%.2f s, "
              "%d changed" % (name, r["id"], r["played"], r["bars"], r["events"], r["drawn"][0], r["drawn"][1],
                              r["times"][0], r["times"][1], r["changed"]))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
