#!/usr/bin/python3
"""Tests of the report's paper table (run by ctest as report.paper_table):
- every row's paper side comes from paper_figures.json, and every entry there is used;
- experiments are recognised by the recorded `experiment` / `labels` and config, not by name;
- evasion facts are read from the log schema's fields (names, not ints or free text)."""

import json
import os
import re
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import facts  # noqa: E402
import paper_table  # noqa: E402
from common import NOT_RUN  # noqa: E402
from load import Results  # noqa: E402


def write(path, obj):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write(obj if isinstance(obj, str) else json.dumps(obj))


def trials_json(name, experiment, labels, outcomes):
    return {"scenario": name, "experiment": experiment, "labels": labels, "trials": len(outcomes),
            "successes": outcomes.count("success"), "success_rate": outcomes.count("success") / len(outcomes),
            "outcomes": {k: outcomes.count(k) for k in ("success", "collision", "timeout", "stalled")},
            "metrics": {"min_clearance_m": {"mean": 0.5, "median": 0.5, "p95": 0.6}},
            "per_trial": [{"index": i, "outcome": o, "metrics": {"min_clearance_m": 0.5}} for i, o in enumerate(outcomes)]}


class PaperFigures(unittest.TestCase):
    def test_every_row_comes_from_the_data_file_and_every_entry_is_used(self):
        figs = paper_table.paper_figures()
        for key, f in figs.items():
            self.assertEqual(set(f), {"experiment", "what", "paper"}, key)
        with tempfile.TemporaryDirectory() as d:
            rows = paper_table.table_rows(Results(d), figs)
        self.assertTrue(rows)
        known = {(f["experiment"], f["paper"]) for f in figs.values()}
        for exp, what, paper, ours in rows:
            self.assertIn((exp, paper), known, what)
            self.assertTrue(ours.startswith(NOT_RUN), (what, ours))
        with open(os.path.join(HERE, "paper_table.py"), encoding="utf-8") as f:
            source = f.read()
        used = set(re.findall(r'row\(f?"([a-z0-9_.{}]+)"', source))
        used |= {f"e3.{t}" for t in ("goal", "head", "look")} if "e3.{term}" in used else set()
        used |= {"e4.cross_track", "e4.heading", "e4.lookahead"}  # the E4 loop's keys
        self.assertEqual(set(figs) - used, set(), "entries of paper_figures.json no row uses")

    def test_the_figures_reach_the_table(self):
        figs = {k: dict(v) for k, v in paper_table.paper_figures().items()}
        figs["e6.off_clear1_head0"]["paper"] = "99.9 % (test)"
        with tempfile.TemporaryDirectory() as d:
            rows = paper_table.table_rows(Results(d), figs)
        self.assertIn(("E6 Agile mode", "off-centre: success, w_clear 1, w_head 0", "99.9 % (test)", NOT_RUN), rows)


class RecognisedByFields(unittest.TestCase):
    def test_e6_sets_by_experiment_labels_and_recorded_weights(self):
        with tempfile.TemporaryDirectory() as d:
            # Names say nothing: the experiment, geometry and weights are recorded fields.
            for name, geo, clear, outs in (("alpha", "offcentre", 1.0, ["success", "stalled"]),
                                           ("beta", "centred", 1.0, ["success", "success", "timeout"]),
                                           ("e6_offcentre_clear1_head0", "centred", 5.0, ["stalled"])):
                write(f"{d}/{name}/trials.json", trials_json(name, "e6", {"geometry": geo}, outs))
                write(f"{d}/{name}/scenario.json", {"name": name, "file": f"/x/{name}.yaml", "experiment": "e6",
                                                      "labels": {"geometry": geo},
                                                      "planner": {"weights": {"agile": {"clear": clear, "head": 0.0, "face": 10.0}}}})
            write(f"{d}/gamma/trials.json", trials_json("gamma", "e7", {"case": "path"}, ["success"]))
            rows = {(r[0], r[1]): r[3] for r in paper_table.table_rows(Results(d))}
        self.assertEqual(rows[("E6 Agile mode", "off-centre: success, w_clear 1, w_head 0")], "50.0 % [9.5, 90.5] (1/2)")
        self.assertEqual(rows[("E6 Agile mode", "centred: success, w_clear 1, w_head 0")], "66.7 % [20.8, 93.9] (2/3)")
        self.assertTrue(rows[("E6 Agile mode", "centred: success, w_clear 2 and 5")].startswith("w_clear 5: w_head 0: 0.0 %"))
        # Shipped: flown under its file's name.
        self.assertIn("(alpha)", rows[("E6 Agile mode", "off-centre: success with our shipped Agile weights")])
        self.assertTrue(rows[("E7 evasion during path following",
                              "threat pre-empts the 6D-DWA, avoided without contact")].startswith("evaded in 0 of 1"))


class ProfileTable(unittest.TestCase):
    """Issue 20: sets flown with `--profile paper` (invocation.json) go to the side-by-side table,
    not the main one, and every numeric figure gets a verdict against our interval."""

    def test_paper_profile_sets_side_by_side_with_verdicts(self):
        import profile_table
        with tempfile.TemporaryDirectory() as d:
            for name, profile, outs in (("faith", "faithful", ["stalled"] * 30),
                                        ("calib", "paper", ["success"] * 24 + ["collision"] * 6),
                                        ("dflt", None, ["success"] * 30)):
                write(f"{d}/{name}/trials.json", trials_json(name, "e6", {"geometry": "offcentre"}, outs))
                write(f"{d}/{name}/scenario.json", {"name": name, "file": "/x/e6_offcentre.yaml", "experiment": "e6",
                                                      "labels": {"geometry": "offcentre"},
                                                      "planner": {"weights": {"agile": {"clear": 1.0, "head": 0.0, "face": 10.0}}}})
                write(f"{d}/{name}/invocation.json", {"scenario_file": "/x/e6_offcentre.yaml",
                                                       "set": [f"profile={profile}"] if profile else ["name=" + name]})
            res = Results(d)
            main = {(r[0], r[1]): r[3] for r in paper_table.table_rows(res)}
            prof = {(r[0], r[1]): r[3:] for r in profile_table.profile_rows(res)}
        # The main table holds the faithful set only (not the paper profile's, not the defaults').
        self.assertEqual(main[("E6 Agile mode", "off-centre: success, w_clear 1, w_head 0")], "0.0 % [0.0, 11.4] (0/30)")
        faithful, calibrated, defaults = prof[("E6 Agile mode", "off-centre: success, w_clear 1, w_head 0")]
        # 79.3 % against [0, 11.4] %: 67.9 pp above; against 24/30 = 80 % [62.7, 90.5] %: inside.
        self.assertEqual(faithful, "0/30, 0.0 % [0.0, 11.4]: 67.9 pp above our interval")
        self.assertEqual(calibrated, "24/30, 80.0 % [62.7, 90.5]: inside our interval")
        self.assertEqual(defaults, "30/30, 100.0 % [88.6, 100.0]: 9.3 pp below our interval")
        self.assertEqual(prof[("E6 Agile mode", "off-centre: success, w_clear 5 (w_head 0 and 30)")], ("not run",) * 3)
        self.assertEqual(profile_table.verdict(30, 30, 72.2), "16.4 pp below our interval")

    def test_no_paper_profile_no_table(self):
        import profile_table
        with tempfile.TemporaryDirectory() as d:
            self.assertEqual(profile_table.profile_rows(Results(d)), [])


class EvasionFacts(unittest.TestCase):
    def test_read_from_the_log_schema_fields(self):
        recs = [
            {"t": 1.0, "transition": {"from": "follow_path", "to": "evade", "reason": "threat_at_risk",
                                      "detail": "free text the report does not parse", "threat_id": 2, "candidate": 3,
                                      "candidate_angle_deg": 90.0, "candidates": 8}},
            {"t": 1.0, "evasion": {"status": "evade", "chosen": 3, "candidates": [{"collision_free": False}]}},
            {"t": 2.0, "evasion": {"status": "aborted", "chosen": -1, "candidates": []}},
            {"t": 3.0, "transition": {"from": "evade", "to": "follow_path", "reason": "evasion_complete", "detail": ""}},
        ]
        f = facts.evasion_facts(recs)
        self.assertEqual(f["evasions"], 1)
        self.assertEqual(f["first_label"], "candidate index 3 of 8, +90 deg")
        self.assertEqual(f["first_chosen"], 3)
        self.assertTrue(f["first_blocked"])
        self.assertEqual(f["aborts"], 1)
        self.assertEqual(f["returned"], 1)
        # Integers are not the schema: an old log's int status counts as nothing.
        self.assertEqual(facts.evasion_facts([{"evasion": {"status": 2}}])["aborts"], 0)


if __name__ == "__main__":
    unittest.main()
