#!/usr/bin/env python3
"""Drive the book's explorer in headless Chromium from file:// and compare it with the command line.

For each operating point below, the page's inputs are set as a reader sets them (the number boxes,
the configuration radio), the redraw is awaited and timed, and every element that shows a number
(`data-key`, with its full value in `data-value`) is read. The commands the page prints are run
natively with `--json`, and each shown number is compared with the command line's:

- relative difference |page - native| / max(|page|, |native|) at most --tolerance (1e-12), every
  verdict and method equal, every frequency and branch of the chart equal;
- every shown number has a reference (a `data-key` this script does not know is a failure), and its
  text is its value rounded (the text differs from the value by at most half its last digit);
- a bad input is refused by the page and by the command line alike (exit code 2).

It records the time from the input change to the end of the redraw, laid out (the median of three
repetitions of each change, so that another process on the shared cores does not decide it; the
slowest is reported too), and fails above --max-redraw-ms (50). It also reports the time to the
next animation frame, the one that puts the redraw on the screen. The two lift curves are drawn
just after the point (the page asks the module for them once the point is on the screen): the time
from the input to the curves drawn is recorded too, and fails above --max-curves-ms (200); the
curves must be those of the redraw shown.
With --screenshots DIR it saves the explorer at 1280 and 800 px wide.

Chromium is driven over the DevTools protocol on a pipe (--remote-debugging-pipe), so nothing but
python3 and chromium is needed, and no port is opened.

Usage: explorer-check.py --html book/book --bin target/release/piezowing [--screenshots DIR]
Exits 1 if any check fails.
"""

import argparse
import base64
import json
import os
import re
import select
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

CHROMIUM_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-default-apps",
    "--disable-extensions", "--mute-audio", "--hide-scrollbars", "--remote-debugging-pipe",
]

# The operating points: the values typed into the boxes, in the units the page shows (V, Hz, mm,
# um, 1, deg, m/s); a box not named keeps its configuration's value.
POINTS = [
    {"what": "the paper's 90 V at 41 Hz, `paper`", "configuration": "paper", "voltage_v": "90", "drive_hz": "41"},
    {"what": "the paper's 120 V at 41 Hz, `paper`", "configuration": "paper", "voltage_v": "120", "drive_hz": "41"},
    {"what": "the paper's 90 V at 41 Hz, `consistent`", "configuration": "consistent", "voltage_v": "90", "drive_hz": "41"},
    {"what": "the paper's 120 V at 41 Hz, `consistent`", "configuration": "consistent", "voltage_v": "120", "drive_hz": "41"},
    # The drive of these two is found on the page first (find_drives): the middle of the
    # frequencies where `paper` at 120 V has three branches, and the natural frequency of
    # `consistent`, each to 0.1 Hz.
    {"what": "the jump region: `paper` at 120 V", "configuration": "paper", "voltage_v": "120", "drive_hz": None,
     "expect_stable_states": 2, "find": "jump"},
    {"what": "the `consistent` resonance at 90 V", "configuration": "consistent", "voltage_v": "90", "drive_hz": None,
     "find": "resonance"},
    {"what": "a 12 mm piezo, `paper` at 90 V (damping kept)", "configuration": "paper", "voltage_v": "90", "piezo_length_m": "12"},
    {"what": "a 150 um substrate, `consistent` at 120 V", "configuration": "consistent", "voltage_v": "120",
     "substrate_thickness_m": "150"},
    {"what": "`paper` at 60 V, 45 Hz, zeta 0.02, theta_a 5 deg, 4 m/s", "configuration": "paper", "voltage_v": "60",
     "drive_hz": "45", "damping_ratio": "0.02", "theta_a_deg": "5", "flight_speed_m_s": "4"},
    {"what": "`consistent` at 90 V, 60 Hz, zeta 0.05, theta_a 8.5 deg, 8 m/s", "configuration": "consistent",
     "voltage_v": "90", "drive_hz": "60", "damping_ratio": "0.05", "theta_a_deg": "8.5", "flight_speed_m_s": "8"},
    {"what": "`paper` at 120 V, 55 Hz, 15 mm piezo, 250 um substrate", "configuration": "paper", "voltage_v": "120",
     "drive_hz": "55", "piezo_length_m": "15", "substrate_thickness_m": "250"},
    {"what": "`consistent` at 150 V, 70 Hz, theta_a -3 deg, 2.5 m/s", "configuration": "consistent", "voltage_v": "150",
     "drive_hz": "70", "theta_a_deg": "-3", "flight_speed_m_s": "2.5"},
    # Bad inputs: refused by both, with the same kind of error.
    {"what": "bad input: a piezo longer than the wing", "configuration": "paper", "voltage_v": "90", "piezo_length_m": "50",
     "expect_error": True},
    {"what": "bad input: a negative voltage", "configuration": "consistent", "voltage_v": "-5", "expect_error": True},
]

# The page side of the check (evaluated in the explorer's page).
PAGE_JS = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "explorer-check-page.js"),
               encoding="utf-8").read()


class Chromium:
    """Headless Chromium driven over the DevTools protocol on a pipe (fd 3 in, fd 4 out)."""

    def __init__(self, binary):
        self.profile = tempfile.mkdtemp(prefix="explorer-check-chromium-")
        to_chrome_r, self.to_chrome = os.pipe()
        self.from_chrome, from_chrome_w = os.pipe()
        # The shell puts our pipe ends on fds 3 and 4, where --remote-debugging-pipe expects them.
        launcher = f'exec "$0" "$@" 3<&{to_chrome_r} 4>&{from_chrome_w}'
        self.proc = subprocess.Popen(
            ["sh", "-c", launcher, binary, *CHROMIUM_FLAGS, f"--user-data-dir={self.profile}", "about:blank"],
            pass_fds=(to_chrome_r, from_chrome_w), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self.buffer = b""
        self.next_id = 0
        self.events = []

    def send(self, method, params=None, session=None, timeout=60):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        os.write(self.to_chrome, json.dumps(message).encode() + b"\0")
        while True:
            reply = self.receive(timeout)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})
            self.events.append(reply)

    def receive(self, timeout):
        deadline = time.monotonic() + timeout
        while b"\0" not in self.buffer:
            left = deadline - time.monotonic()
            if left <= 0 or not select.select([self.from_chrome], [], [], left)[0]:
                raise TimeoutError("no answer from chromium")
            chunk = os.read(self.from_chrome, 1 << 20)
            if not chunk:
                raise RuntimeError("chromium closed the pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def wait_event(self, method, session, timeout=60):
        deadline = time.monotonic() + timeout
        while True:
            for i, e in enumerate(self.events):
                if e.get("method") == method and e.get("sessionId") == session:
                    return self.events.pop(i)
            self.events.append(self.receive(max(0.1, deadline - time.monotonic())))

    def close(self):
        try:
            self.send("Browser.close", timeout=10)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self.to_chrome)
        os.close(self.from_chrome)
        shutil.rmtree(self.profile, ignore_errors=True)


class Page:
    def __init__(self, browser, width, height):
        self.browser = browser
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        self.send("Page.enable")
        self.send("Runtime.enable")
        self.resize(width, height)

    def send(self, method, params=None, timeout=60):
        return self.browser.send(method, params, session=self.session, timeout=timeout)

    def resize(self, width, height):
        self.send("Emulation.setDeviceMetricsOverride",
                  {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": False})

    def open(self, url):
        self.browser.events.clear()
        self.send("Page.navigate", {"url": url})
        self.browser.wait_event("Page.loadEventFired", self.session)

    def evaluate(self, expression, timeout=60):
        result = self.send("Runtime.evaluate", {"expression": expression, "awaitPromise": True,
                                                "returnByValue": True}, timeout=timeout)
        if "exceptionDetails" in result:
            details = result["exceptionDetails"]
            raise RuntimeError(details.get("exception", {}).get("description") or details.get("text"))
        return result["result"].get("value")

    def screenshot(self, path):
        box = self.evaluate("__pwCheck.box()")
        clip = {"x": max(0, box["x"] - 16), "y": max(0, box["y"] - 16),
                "width": box["width"] + 32, "height": box["height"] + 32, "scale": 1}
        data = self.send("Page.captureScreenshot", {"format": "png", "clip": clip, "captureBeyondViewport": True})["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))


# ---------------------------------------------------------------------------------------------
# The reference: what the command line prints for the page's commands.

# The module carries the light core (the parameter files' parser and rules, every model form),
# so that it computes nothing the command line does not; as base64 with its scripts it stays
# under 2 MiB.
MAX_WEIGHT_BYTES = 2 << 20

def run_command(binary, command):
    """Run a command the page printed, with --json; (exit code, JSON or None, stderr)."""
    argv = shlex.split(command)
    if not argv or argv[0] != "piezowing":
        raise ValueError(f"not a piezowing command: {command!r}")
    proc = subprocess.run([binary, *argv[1:], "--json"], capture_output=True, text=True, timeout=300)
    data = json.loads(proc.stdout) if proc.returncode == 0 else None
    return proc.returncode, data, proc.stderr.strip()


def check_by_name(validity, name):
    for c in validity["checks"]:
        if c["name"] == name:
            return c
    raise KeyError(f"no check {name!r} in the command line's result")


def reference(key, structure, aero):
    """The command line's value for a shown key (KeyError if the key has none)."""
    s = structure["results"][0]
    a = aero["results"][0] if aero else None
    parts = key.split(".")
    if parts[0] == "model":
        name = parts[1]
        if name == "damping_kind":
            return structure["model"]["damping"]["kind"]
        if name == "pair_weight_g":
            return a["pair_weight_g"]
        return structure["model"][name]
    if parts[0] == "structure":
        if parts[1:3] == ["validity", "checks"]:
            return check_by_name(s["validity"], parts[3])[parts[4]]
        if parts[1:] == ["validity", "ok"]:
            return s["validity"]["ok"]
        if parts[1] == "integration":
            return s["integration"][parts[2]]
        if parts[1] == "other_stable_amplitudes_m":
            return s["other_stable_amplitudes_m"][int(parts[2])]
        if len(parts) == 2:
            return s[parts[1]]
    if parts[0] == "aero" and a is not None:
        if parts[1:3] == ["aero_checks", "checks"]:
            return check_by_name(a["validity"], parts[3])[parts[4]]
        if parts[1:] == ["validity", "ok"]:
            return a["validity"]["ok"]
        if parts[1].startswith("pair_") and parts[1] != "pair_weight_g":
            return 2.0 * a[parts[1][len("pair_"):]]
        if len(parts) == 2:
            return a[parts[1]]
    raise KeyError(key)


def relative_difference(page, native):
    if page == native:
        return 0.0
    return abs(page - native) / max(abs(page), abs(native))


def shown_number(text):
    """The number in a shown text ('24.00 mm', '1.234e-3 N') and half of its last digit's place."""
    m = re.match(r"\s*([+-]?\d+(?:\.(\d*))?)(?:e([+-]?\d+))?", text.replace("\u2212", "-"))
    if not m:
        return None, None
    decimals = len(m.group(2) or "")
    exponent = int(m.group(3) or 0)
    value = float(m.group(1)) * 10.0 ** exponent
    return value, 0.5 * 10.0 ** (exponent - decimals)


def compare_point(point, seen, binary, tolerance, failures):
    """Compare one point's page with the command line; returns (number of values compared, the
    largest relative difference, the key where it is)."""
    values = seen["values"]
    commands = {k.split(".", 1)[1]: v["value"] for k, v in values.items() if k.startswith("commands.")}
    missing = {"structure", "aero", "frequency_response"} - set(commands)
    if missing:
        failures.append(f"the page shows no command for {sorted(missing)}")
        return 0, 0.0, None
    code_s, structure, err_s = run_command(binary, commands["structure"])
    code_a, aero, err_a = run_command(binary, commands["aero"])
    code_r, response, err_r = run_command(binary, commands["frequency_response"])
    if code_s != 0:
        failures.append(f"`{commands['structure']} --json` failed (exit {code_s}): {err_s[-300:]}")
        return 0, 0.0, None
    if code_r != 0:
        failures.append(f"`{commands['frequency_response']} --json` failed (exit {code_r}): {err_r[-300:]}")
    compared, worst, worst_key = 0, 0.0, None

    def record(d, key):
        nonlocal worst, worst_key
        if d > worst:
            worst, worst_key = d, key

    for key, shown in sorted(values.items()):
        if key.startswith("commands."):
            continue
        try:
            native = reference(key, structure, aero if code_a == 0 else None)
        except (KeyError, IndexError, TypeError) as e:
            failures.append(f"{key} = {shown['value']} is shown but has no reference in the command line's JSON ({e})")
            continue
        compared += 1
        if isinstance(native, bool) or isinstance(native, str):
            if shown["value"] != (str(native).lower() if isinstance(native, bool) else native):
                failures.append(f"{key}: page {shown['value']!r}, command line {native!r}")
            continue
        if native is None or shown["value"] == "null":
            if not (native is None and shown["value"] == "null"):
                failures.append(f"{key}: page {shown['value']!r}, command line {native!r}")
            continue
        page = float(shown["value"])
        d = relative_difference(page, float(native))
        record(d, key)
        if not d <= tolerance:
            failures.append(f"{key}: page {page!r}, command line {native!r}, relative difference {d:.3e} > {tolerance:g}")
        if shown["scale"] is not None and shown["text"] != "n/a":
            number, half = shown_number(shown["text"])
            scaled = page * float(shown["scale"])
            if number is None or abs(number - scaled) > half * (1 + 1e-9) + 1e-300:
                failures.append(f"{key}: the text {shown['text']!r} does not show the value {scaled!r}")
    if code_a != 0 and "aero.lift_n" in values:
        failures.append(f"the page shows lift but `{commands['aero']} --json` failed (exit {code_a}): {err_a[-300:]}")
    if code_r == 0:
        rows = response["results"]
        drawn = seen["response"]
        if drawn is None:
            failures.append("the command line gives a frequency response, the page drew none")
        elif len(rows) != len(drawn["frequencies_hz"]):
            failures.append(f"frequency response: {len(rows)} frequencies natively, {len(drawn['frequencies_hz'])} drawn")
        else:
            for row, f, branches in zip(rows, drawn["frequencies_hz"], drawn["branches"]):
                compared += 1
                record(relative_difference(f, row["frequency_hz"]), f"frequency {row['frequency_hz']} Hz")
                if relative_difference(f, row["frequency_hz"]) > tolerance or len(branches) != len(row["branches"]):
                    failures.append(f"frequency response at {row['frequency_hz']} Hz: {len(row['branches'])} branches natively, "
                                    f"{len(branches)} drawn at {f} Hz")
                    break
                for b, nb in zip(branches, row["branches"]):
                    compared += 1
                    d = relative_difference(b["amplitude_m"], nb["amplitude_m"])
                    record(d, f"branch at {f} Hz")
                    if d > tolerance or b["stable"] != nb["stable"]:
                        failures.append(f"frequency response at {f} Hz: drawn {b}, natively {nb} (relative difference {d:.3e})")
    expected = point.get("expect_stable_states")
    if expected is not None:
        stable = values.get("structure.validity.checks.coexisting_stable_states.value", {}).get("value")
        if stable is None or float(stable) != expected:
            failures.append(f"expected {expected} coexisting stable states (the jump region), the page shows {stable}")
    return compared, worst, worst_key


def bad_input_agrees(point, seen, binary, failures):
    """A bad input: the page shows an error and the command line refuses it with exit code 2."""
    if seen["state"] != "error" or not seen["error"]:
        failures.append(f"the page accepted a bad input (state {seen['state']!r})")
        return
    if seen.get("errorKind") != "input":
        failures.append(f"the page's error is of kind {seen.get('errorKind')!r}, not input (the command line's exit 2)")
    # The command for the same inputs, built as the page builds it (the page shows none).
    inputs = seen["inputs"]
    argv = ["--variant", inputs["configuration"]]
    configuration = point["configuration"]
    for key, option in (("piezo_length_m", "structure.piezo.length"),):
        if key in point["set"]:
            argv += ["--set", f"{option}={inputs[key]}"]
    argv += ["--keep-damping"] if len(argv) > 2 else []
    proc = subprocess.run([binary, *argv, "--json", "structure", "--voltage", str(inputs["voltage_v"])],
                          capture_output=True, text=True, timeout=300)
    if proc.returncode != 2:
        failures.append(f"the command line gave exit code {proc.returncode} for the bad input (expected 2; configuration {configuration})")


def find_drives(page):
    """Set the drive of the points marked `find` from what the page shows: (jump, resonance) Hz."""
    seen = page.evaluate(f"__pwCheck.apply({json.dumps({'configuration': 'paper', 'set': {'voltage_v': '120'}})})")
    r = seen["response"]
    three = [f for f, b in zip(r["frequencies_hz"], r["branches"]) if len(b) == 3]
    if not three:
        raise RuntimeError("the `paper` response at 120 V shows no frequency with three branches")
    jump = round(three[len(three) // 2], 1)
    seen = page.evaluate(f"__pwCheck.apply({json.dumps({'configuration': 'consistent', 'set': {'voltage_v': '90'}})})")
    resonance = round(float(seen["values"]["model.first_natural_frequency_hz"]["value"]), 1)
    for point in POINTS:
        if point.get("find") == "jump":
            point["drive_hz"] = f"{jump}"
            point["what"] += f", {jump} Hz (three branches from {three[0]:.2f} to {three[-1]:.2f} Hz)"
        elif point.get("find") == "resonance":
            point["drive_hz"] = f"{resonance}"
            point["what"] += f", {resonance} Hz"
    return jump, resonance


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--html", required=True, help="the rendered book (book/book)")
    ap.add_argument("--bin", required=True, help="the native piezowing binary")
    ap.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    ap.add_argument("--tolerance", type=float, default=1e-12, help="largest relative difference")
    ap.add_argument("--max-redraw-ms", type=float, default=50.0, help="largest time from input to redraw")
    ap.add_argument("--max-curves-ms", type=float, default=200.0,
                    help="largest time from input to the lift curves drawn (they follow the point)")
    ap.add_argument("--screenshots", help="folder for screenshots at 1280 and 800 px wide")
    args = ap.parse_args()

    page_file = os.path.abspath(os.path.join(args.html, "explore.html"))
    if not os.path.isfile(page_file):
        print(f"explorer-check: FAIL no {page_file} (run `make book` first)")
        return 1
    if not shutil.which(args.chromium):
        print(f"explorer-check: FAIL chromium not found ({args.chromium})")
        return 1
    binary = os.path.abspath(args.bin)
    module = os.path.join(args.html, "explorer", "module.js")
    scripts = [os.path.join(args.html, "explorer", name)
               for name in ("format.js", "charts.js", "explorer.js", "configurations.js")]
    weight = sum(os.path.getsize(p) for p in [module] + scripts)
    n_failed = 0
    if weight >= MAX_WEIGHT_BYTES:
        print(f"explorer-check: FAIL the module and its scripts weigh {weight} bytes (limit {MAX_WEIGHT_BYTES >> 20} MiB)")
        n_failed += 1
    browser = Chromium(args.chromium)
    timings = []
    frames = []
    slowest = []
    curve_times = []
    worst = 0.0
    try:
        page = Page(browser, 1280, 900)
        start = time.monotonic()
        page.open("file://" + page_file)
        page.evaluate(PAGE_JS)
        page.evaluate("__pwCheck.ready()")
        print(f"explorer-check: the explorer loaded from file:// and drew in {time.monotonic() - start:.2f} s "
              f"(module and scripts {weight / 1024:.0f} KiB)")
        find_drives(page)
        for point in POINTS:
            point["set"] = {k: v for k, v in point.items()
                            if k not in ("what", "configuration", "expect_error", "expect_stable_states", "set", "find")}
            failures = []
            seen = page.evaluate(f"__pwCheck.apply({json.dumps(point)})")
            # The same change twice more, for the time: the median of three is the machine's
            # time, not another process's (two cores are shared with whatever else runs).
            again = [page.evaluate(f"__pwCheck.apply({json.dumps(point)})") for _ in range(2)]
            samples = sorted([seen["inputToRedrawMs"]] + [a["inputToRedrawMs"] for a in again])
            seen["inputToRedrawMs"] = samples[1]
            seen["slowestMs"] = samples[-1]
            if seen["inputToCurvesMs"] is not None:
                seen["inputToCurvesMs"] = sorted([seen["inputToCurvesMs"]] + [a["inputToCurvesMs"] for a in again])[1]
            if seen["drawn"] != seen["redraws"] and seen["state"] == "ok":
                failures.append(f"the chart is of redraw {seen['drawn']}, the numbers of redraw {seen['redraws']}")
            if point.get("expect_error"):
                bad_input_agrees(point, seen, binary, failures)
                detail = f"refused: {seen['error'][:110]}"
            else:
                if seen["state"] != "ok":
                    failures.append(f"the page shows an error: {seen['error'] or seen['messages']}")
                    compared, d, where = 0, 0.0, None
                else:
                    compared, d, where = compare_point(point, seen, binary, args.tolerance, failures)
                worst = max(worst, d)
                timings.append(seen["inputToRedrawMs"])
                if seen["inputToRedrawMs"] > args.max_redraw_ms:
                    failures.append(f"input to redraw took {seen['inputToRedrawMs']:.1f} ms (limit {args.max_redraw_ms:g} ms)")
                frames.append(seen["inputToFrameMs"])
                slowest.append(seen["slowestMs"])
                if seen["inputToCurvesMs"] is not None:
                    curve_times.append(seen["inputToCurvesMs"])
                    if seen["inputToCurvesMs"] > args.max_curves_ms:
                        failures.append(f"input to the lift curves took {seen['inputToCurvesMs']:.1f} ms "
                                        f"(limit {args.max_curves_ms:g} ms)")
                detail = (f"{compared} values, max relative difference {d:.1e}{f' ({where})' if where else ''}; input to redraw "
                          f"{seen['inputToRedrawMs']:.1f} ms, median of 3, slowest {seen['slowestMs']:.1f} ms "
                          f"(compute {seen['computeMs']:.1f} ms, compute and draw "
                          f"{seen['redrawMs']:.1f} ms; on screen with the frame after {seen['inputToFrameMs']:.1f} ms); "
                          f"the lift curves drawn {seen['inputToCurvesMs']:.1f} ms after the input "
                          f"(computed and drawn in {seen['curvesMs']:.1f} ms)")
            if failures:
                n_failed += 1
                print(f"explorer-check: FAIL {point['what']}: {detail}")
                for why in failures[:20]:
                    print(f"    - {why}")
                if len(failures) > 20:
                    print(f"    - … and {len(failures) - 20} more")
            else:
                print(f"explorer-check: PASS {point['what']}: {detail}")
        if args.screenshots:
            os.makedirs(args.screenshots, exist_ok=True)
            page.evaluate(f"__pwCheck.apply({json.dumps(dict(POINTS[4]))})")
            for width in (1280, 800):
                page.resize(width, 900)
                page.evaluate("new Promise(r => setTimeout(r, 300))")
                wide = page.evaluate("__pwCheck.overflow()")
                if wide:
                    n_failed += 1
                    print(f"explorer-check: FAIL at {width} px these are wider than the explorer: {', '.join(wide)}")
                path = os.path.join(args.screenshots, f"explorer-{width}.png")
                page.screenshot(path)
                print(f"explorer-check: screenshot {path}")
        # The permalink: the address after a change opens, in a new tab, the same numbers (last:
        # a tab in the background draws no frames, so the first page is not used after it).
        changed = page.evaluate(f"__pwCheck.apply({json.dumps(dict(POINTS[4]))})")
        other = Page(browser, 1280, 900)
        other.open(changed["href"])
        other.evaluate(PAGE_JS)
        other.evaluate("__pwCheck.ready()")
        restored = other.evaluate("__pwCheck.collect()")
        differ = sorted(k for k in set(changed["values"]) | set(restored["values"])
                        if changed["values"].get(k, {}).get("value") != restored["values"].get(k, {}).get("value"))
        if "#explore?" not in changed["href"] or differ:
            n_failed += 1
            print(f"explorer-check: FAIL the permalink {changed['href'][-160:]} restores other numbers: {', '.join(differ[:10])}")
        else:
            print(f"explorer-check: PASS the permalink restores all {len(restored['values'])} shown values")
    except Exception as e:  # a browser or protocol failure is a failed check, with its reason
        n_failed += 1
        print(f"explorer-check: FAIL {type(e).__name__}: {e}")
    finally:
        browser.close()
    if timings:
        timings.sort()
        frames.sort()
        print(f"explorer-check: input to redraw over {len(timings)} points: median {timings[len(timings) // 2]:.1f} ms, "
              f"max {timings[-1]:.1f} ms (to the frame that shows it: median {frames[len(frames) // 2]:.1f} ms, "
              f"max {frames[-1]:.1f} ms; slowest single redraw {max(slowest):.1f} ms); max relative difference to the "
              f"command line {worst:.1e}")
    if curve_times:
        curve_times.sort()
        print(f"explorer-check: input to the lift curves over {len(curve_times)} points: median "
              f"{curve_times[len(curve_times) // 2]:.1f} ms, max {curve_times[-1]:.1f} ms")
    print(f"explorer-check: {'ok' if n_failed == 0 else 'FAIL'}: {len(POINTS) - n_failed if n_failed <= len(POINTS) else 0} "
          f"of {len(POINTS)} point(s) pass")
    return 1 if n_failed else 0


if __name__ == "__main__":
    sys.exit(main())
