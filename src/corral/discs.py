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

b. **No overlap**: ``distance(c_i, A) >= rho_i + r``.
o. **Robots apart** (rule ``"robots-overlap"``):
   ``|c_i - c_j| >= rho_i + rho_j + 2r`` for every pair
   ``i != j`` (touching allowed): robots anywhere in their discs never
   overlap each other.  Only pairs with
   ``|c_i - c_j| < 2r + 2D`` get a row: the gap rows give ``rho_i < D``, so
   the others hold anyway.
c. **Gaps**: ``|c_i - c_{i+1}| + rho_i + rho_{i+1} < D``.
a, d. **Convex cycle**.  The *line bound*: if a line meets the discs of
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
e. **Surrounding**, gap ``i`` (discs ``i, i + 1``), by either of:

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

All constraints are linear in the radii for fixed centers: the maximal discs
solve a linear program (:func:`scipy.optimize.linprog`, HiGHS) for the
largest smallest radius, then the largest sum, and move the centers by a
seeded local search.

Margins and layout
------------------
The strict inequalities keep a slack of ``Tolerance.disc_slack * D`` and
the robots-apart rows ``Tolerance.disc_contact * D`` (a contact: a rounding
hair); :func:`capturing_discs`, :func:`is_capturing` and :func:`best_cage`
take ``tolerance=`` and pass it down.  The other constants of this module
are floating-point guards and search sizes.  The rows of every rule above
are built for fixed centers (each linear in at most three radii);
uniform discs are found by bisection on the common radius, maximal discs
by the two linear programs and a seeded local search over the centers.
:func:`best_cage` tries formations of several strategies, screens their
uniform discs and gives the winner maximal discs; the result names the
strategy and clearance it came from.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from ._checks import as_bool, as_int, as_radius, as_rng, as_robots, freeze
from ._geometry import close_pairs, nearest_on_polygon, signed_area
from .capture import check_capture
from .errors import InfeasibleError, InvalidParameterError
from .formation import STRATEGIES, Formation, formation
from .shapes import Shape, as_shape
from .tolerance import Tolerance, as_tolerance
from .width import width

__all__ = ["CapturingDiscs", "best_cage", "capturing_discs", "is_capturing"]

# Numeric constants: floating-point guards and search sizes.  The margins of
# the guarantee are Tolerance fields (disc_slack, disc_contact, collinear).
_TINY = 1e-300  # guards divisions by lengths that underflow
_ON_B = 1e-12  # a point of K closer than this to B lies on B (r = 0): use an edge normal
_GROWN_QUAD_SEGS = 8  # buffer segments per quarter turn of the polygon of K = B + D(r)
_REACH_GROWTH = 1e-9  # relative growth of the robots-apart search reach (rounding) ...
_REACH_ROUNDING = 1e-12  # ... and this fraction of W + 2r on top
_OPTION_TWO_BLOCKS = 8  # row blocks of option II, each with one row per gap
_UNIFORM_PRECISION = 1e-6  # relative precision of the uniform radius (bisection) ...
_UNIFORM_FLOOR = 1e-6  # ... at least this fraction of W + 2r
_UNIFORM_ROUNDS = 40  # bisection rounds of the uniform radius
_UNIFORM_CAP = 1e6  # the uniform radius is sought below this many W + 2r
_LP_SHRINK = 1e-9  # relative shrink of the max-min radius before the max-sum program
_ROUNDING_TRIES = 8  # shrinks of solver radii until every row holds ...
_ROUNDING_SHRINK = 1e-6  # ... each by this fraction ...
_ROUNDING_STEP = 1e-12  # ... and this fraction of W + 2r
_MOVE_SHARE = 0.3  # share of the centers a local-search step moves (at least 2)
_FIRST_STEP = 0.25  # first local-search step, per smallest radius ...
_SMALLEST_FIRST_STEP = 1e-3  # ... at least this fraction of W + 2r
_STEP_GROWTH, _STEP_DECAY = 1.3, 0.93  # the step after a success, after a failure
_SMALLEST_STEP = 1e-7  # the local search stops below this step, per W + 2r
_BETTER = 1e-9  # relative gain a local-search step must bring ...
_SAME = 1e-12  # ... in the smallest radius, or in the sum with the smallest radius kept
_COARSE_PRECISION = 1e-2  # relative precision of best_cage's screening of uniform radii
_SCREENED = 3  # formations best_cage re-solves exactly after the screening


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
        """The smallest disc radius."""
        return float(self.radii.min())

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


# ----------------------------------------------------------------------------- rows


def _unit(v):
    return v / np.maximum(np.hypot(v[..., 0], v[..., 1]), _TINY)[..., None]


def _right(e):
    """``e`` turned clockwise by a right angle."""
    return np.stack([e[..., 1], -e[..., 0]], -1)


def _bisectors(C):
    """Outer unit bisectors of the CCW polygon ``C`` at its vertices."""
    e1 = _unit(C - np.roll(C, 1, axis=0))
    e2 = _unit(np.roll(C, -1, axis=0) - C)
    return _unit(_right(e1) + _right(e2))


def _line_terms(ca, cb, y, side):
    """h, t of points y (..., 2) to the directed lines ca -> cb (n, 2).

    side=+1 measures to the left, -1 to the right.  Returns h, t, g with
    broadcasting y (n, m, 2) or (n, 2).
    """
    e = cb - ca
    g = np.hypot(e[:, 0], e[:, 1])
    d = e / g[:, None]
    lam = side * np.stack([-d[:, 1], d[:, 0]], -1)
    if y.ndim == 3:
        rel = y - ca[:, None, :]
        h = (rel * lam[:, None, :]).sum(-1)
        t = (rel * d[:, None, :]).sum(-1) / g[:, None]
    else:
        rel = y - ca
        h = (rel * lam).sum(-1)
        t = (rel * d).sum(-1) / g
    return h, t, g


@dataclass
class _Rows:
    """Constraint rows ``sum_k a_k rho_{j_k} <= b`` (at most 3 terms each)."""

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
    idx = np.asarray(idx, dtype=np.int64).reshape(len(b), -1)
    coef = np.asarray(coef, dtype=np.float64).reshape(len(b), -1)
    pad = 3 - idx.shape[1]
    if pad:
        idx = np.concatenate([idx, -np.ones((len(b), pad), np.int64)], 1)
        coef = np.concatenate([coef, np.zeros((len(b), pad))], 1)
    return _Rows(idx, coef, np.asarray(b, dtype=np.float64))


def _per_gap_common(rows: _Rows, owner, n):
    """The largest common radius the rows of each gap allow (n,)."""
    out = np.full(n, np.inf)
    np.minimum.at(out, owner, rows.common())
    return out


# ----------------------------------------------------------------------------- normals


def _nearest(pts, poly):
    """Nearest points of the closed polygon boundary to pts (n, 2)."""
    return np.stack(nearest_on_polygon(pts[:, 0], pts[:, 1], poly), -1)


def _normal_at(B, r, Y):
    """Outward unit normals of K = B + D(r) near boundary points Y (n, 2)."""
    q = _nearest(Y, B)
    v = Y - q
    dist = np.hypot(v[:, 0], v[:, 1])
    # points on B itself (r = 0): the normal of the nearest edge
    e = np.roll(B, -1, axis=0) - B
    o = _unit(np.stack([e[:, 1], -e[:, 0]], -1))
    rel = Y[:, None, :] - B[None]
    d = np.abs(rel[..., 0] * e[None, :, 1] - rel[..., 1] * e[None, :, 0]) / np.hypot(*e.T)[None]
    edge_n = o[np.argmin(d, 1)]
    return np.where((dist > _ON_B)[:, None], _unit(v), edge_n)


@lru_cache(maxsize=16)
def _grown(data: bytes, shape: tuple, r: float) -> np.ndarray:
    import shapely

    B = np.frombuffer(data).reshape(shape)
    grown = shapely.Polygon(B).buffer(r, quad_segs=_GROWN_QUAD_SEGS)
    return np.asarray(grown.exterior.coords)[:-1]


def _chord_normals(B, r, C, nxt):
    """Normals of K where the gap lines enter and leave it (nan if they miss)."""
    K = _grown(B.tobytes(), B.shape, r) if r > 0 else B
    e = nxt - C
    g = np.hypot(e[:, 0], e[:, 1])
    d = e / g[:, None]
    lam = np.stack([-d[:, 1], d[:, 0]], -1)
    rel = K[None] - C[:, None]
    h = (rel * lam[:, None]).sum(-1)
    s = (rel * d[:, None]).sum(-1)
    h2, s2 = np.roll(h, -1, 1), np.roll(s, -1, 1)
    cross = (h > 0) != (h2 > 0)
    lamb = np.where(cross, h / np.where(h != h2, h - h2, 1.0), np.nan)
    sc = s + np.nan_to_num(lamb) * (s2 - s)
    s_in = np.where(cross, sc, np.inf).min(1)
    s_out = np.where(cross, sc, -np.inf).max(1)
    hit = np.isfinite(s_in)
    ya = C + np.where(hit, s_in, 0.0)[:, None] * d
    yb = C + np.where(hit, s_out, 0.0)[:, None] * d
    na, nb = _normal_at(B, r, ya), _normal_at(B, r, yb)
    return hit, na, nb


def _normal_candidates(B, r, C):
    """Candidate normals ``nu_i`` (at the gap's first disc) and ``nu_{i+1}``
    (at its second) of option II: toward the nearest point of ``B``, the
    bisector, and where the gap line enters / leaves ``K``."""
    nxt = np.roll(C, -1, axis=0)
    bis = _bisectors(C)
    near = _unit(C - _nearest(C, B))
    hit, na, nb = _chord_normals(B, r, C, nxt)
    ca = [near, bis, np.where(hit[:, None], na, near)]
    cb = [np.roll(near, -1, 0), np.roll(bis, -1, 0),
          np.where(hit[:, None], nb, np.roll(near, -1, 0))]
    return ca, cb


def _support(B, r, nu):
    return (nu @ B.T).max(1) + r


# ----------------------------------------------------------------------------- constraints


class _Constraints(NamedTuple):
    """The rows for fixed centers: ``common`` must all hold; for every gap
    ``i`` the rows of option I owned by ``i`` or those of option II must."""

    common: _Rows
    one: _Rows
    one_owner: np.ndarray  # (rows of one,) gap index
    two: _Rows
    two_owner: np.ndarray  # (rows of two,) gap index


def _cols(*cols):
    return np.stack(cols, 1)


def _option_two(B, r, D, C, nxt, nu, nuj, z_h, z_t, m, beta, betaj, collinear) -> _Rows:
    """Option II rows of every gap for one pair of normals (block-major:
    row ``k n + i`` is block ``k`` of gap ``i``)."""
    n = len(C)
    i = np.arange(n)
    j = (i + 1) % n
    sep_i = (nu * C).sum(1) - beta - m
    sep_j = (nuj * nxt).sum(1) - betaj - m
    w_j = beta - (nu * nxt).sum(1)
    w_i = betaj - (nuj * C).sum(1)
    det = nu[:, 0] * nuj[:, 1] - nu[:, 1] * nuj[:, 0]
    ok_det = np.abs(det) > collinear  # parallel normals: the wedge has no apex
    sdet = np.where(ok_det, det, 1.0)
    o = np.stack([(beta * nuj[:, 1] - betaj * nu[:, 1]) / sdet,
                  (nu[:, 0] * betaj - nuj[:, 0] * beta) / sdet], -1)
    ho, to, go = _line_terms(C, nxt, o, -1)
    d_i = D - np.hypot(*(C - o).T) - m
    d_j = D - np.hypot(*(nxt - o).T) - m
    bad = np.where(ok_det, 0.0, -np.inf)
    one, zero = np.ones(n), np.zeros(n)
    ij = np.stack([i, j], 1)
    blocks = [
        (ij, _cols(one, zero), sep_i + bad),
        (ij, _cols(zero, one), sep_j + bad),
        (ij, _cols(zero, one), w_j + bad),
        (ij, _cols(one, zero), w_i + bad),
        (ij, _cols(ho / go + np.abs(1 - to), ho / go + np.abs(to)),
         np.where(ho > 0, ho - m, -np.inf) + bad),
        (ij, _cols(z_h / go + np.abs(1 - z_t), z_h / go + np.abs(z_t)),
         np.where(z_h > 0, z_h - m, -np.inf)),
        (ij, _cols(one, zero), d_i + bad),
        (ij, _cols(zero, one), d_j + bad),
    ]
    return _rows(np.concatenate([b[0] for b in blocks]), np.concatenate([b[1] for b in blocks]),
                 np.concatenate([b[2] for b in blocks]))


def _apart_rows(C, dA, r, D, tol: Tolerance) -> _Rows | None:
    """Rule o: ``rho_i + rho_j <= |c_i - c_j| - 2r`` for every pair that
    could bind, or None.

    The other rows bound each radius: ``rho_i <= dA_i - r`` (rule b) and
    ``rho_i <= D - g`` for both gaps at ``i`` (rule c, with ``rho >= 0``), so
    a pair farther apart than ``2r + u_i + u_j`` cannot bind; the search
    reaches ``2r + 2 max(u)``.
    """
    g_next = np.hypot(*(np.roll(C, -1, axis=0) - C).T)
    u = np.minimum(dA - r, D - np.maximum(g_next, np.roll(g_next, 1)))
    u = max(float(np.max(u, initial=0.0)), 0.0)
    reach = 2 * r + 2 * min(u, D) * (1 + _REACH_GROWTH) + _REACH_ROUNDING * D
    pi_, pj_, dij = close_pairs(C, reach)
    if not len(pi_):
        return None
    # a contact, not a strict rule: only a rounding hair of slack
    return _rows(np.c_[pi_, pj_], np.ones((len(pi_), 2)), dij - 2 * r - tol.disc_contact * D)


def _common_rows(A: Shape, r, D, C, m, tol: Tolerance) -> _Rows:
    """Rules b, o, c and d (module docstring), in that order."""
    n = len(C)
    i = np.arange(n)
    j = (i + 1) % n
    p = (i - 1) % n
    nxt, prv = C[j], C[p]
    dA = A.signed_distance(C)
    rows = [_rows(i[:, None], np.ones((n, 1)), dA - r)]  # b. no overlap
    if r > 0:
        apart = _apart_rows(C, dA, r, D, tol)  # o. robots apart
        if apart is not None:
            rows.append(apart)
    g = np.hypot(*(nxt - C).T)
    rows.append(_rows(np.c_[i, j], np.ones((n, 2)), D - g - m))  # c. gaps
    # d. convexity at every vertex: C[i] right of prv -> nxt
    h, t, L = _line_terms(prv, nxt, C, -1)
    rows.append(_rows(np.c_[p, i, j],
                      np.c_[h / L + np.abs(1 - t), np.ones(n), h / L + np.abs(t)],
                      np.where(h > 0, h - m, -np.inf)))
    return _Rows.join(rows)


def _option_one(B, r, C, hv, tv, gv, m):
    """Rule e, option I: every vertex of ``B`` left of every gap line by
    more than ``r``.  Returns the rows and their gaps."""
    n, kk = len(C), B.shape[0]
    i = np.arange(n)
    j = (i + 1) % n
    ci = hv / gv[:, None] + np.abs(1 - tv)
    cj = hv / gv[:, None] + np.abs(tv)
    bI = np.where(hv - r > 0, hv - r - m, -np.inf)
    rows = _rows(np.stack([np.repeat(i, kk), np.repeat(j, kk)], 1),
                 np.c_[ci.ravel(), cj.ravel()], bI.ravel())
    return rows, np.repeat(i, kk)


def _option_two_best(B, r, D, C, hv, tv, m, tol: Tolerance):
    """Rule e, option II with the best pair of candidate normals per gap
    (the one whose rows allow the largest common radius).  Returns the rows
    and their gaps."""
    n = len(C)
    i = np.arange(n)
    nxt = np.roll(C, -1, axis=0)
    owner = np.tile(i, _OPTION_TWO_BLOCKS)
    z_h = hv.max(1) + r
    z_t = tv[i, np.argmax(hv, 1)]
    cands_a, cands_b = _normal_candidates(B, r, C)
    beta_a = [_support(B, r, nu) for nu in cands_a]
    beta_b = [_support(B, r, nu) for nu in cands_b]
    best, best_val = None, np.full(n, -np.inf)
    for nu_a, be_a in zip(cands_a, beta_a):
        for nu_b, be_b in zip(cands_b, beta_b):
            rows = _option_two(B, r, D, C, nxt, nu_a, nu_b, z_h, z_t, m, be_a, be_b,
                               tol.collinear)
            val = _per_gap_common(rows, owner, n)
            if best is None:
                best = rows
            else:
                sel = np.tile(val > best_val, _OPTION_TWO_BLOCKS)
                best = _Rows(np.where(sel[:, None], rows.idx, best.idx),
                             np.where(sel[:, None], rows.coef, best.coef),
                             np.where(sel, rows.b, best.b))
            best_val = np.maximum(best_val, val)
    return best, owner


def _constraints(A: Shape, B, r, D, C, tol: Tolerance) -> _Constraints:
    """The rows of every rule for centers C (n, 2) CCW."""
    n = len(C)
    m = tol.disc_slack * D
    nxt = np.roll(C, -1, axis=0)
    hv, tv, gv = _line_terms(C, nxt, np.broadcast_to(B, (n,) + B.shape), +1)
    one, one_owner = _option_one(B, r, C, hv, tv, gv, m)
    two, two_owner = _option_two_best(B, r, D, C, hv, tv, m, tol)
    return _Constraints(common=_common_rows(A, r, D, C, m, tol), one=one, one_owner=one_owner,
                        two=two, two_owner=two_owner)


def _feasible(cons: _Constraints, rho) -> bool:
    """Whether radii ``rho`` (n,) satisfy the rows."""
    if not cons.common.ok(rho).all():
        return False
    n = len(rho)
    ok_one = np.ones(n, bool)
    np.logical_and.at(ok_one, cons.one_owner, cons.one.ok(rho))
    ok_two = np.ones(n, bool)
    np.logical_and.at(ok_two, cons.two_owner, cons.two.ok(rho))
    return bool((ok_one | ok_two).all())


# ----------------------------------------------------------------------------- solvers


class _Discs(NamedTuple):
    centers: np.ndarray  # (n, 2)
    radii: np.ndarray  # (n,)


def _uniform_feasible(A, B, r, D, P, u, rho: float, tol: Tolerance) -> bool:
    """Whether discs of radius ``rho`` moved out by ``rho`` along ``u`` pass."""
    return _feasible(_constraints(A, B, r, D, P + rho * u, tol), np.full(len(P), rho))


def _uniform(A, B, r, D, P, tol: Tolerance, rel: float = _UNIFORM_PRECISION) -> _Discs:
    """The paper's uniform discs: the largest common radius ``rho`` (to the
    relative precision ``rel``), each disc touching its robot from outside."""
    u = _bisectors(P)
    if not _uniform_feasible(A, B, r, D, P, u, 0.0, tol):
        return _Discs(P.copy(), np.zeros(len(P)))
    lo, hi = 0.0, D / 2
    # (the gaps bound the discs: this doubling is a safeguard that does not run)
    while _uniform_feasible(A, B, r, D, P, u, hi, tol) and hi < _UNIFORM_CAP * D:
        lo, hi = hi, 2 * hi
    for _ in range(_UNIFORM_ROUNDS):
        mid = 0.5 * (lo + hi)
        if _uniform_feasible(A, B, r, D, P, u, mid, tol):
            lo = mid
        else:
            hi = mid
        if hi - lo <= rel * max(lo, _UNIFORM_FLOOR * D):
            break
    return _Discs(P + lo * u, np.full(len(P), lo))


def _linear_rows(cons: _Constraints, n: int):
    """The rows the linear programs keep (per gap the option allowing the
    larger common radius) as a sparse matrix and bounds, or None when a row
    can never hold."""
    import scipy.sparse as sp

    use_one = (_per_gap_common(cons.one, cons.one_owner, n)
               >= _per_gap_common(cons.two, cons.two_owner, n))
    parts = _Rows.join([cons.common, cons.one.take(use_one[cons.one_owner]),
                        cons.two.take(~use_one[cons.two_owner])])
    if np.isneginf(parts.b).any():
        return None
    live = parts.idx >= 0
    rr = np.repeat(np.arange(len(parts.b)), 3).reshape(-1, 3)
    M = sp.csr_matrix((parts.coef[live], (rr[live], parts.idx[live])), shape=(len(parts.b), n))
    return M, parts.b


def _lp(A, B, r, D, C, tol: Tolerance):
    """Max-min then max-sum radii for fixed centers (n,), or None."""
    import scipy.sparse as sp
    from scipy.optimize import linprog

    n = len(C)
    cons = _constraints(A, B, r, D, C, tol)
    got = _linear_rows(cons, n)
    if got is None:
        return None
    M, b = got
    # max t: variables (rho, t); rho_i >= t  <=>  t - rho_i <= 0
    Mt = sp.hstack([M, sp.csr_matrix((len(b), 1))])
    Et = sp.hstack([-sp.identity(n), sp.csr_matrix(np.ones((n, 1)))])
    res = linprog(np.r_[np.zeros(n), -1.0], A_ub=sp.vstack([Mt, Et]).tocsr(),
                  b_ub=np.r_[b, np.zeros(n)], bounds=[(0, None)] * (n + 1), method="highs")
    if res.status != 0:
        return None
    t = float(res.x[-1]) * (1 - _LP_SHRINK)
    res2 = linprog(-np.ones(n), A_ub=M, b_ub=b, bounds=[(t, None)] * n, method="highs")
    rho = np.maximum(res2.x if res2.status == 0 else res.x[:n], 0.0)
    # guard against solver rounding: shrink until every row holds
    for _ in range(_ROUNDING_TRIES):
        if _feasible(cons, rho):
            return rho
        rho = np.maximum(rho * (1 - _ROUNDING_SHRINK) - _ROUNDING_STEP * D, 0.0)
    return None


def _better(rho, score) -> bool:
    """Whether radii beat ``score = (smallest, sum)``: a larger smallest
    radius, or the same and a larger sum."""
    t = float(rho.min())
    return t > score[0] * (1 + _BETTER) or (t >= score[0] * (1 - _SAME)
                                             and rho.sum() > score[1] * (1 + _BETTER))


def _maximal(A, B, r, D, start: _Discs, g: np.random.Generator, max_iterations: int,
             tol: Tolerance, progress=None) -> _Discs:
    """Maximal discs: the linear programs on the uniform centers, then a
    local search that moves some centers at random and keeps improvements."""
    n = len(start.centers)
    best_C = start.centers
    best_rho = _lp(A, B, r, D, best_C, tol)
    if best_rho is None or best_rho.min() < start.radii.min():
        best_rho = start.radii
    best_t = float(best_rho.min())
    step = _FIRST_STEP * max(best_t, _SMALLEST_FIRST_STEP * D)
    score = (best_t, best_rho.sum())
    for it in range(max_iterations):
        if progress is not None:
            progress(it, max_iterations)
        C = best_C.copy()
        which = g.random(n) < max(2.0 / n, _MOVE_SHARE)
        C[which] += g.normal(scale=step, size=(int(which.sum()), 2))
        try:
            rho = _lp(A, B, r, D, C, tol)
        except ValueError:
            rho = None
        if rho is not None and _better(rho, score):
            best_C, best_rho, score = C, rho, (float(rho.min()), rho.sum())
            step *= _STEP_GROWTH
        else:
            step *= _STEP_DECAY
        if step < _SMALLEST_STEP * D:
            break
    if progress is not None:
        progress(max_iterations, max_iterations)
    return _Discs(best_C, best_rho)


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


def capturing_discs(shape, robots, radius, *, subset=None, maximal: bool = False,
                    tolerance=None, rng=0, max_iterations: int = 100,
                    progress=None) -> CapturingDiscs:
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
        The local search over centers (maximal only); default 0: the same
        discs every call.
    max_iterations : int
        Local-search steps (maximal only).
    progress : callable, optional
        ``progress(done, total)`` after each local-search step (maximal
        only), for a progress bar; nothing is printed.

    Returns
    -------
    CapturingDiscs
        Every choice of robot centers inside the discs passes
        :func:`~corral.capture.check_capture` (module docstring).  Radii are
        0 where the guarantee leaves no room (e.g. collinear robots).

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
    A = as_shape(shape)
    source = robots if isinstance(robots, Formation) else None
    P = as_robots(robots.robots if source is not None else robots)
    if source is not None and subset is None:
        subset = source.subset
    r = as_radius(radius)
    maximal = as_bool(maximal, "maximal")
    tol = as_tolerance(tolerance)
    g = as_rng(rng)
    max_iterations = as_int(max_iterations, "max_iterations", low=0)
    res, order = _capture_cycle(A, P, r, subset, tol)
    if res.holes_filled:  # robots outside can never reach a hole
        A = A.filled
    B = np.asarray(res.subset, dtype=np.float64)
    W = float(width(B).value)
    D = W + 2 * r
    if signed_area(P[order]) < 0:
        order = order[::-1]
    discs = _uniform(A, B, r, D, P[order], tol)
    if maximal:
        discs = _maximal(A, B, r, D, discs, g, max_iterations, tol, progress)
    back = np.argsort(order)  # disc k belongs to robot order[k]
    return CapturingDiscs(
        centers=np.ascontiguousarray(discs.centers[back]),
        radii=np.ascontiguousarray(discs.radii[back]), robots=P, radius=r, subset=B, width=W,
        maximal=maximal, strategy=None if source is None else source.strategy,
        clearance=None if source is None else float(source.clearance))


def is_capturing(shape, centers, radii, radius, *, subset=None, tolerance=None) -> bool:
    """Whether discs are independent capturing discs by corral's exact test.

    True when the disc centers capture the object (:func:`check_capture`,
    in the given cycle order) and the discs pass the sufficient condition
    that :func:`capturing_discs` builds them with: then every choice of robot
    centers inside the discs captures the object with the same subset and no
    two robots can overlap.  False is "not proven", not "escapes".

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
    res = check_capture(A, C, r, subset=subset, tolerance=tol, order="given")
    if not res:
        return False
    if res.holes_filled:
        A = A.filled
    B = np.asarray(res.subset, dtype=np.float64)
    if signed_area(C) < 0:
        C, rho = C[::-1], rho[::-1]
    D = float(res.width) + 2 * r
    return _feasible(_constraints(A, B, r, D, np.ascontiguousarray(C), tol), rho)


# ----------------------------------------------------------------------------- best cage


class _Ticks:
    """``progress(done, total)`` of :func:`best_cage`: one step per candidate
    strategy and clearance, one for the screening, one per maximal-disc step."""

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


def _formations(A: Shape, r: float, n, subset, tol: Tolerance, combos, max_extra_robots: int,
                ticks: _Ticks):
    """The plain formation (or None) and every candidate formation: each
    strategy and clearance of ``combos``, with ``n`` robots or (``n=None``)
    from the strategy's fewest to ``max_extra_robots`` more."""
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
            f0 = (plain if strategy == "fewest" and plain is not None else
                  formation(A, r, strategy=strategy, n=n, subset=subset,
                            clearance=c * scale, tolerance=tol))
        except InfeasibleError as e:
            errors.append(f"{strategy}: {e}")
            continue
        forms.append(f0)
        if n is None:
            for k in range(f0.n + 1, f0.n + max_extra_robots + 1):
                try:
                    forms.append(formation(A, r, strategy=strategy, n=k, subset=subset,
                                           clearance=c * scale, tolerance=tol))
                except InfeasibleError:
                    break  # more robots do not fit on this strategy's curves
    if not forms:
        raise InfeasibleError("no candidate strategy gives a formation: " + "; ".join(errors))
    return plain, forms


def _uniform_radius(A: Shape, r: float, f: Formation, tol: Tolerance, rel: float) -> float:
    P = f.robots[::-1].copy() if signed_area(f.robots) < 0 else f.robots
    B = np.asarray(f.subset, dtype=np.float64)
    return float(_uniform(A, B, r, f.width + 2 * r, P, tol, rel=rel).radii.min())


def _screen(A: Shape, r: float, forms: list, tol: Tolerance) -> Formation:
    """The formation with the largest uniform radius (fewer robots on ties):
    a coarse screening, then the best few exactly."""
    coarse = [_uniform_radius(A, r, f, tol, _COARSE_PRECISION) for f in forms]
    order = sorted(range(len(forms)), key=lambda k: (-coarse[k], forms[k].n))[:_SCREENED]
    exact = {k: _uniform_radius(A, r, forms[k], tol, _UNIFORM_PRECISION) for k in order}
    return forms[max(order, key=lambda k: (exact[k], -forms[k].n))]


def best_cage(shape, radius, *, n: int | None = None, subset=None, maximal: bool = True,
              candidates=("fewest", "enclosing-circle", "subset-circle", "hull"),
              tolerance=None, rng=0, max_iterations: int = 40, max_extra_robots: int = 4,
              clearances=(0.0, 0.1, 0.25), progress=None) -> CapturingDiscs:
    """The formation with the largest smallest disc, and its capturing discs.

    For transport, the robots should be free to wander as far as possible.
    Every strategy of ``candidates`` is tried with ``n`` robots, or with
    every ``n`` from the strategy's minimum to minimum ``+ max_extra_robots``;
    each formation gets the paper's uniform discs, screened with a coarse
    bisection whose three best are re-solved exactly; the formation with the
    largest uniform radius (fewer robots on ties) then gets maximal discs
    (when ``maximal``; if the plain ``formation(shape, radius)`` has larger
    maximal discs, those are returned, so the result is never worse than
    the plain formation).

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
        The maximal-disc search (each search starts from it afresh when it
        is a seed); default 0.
    max_iterations : int
        Local-search steps of the maximal discs.
    max_extra_robots : int
        How many robots beyond each strategy's minimum to try (``n=None``).
    clearances : sequence of float
        Extra clearances between robots and object tried for the two circle
        strategies, as fractions of ``W + 2r``: a circle a little farther
        out leaves the discs room to grow toward the object.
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
    combos = [(st, c) for st in cands
              for c in (clearances if st in ("enclosing-circle", "subset-circle") else (0.0,))]
    ticks = _Ticks(progress, len(combos) + 1 + (2 * max_iterations if maximal else 0))
    plain, forms = _formations(A, r, n, subset, tol, combos, max_extra_robots, ticks)
    f = _screen(A, r, forms, tol)
    ticks.tick()
    out = capturing_discs(A, f, r, subset=f.subset, maximal=maximal, tolerance=tol, rng=rng,
                          max_iterations=max_iterations, progress=ticks.step)
    if maximal and plain is not None and f is not plain:
        # maximal discs of the plain formation may still beat ours: keep the larger
        alt = capturing_discs(A, plain, r, subset=plain.subset, maximal=True, tolerance=tol,
                              rng=rng, max_iterations=max_iterations, progress=ticks.step)
        if alt.min_radius > out.min_radius:
            out = alt
    ticks.finish()
    return out
