#!/usr/bin/python3
"""The issue-20 calibration study's table, plot and verdicts (scripts/calibrate.sh OUT).

    /usr/bin/python3 tools/calibration_table.py OUT [--md FILE] [--png FILE]

Reads OUT/e6/FACTOR/{offcentre,centred}_cC_hH/trials.json and OUT/e5/FACTOR/gaps_hH/ (the
trials' logs, for the gap passes). Prints (and writes to --md, default OUT/calibration.md):
  - E6: per factor, the successes of each of the paper's 12 sets (w_clear 1, 2, 5 x w_head 0,
    30; off-centre and centred) and, for each of the paper's E6 figures, "in" when it lies in
    our 95 % Wilson interval, else how far (percentage points) it lies below or above it (a
    figure given for both w_head is compared with the two sets pooled);
  - the factors ranked by how many of the paper's figures fall inside our intervals (then by
    the summed distance);
  - E5 gaps: per factor and w_head, the trials that passed the 45 deg and the 90 deg gap.
The plot (--png, default OUT/calibration.png): success against each factor's values for the
three sets with non-zero paper figures, with the paper's figures as horizontal lines.
"""
import argparse
import json
import math
import os
import sys

# The paper's E6 figures (section III-E; tools/report/paper_figures.json): (geometry, w_clear,
# w_head or None = both, percent).
PAPER_E6 = [
    ("offcentre", 1, 30, 72.2),
    ("offcentre", 1, 0, 79.3),
    ("offcentre", 5, None, 0.0),
    ("centred", 1, 0, 41.4),
    ("centred", 2, None, 0.0),
    ("centred", 5, None, 0.0),
]
GAP_WALLS_X = (3.0, 7.0)  # `omnidwa make-world gaps` (tools/report/common.py)
# Factor groups for the plot: prefix -> (axis label, the baseline's value)
GROUPS = [("ou_voxel_", "O_u voxel [m]", 0.1), ("rfield_", "r_field [m]", 2.0), ("cam_", "camera width [px]", 80.0),
          ("range_", "camera range [m]", 5.0), ("ang_", "angular limits x", 1.0), ("horizon_", "horizon [s]", 1.0)]


def wilson(k, n, z=1.959963984540054):
    if n == 0:
        return 0.0, 1.0
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def load_e6(out):
    res = {}  # factor -> (geo, c, h) -> (k, n)
    root = os.path.join(out, "e6")
    for factor in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        for d in os.listdir(os.path.join(root, factor)):
            f = os.path.join(root, factor, d, "trials.json")
            if not os.path.isfile(f):
                continue
            try:
                geo, c, h = d.split("_")
                with open(f, encoding="utf-8") as fh:
                    t = json.load(fh)
                k, n = int(t["successes"]), int(t["trials"])
                key = (geo, int(c[1:]), int(h[1:]))
            except (ValueError, KeyError, TypeError) as e:
                sys.exit(f"calibration_table: {f}: not a set of scripts/calibrate.sh "
                         f"(folder GEO_cC_hH with trials.json holding successes and trials): {e}")
            if not 0 <= k <= n:
                sys.exit(f"calibration_table: {f}: successes {k} outside [0, trials {n}]")
            res.setdefault(factor, {})[key] = (k, n)
    return res


def verdict(cells, geo, c, h, pct):
    """(text, inside, distance in pp) of one paper figure against our pooled interval."""
    keys = [(geo, c, hh) for hh in ((0, 30) if h is None else (h,))]
    if any(k not in cells for k in keys):
        return "-", None, None
    k = sum(cells[x][0] for x in keys)
    n = sum(cells[x][1] for x in keys)
    lo, hi = wilson(k, n)
    p = pct / 100
    if lo - 1e-12 <= p <= hi + 1e-12:
        return "in", True, 0.0
    dist = 100 * (lo - p if p < lo else p - hi)
    # The paper's figure lies this far below / above our interval.
    return f"{dist:.1f} pp {'below' if p < lo else 'above'}", False, dist


def max_x(log):
    mx = None
    for line in open(log):
        r = json.loads(line)
        if "pose" in r:
            x = r["pose"]["p"][0]
            mx = x if mx is None else max(mx, x)
    return mx


def load_e5(out):
    res = {}  # factor -> head -> (n45, n90, n)
    root = os.path.join(out, "e5")
    for factor in sorted(os.listdir(root)) if os.path.isdir(root) else []:
        for d in os.listdir(os.path.join(root, factor)):
            base = os.path.join(root, factor, d)
            if not os.path.isfile(os.path.join(base, "trials.json")):
                continue
            n1 = n2 = n = 0
            for t in sorted(os.listdir(base)):
                log = os.path.join(base, t, "log.jsonl")
                if t.startswith("trial_") and os.path.isfile(log):
                    mx = max_x(log)
                    if mx is None:
                        continue
                    n += 1
                    n1 += mx > GAP_WALLS_X[0] + 0.3
                    n2 += mx > GAP_WALLS_X[1] + 0.3
            res.setdefault(factor, {})[int(d.split("_h")[1])] = (n1, n2, n)
    return res


def factor_value(factor, prefix):
    v = factor[len(prefix):]
    return float(v.split("x")[0])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--md")
    ap.add_argument("--png")
    a = ap.parse_args()
    e6, e5 = load_e6(a.out), load_e5(a.out)
    if not e6 and not e5:
        sys.exit(f"calibration_table: no results under {a.out}/e6 or {a.out}/e5 (run scripts/calibrate.sh {a.out})")
    lines = []
    order = ["base"] + sorted(f for f in e6 if f != "base")
    if e6:
        sets = [(g, c, h) for g in ("offcentre", "centred") for c in (1, 2, 5) for h in (0, 30)]
        lines.append("| factor | " + " | ".join(f"{'off' if g == 'offcentre' else 'cen'} c{c} h{h}" for g, c, h in sets) +
                     " | " + " | ".join(f"paper {'off' if g == 'offcentre' else 'cen'} c{c}{'' if h is None else f' h{h}'} {p:g} %"
                                        for g, c, h, p in PAPER_E6) + " | inside |")
        lines.append("| --- " * (1 + len(sets) + len(PAPER_E6) + 1) + "|")
        ranking = []
        for f in order:
            if f not in e6:
                continue
            cells = e6[f]
            row = [f"{cells[s][0]}/{cells[s][1]}" if s in cells else "-" for s in sets]
            vs = [verdict(cells, *p) for p in PAPER_E6]
            inside = sum(1 for v in vs if v[1])
            dist = sum(v[2] for v in vs if v[2] is not None)
            ranking.append((inside, -dist, f))
            lines.append(f"| {f} | " + " | ".join(row) + " | " + " | ".join(v[0] for v in vs) + f" | {inside}/{len(vs)} |")
        lines.append("")
        lines.append("Ranked by the paper's E6 figures inside our 95 % Wilson intervals (then by the summed distance):")
        lines.append("")
        for inside, negd, f in sorted(ranking, reverse=True):
            lines.append(f"- {f}: {inside}/{len(PAPER_E6)} inside, {-negd:.0f} pp outside in total")
        lines.append("")
    if e5:
        lines.append("| factor | w_head 30: 45 deg / 90 deg | w_head 10: 45 / 90 | w_head 5: 45 / 90 |")
        lines.append("| --- | --- | --- | --- |")
        for f in ["base"] + sorted(x for x in e5 if x != "base"):
            if f not in e5:
                continue
            cells = []
            for h in (30, 10, 5):
                n1, n2, n = e5[f].get(h, (0, 0, 0))
                cells.append(f"{n1}/{n} / {n2}/{n}" if n else "-")
            lines.append(f"| {f} | " + " | ".join(cells) + " |")
        lines.append("")
        lines.append("Paper: every configuration passes the 45 deg gap; w_head 30 halts before the 90 deg gap, lower w_head pass it.")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    with open(a.md or os.path.join(a.out, "calibration.md"), "w") as fh:
        fh.write(text)
    if e6:
        plot(e6, a.png or os.path.join(a.out, "calibration.png"))


def plot(e6, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    series = [(("offcentre", 1, 30), 72.2, "tab:orange", "off-centre, w_clear 1, w_head 30"),
              (("offcentre", 1, 0), 79.3, "tab:blue", "off-centre, w_clear 1, w_head 0"),
              (("centred", 1, 0), 41.4, "tab:green", "centred, w_clear 1, w_head 0")]
    fig, axes = plt.subplots(2, 3, figsize=(15, 8.5), sharey=True)
    for ax, (prefix, label, base_v) in zip(axes.flat, GROUPS):
        facs = [("base", base_v)] + [(f, factor_value(f, prefix)) for f in e6 if f.startswith(prefix) and "+" not in f]
        facs = sorted((f, v) for f, v in facs if f in e6)
        facs.sort(key=lambda fv: fv[1])
        for key, paper, col, name in series:
            xs, ys, lo, hi = [], [], [], []
            for f, v in facs:
                if key not in e6[f]:
                    continue
                k, n = e6[f][key]
                w = wilson(k, n)
                xs.append(v), ys.append(100 * k / n), lo.append(max(0.0, 100 * (k / n - w[0]))), hi.append(max(0.0, 100 * (w[1] - k / n)))
            ax.errorbar(xs, ys, yerr=[lo, hi], color=col, marker="o", capsize=3, label=name)
            ax.axhline(paper, color=col, ls=":", lw=1)
        ax.set_xlabel(label + f" (ours: {base_v:g})")
        ax.set_ylim(-5, 105)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("E6 success [%] (95 % Wilson)")
    axes[1][0].set_ylabel("E6 success [%] (95 % Wilson)")
    axes[0][0].legend(fontsize=8, loc="best")
    fig.suptitle("E6 at the paper's Agile weights, one unstated setting at a time (dotted: the paper's figures)")
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print(f"plot: {png}")


if __name__ == "__main__":
    main()
