"""End-to-end: training learns the synthetic rule, writes metrics/checkpoint/
export; --world-size 2 keeps both ranks identical."""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import torch

from intentnav_training import CATEGORIES, MODEL_FORMAT, ROOM_TYPES
from intentnav_training.corpus import load_corpus, split_by_episode
from intentnav_training.synthetic import write_synthetic_corpus
from intentnav_training.train import evaluate
from intentnav_training.train import main as train_main

torch.set_num_threads(1)
TRAINING_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class FixedChoice(torch.nn.Module):
    """A 'model' that always picks candidate 0."""

    def forward(self, bev, goal, state, ego, has_image, geometry, ctype,
                mask):
        z = torch.zeros(mask.shape)
        z[:, 0] = 1.0
        return z


class EvaluateTest(unittest.TestCase):
    def test_decision_and_balanced_top1(self):
        # Four steps, all answered 0: two keep-going steps (labels 0 and 1)
        # and two decisions (labels 0 and 2) -> top1 2/4, decision top1 1/2,
        # the rest 1/2, balanced 1/2. Then 3 of 4 right, the miss a decision.
        def batch(labels, decision):
            n = len(labels)
            return dict(bev=torch.zeros(n, 1), goal=torch.zeros(n), state=None,
                        ego=None, has_image=None, geometry=None,
                        ctype=torch.zeros(n, 3, dtype=torch.int64),
                        mask=torch.ones(n, 3, dtype=torch.bool),
                        label=torch.tensor(labels),
                        target_step=torch.zeros(n, dtype=torch.bool),
                        decision=torch.tensor(decision))
        ev = evaluate(FixedChoice(), [batch([0, 1, 0, 2],
                                            [False, False, True, True])])
        self.assertAlmostEqual(ev["val_top1"], 0.5)
        self.assertAlmostEqual(ev["val_decision_top1"], 0.5)
        self.assertAlmostEqual(ev["val_balanced_top1"], 0.5)
        ev = evaluate(FixedChoice(), [batch([0, 0, 0, 2],
                                            [False, False, True, True])])
        self.assertAlmostEqual(ev["val_top1"], 0.75)
        self.assertAlmostEqual(ev["val_decision_top1"], 0.5)
        self.assertAlmostEqual(ev["val_balanced_top1"], 0.75)  # (1/2 + 1)/2
        # No decision steps: balanced is plain top1.
        ev = evaluate(FixedChoice(), [batch([0, 1], [False, False])])
        self.assertTrue(np.isnan(ev["val_decision_top1"]))
        self.assertAlmostEqual(ev["val_balanced_top1"], 0.5)


class TrainTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="intentnav-train-")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def train_synthetic(self, tag, shards, seed, epochs, *extra):
        """Trains on a fresh 1200-sample synthetic corpus (3..6 candidates,
        a 20 % validation split); returns (corpus dir, out dir, metrics)."""
        corpus = os.path.join(self.tmp, "c" + tag)
        write_synthetic_corpus(corpus, 1200, shards=shards, seed=seed,
                               min_candidates=3, max_candidates=6)
        out = os.path.join(self.tmp, "run" + tag)
        train_main(["--corpus", corpus, "--out", out, "--epochs", str(epochs),
                    "--batch-size", "32", "--threads", "1",
                    "--val-fraction", "0.2", "--quiet", *extra])
        with open(os.path.join(out, "metrics.json")) as fh:
            return corpus, out, json.load(fh)

    def test_learns_synthetic_rule_and_exports(self):
        corpus, out, m = self.train_synthetic("1", 2, 11, 2)
        c = load_corpus(corpus)
        _, va = split_by_episode(c, 0.2, 42)
        chance = float(np.mean([1.0 / c.num_candidates(i) for i in va]))
        top1 = m["final"]["val_top1"]
        self.assertGreater(top1, chance + 0.25, f"chance {chance:.2f}")
        self.assertEqual(len(m["history"]), 2)
        self.assertGreater(m["final"]["val_target_commit"], 0.8)
        self.assertTrue(os.path.isfile(os.path.join(out, "checkpoint.pt")))
        meta = json.load(open(os.path.join(out, "model", "model.json")))
        self.assertEqual(meta["format"], MODEL_FORMAT)
        self.assertEqual(meta["categories"], CATEGORIES)
        self.assertEqual((meta["bev_size"], meta["ego_size"],
                          meta["embed_dim"], meta["max_candidates"]),
                         (64, 32, 64, 32))
        tr = meta["training"]
        self.assertEqual((tr["label_strategy"], tr["objective"],
                          tr["no_visual_memory"], tr["samples"], tr["seed"]),
                         (2, "target_safe", False, 1200, 42))
        self.assertEqual(tr["torch_version"], torch.__version__)
        # The export CLI reproduces the same directory from the checkpoint.
        out2 = os.path.join(self.tmp, "model2")
        env = dict(os.environ, PYTHONPATH=TRAINING_DIR)
        subprocess.run([sys.executable, "-W", "ignore", "-m",
                        "intentnav_training.export", "--checkpoint",
                        os.path.join(out, "checkpoint.pt"), "--out", out2],
                       check=True, env=env, capture_output=True)
        for f in ("ego_encoder.pt", "selector_head.pt", "model.json"):
            self.assertTrue(os.path.isfile(os.path.join(out2, f)))
            self.assertLess(os.path.getsize(os.path.join(out2, f)), 2 << 20)

    def test_visit_feature_and_room_aux_run(self):
        # Five geometry features and the room-type head: the synthetic room
        # type follows from the goal and the memory frame (synthetic.py), so
        # the head must beat always answering the majority ("hallway").
        corpus, out, m = self.train_synthetic(
            "4", 1, 17, 4, "--path-distance", "--visit-distance",
            "--room-aux", "1.0")
        c = load_corpus(corpus)
        _, va = split_by_episode(c, 0.2, 42)
        rooms = np.concatenate([c.room[c.offsets[i]:c.offsets[i + 1]]
                                for i in va])
        rooms = rooms[rooms >= 0]
        majority = float(np.mean(rooms == ROOM_TYPES.index("hallway")))
        self.assertGreater(m["final"]["val_room_accuracy"], majority + 0.05,
                           f"majority {majority:.2f}")
        meta = json.load(open(os.path.join(out, "model", "model.json")))
        self.assertEqual(meta["geometry_features"], 5)
        self.assertEqual(meta["training"]["room_aux"], 1.0)
        # The exported head takes five features and has no room output.
        head = torch.jit.load(os.path.join(out, "model", "selector_head.pt"))
        with torch.no_grad():
            z = head(torch.zeros(1, 64, 64, 3, dtype=torch.uint8),
                     torch.tensor([3]), torch.tensor([[0.0, 1.0]]),
                     torch.randn(1, 3, 64), torch.ones(1, 3),
                     torch.randn(1, 3, 5), torch.tensor([[0, 0, 1]]))
        self.assertEqual(tuple(z.shape), (1, 3))
        for bad in (["--visit-distance"], ["--room-aux", "-1"],
                    ["--room-aux", "nan"]):
            with self.assertRaisesRegex(ValueError, "visit-distance|room-aux"):
                train_main(["--corpus", corpus, "--out", out, "--quiet"] + bad)

    def test_no_visual_memory_run(self):
        corpus = os.path.join(self.tmp, "c3")
        write_synthetic_corpus(corpus, 96, shards=1, seed=13,
                               max_candidates=4)
        out = os.path.join(self.tmp, "run3")
        train_main(["--corpus", corpus, "--out", out, "--epochs", "1",
                    "--batch-size", "16", "--threads", "1",
                    "--no-visual-memory", "--objective", "hard",
                    "--label-strategy", "0", "--max-minutes", "0",
                    "--decision-weight", "3", "--keep-epochs", "--quiet"])
        m = json.load(open(os.path.join(out, "metrics.json")))
        self.assertTrue(m["stopped_by_time_cap"])
        self.assertEqual(m["history"][-1]["steps"], 1)
        meta = json.load(open(os.path.join(out, "model", "model.json")))
        self.assertTrue(meta["training"]["no_visual_memory"])
        self.assertEqual(meta["training"]["objective"], "hard")
        self.assertEqual(meta["training"]["label_strategy"], 0)
        self.assertEqual(meta["training"]["decision_weight"], 3.0)
        self.assertEqual(meta["training"]["select_by"], "top1")
        self.assertEqual(m["select_by"], "top1")
        self.assertEqual(meta["geometry_features"], 3)
        self.assertTrue(os.path.isfile(os.path.join(out,
                                                    "checkpoint_epoch1.pt")))
        for bad in ("0", "-2", "nan", "inf"):
            with self.assertRaisesRegex(ValueError, "decision-weight"):
                train_main(["--corpus", corpus, "--out", out,
                            "--decision-weight", bad, "--quiet"])
        head = torch.jit.load(os.path.join(out, "model", "selector_head.pt"))
        args = (torch.zeros(1, 64, 64, 3, dtype=torch.uint8),
                torch.tensor([3]), torch.tensor([[0.0, 1.0]]))
        geo, ct = torch.randn(1, 4, 3), torch.tensor([[0, 0, 0, 1]])
        e = torch.randn(1, 4, 64)
        with torch.no_grad():
            a = head(*args, e, torch.ones(1, 4), geo, ct)
            b = head(*args, -e, torch.ones(1, 4), geo, ct)
        torch.testing.assert_close(a, b, atol=0, rtol=0)

    def test_distributed_two_ranks_stay_identical(self):
        corpus = os.path.join(self.tmp, "c2")
        write_synthetic_corpus(corpus, 160, shards=2, seed=12,
                               max_candidates=5)
        out = os.path.join(self.tmp, "run2")
        train_main(["--corpus", corpus, "--out", out, "--epochs", "1",
                    "--batch-size", "16", "--threads", "1",
                    "--world-size", "2", "--no-export", "--quiet"])
        m = json.load(open(os.path.join(out, "metrics.json")))
        self.assertEqual(m["world_size"], 2)
        sums = m["rank_param_checksums"]
        self.assertEqual(len(sums), 2)
        self.assertEqual(sums[0], sums[1])
        self.assertTrue(m["ranks_in_sync"])
        self.assertGreater(m["history"][0]["steps"], 1)


if __name__ == "__main__":
    unittest.main()
