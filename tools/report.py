#!/usr/bin/env python3
"""omnidwa report: plots and the paper-vs-ours table of a results folder.

Usage: report.py DIR      (normally through `omnidwa report DIR`; run with Debian's
                           /usr/bin/python3, which sees python3-matplotlib)

Reads whatever DIR holds (recursively):
  */trials.json          `omnidwa trials` summaries (+ scenario.json, trial_NNN/log.jsonl)
  */log.jsonl            `omnidwa run` logs (+ summary.json; scenario.json when present)
  bench.json             `omnidwa bench --json`: a list of {backend, samples, obstacles,
                         threads, median_ms, p99_ms} records plus fit records
                         {"fit": true, samples, a, b, crossing_obstacles}
  *.json (format "omnidwa-sweep")   `omnidwa sweep` / `omnidwa merge` results
Writes DIR/plots/*.png (matplotlib, Agg) and DIR/report.md. Experiments whose inputs are
missing are reported as "not run"; nothing is invented. docs/experiments.md explains the
table and the naming conventions the experiment rows rely on (scenario names e2_*, e4_*,
e5_wall*, e5_detour*, e5_gaps_head<W>*, e6_*, e7_*).
"""

import json
import math
import os
import re
import struct
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

NOT_RUN = "not run"
MODE_COLOURS = {"standard": "tab:blue", "agile": "tab:orange", "evasion": "tab:red", "evade": "tab:red"}
EXTRA_COLOURS = ["tab:purple", "tab:brown", "tab:pink", "tab:olive", "tab:cyan"]
GAP_WALLS_X = (3.0, 7.0)  # `omnidwa make-world gaps` defaults (scenarios/worlds/gaps.stl)


def warn(msg):
    print(f"report.py: warning: {msg}", file=sys.stderr)


def load_json(path):
    try:
        with open(path, "r", encoding="utf-8") as f:
            return json.load(f)
    except (OSError, ValueError) as e:
        warn(f"{path}: {e}")
        return None


def load_log(path):
    recs = []
    try:
        with open(path, "r", encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                line = line.strip()
                if not line:
                    continue
                try:
                    recs.append(json.loads(line))
                except ValueError as e:
                    warn(f"{path}:{n}: {e}")
    except OSError as e:
        warn(f"{path}: {e}")
    return recs


def fmt(v, digits=3, unit=""):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{digits}f}{unit}"


def safe_name(s):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", s).strip("_") or "x"


# ---------------------------------------------------------------------------- discovery


class Results:
    def __init__(self, root):
        self.root = root
        self.trial_sets = []  # dicts: dir, data, scenario (geometry or None), logs [(name, recs)]
        self.runs = []  # dicts: dir, summary, scenario, recs
        self.bench = None
        self.sweeps = []  # (path, data)
        trial_dirs = set()
        for d, subdirs, files in os.walk(root):
            subdirs[:] = sorted(s for s in subdirs if s != "plots")
            if "trials.json" in files:
                data = load_json(os.path.join(d, "trials.json"))
                if isinstance(data, dict) and "per_trial" in data:
                    trial_dirs.add(os.path.abspath(d))
                    self.trial_sets.append({"dir": d, "data": data, "scenario": find_scenario(d, root), "logs": []})
            for f in sorted(files):
                if not f.endswith(".json") or f in ("trials.json", "summary.json", "scenario.json"):
                    continue
                p = os.path.join(d, f)
                if f == "bench.json" and self.bench is None:
                    self.bench = load_json(p)
                    continue
                try:
                    with open(p, "r", encoding="utf-8") as fh:
                        head = fh.read(400)
                except OSError:
                    continue
                if '"omnidwa-sweep"' in head:
                    data = load_json(p)
                    if isinstance(data, dict) and data.get("format") == "omnidwa-sweep":
                        self.sweeps.append((p, data))
        # Logs: those inside a trials folder belong to it, the others are single runs.
        for d, subdirs, files in os.walk(root):
            subdirs[:] = sorted(s for s in subdirs if s != "plots")
            if "log.jsonl" not in files:
                continue
            owner = None
            parent = os.path.abspath(os.path.dirname(d))
            for ts in self.trial_sets:
                if os.path.abspath(ts["dir"]) == parent:
                    owner = ts
            recs = load_log(os.path.join(d, "log.jsonl"))
            if owner is not None:
                owner["logs"].append((os.path.basename(d), recs, find_scenario(d, root, stop_at_parent=True)))
            else:
                summary = load_json(os.path.join(d, "summary.json")) if "summary.json" in files else None
                self.runs.append({"dir": d, "summary": summary or {}, "scenario": find_scenario(d, root), "recs": recs})
        for ts in self.trial_sets:
            ts["logs"].sort(key=lambda x: x[0])
        self.trial_sets.sort(key=lambda t: name_of_set(t))
        self.runs.sort(key=lambda r: r["dir"])

    def sets_named(self, pattern):
        return [t for t in self.trial_sets if re.search(pattern, name_of_set(t))]

    def runs_named(self, pattern):
        return [r for r in self.runs if re.search(pattern, r["summary"].get("scenario", os.path.basename(r["dir"])))]

    def experiment_sets(self, pattern):
        """Trial sets of scenarios matching `pattern`; when there are none, the matching single
        runs, each as a one-trial set."""
        sets = self.sets_named(pattern)
        return sets if sets else [run_as_set(r) for r in self.runs_named(pattern)]


def run_as_set(run):
    s = run["summary"]
    outcome = s.get("outcome", "?")
    metrics = {k: {"mean": v, "median": v, "p95": v} for k, v in s.items() if isinstance(v, (int, float))}
    data = {"scenario": s.get("scenario", os.path.basename(run["dir"])), "trials": 1,
            "successes": int(outcome == "success"), "success_rate": float(outcome == "success"),
            "outcomes": {k: int(outcome == k) for k in ("success", "collision", "timeout", "stalled")},
            "metrics": metrics, "per_trial": [{"outcome": outcome, "metrics": s}], "single_run": True}
    return {"dir": run["dir"], "data": data, "scenario": run["scenario"],
            "logs": [(os.path.basename(run["dir"]), run["recs"], run["scenario"])]}


def find_scenario(d, root, stop_at_parent=False):
    """scenario.json in d, else in its parent folders up to root."""
    cur = os.path.abspath(d)
    top = os.path.abspath(root)
    while True:
        p = os.path.join(cur, "scenario.json")
        if os.path.exists(p):
            return load_json(p)
        if cur == top or os.path.dirname(cur) == cur:
            return None
        if stop_at_parent and cur != os.path.abspath(d):
            return None
        cur = os.path.dirname(cur)


def name_of_set(ts):
    return ts["data"].get("scenario") or os.path.basename(ts["dir"])


def metric(ts, name, stat="mean"):
    m = ts["data"].get("metrics", {}).get(name)
    if not isinstance(m, dict):
        return None
    v = m.get(stat)
    return v if isinstance(v, (int, float)) else None


def per_trial_values(ts, name):
    out = []
    for r in ts["data"].get("per_trial", []):
        v = r.get("metrics", {}).get(name)
        if isinstance(v, (int, float)):
            out.append(float(v))
    return out


# ---------------------------------------------------------------------------- geometry


def read_stl(path):
    """Triangles (n, 3, 3) of a binary or ASCII STL file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        warn(f"{path}: {e}")
        return np.zeros((0, 3, 3))
    if len(data) >= 84:
        n = struct.unpack_from("<I", data, 80)[0]
        if 84 + 50 * n == len(data):
            rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
            return np.frombuffer(data, dtype=rec, count=n, offset=84)["v"].astype(float)
    verts = re.findall(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)", data)
    v = np.array([[float(a), float(b), float(c)] for a, b, c in verts])
    return v[: len(v) // 3 * 3].reshape(-1, 3, 3) if len(v) else np.zeros((0, 3, 3))


def section_segments(tris, axis, level):
    """Segments where the triangles cut the plane coordinate[axis] == level, as (m, 2, 3)."""
    segs = []
    for t in tris:
        d = t[:, axis] - level
        pts = []
        for i in range(3):
            a, b = t[i], t[(i + 1) % 3]
            da, db = d[i], d[(i + 1) % 3]
            if da == 0.0:
                pts.append(a)
            if (da < 0 < db) or (db < 0 < da):
                s = da / (da - db)
                pts.append(a + s * (b - a))
        if len(pts) >= 2:
            segs.append([pts[0], pts[1]])
    return np.array(segs) if segs else np.zeros((0, 2, 3))


def quat_matrix(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def box_corners(center, size, q):
    c = np.array(center, float)
    h = 0.5 * np.array(size, float)
    R = quat_matrix(q)
    return np.array([c + R @ (h * np.array(s)) for s in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3)])


def hull2d(pts):
    pts = sorted(set(map(tuple, np.round(pts, 9))))
    if len(pts) < 3:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


# ---------------------------------------------------------------------------- plots


def mode_colour(mode, extra):
    m = str(mode).lower()
    if m in MODE_COLOURS:
        return MODE_COLOURS[m]
    if m not in extra:
        extra[m] = EXTRA_COLOURS[len(extra) % len(EXTRA_COLOURS)]
    return extra[m]


def draw_world(ax, scenario, view, level):
    """Known meshes as their cross-section at `level`; unknown boxes and moving obstacles as
    their projections. view: 'top' (x-y, section z = level) or 'side' (x-z, section y = level)."""
    if not scenario:
        return
    ia, ib, cut = (0, 1, 2) if view == "top" else (0, 2, 1)
    world = scenario.get("world", {})
    first = True
    for m in world.get("known_meshes", []) + world.get("unknown_meshes", []):
        path = m.get("file") if isinstance(m, dict) else m
        if not path:
            continue
        segs = section_segments(read_stl(path), cut, level)
        if len(segs):
            lc = LineCollection(segs[:, :, [ia, ib]], colors="0.15", linewidths=2.0,
                                label="static map (section)" if first else None)
            ax.add_collection(lc)
            first = False
    first_box = True
    for b in world.get("unknown_boxes", []):
        c = box_corners(b["center"], b["size"], b.get("q", [1, 0, 0, 0]))
        h = hull2d(c[:, [ia, ib]])
        if len(h) >= 3:
            ax.fill(h[:, 0], h[:, 1], color="tab:red", alpha=0.35, label="unknown box" if first_box else None)
            first_box = False
    for k, mv in enumerate(world.get("moving", [])):
        p0 = np.array(mv.get("p0", [0, 0, 0]), float)
        v = np.array(mv.get("v", [0, 0, 0]), float)
        ax.plot(p0[ia], p0[ib], "o", color="tab:red", ms=6, label="moving obstacle (start)" if k == 0 else None)
        if np.linalg.norm(v) > 0:
            ax.arrow(p0[ia], p0[ib], v[ia], v[ib], color="tab:red", width=0.01, length_includes_head=True)


def plot_trajectories(title, scenario, logs, out_png):
    """Top (x-y) and side (x-z) views: path, obstacles, trajectories coloured by mode."""
    fig, axes = plt.subplots(3, 1, figsize=(10, 11), gridspec_kw={"height_ratios": [3, 3, 1.6]})
    path = np.array([w["p"] for w in scenario.get("path", [])], float) if scenario else np.zeros((0, 3))
    allp = [np.array([r["pose"]["p"] for r in recs if "pose" in r], float) for _, recs in logs]
    allp = [p for p in allp if len(p)]
    zs = np.concatenate([p[:, 2] for p in allp]) if allp else (path[:, 2] if len(path) else np.array([1.5]))
    ys = np.concatenate([p[:, 1] for p in allp]) if allp else (path[:, 1] if len(path) else np.array([0.0]))
    levels = {"top": float(np.median(path[:, 2])) if len(path) else float(np.median(zs)),
              "side": float(np.median(path[:, 1])) if len(path) else float(np.median(ys))}
    extra = {}
    alpha = 0.9 if len(logs) <= 3 else max(0.25, 0.9 / math.sqrt(len(logs)))
    for ax, view in zip(axes[:2], ("top", "side")):
        ia, ib = (0, 1) if view == "top" else (0, 2)
        draw_world(ax, scenario, view, levels[view])
        if len(path):
            ax.plot(path[:, ia], path[:, ib], "k--", lw=1.2, label="global path")
        modes_seen = set()
        for _, recs in logs:
            recs = [r for r in recs if "pose" in r]
            if len(recs) < 2:
                continue
            p = np.array([r["pose"]["p"] for r in recs], float)
            # Colour by planner mode (Standard / Agile); the supervisor's evasion state wins.
            modes = ["evade" if r.get("state") == "evade" else r.get("mode", "standard") for r in recs]
            segs = np.stack([p[:-1][:, [ia, ib]], p[1:][:, [ia, ib]]], axis=1)
            cols = [mode_colour(m, extra) for m in modes[:-1]]
            ax.add_collection(LineCollection(segs, colors=cols, linewidths=1.6, alpha=alpha))
            modes_seen.update(str(m).lower() for m in modes)
            ax.plot(p[0, ia], p[0, ib], "o", color="0.4", ms=3)
            ax.plot(p[-1, ia], p[-1, ib], "x", color="0.2", ms=5)
        for m in sorted(modes_seen):
            ax.plot([], [], color=mode_colour(m, extra), lw=2, label=f"flown: {m}")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]" if view == "top" else "z [m]")
        sect = f"section z = {levels['top']:.2f} m" if view == "top" else f"section y = {levels['side']:.2f} m"
        ax.set_title(f"{title}: {'top view' if view == 'top' else 'side view'} ({sect})", fontsize=10)
        ax.set_aspect("equal", adjustable="datalim")
        ax.autoscale_view()
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    # Orientation along the way: the tilt of the body z axis (the normal of the rotor disk,
    # the vehicle's thin direction) about world x, wrapped to (-90, 90] since the sphere model
    # is nearly symmetric under a half turn: a slot whose long side is rotated by a about x
    # needs this angle near a. And the yaw of the body x axis.
    ax = axes[2]
    for k, (_, recs) in enumerate(logs):
        recs = [r for r in recs if "pose" in r]
        if len(recs) < 2:
            continue
        x = [r["pose"]["p"][0] for r in recs]
        tilt, yaw = zip(*(disk_tilt_and_yaw_deg(r["pose"]["q"]) for r in recs))
        ax.plot(x, tilt, color="tab:blue", lw=1, alpha=alpha, label="body-z tilt about world x" if k == 0 else None)
        ax.plot(x, yaw, color="tab:purple", lw=0.8, ls=":", alpha=alpha, label="yaw of body x" if k == 0 else None)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("angle [deg]")
    ax.set_title("orientation along x", fontsize=10)
    ax.grid(True, alpha=0.3)
    if logs:
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def disk_tilt_and_yaw_deg(q):
    R = quat_matrix(q)
    tilt = math.degrees(math.atan2(-R[1, 2], R[2, 2]))
    if tilt > 90.0:
        tilt -= 180.0
    elif tilt <= -90.0:
        tilt += 180.0
    return tilt, math.degrees(math.atan2(R[1, 0], R[0, 0]))


def bench_points(bench):
    recs = bench if isinstance(bench, list) else (bench.get("records") or bench.get("results") or []) if isinstance(bench, dict) else []
    pts = [r for r in recs if isinstance(r, dict) and not r.get("fit") and "obstacles" in r and "median_ms" in r]
    fits = [r for r in recs if isinstance(r, dict) and r.get("fit")]
    return pts, fits


def bench_groups(pts):
    groups = {}
    for r in pts:
        key = (str(r.get("backend", "?")), int(r.get("samples", 0)), int(r.get("threads", 1)))
        groups.setdefault(key, []).append(r)
    return groups


def own_fit(rs):
    x = np.array([float(r["obstacles"]) for r in rs])
    y = np.array([float(r["median_ms"]) for r in rs])
    if len(x) < 2 or np.ptp(x) == 0:
        return None
    a, b = np.polyfit(x, y, 1)
    return a, b


def plot_bench(bench, out_png):
    pts, _ = bench_points(bench)
    groups = bench_groups(pts)
    fig, ax = plt.subplots(figsize=(9, 5.5))
    for k, (key, rs) in enumerate(sorted(groups.items())):
        backend, samples, threads = key
        col = plt.cm.viridis(k / max(1, len(groups) - 1)) if len(groups) > 1 else "tab:blue"
        x = np.array([float(r["obstacles"]) for r in rs])
        y = np.array([float(r["median_ms"]) for r in rs])
        ax.plot(x, y, "o", color=col, ms=4, label=f"{backend}, S = {samples}, {threads} thr")
        f = own_fit(rs)
        if f:
            xs = np.linspace(0, x.max() * 1.05, 50)
            ax.plot(xs, f[0] * xs + f[1], "-", color=col, lw=1)
    ax.axhline(200.0, color="tab:red", ls="--", lw=1, label="t_max = 0.2 s")
    ax.set_xlabel("obstacle points in the local map N_o")
    ax.set_ylabel("median planning time per cycle [ms]")
    ax.set_title("E1 / Fig. 1: loop time vs obstacle points with linear fits t = a N_o + b")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def wilson(successes, n, z=1.959964):
    """95 % Wilson score interval (the same formula as sim::wilson_interval)."""
    if n <= 0:
        return 0.0, 1.0
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (0.0 if successes == 0 else max(0.0, centre - half)), (1.0 if successes == n else min(1.0, centre + half))


def sem(vals):
    return float(np.std(vals, ddof=1) / math.sqrt(len(vals))) if len(vals) > 1 else 0.0


def plot_sampling(sets, out_png):
    names = [name_of_set(t).replace("e2_", "") for t in sets]
    fig, axes = plt.subplots(1, 2, figsize=(12, 5))
    for ax, (m, label) in zip(axes, (("cross_track_mean_m", "mean cross-track error [m]"),
                                     ("heading_error_mean_deg", "mean heading error [deg]"))):
        vals = [metric(t, m) or 0.0 for t in sets]
        errs = [sem(per_trial_values(t, m)) for t in sets]
        cols = ["tab:gray" if "uniform" in n else "tab:green" for n in names]
        ax.bar(range(len(sets)), vals, yerr=errs, color=cols, capsize=3)
        ax.set_xticks(range(len(sets)))
        ax.set_xticklabels(names, rotation=45, ha="right", fontsize=8)
        ax.set_ylabel(label)
        ax.grid(True, axis="y", alpha=0.3)
    axes[0].set_title("E2 / Fig. 3: sampling configurations (grey uniform, green adaptive; +- s.e.)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def plot_weights(sweeps, out_png):
    terms = ["goal", "path", "head", "look"]
    bars = []
    for path, data in sweeps:
        for rk in data.get("rankings", []):
            pct = rk.get("top_relative_percent", {}).get("standard", {})
            label = f"{os.path.basename(path)}: {rk.get('grading', {}).get('name', '?')} (top {rk.get('top_count', '?')})"
            bars.append((label, [float(pct.get(t, 0.0)) for t in terms]))
    fig, ax = plt.subplots(figsize=(10, 5))
    width = 0.8 / max(1, len(bars))
    for k, (label, vals) in enumerate(bars):
        ax.bar(np.arange(len(terms)) + (k - (len(bars) - 1) / 2) * width, vals, width, label=label)
    ax.plot([0], [37.0], "k*", ms=12, label="paper: w_goal ~37 %")
    ax.plot([2], [31.0], "kD", ms=8, label="paper: w_head ~31 %")
    ax.set_xticks(range(len(terms)))
    ax.set_xticklabels([f"w_{t}" for t in terms])
    ax.set_ylabel("relative weight of the top 2 % [%]")
    ax.set_title("E3 / Fig. 4: averaged best weight configurations per grading")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def plot_success(sets, out_png):
    names = [name_of_set(t) for t in sets]
    rate = np.array([100.0 * float(t["data"].get("success_rate", 0.0)) for t in sets])
    lo = np.array([100.0 * float(t["data"].get("wilson_low", 0.0)) for t in sets])
    hi = np.array([100.0 * float(t["data"].get("wilson_high", 1.0)) for t in sets])
    fig, ax = plt.subplots(figsize=(max(7, 0.6 * len(sets) + 3), 5))
    ax.bar(range(len(sets)), rate, color="tab:blue", alpha=0.8)
    ax.errorbar(range(len(sets)), rate, yerr=[np.maximum(rate - lo, 0), np.maximum(hi - rate, 0)], fmt="none",
                ecolor="k", capsize=4, label="95 % Wilson interval")
    for i, t in enumerate(sets):
        ax.text(i, min(rate[i], 88.0) + 8.0, f"{t['data'].get('successes', 0)}/{t['data'].get('trials', 0)}", ha="center",
                fontsize=7, color="k", bbox={"facecolor": "w", "edgecolor": "none", "alpha": 0.7, "pad": 1})
    ax.set_xticks(range(len(sets)))
    ax.set_xticklabels(names, rotation=45, ha="right", fontsize=8)
    ax.set_ylim(0, 110)
    ax.set_ylabel("success rate [%]")
    ax.set_title("Success rates of the trial sets (successes/trials)")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="lower left", bbox_to_anchor=(0.0, 1.0), frameon=False)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


# ---------------------------------------------------------------------------- the table


def ours_trials(ts):
    d = ts["data"]
    if d.get("single_run"):
        return f"one run: {d['per_trial'][0]['outcome']}"
    return f"{d.get('successes', 0)}/{d.get('trials', 0)} successful"


def max_x_of(recs):
    xs = [r["pose"]["p"][0] for r in recs if "pose" in r]
    return max(xs) if xs else None


def gap_passes(ts_or_run):
    """(passed first wall, passed second wall, runs) from the trajectories."""
    logs = [recs for _, recs, _ in ts_or_run["logs"]] if "logs" in ts_or_run else [ts_or_run["recs"]]
    n1 = n2 = n = 0
    for recs in logs:
        mx = max_x_of(recs)
        if mx is None:
            continue
        n += 1
        n1 += mx > GAP_WALLS_X[0] + 0.3
        n2 += mx > GAP_WALLS_X[1] + 0.3
    return n1, n2, n


def table_rows(res):
    rows = []

    def row(exp, what, paper, ours):
        rows.append((exp, what, paper, ours))

    # E1
    pts, fits = bench_points(res.bench) if res.bench is not None else ([], [])
    if res.bench is None:
        row("E1 computational performance", "obstacle points at which t_loop crosses 0.2 s, S = 20,000", "~54", NOT_RUN)
    else:
        found = []
        for f in fits:
            if int(f.get("samples", 0)) != 20000:
                continue
            label = f"{f.get('backend', 'fit')}, {f.get('threads', 1)} thr"
            a, b, c = f.get("a"), f.get("b"), f.get("crossing_obstacles")
            if isinstance(a, (int, float)) and a <= 0:
                # bench fits are in seconds: t_loop = a N_o + b
                over = isinstance(b, (int, float)) and b >= 0.2
                found.append(f"{'over 0.2 s at every N_o' if over else 'never (flat or falling line)'} ({label})")
            elif isinstance(c, (int, float)):
                measured = [float(r["obstacles"]) for r in pts if int(r.get("samples", 0)) == 20000
                            and str(r.get("backend")) == str(f.get("backend")) and int(r.get("threads", 1)) == int(f.get("threads", 1))]
                extra = f", extrapolated: measured up to N_o = {max(measured):.0f}" if measured and c > max(measured) else ""
                found.append(f"{fmt(float(c), 0)} ({label}{extra})" if c >= 0 else f"over 0.2 s already at N_o = 0 ({label})")
        if not found:
            for (backend, samples, threads), rs in sorted(bench_groups(pts).items()):
                fit = own_fit(rs) if samples == 20000 else None
                if fit and fit[0] > 0:
                    found.append(f"{fmt((200.0 - fit[1]) / fit[0], 0)} ({backend}, {threads} thr, our fit)")
        row("E1 computational performance", "obstacle points at which t_loop crosses 0.2 s, S = 20,000", "~54",
            "; ".join(found) if found else "no S = 20,000 fit in bench.json")
    # E2
    e2 = res.sets_named(r"^e2_")
    uni1 = [t for t in e2 if re.search(r"uniform_?1000\b", name_of_set(t))]
    uni5 = [t for t in e2 if re.search(r"uniform_?5000\b", name_of_set(t))]
    adaptive = [t for t in e2 if "adaptive" in name_of_set(t)]
    if not uni1 or not adaptive:
        row("E2 velocity sampling", "adaptive configurations better than uniform 1,000 in both metrics", "all", NOT_RUN)
    else:
        u = uni1[0]
        better = [t for t in adaptive if (metric(t, "cross_track_mean_m") or 1e9) < (metric(u, "cross_track_mean_m") or 0)
                  and (metric(t, "heading_error_mean_deg") or 1e9) < (metric(u, "heading_error_mean_deg") or 0)]
        row("E2 velocity sampling", "adaptive configurations better than uniform 1,000 in both metrics", "all",
            f"{len(better)} of {len(adaptive)}")
    chosen = [t for t in adaptive if re.search(r"e50_f25_b25_s10", name_of_set(t))]
    if not chosen or not uni5:
        row("E2 velocity sampling", "e_r 0.5, sigma 0.1 vs uniform 5,000 (cross-track / heading)", "on par or better", NOT_RUN)
    else:
        c, u = chosen[0], uni5[0]
        row("E2 velocity sampling", "e_r 0.5, sigma 0.1 vs uniform 5,000 (cross-track / heading)", "on par or better",
            f"{fmt(metric(c, 'cross_track_mean_m'), 4)} vs {fmt(metric(u, 'cross_track_mean_m'), 4)} m / "
            f"{fmt(metric(c, 'heading_error_mean_deg'), 2)} vs {fmt(metric(u, 'heading_error_mean_deg'), 2)} deg")
    # E3
    complete = [(p, d) for p, d in res.sweeps if d.get("complete")]
    if not complete:
        for what, paper in (("relative w_goal of the top 2 %", "~37 %"), ("relative w_head of the top 2 %", "~31 %")):
            row("E3 weight tuning", what, paper, NOT_RUN)
    else:
        for term, what, paper in (("goal", "relative w_goal of the top 2 %", "~37 %"),
                                  ("head", "relative w_head of the top 2 %", "~31 %"),
                                  ("look", "relative w_look: Facing-Focused vs Baseline", "higher with Facing-Focused")):
            parts = []
            for p, d in complete:
                for rk in d.get("rankings", []):
                    v = rk.get("top_relative_percent", {}).get("standard", {}).get(term)
                    parts.append(f"{fmt(v, 1)} % ({rk.get('grading', {}).get('name')}, {d.get('configs_present')} configs)")
            row("E3 weight tuning", what, paper, "; ".join(parts))
    # E4
    e4 = res.experiment_sets(r"^e4_")
    for m, what, paper, unit, dg in (("cross_track_mean_m", "mean cross-track error", "< 0.1 m", " m", 3),
                                     ("heading_error_mean_deg", "mean heading error", "~13 deg", " deg", 1),
                                     ("lookahead_error_mean_deg", "mean look-ahead error", "~10 deg", " deg", 1)):
        if e4:
            t = e4[0]
            ours = f"{fmt(metric(t, m), dg, unit)} (mean of {t['data'].get('trials')} trial(s), {ours_trials(t)})"
        else:
            ours = NOT_RUN
        row("E4 dense-waypoint path", what, paper, ours)
    # E5
    wall = res.experiment_sets(r"^e5_wall")
    if wall:
        t = wall[0]
        o = t["data"].get("outcomes", {})
        row("E5 wall across the path", "trajectories into the wall (ground-truth contacts)", "none",
            f"{o.get('collision', 0)} collisions in {t['data'].get('trials')} trials; halted in front: "
            f"{o.get('stalled', 0) + o.get('timeout', 0)}; min clearance {fmt(metric(t, 'min_clearance_m', 'median'), 3, ' m')} (median)")
    else:
        row("E5 wall across the path", "trajectories into the wall (ground-truth contacts)", "none", NOT_RUN)
    det = res.experiment_sets(r"^e5_detour")
    if det:
        t = det[0]
        row("E5 detour around a known box", "detour, then rejoin the path", "detours and rejoins",
            f"{ours_trials(t)}; max cross-track {fmt(metric(t, 'cross_track_max_m'), 2, ' m')}, "
            f"mean {fmt(metric(t, 'cross_track_mean_m'), 3, ' m')}; min clearance {fmt(metric(t, 'min_clearance_m'), 3, ' m')}")
    else:
        row("E5 detour around a known box", "detour, then rejoin the path", "detours and rejoins", NOT_RUN)
    gaps = res.experiment_sets(r"^e5_gaps")
    if gaps:
        def head_of(t):
            m = re.search(r"head_?(\d+)", name_of_set(t))
            return int(m.group(1)) if m else -1
        gaps = sorted(gaps, key=head_of, reverse=True)
        first, second = [], []
        for t in gaps:
            n1, n2, n = gap_passes(t)
            if n == 0:
                n = t["data"].get("trials", 0)
                n1 = n2 = t["data"].get("successes", 0)
            first.append(f"w_head {head_of(t)}: {n1}/{n}")
            second.append(f"w_head {head_of(t)}: {n2}/{n} ({ours_trials(t)})")
        row("E5 slot gaps", "45 deg gap passed", "all configurations", "; ".join(first))
        row("E5 slot gaps", "90 deg gap passed", "w_head 30 halts before it; lower w_head passes", "; ".join(second))
    else:
        row("E5 slot gaps", "45 deg gap passed", "all configurations", NOT_RUN)
        row("E5 slot gaps", "90 deg gap passed", "w_head 30 halts before it; lower w_head passes", NOT_RUN)
    # E6: trial sets of e6_* scenarios (off-centre iff the name says "off"), their Agile
    # weights from scenario.json (else from name tokens clear<N>, head<N>), and the
    # configurations of sweeps over e6_* scenarios (e.g. --grid agile.clear=1:5:1,...).
    cands = []
    for t in res.sets_named(r"^e6_"):
        n = name_of_set(t)
        agile = ((t.get("scenario") or {}).get("planner") or {}).get("weights", {}).get("agile")
        c = re.search(r"clear_?(\d+)", n)
        h = re.search(r"head_?(\d+)", n)
        clear = agile.get("clear") if agile else (float(c.group(1)) if c else None)
        head = agile.get("head") if agile else (float(h.group(1)) if h else None)
        d = t["data"]
        cands.append((bool(re.search(r"off", n)), clear, head, int(d.get("successes", 0)), int(d.get("trials", 0)), n))
    for p, d in res.sweeps:
        n = str(d.get("scenario", ""))
        if not n.startswith("e6_"):
            continue
        for c in d.get("configs", []):
            agile = c.get("weights", {}).get("agile", {})
            trials = c.get("trials", [])
            succ = sum(1 for tr in trials if tr.get("outcome") == "success")
            cands.append((bool(re.search(r"off", n)), agile.get("clear"), agile.get("head"), succ, len(trials),
                          f"{n} #{c.get('index')} in {os.path.basename(p)}"))

    def e6_pick(off, clear, head):
        for is_off, c, h, succ, n, label in cands:
            if is_off == off and c is not None and abs(c - clear) < 1e-9 and (head is None or (h is not None and abs(h - head) < 1e-9)):
                return succ, n, label
        return None

    for off, clear, head, what, paper in ((True, 1, 30, "off-centre unknown box: success, w_clear 1, w_head 30", "72.2 %"),
                                          (True, 1, 0, "off-centre unknown box: success, w_clear 1, w_head 0", "79.3 %"),
                                          (True, 5, None, "off-centre unknown box: success, w_clear 5", "0 %"),
                                          (False, 1, 0, "centred unknown box: success, w_clear 1, w_head 0", "41.4 %")):
        pick = e6_pick(off, clear, head)
        if pick is None:
            others = [f"{label}: w_clear {fmt(c, 2)}, w_head {fmt(h, 1)}, {succ}/{n}" for is_off, c, h, succ, n, label in cands
                      if is_off == off]
            ours = NOT_RUN + (f" with these weights (other {'off-centre' if off else 'centred'} runs: "
                              f"{'; '.join(others[:4])})" if others else "")
        else:
            succ, n, label = pick
            lo, hi = wilson(succ, n)
            ours = f"{100.0 * succ / max(n, 1):.1f} % [{100 * lo:.1f}, {100 * hi:.1f}] ({succ}/{n}, {label})"
        row("E6 Agile mode", what, paper, ours)
    e7 = res.sets_named(r"^e7_")
    if e7:
        row("E7 evasion", "trials with a successful evasion", "all",
            "; ".join(f"{name_of_set(t)}: {ours_trials(t)}" for t in e7))
    else:
        row("E7 evasion", "trials with a successful evasion", "all", NOT_RUN)
    return rows


# ---------------------------------------------------------------------------- main


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    root = argv[1]
    if not os.path.isdir(root):
        print(f"report.py: {root}: not a directory", file=sys.stderr)
        return 2
    res = Results(root)
    plots_dir = os.path.join(root, "plots")
    os.makedirs(plots_dir, exist_ok=True)
    written = []

    def out(name):
        p = os.path.join(plots_dir, name)
        written.append(p)
        return p

    used = set()

    def traj_png(name, d):
        """trajectories_<scenario>.png; the folder's relative path when names repeat."""
        base = safe_name(name)
        if base in used:
            base = safe_name(os.path.relpath(d, root))
        used.add(base)
        return out(f"trajectories_{base}.png")

    for ts in res.trial_sets:
        logs = [(n, recs) for n, recs, _ in ts["logs"]]
        scen = ts["scenario"] or (ts["logs"][0][2] if ts["logs"] else None)
        if logs:
            plot_trajectories(f"{name_of_set(ts)} ({len(logs)} trials)", scen, logs, traj_png(name_of_set(ts), ts["dir"]))
    for run in res.runs:
        if len(run["recs"]) >= 2:
            name = run["summary"].get("scenario") or os.path.basename(run["dir"])
            plot_trajectories(f"{name} ({run['summary'].get('outcome', '?')})", run["scenario"],
                              [(name, run["recs"])], traj_png(name, run["dir"]))
    if res.bench is not None and bench_points(res.bench)[0]:
        plot_bench(res.bench, out("e1_fig1_loop_time.png"))
    e2 = res.sets_named(r"^e2_")
    if e2:
        plot_sampling(e2, out("e2_sampling.png"))
    if res.sweeps:
        complete = [(p, d) for p, d in res.sweeps if d.get("complete")]
        plot_weights(complete or res.sweeps, out("e3_weight_tuning.png"))
    if res.trial_sets:
        plot_success(res.trial_sets, out("success_rates.png"))

    lines = [f"# omnidwa results: {os.path.abspath(root)}", "",
             "Generated by `omnidwa report` (tools/report.py). \"not run\" means the results folder holds no input",
             "for that experiment. The paper's figures are from section III of Helinski et al.; see",
             "docs/experiments.md for how each experiment is run and how to read each row.", "",
             "## Paper vs ours", "", "| experiment | metric | paper | ours |", "| --- | --- | --- | --- |"]
    for exp, what, paper, ours in table_rows(res):
        lines.append(f"| {exp} | {what} | {paper} | {ours} |")
    if res.trial_sets:
        lines += ["", "## Trial sets", "",
                  "| scenario | trials | success (95 % Wilson) | outcomes s/c/t/st | cross-track mean [m] | heading [deg] | look-ahead [deg] | min clearance [m] |",
                  "| --- | --- | --- | --- | --- | --- | --- | --- |"]
        for t in res.trial_sets:
            d = t["data"]
            o = d.get("outcomes", {})
            lines.append(
                f"| {name_of_set(t)} | {d.get('trials')} | {100 * float(d.get('success_rate', 0)):.1f} % "
                f"[{100 * float(d.get('wilson_low', 0)):.1f}, {100 * float(d.get('wilson_high', 1)):.1f}] | "
                f"{o.get('success', 0)}/{o.get('collision', 0)}/{o.get('timeout', 0)}/{o.get('stalled', 0)} | "
                f"{fmt(metric(t, 'cross_track_mean_m'), 4)} | {fmt(metric(t, 'heading_error_mean_deg'), 2)} | "
                f"{fmt(metric(t, 'lookahead_error_mean_deg'), 2)} | {fmt(metric(t, 'min_clearance_m', 'median'), 3)} |")
    if res.runs:
        lines += ["", "## Single runs", "", "| run | scenario | outcome | cross-track mean [m] | heading [deg] | look-ahead [deg] |",
                  "| --- | --- | --- | --- | --- | --- |"]
        for r in res.runs:
            s = r["summary"]
            lines.append(f"| {os.path.relpath(r['dir'], root)} | {s.get('scenario', '?')} | {s.get('outcome', '?')} | "
                         f"{fmt(s.get('cross_track_mean_m'), 4)} | {fmt(s.get('heading_error_mean_deg'), 2)} | "
                         f"{fmt(s.get('lookahead_error_mean_deg'), 2)} |")
    if res.sweeps:
        lines += ["", "## Sweeps", ""]
        for p, d in res.sweeps:
            lines.append(f"- `{os.path.relpath(p, root)}`: grid `{d.get('grid')}`, {d.get('configs_present')} of "
                         f"{d.get('total_configs')} configurations, {d.get('trials_per_config')} trial(s) each"
                         f"{'' if d.get('complete') else ' (PARTIAL: merge all shards)'}")
            for rk in d.get("rankings", []):
                pct = rk.get("top_relative_percent", {}).get("standard", {})
                lines.append(f"  - {rk.get('grading', {}).get('name')}: top {rk.get('top_count')} -> " +
                             ", ".join(f"w_{k} {fmt(pct.get(k), 1)} %" for k in ("goal", "path", "head", "look")))
    lines += ["", "## Plots", ""]
    for p in written:
        rel = os.path.relpath(p, root)
        lines.append(f"![{os.path.basename(p)}]({rel})")
    with open(os.path.join(root, "report.md"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")
    print(f"report.py: wrote {os.path.join(root, 'report.md')} and {len(written)} plot(s) in {plots_dir}")
    for p in written:
        print(f"  {p}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
