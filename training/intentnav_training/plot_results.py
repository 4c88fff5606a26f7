"""Bar chart of closed-loop results (SR and SPL per run) from intentnav-sim bench folders.

    python3 -m intentnav_training.plot_results --out results.png \
        learned=out/learned nearest=out/nearest ...

Each NAME=DIR names a bench output folder holding results.json (DIR,DIR joins episode sets,
as in `compare`). SR and SPL are computed from the episodes, and each bar carries its 95 %
bootstrap interval: at a few hundred episodes that interval is several points wide, and a
chart without it invites reading noise. Needs Debian's python3-matplotlib (Agg backend, no
display).
"""
from __future__ import annotations

import argparse
import sys

import numpy as np

from intentnav_training import compare


def load(run_dirs: str, resamples: int = 2000, seed: int = 0) -> dict:
    """SR and SPL in percent, their 95 % bootstrap intervals and the episode count."""
    episodes = compare.load_episodes(run_dirs.split(","))
    row = {"episodes": len(episodes)}
    for metric, key in (("success", "sr"), ("spl", "spl")):
        values = np.array([e[metric] for e in episodes.values()])
        lo, hi = compare.mean_interval(values, resamples, seed)
        row[key] = 100.0 * float(values.mean())
        row[key + "_interval"] = (100.0 * lo, 100.0 * hi)
    return row


def error_bars(rows: list[dict], key: str) -> list[list[float]]:
    """Matplotlib's yerr: each row's distance from the mean down and up to its interval."""
    return [[r[key] - r[key + "_interval"][0] for r in rows],
            [r[key + "_interval"][1] - r[key] for r in rows]]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output PNG")
    ap.add_argument("--title", default="Closed-loop ObjectNav, synthetic test houses")
    ap.add_argument("runs", nargs="+", help="NAME=DIR[,DIR...] (bench --out folders)")
    args = ap.parse_args(argv)
    names, rows = [], []
    for spec in args.runs:
        if "=" not in spec:
            ap.error(f"run '{spec}' is not NAME=DIR[,DIR...]")
        name, run_dir = spec.split("=", 1)
        names.append(name)
        rows.append(load(run_dir))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(1.2 * len(names) + 2.5, 3.6), dpi=120)
    x = range(len(names))
    w = 0.38
    bars = {"capsize": 3, "error_kw": {"elinewidth": 0.8, "ecolor": "#333333"}}
    sr = ax.bar([i - w / 2 for i in x], [r["sr"] for r in rows], w, yerr=error_bars(rows, "sr"),
                label="SR % (95 % interval)", color="#3b7dd8", **bars)
    spl = ax.bar([i + w / 2 for i in x], [r["spl"] for r in rows], w,
                 yerr=error_bars(rows, "spl"), label="SPL % (95 % interval)", color="#f29e4c",
                 **bars)
    # Values inside the bars, so the interval whiskers above them stay readable.
    ax.bar_label(sr, fmt="%.1f", fontsize=7, label_type="center", color="white")
    ax.bar_label(spl, fmt="%.1f", fontsize=7, label_type="center", color="white")
    ax.set_xticks(list(x))
    ax.set_xticklabels(names, rotation=20, ha="right", fontsize=8)
    ax.set_ylim(0, 100)
    n = sorted({r["episodes"] for r in rows})
    ax.set_title(f"{args.title} ({'/'.join(map(str, n))} episodes)", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
