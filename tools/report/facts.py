"""What the logs and summaries say, per trial set: bench fits, E6 configurations, evasion facts."""

import os

import numpy as np

from common import GAP_WALLS_X, name_of_set, wilson
from load import is_shipped, labels_of, recorded, scenario_file_keys, trial_pairs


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



INFLATION_M = 0.05  # vehicles/omnicopter.yaml inflation_m (r_inf), the planner's safety margin


def agile_weights(ts):
    """The set's Agile weights as recorded (scenario.json), or {}."""
    agile = recorded(ts, "planner", "weights", "agile")
    return agile if isinstance(agile, dict) else {}


def same(a, b):
    return a is not None and b is not None and abs(float(a) - float(b)) < 1e-9


def e6_candidates(res):
    """E6 configurations: trial sets of experiment e6 (off-centre iff labels.geometry is
    offcentre) and the configurations of sweeps over e6 scenario files, each with its Agile
    weights and trials; "shipped": flown as the file ships (load.is_shipped)."""
    cands = []
    for t in res.sets_of("e6"):
        w = agile_weights(t)
        d = t["data"]
        cands.append({"off": labels_of(t).get("geometry") == "offcentre", "clear": w.get("clear"), "head": w.get("head"),
                      "face": w.get("face"), "succ": int(d.get("successes", 0)), "n": int(d.get("trials", 0)),
                      "label": name_of_set(t), "trials": [r for r, _, _ in trial_pairs(t)], "ts": t, "shipped": is_shipped(t),
                      "profile": t.get("profile")})
    for p, d in res.sweeps:
        n = str(d.get("scenario", ""))
        experiment, labels = scenario_file_keys(str(d.get("scenario_file", "")))
        if experiment != "e6":
            continue
        for c in d.get("configs", []):
            agile = c.get("weights", {}).get("agile", {})
            trials = c.get("trials", [])
            cands.append({"off": labels.get("geometry") == "offcentre", "shipped": False, "clear": agile.get("clear"), "head": agile.get("head"), "face": agile.get("face"),
                          "succ": sum(1 for tr in trials if tr.get("outcome") == "success"), "n": len(trials),
                          "label": f"{n} #{c.get('index')} in {os.path.basename(p)}", "trials": trials, "ts": None,
                          "profile": None})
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
                if f["first_label"] is None and isinstance(tr.get("candidate"), int):
                    # the candidate flown: its 0-based index K of N, rotated by A deg
                    f["first_label"] = f"candidate index {tr['candidate']} of {tr.get('candidates', '?')}"
                    if isinstance(tr.get("candidate_angle_deg"), (int, float)):
                        f["first_label"] += f", {float(tr['candidate_angle_deg']):+.0f} deg"
            if tr.get("from") == "evade" and tr.get("to") == "follow_path":
                f["returned"] += 1
        ev = r.get("evasion")
        if isinstance(ev, dict):
            st = ev.get("status")
            if st == "aborted":
                f["aborts"] += 1
            if st == "evade" and f["first_chosen"] is None:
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
        if isinstance(ev, dict) and ev.get("status") == "evade" and last_p is not None:
            return np.array(last_p, float), ev, float(r.get("t", 0.0))
    return None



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


