"""plot_results reads bench output folders and writes the SR / SPL chart with intervals."""
import json
import os
import tempfile
import unittest

from intentnav_training import plot_results


def write_run(root: str, name: str, outcomes: list[tuple[bool, float]], first: int = 0) -> str:
    path = os.path.join(root, name)
    os.makedirs(path)
    episodes = [{"scene_id": "s", "episode_id": f"ep_{first + i}", "success": ok, "spl": spl}
                for i, (ok, spl) in enumerate(outcomes)]
    with open(os.path.join(path, "results.json"), "w") as f:
        # The aggregate disagrees on purpose: the chart must come from the episodes.
        json.dump({"aggregate": {"success_rate": 99.0, "spl": 99.0}, "episodes": episodes}, f)
    return path


class PlotResultsTest(unittest.TestCase):
    def test_means_and_intervals_come_from_the_episodes(self):
        with tempfile.TemporaryDirectory() as d:
            a = write_run(d, "a", [(True, 0.5), (False, 0.0)] * 50)  # SR 50, SPL 25
            row = plot_results.load(a)
            self.assertEqual(row["episodes"], 100)
            self.assertAlmostEqual(row["sr"], 50.0)
            self.assertAlmostEqual(row["spl"], 25.0)
            # Binomial p = 0.5, n = 100: the 95 % interval is about +-9.8 points.
            lo, hi = row["sr_interval"]
            self.assertLess(lo, 50.0)
            self.assertGreater(hi, 50.0)
            self.assertAlmostEqual(hi - lo, 2 * 1.96 * 5.0, delta=2.5)
            # Every episode the same: a point interval.
            c = plot_results.load(write_run(d, "c", [(True, 0.8)] * 20))
            for bound in c["spl_interval"]:
                self.assertAlmostEqual(bound, 80.0)
            # DIR,DIR joins episode sets.
            b = write_run(d, "b", [(True, 1.0)] * 100, first=100)
            joined = plot_results.load(f"{a},{b}")
            self.assertEqual(joined["episodes"], 200)
            self.assertAlmostEqual(joined["sr"], 75.0)
            errors = plot_results.error_bars([row], "sr")
            self.assertAlmostEqual(errors[0][0], 50.0 - lo)
            self.assertAlmostEqual(errors[1][0], hi - 50.0)

    def test_writes_a_png_and_rejects_folders_without_episodes(self):
        with tempfile.TemporaryDirectory() as d:
            a = write_run(d, "a", [(True, 0.6), (False, 0.0), (True, 0.9)])
            b = write_run(d, "b", [(False, 0.0), (True, 0.4), (True, 0.7)])
            out = os.path.join(d, "chart.png")
            self.assertEqual(plot_results.main(["--out", out, f"a={a}", f"b={b}"]), 0)
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            os.makedirs(os.path.join(d, "bad"))
            with open(os.path.join(d, "bad", "results.json"), "w") as f:
                json.dump({"episodes": []}, f)
            with self.assertRaises(ValueError):
                plot_results.load(os.path.join(d, "bad"))


if __name__ == "__main__":
    unittest.main()
