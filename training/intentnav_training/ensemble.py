"""Combines exported selector models into one model directory the SDK loads as is:

    python3 -m intentnav_training.ensemble --out DIR MODEL_DIR [MODEL_DIR ...]

The members' ego encoders run side by side and their embeddings are concatenated
(embed_dim is the sum), so the SDK still encodes each memory frame once and caches
one row. The head gives each member its slice of that row and returns the mean of
the members' log-softmax over the candidates: the log of the geometric mean of
their distributions, a restricted softmax like each member's own. Members must
agree on everything but the embedding (sizes, candidate types, geometry features,
categories); the SDK's C++ side needs no change.

Why: the members differ only in their training seed, and a single model's
closed-loop SR and SPL vary by several points from seed to seed; averaging
removes part of that variance at the cost of one head and one encoder per member.
"""
from __future__ import annotations

import argparse
import json
import os
from typing import List

import torch
from torch import Tensor, nn

from . import MODEL_FORMAT
from .export import LEGACY_DEFAULTS

# model.json fields that every member must share.
SHARED_FIELDS = ("format", "bev_size", "ego_size", "max_candidates", "candidate_types",
                 "geometry_features", "categories")


class EgoEnsemble(nn.Module):
    def __init__(self, encoders: List[torch.jit.ScriptModule]) -> None:
        super().__init__()
        self.encoders = nn.ModuleList(encoders)

    def forward(self, images: Tensor) -> Tensor:
        rows: List[Tensor] = []
        for enc in self.encoders:
            rows.append(enc(images))
        return torch.cat(rows, dim=1)


class HeadEnsemble(nn.Module):
    def __init__(self, heads: List[torch.jit.ScriptModule], embed_dims: List[int]) -> None:
        super().__init__()
        self.heads = nn.ModuleList(heads)
        self.offsets: List[int] = [0]
        for e in embed_dims:
            self.offsets.append(self.offsets[-1] + e)

    def forward(self, bev: Tensor, goal: Tensor, state: Tensor, ego: Tensor,
                has_image: Tensor, geometry: Tensor, ctype: Tensor) -> Tensor:
        total = torch.zeros(ctype.shape[0], ctype.shape[1], dtype=torch.float32,
                            device=ctype.device)
        for i, head in enumerate(self.heads):
            part = ego[:, :, self.offsets[i]:self.offsets[i + 1]]
            logits = head(bev, goal, state, part, has_image, geometry, ctype)
            total = total + torch.log_softmax(logits, dim=-1)
        return total / float(len(self.offsets) - 1)


def read_meta(model_dir: str) -> dict:
    path = os.path.join(model_dir, "model.json")
    with open(path, encoding="utf-8") as f:
        meta = json.load(f)
    if meta.get("format") != MODEL_FORMAT:
        raise ValueError(f"{path}: format is not {MODEL_FORMAT}")
    if not isinstance(meta.get("embed_dim"), int) or meta["embed_dim"] < 1:
        raise ValueError(f"{path}: no positive integer embed_dim")
    return {**LEGACY_DEFAULTS, **meta}


def build_ensemble(model_dirs: List[str], out_dir: str) -> str:
    if not model_dirs:
        raise ValueError("give at least one member model directory")
    metas = [read_meta(d) for d in model_dirs]
    for d, m in zip(model_dirs[1:], metas[1:]):
        for k in SHARED_FIELDS:
            if m.get(k) != metas[0].get(k):
                raise ValueError(f"{d}: {k} is {m.get(k)!r}, the first member has "
                                 f"{metas[0].get(k)!r}; members must agree on {k}")
    encoders = [torch.jit.load(os.path.join(d, "ego_encoder.pt")) for d in model_dirs]
    heads = [torch.jit.load(os.path.join(d, "selector_head.pt")) for d in model_dirs]
    dims = [m["embed_dim"] for m in metas]
    ego = torch.jit.script(EgoEnsemble(encoders))
    head = torch.jit.script(HeadEnsemble(heads, dims))
    os.makedirs(out_dir, exist_ok=True)
    ego.save(os.path.join(out_dir, "ego_encoder.pt"))
    head.save(os.path.join(out_dir, "selector_head.pt"))
    meta = {k: metas[0][k] for k in SHARED_FIELDS}
    meta["embed_dim"] = sum(dims)
    meta["training"] = {"ensemble_of": [
        {"model": os.path.basename(os.path.normpath(d)), "embed_dim": m["embed_dim"],
         "training": m.get("training", {})} for d, m in zip(model_dirs, metas)]}
    with open(os.path.join(out_dir, "model.json"), "w", encoding="utf-8") as f:
        json.dump(meta, f, indent=2)
    return out_dir


def main(argv: List[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m intentnav_training.ensemble",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output model directory")
    ap.add_argument("members", nargs="+", help="exported model directories")
    a = ap.parse_args(argv)
    print(build_ensemble(a.members, a.out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
