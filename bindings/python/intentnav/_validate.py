"""Argument checks shared by the bindings: what ctypes would silently truncate, wrap or
cast is refused here with ValueError / TypeError and a message that names the argument.

- text: a str (TypeError otherwise) without NUL characters (ValueError: C would stop at
  the first NUL, so "chair\\0garbage" would silently become "chair");
- int32: an integer (TypeError for floats, strings, bools) within int32 (ValueError: ctypes
  wraps 2**32 + 20 to 20);
- real: an int or float (TypeError for strings, None, ...);
- mask: a bool or integer array (TypeError for floats: casting 0.4 or 256 to uint8 gives 0,
  so the object would vanish); integer values are an object wherever non-zero.
"""
import numbers
from typing import Any

import numpy as np

INT32_MIN = -(2 ** 31)
INT32_MAX = 2 ** 31 - 1


def text(value: Any, what: str) -> bytes:
    """`value` as NUL-free UTF-8 for a C string."""
    if not isinstance(value, str):
        raise TypeError(f"{what} must be a str, not {type(value).__name__}")
    if "\0" in value:
        raise ValueError(f"{what} contains a NUL character (C strings end there)")
    return value.encode("utf-8")


def int32(value: Any, what: str) -> int:
    """`value` as an int32, never wrapped."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Integral, np.integer)):
        raise TypeError(f"{what} must be an integer, not {type(value).__name__}")
    v = int(value)
    if not INT32_MIN <= v <= INT32_MAX:
        raise ValueError(f"{what} = {v} is outside the int32 range")
    return v


def real(value: Any, what: str) -> float:
    """`value` as a float; strings and other non-numbers are refused."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.number)):
        raise TypeError(f"{what} must be a number, not {type(value).__name__}")
    return float(value)


def mask(value: Any, shape: Any) -> np.ndarray:
    """A detection mask as 0 / 1 uint8 of `shape` (rows, cols)."""
    m = np.asarray(value)
    if m.dtype != np.bool_ and not np.issubdtype(m.dtype, np.integer):
        raise TypeError(f"mask must be a bool or integer array, not {m.dtype} "
                        "(threshold a float mask first, e.g. mask > 0.5)")
    if m.size != shape[0] * shape[1]:
        raise ValueError("mask must have (y1 - y0) x (x1 - x0) elements")
    return np.ascontiguousarray(m.reshape(-1) != 0, dtype=np.uint8)
