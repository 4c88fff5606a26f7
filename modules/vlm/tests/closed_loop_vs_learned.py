#!/usr/bin/python3
"""The closed loop with the VLM selector against intentnav-serve (the shipped model behind the
chat-completions API) beside the learned selector running the same model in process, on the
same val episodes, compared episode by episode (sim/tools/compare_bench_runs.py's fields).

What crosses the wire is lossless here: the BEV and, with `ego_format: png`, the memory frames
travel as PNG, and the geometry as numbers, so the server sees what the in-process selector
sees and every episode must behave identically (with the default JPEG frames, 49 of 50 val
episodes do: docs/vlm.md).

Usage: closed_loop_vs_learned.py SIM TRAINING_DIR MODEL_DIR WORK_DIR [HOUSES]
(HOUSES val houses of 5 episodes each; 10 by default: 50 episodes). Standard library only."""
import json
import os
import subprocess
import sys



def start_server(training_dir, model_dir):
    env = dict(os.environ, PYTHONPATH=training_dir, PYTHONDONTWRITEBYTECODE="1")
    proc = subprocess.Popen([sys.executable, "-m", "intentnav_training.serve", "--model",
                             model_dir, "--port", "0"], stdout=subprocess.PIPE, env=env,
                            text=True)
    line = proc.stdout.readline()
    if "http://" not in line:
        proc.kill()
        raise SystemExit(f"intentnav-serve did not start: {line!r}")
    return proc, line[line.index("http://"):].strip()


def bench(sim, out, houses, *selector):
    cmd = [sim, "bench", "--split", "val", "--houses", str(houses), "--video-episodes", "0",
           "--out", out, *selector]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, timeout=1200)
    with open(os.path.join(out, "results.json"), encoding="utf-8") as f:
        return json.load(f)["episodes"]


def main(argv):
    if len(argv) not in (5, 6):
        print(__doc__)
        return 2
    sim, training_dir, model_dir, work = argv[1:5]
    houses = int(argv[5]) if len(argv) == 6 else 10
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                    "sim", "tools"))
    from compare_bench_runs import compare  # noqa: E402 (the repository's own checker)

    os.makedirs(work, exist_ok=True)
    server, endpoint = start_server(training_dir, model_dir)
    try:
        vlm = bench(sim, os.path.join(work, "vlm"), houses, "--selector", "vlm",
                    "--endpoint", endpoint, "--model", model_dir, "--module-option",
                    "ego_format=png")
    finally:
        server.kill()
        server.wait()
    learned = bench(sim, os.path.join(work, "learned"), houses, "--selector", "learned",
                    "--model", model_dir)
    identical = 0
    for lv, vv in zip(learned, vlm):
        diffs = compare([lv], [vv])
        identical += not diffs
        for d in diffs:
            print(d)
    n = len(learned)
    print(f"closed_loop_vs_learned: {identical} of {n} episodes identical "
          f"(decisions {sum(e['decisions'] for e in vlm)} vlm, "
          f"{sum(e['decisions'] for e in learned)} learned)")
    if n == 0 or len(vlm) != n:
        print("closed_loop_vs_learned: the runs have different episodes")
        return 1
    return 0 if identical == n else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
