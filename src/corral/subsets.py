"""Convex subsets of a nonconvex object, as wide as we can make them, with a proven bound.

Lemma 3 of Sudsang [1]_ captures a nonconvex object ``A`` through a convex
subset ``B ⊂ A``: robots whose consecutive gaps are below ``W(B) + 2r``
capture ``A``.  The wider ``B``, the fewer robots are needed.  The paper
takes ``B`` from a convex partition (Section 3) and notes that this does not
find the widest subset.  :func:`convex_subset` offers:

``"partition"``
    The paper's route: a constrained Delaunay triangulation of ``A`` (GEOS,
    holes respected), merged into convex pieces by Hertel and Mehlhorn's
    rule [2]_ (drop a diagonal when both its ends stay convex); the widest
    piece.
``"optimize"``
    A search for the widest convex subset.  Candidates: the regular 64-gon
    inscribed in the largest inscribed circle (width ``2R cos(pi/64)``), the
    partition pieces, and convex regions grown from seed points (the circle's
    centre and the widest pieces) in the manner of IRIS [3]_: every reflex
    vertex of ``A`` that reaches into the region gets a supporting line
    through it (a line with the vertex's exterior wedge on its far side),
    nearest first; the region is the component of ``A ∩ (half-planes)``
    around the seed, which is convex once no reflex vertex is left inside.
    The angles of the supporting lines are then improved by a seeded local
    search that keeps every polygon convex and inside ``A``.
``"best"``
    The widest of the above (``"optimize"`` already contains the
    partition pieces; ``"optimal-partition"`` is included for polygons
    without holes of at most 150 vertices).

``"optimal-partition"``
    The paper's "fewest pieces" heuristic done exactly: a minimum convex
    partition without Steiner points (:func:`minimum_convex_partition`,
    Keil's dynamic program over diagonals [5]_), the widest piece.  Simple
    polygons only (with holes the problem is NP-hard) and at most
    ``max_vertices`` vertices (cubic time).

**Bounds.**  Every convex ``K ⊂ A`` has inradius ``r(K) <= R``, the radius of
the largest disc in ``A``, and in the plane ``W(K) <= 3 r(K)`` (Steinhagen's
inequality [4]_, equality for the equilateral triangle).  The disc of radius
``R`` is itself a convex subset of width ``2R``.  So the widest convex subset
has ``2R <= W* <= 3R``.  corral certifies ``R`` from both sides: a lower
value ``R_lo`` is the exact distance to the boundary at a found centre, and an
upper value ``R_hi`` comes from a branch and bound over grid cells with the
1-Lipschitz distance function (a cell of half-diagonal ``s`` whose centre is
at signed distance ``d`` holds no point farther than ``d + s``).  The result
reports ``bounds = (2 R_lo, 3 R_hi)`` and ``fraction = width / (3 R_hi)``, a
certified lower bound on ``width / W*``.

**Soundness.**  Every returned polygon is the convex hull of a candidate,
checked with an exact ``covers`` against ``A`` (holes included) and shrunk
toward its centroid by a relative ``1e-12`` steps until it passes; the
reported width is the :func:`~corral.width.width` of the returned polygon.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
.. [2] S. Hertel and K. Mehlhorn, "Fast triangulation of simple polygons",
   FCT 1983, LNCS 158, pp. 207-218.
.. [3] R. Deits and R. Tedrake, "Computing large convex regions of
   obstacle-free space through semidefinite programming", WAFR 2014.
.. [4] P. Steinhagen, "Über die grösste Kugel in einer konvexen
   Punktmenge", Abh. Math. Sem. Univ. Hamburg 1, 1922; see also
   H. G. Eggleston, *Convexity*, Cambridge 1958.
.. [5] J. M. Keil, "Decomposing a polygon into simpler components", SIAM J.
   Comput. 14(4), 1985; J. M. Keil and J. Snoeyink, "On the time bound for
   convex decomposition of simple polygons", IJCGA 12(3), 2002.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np

from ._checks import as_int
from .errors import InvalidParameterError
from .shapes import Shape, as_shape
from .width import convex_hull, width

__all__ = [
    "METHODS",
    "ConvexSubset",
    "convex_pieces",
    "convex_subset",
    "default_subset",
    "inradius_bounds",
    "minimum_convex_partition",
]

#: Methods accepted by :func:`convex_subset`.
METHODS = ("best", "partition", "optimal-partition", "optimize")
_BEST_OPTIMAL_LIMIT = 150
#: How many default subsets (one per shape digest) are kept in memory.
_CACHE_SIZE = 256
_DEFAULT_CACHE: OrderedDict[str, "ConvexSubset"] = OrderedDict()


@dataclass(frozen=True, eq=False)
class ConvexSubset:
    """A convex polygon inside an object, its width and the bounds on the optimum.

    Attributes
    ----------
    polygon : (k, 2) float array
        The convex subset ``B``: counter-clockwise, strictly convex, inside
        the object (checked exactly).
    width : float
        ``W(B)``, the width of ``polygon``.
    method : str
        The method that produced ``polygon`` (for ``"best"``, the winner:
        ``"partition"``, ``"circle"`` or ``"optimize"``).
    bounds : (float, float)
        ``(2 R_lo, 3 R_hi)``: certified bounds on the width ``W*`` of the
        widest convex subset of the object.
    inradius : float
        ``R_lo``, a certified lower value of the largest inscribed radius.
    inradius_upper : float
        ``R_hi``, a certified upper value of it.
    fraction : float
        ``width / (3 R_hi)``: ``width >= fraction * W*``.
    circle : ((2,) float array, float)
        Centre and radius ``R_lo`` of an inscribed circle.
    pieces : tuple of (m, 2) float arrays
        The convex partition pieces (for plotting).
    candidates : dict of str to float
        The width each method reached.
    """

    polygon: np.ndarray
    width: float
    method: str
    bounds: tuple[float, float]
    inradius: float
    inradius_upper: float
    fraction: float
    circle: tuple[np.ndarray, float] = field(repr=False)
    pieces: tuple[np.ndarray, ...] = field(repr=False, default=())
    candidates: dict = field(default_factory=dict)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "polygon": np.asarray(self.polygon).tolist(),
            "width": float(self.width),
            "method": self.method,
            "bounds": [float(self.bounds[0]), float(self.bounds[1])],
            "inradius": float(self.inradius),
            "inradius_upper": float(self.inradius_upper),
            "fraction": float(self.fraction),
            "circle": {"center": np.asarray(self.circle[0]).tolist(),
                       "radius": float(self.circle[1])},
            "pieces": [np.asarray(p).tolist() for p in self.pieces],
            "candidates": {k: float(v) for k, v in self.candidates.items()},
        }


# ----------------------------------------------------------------------------- inradius


def inradius_bounds(shape, *, rel: float = 1e-3, max_cells: int = 400_000):
    """Certified bounds on the radius of the largest disc inside an object.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object (holes respected).
    rel : float
        Target relative gap ``R_hi / R_lo - 1``.
    max_cells : int
        Work limit of the branch and bound; when it is reached the (valid)
        upper value is looser than ``rel``.

    Returns
    -------
    center : (2,) float array
        A point inside the object.
    r_lo : float
        The exact distance from ``center`` to the boundary (a disc of this
        radius at ``center`` lies in the object).
    r_hi : float
        No disc of radius ``> r_hi`` lies in the object.

    Examples
    --------
    >>> c, lo, hi = inradius_bounds([[0, 0], [4, 0], [4, 2], [0, 2]])
    >>> bool(0.999 <= lo <= 1.0 <= hi <= 1.001 * lo + 1e-12)
    True
    """
    import shapely

    A = as_shape(shape)
    geom = A.geometry
    x0, y0, x1, y1 = A.bounds
    extent = max(x1 - x0, y1 - y0)
    line = shapely.maximum_inscribed_circle(geom, extent * 1e-4)
    c0 = np.asarray(line.coords[0], dtype=np.float64)
    best_c = c0
    best = float(-A.signed_distance(c0[None])[0])
    # branch and bound over square cells (half side s, half diagonal s*sqrt2)
    n0 = 32
    s = extent / n0 / 2
    gx = x0 + s + 2 * s * np.arange(int(np.ceil((x1 - x0) / (2 * s))) + 1)
    gy = y0 + s + 2 * s * np.arange(int(np.ceil((y1 - y0) / (2 * s))) + 1)
    X, Y = np.meshgrid(gx, gy)
    cells = np.c_[X.ravel(), Y.ravel()]
    r_hi = None
    total = 0
    while len(cells):
        d = -A.signed_distance(cells)
        total += len(cells)
        k = int(np.argmax(d))
        if d[k] > best:
            best, best_c = float(d[k]), cells[k].copy()
        ub = d + s * np.sqrt(2.0) * (1 + 1e-12)
        keep = ub > best * (1 + rel)
        cells = cells[keep]
        if total + 4 * len(cells) > max_cells or s < extent * 1e-12:
            r_hi = float(max(best * (1 + rel), ub[keep].max(initial=-np.inf)))
            break
        s = s / 2
        off = np.array([[-s, -s], [s, -s], [-s, s], [s, s]])
        cells = (cells[:, None, :] + off[None]).reshape(-1, 2)
    if r_hi is None:
        r_hi = best * (1 + rel)
    return best_c, best, r_hi


# ----------------------------------------------------------------------------- partition


def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def convex_pieces(shape) -> list[np.ndarray]:
    """A convex partition by Hertel–Mehlhorn on a constrained Delaunay triangulation.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object; holes are respected (the triangulation is constrained
        by every ring).

    Returns
    -------
    list of (m, 2) float arrays
        Convex pieces, counter-clockwise, whose union is the object; no piece
        has a reflex vertex, and no diagonal between two pieces can be
        removed without creating one (Hertel–Mehlhorn: at most 4 times the
        minimum number of pieces).

    Examples
    --------
    >>> pieces = convex_pieces([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
    >>> from corral.shapes import signed_area
    >>> len(pieces) <= 4, round(sum(signed_area(p) for p in pieces), 12)
    (True, 3.0)
    """
    import shapely

    A = as_shape(shape)
    if A.is_convex:
        return [convex_hull(A.exterior)]
    tris = shapely.constrained_delaunay_triangles(A.geometry)
    polys = [g for g in getattr(tris, "geoms", [tris]) if not g.is_empty]
    coords = np.array([np.asarray(g.exterior.coords)[:3] for g in polys])  # (t, 3, 2)
    flat = coords.reshape(-1, 2)
    verts, inv = np.unique(flat, axis=0, return_inverse=True)
    tri = inv.reshape(-1, 3)
    # orient counter-clockwise
    a, b, c = verts[tri[:, 0]], verts[tri[:, 1]], verts[tri[:, 2]]
    cw = ((b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])) < 0
    tri[cw] = tri[cw][:, ::-1]
    pieces: dict[int, list[int]] = {i: list(map(int, t)) for i, t in enumerate(tri)}
    owner: dict[tuple[int, int], int] = {}
    for i, t in pieces.items():
        for k in range(3):
            owner[(t[k], t[(k + 1) % 3])] = i
    diagonals = [(u, v) for (u, v) in owner if (v, u) in owner and u < v]
    # longest diagonals first: merging across them tends to give wider pieces
    lengths = [float(np.hypot(*(verts[u] - verts[v]))) for u, v in diagonals]
    order = np.argsort(lengths)[::-1]
    for idx in order:
        u, v = diagonals[idx]
        p, q = owner.get((u, v)), owner.get((v, u))
        if p is None or q is None or p == q:
            continue
        P, Q = pieces[p], pieces[q]
        iu = P.index(u)  # P has u -> v
        jv = Q.index(v)  # Q has v -> u
        walk_p = [P[(iu + 1 + k) % len(P)] for k in range(len(P))]  # v ... u
        walk_q = [Q[(jv + 1 + k) % len(Q)] for k in range(len(Q))]  # u ... v
        merged = walk_p + walk_q[1:-1]  # v, ..., u, q..., (v closes)
        m = len(merged)
        iu_m = len(walk_p) - 1
        ok = True
        for i in (0, iu_m):
            o = verts[merged[i]]
            pv, nx = verts[merged[i - 1]], verts[merged[(i + 1) % m]]
            if _cross(pv, o, nx) < 0:
                ok = False
                break
        if not ok:
            continue
        del pieces[q]
        pieces[p] = merged
        del owner[(u, v)], owner[(v, u)]
        for k in range(m):
            owner[(merged[k], merged[(k + 1) % m])] = p
    return [verts[np.array(P)] for P in pieces.values()]


# ----------------------------------------------------------------------------- minimum partition


def _orient2(p, q, r):
    return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])


def _angle(o, u, v):
    """Unsigned angle at o between o->u and o->v."""
    a, b = u - o, v - o
    return abs(np.arctan2(a[0] * b[1] - a[1] * b[0], a @ b))


def _mcp_tables(P, valid):
    """Keil's tables for the CCW polygon P (n, 2); ``valid[i, j]`` (i < j) marks
    edges and interior diagonals.

    ``f[(i, j)]`` is the fewest convex pieces of the sub-polygon ``i..j``;
    ``S[(i, j)]`` the Pareto list of ``(first, last, entry)``: the neighbours
    of ``i`` and ``j`` in the piece on the chord, with the back pointer
    ``entry = (first, last, k, left, right, merged_left, merged_right)``.
    """
    n = len(P)
    INF = 10**9
    f = {}
    S = {}
    for i in range(n - 1):
        f[(i, i + 1)] = 0
    for span in range(2, n):
        for i in range(0, n - span):
            j = i + span
            if not valid[i, j]:
                continue
            best = INF
            entries = []
            for k in range(i + 1, j):
                if not (valid[i, k] and valid[k, j]):
                    continue
                if _orient2(P[i], P[k], P[j]) <= 0:
                    continue
                fl, fr = f.get((i, k), INF), f.get((k, j), INF)
                if fl >= INF or fr >= INF:
                    continue
                base = fl + fr + 1
                if base - 2 > best:
                    continue
                SL = S.get((i, k), [None]) if k > i + 1 else [None]
                SR = S.get((k, j), [None]) if j > k + 1 else [None]
                for sl in SL:
                    for sr in SR:
                        for mL in ((1, 0) if sl is not None else (0,)):
                            if mL and _orient2(P[j], P[i], P[sl[0]]) < 0:
                                continue
                            for mR in ((1, 0) if sr is not None else (0,)):
                                if mR and _orient2(P[sr[1]], P[j], P[i]) < 0:
                                    continue
                                prv = sl[1] if mL else i
                                nxt = sr[0] if mR else j
                                if (mL or mR) and _orient2(P[prv], P[k], P[nxt]) < 0:
                                    continue
                                cost = base - mL - mR
                                if cost > best:
                                    continue
                                if cost < best:
                                    best, entries = cost, []
                                first = sl[0] if mL else k
                                last = sr[1] if mR else k
                                entries.append((first, last, k, sl if mL else None,
                                                sr if mR else None, mL, mR))
            if best >= INF:
                continue
            f[(i, j)] = best
            # Pareto on (alpha, beta)
            cand = {}
            for e in entries:
                key = (e[0], e[1])
                if key not in cand:
                    cand[key] = e
            lst = []
            for (first, last), e in cand.items():
                a = _angle(P[i], P[j], P[first])
                b = _angle(P[j], P[i], P[last])
                lst.append((a, b, e))
            lst.sort(key=lambda t: (t[0], t[1]))
            pareto = []
            bmin = np.inf
            for a, b, e in lst:
                if b < bmin:
                    pareto.append((e[0], e[1], e))
                    bmin = b
            S[(i, j)] = pareto
    return f, S


def _mcp_build(P, S, i, j, e):
    """Pieces from the back pointers: (the chord's piece i..j, the other pieces)."""
    _, _, k, slE, srE, mL, mR = e

    def side(a, b, sE, m):
        if m:
            pc, oth = _mcp_build(P, S, a, b, sE[2])
            return pc, oth
        if b > a + 1:
            pc, oth = _mcp_build(P, S, a, b, S[(a, b)][0][2])
            return [a, b], [pc] + oth
        return [a, b], []
    Lp, Lo = side(i, k, slE, mL)
    Rp, Ro = side(k, j, srE, mR)
    return Lp + Rp[1:], Lo + Ro


def minimum_convex_partition(shape, *, max_vertices: int = 300) -> list[np.ndarray]:
    """A minimum convex partition of a simple polygon (no Steiner points).

    Dynamic program over the sub-polygons cut off by diagonals (Keil [5]_):
    the piece on a diagonal ``(i, j)`` is a triangle ``(i, k, j)``, possibly
    merged with the pieces across ``(i, k)`` and ``(k, j)``.  Only optimal
    sub-partitions are kept (a sub-partition with one more piece can save at
    most the one merge it enables), and of those only the Pareto-narrowest
    pairs of angles that the diagonal's piece makes at ``i`` and ``j``
    (a narrower angle merges whenever a wider one does).  Checked against
    exhaustive search on random polygons in the tests.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        A simple polygon without holes.
    max_vertices : int
        Refuse larger inputs (the time grows as ``n^3``).

    Returns
    -------
    list of (m, 2) float arrays
        The fewest convex pieces (counter-clockwise) whose vertices are
        polygon vertices and whose union is the polygon.

    Raises
    ------
    InvalidParameterError
        Holes, or more than ``max_vertices`` vertices.

    Examples
    --------
    >>> len(minimum_convex_partition([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]))
    2
    """
    import shapely

    A = as_shape(shape)
    if A.holes:
        raise InvalidParameterError(
            "minimum_convex_partition needs a polygon without holes "
            f"(with holes the problem is NP-hard); this one has {len(A.holes)}"
        )
    P = A.exterior
    n = len(P)
    if n > max_vertices:
        raise InvalidParameterError(
            f"minimum_convex_partition: {n} vertices exceed max_vertices={max_vertices} "
            "(cubic time); raise max_vertices or use method='partition'"
        )
    if A.is_convex:
        return [P.copy()]
    valid = np.zeros((n, n), dtype=bool)
    ii, jj = np.triu_indices(n, 2)
    lines = shapely.linestrings(np.stack([P[ii], P[jj]], axis=1))
    # the diagonal's interior lies in the polygon's interior
    ok = shapely.relate_pattern(A.geometry, lines, "T**F**F**")
    valid[ii[ok], jj[ok]] = True
    idx = np.arange(n - 1)
    valid[idx, idx + 1] = True
    valid[0, n - 1] = True
    _, S = _mcp_tables(P, valid)
    top, others = _mcp_build(P, S, 0, n - 1, S[(0, n - 1)][0][2])
    return [P[np.array(p)] for p in [top, *others]]


# ----------------------------------------------------------------------------- certification


def _certify(A: Shape, pts: np.ndarray) -> np.ndarray | None:
    """The convex hull of ``pts``, shrunk until ``A`` covers it; None if it fails."""
    import shapely

    hull = convex_hull(pts)
    if len(hull) < 3:
        return None
    geom = A.geometry
    cen = hull.mean(axis=0)
    for k in range(20):
        f = 1.0 - (0.0 if k == 0 else 1e-12 * 4.0 ** (k - 1))
        h = cen + f * (hull - cen)
        if geom.covers(shapely.Polygon(h)):
            return h
    return None


# ----------------------------------------------------------------------------- growth


def _quick_width(poly: np.ndarray) -> float:
    """Width of a convex polygon (k, 2): min over edges of the farthest vertex.

    Used only as the objective of the search; results report
    :func:`corral.width.width`.
    """
    e = np.roll(poly, -1, axis=0) - poly
    ln = np.hypot(e[:, 0], e[:, 1])
    ok = ln > 0
    e, base, ln = e[ok], poly[ok], ln[ok]
    if len(e) < 3:
        return 0.0
    rel = poly[None, :, :] - base[:, None, :]
    h = np.abs(e[:, None, 0] * rel[..., 1] - e[:, None, 1] * rel[..., 0]) / ln[:, None]
    return float(h.max(axis=1).min())


class _Grower:
    """Convex regions of A bounded by supporting lines at reflex vertices."""

    def __init__(self, A: Shape):
        import shapely

        self.A = A
        self.geom = A.geometry
        shapely.prepare(self.geom)
        pos, lo, hi = [], [], []
        for ring in (A.exterior, *A.holes):
            prv, nxt = np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0)
            a, b = prv - ring, nxt - ring  # the two boundary rays
            turn = (ring[:, 0] - prv[:, 0]) * (nxt[:, 1] - ring[:, 1]) - (
                ring[:, 1] - prv[:, 1]) * (nxt[:, 0] - ring[:, 0])
            for k in np.flatnonzero(turn < 0):  # reflex (interior on the left)
                aa, bb = a[k], b[k]
                if aa[0] * bb[1] - aa[1] * bb[0] < 0:
                    aa, bb = bb, aa  # now bb is counter-clockwise from aa
                alpha, beta = np.arctan2(aa[1], aa[0]), np.arctan2(bb[1], bb[0])
                if beta < alpha:
                    beta += 2 * np.pi
                # normals n with n.a >= 0 and n.b >= 0: [beta - pi/2, alpha + pi/2]
                pos.append(ring[k])
                lo.append(beta - np.pi / 2)
                hi.append(alpha + np.pi / 2)
        self.pos = np.array(pos).reshape(-1, 2)
        self.lo = np.array(lo)
        self.hi = np.array(hi)
        x0, y0, x1, y1 = A.bounds
        pad = 0.01 * max(x1 - x0, y1 - y0)
        self.box = np.array([[x0 - pad, y0 - pad], [x1 + pad, y0 - pad],
                             [x1 + pad, y1 + pad], [x0 - pad, y1 + pad]])
        self.scale = max(x1 - x0, y1 - y0)
        self.evals = 0

    def default_t(self, k: int, c: np.ndarray) -> float:
        """Line parameter whose normal is closest to the direction c -> vertex."""
        d = self.pos[k] - c
        phi = np.arctan2(d[1], d[0])
        lo, hi = self.lo[k], self.hi[k]
        mid = 0.5 * (lo + hi)
        phi = mid + (phi - mid + np.pi) % (2 * np.pi) - np.pi  # nearest turn to mid
        if hi - lo <= 0:
            return 0.5
        return float(np.clip((phi - lo) / (hi - lo), 0.0, 1.0))

    @staticmethod
    def _clip(poly: np.ndarray, n: np.ndarray, off: float) -> np.ndarray:
        """Convex polygon ∩ {x : n.x <= off} (vectorized Sutherland–Hodgman)."""
        s = poly @ n - off
        ins = s <= 0
        if ins.all():
            return poly
        if not ins.any():
            return poly[:0]
        j = np.roll(np.arange(len(poly)), -1)
        cr = np.flatnonzero(ins != ins[j])
        t = s[cr] / (s[cr] - s[j[cr]])
        xp = poly[cr] + t[:, None] * (poly[j[cr]] - poly[cr])
        keys = np.concatenate([2 * np.flatnonzero(ins), 2 * cr + 1])
        pts = np.concatenate([poly[ins], xp])
        return pts[np.argsort(keys, kind="stable")]

    def region(self, c: np.ndarray, piv: dict[int, float], max_add: int = 400):
        """Complete ``piv`` (adding lines at reflex vertices that reach in) and
        return (convex region as (k, 2) array or None, completed pivots)."""
        import shapely

        piv = dict(piv)
        for _ in range(max_add):
            self.evals += 1
            Q = self.box
            for k, t in piv.items():
                phi = self.lo[k] + t * (self.hi[k] - self.lo[k])
                n = np.array([np.cos(phi), np.sin(phi)])
                Q = self._clip(Q, n, float(n @ self.pos[k]))
                if len(Q) < 3:
                    return None, piv
            P = shapely.intersection(shapely.Polygon(Q), self.geom)
            parts = [g for g in getattr(P, "geoms", [P]) if isinstance(g, shapely.Polygon) and not g.is_empty]
            if not parts:
                return None, piv
            pt = shapely.Point(c)
            comp = next((g for g in parts if g.covers(pt)), None)
            if comp is None:
                comp = max(parts, key=lambda g: g.area)
            # reflex vertices of A strictly inside Q and on this component
            if len(self.pos):
                sQ = np.ones(len(self.pos), dtype=bool)
                e = np.roll(Q, -1, axis=0) - Q
                for i in range(len(Q)):
                    crs = e[i, 0] * (self.pos[:, 1] - Q[i, 1]) - e[i, 1] * (self.pos[:, 0] - Q[i, 0])
                    sQ &= crs > 1e-12 * self.scale * np.hypot(*e[i])
                cand = np.flatnonzero(sQ)
                cand = [k for k in cand if k not in piv]
            else:
                cand = []
            if cand:
                near = shapely.dwithin(comp, shapely.points(self.pos[cand]), 1e-9 * self.scale)
                cand = [k for k, ok in zip(cand, near) if ok]
            if not cand:
                ext = np.asarray(comp.exterior.coords)[:-1]
                # drop lines that no longer touch the region (redundant here)
                active = {}
                for k, t in piv.items():
                    phi = self.lo[k] + t * (self.hi[k] - self.lo[k])
                    n = np.array([np.cos(phi), np.sin(phi)])
                    if (ext @ n - n @ self.pos[k]).max() > -1e-9 * self.scale:
                        active[k] = t
                return ext, active
            dist = np.hypot(*(self.pos[cand] - c).T)
            k = int(cand[int(np.argmin(dist))])
            piv[k] = self.default_t(k, c)
        return None, piv  # pragma: no cover - bounded by the reflex count


def _local_search(g: _Grower, c: np.ndarray, rng, max_evals: int):
    """Seeded coordinate search on the supporting-line angles."""
    poly, piv = g.region(c, {})
    if poly is None:
        return None
    best_w = _quick_width(poly)
    best_poly = poly
    step = 0.25
    start = g.evals
    while step > 2e-3 and g.evals - start < max_evals:
        improved = False
        keys = list(piv)
        rng.shuffle(keys)
        for k in keys:
            if k not in piv:
                continue
            for sgn in (1.0, -1.0):
                t = float(np.clip(piv[k] + sgn * step, 0.0, 1.0))
                if t == piv[k]:
                    continue
                trial = dict(piv)
                trial[k] = t
                p2, piv2 = g.region(c, trial)
                if p2 is None:
                    continue
                w2 = _quick_width(p2)
                if w2 > best_w * (1 + 1e-9):
                    best_w, best_poly, piv = w2, p2, piv2
                    improved = True
                    break
            if g.evals - start >= max_evals:
                break
        if not improved:
            step /= 2
    return best_poly


# ----------------------------------------------------------------------------- API


def _regular_in_circle(c: np.ndarray, r: float, n: int = 64) -> np.ndarray:
    a = 2 * np.pi * np.arange(n) / n
    return c + r * np.c_[np.cos(a), np.sin(a)]


def default_subset(shape) -> ConvexSubset:
    """The convex subset every default of corral rests on, computed once per shape.

    This is ``convex_subset(shape)`` with its default arguments (method
    ``"best"``, ``rng=0``): deterministic, and cached under the shape's
    :attr:`~corral.shapes.Shape.digest`, so :func:`~corral.check_capture`,
    :func:`~corral.formation`, :func:`~corral.capturing_discs`,
    :func:`~corral.best_cage` and :func:`~corral.plan_transport` called with
    the same object all use the same ``B`` (and pay for it once).

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object.

    Returns
    -------
    ConvexSubset
        Read-only arrays; shared between callers, do not modify.

    Examples
    --------
    >>> L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    >>> default_subset(L) is default_subset(np.array(L, dtype=float))
    True
    """
    A = as_shape(shape)
    key = A.digest
    got = _DEFAULT_CACHE.get(key)
    if got is None:
        got = _frozen(_convex_subset(A, "best", np.random.default_rng(0), 300, 3, 300))
        _DEFAULT_CACHE[key] = got
        while len(_DEFAULT_CACHE) > _CACHE_SIZE:
            _DEFAULT_CACHE.popitem(last=False)
    else:
        _DEFAULT_CACHE.move_to_end(key)
    return got


def _frozen(res: ConvexSubset) -> ConvexSubset:
    """Make the arrays of a result read-only before it is shared."""
    for a in (res.polygon, res.circle[0], *res.pieces):
        if isinstance(a, np.ndarray):
            a.setflags(write=False)
    return res


def convex_subset(shape, method: str = "best", *, rng=0, max_evals: int = 300,
                  seeds: int = 3, max_vertices: int = 300) -> ConvexSubset:
    """A wide convex subset of an object, with certified bounds on the widest one.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object ``A`` (holes are avoided).
    method : {"best", "partition", "optimal-partition", "optimize"}
        See the module docstring.
    rng : numpy.random.Generator, int or None
        Seed of the local search (same seed, same result; ``None`` draws
        fresh entropy, so repeated calls may differ).  With every argument
        at its default the result is :func:`default_subset`'s, computed
        once per shape.
    max_evals : int
        Region evaluations per seed of the local search.
    seeds : int
        Number of widest partition pieces used as extra seeds.
    max_vertices : int
        Vertex limit of ``"optimal-partition"`` (cubic time).

    Returns
    -------
    ConvexSubset
        ``polygon`` (convex, inside ``A``), ``width``, ``bounds`` on the
        optimum ``W*`` and ``fraction = width / (3 R_hi)``.  A convex ``A``
        is its own widest convex subset.

    Raises
    ------
    InvalidParameterError
        Unknown method; ``"optimal-partition"`` on a shape with holes or
        more than ``max_vertices`` vertices.
    InvalidShapeError
        Invalid shape.

    Examples
    --------
    >>> L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    >>> part = convex_subset(L, "partition")
    >>> best = convex_subset(L, "best", rng=0)
    >>> round(part.width, 6), bool(best.width > 1.4), bool(best.bounds[0] <= best.bounds[1])
    (1.0, True, True)
    """
    if method not in METHODS:
        raise InvalidParameterError(f"method must be one of {', '.join(METHODS)}; got {method!r}")
    max_evals = as_int(max_evals, "max_evals", low=0)
    seeds = as_int(seeds, "seeds", low=0)
    max_vertices = as_int(max_vertices, "max_vertices", low=3)
    if (method == "best" and isinstance(rng, (int, np.integer)) and not isinstance(rng, bool)
            and rng == 0 and (max_evals, seeds, max_vertices) == (300, 3, 300)):
        return default_subset(shape)
    return _convex_subset(as_shape(shape), method, np.random.default_rng(rng), max_evals,
                          seeds, max_vertices)


def _convex_subset(A: Shape, method: str, gen, max_evals: int, seeds: int,
                   max_vertices: int) -> ConvexSubset:
    center, r_lo, r_hi = inradius_bounds(A)
    bounds = (2.0 * r_lo, 3.0 * r_hi)

    def result(poly, label, pieces, cands):
        w = float(width(poly).value)
        return ConvexSubset(
            polygon=poly, width=w, method=label, bounds=bounds, inradius=r_lo,
            inradius_upper=r_hi, fraction=w / bounds[1], circle=(center, r_lo),
            pieces=tuple(pieces), candidates=cands,
        )

    if A.is_convex:
        hull = convex_hull(A.exterior)
        w = float(width(hull).value)
        return result(hull, method if method != "best" else "partition", [hull],
                      {"partition": w, "optimize": w})

    def widest_piece(pcs):
        pw = np.array([width(p).value for p in pcs])
        order = np.argsort(-pw)
        for k in order:
            cert = _certify(A, pcs[k])
            if cert is not None:
                return cert, order
        return None, order  # pragma: no cover - pieces of A are inside A

    if method == "optimal-partition":
        opt_pieces = minimum_convex_partition(A, max_vertices=max_vertices)
        poly, _ = widest_piece(opt_pieces)
        w = float(width(poly).value)
        return result(poly, "optimal-partition", opt_pieces, {"optimal-partition": w})

    pieces = convex_pieces(A)
    part_poly, order = widest_piece(pieces)
    cands: dict[str, float] = {}
    options: list[tuple[float, str, np.ndarray]] = []
    if part_poly is not None:
        cands["partition"] = float(width(part_poly).value)
        options.append((cands["partition"], "partition", part_poly))
    if method == "partition":
        if part_poly is None:  # pragma: no cover - pieces of a CDT are inside A
            part_poly = _certify(A, _regular_in_circle(center, r_lo))
        return result(part_poly, "partition", pieces, cands)

    circ = _certify(A, _regular_in_circle(center, r_lo))
    if circ is not None:
        w = float(width(circ).value)
        cands["circle"] = w
        options.append((w, "circle", circ))
    g = _Grower(A)
    seed_points = [center]
    for k in order[:seeds]:
        c2, _, _ = inradius_bounds(as_shape(pieces[k]), rel=0.05, max_cells=4000)
        seed_points.append(c2)
    best_opt = None
    for c in seed_points:
        poly = _local_search(g, np.asarray(c, dtype=np.float64), gen, max_evals)
        if poly is None:
            continue
        cert = _certify(A, poly)
        if cert is None:
            continue
        w = float(width(cert).value)
        if best_opt is None or w > best_opt[0]:
            best_opt = (w, "optimize", cert)
    if best_opt is not None:
        cands["optimize"] = best_opt[0]
        options.append(best_opt)
    if method == "best" and not A.holes and len(A.exterior) <= _BEST_OPTIMAL_LIMIT:
        poly, _ = widest_piece(minimum_convex_partition(A, max_vertices=_BEST_OPTIMAL_LIMIT))
        if poly is not None:
            cands["optimal-partition"] = float(width(poly).value)
            options.append((cands["optimal-partition"], "optimal-partition", poly))
    w, label, poly = max(options, key=lambda o: o[0])
    cands["best"] = w
    if method == "optimize":
        label = "optimize" if label == "optimize" else f"optimize ({label})"
    return result(poly, label, pieces, cands)
