"""Discovery of a results folder: trial sets (trials.json), single runs (log.jsonl +
summary.json), bench.json and sweep files; each with its recorded scenario (scenario.json)."""

import json
import os
import re

from common import load_json, load_log, name_of_set


# ---------------------------------------------------------------------------- discovery


INCOMPLETE = "INCOMPLETE"  # the marker omnidwa leaves in a folder until it is complete


def _prune(d, subdirs, files, skipped):
    """Drops from the walk what is not a finished result: a folder marked INCOMPLETE (a
    run or trials set being written, or interrupted) and everything below it."""
    subdirs[:] = sorted(s for s in subdirs if s != "plots" and not os.path.exists(os.path.join(d, s, INCOMPLETE)))
    if os.path.exists(os.path.join(d, INCOMPLETE)):
        skipped.add(os.path.abspath(d))
        subdirs[:] = []
        return True
    return False


class Results:
    def __init__(self, root):
        self.root = root
        self.skipped = set()  # incomplete folders (INCOMPLETE marker, or a log without its summary)
        self.trial_sets = []  # dicts: dir, data, scenario (geometry or None), logs [(name, recs)]
        self.runs = []  # dicts: dir, summary, scenario, recs
        self.bench = None
        self.sweeps = []  # (path, data)
        trial_dirs = set()
        for d, subdirs, files in os.walk(root):
            for s in subdirs:
                if os.path.exists(os.path.join(d, s, INCOMPLETE)):
                    self.skipped.add(os.path.abspath(os.path.join(d, s)))
            if _prune(d, subdirs, files, self.skipped):
                continue
            if "trials.json" in files:
                data = load_json(os.path.join(d, "trials.json"))
                if isinstance(data, dict) and "per_trial" in data:
                    trial_dirs.add(os.path.abspath(d))
                    self.trial_sets.append({"dir": d, "data": data, "scenario": find_scenario(d, root), "logs": [],
                                            "profile": profile_of_dir(d)})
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
            if _prune(d, subdirs, files, self.skipped):
                continue
            if "log.jsonl" not in files:
                continue
            parent_dir = os.path.dirname(os.path.abspath(d))
            if os.path.exists(os.path.join(parent_dir, "invocation.json")) and \
                    not os.path.exists(os.path.join(parent_dir, "trials.json")):
                self.skipped.add(parent_dir)  # a trial of a trials set that never finished
                continue
            owner = None
            parent = os.path.abspath(os.path.dirname(d))
            for ts in self.trial_sets:
                if os.path.abspath(ts["dir"]) == parent:
                    owner = ts
            recs = load_log(os.path.join(d, "log.jsonl"))
            if owner is not None:
                owner["logs"].append((os.path.basename(d), recs, find_scenario(d, root, stop_at_parent=True)))
            elif "summary.json" not in files:
                self.skipped.add(os.path.abspath(d))  # a run that never finished: its log is partial
            else:
                summary = load_json(os.path.join(d, "summary.json")) if "summary.json" in files else None
                self.runs.append({"dir": d, "summary": summary or {}, "scenario": find_scenario(d, root), "recs": recs})
        for ts in self.trial_sets:
            ts["logs"].sort(key=lambda x: x[0])
        self.trial_sets.sort(key=lambda t: name_of_set(t))
        self.runs.sort(key=lambda r: r["dir"])

    def sets_of(self, experiment, **labels):
        """Trial sets whose scenario records this `experiment` (and these labels)."""
        return [t for t in self.trial_sets if is_of(t, experiment, labels)]

    def runs_of(self, experiment, **labels):
        return [r for r in self.runs if is_of(run_as_set(r), experiment, labels)]

    def experiment_sets(self, experiment, **labels):
        """Trial sets of that experiment (and labels); when there are none, the matching single
        runs, each as a one-trial set."""
        sets = self.sets_of(experiment, **labels)
        return sets if sets else [run_as_set(r) for r in self.runs_of(experiment, **labels)]


def experiment_of(ts):
    """The scenario's `experiment` key as recorded (trials.json / summary.json, else scenario.json)."""
    return ts["data"].get("experiment") or (ts.get("scenario") or {}).get("experiment") or ""


def labels_of(ts):
    """The scenario's `labels` as recorded (trials.json / summary.json, else scenario.json)."""
    return ts["data"].get("labels") or (ts.get("scenario") or {}).get("labels") or {}


def is_of(ts, experiment, labels):
    got = labels_of(ts)
    return experiment_of(ts) == experiment and all(str(got.get(k)) == str(v) for k, v in labels.items())


def profile_of_dir(d):
    """The settings profile the set was flown with (`--profile NAME`, recorded as profile=NAME in
    invocation.json's `set`); "" when its invocation.json names none (the shipped defaults);
    None when there is no invocation.json (taken as faithful, like results from before)."""
    inv = os.path.join(d, "invocation.json")
    if not os.path.exists(inv):
        return None
    try:
        with open(inv, "r", encoding="utf-8") as fh:
            sets = json.load(fh).get("set") or []
    except (OSError, ValueError):
        return None
    found = [str(x)[len("profile="):] for x in sets if str(x).startswith("profile=")]
    return found[-1] if found else ""


def is_faithful(profile):
    """A set of the paper-vs-ours table: flown with the faithful profile (or recorded before
    profiles were)."""
    return profile is None or profile == "faithful"


def recorded(ts, *keys):
    """A value of the recorded scenario (scenario.json), e.g. recorded(ts, "planner", "samples"), or None."""
    v = ts.get("scenario") or {}
    for k in keys:
        if not isinstance(v, dict):
            return None
        v = v.get(k)
    return v


def is_shipped(ts):
    """A scenario flown as its file ships: its name is its file's (a variant made with
    `--set name=...` is not)."""
    f = recorded(ts, "file") or ""
    return bool(f) and os.path.splitext(os.path.basename(f))[0] == name_of_set(ts)


_FILE_KEYS = {}


def scenario_file_keys(path):
    """(experiment, labels) of a scenario YAML file (a sweep records only its file), or ("", {})."""
    if path in _FILE_KEYS:
        return _FILE_KEYS[path]
    out = ("", {})
    try:
        import yaml  # python3-yaml, when installed
        with open(path, "r", encoding="utf-8") as f:
            doc = yaml.safe_load(f) or {}
        out = (str(doc.get("experiment") or ""), {str(k): str(v) for k, v in (doc.get("labels") or {}).items()})
    except ImportError:
        try:  # the two top-level keys in the shipped one-line form
            with open(path, "r", encoding="utf-8") as f:
                text = f.read()
            m = re.search(r"^experiment:\s*(\S+)", text, re.M)
            lm = re.search(r"^labels:\s*\{([^}]*)\}", text, re.M)
            labels = dict((a.strip(), b.strip()) for a, b in (kv.split(":", 1) for kv in lm.group(1).split(",") if ":" in kv)) if lm else {}
            out = (m.group(1) if m else "", labels)
        except OSError:
            pass
    except Exception:  # unreadable, or not a YAML mapping: no keys
        pass
    _FILE_KEYS[path] = out
    return out


def run_as_set(run):
    s = run["summary"]
    outcome = s.get("outcome", "?")
    metrics = {k: {"mean": v, "median": v, "p95": v} for k, v in s.items() if isinstance(v, (int, float))}
    data = {"scenario": s.get("scenario", os.path.basename(run["dir"])), "trials": 1,
            "successes": int(outcome == "success"), "success_rate": float(outcome == "success"),
            "outcomes": {k: int(outcome == k) for k in ("success", "collision", "timeout", "stalled", "blocked")},
            "metrics": metrics, "per_trial": [{"outcome": outcome, "metrics": s}], "single_run": True,
            "experiment": s.get("experiment", ""), "labels": s.get("labels") or {}}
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


