"""intentnav.dds against independent peers in other processes over loopback (the C tests'
peer, tests/capi/dds/capi_dds_peer): the waypoint on the wire byte for byte, the Unitree
stream and its watchdog measured on the robot's side, strict configuration. Skipped when
libintentnav-dds or the peer is not available (a build without Cyclone DDS)."""

import ctypes
import os
import shutil
import subprocess
import tempfile
import time
import unittest

try:
    import intentnav.dds as dds
except ImportError as e:  # no libintentnav-dds in this build
    dds = None
    _why = str(e)

import intentnav

PEER = os.environ.get("INTENTNAV_CAPI_DDS_PEER", "")
HERE = os.path.dirname(os.path.abspath(__file__))
INCLUDE = os.path.normpath(os.path.join(HERE, "..", "..", "..", "capi", "include"))


@unittest.skipIf(dds is None, "libintentnav-dds missing")
class DdsLayoutTest(unittest.TestCase):
    def test_sizeof_and_offsets_match_the_header(self):
        cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
        if not cc:
            self.skipTest("no C compiler")
        with tempfile.TemporaryDirectory() as d:
            exe = os.path.join(d, "layout")
            subprocess.run([cc, "-std=c99", "-I", INCLUDE, os.path.join(HERE, "dds_struct_layout.c"),
                            "-o", exe], check=True, capture_output=True)
            lines = subprocess.run([exe], check=True, capture_output=True,
                                   text=True).stdout.splitlines()
        self.assertEqual(len(lines), 8)
        for line in lines:
            py, cname, size, *fs = line.split()
            st = getattr(dds, py)
            with self.subTest(struct=cname):
                self.assertEqual(ctypes.sizeof(st), int(size), cname)
                self.assertEqual([f.split("=")[0] for f in fs], [f[0] for f in st._fields_])
                for f in fs:
                    name, off = f.split("=")
                    self.assertEqual(getattr(st, name).offset, int(off), f"{cname}.{name}")
TAG = f"intentnav-py-{os.getpid()}"


@unittest.skipIf(dds is None or not os.path.exists(PEER), "libintentnav-dds or its peer missing")
class DdsTest(unittest.TestCase):
    def peer(self, *args):
        p = subprocess.Popen([PEER, *map(str, args)], stdout=subprocess.PIPE, text=True)
        self.assertEqual(p.stdout.readline().strip(), "ready")
        return p

    def test_config_errors_name_the_key(self):
        with self.assertRaises(intentnav.ConfigUnknownKey) as e:
            dds.Ros2Waypoints.from_yaml("ros2_waypoints: {frame: map}\n")
        self.assertIn("'ros2_waypoints.frame'", e.exception.message)
        with self.assertRaises(intentnav.ConfigInvalidValue) as e:
            dds.Unitree.from_yaml("unitree: {watchdog_s: -1}\n")
        self.assertIn("unitree.watchdog_s", e.exception.message)
        with self.assertRaises(intentnav.InvalidArgument) as e:
            dds.Ros2Odometry(dds.Ros2OdometryConfig(domain=dds.Domain.loopback(186, TAG),
                                                    topic="odom"))
        self.assertIn("ros2_odometry.topic", e.exception.message)
        with self.assertRaises(intentnav.ConfigFileRejected):
            dds.Unitree.from_file("/dev/zero")

    def test_waypoint_on_the_wire(self):
        p = self.peer("listen", 187, TAG, 20, 1)
        with dds.Ros2Waypoints(dds.Ros2WaypointsConfig(domain=dds.Domain.loopback(187, TAG))) as w:
            deadline = time.monotonic() + 10
            while w.status()["waypoint_subscribers"] == 0 and time.monotonic() < deadline:
                time.sleep(0.01)
            w.publish(1.5, -2.25, 0.0, 12.5)
            with self.assertRaises(intentnav.TimeBackwards):
                w.publish(1.0, 1.0, 0.0, 1.0)
            line = p.stdout.readline().strip()
        self.assertEqual(p.wait(), 0)
        p.stdout.close()
        self.assertEqual(line, "rt/way_point 000100000c0000000065cd1d040000006d617000000000000000"
                               "f83f00000000000002c00000000000000000")

    def test_unitree_watchdog_stops_within_the_deadline(self):
        p = self.peer("unitree", 188, TAG, "go2", 3)
        config = dds.UnitreeConfig(domain=dds.Domain.loopback(188, TAG))
        with dds.Unitree(config) as robot:
            robot.wait_for_robot(10.0)
            end = time.monotonic() + 0.3
            while time.monotonic() < end:
                now = time.monotonic()
                robot.set_velocity(0.25, 0.0, 0.0, now)
                robot.tick(now)
                time.sleep(0.01)
            last = robot.status()["last_command_time"]
            while time.monotonic() < last + 0.5:
                robot.tick(time.monotonic())
                time.sleep(0.01)
            st = robot.status()
            self.assertEqual(st["stop"], dds.UnitreeStop.COMMAND_STALE)
            self.assertEqual(st["watchdog_trips"], 1)
            with self.assertRaises(intentnav.NonFinite):
                robot.set_velocity(float("nan"), 0.0, 0.0, time.monotonic())
        out, _ = p.communicate()
        self.assertEqual(p.returncode, 0)
        requests = [l.split(" ", 3) for l in out.splitlines() if l.startswith("request ")]
        moves = [r for r in requests if r[1] == "1008"]
        stops = [r for r in requests if r[1] == "1003" and float(r[2]) > last]
        self.assertTrue(moves and moves[0][3] == '{"x":0.25,"y":0.0,"z":0.0}')
        self.assertTrue(stops)
        self.assertGreater(float(stops[0][2]) - last, 0.3)
        self.assertLess(float(stops[0][2]) - last, 0.4)


if __name__ == "__main__":
    unittest.main()
