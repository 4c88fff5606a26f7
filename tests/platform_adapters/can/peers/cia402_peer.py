"""Two CANopen CiA 402 dual-channel velocity drives (ZLAC8015D-style: node 1 front FL/FR,
node 2 rear RL/RR) written from CiA 301 / CiA 402 and the drive manual, on python-can over
an emulated slcan adapter, against the SDK's host program.

  cia402_peer.py HOST CONFIG SCENARIO     SCENARIO: tpdo_silent

tpdo_silent: while the base drives, node 1 stops sending its TPDO1 (actual velocity) but
its heartbeat goes on. The host must fault and stop both drives within its feedback
timeout, and its odometry must not advance on the silent drive's last values.
Prints the mean RPDO1 period each drive saw (wall clock, informative).
"""

import math
import struct
import sys

from peer_common import Checks, Link, mean_period, run_host, run_session

WHEEL_RADIUS, K = 0.05, 0.5  # configs/platform/cia402_mecanum.yaml: r, lx + ly
SIGNS = (1, -1, 1, -1)  # FL FR RL RR motor mounting
SW_SWITCH_ON_DISABLED, SW_READY, SW_SWITCHED_ON, SW_ENABLED = 0x0040, 0x0021, 0x0023, 0x0027
NMT_STATE = {"preop": 0x7F, "operational": 0x05, "stopped": 0x04}


class Drive:
    def __init__(self, link, node):
        self.link, self.node = link, node
        self.nmt = "preop"
        self.sw = SW_SWITCH_ON_DISABLED
        self.od = {}
        self.target = [0, 0]  # rpm, channels 1 and 2
        self.rpdos = []  # (t, ch1, ch2)
        self.tpdo_silent = False
        self.next_heartbeat = self.next_tpdo = 0.0
        link.send(0x700 + node, [0x00])  # boot-up

    def reply_sdo(self, data):
        self.link.send(0x580 + self.node, data)

    def on_sdo(self, d):
        cs, index, sub = d[0], d[1] | d[2] << 8, d[3]
        value = struct.unpack("<I", bytes(d[4:8]))[0]
        if cs in (0x2F, 0x2B, 0x27, 0x23):  # expedited write of 1 / 2 / 3 / 4 bytes
            size = {0x2F: 1, 0x2B: 2, 0x27: 3, 0x23: 4}[cs]
            value &= (1 << (8 * size)) - 1
            self.od[(index, sub)] = value
            if index == 0x6040:
                self.controlword(value)
            self.reply_sdo([0x60, d[1], d[2], sub, 0, 0, 0, 0])
        elif cs == 0x40:  # upload (read)
            if index == 0x6041:
                value, code = self.sw, 0x4B
            elif index == 0x603F:
                value, code = 0, 0x4B
            else:
                value, code = self.od.get((index, sub), 0), 0x43
            self.reply_sdo([code, d[1], d[2], sub] + list(struct.pack("<I", value)))

    def controlword(self, cw):
        if cw & 0x80:
            self.sw = SW_SWITCH_ON_DISABLED
        elif cw & 0x0F == 0x06:
            self.sw = SW_READY
        elif cw & 0x0F == 0x07:
            self.sw = SW_SWITCHED_ON
        elif cw & 0x0F == 0x0F and self.sw in (SW_SWITCHED_ON, SW_ENABLED):
            self.sw = SW_ENABLED
        if self.sw != SW_ENABLED:
            self.target = [0, 0]

    def on_nmt(self, cmd):
        if cmd == 0x01:
            self.nmt = "operational"
        elif cmd == 0x02:
            self.nmt = "stopped"
        elif cmd == 0x80:
            self.nmt = "preop"
        elif cmd in (0x81, 0x82):
            self.nmt = "preop"
            self.link.send(0x700 + self.node, [0x00])

    def on_rpdo(self, d, now):
        ch1, ch2 = struct.unpack("<ii", bytes(d[:8]))
        self.rpdos.append((now, ch1, ch2))
        if self.nmt == "operational" and self.sw == SW_ENABLED:
            self.target = [ch1, ch2]

    def actual(self):
        return self.target if self.nmt == "operational" and self.sw == SW_ENABLED else [0, 0]

    def step(self, now):
        hb_ms = self.od.get((0x1017, 0), 0)
        if hb_ms and now >= self.next_heartbeat:
            self.next_heartbeat = now + hb_ms / 1000.0
            self.link.send(0x700 + self.node, [NMT_STATE[self.nmt]])
        cob = self.od.get((0x1800, 1), 0x180 + self.node)
        period = self.od.get((0x1800, 5), 20) / 1000.0
        if (self.nmt == "operational" and not cob & 0x80000000 and not self.tpdo_silent
                and now >= self.next_tpdo):
            self.next_tpdo = now + period
            a = self.actual()
            self.link.send(0x180 + self.node, struct.pack("<ii", a[0] * 10, a[1] * 10))


class Base:
    def __init__(self, link):
        self.drives = {1: Drive(link, 1), 2: Drive(link, 2)}
        self.x = self.y = self.yaw = 0.0

    def on_frame(self, msg, now):
        i, d = msg.arbitration_id, list(msg.data)
        if i == 0x000 and len(d) == 2:
            for node, drive in self.drives.items():
                if d[1] in (0, node):
                    drive.on_nmt(d[0])
        elif 0x601 <= i <= 0x602 and len(d) == 8:
            self.drives[i - 0x600].on_sdo(d)
        elif 0x201 <= i <= 0x202 and len(d) == 8:
            self.drives[i - 0x200].on_rpdo(d, now)

    def step(self, now, dt):
        rpm = self.drives[1].actual() + self.drives[2].actual()  # FL FR RL RR
        w = [s * r * 2 * math.pi / 60 for s, r in zip(SIGNS, rpm)]
        vx = WHEEL_RADIUS / 4 * (w[0] + w[1] + w[2] + w[3])
        vy = WHEEL_RADIUS / 4 * (-w[0] + w[1] + w[2] - w[3])
        wz = WHEEL_RADIUS / (4 * K) * (-w[0] + w[1] - w[2] + w[3])
        self.x += (vx * math.cos(self.yaw) - vy * math.sin(self.yaw)) * dt
        self.y += (vx * math.sin(self.yaw) + vy * math.cos(self.yaw)) * dt
        self.yaw += wz * dt
        for d in self.drives.values():
            d.step(now)


def tpdo_silent(host, config):
    checks = Checks("cia402 silent TPDO")
    link = Link()
    base = Base(link)
    # Node 1 goes silent once the base has driven 8 cm (not at a fixed time: on a loaded
    # machine the enable chain may take longer than usual, and the base must be driving).
    duration = 4.0
    silence = {"at": None}
    proc = run_host(host, config, link.adapters.host_path, 500000, duration, 0.2, 0.0)

    def step(now):
        if silence["at"] is None and base.x > 0.08:
            silence["at"] = now
            base.drives[1].tpdo_silent = True
        base.step(now, 0.01)

    lines = run_session(link, proc, step, 0.01, base.on_frame)
    if silence["at"] is None:
        checks.expect(False, "the base drove 8 cm before the host's run ended")
        return checks.finish()
    silent_at = silence["at"]
    for node, drive in base.drives.items():
        moving = [t for t, a, b in drive.rpdos if a or b]
        stamps = [t for t, _, _ in drive.rpdos if moving and moving[0] + 0.2 <= t < silent_at]
        if len(stamps) > 1:
            print(f"RPDO1 at node {node}: mean period {1000 * mean_period(stamps):.2f} ms over "
                  f"{stamps[-1] - stamps[0]:.2f} s (wall)")
    stops = [min((t for t, a, b in d.rpdos if t >= silent_at and not a and not b), default=None)
             for d in base.drives.values()]
    if all(t is not None for t in stops):
        print(f"first zero RPDO1 {1000 * (max(stops) - silent_at):.0f} ms after node 1's TPDO "
              "went silent (wall)")
    for node, drive in base.drives.items():
        late = [(a, b) for t, a, b in drive.rpdos if t >= silent_at + 0.25]
        moving = sum(1 for a, b in late if a or b)
        checks.expect(len(late) > 10 and moving == 0,
                      f"node {node}: {moving} of {len(late)} RPDOs from 0.25 s after the silence "
                      "command motion (want none)")
    states = [line for line in lines if "state" in line]
    final = states[-1]
    checks.expect(final["state"] == "FAULT", f"host reports the drive fault ({final['state']})")
    # Host clock: the fault is at most ~0.3 s after silent_at; from then on odometry holds.
    after = [s for s in states if s["t"] >= silent_at + 0.5]
    if after:
        drift = math.hypot(final["odom"][0] - after[0]["odom"][0],
                           final["odom"][1] - after[0]["odom"][1])
        checks.expect(drift < 0.005, f"host odometry holds while stopped ({drift:.3f} m)")
    err = math.hypot(final["odom"][0] - base.x, final["odom"][1] - base.y)
    print(f"base pose ({base.x:.3f}, {base.y:.3f}), host odometry "
          f"({final['odom'][0]:.3f}, {final['odom'][1]:.3f})")
    checks.expect(err < 0.05, f"host odometry within 0.05 m of the base's pose ({err:.3f} m)")
    checks.finish()


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    {"tpdo_silent": tpdo_silent}[sys.argv[3]](sys.argv[1], sys.argv[2])
