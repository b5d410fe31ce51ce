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

__all__ = [
    "MAX_RADIUS",
    "as_bool",
    "as_choice",
    "as_int",
    "as_nonnegative",
    "as_positive",
    "as_radius",
    "as_rng",
    "as_robots",
    "freeze",
    "is_number",
    "plain_fields",
]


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


#: Largest robot radius accepted: squares of lengths must stay finite floats.
MAX_RADIUS = 1e150


def as_radius(radius, *, name: str = "radius") -> float:
    """Validate a robot radius: a finite number in ``[0, MAX_RADIUS]``.

    >>> as_radius(1e200)
    Traceback (most recent call last):
    ...
    corral.errors.InvalidParameterError: radius must be <= 1e+150 (squared lengths must stay finite), got 1e+200
    """
    r = as_nonnegative(radius, name)
    if r > MAX_RADIUS:
        raise InvalidParameterError(
            f"{name} must be <= {MAX_RADIUS:g} (squared lengths must stay finite), got {r:g}")
    return r


def as_robots(robots, *, name: str = "robots", batch: bool = False) -> np.ndarray:
    """Validate robot centers: (n, 2), or (k, n, 2) with ``batch=True``."""
    try:
        arr = np.asarray(robots, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} must be numbers of shape (n, 2)") from None
    want = 3 if batch else 2
    shape_txt = "(k, n, 2)" if batch else "(n, 2)"
    if arr.ndim != want or arr.shape[-1] != 2:
        raise InvalidParameterError(f"{name} must have shape {shape_txt}, got {arr.shape}")
    if not np.isfinite(arr).all():
        bad = np.argwhere(~np.isfinite(arr))[0]
        raise InvalidParameterError(f"{name}: entry {tuple(int(b) for b in bad[:-1])} is not finite")
    return arr


def as_choice(value, name: str, allowed) -> str:
    """``value`` checked to be one of the option strings ``allowed``.

    >>> as_choice("auto", "order", ("auto", "given"))
    'auto'
    >>> as_choice("x", "order", ("auto", "given"))
    Traceback (most recent call last):
    ...
    corral.errors.InvalidParameterError: order must be one of 'auto', 'given'; got 'x'
    """
    if not isinstance(value, str) or value not in allowed:
        raise InvalidParameterError(
            f"{name} must be one of {', '.join(map(repr, allowed))}; got {value!r}")
    return value


def as_rng(rng, name: str = "rng") -> np.random.Generator:
    """A :class:`numpy.random.Generator` from a Generator, a seed (int >= 0) or
    None (fresh entropy: results may then differ between calls).

    >>> float(as_rng(0).random()) == float(as_rng(0).random())
    True
    >>> as_rng(-1)
    Traceback (most recent call last):
    ...
    corral.errors.InvalidParameterError: rng must be a numpy Generator, an int >= 0 or None, got -1
    """
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None:
        return np.random.default_rng()
    if isinstance(rng, (bool, np.bool_)) or not isinstance(rng, (int, np.integer)) or rng < 0:
        raise InvalidParameterError(
            f"{name} must be a numpy Generator, an int >= 0 or None, got {_show(rng)}")
    return np.random.default_rng(int(rng))


def freeze(result) -> None:
    """Make every array field of a (frozen dataclass) result read-only, also
    arrays inside tuples; for ``__post_init__``, so results can be shared."""
    from dataclasses import fields

    def lock(v):
        if isinstance(v, np.ndarray):
            v.setflags(write=False)
        elif isinstance(v, tuple):
            for x in v:
                lock(x)

    for f in fields(result):
        lock(getattr(result, f.name))


def plain_fields(result) -> dict:
    """The fields of a dataclass result as plain JSON values (numpy scalars and
    arrays become Python numbers and lists), for a ``to_dict()``.

    >>> from dataclasses import dataclass
    >>> @dataclass
    ... class R:
    ...     ok: np.bool_
    ...     d: np.ndarray
    >>> plain_fields(R(np.True_, np.array([1.5, 2.0])))
    {'ok': True, 'd': [1.5, 2.0]}
    """
    from dataclasses import fields

    def plain(v):
        if isinstance(v, np.ndarray):
            return v.tolist()
        if isinstance(v, np.generic):
            return v.item()
        if isinstance(v, tuple):
            return [plain(x) for x in v]
        return v

    return {f.name: plain(getattr(result, f.name)) for f in fields(result)}
