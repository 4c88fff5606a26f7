"""An AgileX UGV v2 base written from the protocol manual (CAN 2.0B, 500 kbit/s, big-endian
fields), on python-can over an emulated slcan adapter, against the SDK's host program.

  agilex_peer.py HOST CONFIG SCENARIO     SCENARIO: latch | powercycle | bitrate750 | rate

latch: the base reports a fault, then an e-stop, then an RC override, and clears each by
itself; the host calls clear_fault some time after each. Motion must stay at zero from the
moment the base stopped until the host's clear_fault, and resume after it.
powercycle: the base is power-cycled while driving (counters restart at zero, standby);
the host's odometry must stay on the base's true pose and report the re-reference.
bitrate750: both ends asked for 750 kbit/s (python-can's S7) must talk.
Every scenario prints the mean 0x111 period the base saw (wall clock, informative).
"""

import math
import struct
import sys

from peer_common import Checks, Link, mean_period, run_host, run_session, state_at

TRACK = 0.5  # m, configs/platform/agilex_scout.yaml odometry_track_width
STANDBY, CAN_MODE, RC_MODE = 0, 1, 3
NORMAL, ESTOP, EXCEPTION = 0, 1, 2


class AgilexBase:
    def __init__(self, link):
        self.link = link
        self.mode = STANDBY
        self.vehicle = NORMAL
        self.error_bits = 0
        self.rc = False
        self.powered = True
        self.target = (0.0, 0.0)
        self.last_command = -1.0
        self.applied = (0.0, 0.0)
        self.left = self.right = 0.0  # m, 0x311 counters
        self.x = self.y = self.yaw = 0.0  # true pose
        self.counter = 0
        self.commands = []  # (t, linear m/s, angular rad/s) of every 0x111
        self.enable_requests = []

    def on_frame(self, msg, now):
        if msg.arbitration_id == 0x421 and len(msg.data) >= 1:
            self.enable_requests.append(now)
            if self.powered and msg.data[0] == 0x01 and not self.rc:
                self.mode = CAN_MODE
        elif msg.arbitration_id == 0x111 and len(msg.data) == 8:
            lin, ang, _, _ = struct.unpack(">hhhh", bytes(msg.data))
            self.commands.append((now, lin / 1000.0, ang / 1000.0))
            self.target = (lin / 1000.0, ang / 1000.0)
            self.last_command = now

    def step(self, now, dt):
        can_drive = (self.powered and self.mode == CAN_MODE and self.vehicle == NORMAL
                     and not self.rc and self.error_bits == 0)
        fresh = self.last_command >= 0 and now - self.last_command < 0.5  # watchdog
        self.applied = self.target if can_drive and fresh else (0.0, 0.0)
        v, w = self.applied
        dl, dr = (v - w * TRACK / 2) * dt, (v + w * TRACK / 2) * dt
        self.left += dl
        self.right += dr
        # Exact arc for the wheel travel, as the host integrates it.
        d, dyaw = (dl + dr) / 2, (dr - dl) / TRACK
        self.x += d * math.cos(self.yaw + dyaw / 2)
        self.y += d * math.sin(self.yaw + dyaw / 2)
        self.yaw += dyaw
        if not self.powered:
            return
        self.counter = (self.counter + 1) & 0xFF
        mode = RC_MODE if self.rc else self.mode
        self.link.send(0x211, struct.pack(">BBHHBB", self.vehicle, mode, 240, self.error_bits, 0,
                                          self.counter))
        self.link.send(0x221, struct.pack(">hhhh", round(v * 1000), round(w * 1000), 0, 0))
        self.link.send(0x311, struct.pack(">ii", round(self.left * 1000),
                                          round(self.right * 1000)))

    def power_off(self):
        self.powered = False
        self.mode = STANDBY
        self.target = (0.0, 0.0)

    def power_on(self):
        self.powered = True
        self.left = self.right = 0.0  # the counters restart at zero


def run(host, config, events, duration, vx, wz, clear_at=(), bitrate=500000):
    link = Link(bitrate)
    base = AgilexBase(link)
    proc = run_host(host, config, link.adapters.host_path, bitrate, duration, vx, wz, clear_at)
    fired = {}  # event index -> peer time it took effect

    def step(now):
        # Event times are on the host's clock, which starts about when its first 0x421
        # reaches the base (process start-up takes a while).
        host_now = now - base.enable_requests[0] if base.enable_requests else -1.0
        for i, (at, action) in enumerate(events):
            if host_now >= at and i not in fired:
                fired[i] = now
                action(base)
        base.step(now, 0.02)

    lines = run_session(link, proc, step, 0.02, base.on_frame)
    # Host clock t=0 is about when its first 0x421 reached the base.
    offset = base.enable_requests[0] if base.enable_requests else 0.0
    moving = [t for t, lin, _ in base.commands if lin != 0.0]
    if moving:
        stamps = [t for t, _, _ in base.commands if t >= moving[0] + 0.2]
        gaps = [b - a for a, b in zip(stamps, stamps[1:])]
        print(f"0x111 at the base: {len(base.commands)} frames, mean period "
              f"{1000 * mean_period(stamps):.2f} ms (max {1000 * max(gaps, default=0):.1f} ms) "
              f"over {stamps[-1] - stamps[0]:.2f} s (wall)")
    summary = [line for line in lines if "summary" in line]
    if summary:
        print(f"host: {summary[0]['commands_sent']} commands, {summary[0]['rate_hz']:.2f} Hz")
    base.fired = fired
    return base, lines, offset, link.adapters


def commands_between(base, t0, t1):
    return [(lin, ang) for t, lin, ang in base.commands if t0 <= t < t1]


def latch(host, config):
    checks = Checks("agilex latch")
    # (base sets it, base clears it, host clear_fault), host times shifted to peer time below.
    episodes = [("fault", 0.5, 0.7, 1.0), ("e-stop", 1.4, 1.55, 1.9),
                ("RC override", 2.3, 2.45, 2.8)]

    def setter(kind, on):
        def act(b):
            if kind == "fault":
                b.vehicle, b.error_bits = (EXCEPTION, 0x0100) if on else (NORMAL, 0)
            elif kind == "e-stop":
                b.vehicle = ESTOP if on else NORMAL
            else:
                b.rc = on
        return act

    events = []
    for kind, on, off, _ in episodes:
        events += [(on, setter(kind, True)), (off, setter(kind, False))]
    base, lines, offset, _ = run(host, config, events, 3.2, 0.3, 0.0,
                                 clear_at=[c for _, _, _, c in episodes])
    for n, (kind, on, off, clear) in enumerate(episodes):
        host_clear = clear + offset
        reported = base.fired.get(2 * n, on + offset)  # the 0x211 went out at this time
        held = commands_between(base, on + offset + 0.1, host_clear - 0.05)
        checks.expect(len(held) > 10 and all(c == (0.0, 0.0) for c in held),
                      f"{kind}: {len(held)} commands from the base's stop until clear_fault, "
                      f"{sum(c != (0.0, 0.0) for c in held)} of them non-zero (want none)")
        stop = min((t for t, lin, _ in base.commands if t >= reported and lin == 0.0),
                   default=None)
        if stop is not None:
            print(f"{kind}: first zero 0x111 {1000 * (stop - reported):.0f} ms after the base's "
                  "0x211 reported it (wall)")
        after = commands_between(base, host_clear + 0.15, host_clear + 0.35)
        checks.expect(any(lin > 0.05 for lin, _ in after),
                      f"{kind}: motion resumes after clear_fault")
    checks.finish()


def powercycle(host, config):
    checks = Checks("agilex power cycle")
    events = [(1.5, AgilexBase.power_off), (1.7, AgilexBase.power_on)]
    base, lines, _, _ = run(host, config, events, 3.2, 0.3, 0.3)
    final = [line for line in lines if "state" in line][-1]
    hx, hy = final["odom"][0], final["odom"][1]
    err = math.hypot(hx - base.x, hy - base.y)
    print(f"base pose ({base.x:.3f}, {base.y:.3f}), host odometry ({hx:.3f}, {hy:.3f})")
    checks.expect(math.hypot(base.x, base.y) > 0.4, "the base drove before and after the cycle")
    checks.expect(err < 0.05, f"host odometry within 0.05 m of the base's pose ({err:.3f} m)")
    checks.expect(final["rereferences"] >= 1, "the host reported the re-reference")
    checks.expect(final["state"] == "READY", "the host re-enabled the base")
    checks.finish()


def bitrate750(host, config):
    checks = Checks("agilex slcan S7")
    base, lines, _, adapters = run(host, config, [], 1.0, 0.2, 0.0, bitrate=750000)
    checks.expect(adapters.bitrate_code(0) == "7", f"host sent S{adapters.bitrate_code(0)}")
    checks.expect(adapters.bitrate_code(1) == "7", f"python-can sent S{adapters.bitrate_code(1)}")
    ready = state_at(lines, 1.0)
    checks.expect(ready is not None and ready["state"] == "READY", "the host enabled the base")
    checks.expect(any(lin > 0 for _, lin, _ in base.commands), "motion commands reached the base")
    checks.finish()


def rate(host, config):
    """10 s of steady motion: prints the command rate the base saw (not a ctest). HOST may
    be the wheeled_can sample, whose bring-up mode reports its achieved rate."""
    run(host, config, [], 10.0, 0.2, 0.0)


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    {"latch": latch, "powercycle": powercycle, "bitrate750": bitrate750, "rate": rate}[sys.argv[3]](
        sys.argv[1], sys.argv[2])
