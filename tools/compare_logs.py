#!/usr/bin/python3
"""Compares two flights field by field: log.jsonl line by line and summary.json, ignoring
wall-clock fields (planning time, wall time) and any --ignore KEY. Exit 0 when they agree.

  tools/compare_logs.py RUN_DIR_A RUN_DIR_B [--ignore KEY ...] [--map KEY_A=KEY_B ...]

--map compares a field renamed between the two (its values must still be equal, unless it is
also --ignore'd, which only checks that both have it).
"""
import argparse
import json
import math
import sys
from pathlib import Path

# Wall-clock fields, and local_map_points: the local map is rebuilt in a background thread, so
# which cycle first serves the new (larger or smaller) local set depends on the machine's load;
# every set served answers every query of the planner exactly (local_map.hpp), so no decision
# depends on it.
WALL_CLOCK = {"planning_time_ms", "wall_time_s", "realtime_factor", "planning_time_ms.mean",
              "planning_time_ms.p50", "planning_time_ms.p99", "planning_time_ms.max", "local_map_points"}


def same(a, b):
    if isinstance(a, float) or isinstance(b, float):
        if isinstance(a, (int, float)) and isinstance(b, (int, float)):
            return a == b or (math.isnan(a) and math.isnan(b))
    return a == b


def compare(a, b, where, ignore, rename, out):
    keys_a = {rename.get(k, k): k for k in a}
    for kb in sorted(set(keys_a) | set(b)):
        ka = keys_a.get(kb)
        if kb in WALL_CLOCK or kb in ignore or (ka in ignore if ka else False):
            if (ka is None) != (kb not in b):
                out.append(f"{where}: field {kb} present in only one of the two")
            continue
        if ka is None:
            out.append(f"{where}: field {kb} only in B")
        elif kb not in b:
            out.append(f"{where}: field {ka} only in A")
        elif not same(a[ka], b[kb]):
            out.append(f"{where}: {kb}: {a[ka]!r} != {b[kb]!r}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path)
    ap.add_argument("b", type=Path)
    ap.add_argument("--ignore", action="append", default=[])
    ap.add_argument("--map", action="append", default=[])
    args = ap.parse_args()
    rename = dict(m.split("=", 1) for m in args.map)
    ignore = set(args.ignore)
    diffs = []
    la = (args.a / "log.jsonl").read_text().splitlines()
    lb = (args.b / "log.jsonl").read_text().splitlines()
    if len(la) != len(lb):
        diffs.append(f"log.jsonl: {len(la)} lines in A, {len(lb)} in B")
    for i, (x, y) in enumerate(zip(la, lb), 1):
        compare(json.loads(x), json.loads(y), f"log.jsonl:{i}", ignore, rename, diffs)
    sa = json.loads((args.a / "summary.json").read_text())
    sb = json.loads((args.b / "summary.json").read_text())
    compare(sa, sb, "summary.json", ignore, rename, diffs)
    for d in diffs[:50]:
        print(d)
    if diffs:
        print(f"{len(diffs)} difference(s)")
        return 1
    print(f"identical: {len(la)} log lines and the summary (wall-clock fields ignored)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
