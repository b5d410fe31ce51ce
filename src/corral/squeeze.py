"""The closing cage: robots squeeze a caged object until it is held.

At the goal of a transport the cage closes.  :func:`squeeze` starts from a
capturing formation (robot centers in the *object frame*, the object at its
goal pose) and moves the robots inward, step by step, each straight toward
its nearest point of the object, until it touches the object (or can move no
further without losing the cage).  Every formation along the way is a proven
cage, also *between* the steps.

Why every configuration captures
--------------------------------
Between step ``k`` and step ``k + 1`` robot ``i`` moves along the segment
``[p_i, p_i']``.  :func:`squeeze` accepts the step only when the discs
``Omega_i`` centred at the segments' midpoints with half their lengths as
radii pass corral's exact test of independent capturing discs
(:func:`corral.is_capturing`): then *every* choice of robot centers, one in
each disc, captures the object, in particular every point of the straight
motion (a segment lies in the disc around its midpoint).  A robot that stays
has a disc of radius 0.  A robot that comes to press on the convex subset
``B`` fails the capture condition's surrounding rule for ``B`` itself, though
the object is no less caged: then the same test runs with ``B`` eroded by 1,
3 or 10 % of its width, a smaller convex subset of the object, which serves
as well (Lemma 3); :attr:`Squeeze.certifier` records which subset certified
each step.  When the formation's capture rests on a subcycle of
its robots (:attr:`corral.CaptureResult.cycle`: the robots of a non-convex
cycle on its convex hull), only that subcycle goes through the disc test and
the other robots are extra obstacles: they cannot free the object, and they
are checked not to overlap the object and the other robots along the whole
motion (exactly: a robot moving toward its nearest point ``q`` of the object
keeps ``q`` as its nearest point, so its distance decreases linearly; two
robots moving linearly are closest at a computed time).  A step that fails
is retried with halved moves, then robot by robot; a robot that cannot move
at all stays where it is for good.

Free play
---------
At every step the object's free play around the goal pose is bounded by the
verifier: ``corral.verify.caged_region(shape, robots, radius)`` (fields
``max_translation`` and ``max_rotation``) when the installed verifier
provides it; otherwise no bound is known and the free play is reported as
``inf`` (the verifier's caged status is still recorded).  ``"held"`` is
claimed only with a certified bound within the target.

The object's *size* is its diameter (the largest distance between two of its
vertices); the translation target is a fraction of it, the rotation target
an angle in radians.

References
----------
.. [1] A. Rodriguez, M. T. Mason, S. Ferry, "From caging to grasping",
   The International Journal of Robotics Research 31(7), 2012.
.. [2] E. Rimon, A. Blake, "Caging planar bodies by one-parameter two-fingered
   gripping systems", The International Journal of Robotics Research 18(3),
   1999.
"""

from __future__ import annotations

import importlib
import math
from dataclasses import dataclass, field

import numpy as np

from ._checks import (as_int, as_nonnegative, as_positive, as_radius, as_robots, freeze,
                      plain_fields)
from ._geometry import nearest_on_polygon
from .capture import check_capture, eroded_subsets
from .discs import is_capturing
from .errors import InfeasibleError, InvalidParameterError
from .shapes import Shape, as_shape
from .tolerance import Tolerance, as_tolerance

__all__ = ["REASONS", "Squeeze", "squeeze"]

#: Reason codes of :class:`Squeeze`: ``"held"`` (the final free play is
#: certified within the target); ``"caged"`` (the cage closed, every step
#: proven, but the final bound is above the target or unknown);
#: ``"no-room"`` (no robot could move inward without losing the cage: the
#: result is the start formation alone).
REASONS = ("held", "caged", "no-room")

# Numeric constants (none decides soundness: every step is certified exactly).
#: A segment's disc radius is its half length grown by this fraction (rounding) ...
_DISC_GROWTH = 1e-9
#: ... plus this fraction of the scene scale W + 2r.
_DISC_PAD = 1e-12
#: Robots stop this many ``Tolerance.disc_slack`` (of the scale) short of contact:
#: the disc test keeps that much slack from the grown object ...
_STOP = 4.0
#: ... and count as touching within twice that.
_TOUCH = 2.0
#: At most this many steps per requested step (halved and single-robot moves).
_STEP_BUDGET = 4


@dataclass(frozen=True, eq=False)
class Squeeze:
    """The closing cage of :func:`squeeze`; truthy iff the object is held.

    Attributes
    ----------
    robots : (S, n, 2) float array
        The formations, in the object frame (relative to the goal pose);
        ``robots[0]`` is the given formation.  Between two steps each robot
        moves along a straight segment at :attr:`speed`.
    free_play : (S, 2) float array
        Per step, a certified bound on the object's largest translation (in
        length units) and rotation (radians) inside its cage around the goal
        pose; ``inf`` where no bound is known.
    caged : (S,) bool array
        Per step, whether :func:`corral.verify` proved the cage.
    clearance : (S, n) float array
        Every robot disc's distance to the object (0 at contact).
    reason : str
        A code from :data:`REASONS`.
    detail : str
        A sentence: steps, contacts, final free play against the target.
    target : (2,) float array
        The target free play: translation (length units) and rotation.
    size : float
        The object's diameter, the scale of the translation target.
    speed : float
        The robots' speed: a step lasts its longest robot move over ``speed``.
    radius : float
        The robot radius ``r``.
    margin : float
        The radius given up in the certificates: :attr:`caged`,
        :attr:`free_play` and :attr:`certifier` hold for robots of radius
        ``radius - margin`` (and so for those of ``radius``).
    touch : float
        Robots whose clearance is at most this count as touching: the disc
        test keeps a slack of ``Tolerance.disc_slack`` (relative to the
        object's size plus ``2r``), so robots stop a hair short of contact.
    subsets : tuple of (k, 2) float arrays
        The convex subsets the steps were certified through: ``B`` first,
        then its erosions (:func:`corral.capture.eroded_subsets`).
    certifier : (S,) int array
        Per formation, the index into :attr:`subsets` of the subset whose
        capture condition certified it and the move into it (0 for the
        given formation): ``check_capture(shape, robots[k], radius - margin,
        subset=subsets[certifier[k]])`` holds.
    """

    robots: np.ndarray
    free_play: np.ndarray
    caged: np.ndarray
    clearance: np.ndarray
    reason: str
    detail: str
    target: np.ndarray
    size: float
    speed: float
    radius: float
    touch: float
    subsets: tuple = field(repr=False)
    certifier: np.ndarray = field(repr=False)
    margin: float = 0.0
    times: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        moves = np.hypot(*np.diff(self.robots, axis=0).transpose(2, 0, 1))
        longest = moves.max(axis=1) if moves.size else np.zeros(0)
        object.__setattr__(self, "times",
                           np.concatenate([[0.0], np.cumsum(longest / self.speed)]))
        freeze(self)

    def __bool__(self) -> bool:
        return self.reason == "held"

    @property
    def steps(self) -> int:
        """Number of formations ``S`` (the start included)."""
        return len(self.robots)

    @property
    def duration(self) -> float:
        """Time to run through every step at :attr:`speed`."""
        return float(self.times[-1])

    @property
    def contacts(self) -> int:
        """Robots touching the object in the final formation."""
        return int((self.clearance[-1] <= self.touch).sum())

    def robots_at(self, t: float) -> np.ndarray:
        """The robot centers (n, 2) at time ``t`` in ``[0, duration]`` (clamped):
        linear between steps, in the object frame."""
        if not (isinstance(t, (int, float, np.integer, np.floating)) and math.isfinite(t)):
            raise InvalidParameterError(f"t must be a finite number, got {t!r}")
        t = min(max(float(t), 0.0), self.duration)
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        if k >= len(self.robots) - 1:
            return self.robots[-1].copy()
        span = self.times[k + 1] - self.times[k]
        u = 0.0 if span <= 0 else (t - self.times[k]) / span
        return (1.0 - u) * self.robots[k] + u * self.robots[k + 1]

    def to_dict(self) -> dict:
        """Plain-JSON form (``inf`` free play as ``None``)."""
        d = plain_fields(self)
        d["free_play"] = [[None if math.isinf(v) else v for v in row] for row in d["free_play"]]
        d["duration"] = self.duration
        return d


# ----------------------------------------------------------------------------- geometry


def _nearest(A: Shape, P: np.ndarray) -> np.ndarray:
    """The nearest point (n, 2) of the object's boundary to every robot."""
    best, dist = None, None
    for ring in (A.exterior, *A.holes):
        qx, qy = nearest_on_polygon(P[:, 0], P[:, 1], ring)
        q = np.c_[qx, qy]
        d = np.hypot(*(q - P).T)
        if best is None:
            best, dist = q, d
        else:
            closer = d < dist
            best[closer], dist[closer] = q[closer], d[closer]
    return best


def _clearance(A: Shape, P: np.ndarray, r: float) -> np.ndarray:
    """Distance of every robot disc to the object (robots outside it)."""
    return np.hypot(*(_nearest(A, P) - P).T) - r


def _inward(A: Shape, P: np.ndarray, r: float, step: np.ndarray, stop: float) -> np.ndarray:
    """Every robot moved toward its nearest object point by ``step`` (n,),
    stopping at clearance ``stop``."""
    q = _nearest(A, P)
    d = np.hypot(*(P - q).T)
    go = np.minimum(step, np.maximum(d - r - stop, 0.0))
    u = (q - P) / np.maximum(d, np.finfo(float).tiny)[:, None]
    return P + go[:, None] * u


def _closest_approach(P: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """For robots moving linearly from P to Q (n, 2): the smallest distance of
    every pair over the motion, (n, n) with ``inf`` on the diagonal."""
    d0 = P[:, None] - P[None]
    dv = (Q - P)[:, None] - (Q - P)[None]
    vv = (dv ** 2).sum(-1)
    t = np.clip(-(d0 * dv).sum(-1) / np.maximum(vv, np.finfo(float).tiny), 0.0, 1.0)
    gap = np.hypot(*(d0 + t[..., None] * dv).transpose(2, 0, 1))
    np.fill_diagonal(gap, np.inf)
    return gap


# ----------------------------------------------------------------------------- one step


class _Stepper:
    """Certifies straight moves of a formation (see the module docstring)."""

    def __init__(self, A: Shape, r: float, cycle: np.ndarray, tol: Tolerance, scale: float,
                 subsets: tuple, proof_radius: float):
        self.A, self.r, self.cycle, self.tol, self.scale = A, r, cycle, tol, scale
        self.subsets, self.rc = subsets, proof_radius

    def safe(self, P: np.ndarray, Q: np.ndarray) -> int:
        """The index of the first of :attr:`subsets` through which every
        configuration of the straight motion P -> Q captures, the robots kept
        off the object and each other; -1 when none does."""
        tol, r = self.tol, self.r
        if not tol.at_least(_closest_approach(P, Q), 2 * r, self.scale).all():
            return -1
        if not tol.at_least(_clearance(self.A, Q, r), 0.0, self.scale).all():
            return -1
        c = self.cycle
        centers = 0.5 * (P[c] + Q[c])
        rho = 0.5 * np.hypot(*(Q[c] - P[c]).T) * (1 + _DISC_GROWTH) + _DISC_PAD * self.scale
        rho[(Q[c] == P[c]).all(axis=1)] = 0.0
        for k, sub in enumerate(self.subsets):
            if (is_capturing(self.A, centers, rho, self.rc, subset=sub, tolerance=tol)
                    and check_capture(self.A, Q, self.rc, subset=sub, tolerance=tol)):
                return k
        return -1

    def step(self, P: np.ndarray, want: np.ndarray, halvings: int, stuck: np.ndarray):
        """The largest certified move toward ``want`` (n, 2): all robots at a
        halved share, else robot by robot; marks robots that cannot move at
        all in ``stuck``.  ``(Q, k)`` with the index of the certifying subset,
        None when nothing moves."""
        share = 1.0
        for _ in range(halvings + 1):
            Q = P + share * np.where(stuck[:, None], 0.0, want - P)
            k = self.safe(P, Q)
            if k >= 0:
                return Q, k
            share *= 0.5
        for i in np.flatnonzero(~stuck):
            Q = P.copy()
            Q[i] = want[i]
            k = self.safe(P, Q)
            if k >= 0:
                return Q, k
            stuck[i] = True
        return None


# ----------------------------------------------------------------------------- free play


def _free_play(A: Shape, P: np.ndarray, r: float, resolution: int,
               max_slices: int) -> tuple[bool, float, float]:
    """The verifier's caged status and free-play bound (translation, rotation)
    for one formation; ``inf`` when the verifier gives no bound."""
    judge = importlib.import_module(".verify", __package__)
    region = getattr(judge, "caged_region", None)
    if region is None:
        return judge.verify(A, P, r, max_slices=max_slices).caged, math.inf, math.inf
    res = region(A, P, r, resolution=resolution, max_slices=max(max_slices, resolution))
    if not res:
        return False, math.inf, math.inf
    t, a = float(res.max_translation), float(res.max_rotation)
    return True, (t if t == t else math.inf), (a if a == a else math.inf)


def _final_play(A: Shape, P: np.ndarray, r: float, first: tuple, goal: np.ndarray,
                resolution: int, max_resolution: int, max_slices: int) -> tuple:
    """The final formation's bound, refined (resolution doubled) until it is
    within ``goal`` or ``max_resolution`` is reached; the tightest found."""
    best = first
    while not (np.array(best[1:]) <= goal).all() and resolution < max_resolution:
        resolution = min(2 * resolution, max_resolution)
        got = _free_play(A, P, r, resolution, max_slices)
        if got[0]:
            best = (True, min(best[1], got[1]), min(best[2], got[2]))
    return best


def _diameter(A: Shape) -> float:
    X = A.exterior
    return float(np.sqrt(((X[:, None] - X[None]) ** 2).sum(-1).max()))


# ----------------------------------------------------------------------------- entry point


def _as_target(target) -> np.ndarray:
    try:
        t = np.asarray(target, dtype=np.float64)
    except (TypeError, ValueError):
        t = None
    if t is None or t.shape != (2,) or not (np.isfinite(t).all() and (t > 0).all()):
        raise InvalidParameterError(
            f"target must be two finite numbers > 0 (relative translation, rotation), got {target!r}")
    return t


def _start(A: Shape, P: np.ndarray, r: float, B: np.ndarray, tol: Tolerance) -> np.ndarray:
    """The capture cycle of the start formation (through ``B``); InfeasibleError if none."""
    res = check_capture(A, P, r, subset=B, tolerance=tol)
    if not res:
        raise InfeasibleError(
            f"formation_robots do not capture the object ({res.reason}: {res.detail})")
    return np.asarray(res.cycle, dtype=np.int64)


def _run(A: Shape, P: np.ndarray, r: float, steps: int, stepper: _Stepper,
         stop: float) -> tuple[list, list]:
    """The certified formations, from P until every robot touches or is stuck,
    and the index of the subset that certified each (0 for P itself)."""
    c0 = np.maximum(_clearance(A, P, r) - stop, 0.0)
    length = c0 / steps
    stuck = np.zeros(len(P), dtype=bool)
    path, by = [P], [0]
    for _ in range(_STEP_BUDGET * steps):
        stuck |= _clearance(A, path[-1], r) <= _TOUCH * stop
        if stuck.all():
            break
        want = _inward(A, path[-1], r, length, stop)
        got = stepper.step(path[-1], want, halvings=3, stuck=stuck)
        if got is None:
            break
        path.append(got[0])
        by.append(got[1])
    return path, by


def squeeze(shape, formation_robots, radius, *, steps: int = 8, subset=None, tolerance=None,
            target=(0.02, math.radians(2)), speed: float = 1.0,
            resolution: int = 32, max_resolution: int = 8192,
            max_slices: int = 6000, margin: float = 0.0) -> Squeeze:
    """Close a cage: move the robots inward to contact through proven cages.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A`` at the goal pose (the identity of its frame).
    formation_robots : (n, 2) array_like
        A capturing formation in the object frame (it must pass
        :func:`corral.check_capture`), e.g. a plan's cage at the goal.
    radius : float
        Robot radius ``r``.
    steps : int
        Each robot covers its clearance in this many equal moves (more
        when moves have to be halved, at most ``4 * steps`` in all).
    subset : (k, 2) array_like, optional
        The convex subset ``B`` the formation captures through (default as
        in :func:`corral.check_capture`); its erosions
        (:func:`corral.capture.eroded_subsets`) certify the moves that ``B``
        itself cannot, robots pressing on ``B``.
    tolerance : Tolerance or float, optional
        The margins of every capture and disc test.
    target : (2,) array_like
        The free play at which the object counts as held: translation as a
        fraction of the object's diameter, rotation in radians.
    speed : float
        Robot speed, which sets :attr:`Squeeze.duration`.
    resolution : int
        Orientation intervals of the verifier's bound at every step (its
        first pass, >= 4).
    max_resolution : int
        The final formation's bound is refined, the resolution doubled,
        until it is within the target or this resolution is reached (the
        bound on the rotation of an object held at second order only, e.g.
        a square with robots at its edge midpoints, shrinks like the square
        root of the interval width).
    max_slices : int
        Slice budget of each verifier call (at least the resolution).
    margin : float
        Robot radius given up in every certificate (``0 <= margin <= r``):
        the robots are placed for radius ``r`` (they end touching the
        object), but each formation and move is certified, and its free
        play bounded, for robots of radius ``r - margin``.  A controller
        that lets contacts sink that deep or judges a noisy pose checks
        such smaller robots (see :class:`corral.simulate.CageController`);
        the certificates hold for the robots of radius ``r`` too.

    Returns
    -------
    Squeeze
        The certified formations; truthy when the object is held.

    Raises
    ------
    InfeasibleError
        The formation does not capture the object.
    InvalidParameterError
        Bad shape, robots, radius, steps, target or speed.

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> ring = [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]]
    >>> s = squeeze(square, ring, 0.1, steps=4, max_resolution=32)
    >>> s.contacts, s.robots[-1].round(5).tolist()
    (4, [[1.1, 0.5], [0.5, 1.1], [-0.1, 0.5], [0.5, -0.1]])
    >>> bool(s.caged.all()), s.reason in REASONS
    (True, True)
    """
    A = as_shape(shape)
    P = as_robots(formation_robots, name="formation_robots")
    r = as_radius(radius)
    margin = as_nonnegative(margin, "margin")
    if not margin <= r:
        raise InvalidParameterError(f"margin must be at most the radius {r:g}, got {margin:g}")
    rc = r - margin
    steps = as_int(steps, "steps", low=1)
    tol = as_tolerance(tolerance)
    tgt = _as_target(target)
    speed = as_positive(speed, "speed")
    resolution = as_int(resolution, "resolution", low=4)
    max_resolution = as_int(max_resolution, "max_resolution", low=resolution)
    max_slices = as_int(max_slices, "max_slices", low=1)
    size = _diameter(A)
    subsets = eroded_subsets(A, subset)
    cycle = _start(A, P, rc, subsets[0], tol)
    scale = size + 2 * r
    stepper = _Stepper(A, r, cycle, tol, scale, subsets, rc)
    stop = _STOP * tol.disc_slack * scale
    path, by = _run(A, P, r, steps, stepper, stop)
    R = np.stack(path)
    goal = tgt * np.array([size, 1.0])
    plays = [_free_play(A, X, rc, resolution, max_slices) for X in R]
    plays[-1] = _final_play(A, R[-1], rc, plays[-1], goal, resolution, max_resolution,
                            max_slices)
    caged = np.array([p[0] for p in plays])
    free = np.array([p[1:] for p in plays], dtype=np.float64)
    clear = np.maximum(np.stack([_clearance(A, X, r) for X in R]), 0.0)
    reason, detail = _verdict(R, free, clear, goal, _TOUCH * stop)
    return Squeeze(robots=R, free_play=free, caged=caged, clearance=clear, reason=reason,
                   detail=detail, target=goal, size=size, speed=speed, radius=r,
                   touch=_TOUCH * stop, subsets=subsets, certifier=np.array(by, np.int64),
                   margin=margin)


def _verdict(R, free, clear, goal, touch) -> tuple[str, str]:
    touching = int((clear[-1] <= touch).sum())
    n = R.shape[1]
    if len(R) == 1:
        return "no-room", "no robot could move inward without losing the cage"
    t, a = free[-1]
    bound = ("no certified bound on the free play" if math.isinf(t) or math.isinf(a)
             else f"free play <= {t:.3g} and {math.degrees(a):.3g} deg")
    head = f"{len(R) - 1} certified steps, {touching} of {n} robots touching, {bound}"
    if (free[-1] <= goal).all():
        return "held", f"{head}: within the target"
    return "caged", (f"{head} (target {goal[0]:.3g} and {math.degrees(goal[1]):.3g} deg)")
