"""Model structure: permutation equivariance, export split == eager model,
no-visual-memory hides images, size budget."""
import json
import os
import shutil
import tempfile
import unittest

import torch

from intentnav_training.export import export_checkpoint
from intentnav_training.model import (CandidatePolicy, ModelConfig,
                                      SelectorHead, count_parameters)

torch.set_num_threads(1)


def random_inputs(B, N, seed=0, pad=None, geometry_features=3):
    g = torch.Generator().manual_seed(seed)
    mask = torch.ones(B, N, dtype=torch.bool)
    if pad:
        mask[0, N - pad:] = False
    ctype = torch.zeros(B, N, dtype=torch.int64)
    ctype[:, -1] = 1
    has = (torch.rand(B, N, generator=g) > 0.3).float()
    return dict(
        bev=torch.randint(0, 256, (B, 64, 64, 3), generator=g,
                          dtype=torch.uint8),
        goal=torch.randint(0, 21, (B,), generator=g),
        state=torch.tensor([[0.6, 0.8]] * B),
        ego=torch.randint(0, 256, (B, N, 32, 32, 3), generator=g,
                          dtype=torch.uint8),
        has_image=has, geometry=torch.randn(B, N, geometry_features,
                                                      generator=g),
        ctype=ctype, mask=mask)


def run(model, x):
    return model(x["bev"], x["goal"], x["state"], x["ego"], x["has_image"],
                 x["geometry"], x["ctype"], x["mask"])


def trained_like(model):
    # Perturb the zero/one-initialised parameters so the tests do not pass
    # by accident of symmetric initialisation.
    g = torch.Generator().manual_seed(1)
    with torch.no_grad():
        for p in model.parameters():
            p.add_(0.05 * torch.randn(p.shape, generator=g))
    return model.eval()


class ModelTest(unittest.TestCase):
    def test_budget(self):
        m = CandidatePolicy()
        self.assertLess(count_parameters(m), 500_000)
        self.assertEqual(m.embed_dim, 64)

    def test_permutation_equivariance(self):
        torch.manual_seed(0)
        m = trained_like(CandidatePolicy())
        x = random_inputs(2, 9, pad=3)
        perm = torch.tensor([4, 0, 8, 2, 7, 1, 6, 3, 5])
        y = dict(x)
        for k in ("ego", "has_image", "geometry", "ctype", "mask"):
            y[k] = x[k][:, perm]
        with torch.no_grad():
            a, b = run(m, x), run(m, y)
        torch.testing.assert_close(a[:, perm], b, atol=1e-5, rtol=1e-5)
        self.assertTrue(torch.isinf(a[~x["mask"]]).all())
        self.assertTrue(torch.isfinite(a[x["mask"]]).all())

    def test_padding_does_not_change_logits(self):
        m = trained_like(CandidatePolicy())
        x = random_inputs(1, 6)
        y = random_inputs(1, 9, pad=3)
        for k in ("ego", "has_image", "geometry", "ctype"):
            y[k][:, :6] = x[k]
        for k in ("bev", "goal", "state"):
            y[k] = x[k]
        with torch.no_grad():
            torch.testing.assert_close(run(m, x), run(m, y)[:, :6],
                                       atol=1e-5, rtol=1e-5)

    def test_export_round_trip(self):
        torch.manual_seed(0)
        m = trained_like(CandidatePolicy())
        tmp = tempfile.mkdtemp(prefix="intentnav-export-")
        try:
            ck = os.path.join(tmp, "checkpoint.pt")
            torch.save({"model": m.state_dict(),
                        "config": m.cfg.to_dict(),
                        "categories": ["chair"], "training": {}}, ck)
            out = export_checkpoint(ck, os.path.join(tmp, "model"))
            ego = torch.jit.load(os.path.join(out, "ego_encoder.pt"))
            head = torch.jit.load(os.path.join(out, "selector_head.pt"))
            for name in ("ego_encoder.pt", "selector_head.pt"):
                self.assertLess(os.path.getsize(os.path.join(out, name)),
                                2 * 1024 * 1024)
            for N, seed in ((1, 1), (7, 2), (32, 3)):
                x = random_inputs(1, N, seed=seed)
                with torch.no_grad():
                    ref = run(m, x)
                    emb = ego(x["ego"][0]).unsqueeze(0)
                    self.assertEqual(emb.dtype, torch.float32)
                    self.assertEqual(tuple(emb.shape), (1, N, 64))
                    # Garbage embeddings where has_image = 0 must not matter.
                    emb = torch.where(x["has_image"].unsqueeze(-1) > 0, emb,
                                      torch.full_like(emb, 1e3))
                    got = head(x["bev"], x["goal"], x["state"], emb,
                               x["has_image"], x["geometry"], x["ctype"])
                self.assertEqual(tuple(got.shape), (1, N))
                torch.testing.assert_close(got, ref, atol=1e-5, rtol=0)
        finally:
            shutil.rmtree(tmp)

    def test_export_records_the_geometry_width(self):
        # A four-feature model says so in model.json (the SDK then appends
        # PathFeature); a checkpoint from before the field loads as three.
        tmp = tempfile.mkdtemp(prefix="intentnav-export-")
        try:
            for cfg, stored, want in (
                    (ModelConfig(geometry_features=4), None, 4),
                    (ModelConfig(), "drop", 3)):
                m = trained_like(CandidatePolicy(cfg))
                conf = m.cfg.to_dict()
                if stored == "drop":
                    del conf["geometry_features"]
                ck = os.path.join(tmp, f"ck{want}.pt")
                torch.save({"model": m.state_dict(), "config": conf,
                            "categories": ["chair"], "training": {}}, ck)
                out = export_checkpoint(ck, os.path.join(tmp, f"m{want}"))
                meta = json.load(open(os.path.join(out, "model.json")))
                self.assertEqual(meta["geometry_features"], want)
                head = torch.jit.load(os.path.join(out, "selector_head.pt"))
                x = random_inputs(1, 5, geometry_features=want)
                emb = torch.zeros(1, 5, 64)
                got = head(x["bev"], x["goal"], x["state"], emb,
                           torch.zeros(1, 5), x["geometry"], x["ctype"])
                self.assertTrue(torch.isfinite(got).all())
        finally:
            shutil.rmtree(tmp)

    def test_no_visual_memory_ignores_ego(self):
        m = trained_like(CandidatePolicy(ModelConfig(use_visual_memory=False)))
        x = random_inputs(2, 8)
        y = dict(x)
        y["ego"] = 255 - x["ego"]
        with torch.no_grad():
            a, b = run(m, x), run(m, y)
            torch.testing.assert_close(a, b, atol=0, rtol=0)
            # The exported head ignores ego even if the caller claims images.
            head = torch.jit.script(SelectorHead(m.head))
            e1 = torch.randn(1, 8, 64)
            h = torch.ones(1, 8)
            args = (x["bev"][:1], x["goal"][:1], x["state"][:1])
            r1 = head(*args, e1, h, x["geometry"][:1], x["ctype"][:1])
            r2 = head(*args, -e1, h, x["geometry"][:1], x["ctype"][:1])
            torch.testing.assert_close(r1, r2, atol=0, rtol=0)
        # With visual memory the pixels do matter (the test above means
        # something).
        m2 = trained_like(CandidatePolicy())
        with torch.no_grad():
            self.assertFalse(torch.allclose(run(m2, x), run(m2, y)))


if __name__ == "__main__":
    unittest.main()
