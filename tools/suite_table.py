#!/usr/bin/python3
"""The table of a scenario suite's trials (docs/safety-suites.md): one row per trials folder.

    /usr/bin/python3 tools/suite_table.py DIR [DIR ...]

Each DIR is an `omnidwa trials --out DIR` folder (trials.json + trial_NNN/log.jsonl). Columns:
successes / trials, collisions, stalled / blocked / timeout, the 95 % Wilson lower bound of the success rate, the
smallest ground-truth clearance over all trials, the mean of the trials' mean heading errors,
the largest tilt (body z from world z, from pose.q of every cycle of log.jsonl) and the p99 of
the Agile cycles' planning time (cycles whose mode is agile, over all trials; '-' if none).
The last line sums trials and collisions.
"""
import json
import math
import sys
from pathlib import Path


def tilt_deg(q):
    w, x, y, z = q
    zz = 1.0 - 2.0 * (x * x + y * y)
    return math.degrees(math.acos(max(-1.0, min(1.0, zz))))


def p99(values):
    if not values:
        return None
    v = sorted(values)
    return v[min(len(v) - 1, math.ceil(0.99 * len(v)) - 1)]


def row(folder):
    t = json.loads((folder / "trials.json").read_text())
    outcomes = t["outcomes"]
    per = t["per_trial"]
    clear = min(p["metrics"]["min_clearance_m"] for p in per)
    heading = sum(p["metrics"]["heading_error_mean_deg"] for p in per) / len(per)
    tilt, agile_ms = 0.0, []
    for log in sorted(folder.glob("trial_*/log.jsonl")):
        for line in log.read_text().splitlines():
            r = json.loads(line)
            if "pose" not in r:
                continue
            tilt = max(tilt, tilt_deg(r["pose"]["q"]))
            if r.get("mode") == "agile" and r.get("status") not in (None, "not_planned"):
                agile_ms.append(r["planning_time_ms"])
    a = p99(agile_ms)
    return {
        "name": t["scenario"], "n": t["trials"], "ok": t["successes"], "coll": outcomes.get("collision", 0),
        "stall": outcomes.get("stalled", 0), "blocked": outcomes.get("blocked", 0),
        "timeout": outcomes.get("timeout", 0), "wilson": t["wilson_low"], "clear": clear, "heading": heading,
        "tilt": tilt, "agile_p99": a, "agile_n": len(agile_ms),
    }


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    rows = [row(Path(d)) for d in argv[1:]]
    print("| scenario | success | collisions | stalled / blocked / timeout | Wilson low | min clearance [m] | mean heading [deg] | max tilt [deg] | Agile p99 [ms] |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        a = "-" if r["agile_p99"] is None else f"{r['agile_p99']:.2f}"
        print(f"| {r['name']} | {r['ok']}/{r['n']} | {r['coll']} | {r['stall']} / {r['blocked']} / {r['timeout']} | {100 * r['wilson']:.1f} % | "
              f"{r['clear']:.3f} | {r['heading']:.1f} | {r['tilt']:.1f} | {a} |")
    n = sum(r["n"] for r in rows)
    c = sum(r["coll"] for r in rows)
    print(f"\ntotal: {n} trials, {c} collisions, {sum(r['ok'] for r in rows)} successes")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
