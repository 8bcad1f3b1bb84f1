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
e5_wall*, e5_detour*, e5_gaps_head<W>*, e6_* (off-centre iff "off" in the name; Agile weights
from scenario.json), e7_*static*, e7_*path*, e8_*).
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


def draw_world(ax, scenario, view, level, t_end=None, bounds=None):
    """Known meshes as their cross-section at `level`; unknown boxes and moving obstacles as
    their projections (a moving obstacle's track up to t_end dotted, inside bounds = (lo, hi)
    3-vectors when given). view: 'top' (x-y, section z = level) or 'side' (x-z, section
    y = level)."""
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
            if t_end is not None and t_end > float(mv.get("start_time_s", 0.0)):
                tr = p0 + np.outer(np.linspace(0.0, t_end - float(mv.get("start_time_s", 0.0)), 400), v)
                if bounds is not None:
                    tr = tr[np.all((tr >= bounds[0]) & (tr <= bounds[1]), axis=1)]
                if len(tr) > 1:
                    ax.plot(tr[:, ia], tr[:, ib], ":", color="tab:red", lw=1, label="moving obstacle track" if k == 0 else None)


def moving_at(scenario, t):
    """Positions of the scenario's moving obstacles at time t (at p0 before they start)."""
    out = []
    for mv in ((scenario or {}).get("world") or {}).get("moving", []):
        p0 = np.array(mv.get("p0", [0, 0, 0]), float)
        v = np.array(mv.get("v", [0, 0, 0]), float)
        out.append((p0 + v * max(0.0, t - float(mv.get("start_time_s", 0.0))), float(mv.get("radius_m", 0.2))))
    return out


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
    t_end = max((r.get("t", 0.0) for _, recs in logs for r in recs), default=None)
    span = [q for q in allp + ([path] if len(path) else []) if len(q)]
    bounds = (np.min([q.min(axis=0) for q in span], axis=0) - 2.0, np.max([q.max(axis=0) for q in span], axis=0) + 2.0) if span else None
    for ax, view in zip(axes[:2], ("top", "side")):
        ia, ib = (0, 1) if view == "top" else (0, 2)
        draw_world(ax, scenario, view, levels[view], t_end, bounds)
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
        # The first evasion of each trial: where it started and where the threat was; for
        # the first trial also the candidate directions it evaluated (blocked ones grey).
        shown = 0
        for _, recs in logs:
            fe = first_evasion(recs)
            if fe is None:
                continue
            pv, ev, t_ev = fe
            ax.plot(pv[ia], pv[ib], "^", color="tab:red", ms=6, mec="k", mew=0.5,
                    label="evasion start" if shown == 0 else None)
            for po, rad in moving_at(scenario, t_ev):
                ax.add_patch(plt.Circle((po[ia], po[ib]), rad, fill=False, color="tab:red", lw=1, ls="--",
                                        label="threat at evasion start" if shown == 0 else None))
            if shown == 0:
                chosen = int(ev.get("chosen", -1))
                for c_i, c in enumerate(ev.get("candidates") or []):
                    d = np.array(c.get("direction", [0, 0, 0]), float) * 0.8
                    ok = c_i == chosen
                    ax.annotate("", xy=(pv[ia] + d[ia], pv[ib] + d[ib]), xytext=(pv[ia], pv[ib]),
                                arrowprops={"arrowstyle": "->", "color": "tab:red" if ok else "0.55", "lw": 1.4 if ok else 0.9,
                                            "ls": "-" if ok else "--"})
                ax.plot([], [], color="0.55", ls="--", lw=0.9, label="evasion candidate: blocked (first trial)")
                ax.plot([], [], color="tab:red", lw=1.4, label="evasion candidate: flown (first trial)")
            shown += 1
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


# ---------------------------------------------------------------------------- E6 / E7 helpers


INFLATION_M = 0.05  # vehicles/omnicopter.yaml inflation_m (r_inf), the planner's safety margin


def trial_pairs(ts):
    """[(per-trial record, log records or None, that trial's scenario or None)] of a set."""
    logs = {n: (recs, sc) for n, recs, sc in ts.get("logs", [])}
    out = []
    for k, r in enumerate(ts["data"].get("per_trial", [])):
        if ts["data"].get("single_run") and ts.get("logs"):
            recs, sc = ts["logs"][0][1], ts["logs"][0][2]
        else:
            recs, sc = logs.get(f"trial_{int(r.get('index', k)):03d}", (None, None))
        out.append((r, recs, sc or ts.get("scenario")))
    return out


def agile_weights(ts):
    """The set's Agile weights: scenario.json's, else tokens clear<N>, head<N>, face<N> of its name."""
    agile = (((ts.get("scenario") or {}).get("planner") or {}).get("weights") or {}).get("agile")
    if isinstance(agile, dict) and agile:
        return agile
    out = {}
    for k in ("clear", "head", "face"):
        m = re.search(rf"{k}_?(\d+(?:\.\d+)?)", name_of_set(ts))
        if m:
            out[k] = float(m.group(1))
    return out


def same(a, b):
    return a is not None and b is not None and abs(float(a) - float(b)) < 1e-9


def e6_candidates(res):
    """E6 configurations: trial sets of e6_* scenarios (off-centre iff the name says "off") and
    the configurations of sweeps over e6_* scenarios, each with its Agile weights and trials."""
    cands = []
    for t in res.sets_named(r"^e6_"):
        w = agile_weights(t)
        d = t["data"]
        cands.append({"off": "off" in name_of_set(t), "clear": w.get("clear"), "head": w.get("head"), "face": w.get("face"),
                      "succ": int(d.get("successes", 0)), "n": int(d.get("trials", 0)), "label": name_of_set(t),
                      "trials": [r for r, _, _ in trial_pairs(t)], "ts": t})
    for p, d in res.sweeps:
        n = str(d.get("scenario", ""))
        if not n.startswith("e6_"):
            continue
        for c in d.get("configs", []):
            agile = c.get("weights", {}).get("agile", {})
            trials = c.get("trials", [])
            cands.append({"off": "off" in n, "clear": agile.get("clear"), "head": agile.get("head"), "face": agile.get("face"),
                          "succ": sum(1 for tr in trials if tr.get("outcome") == "success"), "n": len(trials),
                          "label": f"{n} #{c.get('index')} in {os.path.basename(p)}", "trials": trials, "ts": None})
    return cands


def e6_match(cands, off, clear=None, head=None, face=10.0):
    """Candidates of that geometry with these Agile weights (None: any); a candidate whose
    w_face is unknown matches any face."""
    return [c for c in cands if c["off"] == off and (clear is None or same(c["clear"], clear))
            and (head is None or same(c["head"], head)) and (face is None or c["face"] is None or same(c["face"], face))]


def rate_text(succ, n):
    lo, hi = wilson(succ, n)
    return f"{100.0 * succ / max(n, 1):.1f} % [{100 * lo:.1f}, {100 * hi:.1f}] ({succ}/{n})"


def num(v):
    return f"{float(v):g}" if isinstance(v, (int, float)) else "?"


def box_of(scenario):
    boxes = ((scenario or {}).get("world") or {}).get("unknown_boxes") or []
    return boxes[0] if boxes else None


def passes_box(recs, box):
    """(side of the box the trajectory passed on: +1 / -1 in y, or 0; agile seconds after the
    vehicle's centre passed the box's far face, or None if it never did)."""
    poses = [r for r in recs or [] if "pose" in r]
    if not poses or not box:
        return 0, None
    cx, cy = float(box["center"][0]), float(box["center"][1])
    far = cx + 0.5 * float(box["size"][0])
    near = min(poses, key=lambda r: abs(r["pose"]["p"][0] - cx))
    side = 0
    if abs(near["pose"]["p"][0] - cx) < 0.5:
        side = 1 if near["pose"]["p"][1] > cy else -1
    ts = [r["t"] for r in poses if "t" in r]
    dt = float(np.median(np.diff(ts))) if len(ts) > 1 else 0.2
    after = [r for r in poses if r["pose"]["p"][0] > far]
    if not after:
        return side, None
    return side, dt * sum(1 for r in after if str(r.get("mode")) == "agile")


def evasion_facts(recs):
    """What the supervisor did in one trial: evasions started, the first evasion's candidates,
    aborts, returns to path following."""
    f = {"evasions": 0, "first_chosen": None, "first_blocked": None, "first_label": None, "aborts": 0, "returned": 0}
    for r in recs or []:
        tr = r.get("transition")
        if isinstance(tr, dict):
            if tr.get("to") == "evade" and tr.get("from") != "evade":
                f["evasions"] += 1
                if f["first_label"] is None:
                    # "evading along candidate K of N (+A deg)", K the 0-based index
                    m = re.search(r"candidate (\d+) of (\d+)(?: \(([^)]*)\))?", str(tr.get("reason", "")))
                    if m:
                        f["first_label"] = (f"candidate index {m.group(1)} of {m.group(2)}" +
                                            (f", {m.group(3)}" if m.group(3) else ""))
            if tr.get("from") == "evade" and tr.get("to") == "follow_path":
                f["returned"] += 1
        ev = r.get("evasion")
        if isinstance(ev, dict):
            st = ev.get("status")
            if st in (2, "aborted", "Aborted"):
                f["aborts"] += 1
            if st in (1, "evade", "Evade") and f["first_chosen"] is None:
                f["first_chosen"] = int(ev.get("chosen", -1))
                cands = ev.get("candidates") or []
                f["first_blocked"] = bool(cands) and not cands[0].get("collision_free", True)
    return f


def first_evasion(recs):
    """(vehicle position, evasion record, time) of the first Evade plan of a trial, or None."""
    last_p = None
    for r in recs or []:
        if "pose" in r:
            last_p = r["pose"]["p"]
        ev = r.get("evasion")
        if isinstance(ev, dict) and ev.get("status") in (1, "evade", "Evade") and last_p is not None:
            return np.array(last_p, float), ev, float(r.get("t", 0.0))
    return None


def plot_e6_success(cands, out_png):
    """Success rate (95 % Wilson) against Agile w_clear, one panel per geometry, one line per
    w_head (w_face 10), with the paper's figures as hollow markers."""
    fig, axes = plt.subplots(1, 2, figsize=(13, 5.2), sharey=True)
    paper = {True: [(1.0, 72.2, "s", "paper: w_clear 1, w_head 30 (72.2 %)"), (1.0, 79.3, "o", "paper: w_clear 1, w_head 0 (79.3 %)"),
                    (5.0, 0.0, "D", "paper: w_clear 5 (0 %)")],
             False: [(1.0, 41.4, "o", "paper: w_clear 1, w_head 0 (41.4 %)"), (2.0, 0.0, "D", "paper: larger w_clear fail"),
                     (5.0, 0.0, "D", None)]}
    for ax, off in zip(axes, (True, False)):
        for head, col, mk, ls, shift in ((0.0, "tab:blue", "o", "-", 0.96), (30.0, "tab:orange", "s", "--", 1.04)):
            pts = {}
            for c in e6_match(cands, off, head=head):
                if c["clear"] is not None and c["n"] > 0 and float(c["clear"]) > 0:
                    pts.setdefault(float(c["clear"]), c)
            if not pts:
                continue
            pts = [pts[k] for k in sorted(pts)]
            x = np.array([float(c["clear"]) for c in pts]) * shift
            r = np.array([100.0 * c["succ"] / c["n"] for c in pts])
            lo, hi = (np.array(v) for v in zip(*(wilson(c["succ"], c["n"]) for c in pts)))
            ax.errorbar(x, r, yerr=[np.maximum(r - 100 * lo, 0), np.maximum(100 * hi - r, 0)], color=col, marker=mk, ls=ls,
                        capsize=3, lw=1.3, label=f"ours: w_head {head:g} (95 % Wilson)")
            for xi, ri, c in zip(x, r, pts):
                ax.annotate(f"{c['succ']}/{c['n']}", (xi, ri), textcoords="offset points", xytext=(0, 7 if head == 0 else -13),
                            ha="center", fontsize=7, color=col)
        for x, y, mk, label in paper[off]:
            ax.plot([x], [y], mk, ms=12, mfc="none", mec="k", mew=1.8, label=label)
        ax.set_xscale("log")
        ax.set_xlabel("Agile w_clear (log scale)")
        ax.set_ylim(-8, 108)
        ax.set_title(f"{'off-centre' if off else 'centred'} unknown box", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[0].set_ylabel("success rate [%]")
    fig.suptitle("E6 / III-E: Agile-mode success against the clearance weight (hollow markers: the paper)", fontsize=11)
    fig.tight_layout()
    fig.savefig(out_png, dpi=110)
    plt.close(fig)


def plot_e6_trajectories(cands, out_png):
    """Paper Figs. 9-12: top views per geometry (rows) and w_head (columns), the trajectories
    coloured by w_clear (w_face 10 sets with logs)."""
    fig, axes = plt.subplots(2, 2, figsize=(14, 8.5), sharex=True)
    for i, off in enumerate((True, False)):
        for j, head in enumerate((0.0, 30.0)):
            ax = axes[i][j]
            sets = sorted([c for c in e6_match(cands, off, head=head) if c["ts"] is not None and c["clear"] is not None],
                          key=lambda c: float(c["clear"]))
            uniq = {}
            for c in sets:
                uniq.setdefault(float(c["clear"]), c)
            sets = list(uniq.values())
            if sets:
                scen = sets[0]["ts"].get("scenario")
                path = np.array([w["p"] for w in (scen or {}).get("path", [])], float)
                if len(path):
                    ax.plot(path[:, 0], path[:, 1], "k--", lw=1, label="global path")
                b = box_of(scen)
                if b:
                    h = hull2d(box_corners(b["center"], b["size"], b.get("q", [1, 0, 0, 0]))[:, [0, 1]])
                    ax.fill(h[:, 0], h[:, 1], color="tab:red", alpha=0.4, label="unknown box (nominal; faint: per trial)")
            for k, c in enumerate(sets):
                col = plt.cm.tab10(k % 10)
                first = True
                for _, recs, sc in trial_pairs(c["ts"]):
                    p = np.array([r["pose"]["p"] for r in recs or [] if "pose" in r], float)
                    if len(p) < 2:
                        continue
                    b = box_of(sc)
                    if b:
                        h = hull2d(box_corners(b["center"], b["size"], b.get("q", [1, 0, 0, 0]))[:, [0, 1]])
                        ax.fill(h[:, 0], h[:, 1], color="tab:red", alpha=0.08)
                    ax.plot(p[:, 0], p[:, 1], color=col, lw=1.2, alpha=0.8,
                            label=f"w_clear {float(c['clear']):g}: {c['succ']}/{c['n']} successful" if first else None)
                    ax.plot(p[-1, 0], p[-1, 1], "x", color=col, ms=5)
                    first = False
            ax.set_title(f"{'off-centre' if off else 'centred'} box, Agile w_head {head:g}: trajectories by w_clear", fontsize=10)
            ax.set_aspect("equal", adjustable="datalim")
            ax.grid(True, alpha=0.3)
            ax.set_ylabel("y [m]")
            if i == 1:
                ax.set_xlabel("x [m]")
            if sets:
                ax.legend(fontsize=7, loc="lower left")
            else:
                ax.text(0.5, 0.5, NOT_RUN, transform=ax.transAxes, ha="center")
    fig.suptitle("E6 / III-E, Figs. 9-12: impact of the Agile clearance weight (top views; x: where a trial ended)", fontsize=11)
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
    # Fig. 1's trend: per backend (and thread count), the fitted slope a and intercept b per S.
    trend = []
    for (backend, threads), rs in sorted({(b, th): [r for r in pts if str(r.get("backend", "?")) == b and int(r.get("threads", 1)) == th]
                                          for b, _, th in bench_groups(pts)}.items()):
        fits_s = []
        for samples in sorted({int(r.get("samples", 0)) for r in rs}):
            f = own_fit([r for r in rs if int(r.get("samples", 0)) == samples])
            if f:
                fits_s.append((samples, f[0], f[1]))
        if len(fits_s) < 2:
            continue
        grows_no = all(a > 0 for _, a, _ in fits_s)
        grows_s = all(b2 > b1 for (_, _, b1), (_, _, b2) in zip(fits_s, fits_s[1:]))
        slopes = [a for _, a, _ in fits_s]
        trend.append(f"{backend} ({threads} thr): slope a {'> 0' if grows_no else 'not > 0'} at every S "
                     f"(min {1000 * min(slopes):.2g}, max {1000 * max(slopes):.2g} us/point over S), intercept b "
                     f"{'rises' if grows_s else 'does not rise monotonically'} with S ({fits_s[0][2]:.1f} .. {fits_s[-1][2]:.1f} ms, "
                     f"S = {fits_s[0][0]:,} .. {fits_s[-1][0]:,})")
    row("E1 computational performance", "t_loop against S and N_o (Fig. 1, our linear fits of the medians)",
        "grows with both", "; ".join(trend) if trend else NOT_RUN)
    # The 5 Hz budget in the closed loop: every trial set's per-trial maximum planning time.
    cyc = [(v, name_of_set(t)) for t in res.trial_sets for v in per_trial_values(t, "planning_time_max_ms")]
    if cyc:
        worst = max(cyc)
        over = sum(1 for v, _ in cyc if v > 200.0)
        row("E1 computational performance", "closed-loop planning time per cycle vs t_max = 0.2 s (5 Hz)", "below t_max",
            f"{over} of {len(cyc)} trials had a cycle over 200 ms; slowest cycle {worst[0]:.0f} ms ({worst[1]}); "
            f"median of the per-trial p99 {float(np.median([v for t in res.trial_sets for v in per_trial_values(t, 'planning_time_p99_ms')])):.0f} ms")
    else:
        row("E1 computational performance", "closed-loop planning time per cycle vs t_max = 0.2 s (5 Hz)", "below t_max", NOT_RUN)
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
    ct = lambda t: metric(t, "cross_track_mean_m")  # noqa: E731
    hd = lambda t: metric(t, "heading_error_mean_deg")  # noqa: E731
    if uni1 and uni5:
        u1, u5 = uni1[0], uni5[0]
        row("E2 velocity sampling", "uniform 5,000 vs uniform 1,000 (cross-track / heading)", "lower errors with more samples",
            f"{fmt(ct(u5), 4)} vs {fmt(ct(u1), 4)} m / {fmt(hd(u5), 2)} vs {fmt(hd(u1), 2)} deg")
    else:
        row("E2 velocity sampling", "uniform 5,000 vs uniform 1,000 (cross-track / heading)", "lower errors with more samples", NOT_RUN)
    narrow = [t for t in adaptive if re.search(r"e10_f90_b00_s10", name_of_set(t))]
    if narrow and len(adaptive) > 1:
        t = narrow[0]
        r_ct = 1 + sum(1 for o in adaptive if (ct(o) or 1e9) < (ct(t) or 1e9))
        r_hd = 1 + sum(1 for o in adaptive if (hd(o) or 1e9) < (hd(t) or 1e9))
        row("E2 velocity sampling", "e_r 0.1, f_r 0.9, b_r 0, sigma 0.1 (little exploration): rank among the adaptive (1 = best)",
            "diminished performance", f"cross-track {r_ct} of {len(adaptive)}, heading {r_hd} of {len(adaptive)} "
            f"({fmt(ct(t), 4)} m, {fmt(hd(t), 2)} deg)")
    else:
        row("E2 velocity sampling", "e_r 0.1, f_r 0.9, b_r 0, sigma 0.1 (little exploration): rank among the adaptive (1 = best)",
            "diminished performance", NOT_RUN)
    def fb_tag(t):
        m = re.search(r"f\d+_b\d+", name_of_set(t))
        return m.group(0) if m else name_of_set(t)

    fb = sorted([t for t in adaptive if re.search(r"e50_f\d+_b\d+_s10", name_of_set(t))], key=name_of_set)
    if len(fb) > 1:
        row("E2 velocity sampling", "f_r / b_r varied at e_r 0.5, sigma 0.1 (cross-track / heading)", "no clear trend",
            "; ".join(f"{fb_tag(t)}: {fmt(ct(t), 4)} m / {fmt(hd(t), 2)} deg" for t in fb))
        if uni5:
            u = uni5[0]
            both = [t for t in fb if (ct(t) or 1e9) <= (ct(u) or 0) and (hd(t) or 1e9) <= (hd(u) or 0)]
            row("E2 velocity sampling", "all e_r 0.5, sigma 0.1 configurations vs uniform 5,000: lower in both metrics",
                "on par or better", f"{len(both)} of {len(fb)}")
    else:
        row("E2 velocity sampling", "f_r / b_r varied at e_r 0.5, sigma 0.1 (cross-track / heading)", "no clear trend", NOT_RUN)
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
        near = []
        for t in gaps:
            v = per_trial_values(t, "min_clearance_m")
            if v:
                near.append(f"w_head {head_of(t)}: {sum(1 for x in v if x < INFLATION_M)}/{len(v)} (min {min(v):.3f} m)")
        row("E5 slot gaps", f"trials whose body came closer than r_inf = {INFLATION_M} m to the walls (ground truth)",
            "occasionally (controller overshoot)", "; ".join(near) if near else NOT_RUN)
    else:
        row("E5 slot gaps", "45 deg gap passed", "all configurations", NOT_RUN)
        row("E5 slot gaps", "90 deg gap passed", "w_head 30 halts before it; lower w_head passes", NOT_RUN)
        row("E5 slot gaps", f"trials whose body came closer than r_inf = {INFLATION_M} m to the walls (ground truth)",
            "occasionally (controller overshoot)", NOT_RUN)
    # E6 (III-E): the configurations of e6_candidates (trial sets of e6_* scenarios, else sweep
    # configurations over them), matched on their Agile weights; w_face 10 unless a row says.
    cands = e6_candidates(res)
    with_logs = [c for c in cands if c["ts"] is not None]

    def e6_rate(off, clear, head=None, face=10.0, label_head=False):
        found = e6_match(cands, off, clear, head, face)
        if not found:
            return None
        if head is not None:
            found = found[:1]
        return "; ".join((f"w_head {num(c['head'])}: " if label_head or head is None else "") + rate_text(c["succ"], c["n"])
                         for c in found)

    def e6_row(what, paper, ours, others_off=None):
        if ours is None:
            ours = NOT_RUN
            if others_off is not None:
                others = [f"{c['label']}: {c['succ']}/{c['n']}" for c in cands if c["off"] == others_off]
                if others:
                    ours += f" with these weights (other {'off-centre' if others_off else 'centred'} runs: {'; '.join(others[:4])})"
        row("E6 Agile mode", what, paper, ours)

    off_sets = [c for c in with_logs if c["off"]]
    cen_sets = [c for c in with_logs if not c["off"]]
    if with_logs:
        parts = []
        for label, sets in (("off-centre", off_sets), ("centred", cen_sets)):
            tr = [recs for c in sets for _, recs, _ in trial_pairs(c["ts"]) if recs]
            if not tr:
                continue
            agile = sum(1 for recs in tr if any(str(r.get("mode")) == "agile" for r in recs))
            parts.append(f"{label}: {agile} of {len(tr)} trials (all weights)")
        e6_row("unknown box detected, Agile mode activated", "consistently (off-centre)", "; ".join(parts) or None)
    else:
        e6_row("unknown box detected, Agile mode activated", "consistently (off-centre)", None)
    e6_row("off-centre: success, w_clear 1, w_head 30", "72.2 % (w_head not stated: the Standard 30 assumed)",
           e6_rate(True, 1, 30), True)
    e6_row("off-centre: success, w_clear 1, w_head 0", "79.3 %", e6_rate(True, 1, 0), True)
    e6_row("off-centre: success, w_clear 2 (beyond 1)", "lower than at w_clear 1", e6_rate(True, 2, None), True)
    e6_row("off-centre: success, w_clear 5", "0 %", e6_rate(True, 5, None), True)
    sep = sorted([c for c in e6_match(cands, True, head=0) if c["clear"] is not None and c["trials"]], key=lambda c: float(c["clear"]))
    if sep:
        txt = []
        for c in sep:
            v = [float(tr["metrics"]["min_clearance_m"]) for tr in c["trials"] if "min_clearance_m" in tr.get("metrics", {})]
            if v:
                txt.append(f"{num(c['clear'])}: {float(np.median(v)):.2f} m ({c['succ']}/{c['n']} successful)")
        e6_row("off-centre: separation from the box against w_clear (w_head 0; median min clearance)",
               "larger with higher w_clear", "w_clear " + ", ".join(txt) if txt else None)
    else:
        e6_row("off-centre: separation from the box against w_clear (w_head 0; median min clearance)", "larger with higher w_clear", None)
    hi = [c for c in e6_match(cands, True) if c["clear"] is not None and float(c["clear"]) >= 1.0]
    if hi:
        outc = {}
        for c in hi:
            for tr in c["trials"]:
                if tr.get("outcome") != "success":
                    outc[tr.get("outcome", "?")] = outc.get(tr.get("outcome", "?"), 0) + 1
        n_all = sum(c["n"] for c in hi)
        e6_row("off-centre: how the trials with w_clear >= 1 fail", "stall or timeout (excessive repulsion)",
               f"{sum(outc.values())} of {n_all} failed: " + (", ".join(f"{k} {v}" for k, v in sorted(outc.items())) or "none"))
    else:
        e6_row("off-centre: how the trials with w_clear >= 1 fail", "stall or timeout (excessive repulsion)", None)
    e6_row("centred: success, w_clear 1, w_head 0", "41.4 %", e6_rate(False, 1, 0), False)
    big = [e6_rate(False, c, None) for c in (2, 5)]
    e6_row("centred: success, w_clear 2 and 5", "failure (consistently)",
           "; ".join(f"w_clear {c}: {b}" for c, b in zip((2, 5), big) if b) or None, False)
    if cen_sets:
        plus = minus = 0
        for c in cen_sets:
            for r, recs, sc in trial_pairs(c["ts"]):
                if r.get("outcome") == "success":
                    side, _ = passes_box(recs, box_of(sc))
                    plus += side > 0
                    minus += side < 0
        e6_row("centred: side of the successful avoidances (all weights)",
               "predominantly one side (+x in the paper's frame; initial orientation)",
               f"+y (left of the path): {plus}, -y (right): {minus} (our path runs along +x)")
    else:
        e6_row("centred: side of the successful avoidances (all weights)",
               "predominantly one side (+x in the paper's frame; initial orientation)", None)
    shipped = {True: None, False: None}
    for c in with_logs:
        if c["label"] in ("e6_offcentre", "e6_centred"):
            shipped[c["off"]] = c
    face_sets = []
    if shipped[True] is not None:
        s = shipped[True]
        face_sets = sorted([c for c in e6_match(cands, True, s["clear"], s["head"], face=None)
                            if c["ts"] is not None and c["face"] is not None], key=lambda c: float(c["face"]))
    if len({float(c["face"]) for c in face_sets}) > 1:
        uniq = {}
        for c in face_sets:
            uniq.setdefault(float(c["face"]), c)
        txt, late = [], []
        for f, c in sorted(uniq.items()):
            txt.append(f"w_face {f:g}: {rate_text(c['succ'], c['n'])}")
            secs = [a for r, recs, sc in trial_pairs(c["ts"]) for _, a in [passes_box(recs, box_of(sc))] if a is not None]
            late.append(f"w_face {f:g}: {np.mean(secs):.1f} s" if secs else f"w_face {f:g}: n/a")
        e6_row(f"off-centre: success against w_face (w_clear {num(shipped[True]['clear'])}, w_head {num(shipped[True]['head'])})",
               "no significant effect (w_face 10 sufficient)", "; ".join(txt))
        means = [float(x.split(": ")[1].split(" ")[0]) for x in late if not x.endswith("n/a")]
        note = (" (equal: our Agile switch also needs an O_u point within agile_trigger_radius_m of the vehicle, "
                "which ends Agile mode whatever w_face; docs/experiments.md)" if len(means) > 1 and max(means) - min(means) < 0.3 else "")
        e6_row("off-centre: Agile time after passing the box against w_face (mean)", "longer with higher w_face", "; ".join(late) + note)
    else:
        e6_row("off-centre: success against w_face", "no significant effect (w_face 10 sufficient)", None)
        e6_row("off-centre: Agile time after passing the box against w_face (mean)", "longer with higher w_face", None)
    for off in (True, False):
        s = shipped[off]
        what = f"{'off-centre' if off else 'centred'}: success with our shipped Agile weights"
        paper = "(not in the paper: w_clear 1 is its best)"
        if s is None:
            e6_row(what, paper, None)
            continue
        txt = f"{rate_text(s['succ'], s['n'])} at w_clear {num(s['clear'])}, w_head {num(s['head'])} ({s['label']})"
        o = s["ts"]["data"].get("outcomes", {})
        if s["succ"] < s["n"]:
            txt += "; failures: " + ", ".join(f"{k} {v}" for k, v in o.items() if k != "success" and v)
        e6_row(what, paper, txt)
    for off in (True, False):
        s = shipped[off]
        if s is None:
            continue
        h30 = e6_match(cands, off, s["clear"], 30)
        h0 = e6_match(cands, off, s["clear"], 0)
        if h30 and h0 and not same(s["head"], 30):
            e6_row(f"{'off-centre' if off else 'centred'}: w_head 0 vs 30 at our w_clear {num(s['clear'])}",
                   "w_head 0 better (79.3 vs 72.2 % off-centre, w_clear 1)",
                   f"w_head 0: {rate_text(h0[0]['succ'], h0[0]['n'])}; w_head 30: {rate_text(h30[0]['succ'], h30[0]['n'])}")
    # E7 (III-F): trial sets of e7_* scenarios ("static" in the name: the blocked first
    # candidate; "path": evasion during path following), e8_* (beyond the paper).
    def evasion_stats(t):
        st = {"n": 0, "evaded": 0, "blocked_first": 0, "labels": {}, "aborts": 0, "returned": 0, "contact": 0,
              "success": 0, "clear": []}
        for r, recs, _ in trial_pairs(t):
            st["n"] += 1
            f = evasion_facts(recs)
            st["evaded"] += f["evasions"] > 0
            st["blocked_first"] += bool(f["first_blocked"]) and (f["first_chosen"] or 0) > 0
            if f["first_label"]:
                st["labels"][f["first_label"]] = st["labels"].get(f["first_label"], 0) + 1
            st["aborts"] += f["aborts"] > 0
            st["returned"] += f["returned"] > 0
            st["contact"] += r.get("outcome") == "collision"
            st["success"] += r.get("outcome") == "success"
            v = r.get("metrics", {}).get("min_clearance_m")
            if isinstance(v, (int, float)):
                st["clear"].append(float(v))
        return st

    def clr(st):
        return f"min clearance {float(np.median(st['clear'])):.2f} m (median)" if st["clear"] else "min clearance n/a"

    e7 = res.sets_named(r"^e7_")
    e7_static = [t for t in e7 if "static" in name_of_set(t)]
    e7_path = [t for t in e7 if "path" in name_of_set(t)]
    if e7_static:
        t = e7_static[0]
        st = evasion_stats(t)
        common = max(st["labels"].items(), key=lambda kv: kv[1])[0] if st["labels"] else "?"
        row("E7 evasion, static obstacles", "first evasion candidate blocked by the static map, a rotated one flown",
            "yes (Fig. 13)", f"{st['blocked_first']} of {st['n']} trials (most often {common}); evaded in {st['evaded']}")
        row("E7 evasion, static obstacles", "collision-free direction found and flown, no contact", "all trials",
            f"{st['evaded'] - st['aborts']} of {st['n']} trials evaded without an abort; contacts: {st['contact']}; {clr(st)} "
            f"({ours_trials(t)})")
    else:
        row("E7 evasion, static obstacles", "first evasion candidate blocked by the static map, a rotated one flown", "yes (Fig. 13)", NOT_RUN)
        row("E7 evasion, static obstacles", "collision-free direction found and flown, no contact", "all trials", NOT_RUN)
    if e7_path:
        t = e7_path[0]
        st = evasion_stats(t)
        row("E7 evasion during path following", "threat pre-empts the 6D-DWA, avoided without contact", "all trials",
            f"evaded in {st['evaded']} of {st['n']} trials; contacts: {st['contact']}; {clr(st)}")
        row("E7 evasion during path following", "control back to the 6D-DWA, path resumed to its end", "all trials",
            f"back to path following in {st['returned']} of {st['n']}; goal reached in {st['success']} of {st['n']}")
    else:
        row("E7 evasion during path following", "threat pre-empts the 6D-DWA, avoided without contact", "all trials", NOT_RUN)
        row("E7 evasion during path following", "control back to the 6D-DWA, path resumed to its end", "all trials", NOT_RUN)
    for t in [t for t in e7 if t not in e7_static and t not in e7_path]:
        st = evasion_stats(t)
        row("E7 evasion", f"{name_of_set(t)}: evaded without contact, goal reached", "all trials",
            f"evaded in {st['evaded']} of {st['n']}; contacts {st['contact']}; {ours_trials(t)}")
    e8 = res.sets_named(r"^e8_")
    for t in e8:
        st = evasion_stats(t)
        row("E8 tracked threat (beyond the paper)", "threat from the camera's clusters and Kalman tracks, evaded",
            "future work (paper: artificial threat messages)",
            f"evaded in {st['evaded']} of {st['n']} trials; contacts: {st['contact']}; {ours_trials(t)}; {clr(st)}")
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
    e6c = e6_candidates(res)
    if any(c["n"] for c in e6c):
        plot_e6_success(e6c, out("e6_agile_success.png"))
    if any(c["ts"] is not None for c in e6c):
        plot_e6_trajectories(e6c, out("e6_trajectories_wclear.png"))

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
