#!/usr/bin/python3
"""Compiles and runs the README's minimal C program, as a newcomer would paste it.

Usage: check_readme_c_example.py <repository root> <C compiler> <libintentnav.so> <work dir>

The first ```c block of README.md is written to a file, compiled as C99 with -Wall -Wpedantic -Werror
against capi/include, linked with the given shared library, and run from the repository root
(it loads configs/habitat_sim.yaml). Fails when there is no such block, when it does not
compile, or when it does not exit 0 or prints no waypoint line.
"""
import os
import re
import subprocess
import sys


def main(argv):
    root, cc, library, work = argv[1:5]
    with open(os.path.join(root, "README.md"), encoding="utf-8") as f:
        m = re.search(r"^```c\n(.*?)^```", f.read(), re.S | re.M)
    if not m:
        print("README.md has no ```c block")
        return 1
    os.makedirs(work, exist_ok=True)
    source = os.path.join(work, "readme_example.c")
    with open(source, "w", encoding="utf-8") as f:
        f.write(m.group(1))
    exe = os.path.join(work, "readme_example")
    libdir = os.path.dirname(os.path.abspath(library))
    build = [cc, "-std=c99", "-Wall", "-Wpedantic", "-Werror", "-I", os.path.join(root, "capi", "include"),
             source, "-o", exe, library, f"-Wl,-rpath,{libdir}", "-lm"]
    r = subprocess.run(build, capture_output=True, text=True)
    if r.returncode != 0:
        print("the README's C program does not compile:\n" + r.stdout + r.stderr)
        return 1
    r = subprocess.run([exe], cwd=root, capture_output=True, text=True, timeout=60)
    print(r.stdout + r.stderr)
    if r.returncode != 0:
        print(f"the README's C program exited {r.returncode}")
        return 1
    if "go to (" not in r.stdout:
        print("the README's C program printed no waypoint")
        return 1
    print("check_readme_c_example: compiled and ran")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
