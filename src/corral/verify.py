"""The verifier: a proof that an object is caged, or an exact escape path.

An independent judge of any placement of disc robots around an object ``A``,
by slicing the object's configuration space ``(x, y, theta)`` into intervals
of orientation, in the spirit of Varava et al. [2]_.

At a fixed orientation ``theta`` the translations at which ``A_theta`` (the
object rotated about its reference point) meets robot ``i`` form the
Minkowski sum ``c_i - (A_theta + D(r))``.  The circle of orientations is cut
into intervals ``[a, b]`` of half-width ``delta``; inside one, no object point
moves more than ``eps = 2 rho sin(delta / 2)``, with ``rho`` the largest
distance of ``A`` from its reference point.

* **Outer approximation** (proves *caged*).  For the interval's middle
  orientation ``theta_m``, the set ``A_theta_m (+) D(r - eps)`` (when
  ``r >= eps``) or ``A_theta_m (-) D(eps - r)`` (an erosion, when ``r < eps``)
  lies inside ``A_theta (+) D(r)`` for *every* ``theta`` of the interval.
  corral builds it so that it provably lies inside: the grown shape is a union
  of pieces each inside the true sum (the polygon, its edges thickened by the
  radius, regular polygons *inscribed* in the vertex discs); the eroded shape
  is eroded a little more than asked and then checked exactly by a distance
  computation.  Every piece is shrunk by a safety margin ``mu`` (far above
  GEOS's rounding), so no rounding can close a passage.  The free regions of
  all intervals contain every real motion; their components are linked where
  consecutive intervals' components meet (a path crossing the shared angle
  lies in both).  If the start's linked set holds no component that reaches
  the outer box (beyond every robot disc grown by ``rho``), no motion leads
  out: the object is **caged**.
* **Inner approximation** (finds an *escape*).  The object dilated by
  ``eps + mu_in`` with circumscribed buffers: its free components are free for
  every orientation of the interval.  A chain of such components from the
  start to an unbounded one, linked where they overlap with positive area,
  gives a motion (translate inside a component, rotate to the shared angle in
  the overlap, ...).  It is turned into poses and re-checked exactly by
  :func:`check_path`; only a path that passes is reported.
* **Refinement.**  Where the two approximations disagree (an outer component
  that holds several inner ones, none, or an unbounded one around a bounded
  inner one; an outer link without an inner one), the interval is halved,
  until the verdict is decided or the slice budget is spent ("unknown").

Poses act on the *given* coordinates, ``world = R(theta) @ p + (x, y)``;
internally the object rotates about the centre of its bounding box (a smaller
``rho``), and paths are converted back.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
.. [2] A. Varava, J. F. Carvalho, D. Kragic, F. T. Pokorny, "Free space of
   rigid objects: caging, path non-existence, and narrow passage detection",
   The International Journal of Robotics Research 40(10-11), 2021.
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np

from ._checks import as_int
from .capture import as_radius, as_robots
from .errors import InvalidParameterError
from .shapes import Shape, as_shape
from .tolerance import Tolerance, as_tolerance

__all__ = ["STATUSES", "PathCheck", "Verdict", "check_path", "verify"]

#: The possible values of :attr:`Verdict.status`.
STATUSES = ("caged", "escapes", "unknown")

_QUAD_SEGS = 16          # segments per quarter circle, outer (proof) buffers
_QUAD_SEGS_IN = 8        # segments per quarter circle, inner (escape) buffers
_MAX_LEVEL = 10          # at most resolution * 2**10 intervals
_REL_MU_OUT = 1e-8       # outer safety margin, relative to the scene scale
_REL_MU_IN = 0.05        # inner margin, relative to eps
_ABS_MU_IN = 1e-6        # inner margin floor, relative to the scene scale


# ============================================================================ results


@dataclass(frozen=True, eq=False)
class PathCheck:
    """The result of :func:`check_path`; truthy iff the path is a valid escape.

    Attributes
    ----------
    ok : bool
        True when every pose of the motion is free (robots at most touch the
        object) and, with ``require_exit``, the last pose can leave along a
        straight line to infinity.
    reason : str
        ``"ok"``, ``"collision"``, ``"ends-inside"``, ``"undecided"`` (the
        sample budget ran out before the clearance bound became positive) or
        ``"empty"``.
    detail : str
        A sentence naming the segment, the robot and the depth.
    clearance : float
        The smallest ``distance(robot disc, object)`` over the sampled poses
        (negative: the depth of the worst collision found).
    bound : float
        The certified lower bound of that distance over the whole motion
        (``-inf`` when no bound was certified).
    index : int
        Index of the path segment (rows ``index`` -> ``index + 1``) holding
        the worst sampled clearance; 0 for a one-pose path.
    samples : int
        Number of poses evaluated.
    exits : bool
        Whether the last pose is separated from every robot by a line, so the
        object can leave along a straight line to infinity.
    """

    ok: bool
    reason: str
    detail: str
    clearance: float
    bound: float
    index: int
    samples: int
    exits: bool

    def __bool__(self) -> bool:
        return bool(self.ok)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "ok": bool(self.ok),
            "reason": self.reason,
            "detail": self.detail,
            "clearance": float(self.clearance),
            "bound": float(self.bound),
            "index": int(self.index),
            "samples": int(self.samples),
            "exits": bool(self.exits),
        }


@dataclass(frozen=True, eq=False)
class Verdict:
    """The result of :func:`verify`; truthy iff the object is proven caged.

    Attributes
    ----------
    status : str
        ``"caged"`` (proven: no motion takes the object to infinity),
        ``"escapes"`` (``path`` is an escape, checked by :func:`check_path`)
        or ``"unknown"`` (the slice budget ended first).
    path : (k, 3) float array
        For ``"escapes"``: poses ``(x, y, theta)`` acting on the given
        coordinates, from ``(0, 0, 0)`` (the object as given) to a pose from
        which a straight translation leads to infinity; the object moves by
        linear interpolation between rows.  Empty ``(0, 3)`` otherwise.
    reason : str
        A sentence explaining the verdict.
    slices : int
        Number of orientation slices computed.
    intervals : int
        Number of orientation intervals in the final partition.
    finest : float
        Width (radians) of the narrowest interval used.
    elapsed : float
        Wall-clock seconds.
    check : PathCheck or None
        The exact re-check of ``path`` (``"escapes"`` only).
    """

    status: str
    path: np.ndarray
    reason: str
    slices: int
    intervals: int
    finest: float
    elapsed: float
    check: PathCheck | None = field(default=None, repr=False)

    def __bool__(self) -> bool:
        return self.status == "caged"

    @property
    def caged(self) -> bool:
        """True when the object is proven caged."""
        return self.status == "caged"

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "status": self.status,
            "path": np.asarray(self.path).tolist(),
            "reason": self.reason,
            "slices": int(self.slices),
            "intervals": int(self.intervals),
            "finest": float(self.finest),
            "elapsed": float(self.elapsed),
            "check": None if self.check is None else self.check.to_dict(),
        }


# ============================================================================ exact clearance


def _clearances(A: Shape, seg: tuple, robots: np.ndarray, r: float, poses: np.ndarray):
    """Signed clearance of every robot disc to the object at every pose.

    Returns ``(K, n)``: ``distance(center, A(q)) - r``, and minus the depth
    to the boundary minus ``r`` for a center inside the object.
    """
    import shapely

    K, n = len(poses), len(robots)
    out = np.empty((K, n))
    sa, sb = seg
    e = sb - sa
    ee = np.maximum((e * e).sum(-1), np.finfo(float).tiny)
    step = max(1, int(2_000_000 // max(1, n * len(sa))))
    for s in range(0, K, step):
        q = poses[s:s + step]
        c, si = np.cos(q[:, 2]), np.sin(q[:, 2])
        d = robots[None, :, :] - q[:, None, :2]           # (k, n, 2)
        # into the object frame: R(-theta) d
        px = c[:, None] * d[..., 0] + si[:, None] * d[..., 1]
        py = -si[:, None] * d[..., 0] + c[:, None] * d[..., 1]
        pts = np.stack([px, py], -1).reshape(-1, 2)
        rel = pts[:, None, :] - sa[None]
        t = np.clip((rel * e).sum(-1) / ee, 0.0, 1.0)
        w = rel - t[..., None] * e
        dist = np.sqrt((w * w).sum(-1)).min(-1)
        inside = shapely.contains_xy(A.geometry, pts[:, 0], pts[:, 1])
        val = np.where(inside, -dist, dist) - r
        out[s:s + step] = val.reshape(len(q), n)
    return out


def _exits(A: Shape, robots: np.ndarray, r: float, pose: np.ndarray, margin: float) -> bool:
    """True when a line separates the object at ``pose`` from every robot disc."""
    c, s = np.cos(pose[2]), np.sin(pose[2])
    X = A.exterior @ np.array([[c, s], [-s, c]]) + pose[:2]
    if len(robots) == 0:
        return True
    ang = np.linspace(0.0, 2 * np.pi, 256, endpoint=False)
    U = np.c_[np.cos(ang), np.sin(ang)]
    g = X.mean(0) - robots.mean(0)
    ng = np.hypot(*g)
    if ng > 0:
        U = np.vstack([g / ng, U])
    lo_obj = (X @ U.T).min(0)
    hi_rob = (robots @ U.T).max(0) + r
    return bool((lo_obj >= hi_rob - margin).any())


def check_path(shape, robots, radius=0.0, path=None, *, tolerance=None,
               require_exit: bool = True, max_samples: int = 400_000) -> PathCheck:
    """Check exactly that a motion of the object avoids every robot disc.

    The object moves by linear interpolation of ``(x, y, theta)`` between
    consecutive rows of ``path`` (``world = R(theta) @ p + (x, y)``).  Between
    two samples no object point moves more than
    ``d = |dt| + rho0 |dtheta|`` (``rho0``: the largest distance of the
    object from the given origin), so a fixed point's distance to the object
    changes by at most ``d``: with clearances ``c0, c1`` at the two samples the
    clearance on the whole piece is at least
    ``max((c0 + c1 - d) / 2, max(c0, c1) - d)``.  Pieces whose bound is not
    positive (beyond the contact tolerance) are subdivided until it is, a
    sample collides, or ``max_samples`` is reached.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A`` in its given coordinates.
    robots : (n, 2) array_like
        Robot centers.
    radius : float
        Common robot radius ``r >= 0``.
    path : (k, 3) array_like
        Poses ``(x, y, theta)``, ``k >= 1``.
    tolerance : Tolerance or float, optional
        Contacts within the tolerance count as touching (allowed).
    require_exit : bool
        Also require that the last pose can leave along a straight line.
    max_samples : int
        Bound on the number of poses evaluated.

    Returns
    -------
    PathCheck
        Truthy iff the motion is free (and exits, when required).

    Examples
    --------
    >>> square = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    >>> robots = [[0.0, 1.0], [0.0, -1.0]]
    >>> res = check_path(square, robots, 0.2, [[0, 0, 0], [3, 0, 0]])
    >>> bool(res), res.reason, round(res.clearance, 6)
    (True, 'ok', 0.3)
    >>> check_path(square, robots, 0.2, [[0, 0, 0], [0, 3, 0]]).reason
    'collision'
    """
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    try:
        Q = np.asarray(path, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"path must be numbers of shape (k, 3), got {path!r}") from None
    if Q.ndim != 2 or Q.shape[1] != 3:
        raise InvalidParameterError(f"path must have shape (k, 3), got {Q.shape}")
    if not np.isfinite(Q).all():
        raise InvalidParameterError("path must be finite")
    if len(Q) == 0:
        return PathCheck(False, "empty", "the path has no poses", -np.inf, -np.inf, 0, 0, False)
    return _check_path(A, P, r, Q, tol, require_exit, int(max_samples))


def _check_path(A: Shape, P: np.ndarray, r: float, Q: np.ndarray, tol: Tolerance,
                require_exit: bool, max_samples: int) -> PathCheck:
    seg = A.edges
    ext = A.exterior
    rho0 = float(np.hypot(ext[:, 0], ext[:, 1]).max())
    scale = float(np.ptp(ext, axis=0).max()) + 2 * r
    margin = tol.margin(scale)
    last = max(0, len(Q) - 2)
    if len(P) == 0:
        return PathCheck(True, "ok", "no robots", np.inf, np.inf, 0, len(Q), True)
    cl = _clearances(A, seg, P, r, Q)
    samples = len(Q)
    cmin = cl.min(1)
    worst, worst_idx = float(cmin.min()), min(int(np.argmin(cmin)), last)
    bad = np.flatnonzero(cmin < -margin)
    if bad.size:
        j = int(bad[0])
        i = int(np.argmin(cl[j]))
        return PathCheck(False, "collision",
                         f"robot {i} overlaps the object at pose {j} by {-cmin[j]:.6g}",
                         worst, -np.inf, min(j, last), samples, False)
    bound = worst
    # work list of pieces: endpoints, clearances and the segment they belong to
    qa, qb = Q[:-1], Q[1:]
    ca, cb = cmin[:-1], cmin[1:]
    sid = np.arange(len(Q) - 1)
    while len(qa):
        dt = np.hypot(qb[:, 0] - qa[:, 0], qb[:, 1] - qa[:, 1])
        d = dt + rho0 * np.abs(qb[:, 2] - qa[:, 2])
        lb = np.maximum(0.5 * (ca + cb - d), np.maximum(ca, cb) - d)
        good = lb >= -margin
        if good.any():
            bound = min(bound, float(lb[good].min()))
        split = ~good
        if not split.any():
            break
        qa, qb, ca, cb, sid, d = qa[split], qb[split], ca[split], cb[split], sid[split], d[split]
        m = np.ceil(d / np.maximum(ca + cb, 1e-300) * 1.05)
        m = np.clip(np.nan_to_num(m, nan=64.0, posinf=64.0), 2, 64).astype(int)
        m = np.where(np.minimum(ca, cb) > 0, m, 2)
        if samples + int((m - 1).sum()) > max_samples:
            return PathCheck(False, "undecided",
                             f"clearance near segment {int(sid[0])} too small to certify "
                             f"within {max_samples} samples", worst, -np.inf, int(sid[0]),
                             samples, False)
        # subdivide each piece into m parts
        reps = np.repeat(np.arange(len(qa)), m)
        offs = np.concatenate([np.arange(k) for k in m])
        mm = np.repeat(m, m)
        s0 = (offs / mm)[:, None]
        s1 = ((offs + 1) / mm)[:, None]
        na = qa[reps] + s0 * (qb[reps] - qa[reps])
        nb = qa[reps] + s1 * (qb[reps] - qa[reps])
        inner = offs + 1 < mm
        newq = nb[inner]
        cnew = _clearances(A, seg, P, r, newq).min(1) if len(newq) else np.empty(0)
        samples += len(newq)
        if len(cnew) and cnew.min() < worst:
            worst, worst_idx = float(cnew.min()), int(sid[reps[inner][int(np.argmin(cnew))]])
        if (cnew < -margin).any():
            k = int(np.argmax(cnew < -margin))
            owner = int(sid[reps[inner][k]])
            return PathCheck(False, "collision",
                             f"the object hits a robot inside segment {owner} "
                             f"(depth {-cnew[k]:.6g})", worst, -np.inf, owner, samples, False)
        # clearances of the piece endpoints
        full_b = np.empty(len(nb))
        full_b[inner] = cnew
        full_b[~inner] = cb[reps[~inner]]
        full_a = np.empty(len(na))
        first = offs == 0
        full_a[first] = ca[reps[first]]
        full_a[~first] = np.roll(full_b, 1)[~first]
        qa, qb, ca, cb, sid = na, nb, full_a, full_b, sid[reps]
    ex = _exits(A, P, r, Q[-1], margin)
    if require_exit and not ex:
        return PathCheck(False, "ends-inside",
                         "the motion is free but its last pose is not separated from the robots "
                         "by a line", worst, bound, worst_idx, samples, False)
    return PathCheck(True, "ok", f"free motion, certified clearance >= {bound:.6g}",
                     worst, bound, worst_idx, samples, ex)


# ============================================================================ buffers


def _grown_inside(A, s: float):
    """A polygon that provably lies inside ``A (+) D(s)``: the union of A, its
    edges thickened by ``s`` on both sides and regular polygons inscribed in
    the vertex discs."""
    import shapely

    if s <= 0:
        return A
    rings = [np.asarray(A.exterior.coords)[:-1]] + [np.asarray(h.coords)[:-1] for h in A.interiors]
    pieces = [A]
    k = 4 * _QUAD_SEGS
    ang = np.linspace(0.0, 2 * np.pi, k, endpoint=False)
    circ = s * np.c_[np.cos(ang), np.sin(ang)]
    for ring in rings:
        a, b = ring, np.roll(ring, -1, axis=0)
        e = b - a
        ln = np.hypot(e[:, 0], e[:, 1])
        ok = ln > 0
        a, b, e, ln = a[ok], b[ok], e[ok], ln[ok]
        nrm = np.c_[-e[:, 1], e[:, 0]] / ln[:, None] * s
        quads = np.stack([a + nrm, a - nrm, b - nrm, b + nrm], axis=1)
        pieces.extend(shapely.polygons(quads))
        pieces.extend(shapely.polygons(ring[:, None, :] + circ[None]))
    return shapely.union_all(np.array(pieces, dtype=object))


def _eroded_inside(A, e: float):
    """A polygon that provably lies inside ``A (-) D(e)`` (may be empty)."""
    import shapely

    half = np.pi / (4 * _QUAD_SEGS)
    d = e / np.cos(half)
    bnd = A.boundary
    for _ in range(6):
        G = A.buffer(-d, quad_segs=_QUAD_SEGS)
        if G.is_empty:
            return G
        if shapely.within(G, A) and shapely.distance(G.boundary, bnd) >= e:
            return G
        d *= 1.02
    return shapely.Polygon()


# ============================================================================ the scene


class _Scene:
    """Internal frame: the object about its bounding-box centre ``ref``."""

    def __init__(self, A: Shape, P: np.ndarray, r: float, resolution: int):
        import shapely

        self.A, self.r = A, r
        lo, hi = A.exterior.min(0), A.exterior.max(0)
        self.ref = 0.5 * (lo + hi)
        ext = A.exterior - self.ref
        self.rho = float(np.hypot(ext[:, 0], ext[:, 1]).max())
        self.geom = shapely.Polygon(ext, [h - self.ref for h in A.holes])
        self.L = self.rho + r
        # internal translations are relative to the robots' centroid (small
        # coordinates, small rounding)
        self.shift = P.mean(0)
        self.P = P - self.shift
        self.t0 = self.ref - self.shift    # internal translation of the identity pose
        self.m = np.zeros(2)
        reach = float(np.hypot(*self.P.T).max()) + self.rho + r
        start = float(np.hypot(*(self.t0 - self.m))) + self.rho
        self.R = max(reach, start) + 0.75 * self.rho + r + 1e-3 * self.L
        self.box = shapely.box(self.m[0] - self.R, self.m[1] - self.R,
                               self.m[0] + self.R, self.m[1] + self.R)
        h = 0.02 * self.rho
        self.corner = self.m + (self.R - h)
        self.corner_pt = shapely.Point(*self.corner)
        self.mu_out = _REL_MU_OUT * self.L + 1e-12 * self.R
        self.N0 = int(resolution)
        self._shapes: dict[int, tuple] = {}

    def half(self, level: int) -> float:
        return np.pi / (self.N0 * 2 ** level)

    def eps(self, level: int) -> float:
        return 2 * self.rho * np.sin(self.half(level) / 2)

    def mu_in(self, level: int) -> float:
        return _REL_MU_IN * self.eps(level) + _ABS_MU_IN * self.L

    def shapes(self, level: int):
        """(outer, inner) object-side shapes for intervals of this level."""
        if level not in self._shapes:
            eps = self.eps(level)
            s = self.r - eps - self.mu_out
            outer = _grown_inside(self.geom, s) if s > 0 else _eroded_inside(self.geom, -s)
            half = np.pi / (4 * _QUAD_SEGS)
            grow = (self.r + eps + self.mu_in(level)) / np.cos(half)
            half_in = np.pi / (4 * _QUAD_SEGS_IN)
            grow = (self.r + eps + self.mu_in(level)) / np.cos(half_in)
            inner = self.geom.buffer(grow, quad_segs=_QUAD_SEGS_IN)
            self._shapes[level] = (outer, inner)
        return self._shapes[level]

    def interval(self, level: int, k: int) -> tuple[float, float]:
        w = 2 * self.half(0) / 2 ** level
        a = -self.half(0) + k * w
        return a, a + w

    def free(self, geom, theta: float):
        """Components of the free translations and their unbounded flags."""
        import shapely

        if geom.is_empty:
            parts = np.array([self.box], dtype=object)
            return parts, np.array([True])
        c, s = np.cos(theta), np.sin(theta)
        Rt = np.array([[c, s], [-s, c]])       # row vectors: xy @ Rt = (R xy^T)^T
        n = len(self.P)
        arr = np.array([geom] * n, dtype=object)
        P = self.P

        def f(xy):
            k = len(xy) // n
            return (P[:, None, :] - (xy.reshape(n, k, 2) @ Rt)).reshape(-1, 2)

        forb = shapely.union_all(shapely.transform(arr, f))
        fr = shapely.difference(self.box, forb)
        parts = shapely.get_parts(fr)
        parts = parts[shapely.area(parts) > 0]
        unb = shapely.intersects(parts, self.corner_pt)
        return parts, unb

    def to_given(self, t: np.ndarray, theta: np.ndarray) -> np.ndarray:
        c, s = np.cos(theta), np.sin(theta)
        rx = c * self.ref[0] - s * self.ref[1]
        ry = s * self.ref[0] + c * self.ref[1]
        return np.c_[t[:, 0] + self.shift[0] - rx, t[:, 1] + self.shift[1] - ry, theta]


class _Slice:
    __slots__ = ("level", "k", "a", "b", "outer", "outer_unb", "inner", "inner_unb", "links")


# ============================================================================ verify


def verify(shape, robots, radius=0.0, *, resolution: int = 32, budget: int = 6000,
           seed=0, progress=None, tolerance=None) -> Verdict:
    """Decide whether the robots cage the object: a proof, or an escape path.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A`` (holes allowed), at the identity pose.
    robots : (n, 2) array_like
        Robot centers (any order; no cycle is assumed).
    radius : float
        Common robot radius ``r >= 0``.
    resolution : int
        Number of orientation intervals of the first pass (>= 4); intervals
        are halved where needed, at most ``resolution * 2**10`` of them.
    budget : int
        Largest number of orientation slices computed before answering
        ``"unknown"``.
    seed : int or numpy.random.Generator, optional
        Randomness for re-routing an escape path whose exact check failed
        (default 0: the same input gives the same verdict and path).
    progress : callable, optional
        Called as ``progress(done, 1.0)`` after each refinement round, with
        ``done`` the fraction of the orientation circle that is decided
        (no longer refined), and ``progress(1.0, 1.0)`` at the verdict; for a
        progress bar (the verifier never prints).
    tolerance : Tolerance or float, optional
        Contact tolerance for the start pose and :func:`check_path`.

    Returns
    -------
    Verdict
        ``status`` ``"caged"``, ``"escapes"`` (with a checked ``path``) or
        ``"unknown"``; truthy iff caged.

    Raises
    ------
    InvalidParameterError
        Bad robots, radius, resolution or budget, or a robot that overlaps
        the object at the start pose (the message names it).
    InvalidShapeError
        A bad shape.

    Examples
    --------
    >>> rect = [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]
    >>> a = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    >>> v = verify(rect, np.c_[1.6 * np.cos(a), 1.6 * np.sin(a)])
    >>> v.status, bool(v)
    ('caged', True)
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> loose = np.c_[1.8 * np.cos(a), 1.8 * np.sin(a)]
    >>> v = verify(rect, loose)
    >>> v.status, v.path[0].tolist(), bool(check_path(rect, loose, 0.0, v.path))
    ('escapes', [0.0, 0.0, 0.0], True)
    """
    t_start = time.perf_counter()
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    resolution = as_int(resolution, "resolution", low=4)
    budget = as_int(budget, "budget", low=resolution)
    rng = np.random.default_rng(seed)
    scale = float(np.ptp(A.exterior, axis=0).max()) + 2 * r
    margin = tol.margin(scale)
    ident = np.zeros((1, 3))

    def done(status, reason, path=None, slices=0, intervals=0, finest=0.0, check=None):
        if progress is not None:
            progress(1.0, 1.0)
        p = np.zeros((0, 3)) if path is None else np.asarray(path, dtype=np.float64)
        p.setflags(write=False)
        return Verdict(status, p, reason, int(slices), int(intervals), float(finest),
                       time.perf_counter() - t_start, check)

    if len(P):
        cl = _clearances(A, A.edges, P, r, ident)[0]
        if (cl < -margin).any():
            i = int(np.argmin(cl))
            raise InvalidParameterError(
                f"robots: robot {i} at ({P[i, 0]:.6g}, {P[i, 1]:.6g}) overlaps the object "
                f"at the start pose by {-cl[i]:.6g} (radius {r:.6g}); the start must be free")
    if _exits(A, P, r, ident[0], margin):
        chk = _check_path(A, P, r, ident, tol, True, 1000)
        return done("escapes", "the object is already separated from the robots by a line",
                    ident, check=chk)

    # cheap first tries: straight translations through the widest angular gaps
    for path in _straight_candidates(A, P, r):
        chk = _check_path(A, P, r, path, tol, True, 3000)
        if chk.ok:
            return done("escapes", f"escape by a straight translation, checked exactly "
                        f"(certified clearance >= {chk.bound:.3g})", path, 0, 0, 0.0, chk)
    sc = _Scene(A, P, r, resolution)
    # then a translation at theta = 0 routed through the free space
    path = _translation_escape(sc)
    if path is not None:
        chk = _check_path(A, P, r, path, tol, True, 100_000)
        if chk.ok:
            return done("escapes", f"escape by translation, path of {len(path)} poses checked "
                        f"exactly (certified clearance >= {chk.bound:.3g})", path, 1, 1, 0.0,
                        chk)
    cache: dict[tuple[int, int], _Slice] = {}
    active = [(0, k) for k in range(resolution)]
    n_slices = 0
    tried_paths = 0
    decided = 0.0  # shown as progress: never falls back

    def compute(key):
        nonlocal n_slices
        if key in cache:
            return cache[key]
        level, k = key
        sl = _Slice()
        sl.level, sl.k = level, k
        sl.links = {}
        sl.a, sl.b = sc.interval(level, k)
        mid = 0.5 * (sl.a + sl.b)
        outer, _ = sc.shapes(level)
        sl.outer, sl.outer_unb = sc.free(outer, mid)
        sl.inner = None
        cache[key] = sl
        n_slices += 1
        return sl

    def with_inner(sl):
        if sl.inner is None:
            _, inner = sc.shapes(sl.level)
            sl.inner, sl.inner_unb = sc.free(inner, 0.5 * (sl.a + sl.b))
        return sl

    while True:
        for key in active:
            compute(key)
        slices = [cache[key] for key in active]
        res = _decide(sc, slices, with_inner)
        finest = min(s.b - s.a for s in slices)
        if res["status"] == "lost":
            return done("unknown", "the start pose was lost in the outer approximation "
                        "(numerical trouble); no claim", slices=n_slices,
                        intervals=len(active), finest=finest)
        if res["status"] == "caged":
            return done("caged", f"no component reachable from the start reaches beyond the "
                        f"robots in any of {len(active)} orientation intervals (finest "
                        f"{np.degrees(finest):.3g} deg): caged, proven by the outer "
                        f"approximation", slices=n_slices, intervals=len(active), finest=finest)
        def fine_enough(ids):
            return {i for i in ids if slices[i].level < _MAX_LEVEL}

        refine = fine_enough(res["primary"]) or fine_enough(res["ambiguous"])
        chain = _inner_chain(sc, slices)
        if chain is not None:
            path = _build_path(sc, slices, chain, rng if tried_paths else None)
            tried_paths += 1
            if path is not None:
                chk = _check_path(A, P, r, path, tol, True, 400_000)
                if chk.ok:
                    return done("escapes", f"escape path of {len(path)} poses through "
                                f"{len(chain)} free components, checked exactly "
                                f"(certified clearance >= {chk.bound:.3g})", path, n_slices,
                                len(active), finest, chk)
            refine.update(fine_enough(_slices_of_chain(chain)))
        if not refine:
            refine = fine_enough(res["reached"])
        if progress is not None:  # the orientation range no longer in question
            open_range = sum(slices[i].b - slices[i].a for i in refine)
            decided = max(decided, 1.0 - open_range / (2 * np.pi))
            progress(decided, 1.0)
        new = len(refine) * 2
        if not refine or n_slices + new > budget:
            why = ("the slice budget is spent" if refine else "the finest resolution is reached")
            return done("unknown", f"undecided: {why} ({n_slices} slices, finest interval "
                        f"{np.degrees(finest):.3g} deg); the outer approximation still links "
                        "the start to the outside but no exact escape path was found",
                        slices=n_slices, intervals=len(active), finest=finest)
        nxt = []
        for i, key in enumerate(active):
            if i in refine:
                lv, k = key
                nxt.extend([(lv + 1, 2 * k), (lv + 1, 2 * k + 1)])
            else:
                nxt.append(key)
        active = nxt


def _slices_of_chain(chain):
    return {i for i, _ in chain}


def _contains_zero(sl) -> bool:
    a, b = sl.a, sl.b
    return a <= 0.0 <= b or a <= 2 * np.pi <= b


def _node_index(slices, which: str):
    offs = np.zeros(len(slices) + 1, dtype=np.int64)
    for i, s in enumerate(slices):
        offs[i + 1] = offs[i] + len(getattr(s, which))
    return offs


def _links(slices, which: str, strict: bool):
    """Edges between components of consecutive intervals (wrapping)."""
    import shapely

    offs = _node_index(slices, which)
    edges = []
    N = len(slices)
    for i in range(N):
        j = (i + 1) % N
        si, sj = slices[i], slices[j]
        a, b = getattr(si, which), getattr(sj, which)
        if not len(a) or not len(b):
            continue
        memo = si.links.get((which, strict, sj.level, sj.k))
        if memo is None:
            A_, B_ = a[:, None], b[None, :]
            if strict:
                m = shapely.relate_pattern(A_, B_, "2********")
            else:
                m = shapely.intersects(A_, B_)
            memo = np.nonzero(m)
            si.links[(which, strict, sj.level, sj.k)] = memo
        for u, v in zip(*memo):
            edges.append((offs[i] + u, offs[j] + v, i, j))
    return offs, edges


def _decide(sc: _Scene, slices, with_inner):
    """Outer graph: caged, or the reached intervals and the ambiguous ones."""
    import shapely
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    offs, edges = _links(slices, "outer", strict=False)
    n = int(offs[-1])
    unb = np.concatenate([s.outer_unb for s in slices]) if n else np.zeros(0, bool)
    roots = []
    pt = shapely.Point(*sc.t0)
    for i, s in enumerate(slices):
        if _contains_zero(s) and len(s.outer):
            near = shapely.dwithin(s.outer, pt, 10 * sc.mu_out)
            roots.extend((offs[i] + np.flatnonzero(near)).tolist())
    if not roots:
        return {"status": "lost"}
    if edges:
        e = np.array([(u, v) for u, v, _, _ in edges])
        g = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    else:
        g = coo_matrix((n, n))
    _, lab = connected_components(g, directed=False)
    reach_lab = set(lab[roots].tolist())
    in_S = np.isin(lab, list(reach_lab))
    if not (in_S & unb).any():
        return {"status": "caged"}
    owner = np.repeat(np.arange(len(slices)), np.diff(offs))
    reached = sorted(set(owner[in_S].tolist()))
    for s in slices:                     # the inner approximation, only when needed
        with_inner(s)
    # ambiguity: per interval, outer components in S vs the inner ones inside
    amb = set()
    primary = set()
    inner_of = {}
    for i in reached:
        s = slices[i]
        o_idx = np.flatnonzero(in_S[offs[i]:offs[i + 1]])
        if len(s.inner):
            rp = shapely.point_on_surface(s.inner)
            hit = shapely.intersects(s.outer[o_idx][:, None], rp[None, :])
        else:
            hit = np.zeros((len(o_idx), 0), bool)
        for row, o in enumerate(o_idx):
            kids = np.flatnonzero(hit[row])
            inner_of[(i, o)] = set(kids.tolist())
            if len(kids) != 1 or bool(s.inner_unb[kids[0]]) != bool(s.outer_unb[o]):
                amb.add(i)
                # the outer region joins the outside to a region the inner one
                # keeps bounded: where an escape is won or lost
                if s.outer_unb[o] and not s.inner_unb[kids].all():
                    primary.add(i)
    # outer links inside S without an inner link between their children
    ioffs, iedges = _links(slices, "inner", strict=True)
    ilinks = {(int(u - ioffs[i]), int(v - ioffs[j]), i, j) for u, v, i, j in iedges}
    for u, v, i, j in edges:
        if not in_S[u]:
            continue
        ku = inner_of.get((i, int(u - offs[i])), set())
        kv = inner_of.get((j, int(v - offs[j])), set())
        if not any((x, y, i, j) in ilinks for x in ku for y in kv):
            amb.update((i, j))
    return {"status": "open", "reached": reached, "primary": sorted(primary),
            "ambiguous": sorted(amb)}


def _inner_chain(sc: _Scene, slices):
    """Shortest chain of inner components from the start to an unbounded one.

    Returns a list of (interval index, component index), or None.
    """
    import shapely

    offs, edges = _links(slices, "inner", strict=True)
    n = int(offs[-1])
    if n == 0:
        return None
    owner = np.repeat(np.arange(len(slices)), np.diff(offs))
    unb = np.concatenate([s.inner_unb for s in slices])
    adj = [[] for _ in range(n)]
    for u, v, _, _ in edges:
        adj[u].append(v)
        adj[v].append(u)
    pt = shapely.Point(*sc.t0)
    roots = []
    for i, s in enumerate(slices):
        if _contains_zero(s) and len(s.inner):
            d = shapely.distance(s.inner, pt)
            roots.append((float(d.min()), offs[i] + int(np.argmin(d))))
    if not roots:
        return None
    dmin = min(d for d, _ in roots)
    starts = [u for d, u in roots if d <= dmin + 1e-12 * sc.L]
    prev = {u: -1 for u in starts}
    dq = deque(starts)
    goal = -1
    while dq:
        u = dq.popleft()
        if unb[u]:
            goal = u
            break
        for v in adj[u]:
            if v not in prev:
                prev[v] = u
                dq.append(v)
    if goal < 0:
        return None
    chain = []
    u = goal
    while u >= 0:
        chain.append((int(owner[u]), int(u - offs[owner[u]])))
        u = prev[u]
    return chain[::-1]


def _route(poly, p: np.ndarray, q: np.ndarray):
    """A polyline from p to q inside the polygon (through a triangulation)."""
    import shapely

    if np.allclose(p, q):
        return [p]
    line = shapely.LineString([p, q])
    if shapely.covers(poly, line):
        return [p, q]
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(poly))
    if len(tris) == 0:
        return None
    xy = shapely.get_coordinates(tris).reshape(len(tris), 4, 2)[:, :3]
    tp = shapely.intersects(tris, shapely.Point(*p))
    tq = shapely.intersects(tris, shapely.Point(*q))
    if not tp.any() or not tq.any():
        return None
    s_set = set(np.flatnonzero(tp).tolist())
    goal_set = set(np.flatnonzero(tq).tolist())
    edge_map: dict = {}
    keys = [[tuple(x) for x in t] for t in xy.tolist()]
    for t, vs in enumerate(keys):
        for a in range(3):
            k = frozenset((vs[a], vs[(a + 1) % 3]))
            edge_map.setdefault(k, []).append(t)
    adj = [[] for _ in range(len(tris))]
    for k, ts in edge_map.items():
        if len(ts) == 2:
            a, b = ts
            mid = np.mean(np.array(list(k)), axis=0)
            adj[a].append((b, mid))
            adj[b].append((a, mid))
    prev = {t: None for t in s_set}
    dq = deque(s_set)
    end = None
    while dq:
        t = dq.popleft()
        if t in goal_set:
            end = t
            break
        for v, mid in adj[t]:
            if v not in prev:
                prev[v] = (t, mid)
                dq.append(v)
    if end is None:
        return None
    pts = [q]
    t = end
    while prev[t] is not None:
        t, mid = prev[t]
        pts.append(mid)
    pts.append(p)
    return pts[::-1]


def _straight_candidates(A: Shape, P: np.ndarray, r: float, k: int = 4):
    """Straight escape paths at theta = 0 through the widest angular gaps
    between the robots as seen from the object's centre."""
    c = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
    d = P - c
    dist = np.hypot(d[:, 0], d[:, 1])
    rho = float(np.hypot(*(A.exterior - c).T).max())
    far = float(dist.max()) + 2 * rho + r
    ang = np.sort(np.arctan2(d[:, 1], d[:, 0]))
    gaps = np.diff(np.r_[ang, ang[0] + 2 * np.pi])
    order = np.argsort(-gaps)[:k]
    for i in order:
        mid = ang[i] + 0.5 * gaps[i]
        u = np.array([np.cos(mid), np.sin(mid)])
        yield np.array([[0.0, 0.0, 0.0], [far * u[0], far * u[1], 0.0]])


def _translation_escape(sc: _Scene):
    """Poses of an escape by translation alone (theta = 0), or None."""
    import shapely

    mu = 1e-4 * sc.L
    grow = (sc.r + mu) / np.cos(np.pi / (4 * _QUAD_SEGS_IN))
    parts, unb = sc.free(sc.geom.buffer(grow, quad_segs=_QUAD_SEGS_IN), 0.0)
    if not len(parts):
        return None
    d = shapely.distance(parts, shapely.Point(*sc.t0))
    k = int(np.argmin(d))
    if not unb[k]:
        return None
    sl = _Slice()
    sl.level, sl.k, sl.a, sl.b = 0, 0, 0.0, 0.0
    sl.inner, sl.inner_unb = parts, unb
    return _build_path(sc, [sl], [(0, k)], None, mu)


def _interior_point(geom, rng):
    import shapely

    if rng is None:
        return np.asarray(shapely.get_coordinates(shapely.point_on_surface(geom))[0])
    # random point inside (rejection in the bounding box), else point on surface
    x0, y0, x1, y1 = geom.bounds
    for _ in range(50):
        xy = rng.uniform([x0, y0], [x1, y1], size=(32, 2))
        ok = shapely.contains_xy(geom, xy[:, 0], xy[:, 1])
        if ok.any():
            return xy[int(np.argmax(ok))]
    return np.asarray(shapely.get_coordinates(shapely.point_on_surface(geom))[0])


def _build_path(sc: _Scene, slices, chain, rng, mu=None):
    """Poses (given coordinates) along a chain of inner components."""
    import shapely

    i0, c0 = chain[0]
    comp = slices[i0].inner[c0]
    t0 = sc.t0
    pts = [(t0.copy(), 0.0)]
    cur = t0.copy()
    if not shapely.contains_xy(comp, *cur):
        # step from the start into the component, at theta = 0
        near = shapely.get_coordinates(shapely.shortest_line(shapely.Point(*cur), comp))[1]
        rad = max(1e-3 * sc.L, 2 * float(np.hypot(*(near - cur))))
        zone = shapely.intersection(comp, shapely.Point(*near).buffer(rad, quad_segs=4))
        if zone.is_empty:
            return None
        cur = _interior_point(zone, None)
        pts.append((cur.copy(), 0.0))
    theta = 0.0
    for (i, c), (j, d) in zip(chain[:-1], chain[1:]):
        A_, B_ = slices[i].inner[c], slices[j].inner[d]
        ov = shapely.intersection(A_, B_)
        if ov.is_empty:
            return None
        w = _interior_point(ov, rng)
        route = _route(A_, cur, w)
        if route is None:
            return None
        pts.extend((p, theta) for p in route[1:])
        # rotate at w to the boundary angle shared by intervals i and j
        beta = slices[i].b if (i + 1) % len(slices) == j else slices[i].a
        delta = (beta - theta + np.pi) % (2 * np.pi) - np.pi
        theta = theta + delta
        pts.append((w.copy(), theta))
        cur = w
    last = slices[chain[-1][0]].inner[chain[-1][1]]
    route = _route(last, cur, sc.corner)
    if route is None:
        return None
    pts.extend((p, theta) for p in route[1:])
    # to poses, with rotations subdivided so that the linear interpolation of the
    # given-coordinate pose stays close to the intended rotation about ref
    refn = float(np.hypot(*sc.ref))
    if mu is None:
        mu = sc.mu_in(max(s.level for s in slices))
    dmax = 0.05 if refn == 0 else min(0.05, np.sqrt(2 * mu / refn))
    T, TH = [pts[0][0]], [pts[0][1]]
    for (p, th) in pts[1:]:
        dth = th - TH[-1]
        k = max(1, int(np.ceil(abs(dth) / dmax)))
        th0 = TH[-1]
        for s in range(1, k):
            T.append(p)
            TH.append(th0 + dth * s / k)
        T.append(p)
        TH.append(th)
    out = sc.to_given(np.asarray(T), np.asarray(TH))
    out[0] = 0.0
    return out
