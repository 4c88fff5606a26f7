"""The :class:`BaseController`: a CAN wheeled base driven through ``intentnav_base_*``.

Time is the caller's monotonic clock in seconds (pass the same clock to every call). A bus
the library does not open itself is a transport plug-in: :meth:`BaseController.simulated`
drives the simulator's base (libintentnav-sim, :class:`intentnav.sim.SimulatedBase`),
advanced by tick(), so dry runs and tests need no CAN hardware. Threading (C API): one
thread per base handle.
"""

from __future__ import annotations

import ctypes
import os
from ctypes import byref
from dataclasses import dataclass, fields
from typing import Any, Optional, Tuple, Union

from . import _native
from ._native import lib
from .enums import BaseProtocol, BaseState, BaseStop, SimCondition
from ._handle import OwnedHandle
from .errors import HandleClosedError, check, error_for
from .navigator import Navigator, UpdateResult


def _c_defaults() -> _native.BaseConfig:
    c = _native.BaseConfig()
    lib.intentnav_base_config_init(byref(c))
    return c


_D = _c_defaults()


@dataclass
class BaseConfig:
    """intentnav_base_config; the defaults are the library's (intentnav_base_config_init)."""

    protocol: BaseProtocol = BaseProtocol(_D.protocol)
    transport: str = (_D.transport or b"socketcan:can0").decode()
    slcan_bitrate: int = int(_D.slcan_bitrate)
    max_vx: float = _D.max_vx
    max_vy: float = _D.max_vy
    max_wz: float = _D.max_wz
    max_ax: float = _D.max_ax
    max_ay: float = _D.max_ay
    max_aw: float = _D.max_aw
    command_rate: float = _D.command_rate
    command_timeout: float = _D.command_timeout
    pose_timeout: float = _D.pose_timeout
    feedback_timeout: float = _D.feedback_timeout

    def _to_c(self) -> Tuple[_native.BaseConfig, bytes]:
        c = _c_defaults()
        transport = self.transport.encode("utf-8")
        for f in fields(self):
            if f.name != "transport":
                setattr(c, f.name, int(getattr(self, f.name)) if f.name in ("protocol", "slcan_bitrate")
                        else float(getattr(self, f.name)))
        c.transport = transport
        return c, transport


@dataclass(frozen=True)
class BaseStatus:
    """intentnav_base_get_status."""

    state: BaseState
    stop: BaseStop
    fault_code: int
    fault: str
    commanded_vx: float
    commanded_vy: float
    commanded_wz: float
    measured_vx: float
    measured_vy: float
    measured_wz: float
    odometry_x: float
    odometry_y: float
    odometry_yaw: float
    last_feedback: float
    commands_sent: int
    watchdog_trips: int
    last_trip_time: float
    bus_state: int
    bus_tx_frames: int
    bus_rx_frames: int
    bus_error_frames: int


class BaseController(OwnedHandle):
    """A safe CAN base controller (context manager). Velocity mode by default; follow()
    switches to the navigator's waypoints."""

    def __init__(self, config: Optional[BaseConfig] = None, *,
                 transport: Optional[Any] = None,
                 _path: Optional[str] = None,
                 _api_version: int = _native.API_VERSION) -> None:
        """transport: a transport plug-in (an object with ``c_transport()`` returning an
        ``_native.CanTransport``, e.g. :class:`intentnav.sim.SimulatedBase`; it must outlive
        the controller) instead of ``config.transport``."""
        self._h: Optional[int] = None
        self._nav: Optional[Navigator] = None
        self._plugin = transport
        self.sim: Optional[Any] = None  # the simulated base of simulated()
        handle = ctypes.c_void_p()
        plug = transport.c_transport() if transport is not None else None
        if _path is not None:
            if plug is not None:
                check(lib.intentnav_base_create_from_file_with_transport(
                    os.fsencode(_path), byref(plug), _api_version, byref(handle)),
                    None, "intentnav_base_create_from_file_with_transport")
            else:
                check(lib.intentnav_base_create_from_file(os.fsencode(_path), _api_version,
                                                          byref(handle)),
                      None, "intentnav_base_create_from_file")
        else:
            c, self._transport = (config or BaseConfig())._to_c()
            if plug is not None:
                check(lib.intentnav_base_create_with_transport(byref(c), byref(plug), _api_version,
                                                               byref(handle)),
                      None, "intentnav_base_create_with_transport")
            else:
                check(lib.intentnav_base_create(byref(c), _api_version, byref(handle)), None,
                      "intentnav_base_create")
        self._h = handle.value

    @classmethod
    def simulated(cls, config: Optional[BaseConfig] = None, *,
                  path: Optional[Union[str, "os.PathLike[str]"]] = None) -> "BaseController":
        """A controller of `config` (or of the YAML file `path`) driving the simulator's base
        of the same protocol (libintentnav-sim): sim_set() and sim_velocity() reach it, and
        closing the controller closes it."""
        from .sim import SimulatedBase

        sim = SimulatedBase(config, path=path)
        try:
            base = cls(config, transport=sim, _path=os.fspath(path) if path is not None else None)
        except BaseException:
            sim.close()
            raise
        base.sim = sim
        return base

    @classmethod
    def from_file(cls, path: Union[str, "os.PathLike[str]"]) -> "BaseController":
        """A controller from a YAML base configuration file (configs/platform/*.yaml: a
        `base:` section; strict keys, errors name the key)."""
        return cls(_path=os.fspath(path))

    def _handle(self) -> int:
        if self._h is None:
            raise HandleClosedError("the BaseController is closed")
        if self._nav is not None and self._nav.closed:
            raise HandleClosedError("the Navigator followed by this BaseController is closed")
        return self._h

    def _check(self, status: int, function: str) -> None:
        check(status, self._h, function, base=True)

    def _destroy(self, handle: int) -> None:
        lib.intentnav_base_destroy(handle)
        if self.sim is not None:  # after the controller that used its transport
            self.sim.close()

    def enable(self, now: float) -> None:
        """Starts (or restarts) the enable sequence; progress happens in tick()."""
        self._check(lib.intentnav_base_enable(self._handle(), float(now)), "base_enable")

    def set_velocity(self, vx: float, vy: float, wz: float, now: float) -> None:
        """Velocity mode: the latest body twist (vx forward, vy left m/s, wz rad/s)."""
        self._check(lib.intentnav_base_set_velocity(self._handle(), vx, vy, wz, float(now)),
                    "base_set_velocity")

    def follow(self, navigator: Navigator) -> None:
        """Waypoint mode: follow the navigator's waypoints (closing the navigator closes
        this controller first). Then feed set_update() and set_pose()."""
        h = self._handle()
        self._check(lib.intentnav_base_follow(h, navigator.handle), "base_follow")
        self._nav = navigator
        navigator._dependents.add(self)

    def set_update(self, update: UpdateResult, now: float) -> None:
        r = update._to_c()
        self._check(lib.intentnav_base_set_update(self._handle(), byref(r), float(now)),
                    "base_set_update")

    def set_pose(self, x: float, y: float, yaw: float, stamp: float) -> None:
        self._check(lib.intentnav_base_set_pose(self._handle(), x, y, yaw, float(stamp)),
                    "base_set_pose")

    def tick(self, now: float) -> None:
        """Reads the bus, runs the watchdog, sends a command when due (call at >= 50 Hz)."""
        self._check(lib.intentnav_base_tick(self._handle(), float(now)), "base_tick")

    def estop(self, engaged: bool, now: float) -> None:
        """Host e-stop: engaged sends zero at once and latches it until released."""
        self._check(lib.intentnav_base_estop(self._handle(), int(bool(engaged)), float(now)),
                    "base_estop")

    def clear_fault(self, now: float) -> None:
        self._check(lib.intentnav_base_clear_fault(self._handle(), float(now)), "base_clear_fault")

    def status(self) -> BaseStatus:
        s = _native.new(_native.BaseStatus)
        self._check(lib.intentnav_base_get_status(self._handle(), byref(s)), "base_get_status")
        return BaseStatus(
            BaseState(s.state), BaseStop(s.stop), int(s.fault_code),
            s.fault.decode("utf-8", "replace"), s.commanded_vx, s.commanded_vy, s.commanded_wz,
            s.measured_vx, s.measured_vy, s.measured_wz, s.odometry_x, s.odometry_y,
            s.odometry_yaw, s.last_feedback, int(s.commands_sent), int(s.watchdog_trips),
            s.last_trip_time, int(s.bus_state), int(s.bus_tx_frames), int(s.bus_rx_frames),
            int(s.bus_error_frames))

    def _sim(self) -> Any:
        self._handle()
        if self.sim is None:
            raise error_for(18, "not a simulated base (BaseController.simulated())", "sim")
        return self.sim

    def sim_set(self, condition: SimCondition, active: bool = True) -> None:
        """simulated() only: set a condition (RC override, e-stop, fault, silence...)."""
        self._sim().set(condition, active)

    def sim_velocity(self) -> Tuple[float, float, float]:
        """simulated() only: the twist that reached the wheels (vx, vy, wz)."""
        return self._sim().velocity()


__all__ = ["BaseController", "BaseConfig", "BaseStatus"]
