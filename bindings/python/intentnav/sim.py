"""The simulator's C API (``intentnav/intentnav_sim.h``, libintentnav-sim): test doubles and
synthetic worlds that the SDK's own library does not carry.

:class:`SimulatedBase` is a simulated AgileX or CiA 402 mecanum base on an in-process bus,
handed to :class:`intentnav.BaseController` as a transport plug-in
(``BaseController.simulated()`` does both). :class:`Episode` is an ObjectNav episode of a
synthetic house (render, detections, step, metrics). The library is loaded on first use (see
``_native.sim_library_candidates``).
"""

from __future__ import annotations

import ctypes
import os
from ctypes import byref, c_double
from typing import Any, List, Optional, Tuple, Union

import numpy as np

from . import _native
from .enums import SimCondition
from .errors import HandleClosedError, error_for


def _check(status: int, function: str) -> None:
    if status != 0:
        raise error_for(status, _native.sim_lib().intentnav_sim_last_error().decode(
            "utf-8", "replace"), function)


class SimulatedBase:
    """intentnav_sim_can_base: the base a controller of `config` (or of the YAML base file
    `path`) expects. Close it after the controller that uses its transport."""

    def __init__(self, config: Optional[Any] = None, *,
                 path: Optional[Union[str, "os.PathLike[str]"]] = None) -> None:
        from .base import BaseConfig

        lib = _native.sim_lib()
        self._h: Optional[int] = None
        handle = ctypes.c_void_p()
        if path is not None:
            _check(lib.intentnav_sim_can_base_create_from_file(
                os.fsencode(os.fspath(path)), _native.API_VERSION, byref(handle)),
                "intentnav_sim_can_base_create_from_file")
        else:
            c, _keep = (config or BaseConfig())._to_c()
            _check(lib.intentnav_sim_can_base_create(byref(c), _native.API_VERSION, byref(handle)),
                   "intentnav_sim_can_base_create")
        self._h = handle.value
        self._transport = _native.new(_native.CanTransport)
        _check(lib.intentnav_sim_can_base_transport(self._h, byref(self._transport)),
               "intentnav_sim_can_base_transport")

    def _handle(self) -> int:
        if self._h is None:
            raise HandleClosedError("the SimulatedBase is closed")
        return self._h

    def c_transport(self) -> _native.CanTransport:
        """The intentnav_can_transport of the host's end of the bus."""
        self._handle()
        return self._transport

    def set(self, condition: SimCondition, active: bool = True) -> None:
        """RC override, e-stop, fault, silence or a power cycle (intentnav_sim_can_condition)."""
        _check(_native.sim_lib().intentnav_sim_can_base_set(self._handle(), int(condition),
                                                            int(bool(active))),
               "intentnav_sim_can_base_set")

    def velocity(self) -> Tuple[float, float, float]:
        """The twist that reached the wheels (vx, vy, wz)."""
        vx, vy, wz = c_double(), c_double(), c_double()
        _check(_native.sim_lib().intentnav_sim_can_base_velocity(self._handle(), byref(vx),
                                                                 byref(vy), byref(wz)),
               "intentnav_sim_can_base_velocity")
        return vx.value, vy.value, wz.value

    def close(self) -> None:
        h, self._h = self._h, None
        if h:
            _native.sim_lib().intentnav_sim_can_base_destroy(h)

    @property
    def closed(self) -> bool:
        return self._h is None

    def __enter__(self) -> "SimulatedBase":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


# --------------------------------------------------------------------------- episodes


class _EpisodeConfig(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("split", ctypes.c_char_p),
                ("house_index", ctypes.c_uint32), ("episode_index", ctypes.c_uint32),
                ("episodes_per_house", ctypes.c_int32), ("width", ctypes.c_int32),
                ("height", ctypes.c_int32), ("hfov", c_double), ("camera_height", c_double),
                ("motion_profile", ctypes.c_int32), ("seed", ctypes.c_uint32)]


class _EpisodeInfo(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("episode_id", ctypes.c_char * 64),
                ("goal", ctypes.c_char * 32), ("house_seed", ctypes.c_uint32),
                ("start_x", c_double), ("start_y", c_double), ("start_yaw", c_double),
                ("geodesic_distance", c_double), ("max_actions", ctypes.c_int32),
                ("width", ctypes.c_int32), ("height", ctypes.c_int32), ("fx", c_double),
                ("fy", c_double), ("cx", c_double), ("cy", c_double),
                ("camera_height", c_double), ("forward_step", c_double),
                ("turn_angle", c_double), ("step_seconds", c_double)]


class _State(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("x", c_double), ("y", c_double),
                ("yaw", c_double), ("time", c_double), ("actions", ctypes.c_int32),
                ("collisions", ctypes.c_int32), ("collided", ctypes.c_int32),
                ("done", ctypes.c_int32)]


class _Frame(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("depth", ctypes.c_void_p),
                ("depth_size", ctypes.c_size_t), ("rgb", ctypes.c_void_p),
                ("rgb_size", ctypes.c_size_t), ("camera_position", c_double * 3),
                ("camera_orientation", c_double * 4), ("stamp", c_double),
                ("detection_count", ctypes.c_size_t)]


class _Metrics(ctypes.Structure):
    _fields_ = [("struct_size", ctypes.c_uint32), ("called_stop", ctypes.c_int32),
                ("success", ctypes.c_int32), ("spl", c_double), ("soft_spl", c_double),
                ("dtg", c_double), ("geodesic_start", c_double), ("path_length", c_double),
                ("final_view_point_distance", c_double), ("actions", ctypes.c_int32),
                ("collisions", ctypes.c_int32)]


_episode_declared = False


def _episode_lib() -> Any:
    """libintentnav-sim with the episode functions declared (once)."""
    global _episode_declared
    lib = _native.sim_lib()
    if not _episode_declared:
        P, e, st = ctypes.POINTER, ctypes.c_void_p, ctypes.c_int32
        for name, res, args in (
                ("intentnav_sim_episode_config_init", None, [P(_EpisodeConfig)]),
                ("intentnav_sim_episode_create", st, [P(_EpisodeConfig), ctypes.c_uint32, P(e)]),
                ("intentnav_sim_episode_destroy", None, [e]),
                ("intentnav_sim_episode_get_info", st, [e, P(_EpisodeInfo)]),
                ("intentnav_sim_episode_get_state", st, [e, P(_State)]),
                ("intentnav_sim_episode_step", st, [e, ctypes.c_int32]),
                ("intentnav_sim_episode_step_velocity", st, [e, c_double, c_double, c_double,
                                                             c_double]),
                ("intentnav_sim_episode_render", st, [e, P(_Frame)]),
                ("intentnav_sim_episode_get_detections", st, [e, ctypes.c_void_p,
                                                              ctypes.c_size_t,
                                                              P(ctypes.c_size_t)]),
                ("intentnav_sim_episode_get_metrics", st, [e, P(_Metrics)])):
            f = getattr(lib, name)
            f.restype, f.argtypes = res, args
        _episode_declared = True
    return lib


_as_dict = _native.struct_dict


class Episode:
    """intentnav_sim_episode: an ObjectNav episode of a synthetic house (split, house index,
    episode index), rendered at the robot's true pose, scored by the simulator (context
    manager). profile: 0 wheeled, 1 quadruped (Go2), 2 humanoid (G1)."""

    def __init__(self, split: str = "val", house: int = 0, episode: int = 0, *,
                 episodes_per_house: int = 5, width: int = 640, height: int = 480,
                 camera_height: float = 0.88, profile: int = 0, seed: int = 0) -> None:
        lib = _episode_lib()
        self._h: Optional[int] = None
        c = _native.new(_EpisodeConfig)
        lib.intentnav_sim_episode_config_init(byref(c))
        self._split = split.encode("utf-8")
        c.split, c.house_index, c.episode_index = self._split, int(house), int(episode)
        c.episodes_per_house = max(int(episodes_per_house), int(episode) + 1)
        c.width, c.height, c.camera_height = int(width), int(height), float(camera_height)
        c.motion_profile, c.seed = int(profile), int(seed)
        handle = ctypes.c_void_p()
        _check(lib.intentnav_sim_episode_create(byref(c), _native.API_VERSION, byref(handle)),
               "intentnav_sim_episode_create")
        self._h = handle.value
        info = _native.new(_EpisodeInfo)
        _check(lib.intentnav_sim_episode_get_info(self._h, byref(info)),
               "intentnav_sim_episode_get_info")
        self.info = _as_dict(info)
        w, h = info.width, info.height
        self._depth = np.zeros((h, w), dtype=np.float32)
        self._rgb = np.zeros((h, w, 3), dtype=np.uint8)

    def _handle(self) -> int:
        if self._h is None:
            raise HandleClosedError("the Episode is closed")
        return self._h

    @property
    def handle(self) -> int:
        """The C handle (for intentnav.sim_dds robots)."""
        return self._handle()

    def state(self) -> dict:
        """True pose (x, y, yaw), sim time, actions, collisions, collided, done."""
        s = _native.new(_State)
        _check(_episode_lib().intentnav_sim_episode_get_state(self._handle(), byref(s)),
               "intentnav_sim_episode_get_state")
        return _as_dict(s)

    def step(self, action: int) -> None:
        """A discrete action (intentnav.Action: STOP ends and scores the episode)."""
        _check(_episode_lib().intentnav_sim_episode_step(self._handle(), int(action)),
               "intentnav_sim_episode_step")

    def step_velocity(self, vx: float, vy: float, wz: float, duration: float) -> None:
        _check(_episode_lib().intentnav_sim_episode_step_velocity(
            self._handle(), float(vx), float(vy), float(wz), float(duration)),
            "intentnav_sim_episode_step_velocity")

    def render(self) -> Tuple[np.ndarray, np.ndarray, Tuple[float, ...], Tuple[float, ...]]:
        """(depth (H, W) float32 m, rgb (H, W, 3) uint8, camera position, camera orientation
        w x y z): buffers owned by the episode, overwritten by the next render."""
        f = _native.new(_Frame)
        f.depth, f.depth_size = self._depth.ctypes.data, self._depth.nbytes
        f.rgb, f.rgb_size = self._rgb.ctypes.data, self._rgb.nbytes
        _check(_episode_lib().intentnav_sim_episode_render(self._handle(), byref(f)),
               "intentnav_sim_episode_render")
        self._detections = int(f.detection_count)
        return self._depth, self._rgb, tuple(f.camera_position), tuple(f.camera_orientation)

    def detections(self) -> List[Any]:
        """The latest render's detections as intentnav.Detection (masks copied)."""
        from ._native import Detection as CDetection
        from .navigator import Detection

        n = max(1, getattr(self, "_detections", 0))
        arr = (CDetection * n)()
        arr[0].struct_size = ctypes.sizeof(CDetection)
        count = ctypes.c_size_t()
        _check(_episode_lib().intentnav_sim_episode_get_detections(
            self._handle(), ctypes.cast(arr, ctypes.c_void_p), n, byref(count)),
            "intentnav_sim_episode_get_detections")
        out = []
        for i in range(count.value):
            c = arr[i]
            mask = None
            if c.mask:
                h, w = c.y1 - c.y0, c.x1 - c.x0
                mask = np.ctypeslib.as_array(ctypes.cast(c.mask, ctypes.POINTER(ctypes.c_uint8)),
                                             shape=(h, w)).copy()
            out.append(Detection((c.label or b"").decode("utf-8"), c.confidence,
                                 (c.x0, c.y0, c.x1, c.y1), mask))
        return out

    def metrics(self) -> dict:
        """Success, SPL, SoftSPL, DTG, path length ... scored against the simulator's truth."""
        m = _native.new(_Metrics)
        _check(_episode_lib().intentnav_sim_episode_get_metrics(self._handle(), byref(m)),
               "intentnav_sim_episode_get_metrics")
        return _as_dict(m)

    def close(self) -> None:
        h, self._h = self._h, None
        if h:
            _episode_lib().intentnav_sim_episode_destroy(h)

    @property
    def closed(self) -> bool:
        return self._h is None

    def __enter__(self) -> "Episode":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


__all__ = ["SimulatedBase", "Episode"]
