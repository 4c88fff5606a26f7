"""intentnav.sim.Episode and intentnav.sim_dds against the C headers (struct layouts) and the
simulator's truth: a Unitree Go2 Move through intentnav.dds turns the episode's agent by
exactly wz * duration. Skipped without libintentnav-sim-dds (a build without Cyclone DDS)."""

import ctypes
import math
import os
import shutil
import subprocess
import tempfile
import unittest

try:
    import intentnav.dds as dds
    import intentnav.sim as sim
    import intentnav.sim_dds as sim_dds
except ImportError as e:  # no libintentnav-sim-dds in this build
    sim_dds = None
    _why = str(e)

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
TAG = f"intentnav-py-sim-{os.getpid()}"


@unittest.skipIf(sim_dds is None, "libintentnav-sim-dds missing")
class SimDdsLayoutTest(unittest.TestCase):
    def test_sizeof_and_offsets_match_the_headers(self):
        cc = shutil.which("cc") or shutil.which("gcc") or shutil.which("clang")
        if not cc:
            self.skipTest("no C compiler")
        with tempfile.TemporaryDirectory() as d:
            exe = os.path.join(d, "layout")
            subprocess.run([cc, "-std=c99", "-I", os.path.join(ROOT, "capi", "include"), "-I",
                            os.path.join(ROOT, "sim", "capi", "include"),
                            os.path.join(HERE, "sim_dds_struct_layout.c"), "-o", exe],
                           check=True, capture_output=True)
            lines = subprocess.run([exe], check=True, capture_output=True,
                                   text=True).stdout.splitlines()
        self.assertEqual(len(lines), 9)
        for line in lines:
            py, cname, size, *fs = line.split()
            module, name = py.split(":")
            st = getattr({"sim": sim, "sim_dds": sim_dds}[module], name)
            with self.subTest(struct=cname):
                self.assertEqual(ctypes.sizeof(st), int(size), cname)
                self.assertEqual([f.split("=")[0] for f in fs], [f[0] for f in st._fields_])
                for f in fs:
                    field, off = f.split("=")
                    self.assertEqual(getattr(st, field).offset, int(off), f"{cname}.{field}")


@unittest.skipIf(sim_dds is None, "libintentnav-sim-dds missing")
class SimUnitreeRobotTest(unittest.TestCase):
    def test_move_turns_the_agent_by_wz_times_duration(self):
        domain = dds.Domain.loopback(197, TAG)
        with dds.Unitree(dds.UnitreeConfig(domain=domain)) as client, \
                sim.Episode("val", 0, 1, width=64, height=48, profile=1) as episode, \
                sim_dds.SimUnitreeRobot(episode, sim_dds.SimUnitreeRobotConfig(
                    domain=domain)) as robot:
            client.wait_for_robot(10.0)
            robot.tick(1.0)
            s0 = episode.state()
            client.set_velocity(0.0, 0.0, 0.5, 1.0)
            client.tick(1.0)
            st = client.status()
            robot.wait_for_requests(st["velocity_sent"] + st["stops_sent"], 5.0)
            robot.tick(1.2)
            s1 = episode.state()
            self.assertEqual((s1["x"], s1["y"]), (s0["x"], s0["y"]))
            self.assertAlmostEqual(math.remainder(s1["yaw"] - s0["yaw"], 2 * math.pi), 0.1,
                                   places=9)
            self.assertEqual(robot.status()["move_requests"], 1)
            with self.assertRaises(Exception):
                robot.tick(1.1)  # time backwards
            self.assertEqual(episode.state()["actions"], s1["actions"])


if __name__ == "__main__":
    unittest.main()
