"""Intent-Aligned Objective (paper Sec. 3.4, eq. 5-6, App. "Additional
Objective Ablation").

Angular soft target over the active candidates
    q_i = softmax_i( kappa * (cos(dtheta_i) - 1) ),  kappa = sigma^-2,
    dtheta_i = wrap(theta_i - theta_y),
and the loss
    L = (1 - lam) * CE(y) + lam * ( - sum_i q_i log p_i ).
Modes:
    target_safe      blended loss on frontier-label steps, hard CE on
                     target-label steps (the paper's objective, default)
    hard             hard CE everywhere
    soft_everywhere  blended loss on every step
"""
from __future__ import annotations

import math
from typing import Optional

import torch
from torch import Tensor

SIGMA_RAD = 0.436          # 25 degrees, paper Table "Hyperparameters"
LAMBDA = 0.3
OBJECTIVES = ("target_safe", "hard", "soft_everywhere")


def wrap_angle(a: Tensor) -> Tensor:
    """Wraps to (-pi, pi]."""
    return torch.atan2(torch.sin(a), torch.cos(a))


def angular_soft_target(bearing: Tensor, label: Tensor, mask: Tensor,
                        sigma: float = SIGMA_RAD) -> Tensor:
    """bearing [B, N] (rad), label [B], mask [B, N] bool -> q [B, N], zero on
    padded candidates and summing to 1 over the active ones."""
    kappa = 1.0 / (sigma * sigma)
    theta_y = bearing.gather(1, label.unsqueeze(1))
    dtheta = wrap_angle(bearing - theta_y)
    score = kappa * (torch.cos(dtheta) - 1.0)
    score = score.masked_fill(~mask, float("-inf"))
    return torch.softmax(score, dim=1)


def intent_aligned_loss(logits: Tensor, label: Tensor, mask: Tensor,
                        bearing: Tensor, is_target_label: Tensor,
                        mode: str = "target_safe", lam: float = LAMBDA,
                        sigma: float = SIGMA_RAD,
                        weight: Optional[Tensor] = None) -> Tensor:
    """Mean loss over the batch (weighted by `weight` [B] when given: each
    sample's loss is still eq. 5-6, only its share of the batch changes).

    logits [B, N] (padded entries may be anything, they are masked here),
    label [B] int64, mask [B, N] bool (True = active candidate),
    bearing [B, N] world bearing of each candidate from the agent,
    is_target_label [B] bool: the labelled candidate is the target.
    """
    if mode not in OBJECTIVES:
        raise ValueError(f"objective must be one of {OBJECTIVES}, got {mode!r}")
    logits = logits.masked_fill(~mask, float("-inf"))
    logp = torch.log_softmax(logits, dim=1)
    # Zero padded log-probs before any product: 0 * -inf would be NaN.
    logp = torch.where(mask, logp, torch.zeros_like(logp))
    hard = -logp.gather(1, label.unsqueeze(1)).squeeze(1)
    if mode == "hard":
        per = hard
    else:
        q = angular_soft_target(bearing, label, mask, sigma).detach()
        soft = -(q * logp).sum(dim=1)
        blended = (1.0 - lam) * hard + lam * soft
        per = blended if mode == "soft_everywhere" else \
            torch.where(is_target_label, hard, blended)
    if weight is None:
        return per.mean()
    return (weight * per).sum() / weight.sum()


def kappa_for(sigma: float = SIGMA_RAD) -> float:
    return 1.0 / (sigma * sigma)


SIGMA_DEG = math.degrees(SIGMA_RAD)
