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
    search that keeps every polygon convex and inside ``A``; a move is
    evaluated only when the box cut by its lines is wider than the best
    region so far (every region grown in that cut is a convex subset of it,
    so no wider), which spares most overlays with ``A``.
``"best"``
    The widest of the above (``"optimize"`` already contains the
    partition pieces; ``"optimal-partition"`` is included for polygons
    without holes of at most 150 vertices).  The result's ``method`` says
    which candidate won, one of :data:`SOURCES`.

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
toward its centroid in growing relative steps (from ``1e-12``) until it
passes; the reported width is the :func:`~corral.width.width` of the
returned polygon.  The search itself compares lengths through a
:class:`~corral.tolerance.Tolerance` (``tolerance=``): a reflex vertex
reaches into a region when it lies within ``margin`` of it, a width
improves when it grows by more than ``margin``; these choices steer the
search only, never the certificate.

**Big objects.**  Above :data:`~corral.simplify.PIPELINE_ABOVE` vertices the
search runs on a certified inner outline ``I ⊂ A`` of at most about 256
vertices (:func:`corral.simplify.for_pipeline`; a convex subset of ``I`` is
one of ``A``), and the polygon found is checked against ``A`` itself with an
exact ``covers``.  The bounds stay certified for ``A``: a disc in ``I`` lies
in ``A`` (``R_lo``), and a disc of ``A`` shrunk by the outline's Hausdorff
bound ``h`` lies in ``I`` (so ``R_hi(A) <= R_hi(I) + h``).  A big convex
object is its own subset.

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
from typing import NamedTuple

import numpy as np

from ._checks import as_choice, as_int, as_rng, freeze
from ._geometry import cross
from .errors import InvalidParameterError
from .shapes import Shape, as_shape
from .tolerance import DEFAULT_TOLERANCE, Tolerance, as_tolerance
from .width import convex_hull, width

__all__ = [
    "METHODS",
    "SOURCES",
    "Circle",
    "ConvexSubset",
    "Inradius",
    "convex_pieces",
    "convex_subset",
    "default_subset",
    "inradius_bounds",
    "minimum_convex_partition",
]

#: Methods accepted by :func:`convex_subset`.
METHODS = ("best", "partition", "optimal-partition", "optimize")
#: Where the polygon of a :class:`ConvexSubset` comes from (its ``method``):
#: the widest certified piece of the Hertel-Mehlhorn partition, of the
#: minimum convex partition, the polygon inscribed in the largest inscribed
#: circle, or a region grown and improved by the local search.
SOURCES = ("partition", "optimal-partition", "circle", "optimize")

#: ``"best"`` adds the minimum convex partition for polygons without holes
#: of at most this many vertices.
_BEST_OPTIMAL_LIMIT = 150
#: The defaults of :func:`convex_subset` (those of :func:`default_subset`).
_DEFAULT_MAX_EVALS = 300
_DEFAULT_SEEDS = 3
_DEFAULT_MAX_VERTICES = 300
#: Vertex budget of the inner approximation the search of a big object runs on.
_SEARCH_VERTICES = 256
#: How many default subsets (one per shape digest) are kept in memory.
_CACHE_SIZE = 256
_DEFAULT_CACHE: OrderedDict[str, "ConvexSubset"] = OrderedDict()

# -- numeric constants of the inradius bounds (not tolerances) ---------------
#: GEOS's inscribed circle, only the first centre, is asked to this
#: fraction of the object's extent.
_MIC_PRECISION = 1e-4
#: The branch and bound starts with this many cells along the longer side.
_BB_START_CELLS = 32
#: A cell's upper bound ``d + s sqrt(2)`` is widened by this relative amount,
#: far above the few roundings of the distance and the half diagonal.
_BB_ROUNDING = 1e-12
#: Cells are not halved below this fraction of the extent.
_BB_MIN_CELL = 1e-12
#: Looser bounds for the inscribed centres of partition pieces (seed points).
_SEED_REL = 0.05
_SEED_MAX_CELLS = 4000

# -- numeric constants of the search -----------------------------------------
#: The origin, for cross products of vectors: ``cross(_ORIGIN, u, v) = u x v``.
_ORIGIN = np.zeros(2)
#: Vertices of the regular polygon inscribed in the largest inscribed circle.
_CIRCLE_VERTICES = 64
#: Certification shrinks a hull toward its centroid: first not at all, then
#: by ``_SHRINK_FIRST`` times growing powers of ``_SHRINK_GROWTH``, at most
#: ``_SHRINK_TRIES`` times.
_SHRINK_FIRST = 1e-12
_SHRINK_GROWTH = 4.0
_SHRINK_TRIES = 20
#: The growth starts from the bounding box, padded by this fraction of the extent.
_BOX_PAD = 0.01
#: Most supporting lines one region may get (bounded by the reflex count).
_MAX_LINES = 400
#: The local search moves a line parameter by ``_STEP_FIRST``, halved when
#: no move improves, until below ``_STEP_LAST``.
_STEP_FIRST = 0.25
_STEP_LAST = 2e-3
#: The cuts of the box by the first lines of a region are kept (a trie over
#: the lines in order) up to this many, then forgotten all at once.
_CUT_CACHE = 20_000


class Inradius(NamedTuple):
    """Certified bounds on the radius of the largest disc inside an object
    (see :func:`inradius_bounds`)."""

    center: np.ndarray
    """(2,) float array: a point inside the object."""
    lower: float
    """The exact distance from ``center`` to the boundary: a disc of this
    radius at ``center`` lies in the object."""
    upper: float
    """No disc of radius ``> upper`` lies in the object."""


class Circle(NamedTuple):
    """A circle by its centre and radius (a subset's inscribed circle, the
    smallest circle enclosing points, ...)."""

    center: np.ndarray
    """(2,) float array: its centre."""
    radius: float
    """Its radius."""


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
        Where ``polygon`` comes from, one of :data:`SOURCES`: for
        ``"best"`` and ``"optimize"``, the candidate that won.
    bounds : (float, float)
        ``(2 R_lo, 3 R_hi)``: certified bounds on the width ``W*`` of the
        widest convex subset of the object.
    inradius : float
        ``R_lo``, a certified lower value of the largest inscribed radius.
    inradius_upper : float
        ``R_hi``, a certified upper value of it.
    fraction : float
        ``width / (3 R_hi)``: ``width >= fraction * W*``.
    circle : Circle
        Centre ((2,) float array) and radius ``R_lo`` of an inscribed circle.
    pieces : tuple of (m, 2) float arrays
        The convex partition pieces (for plotting).
    candidates : dict of str to float
        The width each candidate of :data:`SOURCES` reached (and, after a
        search, ``"best"``: the widest of them).

    Every array is read-only: results are shared (:func:`default_subset`).
    """

    polygon: np.ndarray
    width: float
    method: str
    bounds: tuple[float, float]
    inradius: float
    inradius_upper: float
    fraction: float
    circle: Circle = field(repr=False)
    pieces: tuple[np.ndarray, ...] = field(repr=False, default=())
    candidates: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        freeze(self)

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
            "circle": {"center": np.asarray(self.circle.center).tolist(),
                       "radius": float(self.circle.radius)},
            "pieces": [np.asarray(p).tolist() for p in self.pieces],
            "candidates": {k: float(v) for k, v in self.candidates.items()},
        }


# ----------------------------------------------------------------------------- inradius


def inradius_bounds(shape, *, rel: float = 1e-3, max_cells: int = 400_000) -> Inradius:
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
    Inradius
        ``(center, lower, upper)``: a disc of radius ``lower`` at ``center``
        lies in the object, no disc of radius ``> upper`` does.

    Examples
    --------
    >>> c, lo, hi = inradius_bounds([[0, 0], [4, 0], [4, 2], [0, 2]])
    >>> bool(0.999 <= lo <= 1.0 <= hi <= 1.001 * lo + 1e-12)
    True
    """
    import shapely

    A = as_shape(shape)
    x0, y0, x1, y1 = A.bounds
    extent = max(x1 - x0, y1 - y0)
    line = shapely.maximum_inscribed_circle(A.geometry, extent * _MIC_PRECISION)
    c0 = np.asarray(line.coords[0], dtype=np.float64)
    best_c, best = c0, float(-A.signed_distance(c0[None])[0])
    # branch and bound over square cells (half side s, half diagonal s sqrt 2)
    s = extent / _BB_START_CELLS / 2
    gx = x0 + s + 2 * s * np.arange(int(np.ceil((x1 - x0) / (2 * s))) + 1)
    gy = y0 + s + 2 * s * np.arange(int(np.ceil((y1 - y0) / (2 * s))) + 1)
    X, Y = np.meshgrid(gx, gy)
    cells = np.c_[X.ravel(), Y.ravel()]
    total = 0
    while len(cells):
        d = -A.signed_distance(cells)
        total += len(cells)
        k = int(np.argmax(d))
        if d[k] > best:
            best, best_c = float(d[k]), cells[k].copy()
        ub = d + s * np.sqrt(2.0) * (1 + _BB_ROUNDING)
        keep = ub > best * (1 + rel)
        cells = cells[keep]
        if total + 4 * len(cells) > max_cells or s < extent * _BB_MIN_CELL:
            return Inradius(best_c, best, float(max(best * (1 + rel), ub[keep].max(initial=-np.inf))))
        s = s / 2
        off = np.array([[-s, -s], [s, -s], [-s, s], [s, s]])
        cells = (cells[:, None, :] + off[None]).reshape(-1, 2)
    return Inradius(best_c, best, best * (1 + rel))


# ----------------------------------------------------------------------------- partition


def _triangles(A: Shape) -> tuple[np.ndarray, np.ndarray]:
    """A constrained Delaunay triangulation of ``A``: the vertices (v, 2) and
    the counter-clockwise triangles as vertex indices (t, 3)."""
    import shapely

    tris = shapely.constrained_delaunay_triangles(A.geometry)
    polys = [g for g in getattr(tris, "geoms", [tris]) if not g.is_empty]
    coords = np.array([np.asarray(g.exterior.coords)[:3] for g in polys])  # (t, 3, 2)
    verts, inv = np.unique(coords.reshape(-1, 2), axis=0, return_inverse=True)
    tri = inv.reshape(-1, 3)
    cw = cross(verts[tri[:, 0]], verts[tri[:, 1]], verts[tri[:, 2]]) < 0
    tri[cw] = tri[cw][:, ::-1]
    return verts, tri


def _merged(P: list[int], Q: list[int], u: int, v: int) -> tuple[list[int], int]:
    """The ring of pieces ``P`` (with edge ``u -> v``) and ``Q`` (with
    ``v -> u``) joined across the diagonal, from ``v``; and where ``u`` is."""
    iu, jv = P.index(u), Q.index(v)
    walk_p = [P[(iu + 1 + k) % len(P)] for k in range(len(P))]  # v ... u
    walk_q = [Q[(jv + 1 + k) % len(Q)] for k in range(len(Q))]  # u ... v
    return walk_p + walk_q[1:-1], len(walk_p) - 1


def _stays_convex(verts: np.ndarray, ring: list[int], corners: tuple[int, int]) -> bool:
    """Whether the ring turns left (or goes straight) at both ``corners``."""
    m = len(ring)
    for i in corners:
        if cross(verts[ring[i - 1]], verts[ring[i]], verts[ring[(i + 1) % m]]) < 0:
            return False
    return True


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
    A = as_shape(shape)
    if A.is_convex:
        return [convex_hull(A.exterior)]
    verts, tri = _triangles(A)
    pieces: dict[int, list[int]] = {i: list(map(int, t)) for i, t in enumerate(tri)}
    owner: dict[tuple[int, int], int] = {}  # directed edge -> its piece
    for i, t in pieces.items():
        owner.update(dict.fromkeys(zip(t, t[1:] + t[:1]), i))
    diagonals = [(u, v) for (u, v) in owner if (v, u) in owner and u < v]
    # longest diagonals first: merging across them tends to give wider pieces
    ends = np.array(diagonals, dtype=np.intp).reshape(-1, 2)
    lengths = np.hypot(*(verts[ends[:, 0]] - verts[ends[:, 1]]).T)
    for idx in np.argsort(lengths)[::-1]:
        u, v = diagonals[idx]
        p, q = owner.get((u, v)), owner.get((v, u))
        if p is None or q is None or p == q:
            continue
        merged, iu = _merged(pieces[p], pieces[q], u, v)
        if not _stays_convex(verts, merged, (0, iu)):
            continue
        del pieces[q]
        pieces[p] = merged
        del owner[(u, v)], owner[(v, u)]
        owner.update(dict.fromkeys(zip(merged, merged[1:] + merged[:1]), p))
    return [verts[np.array(P)] for P in pieces.values()]


# ----------------------------------------------------------------------------- minimum partition


class _Keil:
    """Keil's dynamic program for the CCW polygon ``P`` (n, 2); ``valid[i, j]``
    (``i < j``) marks its edges and interior diagonals.

    ``f[(i, j)]`` is the fewest convex pieces of the sub-polygon ``i..j``;
    ``S[(i, j)]`` the Pareto list of ``(first, last, entry)``: the
    neighbours of ``i`` and ``j`` in the piece on the chord, with the back
    pointer ``entry = (first, last, k, left, right, merged_left,
    merged_right)``.  Orientations come from :func:`corral._geometry.cross`,
    in vectors along a chord and memoized for the corners of merged pieces.
    """

    _INF = 10**9

    def __init__(self, P: np.ndarray, valid: np.ndarray):
        self.P = P
        self.valid = valid
        self.f: dict[tuple[int, int], int] = {(i, i + 1): 0 for i in range(len(P) - 1)}
        self.S: dict[tuple[int, int], list] = {}
        self._corner: dict[tuple[int, int, int], bool] = {}

    def run(self) -> "_Keil":
        """Fill the tables, shortest chords first."""
        n = len(self.P)
        for span in range(2, n):
            for i in range(0, n - span):
                j = i + span
                if self.valid[i, j]:
                    self._chord(i, j)
        return self

    def _reflex(self, a: int, k: int, c: int) -> bool:
        """Whether ``a -> k -> c`` turns right (memoized)."""
        key = (a, k, c)
        got = self._corner.get(key)
        if got is None:
            P = self.P
            got = self._corner[key] = bool(cross(P[a], P[k], P[c]) < 0)
        return got

    def _chord(self, i: int, j: int) -> None:
        """The optimal sub-partitions of ``i..j`` and their Pareto list."""
        P, f, S, valid, INF = self.P, self.f, self.S, self.valid, self._INF
        turn = cross(P[i], P[i:j + 1], P[j])  # at k: i -> k -> j
        back = cross(P[j], P[i], P[i:j + 1])  # at m: j -> i -> m
        ahead = cross(P[i:j + 1], P[j], P[i])  # at m: m -> j -> i
        best, entries = INF, []
        for k in range(i + 1, j):
            if not (valid[i, k] and valid[k, j]) or turn[k - i] <= 0:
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
                        if mL and back[sl[0] - i] < 0:
                            continue
                        for mR in ((1, 0) if sr is not None else (0,)):
                            if mR and ahead[sr[1] - i] < 0:
                                continue
                            prv = sl[1] if mL else i
                            nxt = sr[0] if mR else j
                            if (mL or mR) and self._reflex(prv, k, nxt):
                                continue
                            cost = base - mL - mR
                            if cost > best:
                                continue
                            if cost < best:
                                best, entries = cost, []
                            entries.append((sl[0] if mL else k, sr[1] if mR else k, k,
                                            sl if mL else None, sr if mR else None, mL, mR))
        if best < INF:
            f[(i, j)] = best
            S[(i, j)] = self._pareto(i, j, entries)

    def _pareto(self, i: int, j: int, entries: list) -> list:
        """The entries whose pair of angles at ``i`` and ``j`` no other entry
        beats in both (the first entry of each ``(first, last)`` pair)."""
        P = self.P
        cand: dict[tuple[int, int], tuple] = {}
        for e in entries:
            cand.setdefault((e[0], e[1]), e)
        firsts = np.array([key[0] for key in cand])
        lasts = np.array([key[1] for key in cand])
        a = _angles(P[i], P[j], P[firsts])
        b = _angles(P[j], P[i], P[lasts])
        lst = sorted(zip(a.tolist(), b.tolist(), cand.values()), key=lambda t: (t[0], t[1]))
        pareto = []
        bmin = np.inf
        for _, bb, e in lst:
            if bb < bmin:
                pareto.append((e[0], e[1], e))
                bmin = bb
        return pareto

    def pieces(self) -> list[list[int]]:
        """The pieces of the optimal partition of the whole polygon, as vertex indices."""
        n = len(self.P)
        top, others = self._build(0, n - 1, self.S[(0, n - 1)][0][2])
        return [top, *others]

    def _build(self, i: int, j: int, e: tuple) -> tuple[list[int], list[list[int]]]:
        """Pieces from the back pointers: (the chord's piece ``i..j``, the others)."""
        _, _, k, left, right, mL, mR = e
        Lp, Lo = self._side(i, k, left, mL)
        Rp, Ro = self._side(k, j, right, mR)
        return Lp + Rp[1:], Lo + Ro

    def _side(self, a: int, b: int, entry, merged: int) -> tuple[list[int], list[list[int]]]:
        """The part of the chord's piece on the side ``a..b``, and the other pieces there."""
        if merged:
            return self._build(a, b, entry[2])
        if b > a + 1:
            piece, others = self._build(a, b, self.S[(a, b)][0][2])
            return [a, b], [piece, *others]
        return [a, b], []


def _angles(o: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Unsigned angles at ``o`` between ``o -> u`` and ``o -> v`` ((m, 2) ``v``)."""
    d = u - o
    w = v - o
    return np.abs(np.arctan2(cross(o, u, v), d[0] * w[:, 0] + d[1] * w[:, 1]))


def minimum_convex_partition(shape, *, max_vertices: int = 300) -> list[np.ndarray]:
    """A minimum convex partition of a simple polygon (no Steiner points).

    Dynamic program over the sub-polygons cut off by diagonals (Keil [1]_):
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

    References
    ----------
    .. [1] J. M. Keil, "Decomposing a polygon into simpler components", SIAM J.
       Comput. 14(4), 1985.

    Examples
    --------
    >>> len(minimum_convex_partition([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]))
    2
    """
    A = as_shape(shape)
    max_vertices = as_int(max_vertices, "max_vertices", low=3)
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
    pieces = _Keil(P, _chords(A)).run().pieces()
    return [P[np.array(p)] for p in pieces]


def _chords(A: Shape) -> np.ndarray:
    """``valid[i, j]`` (``i < j``): the edges and interior diagonals of ``A``'s exterior."""
    import shapely

    P = A.exterior
    n = len(P)
    valid = np.zeros((n, n), dtype=bool)
    ii, jj = np.triu_indices(n, 2)
    lines = shapely.linestrings(np.stack([P[ii], P[jj]], axis=1))
    # the diagonal's interior lies in the polygon's interior
    ok = shapely.relate_pattern(A.geometry, lines, "T**F**F**")
    valid[ii[ok], jj[ok]] = True
    idx = np.arange(n - 1)
    valid[idx, idx + 1] = True
    valid[0, n - 1] = True
    return valid


# ----------------------------------------------------------------------------- certification


def _certify(A: Shape, pts: np.ndarray) -> np.ndarray | None:
    """The convex hull of ``pts``, shrunk until ``A`` covers it; None if it fails."""
    import shapely

    hull = convex_hull(pts)
    if len(hull) < 3:
        return None
    cen = hull.mean(axis=0)
    for k in range(_SHRINK_TRIES):
        f = 1.0 - (0.0 if k == 0 else _SHRINK_FIRST * _SHRINK_GROWTH ** (k - 1))
        h = cen + f * (hull - cen)
        if A.geometry.covers(shapely.Polygon(h)):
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
    # distance of every vertex from every edge's line: |e x (vertex - base)| / |e|
    h = np.abs(cross(_ORIGIN, e[:, None, :], poly[None, :, :] - base[:, None, :]))
    return float((h / ln[:, None]).max(axis=1).min())


class _Grower:
    """Convex regions of ``A`` bounded by supporting lines at reflex vertices.

    A supporting line at reflex vertex ``k`` has the normal at angle
    ``lo[k] + t (hi[k] - lo[k])``, ``t`` in [0, 1] (the normals that keep the
    vertex's exterior wedge on the far side); a region is given by the
    parameters ``piv`` (``{k: t}``) of its lines.
    """

    def __init__(self, A: Shape, tolerance: Tolerance):
        import shapely

        self.geom = A.geometry
        shapely.prepare(self.geom)
        pos, lo, hi = [], [], []
        for ring in (A.exterior, *A.holes):
            prv, nxt = np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0)
            for k in np.flatnonzero(cross(prv, ring, nxt) < 0):  # reflex (interior on the left)
                aa, bb = prv[k] - ring[k], nxt[k] - ring[k]  # the two boundary rays
                if cross(ring[k], prv[k], nxt[k]) < 0:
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
        self.scale = max(x1 - x0, y1 - y0)
        pad = _BOX_PAD * self.scale
        self.box = np.array([[x0 - pad, y0 - pad], [x1 + pad, y0 - pad],
                             [x1 + pad, y1 + pad], [x0 - pad, y1 + pad]])
        self.tolerance = tolerance
        # within this distance a reflex vertex reaches a region, a line touches it
        self.reach = tolerance.margin(self.scale)
        self.evals = 0
        # the trie of _cut: line (k, t) -> (the cut so far, its children)
        self._cuts: dict = {}
        self._cut_count = 0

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

    def _normal(self, k: int, t: float) -> np.ndarray:
        """The unit normal of the supporting line at reflex vertex ``k``."""
        phi = self.lo[k] + t * (self.hi[k] - self.lo[k])
        return np.array([np.cos(phi), np.sin(phi)])

    @staticmethod
    def _clip(poly: np.ndarray, n: np.ndarray, off: float) -> np.ndarray:
        """Convex polygon ∩ {x : n.x <= off}.

        The vertices inside form one cyclic run of a convex polygon: the run,
        then the point where it leaves, then the point where it enters
        (a vectorized Sutherland–Hodgman when rounding breaks the run).
        """
        s = poly @ n - off
        ins = s <= 0
        m = len(poly)
        count = int(ins.sum())
        if count == m:
            return poly
        if count == 0:
            return poly[:0]
        first = np.flatnonzero(ins & ~np.concatenate((ins[-1:], ins[:-1])))
        if len(first) == 1:
            st = int(first[0])
            en = (st + count - 1) % m  # the run's last vertex, then the way out
            a, b = en, (en + 1) % m
            c, d = (st - 1) % m, st
            x_out = poly[a] + s[a] / (s[a] - s[b]) * (poly[b] - poly[a])
            x_in = poly[c] + s[c] / (s[c] - s[d]) * (poly[d] - poly[c])
            run = np.arange(st, st + count) % m
            return np.concatenate((poly[run], x_out[None], x_in[None]))
        j = np.roll(np.arange(len(poly)), -1)
        cr = np.flatnonzero(ins != ins[j])
        t = s[cr] / (s[cr] - s[j[cr]])
        xp = poly[cr] + t[:, None] * (poly[j[cr]] - poly[cr])
        keys = np.concatenate([2 * np.flatnonzero(ins), 2 * cr + 1])
        pts = np.concatenate([poly[ins], xp])
        return pts[np.argsort(keys, kind="stable")]

    def _cut(self, piv: dict[int, float]) -> np.ndarray | None:
        """The box cut by the half-planes of ``piv``, in their order; None when
        nothing is left.

        The local search changes one line at a time, so the cuts by the lines
        before it are looked up (the same clips in the same order: the same
        polygon as clipping anew).
        """
        if self._cut_count > _CUT_CACHE:
            self._cuts, self._cut_count = {}, 0
        Q, level = self.box, self._cuts
        for k, t in piv.items():
            node = level.get((k, t))
            if node is None:
                n = self._normal(k, t)
                Q = self._clip(Q, n, float(n @ self.pos[k]))
                node = level[(k, t)] = (Q if len(Q) >= 3 else None, {})
                self._cut_count += 1
            Q, level = node
            if Q is None:
                return None
        return Q

    def _component(self, Q: np.ndarray, c: np.ndarray):
        """The part of ``A ∩ Q`` around ``c`` (else the largest); None if empty."""
        import shapely

        P = shapely.intersection(shapely.Polygon(Q), self.geom)
        parts = [g for g in getattr(P, "geoms", [P])
                 if isinstance(g, shapely.Polygon) and not g.is_empty]
        if not parts:
            return None
        pt = shapely.Point(c)
        comp = next((g for g in parts if g.covers(pt)), None)
        return comp if comp is not None else max(parts, key=lambda g: g.area)

    def _reaching(self, Q: np.ndarray, comp, piv: dict[int, float]) -> list[int]:
        """Reflex vertices without a line, strictly inside ``Q`` and on ``comp``."""
        import shapely

        if not len(self.pos):
            return []
        # strictly left of every edge of Q: a turn whose sine, against the
        # extent, is above the collinearity margin
        nxt = np.roll(Q, -1, axis=0)
        turn = cross(Q[:, None, :], nxt[:, None, :], self.pos[None, :, :])
        limit = self.tolerance.collinear * self.scale * np.hypot(*(nxt - Q).T)
        inside = (turn > limit[:, None]).all(axis=0)
        cand = [k for k in np.flatnonzero(inside) if k not in piv]
        if not cand:
            return []
        near = shapely.dwithin(comp, shapely.points(self.pos[cand]), self.reach)
        return [k for k, ok in zip(cand, near) if ok]

    def _active(self, ext: np.ndarray, piv: dict[int, float]) -> dict[int, float]:
        """The lines of ``piv`` that still touch the region ``ext`` (the others
        are redundant there)."""
        active = {}
        for k, t in piv.items():
            n = self._normal(k, t)
            if (ext @ n - n @ self.pos[k]).max() > -self.reach:
                active[k] = t
        return active

    def region(self, c: np.ndarray, piv: dict[int, float], max_lines: int = _MAX_LINES):
        """Complete ``piv`` (adding lines at reflex vertices that reach in,
        nearest first) and return (convex region as (k, 2) array or None,
        completed pivots)."""
        piv = dict(piv)
        Q = self._cut(piv)
        for _ in range(max_lines):
            self.evals += 1
            comp = None if Q is None else self._component(Q, c)
            if comp is None:
                return None, piv
            cand = self._reaching(Q, comp, piv)
            if not cand:
                ext = np.asarray(comp.exterior.coords)[:-1]
                return ext, self._active(ext, piv)
            dist = np.hypot(*(self.pos[cand] - c).T)
            k = int(cand[int(np.argmin(dist))])
            piv[k] = self.default_t(k, c)
            n = self._normal(k, piv[k])  # the new line is the last one _cut applies
            Q = self._clip(Q, n, float(n @ self.pos[k]))
            if len(Q) < 3:
                Q = None
        return None, piv  # pragma: no cover - bounded by the reflex count


def _local_search(g: _Grower, c: np.ndarray, rng: np.random.Generator, max_evals: int):
    """Seeded coordinate search on the supporting-line parameters.

    A move is tried only when the box cut by its lines is wider than the
    best region: every region it grows is a convex subset of that cut, so
    no wider (one evaluation is counted for the cut).  The cut is that of
    the other lines (kept until a move succeeds) clipped by the moved one.
    """
    poly, piv = g.region(c, {})
    if poly is None:
        return None
    best_w, best_poly = _quick_width(poly), poly
    step = _STEP_FIRST
    first = g.evals
    others: dict[int, np.ndarray | None] = {}  # line -> the cut of the other lines of piv
    while step > _STEP_LAST and g.evals - first < max_evals:
        improved = False
        keys = list(piv)
        rng.shuffle(keys)
        for k in keys:
            if k not in piv:
                continue
            if k not in others:
                others[k] = g._cut({j: u for j, u in piv.items() if j != k})
            for sgn in (1.0, -1.0):
                t = float(np.clip(piv[k] + sgn * step, 0.0, 1.0))
                if t == piv[k]:
                    continue
                Q = others[k]
                if Q is not None:
                    n = g._normal(k, t)
                    Q = g._clip(Q, n, float(n @ g.pos[k]))
                if Q is None or len(Q) < 3 or not g.tolerance.less(best_w, _quick_width(Q),
                                                                   scale=best_w):
                    g.evals += 1
                    continue
                p2, piv2 = g.region(c, {**piv, k: t})
                if p2 is None:
                    continue
                w2 = _quick_width(p2)
                if g.tolerance.less(best_w, w2, scale=best_w):
                    best_w, best_poly, piv = w2, p2, piv2
                    others = {}
                    improved = True
                    break
            if g.evals - first >= max_evals:
                break
        if not improved:
            step /= 2
    return best_poly


# ----------------------------------------------------------------------------- API


class _Search(NamedTuple):
    """The arguments of one call of :func:`convex_subset`, checked."""

    rng: np.random.Generator
    max_evals: int
    seeds: int
    max_vertices: int
    tolerance: Tolerance


class _Candidate(NamedTuple):
    """A certified convex subset and its width."""

    width: float
    polygon: np.ndarray


def _regular_in_circle(c: np.ndarray, r: float, n: int = _CIRCLE_VERTICES) -> np.ndarray:
    a = 2 * np.pi * np.arange(n) / n
    return c + r * np.c_[np.cos(a), np.sin(a)]


def default_subset(shape) -> ConvexSubset:
    """The convex subset every default of corral rests on, computed once per shape.

    This is ``convex_subset(shape)`` with its default arguments (method
    ``"best"``, ``rng=0``, the default tolerance): deterministic, and cached
    under the shape's :attr:`~corral.shapes.Shape.digest`, so
    :func:`~corral.check_capture`, :func:`~corral.formation`,
    :func:`~corral.capturing_discs`, :func:`~corral.best_cage` and
    :func:`~corral.plan_transport` called with the same object all use the
    same ``B`` (and pay for it once).

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object.

    Returns
    -------
    ConvexSubset
        Read-only arrays; shared between callers.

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
        search = _Search(as_rng(0), _DEFAULT_MAX_EVALS, _DEFAULT_SEEDS, _DEFAULT_MAX_VERTICES,
                         DEFAULT_TOLERANCE)
        got = _convex_subset(A, "best", search)
        _DEFAULT_CACHE[key] = got
        while len(_DEFAULT_CACHE) > _CACHE_SIZE:
            _DEFAULT_CACHE.popitem(last=False)
    else:
        _DEFAULT_CACHE.move_to_end(key)
    return got


def _is_default(method: str, rng, search: _Search) -> bool:
    """Whether a call is :func:`default_subset`'s (then its cached result is returned)."""
    seed_zero = (isinstance(rng, (int, np.integer)) and not isinstance(rng, (bool, np.bool_))
                 and rng == 0)
    return (method == "best" and seed_zero
            and (search.max_evals, search.seeds, search.max_vertices)
            == (_DEFAULT_MAX_EVALS, _DEFAULT_SEEDS, _DEFAULT_MAX_VERTICES)
            and search.tolerance == DEFAULT_TOLERANCE)


def convex_subset(shape, method: str = "best", *, rng=0, max_evals: int = _DEFAULT_MAX_EVALS,
                  seeds: int = _DEFAULT_SEEDS, max_vertices: int = _DEFAULT_MAX_VERTICES,
                  tolerance: Tolerance | float | None = None) -> ConvexSubset:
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
    tolerance : Tolerance, float or None
        The margins of the search (see the module notes); default
        :data:`~corral.tolerance.DEFAULT_TOLERANCE`.

    Returns
    -------
    ConvexSubset
        ``polygon`` (convex, inside ``A``), ``width``, ``bounds`` on the
        optimum ``W*`` and ``fraction = width / (3 R_hi)``.  A convex ``A``
        is its own widest convex subset.

    Raises
    ------
    InvalidParameterError
        Unknown method, a bad ``rng``, budget or tolerance;
        ``"optimal-partition"`` on a shape with holes or more than
        ``max_vertices`` vertices.
    InvalidShapeError
        Invalid shape.

    Examples
    --------
    >>> L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    >>> part = convex_subset(L, "partition")
    >>> best = convex_subset(L, "best", rng=0)
    >>> round(part.width, 6), bool(best.width > 1.4), bool(best.bounds[0] <= best.bounds[1])
    (1.0, True, True)
    >>> best.method in SOURCES
    True
    """
    method = as_choice(method, "method", METHODS)
    search = _Search(as_rng(rng), as_int(max_evals, "max_evals", low=0),
                     as_int(seeds, "seeds", low=0), as_int(max_vertices, "max_vertices", low=3),
                     as_tolerance(tolerance))
    if _is_default(method, rng, search):
        return default_subset(shape)
    return _convex_subset(as_shape(shape), method, search)


def _result(inr: Inradius, cand: _Candidate, source: str, pieces, widths) -> ConvexSubset:
    """The :class:`ConvexSubset` of a winning candidate."""
    center, r_lo, r_hi = inr
    upper = 3.0 * r_hi
    return ConvexSubset(
        polygon=cand.polygon, width=cand.width, method=source, bounds=(2.0 * r_lo, upper),
        inradius=r_lo, inradius_upper=r_hi, fraction=cand.width / upper,
        circle=Circle(center, r_lo), pieces=tuple(pieces), candidates=dict(widths),
    )


def _candidate(poly: np.ndarray | None) -> _Candidate | None:
    """A certified polygon with its width (None stays None)."""
    return None if poly is None else _Candidate(float(width(poly).value), poly)


def _widest_piece(A: Shape, pieces) -> tuple[_Candidate | None, np.ndarray]:
    """The widest piece that certifies, and the pieces' order by decreasing width."""
    order = np.argsort(-np.array([width(p).value for p in pieces]))
    for k in order:
        cert = _certify(A, pieces[k])
        if cert is not None:
            return _candidate(cert), order
    return None, order  # pragma: no cover - pieces of A are inside A


def _optimized(A: Shape, inr: Inradius, pieces, order, search: _Search) -> _Candidate | None:
    """The widest certified region grown from the inscribed centre and the
    centres of the widest pieces, each improved by the local search."""
    g = _Grower(A, search.tolerance)
    seed_points = [inr.center]
    for k in order[:search.seeds]:
        seed_points.append(inradius_bounds(as_shape(pieces[k]), rel=_SEED_REL,
                                           max_cells=_SEED_MAX_CELLS).center)
    best = None
    for c in seed_points:
        poly = _local_search(g, np.asarray(c, dtype=np.float64), search.rng, search.max_evals)
        cand = _candidate(None if poly is None else _certify(A, poly))
        if cand is not None and (best is None or cand.width > best.width):
            best = cand
    return best


def _convex_subset(A: Shape, method: str, search: _Search) -> ConvexSubset:
    """The search on the inner approximation of a big object (the object itself
    up to :data:`~corral.simplify.PIPELINE_ABOVE` vertices), the result
    checked against the object."""
    import shapely

    from .simplify import for_pipeline

    inner = for_pipeline(A, "inner", _SEARCH_VERTICES, search.tolerance)
    if inner.exact:
        return _search_subset(A, method, search)
    got = _search_subset(inner.shape, method, search)
    poly = got.polygon
    if A.is_convex:  # its own widest convex subset; the inner polygon gave the bounds
        poly = convex_hull(A.exterior)
    elif not A.geometry.covers(shapely.Polygon(poly)):  # pragma: no cover - inner ⊂ A
        poly = _certify(A, poly)
        if poly is None:
            return _search_subset(A, method, search)
    # the inner polygon's largest disc lies in A; a disc of A, shrunk by the
    # Hausdorff distance, lies in the inner polygon
    r_hi = got.inradius_upper + inner.hausdorff
    upper = 3.0 * r_hi
    w = float(width(poly).value) if poly is not got.polygon else got.width
    pieces, found = got.pieces, dict(got.candidates)
    if A.is_convex:
        pieces, found = (poly,), {"partition": w, "optimize": w}
    return ConvexSubset(
        polygon=poly, width=w, method=got.method, bounds=(got.bounds[0], upper),
        inradius=got.inradius, inradius_upper=r_hi, fraction=w / upper, circle=got.circle,
        pieces=pieces, candidates=found)


def _search_subset(A: Shape, method: str, search: _Search) -> ConvexSubset:
    inr = inradius_bounds(A)
    if A.is_convex:
        hull = convex_hull(A.exterior)
        cand = _candidate(hull)
        return _result(inr, cand, method if method != "best" else "partition", [hull],
                       {"partition": cand.width, "optimize": cand.width})
    if method == "optimal-partition":
        opt_pieces = minimum_convex_partition(A, max_vertices=search.max_vertices)
        cand, _ = _widest_piece(A, opt_pieces)
        return _result(inr, cand, "optimal-partition", opt_pieces, {"optimal-partition": cand.width})
    pieces = convex_pieces(A)
    found: dict[str, _Candidate] = {}  # by source, in the order ties are decided
    part, order = _widest_piece(A, pieces)
    if part is not None:
        found["partition"] = part
    if method == "partition":
        if part is None:  # pragma: no cover - pieces of a CDT are inside A
            return _result(inr, _candidate(_certify(A, _regular_in_circle(inr.center, inr.lower))),
                           "circle", pieces, {})
        return _result(inr, part, "partition", pieces, {"partition": part.width})
    circle = _candidate(_certify(A, _regular_in_circle(inr.center, inr.lower)))
    if circle is not None:
        found["circle"] = circle
    grown = _optimized(A, inr, pieces, order, search)
    if grown is not None:
        found["optimize"] = grown
    if method == "best" and not A.holes and len(A.exterior) <= _BEST_OPTIMAL_LIMIT:
        exact, _ = _widest_piece(A, minimum_convex_partition(A, max_vertices=_BEST_OPTIMAL_LIMIT))
        if exact is not None:
            found["optimal-partition"] = exact
    source = max(found, key=lambda k: found[k].width)
    widths = {k: c.width for k, c in found.items()}
    widths["best"] = found[source].width
    return _result(inr, found[source], source, pieces, widths)
