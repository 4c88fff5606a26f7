"""Every non-OK status raises its exception class with name and message."""

import math
import os
import tempfile
import unittest

import numpy as np

import intentnav
from intentnav import errors


class ErrorsTest(unittest.TestCase):
    def test_classes_cover_every_status(self):
        for code in range(1, 26):
            cls = intentnav.ERROR_CLASSES[code]
            self.assertTrue(issubclass(cls, intentnav.IntentNavError))
            self.assertEqual(cls.status, code)
            self.assertNotEqual(cls.name, "UNKNOWN_STATUS")
        self.assertIs(errors.error_for(7).__class__, intentnav.TimeBackwards)
        e = errors.error_for(999, "x")
        self.assertIs(type(e), intentnav.IntentNavError)
        self.assertEqual(e.name, "UNKNOWN_STATUS")

    def test_unknown_config_key_names_the_key(self):
        with self.assertRaises(intentnav.ConfigUnknownKey) as cm:
            intentnav.Navigator("map:\n  resolutoin: 0.05\n")
        e = cm.exception
        self.assertEqual((e.status, e.name), (10, "CONFIG_UNKNOWN_KEY"))
        self.assertIn("resolutoin", e.message)
        self.assertIn("resolutoin", str(e))

    def test_bad_yaml_and_bad_value(self):
        with self.assertRaises(intentnav.ConfigParse):
            intentnav.Navigator("map: [unclosed")
        with self.assertRaises(intentnav.ConfigInvalidValue) as cm:
            intentnav.Navigator("map:\n  resolution: -1\n")
        self.assertIn("resolution", cm.exception.message)

    def test_from_file(self):
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "c.yaml")
            with open(p, "w") as f:
                f.write("map:\n  resolution: 0.1\n")
            with intentnav.Navigator.from_file(p) as nav:
                nav.push_pose(0.0, (0, 0, 0), (1, 0, 0, 0))
                self.assertAlmostEqual(nav.get_window().resolution, 0.1)
            with self.assertRaises(intentnav.IoError):
                intentnav.Navigator.from_file(os.path.join(d, "missing.yaml"))

    def test_navigator_errors(self):
        with intentnav.Navigator() as nav:
            with self.assertRaises(intentnav.NotReady) as cm:
                nav.get_window()
            self.assertTrue(cm.exception.message)
            with self.assertRaises(intentnav.NonFinite) as cm:
                nav.push_pose(0.0, (math.nan, 0, 0), (1, 0, 0, 0))
            self.assertEqual(cm.exception.name, "NON_FINITE")
            self.assertTrue(cm.exception.message)
            with self.assertRaises(intentnav.InvalidArgument):
                nav.push_pose(0.0, (0, 0, 0), (2, 0, 0, 0))  # not a unit quaternion
            nav.push_pose(1.0, (0, 0, 0), (1, 0, 0, 0))
            with self.assertRaises(intentnav.TimeBackwards) as cm:
                nav.push_pose(0.5, (0, 0, 0), (1, 0, 0, 0))
            self.assertEqual((cm.exception.status, cm.exception.name), (7, "TIME_BACKWARDS"))
            self.assertTrue(cm.exception.message)
            with self.assertRaises(intentnav.UnknownCategory) as cm:
                nav.set_goal("unicorn")
            self.assertIn("unicorn", cm.exception.message)
            with self.assertRaises(intentnav.NotReady):
                nav.request_decision()  # no goal
            with self.assertRaises(intentnav.InvalidArgument):
                nav.wait_for_decision(-1.0)
            with self.assertRaises(intentnav.NonFinite):
                nav.update(math.inf)
            with self.assertRaises(intentnav.InvalidArgument):
                nav.get_latency(99)
            with self.assertRaises(intentnav.SizeMismatch):
                nav.push_rgb(np.zeros((1, 20000, 3), np.uint8), 1.0)
            # State unchanged after errors: the pose at t=1 still stands.
            nav.push_pose(2.0, (0, 0, 0), (1, 0, 0, 0))
            with self.assertRaises(intentnav.NotReady):
                nav.get_decision()
            self.assertIsInstance(nav.update(2.0), intentnav.UpdateResult)

    def test_selector_modules_by_name(self):
        with intentnav.Navigator() as nav:
            with self.assertRaises(intentnav.ModuleNotFound) as cm:
                nav.load_selector("nosuchmodule")
            self.assertIn("libintentnav-nosuchmodule.so.", cm.exception.message)
            with self.assertRaises(intentnav.InvalidArgument):
                nav.load_selector("../x")
            with self.assertRaises(TypeError):
                nav.load_selector(7)
            nav.load_selector("heading")  # a baseline by name
        with self.assertRaises(intentnav.ModuleNotFound):
            intentnav.Navigator("selection:\n  selector: nosuchmodule\n")

    def test_python_side_validation(self):
        with intentnav.Navigator() as nav:
            with self.assertRaises(ValueError):
                nav.push_depth(np.zeros((4, 4), np.int64), 1, 1, 1, 1, 0.0)
            with self.assertRaises(ValueError):
                nav.push_rgb(np.zeros((4, 4), np.uint8), 0.0)


class ClosedHandleTest(unittest.TestCase):
    def test_calls_after_close_raise(self):
        with intentnav.Navigator() as nav:
            nav.push_pose(0.0, (0, 0, 0), (1, 0, 0, 0))
        self.assertTrue(nav.closed)
        with self.assertRaisesRegex(intentnav.HandleClosedError, "closed"):
            nav.update(1.0)
        with self.assertRaises(intentnav.HandleClosedError):
            nav.read_layer()
        nav.close()  # idempotent
        with intentnav.BaseController.simulated() as base:
            base.tick(0.0)
        with self.assertRaises(intentnav.HandleClosedError):
            base.tick(1.0)

    def test_follower_and_base_closed_with_their_navigator(self):
        nav = intentnav.Navigator()
        fol = intentnav.Follower(nav)
        base = intentnav.BaseController.simulated()
        base.follow(nav)
        nav.close()
        with self.assertRaises(intentnav.HandleClosedError):
            fol.reset()
        with self.assertRaises(intentnav.HandleClosedError):
            base.tick(0.0)
        fol.close()
        base.close()

    def test_del_without_close(self):
        nav = intentnav.Navigator()
        del nav  # __del__ destroys the handle


if __name__ == "__main__":
    unittest.main()
