"""Shared plumbing of the independent-peer tests: the emulated adapter pair, a python-can
bus on the peer's side, the SDK host program, and a periodic scheduler for the peer.

The peers are written from the vendors' protocol documents (see
docs/adapters.md, "Testing against independent peers"), not from the SDK's codecs.
"""

import json
import os
import subprocess
import sys
import threading
import time

import can

from slcan_adapter import SlcanAdapterPair


class Link:
    """SDK host <-> emulated adapters <-> python-can slcan bus (the peer's side)."""

    def __init__(self, bitrate=500000):
        self.adapters = SlcanAdapterPair()
        self.bus = can.Bus(interface="slcan", channel=self.adapters.peer_path, bitrate=bitrate,
                           sleep_after_open=0)
        self.lock = threading.Lock()

    def send(self, arbitration_id, data):
        with self.lock:
            self.bus.send(can.Message(arbitration_id=arbitration_id, data=bytes(data),
                                      is_extended_id=False))

    def close(self):
        self.bus.shutdown()
        self.adapters.close()


def run_host(host, config, device, bitrate, duration, vx, wz, clear_at=()):
    """Starts the SDK host program; returns the Popen (stdout: JSON lines). The wheeled_can
    sample's bring-up mode may stand in for it (its output is then only printed)."""
    if os.path.basename(host).startswith("intentnav_wheeled_can"):
        args = [host, "--robot", "--base-config", config, "--slcan-device", device, "--bitrate",
                str(bitrate), "--duration", str(duration), "--test-vx", str(vx), "--test-wz",
                str(wz)]
    else:
        args = [host, config, device, str(bitrate), str(duration), str(vx), str(wz)]
        args += [str(t) for t in clear_at]
    return subprocess.Popen(args, stdout=subprocess.PIPE, text=True)


def host_lines(proc, timeout):
    out, _ = proc.communicate(timeout=timeout)
    for line in out.splitlines():
        if not line.startswith("{"):
            print("host: " + line)
    lines = [json.loads(line) for line in out.splitlines() if line.startswith("{")]
    for line in lines:
        if "error" in line:
            raise SystemExit("host failed: " + line["error"])
    return lines


def state_at(lines, t):
    """The newest periodic host state at or before t (host clock)."""
    best = None
    for line in lines:
        if "state" in line and line["t"] <= t:
            best = line
    return best


def run_peer(link, proc, step, period, on_frame):
    """Calls on_frame(msg, now) for every received frame and step(now) every period until
    the host program exits (now: seconds of wall time since the peer started)."""
    t0 = time.monotonic()
    next_step = 0.0
    while proc.poll() is None:
        now = time.monotonic() - t0
        if now >= next_step:
            step(now)
            next_step += period
        msg = link.bus.recv(timeout=max(0.0, min(0.002, next_step - now)))
        if msg is not None:
            on_frame(msg, time.monotonic() - t0)


def run_session(link, proc, step, period, on_frame):
    """Runs the peer for as long as the host runs, then returns the host's JSON lines; the
    host process and the link are closed whatever happens."""
    try:
        run_peer(link, proc, step, period, on_frame)
        return host_lines(proc, timeout=10)
    finally:
        proc.kill()
        link.close()


def mean_period(stamps):
    if len(stamps) < 2:
        return float("nan")
    return (stamps[-1] - stamps[0]) / (len(stamps) - 1)


class Checks:
    def __init__(self, name):
        self.name = name
        self.failures = []

    def expect(self, cond, what):
        print(("ok   " if cond else "FAIL ") + what)
        if not cond:
            self.failures.append(what)

    def finish(self):
        if self.failures:
            print(f"{self.name}: {len(self.failures)} check(s) failed")
            sys.exit(1)
        print(f"{self.name}: all checks passed")
