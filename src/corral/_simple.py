"""Exact and fast test that polygon rings neither cross nor touch.

:func:`find_self_intersection` decides whether a set of rings (an exterior
and its holes) is a valid polygon boundary in the *strict* sense: no two
segments share a point, except two consecutive segments of one ring, which
share exactly their common vertex.  Touching counts as intersecting; there is
no tolerance.

How it works
------------
The answer rests on one predicate, the orientation of three points, which is
evaluated exactly in three stages (after Shewchuk [1]_):

1. float64 with a forward error bound; the sign is certain when the
   determinant exceeds the bound (nearly always);
2. vectorized error-free transformations (Dekker's product, Knuth's sum)
   when the coordinate differences are exact, as they are for pixel or
   half-pixel coordinates and for nearby points far from the origin;
3. Python integers (each float is ``p / 2**k``) for whatever is left.

Consecutive segments are checked first, all at once: they may only share
their common vertex, so a vertex whose neighbours are collinear with it and
on the same side of it is a fold-back.  Then, with vertices pairwise
distinct, two non-consecutive closed segments meet exactly when one crosses
the other properly or an endpoint of one lies on the other; both are
orientation tests.  The pairs to test come from one of two sources:

* a **grid**: the segments are hashed into square cells of about their own
  length, every pair sharing a cell is tested, all of it vectorized with
  numpy.  This is fast for image contours (short segments) but quadratic
  when many long segments run side by side;
* a **plane sweep** (Shamos and Hoey [2]_): vertices are visited in
  lexicographic order, the segments cut by the sweep line are kept in
  vertical order, and a pair is tested whenever it becomes adjacent in that
  order.  The first intersection is found before the sweep line passes it,
  in O(n log n) orientation tests in pure Python.

``method="auto"`` estimates the cost of the grid and sweeps when the grid
would be too expensive.

References
----------
.. [1] J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast
   robust geometric predicates", Discrete Comput. Geom. 18 (1997) 305-363.
.. [2] M. I. Shamos and D. Hoey, "Geometric intersection problems", Proc. 17th
   IEEE Symp. Foundations of Computer Science (1976) 208-215.
"""

from __future__ import annotations

from typing import Literal, NamedTuple

import numpy as np

from ._checks import as_choice
from .errors import InvalidShapeError

__all__ = ["SelfIntersection", "find_self_intersection"]

Method = Literal["auto", "grid", "sweep"]
_METHODS = ("auto", "grid", "sweep")

# ---------------------------------------------------------------------------
# Constants of the exact arithmetic (not tolerances: bounds on rounding error)
# ---------------------------------------------------------------------------
_EPS = 2.0**-53  # unit roundoff of float64
#: Shewchuk's bound for orient2d: |det - true| <= _ERRBOUND * (|l| + |r|).
_ERRBOUND = (3.0 + 16.0 * _EPS) * _EPS
#: Absolute slack added to every bound so that gradual underflow (products
#: below 2**-1022, where the relative bound fails) sends the sign to stage 3.
_UNDERFLOW_SLACK = 2.0**-960
#: Dekker's splitter for float64 (2**ceil(53/2) + 1).
_SPLITTER = 2.0**27 + 1.0
#: Stage 2 is used only for factors in this range, where Dekker's product is
#: exact (no overflow in the split, no underflow in the tail).
_DEKKER_MIN = 2.0**-450
_DEKKER_MAX = 2.0**450

# ---------------------------------------------------------------------------
# Cost model of the grid (method="auto")
# ---------------------------------------------------------------------------
#: Cell size is this quantile of the segments' bounding-box sides, times
#: this factor (between 1 and 2 the speed on contours hardly changes).
_GRID_QUANTILE = 0.9
_GRID_CELL_FACTOR = 1.0
#: A segment whose bounding box covers more cells than this is "long": it is
#: tested against all others by brute force instead of being hashed.
_GRID_LONG_CELLS = 16
#: At most this many long segments (and this many per 10**5 segments) before
#: the sweep is preferred.
_GRID_MAX_LONG = 32
#: Budget of candidate pairs per segment (plus a constant) before the sweep
#: is preferred.
_GRID_PAIRS_PER_SEGMENT = 24
_GRID_PAIRS_CONSTANT = 20_000
#: Candidate pairs are tested in chunks of this many (bounded memory).
_GRID_CHUNK = 1 << 21
#: Cells per axis never exceed this, so cell keys fit in int64.
_GRID_MAX_CELLS_AXIS = 2**30

#: Sweep status: blocks of segments are split when longer than this.
_SWEEP_BLOCK = 512
#: The sweep's static bound is widened by this relative amount against the
#: rounding of its own computation (a few operations).
_BOUND_ROUNDING = 1e-12


class SelfIntersection(NamedTuple):
    """Where and how polygon rings intersect (see :func:`find_self_intersection`)."""

    x: float
    """x coordinate of a point at or near the problem."""
    y: float
    """y coordinate of a point at or near the problem."""
    what: str
    """Short description, e.g. ``"ring 0 segments 4 and 17 cross"``."""

    def to_dict(self) -> dict:
        """The fields as a plain dict."""
        return {"x": self.x, "y": self.y, "what": self.what}


# ---------------------------------------------------------------------------
# Exact orientation
# ---------------------------------------------------------------------------
def _orient_exact(ax, ay, bx, by, cx, cy) -> int:
    """Exact sign of ``orient(a, b, c)`` with Python integers.

    Every finite float is ``p / q`` with ``q`` a power of two, so scaling all
    six by the largest ``q`` gives integers and the sign of an integer
    determinant.
    """
    ratios = [float(v).as_integer_ratio() for v in (ax, ay, bx, by, cx, cy)]
    den = max(q for _, q in ratios)
    iax, iay, ibx, iby, icx, icy = (p * (den // q) for p, q in ratios)
    det = (iax - icx) * (iby - icy) - (iay - icy) * (ibx - icx)
    return (det > 0) - (det < 0)


def _orient(ax, ay, bx, by, cx, cy) -> int:
    """Sign of the orientation of three points: +1 counterclockwise (c left of
    a->b), -1 clockwise, 0 collinear; exact, scalar."""
    left = (ax - cx) * (by - cy)
    right = (ay - cy) * (bx - cx)
    det = left - right
    bound = _ERRBOUND * (abs(left) + abs(right)) + _UNDERFLOW_SLACK
    if det > bound:
        return 1
    if -det > bound:
        return -1
    return _orient_exact(ax, ay, bx, by, cx, cy)


def _two_sum(a, b):
    x = a + b
    bv = x - a
    av = x - bv
    return x, (a - av) + (b - bv)


def _two_diff(a, b):
    x = a - b
    bv = a - x
    av = x + bv
    return x, (a - av) + (bv - b)


def _two_product(a, b):
    x = a * b
    c = _SPLITTER * a
    ahi = c - (c - a)
    alo = a - ahi
    c = _SPLITTER * b
    bhi = c - (c - b)
    blo = b - bhi
    err = ((x - ahi * bhi) - alo * bhi) - ahi * blo
    return x, alo * blo - err


def _dekker_ok(v: np.ndarray) -> np.ndarray:
    m = np.abs(v)
    return (m == 0) | ((m > _DEKKER_MIN) & (m < _DEKKER_MAX))


def _orient_signs_stage2(ax, ay, bx, by, cx, cy) -> tuple[np.ndarray, np.ndarray]:
    """Exact signs where the four differences are exact floats.

    Returns ``(sign, done)``; ``done`` is False where stage 2 does not apply.
    """
    acx, t1 = _two_diff(ax, cx)
    bcy, t2 = _two_diff(by, cy)
    acy, t3 = _two_diff(ay, cy)
    bcx, t4 = _two_diff(bx, cx)
    done = (t1 == 0) & (t2 == 0) & (t3 == 0) & (t4 == 0)
    done &= _dekker_ok(acx) & _dekker_ok(bcy) & _dekker_ok(acy) & _dekker_ok(bcx)
    # left = l1 + l0 and right = r1 + r0 exactly; left - right as the
    # nonoverlapping expansion x3 + x2 + x1 + x0 (Shewchuk's Two_Two_Diff).
    l1, l0 = _two_product(acx, bcy)
    r1, r0 = _two_product(acy, bcx)
    i, x0 = _two_diff(l0, r0)
    j, k = _two_sum(l1, i)
    i, x1 = _two_diff(k, r1)
    x3, x2 = _two_sum(j, i)
    # The sign of a nonoverlapping expansion is that of its largest component.
    sign = np.sign(x3)
    for comp in (x2, x1, x0):
        sign = np.where(sign == 0, np.sign(comp), sign)
    return sign.astype(np.int8), done


def _orient_signs(ax, ay, bx, by, cx, cy) -> np.ndarray:
    """Exact signs of ``orient(a, b, c)`` for arrays of points, as int8."""
    left = (ax - cx) * (by - cy)
    right = (ay - cy) * (bx - cx)
    det = left - right
    bound = _ERRBOUND * (np.abs(left) + np.abs(right)) + _UNDERFLOW_SLACK
    sign = np.zeros(det.shape, np.int8)
    sign[det > bound] = 1
    sign[det < -bound] = -1
    unsure = np.flatnonzero(~(np.abs(det) > bound))  # also catches NaN
    if unsure.size:
        sub = [v[unsure] for v in (ax, ay, bx, by, cx, cy)]
        s2, done = _orient_signs_stage2(*sub)
        sign[unsure[done]] = s2[done]
        rest = np.flatnonzero(~done)
        if rest.size:
            cols = [v[rest].tolist() for v in sub]
            sign[unsure[rest]] = [_orient_exact(*p) for p in zip(*cols)]
    return sign


# ---------------------------------------------------------------------------
# The rings, flattened
# ---------------------------------------------------------------------------
class _Rings:
    """All vertices of all rings in one array; segment ``s`` runs from vertex
    ``s`` to vertex ``nxt[s]``."""

    def __init__(self, rings: list[np.ndarray]):
        sizes = [len(r) for r in rings]
        self.offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.intp)
        points = np.concatenate(rings, axis=0)
        self.x = np.ascontiguousarray(points[:, 0])
        self.y = np.ascontiguousarray(points[:, 1])
        n = len(points)
        self.n = n
        nxt = np.arange(1, n + 1, dtype=np.intp)
        nxt[self.offsets[1:] - 1] = self.offsets[:-1]
        prv = np.arange(-1, n - 1, dtype=np.intp)
        prv[self.offsets[:-1]] = self.offsets[1:] - 1
        self.nxt = nxt
        self.prv = prv
        self.ring_of = np.repeat(np.arange(len(rings)), sizes)

    def local(self, g: int) -> tuple[int, int]:
        """(ring, index in ring) of global vertex or segment ``g``."""
        r = int(self.ring_of[g])
        return r, int(g - self.offsets[r])

    def xy(self, g: int) -> tuple[float, float]:
        """Coordinates of global vertex ``g``."""
        return float(self.x[g]), float(self.y[g])


# ---------------------------------------------------------------------------
# Reports
# ---------------------------------------------------------------------------
_THIRD_PERSON = {"cross": "crosses", "touch": "touches", "overlap": "overlaps"}


def _report(x, y, same_ring: bool, within: str, between: str) -> SelfIntersection:
    """The report at ``(x, y)``: ``within`` one ring, else ``between`` two."""
    return SelfIntersection(float(x), float(y), within if same_ring else between)


def _report_pair(rg: _Rings, s: int, t: int, verb: str, x, y) -> SelfIntersection:
    """Segments ``s`` and ``t`` cross, touch or overlap (``verb``) near ``(x, y)``."""
    (r1, k1), (r2, k2) = sorted((rg.local(s), rg.local(t)))
    return _report(x, y, r1 == r2, f"ring {r1} segments {k1} and {k2} {verb}",
                   f"ring {r1} {_THIRD_PERSON[verb]} ring {r2} "
                   f"(segment {k1} of ring {r1} and segment {k2} of ring {r2})")


def _report_vertex_on_segment(rg: _Rings, v: int, t: int) -> SelfIntersection:
    """Vertex ``v`` lies on segment ``t``."""
    (rv, kv), (rs, ks) = rg.local(v), rg.local(t)
    return _report(*rg.xy(v), rv == rs, f"ring {rv} vertex {kv} touches segment {ks}",
                   f"ring {min(rv, rs)} touches ring {max(rv, rs)} "
                   f"(vertex {kv} of ring {rv} lies on segment {ks} of ring {rs})")


def _report_duplicate(rg: _Rings, u: int, v: int) -> SelfIntersection:
    """Vertices ``u`` and ``v`` coincide."""
    (ru, ku), (rv, kv) = sorted((rg.local(u), rg.local(v)))
    return _report(*rg.xy(u), ru == rv, f"ring {ru} vertices {ku} and {kv} coincide",
                   f"ring {ru} touches ring {rv} "
                   f"(vertex {ku} of ring {ru} coincides with vertex {kv} of ring {rv})")


def _in_box(px, py, ax, ay, bx, by) -> bool:
    """Whether point ``p`` lies in the bounding box of ``a`` and ``b``."""
    return min(ax, bx) <= px <= max(ax, bx) and min(ay, by) <= py <= max(ay, by)


def _in_boxes(px, py, ux, uy, wx, wy) -> np.ndarray:
    """:func:`_in_box` for arrays."""
    return ((np.minimum(ux, wx) <= px) & (px <= np.maximum(ux, wx))
            & (np.minimum(uy, wy) <= py) & (py <= np.maximum(uy, wy)))


def _crossing_point(ax, ay, bx, by, cx, cy, dx, dy) -> tuple[float, float]:
    """Approximate crossing point of segments ab and cd that cross properly."""
    d1 = (cx - ax) * (dy - ay) - (cy - ay) * (dx - ax)  # orient(a, c, d)
    d2 = (cx - bx) * (dy - by) - (cy - by) * (dx - bx)  # orient(b, c, d)
    t = d1 / (d1 - d2) if d1 != d2 else 0.5
    t = min(max(t, 0.0), 1.0)
    return ax + t * (bx - ax), ay + t * (by - ay)


def _test_pair(rg: _Rings, xs, ys, nxt, s: int, t: int):
    """Exact test of two non-adjacent segments; a report or None.

    ``xs``, ``ys`` and ``nxt`` are the vertex coordinates and successors, as
    lists (fast in loops) or arrays.
    """
    a, b, c, d = s, nxt[s], t, nxt[t]
    ax, ay, bx, by = xs[a], ys[a], xs[b], ys[b]
    cx, cy, dx, dy = xs[c], ys[c], xs[d], ys[d]
    o1 = _orient(ax, ay, bx, by, cx, cy)
    o2 = _orient(ax, ay, bx, by, dx, dy)
    if o1 == o2 != 0:
        return None
    o3 = _orient(cx, cy, dx, dy, ax, ay)
    o4 = _orient(cx, cy, dx, dy, bx, by)
    if o3 == o4 != 0:
        return None
    if o1 and o2 and o3 and o4:
        return _report_pair(rg, s, t, "cross", *_crossing_point(ax, ay, bx, by, cx, cy, dx, dy))
    collinear = o1 == 0 and o2 == 0
    for o, (px, py), v, other, (ux, uy, wx, wy) in (
        (o1, (cx, cy), c, s, (ax, ay, bx, by)),
        (o2, (dx, dy), d, s, (ax, ay, bx, by)),
        (o3, (ax, ay), a, t, (cx, cy, dx, dy)),
        (o4, (bx, by), b, t, (cx, cy, dx, dy)),
    ):
        if o == 0 and _in_box(px, py, ux, uy, wx, wy):
            for e in (other, nxt[other]):
                if xs[e] == px and ys[e] == py:
                    return _report_duplicate(rg, v, e)
            if collinear:
                return _report_pair(rg, s, t, "overlap", px, py)
            return _report_vertex_on_segment(rg, v, other)
    return None


def _first_hit(rg: _Rings, si: np.ndarray, ti: np.ndarray) -> int:
    """Index of the first pair ``(si[k], ti[k])`` of non-adjacent segments
    that meet, or -1; exact and vectorized."""
    x, y, nxt = rg.x, rg.y, rg.nxt
    k = np.arange(si.size)
    a, c = si, ti
    b, d = nxt[a], nxt[c]
    ax, ay, bx, by = x[a], y[a], x[b], y[b]
    cx, cy, dx, dy = x[c], y[c], x[d], y[d]
    o1 = _orient_signs(ax, ay, bx, by, cx, cy)
    o2 = _orient_signs(ax, ay, bx, by, dx, dy)
    keep = np.flatnonzero((o1 != o2) | (o1 == 0))
    if not keep.size:
        return -1
    k, o1, o2 = k[keep], o1[keep], o2[keep]
    ax, ay, bx, by, cx, cy, dx, dy = (v[keep] for v in (ax, ay, bx, by, cx, cy, dx, dy))
    o3 = _orient_signs(cx, cy, dx, dy, ax, ay)
    o4 = _orient_signs(cx, cy, dx, dy, bx, by)
    hit = (o1 * o2 < 0) & (o3 * o4 < 0)
    hit |= (o1 == 0) & _in_boxes(cx, cy, ax, ay, bx, by)
    hit |= (o2 == 0) & _in_boxes(dx, dy, ax, ay, bx, by)
    hit |= (o3 == 0) & _in_boxes(ax, ay, cx, cy, dx, dy)
    hit |= (o4 == 0) & _in_boxes(bx, by, cx, cy, dx, dy)
    found = np.flatnonzero(hit)
    return int(k[found[0]]) if found.size else -1


# ---------------------------------------------------------------------------
# Checks on vertices: duplicates and fold-backs
# ---------------------------------------------------------------------------
def _check_folds(rg: _Rings):
    """Consecutive duplicates and fold-backs; a report or None."""
    x, y, nxt, prv = rg.x, rg.y, rg.nxt, rg.prv
    dup = np.flatnonzero((x == x[nxt]) & (y == y[nxt]))
    if dup.size:
        g = int(dup[0])
        return _report_duplicate(rg, g, int(nxt[g]))
    # Two consecutive segments p-v and v-q overlap beyond v exactly when p, v,
    # q are collinear and p, q lie on the same side of v.
    p, q = prv, nxt
    turn = _orient_signs(x[p], y[p], x, y, x[q], y[q])
    flat = np.flatnonzero(turn == 0)
    if flat.size:
        v, p, q = flat, p[flat], q[flat]
        vertical = x[p] == x[v]
        sp = np.where(vertical, np.sign(y[p] - y[v]), np.sign(x[p] - x[v]))
        sq = np.where(vertical, np.sign(y[q] - y[v]), np.sign(x[q] - x[v]))
        fold = np.flatnonzero(sp == sq)
        if fold.size:
            g = int(v[fold[0]])
            r, k = rg.local(g)
            return SelfIntersection(*rg.xy(g), f"ring {r} folds back at vertex {k}")
    return None


def _check_duplicates(rg: _Rings):
    """Vertices in lexicographic order, and a report if two coincide."""
    x, y = rg.x, rg.y
    order = np.lexsort((y, x))
    xs, ys = x[order], y[order]
    same = np.flatnonzero((xs[1:] == xs[:-1]) & (ys[1:] == ys[:-1]))
    if same.size:
        k = same[0]
        return order, _report_duplicate(rg, int(order[k]), int(order[k + 1]))
    return order, None


# ---------------------------------------------------------------------------
# Grid of cells (vectorized)
# ---------------------------------------------------------------------------
class _TooCostly(Exception):
    """The grid would cost more than the sweep."""


class _Cells(NamedTuple):
    """The segments' bounding boxes and the ranges of grid cells they cover."""

    x0: np.ndarray
    x1: np.ndarray
    y0: np.ndarray
    y1: np.ndarray
    cx0: np.ndarray
    """First cell column of each segment."""
    cy0: np.ndarray
    """First cell row of each segment."""
    ncx: np.ndarray
    """Cell columns each segment covers."""
    ncy: np.ndarray
    """Cell rows each segment covers."""
    ny: int
    """Rows of the grid (cell keys are ``column * ny + row``)."""
    columns: int
    """Columns of the grid."""


def _grid_cells(rg: _Rings) -> _Cells:
    """Square cells of about the segments' own size (a quantile of their
    bounding-box sides) and the cell range of every segment."""
    x, y, nxt = rg.x, rg.y, rg.nxt
    n = rg.n
    bx_, by_ = x[nxt], y[nxt]
    x0, x1 = np.minimum(x, bx_), np.maximum(x, bx_)
    y0, y1 = np.minimum(y, by_), np.maximum(y, by_)
    ox, oy = float(x0.min()), float(y0.min())
    extent = max(float(x1.max()) - ox, float(y1.max()) - oy)
    side = np.maximum(x1 - x0, y1 - y0)
    kq = min(n - 1, int(_GRID_QUANTILE * n))
    h = _GRID_CELL_FACTOR * float(np.partition(side, kq)[kq])
    h = max(h, extent / (_GRID_MAX_CELLS_AXIS - 2), np.finfo(float).tiny)
    # floor((v - o) / h) is monotone in v, so a point of a segment falls in a
    # cell of the segment's range.
    cx0 = np.floor((x0 - ox) / h).astype(np.int64)
    cx1 = np.floor((x1 - ox) / h).astype(np.int64)
    cy0 = np.floor((y0 - oy) / h).astype(np.int64)
    cy1 = np.floor((y1 - oy) / h).astype(np.int64)
    return _Cells(x0, x1, y0, y1, cx0, cy0, cx1 - cx0 + 1, cy1 - cy0 + 1,
                  int(cy1.max()) + 1, int(cx1.max()) + 1)


def _incidences(c: _Cells, short: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(segment, cell key)`` of every cell a short segment covers, sorted by key.

    Most segments cover at most 2 x 2 cells and are listed corner by
    corner, the others cell by cell.
    """
    cx0, cy0, ncx, ncy = c.cx0, c.cy0, c.ncx, c.ncy
    small = (ncx[short] <= 2) & (ncy[short] <= 2)
    sm = short[small]
    right = sm[ncx[sm] == 2]
    up = sm[ncy[sm] == 2]
    both = right[ncy[right] == 2]
    mid = short[~small]
    reps = ncx[mid] * ncy[mid]
    mseg = np.repeat(mid, reps)
    off = np.arange(mseg.size, dtype=np.int64) - np.repeat(np.cumsum(reps) - reps, reps)
    seg = np.concatenate((sm, right, up, both, mseg))
    ccx = np.concatenate(
        (cx0[sm], cx0[right] + 1, cx0[up], cx0[both] + 1, cx0[mseg] + off % ncx[mseg])
    )
    ccy = np.concatenate(
        (cy0[sm], cy0[right], cy0[up] + 1, cy0[both] + 1, cy0[mseg] + off // ncx[mseg])
    )
    key = ccx * c.ny + ccy
    if not key.size:
        key = np.zeros(1, np.int64)  # no short segment (cannot happen)
        seg = np.zeros(1, np.intp)
    nbits = max(1, int(seg.size).bit_length())
    if int(key.max()) < 2 ** (62 - nbits):
        # sorting one packed int64 array is faster than argsort
        packed = np.sort((key << nbits) | np.arange(seg.size, dtype=np.int64))
        order = packed & ((1 << nbits) - 1)
        key = packed >> nbits
    else:
        order = np.argsort(key)
        key = key[order]
    return seg[order], key


def _cell_pairs(rg: _Rings, c: _Cells, seg: np.ndarray, key: np.ndarray,
                starts: np.ndarray, sizes: np.ndarray):
    """The pairs of segments that share a cell, once each (in the lowest
    common cell), with overlapping boxes and not consecutive in a ring."""
    nxt, ny = rg.nxt, c.ny
    x0, x1, y0, y1, cx0, cy0 = c.x0, c.x1, c.y0, c.y1, c.cx0, c.cy0
    end = np.repeat(starts + sizes, sizes)
    pos = np.flatnonzero(np.repeat(sizes, sizes) > 1)
    # Labels with a gap between rings: two segments with labels one apart
    # are consecutive in their ring (most pairs in a cell are).
    label = (seg + rg.ring_of[seg]).astype(np.int64)
    d = 1
    while pos.size:
        q = pos + d
        ok = q < end[pos]
        pos, q = pos[ok], q[ok]
        if not pos.size:
            break
        gap = label[pos] - label[q]
        far = np.flatnonzero((gap != 1) & (gap != -1))
        p2, q2 = pos[far], q[far]
        s, t = seg[p2], seg[q2]
        # Boxes must overlap.
        keep = np.flatnonzero(
            (x0[s] <= x1[t]) & (x0[t] <= x1[s]) & (y0[s] <= y1[t]) & (y0[t] <= y1[s])
        )
        s, t, kc = s[keep], t[keep], key[p2[keep]]
        # Keep each pair once: in the lowest cell common to both ranges; and
        # drop the first and last segments of a ring (consecutive too).
        keep = (kc // ny == np.maximum(cx0[s], cx0[t])) & (kc % ny == np.maximum(cy0[s], cy0[t]))
        keep &= (nxt[s] != t) & (nxt[t] != s)
        yield s[keep], t[keep]
        d += 1


def _long_pairs(rg: _Rings, c: _Cells, long_ids: np.ndarray):
    """Each long segment against every other whose box meets its own."""
    x0, x1, y0, y1 = c.x0, c.x1, c.y0, c.y1
    for s in long_ids.tolist():
        near = (x0 <= x1[s]) & (x0[s] <= x1) & (y0 <= y1[s]) & (y0[s] <= y1)
        near[[s, rg.nxt[s], rg.prv[s]]] = False
        t = np.flatnonzero(near)
        yield np.full(t.size, s, np.intp), t


def _first_reported(rg: _Rings, si: np.ndarray, ti: np.ndarray):
    """The report of the first pair ``(si[k], ti[k])`` that meets, or None;
    tested in chunks (bounded memory)."""
    for lo in range(0, si.size, _GRID_CHUNK):
        k = _first_hit(rg, si[lo : lo + _GRID_CHUNK], ti[lo : lo + _GRID_CHUNK])
        if k >= 0:
            found = _test_pair(rg, rg.x, rg.y, rg.nxt, int(si[lo + k]), int(ti[lo + k]))
            if found is None:  # pragma: no cover - both tests are exact
                raise RuntimeError("vectorized and scalar tests disagree (internal error)")
            return found
    return None


def _grid(rg: _Rings, budget: bool):
    """Test every pair of segments whose boxes share a grid cell.

    Cells are squares of about the segments' own size; a segment covering
    more than ``_GRID_LONG_CELLS`` cells is tested against all segments whose
    box meets its own instead.  With ``budget``, raise :class:`_TooCostly`
    as soon as the work is seen to exceed the budget.  A report or None.
    """
    n = rg.n
    c = _grid_cells(rg)
    is_long = c.ncx * c.ncy > _GRID_LONG_CELLS
    long_ids = np.flatnonzero(is_long)
    if budget and long_ids.size > max(_GRID_MAX_LONG, n // 100_000 * _GRID_MAX_LONG):
        raise _TooCostly
    short = np.flatnonzero(~is_long)
    limit = _GRID_PAIRS_PER_SEGMENT * n + _GRID_PAIRS_CONSTANT
    if budget and c.columns * c.ny <= 4 * n:
        # a coarse grid (long segments): pairs sharing a home cell are a
        # cheap lower bound of the work
        home = np.bincount(c.cx0[short] * c.ny + c.cy0[short])
        if int((home * (home - 1) // 2).sum()) > limit:
            raise _TooCostly
    seg, key = _incidences(c, short)
    starts = np.flatnonzero(np.concatenate(([True], key[1:] != key[:-1])))
    sizes = np.diff(np.append(starts, key.size))
    if budget and int((sizes * (sizes - 1) // 2).sum()) > limit:
        raise _TooCostly
    pairs = [*_cell_pairs(rg, c, seg, key, starts, sizes), *_long_pairs(rg, c, long_ids)]
    if not pairs:
        return None
    si = np.concatenate([s for s, _ in pairs]).astype(np.intp)
    ti = np.concatenate([t for _, t in pairs]).astype(np.intp)
    return _first_reported(rg, si, ti)


# ---------------------------------------------------------------------------
# Plane sweep (Shamos-Hoey)
# ---------------------------------------------------------------------------
class _Sweep:
    """Shamos-Hoey sweep over the vertices in lexicographic order.

    Requires distinct vertices and no fold-backs (checked before).  Sweeping
    in lexicographic order is sweeping with a line turned infinitesimally
    clockwise from vertical, so no segment is vertical and no two events
    coincide; every predicate is an orientation or a coordinate comparison.

    The status (segments cut by the sweep line, bottom to top) is a list of
    blocks of records ``(lx, ly, rx, ry, right_vertex, segment)``.  At each
    vertex :meth:`run` finds where it falls in the status
    (:meth:`_locate`), which records pass through it and which are next to
    them (:meth:`_around`: exactly the segments that end there, else a
    vertex lies on a segment), and then replaces, inserts or removes records
    (:meth:`_pass`, :meth:`_start`, :meth:`_end`), testing each pair of
    records that becomes adjacent (:meth:`_pair`).  The work is plain Python on lists,
    the state in attributes bound to locals where it is hot.
    """

    def __init__(self, rg: _Rings, order: np.ndarray):
        n = rg.n
        x, y, nxt = rg.x, rg.y, rg.nxt
        rank = np.empty(n, np.intp)
        rank[order] = np.arange(n)
        fwd = rank[nxt] > rank  # segment s starts at vertex s
        ids = np.arange(n)
        left = np.where(fwd, ids, nxt)
        right = np.where(fwd, nxt, ids)
        self.rg = rg
        self.recs = list(zip(x[left].tolist(), y[left].tolist(), x[right].tolist(),
                             y[right].tolist(), right.tolist(), range(n)))
        self.xs, self.ys = x.tolist(), y.tolist()
        self.nl, self.pl, self.fl = nxt.tolist(), rg.prv.tolist(), fwd.tolist()
        # A static bound on |l| + |r| over all orientations of input points
        # lets most comparisons skip the per-call bound (see _orient).
        wide = max(float(x.max() - x.min()), float(y.max() - y.min()))
        self.static = _ERRBOUND * 2.0 * wide * wide * (1.0 + _BOUND_ROUNDING) + _UNDERFLOW_SLACK
        self.blocks: list[list] = [[]]

    def run(self, order: np.ndarray) -> SelfIntersection | None:
        """The first intersection met, or None."""
        xs, ys, fl, pl = self.xs, self.ys, self.fl, self.pl
        locate, around = self._locate, self._around
        event = (self._start, self._pass, self._end)  # by the number of segments ending
        for v in order.tolist():
            vx, vy = xs[v], ys[v]
            b, i = locate(v, vx, vy)
            found = around(v, vx, vy, b, i)
            if found.__class__ is SelfIntersection:
                return found
            ending, below, above = found
            n_end = len(ending)
            if n_end != (1 if fl[pl[v]] else 0) + (0 if fl[v] else 1):  # pragma: no cover
                raise RuntimeError("sweep status out of order (internal error)")
            hit = event[n_end](v, b, i, ending, below, above)
            if hit is not None:
                return hit
        return None

    def _locate(self, v: int, vx: float, vy: float) -> tuple[int, int]:
        """Position ``(block, index)`` of the first record not strictly below ``v``.

        Two bisections: over the blocks, by their last records, then in the
        block found (whose last record is known not below).  A record that
        ends at ``v`` counts as not below.
        """
        blocks, static = self.blocks, self.static
        if not blocks[0]:
            return 0, 0  # the status is empty (an empty block is the only one)
        seq, b, lo, hi = blocks, -1, 0, len(blocks)
        while True:
            while lo < hi:
                mid = (lo + hi) >> 1
                lx, ly, rx, ry, rv, _ = seq[mid] if b >= 0 else seq[mid][-1]
                if rv != v:
                    d = (lx - vx) * (ry - vy) - (ly - vy) * (rx - vx)
                    if d > static or (d >= -static and _orient(lx, ly, rx, ry, vx, vy) > 0):
                        lo = mid + 1
                        continue
                hi = mid
            if b >= 0:
                return b, lo
            if lo == len(blocks):
                return lo - 1, len(blocks[lo - 1])
            seq, b, lo, hi = blocks[lo], lo, 0, len(blocks[lo]) - 1

    def _around(self, v: int, vx: float, vy: float, b: int, i: int):
        """The records at ``v``, from position ``(b, i)`` on: the positions of
        those that end at ``v``, the record just below them and the one just
        above (None beyond the ends); or the report of a segment that passes
        through ``v`` without ending there."""
        blocks = self.blocks
        below = blocks[b][i - 1] if i > 0 else (blocks[b - 1][-1] if b > 0 else None)
        nb = len(blocks)
        ending = []
        while True:
            if i >= len(blocks[b]):
                if b + 1 >= nb:
                    return ending, below, None
                b, i = b + 1, 0
            rec = blocks[b][i]
            if rec[4] != v:
                break
            ending.append((b, i))
            i += 1
        lx, ly, rx, ry, _, t = rec
        d = (lx - vx) * (ry - vy) - (ly - vy) * (rx - vx)
        if d >= -self.static and _orient(lx, ly, rx, ry, vx, vy) == 0:
            return _report_vertex_on_segment(self.rg, v, t)
        return ending, below, rec

    def _pass(self, v: int, b: int, i: int, ending, below, above):
        """A pass vertex: the segment that ends is replaced by the one that starts."""
        bb, ii = ending[0]
        new = self.recs[v] if self.fl[v] else self.recs[self.pl[v]]
        self.blocks[bb][ii] = new
        return self._pair(below, new) or self._pair(new, above)

    def _start(self, v: int, b: int, i: int, ending, below, above):
        """A start vertex: both segments start at ``v``; inserted in order."""
        ra, rb = self.recs[self.pl[v]], self.recs[v]  # p-v (reversed) and v-q
        if _orient(self.xs[v], self.ys[v], ra[2], ra[3], rb[2], rb[3]) < 0:
            ra, rb = rb, ra
        blocks = self.blocks
        blk = blocks[b]
        blk[i:i] = (ra, rb)
        if len(blk) > 2 * _SWEEP_BLOCK:
            blocks[b : b + 1] = [blk[:_SWEEP_BLOCK], blk[_SWEEP_BLOCK:]]
        return self._pair(below, ra) or self._pair(rb, above)

    def _end(self, v: int, b: int, i: int, ending, below, above):
        """An end vertex: both segments end at ``v``; removed."""
        (b0, i0), (b1, i1) = ending
        blocks = self.blocks
        del blocks[b1][i1]
        del blocks[b0][i0]
        for bb in sorted({b0, b1}, reverse=True):
            if not blocks[bb] and len(blocks) > 1:
                del blocks[bb]
        return self._pair(below, above)

    def _pair(self, r1, r2):
        """Test two records that became neighbours (None stands for no record)."""
        if r1 is None or r2 is None:
            return None
        ax, ay, bx, by, _, s = r1
        cx, cy, dx, dy, _, t = r2
        nl = self.nl
        if nl[s] == t or nl[t] == s:
            return None  # consecutive: only fold-backs, checked before
        # quick exit when r2 lies clearly on one side of r1's line
        static = self.static
        d1 = (ax - cx) * (by - cy) - (ay - cy) * (bx - cx)
        d2 = (ax - dx) * (by - dy) - (ay - dy) * (bx - dx)
        if (d1 > static and d2 > static) or (d1 < -static and d2 < -static):
            return None
        return _test_pair(self.rg, self.xs, self.ys, nl, s, t)


# ---------------------------------------------------------------------------
# Public entry point
# ---------------------------------------------------------------------------
def _as_rings(rings) -> list[np.ndarray]:
    if isinstance(rings, np.ndarray) and rings.ndim == 2:
        rings = [rings]
    out = []
    for k, r in enumerate(rings):
        a = np.asarray(r, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != 2:
            raise InvalidShapeError(f"ring {k} must have shape (n, 2), got {a.shape}")
        if len(a) < 3:
            raise InvalidShapeError(f"ring {k} must have at least 3 vertices, got {len(a)}")
        if not np.isfinite(a).all():
            raise InvalidShapeError(f"ring {k} has non-finite coordinates")
        out.append(a)
    if not out:
        raise InvalidShapeError("expected at least one ring, got none")
    return out


def find_self_intersection(
    rings: list[np.ndarray], *, method: Method = "auto"
) -> SelfIntersection | None:
    """Find where polygon rings cross or touch, exactly.

    The rings are a valid polygon boundary in the strict sense when no two
    segments share a point, except that two consecutive segments of one ring
    share their common vertex and nothing else.  So a fold-back spike, a
    vertex on another segment, a collinear overlap, a ring of three collinear
    points and a hole touching the exterior at a single point are all
    intersections.  Whether holes lie inside the exterior is not checked.

    Parameters
    ----------
    rings : list of (n_i, 2) array_like of float
        Ring 0 is the exterior, the others are holes.  Each ring is closed
        implicitly (no repeated closing vertex), has ``n_i >= 3`` vertices,
        finite coordinates and no consecutive duplicates.  Segment ``k`` of a
        ring runs from vertex ``k`` to vertex ``(k + 1) % n_i``.
    method : {"auto", "grid", "sweep"}, optional
        How candidate pairs are found: ``"grid"`` hashes segments into cells
        (vectorized, fast for short segments), ``"sweep"`` runs a
        Shamos-Hoey plane sweep (O(n log n) for any input), ``"auto"``
        (default) uses the grid unless its estimated cost is too high.  The
        answer (None or not) does not depend on the method.

    Returns
    -------
    SelfIntersection or None
        None when the rings are valid; otherwise ``(x, y, what)``: a point at
        the first problem found (a crossing point, or the touching vertex)
        and a short description such as ``"ring 0 segments 4 and 17 cross"``
        or ``"ring 0 touches ring 1 (vertex 3 of ring 1 lies on segment 0 of
        ring 0)"``.

    Raises
    ------
    InvalidShapeError
        If a ring does not have shape (n, 2) with n >= 3, or is not finite.
    InvalidParameterError
        If `method` is not one of the allowed strings.

    Notes
    -----
    Exact: every sign is certified by a float64 error bound or recomputed
    exactly (error-free transformations, then integer arithmetic).  The
    reported point of a crossing is computed in floating point.

    Examples
    --------
    >>> import numpy as np
    >>> square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> find_self_intersection([square]) is None
    True
    >>> bowtie = np.array([[0.0, 0.0], [2.0, 2.0], [2.0, 0.0], [0.0, 2.0]])
    >>> find_self_intersection([bowtie])
    SelfIntersection(x=1.0, y=1.0, what='ring 0 segments 0 and 2 cross')
    >>> hole = np.array([[0.0, 0.0], [0.5, 0.5], [0.5, 0.2]])  # touches (0, 0)
    >>> find_self_intersection([square, hole]).what
    'ring 0 touches ring 1 (vertex 0 of ring 0 coincides with vertex 0 of ring 1)'
    """
    as_choice(method, "method", _METHODS)
    rg = _Rings(_as_rings(rings))
    with np.errstate(all="ignore"):
        found = _check_folds(rg)
        if found is not None:
            return found
        if method != "sweep":
            try:
                return _grid(rg, budget=method == "auto")
            except _TooCostly:
                pass
        order, found = _check_duplicates(rg)
        if found is not None:
            return found
        return _Sweep(rg, order).run(order)
