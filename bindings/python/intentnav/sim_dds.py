"""The simulated DDS robots (``libintentnav-sim-dds``, ``intentnav/intentnav_sim_dds.h``)
through ctypes: :class:`SimRos2Robot` (a ROS 2 robot with its own local planner: subscribes
``/way_point`` and ``/vlm_target_reached``, publishes ``/state_estimation``) and
:class:`SimUnitreeRobot` (a Go2 / G1 serving the sport / loco requests), each a DDS
participant of its own that moves an :class:`intentnav.sim.Episode`'s agent. Test doubles
for samples and dry runs: the real robot replaces them.

Import it explicitly (``import intentnav.sim_dds``): the library is its own package
(``libintentnav-sim-dds1``), found at ``$INTENTNAV_SIM_DDS_LIBRARY`` (a full path), through
``ctypes.util.find_library("intentnav-sim-dds")``, or as ``libintentnav-sim-dds.so.1``.
Create the intentnav.dds handles of a domain first and close the robots first. Use a robot
and its episode from one thread; the episode must outlive the robot.
"""

from __future__ import annotations

import functools

from ctypes import POINTER, Structure, byref, c_char, c_char_p, c_double, c_int32, c_uint32
from ctypes import c_uint64, c_void_p
from dataclasses import dataclass, field
from typing import Any, Optional

from . import _native
from ._handle import OwnedHandle
from .dds import Domain, UnitreeRobot, _Domain, _fill, _text
from .errors import HandleClosedError, error_for
from .sim import Episode


class _Ros2RobotConfig(Structure):
    _fields_ = [("struct_size", c_uint32), ("domain", _Domain), ("waypoint_topic", c_char_p),
                ("target_reached_topic", c_char_p), ("odometry_topic", c_char_p),
                ("frame_id", c_char_p), ("child_frame_id", c_char_p), ("max_speed", c_double),
                ("max_turn_rate", c_double), ("lookahead", c_double),
                ("arrive_distance", c_double), ("spin_without_waypoint", c_int32)]


class _Ros2RobotStatus(Structure):
    _fields_ = [("struct_size", c_uint32), ("waypoint_publishers", c_uint32),
                ("odometry_subscribers", c_uint32), ("waypoints_received", c_uint64),
                ("target_reached_received", c_uint64), ("odometry_published", c_uint64),
                ("unreachable_waypoints", c_uint64), ("has_waypoint", c_int32),
                ("waypoint_x", c_double), ("waypoint_y", c_double), ("vx", c_double),
                ("wz", c_double), ("last_tick", c_double)]


class _UnitreeRobotConfig(Structure):
    _fields_ = [("struct_size", c_uint32), ("domain", _Domain), ("robot", c_int32),
                ("service", c_char_p), ("go2_move_hold", c_double)]


class _UnitreeRobotStatus(Structure):
    _fields_ = [("struct_size", c_uint32), ("requests", c_uint64), ("move_requests", c_uint64),
                ("stop_requests", c_uint64), ("malformed_requests", c_uint64),
                ("unknown_api_requests", c_uint64), ("replies_sent", c_uint64),
                ("vx", c_double), ("vy", c_double), ("wz", c_double),
                ("last_stop_time", c_double), ("mode", c_char * 32), ("fsm_id", c_int32)]


# libintentnav-sim-dds needs libintentnav-sim (and libintentnav-dds): loaded first, the
# dynamic linker resolves them by SONAME whatever the library path.
_native.sim_lib()
lib = _native.load_library(
    "INTENTNAV_SIM_DDS_LIBRARY", "intentnav-sim-dds", "libintentnav-sim-dds.so.1",
    "intentnav.sim_dds: cannot load libintentnav-sim-dds (package libintentnav-sim-dds1; set "
    "INTENTNAV_SIM_DDS_LIBRARY to its full path)")
_st = c_int32
P = POINTER
_decl = functools.partial(_native.declare, lib)


_decl("intentnav_sim_dds_version", c_uint32)
_decl("intentnav_sim_dds_last_error", c_char_p)
for _obj, _cfg, _status in (("ros2_robot", _Ros2RobotConfig, _Ros2RobotStatus),
                            ("unitree_robot", _UnitreeRobotConfig, _UnitreeRobotStatus)):
    _decl(f"intentnav_sim_{_obj}_config_init", None, P(_cfg))
    _decl(f"intentnav_sim_{_obj}_create", _st, P(_cfg), c_void_p, c_uint32, P(c_void_p))
    _decl(f"intentnav_sim_{_obj}_destroy", None, c_void_p)
    _decl(f"intentnav_sim_{_obj}_tick", _st, c_void_p, c_double)
    _decl(f"intentnav_sim_{_obj}_get_status", _st, c_void_p, P(_status))
_decl("intentnav_sim_ros2_robot_wait_for_peers", _st, c_void_p, c_double)
_decl("intentnav_sim_ros2_robot_wait_for_waypoints", _st, c_void_p, c_uint64, c_double)
_decl("intentnav_sim_unitree_robot_wait_for_requests", _st, c_void_p, c_uint64, c_double)
_native.check_version(int(lib.intentnav_sim_dds_version()))


def _init(struct_type: Any, obj: str) -> Any:
    c = struct_type()
    getattr(lib, f"intentnav_sim_{obj}_config_init")(byref(c))
    return c


_RD, _UD = _init(_Ros2RobotConfig, "ros2_robot"), _init(_UnitreeRobotConfig, "unitree_robot")


@dataclass
class SimRos2RobotConfig:
    domain: Domain = field(default_factory=Domain)
    waypoint_topic: str = _text(_RD.waypoint_topic)
    target_reached_topic: str = _text(_RD.target_reached_topic)
    odometry_topic: str = _text(_RD.odometry_topic)
    frame_id: str = _text(_RD.frame_id)
    child_frame_id: str = _text(_RD.child_frame_id)
    max_speed: float = _RD.max_speed
    max_turn_rate: float = _RD.max_turn_rate
    lookahead: float = _RD.lookahead
    arrive_distance: float = _RD.arrive_distance
    spin_without_waypoint: bool = bool(_RD.spin_without_waypoint)


@dataclass
class SimUnitreeRobotConfig:
    domain: Domain = field(default_factory=Domain)
    robot: UnitreeRobot = UnitreeRobot(_UD.robot)
    service: str = _text(_UD.service)
    go2_move_hold: float = _UD.go2_move_hold


def _to_c(config: Any, struct_type: Any, obj: str) -> Any:
    c = _init(struct_type, obj)
    return c, _fill(c, config)


def _check(status: int, function: str) -> None:
    if status != 0:
        msg = lib.intentnav_sim_dds_last_error()
        raise error_for(status, (msg or b"").decode("utf-8", "replace"), function)


class _SimRobot(OwnedHandle):
    _obj = ""
    _config_type: Any = None
    _struct_type: Any = None
    _status_type: Any = None

    def __init__(self, episode: Episode, config: Any = None) -> None:
        self._h: Optional[int] = None
        self._episode = episode  # the episode must outlive the robot
        c, self._keep = _to_c(config or self._config_type(), self._struct_type, self._obj)
        handle = c_void_p()
        _check(getattr(lib, f"intentnav_sim_{self._obj}_create")(
            byref(c), episode.handle, _native.API_VERSION, byref(handle)),
            f"intentnav_sim_{self._obj}_create")
        self._h = handle.value

    def _handle(self) -> int:
        if self._h is None:
            raise HandleClosedError(f"the {type(self).__name__} is closed")
        return self._h

    def _destroy(self, handle: int) -> None:
        getattr(lib, f"intentnav_sim_{self._obj}_destroy")(handle)

    def tick(self, now: float) -> None:
        """Moves the episode's agent from the previous tick to `now` (one episode step)."""
        _check(getattr(lib, f"intentnav_sim_{self._obj}_tick")(self._handle(), float(now)),
               f"intentnav_sim_{self._obj}_tick")

    def status(self) -> dict:
        s = _native.new(self._status_type)
        _check(getattr(lib, f"intentnav_sim_{self._obj}_get_status")(self._handle(), byref(s)),
               f"intentnav_sim_{self._obj}_get_status")
        return _native.struct_dict(s)


class SimRos2Robot(_SimRobot):
    """intentnav_sim_ros2_robot (context manager)."""

    _obj, _config_type, _struct_type = "ros2_robot", SimRos2RobotConfig, _Ros2RobotConfig
    _status_type = _Ros2RobotStatus

    def wait_for_peers(self, timeout: float = 10.0) -> None:
        _check(lib.intentnav_sim_ros2_robot_wait_for_peers(self._handle(), float(timeout)),
               "intentnav_sim_ros2_robot_wait_for_peers")

    def wait_for_waypoints(self, count: int, timeout: float = 2.0) -> None:
        _check(lib.intentnav_sim_ros2_robot_wait_for_waypoints(self._handle(), int(count),
                                                               float(timeout)),
               "intentnav_sim_ros2_robot_wait_for_waypoints")


class SimUnitreeRobot(_SimRobot):
    """intentnav_sim_unitree_robot (context manager)."""

    _obj, _config_type, _struct_type = "unitree_robot", SimUnitreeRobotConfig, _UnitreeRobotConfig
    _status_type = _UnitreeRobotStatus

    def wait_for_requests(self, count: int, timeout: float = 2.0) -> None:
        _check(lib.intentnav_sim_unitree_robot_wait_for_requests(self._handle(), int(count),
                                                                 float(timeout)),
               "intentnav_sim_unitree_robot_wait_for_requests")


__all__ = ["SimRos2Robot", "SimRos2RobotConfig", "SimUnitreeRobot", "SimUnitreeRobotConfig"]
