"""Discovery of a results folder: trial sets (trials.json), single runs (log.jsonl +
summary.json), bench.json and sweep files; each with its recorded scenario (scenario.json)."""

import os
import re

from common import load_json, load_log, name_of_set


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


