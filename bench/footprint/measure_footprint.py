#!/usr/bin/env python3
"""The installed core's footprint, measured as a vendor would see it.

Installs BUILD_DIR into a fresh staging prefix (cmake --install), builds footprint_probe.c
against that prefix only (cc -I.../include -L.../lib -lintentnav), then reports:
  - the dependency closure of libintentnav.so (ldd lines; budget: at most 40), and whether
    libtorch, Cyclone DDS, GDAL or OpenCV's imgcodecs are in it;
  - the median wall time of whole probe runs (process start, dynamic loading, create from
    configs/habitat_sim.yaml, one depth frame, destroy; budget: at most 100 ms) and the
    largest peak resident set of those runs (budget: under 40 MB);
  - whether the probe runs clean under valgrind (memcheck, --error-exitcode).
Usage: measure_footprint.py BUILD_DIR [--runs N] [--no-valgrind]
"""
import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
HEAVY = ("libtorch", "libddsc", "libgdal", "libopencv_imgcodecs", "libhwy")


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, **kw)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("build_dir")
    ap.add_argument("--runs", type=int, default=21)
    ap.add_argument("--no-valgrind", action="store_true")
    args = ap.parse_args()

    stage = tempfile.mkdtemp(prefix="intentnav-footprint-")
    try:
        prefix = os.path.join(stage, "usr")
        print(f"footprint: installing {args.build_dir} into {prefix}", flush=True)
        run(["cmake", "--install", args.build_dir, "--prefix", prefix])
        libdir = os.path.join(prefix, "lib")
        lib = os.path.join(libdir, "libintentnav.so.1")
        probe = os.path.join(stage, "footprint_probe")
        run(["cc", "-std=c99", "-O2", "-Wall", "-Werror", "-I" + os.path.join(prefix, "include"),
             os.path.join(HERE, "footprint_probe.c"), "-L" + libdir, "-lintentnav",
             "-Wl,-rpath," + libdir, "-o", probe])
        config = os.path.join(prefix, "share", "intentnav", "configs", "habitat_sim.yaml")

        ldd = run(["ldd", lib]).stdout.splitlines()
        print(f"libintentnav.so closure: {len(ldd)} libraries (ldd lines; budget <= 40)")
        for name in HEAVY:
            hits = [l.split()[0] for l in ldd if name in l]
            print(f"  {name}: {'yes ' + ' '.join(hits) if hits else 'no'}")

        walls, rss = [], []
        for i in range(args.runs):
            t0 = time.perf_counter()
            # GNU time reports this one run's peak RSS (KiB).
            out = subprocess.run(["/usr/bin/time", "-f", "%M", probe, config], check=True,
                                 capture_output=True, text=True)
            walls.append((time.perf_counter() - t0) * 1000.0)
            rss.append(int(out.stderr.strip().splitlines()[-1]) / 1024.0)
            print(f"\r  probe run {i + 1}/{args.runs}", end="", flush=True)
        print()
        print(f"probe wall time: median {statistics.median(walls):.1f} ms "
              f"(min {min(walls):.1f}, max {max(walls):.1f}, {args.runs} runs; budget <= 100 ms)")
        print(f"probe peak RSS: median {statistics.median(rss):.1f} MB, max {max(rss):.1f} MB "
              f"(budget < 40 MB)")

        if not args.no_valgrind and shutil.which("valgrind"):
            vg = subprocess.run(["valgrind", "--error-exitcode=3", "--leak-check=full",
                                 "--errors-for-leak-kinds=definite", probe, config],
                                capture_output=True, text=True)
            summary = [l for l in vg.stderr.splitlines() if "ERROR SUMMARY" in l]
            print(f"valgrind: exit {vg.returncode}; "
                  f"{summary[-1].split('==')[-1].strip() if summary else vg.stderr[-300:]}")
            if vg.returncode != 0:
                return 1
        return 0
    finally:
        shutil.rmtree(stage, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
