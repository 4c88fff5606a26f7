"""The :class:`Navigator`: one ``intentnav_navigator`` handle.

Buffers:
  * Inputs (depth, RGB, LiDAR, masks) are passed to C without a copy when they already are
    C-contiguous arrays of the right dtype; otherwise one contiguous copy is made
    (``np.ascontiguousarray``). The library copies or consumes every input before the call
    returns, so the array may be reused right after.
  * Outputs (layers, BEV renders, memory images) are written by the C call straight into a
    NumPy array allocated with ``np.empty`` (or the ``out=`` array you pass): no copy.

Threading: the C API serialises calls on one handle, and ctypes releases the GIL during
each call, so a Navigator may be used from several Python threads (``wait_for_decision``
blocks without holding the GIL). ``close()`` must not race with other calls.
"""

from __future__ import annotations

import ctypes
import os
import weakref
from ctypes import byref, c_double, c_int32, c_size_t
from dataclasses import dataclass
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import lib
from .enums import (
    Action,
    CandidateType,
    DepthEncoding,
    FollowOutcome,
    Layer,
    LatencyModule,
    NavState,
    PixelEncoding,
    PointFrame,
    Trigger,
    Window,
)
from . import _validate
from ._handle import OwnedHandle
from .errors import HandleClosedError, IntentNavError, check

Vec3 = Sequence[float]
Quat = Sequence[float]


def as_c_array(array: Any, dtype: Any) -> np.ndarray:
    """`array` itself when it is a C-contiguous ndarray of `dtype`, else a contiguous copy.

    The result's buffer is what the C call reads (``result.ctypes.data``): keep the result
    referenced for the duration of the call."""
    if (isinstance(array, np.ndarray) and array.dtype == np.dtype(dtype) and array.flags.c_contiguous
            and array.flags.aligned):
        return array
    out = np.ascontiguousarray(array, dtype=dtype)
    if not out.flags.aligned:  # e.g. a float32 view at an odd offset of a byte buffer
        out = np.array(out, dtype=dtype, order="C", copy=True)
    return out


def _check_out(out: np.ndarray, shape: Tuple[int, ...]) -> None:
    if not isinstance(out, np.ndarray) or out.dtype != np.uint8 or out.shape != shape:
        raise ValueError(f"out must be a uint8 ndarray of shape {shape}")
    if not out.flags.writeable:
        raise ValueError("out must be writeable")


def _quat_from_yaw(yaw: float) -> Tuple[float, float, float, float]:
    return (float(np.cos(0.5 * yaw)), 0.0, 0.0, float(np.sin(0.5 * yaw)))


# --------------------------------------------------------------------------- value types


@dataclass(frozen=True)
class UpdateResult:
    """Output of :meth:`Navigator.update` (intentnav_update_result)."""

    state: NavState
    has_waypoint: bool
    is_target: bool
    waypoint_x: float
    waypoint_y: float
    decision: int
    new_decision: bool
    trigger: Trigger
    candidate_count: int

    @property
    def waypoint(self) -> Optional[Tuple[float, float]]:
        """(x, y) in metres, world frame, or None without a waypoint."""
        return (self.waypoint_x, self.waypoint_y) if self.has_waypoint else None

    @classmethod
    def _from_c(cls, r: _native.UpdateResult) -> "UpdateResult":
        return cls(NavState(r.state), bool(r.has_waypoint), bool(r.is_target), r.waypoint_x,
                   r.waypoint_y, int(r.decision), bool(r.new_decision), Trigger(r.trigger),
                   int(r.candidate_count))

    def _to_c(self) -> _native.UpdateResult:
        r = _native.new(_native.UpdateResult)
        r.state = int(self.state)
        r.has_waypoint = int(self.has_waypoint)
        r.is_target = int(self.is_target)
        r.waypoint_x = self.waypoint_x
        r.waypoint_y = self.waypoint_y
        r.decision = self.decision
        r.new_decision = int(self.new_decision)
        r.trigger = int(self.trigger)
        r.candidate_count = self.candidate_count
        return r


@dataclass(frozen=True)
class WindowInfo:
    """A map window (intentnav_window_info): cells, global offset, world origin, agent."""

    width: int
    height: int
    row0: int
    col0: int
    resolution: float
    origin_x: float
    origin_y: float
    agent_row: int
    agent_col: int

    def cell_center(self, row: int, col: int) -> Tuple[float, float]:
        """World (x, y) of the centre of window cell (row, col)."""
        return (self.origin_x + (col + 0.5) * self.resolution,
                self.origin_y - (row + 0.5) * self.resolution)


@dataclass(frozen=True)
class Frontier:
    """One frontier of :meth:`Navigator.update_frontiers` (largest first)."""

    x: float
    y: float
    row: int
    col: int
    size_cells: int


@dataclass(frozen=True)
class Detection:
    """One detection of an RGB frame: box (x0, y0, x1, y1) in pixels, x1/y1 exclusive;
    optional mask of shape (y1 - y0, x1 - x0), non-zero on the object."""

    label: str
    confidence: float
    box: Tuple[int, int, int, int]
    mask: Optional[np.ndarray] = None


@dataclass(frozen=True)
class Candidate:
    """A candidate of the latest decision (intentnav_candidate)."""

    id: int
    type: CandidateType
    inside_crop: bool
    x: float
    y: float
    row: int
    col: int
    pixel_row: float
    pixel_col: float
    feature: Tuple[float, float, float]
    geodesic: float
    frontier_size: int
    chosen: bool
    probability: float
    followed: bool = False  # the frontier nearest the waypoint being followed
    # m from the nearest point of the agent's own trajectory (NaN before it has one)
    trajectory_distance: float = float("nan")


@dataclass(frozen=True)
class DecisionInfo:
    """Summary of the latest decision (intentnav_decision_info)."""

    trigger: Trigger
    id: int
    stamp: float
    chosen: int
    candidate_count: int


def _image_view(v: Any) -> Optional[np.ndarray]:
    """A copy of a library-owned RGB8 image view (valid only during a callback)."""
    if not v.data or v.width <= 0 or v.height <= 0:
        return None
    raw = (ctypes.c_uint8 * (v.stride_bytes * (v.height - 1) + v.width * 3)).from_address(v.data)
    arr = np.frombuffer(raw, dtype=np.uint8)
    rows = np.lib.stride_tricks.as_strided(arr, shape=(v.height, v.width, 3),
                                           strides=(v.stride_bytes, 3, 1))
    return np.array(rows)  # copied: the view dies with the callback


@dataclass(frozen=True)
class SelectorRequest:
    """What a Python selector sees (intentnav_selector_request); images are copies."""

    goal: str
    agent_x: float
    agent_y: float
    agent_yaw: float
    candidates: List["Candidate"]
    prompt: str
    bev: Optional[np.ndarray]
    images: Optional[List[Optional[np.ndarray]]]

    @classmethod
    def _from_c(cls, r: Any, wants_images: bool) -> "SelectorRequest":
        cands = []
        for k in range(r.candidate_count):
            c = _native.Candidate.from_address(r.candidates + k * r.candidate_stride)
            cands.append(_candidate(c))
        images = None
        if wants_images and r.images:
            images = [_image_view(r.images[k]) for k in range(r.candidate_count)]
        return cls((r.goal or b"").decode("utf-8", "replace"), r.agent_x, r.agent_y, r.agent_yaw,
                   cands, (r.prompt or b"").decode("utf-8", "replace"), _image_view(r.bev), images)


def _candidate(c: Any) -> "Candidate":
    return Candidate(c.id, CandidateType(c.type), bool(c.inside_crop), c.x, c.y, c.row,
                     c.col, c.pixel_row, c.pixel_col, tuple(c.feature), c.geodesic,
                     int(c.frontier_size), bool(c.chosen), c.probability, bool(c.followed),
                     c.trajectory_distance)


@dataclass(frozen=True)
class MapStats:
    tiles: int
    memory_bytes: int


# --------------------------------------------------------------------------- navigator


class Navigator(OwnedHandle):
    """An IntentNav navigator (context manager).

    >>> with Navigator() as nav:              # the paper defaults
    ...     nav.push_pose(0.0, (0, 0, 0), (1, 0, 0, 0))

    Every failing call raises the :class:`~intentnav.IntentNavError` subclass of its status.
    """

    def __init__(self, yaml_text: Optional[str] = None, *, _path: Optional[str] = None,
                 _api_version: int = _native.API_VERSION) -> None:
        self._h: Optional[int] = None
        handle = ctypes.c_void_p()
        if _path is not None:
            status = lib.intentnav_navigator_create_from_file(os.fsencode(_path), _api_version,
                                                              byref(handle))
            check(status, None, "intentnav_navigator_create_from_file")
        else:
            text = None if yaml_text is None else _validate.text(yaml_text, "yaml_text")
            status = lib.intentnav_navigator_create(text, _api_version, byref(handle))
            check(status, None, "intentnav_navigator_create")
        self._h = handle.value
        self._callbacks: List[Any] = []  # ctypes callbacks kept alive
        self._dependents: "weakref.WeakSet[Any]" = weakref.WeakSet()
        self._selector_exception: Optional[BaseException] = None

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> "Navigator":
        """A navigator configured from a YAML file."""
        return cls(_path=os.fspath(path))

    # -- lifetime (close, closed, with, __del__: OwnedHandle) --------------------------
    def _before_close(self) -> None:
        for f in list(getattr(self, "_dependents", ())):
            f.close()  # followers and following bases must not outlive it

    def _destroy(self, handle: int) -> None:
        lib.intentnav_navigator_destroy(handle)

    def _handle(self) -> int:
        if self._h is None:
            raise HandleClosedError("the Navigator is closed")
        return self._h

    def _check(self, status: int, function: str) -> None:
        check(status, self._h, function)

    @property
    def handle(self) -> int:
        """The raw intentnav_navigator* (an int), e.g. for BaseController.follow."""
        return self._handle()

    # -- sensor input -----------------------------------------------------------------
    def push_pose(self, stamp: float, position: Vec3, quaternion_wxyz: Quat) -> None:
        """Body pose in the world frame; stamps must strictly increase."""
        h = self._handle()
        p = _native.new(_native.Pose)
        p.stamp = float(stamp)
        p.position[:] = [float(v) for v in position]
        p.orientation[:] = [float(v) for v in quaternion_wxyz]
        self._check(lib.intentnav_navigator_push_pose(h, byref(p)), "push_pose")

    def push_pose_yaw(self, stamp: float, x: float, y: float, yaw: float, z: float = 0.0) -> None:
        """push_pose of a planar pose (yaw in radians, CCW from +x)."""
        self.push_pose(stamp, (x, y, z), _quat_from_yaw(yaw))

    def push_depth(self, depth: np.ndarray, fx: float, fy: float, cx: float, cy: float,
                   stamp: float, camera_position: Optional[Vec3] = None,
                   camera_orientation: Optional[Quat] = None) -> None:
        """Integrates a depth image: (H, W) float32 metres or uint16 millimetres.

        A C-contiguous array is passed without a copy; rows with padding (a positive row
        stride, contiguous pixels) also are, with the stride. With camera_position and
        camera_orientation (w, x, y, z; world <- optical frame) the camera pose is given
        explicitly, otherwise the body pose at `stamp` times the configured mount is used."""
        h = self._handle()
        if not isinstance(depth, np.ndarray) or depth.ndim != 2:
            raise ValueError("depth must be a 2-D ndarray (H, W)")
        if depth.dtype == np.uint16:
            enc = DepthEncoding.UINT16_MM
        elif depth.dtype == np.float32:
            enc = DepthEncoding.FLOAT32_M
        elif np.issubdtype(depth.dtype, np.floating):
            enc = DepthEncoding.FLOAT32_M
        else:
            raise ValueError(f"depth dtype must be float32 (m) or uint16 (mm), not {depth.dtype}")
        dtype = np.uint16 if enc == DepthEncoding.UINT16_MM else np.float32
        buf, stride = self._image_buffer(depth, dtype, 2)
        f = _native.new(_native.DepthFrame)
        f.stamp = _validate.real(stamp, "stamp")
        f.data = buf.ctypes.data
        f.height, f.width = int(depth.shape[0]), int(depth.shape[1])
        f.stride_bytes = stride
        f.data_size = self._extent(buf, stride)
        f.encoding = int(enc)
        f.fx, f.fy, f.cx, f.cy = (_validate.real(v, n) for v, n in
                                  ((fx, "fx"), (fy, "fy"), (cx, "cx"), (cy, "cy")))
        if (camera_position is None) != (camera_orientation is None):
            raise ValueError("give both camera_position and camera_orientation, or neither")
        if camera_position is not None and camera_orientation is not None:
            f.has_camera_pose = 1
            f.camera_position[:] = [float(v) for v in camera_position]
            f.camera_orientation[:] = [float(v) for v in camera_orientation]
        else:
            f.camera_orientation[0] = 1.0
        status = lib.intentnav_navigator_push_depth(h, byref(f))
        del buf  # kept alive until here: the library has consumed it
        self._check(status, "push_depth")

    @staticmethod
    def _extent(buf: np.ndarray, stride: int) -> int:
        """Bytes the library may read at buf.ctypes.data (intentnav data_size)."""
        if stride == 0:
            return int(buf.nbytes)
        row = int(buf.shape[1]) * int(buf.strides[1])
        return stride * (int(buf.shape[0]) - 1) + row

    @staticmethod
    def _image_buffer(image: np.ndarray, dtype: Any, ndim_pixel: int) -> Tuple[np.ndarray, int]:
        """(array to pass, stride_bytes): no copy for C-contiguous images and for images
        whose rows are padded but whose pixels are contiguous (e.g. a column crop)."""
        itemsize = np.dtype(dtype).itemsize
        if image.dtype == np.dtype(dtype) and image.flags.aligned and not image.flags.c_contiguous:
            # Contiguous pixels inside each row, rows apart by a positive stride.
            inner_ok = image.strides[1] == itemsize * (image.shape[2] if image.ndim == 3 else 1)
            if image.ndim == 3:
                inner_ok = inner_ok and image.strides[2] == itemsize
            if inner_ok and image.strides[0] >= image.shape[1] * image.strides[1] > 0:
                return image, int(image.strides[0])
        buf = as_c_array(image, dtype)
        return buf, 0

    def push_rgb(self, rgb: np.ndarray, stamp: float, *, bgr: bool = False,
                 panorama: bool = False,
                 intrinsics: Optional[Tuple[float, float, float, float]] = None) -> None:
        """Pushes a colour frame: (H, W, 3) uint8, RGB (or BGR with bgr=True).
        intrinsics = (fx, fy, cx, cy); None: a centred pinhole with camera.hfov."""
        h = self._handle()
        if not isinstance(rgb, np.ndarray) or rgb.ndim != 3 or rgb.shape[2] != 3:
            raise ValueError("rgb must be an (H, W, 3) uint8 ndarray")
        buf, stride = self._image_buffer(rgb, np.uint8, 3)
        f = _native.new(_native.RgbFrame)
        f.stamp = _validate.real(stamp, "stamp")
        f.data = buf.ctypes.data
        f.height, f.width = int(rgb.shape[0]), int(rgb.shape[1])
        f.stride_bytes = stride
        f.data_size = self._extent(buf, stride)
        f.encoding = int(PixelEncoding.BGR8 if bgr else PixelEncoding.RGB8)
        f.panorama = int(bool(panorama))
        if intrinsics is not None:
            f.fx, f.fy, f.cx, f.cy = (_validate.real(v, "intrinsics") for v in intrinsics)
        status = lib.intentnav_navigator_push_rgb(h, byref(f))
        del buf
        self._check(status, "push_rgb")

    def push_lidar(self, points: np.ndarray, stamp: float, *, world_frame: bool = False) -> None:
        """Integrates a LiDAR scan: (N, 3) float32 points (sensor frame, or world frame)."""
        h = self._handle()
        pts = as_c_array(points, np.float32)
        if pts.ndim != 2 or pts.shape[1] < 3:
            raise ValueError("points must be an (N, 3) array")
        s = _native.new(_native.LidarScan)
        s.stamp = _validate.real(stamp, "stamp")
        s.points = pts.ctypes.data
        s.count = int(pts.shape[0])
        s.stride_floats = int(pts.shape[1])
        s.data_size = int(pts.nbytes)
        s.frame = int(PointFrame.WORLD if world_frame else PointFrame.SENSOR)
        status = lib.intentnav_navigator_push_lidar(h, byref(s))
        del pts
        self._check(status, "push_lidar")

    def push_detections(self, stamp: float,
                        detections: Iterable[Union[Detection, Mapping[str, Any]]]) -> None:
        """Pushes the detections of the RGB frame at `stamp` (an empty list is a frame with
        nothing detected). Each is a Detection or a dict with label, confidence, box and
        optionally mask."""
        h = self._handle()
        items = [d if isinstance(d, Detection) else Detection(
            label=d["label"], confidence=d["confidence"], box=tuple(d["box"]),  # type: ignore[arg-type]
            mask=d.get("mask")) for d in detections]
        arr = (_native.Detection * max(1, len(items)))()
        keep: List[Any] = []
        for i, d in enumerate(items):
            c = arr[i]
            c.struct_size = ctypes.sizeof(_native.Detection)
            label = _validate.text(d.label, f"detections[{i}].label")
            keep.append(label)
            c.label = label
            c.confidence = _validate.real(d.confidence, f"detections[{i}].confidence")
            box = tuple(d.box)
            if len(box) != 4:
                raise ValueError(f"detections[{i}].box must be (x0, y0, x1, y1)")
            c.x0, c.y0, c.x1, c.y1 = (_validate.int32(v, f"detections[{i}].box[{k}]")
                                      for k, v in enumerate(box))
            if d.mask is not None:
                m = _validate.mask(d.mask, (c.y1 - c.y0, c.x1 - c.x0))
                keep.append(m)
                c.mask = m.ctypes.data
                c.mask_size = int(m.nbytes)
        status = lib.intentnav_navigator_push_detections(
            h, _validate.real(stamp, "stamp"), ctypes.cast(arr, ctypes.c_void_p) if items else None, len(items))
        del keep
        self._check(status, "push_detections")

    # -- map output -------------------------------------------------------------------
    def get_window(self, window: Union[Window, int] = Window.GLOBAL) -> WindowInfo:
        """Describes a window (NotReady before the first pose)."""
        h = self._handle()
        w = _native.new(_native.WindowInfo)
        self._check(lib.intentnav_navigator_get_window(h, int(window), byref(w)), "get_window")
        return WindowInfo(w.width, w.height, w.row0, w.col0, w.resolution, w.origin_x,
                          w.origin_y, w.agent_row, w.agent_col)

    def read_layer(self, window: Union[Window, int] = Window.GLOBAL,
                   layer: Union[Layer, int] = Layer.EXPLORED,
                   out: Optional[np.ndarray] = None) -> np.ndarray:
        """One layer of a window as an (H, W) uint8 array of 0 / 255, written by the C call
        in place into `out` (or a new np.empty array). `out` may have padded rows."""
        h = self._handle()
        info = self.get_window(window)
        shape = (info.height, info.width)
        if out is None:
            out = np.empty(shape, dtype=np.uint8)
        _check_out(out, shape)
        if out.strides[1] != 1 or out.strides[0] < info.width:
            raise ValueError("out must have contiguous rows (strides (>= width, 1))")
        stride = int(out.strides[0])
        size = stride * (info.height - 1) + info.width
        self._check(lib.intentnav_navigator_read_layer(h, int(window), int(layer), out.ctypes.data,
                                                       size, stride), "read_layer")
        return out

    def get_map_stats(self) -> MapStats:
        h = self._handle()
        s = _native.new(_native.MapStats)
        self._check(lib.intentnav_navigator_get_map_stats(h, byref(s)), "get_map_stats")
        return MapStats(int(s.tiles), int(s.memory_bytes))

    # -- frontiers --------------------------------------------------------------------
    def update_frontiers(self) -> List[Frontier]:
        """Extracts the frontiers of the current map (largest first); len() is the count."""
        h = self._handle()
        count = c_size_t(0)
        self._check(lib.intentnav_navigator_update_frontiers(h, byref(count)), "update_frontiers")
        return self.frontiers()

    def frontiers(self) -> List[Frontier]:
        """The frontiers of the last update_frontiers."""
        h = self._handle()
        count = c_size_t(0)
        self._check(lib.intentnav_navigator_get_frontiers(h, None, 0, byref(count)), "get_frontiers")
        n = count.value
        if n == 0:
            return []
        arr = (_native.Frontier * n)()
        arr[0].struct_size = ctypes.sizeof(_native.Frontier)
        self._check(lib.intentnav_navigator_get_frontiers(h, arr, n, byref(count)), "get_frontiers")
        return [Frontier(f.x, f.y, f.row, f.col, int(f.size_cells)) for f in arr[: count.value]]

    def frontier_cells(self, index: int) -> np.ndarray:
        """Global (row, col) cells of frontier `index` as an (N, 2) int32 array."""
        h = self._handle()
        count = c_size_t(0)
        self._check(lib.intentnav_navigator_get_frontier_cells(h, index, None, 0, byref(count)),
                    "get_frontier_cells")
        out = np.empty((count.value, 2), dtype=np.int32)
        if count.value:
            self._check(lib.intentnav_navigator_get_frontier_cells(
                h, index, out.ctypes.data, count.value, byref(count)), "get_frontier_cells")
        return out

    # -- decision loop ----------------------------------------------------------------
    def set_goal(self, category: str) -> None:
        """Starts a search for `category` (UnknownCategory outside target.categories)."""
        h = self._handle()
        self._check(lib.intentnav_navigator_set_goal(h, _validate.text(category, "category")),
                    "set_goal")

    def reset(self) -> None:
        """Forgets map, poses, memory, goal and frontiers (a new episode)."""
        self._check(lib.intentnav_navigator_reset(self._handle()), "reset")

    def update(self, now: float) -> UpdateResult:
        """Applies a finished selection and checks the decision triggers; never waits."""
        h = self._handle()
        r = _native.new(_native.UpdateResult)
        status = lib.intentnav_navigator_update(h, float(now), byref(r))
        if status == 21 and self._selector_exception is not None:  # SELECTOR_FAILED
            cause, self._selector_exception = self._selector_exception, None
            try:
                self._check(status, "update")
            except IntentNavError as e:
                raise e from cause
        self._check(status, "update")
        return UpdateResult._from_c(r)

    def wait_for_decision(self, timeout: float = 30.0) -> None:
        """Blocks (without the GIL) until no selection is in flight; Timeout otherwise."""
        h = self._handle()
        self._check(lib.intentnav_navigator_wait_for_decision(h, float(timeout)),
                    "wait_for_decision")

    def request_decision(self, blacklist: bool = False) -> None:
        """Forces a decision at the next update; blacklist: the followed frontier proved
        unreachable and is not offered again this episode."""
        h = self._handle()
        self._check(lib.intentnav_navigator_request_decision(h, int(bool(blacklist))),
                    "request_decision")

    def get_decision(self) -> DecisionInfo:
        h = self._handle()
        d = _native.new(_native.DecisionInfo)
        self._check(lib.intentnav_navigator_get_decision(h, byref(d)), "get_decision")
        return DecisionInfo(Trigger(d.trigger), int(d.id), d.stamp, d.chosen, int(d.candidate_count))

    def candidates(self) -> List[Candidate]:
        """The candidates of the latest decision (NotReady before the first)."""
        h = self._handle()
        count = c_size_t(0)
        self._check(lib.intentnav_navigator_get_candidate_count(h, byref(count)),
                    "get_candidate_count")
        out = []
        for i in range(count.value):
            c = _native.new(_native.Candidate)
            self._check(lib.intentnav_navigator_get_candidate(h, i, byref(c)), "get_candidate")
            out.append(_candidate(c))
        return out

    def candidate_image(self, index: int) -> np.ndarray:
        """Memory image of candidate `index` as (H, W, 3) uint8, written in place."""
        h = self._handle()
        w, hh = c_int32(0), c_int32(0)
        self._check(lib.intentnav_navigator_get_candidate_image(h, index, None, 0, byref(w), byref(hh)),
                    "get_candidate_image")
        out = np.empty((hh.value, w.value, 3), dtype=np.uint8)
        self._check(lib.intentnav_navigator_get_candidate_image(
            h, index, out.ctypes.data, out.nbytes, byref(w), byref(hh)), "get_candidate_image")
        return out

    def get_prompt(self) -> str:
        """The prompt text of the latest decision."""
        h = self._handle()
        n = c_size_t(0)
        self._check(lib.intentnav_navigator_get_prompt(h, None, 0, byref(n)), "get_prompt")
        buf = ctypes.create_string_buffer(n.value + 1)
        self._check(lib.intentnav_navigator_get_prompt(h, buf, n.value + 1, byref(n)), "get_prompt")
        return buf.value.decode("utf-8", "replace")

    def render_bev(self, draw_ids: bool = False, out: Optional[np.ndarray] = None) -> np.ndarray:
        """The local BEV crop as (H, W, 3) uint8 RGB, written in place by the C call into
        `out` (C-contiguous) or a new np.empty array."""
        h = self._handle()
        w, hh = c_int32(0), c_int32(0)
        self._check(lib.intentnav_navigator_render_bev(h, int(draw_ids), None, 0, byref(w), byref(hh)),
                    "render_bev")
        shape = (hh.value, w.value, 3)
        if out is None:
            out = np.empty(shape, dtype=np.uint8)
        _check_out(out, shape)
        if not out.flags.c_contiguous:
            raise ValueError("out must be C-contiguous")
        self._check(lib.intentnav_navigator_render_bev(h, int(draw_ids), out.ctypes.data, out.nbytes,
                                                       byref(w), byref(hh)), "render_bev")
        return out

    def save_bev_png(self, path: Union[str, "os.PathLike[str]"], draw_ids: bool = False) -> None:
        """Renders the BEV and writes it as a PNG (IoError when it cannot be written)."""
        h = self._handle()
        self._check(lib.intentnav_navigator_save_bev_png(h, int(draw_ids), os.fsencode(path)),
                    "save_bev_png")

    # -- planning ---------------------------------------------------------------------
    def plan_path(self, goal_x: float, goal_y: float) -> np.ndarray:
        """A path from the agent to the goal as an (N, 2) float64 array of world (x, y),
        agent first (NotReady when unreachable)."""
        h = self._handle()
        n = c_size_t(0)
        self._check(lib.intentnav_navigator_plan_path(h, goal_x, goal_y, None, 0, byref(n)),
                    "plan_path")
        out = np.empty((n.value, 2), dtype=np.float64)
        if n.value:
            self._check(lib.intentnav_navigator_plan_path(h, goal_x, goal_y, out.ctypes.data,
                                                          n.value, byref(n)), "plan_path")
        return out[: n.value]

    # -- latency ----------------------------------------------------------------------
    def get_latency(self, module: Union[LatencyModule, int, None] = None
                    ) -> Dict[str, Any]:
        """Latency statistics: for one module a dict (count, mean_ms, std_ms, median_ms,
        max_ms); with module=None a dict of those per module name."""
        h = self._handle()
        if module is None:
            return {m.name.lower(): self.get_latency(m) for m in LatencyModule}
        lat = _native.new(_native.Latency)
        self._check(lib.intentnav_navigator_get_latency(h, int(module), byref(lat)), "get_latency")
        return {"count": int(lat.count), "mean_ms": lat.mean_ms, "std_ms": lat.std_ms,
                "median_ms": lat.median_ms, "max_ms": lat.max_ms}

    def get_selector_stats(self) -> Dict[str, int]:
        """Selector health since creation (kept across reset): requests, answered,
        errors, invalid, timeouts, fallbacks, stale, late_answers, hung_workers."""
        h = self._handle()
        s = _native.new(_native.SelectorStats)
        self._check(lib.intentnav_navigator_get_selector_stats(h, byref(s)),
                    "get_selector_stats")
        return {name: int(getattr(s, name)) for name, _ in _native.SelectorStats._fields_[1:]}

    def reset_latency(self) -> None:
        self._check(lib.intentnav_navigator_reset_latency(self._handle()), "reset_latency")

    # -- selector plug-in -------------------------------------------------------------
    def load_selector(self, selector: str) -> None:
        """Switches to a built-in baseline ("random", "nearest", "heading") or a selector
        module by name ("learned": package intentnav-learned), loaded on first use.
        Raises ModuleNotFound / ModuleVersion (the current selector stays)."""
        name_b = _validate.text(selector, "selector")
        self._check(lib.intentnav_navigator_load_selector(self._handle(), name_b),
                    "load_selector")

    def set_selector(self, fn: Optional[Any], name: str = "python", wants_images: bool = False
                     ) -> None:
        """Replaces the selector with a Python function (None restores the configured one).

        fn(request: SelectorRequest) -> a sequence of candidate_count probabilities (finite,
        >= 0, summing to 1). It runs on the navigator's worker thread; it must not call
        wait_for_decision or close. An exception (or a wrong-length result) fails the
        decision: the update that would apply it raises SelectorFailed, chained to the
        Python exception (its __cause__)."""
        h = self._handle()
        if fn is None:
            self._check(lib.intentnav_navigator_set_selector(h, None), "set_selector")
            return

        me = weakref.ref(self)

        def trampoline(req_p: Any, probs: Any, _user: Any) -> int:
            try:
                req = SelectorRequest._from_c(req_p.contents, wants_images)
                out = [float(v) for v in fn(req)]
                if len(out) != len(req.candidates):
                    raise ValueError(f"selector returned {len(out)} probabilities for "
                                     f"{len(req.candidates)} candidates")
                for i, v in enumerate(out):
                    probs[i] = v
                return 0
            except Exception as e:  # reported through SELECTOR_FAILED, never into C
                nav = me()
                if nav is not None:
                    nav._selector_exception = e
                return 16  # INTENTNAV_ERROR_INTERNAL

        cb = _native.SELECT_FN(trampoline)
        plugin = _native.new(_native.SelectorPlugin)
        name_b = _validate.text(name, "name")
        plugin.name = name_b
        plugin.select = cb
        plugin.user_data = None
        plugin.wants_images = int(bool(wants_images))
        self._check(lib.intentnav_navigator_set_selector(h, byref(plugin)), "set_selector")
        # The library may call a replaced selector for a decision in flight: keep every
        # callback alive as long as the navigator.
        self._callbacks.append(cb)

    # -- callbacks --------------------------------------------------------------------
    def set_waypoint_callback(self, fn: Optional[Any]) -> None:
        """fn(event: dict) on every waypoint event, on the thread calling update; None
        unregisters. Exceptions in fn are printed and swallowed (they cannot cross C)."""
        h = self._handle()
        if fn is None:
            self._check(lib.intentnav_navigator_set_waypoint_callback(h, _native.WAYPOINT_FN(), None),
                        "set_waypoint_callback")
            return

        def trampoline(ev: Any, _user: Any) -> None:
            e = ev.contents
            try:
                fn({"kind": int(e.kind), "stamp": e.stamp, "x": e.x, "y": e.y,
                    "is_target": bool(e.is_target), "decision": int(e.decision)})
            except Exception:  # pragma: no cover - reported, never propagated into C
                import traceback
                traceback.print_exc()

        cb = _native.WAYPOINT_FN(trampoline)
        self._callbacks.append(cb)
        self._check(lib.intentnav_navigator_set_waypoint_callback(h, cb, None),
                    "set_waypoint_callback")


# --------------------------------------------------------------------------- follower


class Follower(OwnedHandle):
    """The SDK's waypoint follower bound to a Navigator (which must outlive it)."""

    def __init__(self, navigator: Navigator, **options: float) -> None:
        self._nav = navigator
        self._h: Optional[int] = None
        o = _native.new(_native.FollowerOptions)
        check(lib.intentnav_follower_options_default(byref(o)), None, "follower_options_default")
        for k, v in options.items():
            if not hasattr(o, k) or k == "struct_size":
                raise TypeError(f"unknown follower option {k!r}")
            setattr(o, k, v)
        handle = ctypes.c_void_p()
        navh = navigator._handle()
        check(lib.intentnav_follower_create(navh, byref(o), byref(handle)), navh, "follower_create")
        self._h = handle.value
        navigator._dependents.add(self)

    def _handle(self) -> int:
        if self._h is None or self._nav.closed:
            raise HandleClosedError("the Follower (or its Navigator) is closed")
        return self._h

    def next_action(self, update: UpdateResult, x: float, y: float, yaw: float
                    ) -> Tuple[Action, FollowOutcome]:
        h = self._handle()
        r = update._to_c()
        a, o = c_int32(0), c_int32(0)
        check(lib.intentnav_follower_next_action(h, byref(r), x, y, yaw, byref(a), byref(o)),
              self._nav._h, "follower_next_action")
        return Action(a.value), FollowOutcome(o.value)

    def next_velocity(self, update: UpdateResult, x: float, y: float, yaw: float
                      ) -> Tuple[float, float, float, FollowOutcome]:
        h = self._handle()
        r = update._to_c()
        vx, vy, wz, o = c_double(), c_double(), c_double(), c_int32()
        check(lib.intentnav_follower_next_velocity(h, byref(r), x, y, yaw, byref(vx), byref(vy),
                                                   byref(wz), byref(o)),
              self._nav._h, "follower_next_velocity")
        return vx.value, vy.value, wz.value, FollowOutcome(o.value)

    def wants_new_decision(self) -> bool:
        info = _native.new(_native.FollowerInfo)
        check(lib.intentnav_follower_get_info(self._handle(), byref(info)), self._nav._h,
              "follower_get_info")
        return bool(info.wants_new_decision)

    def reset(self) -> None:
        check(lib.intentnav_follower_reset(self._handle()), self._nav._h, "follower_reset")

    def _destroy(self, handle: int) -> None:
        lib.intentnav_follower_destroy(handle)

    def __enter__(self) -> "Follower":
        return self


__all__ = ["Navigator", "Follower", "SelectorRequest", "UpdateResult", "WindowInfo", "Frontier", "Detection",
           "Candidate", "DecisionInfo", "MapStats", "as_c_array", "IntentNavError"]
