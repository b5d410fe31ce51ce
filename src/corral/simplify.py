"""Certified simplification: fewer vertices, on a known side of the object.

Big outlines (an image contour, a finely flattened curve) carry far more
vertices than any answer needs.  Each step of corral needs the object only
from one side:

* a convex subset of a subset of ``A`` is a subset of ``A``, so the subset
  search may run on an **inner** polygon ``I ⊂ A``;
* a caging proof for ``I ⊂ A`` is one for ``A`` (every motion free for ``A``
  is free for ``I``), and an escape path of an **outer** polygon ``O ⊃ A``
  is one of ``A`` (every motion free for ``O`` is free for ``A``).

:func:`inner` and :func:`outer` keep a subset of the vertices of every ring
(one-sided Douglas–Peucker): a run of vertices is replaced by the chord
between its ends only when every vertex of the run lies on the chord's
outer side (``inner``: outside the object, so the chord cuts material off)
or inner side (``outer``: the chord adds material), within the current
error.  Runs are split where they break the rule (at the vertex farthest on
the wrong side) or, largest error first, at their farthest vertex, until
every run is within ``eps`` or the vertex budget ``max_vertices`` is spent.
Every chord is then checked exactly against the object (GEOS: ``covers``
for ``inner``, no point in the object's interior for ``outer``) and split
again where the check fails; finally the polygon is checked to be valid and
``A.covers(I)`` (``O.covers(A)``) exactly.  When a check fails after that
the object itself is returned (``exact=True``): the answer is always on the
promised side.

**The Hausdorff bound.**  Each removed run lies within ``e`` of its chord
(its vertices do, and the ``e``-neighbourhood of a segment is convex), so the
region between a run and its chord (a *lens*) lies in the ``e``-neighbourhood
of the chord and, on the other side, every lens point is within ``e`` of the
run (move away from the chord's line: the lens ends within ``e``).  The
object and its approximation differ exactly by the lenses, so their
Hausdorff distance as regions, :attr:`Simplified.hausdorff`, is at most the
largest ``e``, widened by a rounding allowance.

**Curves that bend the wrong way.**  A round hole cannot grow through
chords between its own vertices (they all cut into the hole), nor a convex
exterior be covered by them.  When the one-sided polygon keeps more than
twice the budget (without a budget: more than half the vertices) or fails
its checks, a second attempt refines to ``eps / 3``, lets vertices lie up to
``eps / 3`` on the wrong side and then moves the polygon by ``eps / 3`` to
its side (a mitred offset: an inward one lies inside the exact erosion, an
outward one holds the exact dilation, corners move at most twice that),
checked exactly the same way; its bound adds the offset's ``2 eps / 3``.
The one with fewer vertices is kept.  An offset may close a notch narrower
than ``2 eps``: the bound is for regions, not for boundaries.  Holes: with
``inner`` they only grow (the chord's material goes into the hole), with
``outer`` they shrink or vanish (a hole left with fewer than 3 vertices is
filled).  A hole that ``inner`` cuts off entirely (it lies in a lens of the
exterior) is dropped: it is outside the inner polygon anyway.

Each :class:`~corral.shapes.Shape` caches its approximations
(:meth:`Shape.inner <corral.shapes.Shape.inner>`,
:meth:`Shape.outer <corral.shapes.Shape.outer>`), so every pipeline step
shares them.  :data:`PIPELINE_ABOVE` is the vertex count above which the
pipeline simplifies at all; below it every step sees the object itself.

Examples
--------
>>> t = np.linspace(0, 2 * np.pi, 2000, endpoint=False)
>>> rho = 1 + 0.01 * np.cos(40 * t)
>>> wavy = np.c_[rho * np.cos(t), rho * np.sin(t)]
>>> I, O = inner(wavy, 0.05), outer(wavy, 0.05)
>>> I.shape.n_vertices, O.shape.n_vertices, bool(I.hausdorff <= 0.05)
(136, 120, True)
>>> import shapely
>>> A = shapely.Polygon(wavy)
>>> bool(A.covers(I.shape.geometry)), bool(O.shape.geometry.covers(A))
(True, True)
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np

from ._checks import as_choice, as_int, as_nonnegative
from .shapes import Shape, as_shape

__all__ = ["PIPELINE_ABOVE", "SIDES", "Simplified", "for_pipeline", "inner", "outer",
           "simplified"]

#: The sides :func:`simplified` accepts.
SIDES = ("inner", "outer")
#: The pipeline (subset, capture, formation, discs, verify) works on
#: simplified outlines only for objects with more vertices than this.
PIPELINE_ABOVE = 400
#: A computed distance is widened by this fraction of the object's extent
#: before it is reported as a bound (far above the rounding of a few
#: products of coordinates).
_ROUNDING = 1e-12
#: Rounds of exact chord checks (each splits the chords that failed).
_CHECK_ROUNDS = 64
#: The polygon of vertices let to the wrong side is moved to its side by a
#: mitred offset (corners at most ``_MITRE`` times the distance away, else
#: bevelled), by the distance widened by ``_OFFSET_SLACK``.
_MITRE = 2.0
_OFFSET_SLACK = 1e-6


@dataclass(frozen=True, eq=False)
class Simplified:
    """A polygon on a known side of an object, with its certified distance.

    Attributes
    ----------
    shape : Shape
        The approximation: inside the object (``side="inner"``) or covering
        it (``side="outer"``), both checked exactly with GEOS ``covers``.
    side : str
        ``"inner"`` or ``"outer"``.
    hausdorff : float
        An upper bound on the Hausdorff distance between the approximation
        and the object as regions: every point of either lies within
        ``hausdorff`` of the other.
    n_input : int
        The object's vertex count over all rings.
    exact : bool
        True when ``shape`` is the object itself (nothing to gain, or a check
        failed and the object was kept).
    """

    shape: Shape
    side: str
    hausdorff: float
    n_input: int
    exact: bool

    def __bool__(self) -> bool:
        return True

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {"shape": self.shape.to_dict(), "side": self.side,
                "hausdorff": float(self.hausdorff), "n_input": int(self.n_input),
                "exact": bool(self.exact)}


def inner(shape, eps: float | None = None, *, max_vertices: int | None = None) -> Simplified:
    """A polygon inside the object with fewer vertices (see the module notes).

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object ``A`` (holes allowed).
    eps : float, optional
        Refine until every removed run lies within ``eps`` of its chord.
        ``None``: no distance goal (then ``max_vertices`` is required).
    max_vertices : int, optional
        Vertex budget over all rings: refinement by distance stops when it is
        reached (splits the one-sided rule or an exact check demand still
        happen, so a result may exceed it).

    Returns
    -------
    Simplified
        ``shape ⊂ A`` (exactly), ``hausdorff`` its certified distance.

    Raises
    ------
    InvalidParameterError
        ``eps`` negative or not a number, ``max_vertices`` below 3, or both
        ``None``.

    Examples
    --------
    >>> bump = [[0, 0], [1, 0], [1, -0.001], [2, 0], [2, 2], [0, 2]]
    >>> s = inner(bump, 0.01)
    >>> s.shape.exterior.tolist(), s.hausdorff < 0.0011
    ([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]], True)
    """
    return simplified(shape, "inner", eps, max_vertices=max_vertices)


def outer(shape, eps: float | None = None, *, max_vertices: int | None = None) -> Simplified:
    """A polygon covering the object with fewer vertices (see the module notes).

    Parameters are those of :func:`inner`; the result covers ``A`` exactly.

    Examples
    --------
    >>> dent = [[0, 0], [1, 0], [1, 0.001], [2, 0], [2, 2], [0, 2]]
    >>> s = outer(dent, 0.01)
    >>> s.shape.exterior.tolist(), s.hausdorff < 0.0011
    ([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]], True)
    """
    return simplified(shape, "outer", eps, max_vertices=max_vertices)


def simplified(shape, side: str, eps: float | None = None, *,
               max_vertices: int | None = None) -> Simplified:
    """:func:`inner` or :func:`outer` by name (``side``).

    >>> simplified([[0, 0], [1, 0], [0, 1]], "outer", 0.1).exact
    True
    """
    A = as_shape(shape)
    side = as_choice(side, "side", SIDES)
    if eps is None and max_vertices is None:
        from .errors import InvalidParameterError

        raise InvalidParameterError("simplify needs eps or max_vertices (or both), got neither")
    eps = 0.0 if eps is None else as_nonnegative(eps, "eps")  # None: the budget decides
    budget = None if max_vertices is None else as_int(max_vertices, "max_vertices", low=3)
    return _simplify(A, side, eps, budget)


def for_pipeline(shape, side: str, max_vertices: int, tolerance=None) -> Simplified:
    """The approximation a pipeline step works on, cached on the shape.

    The object itself (``exact=True``) up to :data:`PIPELINE_ABOVE`
    vertices, else ``simplified(shape, side, tolerance.simplify * extent,
    max_vertices=max_vertices)``.

    >>> for_pipeline([[0, 0], [1, 0], [0, 1]], "inner", 64).exact
    True
    """
    from .tolerance import as_tolerance

    A = as_shape(shape)
    if A.n_vertices <= PIPELINE_ABOVE:
        return _exact(A, as_choice(side, "side", SIDES))
    x0, y0, x1, y1 = A.bounds
    eps = as_tolerance(tolerance).simplify * max(x1 - x0, y1 - y0)
    return A._simplified(side, eps, max_vertices)


# ----------------------------------------------------------------------------- the work


def _exact(A: Shape, side: str) -> Simplified:
    return Simplified(A, side, 0.0, A.n_vertices, True)


def _chain(ring: np.ndarray, n: int, i: int, j: int, sign: float, allow: float):
    """Run ``i -> j`` (indices mod ``n``) of ``ring``: (error, split vertex).

    When a vertex lies on the wrong side of the chord farther than
    ``allow``, the run must be split: the error is then ``inf``, the split
    the farthest such vertex, and ``forced`` is True.  Else the
    error is the largest distance of a vertex from the chord and the split
    that vertex.  Returns ``(error, split, forced)``.
    """
    a, b = ring[i % n], ring[j % n]
    idx = np.arange(i + 1, j) % n
    p = ring[idx]
    e = b - a
    ee = float(e @ e)
    d = p - a
    if ee > 0:
        side = sign * (e[0] * d[:, 1] - e[1] * d[:, 0]) / np.sqrt(ee)
        wrong = side > allow
        if wrong.any():
            return np.inf, i + 1 + int(np.argmax(side)), True
        t = np.clip((d @ e) / ee, 0.0, 1.0)
        dist = np.hypot(d[:, 0] - t * e[0], d[:, 1] - t * e[1])
    else:  # the ring comes back to the same point: no chord to speak of
        return np.inf, i + 1 + int(np.argmax(np.hypot(d[:, 0], d[:, 1]))), True
    k = int(np.argmax(dist))
    return float(dist[k]), i + 1 + k, False


class _Rings:
    """The one-sided refinement of every ring of ``A`` at once."""

    def __init__(self, A: Shape, side: str, allow: float):
        self.rings = [A.exterior, *A.holes]
        self.allow = allow
        # interior of A is on the left of every ring; inner drops runs on the
        # right of their chord (sign +1 marks the left as wrong), outer the reverse
        self.sign = 1.0 if side == "inner" else -1.0
        self.kept = []
        self.heap: list = []
        for r, ring in enumerate(self.rings):
            n = len(ring)
            far = int(np.argmax(np.hypot(*(ring - ring[0]).T)))
            far = min(max(far, 1), n - 1)
            self.kept.append({0, far})
            self.push(r, 0, far)
            self.push(r, far, n)

    def push(self, r: int, i: int, j: int) -> None:
        if j - i < 2:
            return
        err, k, forced = _chain(self.rings[r], len(self.rings[r]), i, j, self.sign, self.allow)
        heapq.heappush(self.heap, (-err, r, i, j, k, forced))

    def split(self, item) -> None:
        _, r, i, j, k, _ = item
        self.kept[r].add(k % len(self.rings[r]))
        self.push(r, i, k)
        self.push(r, k, j)

    def count(self) -> int:
        return sum(len(k) for k in self.kept)

    def refine(self, eps: float, budget: int | None, cap: int | None = None) -> bool:
        """Split runs on the wrong side first, and by error down to ``eps`` or
        until the budget is spent (but at least an eighth of it on errors, so
        runs split by force do not starve the rest); then every ring gets at
        least 3 vertices.  False (given up) once more than ``cap`` are kept."""
        by_error = 0
        while self.heap:
            err = -self.heap[0][0]
            if err <= eps or (budget is not None and self.count() >= budget
                              and 8 * by_error >= budget):
                break
            if cap is not None and self.count() > cap:
                return False
            by_error += err != np.inf
            self.split(heapq.heappop(self.heap))
        return self.settle(cap)

    def settle(self, cap: int | None = None) -> bool:
        """Split every run still on the wrong side; give every ring 3 vertices.
        False (given up) once more than ``cap`` are kept."""
        while any(h[5] for h in self.heap):  # runs on the wrong side, beyond the budget
            if cap is not None and self.count() > cap:
                return False
            forced = [h for h in self.heap if h[5]]
            self.heap = [h for h in self.heap if not h[5]]
            heapq.heapify(self.heap)
            for h in forced:
                self.split(h)
        for r in range(len(self.rings)):
            while len(self.kept[r]) < 3:
                mine = [h for h in self.heap if h[1] == r]
                if not mine:
                    break
                worst = min(mine)
                self.heap.remove(worst)
                heapq.heapify(self.heap)
                self.split(worst)
        return True

    def error(self) -> float:
        """The largest error of a run still replaced by its chord."""
        return max((-h[0] for h in self.heap), default=0.0)

    def chords(self):
        """Every run that is replaced by its chord: heap items and segments (c, 2, 2)."""
        items = list(self.heap)
        segs = np.array([[self.rings[r][i % len(self.rings[r])],
                          self.rings[r][j % len(self.rings[r])]] for _, r, i, j, _, _ in items])
        return items, segs.reshape(-1, 2, 2)

    def edges(self) -> np.ndarray:
        """The kept edges of the object itself (consecutive kept vertices), (e, 2, 2)."""
        out = []
        for ring, kept in zip(self.rings, self.kept):
            k = np.array(sorted(kept), dtype=np.intp)
            nxt = np.roll(k, -1)
            one = (nxt - k) % len(ring) == 1
            out.append(np.stack([ring[k[one]], ring[nxt[one]]], axis=1))
        return np.concatenate(out).reshape(-1, 2, 2)

    def ring(self, r: int) -> np.ndarray:
        return self.rings[r][np.array(sorted(self.kept[r]), dtype=np.intp)]


def _bad_chords(A: Shape, side: str, poly, segs: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """The chords next to where the polygon leaves its side of ``A`` (GEOS overlay)."""
    import shapely

    lines = shapely.linestrings(segs)
    if not poly.is_valid:  # chords that meet a chord or kept edge other than at a shared end
        every = np.concatenate([lines, shapely.linestrings(edges.reshape(-1, 2, 2))])
        tree = shapely.STRtree(every)
        i, j = tree.query(lines, predicate="intersects")
        keep = i != j
        i, j = i[keep], j[keep]
        meet = ~shapely.relate_pattern(lines[i], every[j], "FF*F*****")
        bad = np.zeros(len(segs), dtype=bool)
        bad[i[meet]] = True
        bad[j[meet & (j < len(segs))]] = True
        if bad.any():
            return bad
    try:
        off = poly.difference(A.geometry) if side == "inner" else A.geometry.difference(poly)
    except shapely.errors.GEOSException:  # still invalid: test every chord
        if side == "inner":
            return ~shapely.covers(A.geometry, lines)
        return ~shapely.relate_pattern(A.geometry, lines, "F********")
    if off.is_empty:
        return np.zeros(len(segs), dtype=bool)
    return shapely.intersects(off, lines)


def _polygon(A: Shape, rings: _Rings, side: str):
    """The approximation as a shapely polygon (None when degenerate)."""
    import shapely

    ext = rings.ring(0)
    if len(ext) < 3:
        return None
    shell = shapely.Polygon(ext)
    holes = []
    for r in range(1, len(rings.rings)):
        h = rings.ring(r)
        if len(h) < 3:
            if side == "inner":
                return None
            continue  # outer: a hole that collapsed is filled
        if side == "inner" and not shell.contains(shapely.Point(h[0])):
            continue  # cut off by an exterior chord: outside the polygon already
        holes.append(h)
    return shapely.Polygon(ext, holes)


def _checked(A: Shape, side: str, poly) -> bool:
    """Whether ``poly`` is valid and on its side of ``A`` (exact ``covers``)."""
    if poly is None or not poly.is_valid:
        return False
    return bool(A.geometry.covers(poly) if side == "inner" else poly.covers(A.geometry))


def _simplify(A: Shape, side: str, eps: float, budget: int | None) -> Simplified:
    if A.n_vertices <= 3 * (1 + len(A.holes)):
        return _exact(A, side)
    x0, y0, x1, y1 = A.bounds
    extent = max(x1 - x0, y1 - y0)
    # strictly one-sided; then, for a curve that bends the wrong way (a round
    # hole of an inner polygon), vertices up to eps on the wrong side and the
    # polygon moved eps to its side; the one with fewer vertices
    limit = A.n_vertices // 2 if budget is None else 2 * budget
    strict = _attempt(A, side, eps, budget, 0.0, extent, cap=limit)
    if strict is not None:
        return strict
    # chords within eps / 3 and an offset of eps / 3 (corners 2 eps / 3): within eps
    third = eps / 3.0
    found = [strict, _attempt(A, side, third, budget, third, extent) if eps > 0 else None]
    found = [f for f in found if f is not None]
    if not found:
        return _exact(A, side)
    return min(found, key=lambda f: f.shape.n_vertices)


def _offset(poly, side: str, allow: float):
    """``poly`` moved by ``allow`` to its side with mitred corners (a mitred
    inward offset lies inside the exact one, a mitred outward one holds it);
    None unless one polygon is left."""
    import shapely

    d = allow * (1.0 + _OFFSET_SLACK)
    moved = poly.buffer(-d if side == "inner" else d, join_style="mitre", mitre_limit=_MITRE)
    return moved if isinstance(moved, shapely.Polygon) and not moved.is_empty else None


def _attempt(A: Shape, side: str, eps: float, budget: int | None, allow: float,
             extent: float, cap: int | None = None) -> Simplified | None:
    """One simplification letting vertices ``allow`` to the wrong side; None
    when its checks fail or it keeps more than ``cap`` vertices."""
    from .errors import InvalidShapeError

    R = _Rings(A, side, allow)
    if not R.refine(eps, budget, cap):
        return None
    for _ in range(_CHECK_ROUNDS):
        poly = _polygon(A, R, side)
        if allow > 0:
            poly = _offset(poly, side, allow) if poly is not None and poly.is_valid else None
            if not _checked(A, side, poly):
                return None
            break
        if _checked(A, side, poly):
            break
        items, segs = R.chords()
        bad = (_bad_chords(A, side, poly, segs, R.edges())
               if poly is not None and len(items) else None)
        if bad is None or not bad.any():
            return None
        worse = {items[k] for k in np.flatnonzero(bad)}
        R.heap = [h for h in R.heap if h not in worse]
        heapq.heapify(R.heap)
        for item in worse:
            R.split(item)
        R.settle()  # the cap bounds the refinement, not these repairs
    else:
        return None
    try:
        S = as_shape(poly, name=f"{side} approximation", check_simple=False)
    except InvalidShapeError:
        return None
    if S.n_vertices >= A.n_vertices:
        return _exact(A, side)
    bound = R.error() + _MITRE * allow * (1.0 + _OFFSET_SLACK) + _ROUNDING * extent
    return Simplified(S, side, float(bound), A.n_vertices, False)
