"""The one tolerance policy of corral.

Every comparison between computed lengths or angles goes through a
:class:`Tolerance`.  The policy has two halves, chosen so that rounding can
only ever turn an answer into "not captured", never into "captured":

* **Strict inequalities are conservative.**  A rule ``a < b`` (a gap below
  ``W + 2r``, a turning angle below ``pi``) holds only when
  ``a < b - margin``.  Equality within the margin counts as a failure.
* **Contacts are tolerant.**  A rule ``a >= b`` that describes physical
  contact (a robot touching the object: ``distance >= r``) holds when
  ``a >= b - margin``.  A contact that rounding pushed a hair inside still
  counts as touching; anything deeper is an overlap.

The margin is relative to the length scale of the question (``W + 2r`` for the
capture condition): ``margin = max(abs, rel * scale)``.

Examples
--------
>>> tol = Tolerance()
>>> bool(tol.less(0.999, 1.0, scale=1.0))
True
>>> bool(tol.less(1.0 - 1e-12, 1.0, scale=1.0))   # too close to call: not "less"
False
>>> bool(tol.at_least(1.0 - 1e-12, 1.0, scale=1.0))  # a contact within tolerance
True
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["DEFAULT_TOLERANCE", "Tolerance", "as_tolerance"]


@dataclass(frozen=True)
class Tolerance:
    """Relative and absolute margins for every length comparison.

    Parameters
    ----------
    rel : float
        Margin relative to the scale of the question.  Default ``1e-9``.
    abs : float
        Smallest margin in absolute length units.  Default ``0.0``.
    angle : float
        Margin for comparisons of angles, in radians.  Default ``1e-9``.
    collinear : float
        Three points whose turn has ``|sin| <= collinear`` count as
        collinear (rounding cannot decide their side).  Default ``1e-12``.
    normal_resolution : float
        A robot radius below ``normal_resolution * (W + 2r)`` is too small
        to resolve the normals of ``B_r`` at a chord's ends; the capture
        condition then takes conservative normals from ``B``'s edges.
        Default ``1e-6``.
    proof_margin : float
        Safety margin of :func:`corral.verify`'s caging proof, relative to
        the scene's length scale: every piece of its outer approximation is
        shrunk by it, so no rounding can close a passage (``verify`` rejects
        values below ``1e-11``).  Default ``1e-8``.
    formation_slack : float
        :func:`corral.formation` aims every gap below
        ``(W + 2r)(1 - formation_slack)`` and keeps robot centers
        ``2r (1 + formation_slack)`` apart.  Default ``1e-7``.
    formation_offset : float
        Every curve of :func:`corral.formation` keeps
        ``formation_offset * (W + 2r)`` away from ``B_r`` and the
        clearance.  Default ``1e-3``.
    formation_turn : float
        A gap of :func:`corral.formation` skips an arc that turns by less
        than ``pi - formation_turn`` radians.  Default ``1e-6``.
    disc_slack : float
        The strict rules of :func:`corral.capturing_discs` keep
        ``disc_slack * (W + 2r)`` of slack.  Default ``1e-7``.
    disc_contact : float
        Capturing discs keep robots ``disc_contact * (W + 2r)`` farther
        apart than ``2r`` (a contact: only a rounding hair).  Default ``1e-12``.
    simplify : float
        The simplified outlines the pipeline uses for big objects
        (:mod:`corral.simplify`) are refined until within ``simplify`` times
        the object's extent, or until their vertex budget is spent.  It
        decides speed and quality only: each step stays exact on its side.
        Default ``1e-4``.
    """

    rel: float = 1e-9
    abs: float = 0.0
    angle: float = 1e-9
    collinear: float = 1e-12
    normal_resolution: float = 1e-6
    proof_margin: float = 1e-8
    formation_slack: float = 1e-7
    formation_offset: float = 1e-3
    formation_turn: float = 1e-6
    disc_slack: float = 1e-7
    disc_contact: float = 1e-12
    simplify: float = 1e-4

    def __post_init__(self) -> None:
        from ._checks import as_nonnegative

        for name in ("rel", "abs", "angle", "collinear", "normal_resolution", "proof_margin",
                     "formation_slack", "formation_offset", "formation_turn", "disc_slack",
                     "disc_contact", "simplify"):
            object.__setattr__(self, name, as_nonnegative(getattr(self, name), f"tolerance.{name}"))

    def margin(self, scale: float) -> float:
        """The margin for a question of length ``scale``."""
        return max(self.abs, self.rel * abs(float(scale)))

    def less(self, a, b, scale: float):
        """Conservative ``a < b``: true only when ``a < b - margin``."""
        return np.less(a, np.subtract(b, self.margin(scale)))

    def at_least(self, a, b, scale: float):
        """Contact-tolerant ``a >= b``: true when ``a >= b - margin``."""
        return np.greater_equal(a, np.subtract(b, self.margin(scale)))

    def to_dict(self) -> dict:
        """The fields as a plain dict."""
        return asdict(self)


DEFAULT_TOLERANCE = Tolerance()


def as_tolerance(tol: Tolerance | float | None) -> Tolerance:
    """Accept a :class:`Tolerance`, a relative margin as a float, or None."""
    if tol is None:
        return DEFAULT_TOLERANCE
    if isinstance(tol, Tolerance):
        return tol
    from ._checks import is_number

    if not is_number(tol):
        from .errors import InvalidParameterError

        raise InvalidParameterError(
            f"tolerance must be a Tolerance or a float, got {type(tol).__name__}"
        )
    return Tolerance(rel=float(tol))
