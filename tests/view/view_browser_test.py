#!/usr/bin/python3
"""The run view (`harmex view`) in a real browser: headless Chromium over the DevTools
protocol (--remote-debugging-pipe), python3's standard library only.

On real small runs of tests/data/tiny_room.yaml (harmonic and nearest-frontier, 20 scans):
  - the page loads with no console error and no uncaught exception, and says it has drawn
    (window.harmexView.ready);
  - the canvas is not blank: a good fraction of its pixels differ from the background;
  - the metrics panel shows the run's planner, world and path length from metrics.json;
  - opening at #scan=2 and at the last scan gives different images;
  - the overlay of the two runs shows both paths' colours (warm and cool), the harmonic run
    alone only the warm ones;
  - the same run folder gives a byte-identical page.
Then measures (prints, does not check) the page size and load time of `make explore`'s run
(paper_room, the default planner).

Usage: view_browser_test.py HARMEX SOURCE_DIR [--keep DIR]
       view_browser_test.py --screenshot PAGE[#FRAGMENT] OUT.png [--size WxH]
Exit 0 if every check passed, 1 otherwise (each failure printed), 2 for bad usage.
"""

import base64
import fcntl
import json
import os
import select
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

BACKGROUND = (0x15, 0x18, 0x1D)  # the page's clear colour (src/io/view/viewer.js)
WIDTH, HEIGHT = 1200, 800


# ---- PNG (what Page.captureScreenshot returns): 8-bit RGB or RGBA, not interlaced -------------
def decode_png(data):
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        raise ValueError("not a PNG")
    at, idat, width = 8, b"", None
    while at < len(data):
        (n,) = struct.unpack(">I", data[at:at + 4])
        kind, body = data[at + 4:at + 8], data[at + 8:at + 8 + n]
        at += 12 + n
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or colour not in (2, 6) or interlace:
                raise ValueError("PNG: only 8-bit RGB(A), not interlaced")
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[i] = (line[i] + pred) & 255
        rows.append(bytes(line))
        prev = line
    pixels = []
    for line in rows:
        for x in range(width):
            pixels.append(tuple(line[x * channels:x * channels + 3]))
    return width, height, pixels


def is_warm(p):  # the first run's path: yellow to red-orange
    r, g, b = p
    return r >= 180 and b <= 110 and r - b >= 110


def is_cool(p):  # the second run's path: cyan to blue
    r, g, b = p
    return b >= 180 and r <= 130 and b - r >= 100


def differs_from_background(p):
    return max(abs(p[i] - BACKGROUND[i]) for i in range(3)) > 12


# ---- Chromium over the DevTools protocol ---------------------------------------------------
def find_chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def high_fd(fd):
    """A duplicate of fd numbered 10 or above (so that placing fds 3 and 4 cannot clash)."""
    dup = fcntl.fcntl(fd, fcntl.F_DUPFD_CLOEXEC, 10)
    os.close(fd)
    return dup


class Browser:
    """Headless Chromium with one page, driven through --remote-debugging-pipe: commands
    go in on the browser's fd 3, replies and events come out of its fd 4, NUL-separated."""

    def __init__(self, chromium, profile, width=WIDTH, height=HEIGHT):
        cmd_r, cmd_w = (high_fd(f) for f in os.pipe())
        out_r, out_w = (high_fd(f) for f in os.pipe())

        def place_fds():
            os.dup2(cmd_r, 3)
            os.dup2(out_w, 4)

        args = [chromium, "--headless=new", "--remote-debugging-pipe",
                "--user-data-dir=" + profile, "--no-first-run", "--no-default-browser-check",
                "--disable-extensions", "--mute-audio", "--hide-scrollbars",
                # WebGL without a GPU: SwiftShader, software rendering.
                "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
                "--window-size=%d,%d" % (width, height), "about:blank"]
        if os.geteuid() == 0:
            args.insert(2, "--no-sandbox")  # Chromium's sandbox refuses to run as root
        os.makedirs(profile, exist_ok=True)
        self.log = open(os.path.join(profile, "chromium.log"), "wb")
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=self.log,
                                     stderr=subprocess.STDOUT, close_fds=False,
                                     preexec_fn=place_fds)
        os.close(cmd_r)
        os.close(out_w)
        self.cmd, self.out = cmd_w, out_r
        self.buffer, self.next_id, self.events = b"", 0, []
        self.session = None
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget",
                                 {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(domain + ".enable")
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})

    def _read(self, deadline):
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("Chromium did not answer in time")
            ready, _, _ = select.select([self.out], [], [], left)
            if ready:
                chunk = os.read(self.out, 1 << 20)
                if not chunk:
                    raise RuntimeError("Chromium closed the DevTools pipe (see its log)")
                self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, params=None, timeout=60):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if self.session:
            message["sessionId"] = self.session
        os.write(self.cmd, json.dumps(message).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            reply = self._read(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError("%s: %s" % (method, reply["error"]))
                return reply.get("result", {})
            self.events.append(reply)

    def evaluate(self, expression, timeout=60):
        result = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True,
                                                "awaitPromise": True}, timeout)
        if "exceptionDetails" in result:
            raise RuntimeError("evaluate %s: %s" % (expression, result["exceptionDetails"]))
        return result["result"].get("value")

    def open(self, url, timeout=120):
        """Loads url afresh (by way of about:blank, so a new fragment is a new load) and waits
        for the view to say it has drawn and two frames to pass. Returns the seconds from
        navigation to drawn, and the console errors of the load."""
        self.call("Page.navigate", {"url": "about:blank"})
        self.events = []
        start = time.monotonic()
        self.call("Page.navigate", {"url": url})
        deadline = start + timeout
        while not self.evaluate("!!(window.harmexView && window.harmexView.ready)"):
            if time.monotonic() > deadline:
                raise TimeoutError("%s: the view did not draw in %d s" % (url, timeout))
            if self.errors():
                break
            time.sleep(0.05)
        seconds = time.monotonic() - start
        self.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
        return seconds, self.errors()

    def errors(self):
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.exceptionThrown":
                d = p["exceptionDetails"]
                out.append("exception: %s %s" % (d.get("text"), d.get("exception", {}).get(
                    "description", "")))
            elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert", "warning"):
                out.append("console.%s: %s" % (p["type"], " ".join(
                    str(a.get("value", a.get("description", ""))) for a in p.get("args", []))))
            elif m == "Log.entryAdded" and p["entry"].get("level") == "error":
                out.append("log: %s" % p["entry"].get("text"))
        return out

    def screenshot(self, hide_panels):
        self.evaluate("document.querySelectorAll('.box').forEach(e => e.style.visibility = '%s')"
                      % ("hidden" if hide_panels else "visible"))
        self.evaluate("new Promise(r => requestAnimationFrame(() => requestAnimationFrame(r)))")
        return base64.b64decode(self.call("Page.captureScreenshot", {"format": "png"})["data"])

    def close(self):
        try:
            self.session = None
            self.call("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self.cmd)
        os.close(self.out)
        self.log.close()


# ---- the test ------------------------------------------------------------------------------
class Checks:
    def __init__(self):
        self.failures = []

    def expect(self, ok, what):
        print(("ok    " if ok else "FAIL  ") + what)
        if not ok:
            self.failures.append(what)


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, p.stdout))
    return p.stdout


def url_of(page, fragment=""):
    return "file://" + os.path.abspath(page) + fragment


def main(harmex, source_dir, keep):
    chromium = find_chromium()
    if chromium is None:
        print("FAIL  no Chromium found (chromium, chromium-browser, google-chrome): "
              "scripts/install-deps installs Debian's chromium")
        return 1
    work = keep or tempfile.mkdtemp(prefix="harmex_view_test_")
    os.makedirs(work, exist_ok=True)
    world = os.path.join(source_dir, "tests", "data", "tiny_room.yaml")
    runs = {}
    for planner in ("harmonic", "nearest-frontier"):
        runs[planner] = os.path.join(work, planner)
        run([harmex, "explore", "--world", world, "--planner", planner, "--max-scans", "20",
             "--out", runs[planner], "--quiet"])
    single = os.path.join(runs["harmonic"], "view.html")
    overlay = os.path.join(work, "overlay.html")
    run([harmex, "view", runs["harmonic"]])
    run([harmex, "view", runs["harmonic"], runs["nearest-frontier"], "--out", overlay])
    metrics = json.load(open(os.path.join(runs["harmonic"], "metrics.json")))
    scans = metrics["scans"]

    c = Checks()
    again = os.path.join(work, "again.html")
    run([harmex, "view", runs["harmonic"], "--out", again])
    c.expect(open(single, "rb").read() == open(again, "rb").read(),
             "the same run folder gives a byte-identical page")

    browser = Browser(chromium, os.path.join(work, "profile"))
    try:
        seconds, errors = browser.open(url_of(single))
        c.expect(not errors, "the page loads with no console error %s" % errors)
        c.expect(browser.evaluate("window.harmexView.scan") == scans,
                 "with no fragment the page opens at the last scan (%d)" % scans)
        panel = browser.evaluate("document.getElementById('info').textContent")
        wanted = ["harmonic", metrics["world"], "%.1f m" % metrics["path_length_m"],
                  metrics["termination"]]
        c.expect(all(w in panel for w in wanted),
                 "the metrics panel shows %s (it reads: %r)" % (wanted, panel[:200]))
        with open(os.path.join(work, "single_panels.png"), "wb") as f:
            f.write(browser.screenshot(hide_panels=False))

        shots = {}
        for name, fragment in (("last", "#scan=%d" % scans), ("scan2", "#scan=2")):
            _, errors = browser.open(url_of(single, fragment))
            c.expect(not errors, "%s loads with no console error %s" % (fragment, errors))
            png = browser.screenshot(hide_panels=True)
            with open(os.path.join(work, "single_%s.png" % name), "wb") as f:
                f.write(png)
            shots[name] = decode_png(png)
        c.expect(browser.evaluate("window.harmexView.scan") == 2, "#scan=2 opens at scan 2")
        w, h, last = shots["last"]
        c.expect((w, h) == (WIDTH, HEIGHT), "the screenshot is %dx%d (%dx%d)" % (WIDTH, HEIGHT, w, h))
        drawn = sum(differs_from_background(p) for p in last) / len(last)
        c.expect(drawn > 0.05, "the canvas is not blank: %.1f %% of it differs from the "
                 "background (more than 5 %%)" % (100 * drawn))
        changed = sum(a != b for a, b in zip(last, shots["scan2"][2])) / len(last)
        c.expect(changed > 0.01, "#scan=2 and the last scan differ in %.1f %% of the pixels "
                 "(more than 1 %%)" % (100 * changed))
        warm_single = sum(map(is_warm, last))
        cool_single = sum(map(is_cool, last))

        _, errors = browser.open(url_of(overlay))
        c.expect(not errors, "the overlay loads with no console error %s" % errors)
        c.expect(browser.evaluate("window.harmexView.runs.length") == 2, "the overlay has 2 runs")
        png = browser.screenshot(hide_panels=True)
        with open(os.path.join(work, "overlay.png"), "wb") as f:
            f.write(png)
        _, _, both = decode_png(png)
        warm, cool = sum(map(is_warm, both)), sum(map(is_cool, both))
        c.expect(warm > 200 and cool > 200, "the overlay shows both paths: %d warm (harmonic) "
                 "and %d cool (nearest-frontier) pixels, more than 200 each" % (warm, cool))
        c.expect(warm_single > 200 and cool_single < 20,
                 "the harmonic run alone shows its path only: %d warm, %d cool pixels"
                 % (warm_single, cool_single))

        # make explore's run: measured, not checked.
        paper = os.path.join(work, "paper_room")
        run([harmex, "explore", "--out", paper, "--quiet"])
        run([harmex, "view", paper])
        page = os.path.join(paper, "view.html")
        seconds, errors = browser.open(url_of(page))
        c.expect(not errors, "paper_room's page loads with no console error %s" % errors)
        pm = json.load(open(os.path.join(paper, "metrics.json")))
        print("measure  paper_room %s (%d scans, %.1f m): view.html %.2f MB "
              "(scans.bin %.1f kB), drawn %.2f s after navigation (SwiftShader, no GPU)"
              % (pm["planner"], pm["scans"], pm["path_length_m"], os.path.getsize(page) / 1e6,
                 os.path.getsize(os.path.join(paper, "scans.bin")) / 1e3, seconds))
    finally:
        browser.close()
    if keep or c.failures:
        print("files in", work)
    else:
        shutil.rmtree(work, ignore_errors=True)
    if c.failures:
        print("%d check(s) failed" % len(c.failures))
        return 1
    return 0


def screenshot(page, out, size):
    chromium = find_chromium()
    if chromium is None:
        print("no Chromium found")
        return 1
    width, height = (int(v) for v in size.split("x"))
    profile = tempfile.mkdtemp(prefix="harmex_view_shot_")
    browser = Browser(chromium, profile, width, height)
    try:
        path, _, fragment = page.partition("#")
        _, errors = browser.open(url_of(path, "#" + fragment if fragment else ""))
        if errors:
            print("console errors:", errors)
            return 1
        with open(out, "wb") as f:
            f.write(browser.screenshot(hide_panels=False))
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)
    print("wrote", out)
    return 0


if __name__ == "__main__":
    a = sys.argv[1:]
    if len(a) >= 3 and a[0] == "--screenshot":
        size = a[a.index("--size") + 1] if "--size" in a else "%dx%d" % (WIDTH, HEIGHT)
        sys.exit(screenshot(a[1], a[2], size))
    if len(a) not in (2, 4) or (len(a) == 4 and a[2] != "--keep"):
        print(__doc__)
        sys.exit(2)
    sys.exit(main(a[0], a[1], a[3] if len(a) == 4 else None))
