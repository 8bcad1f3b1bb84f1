#!/usr/bin/python3
"""Tests of tools/calibration_table.py (ctest calibration.table): the verdicts against the 95 %
Wilson interval, pooling of the figures given for both w_head, the ranking, the E5 gap passes
read from the trial logs, and a clear error on an empty folder."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import calibration_table as ct  # noqa: E402


def write(path, obj):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(obj if isinstance(obj, str) else json.dumps(obj))


def e6(out, factor, geo, c, h, k, n=30):
    write(f"{out}/e6/{factor}/{geo}_c{c}_h{h}/trials.json", {"successes": k, "trials": n})


class Verdicts(unittest.TestCase):
    def test_inside_below_above_and_pooled(self):
        cells = {("offcentre", 1, 0): (24, 30), ("offcentre", 5, 0): (3, 30), ("offcentre", 5, 30): (0, 30),
                 ("offcentre", 1, 30): (30, 30)}
        self.assertEqual(ct.verdict(cells, "offcentre", 1, 0, 79.3)[:2], ("in", True))  # 80 % [62.7, 90.5]
        text, inside, dist = ct.verdict(cells, "offcentre", 1, 30, 72.2)           # [88.6, 100]
        self.assertFalse(inside)
        self.assertEqual(text, "16.4 pp below")
        # Both w_head pooled: 3/60 = 5 % [1.7, 13.7]: 0 % lies 1.7 pp below.
        text, inside, _ = ct.verdict(cells, "offcentre", 5, None, 0.0)
        self.assertEqual((text, inside), ("1.7 pp below", False))
        self.assertEqual(ct.verdict(cells, "centred", 1, 0, 41.4), ("-", None, None))  # not flown


class Table(unittest.TestCase):
    def test_ranking_and_gaps(self):
        with tempfile.TemporaryDirectory() as d:
            for geo in ("offcentre", "centred"):
                for c in (1, 2, 5):
                    for h in (0, 30):
                        e6(d, "base", geo, c, h, 0)
                        good = {("offcentre", 1, 0): 24, ("centred", 1, 0): 12}.get((geo, c, h), 0)
                        e6(d, "ou_voxel_0.25", geo, c, h, good)
            gaps = f"{d}/e5/base/gaps_h30"
            write(f"{gaps}/trials.json", {"successes": 0, "trials": 2})
            write(f"{gaps}/trial_000/log.jsonl", '{"pose": {"p": [3.5, 0, 1.5]}}\n{"pose": {"p": [1.0, 0, 1.5]}}\n')
            write(f"{gaps}/trial_001/log.jsonl", '{"pose": {"p": [7.4, 0, 1.5]}}\n')
            r = subprocess.run([sys.executable, os.path.join(HERE, "calibration_table.py"), d, "--png", f"{d}/p.png"],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertTrue(os.path.getsize(f"{d}/p.png") > 0)
            with open(f"{d}/calibration.md", encoding="utf-8") as f:
                md = f.read()
        self.assertEqual(md + f"plot: {d}/p.png\n", r.stdout)
        # voxel 0.25: 79.3 in 80 % [62.7, 90.5], 41.4 in 40 % [24.6, 57.7], the three 0 % figures in: 5/6.
        ranked = [l for l in md.splitlines() if l.startswith("- ")]
        self.assertTrue(ranked[0].startswith("- ou_voxel_0.25: 5/6 inside"), ranked)
        self.assertTrue(ranked[1].startswith("- base: 3/6 inside"), ranked)
        # Gap passes from the logs' largest x: 45 deg (x > 3.3) in 2 of 2, 90 deg (x > 7.3) in 1.
        self.assertIn("| base | 2/2 / 1/2 |", md)

    def test_malformed_set_names_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            write(f"{d}/e6/base/offcentre_c1_h0/trials.json", "{not json")
            r = subprocess.run([sys.executable, os.path.join(HERE, "calibration_table.py"), d], capture_output=True, text=True)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("offcentre_c1_h0/trials.json: not a set", r.stderr)
            write(f"{d}/e6/base/offcentre_c1_h0/trials.json", {"successes": 5, "trials": 3})
            r = subprocess.run([sys.executable, os.path.join(HERE, "calibration_table.py"), d], capture_output=True, text=True)
            self.assertIn("successes 5 outside [0, trials 3]", r.stderr)

    def test_empty_folder_is_a_clear_error(self):
        with tempfile.TemporaryDirectory() as d:
            r = subprocess.run([sys.executable, os.path.join(HERE, "calibration_table.py"), d], capture_output=True, text=True)
        self.assertNotEqual(r.returncode, 0)
        self.assertIn("no results under", r.stderr)


if __name__ == "__main__":
    unittest.main()
