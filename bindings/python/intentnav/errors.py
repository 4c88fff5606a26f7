"""Exceptions: one class per ``intentnav_status``, all derived from :class:`IntentNavError`.

Every non-OK status returned by the C library is raised as the subclass of its name, e.g.
``INTENTNAV_ERROR_TIME_BACKWARDS`` as :class:`TimeBackwards`, carrying the status number,
its name (``intentnav_status_name``) and the library's message (``intentnav_last_error``).
"""

from __future__ import annotations

from typing import Dict, Optional, Type

from . import _native


class IntentNavError(Exception):
    """A failed C API call.

    Attributes:
        status: the ``intentnav_status`` number (pinned forever by the C API).
        name: its upper-case name, e.g. ``"INVALID_ARGUMENT"``.
        message: the library's description of the failure (``intentnav_last_error``).
    """

    status: int = -1
    name: str = "UNKNOWN_STATUS"

    def __init__(self, status: int, message: str = "", function: str = "") -> None:
        self.status = int(status)
        self.name = _native.status_name(self.status)
        self.message = message
        self.function = function
        where = f"{function}: " if function else ""
        super().__init__(f"{where}{self.name} ({self.status}): {message}" if message
                         else f"{where}{self.name} ({self.status})")


class HandleClosedError(ValueError):
    """A method was called on a Navigator / BaseController / Follower after close()."""


# Status number -> (C name, Python class name).
_STATUSES = {
    1: "NullArgument",
    2: "InvalidArgument",
    3: "NonFinite",
    4: "BufferTooSmall",
    5: "SizeMismatch",
    6: "UnsupportedEncoding",
    7: "TimeBackwards",
    8: "PoseUnavailable",
    9: "ConfigParse",
    10: "ConfigUnknownKey",
    11: "ConfigInvalidValue",
    12: "VersionMismatch",
    13: "StructSize",
    14: "IoError",  # not "IOError": that would shadow the builtin on star-imports
    15: "OutOfMemory",
    16: "InternalError",
    17: "IndexOutOfRange",
    18: "NotReady",
    19: "UnknownCategory",
    20: "Timeout",
    21: "SelectorFailed",
    22: "TimeJump",  # since 0.5
    23: "ConfigFileRejected",  # since 0.5
    24: "ModuleNotFound",  # since 0.6
    25: "ModuleVersion",  # since 0.6
}

_CLASSES: Dict[int, Type[IntentNavError]] = {}
for _code, _cls_name in _STATUSES.items():
    _cls = type(_cls_name, (IntentNavError,), {
        "__doc__": f"INTENTNAV_ERROR_{_native.status_name(_code)} ({_code}).",
        "__module__": __name__,
    })
    _cls.status = _code
    _cls.name = _native.status_name(_code)
    _CLASSES[_code] = _cls
    globals()[_cls_name] = _cls

# Explicit names for type checkers and readers.
NullArgument: Type[IntentNavError] = _CLASSES[1]
InvalidArgument: Type[IntentNavError] = _CLASSES[2]
NonFinite: Type[IntentNavError] = _CLASSES[3]
BufferTooSmall: Type[IntentNavError] = _CLASSES[4]
SizeMismatch: Type[IntentNavError] = _CLASSES[5]
UnsupportedEncoding: Type[IntentNavError] = _CLASSES[6]
TimeBackwards: Type[IntentNavError] = _CLASSES[7]
PoseUnavailable: Type[IntentNavError] = _CLASSES[8]
ConfigParse: Type[IntentNavError] = _CLASSES[9]
ConfigUnknownKey: Type[IntentNavError] = _CLASSES[10]
ConfigInvalidValue: Type[IntentNavError] = _CLASSES[11]
VersionMismatch: Type[IntentNavError] = _CLASSES[12]
StructSize: Type[IntentNavError] = _CLASSES[13]
IoError: Type[IntentNavError] = _CLASSES[14]
OutOfMemory: Type[IntentNavError] = _CLASSES[15]
InternalError: Type[IntentNavError] = _CLASSES[16]
IndexOutOfRange: Type[IntentNavError] = _CLASSES[17]
NotReady: Type[IntentNavError] = _CLASSES[18]
UnknownCategory: Type[IntentNavError] = _CLASSES[19]
Timeout: Type[IntentNavError] = _CLASSES[20]
SelectorFailed: Type[IntentNavError] = _CLASSES[21]
TimeJump: Type[IntentNavError] = _CLASSES[22]
ConfigFileRejected: Type[IntentNavError] = _CLASSES[23]
ModuleNotFound: Type[IntentNavError] = _CLASSES[24]
ModuleVersion: Type[IntentNavError] = _CLASSES[25]

ERROR_CLASSES: Dict[int, Type[IntentNavError]] = dict(_CLASSES)


def error_for(status: int, message: str = "", function: str = "") -> IntentNavError:
    """The exception instance for a status (IntentNavError itself for an unknown one)."""
    return _CLASSES.get(int(status), IntentNavError)(status, message, function)


def check(status: int, message_source: Optional[int] = None, function: str = "",
          base: bool = False) -> None:
    """Raises the matching exception unless `status` is INTENTNAV_OK.

    `message_source` is the handle whose last error describes the failure (None: this
    thread's handle-less error); `base` selects intentnav_base_last_error."""
    if status == 0:
        return
    if base and message_source is not None:
        msg = _native.base_last_error(message_source)
    else:
        msg = _native.last_error(message_source)
    raise error_for(status, msg, function)


__all__ = ["IntentNavError", "HandleClosedError", "ERROR_CLASSES", "error_for"] + list(_STATUSES.values())
