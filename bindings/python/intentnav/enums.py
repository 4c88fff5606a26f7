"""Enumerations of the C API (values pinned by intentnav.h)."""

from __future__ import annotations

from enum import IntEnum


class DepthEncoding(IntEnum):
    FLOAT32_M = 0
    UINT16_MM = 1


class PixelEncoding(IntEnum):
    RGB8 = 0
    BGR8 = 1


class PointFrame(IntEnum):
    SENSOR = 0
    WORLD = 1


class Window(IntEnum):
    LOCAL = 0
    GLOBAL = 1


class Layer(IntEnum):
    OCCUPANCY = 0
    EXPLORED = 1
    FOOTPRINT = 2
    TRAJECTORY = 3


class NavState(IntEnum):
    IDLE = 0
    SWEEPING = 1
    DECIDING = 2
    NAVIGATING = 3
    STOP = 4
    EXHAUSTED = 5


class Trigger(IntEnum):
    NONE = 0
    FIRST = 1
    REACHED_WAYPOINT = 2
    PERIODIC = 3
    NEW_TARGET = 4
    REQUESTED = 5


class CandidateType(IntEnum):
    FRONTIER = 0
    TARGET = 1


class LatencyModule(IntEnum):
    MAP_UPDATE = 0
    FRONTIERS = 1
    RENDER = 2
    SELECTION = 3
    CYCLE = 4
    SELECTOR_ENCODE = 5  # the stages a selector module reports (the VLM selector)
    SELECTOR_TRANSPORT = 6
    SELECTOR_PARSE = 7


class Action(IntEnum):
    STOP = 0
    MOVE_FORWARD = 1
    TURN_LEFT = 2
    TURN_RIGHT = 3


class FollowOutcome(IntEnum):
    MOVING = 0
    TURNING = 1
    STOPPED = 2
    UNREACHABLE = 3


class LogLevel(IntEnum):
    DEBUG = 0
    INFO = 1
    WARN = 2
    ERROR = 3


class BaseProtocol(IntEnum):
    AGILEX = 0
    CIA402_MECANUM = 1


class BaseState(IntEnum):
    DISCONNECTED = 0
    ENABLING = 1
    READY = 2
    FAULT = 3
    OVERRIDDEN = 4
    ESTOP = 5


class BaseStop(IntEnum):
    NONE = 0
    ESTOP = 1
    COMMAND_STALE = 2
    POSE_STALE = 3
    FEEDBACK_STALE = 4
    DRIVER_NOT_READY = 5
    IDLE = 6


class SimCondition(IntEnum):
    RC_OVERRIDE = 1
    ESTOP = 2
    FAULT = 3
    SILENT = 4
    POWER_CYCLE = 5
