"""Bar chart of closed-loop results (SR and SPL per run) from intentnav-sim bench folders.

    python3 -m intentnav_training.plot_results --out results.png \
        learned=out/learned nearest=out/nearest ...

Each NAME=DIR names a bench output folder holding results.json. Needs Debian's
python3-matplotlib (Agg backend, no display).
"""
from __future__ import annotations

import argparse
import json
import os
import sys


def load(run_dir: str) -> dict:
    path = os.path.join(run_dir, "results.json")
    with open(path, encoding="utf-8") as f:
        results = json.load(f)
    agg = results.get("aggregate")
    if not isinstance(agg, dict) or "success_rate" not in agg or "spl" not in agg:
        raise ValueError(f"{path}: no aggregate success_rate / spl")
    # intentnav-sim writes the aggregate success_rate and spl in percent ("units").
    return {"sr": float(agg["success_rate"]), "spl": float(agg["spl"]),
            "episodes": len(results.get("episodes", []))}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output PNG")
    ap.add_argument("--title", default="Closed-loop ObjectNav, synthetic test houses")
    ap.add_argument("runs", nargs="+", help="NAME=DIR (a bench --out folder)")
    args = ap.parse_args(argv)
    names, rows = [], []
    for spec in args.runs:
        if "=" not in spec:
            ap.error(f"run '{spec}' is not NAME=DIR")
        name, run_dir = spec.split("=", 1)
        names.append(name)
        rows.append(load(run_dir))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(1.2 * len(names) + 2.5, 3.6), dpi=120)
    x = range(len(names))
    w = 0.38
    sr = ax.bar([i - w / 2 for i in x], [r["sr"] for r in rows], w, label="SR %", color="#3b7dd8")
    spl = ax.bar([i + w / 2 for i in x], [r["spl"] for r in rows], w, label="SPL %",
                 color="#f29e4c")
    ax.bar_label(sr, fmt="%.1f", fontsize=7)
    ax.bar_label(spl, fmt="%.1f", fontsize=7)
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
