"""Geometric primitives, each written once and shared by every module.

Inside corral, polygons are ``(n, 2)`` float64 arrays (no repeated closing
vertex) and point sets ``(k, 2)``; these functions trust their input (the
public entry points validate it once).  Shapely geometries appear only where
GEOS does the work (:func:`erode_verified`).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "clear_flags",
    "close_pairs",
    "cross",
    "erode_verified",
    "geos_flags_dropped",
    "nearest_on_polygon",
    "PolygonNearest",
    "point_segment_distance",
    "signed_area",
]

#: Up to this many points, :func:`close_pairs` compares all pairs; above, a KD-tree.
CLOSE_PAIRS_BRUTE_FORCE = 256

#: :class:`PolygonNearest` widens each cell's reach by this fraction of its
#: diagonal and of the coordinates' size (rounding of the measured distances).
_GRID_SLACK = 1e-6
#: The most cells of a :class:`PolygonNearest` grid along a side (larger cells beyond).
_GRID_SIDE = 64
#: The candidate counts of the passes of :class:`PolygonNearest` (cells with more:
#: every edge).
_GRID_TIERS = (4, 16)


def _drop_flags(kind: str, flag: int) -> None:
    """Receives the floating-point flags a GEOS call leaves (ignored)."""


def geos_flags_dropped():
    """numpy's error state for a GEOS call whose floating-point flags mean nothing.

    GEOS handles the IEEE special values itself, yet it can leave a flag such as
    divide-by-zero raised (seen after a physics simulation in the same process), which
    the next numpy ufunc would report as a warning.  In "call" mode numpy reads, and so
    clears, the flags after each call and hands them to a no-op ("ignore" would leave
    them set for the next, unrelated ufunc).

    >>> with geos_flags_dropped():
    ...     float(np.divide(1.0, 0.0))
    inf
    """
    return np.errstate(all="call", call=_drop_flags)


def clear_flags() -> None:
    """Read and drop the floating-point flags a foreign library left raised (the
    physics engine and GEOS do): else the next numpy ufunc, anywhere, reports them
    as a warning.

    >>> clear_flags()
    """
    with geos_flags_dropped():
        np.add(0.0, 0.0)


def cross(o, a, b):
    """The orientation of ``o -> a -> b``: ``(a - o) x (b - o)``, positive when
    counter-clockwise.  Broadcasts over leading axes.

    >>> float(cross(np.array([0.0, 0.0]), np.array([1.0, 0.0]), np.array([0.0, 1.0])))
    1.0
    """
    o, a, b = np.asarray(o), np.asarray(a), np.asarray(b)
    return ((a[..., 0] - o[..., 0]) * (b[..., 1] - o[..., 1])
            - (a[..., 1] - o[..., 1]) * (b[..., 0] - o[..., 0]))


def signed_area(ring: np.ndarray) -> float:
    """Signed area of a closed ring, positive when counter-clockwise.

    Computed relative to the first vertex, which keeps it exact enough for
    rings far from the origin.

    >>> signed_area(np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]))
    0.5
    """
    d = ring - ring[0]
    x, y = d[:, 0], d[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def point_segment_distance(pts: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances from points (k, 2) to segments ``a -> b`` (m, 2): (k, m).

    >>> point_segment_distance(np.array([[0.5, 1.0], [2.0, 0.0]]),
    ...                        np.array([[0.0, 0.0]]), np.array([[1.0, 0.0]])).tolist()
    [[1.0], [1.0]]
    """
    ex, ey = (b - a).T
    ee = np.maximum(ex * ex + ey * ey, np.finfo(float).tiny)
    dx = pts[:, 0, None] - a[:, 0]
    dy = pts[:, 1, None] - a[:, 1]
    t = np.clip((dx * ex + dy * ey) / ee, 0.0, 1.0)
    return np.hypot(dx - t * ex, dy - t * ey)


def nearest_on_polygon(px: np.ndarray, py: np.ndarray, poly: np.ndarray):
    """Nearest points ``(x, y)`` of a closed polygon's boundary to ``(px, py)``.

    ``px`` and ``py`` have any common shape; so have the results.

    >>> x, y = nearest_on_polygon(np.array([2.0]), np.array([0.5]),
    ...                           np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]))
    >>> x.tolist(), y.tolist()
    ([1.0], [0.5])
    """
    ex, ey = (np.concatenate([poly[1:], poly[:1]]) - poly).T
    return _nearest_of(px[..., None], py[..., None], poly[:, 0], poly[:, 1], ex, ey)


def _nearest_of(px, py, ax, ay, ex, ey, valid=None):
    """The nearest of the points of segments ``a -> a + e`` to points ``(px,
    py)``, the segments along the last axis (broadcast against the points',
    of length 1); ``valid``: which segments count (default all).  The first
    of equally near segments wins."""
    ee = np.maximum(ex * ex + ey * ey, np.finfo(float).tiny)
    dx, dy = px - ax, py - ay
    t = np.clip((dx * ex + dy * ey) / ee, 0.0, 1.0)
    qx, qy = ax + t * ex, ay + t * ey
    dist = (px - qx) ** 2 + (py - qy) ** 2
    if valid is not None:
        dist = np.where(valid, dist, np.inf)
    k = np.argmin(dist, axis=-1)
    rows = np.arange(k.size)  # each point's nearest of its candidates
    qx, qy = qx.reshape(k.size, qx.shape[-1]), qy.reshape(k.size, qy.shape[-1])
    return qx[rows, k.ravel()].reshape(k.shape), qy[rows, k.ravel()].reshape(k.shape)


class PolygonNearest:
    """:func:`nearest_on_polygon` for one polygon and many calls, the same points.

    A grid of square cells of side ``cell`` covers ``box``; a point in a cell
    is measured only against the edges that may be nearest to some point of
    the cell: those within the cell's diagonal of the cell center's nearest
    distance (a point ``p`` within half the diagonal ``h`` of the center
    ``c`` is nearest to an edge ``e`` with ``d(c, e) <= d(p, e) + h <= d(p,
    e_c) + h <= d(c, e_c) + 2 h``), with :data:`_GRID_SLACK` for rounding, in
    the polygon's edge order (equally near edges: the first wins, as in
    :func:`nearest_on_polygon`).  Points outside the grid are measured
    against every edge.

    >>> sq = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    >>> near = PolygonNearest(sq, (-1.0, -1.0, 2.0, 2.0), 0.25)
    >>> px, py = np.array([2.0, 0.25, 5.0]), np.array([0.5, 0.5, 5.0])
    >>> x, y = near(px, py)
    >>> x.tolist(), y.tolist()
    ([1.0, 0.0, 1.0], [0.5, 0.5, 1.0])
    >>> all(np.array_equal(u, v) for u, v in zip((x, y), nearest_on_polygon(px, py, sq)))
    True
    """

    def __init__(self, poly: np.ndarray, box, cell: float):
        self.poly = poly
        nxt = np.concatenate([poly[1:], poly[:1]])
        self.ax, self.ay = poly[:, 0], poly[:, 1]
        self.ex, self.ey = (nxt - poly).T
        x0, y0, x1, y1 = (float(v) for v in box)
        self.cell = max(float(cell), (x1 - x0) / _GRID_SIDE, (y1 - y0) / _GRID_SIDE)
        self.origin = np.array([x0, y0])
        self.cols = max(1, int(np.ceil((x1 - x0) / self.cell)))
        self.rows = max(1, int(np.ceil((y1 - y0) / self.cell)))
        ij = np.indices((self.cols, self.rows)).reshape(2, -1).T
        centers = self.origin + (ij + 0.5) * self.cell
        d = point_segment_distance(centers, poly, nxt)
        scale = float(np.abs(poly).max()) + abs(x0) + abs(y0) + self.cell
        reach = (d.min(1, keepdims=True) + np.sqrt(2.0) * self.cell * (1.0 + _GRID_SLACK)
                 + _GRID_SLACK * scale)
        cand = d <= reach
        self.count = cand.sum(1)                            # (cells,) candidate edges
        self.index = np.argsort(~cand, axis=1, kind="stable")[:, : int(self.count.max())]
        self.valid = np.take_along_axis(cand, self.index, 1)

    def __call__(self, px: np.ndarray, py: np.ndarray):
        """Nearest points ``(x, y)`` of the polygon's boundary to ``(px, py)`` (any
        common shape); the cells are taken in tiers of at most :data:`_GRID_TIERS`
        candidates (each tier one pass), the points of the others and those
        outside the grid against every edge."""
        x, y = np.ravel(px), np.ravel(py)
        i = np.floor((x - self.origin[0]) / self.cell)
        j = np.floor((y - self.origin[1]) / self.cell)
        grid = (i >= 0) & (i < self.cols) & (j >= 0) & (j < self.rows)
        cell = np.where(grid, i * self.rows + j, 0).astype(np.int64)
        count = np.where(grid, self.count[cell], _GRID_TIERS[-1] + 1)  # outside: every edge
        qx, qy = np.empty(len(x)), np.empty(len(x))
        low = 0
        for top in _GRID_TIERS:
            sel = np.flatnonzero((count > low) & (count <= top))
            low = top
            if not len(sel):
                continue
            c = cell[sel]
            J = self.index[c, :top]
            qx[sel], qy[sel] = _nearest_of(x[sel, None], y[sel, None], self.ax[J], self.ay[J],
                                           self.ex[J], self.ey[J], self.valid[c, :top])
        rest = count > low
        if rest.any():
            qx[rest], qy[rest] = nearest_on_polygon(x[rest], y[rest], self.poly)
        return qx.reshape(np.shape(px)), qy.reshape(np.shape(px))


def close_pairs(points: np.ndarray, reach: float):
    """Index pairs ``i < j`` of points closer than ``reach`` (strictly), and
    their distances: ``(i, j, d)``, sorted by ``(i, j)``.

    All pairs are compared up to :data:`CLOSE_PAIRS_BRUTE_FORCE` points, a
    KD-tree (scipy) finds candidates beyond; both give the same answer.

    >>> i, j, d = close_pairs(np.array([[0.0, 0.0], [0.5, 0.0], [3.0, 0.0]]), 1.0)
    >>> i.tolist(), j.tolist(), d.tolist()
    ([0], [1], [0.5])
    """
    P = np.asarray(points, dtype=np.float64)
    n = len(P)
    if n < 2 or not reach > 0:
        z = np.zeros(0, np.int64)
        return z, z, np.zeros(0)
    if n <= CLOSE_PAIRS_BRUTE_FORCE:
        i, j = np.triu_indices(n, 1)
    else:
        from scipy.spatial import cKDTree

        pairs = cKDTree(P).query_pairs(reach, output_type="ndarray")
        if len(pairs) == 0:
            z = np.zeros(0, np.int64)
            return z, z, np.zeros(0)
        pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
        i, j = pairs[:, 0].astype(np.int64), pairs[:, 1].astype(np.int64)
    d = np.hypot(P[i, 0] - P[j, 0], P[i, 1] - P[j, 1])
    keep = d < reach
    return i[keep], j[keep], d[keep]


def erode_verified(geom, d: float, *, quad_segs: int = 16, deeper: float = 2e-3,
                   tries: int = 8):
    """A region inside ``geom`` whose every point is at distance ``>= d`` from
    ``geom``'s boundary: GEOS's inward buffer, checked exactly (``covers`` and
    the boundary distance) and redone a little deeper until it passes.

    The buffer's arcs are polygons, so the first try already goes
    ``d / cos(pi / (4 quad_segs))`` deep (the chord of an arc step lies that
    much inside the arc), then ``deeper`` relatively more, doubling each try.

    Parameters
    ----------
    geom : shapely geometry
        A polygonal region.
    d : float
        The erosion depth, ``> 0`` (``<= 0`` returns ``geom``).

    Returns
    -------
    shapely geometry
        Possibly empty (nothing is left, or no try passed the check).

    Examples
    --------
    >>> import shapely
    >>> e = erode_verified(shapely.box(0, 0, 2, 2), 0.5)
    >>> bool(shapely.box(0, 0, 2, 2).covers(e)), 0.99 < e.area < 1.0
    (True, True)
    """
    import shapely

    if d <= 0:
        return geom
    bnd = geom.boundary
    depth = d / np.cos(np.pi / (4 * quad_segs))
    extra = deeper
    for _ in range(tries):
        e = shapely.make_valid(geom.buffer(-depth * (1.0 + extra), quad_segs=quad_segs))
        if e.is_empty:
            return e
        if geom.covers(e) and _lines_distance(e.boundary, bnd) >= d:
            return e
        extra *= 2.0
    return shapely.Polygon()


#: Above this many segments, :func:`_lines_distance` goes through a tree.
_TREE_SEGMENTS = 2000


def _segments(lines) -> np.ndarray:
    """The segments (k, 2, 2) of a (multi)linestring."""
    import shapely

    parts = shapely.get_parts(lines)
    return np.concatenate([np.stack([c[:-1], c[1:]], axis=1)
                           for c in map(shapely.get_coordinates, parts)])


def _lines_distance(a, b) -> float:
    """The distance between two (multi)linestrings: GEOS's, or for long ones
    the least over ``a``'s segments of the distance to the nearest of ``b``'s
    (a tree of ``b``'s segments): the same minimum over segment pairs."""
    import shapely

    na, nb = shapely.get_num_coordinates(a), shapely.get_num_coordinates(b)
    if min(na, nb) <= _TREE_SEGMENTS:
        return float(shapely.distance(a, b))
    tree = shapely.STRtree(shapely.linestrings(_segments(b)))
    _, dist = tree.query_nearest(shapely.linestrings(_segments(a)), return_distance=True,
                                 all_matches=False)
    return float(dist.min())
