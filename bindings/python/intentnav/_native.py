"""Loading of ``libintentnav`` and the ctypes mirror of ``intentnav/intentnav.h``.

Everything here is private: the public classes (:class:`intentnav.Navigator`,
:class:`intentnav.BaseController`) wrap it. The structures below mirror the C header field
by field (same order, same C types); each starts with ``struct_size``, which the wrappers
set to ``ctypes.sizeof`` of the structure.

The library is found, in order, at ``$INTENTNAV_LIBRARY`` (a full path), through
``ctypes.util.find_library("intentnav")``, or as ``libintentnav.so.1``. The simulator's
library (``intentnav_sim.h``, for :mod:`intentnav.sim`) is loaded on first use, from
``$INTENTNAV_SIM_LIBRARY``, beside the loaded ``libintentnav``, the linker path, or as
``libintentnav-sim.so.1``.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
from ctypes import (
    CFUNCTYPE,
    POINTER,
    Structure,
    c_char,
    c_char_p,
    c_double,
    c_int32,
    c_size_t,
    c_uint8,
    c_uint32,
    c_uint64,
    c_void_p,
)
from typing import Any, Optional

#: The C API version (MAJOR*10000 + MINOR*100 + PATCH) this package was written against:
#: INTENTNAV_API_VERSION of the header, passed to every create call.
EXPECTED_MAJOR = 1
EXPECTED_MINOR = 0
EXPECTED_PATCH = 0
API_VERSION = EXPECTED_MAJOR * 10000 + EXPECTED_MINOR * 100 + EXPECTED_PATCH

# --------------------------------------------------------------------------- structures


class Pose(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("stamp", c_double),
        ("position", c_double * 3),
        ("orientation", c_double * 4),
    ]


class DepthFrame(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("stamp", c_double),
        ("data", c_void_p),
        ("width", c_int32),
        ("height", c_int32),
        ("stride_bytes", c_size_t),
        ("encoding", c_int32),
        ("fx", c_double),
        ("fy", c_double),
        ("cx", c_double),
        ("cy", c_double),
        ("has_camera_pose", c_int32),
        ("camera_position", c_double * 3),
        ("camera_orientation", c_double * 4),
        ("data_size", c_size_t),  # 0.5
    ]


class LidarScan(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("stamp", c_double),
        ("points", c_void_p),
        ("count", c_size_t),
        ("stride_floats", c_size_t),
        ("frame", c_int32),
        ("data_size", c_size_t),  # 0.5
    ]


class WindowInfo(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("width", c_int32),
        ("height", c_int32),
        ("row0", c_int32),
        ("col0", c_int32),
        ("resolution", c_double),
        ("origin_x", c_double),
        ("origin_y", c_double),
        ("agent_row", c_int32),
        ("agent_col", c_int32),
    ]


class Frontier(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("x", c_double),
        ("y", c_double),
        ("row", c_int32),
        ("col", c_int32),
        ("size_cells", c_uint32),
    ]


class MapStats(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("tiles", c_uint64),
        ("memory_bytes", c_uint64),
    ]


class SelectorStats(Structure):
    _fields_ = [("struct_size", c_uint32)] + [(name, c_uint64) for name in (
        "requests", "answered", "errors", "invalid", "timeouts", "fallbacks", "stale",
        "late_answers", "hung_workers")]


class RgbFrame(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("stamp", c_double),
        ("data", c_void_p),
        ("width", c_int32),
        ("height", c_int32),
        ("stride_bytes", c_size_t),
        ("encoding", c_int32),
        ("panorama", c_int32),
        ("fx", c_double),
        ("fy", c_double),
        ("cx", c_double),
        ("cy", c_double),
        ("data_size", c_size_t),  # 0.5
    ]


class Detection(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("label", c_char_p),
        ("confidence", c_double),
        ("x0", c_int32),
        ("y0", c_int32),
        ("x1", c_int32),
        ("y1", c_int32),
        ("mask", c_void_p),
        ("mask_size", c_size_t),  # 0.5
    ]


class UpdateResult(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("state", c_int32),
        ("has_waypoint", c_int32),
        ("is_target", c_int32),
        ("waypoint_x", c_double),
        ("waypoint_y", c_double),
        ("decision", c_uint64),
        ("new_decision", c_int32),
        ("trigger", c_int32),
        ("candidate_count", c_int32),
    ]


class Candidate(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("id", c_int32),
        ("type", c_int32),
        ("inside_crop", c_int32),
        ("x", c_double),
        ("y", c_double),
        ("row", c_int32),
        ("col", c_int32),
        ("pixel_row", c_double),
        ("pixel_col", c_double),
        ("feature", c_double * 3),
        ("geodesic", c_double),
        ("frontier_size", c_uint32),
        ("chosen", c_int32),
        ("probability", c_double),
        ("followed", c_int32),
        ("trajectory_distance", c_double),
    ]


class DecisionInfo(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("trigger", c_int32),
        ("id", c_uint64),
        ("stamp", c_double),
        ("chosen", c_int32),
        ("candidate_count", c_uint32),
    ]


class ImageView(Structure):
    _fields_ = [
        ("data", c_void_p),
        ("width", c_int32),
        ("height", c_int32),
        ("stride_bytes", c_size_t),
    ]


class SelectorRequest(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("goal", c_char_p),
        ("agent_x", c_double),
        ("agent_y", c_double),
        ("agent_yaw", c_double),
        ("candidate_count", c_size_t),
        ("candidates", c_void_p),
        ("candidate_stride", c_size_t),
        ("prompt", c_char_p),
        ("prompt_length", c_size_t),
        ("bev", ImageView),
        ("images", POINTER(ImageView)),
        ("image_ids", POINTER(c_uint64)),  # since 0.6
    ]


SELECT_FN = CFUNCTYPE(c_int32, POINTER(SelectorRequest), POINTER(c_double), c_void_p)


class SelectorPlugin(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("name", c_char_p),
        ("select", SELECT_FN),
        ("user_data", c_void_p),
        ("wants_images", c_int32),
    ]


class WaypointEvent(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("kind", c_int32),
        ("stamp", c_double),
        ("x", c_double),
        ("y", c_double),
        ("is_target", c_int32),
        ("decision", c_uint64),
    ]


WAYPOINT_FN = CFUNCTYPE(None, POINTER(WaypointEvent), c_void_p)
LOG_FN = CFUNCTYPE(None, c_int32, c_char_p, c_void_p)


class Latency(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("count", c_uint64),
        ("mean_ms", c_double),
        ("std_ms", c_double),
        ("median_ms", c_double),
        ("max_ms", c_double),
    ]


class FollowerOptions(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("lookahead", c_double),
        ("turn_angle", c_double),
        ("goal_tolerance", c_double),
        ("max_speed", c_double),
        ("max_turn_rate", c_double),
        ("heading_gain", c_double),
        ("stuck_steps", c_int32),
        ("stuck_distance", c_double),
        ("replan_period", c_int32),
        ("max_failed_plans", c_int32),
        ("sweep_turn_rate", c_double),
    ]


class FollowerInfo(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("wants_new_decision", c_int32),
        ("replans", c_int32),
        ("stuck_events", c_int32),
        ("path_points", c_uint32),
    ]


class BaseConfig(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("protocol", c_int32),
        ("transport", c_char_p),
        ("slcan_bitrate", c_uint32),
        ("max_vx", c_double),
        ("max_vy", c_double),
        ("max_wz", c_double),
        ("max_ax", c_double),
        ("max_ay", c_double),
        ("max_aw", c_double),
        ("command_rate", c_double),
        ("command_timeout", c_double),
        ("pose_timeout", c_double),
        ("feedback_timeout", c_double),
    ]


class CanFrame(Structure):
    _fields_ = [
        ("id", c_uint32),
        ("extended", c_uint8),
        ("remote", c_uint8),
        ("dlc", c_uint8),
        ("data", c_uint8 * 8),
    ]


class CanTransport(Structure):
    """intentnav_can_transport: the callbacks are C function pointers (filled by the
    simulator's library, or by a ctypes CFUNCTYPE a caller keeps alive)."""

    _fields_ = [
        ("struct_size", c_uint32),
        ("user", c_void_p),
        ("send", c_void_p),
        ("receive", c_void_p),
        ("poll", c_void_p),
        ("bus_state", c_void_p),
        ("close", c_void_p),
    ]


class BaseStatus(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("state", c_int32),
        ("stop", c_int32),
        ("fault_code", c_uint32),
        ("fault", c_char * 160),
        ("commanded_vx", c_double),
        ("commanded_vy", c_double),
        ("commanded_wz", c_double),
        ("measured_vx", c_double),
        ("measured_vy", c_double),
        ("measured_wz", c_double),
        ("odometry_x", c_double),
        ("odometry_y", c_double),
        ("odometry_yaw", c_double),
        ("last_feedback", c_double),
        ("commands_sent", c_uint64),
        ("watchdog_trips", c_uint64),
        ("last_trip_time", c_double),
        ("bus_state", c_int32),
        ("bus_tx_frames", c_uint64),
        ("bus_rx_frames", c_uint64),
        ("bus_error_frames", c_uint64),
    ]


def new(struct_type: Any) -> Any:
    """A zeroed instance of a C structure with ``struct_size`` set."""
    s = struct_type()
    s.struct_size = ctypes.sizeof(struct_type)
    return s


# --------------------------------------------------------------------------- loading


def library_candidates(env_var: str = "INTENTNAV_LIBRARY", name: str = "intentnav",
                       soname: str = "libintentnav.so.1") -> list:
    """Paths / names tried, in order, to load a library of the SDK: ``$env_var`` (a full
    path), ``ctypes.util.find_library(name)``, then ``soname``."""
    names = []
    env = os.environ.get(env_var)
    if env:
        names.append(env)
    found = ctypes.util.find_library(name)
    if found:
        names.append(found)
    names.append(soname)
    return names


def load_library(env_var: str = "INTENTNAV_LIBRARY", name: str = "intentnav",
                 soname: str = "libintentnav.so.1",
                 hint: str = "intentnav: cannot load the C library (set INTENTNAV_LIBRARY to "
                             "the full path of libintentnav.so)") -> ctypes.CDLL:
    """The first of library_candidates() that loads; ImportError(hint + reasons) otherwise."""
    errors = []
    for candidate in library_candidates(env_var, name, soname):
        try:
            return ctypes.CDLL(candidate)
        except OSError as e:  # try the next candidate
            errors.append(f"{candidate}: {e}")
            if candidate == os.environ.get(env_var):
                # An explicit path that fails is an error, not something to fall back from.
                break
    raise ImportError(hint + ": " + "; ".join(errors))


def split_version(number: int) -> tuple:
    """(major, minor, patch) of a MAJOR*10000 + MINOR*100 + PATCH number."""
    return number // 10000, (number // 100) % 100, number % 100


def check_version(library_version: int, expected: int = API_VERSION) -> None:
    """Raises ImportError unless a library of `library_version` serves this package.

    A different major, or an older minor than the package expects, is refused (the same
    rule the library applies to the api_version passed to its create functions)."""
    lmaj, lmin, lpat = split_version(library_version)
    emaj, emin, _ = split_version(expected)
    if lmaj != emaj or lmin < emin:
        raise ImportError(
            f"intentnav: library version {lmaj}.{lmin}.{lpat} is incompatible with the Python "
            f"bindings, which need {emaj}.{emin}.x (same major, minor >= {emin})"
        )


lib = load_library()

_nav = c_void_p  # intentnav_navigator*
_status = c_int32


#: Names of the C functions given argtypes / restype below.
DECLARED: set = set()


def _decl(name: str, restype: Any, *argtypes: Any) -> None:
    DECLARED.add(name)
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)


def _decl_optional(name: str, restype: Any, *argtypes: Any) -> bool:
    """As _decl for a function newer libraries have; False when this one lacks it."""
    DECLARED.add(name)
    if not hasattr(lib, name):
        return False
    _decl(name, restype, *argtypes)
    return True


P = POINTER
_decl("intentnav_version", c_uint32)
_decl("intentnav_version_string", c_char_p)
_decl("intentnav_status_name", c_char_p, c_int32)
_decl("intentnav_last_error", c_char_p, _nav)
_decl("intentnav_set_log_callback", _status, LOG_FN, c_void_p, c_int32)
_decl("intentnav_navigator_create", _status, c_char_p, c_uint32, P(_nav))
_decl("intentnav_navigator_create_from_file", _status, c_char_p, c_uint32, P(_nav))
_decl("intentnav_navigator_destroy", None, _nav)
_decl("intentnav_navigator_push_pose", _status, _nav, P(Pose))
_decl("intentnav_navigator_push_depth", _status, _nav, P(DepthFrame))
_decl("intentnav_navigator_push_lidar", _status, _nav, P(LidarScan))
_decl("intentnav_navigator_get_window", _status, _nav, c_int32, P(WindowInfo))
_decl("intentnav_navigator_read_layer", _status, _nav, c_int32, c_int32, c_void_p, c_size_t, c_size_t)
_decl("intentnav_navigator_update_frontiers", _status, _nav, P(c_size_t))
_decl("intentnav_navigator_get_frontiers", _status, _nav, P(Frontier), c_size_t, P(c_size_t))
_decl("intentnav_navigator_get_frontier_cells", _status, _nav, c_size_t, c_void_p, c_size_t, P(c_size_t))
_decl("intentnav_navigator_get_map_stats", _status, _nav, P(MapStats))
_decl("intentnav_navigator_push_rgb", _status, _nav, P(RgbFrame))
_decl("intentnav_navigator_push_detections", _status, _nav, c_double, c_void_p, c_size_t)
_decl("intentnav_navigator_set_goal", _status, _nav, c_char_p)
_decl("intentnav_navigator_reset", _status, _nav)
_decl("intentnav_navigator_update", _status, _nav, c_double, P(UpdateResult))
_decl("intentnav_navigator_wait_for_decision", _status, _nav, c_double)
_decl("intentnav_navigator_request_decision", _status, _nav, c_int32)
_decl("intentnav_navigator_get_decision", _status, _nav, P(DecisionInfo))
_decl("intentnav_navigator_get_candidate_count", _status, _nav, P(c_size_t))
_decl("intentnav_navigator_get_candidate", _status, _nav, c_size_t, P(Candidate))
_decl("intentnav_navigator_get_candidate_image", _status, _nav, c_size_t, c_void_p, c_size_t, P(c_int32), P(c_int32))
_decl("intentnav_navigator_render_bev", _status, _nav, c_int32, c_void_p, c_size_t, P(c_int32), P(c_int32))
_decl("intentnav_navigator_save_bev_png", _status, _nav, c_int32, c_char_p)
_decl("intentnav_navigator_get_prompt", _status, _nav, c_char_p, c_size_t, P(c_size_t))
_decl("intentnav_navigator_set_selector", _status, _nav, P(SelectorPlugin))
_decl("intentnav_navigator_load_selector", _status, _nav, c_char_p)
_decl("intentnav_navigator_set_waypoint_callback", _status, _nav, WAYPOINT_FN, c_void_p)
_decl("intentnav_navigator_plan_path", _status, _nav, c_double, c_double, c_void_p, c_size_t, P(c_size_t))
_decl("intentnav_navigator_get_latency", _status, _nav, c_int32, P(Latency))
_decl("intentnav_navigator_get_selector_stats", _status, _nav, P(SelectorStats))
_decl("intentnav_navigator_reset_latency", _status, _nav)
_fol = c_void_p
_decl("intentnav_follower_options_default", _status, P(FollowerOptions))
_decl("intentnav_follower_create", _status, _nav, P(FollowerOptions), P(_fol))
_decl("intentnav_follower_destroy", None, _fol)
_decl("intentnav_follower_next_action", _status, _fol, P(UpdateResult), c_double, c_double, c_double, P(c_int32), P(c_int32))
_decl("intentnav_follower_next_velocity", _status, _fol, P(UpdateResult), c_double, c_double, c_double, P(c_double), P(c_double), P(c_double), P(c_int32))
_decl("intentnav_follower_get_info", _status, _fol, P(FollowerInfo))
_decl("intentnav_follower_reset", _status, _fol)
_base = c_void_p
_decl("intentnav_base_config_init", None, P(BaseConfig))
_decl("intentnav_base_create", _status, P(BaseConfig), c_uint32, P(_base))
#: intentnav_base_create_from_file (YAML base configuration): present in newer 0.3 builds.
HAS_BASE_CREATE_FROM_FILE = _decl_optional("intentnav_base_create_from_file", _status, c_char_p,
                                           c_uint32, P(_base))
_decl("intentnav_base_destroy", None, _base)
_decl("intentnav_base_last_error", c_char_p, _base)
_decl("intentnav_base_enable", _status, _base, c_double)
_decl("intentnav_base_set_velocity", _status, _base, c_double, c_double, c_double, c_double)
_decl("intentnav_base_follow", _status, _base, _nav)
_decl("intentnav_base_set_update", _status, _base, P(UpdateResult), c_double)
_decl("intentnav_base_set_pose", _status, _base, c_double, c_double, c_double, c_double)
_decl("intentnav_base_tick", _status, _base, c_double)
_decl("intentnav_base_estop", _status, _base, c_int32, c_double)
_decl("intentnav_base_clear_fault", _status, _base, c_double)
_decl("intentnav_base_get_status", _status, _base, P(BaseStatus))
_decl("intentnav_base_create_with_transport", _status, P(BaseConfig), P(CanTransport), c_uint32,
      P(_base))
_decl("intentnav_base_create_from_file_with_transport", _status, c_char_p, P(CanTransport),
      c_uint32, P(_base))

check_version(int(lib.intentnav_version()))


_sim_lib: Optional[ctypes.CDLL] = None


def sim_library_candidates() -> list:
    """Paths / names tried, in order, to load libintentnav-sim."""
    names = []
    env = os.environ.get("INTENTNAV_SIM_LIBRARY")
    if env:
        names.append(env)
    here = getattr(lib, "_name", None)
    if here and os.path.sep in here:
        names.append(os.path.join(os.path.dirname(here), "libintentnav-sim.so.%d" % EXPECTED_MAJOR))
    found = ctypes.util.find_library("intentnav-sim")
    if found:
        names.append(found)
    names.append("libintentnav-sim.so.%d" % EXPECTED_MAJOR)
    return names


def sim_lib() -> ctypes.CDLL:
    """libintentnav-sim, loaded and declared on first use (ImportError when absent)."""
    global _sim_lib
    if _sim_lib is not None:
        return _sim_lib
    errors = []
    for name in sim_library_candidates():
        try:
            s = ctypes.CDLL(name)
            break
        except OSError as e:
            errors.append(f"{name}: {e}")
    else:
        raise ImportError("intentnav: cannot load the simulator library libintentnav-sim (set "
                          "INTENTNAV_SIM_LIBRARY; Debian: libintentnav-sim1): " + "; ".join(errors))

    def d(name: str, restype: Any, *argtypes: Any) -> None:
        f = getattr(s, name)
        f.restype = restype
        f.argtypes = list(argtypes)

    sim = c_void_p
    d("intentnav_sim_version", c_uint32)
    d("intentnav_sim_last_error", c_char_p)
    d("intentnav_sim_can_base_create", _status, P(BaseConfig), c_uint32, P(sim))
    d("intentnav_sim_can_base_create_from_file", _status, c_char_p, c_uint32, P(sim))
    d("intentnav_sim_can_base_destroy", None, sim)
    d("intentnav_sim_can_base_transport", _status, sim, P(CanTransport))
    d("intentnav_sim_can_base_set", _status, sim, c_int32, c_int32)
    d("intentnav_sim_can_base_velocity", _status, sim, P(c_double), P(c_double), P(c_double))
    check_version(int(s.intentnav_sim_version()))
    _sim_lib = s
    return s


def status_name(status: int) -> str:
    """intentnav_status_name: "TIME_BACKWARDS", or "UNKNOWN_STATUS"."""
    return lib.intentnav_status_name(int(status)).decode("utf-8", "replace")


def last_error(handle: Optional[int]) -> str:
    """intentnav_last_error of a navigator handle, or this thread's (None)."""
    msg = lib.intentnav_last_error(handle)
    return msg.decode("utf-8", "replace") if msg else ""


def base_last_error(handle: Optional[int]) -> str:
    msg = lib.intentnav_base_last_error(handle)
    return msg.decode("utf-8", "replace") if msg else ""


def byref_or_none(obj: Any) -> Any:
    return None if obj is None else ctypes.byref(obj)


c_uint8_p = POINTER(c_uint8)


def struct_dict(s: Any) -> dict:
    """The fields of a C status / info structure after struct_size, bytes decoded."""
    out = {}
    for name, _ in s._fields_[1:]:
        v = getattr(s, name)
        out[name] = v.decode("utf-8", "replace") if isinstance(v, bytes) else v
    return out


def declare(library: Any, name: str, restype: Any, *argtypes: Any) -> None:
    """Sets the result and argument types of `library`'s function `name`."""
    f = getattr(library, name)
    f.restype = restype
    f.argtypes = list(argtypes)
