"""compare pairs bench runs by episode and bootstraps the mean difference."""
import io
import json
import os
import tempfile
import unittest
from contextlib import redirect_stdout, redirect_stderr

import numpy as np

from intentnav_training import compare


def write_run(folder, rows, house=0):
    """rows: (success, spl, final_state) per episode; episode ids 0.. in scene house<house>."""
    os.makedirs(folder, exist_ok=True)
    eps = [{"scene_id": f"house{house}", "episode_id": str(i), "success": s, "spl": spl,
            "final_state": st} for i, (s, spl, st) in enumerate(rows)]
    with open(os.path.join(folder, "results.json"), "w") as f:
        json.dump({"aggregate": {}, "episodes": eps}, f)


class CompareTest(unittest.TestCase):
    def test_constant_difference_has_a_point_interval(self):
        # b succeeds on the same episodes as a, with spl 0.1 lower everywhere: the difference
        # is 10 SPL points in every resample, and 0 for SR.
        with tempfile.TemporaryDirectory() as d:
            write_run(f"{d}/a", [(True, 0.6, "STOPPED"), (False, 0.3, "EXHAUSTED")] * 5)
            write_run(f"{d}/b", [(True, 0.5, "STOPPED"), (False, 0.2, "EXHAUSTED")] * 5)
            c = compare.compare(compare.load_episodes([f"{d}/a"]),
                                compare.load_episodes([f"{d}/b/results.json"]))
        self.assertEqual(c["episodes"], 10)
        self.assertAlmostEqual(c["spl"]["diff"], 10.0)
        self.assertAlmostEqual(c["spl"]["low"], 10.0)
        self.assertAlmostEqual(c["spl"]["high"], 10.0)
        self.assertAlmostEqual(c["success"]["diff"], 0.0)
        self.assertAlmostEqual(c["success"]["a"], 50.0)
        self.assertEqual((c["only_a_succeeds"], c["only_b_succeeds"]), (0, 0))

    def test_difference_interval_matches_the_normal_approximation(self):
        # 400 paired episodes: a succeeds on 60 %, b on the first 50 % of the same ones, so the
        # per-episode SR difference is 1 on 10 % and 0 elsewhere. The bootstrap interval of the
        # mean must agree with mean +- 1.96 sd / sqrt(n) to within a fraction of a point.
        n = 400
        a = [(i < 240, 1.0 if i < 240 else 0.0, "STOPPED") for i in range(n)]
        b = [(i < 200, 1.0 if i < 200 else 0.0, "STOPPED") for i in range(n)]
        with tempfile.TemporaryDirectory() as d:
            write_run(f"{d}/a", a)
            write_run(f"{d}/b", b)
            c = compare.compare(compare.load_episodes([f"{d}/a"]),
                                compare.load_episodes([f"{d}/b"]), resamples=4000, seed=1)
        diff = np.array([1.0] * 40 + [0.0] * 360)
        half = 100.0 * 1.96 * diff.std() / np.sqrt(n)
        self.assertAlmostEqual(c["success"]["diff"], 10.0)
        self.assertAlmostEqual(c["success"]["low"], 10.0 - half, delta=0.6)
        self.assertAlmostEqual(c["success"]["high"], 10.0 + half, delta=0.6)
        self.assertEqual((c["only_a_succeeds"], c["only_b_succeeds"]), (40, 0))

    def test_sets_join_and_mismatched_or_malformed_runs_are_refused(self):
        with tempfile.TemporaryDirectory() as d:
            write_run(f"{d}/a1", [(True, 1.0, "STOPPED")] * 3, house=1)
            write_run(f"{d}/a2", [(False, 0.0, "EXHAUSTED")] * 3, house=2)
            write_run(f"{d}/b1", [(True, 0.5, "STOPPED")] * 3, house=1)
            joined = compare.load_episodes([f"{d}/a1", f"{d}/a2"])
            self.assertEqual(len(joined), 6)
            with self.assertRaisesRegex(ValueError, "different episodes"):
                compare.compare(joined, compare.load_episodes([f"{d}/b1"]))
            with self.assertRaisesRegex(ValueError, "twice"):
                compare.load_episodes([f"{d}/a1", f"{d}/a1"])
            write_run(f"{d}/bad", [(True, 1.5, "STOPPED")])
            with self.assertRaisesRegex(ValueError, "outside"):
                compare.load_episodes([f"{d}/bad"])
            os.makedirs(f"{d}/nofield")
            with open(f"{d}/nofield/results.json", "w") as f:
                json.dump({"episodes": [{"scene_id": "x", "episode_id": "0"}]}, f)
            with self.assertRaisesRegex(ValueError, "malformed"):
                compare.load_episodes([f"{d}/nofield"])
            # The command line reports the refusal with status 2 and writes nothing.
            err = io.StringIO()
            with redirect_stdout(io.StringIO()), redirect_stderr(err):
                rc = compare.main([f"a={d}/a1,{d}/a2", f"b={d}/b1"])
            self.assertEqual(rc, 2)
            self.assertIn("different episodes", err.getvalue())

    def test_command_line_prints_and_writes_the_comparison(self):
        with tempfile.TemporaryDirectory() as d:
            write_run(f"{d}/a", [(True, 0.8, "STOPPED"), (True, 0.4, "STOPPED")])
            write_run(f"{d}/b", [(True, 0.6, "STOPPED"), (False, 0.0, "EXHAUSTED")])
            out = io.StringIO()
            with redirect_stdout(out):
                rc = compare.main([f"mine={d}/a", f"base={d}/b", "--json", f"{d}/c.json"])
            self.assertEqual(rc, 0)
            with open(f"{d}/c.json") as f:
                report = json.load(f)
        c = report["comparisons"]["base"]
        self.assertAlmostEqual(c["success"]["diff"], 50.0)
        self.assertAlmostEqual(c["spl"]["diff"], 30.0)
        self.assertEqual(report["final_states"]["base"], {"STOPPED": 1, "EXHAUSTED": 1})
        self.assertIn("+50.0", out.getvalue())


if __name__ == "__main__":
    unittest.main()
