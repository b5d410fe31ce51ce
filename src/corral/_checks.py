"""Small validators for scalar parameters, shared by every entry point.

A number is a real number: a Python ``int`` or ``float``, a numpy integer or
floating scalar, a zero-dimensional numeric array, or another
:class:`numbers.Real`.  Booleans (``True``, ``numpy.True_``) are *not*
numbers here, although Python lets them pass for 1 and 0: ``radius=True`` is
almost always a slip, and accepting it would silently mean ``radius=1``.
Strings, ``None`` and complex numbers are rejected too.  Every message names
the argument, what was expected and what came, e.g.
``"radius must be a number >= 0, got True"``.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import InvalidParameterError

__all__ = ["as_bool", "as_int", "as_nonnegative", "as_positive", "is_number"]


def is_number(value) -> bool:
    """True when ``value`` is a real number and not a boolean.

    >>> is_number(2), is_number(np.float32(0.5)), is_number(np.array(3.0))
    (True, True, True)
    >>> is_number(True), is_number(np.bool_(False)), is_number("2"), is_number(None)
    (False, False, False, False)
    """
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "iuf"
    return isinstance(value, numbers.Real)


def _show(value) -> str:
    """A short ``repr`` of ``value`` for a message."""
    try:
        text = repr(value)
    except ValueError:  # an int too long to print
        text = f"<{type(value).__name__}>"
    return text if len(text) <= 60 else text[:57] + "..."


def _number(value, name: str, what: str) -> float:
    """``float(value)`` of a number (an int too large for a float gives +-inf)."""
    if not is_number(value):
        raise InvalidParameterError(f"{name} must be a number {what}, got {_show(value)}")
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


def as_positive(value, name: str) -> float:
    """``value`` as a float, checked finite and > 0.

    >>> as_positive(2.5, "pixel_size")
    2.5
    >>> as_positive(True, "pixel_size")
    Traceback (most recent call last):
    ...
    corral.errors.InvalidParameterError: pixel_size must be a number > 0, got True
    """
    v = _number(value, name, "> 0")
    if not (math.isfinite(v) and v > 0):
        raise InvalidParameterError(f"{name} must be a finite number > 0, got {_show(value)}")
    return v


def as_nonnegative(value, name: str) -> float:
    """``value`` as a float, checked finite and >= 0.

    >>> as_nonnegative(0, "radius")
    0.0
    >>> as_nonnegative("0.1", "radius")
    Traceback (most recent call last):
    ...
    corral.errors.InvalidParameterError: radius must be a number >= 0, got '0.1'
    """
    v = _number(value, name, ">= 0")
    if not (math.isfinite(v) and v >= 0):
        raise InvalidParameterError(f"{name} must be a finite number >= 0, got {_show(value)}")
    return v


def as_int(value, name: str, *, low: int | None = None, high: int | None = None) -> int:
    """``value`` as an int, checked to lie in ``[low, high]`` (either bound optional).

    Only integer types pass (``int``, numpy integers); booleans and floats,
    even ``3.0``, do not.

    >>> as_int(np.int64(4), "resolution", low=4, high=8192)
    4
    >>> as_int(True, "index", low=0)
    Traceback (most recent call last):
    ...
    corral.errors.InvalidParameterError: index must be an int >= 0, got True
    """
    if low is not None and high is not None:
        what = f"an int in [{low}, {high}]"
    elif low is not None:
        what = f"an int >= {low}"
    elif high is not None:
        what = f"an int <= {high}"
    else:
        what = "an int"
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InvalidParameterError(f"{name} must be {what}, got {_show(value)}")
    if (low is not None and value < low) or (high is not None and value > high):
        raise InvalidParameterError(f"{name} must be {what}, got {_show(value)}")
    return int(value)


def as_bool(value, name: str) -> bool:
    """``value`` checked to be ``True`` or ``False`` (a numpy bool too).

    A string such as ``"no"`` is rejected rather than read as true.

    >>> as_bool(np.True_, "flip_y")
    True
    >>> as_bool("no", "flip_y")
    Traceback (most recent call last):
    ...
    corral.errors.InvalidParameterError: flip_y must be True or False, got 'no'
    """
    if not isinstance(value, (bool, np.bool_)):
        raise InvalidParameterError(f"{name} must be True or False, got {_show(value)}")
    return bool(value)
