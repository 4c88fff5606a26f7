#!/usr/bin/python3
"""Says whether two `intentnav-sim bench` runs behaved identically, episode by episode.

Usage: compare_bench_runs.py BEFORE AFTER      (each a results.json or the folder holding it)

A refactor must not change what the navigator does. Two runs match when they have the same
episodes in the same order and, for every episode, the same success, action, decision,
collision and forced-decision counts, final state, and the same SPL, SoftSPL, path length,
DTG and final view-point distance (to 1e-9). Fields that exist in only one run (e.g. a new
report field) are ignored. Prints every difference, then one line, and exits 1 on any.
Standard library only.
"""
import json
import math
import os
import sys

EXACT = ["success", "called_stop", "actions", "decisions", "collisions", "forced_decisions",
         "final_state", "target_accepted", "object_category"]
CLOSE = ["spl", "soft_spl", "path_length", "dtg", "final_view_point_distance"]


def load(path):
    if os.path.isdir(path):
        path = os.path.join(path, "results.json")
    with open(path, encoding="utf-8") as f:
        return json.load(f)["episodes"]


def same_number(a, b):
    if a is None or b is None:
        return a is b
    if math.isinf(a) or math.isinf(b):
        return a == b
    return abs(a - b) <= 1e-9


def compare(before, after):
    diffs = []
    if [e["episode_id"] for e in before] != [e["episode_id"] for e in after]:
        return [f"different episodes: {len(before)} before, {len(after)} after, or another order"]
    for b, a in zip(before, after):
        for key in EXACT:
            if key in b and key in a and b[key] != a[key]:
                diffs.append(f"{b['episode_id']}: {key} {b[key]} -> {a[key]}")
        for key in CLOSE:
            if key in b and key in a and not same_number(b[key], a[key]):
                diffs.append(f"{b['episode_id']}: {key} {b[key]} -> {a[key]}")
    return diffs


def main(argv):
    if len(argv) != 3:
        print(__doc__)
        return 2
    before, after = load(argv[1]), load(argv[2])
    diffs = compare(before, after)
    for d in diffs:
        print(d)
    print(f"compare_bench_runs: {len(before)} episodes, {len(diffs)} difference(s)")
    return 1 if diffs else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
