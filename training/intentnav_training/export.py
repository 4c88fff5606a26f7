"""Exports a training checkpoint to the SDK's model directory:

    ego_encoder.pt    TorchScript, uint8 [N, 32, 32, 3] -> float32 [N, E]
    selector_head.pt  TorchScript, (bev uint8 [1,64,64,3], goal int64 [1],
                      state float32 [1,2], ego float32 [1,N,E],
                      has_image float32 [1,N], geometry float32 [1,N,G],
                      ctype int64 [1,N]) -> logits float32 [1,N]
    model.json        format, sizes, candidate types, geometry features G
                      (3: eq. 4; 4: plus the path length; 5: plus the
                      distance from the trajectory), categories and
                      training provenance

The split lets the SDK encode each ego memory once, when it is created, and
cache the embedding; ego_encoder followed by selector_head reproduces the full
model's logits.

CLI: python3 -m intentnav_training.export --checkpoint X --out DIR
"""
from __future__ import annotations

import argparse
import json
import math
import os
from typing import Tuple

import torch

from . import BEV_SIZE, EGO_SIZE, MAX_CANDIDATES, MODEL_FORMAT
from .model import CandidatePolicy, ModelConfig, SelectorHead


# What checkpoints and model.json files that predate a field mean by its
# absence: two candidate types (before the followed type) and three geometry
# features (before the path length). The SDK reads model.json the same way.
LEGACY_DEFAULTS = {"candidate_types": 2, "geometry_features": 3}


def load_checkpoint(path: str) -> Tuple[CandidatePolicy, dict]:
    ck = torch.load(path, map_location="cpu")
    model = CandidatePolicy(ModelConfig(**{**LEGACY_DEFAULTS, **ck["config"]}))
    model.load_state_dict(ck["model"])
    model.eval()
    return model, ck


def script_modules(model: CandidatePolicy
                   ) -> Tuple[torch.jit.ScriptModule, torch.jit.ScriptModule]:
    model.eval()
    ego = torch.jit.script(model.ego_encoder)
    head = torch.jit.script(SelectorHead(model.head))
    return ego, head


def _finite_or_none(x):
    return x if isinstance(x, (int, float)) and math.isfinite(x) else None


def export_checkpoint(checkpoint: str, out_dir: str) -> str:
    model, ck = load_checkpoint(checkpoint)
    ego, head = script_modules(model)
    os.makedirs(out_dir, exist_ok=True)
    ego.save(os.path.join(out_dir, "ego_encoder.pt"))
    head.save(os.path.join(out_dir, "selector_head.pt"))
    tr = dict(ck.get("training", {}))
    for k in ("val_top1", "val_target_commit", "val_decision_top1",
              "val_balanced_top1", "val_room_accuracy"):
        if k in tr:
            tr[k] = _finite_or_none(tr[k])
    meta = {"format": MODEL_FORMAT, "bev_size": BEV_SIZE,
            "ego_size": EGO_SIZE, "embed_dim": model.embed_dim,
            "max_candidates": MAX_CANDIDATES,
            "candidate_types": model.cfg.candidate_types,
            "geometry_features": model.cfg.geometry_features,
            "categories": list(ck["categories"]),
            "training": tr}
    with open(os.path.join(out_dir, "model.json"), "w") as fh:
        json.dump(meta, fh, indent=2)
    return out_dir


def main() -> None:
    ap = argparse.ArgumentParser(prog="python3 -m intentnav_training.export",
                                 description="Export a checkpoint for the SDK")
    ap.add_argument("--checkpoint", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    print(export_checkpoint(a.checkpoint, a.out))


if __name__ == "__main__":
    main()
