"""Capturing formations: where to put the robots, and how few will do.

Sudsang [1]_ (Section 3, Fig. 9) sketches three placements of ``n`` disc
robots of radius ``r`` around an object ``A`` with a convex subset ``B`` of
width ``W``; corral builds them and a fourth that minimizes ``n``:

``"enclosing-circle"`` (Fig. 9b)
    The smallest circle enclosing ``A`` (Welzl [2]_), grown by
    ``r + clearance``, with ``n`` robots equally spaced: the smallest ``n``
    whose chords are ``< W + 2r``.  When those chords would be shorter than
    ``2r`` (the robots would overlap), the circle grows until they are not.
``"subset-circle"`` (Fig. 9c)
    The smallest circle enclosing ``B``, grown the same way; robots avoid the
    parts of ``A`` that poke out of it (the circle grows when they cannot).
``"hull"`` (Fig. 9d)
    Robots along the boundary of ``B`` grown by ``r + clearance`` (the
    bounding polygon of ``B`` with rounded corners), avoiding ``A``; grown
    further when the tightest offset admits no placement.
``"fewest"`` (beyond the paper)
    The fewest robots over a family of convex curves around ``B``: ``B``
    grown by increasing offsets up to the hull of ``A``, and both circles.

The robots are placed outside the exterior ring of ``A``, never in a hole:
robots outside cannot reach a hole without crossing the object, so the
formation is built, and its subset ``B`` resolved, for ``A`` with its holes
filled (an annulus is captured like a disc).

Every placement puts the robots, in counter-clockwise order, on the
boundary of a convex polygon ``K'`` that contains ``B_r = B + D(r)`` with a
margin, at positions whose discs clear ``A`` and each other: consecutive
centers are at least ``2r`` apart (a jump shorter than that is never taken,
and no jump lands within ``2r`` of the lap's first robot), and before a
formation is returned every pair of centers is checked to be ``>= 2r``
apart (the ``"robots-overlap"`` rule of :func:`~corral.capture.check_capture`).
With the separation, farthest jumps are no longer optimal, so the count is
also found by an exact breadth-first search over the curve samples (within
a size budget).

Every gap must lie in the window ``[2r, W + 2r)``, which is narrow when
``W`` is small against ``r`` (a ``1 x 0.001`` bar with ``r = 0.1``: gaps
between 0.2 and 0.201).  Samples of a fixed curve then rarely hold a
closing lap, and on ``B_r`` itself, whose ends are arcs of radius about
``r``, two robots ``2r`` apart cannot straddle an end with an admissible
gap.  So each strategy's curve is one of a continuous family (offsets of a
convex polygon by ``rho``, circles of radius ``R``), and where the samples
find nothing, *rings* are built on it: every gap but the closing one of
the same length ``t``, each robot the first point ahead on the curve at
distance ``t`` from the last, with ``t`` solved so that ``n`` gaps close
the lap on the tightest curve, or, when ``t`` would fall below ``2r``,
``t`` fixed inside the window and the curve grown until the lap closes.
Both are batched searches over increasing functions (the lap covered by
``n`` gaps grows with ``t`` and shrinks, relative to the curve, with
``rho``).  A strategy gives up only when no placement is found on any
curve of its family, or when the window is empty (``W`` below the safety
slack :attr:`Tolerance.formation_slack <corral.tolerance.Tolerance>` kept
on both of its sides); :class:`~corral.errors.InfeasibleError` then says
which.

A *gap* from ``p_i`` to
``p_{i+1}`` skips an arc of ``K'``; it is *admissible* when its chord is
``< W + 2r``, the arc turns by ``psi < pi``, and the triangle made by the
chord and the tangents of ``K'`` at its ends (which holds the arc) has
every side ``< W + 2r``.  Then every rule of
:func:`corral.capture.check_capture` holds:

* the robots lie in order on a convex curve: a convex cycle (rule d);
* ``B_r`` meets the gap line only inside ``K'``, i.e. between the two
  robots; where the line is a straight piece of ``K'`` it misses ``B_r``
  (rule e, first half);
* the part of ``B_r`` beyond the gap line lies in the triangle, whose
  diameter is ``< W + 2r``; had its normals turned by ``pi`` or more it
  would hold two support points of ``B_r`` at distance ``>= W + 2r``, the
  width of ``B_r`` (rule e, second half; Lemma 1).

Each formation is finally checked by :func:`~corral.capture.check_capture`;
none is returned that fails.

Margins
-------
The margins that shape a formation are fields of
:class:`~corral.tolerance.Tolerance` (``tolerance=``): ``formation_slack``
(gaps aim below ``(W + 2r)(1 - slack)``, and twice the capture check's
margin below ``W + 2r``; robot centers keep ``2r (1 + slack)`` apart),
``formation_offset`` (every curve keeps that fraction of ``W + 2r`` away
from ``B_r``), ``formation_turn`` (a gap's arc turns by less than ``pi``
minus it); a robot center keeps ``r + clearance`` plus the tolerance's
margin from ``A``.  The other constants of this module are floating-point
guards, sampling densities and search sizes.

Layout
------
:func:`formation` validates its input into a scene (the filled object,
``B`` and the lengths derived from them), asks each curve family of the
strategy for an option (the fewest robots it places, and how to place
``n``), places the target count on the best option that works, and checks
the result (:func:`~corral.capture.check_capture`, robots ``2r`` apart).
Sampled curves are searched by greedy farthest jumps and an exact
breadth-first search over the samples; continuous families by equal-gap
rings (a batched compass walk and a bracketing search).

The lower bound ``n_min_bound``
-------------------------------
For every formation of this family (robots in order on a convex curve
around ``B_r``, admissible gaps), ``n > perimeter(B_r) / (W + 2r) - 3``.
Proof: the robot polygon ``P`` and the gap triangles ``T_i`` cover
``B_r``, so ``perimeter(B_r) <= sum of the triangles' legs``.  A triangle
on a chord ``g_i`` whose tangents turn by ``psi_i`` has legs summing to at
most ``g_i / cos(psi_i / 2)``, and each leg is ``< D = W + 2r``; so its legs
sum to ``< D (1 + f(psi_i))`` with ``f(psi) = min(1, 1/cos(psi/2) - 1)``.
The arcs skipped by the gaps are disjoint, so ``sum psi_i <= 2 pi``; ``f``
is convex up to ``2 pi / 3`` (where it reaches 1) and flat after, so
``f(psi) <= psi * 3 / (2 pi)`` and ``sum f(psi_i) <= 3``.  Hence
``perimeter(B_r) < D (n + 3)``.  The bound is not one over *all* cycles
that pass the capture check: a gap may cut a long thin tip off ``B_r``
(the tip cannot pass a gap narrower than itself), which no perimeter bound
sees.  The separation of the robots only shrinks the family, so the bound
holds for every formation :func:`formation` returns.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
.. [2] E. Welzl, "Smallest enclosing disks (balls and ellipsoids)",
   LNCS 555, 1991.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property, partial
from typing import NamedTuple

import numpy as np

from ._checks import as_choice, as_int, as_radius, as_rng, as_robots, freeze
from ._geometry import close_pairs, signed_area
from .capture import CaptureResult, check_capture, resolve_subset
from .errors import InfeasibleError, InvalidParameterError
from .shapes import TREE_EDGES, Shape, as_shape
from .subsets import Circle
from .tolerance import Tolerance, as_tolerance
from .width import convex_hull, width

__all__ = ["MAX_ROBOTS", "STRATEGIES", "VERIFIED", "Formation", "formation",
           "min_enclosing_circle"]

#: The placement strategies of :func:`formation` whose robots pass the capture condition.
STRATEGIES = ("enclosing-circle", "subset-circle", "hull", "fewest")
#: The strategy on top of them: fewer robots, each placement proven by the verifier
#: (:func:`corral.verified.verified_formation`).
VERIFIED = "verified"
#: The largest number of robots a formation is asked for.
MAX_ROBOTS = 100_000

# Numeric constants: floating-point guards, sampling densities and search
# sizes.  The margins that shape a formation are Tolerance fields.
_TINY = 1e-300  # guards divisions by lengths that underflow
_WELZL_ROUNDING = 1e-12  # relative rounding Welzl's "point outside the circle" test ignores
_SAMPLES_PER_GAP = 24  # curve samples per W + 2r of arc length
_MAX_QUAD_SEGS = 256  # most buffer segments per quarter turn of an offset curve
_BUFFER_ROUNDING = 1e-9  # relative growth of an offset buffer against its vertices' rounding
_CIRCLE_ROUNDING = 1e-12  # relative growth of a circle polygon against rounding
_MIN_CIRCLE_VERTICES = 12  # fewest vertices of a circle polygon
_PARALLEL = 1e-15  # |sin| between two tangents below which they are parallel (division guard)
_STRAIGHT = 1e-9  # tangent turning (radians) of a straight piece of a sampled curve
_LEG_ROUNDING = 1e-12  # relative rounding ignored in the sign of a gap triangle's legs
#: Vertex budget of the outer outline whose hull a big object's "ahull" curves follow.
_HULL_VERTICES = 256
_FAR_GROWTH = 1.01  # the Hausdorff distance from B to A, grown into a safe upper bound
_FAMILY_CURVES = 9  # sampled curves of a family, spaced quadratically from tightest to farthest
_FALLBACK_OFFSETS = (0.125, 0.25, 0.5, 1.0)  # further offsets of the fallback curves, per W + 2r
_DP_BUDGET = 3e7  # array cells the exact search may touch
_MAX_STARTS = 48  # start samples of the greedy and exact searches
_SPREAD_ROUNDS = 16  # bisection rounds of the spread of extra robots
_SPREAD_PRECISION = 1e-4  # ... until the largest requirement is known to this fraction of W + 2r


# ----------------------------------------------------------------------------- result


@dataclass(frozen=True, eq=False)
class Formation:
    """A capturing formation returned by :func:`formation`.

    ``bool(formation)`` is its capture verdict, always true: a placement
    that fails the check is never returned (:func:`formation` raises).

    Attributes
    ----------
    robots : (n, 2) float array
        Robot centers, counter-clockwise cycle order (read-only).
    radius : float
        The robot radius ``r``.
    subset : (k, 2) float array
        The convex subset ``B`` (CCW) the capture condition uses.
    strategy : str
        The strategy that built it (for ``"fewest"``: ``"fewest"``).
    capture : CaptureResult
        :func:`~corral.capture.check_capture` of these robots (always truthy).
    n_min_bound : int
        A proven lower bound on ``n`` over every formation whose robots lie in
        order on a convex curve around ``B_r`` with admissible gaps (see the
        module docstring); for ``"enclosing-circle"`` the exact minimum on its
        circle.
    width : float
        ``W``, the width of ``B``.
    clearance : float
        The extra distance kept between every robot disc and ``A``.
    curve : (m, 2) float array
        The convex curve (CCW polygon) the robots were placed on.
    proof : str
        What the cage rests on: ``"capture-condition"`` (``capture`` holds)
        or ``"verify"`` (``strategy="verified"`` found fewer robots than the
        condition needs, and ``verdict`` proves them).
    verdict : Verdict or None
        The verifier's proof when ``proof == "verify"``.
    search : Search or None
        ``strategy="verified"``: how its search went (verifier calls, work,
        whether the budget cut it short; :class:`corral.verified.Search`).
    """

    robots: np.ndarray
    radius: float
    subset: np.ndarray = field(repr=False)
    strategy: str
    capture: CaptureResult = field(repr=False)
    n_min_bound: int
    width: float
    clearance: float = 0.0
    curve: np.ndarray = field(repr=False, default=None)
    proof: str = "capture-condition"
    verdict: object = field(repr=False, default=None)
    search: object = field(repr=False, default=None)

    def __post_init__(self) -> None:
        freeze(self)

    def __bool__(self) -> bool:
        if self.proof == "verify":
            return self.verdict is not None and self.verdict.status == "caged"
        return bool(self.capture)

    @property
    def n(self) -> int:
        """The number of robots."""
        return len(self.robots)

    @property
    def margin(self) -> float:
        """The smallest gap margin ``W + 2r - max gap``."""
        return float(np.min(self.capture.margins))

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "strategy": self.strategy,
            "n": self.n,
            "n_min_bound": int(self.n_min_bound),
            "radius": float(self.radius),
            "clearance": float(self.clearance),
            "width": float(self.width),
            "margin": self.margin,
            "robots": np.asarray(self.robots).tolist(),
            "subset": np.asarray(self.subset).tolist(),
            "capture": self.capture.to_dict(),
            "proof": self.proof,
            "verdict": None if self.verdict is None else {
                k: v for k, v in self.verdict.to_dict().items() if k != "path"},
            "search": None if self.search is None else self.search.to_dict(),
        }


# ----------------------------------------------------------------------------- circles


def _circle2(a, b):
    c = 0.5 * (a + b)
    return c, float(np.hypot(*(a - c)))


def _circle3(a, b, c):
    bx, by = b - a
    cx, cy = c - a
    d = 2.0 * (bx * cy - by * cx)
    if abs(d) < _TINY:  # collinear: the widest pair
        pairs = [(a, b), (a, c), (b, c)]
        return max((_circle2(*p) for p in pairs), key=lambda t: t[1])
    b2, c2 = bx * bx + by * by, cx * cx + cy * cy
    u = np.array([(cy * b2 - by * c2) / d, (bx * c2 - cx * b2) / d])
    return a + u, float(np.hypot(*u))


def _outside(p: np.ndarray, c: np.ndarray, R: float) -> bool:
    """Whether ``p`` lies outside the circle ``(c, R)``, beyond rounding."""
    return np.hypot(*(p - c)) > R * (1 + _WELZL_ROUNDING) + _TINY


def min_enclosing_circle(points, *, rng=0) -> Circle:
    """The smallest circle enclosing a point set (Welzl's algorithm [2]_).

    Parameters
    ----------
    points : (m, 2) array_like
        The points (only their convex hull matters).
    rng : numpy.random.Generator, int or None
        Order of the randomized incremental construction (the circle does
        not depend on it, up to rounding).

    Returns
    -------
    Circle
        The named tuple :class:`corral.subsets.Circle` ``(center, radius)``:
        ``center`` a read-only (2,) float array, ``radius`` the largest
        distance from ``center`` to a point (so that every point is inside,
        whatever the rounding).

    Examples
    --------
    >>> c, R = min_enclosing_circle([[0, 0], [2, 0], [1, 0.5]])
    >>> c.round(6).tolist(), round(R, 6)
    ([1.0, 0.0], 1.0)
    """
    P = convex_hull(as_robots(points, name="points"))
    P = P[as_rng(rng).permutation(len(P))]
    c, R = P[0].copy(), 0.0
    for i in range(1, len(P)):
        if _outside(P[i], c, R):
            c, R = P[i].copy(), 0.0
            for j in range(i):
                if _outside(P[j], c, R):
                    c, R = _circle2(P[i], P[j])
                    for k in range(j):
                        if _outside(P[k], c, R):
                            c, R = _circle3(P[i], P[j], P[k])
    R = float(np.hypot(*(P - c).T).max())
    c = np.array(c, dtype=np.float64)
    c.setflags(write=False)
    return Circle(center=c, radius=R)


# ----------------------------------------------------------------------------- curves


def _offset_curve(poly: np.ndarray, dist: float, h: float) -> np.ndarray:
    """CCW polygon with vertices outside ``poly + D(dist)`` containing it.

    The buffer's vertices are on the offset arcs; the buffer distance is
    inflated so that the chords between them stay outside ``poly + D(dist)``.
    Long edges are split so that consecutive vertices are <= h apart.
    """
    import shapely

    qs = int(min(_MAX_QUAD_SEGS, max(2, math.ceil(0.5 * math.pi * dist / max(h, _TINY)))))
    grow = dist / math.cos(math.pi / (4 * qs)) * (1 + _BUFFER_ROUNDING)
    g = shapely.Polygon(poly).buffer(grow, quad_segs=qs)
    g = shapely.segmentize(g, h)
    ring = np.asarray(g.exterior.coords)[:-1]
    return ring if signed_area(ring) > 0 else ring[::-1]


def _circle_curve(center: np.ndarray, R: float, h: float) -> np.ndarray:
    """CCW regular polygon whose inscribed circle has radius R."""
    m = max(_MIN_CIRCLE_VERTICES, int(math.ceil(2 * math.pi * R / h)))
    Rc = R / math.cos(math.pi / m) * (1 + _CIRCLE_ROUNDING)
    a = 2 * math.pi * np.arange(m) / m
    return center + Rc * np.c_[np.cos(a), np.sin(a)]


def _allowed(A: Shape, X: np.ndarray, need: float) -> np.ndarray:
    """Positions whose robot disc (grown by the clearance) clears A."""
    import shapely

    if A.n_vertices > TREE_EDGES:  # outside and at least need away, in one
        return A.signed_distance(X) >= need
    inside = shapely.contains_xy(A.geometry, X[:, 0], X[:, 1])
    dist = shapely.distance(A.geometry.boundary, shapely.points(X))
    return ~inside & (dist >= need)


def _perimeter(P: np.ndarray) -> float:
    return float(np.hypot(*(np.roll(P, -1, axis=0) - P).T).sum())


def _turning(X: np.ndarray):
    """Unit edge directions ``T`` (M, 2), edge lengths (M,) and the cumulative
    exterior angles over three laps (3M + 1,) of a CCW convex polygon: the
    tangent turns by ``cum[b + 1] - cum[a + 1]`` from edge ``a`` to edge ``b``."""
    seg = np.roll(X, -1, axis=0) - X
    sl = np.hypot(seg[:, 0], seg[:, 1])
    T = seg / sl[:, None]
    Tp = np.roll(T, 1, axis=0)
    ext = np.arctan2(Tp[:, 0] * T[:, 1] - Tp[:, 1] * T[:, 0], (Tp * T).sum(1))
    ext = np.maximum(ext, 0.0)  # a convex ring turns left (rounding aside)
    cum = np.concatenate([[0.0], np.cumsum(np.concatenate([ext, ext, ext]))])
    return T, sl, cum


def _gap_requirements(e: np.ndarray, Tk: np.ndarray, Tj: np.ndarray, psi: np.ndarray,
                      turn_margin: float) -> np.ndarray:
    """The ``D`` a gap needs to be admissible (inf: never).

    ``e`` (..., 2) is the chord, ``Tk`` and ``Tj`` the tangents of the curve
    where the gap leaves and where it arrives, ``psi`` the turning of the
    tangent in between (it must stay below ``pi - turn_margin``).  The
    requirement is the chord on a straight piece, else the longest side of
    the triangle made by the chord and the two tangent lines (see the module
    docstring).
    """
    g = np.hypot(e[..., 0], e[..., 1])
    det = Tk[..., 0] * Tj[..., 1] - Tk[..., 1] * Tj[..., 0]
    parallel = np.abs(det) <= _PARALLEL
    safe = np.where(parallel, 1.0, det)
    a = (e[..., 0] * Tj[..., 1] - e[..., 1] * Tj[..., 0]) / safe
    b = (Tk[..., 0] * e[..., 1] - Tk[..., 1] * e[..., 0]) / safe
    straight = psi <= _STRAIGHT
    req = np.where(straight, g, np.maximum(g, np.maximum(a, b)))
    legs_back = (a < -_LEG_ROUNDING * g) | (b < -_LEG_ROUNDING * g)
    bad = (psi >= np.pi - turn_margin) | (~straight & (legs_back | parallel))
    return np.where(bad, np.inf, req)


# ----------------------------------------------------------------------------- scene


@dataclass(frozen=True)
class _Scene:
    """What every strategy works with: the object with its holes filled, the
    subset, the tolerance and the lengths derived from them."""

    shape: Shape  # the object as given: the final capture check judges it
    A: Shape  # the object, holes filled: robots are placed outside it
    B: np.ndarray  # the convex subset (CCW)
    r: float
    c: float  # clearance
    W: float
    tol: Tolerance

    @property
    def D(self) -> float:
        return self.W + 2 * self.r

    @property
    def Dp(self) -> float:
        """The largest gap aimed at: ``W + 2r`` less the safety slack, and at
        least twice the capture check's margin below ``W + 2r``."""
        D = self.D
        return min(D * (1 - self.tol.formation_slack), D - 2 * self.tol.margin(D))

    @property
    def sep(self) -> float:
        """The distance kept between robot centers: 2r and the safety slack."""
        return 2.0 * self.r * (1.0 + self.tol.formation_slack)

    @property
    def base(self) -> float:
        """The offset of the tightest curve: ``r + clearance`` and the offset margin."""
        return self.r + self.c + self.tol.formation_offset * self.D

    @cached_property
    def hull(self) -> np.ndarray:
        """The convex hull the ``"ahull"`` curves are offset from: of ``A``, or
        for a big object of its certified outer outline (a superset: its
        offsets clear ``A`` too, and every position is checked on ``A``)."""
        from .simplify import for_pipeline

        return convex_hull(for_pipeline(self.A, "outer", _HULL_VERTICES, self.tol).shape.exterior)

    @property
    def need(self) -> float:
        """The distance a robot center keeps from ``A``."""
        return self.r + self.c + self.tol.margin(self.D)

    @property
    def turn(self) -> float:
        """How far below ``pi`` the turning of a gap's arc stays."""
        return self.tol.formation_turn

    @property
    def h(self) -> float:
        """The sample spacing of the sampled curves."""
        return self.D / _SAMPLES_PER_GAP


def _scene(A0: Shape, r: float, c: float, subset, tol: Tolerance) -> _Scene:
    """The scene of a formation; ``subset`` resolved as check_capture does,
    for the object with its holes filled."""
    A = A0.filled
    B = resolve_subset(A, subset)
    W = float(width(B).value)
    if not W + 2 * r > 0:
        raise InvalidParameterError("the subset has zero width and radius is 0")
    return _Scene(shape=A0, A=A, B=B, r=r, c=c, W=W, tol=tol)


def _family_bound(B: np.ndarray, r: float, D: float) -> int:
    L = _perimeter(B) + 2 * math.pi * r
    return max(3, int(math.floor(L / D - 3.0)) + 1)


# ----------------------------------------------------------------------------- sampled curves


@dataclass
class _Curve:
    X: np.ndarray  # (M, 2) CCW convex polygon
    allowed: np.ndarray  # (M,) bool
    req: np.ndarray  # (M, w) the D a jump k -> k + d + 1 needs (inf: never)
    length: float
    sep: float = 0.0  # smallest distance between robot centers (2r and a hair)


class _Lap(NamedTuple):
    """Robots on a sampled curve: their number and sample indices, in order."""

    count: int
    idx: np.ndarray


def _requirements(X: np.ndarray, allowed: np.ndarray, S: _Scene) -> np.ndarray:
    M = len(X)
    T, sl, cum = _turning(X)
    arc = np.concatenate([[0.0], np.cumsum(np.concatenate([sl, sl, sl]))])
    ahead = np.searchsorted(arc, arc[:M] + 2.0 * S.Dp) - np.arange(M)
    w = int(min(M - 1, max(2, ahead.max() + 1)))
    k = np.arange(M)[:, None]
    d = np.arange(1, w + 1)[None, :]
    j = (k + d) % M
    e = X[j] - X[k]
    req = _gap_requirements(e, T[k], T[(j - 1) % M], cum[k + d] - cum[k + 1], S.turn)
    bad = ~allowed[j] | ~allowed[k]
    bad |= np.hypot(e[..., 0], e[..., 1]) < S.sep  # consecutive robot discs may not overlap
    return np.where(bad, np.inf, req)


def _make_curve(S: _Scene, X: np.ndarray) -> _Curve:
    allowed = _allowed(S.A, X, S.need)
    req = _requirements(X, allowed, S)
    return _Curve(X, allowed, req, _perimeter(X), S.sep)


def _greedy(cv: _Curve, Dp: float, exact: bool = True, at_most: int | None = None):
    """Fewest robots on the curve with every gap requirement < Dp: a
    :class:`_Lap`, or None.

    Greedy farthest jumps are optimal when every shorter jump is admissible
    too; the separation of the robots (no jump shorter than ``2r``) breaks
    that, so when there is a separation the exact breadth-first search
    :func:`_fewest_exact` is run too (within a size budget) and the better
    answer kept; with ``exact=False`` only when the greedy fails.
    ``at_most`` caps the count the exact search looks for (a caller that
    only needs ``<= n``).
    """
    lap = _farthest(cv, Dp)
    # a lap of the curve needs at least length / Dp chords: no better then
    fewest = max(3, math.ceil(cv.length / Dp))
    if cv.sep > 0 and (lap is None or (exact and lap.count > fewest)):
        steps = lap.count - 1 if lap is not None else len(cv.req)
        if at_most is not None:
            steps = min(steps, at_most)
            if lap is not None and lap.count <= at_most:
                return lap
        found = _fewest_exact(cv, Dp, steps)
        if found is not None and (lap is None or found.count < lap.count):
            return found
    return lap


def _starts(cv: _Curve, adm: np.ndarray) -> np.ndarray:
    """Start samples within one jump of the first allowed one (at most _MAX_STARTS)."""
    ok = np.flatnonzero(cv.allowed & adm.any(1))
    if len(ok) == 0:
        return ok
    k0 = ok[0]
    row = np.flatnonzero(adm[k0])
    span = int(row.max()) + 1 if len(row) else 1
    starts = ok[(ok >= k0) & (ok <= k0 + span)]
    if len(starts) > _MAX_STARTS:
        starts = starts[np.linspace(0, len(starts) - 1, _MAX_STARTS).astype(int)]
    return starts


def _budget_starts(starts: np.ndarray, M: int, w: int, max_steps: int):
    """As many of ``starts`` as the exact search's budget allows, or None."""
    if float(len(starts)) * (M + 1) * w * max_steps <= _DP_BUDGET:
        return starts
    k = max(1, int(_DP_BUDGET / ((M + 1) * w * max_steps)))
    if float(k) * (M + 1) * w * max_steps > _DP_BUDGET:
        return None
    return starts[np.linspace(0, len(starts) - 1, k).astype(int)]


def _fewest_bound(adm: np.ndarray, starts: np.ndarray) -> float:
    """A lower bound on the jumps of any lap from ``starts`` (inf: none closes).

    Relaxation: from sample ``p`` every landing up to its farthest
    admissible jump ``p + far(p)`` is allowed (a superset of the true jumps,
    the separation ignored).  After ``k`` relaxed jumps from ``s`` the reach
    is at most ``R_k``, with ``R_{k+1}`` the largest ``p + far(p)`` over
    ``min(starts) <= p <= R_k`` (a superset again); the lap needs
    ``R_k >= s + M``.  A true lap of ``k`` jumps is a relaxed one, so the
    first such ``k`` bounds the exact search from below.
    """
    M, w = adm.shape
    far = np.where(adm.any(1), w - np.argmax(adm[:, ::-1], axis=1), 0)
    s0 = int(starts.min())
    p = np.arange(s0, s0 + 2 * M + 1)
    reach = np.maximum.accumulate(p + far[p % M])
    R = starts.astype(np.int64)
    for k in range(1, M + 2):
        nxt = reach[np.minimum(R - s0, 2 * M)]
        if (nxt >= starts + M).any():
            return k
        if (nxt <= R).all():
            break
        R = nxt
    return math.inf


def _fewest_exact(cv: _Curve, Dp: float, max_steps: int):
    """Fewest robots by breadth-first search over the curve samples.

    From each start, the set of samples reachable with ``k`` admissible
    jumps (none landing within ``sep`` of the start) is grown until the lap
    closes.  Returns a :class:`_Lap` or None, also when the search would
    exceed ``_DP_BUDGET``.
    """
    M, w = cv.req.shape
    adm = cv.req < Dp
    starts = _starts(cv, adm)
    if len(starts) == 0 or _fewest_bound(adm, starts) > max_steps:
        return None
    starts = _budget_starts(starts, M, w, max_steps)
    if starts is None:
        return None
    S = len(starts)
    glob = (starts[:, None] + np.arange(M + 1)[None, :]) % M  # (S, M + 1) sample of offset q
    rel = cv.X[glob] - cv.X[starts][:, None, :]
    land_ok = np.hypot(rel[..., 0], rel[..., 1]) >= cv.sep
    land_ok[:, M] = True  # closing on the start
    land_ok[:, 0] = False
    reach = np.zeros((S, M + 1), dtype=bool)
    reach[:, 0] = True
    parents = []
    for k in range(1, max_steps + 1):
        new = np.zeros_like(reach)
        par = np.zeros((S, M + 1), dtype=np.int32)
        for d in range(1, w + 1):
            src = reach[:, : M + 1 - d] & adm[glob[:, : M + 1 - d], d - 1]
            hit = src & ~new[:, d:]
            par[:, d:][hit] = d
            new[:, d:] |= src
        new &= land_ok
        parents.append(par)
        reach = new
        done = np.flatnonzero(reach[:, M])
        if len(done):
            s = int(done[0])
            return _Lap(max(k, 1), (starts[s] + _trace(parents, s, M)) % M)
        if not reach.any():
            break
    return None


def _trace(parents: list, s: int, M: int) -> np.ndarray:
    """The sample offsets of the path that closed the lap of start ``s``."""
    path, pos = [], M
    for par in reversed(parents):
        pos -= int(par[s, pos])
        path.append(pos)
    return np.asarray(path[::-1])


def _farthest(cv: _Curve, Dp: float):
    """Fewest robots on the curve with every gap requirement < Dp (greedy).

    Returns a :class:`_Lap` or None.  Greedy farthest jumps from several
    starts, landing exactly on the start after one lap.  A jump never lands
    within ``sep`` of the start (but on it): the last robot could not be
    placed there without overlapping the first.
    """
    M, w = cv.req.shape
    adm = cv.req < Dp
    starts = _starts(cv, adm)
    if len(starts) == 0:
        return None
    S = len(starts)
    pos = starts.astype(np.int64).copy()
    end = pos + M
    alive = np.ones(S, dtype=bool)
    closed = np.zeros(S, dtype=bool)
    count = np.ones(S, dtype=np.int64)
    dd = np.arange(1, w + 1)
    hist = [pos.copy()]
    rS = np.arange(S)
    if cv.sep > 0:  # which samples a jump may land on: not within sep of its lap's start
        off = cv.X[None, :, :] - cv.X[starts % M][:, None, :]
        clear = np.hypot(off[..., 0], off[..., 1]) >= cv.sep  # (S, M)
    for _ in range(M):
        rows = adm[pos % M]
        limit = end - pos
        can_close = (limit <= w) & rows[rS, np.clip(limit - 1, 0, w - 1)]
        closed |= alive & can_close
        alive &= ~can_close
        valid = rows & (dd[None, :] < limit[:, None])
        if cv.sep > 0:
            valid &= clear[rS[:, None], (pos[:, None] + dd[None, :]) % M]
        alive &= valid.any(1)
        if not alive.any():
            break
        far = w - np.argmax(valid[:, ::-1], axis=1)
        pos = np.where(alive, pos + far, pos)
        count += alive
        hist.append(pos.copy())
    if not closed.any():
        return None
    cnt = np.where(closed, count, np.iinfo(np.int64).max)
    best = int(np.argmin(cnt))
    n = int(cnt[best])
    return _Lap(n, np.array([h[best] for h in hist[:n]]) % M)


def _spread(cv: _Curve, n: int, D: float):
    """n robots on the curve with the largest requirement as small as
    possible: sample indices (n,), or None."""
    lap = _greedy(cv, D, at_most=n)
    if lap is None or lap.count > n:
        return None
    return _split_gaps(cv, list(_tightest(cv, n, D, lap.idx)), n, D)


def _tightest(cv: _Curve, n: int, D: float, idx: np.ndarray) -> np.ndarray:
    """The robots of the smallest requirement for which at most ``n`` fit
    (bisection; ``idx`` the robots that fit below ``D``)."""
    hi, best = D, idx
    finite = cv.req[np.isfinite(cv.req)]
    lo = float(finite.min()) if len(finite) else 0.0
    for _ in range(_SPREAD_ROUNDS):
        mid = 0.5 * (lo + hi)
        lap = _greedy(cv, mid, exact=False, at_most=n)
        if lap is not None and lap.count <= n:
            hi, best = mid, lap.idx
        else:
            lo = mid
        if hi - lo <= _SPREAD_PRECISION * D:
            break
    return best


def _split_gaps(cv: _Curve, idx: list, n: int, D: float):
    """Add robots until there are ``n``, each splitting the gap that needs
    most at its best sample: indices (n,), or None."""
    M = len(cv.req)
    while len(idx) < n:
        need = [_jump(cv, idx[i], idx[(i + 1) % len(idx)]) for i in range(len(idx))]
        for i in np.argsort(need)[::-1]:
            a, b = idx[i], idx[(i + 1) % len(idx)]
            span = (b - a) % M or M
            scored = [(max(_jump(cv, a, m), _jump(cv, m, b)), m)
                      for m in ((a + s) % M for s in range(1, span))]
            scored = [t for t in scored if np.isfinite(t[0]) and t[0] < D]
            if scored:
                idx.insert(i + 1, min(scored)[1])
                break
        else:
            return None
    return np.asarray(idx)


def _jump(cv: _Curve, a: int, b: int) -> float:
    M, w = cv.req.shape
    d = (b - a) % M
    if d == 0 or d > w:
        return np.inf
    return float(cv.req[a, d - 1])


# ----------------------------------------------------------------------------- rings

_ARC_STEPS = 256  # polygon vertices per full turn of the offset arcs of a ring family
_ARC_ROUNDING = 1e-9  # rounding ignored when counting the arc steps of a turn
_NO_TURN = 1e-12  # a vertex of the offset polygon turning less (radians) gets no arc
_WAYS = 32  # candidates per round of the batched searches
_ROUNDS = 12  # rounds at most (each shrinks a bracket 33-fold)
_PHASES = 4  # start positions of a ring, spread over one gap
_EXTRA_ROBOTS = 6  # robots beyond the family's fewest tried before giving up
_LAST_ON_EDGE = 1.0 - 1e-12  # the largest position on an edge (in [0, 1)) a walk starts at
_NEAR_REACH = 2.0  # the next point at distance t usually lies within arc 2t ...
_FAR_REACH = 2 * np.pi * 1.01  # ... always within arc 2 pi t (and a little)
_FIRST_LOOK = 8  # vertices ahead a walk step looks at after its own edge, before the windows
_LAP_ROUNDING = 1e-12  # relative rounding ignored when a walk closes its lap
_SHORTEST_GAP = 1e-6  # the shortest gap a ring tries, per W + 2r (for r = 0)
_TIGHT_AIM = 0.02  # grown curves aim this far into the gap window (see _aim) ...
_GROWN_AIMS = (_TIGHT_AIM, 0.25, 0.75)  # ... then further, for sharp bends
_BRACKET_PRECISION = 0.02  # ring searches stop within this fraction of the window per gap
_MAX_DOUBLINGS = 60  # doublings of the growth that brackets a ring's curve


@dataclass(frozen=True)
class _Family:
    """Convex curves ``X(rho) = V + rho U`` (CCW polygons) for ``rho >= rho_min``.

    The offsets of a convex polygon ``C`` by ``rho``: ``V`` holds vertices of
    ``C``, ``U`` unit normals sampled on the offset arcs, so that every
    ``X(rho)`` is a convex polygon whose points are at distance between
    ``rho cos(pi / _ARC_STEPS)`` and ``rho`` from ``C``.  Its edge directions
    do not depend on ``rho``.
    """

    V: np.ndarray  # (M, 2)
    U: np.ndarray  # (M, 2)
    rho_min: float

    def curve(self, rho: float) -> np.ndarray:
        """The polygon ``X(rho)``, (M, 2)."""
        return self.V + rho * self.U


def _offset_family(C: np.ndarray, dist: float) -> _Family:
    """The family of offsets of the convex CCW polygon ``C`` that keep every
    curve point at least ``dist`` away from ``C``."""
    e = np.roll(C, -1, axis=0) - C
    alpha = np.arctan2(-e[:, 0], e[:, 1])  # outward normal of each edge
    V, U = [], []
    step = 2 * np.pi / _ARC_STEPS
    for i in range(len(C)):
        turn = (alpha[i] - alpha[i - 1]) % (2 * np.pi)
        q = int(math.ceil(turn / step - _ARC_ROUNDING)) if turn > _NO_TURN else 0
        ang = alpha[i - 1] + turn * np.arange(q + 1) / max(q, 1)
        V.append(np.repeat(C[i][None], q + 1, axis=0))
        U.append(np.c_[np.cos(ang), np.sin(ang)])
    return _Family(np.concatenate(V), np.concatenate(U), dist / math.cos(step / 2))


class _Walk(NamedTuple):
    """Compass walks of K candidates (see :func:`_walk`)."""

    pos: np.ndarray  # (steps + 1, K, 2) the points
    edge: np.ndarray  # (steps + 1, K) unwrapped edge index of each point
    u: np.ndarray  # (steps + 1, K) position on that edge, in [0, 1)
    arc: np.ndarray  # (steps + 1, K) unwrapped arc length from the curve's vertex 0
    lap: np.ndarray  # (K,) the curve lengths
    ok: np.ndarray  # (K,) false where a step found no point


class _Polygons:
    """K polygons of a family (one per candidate) with their arc lengths."""

    def __init__(self, fam: _Family, rho: np.ndarray):
        self.K = len(rho)
        self.X = fam.V[None] + rho[:, None, None] * fam.U[None]
        self.M = self.X.shape[1]
        self.E = np.roll(self.X, -1, axis=1) - self.X
        self.el = np.hypot(self.E[..., 0], self.E[..., 1])
        self.S = np.concatenate([np.zeros((self.K, 1)), np.cumsum(self.el, axis=1)], axis=1)
        self.lap = self.S[:, -1]
        S, lap = self.S[:, :-1], self.lap[:, None]
        self.S3 = np.concatenate([S, S + lap, S + 2 * lap], 1)
        self.kk = np.arange(self.K)

    def window(self, reach: np.ndarray) -> int:
        """Vertices ahead that cover arc ``reach[k]`` from every vertex."""
        w = 1
        for k in range(self.K):
            ahead = np.searchsorted(self.S3[k], self.S[k, :-1] + reach[k], side="right")
            w = max(w, int((ahead - np.arange(self.M)).max()) + 1)
        return min(w, self.M)

    def start(self, frac: np.ndarray):
        """Edge, position on it and point at arc-length fraction ``frac``."""
        kk, el = self.kk, self.el
        s0 = (frac % 1.0) * self.lap
        e = np.array([int(np.searchsorted(self.S[k], s0[k], side="right")) - 1
                      for k in range(self.K)])
        e = np.clip(e, 0, self.M - 1)
        u = np.clip((s0 - self.S[kk, e]) / el[kk, e], 0.0, _LAST_ON_EDGE)
        return e, u, self.X[kk, e] + u[:, None] * self.E[kk, e]

    def arc(self, e: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Unwrapped arc length of position ``u`` on unwrapped edge ``e``."""
        ei = e % self.M
        return self.S[self.kk, ei] + u * self.el[self.kk, ei] + (e // self.M) * self.lap

    def first_far(self, rows, e, p, w: int, t2):
        """For candidates ``rows``: is a vertex among the ``w`` ahead of p at
        distance >= t, and the offset of the first one (minus one)."""
        idx = (e[rows][:, None] + np.arange(1, w + 1)[None, :]) % self.M
        Q = self.X[rows[:, None], idx]
        d2 = (Q[..., 0] - p[rows][:, None, 0]) ** 2 + (Q[..., 1] - p[rows][:, None, 1]) ** 2
        hit = d2 >= t2[rows][:, None]
        return hit.any(1), np.argmax(hit, axis=1)

    def on_edge(self, e, p, t2):
        """The point at distance t from ``p`` on edge ``e`` (beyond ``p``):
        ``(u, point)``, ``u`` clipped to [0, 1]."""
        ei = e % self.M
        A0, Ed, a = self.X[self.kk, ei], self.E[self.kk, ei], self.el[self.kk, ei] ** 2
        rel = A0 - p
        b = (Ed * rel).sum(-1)
        c = (rel * rel).sum(-1) - t2
        root = np.sqrt(np.maximum(b * b - a * c, 0.0))
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.where(b <= 0, (root - b) / a, -c / (b + root))
        u = np.clip(np.nan_to_num(u, nan=1.0), 0.0, 1.0)
        return u, A0 + u[:, None] * Ed


def _walk(fam: _Family, rho: np.ndarray, t: np.ndarray, start: np.ndarray,
          steps: int) -> _Walk:
    """Compass walks on ``X(rho[k])``: ``steps`` chords of length ``t[k]`` each.

    Candidate ``k`` starts at arc-length fraction ``start[k]`` of its curve;
    every step goes to the first point ahead on the curve at distance
    ``t[k]`` (a step finds no point only for chords beyond the curve's width).
    """
    P = _Polygons(fam, rho)
    w_near, w_far = P.window(_NEAR_REACH * t), P.window(_FAR_REACH * t)
    e, u, p = P.start(start)
    t2 = t * t
    ok = np.ones(P.K, dtype=bool)
    pos, edges, us, arcs = [p], [e.copy()], [u], [P.arc(e, u)]
    sizes = sorted({min(1, P.M), min(_FIRST_LOOK, w_near), w_near, w_far})
    for _ in range(steps):
        found = np.zeros(P.K, dtype=bool)
        f = np.zeros(P.K, dtype=np.int64)
        rows = P.kk
        for w in sizes:  # most steps end on the edge they start on: look there first
            found[rows], f[rows] = P.first_far(rows, e, p, w, t2)
            rows = rows[~found[rows]]
            if len(rows) == 0:
                break
        ok &= found
        e = e + f
        u, p = P.on_edge(e, p, t2)
        at_end = u >= 1.0
        e = np.where(at_end, e + 1, e)
        u = np.where(at_end, 0.0, u)
        pos.append(p)
        edges.append(e.copy())
        us.append(u)
        arcs.append(P.arc(e, u))
    return _Walk(pos=np.array(pos), edge=np.array(edges), u=np.array(us), arc=np.array(arcs),
                 lap=P.lap, ok=ok)


def _bracket(g, lo: np.ndarray, hi: np.ndarray, tol: np.ndarray):
    """Batched search of increasing functions: shrink ``[lo, hi]`` per problem
    keeping ``g(lo) < 0 <= g(hi)`` until ``hi - lo <= tol``.

    ``g`` maps an (P, K) array of arguments to (P, K) values (nan: unknown,
    read as ``>= 0``).  Returns the final ``lo, hi``.
    """
    lo, hi = lo.astype(float).copy(), hi.astype(float).copy()
    frac = np.arange(1, _WAYS + 1) / (_WAYS + 1)
    for _ in range(_ROUNDS):
        if (hi - lo <= tol).all():
            break
        x = lo[:, None] + (hi - lo)[:, None] * frac[None, :]
        neg = g(x) < 0  # nan compares False: unknown counts as >= 0
        below = np.where(neg, x, -np.inf).max(1)
        above = np.where(~neg, x, np.inf).min(1)
        lo = np.maximum(lo, below)
        hi = np.minimum(hi, np.where(np.isfinite(above), above, hi))
        lo = np.minimum(lo, hi)
    return lo, hi


def _ring_check(fam: _Family, rho: float, walk: _Walk, k: int, n: int, S: _Scene):
    """Robots ``0 .. n-1`` of candidate ``k`` of a walk as a ring: (n, 2)
    robots when every gap is admissible and every robot clears ``A``."""
    X = fam.curve(rho)
    M = len(X)
    T, _, cum = _turning(X)
    P = walk.pos[:n, k]
    e = walk.edge[:n, k].astype(np.int64)
    u = walk.u[:n, k]
    e = e - (e[0] // M) * M
    # the lap closes on robot 0, one turn later
    e_to = np.r_[e[1:], e[0] + M]
    u_to = np.r_[u[1:], u[0]]
    arrive = np.where(u_to > 0, e_to, e_to - 1)
    chord = np.roll(P, -1, axis=0) - P
    g = np.hypot(chord[:, 0], chord[:, 1])
    if not ((g >= S.sep).all() and (g < S.Dp).all()):
        return None
    psi = cum[np.clip(arrive + 1, 0, 3 * M)] - cum[np.clip(e + 1, 0, 3 * M)]
    req = _gap_requirements(chord, T[e % M], T[arrive % M], psi, S.turn)
    if not (req < S.Dp).all() or not _allowed(S.A, P, S.need).all():
        return None
    return P


def _aim(lo, Dp: float, q: float):
    """A gap length ``q`` of the way from ``lo`` into the window ``[lo, Dp)``,
    but no more than ``q lo`` above ``lo`` (a wide window is not worth a
    much larger curve)."""
    return lo + q * np.minimum(Dp - lo, lo)


def _ring_count(fam: _Family, Dp: float) -> int:
    """The fewest robots of any equal-gap ring of the family (on its
    smallest curve: larger curves need more)."""
    rho = np.full(_PHASES, fam.rho_min)
    lap = _perimeter(fam.curve(fam.rho_min))
    t = np.full(_PHASES, Dp)
    start = np.arange(_PHASES) * Dp / (_PHASES * lap)
    steps = int(math.ceil(lap / Dp)) + 2
    wk = _walk(fam, rho, t, start, steps)
    done = wk.arc >= wk.arc[0] + wk.lap - _LAP_ROUNDING * lap
    first = np.where(done.any(0), np.argmax(done, axis=0), steps + 1)
    return max(3, int(first.min()))


class _Placement(NamedTuple):
    """Robots of a strategy and the curve they lie on."""

    robots: np.ndarray  # (n, 2)
    curve: np.ndarray  # (m, 2) CCW polygon


class _RingSearch:
    """``n`` robots equally spaced (every gap but the closing one equal) on a
    curve of a family.

    :meth:`place` tries the smallest curve first (the gap length solved for
    the lap); then, when those gaps would be shorter than ``sep`` or not
    admissible (the curve bends too sharply for them), the curve grown until
    gaps a little, a quarter, then three quarters of the way from
    ``max(sep, that length)`` to ``Dp`` close the lap.  Each search runs for
    ``_PHASES`` start points.
    """

    def __init__(self, fam: _Family, n: int, S: _Scene):
        self.fam, self.n, self.S = fam, n, S
        self.lap0 = _perimeter(fam.curve(fam.rho_min))
        # the lap grows linearly with rho: by the arc edges' lengths at rho = 1
        arc = (np.roll(fam.V, -1, axis=0) == fam.V).all(1)
        self.per_rho = float(np.hypot(*(np.roll(fam.U, -1, axis=0) - fam.U)[arc].T).sum())
        self.win = S.Dp - S.sep
        self.start = np.arange(_PHASES) * S.Dp / (_PHASES * self.lap0)
        self.t_lo = max(S.sep, _SHORTEST_GAP * S.Dp)

    def place(self) -> _Placement | None:
        got, base, fits_somewhere = self._on_smallest()
        if got is not None or not fits_somewhere:
            return got
        return self._on_grown(base)

    def residual(self, rho: np.ndarray, t: np.ndarray) -> np.ndarray:
        """Arc by which n chords overshoot one lap (P, K)."""
        Pn, K = rho.shape
        wk = _walk(self.fam, rho.ravel(), t.ravel(), np.repeat(self.start, K), self.n)
        res = wk.arc[self.n] - wk.arc[0] - wk.lap
        return np.where(wk.ok, res, np.nan).reshape(Pn, K)

    def finish(self, rho: np.ndarray, t: np.ndarray) -> _Placement | None:
        """The first phase whose ring on ``X(rho)`` with gaps ``t`` passes."""
        wk = _walk(self.fam, rho, t, self.start, self.n - 1)
        for k in range(_PHASES):
            if wk.ok[k]:
                P = _ring_check(self.fam, float(rho[k]), wk, k, self.n, self.S)
                if P is not None:
                    return _Placement(P, self.fam.curve(float(rho[k])))
        return None

    def _on_smallest(self):
        """The smallest curve: solve the gap length for the lap.  Returns the
        placement or None, the gap lengths to grow from, and whether ``n``
        gaps as long as ``Dp`` cover the lap (else ``n`` is too few)."""
        fam, n, Dp = self.fam, self.n, self.S.Dp
        smallest = np.full(_PHASES, fam.rho_min)
        if n * self.t_lo < self.lap0:  # n gaps of t_lo cover an arc of at least n t_lo
            ends = self.residual(np.full((_PHASES, 2), fam.rho_min),
                                 np.broadcast_to(np.array([self.t_lo, Dp]), (_PHASES, 2)))
        else:
            ends = np.broadcast_to(np.array([1.0, 1.0]), (_PHASES, 2))
        fit = (ends[:, 0] < 0) & (ends[:, 1] >= 0)
        lo = np.full(_PHASES, self.t_lo)
        if fit.any():
            lo, _ = _bracket(lambda x: self.residual(np.full_like(x, fam.rho_min), x),
                             np.full(_PHASES, self.t_lo), np.full(_PHASES, Dp),
                             np.full(_PHASES, _BRACKET_PRECISION * self.win / n))
            got = self.finish(smallest, np.where(fit, lo, self.t_lo))
            if got is not None:
                return got, None, True
        return None, np.where(fit, lo, self.t_lo), bool((ends[:, 1] >= 0).any())

    def _on_grown(self, base: np.ndarray) -> _Placement | None:
        """Grown curves, the gap fixed above ``base``: the smallest growth
        first, then more (a sharp bend wants a larger curve)."""
        for q in _GROWN_AIMS:
            t = _aim(base, self.S.Dp, q)
            hi = self._grown_bracket(t)
            lo = np.full(_PHASES, self._rho_long(t))
            lo, hi = _bracket(lambda x: -self.residual(x, np.broadcast_to(t[:, None], x.shape)),
                              lo, hi,
                              np.full(_PHASES, _BRACKET_PRECISION * self.win / (2 * np.pi)))
            got = self.finish(hi, t)
            if got is not None:
                return got
        return None

    def _rho_long(self, t: np.ndarray) -> float:
        """The lap must be longer than n t: rho beyond this."""
        return self.fam.rho_min + max(0.0, self.n * float(t.min()) - self.lap0) / self.per_rho

    def _grown_bracket(self, t: np.ndarray) -> np.ndarray:
        """Curves (per phase) on which n chords ``t`` fall short of the lap."""
        grow = np.full(_PHASES, max(self.S.Dp, self.n * float(t.max()) / (2 * np.pi)))
        hi = np.full(_PHASES, self._rho_long(t)) + grow
        for _ in range(_MAX_DOUBLINGS):
            short = self.residual(hi[:, None], t[:, None])[:, 0] < 0
            if short.all():
                break
            hi = np.where(short, hi, hi + grow)
            grow *= 2
        return hi


# ----------------------------------------------------------------------------- placers


def _circle_n(R: float, D: float) -> int:
    """Smallest n >= 3 with 2 R sin(pi / n) < D (equal spacing on radius R)."""
    if D >= 2 * R:
        return 3
    n = max(3, int(math.floor(math.pi / math.asin(D / (2 * R)))) + 1)
    while 2 * R * math.sin(math.pi / n) >= D:
        n += 1
    while n > 3 and 2 * R * math.sin(math.pi / (n - 1)) < D:
        n -= 1
    return n


def _circle_radius(R0: float, n: int, Dp: float, sep: float) -> float | None:
    """The radius ``R >= R0`` for ``n`` equally spaced robots, gaps in ``[sep, Dp)``.

    ``R0`` itself when its gaps are long enough; otherwise the circle grows
    until the gaps are just above ``sep`` (see :func:`_aim`: the smallest
    circle with gaps ``>= sep``, with room for rounding).  None when ``n``
    is too few.
    """
    s = math.sin(math.pi / n)
    if not 2 * R0 * s < Dp:
        return None
    if 2 * R0 * s >= sep:
        return R0
    R = float(_aim(sep, Dp, _TIGHT_AIM)) / (2 * s)
    return R if sep <= 2 * R * s < Dp else None


class _Circles:
    """Equally spaced robots on circles about ``center`` of radius ``>= R0``."""

    def __init__(self, S: _Scene, center: np.ndarray, R0: float):
        self.S, self.center, self.R0 = S, center, R0

    def fewest(self) -> int:
        return _circle_n(self.R0, self.S.Dp)

    def place(self, n: int) -> _Placement | None:
        R = _circle_radius(self.R0, n, self.S.Dp, self.S.sep)
        if R is None:
            return None
        a = 2 * math.pi * np.arange(n) / n
        return _Placement(self.center + R * np.c_[np.cos(a), np.sin(a)],
                          _circle_curve(self.center, R, self.S.h))


class _Samples:
    """Robots on the samples of one curve: ``count`` at fewest, more spread
    so that the largest gap requirement is small."""

    def __init__(self, S: _Scene, count: int, cv: _Curve):
        self.S, self.count, self.cv = S, count, cv

    def place(self, n: int) -> _Placement | None:
        idx = _spread(self.cv, n, self.S.Dp) if n >= self.count else None
        return None if idx is None else _Placement(self.cv.X[np.sort(idx)], self.cv.X)


class _Rings:
    """Equal-gap rings on the offsets of ``B`` (``"hull"``) or of the hull
    of ``A`` (``"ahull"``) far enough out that every robot clears ``A``;
    placements are kept per ``n``."""

    def __init__(self, S: _Scene, kind: str):
        self.S, self.kind = S, kind
        self._placed: dict[int, _Placement | None] = {}

    @cached_property
    def family(self) -> _Family:
        S = self.S
        if self.kind == "hull":
            return _offset_family(S.B, S.base + _far(S))
        return _offset_family(S.hull, S.base)

    def place(self, n: int) -> _Placement | None:
        if n not in self._placed:
            self._placed[n] = _RingSearch(self.family, n, self.S).place()
        return self._placed[n]

    def fewest(self) -> int | None:
        """The fewest robots placed, None if none within ``_EXTRA_ROBOTS`` of
        the family's fewest equal-gap ring on its smallest curve."""
        n0 = _ring_count(self.family, self.S.Dp)
        return next((n for n in range(n0, n0 + _EXTRA_ROBOTS + 1) if self.place(n) is not None),
                    None)


def _family_placer(S: _Scene, kind: str) -> _Circles | _Rings:
    """The continuous family of a strategy: circles for ``"subset-circle"``
    (about the circle of ``B``, large enough to clear all of ``A``), rings on
    offsets otherwise."""
    if kind != "subset-circle":
        return _Rings(S, kind)
    center, RB = min_enclosing_circle(S.B)
    R0 = RB + S.base
    if not S.A.is_convex:  # a circle that clears all of A
        R0 = max(R0, float(np.hypot(*(S.A.exterior - center).T).max()) + S.base)
    return _Circles(S, center, R0)


# ----------------------------------------------------------------------------- strategies


def _far(S: _Scene) -> float:
    """The largest distance of a point of ``A`` from ``B`` (0 for convex ``A``)."""
    if S.A.is_convex:
        return 0.0
    import shapely

    if S.A.n_vertices > TREE_EDGES:
        # the distance to convex B is convex: its largest value on A is at a
        # vertex of A's hull
        H = convex_hull(S.A.exterior)
        return float(shapely.distance(shapely.Polygon(S.B), shapely.points(H)).max()) * _FAR_GROWTH
    return float(shapely.hausdorff_distance(shapely.Polygon(S.B), S.A.geometry)) * _FAR_GROWTH


def _spacing() -> np.ndarray:
    """Fractions of the way from the tightest curve to the farthest, ``[0, 1]``."""
    return np.linspace(0, 1, _FAMILY_CURVES) ** 2


def _curve_family(S: _Scene, kind: str, fallback: bool = False):
    """Sampled curves of one strategy, smallest first (generator).

    The primary curves come first; the fallback curves (further offsets, for
    objects with tips too sharp for the tightest curve: two robots ``2r``
    apart cannot straddle an arc of radius ``r``) are tried only when no
    primary curve holds a placement.
    """
    h, base, ext = S.h, S.base, S.A.exterior
    if kind == "subset-circle":
        if fallback:
            return
        center, RB = min_enclosing_circle(S.B)
        far = float(np.hypot(*(ext - center).T).max()) + base
        radii = [RB + base] if S.A.is_convex else list(RB + base + (far - RB - base) * _spacing())
        for R in radii:
            yield _circle_curve(center, R, h)
        return
    poly = S.B if kind == "hull" else S.hull
    far = _far(S) if kind == "hull" else 0.0
    if fallback:
        for f in _FALLBACK_OFFSETS:
            yield _offset_curve(poly, base + far + f * S.D, h)
    elif far == 0.0:
        yield _offset_curve(poly, base, h)
    else:
        for t in _spacing():
            yield _offset_curve(poly, base + t * far, h)


def _on_curves(S: _Scene, kind: str, first_only: bool = True) -> _Samples | None:
    """Robots on the best sampled curve of a strategy family, or None.

    The primary curves first, the fallback ones only when none holds a
    placement; ``first_only``: the first curve that holds one (else the one
    with the fewest robots among the primary curves).
    """
    best = None
    for fallback in (False, True):
        for X in _curve_family(S, kind, fallback):
            cv = _make_curve(S, X)
            lap = _greedy(cv, S.Dp)
            if lap is None:
                continue
            count = max(lap.count, 3)
            if best is None or count < best.count:
                best = _Samples(S, count, cv)
            if first_only or fallback:
                break
        if best is not None:
            break
    return best


@dataclass(frozen=True)
class _Option:
    """One way of a strategy to place robots.

    ``count`` is the fewest robots it found; ``placer.place(n)`` returns a
    :class:`_Placement` for ``n >= count`` robots, or None.  When
    ``growable``, ``n`` robots that do not fit where ``placer`` puts them
    may go on the strategy's continuous family (:meth:`grow`; slower,
    tried last).
    """

    kind: str
    count: int
    placer: _Circles | _Samples | _Rings
    growable: bool = False

    def grow(self, S: _Scene, n: int) -> _Placement | None:
        return _family_placer(S, self.kind).place(n)


def _option(S: _Scene, kind: str, first_only: bool) -> _Option | None:
    """How curve family ``kind`` places robots: on its sampled curves (robots
    that avoid the parts of ``A`` outside ``B``), else on its continuous
    family (gaps solved exactly: windows ``[2r, W + 2r)`` too narrow for
    samples).  None when neither finds a placement."""
    if kind == "enclosing-circle":
        center, RA = min_enclosing_circle(np.concatenate([S.A.exterior, S.B]))
        circles = _Circles(S, center, RA + S.base)
        return _Option(kind, circles.fewest(), circles)
    samples = _on_curves(S, kind, first_only)
    if samples is not None:
        return _Option(kind, samples.count, samples, growable=True)
    family = _family_placer(S, kind)
    count = family.fewest()
    return None if count is None else _Option(kind, count, family)


#: The curve families each strategy tries ("ahull": offsets of the hull of A).
_KINDS = {"enclosing-circle": ("enclosing-circle",), "subset-circle": ("subset-circle",),
          "hull": ("hull",), "fewest": ("hull", "ahull", "subset-circle", "enclosing-circle")}


def _options(S: _Scene, strategy: str, what: str) -> list[_Option]:
    """The options of every curve family of ``strategy`` (at least one)."""
    options, failed = [], []
    for kind in _KINDS[strategy]:
        if kind == "ahull" and S.A.is_convex:
            continue  # the hull of A is B: the same curves as "hull"
        opt = _option(S, kind, first_only=(strategy != "fewest"))
        if opt is None:
            failed.append(kind)
        else:
            options.append(opt)
    if not options:
        raise InfeasibleError(
            f"strategy {strategy!r} found no placement of {what} robots of radius {S.r:g}: on "
            f"none of its curves ({', '.join(failed)}) do robots at least 2r apart, with "
            f"every gap < W + 2r = {S.D:.6g} and admissible, clear the object"
        )
    return options


def _check_window(S: _Scene, strategy: str, what: str) -> None:
    """Raise when no gap can be both ``>= 2r`` and ``< W + 2r`` (with the slack
    and the capture check's margin)."""
    if not S.sep < S.Dp:
        raise InfeasibleError(
            f"strategy {strategy!r} cannot place {what} robots of radius {S.r:g}: neighbouring "
            f"robots must be at least 2r = {2 * S.r:.6g} apart (they are discs) and less than "
            f"W + 2r = {S.D:.6g} apart (the gap rule), and the width W = {S.W:.3g} leaves no "
            f"room between them with the safety slack kept on both sides (relative "
            f"tolerance.formation_slack = {S.tol.formation_slack:g}; the capture check's margin "
            f"{S.tol.margin(S.D):.3g} twice below W + 2r)"
        )


def _overlapping_pair(P: np.ndarray, S: _Scene):
    """A pair (i, j) of robot centers closer than 2r (beyond tolerance), or None."""
    if S.r <= 0:
        return None
    i, j, _ = close_pairs(P, 2 * S.r - S.tol.margin(S.D))
    return None if len(i) == 0 else (int(i[0]), int(j[0]))


def _finish(S: _Scene, robots: np.ndarray, strategy: str, bound: int,
            curve: np.ndarray) -> Formation:
    """The formation of these robots, checked: outside the object, ``2r``
    apart, captured (else InfeasibleError)."""
    import shapely

    if shapely.contains_xy(S.A.geometry, robots[:, 0], robots[:, 1]).any():
        raise InfeasibleError(f"strategy {strategy!r} put a robot inside the object")
    pair = _overlapping_pair(robots, S)
    if pair is not None:
        i, j = pair
        raise InfeasibleError(
            f"strategy {strategy!r} built a formation whose robots {i} and {j} overlap "
            f"(centers {np.hypot(*(robots[i] - robots[j])):.6g} apart, below 2r = {2 * S.r:.6g})"
        )
    # every robot is outside the exterior ring: judged with the holes filled
    res = check_capture(S.shape, robots, S.r, subset=S.B, tolerance=S.tol, order="given")
    if not res:
        raise InfeasibleError(
            f"strategy {strategy!r} built a formation that fails the capture "
            f"check ({res.reason}: {res.detail}); try another strategy or n"
        )
    return Formation(
        robots=robots, radius=S.r, subset=S.B, strategy=strategy, capture=res,
        n_min_bound=int(bound), width=S.W, clearance=S.c, curve=curve,
    )


def _place(S: _Scene, options: list[_Option], strategy: str, n: int | None,
           bound: int) -> Formation:
    """The first option (fewest robots first, grown curves last) whose
    placement of the target count passes :func:`_finish`."""
    n_best = min(o.count for o in options)
    if n is not None and n < n_best:
        raise InfeasibleError(
            f"n={n} robots are too few for strategy {strategy!r}: "
            f"the smallest feasible n is {n_best}"
        )
    target = n_best if n is None else n
    tries = [(o.kind, o.placer.place) for o in sorted(options, key=lambda o: o.count)
             if o.count <= target]
    tries += [(o.kind + " grown", partial(o.grow, S)) for o in options if o.growable]
    errors = []
    for kind, place in tries:
        got = place(target)
        if got is None:
            errors.append(f"{kind}: {target} robots do not fit")
            continue
        try:
            return _finish(S, np.asarray(got.robots, dtype=np.float64), strategy, bound,
                           got.curve)
        except InfeasibleError as e:
            errors.append(f"{kind}: {e}")
    raise InfeasibleError(
        f"strategy {strategy!r} found no placement of n={target} robots of radius {S.r:g} "
        f"that capture the object with every two robots at least 2r apart"
        + (f" ({'; '.join(errors)})" if errors else "")
        + ("; try fewer robots" if n is not None and n > n_best else "")
    )


def formation(shape, radius, *, strategy: str = "fewest", n: int | None = None,
              clearance: float = 0.0, subset=None, tolerance=None, obstacles=None,
              pose=None) -> Formation:
    """Place robots that capture an object.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.  Robots are placed outside its exterior ring, never
        in a hole: the formation is built for ``A`` with its holes filled
        (:attr:`~corral.shapes.Shape.filled`), which robots outside cannot
        tell from ``A``.
    radius : float
        Robot radius ``r >= 0``.
    strategy : {"fewest", "enclosing-circle", "subset-circle", "hull", "verified"}
        The placement (see the module docstring).  Each strategy has a family
        of curves (its circle or offset grown further when the gaps need it:
        consecutive robots must be ``>= 2r`` and ``< W + 2r`` apart, a narrow
        window when ``W`` is small against ``r``).  ``"verified"`` starts
        from ``"fewest"`` and removes robots while :func:`corral.verify`
        proves the cage (:func:`corral.verified.verified_formation`; its
        ``proof`` field says which proof the result rests on; no ``n``).
    n : int, optional
        Number of robots.  Default: the fewest the strategy finds.  With more
        than needed, the robots are spread so that the largest gap (more
        precisely, the largest gap requirement) is as small as the strategy
        can make it, i.e. the smallest margin ``W + 2r - gap`` is large; when
        they do not fit on the strategy's curve, on a larger curve of its
        family.
    clearance : float
        Extra distance between every robot disc and ``A``.
    obstacles : sequence of (m, 2) array_like, optional
        Static obstacles (world coordinates) that close the cage together
        with the robots (walls, corners; :func:`corral.barriers.formation_against`):
        the fewest robots for the object at ``pose``, in world coordinates
        (with ``strategy="verified"``: fewer robots proven among the obstacles
        by :func:`corral.barriers.verify`).
    pose : (3,) array_like, optional
        With ``obstacles``: the object's pose among them (default the
        identity).
    subset : (k, 2) array_like, optional
        Convex subset ``B`` of ``A`` with its holes filled.  Default: ``A``
        when convex, else :func:`corral.subsets.default_subset` of the
        filled ``A`` (the one :func:`~corral.capture.check_capture` uses).
    tolerance : Tolerance or float, optional
        The margins of the construction (``formation_slack``,
        ``formation_offset``, ``formation_turn``; the module docstring) and
        of the final :func:`~corral.capture.check_capture`.

    Returns
    -------
    Formation
        Robots in CCW order that pass :func:`~corral.capture.check_capture`
        (also with its default arguments), every two centers at least ``2r``
        apart (the discs may touch).

    Raises
    ------
    InfeasibleError
        No placement: the message names the strategy, ``n`` and why (``n``
        smaller than the smallest ``n`` the strategy realizes; ``W`` too
        small for robots ``2r`` apart with gaps ``< W + 2r``; no placement on
        the strategy's curves).
    InvalidParameterError
        Bad radius, strategy, n, clearance or subset.

    Examples
    --------
    >>> f = formation([[0, 0], [1, 0], [1, 1], [0, 1]], 0.1,
    ...               strategy="enclosing-circle")
    >>> f.n, bool(f)
    (4, True)
    >>> formation([[0, 0], [1, 0], [1, 1], [0, 1]], 0.1, n=3,
    ...           strategy="enclosing-circle")
    Traceback (most recent call last):
    ...
    corral.errors.InfeasibleError: n=3 robots are too few for strategy 'enclosing-circle': the smallest feasible n is 4

    A bar 1000 times longer than wide: the robots almost touch (gaps between
    ``2r = 0.2`` and ``W + 2r = 0.201``) on a curve grown to fit them.

    >>> bar = formation([[0, 0], [1, 0], [1, 0.001], [0, 0.001]], 0.1)
    >>> bar.n, bool(check_capture([[0, 0], [1, 0], [1, 0.001], [0, 0.001]], bar.robots, 0.1))
    (14, True)
    """
    if obstacles is not None and len(obstacles):
        if strategy not in ("fewest", VERIFIED) or n is not None:
            raise InvalidParameterError("with obstacles, formation places the fewest robots "
                                        "(strategy 'fewest' or 'verified', no n)")
        if strategy == VERIFIED:
            from .verified import verified_formation

            return verified_formation(shape, radius, clearance=clearance, subset=subset,
                                      tolerance=tolerance, obstacles=obstacles, pose=pose)
        from .barriers import formation_against

        return formation_against(shape, radius, obstacles=obstacles,
                                 pose=(0.0, 0.0, 0.0) if pose is None else pose,
                                 clearance=clearance, subset=subset, tolerance=tolerance)
    if pose is not None:
        raise InvalidParameterError("pose applies only with obstacles (the object's pose "
                                    "among them)")
    A0 = as_shape(shape)
    r = as_radius(radius)
    c = as_radius(clearance, name="clearance")
    tol: Tolerance = as_tolerance(tolerance)
    strategy = as_choice(strategy, "strategy", (*STRATEGIES, VERIFIED))
    if strategy == VERIFIED:
        if n is not None:
            raise InvalidParameterError("n does not apply to strategy 'verified' (it looks "
                                        "for the fewest robots the verifier proves)")
        from .verified import verified_formation

        return verified_formation(A0, r, clearance=c, subset=subset, tolerance=tol)
    if n is not None:
        n = as_int(n, "n", low=3, high=MAX_ROBOTS)
    S = _scene(A0, r, c, subset, tol)
    what = "any number of" if n is None else f"n={n}"
    _check_window(S, strategy, what)
    options = _options(S, strategy, what)
    bound = _family_bound(S.B, r, S.D)
    if strategy == "enclosing-circle":
        bound = max(bound, options[0].count)
    return _place(S, options, strategy, n, bound)
