"""Convex hull, the diameter function d(theta) and the width W.

Definition 1 of Sudsang [1]_: for an angle ``theta`` the *parallel envelope*
is the pair of closest parallel lines at angle ``theta`` to the x-axis that
hold the object between them; ``d(theta)`` is their distance.  Definition 2:
the *width* ``W`` is the minimum of ``d``.  Both depend only on the convex hull
of the object, so the functions here take any finite point set.

The width of a convex polygon is attained with one supporting line flush with
a hull edge, so rotating calipers over the hull give it exactly: for every
edge, the farthest hull vertex from its line; the smallest of those.

How it is computed
------------------
Everything is vectorized numpy: ``O(n log n)`` when the hull is large,
``O(n)`` when it is small, and no sorting when the input is an ordered ring
whose vertices are (nearly all) on the hull.

1. *Interior filter*, a finer Akl--Toussaint heuristic [2]_.  The hull of a
   strided sample plus the 4 extreme points (the Akl--Toussaint
   quadrilateral) lies inside the hull.  A table of one y-interval per
   x-column, strictly inside it, drops every point that cannot be a hull
   vertex with a handful of array operations per point.  Skipped when most
   of the sample is on the sample hull (points on a circle): it would drop
   almost nothing.
2. *Monotone chains* (Andrew [3]_).  The survivors are split by the line
   through the smallest and largest points by (x, y), and each side is put
   in x order: not sorted at all when it already is (one side of a convex
   ring, up to rotation and reversal), by an adaptive merge sort when nearly
   so.  Every vertex that does not turn the right way lies on or beyond a
   chord between two other points, so all of them go at once, repeatedly;
   after the first pass only the neighbours of dropped vertices are checked.
   A stretch that a far point cuts off is cut by bisection in one pass; if
   the passes still cost more than a sequential scan would, the scan ends it.
3. *Rotating calipers* (Toussaint [4]_), vectorized: the antipodal vertex of
   every edge is where the unwrapped edge angles pass the edge's own plus
   pi, found by one merge of the two sorted angle lists; an exact search
   and the neighbours settle the few within rounding of a tie.  The width
   of the narrowest edge is then computed from the exact (integer) cross
   product and length, rounded once.

Coordinates are not translated: a difference of two floats is off by one
rounding of itself, and every predicate here is a product of such
differences, so offsets of ``1e9`` cost no accuracy.  They are scaled by a
power of two to a largest magnitude near ``2**500``, which is exact and keeps
those products from underflowing however thin the set.  Hull vertices,
``Width.edge`` and ``Width.vertex`` are input points, bit for bit (unless
magnitudes beyond ``2**510`` force scaling down: coordinates below about
``2**-1000`` may then lose bits).

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
.. [2] S. G. Akl and G. T. Toussaint, "A fast convex hull algorithm",
   Information Processing Letters 7(5), 1978.
.. [3] A. M. Andrew, "Another efficient algorithm for convex hulls in two
   dimensions", Information Processing Letters 9(5), 1979.
.. [4] G. T. Toussaint, "Solving geometric problems with the rotating
   calipers", IEEE MELECON 1983.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._checks import freeze
from .errors import InvalidParameterError, InvalidShapeError
from .shapes import Shape, as_points

__all__ = ["Width", "convex_hull", "diameter_function", "width"]

_TWO_PI = 2.0 * np.pi

# -- internal constants: tuning (speed only) and rounding bounds -------------

#: Relative margin covering the rounding of the interior filter's lookup
#: (a few float operations, each off by half an ulp), so that it only drops
#: points that are strictly inside the sample hull.
_FILTER_ROUNDING = 16.0 * np.finfo(np.float64).eps
#: Inputs with fewer points go straight to the monotone chains.
_FILTER_MIN_POINTS = 4096
#: Number of x-columns of the interior filter's table.
_FILTER_COLUMNS = 4096
#: Points per block of the filter's lookup (its temporaries stay in cache).
_FILTER_BLOCK = 1 << 14
#: Sample size of the interior filter: this many times sqrt(n).
_FILTER_SAMPLE_FACTOR = 8.0
#: The filter is skipped when more than this fraction of the sample lies on
#: the sample hull (it would drop almost nothing).
_FILTER_MAX_HULL_FRACTION = 0.75
#: A side of the hull whose x-order has fewer than 1/this descents is
#: nearly sorted (an ordered ring) and gets the adaptive stable sort.
_NEARLY_SORTED = 16
#: Hulls with more vertices find their antipodal vertices by a merge.
_SEARCH_MERGE_MIN = 4096
#: Bound on the rounding of an unwrapped edge angle in [0, 4 pi) (a few
#: operations on values below 4 pi): closer angles may be misordered.
_ANGLE_ROUNDING = 64 * np.finfo(np.float64).eps * 4 * np.pi
#: Cost of one vectorized peeling pass over m points, in points of the
#: sequential scan: about _PEEL_ROUND_COST + m * _PEEL_POINT_COST.  Passes
#: may cost _PEEL_WORK_FACTOR scans of the chain before the scan takes over.
_PEEL_ROUND_COST = 10.0
_PEEL_POINT_COST = 1.0 / 40.0
_PEEL_WORK_FACTOR = 1.0
#: Peeling gallops when at most this many vertices are bad on a chain at
#: least this long.
_GALLOP_MAX_BAD = 32
_GALLOP_MIN_CHAIN = 4096
#: After a pass that dropped fewer than 1/this of the chain, the next pass
#: checks only the neighbours of the dropped vertices.
_PEEL_LOCAL = 8
#: Hulls with at most this many vertices are measured against every vertex.
_PAIRWISE_HULL = 16
#: Coordinates are scaled by a power of two to a largest magnitude in
#: [2**(_MAGNITUDE_EXPONENT - 1), 2**_MAX_EXPONENT): products of two
#: differences then neither overflow (below 2**1023) nor, unless the points
#: nearly coincide, underflow.
_MAGNITUDE_EXPONENT = 500
_MAX_EXPONENT = 510
#: Squared lengths below this may have lost bits to underflow.
_TINY_SQUARE = 2.0**-900
#: diameter_function projects every hull vertex when hull size times the
#: number of angles is at most this, in blocks of this many products.
_PROJECTION_BLOCK = 4_000_000


@dataclass(frozen=True)
class Width:
    """The width of an object and where it is attained.

    Attributes
    ----------
    value : float
        The width ``W = min d(theta)``.
    angle : float
        Direction of the two supporting lines, in ``[0, pi)``;
        ``diameter_function(shape, angle) == value``.
    edge : (2, 2) float array
        Endpoints of the hull edge lying on one supporting line.
    vertex : (2,) float array
        The hull vertex on the other supporting line.

    The arrays are read-only.
    """

    value: float
    angle: float
    edge: np.ndarray
    vertex: np.ndarray

    def __post_init__(self) -> None:
        freeze(self)

    def __float__(self) -> float:
        return float(self.value)

    @property
    def lines(self) -> np.ndarray:
        """The two supporting lines as ``[[point, direction], [point, direction]]``."""
        u = np.array([np.cos(self.angle), np.sin(self.angle)])
        return np.array([[self.edge[0], u], [self.vertex, u]])

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "value": float(self.value),
            "angle": float(self.angle),
            "edge": np.asarray(self.edge).tolist(),
            "vertex": np.asarray(self.vertex).tolist(),
        }


# -- input ------------------------------------------------------------------


def _columns(obj, name: str) -> tuple[np.ndarray, np.ndarray]:
    """x and y columns as contiguous float64 copies, not yet checked finite.

    Float64 ``(n, 2)`` arrays, Shapes and shapely geometries are taken
    directly; anything else goes through :func:`corral.shapes.as_points`.
    """
    arr = None
    if isinstance(obj, np.ndarray):
        if obj.dtype == np.float64 and obj.ndim == 2 and obj.shape[1] == 2 and len(obj):
            arr = obj
    elif isinstance(obj, Shape):
        arr = obj.exterior
    elif not isinstance(obj, (list, tuple, dict)):
        import shapely

        if isinstance(obj, shapely.geometry.base.BaseGeometry) and not obj.is_empty:
            arr = shapely.get_coordinates(obj)
            arr = arr if len(arr) else None
    if arr is None:
        arr = as_points(obj, name=name)
    return np.array(arr[:, 0]), np.array(arr[:, 1])  # copies: scaled in place


def _prepared(obj, name: str) -> tuple[np.ndarray, np.ndarray, int, list[int]]:
    """Validated columns scaled by ``2**shift``, ``shift``, and the indices of
    the extreme points ``[xmin, xmax, ymin, ymax]``.

    The extremes double as the finiteness check (a NaN or an infinity is
    always among them); on failure :func:`corral.shapes.as_points` raises
    the error, with the row.  The power of two brings the largest magnitude
    up to ``2**_MAGNITUDE_EXPONENT``, which is exact and keeps products of
    two differences from underflowing however thin the set, or down from
    beyond ``2**_MAX_EXPONENT``, where they would overflow (coordinates
    below about ``2**-1000`` in magnitude may then lose bits).
    """
    x, y = _columns(obj, name)
    extremes = [int(np.argmin(x)), int(np.argmax(x)), int(np.argmin(y)), int(np.argmax(y))]
    lo_x, hi_x = float(x[extremes[0]]), float(x[extremes[1]])
    lo_y, hi_y = float(y[extremes[2]]), float(y[extremes[3]])
    if not all(map(math.isfinite, (lo_x, hi_x, lo_y, hi_y))):
        as_points(obj, name=name)  # raises, naming the first bad row
        raise InvalidShapeError(f"{name} must be finite")  # pragma: no cover
    m = max(-lo_x, hi_x, -lo_y, hi_y)
    e = math.frexp(m)[1]  # m < 2**e
    shift = _MAGNITUDE_EXPONENT - e if m and not _MAGNITUDE_EXPONENT <= e <= _MAX_EXPONENT else 0
    _scale(x, shift)
    _scale(y, shift)
    return x, y, shift, extremes


def _scale(a, shift: int):
    """``a * 2**shift`` (in place for arrays); exact unless it underflows."""
    while shift:
        step = max(-1000, min(1000, shift))
        a *= 2.0**step
        shift -= step
    return a


# -- convex hull --------------------------------------------------------------


def _lexmin(x: np.ndarray, y: np.ndarray) -> int:
    """Index of the smallest point by (x, y)."""
    ties = np.flatnonzero(x == x[int(np.argmin(x))])
    return int(ties[np.argmin(y[ties])])


def _lexmax(x: np.ndarray, y: np.ndarray) -> int:
    """Index of the largest point by (x, y)."""
    ties = np.flatnonzero(x == x[int(np.argmax(x))])
    return int(ties[np.argmax(y[ties])])


def _ring_edges(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Edge vectors of the closed ring: edge i goes from vertex i to i + 1."""
    ex = np.empty_like(x)
    ey = np.empty_like(y)
    np.subtract(x[1:], x[:-1], out=ex[:-1])
    np.subtract(y[1:], y[:-1], out=ey[:-1])
    ex[-1] = x[0] - x[-1]
    ey[-1] = y[0] - y[-1]
    return ex, ey


def _orientation(ax, ay, bx, by, cx, cy):
    """The orientation ``(b - a) x (c - a)`` of points given as columns (arrays
    of one shape, or scalars for ``a`` and ``b``), with two temporaries.

    Every vectorized turn test of this module goes through it (the scalar
    loop of :func:`_scan` spells it out: a call per point would double its
    time).  Positive when ``a -> b -> c`` turns left.

    >>> float(_orientation(0.0, 0.0, 1.0, 0.0, np.array(0.0), np.array(1.0)))
    1.0
    """
    d = cy - ay
    t = bx - ax
    d *= t
    if type(t) is np.ndarray and t.shape == d.shape:
        np.subtract(cx, ax, out=t)  # reused: fresh memory costs page faults
    else:
        t = cx - ax
    t *= by - ay
    d -= t
    return d


def _scan(x: np.ndarray, y: np.ndarray, sign: float) -> tuple[np.ndarray, np.ndarray]:
    """Andrew's sequential chain of x-sorted points, in plain Python: O(n)."""
    hx: list[float] = []
    hy: list[float] = []
    for px, py in zip(x.tolist(), y.tolist()):
        while len(hx) >= 2:
            ax, ay = hx[-2], hy[-2]
            if sign * ((hx[-1] - ax) * (py - ay) - (hy[-1] - ay) * (px - ax)) > 0:
                break
            hx.pop()
            hy.pop()
        hx.append(px)
        hy.append(py)
    return np.array(hx), np.array(hy)


def _peel(x: np.ndarray, y: np.ndarray, sign: float) -> tuple[np.ndarray, np.ndarray]:
    """Lower (sign=+1) or upper (sign=-1) chain of x-sorted distinct points.

    A vertex that does not turn the right way lies on or beyond the chord
    between its two neighbours, which are input points on either side of it
    in x, so it is not a hull vertex; with distinct points all of them can go
    at once.  Repeat until none is left; after a pass that dropped few, only
    the neighbours of the dropped ones can have changed, so only they are
    checked.  When few are bad on a long chain, each usually ends a convex
    stretch that a far point cuts off one vertex per pass: :func:`_gallop`
    cuts the whole stretch.  If the passes cost more than a sequential scan
    would, the scan finishes.
    """
    budget = _PEEL_WORK_FACTOR * len(x)
    dirty = None  # positions to check; None: all
    while len(x) > 2:
        m = len(x)
        if dirty is None:
            turn = _orientation(x[:-2], y[:-2], x[1:-1], y[1:-1], x[2:], y[2:])
            bad = np.flatnonzero(turn <= 0 if sign > 0 else turn >= 0)
            bad += 1
            del turn
        else:
            bad = dirty[_turns_wrong(x, y, dirty - 1, dirty, dirty + 1, sign)]
        if not len(bad):
            break
        budget -= _PEEL_ROUND_COST + _PEEL_POINT_COST * m
        if budget < 0:
            return _scan(x, y, sign)
        keep = np.ones(m, dtype=bool)
        if len(bad) <= _GALLOP_MAX_BAD and m >= _GALLOP_MIN_CHAIN:
            removed = _gallop(x, y, bad, sign, keep)
        else:
            keep[bad] = False
            removed = bad
        x, y = x[keep], y[keep]
        dirty = None
        if len(removed) * _PEEL_LOCAL < m:
            # the kept neighbours of each dropped vertex, in the new chain
            after = removed - np.arange(len(removed))
            dirty = np.unique(np.concatenate([after - 1, after]))
            dirty = dirty[(dirty >= 1) & (dirty <= len(x) - 2)]
    return x, y


def _turns_wrong(x, y, a, b, c, sign: float) -> np.ndarray:
    """Whether the chain fails to turn the right way at ``b`` (indices or index arrays)."""
    turn = _orientation(x[a], y[a], x[b], y[b], x[c], y[c])
    return turn <= 0 if sign > 0 else turn >= 0


def _gallop(x, y, bad: np.ndarray, sign: float, keep: np.ndarray) -> np.ndarray:
    """Clear ``keep`` for each bad vertex of a chain and the stretches next
    to it that the same neighbour cuts off; return the cleared positions.

    Between bad vertices the chain turns the right way, so along it the
    lines of successive edges turn monotonically: the vertices ``k`` with
    ``turn(k - 1, k, c) <= 0`` for the right neighbour ``c`` of a bad vertex
    form one stretch ending at it, found by bisection; likewise on the right
    for its left neighbour.  Each vertex dropped is checked once more,
    vectorized, so the result holds whatever the rounding.
    """
    m = len(x)
    bounds = [0, *bad.tolist(), m - 1]
    for t in range(1, len(bounds) - 1):
        b = bounds[t]
        # left: the first k after the previous bad vertex that b + 1 cuts off
        lo, hi = bounds[t - 1] + 1, b
        while lo < hi:
            mid = (lo + hi) // 2
            if _turns_wrong(x, y, mid - 1, mid, b + 1, sign):
                hi = mid
            else:
                lo = mid + 1
        left = np.arange(lo, b + 1)
        keep[left[_turns_wrong(x, y, left - 1, left, b + 1, sign)]] = False
        # right: the last k before the next bad vertex that b - 1 cuts off
        lo, hi = b, bounds[t + 1] - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if _turns_wrong(x, y, b - 1, mid, mid + 1, sign):
                lo = mid
            else:
                hi = mid - 1
        right = np.arange(b, lo + 1)
        keep[right[_turns_wrong(x, y, b - 1, right, right + 1, sign)]] = False
    return np.flatnonzero(~keep)


def _x_order(x: np.ndarray, idx: np.ndarray):
    """``idx`` ordered by x (ties unordered), and ``x[order]`` when at hand.

    An ordered convex ring lists one side of its hull as a cyclic run of
    indices, sorted in x up to a rotation and a reversal: undo those first;
    then skip the sort, or use the adaptive stable one, when it is (nearly)
    in order already.
    """
    if len(idx) < 2:
        return idx, None
    gaps = np.diff(idx)
    k = int(np.argmax(gaps))
    if gaps[k] > 1 and gaps[k] > idx[0] + len(x) - idx[-1]:
        idx = np.concatenate([idx[k + 1 :], idx[: k + 1]])
    xs = x[idx]
    step = xs[1:] < xs[:-1]
    down = int(np.count_nonzero(step))
    if down == 0:
        return idx, xs
    if down == len(idx) - 1 - int(np.count_nonzero(np.equal(xs[1:], xs[:-1], out=step))):
        return idx[::-1], xs[::-1]
    kind = "stable" if down * _NEARLY_SORTED < len(idx) else None
    return idx[np.argsort(xs, kind=kind)], None


def _side_chain(x, y, idx, first, last) -> tuple[np.ndarray, np.ndarray]:
    """The points ``idx`` sorted by (x, y), distinct, between two end points."""
    order, xs = _x_order(x, idx)
    m = len(order)
    cx, cy = np.empty(m + 2), np.empty(m + 2)
    cx[0], cy[0], cx[-1], cy[-1] = x[first], y[first], x[last], y[last]
    if xs is None:
        np.take(x, order, out=cx[1:-1])
    else:
        cx[1:-1] = xs
    np.take(y, order, out=cy[1:-1])
    inner = cx[1:-1]
    ties = np.flatnonzero(inner[1:] == inner[:-1])
    if len(ties):  # sort equal-x runs by y, then drop repeated points
        mark = np.zeros(m, dtype=bool)
        mark[ties] = True
        mark[ties + 1] = True
        pos = np.flatnonzero(mark)
        sub = order[pos]
        order = order.copy()
        order[pos] = sub[np.lexsort((y[sub], x[sub]))]
        np.take(x, order, out=cx[1:-1])
        np.take(y, order, out=cy[1:-1])
        repeated = (cx[2:-1] == cx[1:-2]) & (cy[2:-1] == cy[1:-2])
        if repeated.any():
            keep = np.ones(m + 2, dtype=bool)
            keep[2:-1] = ~repeated
            cx, cy = cx[keep], cy[keep]
    return cx, cy


def _chains(x: np.ndarray, y: np.ndarray):
    """Lower and upper hull chains ``((lx, ly), (ux, uy))``.

    Both run from the smallest point L to the largest R by (x, y); the points
    strictly below (above) the line LR feed the lower (upper) chain.  Points
    on the line are never strict hull vertices.  For one distinct point both
    chains are ``[L, L]``; for collinear points both are ``[L, R]``.
    """
    first, last = _lexmin(x, y), _lexmax(x, y)
    xl, yl, xr, yr = x[first], y[first], x[last], y[last]
    side = _orientation(xl, yl, xr, yr, x, y)
    below = np.flatnonzero(side < 0)
    above = np.flatnonzero(side > 0)
    lower = _peel(*_side_chain(x, y, below, first, last), 1.0)
    upper = _peel(*_side_chain(x, y, above, first, last), -1.0)
    return lower, upper


def _interior_filter(x: np.ndarray, y: np.ndarray, extremes: list[int]):
    """Indices of the points not strictly inside a sample hull, or None.

    The sample hull (a strided sample plus the extreme points of
    ``extremes``, the Akl--Toussaint quadrilateral) lies inside the hull, so
    no point strictly inside it is a hull vertex.  Its inside is tabulated
    per x-column: for column k the lower chain is convex and the upper
    concave, so their extremes over the column (widened by a rounding
    margin) sit at its ends, and ``lo[k] < y < hi[k]`` is strictly inside.
    """
    n = len(x)
    step = max(1, int(n / (_FILTER_SAMPLE_FACTOR * math.sqrt(n))))
    pick = np.concatenate([np.arange(0, n, step), extremes])
    (lx, ly), (ux, uy) = _chains(x[pick], y[pick])
    h = len(lx) + len(ux) - 2
    if h < 3 or h > _FILTER_MAX_HULL_FRACTION * len(pick):
        return None
    xmin, xmax = float(x[extremes[0]]), float(x[extremes[1]])
    span = xmax - xmin
    # strictly increasing abscissae: drop the vertical end edges
    if lx[-1] == lx[-2]:
        lx, ly = lx[:-1], ly[:-1]
    if ux[0] == ux[1]:
        ux, uy = ux[1:], uy[1:]
    k = _FILTER_COLUMNS
    grid = xmin + np.arange(k + 1) * (span / k)
    mx = _FILTER_ROUNDING * (max(abs(xmin), abs(xmax)) + span)
    left, right = grid[:-1] - mx, grid[1:] + mx
    lo = np.maximum(np.interp(left, lx, ly), np.interp(right, lx, ly))
    hi = np.minimum(np.interp(left, ux, uy), np.interp(right, ux, uy))
    ylo, yhi = float(ly.min()), float(uy.max())
    my = _FILTER_ROUNDING * (max(abs(ylo), abs(yhi)) + (yhi - ylo))
    lo = np.append(lo + my, np.inf)  # column k holds only x == xmax: keep
    hi = np.append(hi - my, -np.inf)
    return _outside_columns(x, y, xmin, k / span, lo, hi)


def _outside_columns(x, y, x0: float, per_unit: float, lo, hi) -> np.ndarray:
    """Indices of the points with ``not lo[c] < y < hi[c]`` for their column
    ``c = int((x - x0) * per_unit)``; in cache-sized blocks.

    ``0 <= c <= k`` for ``x0 <= x <= x0 + k / per_unit``: rounding is
    monotone, so ``x - x0`` never exceeds the span it was scaled by.
    """
    n = len(x)
    size = min(n, _FILTER_BLOCK)
    t = np.empty(size)
    col = np.empty(size, dtype=np.intp)
    out = np.empty(size, dtype=bool)
    tmp = np.empty(size, dtype=bool)
    parts = []
    for start in range(0, n, size):
        stop = min(start + size, n)
        m = stop - start
        xs, ys, ts, cs, os, ps = x[start:stop], y[start:stop], t[:m], col[:m], out[:m], tmp[:m]
        np.subtract(xs, x0, out=ts)
        ts *= per_unit
        np.copyto(cs, ts, casting="unsafe")  # truncation: ts >= 0
        lo.take(cs, out=ts)
        np.less_equal(ys, ts, out=os)
        hi.take(cs, out=ts)
        np.greater_equal(ys, ts, out=ps)
        os |= ps
        keep = np.flatnonzero(os)
        keep += start
        parts.append(keep)
    return np.concatenate(parts)


def _hull_xy(x: np.ndarray, y: np.ndarray, extremes: list[int]) -> tuple[np.ndarray, np.ndarray]:
    """Strictly convex CCW hull of finite points as columns; 1 or 2 vertices
    for degenerate input.  The vertices are input points.  ``extremes`` are
    the indices of the points of smallest and largest x, then y."""
    if len(x) >= _FILTER_MIN_POINTS:
        keep = _interior_filter(x, y, extremes)
        if keep is not None:
            x, y = x[keep], y[keep]
    (lx, ly), (ux, uy) = _chains(x, y)
    if lx[0] == lx[-1] and ly[0] == ly[-1]:
        return lx[:1], ly[:1]
    return np.concatenate([lx, ux[-2:0:-1]]), np.concatenate([ly, uy[-2:0:-1]])


def convex_hull(points) -> np.ndarray:
    """Vertices of the convex hull, counter-clockwise, strictly convex.

    Parameters
    ----------
    points : (n, 2) array_like, shapely geometry or Shape
        Any finite point set.

    Returns
    -------
    (h, 2) float64 array
        Hull vertices without collinear ones, starting at the smallest by
        ``(x, y)``; ``h`` is 1 or 2 for degenerate input (all points equal,
        or all collinear).  The vertices are input points.

    Examples
    --------
    >>> convex_hull([[0, 0], [2, 0], [1, 1], [2, 2], [0, 2], [1, 0]]).tolist()
    [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
    """
    x, y, shift, extremes = _prepared(points, "points")
    hx, hy = _hull_xy(x, y, extremes)
    start = _lexmin(hx, hy)
    return _scale(np.column_stack([np.roll(hx, -start), np.roll(hy, -start)]), -shift)


# -- rotating calipers -----------------------------------------------------------


def _edge_angles(ex: np.ndarray, ey: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """Non-decreasing unwrapped direction angles of the hull edges, from 0."""
    a = np.arctan2(ey, ex, out=out)
    a -= a[0]
    np.add(a, _TWO_PI, out=a, where=a < 0)
    # rounding can make a tiny decrease; the sequence must be monotone
    return np.maximum.accumulate(a, out=a)


def _first_edge_at(angles: np.ndarray, target: np.ndarray) -> np.ndarray:
    """For target angles in [0, 4 pi) (relative to edge 0), the index of the
    first edge, counted on around the ring twice, whose unwrapped angle is
    >= the target: ``searchsorted(concatenate([angles, angles + 2 pi]))``."""
    return np.searchsorted(np.concatenate([angles, angles + _TWO_PI]), target)


def _first_edge_at_sorted(ext: np.ndarray, target: np.ndarray) -> np.ndarray:
    """``searchsorted(ext, target)`` for sorted non-negative ``target`` in the
    range of the sorted non-negative ``ext``, possibly one off (or more,
    within a run of equal values) where they agree to an ulp.

    A binary search per target costs more than all the rest of the calipers.
    Both arrays are sorted, so merge them instead, with one adaptive (stable)
    sort of their bit patterns, which order like the values for non-negative
    floats; the lowest bit tags the edges.
    """
    m = len(target)
    if m <= _SEARCH_MERGE_MIN:
        return np.searchsorted(ext, target)
    lo = max(int(np.searchsorted(ext, target[0])) - 1, 0)
    hi = min(int(np.searchsorted(ext, target[-1], side="right")) + 1, len(ext))
    bits = np.empty(hi - lo + m, dtype=np.int64)
    np.bitwise_or(ext[lo:hi].view(np.int64), 1, out=bits[: hi - lo])
    np.bitwise_and(target.view(np.int64), ~1, out=bits[hi - lo :])
    bits.sort(kind="stable")
    bits &= 1
    rank = np.flatnonzero(bits == 0)
    del bits
    rank -= np.arange(-lo, m - lo)  # minus the targets before, plus the skipped edges
    return rank


def _calipers(hx: np.ndarray, hy: np.ndarray) -> tuple[float, int, int]:
    """(width, edge index, antipodal vertex index) of a strictly convex CCW
    polygon with at least 3 vertices."""
    h = len(hx)
    ex, ey = _ring_edges(hx, hy)
    if h <= _PAIRWISE_HULL:
        dist = ex[:, None] * (hy[None, :] - hy[:, None])
        dist -= ey[:, None] * (hx[None, :] - hx[:, None])
        far = dist.max(axis=1) / np.hypot(ex, ey)
        i = int(np.argmin(far))
        j = int(np.argmax(dist[i]))
        return _exact_distance(hx, hy, i, j), i, j
    # the farthest vertex from edge i's line starts the first edge turned by
    # pi: vertex j.  Where an edge angle is within rounding of the target
    # the order may be off by one, so there search exactly and try the
    # neighbours too.  (Buffers are reused: fresh memory costs page faults.)
    lead = np.empty(2 * h + 1)  # -inf, the angles, the angles + 2 pi
    lead[0] = -np.inf
    ext = lead[1:]
    a = _edge_angles(ex, ey, out=ext[:h])
    np.add(a, _TWO_PI, out=ext[h:])
    target = a + np.pi
    j = _first_edge_at_sorted(ext, target)
    buf = ext.take(j)
    buf -= target
    unsure = buf < _ANGLE_ROUNDING
    lead.take(j, out=buf)  # ext[j - 1]
    np.subtract(target, buf, out=buf)
    unsure |= buf < _ANGLE_ROUNDING
    unsure = np.flatnonzero(unsure)
    j[unsure] = np.searchsorted(ext, target[unsure])
    del lead, ext, a, target
    np.subtract(j, h, out=j, where=j >= h)
    far = hy.take(j)
    far -= hy
    far *= ex
    hx.take(j, out=buf)
    buf -= hx
    buf *= ey
    far -= buf
    if len(unsure):
        ju = j[unsure]
        for shift in (-1, 1):
            c = (ju + shift) % h
            d = ex[unsure] * (hy[c] - hy[unsure]) - ey[unsure] * (hx[c] - hx[unsure])
            better = d > far[unsure]
            far[unsure[better]] = d[better]
            j[unsure[better]] = c[better]
    far /= _lengths(ex, ey, buf)
    i = int(np.argmin(far))
    return _exact_distance(hx, hy, i, int(j[i])), i, int(j[i])


def _lengths(ex: np.ndarray, ey: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
    """``hypot(ex, ey)``, by a square root where the squares cannot underflow."""
    out = np.multiply(ex, ex, out=out)
    square = ey * ey
    out += square
    tiny = out < _TINY_SQUARE
    np.sqrt(out, out=out)
    if tiny.any():
        out[tiny] = np.hypot(ex[tiny], ey[tiny])
    return out


def _exact_distance(hx, hy, i: int, j: int) -> float:
    """Distance from vertex j to the line of edge i, within one rounding.

    The cross product and the squared edge length are exact integers (the
    coordinates over their common power-of-two denominator); their ratio is
    brought near 1 by a power of 4 so that neither overflows nor underflows,
    rounded once (Python's int division is exact), and square-rooted.
    """
    k = (i + 1) % len(hx)
    pairs = [float(v).as_integer_ratio() for v in (hx[i], hy[i], hx[k], hy[k], hx[j], hy[j])]
    den = max(d for _, d in pairs)
    ax, ay, bx, by, cx, cy = (num * (den // d) for num, d in pairs)
    ex, ey = bx - ax, by - ay
    cross = abs(ex * (cy - ay) - ey * (cx - ax))
    if cross == 0:
        return 0.0
    num, div = cross * cross, (ex * ex + ey * ey) * den * den  # distance**2 = num / div
    shift = (div.bit_length() - num.bit_length()) // 2  # num * 4**shift / div is near 1
    if shift >= 0:
        num <<= 2 * shift
    else:
        div <<= -2 * shift
    return math.ldexp(math.sqrt(num / div), -shift)


def _line_angle(dx: float, dy: float) -> float:
    """Direction of a line in [0, pi)."""
    ang = float(np.arctan2(dy, dx) % np.pi)
    return 0.0 if ang >= np.pi else ang  # rounding of the modulo


def width(shape) -> Width:
    """The width of an object: the minimum of its diameter function.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely geometry or Shape
        Any finite point set; only its convex hull matters.

    Returns
    -------
    Width
        ``value``, the ``angle`` of the supporting lines in ``[0, pi)``, the
        hull ``edge`` on one line and the antipodal ``vertex`` on the other
        (both made of input points).

    See Also
    --------
    diameter_function : d(theta) for any angles.
    convex_hull : the hull the width is measured on.

    Notes
    -----
    ``O(n)`` when the hull is small, no sorting for an ordered convex ring,
    ``O(n log n)`` otherwise; see the module notes.

    Examples
    --------
    >>> w = width([[0, 0], [2, 0], [2, 1], [0, 1]])
    >>> float(w.value), float(w.angle)
    (1.0, 0.0)
    >>> round(float(width([[0, 0], [1, 0], [0.5, 3 ** 0.5 / 2]]).value), 12)
    0.866025403784
    """
    x, y, shift, extremes = _prepared(shape, "shape")
    hx, hy = _hull_xy(x, y, extremes)
    h = len(hx)
    if h < 3:
        edge = _scale(np.array([[hx[0], hy[0]], [hx[-1], hy[-1]]]), -shift)
        ang = _line_angle(hx[-1] - hx[0], hy[-1] - hy[0]) if h == 2 else 0.0
        return Width(value=0.0, angle=ang, edge=edge, vertex=edge[0].copy())
    value, i, j = _calipers(hx, hy)
    k = (i + 1) % h
    return Width(
        value=math.ldexp(value, -shift),
        angle=_line_angle(hx[k] - hx[i], hy[k] - hy[i]),
        edge=_scale(np.array([[hx[i], hy[i]], [hx[k], hy[k]]]), -shift),
        vertex=_scale(np.array([hx[j], hy[j]]), -shift),
    )


def diameter_function(shape, angles) -> np.ndarray:
    """d(theta): distance between the parallel supporting lines at ``angles``.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely geometry or Shape
        Any finite point set.
    angles : float or array_like
        Angles of the lines to the x-axis, radians; any shape.

    Returns
    -------
    float or ndarray
        d(theta) with the shape of ``angles``; pi-periodic.

    Raises
    ------
    InvalidParameterError
        When an angle is not finite.

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> diameter_function(square, [0.0, np.pi / 4]).round(12).tolist()
    [1.0, 1.414213562373]
    """
    x, y, shift, extremes = _prepared(shape, "shape")
    theta = np.asarray(angles, dtype=np.float64)
    if not np.isfinite(theta).all():
        bad = theta[~np.isfinite(theta)].ravel()[0]
        raise InvalidParameterError(f"angles must be finite, got {bad}")
    hx, hy = _hull_xy(x, y, extremes)
    # projections relative to one hull vertex keep offsets out of the sums
    hx = hx - hx[0]
    hy = hy - hy[0]
    flat = theta.ravel()
    nx, ny = -np.sin(flat), np.cos(flat)
    h = len(hx)
    if h < 3 or h * len(flat) <= _PROJECTION_BLOCK:
        out = np.empty(len(flat))
        step = max(1, _PROJECTION_BLOCK // h)
        for s in range(0, len(flat), step):
            proj = hx[:, None] * nx[None, s : s + step] + hy[:, None] * ny[None, s : s + step]
            out[s : s + step] = proj.max(axis=0) - proj.min(axis=0)
    else:
        ex, ey = _ring_edges(hx, hy)
        a = _edge_angles(ex, ey)
        base = np.arctan2(ey[0], ex[0])
        # the vertex extreme along the normal n (angle theta + pi/2) starts
        # the first edge at angle theta + pi; along -n, at angle theta
        support = []
        for offset in (np.pi, 0.0):
            j = _first_edge_at(a, (flat + offset - base) % _TWO_PI)
            c = (j[:, None] + np.arange(-1, 2)) % h
            support.append(hx[c] * nx[:, None] + hy[c] * ny[:, None])
        out = support[0].max(axis=1) - support[1].min(axis=1)
    _scale(out, -shift)
    return out.reshape(theta.shape) if theta.ndim else float(out[0])
