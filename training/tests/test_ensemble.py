"""ensemble: the combined model directory equals the mean of its members'
log-softmax, keeps the SDK's module signatures, and refuses members that
disagree."""
import json
import os
import shutil
import tempfile
import unittest

import torch

from intentnav_training.ensemble import build_ensemble
from intentnav_training.export import export_checkpoint
from intentnav_training.model import CandidatePolicy, ModelConfig
from tests.test_model import random_inputs, run, trained_like

torch.set_num_threads(1)


def exported(tmp, name, seed, cfg=None, categories=("chair",)):
    torch.manual_seed(seed)  # members differ by their initialisation
    m = trained_like(CandidatePolicy(cfg or ModelConfig()))
    ck = os.path.join(tmp, f"{name}.pt")
    torch.save({"model": m.state_dict(), "config": m.cfg.to_dict(),
                "categories": list(categories), "training": {"seed": seed}}, ck)
    return m, export_checkpoint(ck, os.path.join(tmp, name))


class EnsembleTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="intentnav-ensemble-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def test_the_ensemble_is_the_mean_of_the_members_log_softmax(self):
        cfg = ModelConfig(geometry_features=5)
        (m1, d1), (m2, d2) = (exported(self.tmp, "a", 1, cfg),
                              exported(self.tmp, "b", 2, cfg))
        out = build_ensemble([d1, d2], os.path.join(self.tmp, "ens"))
        with open(os.path.join(out, "model.json")) as f:
            meta = json.load(f)
        self.assertEqual(meta["embed_dim"], 128)
        self.assertEqual(meta["geometry_features"], 5)
        self.assertEqual([e["training"]["seed"] for e in meta["training"]["ensemble_of"]],
                         [1, 2])
        ego = torch.jit.load(os.path.join(out, "ego_encoder.pt"))
        head = torch.jit.load(os.path.join(out, "selector_head.pt"))
        for n, seed in ((1, 3), (6, 4), (32, 5)):
            x = random_inputs(1, n, seed=seed, geometry_features=5)
            with torch.no_grad():
                want = 0.5 * (torch.log_softmax(run(m1, x), -1) +
                              torch.log_softmax(run(m2, x), -1))
                emb = ego(x["ego"][0])
                self.assertEqual(tuple(emb.shape), (n, 128))
                got = head(x["bev"], x["goal"], x["state"], emb.unsqueeze(0),
                           x["has_image"], x["geometry"], x["ctype"])
            self.assertEqual(tuple(got.shape), (1, n))
            torch.testing.assert_close(got, want, atol=1e-5, rtol=0)
            # Still a distribution over the candidates, as the SDK's softmax expects.
            self.assertLessEqual(float(torch.logsumexp(got, -1)), 1e-6)

    def test_a_single_member_keeps_its_choices(self):
        m, d = exported(self.tmp, "a", 1)
        out = build_ensemble([d], os.path.join(self.tmp, "one"))
        ego = torch.jit.load(os.path.join(out, "ego_encoder.pt"))
        head = torch.jit.load(os.path.join(out, "selector_head.pt"))
        x = random_inputs(1, 9, seed=7)
        with torch.no_grad():
            got = head(x["bev"], x["goal"], x["state"], ego(x["ego"][0]).unsqueeze(0),
                       x["has_image"], x["geometry"], x["ctype"])
            torch.testing.assert_close(got, torch.log_softmax(run(m, x), -1),
                                       atol=1e-5, rtol=0)

    def test_members_that_disagree_are_refused(self):
        _, d3 = exported(self.tmp, "g3", 1)
        _, d5 = exported(self.tmp, "g5", 2, ModelConfig(geometry_features=5))
        with self.assertRaisesRegex(ValueError, "geometry_features"):
            build_ensemble([d3, d5], os.path.join(self.tmp, "x"))
        _, dc = exported(self.tmp, "cat", 3, categories=("chair", "bed"))
        with self.assertRaisesRegex(ValueError, "categories"):
            build_ensemble([d3, dc], os.path.join(self.tmp, "y"))
        with self.assertRaises(ValueError):
            build_ensemble([], os.path.join(self.tmp, "z"))
        with open(os.path.join(d3, "model.json"), "w") as f:
            json.dump({"format": "something-else"}, f)
        with self.assertRaisesRegex(ValueError, "format"):
            build_ensemble([d3], os.path.join(self.tmp, "w"))
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "x")))


if __name__ == "__main__":
    unittest.main()
