"""A flat floor seen by a level camera: explored cells and frontiers where geometry puts
them; zero-copy inputs and in-place outputs."""

import ctypes
import math
import os
import tempfile
import unittest

import numpy as np

import intentnav
from intentnav import _native
from intentnav.navigator import as_c_array

# A 160 x 120 camera, fx = fy = 100 (hfov 2 atan(80/100) = 77.3 deg), on the default mount
# (camera.mount z = 0.88 m, level, looking along body +x). Robot at the origin, yaw 0.
W, H, F, CX, CY, CAM_Z = 160, 120, 100.0, 79.5, 59.5, 0.88
MAX_RANGE = 4.9  # depth.max_range default
HALF_FOV = math.atan((W / 2) / F)


def floor_depth(dtype=np.float32):
    """z-depth of a flat floor: row v (v > cy) sees it at 0.88 fy / (v - cy)."""
    v = np.arange(H, dtype=np.float64)[:, None]
    with np.errstate(divide="ignore"):
        d = np.where(v > CY, CAM_Z * F / (v - CY), 0.0) * np.ones((1, W))
    d[d > MAX_RANGE] = 0.0  # beyond range: no return
    if dtype == np.uint16:
        return np.round(d * 1000).astype(np.uint16)
    return d.astype(dtype)


def nearest_floor():
    return CAM_Z * F / (H - 1 - CY)


class Capture:
    """Wraps a C function of the library to see the arguments it received."""

    def __init__(self, name):
        self.name = name
        self.real = getattr(_native.lib, name)
        self.frames = []

    def __enter__(self):
        def spy(*args):
            self.frames.append(args[1]._obj)  # the structure passed byref
            return self.real(*args)
        setattr(_native.lib, self.name, spy)
        return self

    def __exit__(self, *exc):
        setattr(_native.lib, self.name, self.real)


class FlatFloorTest(unittest.TestCase):
    def setUp(self):
        self.nav = intentnav.Navigator()
        self.nav.push_pose(0.0, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))

    def tearDown(self):
        self.nav.close()

    def explored_xy(self):
        info = self.nav.get_window(intentnav.Window.GLOBAL)
        layer = self.nav.read_layer(intentnav.Window.GLOBAL, intentnav.Layer.EXPLORED)
        rows, cols = np.nonzero(layer)
        x = info.origin_x + (cols + 0.5) * info.resolution
        y = info.origin_y - (rows + 0.5) * info.resolution
        return x, y, info

    def check_floor_geometry(self):
        x, y, info = self.explored_xy()
        res = info.resolution
        r = np.hypot(x, y)
        away = r > 0.3  # beyond the robot's own footprint (marks explored)
        self.assertGreater(np.count_nonzero(away), 2000)
        xa, ya = x[away], y[away]
        # In front of the camera, inside its horizontal field of view, within the range.
        self.assertTrue(np.all(xa > 0.0))
        self.assertLessEqual(float(np.max(np.abs(np.arctan2(ya, xa)))), HALF_FOV + 0.08)
        self.assertLessEqual(float(xa.max()), MAX_RANGE + 2 * res)
        self.assertGreaterEqual(float(xa.max()), MAX_RANGE - 0.3)
        # Inside the cone out to where floor rows are denser than the cells (x < 2.2 m:
        # the rows land < 0.05 m apart; the near-field fill covers below the nearest row),
        # every cell is explored.
        band = (xa > 0.5) & (xa < 2.2) & (np.abs(ya) < 0.9 * xa * math.tan(HALF_FOV))
        band_area = 0.9 * math.tan(HALF_FOV) * (2.2 ** 2 - 0.5 ** 2)
        self.assertGreater(np.count_nonzero(band) * res * res, 0.95 * band_area)
        # Beyond, each image row's floor point (straight ahead) marks its cell.
        layer = self.nav.read_layer(intentnav.Window.GLOBAL, intentnav.Layer.EXPLORED)
        for v in range(H):
            if v <= CY or CAM_Z * F / (v - CY) > MAX_RANGE:
                continue
            px = CAM_Z * F / (v - CY)
            col = int(math.floor((px - info.origin_x) / res))
            row = int(math.floor((info.origin_y - 0.0) / res))
            self.assertTrue(layer[row - 1:row + 1, col].any(), f"floor row v={v} at x={px:.2f}")
        total = np.count_nonzero(away) * res * res
        cone = math.tan(HALF_FOV) * MAX_RANGE ** 2
        self.assertLess(total, 1.1 * cone)
        # No obstacles on a flat floor.
        occ = self.nav.read_layer(intentnav.Window.GLOBAL, intentnav.Layer.OCCUPANCY)
        self.assertEqual(int(np.count_nonzero(occ)), 0)
        # Frontiers: on the boundary of the seen cone, reachable, in front.
        frontiers = self.nav.update_frontiers()
        self.assertGreaterEqual(len(frontiers), 1)
        for fr in frontiers:
            self.assertGreater(fr.x, 0.0)
            self.assertLessEqual(math.hypot(fr.x, fr.y), MAX_RANGE / math.cos(HALF_FOV) + 0.2)
            self.assertLessEqual(abs(math.atan2(fr.y, fr.x)), HALF_FOV + 0.1)
            self.assertGreaterEqual(fr.size_cells, 8)
            self.assertEqual(self.nav.frontier_cells(frontiers.index(fr)).shape[1], 2)
        cells = self.nav.frontier_cells(0)
        self.assertEqual(cells.shape, (frontiers[0].size_cells, 2))
        self.assertEqual(cells.dtype, np.int32)
        # The largest frontier is the far edge or a side of the cone: its cells lie on the
        # border of the explored set, within the range.
        xs = (cells[:, 1] - info.col0 + 0.5) * res + info.origin_x
        self.assertLessEqual(float(xs.max()), MAX_RANGE + 3 * res)

    def test_float32_floor(self):
        depth = floor_depth()
        self.nav.push_depth(depth, F, F, CX, CY, 0.0)
        self.check_floor_geometry()

    def test_uint16_floor_and_explicit_camera_pose(self):
        depth = floor_depth(np.uint16)
        # world <- optical: optical z forward = world x, optical x right = world -y,
        # optical y down = world -z. Quaternion (w, x, y, z) of that rotation:
        q = (0.5, -0.5, 0.5, -0.5)
        self.nav.push_depth(depth, F, F, CX, CY, 0.0, camera_position=(0, 0, CAM_Z),
                            camera_orientation=q)
        self.check_floor_geometry()

    def test_push_depth_zero_copy(self):
        depth = floor_depth()
        self.assertIs(as_c_array(depth, np.float32), depth)
        with Capture("intentnav_navigator_push_depth") as cap:
            self.nav.push_depth(depth, F, F, CX, CY, 0.0)
            # A column crop of a wider image: rows padded, still no copy (stride passed).
            wide = np.zeros((H, W + 32), np.float32)
            wide[:, :W] = depth
            crop = wide[:, :W]
            self.assertFalse(crop.flags.c_contiguous)
            self.nav.push_depth(crop, F, F, CX, CY, 0.1)
            # Every other column: pixels not contiguous, one copy.
            strided = np.repeat(depth, 2, axis=1)[:, ::2]
            self.nav.push_pose(0.2, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
            self.nav.push_depth(strided, F, F, CX, CY, 0.2)
            # float64 metres: converted once to float32.
            self.nav.push_pose(0.3, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
            self.nav.push_depth(depth.astype(np.float64), F, F, CX, CY, 0.3)
            # A misaligned float32 view (offset 1 in a byte buffer): copied to aligned memory.
            raw = np.zeros(depth.nbytes + 1, np.uint8)
            mis = raw[1:].view(np.float32).reshape(depth.shape)
            mis[...] = depth
            self.assertFalse(mis.flags.aligned)
            self.assertTrue(as_c_array(mis, np.float32).flags.aligned)
            self.nav.push_pose(0.4, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
            self.nav.push_depth(mis, F, F, CX, CY, 0.4)
        f0, f1, f2, f3, f4 = cap.frames
        self.assertNotEqual(f4.data, mis.ctypes.data)
        self.assertEqual(f3.encoding, 0)
        self.assertEqual(f0.data, depth.ctypes.data)
        self.assertEqual(f0.stride_bytes, 0)
        self.assertEqual((f0.width, f0.height, f0.encoding), (W, H, 0))
        self.assertEqual(f1.data, crop.ctypes.data)
        self.assertEqual(f1.stride_bytes, (W + 32) * 4)
        self.assertNotEqual(f2.data, strided.ctypes.data)
        self.assertFalse(np.shares_memory(as_c_array(strided, np.float32), strided))
        self.check_floor_geometry()

    def test_push_rgb_zero_copy(self):
        rgb = np.full((H, W, 3), 120, np.uint8)
        with Capture("intentnav_navigator_push_rgb") as cap:
            self.nav.push_rgb(rgb, 0.0)
            self.nav.push_rgb(rgb[:, 10:100], 0.1)
            self.nav.push_rgb(rgb, 0.2, bgr=True, intrinsics=(F, F, CX, CY))
        self.assertEqual(cap.frames[0].data, rgb.ctypes.data)
        self.assertEqual(cap.frames[1].data, rgb[:, 10:100].ctypes.data)
        self.assertEqual(cap.frames[1].stride_bytes, W * 3)
        self.assertEqual(cap.frames[2].encoding, 1)
        with self.assertRaises(intentnav.TimeBackwards):
            self.nav.push_rgb(rgb, 0.1)

    def test_read_layer_in_place(self):
        self.nav.push_depth(floor_depth(), F, F, CX, CY, 0.0)
        info = self.nav.get_window(intentnav.Window.LOCAL)
        self.assertEqual((info.width, info.height), (448, 448))
        out = np.empty((info.height, info.width), np.uint8)
        got = self.nav.read_layer(intentnav.Window.LOCAL, intentnav.Layer.EXPLORED, out=out)
        self.assertIs(got, out)
        self.assertEqual(got.ctypes.data, out.ctypes.data)
        self.assertTrue(set(np.unique(out).tolist()) <= {0, 255})
        self.assertGreater(np.count_nonzero(out), 1000)
        # Into padded rows: the C call gets the stride.
        big = np.full((info.height, info.width + 64), 7, np.uint8)
        view = big[:, :info.width]
        got2 = self.nav.read_layer(intentnav.Window.LOCAL, intentnav.Layer.EXPLORED, out=view)
        self.assertTrue(np.shares_memory(got2, big))
        np.testing.assert_array_equal(view, out)
        self.assertTrue(np.all(big[:, info.width:] == 7))  # padding untouched
        # A fresh array: filled by C, owned by NumPy (not a copy of another buffer).
        fresh = self.nav.read_layer(intentnav.Window.LOCAL, intentnav.Layer.FOOTPRINT)
        self.assertIsNone(fresh.base)
        self.assertEqual(fresh[info.agent_row, info.agent_col], 255)
        with self.assertRaises(ValueError):
            self.nav.read_layer(intentnav.Window.LOCAL, out=np.empty((10, 10), np.uint8))

    def test_render_bev_in_place_and_png(self):
        self.nav.push_depth(floor_depth(), F, F, CX, CY, 0.0)
        out = np.zeros((448, 448, 3), np.uint8)
        got = self.nav.render_bev(out=out)
        self.assertIs(got, out)
        self.assertGreater(int(out.max()), 0)
        fresh = self.nav.render_bev(draw_ids=True)
        self.assertEqual(fresh.shape, (448, 448, 3))
        self.assertIsNone(fresh.base)
        with tempfile.TemporaryDirectory() as d:
            p = os.path.join(d, "bev.png")
            self.nav.save_bev_png(p)
            with open(p, "rb") as fh:
                self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n")
            with self.assertRaises(intentnav.IoError):
                self.nav.save_bev_png(os.path.join(d, "no", "such", "dir.png"))

    def test_stats_latency_reset(self):
        self.nav.push_depth(floor_depth(), F, F, CX, CY, 0.0)
        self.assertGreater(self.nav.get_map_stats().tiles, 0)
        lat = self.nav.get_latency(intentnav.LatencyModule.MAP_UPDATE)
        self.assertEqual(lat["count"], 1)
        self.assertGreater(lat["max_ms"], 0.0)
        allm = self.nav.get_latency()
        self.assertEqual(set(allm), {"map_update", "frontiers", "render", "selection", "cycle",
                                     "selector_encode", "selector_transport", "selector_parse"})
        self.assertEqual(allm["selector_transport"]["count"], 0)  # a baseline reports no stages
        self.nav.reset()
        with self.assertRaises(intentnav.NotReady):
            self.nav.get_window()
        self.assertEqual(self.nav.get_latency(0)["count"], 1)  # kept across reset
        self.nav.reset_latency()
        self.assertEqual(self.nav.get_latency(0)["count"], 0)

    def test_plan_path_on_the_floor(self):
        self.nav.push_depth(floor_depth(), F, F, CX, CY, 0.0)
        path = self.nav.plan_path(3.0, 0.0)
        self.assertEqual(path.shape[1], 2)
        self.assertGreaterEqual(path.shape[0], 2)
        self.assertLess(np.hypot(*path[0]), 0.1)
        self.assertLess(np.hypot(path[-1, 0] - 3.0, path[-1, 1]), 0.3)


class DetectionsTest(unittest.TestCase):
    def test_detections_dicts_and_dataclass(self):
        with intentnav.Navigator() as nav:
            nav.push_pose(0.0, (0, 0, 0), (1, 0, 0, 0))
            depth = floor_depth()
            nav.push_depth(depth, F, F, CX, CY, 0.0)
            nav.push_rgb(np.zeros((H, W, 3), np.uint8), 0.0, intrinsics=(F, F, CX, CY))
            with self.assertRaises(intentnav.NotReady):  # no goal
                nav.push_detections(0.0, [])
            nav.set_goal("chair")
            nav.push_detections(0.0, [])
            mask = np.ones((20, 30), np.uint8)
            nav.push_detections(0.0, [
                {"label": "chair", "confidence": 0.9, "box": (60, 80, 90, 100), "mask": mask},
                intentnav.Detection("tv", 0.5, (10, 70, 20, 90)),
            ])
            with self.assertRaises(intentnav.InvalidArgument):
                nav.push_detections(0.0, [intentnav.Detection("chair", 1.5, (0, 0, 4, 4))])
            with self.assertRaises(intentnav.SizeMismatch):
                nav.push_detections(0.0, [intentnav.Detection("chair", 0.5, (0, 0, 400, 4))])
            with self.assertRaises(ValueError):
                nav.push_detections(0.0, [intentnav.Detection("chair", 0.5, (0, 0, 4, 4), mask)])


if __name__ == "__main__":
    unittest.main()
