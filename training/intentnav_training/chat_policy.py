"""The exported compact model behind the chat-completions request the SDK's
VLM selector sends (modules/vlm, docs/vlm.md): the request is read back into
the learned selector's inputs, the model scores the candidates, and the answer
names the best candidate's label with the restricted log-softmax over the
active labels as its logprobs.

What the request carries and where it is read:

* images, in prompt order, as data: URLs: the BEV render (PNG) first, then the
  memory frame (JPEG) of each candidate whose ``has_image`` is true;
* ``intentnav_candidates`` (the SDK's extension field, ignored by stock
  servers): per candidate its label, type, followed flag, world position,
  eq. 4 feature, path length and distance from the trajectory;
* ``intentnav_state``: goal, agent position and yaw.

Images are area-resized to the model's sizes the way the SDK does
(cv::INTER_AREA), unless they already have them (the selector's bev_size /
ego_size options can send them so)."""
from __future__ import annotations

import base64
import io
import json
import math
import os
from dataclasses import dataclass
from typing import List, Optional

import numpy as np
import torch

from .corpus import EUCLID_EPS_M, MAX_DETOUR, VISIT_SCALE_M


class RequestError(ValueError):
    """A request this server cannot answer (HTTP 400)."""


@dataclass
class Candidate:
    label: str
    target: bool
    followed: bool
    world: tuple
    feature: tuple
    geodesic: Optional[float]
    trajectory_distance: Optional[float]
    has_image: bool


def area_resize(rgb: np.ndarray, size: int) -> np.ndarray:
    """uint8 [H, W, 3] -> [size, size, 3], OpenCV's INTER_AREA for a
    reduction: each output pixel is the mean of the source area it covers,
    weighted by overlap, rounded half to even."""
    if rgb.shape[0] == size and rgb.shape[1] == size:
        return rgb

    def weights(n_in: int) -> np.ndarray:
        scale = n_in / size
        w = np.zeros((size, n_in), np.float64)
        for o in range(size):
            lo, hi = o * scale, (o + 1) * scale
            for i in range(int(math.floor(lo)), min(int(math.ceil(hi)), n_in)):
                w[o, i] = min(hi, i + 1) - max(lo, i)
            w[o] /= w[o].sum()
        return w

    wy, wx = weights(rgb.shape[0]), weights(rgb.shape[1])
    img = rgb.astype(np.float64)
    out = np.einsum("oh,hwc->owc", wy, img)  # rows, then columns: two small products
    out = np.einsum("owc,pw->opc", out, wx)
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def decode_data_url(url: str) -> np.ndarray:
    from PIL import Image  # Debian python3-pil
    if not isinstance(url, str) or not url.startswith("data:image/"):
        raise RequestError("image_url must be a data:image/... URL")
    head, _, payload = url.partition(",")
    if not head.endswith(";base64"):
        raise RequestError("image data URL must be base64")
    try:
        raw = base64.b64decode(payload, validate=True)
        with Image.open(io.BytesIO(raw)) as im:
            return np.asarray(im.convert("RGB"), dtype=np.uint8)
    except (ValueError, OSError) as e:
        raise RequestError(f"image does not decode: {type(e).__name__}") from None


def _number(v, what: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise RequestError(f"{what} must be a number")
    return float(v)


def _optional(v, what: str) -> Optional[float]:
    return None if v is None else _number(v, what)


def parse_candidates(body: dict) -> List[Candidate]:
    raw = body.get("intentnav_candidates")
    if not isinstance(raw, list) or not raw:
        raise RequestError("this server needs the SDK's intentnav_candidates field")
    out = []
    for i, c in enumerate(raw):
        if not isinstance(c, dict):
            raise RequestError(f"intentnav_candidates[{i}] is not an object")
        feat = c.get("feature")
        world = c.get("world")
        if not (isinstance(feat, list) and len(feat) == 3 and isinstance(world, list)
                and len(world) == 2):
            raise RequestError(f"intentnav_candidates[{i}] lacks feature[3] or world[2]")
        label = c.get("label")
        if not isinstance(label, str) or not label:
            raise RequestError(f"intentnav_candidates[{i}] has no label")
        out.append(Candidate(
            label=label, target=c.get("type") == "target", followed=bool(c.get("followed")),
            world=tuple(_number(v, "world") for v in world),
            feature=tuple(_number(v, "feature") for v in feat),
            geodesic=_optional(c.get("geodesic"), "geodesic"),
            trajectory_distance=_optional(c.get("trajectory_distance"),
                                          "trajectory_distance"),
            has_image=bool(c.get("has_image"))))
    return out


def request_images(body: dict) -> List[str]:
    """The image_url parts of the user message, in order."""
    messages = body.get("messages")
    if not isinstance(messages, list) or not messages:
        raise RequestError("messages must be a non-empty list")
    content = messages[-1].get("content") if isinstance(messages[-1], dict) else None
    if not isinstance(content, list):
        raise RequestError("the user message's content must be a list of parts")
    urls = []
    for part in content:
        if isinstance(part, dict) and part.get("type") == "image_url":
            iu = part.get("image_url")
            urls.append(iu.get("url") if isinstance(iu, dict) else None)
    return urls


def path_feature(c: Candidate, agent: tuple) -> float:
    """policy::PathFeature: d_norm scaled by geodesic / straight-line distance."""
    euclid = math.hypot(c.world[0] - agent[0], c.world[1] - agent[1])
    if c.geodesic is None or not math.isfinite(c.geodesic) or not euclid > EUCLID_EPS_M:
        return c.feature[0]
    return c.feature[0] * min(max(c.geodesic / euclid, 0.0), MAX_DETOUR)


def visit_feature(c: Candidate) -> float:
    """policy::VisitFeature: trajectory distance / 5 m, clipped to [0, 1]."""
    td = c.trajectory_distance
    if td is None or not math.isfinite(td):
        return 1.0
    return min(max(td / VISIT_SCALE_M, 0.0), 1.0)


class ChatPolicy:
    """The model directory (export.py's layout) answering chat requests."""

    def __init__(self, model_dir: str) -> None:
        with open(os.path.join(model_dir, "model.json")) as fh:
            self.meta = json.load(fh)
        self.ego = torch.jit.load(os.path.join(model_dir, "ego_encoder.pt"), map_location="cpu")
        self.head = torch.jit.load(os.path.join(model_dir, "selector_head.pt"),
                                   map_location="cpu")
        self.ego.eval()
        self.head.eval()
        self.categories = list(self.meta["categories"])
        self.bev_size = int(self.meta["bev_size"])
        self.ego_size = int(self.meta["ego_size"])
        self.embed_dim = int(self.meta["embed_dim"])
        self.geometry_features = int(self.meta.get("geometry_features", 3))
        self.candidate_types = int(self.meta.get("candidate_types", 2))
        self.name = os.path.basename(os.path.normpath(model_dir))

    def logits(self, body: dict) -> tuple:
        """(labels, float64 logits) for one request."""
        cands = parse_candidates(body)
        state = body.get("intentnav_state")
        if not isinstance(state, dict):
            raise RequestError("this server needs the SDK's intentnav_state field")
        goal = state.get("goal")
        if goal not in self.categories:
            raise RequestError("the goal is not a category of the model")
        agent = state.get("agent")
        if not (isinstance(agent, list) and len(agent) == 2):
            raise RequestError("intentnav_state.agent must be [x, y]")
        agent = tuple(_number(v, "agent") for v in agent)
        yaw = _number(state.get("yaw"), "yaw")
        urls = request_images(body)
        wanted = 1 + sum(c.has_image for c in cands)
        if len(urls) != wanted:
            raise RequestError(f"expected {wanted} images (the BEV, then one per candidate "
                               f"with has_image), got {len(urls)}")
        bev = area_resize(decode_data_url(urls[0]), self.bev_size)
        n, e = len(cands), self.embed_dim
        ego = torch.zeros(1, n, e)
        has_image = torch.zeros(1, n)
        rows = [i for i, c in enumerate(cands) if c.has_image]
        with torch.inference_mode():
            if rows:
                frames = np.stack([area_resize(decode_data_url(u), self.ego_size)
                                   for u in urls[1:]])
                emb = self.ego(torch.from_numpy(frames))
                for r, i in enumerate(rows):
                    ego[0, i] = emb[r]
                    has_image[0, i] = 1.0
            g = self.geometry_features
            geometry = torch.zeros(1, n, g)
            ctype = torch.zeros(1, n, dtype=torch.int64)
            for i, c in enumerate(cands):
                row = list(c.feature)
                if g > 3:
                    row.append(path_feature(c, agent))
                if g > 4:
                    row.append(visit_feature(c))
                geometry[0, i] = torch.tensor(row[:g], dtype=torch.float32)
                ctype[0, i] = 1 if c.target else (
                    2 if c.followed and self.candidate_types > 2 else 0)
            st = torch.tensor([[math.sin(yaw), math.cos(yaw)]], dtype=torch.float32)
            out = self.head(torch.from_numpy(np.array(bev, dtype=np.uint8))[None],
                            torch.tensor([self.categories.index(goal)], dtype=torch.int64),
                            st, ego, has_image, geometry, ctype)
        return [c.label for c in cands], out[0].to(torch.float64).numpy()

    def answer(self, body: dict, serial: int, created: int) -> dict:
        labels, logits = self.logits(body)
        logp = logits - logits.max()
        logp = logp - math.log(float(np.exp(logp).sum()))
        best = int(np.argmax(logp))  # ties: the lowest index, as the SDK's argmax
        choice = {"index": 0,
                  "message": {"role": "assistant", "content": labels[best]},
                  "finish_reason": "stop"}
        if body.get("logprobs"):
            top = body.get("top_logprobs", 0)
            top = top if isinstance(top, int) and not isinstance(top, bool) else 0
            order = sorted(range(len(labels)), key=lambda k: (-logp[k], k))[:max(top, 0)]

            def entry(k: int) -> dict:
                return {"token": labels[k], "logprob": float(logp[k]),
                        "bytes": list(labels[k].encode())}
            choice["logprobs"] = {"content": [
                {**entry(best), "top_logprobs": [entry(k) for k in order]}]}
        return {"id": f"chatcmpl-intentnav-{serial}", "object": "chat.completion",
                "created": created, "model": str(body.get("model", self.name)),
                "choices": [choice],
                "usage": {"prompt_tokens": 0, "completion_tokens": 1, "total_tokens": 1}}
