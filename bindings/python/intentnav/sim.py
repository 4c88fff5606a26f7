"""The simulator's C API (``intentnav/intentnav_sim.h``, libintentnav-sim): test doubles and
synthetic worlds that the SDK's own library does not carry.

:class:`SimulatedBase` is a simulated AgileX or CiA 402 mecanum base on an in-process bus,
handed to :class:`intentnav.BaseController` as a transport plug-in
(``BaseController.simulated()`` does both). The library is loaded on first use (see
``_native.sim_library_candidates``).
"""

from __future__ import annotations

import ctypes
import os
from ctypes import byref, c_double
from typing import Any, Optional, Tuple, Union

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


__all__ = ["SimulatedBase"]
