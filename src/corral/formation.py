"""Capturing formations: where to put the robots, and how few will do.

Sudsang [1]_ (Section 3, Fig. 9) sketches three placements of ``n`` disc
robots of radius ``r`` around an object ``A`` with a convex subset ``B`` of
width ``W``; corral builds them and a fourth that minimizes ``n``:

``"enclosing-circle"`` (Fig. 9b)
    The smallest circle enclosing ``A`` (Welzl [2]_), grown by
    ``r + clearance``, with ``n`` robots equally spaced: the smallest ``n``
    whose chords are ``< W + 2r``.
``"subset-circle"`` (Fig. 9c)
    The smallest circle enclosing ``B``, grown the same way; robots avoid the
    parts of ``A`` that poke out of it (the circle grows when they cannot).
``"hull"`` (Fig. 9d)
    Robots along the boundary of ``B`` grown by ``r + clearance`` (the
    bounding polygon of ``B`` with rounded corners), avoiding ``A``.
``"fewest"`` (beyond the paper)
    The fewest robots over a family of convex curves around ``B``: ``B``
    grown by increasing offsets up to the hull of ``A``, and both circles.

Every placement puts the robots, in counter-clockwise order, on the
boundary of a convex polygon ``K'`` that contains ``B_r = B + D(r)`` with a
margin, at positions whose discs clear ``A`` and each other: consecutive
centers are at least ``2r`` apart (a jump shorter than that is never taken,
and no jump lands within ``2r`` of the lap's first robot), and before a
formation is returned every pair of centers is checked to be ``>= 2r``
apart (the ``"robots-overlap"`` rule of :func:`~corral.capture.check_capture`);
a strategy that cannot separate its robots raises
:class:`~corral.errors.InfeasibleError`.  With the separation, farthest
jumps are no longer optimal, so the count is also found by an exact
breadth-first search over the curve samples (within a size budget).  A *gap* from ``p_i`` to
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

import numpy as np

from .capture import CaptureResult, as_radius, check_capture
from .errors import InfeasibleError, InvalidParameterError
from .shapes import Shape, as_shape
from .tolerance import Tolerance, as_tolerance
from .width import convex_hull, width

__all__ = ["STRATEGIES", "Formation", "formation", "min_enclosing_circle"]

#: The placement strategies of :func:`formation`.
STRATEGIES = ("enclosing-circle", "subset-circle", "hull", "fewest")

_SAFETY = 1e-7  # relative slack kept below W + 2r on every requirement
_SAMPLES_PER_GAP = 24  # curve samples per W + 2r of arc length


@dataclass(frozen=True, eq=False)
class Formation:
    """A capturing formation returned by :func:`formation`.

    Attributes
    ----------
    robots : (n, 2) float array
        Robot centers, counter-clockwise cycle order.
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
        }


# ----------------------------------------------------------------------------- geometry


def _circle2(a, b):
    c = 0.5 * (a + b)
    return c, float(np.hypot(*(a - c)))


def _circle3(a, b, c):
    bx, by = b - a
    cx, cy = c - a
    d = 2.0 * (bx * cy - by * cx)
    if abs(d) < 1e-300:  # collinear: the widest pair
        pairs = [(a, b), (a, c), (b, c)]
        return max((_circle2(*p) for p in pairs), key=lambda t: t[1])
    b2, c2 = bx * bx + by * by, cx * cx + cy * cy
    u = np.array([(cy * b2 - by * c2) / d, (bx * c2 - cx * b2) / d])
    return a + u, float(np.hypot(*u))


def min_enclosing_circle(points, *, rng=0) -> tuple[np.ndarray, float]:
    """The smallest circle enclosing a point set (Welzl's algorithm [2]_).

    Parameters
    ----------
    points : (m, 2) array_like
        The points (only their convex hull matters).
    rng : numpy.random.Generator, int or None
        Order of the randomized incremental construction.

    Returns
    -------
    center : (2,) float array
    radius : float
        The largest distance from ``center`` to a point (so that every point
        is inside, whatever the rounding).

    Examples
    --------
    >>> c, R = min_enclosing_circle([[0, 0], [2, 0], [1, 0.5]])
    >>> c.round(6).tolist(), round(R, 6)
    ([1.0, 0.0], 1.0)
    """
    P = convex_hull(np.asarray(points, dtype=np.float64))
    P = P[np.random.default_rng(rng).permutation(len(P))]
    c, R = P[0].copy(), 0.0

    def out(p):
        return np.hypot(*(p - c)) > R * (1 + 1e-12) + 1e-300

    for i in range(1, len(P)):
        if out(P[i]):
            c, R = P[i].copy(), 0.0
            for j in range(i):
                if out(P[j]):
                    c, R = _circle2(P[i], P[j])
                    for k in range(j):
                        if out(P[k]):
                            c, R = _circle3(P[i], P[j], P[k])
    R = float(np.hypot(*(P - c).T).max())
    return c, R


def _ccw(ring: np.ndarray) -> np.ndarray:
    d = ring - ring[0]
    area = np.dot(d[:, 0], np.roll(d[:, 1], -1)) - np.dot(np.roll(d[:, 0], -1), d[:, 1])
    return ring if area > 0 else ring[::-1]


def _offset_curve(poly: np.ndarray, dist: float, h: float) -> np.ndarray:
    """CCW polygon with vertices outside ``poly + D(dist)`` containing it.

    The buffer's vertices are on the offset arcs; the buffer distance is
    inflated so that the chords between them stay outside ``poly + D(dist)``.
    Long edges are split so that consecutive vertices are <= h apart.
    """
    import shapely

    qs = int(min(256, max(2, math.ceil(0.5 * math.pi * dist / max(h, 1e-300)))))
    grow = dist / math.cos(math.pi / (4 * qs)) * (1 + 1e-9)
    g = shapely.Polygon(poly).buffer(grow, quad_segs=qs)
    g = shapely.segmentize(g, h)
    ring = np.asarray(g.exterior.coords)[:-1]
    return _ccw(ring)


def _circle_curve(center: np.ndarray, R: float, h: float) -> np.ndarray:
    """CCW regular polygon whose inscribed circle has radius R."""
    m = max(12, int(math.ceil(2 * math.pi * R / h)))
    Rc = R / math.cos(math.pi / m) * (1 + 1e-12)
    a = 2 * math.pi * np.arange(m) / m
    return center + Rc * np.c_[np.cos(a), np.sin(a)]


def _allowed(A: Shape, X: np.ndarray, need: float) -> np.ndarray:
    """Positions whose robot disc (grown by the clearance) clears A."""
    import shapely

    inside = shapely.contains_xy(A.geometry, X[:, 0], X[:, 1])
    dist = shapely.distance(A.geometry.boundary, shapely.points(X))
    return ~inside & (dist >= need)


# ----------------------------------------------------------------------------- covering


@dataclass
class _Curve:
    X: np.ndarray  # (M, 2) CCW convex polygon
    allowed: np.ndarray  # (M,) bool
    req: np.ndarray  # (M, w) the D a jump k -> k + d + 1 needs (inf: never)
    length: float
    kind: str
    sep: float = 0.0  # smallest distance between robot centers (2r and a hair)


def _requirements(X: np.ndarray, allowed: np.ndarray, D: float, sep: float) -> np.ndarray:
    M = len(X)
    seg = np.roll(X, -1, axis=0) - X
    sl = np.hypot(seg[:, 0], seg[:, 1])
    T = seg / sl[:, None]
    Tp = np.roll(T, 1, axis=0)
    ext = np.arctan2(Tp[:, 0] * T[:, 1] - Tp[:, 1] * T[:, 0], (Tp * T).sum(1))
    ext = np.maximum(ext, 0.0)  # a convex ring turns left (rounding aside)
    ext2 = np.concatenate([ext, ext, ext])
    cum = np.concatenate([[0.0], np.cumsum(ext2)])
    S = np.concatenate([[0.0], np.cumsum(np.concatenate([sl, sl, sl]))])
    ahead = np.searchsorted(S, S[:M] + 2.0 * D) - np.arange(M)
    w = int(min(M - 1, max(2, ahead.max() + 1)))
    k = np.arange(M)[:, None]
    d = np.arange(1, w + 1)[None, :]
    j = (k + d) % M
    e = X[j] - X[k]
    g = np.hypot(e[..., 0], e[..., 1])
    Tk = T[k]
    Tj = T[(j - 1) % M]
    psi = cum[k + d] - cum[k + 1]
    det = Tk[..., 0] * Tj[..., 1] - Tk[..., 1] * Tj[..., 0]
    safe = np.where(np.abs(det) > 1e-15, det, 1.0)
    a = (e[..., 0] * Tj[..., 1] - e[..., 1] * Tj[..., 0]) / safe
    b = (Tk[..., 0] * e[..., 1] - Tk[..., 1] * e[..., 0]) / safe
    straight = psi <= 1e-9
    req = np.where(straight, g, np.maximum(g, np.maximum(a, b)))
    bad = (psi >= np.pi - 1e-6) | (~straight & ((a < -1e-12 * g) | (b < -1e-12 * g)))
    bad |= (np.abs(det) <= 1e-15) & ~straight
    bad |= ~allowed[j] | ~allowed[k]
    bad |= g < sep  # consecutive robot discs may not overlap
    return np.where(bad, np.inf, req)


def _make_curve(A: Shape, X: np.ndarray, need: float, D: float, sep: float,
                kind: str) -> _Curve:
    allowed = _allowed(A, X, need)
    req = _requirements(X, allowed, D, sep)
    seg = np.roll(X, -1, axis=0) - X
    return _Curve(X, allowed, req, float(np.hypot(*seg.T).sum()), kind, sep)


_DP_BUDGET = 3e7  # array cells the exact search may touch


def _greedy(cv: _Curve, Dp: float, exact: bool = True, at_most: int | None = None):
    """Fewest robots on the curve with every gap requirement < Dp.

    Returns (count, indices) or (None, None).  Greedy farthest jumps are
    optimal when every shorter jump is admissible too; the separation of the
    robots (no jump shorter than ``2r``) breaks that, so when there is a
    separation the exact breadth-first search :func:`_fewest_exact` is run
    too (within a size budget) and the better answer kept; with
    ``exact=False`` only when the greedy fails.  ``at_most`` caps the
    count the exact search looks for (a caller that only needs ``<= n``).
    """
    n, idx = _farthest(cv, Dp)
    # a lap of the curve needs at least length / Dp chords: no better then
    lap = max(3, math.ceil(cv.length / Dp))
    if cv.sep > 0 and (n is None or (exact and n > lap)):
        M, w = cv.req.shape
        steps = n - 1 if n is not None else M
        if at_most is not None:
            steps = min(steps, at_most)
            if n is not None and n <= at_most:
                return n, idx
        n2, idx2 = _fewest_exact(cv, Dp, steps)
        if n2 is not None and (n is None or n2 < n):
            return n2, idx2
    return n, idx


def _starts(cv: _Curve, adm: np.ndarray, max_starts: int):
    ok = np.flatnonzero(cv.allowed & adm.any(1))
    if len(ok) == 0:
        return ok
    k0 = ok[0]
    row = np.flatnonzero(adm[k0])
    span = int(row.max()) + 1 if len(row) else 1
    starts = ok[(ok >= k0) & (ok <= k0 + span)]
    if len(starts) > max_starts:
        starts = starts[np.linspace(0, len(starts) - 1, max_starts).astype(int)]
    return starts


def _fewest_exact(cv: _Curve, Dp: float, max_steps: int, max_starts: int = 48):
    """Fewest robots by breadth-first search over the curve samples.

    From each start, the set of samples reachable with ``k`` admissible
    jumps (none landing within ``sep`` of the start) is grown until the lap
    closes.  Returns (count, indices) or (None, None), also when the search
    would exceed ``_DP_BUDGET``.
    """
    M, w = cv.req.shape
    adm = cv.req < Dp
    starts = _starts(cv, adm, max_starts)
    S = len(starts)
    if S == 0:
        return None, None
    if float(S) * (M + 1) * w * max_steps > _DP_BUDGET:
        S = max(1, int(_DP_BUDGET / ((M + 1) * w * max_steps)))
        if float(S) * (M + 1) * w * max_steps > _DP_BUDGET:
            return None, None
        starts = starts[np.linspace(0, len(starts) - 1, S).astype(int)]
    q = np.arange(M + 1)
    glob = (starts[:, None] + q[None, :]) % M  # (S, M + 1) sample index of offset q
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
            path, pos = [], M
            for kk in range(k - 1, -1, -1):
                pos -= int(parents[kk][s, pos])
                path.append(pos)
            idx = (starts[s] + np.asarray(path[::-1])) % M
            return max(k, 1), idx
        if not reach.any():
            break
    return None, None


def _farthest(cv: _Curve, Dp: float, max_starts: int = 48):
    """Fewest robots on the curve with every gap requirement < Dp (greedy).

    Returns (count, indices) or (None, None).  Greedy farthest jumps from
    several starts, landing exactly on the start after one lap.  A jump
    never lands within ``sep`` of the start (but on it): the last robot
    could not be placed there without overlapping the first.
    """
    M, w = cv.req.shape
    adm = cv.req < Dp
    starts = _starts(cv, adm, max_starts)
    if len(starts) == 0:
        return None, None
    S = len(starts)
    pos = starts.astype(np.int64).copy()
    end = pos + M
    alive = np.ones(S, dtype=bool)
    closed = np.zeros(S, dtype=bool)
    count = np.ones(S, dtype=np.int64)
    dd = np.arange(1, w + 1)
    hist = [pos.copy()]
    rS = np.arange(S)
    for _ in range(M):
        rows = adm[pos % M]
        limit = end - pos
        can_close = (limit <= w) & rows[rS, np.clip(limit - 1, 0, w - 1)]
        closed |= alive & can_close
        alive &= ~can_close
        valid = rows & (dd[None, :] < limit[:, None])
        if cv.sep > 0:
            land = cv.X[(pos[:, None] + dd[None, :]) % M] - cv.X[starts % M][:, None, :]
            valid &= np.hypot(land[..., 0], land[..., 1]) >= cv.sep
        anyv = valid.any(1)
        alive &= anyv
        if not alive.any():
            break
        far = w - np.argmax(valid[:, ::-1], axis=1)
        pos = np.where(alive, pos + far, pos)
        count += alive
        hist.append(pos.copy())
    if not closed.any():
        return None, None
    cnt = np.where(closed, count, np.iinfo(np.int64).max)
    best = int(np.argmin(cnt))
    n = int(cnt[best])
    idx = np.array([h[best] for h in hist[:n]]) % M
    return n, idx


def _spread(cv: _Curve, n: int, D: float):
    """n robots on the curve with the largest requirement as small as possible."""
    n0, idx = _greedy(cv, D, at_most=n)
    if n0 is None or n0 > n:
        return None
    lo, hi = 0.0, D
    best = idx
    finite = cv.req[np.isfinite(cv.req)]
    lo = float(finite.min()) if len(finite) else 0.0
    for _ in range(16):
        mid = 0.5 * (lo + hi)
        c, ix = _greedy(cv, mid, exact=False, at_most=n)
        if c is not None and c <= n:
            hi, best = mid, ix
        else:
            lo = mid
        if hi - lo <= 1e-4 * D:
            break
    idx = list(best)
    M, w = cv.req.shape
    while len(idx) < n:  # split the gap that needs most at its best point
        need = [_jump(cv, idx[i], idx[(i + 1) % len(idx)]) for i in range(len(idx))]
        order = np.argsort(need)[::-1]
        done = False
        for i in order:
            a, b = idx[i], idx[(i + 1) % len(idx)]
            span = (b - a) % M or M
            cands = [(a + s) % M for s in range(1, span)]
            scored = [(max(_jump(cv, a, m), _jump(cv, m, b)), m) for m in cands]
            scored = [t for t in scored if np.isfinite(t[0]) and t[0] < D]
            if scored:
                idx.insert(i + 1, min(scored)[1])
                done = True
                break
        if not done:
            return None
    return np.asarray(idx)


def _jump(cv: _Curve, a: int, b: int) -> float:
    M, w = cv.req.shape
    d = (b - a) % M
    if d == 0 or d > w:
        return np.inf
    return float(cv.req[a, d - 1])


# ----------------------------------------------------------------------------- strategies


def _subset(A: Shape, subset) -> np.ndarray:
    """The convex subset B, resolved and checked exactly as check_capture does."""
    from .capture import _resolve_subset

    return _resolve_subset(A, subset)


def _perimeter(P: np.ndarray) -> float:
    return float(np.hypot(*(np.roll(P, -1, axis=0) - P).T).sum())


def _family_bound(B: np.ndarray, r: float, D: float) -> int:
    L = _perimeter(B) + 2 * math.pi * r
    return max(3, int(math.floor(L / D - 3.0)) + 1)


def _separation(r: float) -> float:
    """The distance kept between consecutive robot centers: 2r and a hair."""
    return 2.0 * r * (1.0 + _SAFETY)


def _circle_n_max(R: float, sep: float) -> int | float:
    """Largest n with chord 2 R sin(pi / n) >= sep (inf when sep = 0)."""
    if sep <= 0:
        return math.inf
    if sep > 2 * R:
        return 0
    n = max(1, int(math.floor(math.pi / math.asin(min(1.0, sep / (2 * R))))))
    while n > 1 and 2 * R * math.sin(math.pi / n) < sep:
        n -= 1
    while 2 * R * math.sin(math.pi / (n + 1)) >= sep:
        n += 1
    return n


def _overlapping_pair(P: np.ndarray, r: float, tol: Tolerance, scale: float):
    """A pair (i, j) of robot centers closer than 2r (beyond tolerance), or None."""
    if r <= 0 or len(P) < 2:
        return None
    lim = 2 * r - tol.margin(scale)
    if len(P) <= 256:
        d = np.hypot(P[:, None, 0] - P[None, :, 0], P[:, None, 1] - P[None, :, 1])
        np.fill_diagonal(d, np.inf)
        bad = np.argwhere(d < lim)
        return None if len(bad) == 0 else (int(bad[0, 0]), int(bad[0, 1]))
    from scipy.spatial import cKDTree

    pairs = cKDTree(P).query_pairs(max(lim, 0.0), output_type="ndarray")
    if len(pairs):
        dist = np.hypot(*(P[pairs[:, 0]] - P[pairs[:, 1]]).T)
        bad = pairs[dist < lim]
        if len(bad):
            return int(bad[0, 0]), int(bad[0, 1])
    return None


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


def _enclosing_circle(A, B, r, c, D, delta, n):
    center, RA = min_enclosing_circle(np.concatenate([A.exterior, B]))
    R = RA + r + c + delta
    n_min = _circle_n(R, D)
    if n is None:
        n = n_min
    if n < n_min:
        raise InfeasibleError(
            f"n={n} robots are too few for strategy 'enclosing-circle': "
            f"the smallest feasible n is {n_min}"
        )
    n_max = _circle_n_max(R, _separation(r))
    if n_min > n_max:
        raise InfeasibleError(
            f"strategy 'enclosing-circle' cannot place robots of radius {r:g}: its "
            f"{n_min} robots would overlap (their spacing {2 * R * math.sin(math.pi / n_min):.6g}"
            f" is below 2r = {2 * r:.6g})"
        )
    if n > n_max:
        raise InfeasibleError(
            f"n={n} robots are too many for strategy 'enclosing-circle': robots of "
            f"radius {r:g} would overlap; at most {n_max} fit on its circle"
        )
    a = 2 * math.pi * np.arange(n) / n
    robots = center + R * np.c_[np.cos(a), np.sin(a)]
    curve = _circle_curve(center, R, D / _SAMPLES_PER_GAP)
    return robots, n_min, curve


def _curve_family(A, B, r, c, D, delta, kind):
    """Curves of one strategy, smallest first (generator)."""
    h = D / _SAMPLES_PER_GAP
    base = r + c + delta
    ext = A.exterior
    if kind == "subset-circle":
        center, RB = min_enclosing_circle(B)
        far = float(np.hypot(*(ext - center).T).max()) + r + c + delta
        radii = [RB + base] if A.is_convex else list(
            RB + base + (far - RB - base) * np.linspace(0, 1, 9) ** 2)
        for R in radii:
            yield _circle_curve(center, R, h)
    elif kind == "hull":
        import shapely

        if A.is_convex:
            yield _offset_curve(B, base, h)
            return
        far = float(shapely.hausdorff_distance(shapely.Polygon(B), A.geometry)) * 1.01
        for t in np.linspace(0, 1, 9) ** 2:
            yield _offset_curve(B, base + t * far, h)
    elif kind == "ahull":
        yield _offset_curve(convex_hull(ext), base, h)


def _on_curves(A, B, r, c, D, delta, n, kind, first_only=True):
    """(robots, n_min, curve) for the best curve of a strategy family."""
    Deff = D * (1 - _SAFETY)
    best = None
    for X in _curve_family(A, B, r, c, D, delta, kind):
        cv = _make_curve(A, X, r + c + 1e-9 * D, Deff, _separation(r), kind)
        cnt, _ = _greedy(cv, Deff)
        if cnt is None:
            continue
        cnt = max(cnt, 3)
        if best is None or cnt < best[0]:
            best = (cnt, cv)
        if first_only:
            break
    return best


def _finish(A, B, r, tol, robots, strategy, bound, W, c, curve) -> Formation:
    pair = _overlapping_pair(robots, r, tol, W + 2 * r)
    if pair is not None:
        i, j = pair
        raise InfeasibleError(
            f"strategy {strategy!r} built a formation whose robots {i} and {j} overlap "
            f"(centers {np.hypot(*(robots[i] - robots[j])):.6g} apart, below 2r = {2 * r:.6g})"
        )
    res = check_capture(A, robots, r, subset=B, tolerance=tol)
    if not res:
        raise InfeasibleError(
            f"strategy {strategy!r} built a formation that fails the capture "
            f"check ({res.reason}: {res.detail}); try another strategy or n"
        )
    return Formation(
        robots=robots, radius=r, subset=B, strategy=strategy, capture=res,
        n_min_bound=int(bound), width=W, clearance=c, curve=curve,
    )


def formation(shape, radius, *, strategy: str = "fewest", n: int | None = None,
              clearance: float = 0.0, subset=None, tolerance=None) -> Formation:
    """Place robots that capture an object.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    radius : float
        Robot radius ``r >= 0``.
    strategy : {"fewest", "enclosing-circle", "subset-circle", "hull"}
        The placement (see the module docstring).
    n : int, optional
        Number of robots.  Default: the fewest the strategy finds.  At most
        as many as fit, ``2r`` apart, on the strategy's curves.  With more
        than needed, the robots are spread so that the largest gap (more
        precisely, the largest gap requirement) is as small as the strategy
        can make it, i.e. the smallest margin ``W + 2r - gap`` is large.
    clearance : float
        Extra distance between every robot disc and ``A``.
    subset : (k, 2) array_like, optional
        Convex subset ``B`` of ``A``.  Default: ``A`` when convex, else
        ``corral.subsets.convex_subset(shape, "best")``.
    tolerance : Tolerance or float, optional
        Passed to :func:`~corral.capture.check_capture`.

    Returns
    -------
    Formation
        Robots in CCW order that pass :func:`~corral.capture.check_capture`,
        every two centers at least ``2r`` apart (the discs may touch).

    Raises
    ------
    InfeasibleError
        ``n`` is smaller than the smallest ``n`` the strategy can realize
        (the message names it), ``n`` robots do not fit without overlapping
        one another, or no placement is found.
    InvalidParameterError
        Bad radius, strategy, n, clearance or subset.

    Examples
    --------
    >>> f = formation([[0, 0], [1, 0], [1, 1], [0, 1]], 0.1,
    ...               strategy="enclosing-circle")
    >>> f.n, bool(f.capture)
    (4, True)
    >>> formation([[0, 0], [1, 0], [1, 1], [0, 1]], 0.1, n=3,
    ...           strategy="enclosing-circle")
    Traceback (most recent call last):
    ...
    corral.errors.InfeasibleError: n=3 robots are too few for strategy 'enclosing-circle': the smallest feasible n is 4
    """
    A = as_shape(shape)
    r = as_radius(radius)
    c = as_radius(clearance, name="clearance")
    tol: Tolerance = as_tolerance(tolerance)
    if strategy not in STRATEGIES:
        raise InvalidParameterError(
            f"strategy must be one of {', '.join(map(repr, STRATEGIES))}; got {strategy!r}"
        )
    if n is not None:
        if isinstance(n, bool) or not float(n).is_integer() or int(n) < 3:
            raise InvalidParameterError(f"n must be an integer >= 3, got {n!r}")
        n = int(n)
    B = _subset(A, subset)
    W = float(width(B).value)
    D = W + 2 * r
    if not D > 0:
        raise InvalidParameterError("the subset has zero width and radius is 0")
    delta = 1e-3 * D
    bound = _family_bound(B, r, D)

    if strategy == "enclosing-circle":
        robots, n_min, curve = _enclosing_circle(A, B, r, c, D * (1 - _SAFETY), delta, n)
        return _finish(A, B, r, tol, robots, strategy, max(bound, n_min), W, c, curve)

    kinds = {"subset-circle": ["subset-circle"], "hull": ["hull"],
             "fewest": ["hull", "ahull", "subset-circle"]}[strategy]
    cands = []
    for kind in kinds:
        got = _on_curves(A, B, r, c, D, delta, n, kind, first_only=(strategy != "fewest"))
        if got is not None:
            cands.append(got)
    Deff = D * (1 - _SAFETY)
    if strategy == "fewest":
        center, RA = min_enclosing_circle(np.concatenate([A.exterior, B]))
        R_circ = RA + r + c + delta
        n_circ = _circle_n(R_circ, Deff)
        n_circ_max = _circle_n_max(R_circ, _separation(r))
        if n_circ > n_circ_max or (n is not None and n > n_circ_max):
            n_circ = None  # its robots would overlap
    else:
        n_circ = None
    if not cands and n_circ is None:
        raise InfeasibleError(f"strategy {strategy!r} found no placement of robots")
    n_best = min([cv[0] for cv in cands] + ([n_circ] if n_circ is not None else []))
    if n is not None and n < n_best:
        raise InfeasibleError(
            f"n={n} robots are too few for strategy {strategy!r}: "
            f"the smallest feasible n is {n_best}"
        )
    target = n_best if n is None else n
    # the curve that realizes n_best (first such); circles equal-spaced
    for cnt, cv in sorted(cands, key=lambda t: t[0]):
        if cnt > target:
            continue
        idx = _spread(cv, target, Deff)
        if idx is None:
            continue
        robots = cv.X[np.sort(idx)]
        try:
            return _finish(A, B, r, tol, robots, strategy, bound, W, c, cv.X)
        except InfeasibleError:
            continue
    if n_circ is not None and target >= n_circ:
        robots, _, curve = _enclosing_circle(A, B, r, c, Deff, delta, target)
        return _finish(A, B, r, tol, robots, strategy, bound, W, c, curve)
    raise InfeasibleError(
        f"strategy {strategy!r} found no placement of {target} robots of radius {r:g} "
        f"that capture the object with every two robots at least 2r apart"
        + ("; try fewer robots" if n is not None and n > n_best else "")
    )
