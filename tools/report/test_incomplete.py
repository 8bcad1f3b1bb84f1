#!/usr/bin/python3
"""Tests that the report reads only finished results (run by ctest as report.incomplete):
a folder marked INCOMPLETE (omnidwa writes it first and removes it last), a trial folder of a
trials set without trials.json, and a run log without its summary.json are skipped, never
read as runs."""

import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

from load import Results  # noqa: E402


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


LOG = json.dumps({"t": 0.0, "p": [0, 0, 1]}) + "\n"
SUMMARY = json.dumps({"scenario": "s", "outcome": "success"})


class Incomplete(unittest.TestCase):
    def test_partial_folders_are_not_runs(self):
        with tempfile.TemporaryDirectory() as root:
            # A finished run: read.
            write(os.path.join(root, "run", "ok", "log.jsonl"), LOG)
            write(os.path.join(root, "run", "ok", "summary.json"), SUMMARY)
            # A run being written (INCOMPLETE): skipped, even with a summary from before.
            write(os.path.join(root, "run", "busy", "log.jsonl"), LOG)
            write(os.path.join(root, "run", "busy", "summary.json"), SUMMARY)
            write(os.path.join(root, "run", "busy", "INCOMPLETE"), "omnidwa run: being written\n")
            # A run killed before its summary: skipped.
            write(os.path.join(root, "run", "killed", "log.jsonl"), LOG)
            # An interrupted trials set: marked, with finished trial folders: none is a run.
            t = os.path.join(root, "trials", "cut")
            write(os.path.join(t, "INCOMPLETE"), "omnidwa trials: interrupted\n")
            write(os.path.join(t, "invocation.json"), "{}")
            for k in range(3):
                write(os.path.join(t, f"trial_{k:03d}", "log.jsonl"), LOG)
                write(os.path.join(t, f"trial_{k:03d}", "summary.json"), SUMMARY)
            # A trials set whose marker was lost but that has no trials.json: its trials are not runs.
            u = os.path.join(root, "trials", "unmarked")
            write(os.path.join(u, "invocation.json"), "{}")
            write(os.path.join(u, "trial_000", "log.jsonl"), LOG)
            write(os.path.join(u, "trial_000", "summary.json"), SUMMARY)
            res = Results(root)
            self.assertEqual([os.path.basename(r["dir"]) for r in res.runs], ["ok"])
            self.assertEqual(res.trial_sets, [])
            skipped = sorted(os.path.relpath(d, root) for d in res.skipped)
            self.assertEqual(skipped, ["run/busy", "run/killed", "trials/cut", "trials/unmarked"])


if __name__ == "__main__":
    unittest.main()
