"""plot_results reads bench output folders and writes the SR / SPL chart."""
import json
import os
import tempfile
import unittest

from intentnav_training import plot_results


class PlotResultsTest(unittest.TestCase):
    def test_writes_a_png_from_bench_folders_and_rejects_bad_ones(self):
        with tempfile.TemporaryDirectory() as d:
            for name, sr in (("a", 60.0), ("b", 55.0)):
                os.makedirs(os.path.join(d, name))
                with open(os.path.join(d, name, "results.json"), "w") as f:
                    json.dump({"aggregate": {"success_rate": sr, "spl": sr / 2},
                               "episodes": [{}] * 3}, f)
            self.assertEqual(plot_results.load(os.path.join(d, "a"))["sr"], 60.0)
            out = os.path.join(d, "chart.png")
            plot_results.main(["--out", out, f"a={d}/a", f"b={d}/b"])
            with open(out, "rb") as f:
                self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")
            os.makedirs(os.path.join(d, "bad"))
            with open(os.path.join(d, "bad", "results.json"), "w") as f:
                json.dump({"episodes": []}, f)
            with self.assertRaises(ValueError):
                plot_results.load(os.path.join(d, "bad"))


if __name__ == "__main__":
    unittest.main()
