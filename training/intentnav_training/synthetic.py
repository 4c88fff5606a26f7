"""Writes a small synthetic corpus in exactly the C++ labeling tool's format.

Ground-truth rule (learnable, needs goal + ego memory + candidate type):
every goal category has a colour; on frontier steps exactly one frontier's ego
memory shows the goal colour (labels "1" and "2" point at it), distractor
frontiers show other categories' colours or have no image; label "0" is the
frontier closest to the agent heading (pose-heading matching stand-in). On
target steps a target candidate is appended last, its memory also shows the
goal colour, and all three labels point at it.

CLI: python3 -m intentnav_training.synthetic --out DIR --samples 5000
"""
from __future__ import annotations

import argparse
import colorsys
import json
import math
import os
from typing import List

import numpy as np

from . import (BEV_SIZE, CATEGORIES, CORPUS_FORMAT, EGO_SIZE, MAX_CANDIDATES,
               ROOM_TYPES)

CROP_WIDTH_M = 22.4        # local BEV crop width W (paper App. A)
M_PER_PX = CROP_WIDTH_M / BEV_SIZE


def category_colours() -> np.ndarray:
    """[21, 3] uint8, evenly spaced hues so every pair is separable."""
    cols = [colorsys.hsv_to_rgb(i / len(CATEGORIES), 0.85, 0.9)
            for i in range(len(CATEGORIES))]
    return (np.array(cols) * 255).astype(np.uint8)


def _ego_image(rng: np.random.Generator, colour: np.ndarray) -> np.ndarray:
    img = np.empty((EGO_SIZE, EGO_SIZE, 3), np.int16)
    img[:] = colour.astype(np.int16)
    # Darker lower half (a "floor") plus noise, so images are not constant.
    img[EGO_SIZE // 2:] //= 2
    img += rng.integers(-20, 21, img.shape, dtype=np.int16)
    return np.clip(img, 0, 255).astype(np.uint8)


def write_shard(shard_dir: str, samples: int, rng: np.random.Generator,
                shard_tag: str, min_candidates: int = 2,
                max_candidates: int = MAX_CANDIDATES,
                target_fraction: float = 0.2, no_image_fraction: float = 0.15,
                steps_per_episode: int = 20) -> None:
    os.makedirs(shard_dir, exist_ok=True)
    palette = category_colours()
    bev = np.zeros((samples, BEV_SIZE, BEV_SIZE, 3), np.uint8)
    ego_rows: List[np.ndarray] = []
    lines: List[str] = []
    for k in range(samples):
        goal = int(rng.integers(len(CATEGORIES)))
        agent = rng.uniform(-20, 20, 2)
        yaw = float(rng.uniform(-math.pi, math.pi))
        target = bool(rng.random() < target_fraction)
        n_front = int(rng.integers(max(min_candidates - int(target), 1),
                                   max_candidates - int(target) + 1))
        n = n_front + int(target)
        labelled = int(rng.integers(n_front))
        canvas = np.full((BEV_SIZE, BEV_SIZE, 3), 60, np.uint8)
        canvas[BEV_SIZE // 2, BEV_SIZE // 2] = (255, 255, 255)
        cands = []
        for j in range(n):
            is_target = target and j == n - 1
            dist = float(rng.uniform(0.5, 10.0))
            bearing = float(rng.uniform(-math.pi, math.pi))
            world = agent + dist * np.array([math.cos(bearing),
                                             math.sin(bearing)])
            rel = math.atan2(math.sin(bearing - yaw), math.cos(bearing - yaw))
            row = int(np.clip(BEV_SIZE // 2 - dist * math.sin(bearing)
                              / M_PER_PX, 0, BEV_SIZE - 1))
            col = int(np.clip(BEV_SIZE // 2 + dist * math.cos(bearing)
                              / M_PER_PX, 0, BEV_SIZE - 1))
            canvas[row, col] = (220, 40, 40) if is_target else (40, 90, 230)
            shows_goal = is_target or (not target and j == labelled)
            if shows_goal:
                colour, has = palette[goal], True
            else:
                other = (goal + int(rng.integers(1, len(CATEGORIES)))) \
                    % len(CATEGORIES)
                colour = palette[other]
                has = rng.random() >= no_image_fraction
            image = -1
            if has:
                if (ego_rows and not is_target and j != labelled
                        and rng.random() < 0.05):
                    # Shared rows happen in real corpora (one memory, several
                    # candidates); keep only distractor colours shared.
                    image = int(rng.integers(len(ego_rows)))
                    diff = ego_rows[image][0, 0].astype(int) - palette[goal]
                    if np.abs(diff).max() < 40:
                        image = -1
                if image < 0:
                    ego_rows.append(_ego_image(rng, colour))
                    image = len(ego_rows) - 1
            cands.append({
                "type": "target" if is_target else "frontier",
                "world": [round(float(world[0]), 4), round(float(world[1]), 4)],
                "pixel": [row, col],
                "feature": [round(dist / CROP_WIDTH_M, 6),
                            round(math.sin(rel), 6), round(math.cos(rel), 6)],
                "bearing": round(bearing, 6),
                # A deterministic detour (no rng draw: the other fields keep
                # their streams); a target's path length is sometimes unknown.
                "geodesic": None if is_target and k % 3 == 0 else
                round(dist * (1.0 + 0.5 * abs(math.sin(3.0 * bearing))), 4),
                # Deterministic too: a distance from the trajectory (unknown
                # on every fifth step), and a room type that the goal and the
                # memory frame give away: candidates showing the goal colour
                # are in room goal % 6, the others in the hallway (none for
                # some targets).
                "trajectory_distance": None if k % 5 == 0 else
                round(0.3 * dist + float(j % 3), 4),
                "room": None if is_target and k % 2 == 0 else
                ROOM_TYPES[goal % 6] if shows_goal else "hallway",
                "image": image,
                "image_file": f"ego/{image:06d}.jpg" if image >= 0 else None,
            })
        if target:
            labels = {"0": n - 1, "1": n - 1, "2": n - 1}
        else:
            heading = int(np.argmax([c["feature"][2] for c in cands]))
            labels = {"0": heading, "1": labelled, "2": labelled}
        bev[k] = canvas
        rec = {"sample": k, "episode_id": f"{shard_tag}-ep{k // steps_per_episode:05d}",
               "step": k % steps_per_episode, "goal": CATEGORIES[goal],
               "agent": [round(float(agent[0]), 4), round(float(agent[1]), 4)],
               "yaw": round(yaw, 6), "bev": k, "candidates": cands,
               "labels": labels, "target_step": target, "fallback": False}
        if k % 2 == 0:   # bev_png may be absent; exercise both
            rec["bev_png"] = f"bev/{k:06d}.png"
        lines.append(json.dumps(rec))
    ego = np.stack(ego_rows) if ego_rows else \
        np.zeros((0, EGO_SIZE, EGO_SIZE, 3), np.uint8)
    bev.tofile(os.path.join(shard_dir, "bev.u8"))
    ego.tofile(os.path.join(shard_dir, "ego.u8"))
    with open(os.path.join(shard_dir, "samples.jsonl"), "w") as fh:
        fh.write("\n".join(lines) + ("\n" if lines else ""))
    with open(os.path.join(shard_dir, "shard.json"), "w") as fh:
        json.dump({"format": CORPUS_FORMAT, "bev_size": BEV_SIZE,
                   "ego_size": EGO_SIZE, "samples": samples,
                   "images": int(ego.shape[0]), "categories": CATEGORIES,
                   "room_types": ROOM_TYPES}, fh)


def write_synthetic_corpus(out_dir: str, samples: int = 1000, shards: int = 2,
                           seed: int = 0, **kw) -> List[str]:
    """Writes `shards` shard dirs under out_dir; returns their paths."""
    rng = np.random.default_rng(seed)
    paths = []
    per = [samples // shards + (1 if i < samples % shards else 0)
           for i in range(shards)]
    for i, n in enumerate(per):
        p = os.path.join(out_dir, f"shard-{i:05d}-of-{shards:05d}")
        write_shard(p, n, rng, f"s{seed}-{i}", **kw)
        paths.append(p)
    return paths


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True)
    ap.add_argument("--samples", type=int, default=1000)
    ap.add_argument("--shards", type=int, default=2)
    ap.add_argument("--min-candidates", type=int, default=2)
    ap.add_argument("--max-candidates", type=int, default=MAX_CANDIDATES)
    ap.add_argument("--seed", type=int, default=0)
    a = ap.parse_args()
    write_synthetic_corpus(a.out, a.samples, a.shards, a.seed,
                           min_candidates=a.min_candidates,
                           max_candidates=a.max_candidates)


if __name__ == "__main__":
    main()
