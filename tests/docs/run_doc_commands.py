#!/usr/bin/python3
"""Runs the shell commands of a guide, as written, against a staging install (stdlib only).

Usage: run_doc_commands.py --build-dir DIR --work-dir DIR [--app FILE] GUIDE.md [GUIDE.md ...]

Which commands: every fenced block opened with ```sh that is immediately preceded by the
marker line

    <!-- doc-commands: run -->

(other ```sh blocks are illustrations and are not run). Each marked block is one shell
script: lines ending in a backslash continue, `#` comments are the shell's, and the blocks
of one guide run in order in one `bash -e -u -o pipefail` session, so `export`s carry over.
A guide with no marked block fails (a marker lost in an edit would otherwise pass silently).

The session runs in a fresh WORK_DIR holding:
  build   -> a symbolic link to the build tree (`cmake --install build ...` works as written);
  app.c   -> a copy of --app (default samples/c_consumer/main.c), the guides' example program;
and the environment PREFIX=WORK_DIR/staging, the install prefix the guides use as "$PREFIX".
PKG_CONFIG_PATH, LD_LIBRARY_PATH and friends are cleared: a guide must set what it needs.

To run another guide's commands (README.md), put the marker before its ```sh blocks and pass
it to this script (see the ctest in tests/docs/CMakeLists.txt).
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

MARKER = "<!-- doc-commands: run -->"


def marked_blocks(text):
    """The bodies of the ```sh blocks right after a marker line, in order."""
    lines = text.splitlines()
    blocks = []
    i = 0
    while i < len(lines):
        if lines[i].strip() == MARKER and i + 1 < len(lines) and re.match(r"\s*```sh\s*$", lines[i + 1]):
            j = i + 2
            body = []
            while j < len(lines) and not re.match(r"\s*```\s*$", lines[j]):
                body.append(lines[j])
                j += 1
            if j == len(lines):
                sys.exit(f"unterminated ```sh block after the marker at line {i + 1}")
            blocks.append((i + 1, "\n".join(body)))
            i = j
        i += 1
    return blocks


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build-dir", required=True)
    ap.add_argument("--work-dir", required=True)
    ap.add_argument("--app", default=None)
    ap.add_argument("guides", nargs="+")
    a = ap.parse_args()
    root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
    app = a.app or os.path.join(root, "samples", "c_consumer", "main.c")
    failures = 0
    for guide in a.guides:
        text = open(guide, encoding="utf-8").read()
        blocks = marked_blocks(text)
        name = os.path.basename(guide)
        if not blocks:
            print(f"{name}: no ```sh block marked with {MARKER}")
            failures += 1
            continue
        work = os.path.join(os.path.abspath(a.work_dir), re.sub(r"\W", "_", name))
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
        os.symlink(os.path.abspath(a.build_dir), os.path.join(work, "build"))
        shutil.copy(app, os.path.join(work, "app.c"))
        env = {k: v for k, v in os.environ.items()
               if k not in ("PKG_CONFIG_PATH", "LD_LIBRARY_PATH", "LIBRARY_PATH", "CPATH",
                            "C_INCLUDE_PATH", "CMAKE_PREFIX_PATH")}
        env["PREFIX"] = os.path.join(work, "staging")
        script = "\n".join(f"# --- {name}, block at line {line}\n{body}" for line, body in blocks)
        print(f"{name}: {len(blocks)} block(s), PREFIX={env['PREFIX']}")
        rc = subprocess.run(["bash", "-e", "-u", "-o", "pipefail", "-x", "-c", script], cwd=work,
                            env=env).returncode
        print(f"{name}: {'OK' if rc == 0 else f'FAILED (exit {rc})'}")
        failures += rc != 0
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
