"""Shared helpers of the report: JSON/JSON-lines loading, number formatting, statistics."""

import json
import math
import os
import re
import sys

import numpy as np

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


