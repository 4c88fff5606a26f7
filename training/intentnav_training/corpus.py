"""Reader for the IntentNav training corpus written by the C++ labeling tool.

A corpus directory holds shard directories (any directory with a shard.json);
each shard has shard.json, samples.jsonl, bev.u8 and ego.u8 (see README.md).
Everything is loaded into memory as flat numpy arrays: the candidate lists are
stored CSR-style (offsets + concatenated per-candidate arrays) so a 20k-sample
corpus costs a few hundred MB, dominated by the raw BEV renders.
"""
from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional, Sequence

import numpy as np
import torch
from torch.utils.data import Dataset

from . import (BEV_SIZE, CATEGORIES, CORPUS_FORMAT, EGO_SIZE, MAX_CANDIDATES,
               ROOM_TYPES)

BEV_BYTES = BEV_SIZE * BEV_SIZE * 3
EGO_BYTES = EGO_SIZE * EGO_SIZE * 3
CTYPE = {"frontier": 0, "target": 1}
# Candidate type of a frontier that continues the previous decision's intent (the model's
# third type embedding); the SDK marks the same frontier (policy::SelectorCandidate::followed).
FOLLOWED_CTYPE = 2
FOLLOWED_RADIUS = 1.5  # m, policy::kFollowedRadius
# PathFeature (sdk/include/intentnav/policy/learned_inputs.h): below this
# straight-line distance the detour ratio is taken as 1; above MAX_DETOUR it is
# clipped.
EUCLID_EPS_M = 1e-3
MAX_DETOUR = 10.0
# VisitFeature (learned_inputs.h): trajectory distance over this, clipped to 1.
VISIT_SCALE_M = 5.0
_CAT_INDEX = {c: i for i, c in enumerate(CATEGORIES)}
_ROOM_INDEX = {r: i for i, r in enumerate(ROOM_TYPES)}


def find_shards(paths: Sequence[str]) -> List[str]:
    """Expands corpus arguments into a sorted list of shard directories.

    A path may itself be a shard (has shard.json) or a directory of shards.
    """
    shards: List[str] = []
    for p in paths:
        if not os.path.isdir(p):
            raise ValueError(f"corpus path {p!r} is not a directory")
        if os.path.isfile(os.path.join(p, "shard.json")):
            shards.append(p)
            continue
        found = sorted(
            os.path.join(p, d) for d in os.listdir(p)
            if os.path.isfile(os.path.join(p, d, "shard.json")))
        if not found:
            raise ValueError(f"corpus path {p!r} contains no shard directory "
                             "(no */shard.json)")
        shards.extend(found)
    return shards


def _read_raw(path: str, row_bytes: int, rows: int, what: str,
              into: np.ndarray) -> None:
    """Reads a raw uint8 file straight into `into` (a slice of the corpus
    array), so the corpus is held in memory once, not once per shard plus a
    concatenated copy."""
    if not os.path.isfile(path):
        raise ValueError(f"{path}: missing {what} file")
    size = os.path.getsize(path)
    if size != rows * row_bytes:
        raise ValueError(f"{path}: size {size} bytes, expected {rows} x "
                         f"{row_bytes} = {rows * row_bytes} bytes")
    with open(path, "rb") as fh:
        got = fh.readinto(memoryview(into.reshape(-1)))
    if got != size:
        raise ValueError(f"{path}: short read ({got} of {size} bytes)")


def _read_meta(sd: str) -> dict:
    meta_path = os.path.join(sd, "shard.json")
    try:
        with open(meta_path) as fh:
            meta = json.load(fh)
    except json.JSONDecodeError as e:
        raise ValueError(f"{meta_path}: invalid JSON ({e})") from None
    _check(isinstance(meta, dict) and meta.get("format") == CORPUS_FORMAT,
           meta_path, f"field 'format' must be {CORPUS_FORMAT!r}")
    _check(meta.get("bev_size") == BEV_SIZE, meta_path,
           f"field 'bev_size' must be {BEV_SIZE}")
    _check(meta.get("ego_size") == EGO_SIZE, meta_path,
           f"field 'ego_size' must be {EGO_SIZE}")
    for key in ("samples", "images"):
        v = meta.get(key)
        _check(isinstance(v, int) and v >= 0, meta_path,
               f"field {key!r} must be a non-negative integer")
    return meta


@dataclass
class Corpus:
    """All shards in memory. Candidate arrays are indexed through `offsets`."""
    bev: np.ndarray            # [S, 64, 64, 3] uint8
    ego: np.ndarray            # [M, 32, 32, 3] uint8
    goal: np.ndarray           # [S] int64 index into CATEGORIES
    yaw: np.ndarray            # [S] float32
    labels: np.ndarray         # [S, 3] int64, per strategy 0/1/2
    target_step: np.ndarray    # [S] bool
    fallback: np.ndarray       # [S] bool
    offsets: np.ndarray        # [S + 1] int64 candidate ranges
    feature: np.ndarray        # [T, 3] float32 (d_norm, sin_rel, cos_rel)
    bearing: np.ndarray        # [T] float32 world bearing from the agent
    image: np.ndarray          # [T] int64 global row into ego, -1 = none
    ctype: np.ndarray          # [T] int64 0 frontier / 1 target
    world: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.float32))  # [T, 2] m
    # [T] m, path length from the agent on its own map; NaN where unknown
    # (corpora written before the field, or a target the map cannot reach).
    geodesic: np.ndarray = field(default_factory=lambda: np.zeros(0, np.float32))
    agent: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), np.float32))  # [S, 2] m
    # [S] the frontier nearest the demonstrator's recorded waypoint ("intent_label"); -1 where
    # none (human demonstrations, target steps, older corpora). Label strategy 3 uses it.
    intent_label: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    step: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))  # [S] replay step
    # [T] m from the agent's own trajectory; NaN where unknown (older corpora).
    trajectory_distance: np.ndarray = field(
        default_factory=lambda: np.zeros(0, np.float32))
    # [T] index into ROOM_TYPES of the room at the candidate (simulator truth),
    # -1 outside every room or unknown (older corpora, human demonstrations).
    room: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    episode: List[str] = field(default_factory=list)
    shards: List[str] = field(default_factory=list)

    def __len__(self) -> int:
        return int(self.goal.shape[0])

    def num_candidates(self, i: int) -> int:
        return int(self.offsets[i + 1] - self.offsets[i])


def _check(cond: bool, where: str, msg: str) -> None:
    if not cond:
        raise ValueError(f"{where}: {msg}")


def _parse_sample(obj: dict, where: str, n_img: int, n_bev: int) -> dict:
    for key in ("episode_id", "goal", "yaw", "bev", "candidates", "labels",
                "target_step"):
        _check(key in obj, where, f"missing field {key!r}")
    goal = obj["goal"]
    _check(goal in _CAT_INDEX, where,
           f"field 'goal' = {goal!r} is not in the category vocabulary")
    bev = obj["bev"]
    _check(isinstance(bev, int) and 0 <= bev < n_bev, where,
           f"field 'bev' = {bev!r} out of range [0, {n_bev})")
    cands = obj["candidates"]
    _check(isinstance(cands, list) and 1 <= len(cands) <= MAX_CANDIDATES,
           where, f"field 'candidates' must hold 1..{MAX_CANDIDATES} entries")
    n = len(cands)
    feat = np.zeros((n, 3), np.float32)
    bearing = np.zeros(n, np.float32)
    image = np.full(n, -1, np.int64)
    ctype = np.zeros(n, np.int64)
    world = np.zeros((n, 2), np.float32)
    geodesic = np.full(n, np.nan, np.float32)
    traj = np.full(n, np.nan, np.float32)
    room = np.full(n, -1, np.int64)
    for j, c in enumerate(cands):
        cw = f"{where} candidate {j}"
        t = c.get("type")
        _check(t in CTYPE, cw, f"field 'type' = {t!r} (frontier|target)")
        ctype[j] = CTYPE[t]
        f = c.get("feature")
        _check(isinstance(f, list) and len(f) == 3, cw,
               "field 'feature' must be [d_norm, sin_rel, cos_rel]")
        feat[j] = f
        b = c.get("bearing")
        _check(isinstance(b, (int, float)) and math.isfinite(b), cw,
               "field 'bearing' must be a finite number")
        bearing[j] = b
        r = c.get("image", -1)
        _check(isinstance(r, int) and -1 <= r < n_img, cw,
               f"field 'image' = {r!r} out of range [-1, {n_img})")
        image[j] = r
        w = c.get("world", [0.0, 0.0])
        _check(isinstance(w, list) and len(w) == 2 and
               all(isinstance(x, (int, float)) and math.isfinite(x) for x in w),
               cw, "field 'world' must be [x, y] in metres")
        world[j] = w
        gd = c.get("geodesic")
        _check(gd is None or (isinstance(gd, (int, float)) and math.isfinite(gd)
                              and gd >= 0), cw,
               "field 'geodesic' must be a non-negative number of metres or null")
        if gd is not None:
            geodesic[j] = gd
        td = c.get("trajectory_distance")
        _check(td is None or (isinstance(td, (int, float)) and
                              math.isfinite(td) and td >= 0), cw,
               "field 'trajectory_distance' must be a non-negative number of "
               "metres or null")
        if td is not None:
            traj[j] = td
        rm = c.get("room")
        _check(rm is None or rm in _ROOM_INDEX, cw,
               f"field 'room' = {rm!r} is not a room type ({'|'.join(ROOM_TYPES)}) "
               f"or null")
        if rm is not None:
            room[j] = _ROOM_INDEX[rm]
    # The C++ tool guarantees frontiers first and at most one target, last.
    n_target = int(ctype.sum())
    _check(n_target <= 1 and (n_target == 0 or ctype[-1] == 1), where,
           "at most one target candidate, and only as the last one")
    labels = obj["labels"]
    _check(isinstance(labels, dict), where, "field 'labels' must be an object")
    lab = np.zeros(3, np.int64)
    for s in range(3):
        v = labels.get(str(s))
        _check(isinstance(v, int) and 0 <= v < n, where,
               f"field 'labels.{s}' = {v!r} is not a candidate index in "
               f"[0, {n})")
        lab[s] = v
    ts = bool(obj["target_step"])
    if ts:
        _check(n_target == 1 and all(int(x) == n - 1 for x in lab), where,
               "target_step sample must label the target candidate")
    step = obj.get("step", 0)
    _check(isinstance(step, int) and step >= 0, where,
           "field 'step' must be a non-negative integer")
    il = obj.get("intent_label")
    _check(il is None or (isinstance(il, int) and not isinstance(il, bool)
                          and 0 <= il < n and ctype[il] == 0), where,
           f"field 'intent_label' = {il!r} must be a frontier index in [0, {n}) "
           f"or null")
    agent = obj.get("agent", [0.0, 0.0])
    _check(isinstance(agent, list) and len(agent) == 2 and
           all(isinstance(x, (int, float)) and math.isfinite(x) for x in agent),
           where, "field 'agent' must be [x, y] in metres")
    return dict(episode=str(obj["episode_id"]), goal=_CAT_INDEX[goal], step=step,
                world=world, geodesic=geodesic, trajectory_distance=traj,
                room=room, agent=np.array(agent, np.float32),
                intent_label=-1 if il is None else il,
                yaw=float(obj["yaw"]), bev=bev, labels=lab, target_step=ts,
                fallback=bool(obj.get("fallback", False)), feature=feat,
                bearing=bearing, image=image, ctype=ctype)


def load_corpus(paths: Sequence[str] | str) -> Corpus:
    """Loads and validates every shard under `paths`; raises ValueError on
    malformed input, naming the file and field."""
    if isinstance(paths, str):
        paths = [paths]
    shards = find_shards(paths)
    metas = [_read_meta(sd) for sd in shards]
    total_s = sum(m["samples"] for m in metas)
    total_i = sum(m["images"] for m in metas)
    all_bev = np.empty((total_s, BEV_SIZE, BEV_SIZE, 3), np.uint8)
    all_ego = np.empty((total_i, EGO_SIZE, EGO_SIZE, 3), np.uint8)
    parsed, episodes = [], []
    bev_base = ego_base = 0
    for sd, meta in zip(shards, metas):
        n_s, n_img = meta["samples"], meta["images"]
        _read_raw(os.path.join(sd, "bev.u8"), BEV_BYTES, n_s, "bev.u8",
                  all_bev[bev_base:bev_base + n_s])
        _read_raw(os.path.join(sd, "ego.u8"), EGO_BYTES, n_img, "ego.u8",
                  all_ego[ego_base:ego_base + n_img])
        jl = os.path.join(sd, "samples.jsonl")
        if not os.path.isfile(jl):
            raise ValueError(f"{jl}: missing samples.jsonl file")
        count = 0
        with open(jl) as fh:
            for ln, line in enumerate(fh, 1):
                if not line.strip():
                    continue
                where = f"{jl}:{ln}"
                try:
                    obj = json.loads(line)
                except json.JSONDecodeError as e:
                    raise ValueError(f"{where}: invalid JSON ({e})") from None
                p = _parse_sample(obj, where, n_img, n_s)
                p["bev"] += bev_base
                p["image"] = np.where(p["image"] >= 0, p["image"] + ego_base,
                                      -1)
                parsed.append(p)
                episodes.append(p["episode"])
                count += 1
        _check(count == n_s, jl,
               f"{count} sample lines but shard.json says samples = {n_s}")
        bev_base += n_s
        ego_base += n_img
    counts = np.array([len(p["ctype"]) for p in parsed], np.int64)
    offsets = np.zeros(len(parsed) + 1, np.int64)
    np.cumsum(counts, out=offsets[1:])

    def cat(key: str, shape: tuple, dtype) -> np.ndarray:
        if not parsed:
            return np.zeros(shape, dtype)
        return np.concatenate([p[key] for p in parsed]).astype(dtype)

    return Corpus(
        bev=all_bev, ego=all_ego,
        goal=np.array([p["goal"] for p in parsed], np.int64),
        yaw=np.array([p["yaw"] for p in parsed], np.float32),
        labels=np.stack([p["labels"] for p in parsed]) if parsed else
        np.zeros((0, 3), np.int64),
        target_step=np.array([p["target_step"] for p in parsed], bool),
        fallback=np.array([p["fallback"] for p in parsed], bool),
        offsets=offsets,
        feature=cat("feature", (0, 3), np.float32),
        bearing=cat("bearing", (0,), np.float32),
        image=cat("image", (0,), np.int64),
        ctype=cat("ctype", (0,), np.int64),
        world=cat("world", (0, 2), np.float32),
        geodesic=cat("geodesic", (0,), np.float32),
        trajectory_distance=cat("trajectory_distance", (0,), np.float32),
        room=cat("room", (0,), np.int64),
        agent=np.stack([p["agent"] for p in parsed]) if parsed else
        np.zeros((0, 2), np.float32),
        intent_label=np.array([p["intent_label"] for p in parsed], np.int64),
        step=np.array([p["step"] for p in parsed], np.int64),
        episode=episodes, shards=shards)


def strategy_labels(corpus: Corpus, label_strategy: int) -> np.ndarray:
    """int64 [S]: each sample's label under strategy 0, 1 or 2, or 3 = the
    demonstrator's recorded intent where the corpus has it (synthetic
    demonstrations only), strategy 2 elsewhere. Strategy 3 is an upper bound
    for the labeling, not something a human demonstration can give."""
    if label_strategy in (0, 1, 2):
        return corpus.labels[:, label_strategy]
    if label_strategy != 3:
        raise ValueError(f"label_strategy must be 0, 1, 2 or 3, got "
                         f"{label_strategy!r}")
    il = corpus.intent_label
    if il.shape[0] != len(corpus):
        il = np.full(len(corpus), -1, np.int64)
    return np.where(il >= 0, il, corpus.labels[:, 2])


def path_feature(corpus: Corpus) -> np.ndarray:
    """float32 [T]: the fourth geometry feature, the path length to each
    candidate in the units of d_norm (feature[0] scaled by geodesic over
    straight-line distance, the ratio clipped to [0, 10]); d_norm itself where
    the path length is unknown. Same formula as the SDK's PathFeature, so a
    frontier behind a wall looks as far as the planner would drive."""
    seg = np.repeat(np.arange(len(corpus)), np.diff(corpus.offsets))
    d_norm = corpus.feature[:, 0].astype(np.float64)
    if corpus.geodesic.shape[0] != d_norm.shape[0] or not len(seg):
        return d_norm.astype(np.float32)
    euclid = np.linalg.norm(corpus.world.astype(np.float64) -
                            corpus.agent[seg].astype(np.float64), axis=1)
    gd = corpus.geodesic.astype(np.float64)
    ok = np.isfinite(gd) & (euclid > EUCLID_EPS_M)
    ratio = np.ones_like(d_norm)
    ratio[ok] = np.clip(gd[ok] / euclid[ok], 0.0, MAX_DETOUR)
    return (d_norm * ratio).astype(np.float32)


def visit_feature(corpus: Corpus) -> np.ndarray:
    """float32 [T]: the fifth geometry feature, each candidate's distance from
    the agent's own trajectory over VISIT_SCALE_M, clipped to [0, 1]; 1 where
    unknown. Same formula as the SDK's VisitFeature: near 0 for a frontier in
    a room already walked through, 1 for one only seen into."""
    td = corpus.trajectory_distance.astype(np.float64)
    if td.shape[0] != corpus.ctype.shape[0]:
        return np.ones(corpus.ctype.shape[0], np.float32)
    out = np.ones_like(td)
    ok = np.isfinite(td)
    out[ok] = np.clip(td[ok] / VISIT_SCALE_M, 0.0, 1.0)
    return out.astype(np.float32)


def followed_flags(corpus: Corpus, label_strategy: int,
                   radius: float = FOLLOWED_RADIUS) -> np.ndarray:
    """bool [T]: the frontier of each sample that continues the previous
    sample's labelled intent (same episode, earlier step, a frontier label):
    the frontier nearest that label's position, within `radius`. This is what
    the SDK marks at run time from the waypoint it is following, so the policy
    can learn the demonstrator's commitment to a direction."""
    flags = np.zeros(corpus.ctype.shape[0], bool)
    labels = strategy_labels(corpus, label_strategy)
    for i in range(1, len(corpus)):
        if corpus.episode[i] != corpus.episode[i - 1] or \
                corpus.step[i] <= corpus.step[i - 1]:
            continue
        pa = int(corpus.offsets[i - 1])
        prev = pa + int(labels[i - 1])
        if corpus.ctype[prev] != CTYPE["frontier"]:
            continue
        a, b = int(corpus.offsets[i]), int(corpus.offsets[i + 1])
        d = np.linalg.norm(corpus.world[a:b] - corpus.world[prev], axis=1)
        d[corpus.ctype[a:b] != CTYPE["frontier"]] = np.inf
        j = int(np.argmin(d))
        if d[j] < radius:
            flags[a + j] = True
    return flags


def split_by_episode(corpus: Corpus, val_fraction: float, seed: int
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Deterministic train/val split of sample indices by episode_id, so steps
    of one episode never leak across the split."""
    eps = sorted(set(corpus.episode))
    n_val = int(round(val_fraction * len(eps)))
    if val_fraction > 0 and len(eps) >= 2:
        n_val = min(max(n_val, 1), len(eps) - 1)
    order = np.random.default_rng(seed).permutation(len(eps))
    val_eps = {eps[i] for i in order[:n_val]}
    is_val = np.array([e in val_eps for e in corpus.episode], bool)
    idx = np.arange(len(corpus))
    return idx[~is_val], idx[is_val]


class CandidateDataset(Dataset):
    """One item per labelled step.

    permute: draw a fresh random candidate order on every access (label
    remapped), paper appendix G, so the policy cannot learn the tool's
    frontiers-first / target-last ordering. The permutation is a function of
    (seed, epoch, index) so distributed ranks and reruns are reproducible.
    no_visual_memory: every has_image is 0 and no ego pixels are returned.
    augment: a random symmetry of the square grid (4 rotations x mirror) applied
    to the world: the world-aligned BEV is rotated / mirrored, the yaw with it,
    and a mirror also mirrors the ego views and negates the relative bearing in
    the geometry feature. Distances, candidate types and the label are
    unchanged, and so is the angular soft target (it depends only on bearing
    differences, which a mirror negates and cos(.) ignores). Houses have no
    preferred orientation, so this multiplies the data by 8 at no cost.
    """

    def __init__(self, corpus: Corpus, indices: Optional[Iterable[int]] = None,
                 label_strategy: int = 2, permute: bool = False,
                 no_visual_memory: bool = False, seed: int = 0,
                 augment: bool = False, followed: bool = False,
                 path: bool = False, visit: bool = False) -> None:
        self.label = strategy_labels(corpus, label_strategy)  # checks it
        self.c = corpus
        self.indices = np.arange(len(corpus)) if indices is None else \
            np.asarray(list(indices), np.int64)
        self.strategy = label_strategy
        self.permute = permute
        self.no_visual_memory = no_visual_memory
        self.seed = seed
        self.augment = augment
        # The followed frontier becomes candidate type 2 (models with 3 types).
        self.followed = followed_flags(corpus, label_strategy) if followed \
            else None
        # A fourth geometry column, path_feature (models with 4 features).
        self.path = path_feature(corpus) if path else None
        # A fifth, visit_feature (models with 5 features; needs the fourth).
        if visit and not path:
            raise ValueError("the visit feature is the fifth geometry column: "
                             "it needs the path feature (path=True)")
        self.visit = visit_feature(corpus) if visit else None
        rooms = corpus.room if corpus.room.shape[0] == corpus.ctype.shape[0] \
            else np.full(corpus.ctype.shape[0], -1, np.int64)
        self.room = rooms
        self.epoch = 0

    def set_epoch(self, epoch: int) -> None:
        self.epoch = epoch

    def __len__(self) -> int:
        return int(self.indices.shape[0])

    def __getitem__(self, k: int) -> Dict[str, np.ndarray]:
        c = self.c
        i = int(self.indices[k])
        a, b = int(c.offsets[i]), int(c.offsets[i + 1])
        n = b - a
        order = np.arange(n)
        rng = np.random.default_rng([self.seed, self.epoch, i])
        if self.permute:
            order = rng.permutation(n)
        label = int(np.nonzero(order == self.label[i])[0][0])
        rows = c.image[a:b][order]
        if self.no_visual_memory:
            rows = np.full(n, -1, np.int64)
        has = rows >= 0
        ego = np.zeros((n, EGO_SIZE, EGO_SIZE, 3), np.uint8)
        if has.any():
            ego[has] = c.ego[rows[has]]
        yaw = float(c.yaw[i])
        bev = c.bev[i]
        geometry = c.feature[a:b]
        if self.path is not None:
            geometry = np.concatenate([geometry, self.path[a:b, None]], axis=1)
        if self.visit is not None:
            geometry = np.concatenate([geometry, self.visit[a:b, None]], axis=1)
        geometry = geometry[order]
        room = self.room[a:b][order]
        bearing = c.bearing[a:b][order]
        ctype = c.ctype[a:b]
        if self.followed is not None:
            ctype = np.where(self.followed[a:b], FOLLOWED_CTYPE, ctype)
        ctype = ctype[order]
        if self.augment:
            k, mirror = int(rng.integers(4)), bool(rng.integers(2))
            if mirror:
                # x -> -x: the image flips left-right (columns grow with x).
                bev = bev[:, ::-1]
                ego = ego[:, :, ::-1]
                yaw = math.pi - yaw
                bearing = math.pi - bearing
                # Distances (columns 0, 3 and 4) are unchanged, the sine flips.
                geometry = geometry.copy()
                geometry[:, 1] = -geometry[:, 1]
            if k:
                # North-up map: a counter-clockwise image rotation is a
                # counter-clockwise world rotation.
                bev = np.rot90(bev, k, axes=(0, 1))
                yaw += k * math.pi / 2
                bearing = bearing + k * math.pi / 2
            bev = np.ascontiguousarray(bev)
            ego = np.ascontiguousarray(ego)
            bearing = bearing.astype(np.float32)
        return dict(
            bev=bev, goal=np.int64(c.goal[i]),
            state=np.array([math.sin(yaw), math.cos(yaw)], np.float32),
            ego=ego, has_image=has.astype(np.float32),
            geometry=geometry, ctype=ctype,
            bearing=bearing, room=room, label=np.int64(label),
            target_step=np.bool_(c.target_step[i]),
            decision=np.bool_(self.is_decision(i)))

    def is_decision(self, i: int) -> bool:
        """A frontier-label step whose label is not the followed frontier: a
        fresh decision or a change of mind, not "keep going". Without the
        followed marks every frontier-label step counts."""
        if self.c.target_step[i]:
            return False
        if self.followed is None:
            return True
        return not bool(self.followed[int(self.c.offsets[i]) +
                                      int(self.label[i])])


def collate(items: List[Dict[str, np.ndarray]]) -> Dict[str, torch.Tensor]:
    """Pads candidates to the batch maximum; mask is True on real candidates."""
    B = len(items)
    N = max(len(it["ctype"]) for it in items)
    ego = np.zeros((B, N, EGO_SIZE, EGO_SIZE, 3), np.uint8)
    has = np.zeros((B, N), np.float32)
    geo = np.zeros((B, N, items[0]["geometry"].shape[1]), np.float32)
    ctype = np.zeros((B, N), np.int64)
    bearing = np.zeros((B, N), np.float32)
    room = np.full((B, N), -1, np.int64)
    mask = np.zeros((B, N), bool)
    for k, it in enumerate(items):
        n = len(it["ctype"])
        ego[k, :n] = it["ego"]
        has[k, :n] = it["has_image"]
        geo[k, :n] = it["geometry"]
        ctype[k, :n] = it["ctype"]
        bearing[k, :n] = it["bearing"]
        room[k, :n] = it["room"]
        mask[k, :n] = True
    return dict(
        bev=torch.from_numpy(np.stack([it["bev"] for it in items])),
        goal=torch.tensor([int(it["goal"]) for it in items], dtype=torch.int64),
        state=torch.from_numpy(np.stack([it["state"] for it in items])),
        ego=torch.from_numpy(ego), has_image=torch.from_numpy(has),
        geometry=torch.from_numpy(geo), ctype=torch.from_numpy(ctype),
        bearing=torch.from_numpy(bearing), room=torch.from_numpy(room),
        mask=torch.from_numpy(mask),
        label=torch.tensor([int(it["label"]) for it in items],
                           dtype=torch.int64),
        target_step=torch.tensor([bool(it["target_step"]) for it in items]),
        decision=torch.tensor([bool(it["decision"]) for it in items]))
