#!/usr/bin/python3
"""Opens an HTML report in headless Chromium and checks that it renders as a report should.

Usage: check_report.py REPORT.html [--screenshot OUT.png]
       check_report.py --find-chromium   (exit 0 and print its path, 77 or 1 as below when missing)

Fails (exit 1, one line per problem) when Chromium fails; when the page, once loaded and its
scripts run, lacks an <svg class="activation-chart">, a <table> or an <img> whose source is a
PNG data: URI (that decodes to a PNG), or any of REPORT_PARTS (trajectories, SP histograms,
switch scores, the column legend, per-trial details, provenance); when it has script errors,
console.error calls, resources that fail to load, broken images or anything fetched from outside
the file (the report must be self-contained); or when the screenshot (1200 x 3000) is blank. Exits 77 (skipped) when Chromium
is not installed, unless CI=true. Standard library only.

Chromium's own log (--enable-logging=stderr) prints page console messages all at INFO level
("INFO:CONSOLE:11] "boom", source: ...") and never resource load failures, so the log only shows
uncaught exceptions. The checker therefore loads a copy of the report with a small probe script
inserted first into its <head>; the probe records errors into an attribute of the <html> element,
which --dump-dom then prints. Both the log and the probe are checked.
"""

import argparse
import base64
import html.parser
import json
import os
import pathlib
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

SKIP = 77
TIMEOUT_S = 120
WINDOW = (1200, 3000)
# Measured at 1200 x 3000: an empty page 3e-7, one letter 1.4e-5, a heading, an SVG chart and a
# table 1e-3, the same with a 480 x 360 picture 8e-3.
BLANK_FRACTION = 1e-4
# The report's parts besides the activation charts, tables and pictures: (element, class).
REPORT_PARTS = {
    "trajectories": ("svg", "trajectory-chart"),
    "SP histograms": ("svg", "sync-histogram"),
    "classifier switch scores": ("svg", "switch-score-chart"),
    "column legend": ("dl", "legend"),
    "per-trial details": ("details", "trial"),
    "provenance": ("table", "provenance"),
}
CHECKED_ATTR = "data-report-check-loaded"
ERRORS_ATTR = "data-report-check-errors"

# Runs before the report's own scripts. Notes uncaught errors, unhandled promise rejections,
# console.error calls and failed resource loads as they happen; at `load`, broken images and any
# resource not inlined (data:, blob:). Results go into attributes of <html>, seen by --dump-dom.
PROBE = """<script>(function () {
  var root = document.documentElement, errors = [];
  function note(kind, text) {
    errors.push(kind + ": " + String(text).slice(0, 300));
    root.setAttribute("%(errors)s", JSON.stringify(errors));
  }
  var consoleError = console.error;
  console.error = function () {
    note("console.error", Array.prototype.map.call(arguments, String).join(" "));
    return consoleError.apply(console, arguments);
  };
  window.addEventListener("error", function (e) {
    var t = e.target;
    if (t && t !== window && t.tagName)
      note("failed to load", t.tagName.toLowerCase() + " " + String(t.currentSrc || t.src || t.href || "").slice(0, 100));
    else
      note("script error", (e.message || e.error) + " (line " + e.lineno + ")");
  }, true);
  window.addEventListener("unhandledrejection", function (e) { note("unhandled promise rejection", e.reason); });
  window.addEventListener("load", function () {
    Array.prototype.forEach.call(document.images, function (img) {
      if (!img.complete || img.naturalWidth === 0)
        note("broken image", img.alt || String(img.getAttribute("src") || "(no src)").slice(0, 60));
    });
    performance.getEntriesByType("resource").forEach(function (r) {
      if (!/^(data|blob):/.test(r.name)) note("not self-contained: fetched", r.name);
    });
    root.setAttribute("%(errors)s", JSON.stringify(errors));
    root.setAttribute("%(checked)s", "1");
  });
})();</script>""" % {"errors": ERRORS_ATTR, "checked": CHECKED_ATTR}
# One line, so the page's line numbers in error messages stay those of the file.
PROBE = re.sub(r"\n\s*", " ", PROBE)

# The Debian wrapper (/usr/bin/chromium) also prints a harmless shell error from
# /etc/chromium.d/dev-shm on some machines; D-Bus and GPU warnings are noise too. Only these count:
CONSOLE_PROBLEM = re.compile(r"Uncaught|ERROR|Failed to load|Not allowed to load")
LOAD_FAILURE = re.compile(r"Failed to load.*(file:|https?:|data:)")


def find_chromium():
    explicit = os.environ.get("CHROMIUM")
    if explicit:
        return explicit if shutil.which(explicit) else None
    for name in ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable"):
        path = shutil.which(name)
        if path:
            return path
    return None


def with_probe(page: bytes) -> bytes:
    """The page with PROBE inserted: after <meta charset> (which must stay in the first 1024
    bytes), else after <head>, <html> or the doctype, else at the start."""
    for pattern in (rb"<meta\b[^>]*charset[^>]*>", rb"<head\b[^>]*>", rb"<html\b[^>]*>", rb"<!doctype[^>]*>"):
        m = re.search(pattern, page, re.IGNORECASE)
        if m:
            return page[: m.end()] + PROBE.encode() + page[m.end():]
    return PROBE.encode() + page


def run_chromium(chromium, profile, args, timeout=TIMEOUT_S):
    """Runs headless Chromium with a fresh profile; returns (exit code, stdout, stderr) or raises
    RuntimeError on timeout."""
    command = [
        chromium, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync",
        # Any network lookup fails at once: a report that fetches something fails fast, offline.
        "--host-resolver-rules=MAP * ~NOTFOUND",
        "--user-data-dir=" + profile, "--enable-logging=stderr", "--v=0", "--virtual-time-budget=5000",
    ] + args
    try:
        done = subprocess.run(command, stdin=subprocess.DEVNULL, capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise RuntimeError("chromium did not finish within %d s: %s" % (timeout, " ".join(command)))
    return done.returncode, done.stdout.decode("utf-8", "replace"), done.stderr.decode("utf-8", "replace")


class ReportDom(html.parser.HTMLParser):
    """What the checks need from the dumped DOM."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.charts = 0
        self.tables = 0
        # Issue 16's parts of the report, by their element and class: how many the page has.
        self.parts = {name: 0 for name in REPORT_PARTS}
        self.png_images = []  # the base64 payloads
        self.other_images = 0
        self.root_attrs = None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        for name, (part_tag, part_class) in REPORT_PARTS.items():
            if tag == part_tag and part_class in (a.get("class") or "").split():
                self.parts[name] += 1
        if tag == "html" and self.root_attrs is None:
            self.root_attrs = a
        elif tag == "svg" and "activation-chart" in (a.get("class") or "").split():
            self.charts += 1
        elif tag == "table":
            self.tables += 1
        elif tag == "img":
            src = (a.get("src") or "").strip()
            prefix = "data:image/png;base64,"
            if src.startswith(prefix):
                self.png_images.append(src[len(prefix):])
            else:
                self.other_images += 1

    handle_startendtag = handle_starttag


def png_size(data: bytes):
    """(width, height) of a PNG file, or None when it is not one."""
    if len(data) < 24 or data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", data[16:24])


def png_nonblank_fraction(data: bytes):
    """The fraction of a PNG's filtered image bytes that are not zero: a uniform picture filters
    to zeros (every predictor, except on the first row and column, reproduces the colour exactly),
    so a blank screenshot scores about 1e-3 and a page with text and pictures much more. Avoids
    decoding the filters (slow in pure Python); assumes 8-bit samples, no interlacing (Chromium's
    screenshots)."""
    width, height = png_size(data)
    pos, idat = 8, []
    color_type = None
    while pos + 8 <= len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            bit_depth, color_type, interlace = body[8], body[9], body[12]
            if bit_depth != 8 or interlace != 0:
                return None
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    channels = {0: 1, 2: 3, 4: 2, 6: 4}.get(color_type)
    if channels is None:
        return None
    raw = zlib.decompress(b"".join(idat))
    stride = 1 + width * channels
    if len(raw) != stride * height:
        return None
    # Drop each row's filter-type byte, then count zeros in C.
    pixels = b"".join(raw[r * stride + 1:(r + 1) * stride] for r in range(height))
    return 1.0 - pixels.count(0) / max(1, len(pixels))


def check_dom(dom: str, problems: list):
    parsed = ReportDom()
    parsed.feed(dom)
    parsed.close()
    root = parsed.root_attrs or {}
    if root.get(CHECKED_ATTR) != "1":
        problems.append("the page did not finish loading within the 5 s virtual time budget "
                        "(or the checker's inline probe script was blocked, e.g. by a Content-Security-Policy)")
    for error in json.loads(root.get(ERRORS_ATTR) or "[]"):
        problems.append("page: " + error)
    if parsed.charts == 0:
        problems.append('no <svg class="activation-chart"> in the page')
    if parsed.tables == 0:
        problems.append("no <table> in the page")
    for name, count in parsed.parts.items():
        if count == 0:
            tag, cls = REPORT_PARTS[name]
            problems.append('no %s in the page (<%s class="%s">)' % (name, tag, cls))
    if not parsed.png_images:
        problems.append('no <img> with a "data:image/png;base64," source in the page')
    for i, payload in enumerate(parsed.png_images):
        try:
            decoded = base64.b64decode(re.sub(r"\s+", "", payload), validate=True)
        except ValueError as e:
            problems.append("PNG image %d: its data URI is not valid base64 (%s)" % (i + 1, e))
            continue
        if png_size(decoded) is None:
            problems.append("PNG image %d: its data URI does not hold a PNG file" % (i + 1))
    return parsed


def check_log(log: str, problems: list):
    for line in log.splitlines():
        if ("CONSOLE" in line and CONSOLE_PROBLEM.search(line)) or LOAD_FAILURE.search(line):
            problems.append("chromium log: " + line.strip())


def check_screenshot(path: str, problems: list):
    if not os.path.isfile(path) or os.path.getsize(path) == 0:
        problems.append("chromium wrote no screenshot")
        return None
    with open(path, "rb") as f:
        data = f.read()
    size = png_size(data)
    if size is None:
        problems.append("the screenshot is not a PNG file")
        return None
    if size != WINDOW:
        problems.append("the screenshot is %d x %d, not %d x %d" % (size + WINDOW))
    fraction = png_nonblank_fraction(data)
    if fraction is None:
        problems.append("the screenshot's PNG format is not the expected 8-bit, non-interlaced one")
    elif fraction < BLANK_FRACTION:
        problems.append("the screenshot is blank (%.4f%% of its filtered bytes are not zero)" % (100 * fraction))
    return fraction


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("report", nargs="?", help="the HTML file")
    parser.add_argument("--screenshot", help="also keep the screenshot here (PNG)")
    parser.add_argument("--find-chromium", action="store_true", help="only look for Chromium")
    args = parser.parse_args(argv)
    if not args.find_chromium and not args.report:
        parser.error("the report's path is required")
    name = "check_report: " + (args.report or "")

    chromium = find_chromium()
    if chromium is None:
        if os.environ.get("CI") == "true":
            print("%s: FAIL: chromium is not installed (CI=true: required)" % name, file=sys.stderr)
            return 1
        print("%s: SKIP: chromium is not installed (set CHROMIUM to its path if it has another name)" % name,
              file=sys.stderr)
        return SKIP
    if args.find_chromium:
        print(chromium)
        return 0
    try:
        with open(args.report, "rb") as f:
            page = f.read()
    except OSError as e:
        print("%s: FAIL: cannot read it: %s" % (name, e), file=sys.stderr)
        return 1

    problems = []
    with tempfile.TemporaryDirectory(prefix="check_report-") as work:
        # The probed copy sits alone in a temporary folder, so a relative link to another file
        # fails to load, as it would for anyone the report is sent to.
        probed = os.path.join(work, "report.html")
        with open(probed, "wb") as f:
            f.write(with_probe(page))
        url = pathlib.Path(probed).as_uri()
        try:
            rc, dom, log = run_chromium(chromium, os.path.join(work, "profile-dom"), ["--dump-dom", url])
            if rc != 0 or "<html" not in dom:
                problems.append("chromium --dump-dom failed (exit code %d, %d bytes of DOM); its log:\n%s"
                                % (rc, len(dom), log))
            else:
                parsed = check_dom(dom, problems)
                check_log(log, problems)
            shot = os.path.join(work, "screenshot.png")
            rc, _, shot_log = run_chromium(chromium, os.path.join(work, "profile-shot"), [
                "--screenshot=" + shot, "--window-size=%d,%d" % WINDOW, "--hide-scrollbars", url])
            if rc != 0:
                problems.append("chromium --screenshot failed (exit code %d); its log:\n%s" % (rc, shot_log))
            else:
                fraction = check_screenshot(shot, problems)
                if args.screenshot and os.path.isfile(shot):
                    shutil.copyfile(shot, args.screenshot)
        except (RuntimeError, OSError) as e:
            problems.append(str(e))

    if problems:
        print("%s: FAIL:" % name, file=sys.stderr)
        for p in problems:  # name the report, not its probed copy
            print("  - " + p.replace(url, pathlib.Path(os.path.abspath(args.report)).as_uri()), file=sys.stderr)
        return 1
    print("%s: OK: %d activation chart(s), %d table(s), %d inline PNG image(s), screenshot %dx%d "
          "(%.2f%% non-blank)" % (name, parsed.charts, parsed.tables, len(parsed.png_images),
                                   WINDOW[0], WINDOW[1], 100 * fraction))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
