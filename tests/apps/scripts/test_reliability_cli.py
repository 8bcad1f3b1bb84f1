#!/usr/bin/python3
"""CLI reliability tests (docs/reliability.md; ctest reliability.cli.*): the `omnidwa` binary
is started as a subprocess and, where the case needs it, interrupted with SIGINT / SIGTERM.
Environment: OMNIDWA (the binary), SOURCE (the source tree), WORK (a scratch folder)."""

import json
import os
import shutil
import signal
import subprocess
import sys
import time
import unittest

OMNIDWA = os.environ["OMNIDWA"]
SOURCE = os.environ["SOURCE"]
WORK = os.environ["WORK"]
DEFAULT = os.path.join(SOURCE, "scenarios", "default.yaml")
CACHE = os.path.join(WORK, "cache")
# A short flight: a few seconds of simulated time per trial, few samples.
FAST = ["--set", "planner.sampler.samples=300", "--set", "simulation.timeout_s=6", "--cache-dir", CACHE]
NONDETERMINISTIC = ("planning_time", "wall_time")


def fresh(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    return d


def omnidwa(*args, timeout=600):
    return subprocess.run([OMNIDWA, *args], capture_output=True, text=True, timeout=timeout)


def wait_for(path, proc, timeout_s=300):
    t0 = time.time()
    while not os.path.exists(path):
        if proc.poll() is not None:
            raise AssertionError(f"the process ended (status {proc.returncode}) before {path} appeared")
        if time.time() - t0 > timeout_s:
            raise AssertionError(f"{path} did not appear within {timeout_s} s")
        time.sleep(0.05)


def deterministic(trials):
    out = []
    for r in trials["per_trial"]:
        m = {k: v for k, v in r["metrics"].items() if not any(s in k for s in NONDETERMINISTIC)}
        out.append((r["index"], r["seed"], r["outcome"], r["collisions"], sorted(m.items())))
    return out


class Cli(unittest.TestCase):
    def test_interrupted_trials_resume(self):
        whole = fresh("trials_whole")
        r = omnidwa("trials", DEFAULT, "-n", "3", "-j", "1", "--out", whole, *FAST)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(whole, "INCOMPLETE")))

        cut = fresh("trials_cut")
        os.makedirs(cut)
        with open(os.path.join(WORK, "trials_cut.stdout"), "w") as out:
            p = subprocess.Popen([OMNIDWA, "trials", DEFAULT, "-n", "3", "-j", "1", "--out", cut, *FAST], stdout=out,
                                 stderr=subprocess.PIPE, text=True)
            wait_for(os.path.join(cut, "trial_000", "trial.json"), p)
            p.send_signal(signal.SIGINT)
            _, err = p.communicate(timeout=300)
        self.assertEqual(p.returncode, 130, err)
        self.assertIn("interrupted by signal 2", err)
        self.assertFalse(os.path.exists(os.path.join(cut, "trials.json")))
        with open(os.path.join(cut, "INCOMPLETE")) as f:
            self.assertIn("interrupted by signal 2", f.read())
        with open(os.path.join(WORK, "trials_cut.stdout")) as f:  # line-buffered: the header survived
            self.assertIn("omnidwa trials: scenario 'default'", f.read())

        r = omnidwa("trials", DEFAULT, "-n", "3", "-j", "1", "--out", cut, "--resume", *FAST)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stdout, r"resume\s+[1-3] reused, [0-2] run now")
        self.assertFalse(os.path.exists(os.path.join(cut, "INCOMPLETE")))
        with open(os.path.join(whole, "trials.json")) as a, open(os.path.join(cut, "trials.json")) as b:
            self.assertEqual(deterministic(json.load(a)), deterministic(json.load(b)))

    def test_second_writer_refused_and_sigterm_marks_incomplete(self):
        d = fresh("run_twice")
        p = subprocess.Popen([OMNIDWA, "run", DEFAULT, "--out", d, "--set", "simulation.timeout_s=60",
                              "--set", "planner.sampler.samples=300", "--cache-dir", CACHE],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        log = os.path.join(d, "log.jsonl")
        wait_for(log, p)
        while os.path.getsize(log) == 0 and p.poll() is None:
            time.sleep(0.05)
        second = omnidwa("run", DEFAULT, "--out", d, "--cache-dir", CACHE)
        self.assertEqual(second.returncode, 1)
        self.assertIn("another process is writing into this folder", second.stderr)
        p.send_signal(signal.SIGTERM)
        _, err = p.communicate(timeout=300)
        self.assertEqual(p.returncode, 143, err)
        self.assertTrue(os.path.exists(os.path.join(d, "INCOMPLETE")))
        self.assertFalse(os.path.exists(os.path.join(d, "summary.json")))
        with open(log) as f:
            lines = f.read().splitlines()
        self.assertGreater(len(lines), 0)
        for line in lines:  # one writer: every line is whole JSON
            json.loads(line)

    def test_cli_ranges(self):
        cases = [
            (["trials", DEFAULT, "-n", "0"], "-n must be >= 1, got 0"),
            (["trials", DEFAULT, "-n", "2", "-j", "0"], "-j must be in [1, 1024], got 0"),
            (["run", DEFAULT, "--seed", "-5"], "--seed must be >= 0, got -5"),
            (["trials", DEFAULT, "-n", "1", "--seed", "-5"], "--seed must be >= 0, got -5"),
            (["sweep", DEFAULT, "--grid", "goal=40", "--seed", "-5"], "--seed must be >= 0, got -5"),
            (["bench", "--samples", "-5"], "--samples must be in [1, 1000000], got -5"),
            (["bench", "--threads", "0"], "--threads must be in [1, 256], got 0"),
            (["bench", "--samples", "1000,x"], "--samples must be an integer, got 'x'"),
        ]
        for args, message in cases:
            r = omnidwa(*args, timeout=60)
            self.assertNotEqual(r.returncode, 0, args)
            self.assertIn(message, r.stderr + r.stdout, args)

    def test_bad_files_and_names(self):
        r = omnidwa("run", DEFAULT, "--set", "world.known_meshes=[/dev/zero]", "--no-cache", "--out", fresh("dz"),
                    timeout=60)
        self.assertEqual(r.returncode, 1)
        self.assertIn("/dev/zero: not a regular file", r.stderr)
        bomb = os.path.join(WORK, "bomb.ply")
        with open(bomb, "wb") as f:
            f.write(b"ply\nformat binary_little_endian 1.0\nelement vertex 100000000\nproperty float x\n"
                    b"property float y\nproperty float z\nend_header\n" + b"\0" * 40)
        r = omnidwa("run", DEFAULT, "--set", f"world.known_meshes=[{bomb}]", "--no-cache", "--out", fresh("bomb"),
                    timeout=60)
        self.assertEqual(r.returncode, 1)
        self.assertIn("PLY header claims 100000000 vertex elements", r.stderr)
        for name in ("../../../x", "/tmp/x"):
            r = omnidwa("run", DEFAULT, "--set", f"name={name}", timeout=60)
            self.assertEqual(r.returncode, 1)
            self.assertIn("name must", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(WORK, "x")))

    def test_merge_refuses_bad_inputs(self):
        d = fresh("merge")
        os.makedirs(d)
        shard = os.path.join(d, "s.json")
        r = omnidwa("sweep", DEFAULT, "--grid", "goal=30:40:10", "-n", "1", "-j", "1", "--shard", "1/2", "--out", shard, *FAST)
        self.assertEqual(r.returncode, 0, r.stderr)
        r = omnidwa("merge", shard, "--allow-partial", "--out", shard)
        self.assertEqual(r.returncode, 1)
        self.assertIn("is one of the inputs", r.stderr)
        with open(shard) as f:
            j = json.load(f)
        j["shard"]["index"] = 3
        bad = os.path.join(d, "bad.json")
        with open(bad, "w") as f:
            json.dump(j, f)
        r = omnidwa("merge", bad, "--allow-partial", "--out", os.path.join(d, "m.json"))
        self.assertEqual(r.returncode, 1)
        self.assertIn("shard.index must be in [1, shard.count = 2], got 3", r.stderr)
        self.assertFalse(os.path.exists(os.path.join(d, "m.json")))


if __name__ == "__main__":
    os.makedirs(WORK, exist_ok=True)
    unittest.main()
