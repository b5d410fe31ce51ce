"""The capture condition: when a cycle of disc robots provably captures an object.

Sudsang [1]_ gives a sufficient condition, and corral checks it rule by rule.
Robots are discs of a common radius ``r`` with centers ``p_1 ... p_n`` taken as a
cycle; ``A`` is the object and ``B`` a convex subset of it with width ``W``.

a. **Cycle** (Lemma 2): ``n >= 3`` and the centers form a simple polygon;
   robots are real discs, so no two centers are closer than ``2r``.
b. **No overlap** (Lemma 3): no robot overlaps ``A``: ``distance(p_i, A) >= r``
   (touching allowed).  Then whatever blocks ``B`` blocks ``A``.
c. **Gaps** (Lemma 2 with Fig. 7): every consecutive center distance
   ``|p_i p_{i+1}| < W + 2r``.
d. **Convex cycle**: the centers are in convex position (collinear allowed).
   The half-plane argument of Lemma 2 uses that the wall beyond robot
   ``i + 1`` on the line of gap ``i`` leaves through the outer side of the
   next gap; at a reflex robot it does not, so corral does not claim capture
   for a reflex cycle itself (use :func:`corral.verify` for those); but if
   the robots on the convex hull of the cycle, in cycle order, satisfy every
   rule, they capture the object alone and the other robots are only extra
   obstacles, so the whole team captures it (``CaptureResult.cycle``).
e. **Surrounding** (Definition 3, Lemma 1): disc robots of radius ``r`` block
   ``B`` exactly as point robots at their centers block ``B_r = B + D(r)``,
   the object grown by ``r``, whose width is ``W + 2r``.  For every gap line
   ``L_i``, ``B_r`` meets ``L_i`` only inside the gap between the two centers
   (touching a center allowed), and ``B_r`` lies on the inner side of the
   gap: either entirely, or it straddles the gap with its outer part the
   small cap, i.e. the normals of ``B_r`` at the two chord endpoints turn by
   less than ``pi`` across the outer side (Lemma 1's proof: they turn by
   exactly ``pi`` only when the chord is at least ``W + 2r`` long, which the
   gap bound rules out).  For a convex cycle the inner sides intersect in
   the robot polygon, non-empty and bounded.

Two more rules decide *which* cycle and *which* object are judged:

* **Order** (``order="auto"``).  Capture is a property of the robot set once
  a cycle through it passes the rules: the cycle only names the gaps.  When
  the robots as given do not form a simple polygon but are in convex
  position, their order by angle about the centroid is the one simple cycle
  through them (for points in convex position the convex polygon is the only
  simple polygon), and it is judged instead; failing that, the robots on
  the convex hull are judged alone (the others are extra obstacles, as in
  rule d).  ``CaptureResult.cycle`` records the order used.
* **Holes.**  When every robot center lies outside the object's exterior
  ring, the object is judged with its holes filled.  Proof: during any
  motion of the object the robots stay out of its material (a closed set),
  so each robot's position relative to the object moves continuously in the
  complement of the material, whose components are the outside and the
  holes; it starts in the outside component, so it never enters a hole, and
  the free motions of the object are exactly those of the filled object.
  A robot inside a hole is judged against the object with its holes (and
  :func:`corral.verify` can prove cages with robots in holes).

Every comparison goes through one :class:`~corral.tolerance.Tolerance`:
strict inequalities (rules c, e's turning) are conservative, contacts
(rules b, e's chord ends) are tolerant; see :mod:`corral.tolerance`.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._checks import as_choice, as_radius, as_robots, freeze
from ._geometry import close_pairs, nearest_on_polygon, signed_area
from .errors import InvalidParameterError
from .shapes import Shape, as_shape
from .subsets import default_subset
from .tolerance import Tolerance, as_tolerance
from .width import convex_hull, width

__all__ = [
    "ORDERS",
    "REASONS",
    "CaptureResult",
    "as_radius",
    "as_robots",
    "check_capture",
    "check_capture_batch",
    "eroded_subsets",
    "judged_shape",
    "resolve_subset",
]

#: Reason codes of :class:`CaptureResult`, in the order the rules are checked.
REASONS = (
    "captured",
    "too-few-robots",
    "robots-overlap",
    "robot-overlaps-object",
    "not-simple",
    "not-convex",
    "gap-too-wide",
    "not-surrounding",
)
_CODE = {name: k for k, name in enumerate(REASONS)}
#: Up to this many robots, the pairwise robot test runs vectorized over all cycles.
_PAIRWISE_VECTORIZED = 64
#: Up to this many subset vertices, the surrounding fast path measures every
#: gap line against every vertex at once ((lines, vertices) products).
_SUBSET_VERTEX_BROADCAST = 32


@dataclass(frozen=True, eq=False)
class CaptureResult:
    """The verdict of :func:`check_capture`; truthy iff captured.

    Attributes
    ----------
    captured : bool
        True when every rule holds: the robots provably capture the object.
    reason : str
        ``"captured"`` or the first failed rule: ``"too-few-robots"``,
        ``"robots-overlap"``, ``"not-simple"``, ``"not-convex"``, ``"robot-overlaps-object"``,
        ``"gap-too-wide"``, ``"not-surrounding"``.
    detail : str
        A sentence naming the robot or gap and by how much it fails.
    width : float
        ``W``, the width of the convex subset used.
    radius : float
        The robot radius ``r``.
    gaps : (n,) float array
        ``|p_i p_{i+1}|`` in the given cycle order (gap ``i`` joins robot
        ``i`` and robot ``i + 1 mod n``).
    margins : (n,) float array
        ``W + 2r - gaps``; all must be positive (beyond the tolerance).
    worst : int
        Index of the tightest gap (smallest margin).
    index : int or None
        The robot or gap the failed rule names, if any (a gap index counts
        along ``cycle``).
    subset : (m, 2) float array
        The convex subset ``B`` the condition was checked with.
    cycle : (c,) int array
        The robots (indices into ``robots``) whose cycle the verdict rests
        on: all of them, or, for a cycle that is not convex, its convex-hull
        robots in cycle order when those alone capture (extra robots are
        extra obstacles: they cannot free the object), or the robots in
        the cycle order corral found for robots in convex position given
        out of order.  ``gaps`` and ``margins`` are those of this cycle.
    holes_filled : bool
        True when every robot lies outside the object's exterior ring, so
        the object was judged with its holes filled (a robot outside can
        never get into a hole: it would have to cross the material).
    """

    captured: bool
    reason: str
    detail: str
    width: float
    radius: float
    gaps: np.ndarray
    margins: np.ndarray
    worst: int
    index: int | None
    subset: np.ndarray = field(repr=False)
    cycle: np.ndarray = field(default=None, repr=False)
    holes_filled: bool = False

    def __post_init__(self) -> None:
        freeze(self)

    def __bool__(self) -> bool:
        return bool(self.captured)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "captured": bool(self.captured),
            "reason": self.reason,
            "detail": self.detail,
            "width": float(self.width),
            "radius": float(self.radius),
            "gaps": np.asarray(self.gaps).tolist(),
            "margins": np.asarray(self.margins).tolist(),
            "worst": int(self.worst),
            "index": None if self.index is None else int(self.index),
            "subset": np.asarray(self.subset).tolist(),
            "cycle": None if self.cycle is None else np.asarray(self.cycle).tolist(),
            "holes_filled": bool(self.holes_filled),
        }


# ----------------------------------------------------------------------------- inputs


ORDERS = ("auto", "given")




def _outside_exterior(shape: Shape, P: np.ndarray) -> np.ndarray:
    """For robot cycles P (k, n, 2): True where every center lies outside the
    exterior ring (on it counts as outside: a disc there touches the object
    from outside)."""
    import shapely

    pts = P.reshape(-1, 2)
    inside = shapely.contains_xy(shape.filled.geometry, pts[:, 0], pts[:, 1])
    return ~inside.reshape(P.shape[:-1]).any(-1)


def judged_shape(shape: Shape, robots: np.ndarray) -> Shape:
    """The object the capture condition is judged against for these robots.

    ``shape.filled`` when the shape has holes and every robot center lies
    outside its exterior ring (robots outside can never reach a hole), the
    shape itself otherwise.  ``robots`` is (n, 2).
    """
    if shape.holes and bool(_outside_exterior(shape, np.asarray(robots)[None])[0]):
        return shape.filled
    return shape


def _angular_order(P: np.ndarray) -> np.ndarray:
    """Robot indices sorted by angle around their centroid (CCW)."""
    d = P - P.mean(axis=0)
    return np.argsort(np.arctan2(d[:, 1], d[:, 0]), kind="stable")


#: The erosions of a convex subset ``B`` (fractions of its width) that
#: :func:`eroded_subsets` adds.  A robot pressing on ``B`` fails the
#: surrounding rule for ``B`` itself (the smooth boundary of ``B + D(r)``
#: cannot sit in a corner of a convex cycle), but it passes for ``B`` shrunk
#: by ``delta`` when the gaps leave room for a width ``W - 2 delta``: any
#: convex subset of the object will do (Lemma 3).
EROSIONS = (0.01, 0.03, 0.1)


def eroded_subsets(shape, subset=None, fractions=EROSIONS) -> tuple[np.ndarray, ...]:
    """``B`` (:func:`resolve_subset`) and its erosions by ``fractions`` of its width.

    Each is a convex subset of the object, so each may stand in for ``B`` in
    the capture condition (Lemma 3); those that vanish are left out.

    Examples
    --------
    >>> B, *rest = eroded_subsets([[0, 0], [2, 0], [2, 2], [0, 2]])
    >>> len(rest), rest[0].min(0).round(3).tolist(), rest[0].max(0).round(3).tolist()
    (3, [0.02, 0.02], [1.98, 1.98])
    """
    import shapely

    A = as_shape(shape)
    B = resolve_subset(A, subset)
    W = float(width(B).value)
    out = [B]
    for f in fractions:
        eroded = erosion(A, B, f * W)
        if eroded is not None:
            out.append(eroded)
    return tuple(out)


def erosion(shape: Shape, B, delta: float) -> np.ndarray | None:
    """The convex subset ``B`` of ``shape`` (resolved by :func:`resolve_subset`:
    once per array) eroded by ``delta > 0``, as a CCW hull array; None when it
    vanishes.

    The erosion of a convex subset is a convex subset (it lies ``delta``
    inside ``B``, far beyond rounding), so it is remembered as resolved for
    ``shape`` without the checks of :func:`resolve_subset`: a controller
    trying many depths pays for none of them.

    Examples
    --------
    >>> sq = as_shape([[0, 0], [2, 0], [2, 2], [0, 2]])
    >>> erosion(sq, resolve_subset(sq, None), 0.5).min(0).tolist()
    [0.5, 0.5]
    >>> erosion(sq, resolve_subset(sq, None), 1.5) is None
    True
    """
    import shapely

    B = resolve_subset(shape, B)
    g = shapely.Polygon(B).buffer(-float(delta), join_style="mitre")
    if g.is_empty or g.geom_type != "Polygon":
        return None
    hull = convex_hull(np.asarray(g.exterior.coords, float)[:-1])
    if len(hull) < 3 or not signed_area(hull) > 0:
        return None
    hull.flags.writeable = False
    _remember(_RESOLVED, (shape.digest, hull.shape, hull.tobytes()), hull, _RESOLVED_SIZE)
    return hull


def resolve_subset(shape: Shape, subset) -> np.ndarray:
    """The convex subset ``B`` the capture condition uses, as a CCW hull array.

    ``subset=None``: the shape itself when convex, else
    :func:`corral.subsets.default_subset` (computed once per shape).  A given
    subset (an array, a polygon or a :class:`~corral.subsets.ConvexSubset`)
    is checked to be convex and to lie inside the shape (exactly, GEOS
    ``covers``).  Every function that builds on the capture condition
    resolves its subset here, so they all agree with :func:`check_capture`.
    """
    if subset is None:
        if shape.is_convex:
            return convex_hull(shape.exterior)
        return convex_hull(default_subset(shape).polygon)
    poly = getattr(subset, "polygon", subset)  # accept a ConvexSubset result
    key = None
    if isinstance(poly, np.ndarray) and poly.dtype == np.float64:
        key = (shape.digest, poly.shape, poly.tobytes())
        hit = _RESOLVED.get(key)
        if hit is not None:
            return hit
    b = as_shape(poly, name="subset")
    if not b.is_convex:
        raise InvalidParameterError("subset must be convex (Lemma 2 needs a convex B)")
    if not shape.geometry.covers(b.geometry):
        raise InvalidParameterError("subset must lie inside the object (Lemma 3)")
    hull = convex_hull(b.exterior)
    if key is not None:
        hull.flags.writeable = False
        _remember(_RESOLVED, key, hull, _RESOLVED_SIZE)
    return hull


#: Subsets given as float arrays, checked once per (shape, subset): the same
#: arrays come back in every call of a controller loop.
_RESOLVED: dict = {}
_RESOLVED_SIZE = 256


# ----------------------------------------------------------------------------- geometry


def _ccw_angle(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Counter-clockwise angle from vectors a to b, in [0, 2 pi)."""
    ang = np.arctan2(a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0], (a * b).sum(-1))
    return np.where(ang < 0, ang + 2 * np.pi, ang)


def _chords(hull: np.ndarray, r: float, p: np.ndarray, d: np.ndarray, nu: np.ndarray):
    """Chord of B_r = hull + D(r) on lines p + t d (inner normal nu).

    Returns t0, t1 (nan where the line misses B_r), and the signed inner
    distances h (..., m) of the hull vertices.
    """
    relx = hull[:, 0] - p[..., 0, None]  # (..., m)
    rely = hull[:, 1] - p[..., 1, None]
    dx, dy = d[..., 0, None], d[..., 1, None]
    nx, ny = nu[..., 0, None], nu[..., 1, None]
    h = relx * nx + rely * ny
    s = relx * dx + rely * dy
    lo = np.full(h.shape[:-1], np.inf)
    hi = np.full(h.shape[:-1], -np.inf)
    if r > 0:  # vertex discs
        w2 = r * r - h * h
        ok = w2 >= 0
        w = np.sqrt(np.where(ok, w2, 0.0))
        lo = np.where(ok, s - w, np.inf).min(-1)
        hi = np.where(ok, s + w, -np.inf).max(-1)
    # outward-offset edges (the edges themselves when r == 0)
    e = np.concatenate([hull[1:], hull[:1]]) - hull
    ox, oy = (np.stack([e[:, 1], -e[:, 0]]) / np.hypot(e[:, 0], e[:, 1])) * r
    oh = ox * nx + oy * ny
    os_ = ox * dx + oy * dy
    hu, hw = h + oh, _shifted(h, 1) + oh
    su, sw = s + os_, _shifted(s, 1) + os_
    hit = ((hu <= 0) != (hw <= 0)) | (hu == 0) | (hw == 0)
    diff = hu - hw
    lam = np.clip(np.divide(hu, diff, out=np.zeros_like(hu), where=diff != 0), 0.0, 1.0)
    t = su + lam * (sw - su)
    lo = np.minimum(lo, np.where(hit, t, np.inf).min(-1))
    hi = np.maximum(hi, np.where(hit, t, -np.inf).max(-1))
    miss = ~np.isfinite(lo)
    return np.where(miss, np.nan, lo), np.where(miss, np.nan, hi), h


def _outer_turn_polygon(hull: np.ndarray, h: np.ndarray, reach: float):
    """Conservative normals of ``B_r`` at the ends of its outer cap, from B.

    The cap of ``B_r`` beyond the line comes from the vertices of B with
    ``h < reach`` (``reach`` = r plus the contact margin).  Its entry normal
    is at or after the normal of the edge arriving at the first such vertex,
    its exit normal at or before the normal of the edge leaving the last, so
    turning between those two edge normals bounds the cap's turning from
    above.  Returns the two normals and a mask of lines where every vertex
    is in the cap (B lies beyond the line: the cap is all of it).
    """
    m = len(hull)
    e = np.roll(hull, -1, axis=0) - hull
    o = np.stack([e[:, 1], -e[:, 0]], -1)
    o = o / np.hypot(o[:, 0], o[:, 1])[:, None]
    cap = h < reach
    first = np.argmax(cap & ~np.roll(cap, 1, axis=-1), axis=-1)
    last = np.argmax(cap & ~np.roll(cap, -1, axis=-1), axis=-1)
    return o[(first - 1) % m], o[last], cap.all(-1)


def _gap_fails(B, r, q0, d, nu, g, m, tol, scale) -> np.ndarray:
    """Rule e for gap lines q0 + t d, t in [0, g] (L,): True where it fails."""
    t0, t1, h = _chords(B, r, q0, d, nu)
    hit = np.isfinite(t0)
    outside_gap = hit & ((t0 < -m) | (t1 > g + m))
    hmin, hmax = h.min(-1), h.max(-1)
    crosses = (hmin - r < 0) & (hmax + r > 0)
    wrong_side = hmax + r <= 0
    # side of a straddled gap: turning of the normal over the outer cap
    if r > tol.normal_resolution * scale:  # exact normals of B_r, well resolved
        t = np.nan_to_num(np.stack([t0, t1]))  # both ends of each chord at once
        ax, ay = q0[:, 0] + t * d[:, 0], q0[:, 1] + t * d[:, 1]
        nx, ny = nearest_on_polygon(ax, ay, B)
        n_a, n_b = np.stack([ax - nx, ay - ny], -1)
        all_cap = np.zeros(len(q0), dtype=bool)
    else:  # r too small to resolve: conservative normals from B's edges
        n_a, n_b, all_cap = _outer_turn_polygon(B, h, r + m)
    out = -nu
    phi = _ccw_angle(n_a, out) + _ccw_angle(out, n_b)
    big_cap = crosses & (hit | all_cap) & (all_cap | ~(phi < np.pi - tol.angle))
    return outside_gap | wrong_side | big_cap


def _local(A: Shape, B: np.ndarray, P: np.ndarray):
    """Move the scene so B's first vertex is the origin: products of
    coordinates far from the origin (1e9 offsets) lose no precision then.
    The moved object is kept per (object, offset): a controller loop checks
    the same scene again and again, and the moved shape's geometry (and its
    prepared predicates) is built once."""
    o = B[0].copy()
    key = (A.digest, o.tobytes())
    J = _MOVED.get(key)
    if J is None:
        J = A.moved((-o[0], -o[1], 0.0))
        _remember(_MOVED, key, J, _MOVED_SIZE)
    return J, B - o, P - o


def subset_width(B: np.ndarray) -> float:
    """The width of the convex subset ``B`` (a float array), computed once per array."""
    key = (B.shape, B.tobytes())
    W = _WIDTHS.get(key)
    if W is None:
        W = float(width(B).value)
        _remember(_WIDTHS, key, W, _RESOLVED_SIZE)
    return W


def _remember(cache: dict, key, value, size: int) -> None:
    """Store ``value`` in one of the small caches, dropping the oldest entry when full."""
    if len(cache) >= size:
        cache.pop(next(iter(cache)))
    cache[key] = value


#: Moved objects and subset widths of :func:`_local` and :func:`subset_width` (few
#: moved objects: each may be a big outline with its geometry).
_MOVED: dict = {}
_MOVED_SIZE = 8
_WIDTHS: dict = {}


def _shifted(Z: np.ndarray, s: int) -> np.ndarray:
    """``Z[..., (i + s) % n]`` for (..., n) arrays."""
    return np.concatenate([Z[..., s:], Z[..., :s]], axis=-1)


class _Cycles:
    """k robot cycles (k, n, 2) judged against one scene, rule by rule.

    Each rule method marks the live cycles (no rule failed yet) that it
    fails with its reason code and the robot or gap it names; the order in
    which :func:`_evaluate` calls them decides which failure is reported.
    Everything is in local coordinates.
    """

    def __init__(self, A: Shape, B: np.ndarray, P: np.ndarray, r: float, tol: Tolerance):
        self.A, self.B, self.P, self.r, self.tol = A, B, P, r, tol
        self.k, self.n = P.shape[:2]
        self.W = subset_width(B)
        self.scale = self.W + 2 * r
        self.m = tol.margin(self.scale)
        self.code = np.zeros(self.k, dtype=np.int8)
        self.index = np.full(self.k, -1, dtype=np.int64)
        self.X = np.ascontiguousarray(P[..., 0])
        self.Y = np.ascontiguousarray(P[..., 1])
        self.gx = _shifted(self.X, 1) - self.X
        self.gy = _shifted(self.Y, 1) - self.Y
        self.gaps = np.hypot(self.gx, self.gy)
        self.orient = np.ones(self.k)

    def live(self) -> np.ndarray:
        return self.code == 0

    def fail(self, mask, name: str, idx) -> None:
        new = mask & (self.code == 0)
        self.code[new] = _CODE[name]
        self.index[new] = np.asarray(idx)[new] if np.ndim(idx) else idx

    def fail_rows(self, rows: np.ndarray, bad: np.ndarray, which: np.ndarray, name: str) -> None:
        """Fail cycles ``rows`` (indices) where ``bad``, naming ``which``."""
        full, idx = np.zeros(self.k, dtype=bool), np.zeros(self.k, dtype=np.int64)
        full[rows], idx[rows] = bad, which
        self.fail(full, name, idx)

    # ------------------------------------------------------------------ rules

    def robots_overlap(self) -> None:
        """Robots are discs: no two may overlap (touching allowed); coincident
        points (r = 0) are left to the simplicity rule."""
        rows = np.flatnonzero(self.live())
        if not self.r > 0 or not len(rows):
            return
        lim = 2 * self.r - self.m
        Xs, Ys = self.X[rows], self.Y[rows]
        if self.n <= _PAIRWISE_VECTORIZED:
            close = np.zeros(Xs.shape, dtype=bool)
            for s in range(1, self.n // 2 + 1):  # pairs (i, i + s): each pair once
                ex, ey = Xs - _shifted(Xs, s), Ys - _shifted(Ys, s)
                close |= ex * ex + ey * ey < max(lim, 0.0) ** 2
            bad, which = close.any(1), np.argmax(close, 1)
        else:
            bad = np.zeros(len(rows), dtype=bool)
            which = np.zeros(len(rows), dtype=np.int64)
            for j in range(len(rows)):
                i, _, _ = close_pairs(np.stack([Xs[j], Ys[j]], -1), lim)
                if len(i):
                    bad[j], which[j] = True, int(i[0])
        self.fail_rows(rows, bad, which, "robots-overlap")

    def robot_overlaps_object(self) -> None:
        """b. No robot overlaps A (touching allowed); the exact distance only
        for centers near A's bounding circle."""
        live = self.live()
        if not live.any():
            return
        A, r, m = self.A, self.r, self.m
        overlap = np.zeros((int(live.sum()), self.n), dtype=bool)
        c0 = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
        rho = float(np.hypot(*(A.exterior - c0).T).max())
        ex, ey = self.X[live] - c0[0], self.Y[live] - c0[1]
        near = ex * ex + ey * ey <= (rho + r) ** 2
        if near.any():
            import shapely

            q = self.P[live][near]
            inside = shapely.contains_xy(A.geometry, q[:, 0], q[:, 1])
            dist = A.boundary_distance(q)
            overlap[near] = (inside & (dist > m)) | (~inside & (dist < r - m))
        self.fail_rows(np.flatnonzero(live), overlap.any(1), np.argmax(overlap, 1),
                       "robot-overlaps-object")

    def simple_and_convex(self) -> None:
        """a. A simple cycle: positive gaps, no fold-backs, total turning
        +-2 pi; d. in convex position (with all turns one way, turning +-2 pi
        is equivalent to simple)."""
        n, tol = self.n, self.tol
        px, py = _shifted(self.gx, n - 1), _shifted(self.gy, n - 1)  # the previous gap
        crs = px * self.gy - py * self.gx
        dot = px * self.gx + py * self.gy
        zero_gap = self.gaps <= 0
        self.fail(zero_gap.any(1), "not-simple", np.argmax(zero_gap, 1))
        total = np.arctan2(crs, dot).sum(1)
        self.orient = np.sign(total)
        lens = self.gaps * _shifted(self.gaps, n - 1)
        foldback = (np.abs(crs) <= tol.collinear * lens) & (dot < 0)
        self.fail(foldback.any(1), "not-simple", np.argmax(foldback, 1))
        reflex = self.orient[:, None] * crs < -tol.collinear * lens
        winding = np.abs(total) / (2 * np.pi)
        self.fail(np.abs(winding - 1) >= 0.5, "not-simple", 0)
        self.fail(reflex.any(1), "not-convex", np.argmax(reflex, 1))

    def gap_too_wide(self) -> None:
        """c. Every gap < W + 2r (strict, conservative)."""
        wide = ~self.tol.less(self.gaps, self.scale, self.scale)
        self.fail(wide.any(1), "gap-too-wide", np.argmax(np.where(wide, self.gaps, -1.0), 1))

    def surrounding(self) -> None:
        """e. Every gap line keeps B_r on its inner side (or straddles it with
        a small outer cap), on counter-clockwise cycles."""
        live = self.live()
        if not live.any():
            return
        n = self.n
        Q = self.P[live]
        flip = self.orient[live] < 0
        if flip.any():
            Q[flip] = Q[flip][:, ::-1]
        bad_gap = _bad_gaps(self.B, self.r, Q, self.m, self.tol, self.scale)
        n_idx = np.argmax(bad_gap, 1)  # report gap indices in the given order
        n_idx = np.where(flip, (n - 2 - n_idx) % n, n_idx)
        self.fail_rows(np.flatnonzero(live), bad_gap.any(1), n_idx, "not-surrounding")


def _bad_gaps(B: np.ndarray, r: float, Q: np.ndarray, m: float, tol: Tolerance,
              scale: float) -> np.ndarray:
    """Rule e for counter-clockwise cycles Q (k, n, 2): (k, n) True where gap
    ``i`` fails.  Fast path first: gap lines that keep ``B_r`` strictly on
    their inner side (inner normal ``nu = (-dy, dx)``, ``h_min = min_j nu .
    (B_j - q0)``)."""
    n = Q.shape[1]
    q0 = Q.reshape(-1, 2)
    LX, LY = np.ascontiguousarray(q0[:, 0]), np.ascontiguousarray(q0[:, 1])
    Qn = np.concatenate([Q[:, 1:], Q[:, :1]], axis=1).reshape(-1, 2)
    dx, dy = Qn[:, 0] - LX, Qn[:, 1] - LY
    g = np.hypot(dx, dy)
    dx /= g
    dy /= g
    c = dx * LY - dy * LX
    if len(B) <= _SUBSET_VERTEX_BROADCAST:
        hmin = (dx * B[:, 1, None] - dy * B[:, 0, None]).min(0)
    else:
        hmin = (np.stack([-dy, dx], -1) @ B.T).min(1)
    near = hmin - c <= r
    bad_gap = np.zeros(len(q0), dtype=bool)
    if near.any():
        d = np.stack([dx[near], dy[near]], -1)
        nu = np.stack([-d[:, 1], d[:, 0]], -1)
        bad_gap[near] = _gap_fails(B, r, q0[near], d, nu, g[near], m, tol, scale)
    return bad_gap.reshape(-1, n)


#: The order rules are checked in: the first failure is the reported reason.
_RULES = ("robots_overlap", "robot_overlaps_object", "simple_and_convex", "gap_too_wide",
          "surrounding")
#: When only the verdict matters, the costly pairwise robot test runs last, on survivors.
_RULES_VERDICT = ("robot_overlaps_object", "simple_and_convex", "gap_too_wide", "surrounding",
                  "robots_overlap")


def _evaluate(A: Shape, B: np.ndarray, P: np.ndarray, r: float, tol: Tolerance,
              first_reason: bool = True):
    """All rules for k robot cycles P (k, n, 2), in local coordinates.

    With ``first_reason`` the code of each cycle is the first failed rule in
    the order of :data:`REASONS`; without, only "captured or not" is exact.

    Returns (code (k,), index (k,), gaps (k, n), W).  Gaps follow the given
    order; the geometry inside works on counter-clockwise cycles.
    """
    cy = _Cycles(A, B, P, r, tol)
    if cy.n < 3:
        cy.code[:] = _CODE["too-few-robots"]
    else:
        for rule in (_RULES if first_reason else _RULES_VERDICT):
            getattr(cy, rule)()
    return cy.code, cy.index, cy.gaps, cy.W


def _hull_cycle(P: np.ndarray, *, given_order: bool = True) -> np.ndarray | None:
    """Indices of the robots on the convex hull of ``P`` or None when that is
    not a smaller cycle of >= 3 robots.  ``given_order``: in the order of the
    given (simple) cycle, i.e. sorted; otherwise counter-clockwise along the
    hull, which is a cycle whatever order ``P`` came in."""
    hull = convex_hull(P)
    if len(hull) < 3 or len(hull) >= len(P):
        return None
    where = {tuple(p): i for i, p in enumerate(P.tolist())}
    idx = [where[tuple(h)] for h in hull.tolist()]
    return np.asarray(sorted(idx) if given_order else idx, dtype=np.int64)


def _hull_cycle_captures(A: Shape, B: np.ndarray, P: np.ndarray, r: float, tol: Tolerance,
                         given_order: bool = True):
    """For one cycle that is not convex: (idx, code, gaps, index) of its hull
    sub-cycle, the robot-robot rule checked on all robots; None if no hull
    sub-cycle exists.  Everything in local coordinates."""
    idx = _hull_cycle(P, given_order=given_order)
    if idx is None:
        return None
    if r > 0 and len(P) > 1:
        m = tol.margin(subset_width(B) + 2 * r)
        d = np.hypot(*(P[:, None] - P[None]).transpose(2, 0, 1))
        np.fill_diagonal(d, np.inf)
        if (d < 2 * r - m).any():
            return None
    code, index, gaps, _ = _evaluate(A, B, P[idx][None], r, tol)
    return idx, int(code[0]), gaps[0], int(index[0])


def _decide(A: Shape, B: np.ndarray, P: np.ndarray, r: float, tol: Tolerance, order: str,
            code: int, index: int, gaps: np.ndarray):
    """The verdict on one cycle P (n, 2) beyond the vectorized rules.

    Given the first failed rule of the cycle as given, try what the rules
    allow: a self-intersecting cycle is ``not-simple``; with ``order="auto"``
    robots in convex position given out of order are judged in their convex
    cycle, and otherwise the robots on their convex hull; a simple cycle
    that is not convex is judged by its hull robots.  Everything in local
    coordinates.  Returns (code, index, gaps, cycle, note).
    """
    n = len(P)
    cycle = np.arange(n)
    if REASONS[code] == "not-convex":
        from ._simple import find_self_intersection

        if find_self_intersection([P]) is not None:
            code = _CODE["not-simple"]
        else:
            sub = _hull_cycle_captures(A, B, P, r, tol)
            if sub is not None and sub[1] == 0:
                return 0, -1, sub[2], sub[0], "hull"
            return code, index, gaps, cycle, None
    if REASONS[code] != "not-simple" or order != "auto" or n < 3:
        return code, index, gaps, cycle, None
    perm = _angular_order(P)
    c2, i2, g2, _ = _evaluate(A, B, P[perm][None], r, tol)
    if REASONS[int(c2[0])] not in ("not-simple", "not-convex"):
        return int(c2[0]), int(i2[0]), g2[0], perm, "reordered"
    sub = _hull_cycle_captures(A, B, P, r, tol, given_order=False)
    if sub is not None and sub[1] == 0:
        return 0, -1, sub[2], sub[0], "hull"
    return code, index, gaps, cycle, "order"


def check_capture(shape, robots, radius, *, subset=None, tolerance=None,
                  order: str = "auto", obstacles=None) -> CaptureResult:
    """Check the sufficient capture condition for one robot cycle.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.  When every robot lies outside its exterior ring,
        ``A`` is judged with its holes filled (``holes_filled`` in the result).
    robots : (n, 2) array_like
        Robot centers in cycle order (either orientation); see ``order``.
    radius : float
        Common robot radius ``r >= 0``.
    subset : (k, 2) array_like, optional
        A convex subset ``B`` of ``A``.  Default: ``A`` itself when convex;
        for a nonconvex ``A`` the widest convex subset corral finds
        (:func:`corral.subsets.default_subset`, computed once per shape).
    tolerance : Tolerance or float, optional
        The tolerance policy (a float is a relative margin).
    order : {"auto", "given"}
        ``"auto"``: when the robots as given do not form a simple cycle,
        corral finds the cycle itself if the robots are in convex position
        (or if the robots on their convex hull capture on their own);
        ``CaptureResult.cycle`` gives the order used.  ``"given"``: the
        robots must be given in cycle order.
    obstacles : sequence of (m, 2) array_like, optional
        Static obstacles that take part in the cycle as barriers (walls,
        corners): see :mod:`corral.barriers` (the rule is a reduction to this
        one; robots in any order).

    Returns
    -------
    CaptureResult
        Truthy iff captured; otherwise ``reason`` and ``detail`` say which
        rule failed where.

    Raises
    ------
    InvalidShapeError, InvalidParameterError
        Bad shape, robots, radius, subset or order.

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> ring = [[0.5 + 0.9 * np.cos(a), 0.5 + 0.9 * np.sin(a)]
    ...         for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
    >>> res = check_capture(square, ring, radius=0.1)
    >>> bool(res), res.reason, round(float(res.margins.min()), 4)
    (True, 'captured', 0.5112)
    >>> check_capture(square, ring[:4], radius=0.1).reason
    'gap-too-wide'
    >>> shuffled = [ring[k] for k in (0, 4, 2, 6, 1, 5, 3, 7)]
    >>> res = check_capture(square, shuffled, radius=0.1)
    >>> bool(res), res.cycle.tolist()
    (True, [5, 3, 7, 0, 4, 2, 6, 1])
    >>> check_capture(square, shuffled, radius=0.1, order="given").reason
    'not-simple'
    """
    if obstacles is not None and len(obstacles):
        from .barriers import check_capture as with_walls

        return with_walls(shape, robots, radius, obstacles=obstacles, subset=subset,
                          tolerance=tolerance)
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    order = as_choice(order, "order", ORDERS)
    J = judged_shape(A, P)
    B = resolve_subset(J, subset)
    A_loc, B_loc, P_loc = _local(J, B, P[None])
    code, index, gaps, W = _evaluate(A_loc, B_loc, P_loc, r, tol)
    n = len(P)
    c, i, g, cycle, note = _decide(A_loc, B_loc, P_loc[0], r, tol, order,
                                   int(code[0]), int(index[0]), gaps[0])
    margins = W + 2 * r - g
    worst = int(np.argmin(margins)) if len(g) else 0
    reason = REASONS[c]
    if note == "hull":
        detail = (f"the {len(cycle)} robots on the convex hull of the cycle capture "
                  f"the object (every gap < W + 2r = {W + 2 * r:.6g}); the other "
                  f"{n - len(cycle)} are extra obstacles")
    else:
        detail = _detail(reason, i, n, g, W, r, cycle)
        if note == "reordered":
            detail += " (robots taken in their convex cycle order, see cycle)"
        elif note == "order":
            detail += ("; give the robots in cycle order: they are not in convex "
                       "position, so corral cannot find the order itself")
    if J is not A:
        detail += "; every robot is outside the exterior ring, so the holes are filled"
    return CaptureResult(
        captured=c == 0,
        reason=reason,
        detail=detail,
        width=W,
        radius=r,
        gaps=g,
        margins=margins,
        worst=worst,
        index=None if c == 0 or i < 0 else i,
        subset=B,
        cycle=cycle,
        holes_filled=J is not A,
    )


def _detail(reason: str, i: int, n: int, gaps: np.ndarray, W: float, r: float,
            cycle: np.ndarray) -> str:
    """The sentence for a verdict; gap ``i`` joins robots ``cycle[i]`` and
    ``cycle[i + 1]`` (indices into the given robots)."""
    lim = W + 2 * r

    def ends(i):
        return f"robots {int(cycle[i])} -> {int(cycle[(i + 1) % len(cycle)])}"

    if reason == "captured":
        return (
            f"{n} robots capture the object: every gap < W + 2r = {lim:.6g} "
            f"(largest {gaps.max():.6g})"
        )
    if reason == "too-few-robots":
        return f"{n} robots, need >= 3 for a cycle"
    if reason == "not-simple":
        return f"the robot cycle is not a simple polygon (at robot {i})"
    if reason == "not-convex":
        return (
            f"the robot cycle turns the wrong way at robot {i}; the capture rule "
            "covers convex cycles only (use verify for this placement)"
        )
    if reason == "robots-overlap":
        return f"robot {i} overlaps another robot (centers closer than 2r = {2 * r:.6g})"
    if reason == "robot-overlaps-object":
        return f"robot {i} overlaps the object (its disc of radius {r:.6g} meets the interior)"
    if reason == "gap-too-wide":
        return (
            f"gap {i} ({ends(i)}) is {gaps[i]:.6g}, "
            f"not < W + 2r = {lim:.6g}"
        )
    return (
        f"gap {i} ({ends(i)}) does not keep the object inside: "
        "the object meets its line outside the gap or lies mostly beyond it"
    )


def check_capture_batch(shape, robots, radius, *, subset=None, tolerance=None,
                        order: str = "auto", chunk: int = 16384) -> np.ndarray:
    """Check many robot cycles against one object at once.

    Parameters
    ----------
    shape, radius, subset, tolerance, order
        As in :func:`check_capture` (holes are filled per cycle).
    robots : (k, n, 2) array_like
        ``k`` robot cycles of ``n`` robots each.
    chunk : int
        Cycles evaluated per vectorized pass: small enough that the work
        arrays stay in cache (16384 was fastest on a 2-core machine).

    Returns
    -------
    (k,) bool array
        True where captured; the same verdicts as :func:`check_capture`.

    Examples
    --------
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> ring = np.c_[0.5 + 0.9 * np.cos(a), 0.5 + 0.9 * np.sin(a)]
    >>> check_capture_batch([[0, 0], [1, 0], [1, 1], [0, 1]],
    ...                     [ring, ring * 3.0], radius=0.1).tolist()
    [True, False]
    """
    A = as_shape(shape)
    P = as_robots(robots, batch=True)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    order = as_choice(order, "order", ORDERS)
    out = np.zeros(len(P), dtype=bool)
    if A.holes and len(P):  # cycles wholly outside the exterior ring: holes filled
        outside = _outside_exterior(A, P)
        groups = [(A.filled, np.flatnonzero(outside)), (A, np.flatnonzero(~outside))]
    else:
        groups = [(A, np.arange(len(P)))]
    redo = (_CODE["not-convex"], _CODE["not-simple"])
    for J, rows in groups:
        if not len(rows):
            continue
        J_loc, B, Q = _local(J, resolve_subset(J, subset), P[rows])
        step = max(1, int(chunk))
        for s in range(0, len(Q), step):
            code, index, gaps, _ = _evaluate(J_loc, B, Q[s:s + step], r, tol, first_reason=False)
            redone = (code == redo[0]) | (code == redo[1])  # hull sub-cycles, cycle order
            for j in np.flatnonzero(redone):
                code[j] = _decide(J_loc, B, Q[s + j], r, tol, order, int(code[j]),
                                  int(index[j]), gaps[j])[0]
            out[rows[s:s + step]] = code == 0
    return out


def reason_codes(shape, robots, radius, *, subset=None, tolerance=None) -> np.ndarray:
    """Reason codes (indices into :data:`REASONS`) for a batch (k, n, 2)."""
    A = as_shape(shape)
    P = as_robots(robots, batch=True)
    B = resolve_subset(A, subset)
    code, _, _, _ = _evaluate(*_local(A, B, P), as_radius(radius), as_tolerance(tolerance))
    return code

