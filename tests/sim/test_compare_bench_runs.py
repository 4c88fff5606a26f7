#!/usr/bin/python3
"""compare_bench_runs.py on hand-made results: identical runs match, and each kind of change
(an action count, an SPL, a final state, a missing episode) is reported and fails."""
import copy
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "sim", "tools", "compare_bench_runs.py")
RUN = {"episodes": [
    {"episode_id": "house_1/ep_0", "success": True, "called_stop": True, "actions": 120,
     "decisions": 9, "collisions": 2, "forced_decisions": 0, "final_state": "stop",
     "target_accepted": True, "object_category": "chair", "spl": 0.61, "soft_spl": 0.7,
     "path_length": 6.5, "dtg": 0.05, "final_view_point_distance": 0.05},
    {"episode_id": "house_1/ep_1", "success": False, "called_stop": True, "actions": 200,
     "decisions": 20, "collisions": 5, "forced_decisions": 1, "final_state": "exhausted",
     "target_accepted": False, "object_category": "bed", "spl": 0.0, "soft_spl": 0.2,
     "path_length": 19.0, "dtg": None, "final_view_point_distance": 7.5, "end": {"class": "x"}},
]}


class CompareBenchRuns(unittest.TestCase):
    def run_script(self, before, after):
        with tempfile.TemporaryDirectory() as d:
            paths = []
            for name, data in (("a.json", before), ("b.json", after)):
                paths.append(os.path.join(d, name))
                with open(paths[-1], "w") as f:
                    json.dump(data, f)
            r = subprocess.run([sys.executable, SCRIPT] + paths, capture_output=True, text=True)
            return r.returncode, r.stdout

    def test_identical_runs_match_and_new_fields_are_ignored(self):
        after = copy.deepcopy(RUN)
        after["episodes"][0]["end"] = {"class": "success"}  # only in the newer run
        rc, out = self.run_script(RUN, after)
        self.assertEqual(rc, 0, out)
        self.assertIn("0 difference(s)", out)

    def test_each_change_is_reported(self):
        for key, value in (("actions", 121), ("spl", 0.6100001), ("final_state", "navigating"),
                           ("dtg", 0.5)):
            after = copy.deepcopy(RUN)
            after["episodes"][0][key] = value
            rc, out = self.run_script(RUN, after)
            self.assertEqual(rc, 1, key)
            self.assertIn(f"house_1/ep_0: {key}", out)

    def test_a_missing_episode_fails(self):
        after = copy.deepcopy(RUN)
        after["episodes"].pop()
        rc, out = self.run_script(RUN, after)
        self.assertEqual(rc, 1)
        self.assertIn("different episodes", out)


if __name__ == "__main__":
    unittest.main()
