#!/usr/bin/env python3
"""Writes an analytic `intentnav-selector/1` model for the learned selector's tests and bench.

Usage: make_reference_model.py OUT_DIR

ego_encoder(images uint8 [M, S, S, 3]) = the mean colour per channel / 255  (E = 3).
selector_head logits, per candidate i (test_learned_selector.cpp computes the same):
    A * has_image[i] * dot(ego[i], goal_colour(goal))
  - B * geometry[i, 0]
  - P * geometry[i, 3]     (the path feature, when the selector passes 4 features:
                            geometry_features 4 in model.json; 3 leaves it out)
  + V * geometry[i, 4]     (the visit feature, only with geometry_features 5)
  + C * ctype[i]           (0 frontier, 1 target, 2 the followed frontier: candidate_types 3)
  + D * (state[0] * geometry[i, 1] + state[1] * geometry[i, 2])
  + mean(bev) / 255        (the same for every candidate: no effect on the probabilities)
goal_colour(k) = [cos(2 pi k / K), sin(2 pi k / K), 0.5 if k is odd else -0.5], K categories.
"""
import json
import math
import os
import sys

import torch

CATEGORIES = [
    "chair", "table", "picture", "cabinet", "cushion", "sofa", "bed", "chest_of_drawers",
    "plant", "sink", "toilet", "stool", "towel", "tv_monitor", "shower", "bathtub", "counter",
    "fireplace", "gym_equipment", "seating", "clothes",
]
A, B, C, D, P, V = 8.0, 4.0, 50.0, 0.5, 4.0, 4.0


def goal_colours():
    k = len(CATEGORIES)
    return torch.tensor([[math.cos(2 * math.pi * i / k), math.sin(2 * math.pi * i / k),
                          0.5 if i % 2 else -0.5] for i in range(k)], dtype=torch.float32)


class EgoEncoder(torch.nn.Module):
    def forward(self, images: torch.Tensor) -> torch.Tensor:
        return images.to(torch.float32).mean(dim=(1, 2)) / 255.0


class SelectorHead(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.register_buffer("colours", goal_colours())
        self.a, self.b, self.c, self.d, self.p, self.v = A, B, C, D, P, V

    def forward(self, bev: torch.Tensor, goal: torch.Tensor, state: torch.Tensor,
                ego: torch.Tensor, has_image: torch.Tensor, geometry: torch.Tensor,
                ctype: torch.Tensor) -> torch.Tensor:
        colour = self.colours[goal]  # [1, 3]
        match = (ego * colour.unsqueeze(1)).sum(dim=2)  # [1, N]
        turn = state[:, 0:1] * geometry[:, :, 1] + state[:, 1:2] * geometry[:, :, 2]
        shift = bev.to(torch.float32).mean() / 255.0
        z = (self.a * has_image * match - self.b * geometry[:, :, 0]
             + self.c * ctype.to(torch.float32) + self.d * turn + shift)
        if geometry.size(2) > 3:
            z = z - self.p * geometry[:, :, 3]
        if geometry.size(2) > 4:
            z = z + self.v * geometry[:, :, 4]
        return z


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    torch.jit.script(EgoEncoder()).save(os.path.join(out, "ego_encoder.pt"))
    torch.jit.script(SelectorHead()).save(os.path.join(out, "selector_head.pt"))
    meta = {"format": "intentnav-selector/1", "bev_size": 64, "ego_size": 32, "embed_dim": 3,
            "max_candidates": 32, "candidate_types": 3, "geometry_features": 4,
            "categories": CATEGORIES,
            "training": {"kind": "analytic reference (tests/policy/make_reference_model.py)",
                         "A": A, "B": B, "C": C, "D": D, "P": P, "V": V}}
    with open(os.path.join(out, "model.json"), "w") as f:
        json.dump(meta, f, indent=2)
    print("reference model written to", out)


if __name__ == "__main__":
    main()
