"""The exception tree of corral.

Every error corral raises on purpose derives from :class:`CorralError`.  Errors
about a bad *value* (a self-intersecting polygon, a negative radius) also derive
from :class:`ValueError`, so ``except ValueError`` keeps working for callers that
do not know corral.

A failed *answer* (not captured, cannot escape, no plan) is never an exception:
it is a falsy result object that carries its reason.
"""

from __future__ import annotations

__all__ = [
    "CorralError",
    "InfeasibleError",
    "InvalidParameterError",
    "InvalidShapeError",
    "MissingDependencyError",
]


class CorralError(Exception):
    """Base class of every error corral raises on purpose."""


class InvalidShapeError(CorralError, ValueError):
    """A shape, point set or file does not describe a valid object.

    The message names what is wrong and where, e.g. ``"row 5 is NaN"`` or
    ``"polygon self-intersects near (1.0, 2.0)"``.
    """


class InvalidParameterError(CorralError, ValueError):
    """A parameter (radius, robot array, option string...) has a bad value.

    The message names the argument, what was expected and what came.
    """


class InfeasibleError(CorralError, ValueError):
    """The request has no solution, e.g. too few robots for a formation."""


class MissingDependencyError(CorralError, ImportError):
    """An optional dependency needed for this feature is not installed."""
