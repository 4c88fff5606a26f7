"""Intent-Aligned Objective against eq. 5-6 computed by hand."""
import math
import unittest

import torch

from intentnav_training.objective import (SIGMA_RAD, angular_soft_target,
                                          intent_aligned_loss, kappa_for)

torch.set_num_threads(1)


def hand_loss(logits, bearings, y, lam=0.3, sigma=0.436, soft=True):
    """Plain-Python eq. 5-6 for one step."""
    kappa = sigma ** -2
    d = [math.atan2(math.sin(b - bearings[y]), math.cos(b - bearings[y]))
         for b in bearings]
    e = [math.exp(kappa * (math.cos(x) - 1)) for x in d]
    q = [v / sum(e) for v in e]
    z = sum(math.exp(v) for v in logits)
    logp = [v - math.log(z) for v in logits]
    hard = -logp[y]
    if not soft:
        return hard, q
    return (1 - lam) * hard + lam * -sum(qi * li for qi, li in
                                         zip(q, logp)), q


class ObjectiveTest(unittest.TestCase):
    # Bearings 3.0 and -3.0 are 0.283 rad apart across +-pi; 0.0 is opposite.
    logits = [0.5, 1.5, -0.2]
    bearings = [3.0, -3.0, 0.0]

    def batch(self, pad=False):
        lg = torch.tensor([self.logits + ([7.0] if pad else [])])
        br = torch.tensor([self.bearings + ([3.0] if pad else [])])
        mask = torch.tensor([[True, True, True] + ([False] if pad else [])])
        return lg, br, mask

    def test_kappa(self):
        self.assertAlmostEqual(SIGMA_RAD, 0.436)
        self.assertAlmostEqual(kappa_for(), 1 / 0.436 ** 2, places=9)
        self.assertAlmostEqual(kappa_for(), 5.2605, places=3)

    def test_soft_target_wraps_around_pi(self):
        lg, br, mask = self.batch()
        q = angular_soft_target(br, torch.tensor([0]), mask)[0]
        _, q_ref = hand_loss(self.logits, self.bearings, 0)
        for a, b in zip(q.tolist(), q_ref):
            self.assertAlmostEqual(a, b, places=6)
        # Without wrapping, -3.0 would look 6 rad away and get ~0 mass.
        self.assertGreater(q[1].item(), 0.6 * q[0].item())
        self.assertLess(q[2].item(), 1e-4)

    def test_frontier_step_blended(self):
        lg, br, mask = self.batch()
        ref, _ = hand_loss(self.logits, self.bearings, 0)
        for mode in ("target_safe", "soft_everywhere"):
            got = intent_aligned_loss(lg, torch.tensor([0]), mask, br,
                                      torch.tensor([False]), mode)
            self.assertAlmostEqual(got.item(), ref, places=5)
        hard, _ = hand_loss(self.logits, self.bearings, 0, soft=False)
        got = intent_aligned_loss(lg, torch.tensor([0]), mask, br,
                                  torch.tensor([False]), "hard")
        self.assertAlmostEqual(got.item(), hard, places=5)
        self.assertNotAlmostEqual(ref, hard, places=3)

    def test_target_step_hard_only(self):
        lg, br, mask = self.batch()
        hard, _ = hand_loss(self.logits, self.bearings, 2, soft=False)
        blended, _ = hand_loss(self.logits, self.bearings, 2)
        got = intent_aligned_loss(lg, torch.tensor([2]), mask, br,
                                  torch.tensor([True]), "target_safe")
        self.assertAlmostEqual(got.item(), hard, places=5)
        got = intent_aligned_loss(lg, torch.tensor([2]), mask, br,
                                  torch.tensor([True]), "soft_everywhere")
        self.assertAlmostEqual(got.item(), blended, places=5)

    def test_padding_ignored(self):
        ref, _ = hand_loss(self.logits, self.bearings, 1)
        lg, br, mask = self.batch(pad=True)
        lg.requires_grad_(True)
        got = intent_aligned_loss(lg, torch.tensor([1]), mask, br,
                                  torch.tensor([False]))
        self.assertAlmostEqual(got.item(), ref, places=5)
        got.backward()
        self.assertTrue(torch.isfinite(lg.grad).all())
        self.assertEqual(lg.grad[0, 3].item(), 0.0)

    def test_batch_mean(self):
        lg = torch.tensor([self.logits, [0.0, 2.0, 1.0]])
        br = torch.tensor([self.bearings, [0.1, 1.0, -2.0]])
        mask = torch.ones(2, 3, dtype=torch.bool)
        a, _ = hand_loss(self.logits, self.bearings, 0)
        b, _ = hand_loss([0.0, 2.0, 1.0], [0.1, 1.0, -2.0], 2, soft=False)
        got = intent_aligned_loss(lg, torch.tensor([0, 2]), mask, br,
                                  torch.tensor([False, True]))
        self.assertAlmostEqual(got.item(), (a + b) / 2, places=5)
        # Per-sample weights (decision steps): a weighted mean of the same
        # per-step losses; all-ones weights are the plain mean.
        for mode in ("target_safe", "hard", "soft_everywhere"):
            plain = intent_aligned_loss(lg, torch.tensor([0, 2]), mask, br,
                                        torch.tensor([False, True]), mode)
            ones = intent_aligned_loss(lg, torch.tensor([0, 2]), mask, br,
                                       torch.tensor([False, True]), mode,
                                       weight=torch.ones(2))
            self.assertAlmostEqual(ones.item(), plain.item(), places=6)
        got = intent_aligned_loss(lg, torch.tensor([0, 2]), mask, br,
                                  torch.tensor([False, True]),
                                  weight=torch.tensor([4.0, 1.0]))
        self.assertAlmostEqual(got.item(), (4 * a + b) / 5, places=5)

    def test_bad_mode(self):
        lg, br, mask = self.batch()
        with self.assertRaises(ValueError):
            intent_aligned_loss(lg, torch.tensor([0]), mask, br,
                                torch.tensor([False]), "nope")


if __name__ == "__main__":
    unittest.main()
