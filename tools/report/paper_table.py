"""The paper-vs-ours table: one row per claim of the paper's section III. The paper's side of
every row (experiment, what is compared, the paper's figure) is in paper_figures.json, keyed by
the row's name; this file computes our side. Experiments are recognised by the scenario's
recorded `experiment` and `labels` (trials.json / summary.json / scenario.json) and by its
recorded config (sampler, weights), never by its name."""

import json
import os

import numpy as np

from common import NOT_RUN, fmt, metric, name_of_set, per_trial_values
from facts import (INFLATION_M, bench_groups, bench_points, box_of, e6_candidates, e6_match, evasion_facts, gap_passes,
                   num, ours_trials, own_fit, passes_box, rate_text, same)
from load import is_faithful, labels_of, recorded, trial_pairs


def ratios(ts):
    """(e_r, f_r, b_r, sigma) of the set's sampler as recorded (None where not recorded)."""
    return tuple(recorded(ts, "planner", k) for k in ("exploration_ratio", "focused_ratio", "boundary_ratio", "focused_sigma"))


FIGURES_FILE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "paper_figures.json")


def paper_figures(path=FIGURES_FILE):
    """{row key: {experiment, what, paper}} from paper_figures.json."""
    with open(path, "r", encoding="utf-8") as f:
        return json.load(f)["rows"]


def table_rows(res, figures=None):
    """[(experiment, what, paper, ours)] in table order."""
    figures = paper_figures() if figures is None else figures
    rows = []
    cands = []

    def row(key, ours, others_off=None, **what_args):
        """One row: the paper's side from figures[key] (`what` formatted with what_args), ours;
        ours None: not run (for E6 with the other configurations of that geometry, if any)."""
        f = figures[key]
        if ours is None:
            ours = NOT_RUN
            if others_off is not None:
                others = [f"{c['label']}: {c['succ']}/{c['n']}" for c in cands if c["off"] == others_off]
                if others:
                    ours += f" with these weights (other {'off-centre' if others_off else 'centred'} runs: {'; '.join(others[:4])})"
        rows.append((f["experiment"], f["what"].format(**what_args) if what_args else f["what"], f["paper"], ours))

    # E1
    pts, fits = bench_points(res.bench) if res.bench is not None else ([], [])
    if res.bench is None:
        row("e1.crossing", NOT_RUN)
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
        row("e1.crossing", "; ".join(found) if found else "no S = 20,000 fit in bench.json")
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
    row("e1.trend", "; ".join(trend) if trend else NOT_RUN)
    # The 5 Hz budget in the closed loop: every trial set's per-trial maximum planning time.
    cyc = [(v, name_of_set(t)) for t in res.trial_sets for v in per_trial_values(t, "planning_time_max_ms")]
    if cyc:
        worst = max(cyc)
        over = sum(1 for v, _ in cyc if v > 200.0)
        row("e1.closed_loop", f"{over} of {len(cyc)} trials had a cycle over 200 ms; slowest cycle {worst[0]:.0f} ms ({worst[1]}); "
            f"median of the per-trial p99 {float(np.median([v for t in res.trial_sets for v in per_trial_values(t, 'planning_time_p99_ms')])):.0f} ms")
    else:
        row("e1.closed_loop", NOT_RUN)
    # E2
    # E2: the sampler as recorded (scenario.json: planner.sampler, samples and the ratios)
    e2 = res.sets_of("e2")
    uni1 = [t for t in e2 if recorded(t, "planner", "sampler") == "uniform" and recorded(t, "planner", "samples") == 1000]
    uni5 = [t for t in e2 if recorded(t, "planner", "sampler") == "uniform" and recorded(t, "planner", "samples") == 5000]
    adaptive = [t for t in e2 if recorded(t, "planner", "sampler") == "adaptive"]
    if not uni1 or not adaptive:
        row("e2.adaptive_vs_uniform1000", NOT_RUN)
    else:
        u = uni1[0]
        better = [t for t in adaptive if (metric(t, "cross_track_mean_m") or 1e9) < (metric(u, "cross_track_mean_m") or 0)
                  and (metric(t, "heading_error_mean_deg") or 1e9) < (metric(u, "heading_error_mean_deg") or 0)]
        row("e2.adaptive_vs_uniform1000", f"{len(better)} of {len(adaptive)}")
    ct = lambda t: metric(t, "cross_track_mean_m")  # noqa: E731
    hd = lambda t: metric(t, "heading_error_mean_deg")  # noqa: E731
    if uni1 and uni5:
        u1, u5 = uni1[0], uni5[0]
        row("e2.uniform5000_vs_1000", f"{fmt(ct(u5), 4)} vs {fmt(ct(u1), 4)} m / {fmt(hd(u5), 2)} vs {fmt(hd(u1), 2)} deg")
    else:
        row("e2.uniform5000_vs_1000", NOT_RUN)
    narrow = [t for t in adaptive if ratios(t) == (0.1, 0.9, 0.0, 0.1)]
    if narrow and len(adaptive) > 1:
        t = narrow[0]
        r_ct = 1 + sum(1 for o in adaptive if (ct(o) or 1e9) < (ct(t) or 1e9))
        r_hd = 1 + sum(1 for o in adaptive if (hd(o) or 1e9) < (hd(t) or 1e9))
        row("e2.little_exploration", f"cross-track {r_ct} of {len(adaptive)}, heading {r_hd} of {len(adaptive)} "
            f"({fmt(ct(t), 4)} m, {fmt(hd(t), 2)} deg)")
    else:
        row("e2.little_exploration", NOT_RUN)
    def fb_tag(t):
        r = ratios(t)
        return f"f{round(100 * r[1]):02d}_b{round(100 * r[2]):02d}" if None not in r else name_of_set(t)

    fb = sorted([t for t in adaptive if ratios(t)[0] == 0.5 and ratios(t)[3] == 0.1], key=name_of_set)
    if len(fb) > 1:
        row("e2.fb_varied", "; ".join(f"{fb_tag(t)}: {fmt(ct(t), 4)} m / {fmt(hd(t), 2)} deg" for t in fb))
        if uni5:
            u = uni5[0]
            both = [t for t in fb if (ct(t) or 1e9) <= (ct(u) or 0) and (hd(t) or 1e9) <= (hd(u) or 0)]
            row("e2.e50_all_vs_uniform5000", f"{len(both)} of {len(fb)}")
    else:
        row("e2.fb_varied", NOT_RUN)
    chosen = [t for t in adaptive if ratios(t) == (0.5, 0.25, 0.25, 0.1)]
    if not chosen or not uni5:
        row("e2.chosen_vs_uniform5000", NOT_RUN)
    else:
        c, u = chosen[0], uni5[0]
        row("e2.chosen_vs_uniform5000", f"{fmt(metric(c, 'cross_track_mean_m'), 4)} vs {fmt(metric(u, 'cross_track_mean_m'), 4)} m / "
            f"{fmt(metric(c, 'heading_error_mean_deg'), 2)} vs {fmt(metric(u, 'heading_error_mean_deg'), 2)} deg")
    # E3
    complete = [(p, d) for p, d in res.sweeps if d.get("complete")]
    if not complete:
        for key in ("e3.goal", "e3.head"):
            row(key, NOT_RUN)
    else:
        for term in ("goal", "head", "look"):
            parts = []
            for p, d in complete:
                for rk in d.get("rankings", []):
                    v = rk.get("top_relative_percent", {}).get("standard", {}).get(term)
                    parts.append(f"{fmt(v, 1)} % ({rk.get('grading', {}).get('name')}, {d.get('configs_present')} configs)")
            row(f"e3.{term}", "; ".join(parts))
    # E4
    e4 = res.experiment_sets("e4")
    for key, m, unit, dg in (("e4.cross_track", "cross_track_mean_m", " m", 3),
                             ("e4.heading", "heading_error_mean_deg", " deg", 1),
                             ("e4.lookahead", "lookahead_error_mean_deg", " deg", 1)):
        if e4:
            t = e4[0]
            ours = f"{fmt(metric(t, m), dg, unit)} (mean of {t['data'].get('trials')} trial(s), {ours_trials(t)})"
        else:
            ours = NOT_RUN
        row(key, ours)
    # E5
    wall = res.experiment_sets("e5", obstacle="wall")
    if wall:
        t = wall[0]
        o = t["data"].get("outcomes", {})
        row("e5.wall", f"{o.get('collision', 0)} collisions in {t['data'].get('trials')} trials; halted in front: "
            f"{o.get('stalled', 0) + o.get('timeout', 0) + o.get('blocked', 0)}; min clearance {fmt(metric(t, 'min_clearance_m', 'median'), 3, ' m')} (median)")
    else:
        row("e5.wall", NOT_RUN)
    det = res.experiment_sets("e5", obstacle="detour")
    if det:
        t = det[0]
        row("e5.detour", f"{ours_trials(t)}; max cross-track {fmt(metric(t, 'cross_track_max_m'), 2, ' m')}, "
            f"mean {fmt(metric(t, 'cross_track_mean_m'), 3, ' m')}; min clearance {fmt(metric(t, 'min_clearance_m'), 3, ' m')}")
    else:
        row("e5.detour", NOT_RUN)
    # The faithful sets only: those flown with the `paper` profile or the shipped defaults have
    # their own table (profile_table.py).
    gaps = [t for t in res.experiment_sets("e5", obstacle="gaps") if is_faithful(t.get("profile"))]
    if gaps:
        def head_of(t):  # the recorded Standard w_head
            h = recorded(t, "planner", "weights", "standard", "head")
            return int(h) if isinstance(h, (int, float)) else -1
        gaps = sorted(gaps, key=head_of, reverse=True)
        first, second = [], []
        for t in gaps:
            n1, n2, n = gap_passes(t)
            if n == 0:
                n = t["data"].get("trials", 0)
                n1 = n2 = t["data"].get("successes", 0)
            first.append(f"w_head {head_of(t)}: {n1}/{n}")
            second.append(f"w_head {head_of(t)}: {n2}/{n} ({ours_trials(t)})")
        row("e5.gap45", "; ".join(first))
        row("e5.gap90", "; ".join(second))
        near = []
        for t in gaps:
            v = per_trial_values(t, "min_clearance_m")
            if v:
                near.append(f"w_head {head_of(t)}: {sum(1 for x in v if x < INFLATION_M)}/{len(v)} (min {min(v):.3f} m)")
        row("e5.gaps_near", "; ".join(near) if near else NOT_RUN, inflation_m=INFLATION_M)
    else:
        row("e5.gap45", NOT_RUN)
        row("e5.gap90", NOT_RUN)
        row("e5.gaps_near", NOT_RUN, inflation_m=INFLATION_M)
    # E6 (III-E): the configurations of e6_candidates (trial sets of e6_* scenarios, else sweep
    # configurations over them), matched on their Agile weights; w_face 10 unless a row says.
    cands[:] = [c for c in e6_candidates(res) if is_faithful(c["profile"])]
    with_logs = [c for c in cands if c["ts"] is not None]

    def e6_rate(off, clear, head=None, face=10.0, label_head=False):
        found = e6_match(cands, off, clear, head, face)
        if not found:
            return None
        if head is not None:
            found = found[:1]
        return "; ".join((f"w_head {num(c['head'])}: " if label_head or head is None else "") + rate_text(c["succ"], c["n"])
                         for c in found)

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
        row("e6.agile_activated", "; ".join(parts) or None)
    else:
        row("e6.agile_activated", None)
    row("e6.off_clear1_head30", e6_rate(True, 1, 30), True)
    row("e6.off_clear1_head0", e6_rate(True, 1, 0), True)
    row("e6.off_clear2", e6_rate(True, 2, None), True)
    row("e6.off_clear5", e6_rate(True, 5, None), True)
    sep = sorted([c for c in e6_match(cands, True, head=0) if c["clear"] is not None and c["trials"]], key=lambda c: float(c["clear"]))
    if sep:
        txt = []
        for c in sep:
            v = [float(tr["metrics"]["min_clearance_m"]) for tr in c["trials"] if "min_clearance_m" in tr.get("metrics", {})]
            if v:
                txt.append(f"{num(c['clear'])}: {float(np.median(v)):.2f} m ({c['succ']}/{c['n']} successful)")
        row("e6.off_separation", "w_clear " + ", ".join(txt) if txt else None)
    else:
        row("e6.off_separation", None)
    hi = [c for c in e6_match(cands, True) if c["clear"] is not None and float(c["clear"]) >= 1.0]
    if hi:
        outc = {}
        for c in hi:
            for tr in c["trials"]:
                if tr.get("outcome") != "success":
                    outc[tr.get("outcome", "?")] = outc.get(tr.get("outcome", "?"), 0) + 1
        n_all = sum(c["n"] for c in hi)
        row("e6.off_failures", f"{sum(outc.values())} of {n_all} failed: " + (", ".join(f"{k} {v}" for k, v in sorted(outc.items())) or "none"))
    else:
        row("e6.off_failures", None)
    row("e6.cen_clear1_head0", e6_rate(False, 1, 0), False)
    big = [e6_rate(False, c, None) for c in (2, 5)]
    row("e6.cen_clear2_5", "; ".join(f"w_clear {c}: {b}" for c, b in zip((2, 5), big) if b) or None, False)
    if cen_sets:
        plus = minus = 0
        for c in cen_sets:
            for r, recs, sc in trial_pairs(c["ts"]):
                if r.get("outcome") == "success":
                    side, _ = passes_box(recs, box_of(sc))
                    plus += side > 0
                    minus += side < 0
        row("e6.cen_side", f"+y (left of the path): {plus}, -y (right): {minus} (our path runs along +x)")
    else:
        row("e6.cen_side", None)
    shipped = {True: None, False: None}
    for c in with_logs:
        if c["shipped"]:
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
        row("e6.off_face", "; ".join(txt), clear=num(shipped[True]['clear']), head=num(shipped[True]['head']))
        means = [float(x.split(": ")[1].split(" ")[0]) for x in late if not x.endswith("n/a")]
        note = (" (equal: our Agile switch also needs an O_u point within agile_trigger_radius_m of the vehicle, "
                "which ends Agile mode whatever w_face; docs/experiments.md)" if len(means) > 1 and max(means) - min(means) < 0.3 else "")
        row("e6.off_face_agile_time", "; ".join(late) + note)
    else:
        row("e6.off_face_not_run", None)
        row("e6.off_face_agile_time", None)
    for off in (True, False):
        s = shipped[off]
        geometry = "off-centre" if off else "centred"
        if s is None:
            row("e6.shipped", None, geometry=geometry)
            continue
        txt = f"{rate_text(s['succ'], s['n'])} at w_clear {num(s['clear'])}, w_head {num(s['head'])} ({s['label']})"
        o = s["ts"]["data"].get("outcomes", {})
        if s["succ"] < s["n"]:
            txt += "; failures: " + ", ".join(f"{k} {v}" for k, v in o.items() if k != "success" and v)
        row("e6.shipped", txt, geometry=geometry)
    for off in (True, False):
        s = shipped[off]
        if s is None:
            continue
        h30 = e6_match(cands, off, s["clear"], 30)
        h0 = e6_match(cands, off, s["clear"], 0)
        if h30 and h0 and not same(s["head"], 30):
            row("e6.head0_vs_head30",
                f"w_head 0: {rate_text(h0[0]['succ'], h0[0]['n'])}; w_head 30: {rate_text(h30[0]['succ'], h30[0]['n'])}",
                geometry="off-centre" if off else "centred", clear=num(s['clear']))
    # E7 (III-F): trial sets of experiment e7 (labels.case static: the blocked first candidate;
    # path: evasion during path following), e8 (beyond the paper).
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

    e7 = res.sets_of("e7")
    e7_static = [t for t in e7 if labels_of(t).get("case") == "static"]
    e7_path = [t for t in e7 if labels_of(t).get("case") == "path"]
    if e7_static:
        t = e7_static[0]
        st = evasion_stats(t)
        common = max(st["labels"].items(), key=lambda kv: kv[1])[0] if st["labels"] else "?"
        row("e7.static_first_blocked", f"{st['blocked_first']} of {st['n']} trials (most often {common}); evaded in {st['evaded']}")
        row("e7.static_no_contact", f"{st['evaded'] - st['aborts']} of {st['n']} trials evaded without an abort; contacts: {st['contact']}; {clr(st)} "
            f"({ours_trials(t)})")
    else:
        row("e7.static_first_blocked", NOT_RUN)
        row("e7.static_no_contact", NOT_RUN)
    if e7_path:
        t = e7_path[0]
        st = evasion_stats(t)
        row("e7.path_preempts", f"evaded in {st['evaded']} of {st['n']} trials; contacts: {st['contact']}; {clr(st)}")
        row("e7.path_resumed", f"back to path following in {st['returned']} of {st['n']}; goal reached in {st['success']} of {st['n']}")
    else:
        row("e7.path_preempts", NOT_RUN)
        row("e7.path_resumed", NOT_RUN)
    for t in [t for t in e7 if t not in e7_static and t not in e7_path]:
        st = evasion_stats(t)
        row("e7.other", f"evaded in {st['evaded']} of {st['n']}; contacts {st['contact']}; {ours_trials(t)}",
            scenario=name_of_set(t))
    e8 = res.sets_of("e8")
    for t in e8:
        st = evasion_stats(t)
        row("e8.tracked", f"evaded in {st['evaded']} of {st['n']} trials; contacts: {st['contact']}; {ours_trials(t)}; {clr(st)}")
    return rows


