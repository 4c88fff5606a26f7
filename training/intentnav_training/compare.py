"""Paired comparison of closed-loop runs on the same episodes (intentnav-sim bench folders).

    python3 -m intentnav_training.compare learned=eval/learned,eval2/learned \
        nearest=eval/nearest,eval2/nearest heading=eval/heading,eval2/heading

The first NAME=PATH[,PATH...] is compared with each of the others. A PATH is a bench --out
folder (or its results.json); several PATHs are joined, so two 300-episode sets make one
600-episode comparison. Episodes are paired by (scene_id, episode_id): both runs must hold
exactly the same episodes, or the comparison is refused. For SR and SPL the tool prints each
run's mean, the mean paired difference (first minus other) with a 95 % bootstrap interval
over episodes, the success win / loss counts, and each run's final navigator states, which
say how episodes end (STOPPED at the target, EXHAUSTED frontiers, out of steps...).
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from collections import Counter

import numpy as np


def load_episodes(paths: list[str]) -> dict[tuple[str, str], dict]:
    """Episodes of one run keyed by (scene_id, episode_id), joined over `paths`."""
    episodes: dict[tuple[str, str], dict] = {}
    for path in paths:
        file = os.path.join(path, "results.json") if os.path.isdir(path) else path
        with open(file, encoding="utf-8") as f:
            results = json.load(f)
        eps = results.get("episodes")
        if not isinstance(eps, list):
            raise ValueError(f"{file}: no 'episodes' list")
        for e in eps:
            try:
                key = (str(e["scene_id"]), str(e["episode_id"]))
                row = {"success": 1.0 if e["success"] else 0.0, "spl": float(e["spl"]),
                       "final_state": str(e.get("final_state", "?"))}
            except (KeyError, TypeError, ValueError) as err:
                raise ValueError(f"{file}: malformed episode {e!r}: {err}") from None
            if not 0.0 <= row["spl"] <= 1.0:
                raise ValueError(f"{file}: episode {key} has spl {row['spl']} outside [0, 1]")
            if key in episodes:
                raise ValueError(f"{file}: episode {key} appears twice")
            episodes[key] = row
    if not episodes:
        raise ValueError(f"{','.join(paths)}: no episodes")
    return episodes


def mean_interval(values: np.ndarray, resamples: int, seed: int) -> tuple[float, float]:
    """95 % percentile bootstrap interval of the mean of per-episode values."""
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, len(values), size=(resamples, len(values)))
    means = values[idx].mean(axis=1)
    return float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def compare(a: dict, b: dict, resamples: int = 2000, seed: int = 0) -> dict:
    """Run `a` minus run `b` on their common episodes, which must be all of both."""
    if a.keys() != b.keys():
        only_a, only_b = len(a.keys() - b.keys()), len(b.keys() - a.keys())
        raise ValueError(f"the runs hold different episodes ({only_a} only in the first, "
                         f"{only_b} only in the second): a paired comparison needs the same")
    keys = sorted(a)
    out = {"episodes": len(keys)}
    for metric in ("success", "spl"):
        va = np.array([a[k][metric] for k in keys])
        vb = np.array([b[k][metric] for k in keys])
        diff = va - vb
        lo, hi = mean_interval(diff, resamples, seed)  # paired: differences per episode
        out[metric] = {"a": 100.0 * va.mean(), "b": 100.0 * vb.mean(),
                       "diff": 100.0 * diff.mean(), "low": 100.0 * lo, "high": 100.0 * hi}
    out["only_a_succeeds"] = sum(1 for k in keys if a[k]["success"] > b[k]["success"])
    out["only_b_succeeds"] = sum(1 for k in keys if b[k]["success"] > a[k]["success"])
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", help="NAME=PATH[,PATH...]; the first is compared with "
                    "each of the others")
    ap.add_argument("--resamples", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", help="also write the comparison here")
    args = ap.parse_args(argv)
    if len(args.runs) < 2:
        ap.error("give at least two runs")
    if args.resamples < 1:
        ap.error("--resamples must be positive")
    runs = []
    for spec in args.runs:
        name, sep, paths = spec.partition("=")
        if not sep or not name or not paths:
            ap.error(f"run '{spec}' is not NAME=PATH[,PATH...]")
        try:
            runs.append((name, load_episodes(paths.split(","))))
        except (OSError, ValueError) as err:
            print(f"compare: {name}: {err}", file=sys.stderr)
            return 2
    ref_name, ref = runs[0]
    report = {"reference": ref_name, "comparisons": {}, "final_states": {}}
    for name, eps in runs:
        report["final_states"][name] = dict(Counter(e["final_state"] for e in eps.values()))
    print(f"{ref_name} minus each run, 95 % paired bootstrap intervals "
          f"({args.resamples} resamples, seed {args.seed})")
    print(f"{'run':<18}{'episodes':>9}{'SR':>8}{'SPL':>8}   {'SR diff':<24}{'SPL diff':<24}"
          f"{'wins':>5}{'losses':>7}")
    for name, eps in runs[1:]:
        try:
            c = compare(ref, eps, args.resamples, args.seed)
        except ValueError as err:
            print(f"compare: {ref_name} vs {name}: {err}", file=sys.stderr)
            return 2
        report["comparisons"][name] = c
        s, p = c["success"], c["spl"]
        sr_diff = f"{s['diff']:+.1f} [{s['low']:+.1f}, {s['high']:+.1f}]"
        spl_diff = f"{p['diff']:+.1f} [{p['low']:+.1f}, {p['high']:+.1f}]"
        print(f"{name:<18}{c['episodes']:>9}{s['b']:>8.1f}{p['b']:>8.1f}   {sr_diff:<24}"
              f"{spl_diff:<24}{c['only_a_succeeds']:>5}{c['only_b_succeeds']:>7}")
    first = next(iter(report["comparisons"].values()))
    print(f"{ref_name:<18}{first['episodes']:>9}{first['success']['a']:>8.1f}"
          f"{first['spl']['a']:>8.1f}   (reference)")
    print("final states:")
    for name, states in report["final_states"].items():
        print(f"  {name:<16}" + ", ".join(f"{k} {v}" for k, v in sorted(states.items())))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(report, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
