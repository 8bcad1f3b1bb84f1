"""The report's plots (matplotlib, Agg): trajectories, E1 bench, E2 sampling, E3 weights, success
rates, E6."""

import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from common import EXTRA_COLOURS, MODE_COLOURS, NOT_RUN, metric, name_of_set, per_trial_values, sem, wilson
from facts import bench_groups, bench_points, box_of, e6_match, first_evasion, own_fit
from load import trial_pairs
from stl import box_corners, entry_triangles, hull2d, quat_matrix, section_segments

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
        segs = section_segments(entry_triangles(m), cut, level)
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


