"""IntentNav SDK for Python: a ctypes binding of the C API (libintentnav.so).

Load the library from ``$INTENTNAV_LIBRARY`` (full path), the linker path, or
``libintentnav.so.1``. See bindings/python/README.md.
"""

from __future__ import annotations

from typing import Any, Callable, List, Optional

from . import _native
from ._native import API_VERSION
from .base import BaseConfig, BaseController, BaseStatus
from .enums import (
    Action,
    BaseProtocol,
    BaseState,
    BaseStop,
    CandidateType,
    DepthEncoding,
    FollowOutcome,
    Layer,
    LatencyModule,
    LogLevel,
    NavState,
    PixelEncoding,
    PointFrame,
    SimCondition,
    Trigger,
    Window,
)
from .errors import *  # noqa: F401,F403 - the exception classes
from .errors import ERROR_CLASSES, HandleClosedError, IntentNavError
from .navigator import (
    Candidate,
    DecisionInfo,
    Detection,
    Follower,
    Frontier,
    MapStats,
    Navigator,
    SelectorRequest,
    UpdateResult,
    WindowInfo,
)

#: Version of these bindings (the C API version they were written against).
__version__ = "%d.%d.%d" % _native.split_version(API_VERSION)


def api_version() -> int:
    """The loaded library's version, MAJOR*10000 + MINOR*100 + PATCH."""
    return int(_native.lib.intentnav_version())


def library_version_string() -> str:
    """The loaded library's "MAJOR.MINOR.PATCH"."""
    return _native.lib.intentnav_version_string().decode()


def library_path() -> str:
    """The file the C library was loaded from."""
    return str(_native.lib._name)


_log_cb: List[Any] = []


def set_log_callback(fn: Optional[Callable[[int, str], None]],
                     min_level: LogLevel = LogLevel.INFO) -> None:
    """Routes the process-wide SDK log to fn(level, message) (None: stderr). fn runs on the
    thread that logs and must not call back into the library."""
    if fn is None:
        st = _native.lib.intentnav_set_log_callback(_native.LOG_FN(), None, int(min_level))
        _log_cb.clear()
    else:
        def tramp(level: int, msg: bytes, _u: Any) -> None:
            try:
                fn(int(level), msg.decode("utf-8", "replace") if msg else "")
            except Exception:  # never propagate into C
                pass
        cb = _native.LOG_FN(tramp)
        st = _native.lib.intentnav_set_log_callback(cb, None, int(min_level))
        if st == 0:
            _log_cb[:] = [cb]
    from .errors import check
    check(st, None, "set_log_callback")


__all__ = [
    "API_VERSION", "__version__", "api_version", "library_version_string", "library_path",
    "set_log_callback", "Navigator", "Follower", "BaseController", "BaseConfig", "BaseStatus",
    "UpdateResult", "SelectorRequest", "WindowInfo", "Frontier", "Detection", "Candidate", "DecisionInfo",
    "MapStats", "IntentNavError", "HandleClosedError", "ERROR_CLASSES",
    "Action", "BaseProtocol", "BaseState", "BaseStop", "CandidateType", "DepthEncoding",
    "FollowOutcome", "Layer", "LatencyModule", "LogLevel", "NavState", "PixelEncoding",
    "PointFrame", "SimCondition", "Trigger", "Window",
] + [c.__name__ for c in ERROR_CLASSES.values()]
