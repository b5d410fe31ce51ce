"""Small validators for scalar parameters, shared by every entry point."""

from __future__ import annotations

import numpy as np

from .errors import InvalidParameterError

__all__ = ["as_nonnegative", "as_positive"]


def _number(value, name: str, what: str) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} must be a number {what}, got {value!r}") from None


def as_positive(value, name: str) -> float:
    """``value`` as a float, checked finite and > 0.

    >>> as_positive("2.5", "pixel_size")
    2.5
    """
    v = _number(value, name, "> 0")
    if not (np.isfinite(v) and v > 0):
        raise InvalidParameterError(f"{name} must be a finite number > 0, got {value!r}")
    return v


def as_nonnegative(value, name: str) -> float:
    """``value`` as a float, checked finite and >= 0."""
    v = _number(value, name, ">= 0")
    if not (np.isfinite(v) and v >= 0):
        raise InvalidParameterError(f"{name} must be a finite number >= 0, got {value!r}")
    return v
