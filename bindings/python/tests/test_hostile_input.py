"""Hostile and careless input through the Python bindings: what ctypes would silently
truncate (NUL bytes), wrap (int32 boxes) or cast (float masks) is refused with ValueError /
TypeError naming the argument, wrong argument types raise TypeError (not AttributeError),
the buffer sizes reach the library as data_size / mask_size, and the 0.5 statuses have their
exception classes. docs/reliability.md ("Hostile input") lists these cases."""
import ctypes
import os
import tempfile
import unittest

import numpy as np

import intentnav
from intentnav import _native

from test_map_and_buffers import CX, CY, F, H, W, Capture, floor_depth


def chair(box=(0, 0, 4, 4), mask=None, label="chair", confidence=0.9):
    return intentnav.Detection(label, confidence, box, mask)


class NulBytesTest(unittest.TestCase):
    def test_config_text_goal_and_label_with_nul_are_refused(self):
        with self.assertRaisesRegex(ValueError, "yaml_text contains a NUL"):
            intentnav.Navigator("map:\n  resolution: 0.1\n\0frontier: {bogus: 1}\n")
        with intentnav.Navigator() as nav:
            with self.assertRaisesRegex(ValueError, "category contains a NUL"):
                nav.set_goal("chair\0garbage")  # C would see "chair"
            nav.set_goal("chair")
            with self.assertRaisesRegex(ValueError, r"detections\[0\].label contains a NUL"):
                nav.push_detections(0.0, [chair(label="chair\0garbage")])


class Int32BoxTest(unittest.TestCase):
    def test_box_beyond_int32_is_refused_not_wrapped(self):
        with intentnav.Navigator() as nav:
            nav.set_goal("chair")
            with Capture("intentnav_navigator_push_detections") as spy:
                with self.assertRaisesRegex(ValueError, r"box\[2\] = 4294967316 is outside"):
                    nav.push_detections(0.0, [chair(box=(0, 0, 2 ** 32 + 20, 4))])
                with self.assertRaisesRegex(ValueError, "outside the int32 range"):
                    nav.push_detections(0.0, [chair(box=(-(2 ** 31) - 1, 0, 4, 4))])
            self.assertEqual(spy.frames, [])  # never reached the library
            with self.assertRaisesRegex(TypeError, r"box\[0\] must be an integer"):
                nav.push_detections(0.0, [chair(box=(0.5, 0, 4, 4))])


class FloatMaskTest(unittest.TestCase):
    def test_float_masks_are_refused_and_integer_masks_keep_their_object(self):
        with intentnav.Navigator() as nav:
            nav.set_goal("chair")
            with self.assertRaisesRegex(TypeError, "mask must be a bool or integer array"):
                nav.push_detections(0.0, [chair(mask=np.full((4, 4), 0.4))])
            # 256 in a wider integer type: an object pixel, not 0 after a uint8 cast.
            seen = []
            real = _native.lib.intentnav_navigator_push_detections

            def spy(h, stamp, arr, count):
                d = _native.Detection.from_address(arr.value)
                seen.append((d.mask_size, bytes((ctypes.c_uint8 * d.mask_size).from_address(d.mask))))
                return real(h, stamp, arr, count)

            _native.lib.intentnav_navigator_push_detections = spy
            try:
                with self.assertRaises(intentnav.NotReady):  # no depth: refused in C, after the copy
                    nav.push_detections(0.0, [chair(mask=np.full((4, 4), 256, np.int32))])
            finally:
                _native.lib.intentnav_navigator_push_detections = real
            self.assertEqual(seen, [(16, b"\x01" * 16)])


class ArgumentTypesTest(unittest.TestCase):
    def test_wrong_types_raise_type_error(self):
        with self.assertRaisesRegex(TypeError, "yaml_text must be a str"):
            intentnav.Navigator(b"map: {}")
        with intentnav.Navigator() as nav:
            with self.assertRaisesRegex(TypeError, "category must be a str"):
                nav.set_goal(42)
            nav.set_goal("chair")
            with self.assertRaisesRegex(TypeError, r"detections\[0\].label must be a str"):
                nav.push_detections(0.0, [chair(label=7)])
            with self.assertRaisesRegex(TypeError, "stamp must be a number"):
                nav.push_depth(floor_depth(), F, F, CX, CY, "0.5")
            with self.assertRaisesRegex(TypeError, "fx must be a number"):
                nav.push_depth(floor_depth(), None, F, CX, CY, 0.5)
            with self.assertRaisesRegex(TypeError, "name must be a str"):
                nav.set_selector(lambda req: [1.0], name=3)


class DataSizeTest(unittest.TestCase):
    def test_buffer_sizes_reach_the_library(self):
        with intentnav.Navigator() as nav:
            nav.push_pose(0.0, (0, 0, 0), (1, 0, 0, 0))
            depth = floor_depth()
            with Capture("intentnav_navigator_push_depth") as spy:
                nav.push_depth(depth, F, F, CX, CY, 0.0)
                padded = np.zeros((H, W + 8), np.float32)[:, :W]  # rows 8 floats apart
                padded[:] = depth
                nav.push_depth(padded, F, F, CX, CY, 0.0)
            self.assertEqual(spy.frames[0].data_size, W * H * 4)
            self.assertEqual(spy.frames[1].stride_bytes, (W + 8) * 4)
            self.assertEqual(spy.frames[1].data_size, (W + 8) * 4 * (H - 1) + W * 4)
            with Capture("intentnav_navigator_push_rgb") as spy:
                nav.push_rgb(np.zeros((H, W, 3), np.uint8), 0.0)
            self.assertEqual(spy.frames[0].data_size, W * H * 3)
            with Capture("intentnav_navigator_push_lidar") as spy:
                nav.push_lidar(np.zeros((10, 4), np.float32), 0.0)
            self.assertEqual(spy.frames[0].data_size, 10 * 4 * 4)


class NewStatusesTest(unittest.TestCase):
    def test_time_jump_and_rejected_config_file(self):
        with intentnav.Navigator() as nav:
            nav.push_pose(0.0, (0, 0, 0), (1, 0, 0, 0))
            with self.assertRaises(intentnav.TimeJump) as cm:
                nav.push_pose(1e12, (0, 0, 0), (1, 0, 0, 0))
            self.assertEqual((cm.exception.status, cm.exception.name), (22, "TIME_JUMP"))
            nav.push_pose(0.1, (0, 0, 0), (1, 0, 0, 0))  # the stream goes on
        with self.assertRaises(intentnav.ConfigFileRejected) as cm:
            intentnav.Navigator.from_file("/dev/zero")
        self.assertEqual(cm.exception.status, 23)
        with tempfile.TemporaryDirectory() as d:
            with self.assertRaises(intentnav.ConfigFileRejected):
                intentnav.Navigator.from_file(d)
            path = os.path.join(d, "bev.jpg")
            with intentnav.Navigator() as nav:
                nav.push_pose(0.0, (0, 0, 0), (1, 0, 0, 0))
                with self.assertRaises(intentnav.InvalidArgument):
                    nav.save_bev_png(path)  # PNG only
            self.assertFalse(os.path.exists(path))


if __name__ == "__main__":
    unittest.main()
