#!/usr/bin/env python3
"""The page `holoplan view` writes, in a real browser: headless Chromium driven by chromedriver over
WebDriver's HTTP protocol on 127.0.0.1 (Python's standard library only).

It runs `holoplan demo` for a plan, a trajectory and an executed log on the bundled factory, writes the
page, loads it from a file:// URL, moves the time slider to a known time and checks screenshot pixels
inside the footprint at the pose the trajectory CSV gives for that time (and that they are not the
footprint's at the start, where the vehicle is elsewhere). It also checks that the page made no request,
that hovering the trajectory shows the sample's speed and motor rates, that a click in the profiles
moves the slider, that Play advances the time and Pause stops it, and that the page logged no console
error; and prints the page's size and load time. Everything it writes is in a
fresh temporary folder, removed at the end; chromedriver and Chromium are killed however it ends.

Usage: view_browser_test.py --holoplan BIN --source SOURCE_DIR [--chromium BIN] [--chromedriver BIN] [--keep]
Exit: 0 pass, 1 fail.
"""
import argparse
import base64
import csv
import json
import math
import os
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request
import zlib

TIME_BUDGET_S = 150       # the whole test; the alarm ends it even when Chromium hangs
READY_TIMEOUT_S = 30      # for the page to report holoplanView.ready
WINDOW = (1400, 900)      # CSS pixels
CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--disable-dev-shm-usage", "--hide-scrollbars", "--force-device-scale-factor=1",
                  "--window-size=%d,%d" % WINDOW]


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)


def run(cmd, cwd):
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        raise Failure("%s exited %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()))
    return p.stdout


# ---- PNG screenshots (8-bit RGB/RGBA, not interlaced: what Chromium sends) --------------------------
def decode_png(data):
    check(data[:8] == b"\x89PNG\r\n\x1a\n", "the screenshot is not a PNG")
    pos, idat, header = 8, b"", None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            break
    width, height, depth, color, _, _, interlace = header
    check(depth == 8 and color in (2, 6) and interlace == 0, "unexpected screenshot PNG format %r" % (header,))
    bpp = 3 if color == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev, i = [], bytearray(stride), 0
    for _ in range(height):
        kind = raw[i]
        line = bytearray(raw[i + 1:i + 1 + stride])
        i += 1 + stride
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                pred = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
                line[x] = (line[x] + pred) & 255
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def pixel(image, u, v):
    width, height, bpp, rows = image
    check(0 <= u < width and 0 <= v < height, "pixel (%d, %d) is off the %dx%d screenshot" % (u, v, width, height))
    return tuple(rows[v][u * bpp:u * bpp + 3])


# ---- WebDriver ----------------------------------------------------------------------------------
class WebDriver:
    def __init__(self, port):
        self.base = "http://127.0.0.1:%d" % port
        self.session = None

    def call(self, method, path, body=None, timeout=60):
        data = None if body is None else json.dumps(body).encode()
        req = urllib.request.Request(self.base + path, data=data, method=method,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=timeout) as r:
                return json.loads(r.read().decode())["value"]
        except urllib.error.HTTPError as e:
            raise Failure("WebDriver %s %s: %s" % (method, path, e.read().decode()[:500]))

    def start(self, chromium, profile):
        caps = {"browserName": "chrome",
                "goog:chromeOptions": {"binary": chromium, "args": CHROMIUM_FLAGS + ["--user-data-dir=" + profile]},
                "goog:loggingPrefs": {"browser": "ALL"}}
        self.session = self.call("POST", "/session", {"capabilities": {"alwaysMatch": caps}})["sessionId"]

    def s(self, path):
        return "/session/%s%s" % (self.session, path)

    def script(self, source, *args):
        return self.call("POST", self.s("/execute/sync"), {"script": source, "args": list(args)})

    def screenshot(self):
        return decode_png(base64.b64decode(self.call("GET", self.s("/screenshot"))))

    def pointer(self, *steps):
        """Real pointer input: ("move", u, v) in viewport CSS pixels, ("down",), ("up",)."""
        actions = []
        for step in steps:
            if step[0] == "move":
                actions.append({"type": "pointerMove", "duration": 0, "origin": "viewport",
                                "x": int(step[1]), "y": int(step[2])})
            else:
                actions.append({"type": "pointer" + step[0].capitalize(), "button": 0})
        self.call("POST", self.s("/actions"), {"actions": [
            {"type": "pointer", "id": "mouse", "parameters": {"pointerType": "mouse"}, "actions": actions}]})
        self.call("DELETE", self.s("/actions"))

    def browser_log(self):
        return self.call("POST", self.s("/se/log"), {"type": "browser"})

    def quit(self):
        if self.session:
            try:
                self.call("DELETE", self.s(""), timeout=10)
            except Exception:
                pass
            self.session = None


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_driver(port, proc):
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        check(proc.poll() is None, "chromedriver exited with %s" % proc.returncode)
        try:
            with urllib.request.urlopen("http://127.0.0.1:%d/status" % port, timeout=2) as r:
                if json.loads(r.read().decode())["value"].get("ready"):
                    return
        except (urllib.error.URLError, ConnectionError, OSError):
            pass
        time.sleep(0.1)
    raise Failure("chromedriver did not get ready on port %d" % port)


# ---- the trajectory the page shows ------------------------------------------------------------
def read_trajectory(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items() if k in ("t", "x", "y", "theta")} for row in csv.DictReader(f)]


def pose_at(samples, t):
    """Linear interpolation between the samples around t (the trajectory is densely sampled)."""
    for a, b in zip(samples, samples[1:]):
        if a["t"] <= t <= b["t"]:
            f = 0.0 if b["t"] == a["t"] else (t - a["t"]) / (b["t"] - a["t"])
            return {k: a[k] + (b[k] - a[k]) * f for k in ("x", "y", "theta")}
    return dict(samples[-1])


def footprint_like(rgb, expected):
    """The footprint's fill blended over the map: purple hue, near the blend over a free (white) cell
    or an occupied or unknown one."""
    r, g, b = rgb
    return r - g > 12 and b - g > 30 and min(abs(r - expected[0]), abs(b - expected[2])) < 110


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--holoplan", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    ap.add_argument("--chromedriver", default=shutil.which("chromedriver") or "/usr/bin/chromedriver")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    a = ap.parse_args()

    def on_alarm(signum, frame):
        raise Failure("the browser test took longer than %d s" % TIME_BUDGET_S)
    signal.signal(signal.SIGALRM, on_alarm)
    signal.alarm(TIME_BUDGET_S)

    work = tempfile.mkdtemp(prefix="holoplan_view_browser_")
    driver_proc, driver = None, None
    try:
        demo = os.path.join(work, "demo")
        run([a.holoplan, "demo", "--out", demo], a.source)
        page = os.path.join(work, "page.html")
        made = json.loads(run([a.holoplan, "view", "--map", "data/factory/factory.yaml",
                               "--stations", "data/factory/stations.yaml", "--vehicle", "vehicles/factory-agv.yaml",
                               "--path", os.path.join(demo, "path.csv"),
                               "--trajectory", os.path.join(demo, "trajectory.csv"),
                               "--executed", os.path.join(demo, "executed.csv"),
                               "--out", page, "--json"], a.source))
        check(made["bytes"] == os.path.getsize(page), "view --json reports %d bytes, the page has %d"
              % (made["bytes"], os.path.getsize(page)))

        # A free port can be taken between free_port() and chromedriver's bind: then try another.
        for attempt in range(3):
            port = free_port()
            driver_proc = subprocess.Popen([a.chromedriver, "--port=%d" % port], stdout=subprocess.DEVNULL,
                                           stderr=subprocess.DEVNULL, start_new_session=True)
            try:
                wait_for_driver(port, driver_proc)
                break
            except Failure:
                if attempt == 2 or driver_proc.poll() is None:
                    raise
        driver = WebDriver(port)
        driver.start(a.chromium, os.path.join(work, "profile"))
        started = time.monotonic()
        driver.call("POST", driver.s("/url"), {"url": "file://" + page})
        while not driver.script("return !!(window.holoplanView && window.holoplanView.ready);"):
            check(time.monotonic() - started < READY_TIMEOUT_S, "the page did not get ready in %d s" % READY_TIMEOUT_S)
            time.sleep(0.05)
        timing = driver.script(
            "const n = performance.getEntriesByType('navigation')[0];"
            "return {dcl: n.domContentLoadedEventEnd, load: n.loadEventEnd, ready: holoplanView.loadMs,"
            " resources: performance.getEntriesByType('resource').map(r => r.name)};")
        check(timing["resources"] == [], "the page requested %s" % timing["resources"])

        samples = read_trajectory(os.path.join(demo, "trajectory.csv"))
        t_first, t_last = samples[0]["t"], samples[-1]["t"]
        with open(os.path.join(a.source, "vehicles/factory-agv.yaml")) as f:
            footprint = next(line for line in f if line.strip().startswith("footprint:"))
        length, width = (float(x) for x in footprint.split("[")[1].split("]")[0].split(","))
        start = pose_at(samples, t_first)
        # A time well inside the run, where the vehicle is clear of where it started.
        t_check = None
        for share in (0.4, 0.5, 0.3, 0.6, 0.7):
            t = t_first + share * (t_last - t_first)
            p = pose_at(samples, t)
            if math.hypot(p["x"] - start["x"], p["y"] - start["y"]) > 2 * math.hypot(length, width):
                t_check = t
                break
        check(t_check is not None, "the demo's trajectory never leaves its start")
        t_page = driver.script("const s = document.getElementById('slider'); s.value = String(arguments[0]);"
                               "s.dispatchEvent(new Event('input', {bubbles: true})); return holoplanView.time();",
                               t_check)
        check(abs(t_page - t_check) < 1e-6, "the slider is at %r s, not %r s" % (t_page, t_check))
        pose = pose_at(samples, t_check)
        page_pose = driver.script("return holoplanView.poseAt(arguments[0]);", t_check)
        check(math.hypot(page_pose["x"] - pose["x"], page_pose["y"] - pose["y"]) < 0.02,
              "the page's pose at %.3f s is %r, the CSV's %r" % (t_check, page_pose, pose))

        # Body-frame points inside the footprint, off its heading line and centre.
        c, s = math.cos(pose["theta"]), math.sin(pose["theta"])
        points = []
        for bx, by in ((0.3, 0.3), (-0.3, 0.3), (-0.3, -0.3), (0.3, -0.3)):
            x = pose["x"] + c * bx * length - s * by * width
            y = pose["y"] + s * bx * length + c * by * width
            u, v = driver.script("return holoplanView.worldToClient(arguments[0], arguments[1]);", x, y)
            points.append((int(math.floor(u)), int(math.floor(v))))
        dpr = driver.script("return window.devicePixelRatio;")
        check(dpr == 1, "device pixel ratio %r (the test asks for 1)" % dpr)
        colors = driver.script("return holoplanView.colors;")
        fp = [int(x) for x in colors["footprint"][4:-1].split(",")]
        alpha = colors["footprintAlpha"]
        over_white = [round(alpha * ch + (1 - alpha) * 255) for ch in fp]

        shot = driver.screenshot()
        inner = driver.script("return [window.innerWidth, window.innerHeight];")
        check([shot[0], shot[1]] == inner, "screenshot is %dx%d, the viewport %dx%d" % (shot[0], shot[1], *inner))
        at_check = [pixel(shot, u, v) for u, v in points]
        hits = sum(footprint_like(p, over_white) for p in at_check)
        check(hits >= 3, "at %.3f s only %d of 4 pixels inside the footprint look like it: %s at %s"
              % (t_check, hits, at_check, points))

        driver.script("holoplanView.setTime(arguments[0]);", t_first)
        at_start = [pixel(driver.screenshot(), u, v) for u, v in points]
        misses = sum(not footprint_like(p, over_white) for p in at_start)
        check(misses >= 3, "at the start the vehicle is elsewhere, yet %s at %s look like the footprint"
              % (at_start, points))

        # Hover read-outs: over the planned trajectory, the sample's speed and motor rates.
        u, v = driver.script("return holoplanView.worldToClient(arguments[0], arguments[1]);", pose["x"], pose["y"])
        driver.pointer(("move", u, v))
        tip = driver.script("const e = document.getElementById('tip');"
                            "return e.style.display === 'none' ? '' : e.textContent;")
        check(tip.startswith("planned at t = ") and "speed [m/s]" in tip and "rod" in tip and "sprocket front" in tip,
              "hovering the trajectory at (%d, %d) shows %r" % (u, v, tip))
        # The profiles are linked to the slider: a click in them sets the time.
        box = driver.script("const r = document.getElementById('profiles').getBoundingClientRect();"
                            "return [r.left, r.top, r.width, r.height];")
        driver.pointer(("move", box[0] + 0.75 * box[2], box[1] + 0.5 * box[3]), ("down",), ("up",))
        t_click = driver.script("return holoplanView.time();")
        slider_value = float(driver.script("return document.getElementById('slider').value;"))
        check(t_first + 0.5 * (t_last - t_first) < t_click < t_last and abs(slider_value - t_click) < 1e-9,
              "a click 3/4 across the plots set the time to %r s (slider %r s), run %r..%r s"
              % (t_click, slider_value, t_first, t_last))
        # Play advances the time; Pause stops it.
        driver.script("holoplanView.setTime(arguments[0]); document.getElementById('play').click();", t_first)
        time.sleep(1.0)
        driver.script("document.getElementById('play').click();")
        t_played = driver.script("return holoplanView.time();")
        time.sleep(0.3)
        check(t_first < t_played == driver.script("return holoplanView.time();"),
              "play then pause left the time at %r s (start %r s)" % (t_played, t_first))

        # Console errors: none from the page. The probe shows that the log does reach us.
        driver.script("console.error('holoplan-view-test-probe');")
        log = driver.browser_log()
        check(any("holoplan-view-test-probe" in e.get("message", "") for e in log), "the browser log is not captured")
        errors = [e for e in log if e.get("level") == "SEVERE" and "holoplan-view-test-probe" not in e.get("message", "")]
        check(not errors, "console errors: %s" % errors)
        print("page %s: %d bytes (map PNG %d bytes, %d + %d samples); headless Chromium: DOMContentLoaded %.0f ms, "
              "load %.0f ms, first frame drawn %.0f ms after navigation start; footprint pixels %s at t = %.2f s"
              % (os.path.basename(page), made["bytes"], made["map_png_bytes"], made["trajectory_samples"],
                 made["executed_samples"], timing["dcl"], timing["load"], timing["ready"], at_check, t_check))
        return 0
    except Failure as e:
        print("FAIL: %s" % e, file=sys.stderr)
        return 1
    finally:
        signal.alarm(0)
        if driver:
            driver.quit()
        if driver_proc:
            try:
                os.killpg(driver_proc.pid, signal.SIGTERM)  # chromedriver and the Chromium it started
                driver_proc.wait(timeout=10)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                pass
            try:
                os.killpg(driver_proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        if a.keep:
            print("kept %s" % work)
        else:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
