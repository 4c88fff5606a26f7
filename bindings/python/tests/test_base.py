"""BaseController on the simulator's base (a transport plug-in from libintentnav-sim): enable,
limits, watchdog, e-stop, faults."""

import math
import unittest

import intentnav
from intentnav import BaseState, BaseStop, SimCondition

PERIOD = 1.0 / 50.0  # default command_rate
TICK = 0.01


class BaseTest(unittest.TestCase):
    def setUp(self):
        self.base = intentnav.BaseController.simulated()
        self.now = 0.0

    def tearDown(self):
        self.base.close()

    def run_for(self, seconds, vx=None, wz=0.0):
        for _ in range(int(round(seconds / TICK))):
            self.now += TICK
            if vx is not None:
                self.base.set_velocity(vx, 0.0, wz, self.now)
            self.base.tick(self.now)

    def test_config_defaults_are_the_c_defaults(self):
        c = intentnav.BaseConfig()
        self.assertEqual(c.transport, "socketcan:can0")
        self.assertEqual(c.protocol, intentnav.BaseProtocol.AGILEX)
        self.assertEqual((c.max_vx, c.max_vy, c.max_wz), (0.5, 0.0, 1.0))
        self.assertEqual((c.max_ax, c.max_ay, c.max_aw), (1.0, 1.0, 2.0))
        self.assertEqual(c.command_rate, 50.0)
        self.assertEqual((c.command_timeout, c.pose_timeout, c.feedback_timeout), (0.3, 0.3, 0.3))
        self.assertEqual(c.slcan_bitrate, 500000)

    def test_bad_config_raises_with_message(self):
        with self.assertRaises(intentnav.InvalidArgument) as cm:
            intentnav.BaseController(intentnav.BaseConfig(transport="carrier-pigeon"))
        self.assertIn("carrier-pigeon", cm.exception.message)
        with self.assertRaises(intentnav.InvalidArgument) as cm:
            intentnav.BaseController(intentnav.BaseConfig(max_vx=-1.0))
        self.assertIn("max_vx", cm.exception.message)
        with self.assertRaises(intentnav.InvalidArgument):  # "sim" left the library in 1.0
            intentnav.BaseController(intentnav.BaseConfig(transport="sim"))
        with self.assertRaises(intentnav.IntentNavError):
            intentnav.BaseController(intentnav.BaseConfig(transport="socketcan:intentnav-no-such-if"))

    def test_handle_errors(self):
        with self.assertRaises(intentnav.NonFinite) as cm:
            self.base.set_velocity(math.nan, 0, 0, 0.0)
        self.assertIn("not finite", cm.exception.message)
        self.base.tick(1.0)
        with self.assertRaises(intentnav.TimeBackwards):
            self.base.tick(0.5)
        with self.assertRaises(intentnav.InvalidArgument) as cm:
            self.base.sim_set(99, True)
        self.assertIn("99", cm.exception.message)

    def test_sim_calls_need_a_simulated_base(self):
        from intentnav.sim import SimulatedBase
        with SimulatedBase() as sim:
            with intentnav.BaseController(transport=sim) as base:
                with self.assertRaises(intentnav.NotReady):  # sim not attached: pass-through only
                    base.sim_velocity()
                base.enable(0.0)
                base.tick(0.01)
                self.assertGreater(base.status().bus_tx_frames, 0)
            self.assertEqual(sim.velocity(), (0.0, 0.0, 0.0))

    def test_enable_limits_watchdog_estop(self):
        self.base.enable(self.now)
        self.run_for(0.1)
        st = self.base.status()
        self.assertEqual(st.state, BaseState.READY)
        self.assertEqual(st.stop, BaseStop.IDLE)

        # Limits: 2 m/s and 3 rad/s requested; 0.5 and 1.0 allowed (after the ramps).
        self.run_for(1.5, vx=2.0, wz=3.0)
        st = self.base.status()
        self.assertEqual(st.stop, BaseStop.NONE)
        self.assertAlmostEqual(st.commanded_vx, 0.5, places=9)
        self.assertAlmostEqual(st.commanded_wz, 1.0, places=9)
        vx, vy, wz = self.base.sim_velocity()
        self.assertAlmostEqual(vx, 0.5, delta=1e-3)
        self.assertAlmostEqual(wz, 1.0, delta=1e-3)
        self.assertGreater(st.odometry_x, 0.2)
        self.assertGreater(st.commands_sent, 60)

        # Commands cease: zero within 0.3 s + one command period (+ one tick).
        last_command = self.now
        self.run_for(0.5)
        st = self.base.status()
        self.assertEqual(st.stop, BaseStop.COMMAND_STALE)
        self.assertEqual(st.watchdog_trips, 1)
        self.assertGreater(st.last_trip_time - last_command, 0.3 - 1e-9)
        self.assertLessEqual(st.last_trip_time - last_command, 0.3 + PERIOD + TICK + 1e-9)
        self.assertEqual((st.commanded_vx, st.commanded_wz), (0.0, 0.0))

        # E-stop latches through fresh commands until released.
        self.run_for(0.3, vx=0.3)
        self.base.estop(True, self.now)
        self.run_for(0.3, vx=0.3)
        st = self.base.status()
        self.assertEqual(st.stop, BaseStop.ESTOP)
        self.assertEqual(st.commanded_vx, 0.0)
        self.assertEqual(self.base.sim_velocity()[0], 0.0)
        self.base.estop(False, self.now)
        self.run_for(0.5, vx=0.3)
        self.assertEqual(self.base.status().stop, BaseStop.NONE)

        # A motor-driver fault: FAULT naming it, cleared on request.
        self.base.sim_set(SimCondition.FAULT, True)
        self.run_for(0.1, vx=0.3)
        st = self.base.status()
        self.assertEqual(st.state, BaseState.FAULT)
        self.assertEqual(st.stop, BaseStop.DRIVER_NOT_READY)
        self.assertIn("motor_driver", st.fault)
        self.base.clear_fault(self.now)
        self.run_for(0.2, vx=0.3)
        self.assertEqual(self.base.status().state, BaseState.READY)

    def test_follow_navigator(self):
        with intentnav.Navigator() as nav:
            self.base.follow(nav)
            with self.assertRaises(intentnav.NotReady):
                self.base.set_velocity(0.1, 0, 0, 0.0)
            self.base.enable(0.0)
            nav.push_pose(0.0, (1.0, 2.0, 0.0), (1, 0, 0, 0))
            nav.set_goal("chair")
            now = 0.0
            for _ in range(20):
                now += TICK
                u = nav.update(now)
                self.base.set_update(u, now)
                self.base.set_pose(1.0, 2.0, 0.0, now)
                self.base.tick(now)
            self.assertEqual(self.base.status().state, BaseState.READY)
            with self.assertRaises(intentnav.NonFinite):
                self.base.set_pose(math.nan, 0, 0, now)
        self.assertTrue(self.base.closed)  # closed with the navigator it followed


class FromFileTest(unittest.TestCase):
    @unittest.skipUnless(intentnav._native.HAS_BASE_CREATE_FROM_FILE,
                         "library without intentnav_base_create_from_file")
    def test_from_file(self):
        import os
        import tempfile
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "base.yaml")
            with open(p, "w") as f:
                f.write("base:\n  protocol: cia402\n  transport: sim\n"
                        "  limits: {max_vx: 0.4, max_vy: 0.2}\n"
                        "  cia402: {wheel_signs: [1, -1, 1, -1], heartbeat_period_ms: 50}\n")
            with intentnav.BaseController.simulated(path=p) as base:
                now = 0.0
                base.enable(now)
                for _ in range(100):
                    now += TICK
                    base.tick(now)
                    if base.status().state == BaseState.READY:
                        break
                for _ in range(200):
                    now += TICK
                    base.set_velocity(1.0, 0.0, 0.0, now)
                    base.tick(now)
                st = base.status()
                self.assertEqual(st.state, BaseState.READY)
                self.assertAlmostEqual(st.commanded_vx, 0.4, places=9)  # the file's limit
            with open(p, "w") as f:
                f.write("base:\n  limits: {max_speed: 1}\n")
            with self.assertRaises(intentnav.ConfigUnknownKey) as cm:
                intentnav.BaseController.from_file(p)
            self.assertIn("base.limits.max_speed", cm.exception.message)
            with self.assertRaises(intentnav.IoError):
                intentnav.BaseController.from_file(os.path.join(d, "missing.yaml"))


class LogCallbackTest(unittest.TestCase):
    def test_log_reaches_python(self):
        got = []
        intentnav.set_log_callback(lambda level, msg: got.append((level, msg)),
                                   intentnav.LogLevel.DEBUG)
        try:
            with intentnav.BaseController.simulated() as base:
                base.enable(0.0)
                now = 0.0
                for _ in range(50):
                    now += TICK
                    base.tick(now)
        finally:
            intentnav.set_log_callback(None)
        self.assertTrue(got)
        with self.assertRaises(intentnav.InvalidArgument):
            intentnav.set_log_callback(lambda level, msg: None, 9)


if __name__ == "__main__":
    unittest.main()
