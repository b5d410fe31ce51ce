"""Independent Capturing Discs: how far each robot may wander.

Sudsang [1]_ (Section 4.1) gives every robot of a capturing formation a disc
``Omega_i`` such that *any* choice of robot centers, one in each disc, still
captures the object: the robots then move independently.  corral computes
the paper's uniform discs and, beyond the paper, maximal discs of unequal
radii with moved centers.

The guarantee
-------------
Let ``c_i`` and ``rho_i`` be the disc centers and radii (counter-clockwise),
``D = W + 2r`` and ``K = B_r = B + D(r)``.  A choice ``x_i`` in every disc
passes every rule of :func:`corral.capture.check_capture` when:

* b: **No overlap**: ``distance(c_i, A) >= rho_i + r``.
* o: **Robots apart** (rule ``"robots-overlap"``):
  ``|c_i - c_j| >= rho_i + rho_j + 2r`` for every pair
  ``i != j`` (touching allowed): robots anywhere in their discs never
  overlap each other.  Only pairs that the bounds of rules b, c, d leave
  room to bind get a row (see *Solving*).
* c: **Gaps**: ``|c_i - c_{i+1}| + rho_i + rho_{i+1} < D``.
* a, d: **Convex cycle**.  The *line bound*: if a line meets the discs of
  radii ``rho_a, rho_b`` around ``c_a, c_b`` (``g = |c_b - c_a|``), a point
  ``y`` at distance ``h >= 0`` to one side of the line ``c_a c_b``, whose
  foot is at ``c_a + t (c_b - c_a)``, stays strictly on that side when
  ``h (1 - (rho_a + rho_b) / g) > |1 - t| rho_a + |t| rho_b``: the line
  passes within ``|1 - t| rho_a + |t| rho_b`` of the foot and is tilted by
  ``tau`` with ``sin tau <= (rho_a + rho_b) / g``, so the distance is at
  least ``h cos tau - ...`` and ``cos tau >= 1 - sin tau``.  Applied to
  disc ``i`` and the line through discs ``i - 1, i + 1`` (``y`` any point of
  disc ``i``, so ``h`` is reduced by ``rho_i``), every robot is a strictly
  convex vertex for every choice; the total turning is then continuous in
  the choice, a multiple of ``2 pi`` and ``2 pi`` at the centers, so every
  choice is a simple convex cycle.
* e: **Surrounding**, gap ``i`` (discs ``i, i + 1``), by either of:

  I. *Enclosed*: the line bound keeps every point of ``K`` strictly inside
     (applied to the vertices of ``B`` with ``h`` reduced by ``r``).  Then
     ``K`` never meets the gap line.
  II. *Straddling*: with unit normals ``nu_i`` and support values
      ``beta_i = h_B(nu_i) + r`` (so ``K`` lies in ``H_i = {nu_i . x <=
      beta_i}``): disc ``i`` lies strictly outside ``H_i`` and disc ``i + 1``
      inside it, and vice versa; the apex ``o`` of the wedge
      ``H_i ∩ H_{i+1}`` lies strictly outside every gap line (line bound);
      the innermost point of ``K`` lies strictly inside every gap line (line
      bound); and ``|c_i - o| + rho_i < D``, ``|c_{i+1} - o| + rho_{i+1} <
      D``.  Then for robots ``a, b``: the rays of the line beyond ``a`` and
      beyond ``b`` leave ``H_i``, resp. ``H_{i+1}``, so ``K`` meets the line
      only between the robots; ``K`` has a point inside, so the wedge crosses
      the line and the part of ``K`` beyond it lies in the triangle
      ``(o, a*, b*)`` inside ``conv(o, a, b)``, of diameter ``< D``.  Had the
      normals of that part turned by ``pi`` or more it would contain two
      support points of ``K`` at distance ``>= D``, the width of ``K``
      (Lemma 1).

Solving
-------
For fixed centers every rule above is a set of rows ``sum_k a_k rho_k <= b``
in at most three radii with every ``a_k >= 0`` (rule d keeps a bound below
0 where a robot is not right of its neighbours' line: no radii hold then).

* **Implied rows are dropped.**  Rules b, c and d bound every radius,
  ``rho_i <= U_i``, and every gap, ``rho_i + rho_{i+1} <= D - g_i``; a row
  whose left side cannot reach its bound under these (option I rows of
  vertices of ``B`` far from the gap line, robot pairs far apart, rule b for
  a center far outside ``A``'s bounding circle) changes no verdict and is
  left out (with ``1e-9`` to spare).  A gap whose option I rows are all
  implied needs no option II.  Around a ``B`` of more than 64 vertices the
  rows read only a window of vertices around each gap line's nearest one:
  ``B`` is convex, so the distance of its vertices to a line is unimodal
  along its boundary, and the window grows until both its ends are farther
  than any row needs; support values there come from the edge normals'
  angles and are grown by ``1e-13`` of ``B``'s perimeter against rounding.
  Option II tries the normals toward the nearest point of ``B`` and the
  bisectors at both discs and keeps the pair that allows the larger radius.
* **Largest smallest radius.**  With coefficients ``>= 0`` equal radii do
  best, so for fixed centers it is the smallest ratio ``b / sum a_k``
  (per gap the better option): no linear program is needed.
* **Uniform discs**: the largest ``rho`` that the centers ``P + rho u``
  (``u`` the outer bisectors) allow, a root of ``t(rho) - rho`` bracketed by
  regula falsi (Illinois).
* **Maximal discs**, from the uniform discs: (1) the centers ``P + s u``
  for ``s`` on a grid up to where a gap reaches ``D``, refined by golden
  sections (and, when that leaves no room, the robots' directions put on a
  circle about ``B``'s centroid); (2) sequential linear programming on all
  centers: the allowances (the largest common radius of each rule at each
  robot or gap) are linearized by finite differences, robots four apart
  along the cycle moved together (each allowance depends on at most one of
  them), then by Broyden's updates; a linear program (HiGHS) maximizes their
  smallest value in a trust region, and a step is kept when the true
  smallest value rises; (3) for the final centers one linear program for the
  largest sum with the smallest radius kept, pulled back toward the equal
  radii until every row holds.  The search is deterministic.  The center
  sets of a grid or of one round of finite differences are judged in one
  pass over the rules, their cycles stacked (``_looks``): the same
  allowances as one set at a time, for a fraction of the calls.

Every disc set returned is checked by :func:`is_capturing`'s own test
(shrunk by rounding hairs if needed).

How large the discs get (Fig. 10c)
----------------------------------
More robots shorten the gaps, so rule c leaves more room, and the smallest
maximal disc grows, up to a point: around the disc ``regular_polygon(64)``
(``r = 0.1``, ``D = 2.198``), robots evenly on the enclosing circle get
smallest maximal discs 0.079, 0.188, 0.215, 0.243, 0.285 for ``n = 3 ... 7``,
then 0.265, 0.247 for 8, 9 (uniform discs of the same formations: 0.077,
0.187, 0.214, 0.145, 0.105, 0.081, 0.063); around the L bracket
(``D = 1.614``) 0.072, 0.125, 0.157, 0.179 for ``n = 6 ... 9``, then 0.170,
0.159, 0.150.  What stops the growth is rule d for every choice: each robot
must stay strictly outside the line through its neighbours wherever the
three are in their discs, so its height over that chord must exceed about
twice the smallest radius, while the exterior angles of the cycle sum to
``2 pi``.  Some robot turns by at most ``2 pi / n``, its height is at most
``(D - 2 rho) s`` with ``s = sin(min(2 pi / n, pi / 2))``, hence
``rho <= D s / (2 (1 + s))``; for ``n`` robots on a ring of radius ``R``
the height is ``R (1 - cos(2 pi / n))`` and the gap ``2 R sin(pi / n) < D``, so
``rho < ~ pi D / (2 n)``: discs shrink like ``1 / n`` once the ring is as
large as the gaps allow (1000 robots: 0.0028 around the 64-gon, 0.28
around a 1024-gon of radius 100, against ``pi D / (2 n)`` = 0.0031 and
0.31; the radial scan finds that large ring).  What would lift the limit is capture
rule d's other half: a cycle that is not convex still captures when the
robots on its convex hull do, the others being extra obstacles.  A
guarantee that, for every choice, a fixed sub-cycle captures would leave
the other robots' discs bound only by rules b and o; corral does not claim
that (:func:`is_capturing` keeps rule d at every robot).

best_cage
---------
:func:`best_cage` builds the plain formation, the candidate strategies
(for maximal discs the circles without extra clearance: the radial scan
searches that offset itself), and extra robots where they go on an even
ring (the enclosing circle; the subset circle around a convex object);
it screens them by a coarse radial scan (maximal) or a coarse uniform
radius (uniform), and gives the best three (the screen misses what the
center search adds) and the plain formation their discs; the result
names the strategy and clearance it came from.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from ._checks import as_bool, as_int, as_radius, as_rng, as_robots, freeze
from ._geometry import close_pairs, signed_area
from .capture import check_capture
from .errors import InfeasibleError, InvalidParameterError
from .formation import STRATEGIES, Formation, formation
from .shapes import Shape, as_shape
from .tolerance import Tolerance, as_tolerance

__all__ = ["CapturingDiscs", "best_cage", "capturing_discs", "is_capturing"]

# Numeric constants: floating-point guards and search sizes.  The margins of
# the guarantee are Tolerance fields (disc_slack, disc_contact, collinear).
_TINY = 1e-300  # guards divisions by lengths that underflow
_NOT_CONVEX = 1e-12  # a robot not right of its neighbours' line: its row's bound is below 0
_IMPLIED = 1e-9  # a row is dropped as implied by the radius bounds only with this to spare
_REACH_GROWTH = 1e-9  # relative growth of the robots-apart search reach (rounding) ...
_REACH_ROUNDING = 1e-12  # ... and this fraction of W + 2r on top
_OPTION_TWO_BLOCKS = 8  # rows of option II per gap ...
_PAIRS = 4  # ... for the best of this many pairs of candidate normals
_SIMPLEX_ROBOTS = 64  # the center search's programs: simplex up to this many robots, else IPM
_GRID_VERTICES = 64  # up to this many vertices of B, every row reads all of them ...
_FIRST_WINDOW = 4  # ... beyond, a window of 2 * 4 + 1 vertices around each gap line's nearest
_WINDOW_REACH = 0.5  # the windows reach this many W + 2r beyond the rows' needs (for normals)
_SUPPORT_ROUNDING = 1e-13  # support values found by angle grow by this many B's perimeter
_TREE_EDGES = 64  # beyond this many edges of A, distances to A through an STRtree
_UNIFORM_PRECISION = 1e-6  # relative precision of the uniform radius ...
_UNIFORM_FLOOR = 1e-6  # ... at least this fraction of W + 2r
_UNIFORM_ROUNDS = 60  # regula falsi rounds of the uniform radius
_UNIFORM_CAP = 1e6  # the uniform radius is sought below this many W + 2r
_LP_SHRINK = 1e-9  # relative shrink of the max-min radius before the max-sum program
_ROUNDING_TRIES = 8  # shrinks of solver radii until every row holds ...
_ROUNDING_SHRINK = 1e-6  # ... each by this fraction ...
_ROUNDING_STEP = 1e-12  # ... and this fraction of W + 2r
_SCAN_POINTS = 8  # offsets along the bisectors tried by the radial scan ...
_SCAN_REFINE = 6  # ... and golden-section steps around the best of them
_FIRST_STEP = 0.25  # first trust region of the center search, per smallest radius ...
_SMALLEST_FIRST_STEP = 1e-3  # ... at least this fraction of W + 2r
_STEP_GROWTH, _STEP_DECAY = 2.0, 0.3  # the trust region after a good step, after a failed one
_GOOD_GAIN = 0.5  # a step is good when it brings this share of the predicted gain
_SMALLEST_STEP = 1e-7  # the center search stops below this trust region, per W + 2r ...
_CONVERGED = 1e-9  # ... or when the predicted relative gain is below this
_BETTER = 1e-9  # relative gain a step must bring to be kept
_REFRESH = 6  # the center search measures its slopes again after this many updates
_PATIENCE, _SLOW = 4, 1e-3  # the search stops when 4 steps gained less than 0.1 %
_FD_STEP = 1e-7  # finite-difference step of the center search, per W + 2r
_COARSE_PRECISION = 1e-2  # relative precision of best_cage's screening of uniform radii
_SCREEN_POINTS = 5  # offsets of best_cage's screening scan for maximal discs
_SCREENED = 3  # formations best_cage re-solves exactly after screening uniform discs ...
_REFINED = 3  # ... and gives maximal discs after screening for them (and the plain one)


@dataclass(frozen=True, eq=False)
class CapturingDiscs:
    """Independent capturing discs returned by :func:`capturing_discs`.

    ``bool(discs)`` is always true: robots that do not capture raise
    :class:`~corral.errors.InfeasibleError` instead.  Arrays are read-only.

    Attributes
    ----------
    centers : (n, 2) float array
        Disc centers, in the order of the given robots.
    radii : (n,) float array
        Disc radii (``>= 0``); a robot center may be anywhere in its disc.
    robots : (n, 2) float array
        The formation the discs were built from.
    radius : float
        The robot radius ``r``.
    subset : (k, 2) float array
        The convex subset ``B`` of the capture condition.
    width : float
        ``W``, the width of ``B``.
    maximal : bool
        True for maximal discs, False for the paper's uniform discs.
    strategy : str or None
        The :func:`~corral.formation.formation` strategy the robots came
        from (the winner, for :func:`best_cage`); None for robots given as
        an array.
    clearance : float or None
        The clearance of that formation (extra distance between every robot
        disc and the object); None for robots given as an array.
    """

    centers: np.ndarray
    radii: np.ndarray
    robots: np.ndarray
    radius: float
    subset: np.ndarray = field(repr=False)
    width: float = 0.0
    maximal: bool = False
    strategy: str | None = None
    clearance: float | None = None

    def __post_init__(self) -> None:
        freeze(self)

    def __bool__(self) -> bool:
        return True

    @property
    def min_radius(self) -> float:
        """The smallest disc radius (0 without discs)."""
        return float(self.radii.min()) if len(self.radii) else 0.0

    def contains(self, positions):
        """Whether robot centers lie in their discs.

        Parameters
        ----------
        positions : (n, 2) or (k, n, 2) array_like

        Returns
        -------
        bool or (k,) bool array
        """
        P = np.asarray(positions, dtype=np.float64)
        if P.shape[-2:] != self.centers.shape or P.ndim not in (2, 3):
            raise InvalidParameterError(
                f"positions must have shape ({len(self.centers)}, 2) or "
                f"(k, {len(self.centers)}, 2), got {P.shape}"
            )
        d = np.hypot(*(P - self.centers).transpose(-1, *range(P.ndim - 1)))
        inside = (d <= self.radii).all(-1)
        return bool(inside) if P.ndim == 2 else inside

    def sample(self, k: int, rng=0) -> np.ndarray:
        """``k`` random robot choices, uniform in the discs: (k, n, 2).

        ``rng`` (a Generator, a seed, or None for fresh entropy) defaults to
        0: the same choices every call.
        """
        k = as_int(k, "k", low=0)
        g = as_rng(rng)
        n = len(self.centers)
        rad = self.radii * np.sqrt(g.random((k, n)))
        ang = 2 * np.pi * g.random((k, n))
        return self.centers + rad[..., None] * np.stack([np.cos(ang), np.sin(ang)], -1)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "maximal": bool(self.maximal),
            "strategy": self.strategy,
            "clearance": None if self.clearance is None else float(self.clearance),
            "radius": float(self.radius),
            "width": float(self.width),
            "min_radius": self.min_radius,
            "centers": self.centers.tolist(),
            "radii": self.radii.tolist(),
            "robots": np.asarray(self.robots).tolist(),
            "subset": np.asarray(self.subset).tolist(),
        }


# ----------------------------------------------------------------------------- frame


def _unit(v):
    return v / np.maximum(np.hypot(v[..., 0], v[..., 1]), _TINY)[..., None]


def _right(e):
    """``e`` turned clockwise by a right angle."""
    out = np.empty_like(e)
    out[..., 0] = e[..., 1]
    out[..., 1] = -e[..., 0]
    return out


def _dot(a, b):
    """Dot products of 2-vectors along the last axis (broadcasting)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def _shift(X, k: int):
    """``X[(i + k) % n]`` along the first axis (faster than ``np.roll``)."""
    return np.concatenate([X[k:], X[:k]]) if k > 0 else np.concatenate([X[k:], X[:len(X) + k]])


def _bisectors(C):
    """Outer unit bisectors of the CCW polygon ``C`` at its vertices."""
    e1 = _unit(C - _shift(C, -1))
    e2 = _unit(_shift(C, 1) - C)
    return _unit(_right(e1) + _right(e2))


class _Frame:
    """The scene the rows are built in: ``A``, ``B`` (CCW), ``r``, ``D`` and the
    tolerance, moved so that ``B``'s first vertex is the origin (products of
    coordinates far from the origin lose no precision then)."""

    def __init__(self, A: Shape, B: np.ndarray, r: float, D: float, tol: Tolerance):
        self.origin = B[0].copy()
        self.A = A.moved((-self.origin[0], -self.origin[1], 0.0))
        self.B = B - self.origin
        self.r, self.D, self.tol = r, D, tol
        self.m = tol.disc_slack * D  # the slack of the strict rules
        E = np.roll(self.B, -1, axis=0) - self.B
        self.O = _unit(_right(E))  # outward edge normals
        self.ctr = self.B.mean(0)
        self.rad = float(np.hypot(*(self.B - self.ctr).T).max())
        # the edge normals' angles, increasing over one turn from edge 0's
        th = np.arctan2(self.O[:, 1], self.O[:, 0])
        self.theta = th[0] + np.r_[0.0, np.cumsum(np.diff(th) % (2 * np.pi))]
        # rounding of the support values found through theta (module docstring)
        self.pad = _SUPPORT_ROUNDING * float(np.hypot(E[:, 0], E[:, 1]).sum() + self.rad)
        self.A_center = self.A.exterior.mean(0)
        self.A_radius = float(np.hypot(*(self.A.exterior - self.A_center).T).max())
        self._tree = self.A.n_vertices > _TREE_EDGES  # nearest edges through a tree
        if not self._tree:
            self._boundary = self.A.geometry.boundary

    def signed_distance(self, P: np.ndarray) -> np.ndarray:
        """Distance of points (n, 2) to ``A``'s boundary, negative inside."""
        import shapely

        if self._tree:
            dist = self.A.edge_tree.query_nearest(shapely.points(P), return_distance=True,
                                                  all_matches=False)[1]
        else:
            dist = shapely.distance(self._boundary, shapely.points(P))
        inside = shapely.contains_xy(self.A.geometry, P[:, 0], P[:, 1])
        return np.where(inside, -dist, dist)

    def support_vertex(self, nu: np.ndarray) -> np.ndarray:
        """The vertex of ``B`` farthest in the unit directions nu (..., 2)."""
        phi = np.arctan2(nu[..., 1], nu[..., 0])
        t0 = self.theta[0]
        return np.searchsorted(self.theta, t0 + (phi - t0) % (2 * np.pi)) % len(self.B)

    def support(self, nu: np.ndarray) -> np.ndarray:
        """Support values of ``K = B + D(r)`` in the unit directions nu (..., 2)."""
        k = len(self.B)
        if k <= _GRID_VERTICES:
            return (nu @ self.B.T).max(-1) + self.r
        near = (self.support_vertex(nu)[..., None] + np.arange(-2, 3)) % k
        return _dot(self.B[near], nu[..., None, :]).max(-1) + self.r + self.pad


class _Window(NamedTuple):
    """Vertices of ``B`` near each gap line: every vertex closer than the
    window's threshold is among them (all of ``B`` for small ``B``)."""

    idx: np.ndarray  # (L, w) vertex indices, counter-clockwise
    H: np.ndarray  # (L, w) their distances left of the gap lines
    cyclic: bool  # the window is all of B: its last vertex is joined to its first


def _window(F: _Frame, C, lam, thr) -> _Window:
    """The vertices of ``B`` that lie less than ``thr`` (L,) left of the lines
    through C (L, 2) with inner normals lam, with their neighbours.

    ``B`` is convex, so a vertex's distance to a line is unimodal along its
    boundary: around the nearest vertex (found by its edge normals'
    angles), the window grows until both its ends are at least ``thr``
    away; every vertex outside is then at least as far as an end.
    """
    B = F.B
    k = len(B)
    off = _dot(lam, C)[:, None]
    if k > _GRID_VERTICES:
        s = F.support_vertex(-lam)
        w = _FIRST_WINDOW
        while 2 * w + 1 < k:
            idx = (s[:, None] + np.arange(-w, w + 1)) % k
            H = _dot(B[idx], lam[:, None, :]) - off
            if (np.minimum(H[:, 0], H[:, -1]) >= thr).all():
                return _Window(idx, H, False)
            w *= 2
    idx = np.broadcast_to(np.arange(k), (len(C), k))
    return _Window(idx, lam @ B.T - off, True)


def _line_terms(ca, cb, y, side):
    """h, t, g of points y (n, 2) to the directed lines ca -> cb (n, 2): the
    distance ``h`` to the left (``side=+1``) or right (``-1``), the foot at
    ``ca + t (cb - ca)`` and the length ``g = |cb - ca|``."""
    e = cb - ca
    g = np.hypot(e[:, 0], e[:, 1])
    d = e / g[:, None]
    rel = y - ca
    h = side * (rel[:, 1] * d[:, 0] - rel[:, 0] * d[:, 1])
    return h, _dot(rel, d) / g, g


# ----------------------------------------------------------------------------- rows


@dataclass
class _Rows:
    """Constraint rows ``sum_k a_k rho_{j_k} <= b`` (at most 3 terms, every
    ``a_k >= 0``)."""

    idx: np.ndarray  # (R, 3) int, -1 unused
    coef: np.ndarray  # (R, 3)
    b: np.ndarray  # (R,)

    def value(self, rho):
        v = np.where(self.idx >= 0, self.coef * rho[np.maximum(self.idx, 0)], 0.0)
        return v.sum(1)

    def ok(self, rho):
        return self.value(rho) <= self.b

    def common(self):
        """Largest common radius each row allows (inf when unconstrained)."""
        s = np.where(self.idx >= 0, self.coef, 0.0).sum(1)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(s > 0, self.b / s, np.where(self.b >= 0, np.inf, -np.inf))

    def take(self, keep: np.ndarray) -> _Rows:
        """The rows where ``keep`` (R,) is true."""
        return _Rows(self.idx[keep], self.coef[keep], self.b[keep])

    @staticmethod
    def join(parts) -> _Rows:
        """All rows of ``parts``, in order."""
        return _Rows(*(np.concatenate([getattr(R, f) for R in parts])
                       for f in ("idx", "coef", "b")))


def _rows(idx, coef, b) -> _Rows:
    """Rows from up to three columns of radius indices and of coefficients
    (each (R,) or a scalar) and the bounds (R,)."""
    b = np.asarray(b, dtype=np.float64).ravel()
    I = np.full((len(b), 3), -1, dtype=np.int64)
    A = np.zeros((len(b), 3))
    for k, (ix, cf) in enumerate(zip(idx, coef)):
        I[:, k], A[:, k] = ix, cf
    return _Rows(I, A, b)


class _Constraints(NamedTuple):
    """The rows for fixed centers.  ``common`` must all hold: one row of rule
    b per robot, one of rule c per gap, one of rule d per robot, then the
    robots-apart rows; for every gap ``i`` the rows of option I owned by
    ``i`` or the eight rows of option II owned by ``i`` must.  A gap without
    option I rows needs nothing more (the common rows imply them); a gap
    whose option I cannot hold has one row ``b = -inf``."""

    common: _Rows
    one: _Rows
    one_owner: np.ndarray  # (rows of one,) gap index, sorted
    two: _Rows  # eight consecutive rows per gap of two_gaps
    two_gaps: np.ndarray  # (k,) the gaps with option II rows, sorted


def _common_rows(F: _Frame, C, g, nxt, prv, j, p, block):
    """Rules b, c, d and o (module docstring), and the upper bound ``U`` (n,)
    they put on each radius (for ``rho >= 0``); ``j``, ``p`` index each
    robot's successor and predecessor, ``block`` its cycle (:func:`_cycles`)."""
    n, r, m, D = len(C), F.r, F.m, F.D
    i = np.arange(n)
    gap_b = D - g - m
    # d. C[i] right of prv -> nxt; where it is not, the row cannot hold (b < 0)
    # but its allowance still tells the search how far off it is
    h, t, L = _line_terms(prv, nxt, C, -1)
    conv_b = np.where(h > 0, h - m, h - m - _NOT_CONVEX * D)
    # b. a center outside A's bounding circle is at least this far from A; where
    # that alone implies the row, the exact distance is not needed
    other = np.minimum(np.minimum(gap_b, gap_b[p]), conv_b)
    dA = np.hypot(*(C - F.A_center).T) - F.A_radius
    near = _binds(np.maximum(other, 0.0), dA - r)
    if near.any():
        dA[near] = F.signed_distance(C[near])
    U = np.maximum(np.minimum(dA - r, other), 0.0)
    rows = [_rows([i], [1.0], dA - r),  # b. no overlap
            _rows([i, j], [1.0, 1.0], gap_b),  # c. gaps
            _rows([p, i, j], [np.maximum(h / L + np.abs(1 - t), 0.0), 1.0,
                              np.maximum(h / L + np.abs(t), 0.0)], conv_b)]
    if r > 0:
        apart = _apart_rows(C, U, F, block)
        if apart is not None:
            rows.append(apart)
    return _Rows.join(rows), U


def _apart_rows(C, U, F: _Frame, block=None) -> _Rows | None:
    """Rule o: ``rho_i + rho_j <= |c_i - c_j| - 2r`` (and the contact hair)
    for every pair the bounds ``U`` leave room to bind, or None; only pairs
    of one cycle when ``block`` (n,) says which cycle each robot is in.  (A
    reach from the largest bound of all cycles finds every pair that one
    cycle's bounds let bind, and the bounds drop the others.)"""
    contact = F.tol.disc_contact * F.D
    u = min(float(U.max(initial=0.0)), F.D)
    reach = 2 * F.r + contact + 2 * u * (1 + _REACH_GROWTH) + _REACH_ROUNDING * F.D
    pi_, pj_, dij = close_pairs(C, reach)
    if block is not None:
        same = block[pi_] == block[pj_]
        pi_, pj_, dij = pi_[same], pj_[same], dij[same]
    b = dij - 2 * F.r - contact
    keep = _binds(U[pi_] + U[pj_], b)
    if not keep.any():
        return None
    return _rows([pi_[keep], pj_[keep]], [1.0, 1.0], b[keep])


def _binds(most, b):
    """Whether a row ``... <= b`` can bind when the bounds let its left side
    reach ``most``: rows that cannot are implied by the bounds and dropped."""
    return ~(most * (1 + _IMPLIED) <= b)


def _option_one(F: _Frame, C, d, lam, g, U, S, j):
    """Rule e, option I: every vertex of ``B`` left of every gap line by more
    than ``r``, only the rows the bounds do not imply.  Returns the rows,
    their gaps, the gaps that need option II (option I cannot hold or has
    rows).  ``j`` indexes each robot's successor."""
    B, r, m = F.B, F.r, F.m
    # the largest rho_i, rho_j the bounds allow, and their largest sum
    Ui, Uj = U, U[j]
    x1 = np.minimum(Ui, S)
    y1 = np.minimum(Uj, np.maximum(S - x1, 0.0))
    y2 = np.minimum(Uj, S)
    x2 = np.minimum(Ui, np.maximum(S - y2, 0.0))
    most = np.minimum(Ui + Uj, S)
    # a vertex this far from the line has an implied row: h (1 - most / g) >=
    # r + m + (1/2 + tau) most, with |t - 1/2| <= tau for every vertex
    tau = (np.hypot(*(0.5 * (C + C[j]) - F.ctr).T) + F.rad) / g
    with np.errstate(divide="ignore", invalid="ignore"):
        far = np.where(most < g, (r + m + (0.5 + tau) * most) / (1 - most / g), np.inf)
    far = far * (1 + _IMPLIED)
    win = _window(F, C, lam, far)
    H = win.H
    never = H.min(1) <= r
    gi, q = np.nonzero((H < far[:, None]) & ~never[:, None])
    vi = win.idx[gi, q]
    h = H[gi, q]
    gg = g[gi]
    t = _dot(B[vi] - C[gi], d[gi]) / gg
    ci, cj, b = h / gg + np.abs(1 - t), h / gg + np.abs(t), h - r - m
    keep = _binds(np.maximum(ci * x1[gi] + cj * y1[gi], ci * x2[gi] + cj * y2[gi]), b)
    gi = gi[keep]
    bad = np.flatnonzero(never)
    owner = np.concatenate([gi, bad])
    ones = np.ones(len(bad))
    rows = _rows([owner, j[owner]], [np.concatenate([ci[keep], ones]),
                                     np.concatenate([cj[keep], ones])],
                 np.concatenate([b[keep], np.full(len(bad), -np.inf)]))
    order = np.argsort(owner, kind="stable")
    needs_two = never.copy()
    needs_two[gi] = True
    return rows.take(order), owner[order], needs_two


def _nearest(P, V, cyclic: bool):
    """Nearest points (L, 2) to the points P (L, 2) of the vertex chains
    V (L, w, 2), closed when ``cyclic``."""
    a, b = (V, np.concatenate([V[:, 1:], V[:, :1]], 1)) if cyclic else (V[:, :-1], V[:, 1:])
    e = b - a
    rel = P[:, None] - a
    ee = np.maximum(_dot(e, e), np.finfo(float).tiny)
    q = a + np.clip(_dot(rel, e) / ee, 0.0, 1.0)[..., None] * e
    dq = P[:, None] - q
    k = np.argmin(_dot(dq, dq), 1)
    return q[np.arange(len(P)), k]


def _option_two(F: _Frame, C, nxt, d, lam, g, gaps, bis, j):
    """Rule e, option II for the given gaps, with the pair of candidate
    normals whose rows allow the largest common radius: eight rows per gap
    (gap-major).  The candidates at each disc: toward the nearest point of
    ``B`` and the bisector.  ``j`` indexes each robot's successor."""
    B, r, m, D = F.B, F.r, F.m, F.D
    Cs, Ns, ds, ls, gs = C[gaps], nxt[gaps], d[gaps], lam[gaps], g[gaps]
    k = np.arange(len(gaps))
    # the nearest points lie among the vertices near the line and near both discs
    base = B[F.support_vertex(-ls)]
    reach = np.maximum(np.hypot(*(Cs - base).T), np.hypot(*(Ns - base).T))
    win = _window(F, Cs, ls, np.minimum(reach, _WINDOW_REACH * D))
    V = B[win.idx]
    # a point of K well inside (the innermost, for small B)
    inner = B[F.support_vertex(ls)] if not win.cyclic else V[k, np.argmax(win.H, 1)]
    z_h = _dot(inner - Cs, ls) + r
    z_t = _dot(inner - Cs, ds) / gs
    ends = np.concatenate([Cs, Ns])
    near = _unit(ends - _nearest(ends, np.concatenate([V, V]), win.cyclic))
    nu = np.concatenate([near[None, :len(k)], bis[None, gaps]])  # (2, k, 2) at disc i ...
    nuj = np.concatenate([near[None, len(k):], bis[None, j[gaps]]])  # ... and at disc i + 1
    beta, betaj = F.support(nu), F.support(nuj)  # (2, k)
    # single-radius bounds of one normal: disc i strictly outside H_i and disc
    # i + 1 inside it; disc i + 1 strictly outside H_{i+1} and disc i inside it
    sep_i, w_j = _dot(nu, Cs) - beta - m, beta - _dot(nu, Ns)
    sep_j, w_i = _dot(nuj, Ns) - betaj - m, betaj - _dot(nuj, Cs)
    # the apex o of the wedge, per pair (2, 2, k): a-major
    a, b = nu[:, None], nuj[None]
    det = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    bad = np.where(np.abs(det) > F.tol.collinear, 0.0, -np.inf)  # parallel: no apex
    sdet = np.where(bad == 0, det, 1.0)
    ba, bb_ = beta[:, None], betaj[None]
    ox = (ba * b[..., 1] - bb_ * a[..., 1]) / sdet
    oy = (a[..., 0] * bb_ - b[..., 0] * ba) / sdet
    rx, ry = ox - Cs[:, 0], oy - Cs[:, 1]
    ho = rx * ds[:, 1] - ry * ds[:, 0]  # the apex right of the gap line ...
    to = (rx * ds[:, 0] + ry * ds[:, 1]) / gs  # ... with its foot here
    d_i = D - np.hypot(rx, ry) - m
    d_j = D - np.hypot(ox - Ns[:, 0], oy - Ns[:, 1]) - m
    ho_i, ho_j = ho / gs + np.abs(1 - to), ho / gs + np.abs(to)
    ho_b = np.where(ho > 0, ho - m, -np.inf)
    z_i, z_j = z_h / gs + np.abs(1 - z_t), z_h / gs + np.abs(z_t)
    z_b = np.where(z_h > 0, z_h - m, -np.inf)
    with np.errstate(divide="ignore", invalid="ignore"):
        allow = np.minimum(np.minimum(np.minimum(sep_i, w_j)[:, None],
                                      np.minimum(sep_j, w_i)[None]),
                           np.minimum(np.minimum(d_i, d_j), z_b / (z_i + z_j)))
        allow = np.minimum(allow, np.where(ho_i + ho_j > 0, ho_b / (ho_i + ho_j), ho_b)) + bad
    pick = np.argmax(allow.reshape(_PAIRS, -1), 0)  # the first best pair
    pa, pb = pick // 2, pick % 2

    def at(X):
        return X.reshape(_PAIRS, -1)[pick, k]

    L = len(k)
    ci, cj, bnd = np.zeros((L, 8)), np.zeros((L, 8)), np.empty((L, 8))
    ci[:, [0, 3, 6]] = 1.0
    cj[:, [1, 2, 7]] = 1.0
    ci[:, 4], cj[:, 4], ci[:, 5], cj[:, 5] = at(ho_i), at(ho_j), z_i, z_j
    for col, v in enumerate((sep_i[pa, k], sep_j[pb, k], w_j[pa, k], w_i[pb, k], at(ho_b),
                             z_b, at(d_i), at(d_j))):
        bnd[:, col] = v
    bnd += at(bad)[:, None]
    bnd[:, 5] = z_b  # the innermost point's row does not need the apex
    ii = np.repeat(gaps, _OPTION_TWO_BLOCKS)
    return _rows([ii, j[ii]], [ci.ravel(), cj.ravel()], bnd.ravel())


@functools.lru_cache(maxsize=64)
def _cycles(k: int, n: int):
    """Successor and predecessor indices of ``k`` cycles of ``n`` robots stored
    one after the other, and each robot's cycle: (k n,) each (read-only,
    shared between calls)."""
    i = np.arange(k * n)
    block, at = np.divmod(i, n)
    out = block * n + (at + 1) % n, block * n + (at - 1) % n, block
    for a in out:
        a.flags.writeable = False
    return out


def _constraints(F: _Frame, C: np.ndarray, cycles=None) -> _Constraints:
    """The rows of every rule for centers C (n, 2) CCW, in the frame ``F``;
    with ``cycles`` (:func:`_cycles`), C holds several cycles one after the
    other and the rows of each involve its own robots only."""
    if cycles is None:
        cycles = _cycles(1, len(C))
    j, p, block = cycles
    nxt, prv = C[j], C[p]
    e = nxt - C
    g = np.hypot(e[:, 0], e[:, 1])
    d = e / np.maximum(g, _TINY)[:, None]
    lam = -_right(d)  # toward the inner side
    common, U = _common_rows(F, C, g, nxt, prv, j, p, block if block[-1] > 0 else None)
    one, one_owner, needs_two = _option_one(F, C, d, lam, g, U, np.maximum(F.D - g - F.m, 0.0),
                                            j)
    gaps = np.flatnonzero(needs_two)
    bis = _unit(_right(_unit(C - prv)) + _right(d))  # the outer bisectors (_bisectors)
    two = (_option_two(F, C, nxt, d, lam, g, gaps, bis, j) if len(gaps)
           else _rows([], [], np.zeros(0)))
    return _Constraints(common=common, one=one, one_owner=one_owner, two=two, two_gaps=gaps)


def _options_per_gap(cons: _Constraints, n: int):
    """The largest common radius option I and option II allow per gap (n,)
    each: inf where the common rows imply option I, -inf where an option
    has no rows that can hold."""
    one = np.full(n, np.inf)
    np.minimum.at(one, cons.one_owner, cons.one.common())
    two = np.full(n, -np.inf)
    if len(cons.two_gaps):
        two[cons.two_gaps] = cons.two.common().reshape(-1, _OPTION_TWO_BLOCKS).min(1)
    return one, two


def _allowances(cons: _Constraints, n: int) -> np.ndarray:
    """The largest common radius each part of the rules allows (5, n): per
    robot rule b, per gap rule c, per robot rule d, per robot rule o, per
    gap rule e.  Their minimum is the largest smallest radius for these
    centers (every coefficient is ``>= 0``, so equal radii do best)."""
    a = cons.common.common()
    E = np.full((5, n), np.inf)
    E[0], E[1], E[2] = a[:n], a[n:2 * n], a[2 * n:3 * n]
    if len(a) > 3 * n:
        pair = cons.common.idx[3 * n:, :2]
        np.minimum.at(E[3], pair[:, 0], a[3 * n:])
        np.minimum.at(E[3], pair[:, 1], a[3 * n:])
    one, two = _options_per_gap(cons, n)
    E[4] = np.maximum(one, two)
    return E


def _feasible(cons: _Constraints, rho) -> bool:
    """Whether radii ``rho`` (n,) satisfy the rows."""
    if not cons.common.ok(rho).all():
        return False
    n = len(rho)
    ok_one = np.ones(n, bool)
    np.logical_and.at(ok_one, cons.one_owner, cons.one.ok(rho))
    ok_two = np.zeros(n, bool)
    if len(cons.two_gaps):
        ok_two[cons.two_gaps] = cons.two.ok(rho).reshape(-1, _OPTION_TWO_BLOCKS).all(1)
    return bool((ok_one | ok_two).all())


# ----------------------------------------------------------------------------- solvers


class _Discs(NamedTuple):
    centers: np.ndarray  # (n, 2)
    radii: np.ndarray  # (n,)


class _Look(NamedTuple):
    """Centers, their allowances (:func:`_allowances`) and the largest
    smallest radius they allow."""

    centers: np.ndarray  # (n, 2)
    allow: np.ndarray  # (5, n)
    t: float


def _look(F: _Frame, C: np.ndarray) -> _Look:
    """The allowances of centers C; a search may try degenerate centers
    (coincident, folded): their rounding is ignored and they count as
    allowing nothing."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        E = _allowances(_constraints(F, C), len(C))
    E = np.where(np.isnan(E), -np.inf, E)
    return _Look(C, E, float(E.min()))


def _looks(F: _Frame, Cs: np.ndarray) -> list[_Look]:
    """:func:`_look` of each of the center sets Cs (k, n, 2), in one pass over
    the rules (the same allowances, a k-th of the calls)."""
    k, n = Cs.shape[:2]
    if k == 1:
        return [_look(F, Cs[0])]
    C = np.ascontiguousarray(Cs.reshape(k * n, 2))
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        E = _allowances(_constraints(F, C, _cycles(k, n)), k * n)
    E = np.where(np.isnan(E), -np.inf, E).reshape(5, k, n).transpose(1, 0, 2)
    return [_Look(Cs[s], E[s], float(E[s].min())) for s in range(k)]


def _uniform(F: _Frame, P: np.ndarray, rel: float = _UNIFORM_PRECISION) -> _Discs:
    """The paper's uniform discs: the largest common radius ``rho`` (to the
    relative precision ``rel``), each disc touching its robot from outside
    (its center moved out by ``rho`` along the bisector).  ``rho`` is
    feasible when the discs' centers allow it: a root of ``t(rho) - rho``,
    bracketed by the Illinois variant of regula falsi."""
    u = _bisectors(P)

    def excess(rho: float) -> float:
        return _look(F, P + rho * u).t - rho

    lo, f_lo = 0.0, excess(0.0)
    if not f_lo >= 0:
        return _Discs(P.copy(), np.zeros(len(P)))
    hi = F.D / 2  # the gap rows keep every common radius below (W + 2r) / 2
    f_hi = excess(hi)
    while f_hi >= 0 and hi < _UNIFORM_CAP * F.D:  # a safeguard that does not run
        lo, f_lo, hi = hi, f_hi, 2 * hi
        f_hi = excess(hi)
    side = 0
    for _ in range(_UNIFORM_ROUNDS):
        width_ = hi - lo
        tol = rel * max(lo, _UNIFORM_FLOOR * F.D)
        if width_ <= tol:
            break
        if np.isfinite(f_hi) and f_lo - f_hi > 0:
            x = lo + width_ * f_lo / (f_lo - f_hi)
        else:
            x = lo + 0.5 * width_
        x = min(max(x, lo + 0.5 * tol), hi - 0.5 * tol)  # every step shrinks the bracket
        fx = excess(x)
        if fx >= 0:
            lo, f_lo = x, fx
            if side == 1 and np.isfinite(f_hi):
                f_hi *= 0.5  # Illinois: the end kept twice counts half
            side = 1
        else:
            hi, f_hi = x, fx
            if side == -1:
                f_lo *= 0.5
            side = -1
    return _Discs(P + lo * u, np.full(len(P), lo))


def _reach(e, w, D: float) -> float:
    """The largest ``s`` with every gap ``|e + s w|`` (n, 2) below ``D``."""
    a, b, c = _dot(w, w), _dot(e, w), _dot(e, e) - D ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.where(a > 0, (-b + np.sqrt(np.maximum(b * b - a * c, 0.0))) / a, np.inf)
    top = float(root.min())
    return top if np.isfinite(top) else D  # no gap grows: look as far as W + 2r


def _line_search(F: _Frame, base, dirs, top: float, best: _Look, points: int,
                 refine: int) -> _Look:
    """The best of ``best`` and the centers ``base + s dirs`` for ``s`` on a grid
    over ``(0, top)``, refined by golden sections around the best grid point."""
    if not top > 0:
        return best
    grid = top * np.arange(1, points + 1) / (points + 1)
    looks = _looks(F, base + grid[:, None, None] * dirs)
    k = int(np.argmax([lk.t for lk in looks]))
    if looks[k].t > best.t:
        best = looks[k]
    if not refine:
        return best
    lo, hi = grid[max(k - 1, 0)] if k else 0.0, grid[min(k + 1, len(grid) - 1)]
    phi = (np.sqrt(5.0) - 1) / 2
    x1, x2 = hi - phi * (hi - lo), lo + phi * (hi - lo)
    l1, l2 = _look(F, base + x1 * dirs), _look(F, base + x2 * dirs)
    for _ in range(refine):
        if l1.t >= l2.t:
            hi, x2, l2 = x2, x1, l1
            x1 = hi - phi * (hi - lo)
            l1 = _look(F, base + x1 * dirs)
        else:
            lo, x1, l1 = x1, x2, l2
            x2 = lo + phi * (hi - lo)
            l2 = _look(F, base + x2 * dirs)
    for lk in (l1, l2):
        if lk.t > best.t:
            best = lk
    return best


def _radial_scan(F: _Frame, P: np.ndarray, best: _Look, points: int = _SCAN_POINTS,
                 refine: int = _SCAN_REFINE) -> _Look:
    """The best of ``best`` and the centers ``P + s u`` (``u`` the outer
    bisectors), ``s`` up to where a gap reaches ``W + 2r``."""
    u = _bisectors(P)
    return _line_search(F, P, u, _reach(_shift(P, 1) - P, _shift(u, 1) - u, F.D), best,
                        points, refine)


def _circle_scan(F: _Frame, P: np.ndarray, best: _Look) -> _Look:
    """The best of ``best`` and the robots' directions from ``B``'s centroid
    put on a circle as far out as the farthest robot or farther, up to where
    a gap reaches ``W + 2r``."""
    v = _unit(P - F.ctr)
    R0 = float(np.hypot(*(P - F.ctr).T).max())
    w = _shift(v, 1) - v
    return _line_search(F, F.ctr + R0 * v, v, _reach(R0 * w, w, F.D), best, _SCAN_POINTS,
                        _SCAN_REFINE)


#: Robots of a finite-difference group are this far apart along the cycle: a
#: part of the rules (its window) then depends on at most one of them.
_GROUP_STRIDE = 4
#: The robots each part of the rules depends on, as offsets from its index
#: (rule b; c; d; o, its neighbours only; e with its normals' bisectors).
_WINDOWS = ((0,), (0, 1), (-1, 0, 1), (-1, 0, 1), (-1, 0, 1, 2))


def _groups(n: int) -> list[np.ndarray]:
    """Robots moved together for one finite difference: ``_GROUP_STRIDE``
    apart along the cycle (and each leftover alone)."""
    q = _GROUP_STRIDE
    full = q * (n // q) if n >= 2 * q else 0
    out = [np.arange(s, full, q) for s in range(q)] if full else []
    return out + [np.array([k]) for k in range(full, n)]


def _responsible(group: np.ndarray, n: int) -> np.ndarray:
    """For each part of the rules (5, n) the robot of ``group`` in its window,
    or -1; a lone robot answers for every part."""
    if len(group) == 1:
        return np.full((5, n), int(group[0]))
    member = np.zeros(n, bool)
    member[group] = True
    e = np.arange(n)
    out = np.full((5, n), -1)
    for kind, offsets in enumerate(_WINDOWS):
        for o in offsets:
            c = (e + o) % n
            out[kind] = np.where(member[c], c, out[kind])
    return out


def _gradients(F: _Frame, base: _Look, step: float):
    """Finite-difference slopes of every finite allowance by every center
    coordinate it depends on: (part, variable, slope) triplets, ``part``
    indexing the flattened (5, n) allowances and ``variable`` ``2 i + c``."""
    n = len(base.centers)
    moves = [(group, c) for group in _groups(n) for c in (0, 1)]
    Cs = np.repeat(base.centers[None], len(moves), 0)
    for s, (group, c) in enumerate(moves):
        Cs[s, group, c] += step
    parts, vars_, slopes = [], [], []
    for (group, c), look in zip(moves, _looks(F, Cs)):
        who = _responsible(group, n).ravel()
        with np.errstate(invalid="ignore"):
            slope = (look.allow.ravel() - base.allow.ravel()) / step
        keep = (who >= 0) & np.isfinite(slope) & (slope != 0)
        parts.append(np.flatnonzero(keep))
        vars_.append(2 * who[keep] + c)
        slopes.append(slope[keep])
    return np.concatenate(parts), np.concatenate(vars_), np.concatenate(slopes)


def _ascent_step(base: _Look, grads, radius: float, scale: float):
    """The move (n, 2) of the linearized allowances' smallest value's largest
    increase with every coordinate moved at most ``radius``, and that
    predicted value; None when the program fails.  Lengths enter the
    program in units of ``scale`` (the solver's tolerances are absolute)."""
    import scipy.sparse as sp
    from scipy.optimize import linprog

    n = len(base.centers)
    E = base.allow.ravel() / scale
    part, var, slope = grads
    step = radius / scale
    reach = np.zeros(len(E))
    np.add.at(reach, part, np.abs(slope) * step)
    cap = float(np.min(E + reach))  # no part rises above this
    live = np.flatnonzero(np.isfinite(E) & (E - reach < cap))
    row = np.full(len(E), -1)
    row[live] = np.arange(len(live))
    use = row[part] >= 0
    # t - slope . move <= E  for every live part
    vals = np.r_[-slope[use], np.ones(len(live))]
    rows_ = np.r_[row[part[use]], np.arange(len(live))]
    cols = np.r_[var[use], np.full(len(live), 2 * n)]
    small = n <= _SIMPLEX_ROBOTS  # small programs: dense, no presolve (less overhead)
    if small:
        M = np.zeros((len(live), 2 * n + 1))
        np.add.at(M, (rows_, cols), vals)  # duplicates summed, as the sparse matrix does
    else:
        M = sp.csr_matrix((vals, (rows_, cols)), shape=(len(live), 2 * n + 1))
    res = linprog(np.r_[np.zeros(2 * n), -1.0], A_ub=M, b_ub=E[live],
                  bounds=[(-step, step)] * (2 * n) + [(None, cap)],
                  method="highs" if small else "highs-ipm",
                  options={"presolve": False} if small else None)
    if res.status != 0:
        return None
    return res.x[:2 * n].reshape(n, 2) * scale, float(res.x[-1]) * scale


def _updated(grads, base: _Look, trial: _Look):
    """The slopes after a step from ``base`` to ``trial``, corrected by what the
    step showed (Broyden's update, on each part's own coordinates)."""
    part, var, slope = grads
    move = (trial.centers - base.centers).ravel()[var]
    with np.errstate(invalid="ignore"):
        change = trial.allow.ravel() - base.allow.ravel()
    guess = np.zeros(len(change))
    np.add.at(guess, part, slope * move)
    size = np.zeros(len(change))
    np.add.at(size, part, move * move)
    miss = change - guess
    ok = np.isfinite(miss[part]) & (size[part] > 0)
    fix = np.divide(miss[part] * move, size[part], out=np.zeros(len(move)), where=ok)
    return part, var, slope + fix


def _ascend(F: _Frame, best: _Look, max_iterations: int, progress=None) -> _Look:
    """Sequential linear programming on the centers: linearize every
    allowance (finite differences, then Broyden's updates for a few
    steps), take the move that raises the smallest most within a trust
    region, keep it when the true smallest rises.  Stops after
    ``max_iterations`` steps, when the trust region or the predicted gain
    is negligible, or when ``_PATIENCE`` steps gained less than ``_SLOW``
    together."""
    D = F.D
    floor = _SMALLEST_FIRST_STEP * D
    radius = _FIRST_STEP * max(best.t, floor)
    grads, updates, history = None, 0, []
    for it in range(max_iterations):
        if progress is not None:
            progress(it, max_iterations)
        history.append(best.t)
        if it >= _PATIENCE and (best.t - history[it - _PATIENCE]
                                <= _SLOW * max(abs(history[it - _PATIENCE]), floor)):
            break
        if grads is None:
            grads, updates = _gradients(F, best, _FD_STEP * D), 0
        got = _ascent_step(best, grads, radius, D)
        if got is None:
            break
        move, predicted = got
        if predicted - best.t <= _CONVERGED * max(best.t, floor):
            break
        trial = _look(F, best.centers + move)
        gain, promised = trial.t - best.t, predicted - best.t
        if gain > _BETTER * max(best.t, floor):
            updates += 1
            grads = _updated(grads, best, trial) if updates < _REFRESH else None
            best = trial
            if gain >= _GOOD_GAIN * promised:
                radius *= _STEP_GROWTH
        elif updates:  # the updated slopes may be what failed: measure them again
            grads = None
        else:
            radius *= _STEP_DECAY
        if radius < _SMALLEST_STEP * D:
            break
    if progress is not None:
        progress(max_iterations, max_iterations)
    return best


def _linear_rows(cons: _Constraints, n: int):
    """The rows the linear program keeps (per gap the option allowing the
    larger common radius) as a sparse matrix and bounds, or None when a row
    can never hold."""
    import scipy.sparse as sp

    one, two = _options_per_gap(cons, n)
    use_one = one >= two
    keep_two = np.repeat(~use_one[cons.two_gaps], _OPTION_TWO_BLOCKS)
    parts = _Rows.join([cons.common, cons.one.take(use_one[cons.one_owner]),
                        cons.two.take(keep_two)])
    if np.isneginf(parts.b).any():
        return None
    live = parts.idx >= 0
    rr = np.repeat(np.arange(len(parts.b)), 3).reshape(-1, 3)
    M = sp.csr_matrix((parts.coef[live], (rr[live], parts.idx[live])), shape=(len(parts.b), n))
    return M, parts.b


def _largest_sum(F: _Frame, C: np.ndarray, t: float):
    """Radii (n,) for fixed centers with the smallest at least ``t`` (a hair
    less) and the largest sum, checked against every row; None when none
    are found.  The solver's answer is pulled back toward the equal radii
    (which hold) until every row holds: rows are linear, so the largest
    share of the way that keeps each row is exact."""
    from scipy.optimize import linprog

    n = len(C)
    cons = _constraints(F, C)
    floor = np.full(n, max(t * (1 - _LP_SHRINK), 0.0))
    rho = floor
    got = _linear_rows(cons, n)
    if got is not None:
        M, b = got
        res = linprog(-np.ones(n), A_ub=M, b_ub=b / F.D, bounds=[(floor[0] / F.D, None)] * n,
                      method="highs")
        if res.status == 0:
            top = np.maximum(res.x * F.D, floor)
            v0, v1 = M @ floor, M @ top
            over = v1 > b
            share = np.min((b[over] - v0[over]) / (v1[over] - v0[over]), initial=1.0)
            rho = floor + max(share * (1 - _ROUNDING_SHRINK), 0.0) * (top - floor)
    for _ in range(_ROUNDING_TRIES):  # guard against rounding
        if _feasible(cons, rho):
            return rho
        rho = np.maximum(rho * (1 - _ROUNDING_SHRINK) - _ROUNDING_STEP * F.D, 0.0)
    return None


def _maximal(F: _Frame, P: np.ndarray, start: _Discs, max_iterations: int,
             progress=None) -> _Discs:
    """Maximal discs: from the uniform discs, the best centers along the
    bisectors, then sequential linear programming on every center; the
    largest sum of radii for the final centers."""
    best = _radial_scan(F, P, _look(F, start.centers))
    if not best.t > 0:  # e.g. robots on straight runs: the bisectors keep them in line
        best = _circle_scan(F, P, best)
    best = _ascend(F, best, max_iterations, progress)
    if best.t > start.radii.min():
        rho = _largest_sum(F, best.centers, best.t)
        if rho is not None and rho.min() >= start.radii.min():
            return _Discs(best.centers, rho)
    rho = _largest_sum(F, start.centers, float(start.radii.min()))
    return start if rho is None else _Discs(start.centers, rho)


# ----------------------------------------------------------------------------- public


def _capture_cycle(A: Shape, P: np.ndarray, r: float, subset, tol: Tolerance):
    """The capture check the discs rest on and the robots' cycle order: the
    given one, or the one :func:`check_capture` finds for robots in convex
    position given out of order.  InfeasibleError when they do not capture."""
    res = check_capture(A, P, r, subset=subset, tolerance=tol, order="given")
    order = np.arange(len(P))
    if res.reason == "not-simple":  # robots in convex position, out of order
        alt = check_capture(A, P, r, subset=subset, tolerance=tol)
        if alt and len(alt.cycle) == len(P):
            res, order = alt, alt.cycle
    if not res:
        raise InfeasibleError(f"robots do not capture the object ({res.reason}: {res.detail})")
    return res, order


def _frame(A: Shape, res, r: float, tol: Tolerance) -> _Frame:
    """The frame of the rows for a capture check ``res`` of ``A``."""
    if res.holes_filled:  # robots outside can never reach a hole
        A = A.filled
    return _Frame(A, np.asarray(res.subset, dtype=np.float64), r, float(res.width) + 2 * r, tol)


def _passes(A: Shape, C: np.ndarray, rho: np.ndarray, r: float, subset, tol: Tolerance) -> bool:
    """The test of :func:`is_capturing` on trusted arrays."""
    res = check_capture(A, C, r, subset=subset, tolerance=tol, order="given")
    if not res:
        return False
    if not rho.any():  # the only choice is the centers themselves
        return True
    if signed_area(C) < 0:
        C, rho = C[::-1], rho[::-1]
    F = _frame(A, res, r, tol)
    return _feasible(_constraints(F, np.ascontiguousarray(C - F.origin)), rho)


def _certified(A: Shape, discs: _Discs, F: _Frame, subset) -> _Discs | None:
    """The discs of frame ``F`` in world coordinates, shrunk by a rounding
    hair where needed, once they pass :func:`is_capturing`; None if they
    do not."""
    C, rho = discs.centers + F.origin, discs.radii
    for _ in range(_ROUNDING_TRIES):
        if _passes(A, C, rho, F.r, subset, F.tol):
            return _Discs(C, rho)
        rho = np.maximum(rho * (1 - _ROUNDING_SHRINK) - _ROUNDING_STEP * F.D, 0.0)
    return None


def capturing_discs(shape, robots, radius, *, subset=None, maximal: bool = False,
                    tolerance=None, rng=0, max_iterations: int = 100,
                    progress=None, obstacles=None, pose=None) -> CapturingDiscs:
    """Independent capturing discs for a formation.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    robots : (n, 2) array_like or Formation
        A capturing formation (must pass :func:`~corral.capture.check_capture`).
        A :class:`~corral.formation.Formation` also gives its subset (when
        ``subset`` is None), its strategy and its clearance to the result.
    radius : float
        Robot radius ``r``.
    subset : (k, 2) array_like, optional
        Convex subset ``B`` (default as in :func:`~corral.capture.check_capture`).
    maximal : bool
        False: the paper's uniform discs, one radius ``rho``, disc ``i``
        touching the formation from outside at robot ``i`` (center moved by
        ``rho`` along the outer bisector), ``rho`` as large as the guarantee
        allows.  True: unequal radii and moved centers, maximizing the
        smallest radius and then the sum (never smaller than uniform).
    tolerance : Tolerance or float, optional
        The margins of the capture check and of the guarantee
        (``disc_slack``, ``disc_contact``, ``collinear``).
    rng : numpy.random.Generator, int or None
        Checked and accepted for compatibility: the search for maximal
        discs is deterministic (the same discs every call, whatever ``rng``).
    max_iterations : int
        Most steps of the search over the centers (maximal only); it stops
        earlier once four steps gained less than 0.1 %.
    progress : callable, optional
        ``progress(done, total)`` after each step of that search (maximal
        only), for a progress bar; nothing is printed.
    obstacles : sequence of (m, 2) array_like, optional
        Static obstacles (world coordinates) that close the cage together
        with the robots: the discs of
        :func:`corral.barrier_discs.capturing_discs` (a ``WallDiscs``;
        ``shape`` and ``subset`` in the object's own coordinates, placed at
        ``pose``; uniform discs only).
    pose : (3,) array_like, optional
        With ``obstacles``: the object's pose among them.

    Returns
    -------
    CapturingDiscs
        Every choice of robot centers inside the discs passes
        :func:`~corral.capture.check_capture` (module docstring), and the
        discs pass :func:`is_capturing`.  Radii are 0 where the guarantee
        leaves no room (e.g. collinear robots).

    Raises
    ------
    InfeasibleError
        The robots do not capture the object.

    Examples
    --------
    >>> a = 2 * np.pi * np.arange(6) / 6
    >>> ring = np.c_[np.cos(a), np.sin(a)] * 1.2
    >>> sq = [[-.7, -.7], [.7, -.7], [.7, .7], [-.7, .7]]
    >>> icd = capturing_discs(sq, ring, 0.05)
    >>> round(icd.min_radius, 4), icd.contains(icd.centers), icd.strategy
    (0.0869, True, None)
    """
    if obstacles is not None and len(obstacles):
        from .barrier_discs import capturing_discs as with_walls

        return with_walls(shape, robots, radius, obstacles=obstacles, pose=pose,
                          subset=subset, maximal=maximal, tolerance=tolerance)
    if pose is not None:
        raise InvalidParameterError("pose applies only with obstacles (the object's pose "
                                    "among them)")
    A = as_shape(shape)
    source = robots if isinstance(robots, Formation) else None
    P = as_robots(robots.robots if source is not None else robots)
    if source is not None and subset is None:
        subset = source.subset
    r = as_radius(radius)
    maximal = as_bool(maximal, "maximal")
    tol = as_tolerance(tolerance)
    as_rng(rng)
    max_iterations = as_int(max_iterations, "max_iterations", low=0)
    res, order = _capture_cycle(A, P, r, subset, tol)
    B = np.asarray(res.subset, dtype=np.float64)
    if signed_area(P[order]) < 0:
        order = order[::-1]
    F = _frame(A, res, r, tol)
    Q = P[order] - F.origin
    uniform = _uniform(F, Q)
    discs = _certified(A, uniform, F, B)
    if discs is None:  # pragma: no cover - rounding beyond the shrinking hairs
        discs = _Discs(P[order].copy(), np.zeros(len(P)))
    if maximal:
        big = _certified(A, _maximal(F, Q, uniform, max_iterations, progress), F, B)
        if big is not None and big.radii.min() >= discs.radii.min():
            discs = big
    back = np.argsort(order)  # disc k belongs to robot order[k]
    return CapturingDiscs(
        centers=np.ascontiguousarray(discs.centers[back]),
        radii=np.ascontiguousarray(discs.radii[back]), robots=P, radius=r, subset=B,
        width=float(res.width), maximal=maximal,
        strategy=None if source is None else source.strategy,
        clearance=None if source is None else float(source.clearance))


def is_capturing(shape, centers, radii, radius, *, subset=None, tolerance=None) -> bool:
    """Whether discs are independent capturing discs by corral's exact test.

    True when the disc centers capture the object (:func:`check_capture`,
    in the given cycle order) and the discs pass the sufficient condition
    that :func:`capturing_discs` builds them with (or all radii are 0: the
    centers are then the only choice): then every choice of robot centers
    inside the discs captures the object with the same subset and no two
    robots can overlap.  False is "not proven", not "escapes".

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    centers : (n, 2) array_like
        Disc centers, in cycle order.
    radii : (n,) array_like
        Disc radii, ``>= 0``.
    radius : float
        Robot radius ``r``.
    subset, tolerance
        As in :func:`capturing_discs`.

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> robots = np.c_[0.5 + 0.9 * np.cos(t), 0.5 + 0.9 * np.sin(t)]
    >>> icd = capturing_discs(square, robots, 0.1)
    >>> ok = is_capturing(square, icd.centers, icd.radii, 0.1)
    >>> too_big = is_capturing(square, icd.centers, 2 * icd.radii, 0.1)
    >>> ok, too_big
    (True, False)
    """
    A = as_shape(shape)
    C = as_robots(centers, name="centers")
    rho = np.asarray(radii, dtype=np.float64)
    if rho.shape != (len(C),) or not (np.isfinite(rho).all() and (rho >= 0).all()):
        raise InvalidParameterError(
            f"radii must be {len(C)} finite numbers >= 0, one per center, got shape {rho.shape}")
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    return _passes(A, C, rho, r, subset, tol)


# ----------------------------------------------------------------------------- best cage


class _Ticks:
    """``progress(done, total)`` of :func:`best_cage`: one step per candidate
    strategy and clearance, one for the screening, one per maximal-disc step
    (budgeted for every search; a search that stops early skips its rest)."""

    def __init__(self, progress, total: int):
        self.progress, self.total, self.done = progress, total, 0

    def tick(self) -> None:
        self.done += 1
        if self.progress is not None:
            self.progress(min(self.done, self.total), self.total)

    def step(self, i: int, total: int) -> None:
        """The progress callback of :func:`capturing_discs`."""
        if self.progress is not None and i:
            self.tick()

    def finish(self) -> None:
        self.done = self.total - 1
        self.tick()


def _candidates(candidates) -> tuple:
    cands = tuple(candidates)
    if not cands or any(c not in STRATEGIES for c in cands):
        raise InvalidParameterError(
            f"candidates must be strategies among {', '.join(map(repr, STRATEGIES))}; "
            f"got {cands!r}"
        )
    return cands


def _spread_evenly(strategy: str, A: Shape) -> bool:
    """Whether ``strategy`` puts extra robots on an even ring: the enclosing
    circle always, the subset circle around a convex object.  The others
    (and the subset circle around a nonconvex object, whose robots avoid
    the parts outside its circle) insert extra robots into the widest gaps
    among curve samples: they bunch, their discs do not grow (see the
    benchmark), and each such formation costs a search over the samples."""
    return strategy == "enclosing-circle" or (strategy == "subset-circle" and A.is_convex)


def _formations(A: Shape, r: float, n, subset, tol: Tolerance, combos, max_extra_robots: int,
                ticks: _Ticks):
    """The plain formation (or None) and every candidate formation: each
    strategy and clearance of ``combos``, with ``n`` robots or (``n=None``)
    from the strategy's fewest to ``max_extra_robots`` more where it
    spreads them evenly (:func:`_spread_evenly`)."""
    forms, errors = [], []
    # the plain formation fixes the subset B for all (computed once)
    try:
        plain = formation(A, r, n=n, subset=subset, tolerance=tol)
    except InfeasibleError as e:
        plain = None
        errors.append(f"fewest: {e}")
    else:
        subset = plain.subset
    scale = float(plain.width + 2 * r) if plain is not None else 0.0
    for strategy, c in combos:
        ticks.tick()
        if c and not scale > 0:
            continue
        try:
            f0 = (plain if strategy == "fewest" and not c and plain is not None else
                  formation(A, r, strategy=strategy, n=n, subset=subset,
                            clearance=c * scale, tolerance=tol))
        except InfeasibleError as e:
            errors.append(f"{strategy}: {e}")
            continue
        forms.append(f0)
        if n is None and _spread_evenly(strategy, A):
            for k in range(f0.n + 1, f0.n + max_extra_robots + 1):
                try:
                    forms.append(formation(A, r, strategy=strategy, n=k, subset=subset,
                                           clearance=c * scale, tolerance=tol))
                except InfeasibleError:
                    break  # more robots do not fit on this strategy's curves
    if not forms:
        raise InfeasibleError("no candidate strategy gives a formation: " + "; ".join(errors))
    return plain, forms


def _screening(A: Shape, r: float, f: Formation, tol: Tolerance, maximal: bool) -> float:
    """A quick estimate of a formation's smallest disc: its uniform radius to
    ``_COARSE_PRECISION``; for maximal discs the best of a coarse radial
    scan along the bisectors."""
    P = f.robots[::-1].copy() if signed_area(f.robots) < 0 else f.robots
    F = _frame(A, f.capture, r, tol)
    Q = P - F.origin
    if maximal:  # the robots themselves and a coarse scan outward
        return _radial_scan(F, Q, _look(F, Q), _SCREEN_POINTS, 0).t
    return float(_uniform(F, Q, rel=_COARSE_PRECISION).radii.min())


def best_cage(shape, radius, *, n: int | None = None, subset=None, maximal: bool = True,
              candidates=("fewest", "enclosing-circle", "subset-circle", "hull"),
              tolerance=None, rng=0, max_iterations: int = 20, max_extra_robots: int = 4,
              clearances=(0.0, 0.1, 0.25), progress=None) -> CapturingDiscs:
    """The formation with the largest smallest disc, and its capturing discs.

    For transport, the robots should be free to wander as far as possible.
    Every strategy of ``candidates`` is tried with ``n`` robots, or from the
    strategy's minimum on, with up to ``max_extra_robots`` more where it
    spreads them evenly (the enclosing circle; the subset circle around a
    convex object: elsewhere extra robots bunch in the widest gaps and the
    discs do not grow).  The formations are screened cheaply (a coarse
    radial scan for maximal discs, a coarse uniform radius for uniform
    ones); the best three (fewer robots on ties) and the plain
    ``formation(shape, radius)`` get their discs, and the largest smallest
    disc wins, so the result is never worse than the plain formation's.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    radius : float
        Robot radius ``r``.
    n : int, optional
        Number of robots; default: try the range above.
    subset : (k, 2) array_like, optional
        Convex subset ``B`` (default as in :func:`~corral.formation.formation`).
    maximal : bool
        Maximal discs for the chosen formation (else its uniform discs).
    candidates : sequence of str
        Strategies of :func:`~corral.formation.formation` to try.
    tolerance : Tolerance or float, optional
        Passed to :func:`~corral.formation.formation` and
        :func:`capturing_discs`.
    rng : numpy.random.Generator, int or None
        Checked and accepted for compatibility: the searches are
        deterministic.
    max_iterations : int
        Most steps of each maximal-disc search over the centers.
    max_extra_robots : int
        How many robots beyond each strategy's minimum to try (``n=None``).
    clearances : sequence of float
        Extra clearances between robots and object tried for the two circle
        strategies with uniform discs, as fractions of ``W + 2r``: a circle a
        little farther out leaves the discs room to grow toward the object
        (maximal discs search that offset themselves).
    progress : callable, optional
        ``progress(done, total)`` after each candidate strategy and clearance,
        the screening, and each maximal-disc step; for a progress bar.

    Returns
    -------
    CapturingDiscs
        Discs of the chosen formation (``.robots``; ``.strategy`` and
        ``.clearance`` say which formation won), with the guarantee of
        :func:`capturing_discs`; its smallest radius is at least that of
        the plain ``formation(shape, radius)`` with the same kind of discs.

    Raises
    ------
    InfeasibleError
        No candidate strategy gives a formation.
    InvalidParameterError
        Unknown strategy in ``candidates``, or bad ``n`` /
        ``max_extra_robots`` / ``max_iterations`` / ``rng``.

    See Also
    --------
    corral.formation.formation, capturing_discs

    Examples
    --------
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> cage = best_cage(sq, 0.1, maximal=False)
    >>> plain = capturing_discs(sq, formation(sq, 0.1).robots, 0.1)
    >>> bool(cage.min_radius >= plain.min_radius > 0), cage.strategy in STRATEGIES
    (True, True)
    """
    A = as_shape(shape).filled  # formations place robots outside: holes do not matter
    r = as_radius(radius)
    cands = _candidates(candidates)
    maximal = as_bool(maximal, "maximal")
    tol = as_tolerance(tolerance)
    as_rng(rng)  # checked here; each disc search below starts from it
    max_extra_robots = as_int(max_extra_robots, "max_extra_robots", low=0)
    max_iterations = as_int(max_iterations, "max_iterations", low=0)
    circles = ("enclosing-circle", "subset-circle")
    combos = [(st, c) for st in cands
              for c in (clearances if st in circles and not maximal else (0.0,))]
    ticks = _Ticks(progress, len(combos) + 1 + ((_REFINED + 1) * max_iterations if maximal else 0))
    plain, forms = _formations(A, r, n, subset, tol, combos, max_extra_robots, ticks)
    score = [_screening(A, r, f, tol, maximal) for f in forms]
    ticks.tick()
    order = sorted(range(len(forms)), key=lambda k: (-score[k], forms[k].n))
    picks = [forms[k] for k in order[:_REFINED if maximal else _SCREENED]]
    if plain is not None and not any(f is plain for f in picks):
        picks.append(plain)  # the result is never worse than the plain formation's
    out = None
    for f in picks:
        got = capturing_discs(A, f, r, subset=f.subset, maximal=maximal, tolerance=tol, rng=rng,
                              max_iterations=max_iterations, progress=ticks.step)
        if out is None or (got.min_radius, -len(got.robots)) > (out.min_radius, -len(out.robots)):
            out = got
    ticks.finish()
    return out
