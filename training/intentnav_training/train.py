"""Trainer for the candidate policy.

    PYTHONPATH=training python3 -m intentnav_training.train \
        --corpus CORPUS_DIR --out OUT_DIR [--world-size 2] ...

Single process by default. --world-size N spawns N local processes that train
with DistributedDataParallel over gloo on 127.0.0.1. When launched by torchrun
(RANK / WORLD_SIZE / MASTER_ADDR / MASTER_PORT in the environment) the process
joins that group instead, so several machines work the same way.

Writes OUT/metrics.json, OUT/checkpoint.pt (best val top-1) and exports the
SDK model directory to OUT/model/ (see export.py).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import socket
import sys
import time
from typing import Dict, List, Optional

import numpy as np
import torch
import torch.distributed as dist
from torch.nn.parallel import DistributedDataParallel
from torch.utils.data import DataLoader, DistributedSampler, RandomSampler

from . import CATEGORIES, ROOM_TYPES
from .corpus import CandidateDataset, collate, load_corpus, split_by_episode
from .model import CandidatePolicy, ModelConfig, count_parameters
from .objective import OBJECTIVES, intent_aligned_loss

WARMUP_RATIO = 0.03
WEIGHT_DECAY = 0.01
GRAD_CLIP = 1.0


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        prog="python3 -m intentnav_training.train",
        description="Train the IntentNav candidate policy.")
    ap.add_argument("--corpus", action="append", required=True,
                    help="corpus dir (dir of shards) or a shard dir; "
                         "repeatable")
    ap.add_argument("--out", required=True)
    ap.add_argument("--label-strategy", type=int, choices=(0, 1, 2, 3), default=2,
                    help="0 pose heading, 1 future trajectory, 2 frontier "
                         "collapse (the paper's), 3 the demonstrator's "
                         "recorded intent where the corpus has it, else 2 "
                         "(an upper bound: human demonstrations lack it)")
    ap.add_argument("--objective", choices=OBJECTIVES, default="target_safe")
    ap.add_argument("--no-visual-memory", action="store_true",
                    help="zero every has_image: the model never sees ego "
                         "images")
    ap.add_argument("--no-followed", action="store_true",
                    help="no 'followed frontier' candidate type: the policy "
                         "does not see which frontier it was heading for")
    ap.add_argument("--decision-weight", type=float, default=1.0,
                    help="loss weight of decision steps (frontier labels that "
                         "are not the followed frontier) relative to the "
                         "others; most steps just keep going, so the few "
                         "real decisions are outweighed without it")
    ap.add_argument("--select-by", choices=sorted(SELECT_KEYS),
                    default="top1",
                    help="which validation score picks the exported epoch: "
                         "top1 over all steps, or balanced = the mean of "
                         "top1 on decision steps and on the others (all-step "
                         "top1 is mostly 'keep going')")
    ap.add_argument("--keep-epochs", action="store_true",
                    help="also save checkpoint_epochN.pt after every epoch")
    ap.add_argument("--path-distance", action="store_true",
                    help="a 4th geometry feature: each candidate's path "
                         "length on the agent's map (corpus.path_feature); "
                         "without it, eq. 4 only (d_norm, sin, cos)")
    ap.add_argument("--visit-distance", action="store_true",
                    help="a 5th geometry feature (needs --path-distance): "
                         "each candidate's distance from the agent's own "
                         "trajectory (corpus.visit_feature), so the policy "
                         "can tell rooms it walked through from rooms it "
                         "only saw into")
    ap.add_argument("--room-aux", type=float, default=0.0,
                    help="weight of an auxiliary loss: read each candidate's "
                         "room type (the corpus's simulator truth) off its "
                         "final token; 0 = no room-type head. Training only, "
                         "the exported model is unchanged in shape")
    ap.add_argument("--epochs", type=int, default=6)
    ap.add_argument("--batch-size", type=int, default=64,
                    help="per process")
    ap.add_argument("--lr", type=float, default=1e-3)
    ap.add_argument("--seed", type=int, default=42)
    ap.add_argument("--threads", type=int, default=None,
                    help="torch intra-op threads per process")
    ap.add_argument("--val-fraction", type=float, default=0.1)
    ap.add_argument("--world-size", type=int, default=1,
                    help="local processes (ignored under torchrun)")
    ap.add_argument("--max-minutes", type=float, default=None,
                    help="stop training after this much wall time")
    ap.add_argument("--no-augment", action="store_true",
                    help="no grid-symmetry augmentation (4 rotations x mirror)")
    ap.add_argument("--dropout", type=float, default=0.1,
                    help="Transformer dropout (the corpus is small and "
                         "consecutive steps are correlated)")
    ap.add_argument("--embed-dim", type=int, default=64)
    ap.add_argument("--no-export", action="store_true",
                    help="skip writing OUT/model/")
    ap.add_argument("--quiet", action="store_true")
    return ap


# --select-by: the validation score that picks the exported epoch.
SELECT_KEYS = {"top1": "val_top1", "balanced": "val_balanced_top1"}


def lr_lambda(total_steps: int):
    """Linear warmup over 3% of the steps, then cosine decay to 0."""
    warm = max(1, int(math.ceil(WARMUP_RATIO * total_steps)))

    def f(step: int) -> float:
        if step < warm:
            return (step + 1) / warm
        t = (step - warm) / max(1, total_steps - warm)
        return 0.5 * (1.0 + math.cos(math.pi * min(1.0, t)))
    return f


def _forward(model: torch.nn.Module, b: Dict[str, torch.Tensor],
             with_rooms: bool = False):
    args = (b["bev"], b["goal"], b["state"], b["ego"], b["has_image"],
            b["geometry"], b["ctype"], b["mask"])
    return model(*args, True) if with_rooms else model(*args)


def room_loss(room_logits: torch.Tensor, room: torch.Tensor) -> torch.Tensor:
    """Mean cross-entropy over the candidates with a known room type (room
    >= 0); 0 when a batch has none."""
    known = room >= 0
    if not bool(known.any()):
        return room_logits.sum() * 0.0
    return torch.nn.functional.cross_entropy(room_logits[known], room[known])


def _is_target_label(b: Dict[str, torch.Tensor]) -> torch.Tensor:
    return b["ctype"].gather(1, b["label"].unsqueeze(1)).squeeze(1) == 1


@torch.no_grad()
def evaluate(model: torch.nn.Module, loader: Optional[DataLoader]
             ) -> Dict[str, float]:
    """top1: argmax == label; target_commit: on target steps, argmax is the
    target candidate; decision_top1: top1 on decision steps only (the
    corpus's is_decision), where keeping going is not the answer."""
    if loader is None:
        return {"val_top1": float("nan"), "val_target_commit": float("nan"),
                "val_decision_top1": float("nan"),
                "val_balanced_top1": float("nan"), "val_samples": 0,
                "val_room_accuracy": float("nan")}
    was = model.training
    model.eval()
    correct = n = tgt_hit = tgt_n = dec_hit = dec_n = room_hit = room_n = 0
    rooms = getattr(model, "room_head", None) is not None
    for b in loader:
        if rooms:
            logits, room_logits = _forward(model, b, True)
            known = b["room"] >= 0
            room_hit += int((room_logits.argmax(-1) == b["room"])[known].sum())
            room_n += int(known.sum())
        else:
            logits = _forward(model, b)
        pred = logits.argmax(dim=1)
        correct += int((pred == b["label"]).sum())
        n += int(pred.numel())
        dec = b["decision"]
        dec_hit += int(((pred == b["label"]) & dec).sum())
        dec_n += int(dec.sum())
        ts = b["target_step"]
        if bool(ts.any()):
            hit = b["ctype"].gather(1, pred.unsqueeze(1)).squeeze(1) == 1
            tgt_hit += int((hit & ts).sum())
            tgt_n += int(ts.sum())
    model.train(was)
    # Mean of top1 on decision steps and on the rest, over the groups present.
    parts = [hit / m for hit, m in ((dec_hit, dec_n),
                                    (correct - dec_hit, n - dec_n)) if m]
    balanced = sum(parts) / len(parts) if parts else float("nan")
    return {"val_top1": correct / max(n, 1),
            "val_target_commit": tgt_hit / tgt_n if tgt_n else float("nan"),
            "val_decision_top1": dec_hit / dec_n if dec_n else float("nan"),
            "val_balanced_top1": balanced, "val_samples": n,
            "val_room_accuracy": room_hit / room_n if room_n else float("nan")}


def _param_checksum(model: torch.nn.Module) -> float:
    # float64 sum of |p| and p*index: equal only if parameters match.
    s = 0.0
    for i, p in enumerate(model.parameters()):
        d = p.detach().double()
        s += float(d.abs().sum()) + (i + 1) * float(d.sum())
    return s


def _json_safe(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_json_safe(v) for v in x]
    return x


def run(args: argparse.Namespace, rank: int = 0, world: int = 1) -> Dict:
    """Trains in this process (one rank of `world`). Returns the metrics."""
    distributed = world > 1
    if args.threads:
        torch.set_num_threads(args.threads)
    elif distributed and args.world_size > 1:
        # Local spawn: share the cores instead of oversubscribing them.
        torch.set_num_threads(max(1, (os.cpu_count() or 1) // args.world_size))
    torch.manual_seed(args.seed)   # identical init on every rank
    np.random.seed(args.seed)
    log = (lambda *a: None) if (rank != 0 or args.quiet) else \
        (lambda *a: print(*a, flush=True))

    if args.visit_distance and not args.path_distance:
        raise ValueError("--visit-distance is the 5th geometry feature and "
                         "needs --path-distance")
    if not (math.isfinite(args.room_aux) and args.room_aux >= 0):
        raise ValueError(f"--room-aux must be a non-negative number, got "
                         f"{args.room_aux!r}")
    if not (math.isfinite(args.decision_weight) and args.decision_weight > 0):
        raise ValueError(f"--decision-weight must be a positive number, got "
                         f"{args.decision_weight!r}")
    corpus = load_corpus(args.corpus)
    if len(corpus) == 0:
        raise ValueError("corpus has no samples")
    tr_idx, va_idx = split_by_episode(corpus, args.val_fraction, args.seed)
    train_ds = CandidateDataset(corpus, tr_idx, args.label_strategy,
                                permute=True,
                                no_visual_memory=args.no_visual_memory,
                                seed=args.seed, augment=not args.no_augment,
                                followed=not args.no_followed,
                                path=args.path_distance,
                                visit=args.visit_distance)
    val_ds = CandidateDataset(corpus, va_idx, args.label_strategy,
                              permute=False,
                              no_visual_memory=args.no_visual_memory,
                              followed=not args.no_followed,
                              path=args.path_distance,
                              visit=args.visit_distance)
    if distributed:
        sampler = DistributedSampler(train_ds, num_replicas=world, rank=rank,
                                     shuffle=True, seed=args.seed,
                                     drop_last=True)
    else:
        g = torch.Generator()
        g.manual_seed(args.seed)
        sampler = RandomSampler(train_ds, generator=g)
    train_loader = DataLoader(train_ds, batch_size=args.batch_size,
                              sampler=sampler, collate_fn=collate,
                              drop_last=len(train_ds) > args.batch_size)
    val_loader = DataLoader(val_ds, batch_size=128, collate_fn=collate) \
        if len(val_ds) and rank == 0 else None

    cfg = ModelConfig(embed_dim=args.embed_dim, dropout=args.dropout,
                      use_visual_memory=not args.no_visual_memory,
                      candidate_types=2 if args.no_followed else 3,
                      geometry_features=3 + int(args.path_distance) +
                      int(args.visit_distance),
                      room_types=len(ROOM_TYPES) if args.room_aux > 0 else 0)
    model = CandidatePolicy(cfg)
    # find_unused_parameters: the ego encoder gets no gradient on batches
    # without any ego image (always, under --no-visual-memory).
    net: torch.nn.Module = DistributedDataParallel(
        model, find_unused_parameters=True) if distributed else model
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr,
                            weight_decay=WEIGHT_DECAY)
    total = max(1, args.epochs * len(train_loader))
    sched = torch.optim.lr_scheduler.LambdaLR(opt, lr_lambda(total))
    log(f"samples {len(corpus)} (train {len(train_ds)}, val {len(val_ds)}), "
        f"shards {len(corpus.shards)}, params {count_parameters(model)}, "
        f"world {world}, steps {total}")

    os.makedirs(args.out, exist_ok=True)
    ckpt_path = os.path.join(args.out, "checkpoint.pt")
    history: List[Dict] = []
    best = -1.0
    t_start = time.time()
    stop = False
    step = 0
    for epoch in range(args.epochs):
        train_ds.set_epoch(epoch)
        if distributed:
            sampler.set_epoch(epoch)
        net.train()
        t0 = time.time()
        loss_sum = 0.0
        seen = 0
        for b in train_loader:
            if args.room_aux > 0:
                logits, room_logits = _forward(net, b, True)
            else:
                logits = _forward(net, b)
            weight = None if args.decision_weight == 1.0 else torch.where(
                b["decision"], args.decision_weight, 1.0)
            loss = intent_aligned_loss(logits, b["label"], b["mask"],
                                       b["bearing"], _is_target_label(b),
                                       args.objective, weight=weight)
            if args.room_aux > 0:
                loss = loss + args.room_aux * room_loss(room_logits, b["room"])
            opt.zero_grad(set_to_none=True)
            loss.backward()
            torch.nn.utils.clip_grad_norm_(model.parameters(), GRAD_CLIP)
            opt.step()
            sched.step()
            step += 1
            loss_sum += float(loss) * b["label"].numel()
            seen += b["label"].numel()
            if args.max_minutes is not None:
                over = torch.tensor(
                    [float(time.time() - t_start > 60 * args.max_minutes)])
                if distributed:   # every rank must stop at the same step
                    dist.all_reduce(over, op=dist.ReduceOp.MAX)
                if over.item() > 0:
                    stop = True
                    break
        dt = time.time() - t0
        stats = torch.tensor([loss_sum, float(seen)], dtype=torch.float64)
        if distributed:
            dist.all_reduce(stats)
        ev = evaluate(model, val_loader) if rank == 0 else {}
        rec = {"epoch": epoch + 1, "steps": step,
               "train_loss": float(stats[0] / max(stats[1], 1)),
               "samples_per_s": float(stats[1]) / max(dt, 1e-9),
               "epoch_seconds": dt, "lr": sched.get_last_lr()[0], **ev}
        history.append(rec)
        log(f"epoch {epoch + 1}/{args.epochs} loss {rec['train_loss']:.4f} "
            f"val_top1 {ev.get('val_top1', float('nan')):.3f} "
            f"val_target_commit {ev.get('val_target_commit', float('nan')):.3f} "
            f"val_decision_top1 {ev.get('val_decision_top1', float('nan')):.3f} "
            f"val_balanced_top1 {ev.get('val_balanced_top1', float('nan')):.3f}"
            + (f" val_room_accuracy {ev['val_room_accuracy']:.3f}"
               if args.room_aux > 0 and 'val_room_accuracy' in ev else "") +
            f" {rec['samples_per_s']:.0f} samples/s ({dt:.1f}s)")
        if rank == 0:
            score = ev[SELECT_KEYS[args.select_by]]
            if not math.isfinite(score):
                score = epoch
            ck = {"model": model.state_dict(),
                            "config": cfg.to_dict(),
                            "categories": CATEGORIES,
                            "training": {
                                "label_strategy": args.label_strategy,
                                "objective": args.objective,
                                "no_visual_memory": args.no_visual_memory,
                                "augment": not args.no_augment,
                                "followed": not args.no_followed,
                                "path_distance": args.path_distance,
                                "visit_distance": args.visit_distance,
                                "room_aux": args.room_aux,
                                "val_room_accuracy": ev["val_room_accuracy"],
                                "decision_weight": args.decision_weight,
                                "dropout": args.dropout,
                                "epochs": epoch + 1,
                                "samples": len(corpus),
                                "val_top1": ev["val_top1"],
                                "val_target_commit": ev["val_target_commit"],
                                "val_decision_top1": ev["val_decision_top1"],
                                "val_balanced_top1": ev["val_balanced_top1"],
                                "select_by": args.select_by,
                                "seed": args.seed,
                                "torch_version": torch.__version__}}
            if args.keep_epochs:
                torch.save(ck, os.path.join(args.out,
                                            f"checkpoint_epoch{epoch + 1}.pt"))
            if score > best:
                best = score
                torch.save(ck, ckpt_path)
        if stop:
            log("time cap reached, stopping")
            break

    # Replica consistency check: DDP must leave every rank identical.
    checksum = torch.tensor([_param_checksum(model)], dtype=torch.float64)
    sums = [checksum.clone() for _ in range(world)]
    if distributed:
        dist.all_gather(sums, checksum)
    metrics = {"history": history, "world_size": world,
               "stopped_by_time_cap": stop,
               "rank_param_checksums": [float(s) for s in sums],
               "ranks_in_sync": all(float(s) == float(sums[0]) for s in sums),
               "params": count_parameters(model),
               "args": {k: v for k, v in vars(args).items()}}
    if rank == 0:
        last = history[-1] if history else {}
        metrics["final"] = {k: last.get(k) for k in
                            ("train_loss", "val_top1", "val_target_commit",
                             "val_decision_top1", "val_balanced_top1",
                             "val_room_accuracy", "samples_per_s")}
        metrics["best_val_score"] = best if val_loader is not None else None
        metrics["select_by"] = args.select_by
        with open(os.path.join(args.out, "metrics.json"), "w") as fh:
            json.dump(_json_safe(metrics), fh, indent=2)
        if not args.no_export:
            from .export import export_checkpoint
            d = export_checkpoint(ckpt_path, os.path.join(args.out, "model"))
            log(f"exported {d}")
    return metrics


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _spawned(rank: int, args: argparse.Namespace, world: int) -> None:
    dist.init_process_group("gloo", init_method="env://", rank=rank,
                            world_size=world)
    try:
        run(args, rank, world)
    finally:
        dist.destroy_process_group()


def main(argv: Optional[List[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    if "RANK" in os.environ and "WORLD_SIZE" in os.environ:
        # Launched by torchrun (possibly multi-node): join its group.
        rank, world = int(os.environ["RANK"]), int(os.environ["WORLD_SIZE"])
        if world > 1:
            dist.init_process_group("gloo", init_method="env://")
            try:
                run(args, rank, world)
            finally:
                dist.destroy_process_group()
        else:
            run(args)
        return 0
    if args.world_size > 1:
        os.environ["MASTER_ADDR"] = "127.0.0.1"
        os.environ["MASTER_PORT"] = str(_free_port())
        # Keep gloo on loopback even if the hostname resolves elsewhere.
        os.environ.setdefault("GLOO_SOCKET_IFNAME", "lo")
        torch.multiprocessing.spawn(_spawned, args=(args, args.world_size),
                                    nprocs=args.world_size, join=True)
        return 0
    run(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
