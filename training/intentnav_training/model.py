"""Compact candidate policy with the structure of the paper's VLM policy
(Sec. 3.3, App. "Model Architecture Details"), scaled down to < 500k params:

* dual visual routing: a BEV CNN and a separate ego-memory CNN, because top-down
  renders and egocentric photos have very different statistics;
* agent-centric geometry f_i injected per candidate through an MLP
  (PairwiseSpatialEncoder-like, 3 -> 64 -> d, GELU);
* candidate type embedding (frontier / target / the followed frontier, which
  carries the previous decision's intent) and a learned "no image"
  embedding for candidates without an ego memory;
* goal and state tokens, then a TransformerEncoder over
  [goal, state, candidate_1..n] without positional encoding over candidates,
  so the policy is permutation equivariant;
* one logit per candidate (the reserved candidate-ID token analogue);
* optionally, for training only, a room-type classifier on each candidate's
  final token (the simulator knows every room's type), so the policy is taught
  to see what kind of room lies beyond a frontier.

The ego encoder and the head are separate modules so the C++ SDK can encode
each ego memory once when it is created and cache the embedding.
All image inputs are raw uint8 HWC; conversion happens inside the modules.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass

import torch
from torch import Tensor, nn

from . import CATEGORIES


@dataclass
class ModelConfig:
    embed_dim: int = 64        # E: ego embedding size, cached by the SDK
    d_model: int = 128
    layers: int = 2
    heads: int = 4
    ff_dim: int = 256
    dropout: float = 0.0
    num_categories: int = len(CATEGORIES)
    use_visual_memory: bool = True
    # 2: frontier / target; 3: also "the followed frontier" (the previous
    # decision's intent, corpus.followed_flags / SelectorCandidate::followed).
    candidate_types: int = 3
    # 3: (d_norm, sin, cos) of eq. 4; 4: also the path length on the agent's
    # map in d_norm units (corpus.path_feature / policy::PathFeature,
    # train --path-distance); 5: also the distance from the agent's own
    # trajectory (corpus.visit_feature / policy::VisitFeature, --visit-distance).
    geometry_features: int = 3
    # > 0: an auxiliary head that reads each candidate's room type (of
    # ROOM_TYPES) off its final token, trained with train --room-aux. Training
    # only: the exported selector head has no such output.
    room_types: int = 0

    def to_dict(self) -> dict:
        return asdict(self)


def _uint8_to_nchw(x: Tensor) -> Tensor:
    # Centre at 0 so GroupNorm-free first convs start well conditioned.
    return x.permute(0, 3, 1, 2).to(torch.float32) / 255.0 - 0.5


def _conv(cin: int, cout: int) -> nn.Sequential:
    # GroupNorm, not BatchNorm: no running statistics, so train/eval/batch-1
    # inference in C++ behave the same and DDP needs no buffer sync.
    return nn.Sequential(nn.Conv2d(cin, cout, 3, stride=2, padding=1),
                         nn.GroupNorm(4, cout), nn.GELU())


class EgoEncoder(nn.Module):
    """uint8 [N, 32, 32, 3] -> float32 [N, E]."""

    def __init__(self, embed_dim: int = 64) -> None:
        super().__init__()
        self.net = nn.Sequential(_conv(3, 16), _conv(16, 32), _conv(32, 64))
        self.proj = nn.Linear(64, embed_dim)

    def forward(self, images: Tensor) -> Tensor:
        h = self.net(_uint8_to_nchw(images))
        return self.proj(h.mean(dim=(2, 3)))


class BevEncoder(nn.Module):
    """uint8 [B, 64, 64, 3] -> float32 [B, d]."""

    def __init__(self, d_model: int) -> None:
        super().__init__()
        self.net = nn.Sequential(_conv(3, 16), _conv(16, 32), _conv(32, 64),
                                 _conv(64, 96))
        # Keep the coarse 4x4 layout (flattened) instead of global pooling:
        # where things are on the map matters, not just what is on it. The
        # 1x1 squeeze keeps the flatten->d projection inside the param budget.
        self.squeeze = nn.Conv2d(96, 24, 1)
        self.proj = nn.Linear(24 * 16, d_model)

    def forward(self, bev: Tensor) -> Tensor:
        h = self.squeeze(self.net(_uint8_to_nchw(bev)))
        return self.proj(h.flatten(1))


class PolicyHead(nn.Module):
    """Everything except the ego encoder. Consumes cached ego embeddings.

    mask: bool [B, N], True on real candidates. Returns logits [B, N] with
    padded candidates at -inf (the restricted softmax over active IDs).
    """

    def __init__(self, cfg: ModelConfig) -> None:
        super().__init__()
        d, e = cfg.d_model, cfg.embed_dim
        self.use_visual_memory = cfg.use_visual_memory
        self.bev = BevEncoder(d)
        self.goal_emb = nn.Embedding(cfg.num_categories, d)
        self.state_mlp = nn.Sequential(nn.Linear(2, 64), nn.GELU(),
                                       nn.Linear(64, d))
        self.no_image = nn.Parameter(torch.zeros(e))
        self.ego_proj = nn.Linear(e, d)
        self.geo_mlp = nn.Sequential(nn.Linear(cfg.geometry_features, 64),
                                     nn.GELU(),
                                     nn.Linear(64, d))
        self.type_emb = nn.Embedding(cfg.candidate_types, d)
        layer = nn.TransformerEncoderLayer(
            d, cfg.heads, cfg.ff_dim, cfg.dropout, activation="gelu",
            batch_first=True, norm_first=True)
        # Nested-tensor fast path off: identical math in train, eval and
        # TorchScript, which the export round-trip test relies on.
        self.encoder = nn.TransformerEncoder(layer, cfg.layers,
                                             enable_nested_tensor=False)
        self.norm = nn.LayerNorm(d)
        self.out = nn.Linear(d, 1)
        nn.init.normal_(self.no_image, std=0.02)

    def forward(self, bev: Tensor, goal: Tensor, state: Tensor, ego: Tensor,
                has_image: Tensor, geometry: Tensor, ctype: Tensor,
                mask: Tensor) -> Tensor:
        return self.logits(
            self.encode(bev, goal, state, ego, has_image, geometry, ctype, mask), mask)

    def logits(self, h: Tensor, mask: Tensor) -> Tensor:
        """One logit per candidate token, padded candidates at -inf."""
        return self.out(h).squeeze(-1).masked_fill(~mask, float("-inf"))

    def encode(self, bev: Tensor, goal: Tensor, state: Tensor, ego: Tensor,
               has_image: Tensor, geometry: Tensor, ctype: Tensor,
               mask: Tensor) -> Tensor:
        """The candidates' final tokens [B, N, d], layer-normed."""
        if not self.use_visual_memory:
            # Trained without visual memory: never look at ego, whatever the
            # caller passes.
            has_image = torch.zeros_like(has_image)
        h = has_image.unsqueeze(-1)
        # torch.where (not a blend) so NaN/garbage in ego for has_image = 0
        # cannot leak into the output.
        e = torch.where(h > 0.5, ego, self.no_image.expand_as(ego))
        cand = self.ego_proj(e) + self.geo_mlp(geometry) + self.type_emb(ctype)
        goal_tok = self.goal_emb(goal).unsqueeze(1)
        state_tok = (self.state_mlp(state) + self.bev(bev)).unsqueeze(1)
        tokens = torch.cat([goal_tok, state_tok, cand], dim=1)
        keep = torch.ones(mask.shape[0], 2, dtype=torch.bool,
                          device=mask.device)
        pad = ~torch.cat([keep, mask], dim=1)
        x = self.encoder(tokens, src_key_padding_mask=pad)
        return self.norm(x[:, 2:])


class CandidatePolicy(nn.Module):
    """Full model: ego encoder + head. Used for training and as the eager
    reference for the exported pair."""

    def __init__(self, cfg: ModelConfig | None = None) -> None:
        super().__init__()
        self.cfg = cfg or ModelConfig()
        self.embed_dim = self.cfg.embed_dim
        self.use_visual_memory = self.cfg.use_visual_memory
        self.ego_encoder = EgoEncoder(self.cfg.embed_dim)
        self.head = PolicyHead(self.cfg)
        self.room_head = nn.Linear(self.cfg.d_model, self.cfg.room_types) \
            if self.cfg.room_types > 0 else None

    def encode_ego(self, ego: Tensor, has_image: Tensor) -> Tensor:
        """uint8 [B, N, 32, 32, 3] -> [B, N, E]; only images that exist are
        run through the CNN (most of the cost)."""
        B, N = has_image.shape[0], has_image.shape[1]
        flat = ego.reshape(B * N, ego.shape[2], ego.shape[3], ego.shape[4])
        sel = (has_image.reshape(-1) > 0.5).nonzero().squeeze(1)
        out = torch.zeros(B * N, self.embed_dim, device=ego.device)
        if self.use_visual_memory and sel.numel() > 0:
            out = out.index_copy(0, sel, self.ego_encoder(flat[sel]))
        return out.reshape(B, N, self.embed_dim)

    def forward(self, bev: Tensor, goal: Tensor, state: Tensor, ego: Tensor,
                has_image: Tensor, geometry: Tensor, ctype: Tensor,
                mask: Tensor, with_rooms: bool = False):
        """Logits [B, N]; with_rooms (models with room_types > 0): also the
        room-type logits [B, N, room_types] of the auxiliary head."""
        emb = self.encode_ego(ego, has_image)
        if not with_rooms:
            return self.head(bev, goal, state, emb, has_image, geometry, ctype,
                             mask)
        if self.room_head is None:
            raise ValueError("this model has no room-type head (room_types 0)")
        h = self.head.encode(bev, goal, state, emb, has_image, geometry, ctype,
                             mask)
        return self.head.logits(h, mask), self.room_head(h)


class SelectorHead(nn.Module):
    """Export wrapper with the SDK's signature: batch 1, all N active."""

    def __init__(self, head: PolicyHead) -> None:
        super().__init__()
        self.head = head

    def forward(self, bev: Tensor, goal: Tensor, state: Tensor, ego: Tensor,
                has_image: Tensor, geometry: Tensor, ctype: Tensor) -> Tensor:
        mask = torch.ones(ctype.shape[0], ctype.shape[1], dtype=torch.bool,
                          device=ctype.device)
        return self.head(bev, goal, state, ego, has_image, geometry, ctype,
                         mask)


def count_parameters(model: nn.Module) -> int:
    return sum(p.numel() for p in model.parameters())
