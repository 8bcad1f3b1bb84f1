#!/usr/bin/python3
"""The browser test of `omnidwa view` (tests/apps/viewer.cmake): headless Chromium opens the
page of a flight at two cycles (#cycle=N), takes screenshots and dumps the DOM, then:
  - each screenshot is not blank (many distinct colours, spread-out values);
  - the flown trajectory's colour (standard mode, #1f77b4) and the chosen rollout's (#00bcd4)
    are on it;
  - the two differ where the vehicle moved: around the vehicle's pixel of each (the page
    reports it), and the vehicle moved on the page;
  - the page's state (the #omnidwa-state JSON element) reports the cycle asked for and its
    t, costs, weighted costs, J and counts equal to the log's (exactly).
Exit 0 on success, 77 (ctest SKIP_RETURN_CODE) when Chromium is not installed, 1 on failure.

  check_viewer_page.py PAGE LOG_JSONL OUT_DIR [--chromium PATH]
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

SKIP = 77
TRAJECTORY = (0x1F, 0x77, 0xB4)  # viewer/view.js COL.standard
CHOSEN = (0x00, 0xBC, 0xD4)      # COL.chosen
WINDOW = (1200, 800)


def fail(msg):
    print(f"check_viewer_page: FAIL: {msg}")
    sys.exit(1)


def chromium_args(chromium, profile, url, extra, window=WINDOW):
    return [chromium, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader", "--disable-gpu-sandbox",
            f"--window-size={window[0]},{window[1]}", "--hide-scrollbars", "--virtual-time-budget=5000",
            f"--user-data-dir={profile}", *extra, url]


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=180)
    if r.returncode != 0:
        fail(f"{' '.join(cmd[:2])} ... exited with {r.returncode}: {r.stderr.decode(errors='replace')[-2000:]}")
    return r.stdout.decode(errors="replace")


def page_state(dom):
    m = re.search(r'<script type="application/json" id="omnidwa-state">(.*?)</script>', dom, re.S)
    if not m:
        fail("the dumped DOM has no #omnidwa-state element")
    return json.loads(m.group(1))


def colour_mask(img, rgb, tol=6):
    import numpy as np
    target = np.array(rgb, dtype=float)
    return (np.abs(img[:, :, :3] * 255.0 - target) <= tol).all(axis=2)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("page")
    ap.add_argument("log")
    ap.add_argument("out")
    ap.add_argument("--chromium", default="")
    a = ap.parse_args()
    chromium = a.chromium if a.chromium and os.path.exists(a.chromium) else (shutil.which("chromium") or "")
    if not chromium:
        print("check_viewer_page: SKIPPED: Chromium is not installed (apt-get install chromium; "
              "scripts/install-deps.sh installs it)")
        sys.exit(SKIP)
    import numpy as np
    import matplotlib.image as mpimg

    cycles = [r for r in (json.loads(l) for l in open(a.log) if l.strip()) if "transition" not in r]
    planned = [i for i, c in enumerate(cycles) if c.get("status") == "ok" and c.get("rollouts")]
    if len(planned) < 20:
        fail(f"{a.log}: only {len(planned)} planned cycles with rollouts (fly with log.rollouts > 0)")
    first = planned[5]
    p0 = cycles[first]["pose"]["p"]
    far = [i for i in planned if sum((x - y) ** 2 for x, y in zip(cycles[i]["pose"]["p"], p0)) > 3.0 ** 2]
    if not far:
        fail("the vehicle never got 3 m from its position at the first checked cycle")
    second = far[0]

    os.makedirs(a.out, exist_ok=True)
    url_base = "file://" + os.path.abspath(a.page)
    shots, states = [], []
    for n in (first, second):
        with tempfile.TemporaryDirectory() as profile:
            png = os.path.join(a.out, f"cycle_{n}.png")
            if os.path.exists(png):
                os.remove(png)
            run(chromium_args(chromium, profile, f"{url_base}#cycle={n}", [f"--screenshot={png}"]))
            if not os.path.exists(png):
                fail(f"Chromium wrote no screenshot {png}")
        # --dump-dom lays the page out in a viewport shorter than --window-size (the screenshot's
        # is the window size): grow the window until the viewport is the screenshot's, so the
        # vehicle's pixel the page reports is the one in the screenshot.
        window = WINDOW
        for _ in range(3):
            with tempfile.TemporaryDirectory() as profile:
                dom = run(chromium_args(chromium, profile, f"{url_base}#cycle={n}", ["--dump-dom"], window))
            st = page_state(dom)
            vw, vh = st.get("viewport", WINDOW)
            if (vw, vh) == WINDOW:
                break
            window = (window[0] + WINDOW[0] - vw, window[1] + WINDOW[1] - vh)
        if tuple(st.get("viewport", ())) != WINDOW:
            fail(f"cycle {n}: the page's viewport is {st.get('viewport')}, the screenshot's {WINDOW}")
        shots.append(mpimg.imread(png))
        states.append(st)
        print(f"cycle {n}: t {st.get('t')} s, load {st.get('load_ms', 0):.0f} ms, vehicle at px {st.get('vehicle_px')}")

    for n, st, img in zip((first, second), states, shots):
        c = cycles[n]
        if not st.get("webgl"):
            fail(f"cycle {n}: the page had no WebGL")
        for key, want in (("cycle", n), ("cycles", len(cycles)), ("t", c["t"]), ("mode", c["mode"]),
                          ("state", c["state"]), ("status", c["status"]), ("total_cost", c["total_cost"]),
                          ("costs", c["costs"]), ("weighted", c["weighted"]), ("counts", c["counts"]),
                          ("rollouts_shown", len(c["rollouts"]))):
            if st.get(key) != want:
                fail(f"cycle {n}: the page reports {key} = {st.get(key)!r}, the log has {want!r}")
        h, w = img.shape[0], img.shape[1]
        if (w, h) != WINDOW:
            fail(f"cycle {n}: screenshot is {w}x{h}, expected {WINDOW[0]}x{WINDOW[1]}")
        rgb = (img[:, :, :3] * 255).astype(np.uint8)
        colours = len(np.unique(rgb.reshape(-1, 3)[:: 7], axis=0))
        if colours < 50 or rgb.std() < 10:
            fail(f"cycle {n}: the screenshot looks blank ({colours} colours, std {rgb.std():.1f})")
        traj = int(colour_mask(img, TRAJECTORY).sum())
        chosen = int(colour_mask(img, CHOSEN).sum())
        print(f"cycle {n}: {colours} colours, {traj} trajectory-coloured and {chosen} chosen-rollout-coloured pixels")
        if traj < 300:
            fail(f"cycle {n}: only {traj} pixels of the trajectory's colour #1f77b4")
        if chosen < 15:
            fail(f"cycle {n}: only {chosen} pixels of the chosen rollout's colour #00bcd4")

    (x1, y1), (x2, y2) = states[0]["vehicle_px"], states[1]["vehicle_px"]
    if (x1 - x2) ** 2 + (y1 - y2) ** 2 < 40 ** 2:
        fail(f"the vehicle moved only from px {x1, y1} to {x2, y2} on the page")
    diff = (np.abs(shots[0][:, :, :3] - shots[1][:, :, :3]).max(axis=2) > 0.05)

    def changed_near(x, y, r=18):
        box = diff[max(0, y - r): y + r, max(0, x - r): x + r]
        return box.mean() if box.size else 0.0

    for (x, y), which in (((x1, y1), "where it was"), ((x2, y2), "where it went")):
        f = changed_near(x, y)
        print(f"changed pixels {which} (px {x}, {y}): {100 * f:.0f} %")
        if f < 0.05:
            fail(f"the two screenshots hardly differ {which} (px {x}, {y}): {100 * f:.1f} % of the pixels")
    print("check_viewer_page: OK")


if __name__ == "__main__":
    main()
