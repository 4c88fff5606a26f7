"""The DDS adapters (``libintentnav-dds``, ``intentnav/intentnav_dds.h``) through ctypes:
:class:`Ros2Waypoints` (``/way_point``, ``/vlm_target_reached``), :class:`Ros2Odometry`
(``/state_estimation``, the navigator's pose source) and :class:`Unitree` (Go2 sport / G1 loco
with the motion streamer, its watchdog, e-stop and fault latches).

Import it explicitly (``import intentnav.dds``): the library is a separate package
(``libintentnav-dds1``), found at ``$INTENTNAV_DDS_LIBRARY`` (a full path), through
``ctypes.util.find_library("intentnav-dds")``, or as ``libintentnav-dds.so.1``. Time is the
caller's monotonic clock in seconds. Threading (C API): use each handle from one thread.
"""

from __future__ import annotations

import ctypes
import os
from ctypes import POINTER, Structure, byref, c_char, c_char_p, c_double, c_int32, c_size_t
from ctypes import c_uint32, c_uint64, c_void_p
from dataclasses import dataclass, field, fields
from enum import IntEnum
from typing import Any, Callable, List, Optional, Tuple, Union

from . import _native
from ._handle import OwnedHandle
from .errors import HandleClosedError, error_for
from .navigator import Navigator, UpdateResult

# --------------------------------------------------------------------------- C mirror


class _Domain(Structure):
    _fields_ = [
        ("domain_id", c_uint32),
        ("network_interface", c_char_p),
        ("allow_multicast", c_int32),
        ("peers", c_char_p),
        ("discovery_tag", c_char_p),
    ]


class _WaypointsConfig(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("domain", _Domain),
        ("waypoint_topic", c_char_p),
        ("target_reached_topic", c_char_p),
        ("frame_id", c_char_p),
        ("target_reached_type", c_int32),
        ("depth", c_uint32),
    ]


class _WaypointsStatus(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("waypoint_subscribers", c_uint32),
        ("target_reached_subscribers", c_uint32),
        ("waypoints_published", c_uint64),
        ("target_reached_published", c_uint64),
        ("last_x", c_double),
        ("last_y", c_double),
        ("last_z", c_double),
        ("last_stamp", c_double),
    ]


class _OdometryConfig(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("domain", _Domain),
        ("topic", c_char_p),
        ("reliable", c_int32),
        ("depth", c_uint32),
        ("quaternion_norm_tolerance", c_double),
    ]


class _OdometrySample(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("stamp", c_double),
        ("frame_id", c_char * 64),
        ("child_frame_id", c_char * 64),
        ("position", c_double * 3),
        ("orientation", c_double * 4),
        ("yaw", c_double),
        ("linear", c_double * 3),
        ("angular", c_double * 3),
    ]


class _OdometryStatus(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("publishers", c_uint32),
        ("has_sample", c_int32),
        ("received", c_uint64),
        ("accepted", c_uint64),
        ("rejected_non_finite", c_uint64),
        ("rejected_quaternion", c_uint64),
        ("rejected_time_backwards", c_uint64),
        ("unmatched_publications", c_uint64),
        ("last_rejection", c_int32),
        ("last_stamp", c_double),
        ("poses_pushed", c_uint64),
    ]


class _UnitreeConfig(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("domain", _Domain),
        ("robot", c_int32),
        ("service", c_char_p),
        ("rate_hz", c_double),
        ("watchdog_s", c_double),
        ("max_vx", c_double),
        ("max_vy", c_double),
        ("max_wz", c_double),
        ("require_matched_reader", c_int32),
        ("request_timeout", c_double),
        ("g1_velocity_duration", c_double),
    ]


class _UnitreeStatus(Structure):
    _fields_ = [
        ("struct_size", c_uint32),
        ("state", c_int32),
        ("stop", c_int32),
        ("fault_code", c_int32),
        ("fault", c_char * 160),
        ("robot_readers", c_uint32),
        ("commanded_vx", c_double),
        ("commanded_vy", c_double),
        ("commanded_wz", c_double),
        ("velocity_sent", c_uint64),
        ("stops_sent", c_uint64),
        ("send_errors", c_uint64),
        ("watchdog_trips", c_uint64),
        ("last_command_time", c_double),
        ("last_stop_time", c_double),
        ("last_trip_time", c_double),
    ]


lib = _native.load_library(
    "INTENTNAV_DDS_LIBRARY", "intentnav-dds", "libintentnav-dds.so.1",
    "intentnav.dds: cannot load libintentnav-dds (package libintentnav-dds1; set "
    "INTENTNAV_DDS_LIBRARY to its full path)")
_st = c_int32
P = POINTER


def _decl(name: str, restype: Any, *argtypes: Any) -> None:
    f = getattr(lib, name)
    f.restype = restype
    f.argtypes = list(argtypes)


_decl("intentnav_dds_set_log_callback", _st, _native.LOG_FN, c_void_p, c_int32)
for _obj, _cfg, _status in (("ros2_waypoints", _WaypointsConfig, _WaypointsStatus),
                            ("ros2_odometry", _OdometryConfig, _OdometryStatus),
                            ("unitree", _UnitreeConfig, _UnitreeStatus)):
    _decl(f"intentnav_{_obj}_config_init", None, P(_cfg))
    _decl(f"intentnav_{_obj}_create", _st, P(_cfg), c_uint32, P(c_void_p))
    _decl(f"intentnav_{_obj}_create_from_yaml", _st, c_char_p, c_uint32, P(c_void_p))
    _decl(f"intentnav_{_obj}_create_from_file", _st, c_char_p, c_uint32, P(c_void_p))
    _decl(f"intentnav_{_obj}_destroy", None, c_void_p)
    _decl(f"intentnav_{_obj}_last_error", c_char_p, c_void_p)
    _decl(f"intentnav_{_obj}_get_status", _st, c_void_p, P(_status))
_decl("intentnav_ros2_waypoints_publish", _st, c_void_p, c_double, c_double, c_double, c_double)
_decl("intentnav_ros2_waypoints_publish_target_reached", _st, c_void_p, c_double, c_double,
      c_double, c_double)
_decl("intentnav_ros2_waypoints_publish_update", _st, c_void_p, P(_native.UpdateResult), c_double,
      P(c_int32))
_decl("intentnav_ros2_odometry_poll", _st, c_void_p, P(c_size_t))
_decl("intentnav_ros2_odometry_get_latest", _st, c_void_p, P(_OdometrySample))
_decl("intentnav_ros2_odometry_get_pose", _st, c_void_p, P(_native.Pose))
_decl("intentnav_ros2_odometry_push_pose", _st, c_void_p, c_void_p, P(c_int32))
_decl("intentnav_unitree_wait_for_robot", _st, c_void_p, c_double)
_decl("intentnav_unitree_set_velocity", _st, c_void_p, c_double, c_double, c_double, c_double)
_decl("intentnav_unitree_tick", _st, c_void_p, c_double)
_decl("intentnav_unitree_estop", _st, c_void_p, c_int32, c_double)
_decl("intentnav_unitree_clear_fault", _st, c_void_p, c_double)
_decl("intentnav_unitree_call", _st, c_void_p, c_int32, c_int32)

# --------------------------------------------------------------------------- enums


class TargetReachedType(IntEnum):
    POINT_STAMPED = 0
    BOOL = 1


class UnitreeRobot(IntEnum):
    GO2 = 0
    G1 = 1


class UnitreeState(IntEnum):
    NO_ROBOT = 0
    READY = 1
    ESTOP = 2
    FAULT = 3


class UnitreeStop(IntEnum):
    NONE = 0
    ESTOP = 1
    COMMAND_STALE = 2
    FAULT = 3
    IDLE = 4


class UnitreeCommand(IntEnum):
    STOP_MOVE = 0
    BALANCE_STAND = 1
    STAND_UP = 2
    STAND_DOWN = 3
    RECOVERY_STAND = 4
    DAMP = 5
    SET_FSM_ID = 6


# --------------------------------------------------------------------------- configs


@dataclass
class Domain:
    """intentnav_dds_domain: which DDS domain and network (see docs/configuration.md dds.*)."""

    domain_id: int = 0
    network_interface: str = ""
    allow_multicast: bool = True
    peers: List[str] = field(default_factory=list)
    discovery_tag: str = ""

    @staticmethod
    def loopback(domain_id: int, tag: str = "") -> "Domain":
        """Interface lo, multicast off, peer 127.0.0.1 (tests and single-host runs)."""
        return Domain(domain_id, "lo", False, ["127.0.0.1"], tag)

    def _fill(self, d: _Domain, keep: list) -> None:
        strings = [s.encode("utf-8") for s in (self.network_interface, ",".join(self.peers),
                                                self.discovery_tag)]
        keep.extend(strings)
        d.domain_id = int(self.domain_id)
        d.network_interface, d.peers, d.discovery_tag = strings
        d.allow_multicast = int(bool(self.allow_multicast))


def _init(struct_type: Any, obj: str) -> Any:
    c = struct_type()
    getattr(lib, f"intentnav_{obj}_config_init")(byref(c))
    return c


def _text(v: Optional[bytes]) -> str:
    return (v or b"").decode("utf-8")


_WD, _OD, _UD = (_init(_WaypointsConfig, "ros2_waypoints"), _init(_OdometryConfig, "ros2_odometry"),
                 _init(_UnitreeConfig, "unitree"))


@dataclass
class Ros2WaypointsConfig:
    domain: Domain = field(default_factory=Domain)
    waypoint_topic: str = _text(_WD.waypoint_topic)
    target_reached_topic: str = _text(_WD.target_reached_topic)
    frame_id: str = _text(_WD.frame_id)
    target_reached_type: TargetReachedType = TargetReachedType(_WD.target_reached_type)
    depth: int = int(_WD.depth)


@dataclass
class Ros2OdometryConfig:
    domain: Domain = field(default_factory=Domain)
    topic: str = _text(_OD.topic)
    reliable: bool = bool(_OD.reliable)
    depth: int = int(_OD.depth)
    quaternion_norm_tolerance: float = _OD.quaternion_norm_tolerance


@dataclass
class UnitreeConfig:
    domain: Domain = field(default_factory=Domain)
    robot: UnitreeRobot = UnitreeRobot(_UD.robot)
    service: str = _text(_UD.service)
    rate_hz: float = _UD.rate_hz
    watchdog_s: float = _UD.watchdog_s
    max_vx: float = _UD.max_vx
    max_vy: float = _UD.max_vy
    max_wz: float = _UD.max_wz
    require_matched_reader: bool = bool(_UD.require_matched_reader)
    request_timeout: float = _UD.request_timeout
    g1_velocity_duration: float = _UD.g1_velocity_duration


def _fill(c: Any, config: Any) -> list:
    """Copies a config dataclass into its C struct `c` (initialised by its config_init);
    returns the encoded strings the struct points to (keep them alive with it)."""
    keep: list = []
    for f in fields(config):
        v = getattr(config, f.name)
        if f.name == "domain":
            v._fill(c.domain, keep)
        elif isinstance(v, str):
            b = v.encode("utf-8")
            keep.append(b)
            setattr(c, f.name, b)
        elif isinstance(v, float):
            setattr(c, f.name, v)
        else:
            setattr(c, f.name, int(v))
    return keep


def _to_c(config: Any, struct_type: Any, obj: str) -> Tuple[Any, list]:
    c = _init(struct_type, obj)
    return c, _fill(c, config)


# --------------------------------------------------------------------------- handles


class _DdsHandle(OwnedHandle):
    _obj = ""
    _config_type: Any = None
    _struct_type: Any = None

    def __init__(self, config: Any = None, *, _yaml: Optional[str] = None,
                 _path: Optional[str] = None, _api_version: int = _native.API_VERSION) -> None:
        self._h: Optional[int] = None
        handle = c_void_p()
        if _yaml is not None:
            fn, arg = "create_from_yaml", _yaml.encode("utf-8")
        elif _path is not None:
            fn, arg = "create_from_file", os.fsencode(_path)
        else:
            c, self._keep = _to_c(config or self._config_type(), self._struct_type, self._obj)
            fn, arg = "create", byref(c)
        status = getattr(lib, f"intentnav_{self._obj}_{fn}")(arg, _api_version, byref(handle))
        self._raise(status, None, f"intentnav_{self._obj}_{fn}")
        self._h = handle.value

    @classmethod
    def from_yaml(cls, text: str) -> Any:
        """From YAML text (sections dds: and this object's; strict keys)."""
        return cls(_yaml=text)

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> Any:
        return cls(_path=os.fspath(path))

    def _raise(self, status: int, handle: Optional[int], function: str) -> None:
        if status != 0:
            msg = getattr(lib, f"intentnav_{self._obj}_last_error")(handle)
            raise error_for(status, (msg or b"").decode("utf-8", "replace"), function)

    def _check(self, status: int, function: str) -> None:
        self._raise(status, self._h, f"intentnav_{self._obj}_{function}")

    def _handle(self) -> int:
        if self._h is None:
            raise HandleClosedError(f"the {type(self).__name__} is closed")
        return self._h

    def _destroy(self, handle: int) -> None:
        getattr(lib, f"intentnav_{self._obj}_destroy")(handle)

    def _status(self, struct_type: Any) -> Any:
        s = _native.new(struct_type)
        self._check(getattr(lib, f"intentnav_{self._obj}_get_status")(self._handle(), byref(s)),
                    "get_status")
        return s


_as_dict = _native.struct_dict


class Ros2Waypoints(_DdsHandle):
    """geometry_msgs/PointStamped on /way_point and /vlm_target_reached (context manager)."""

    _obj, _config_type, _struct_type = "ros2_waypoints", Ros2WaypointsConfig, _WaypointsConfig

    def publish(self, x: float, y: float, z: float, stamp: float) -> None:
        self._check(lib.intentnav_ros2_waypoints_publish(self._handle(), x, y, z, float(stamp)),
                    "publish")

    def publish_target_reached(self, x: float, y: float, z: float, stamp: float) -> None:
        self._check(lib.intentnav_ros2_waypoints_publish_target_reached(
            self._handle(), x, y, z, float(stamp)), "publish_target_reached")

    def publish_update(self, update: UpdateResult, stamp: float) -> int:
        """From a Navigator.update result: 1 waypoint published, 2 target reached, 0 none."""
        r, published = update._to_c(), c_int32(0)
        self._check(lib.intentnav_ros2_waypoints_publish_update(
            self._handle(), byref(r), float(stamp), byref(published)), "publish_update")
        return published.value

    def status(self) -> dict:
        return _as_dict(self._status(_WaypointsStatus))


@dataclass(frozen=True)
class OdometrySample:
    stamp: float
    frame_id: str
    child_frame_id: str
    position: Tuple[float, float, float]
    orientation: Tuple[float, float, float, float]  # w, x, y, z
    yaw: float
    linear: Tuple[float, float, float]
    angular: Tuple[float, float, float]


class Ros2Odometry(_DdsHandle):
    """nav_msgs/Odometry from /state_estimation; push_pose() feeds a Navigator."""

    _obj, _config_type, _struct_type = "ros2_odometry", Ros2OdometryConfig, _OdometryConfig

    def poll(self) -> int:
        n = c_size_t(0)
        self._check(lib.intentnav_ros2_odometry_poll(self._handle(), byref(n)), "poll")
        return n.value

    def latest(self) -> OdometrySample:
        s = _native.new(_OdometrySample)
        self._check(lib.intentnav_ros2_odometry_get_latest(self._handle(), byref(s)), "get_latest")
        return OdometrySample(s.stamp, s.frame_id.decode("utf-8", "replace"),
                              s.child_frame_id.decode("utf-8", "replace"), tuple(s.position),
                              tuple(s.orientation), s.yaw, tuple(s.linear), tuple(s.angular))

    def push_pose(self, navigator: Navigator) -> bool:
        """Polls, then pushes the newest pose into `navigator` when it is new."""
        pushed = c_int32(0)
        self._check(lib.intentnav_ros2_odometry_push_pose(self._handle(), navigator.handle,
                                                          byref(pushed)), "push_pose")
        return bool(pushed.value)

    def status(self) -> dict:
        return _as_dict(self._status(_OdometryStatus))


class Unitree(_DdsHandle):
    """A Unitree Go2 / G1 driven with streamed velocity commands (see intentnav_dds.h)."""

    _obj, _config_type, _struct_type = "unitree", UnitreeConfig, _UnitreeConfig

    def wait_for_robot(self, timeout_s: float) -> None:
        self._check(lib.intentnav_unitree_wait_for_robot(self._handle(), float(timeout_s)),
                    "wait_for_robot")

    def set_velocity(self, vx: float, vy: float, wz: float, now: float) -> None:
        self._check(lib.intentnav_unitree_set_velocity(self._handle(), vx, vy, wz, float(now)),
                    "set_velocity")

    def tick(self, now: float) -> None:
        self._check(lib.intentnav_unitree_tick(self._handle(), float(now)), "tick")

    def estop(self, engaged: bool, now: float) -> None:
        self._check(lib.intentnav_unitree_estop(self._handle(), int(bool(engaged)), float(now)),
                    "estop")

    def clear_fault(self, now: float) -> None:
        self._check(lib.intentnav_unitree_clear_fault(self._handle(), float(now)), "clear_fault")

    def call(self, command: UnitreeCommand, argument: int = 0) -> None:
        self._check(lib.intentnav_unitree_call(self._handle(), int(command), int(argument)),
                    "call")

    def status(self) -> dict:
        d = _as_dict(self._status(_UnitreeStatus))
        d["state"], d["stop"] = UnitreeState(d["state"]), UnitreeStop(d["stop"])
        return d


_log_keepalive: List[Any] = []


def set_log_callback(fn: Optional[Callable[[int, str], None]], min_level: int = 2) -> None:
    """Routes libintentnav-dds's log to fn(level, message) (None: stderr)."""
    if fn is None:
        cb = _native.LOG_FN()
    else:
        def cb_py(level: int, message: bytes, _user: Any) -> None:
            fn(level, message.decode("utf-8", "replace"))
        cb = _native.LOG_FN(cb_py)
    status = lib.intentnav_dds_set_log_callback(cb, None, int(min_level))
    if status != 0:
        raise error_for(status, "", "intentnav_dds_set_log_callback")
    _log_keepalive[:] = [cb]


__all__ = ["Domain", "Ros2Waypoints", "Ros2WaypointsConfig", "Ros2Odometry", "Ros2OdometryConfig",
           "OdometrySample", "Unitree", "UnitreeConfig", "UnitreeRobot", "UnitreeState",
           "UnitreeStop", "UnitreeCommand", "TargetReachedType", "set_log_callback"]
