"""The verifier: a proof that an object is caged, or an exact escape path.

An independent judge of any placement of disc robots around an object ``A``,
by slicing the object's configuration space ``(x, y, theta)`` into intervals
of orientation, in the spirit of Varava et al. [2]_.  It depends only on the
shapes (and their certified outlines), the shared geometry and validators and
the tolerance policy, never on the capture condition [1]_ it judges.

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
  computation.  Every piece is shrunk by a safety margin ``mu``
  (:attr:`Tolerance.proof_margin <corral.tolerance.Tolerance.proof_margin>`
  of the scene's scale, far above GEOS's rounding), so no rounding can close
  a passage.  The free regions of all intervals contain every real motion;
  their components are linked where consecutive intervals' components meet (a
  path crossing the shared angle lies in both).  If the start's linked set
  holds no component that reaches the outer box (beyond every robot disc
  grown by ``rho``), no motion leads out: the object is **caged**.
* **Inner approximation** (finds an *escape*).  The object dilated by
  ``eps + mu_in`` with circumscribed buffers: its free components are free for
  every orientation of the interval.  A chain of such components from the
  start to an unbounded one, linked where they overlap with positive area,
  gives a motion (translate inside a component, rotate to the shared angle in
  the overlap, ...).  It is turned into poses and re-checked exactly by
  :func:`check_path`; only a path that passes is reported.
* **Refinement.**  Where the two approximations disagree (an outer component
  that holds several inner ones, none, or an unbounded one around a bounded
  inner one; an outer link without an inner one), the interval is halved
  (every such interval of a round at once), until the verdict is decided
  or ``max_slices`` slices are spent ("unknown").

* **Windows** (a shortcut, same proofs).  Before a round builds the whole
  free space of its slices, it builds them inside a square window about the
  start (:meth:`_Scene.free_window`: only the robots whose forbidden copy
  meets the window, clipped to it, and of those only the ones that bound the
  free space found, by a witness loop).  When the start's linked set there
  stays off the window's boundary it is, component for component, the one of
  the whole free space (:meth:`_Slicer.windowed_proof`), and the object is
  caged; otherwise the round goes on as before.  Exact clearances prune the
  robots the same way: at each pose only those whose bounding-box lower bound
  does not exceed the nearest one's clearance are measured
  (:func:`_min_clearances`).

* **Only the slices the start reaches** (a shortcut, same proofs).  A round
  first searches the start's linked set breadth first, building a slice only
  when a linked component of a neighbouring interval may link into it
  (:func:`_lazy_reach`).  Links join only consecutive intervals, so this is
  the linked set of the whole partition; when it holds no unbounded
  component the object is caged at the cost of the intervals it spans (a
  squeezed cage that holds the turn to a few degrees needs a few slices of
  a fine partition, not all of them).  When the linked set escapes, the
  shortest chain of inner components from the start to an unbounded one is
  searched the same way, building a slice's inner free space only when the
  search reaches it (:func:`_lazy_inner_chain`); its path, if it checks, is
  the escape.  Otherwise every slice is built.
* **Shared shapes** (a shortcut, same proofs).  The object-side shapes of a
  level depend on the object, the radius, the resolution and the margin
  only; the margin's rounding term is rounded up so that scenes of robots
  anywhere near the object share it, and the last :data:`_SHAPES_KEPT`
  levels built are kept for the next scenes (a controller that verifies
  the same object at every step builds them once).
* **Big objects** (more than :data:`~corral.simplify.PIPELINE_ABOVE`
  vertices).  The slices are built from two certified outlines
  (:mod:`corral.simplify`): the outer approximation from an inner polygon
  ``I ⊂ A`` and the inner approximation from an outer polygon ``O ⊃ A``.
  Both stay valid for ``A``: ``I_theta (+) D(r - eps)`` lies inside
  ``A_theta (+) D(r)``, and ``O_theta (+) D(r + eps)`` holds it.  So a
  caging proof is one for ``A`` (a motion free for ``A`` is free for ``I``:
  the component of ``A``'s free space lies in ``I``'s, which is bounded);
  escape paths come from ``O`` (free for ``O``, so for ``A``) and are
  checked on ``A`` itself, like the start pose and every clearance.  Where the
  gap between ``I`` and ``O`` leaves the verdict open the outlines are made
  finer once, then the answer is "unknown".  (A caging proof needs the
  *inner* polygon: a superset may be caged where the object slips out.)

Before slicing, :func:`verify` tries the cheap escapes: the object already
separated from the robots by a line, straight translations through the widest
gaps between the robots, and a translation routed through the free space at
``theta = 0`` or, after a turn in place at the start by an interval or two,
at the turned orientation (:data:`_TURNS`).

Poses act on the *given* coordinates, ``world = R(theta) @ p + (x, y)``;
internally the object rotates about the centre of its bounding box (a smaller
``rho``), and paths are converted back.

The module reads top down: the results and their reason codes, the exact
clearance of a motion (:func:`check_path`), the object-side shapes of the two
approximations, the scene (the internal frame and the free space of one
slice), the decision on a partition of orientations, the slicer that refines
it, escape paths, and :func:`verify`.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
.. [2] A. Varava, J. F. Carvalho, D. Kragic, F. T. Pokorny, "Free space of
   rigid objects: caging, path non-existence, and narrow passage detection",
   The International Journal of Robotics Research 40(10-11), 2021.
"""

from __future__ import annotations

import threading
import time
from collections import OrderedDict, deque
from dataclasses import dataclass, field
from functools import partial
from typing import NamedTuple

import numpy as np

from ._checks import as_bool, as_int, as_radius, as_rng, as_robots, freeze, plain_fields
from ._geometry import close_pairs, erode_verified, geos_flags_dropped
from .errors import InvalidParameterError, InvalidShapeError
from .shapes import TREE_EDGES, Shape, as_shape, to_frame
from .simplify import for_pipeline
from .tolerance import Tolerance, as_tolerance

__all__ = [
    "PATH_REASONS",
    "REGION_REASONS",
    "STATUSES",
    "VERDICT_REASONS",
    "CagedRegion",
    "PathCheck",
    "Verdict",
    "caged_region",
    "check_path",
    "verify",
]

#: The possible values of :attr:`Verdict.status`.
STATUSES = ("caged", "escapes", "unknown")

#: Reason codes of :class:`Verdict`, with the status each goes with:
#: ``"caged-proof"`` (caged: the outer approximation links the start to no
#: unbounded region); ``"separated"`` (escapes: a line already separates the
#: object from the robots); ``"straight-escape"`` (escapes: a straight
#: translation through a gap between the robots); ``"translation-escape"``
#: (escapes: a translation at the start orientation, or after a small turn
#: in place at the start, routed through the free space); ``"path-escape"``
#: (escapes: a motion through free regions of several orientation
#: intervals); ``"budget-spent"`` (unknown: ``max_slices`` would
#: be exceeded); ``"finest-resolution"`` (unknown: every open interval is as
#: narrow as allowed); ``"lost"`` (unknown: numerical trouble, the start pose
#: lies in no outer free region).
VERDICT_REASONS = (
    "caged-proof",
    "separated",
    "straight-escape",
    "translation-escape",
    "path-escape",
    "budget-spent",
    "finest-resolution",
    "lost",
)

#: Reason codes of :class:`PathCheck`: ``"ok"`` (a valid motion), ``"collision"``
#: (a sampled pose overlaps a robot), ``"ends-inside"`` (free, but the last pose
#: cannot leave along a straight line), ``"undecided"`` (``max_samples`` ran
#: out before the clearance bound became positive), ``"empty"`` (no poses).
PATH_REASONS = ("ok", "collision", "ends-inside", "undecided", "empty")

# --- numeric constants (none of them decides soundness: the proof margin is a
# Tolerance field, every escape is re-checked exactly)

#: Segments per quarter circle of the outer (proof) buffers and erosions.
_QUAD_SEGS = 16
#: Segments per quarter circle of the inner (escape) buffers.
_QUAD_SEGS_IN = 8
#: An outer (proof) shape of more vertices than this is thinned: replaced by a
#: polygon exactly inside it (:func:`corral.simplify.inner`) within this many
#: ``eps`` of the interval (any subset of the outer shape keeps the proof; the
#: free space grows by at most that much, and each slice's overlay gets cheaper).
_FEWER_ABOVE = 64
_FEWER_EPS = 0.02
#: Intervals are halved at most this often: at most ``resolution * 2**10``.
_MAX_LEVEL = 10
#: The rounding term of the proof margin is rounded up to a multiple of this
#: fraction of the tolerance's part, so that scenes of the same object and
#: radius (robots anywhere within hundreds of sizes) get the same margin, the
#: same object-side shapes, and can share them.
_MARGIN_STEP = 1 / 16
#: Object-side shapes kept for later scenes (least recently used dropped).
_SHAPES_KEPT = 64
#: Inner (escape) margin, relative to the interval's ``eps`` ...
_REL_MU_IN = 0.05
#: ... plus this much of the scene scale ``rho + r``.
_ABS_MU_IN = 1e-6
#: Coordinate rounding allowed for in the outer margin, relative to the box size.
_COORD_ROUNDING = 1e-12
#: Smallest accepted ``Tolerance.proof_margin`` (far above float rounding).
_MIN_PROOF_MARGIN = 1e-11
#: The outer box reaches this many ``rho`` beyond every robot disc grown by ``rho`` ...
_BOX_PAD = 0.75
#: ... plus this much of the scene scale.
_BOX_SLACK = 1e-3
#: The "outside" point sits this many ``rho`` inside the box corner.
_CORNER_INSET = 0.02
#: Outer components within this many outer margins of the start hold it.
_START_REACH = 10.0
#: Inner components this close to the nearest one (relative to the scale) start a chain.
_START_TIE = 1e-12
#: Inner margin of the translation-only escape, relative to the scene scale.
_TRANSLATION_MU = 1e-4
#: Orientations (in interval widths ``2 pi / resolution``) the translation
#: escape is tried at, in this order, the object first turned in place at the
#: start (an escape that needs a small turn before the slices, checked exactly
#: like every escape).
_TURNS = (0, 1, -1, 2, -2)
#: Smallest step from the start into the first inner component, relative to the scale.
_ENTRY_STEP = 1e-3
#: Largest rotation (radians) between two poses of an escape path.
_MAX_TURN = 0.05
#: Half-sides of the windows about the start tried for a caging proof before
#: the whole free space, relative to the scene scale ``rho + r``.
_WINDOWS = (1 / 4, 1)
#: A window's free space is first built from this many robots (the nearest).
_WITNESS_FIRST = 32
#: Straight escapes tried through this many of the widest gaps.
_STRAIGHT_TRIES = 4
#: Directions sampled by the separating-line test.
_EXIT_DIRECTIONS = 256
#: Random interior points: batches tried, points per batch.
_INTERIOR_TRIES, _INTERIOR_BATCH = 50, 32
#: Point-edge distance pairs evaluated per chunk of the clearance computation.
_DISTANCE_CHUNK = 2_000_000
#: Vertex budgets of the inner and outer outlines the slices of a big object
#: are built from (:func:`corral.simplify.for_pipeline`): the second when the
#: first leaves the verdict unknown (their gap may hide a narrow passage).
_SLICE_VERTICES = (128, 1024)
#: More robots than this: a caging proof is first sought with a thinned subset
#: of them (:func:`_thinned`; fewer robots only enlarge the free space) ...
_THIN_ABOVE = 128
#: ... a greedy net: every dropped robot lies within this fraction of the
#: width of the object's convex hull from a kept one ...
_THIN_NET = 0.8
#: ... worth a run only when it keeps at most this share of the robots ...
_THIN_KEEP = 0.5
#: ... and that run may compute at most this many slices per first-pass interval.
_THIN_SLICES = 4
#: Up to this many robots, every clearance is computed; beyond, only those of
#: the robots that can be nearest (see :func:`_min_clearances`).
_PRUNE_ROBOTS = 64
#: Relative rounding allowance of that pruning's lower bounds.
_PRUNE_SLACK = 1e-9
#: A piece of a motion is split into at least 2 and at most this many parts a round ...
_MAX_SPLIT = 64
#: ... about this much more finely than the clearance bound asks.
_SPLIT_FACTOR = 1.05
#: Sample budgets of check_path: the default, and verify's own checks.
_MAX_SAMPLES = 400_000
_SAMPLES_SEPARATED = 1000
_SAMPLES_STRAIGHT = 3000
_SAMPLES_TRANSLATION = 100_000
#: Point-edge pairs (robots x path vertices x object edges) up to which the
#: clearance of a stretch of pure translation is computed exactly, on the
#: robots' paths in the object's frame (:meth:`_MotionCheck._translations`).
_SWEPT_BUDGET = 5e7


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
        A code from :data:`PATH_REASONS`.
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
        return plain_fields(self)


@dataclass(frozen=True, eq=False)
class Verdict:
    """The result of :func:`verify`; truthy iff the object is proven caged.

    Attributes
    ----------
    status : str
        One of :data:`STATUSES`: ``"caged"`` (proven: no motion takes the
        object to infinity), ``"escapes"`` (``path`` is an escape, checked by
        :func:`check_path`) or ``"unknown"`` (undecided, no claim).
    path : (k, 3) float array, read-only
        For ``"escapes"``: poses ``(x, y, theta)`` acting on the given
        coordinates, from ``(0, 0, 0)`` (the object as given) to a pose from
        which a straight translation leads to infinity; the object moves by
        linear interpolation between rows.  Empty ``(0, 3)`` otherwise.
    reason : str
        A code from :data:`VERDICT_REASONS`: how the verdict was reached.
    detail : str
        A sentence explaining the verdict (resolution, path, certified
        clearance).
    slices : int
        Number of orientation slices computed.
    intervals : int
        Number of orientation intervals in the final partition.
    finest : float
        Width (radians) of the narrowest interval used.
    elapsed : float
        Wall-clock seconds (the only field that differs between runs).
    check : PathCheck or None
        The exact re-check of ``path`` (``"escapes"`` only).
    """

    status: str
    path: np.ndarray
    reason: str
    detail: str
    slices: int
    intervals: int
    finest: float
    elapsed: float
    check: PathCheck | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        freeze(self)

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
            "detail": self.detail,
            "slices": int(self.slices),
            "intervals": int(self.intervals),
            "finest": float(self.finest),
            "elapsed": float(self.elapsed),
            "check": None if self.check is None else self.check.to_dict(),
        }


# ============================================================================ exact clearance


def _clearances(A: Shape, robots: np.ndarray, r: float, poses: np.ndarray) -> np.ndarray:
    """Signed clearance (K, n) of every robot disc to the object at every pose.

    ``distance(center, A(q)) - r``, and minus the depth to the boundary minus
    ``r`` for a center inside the object.
    """
    K, n = len(poses), len(robots)
    out = np.empty((K, n))
    step = max(1, _DISTANCE_CHUNK // max(1, n * min(len(A.edges[0]), TREE_EDGES)))
    for s in range(0, K, step):
        pts = to_frame(robots, poses[s:s + step])
        out[s:s + step] = _signed_clearance(A, pts, r).reshape(-1, n)
    return out


def _signed_clearance(A: Shape, pts: np.ndarray, r: float) -> np.ndarray:
    """Signed clearance of robot discs centred at object-frame points (..., 2), flat."""
    import shapely

    pts = pts.reshape(-1, 2)
    dist = A.boundary_distance(pts)
    inside = shapely.contains_xy(A.geometry, pts[:, 0], pts[:, 1])
    return np.where(inside, -dist, dist) - r


def _min_clearances(A: Shape, robots: np.ndarray, r: float,
                    poses: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The smallest signed clearance over the robots at each pose (K,), and
    the robot holding it (K,): the row minima of :func:`_clearances`, equal
    to them bit for bit, computed only for the robots that can hold them.

    A robot whose center lies outside the object's bounding box by ``b``
    (in the object frame) has clearance ``>= b - r``; one inside the box has
    clearance ``>= -h - r``, ``h`` half the box's smaller side (no point of
    the object is deeper than that).  Each pose's minimum is at most the
    exact clearance of the robot nearest the box, so every robot whose lower
    bound exceeds that value is skipped: it cannot hold the minimum (a tie
    only in value, and the first robot in index order is kept, as
    ``argmin`` does).
    """
    K, n = len(poses), len(robots)
    cmin, arg = np.empty(K), np.zeros(K, dtype=np.int64)
    if n == 0:
        cmin[:] = np.inf
        return cmin, arg
    if n <= _PRUNE_ROBOTS:
        cl = _clearances(A, robots, r, poses)
        arg = np.argmin(cl, axis=1)
        return cl[np.arange(K), arg], arg
    lo, hi = A.exterior.min(0), A.exterior.max(0)
    depth = 0.5 * float(np.min(hi - lo))
    scale = float(np.max(hi - lo)) + r
    step = max(1, _DISTANCE_CHUNK // n)
    for s in range(0, K, step):
        pts = to_frame(robots, poses[s:s + step])       # (k, n, 2)
        gap = np.maximum(np.maximum(lo - pts, pts - hi), 0.0)
        box = np.hypot(gap[..., 0], gap[..., 1])
        bound = np.where(box > 0, box, -depth) - r              # lower bounds (k, n)
        rows = np.arange(len(pts))
        near = np.argmin(box, axis=1)
        upper = _signed_clearance(A, pts[rows, near], r)
        # the two bounds come from different float paths: keep a rounding's worth more
        slack = _PRUNE_SLACK * (np.abs(upper) + scale)
        ki, ji = np.nonzero(bound <= (upper + slack)[:, None])
        val = _signed_clearance(A, pts[ki, ji], r)
        best = np.full(len(pts), np.inf)
        np.minimum.at(best, ki, val)
        # the first robot (in index order) holding the minimum, as argmin picks
        hit = val == best[ki]
        first = np.full(len(pts), n, dtype=np.int64)
        np.minimum.at(first, ki[hit], ji[hit])
        cmin[s:s + step], arg[s:s + step] = best, first
    return cmin, arg


def _exits(A: Shape, robots: np.ndarray, r: float, pose: np.ndarray, margin: float) -> bool:
    """True when a line separates the object at ``pose`` from every robot disc."""
    if len(robots) == 0:
        return True
    c, s = np.cos(pose[2]), np.sin(pose[2])
    body = A.exterior
    if len(body) > TREE_EDGES:  # the lowest projections are at vertices of the hull
        import shapely

        body = shapely.get_coordinates(A.geometry.convex_hull)[:-1]
    X = body @ np.array([[c, s], [-s, c]]) + pose[:2]
    ang = np.linspace(0.0, 2 * np.pi, _EXIT_DIRECTIONS, endpoint=False)
    U = np.c_[np.cos(ang), np.sin(ang)]
    g = X.mean(0) - robots.mean(0)
    ng = np.hypot(*g)
    if ng > 0:
        U = np.vstack([g / ng, U])
    lo_obj = (X @ U.T).min(0)
    hi_rob = (robots @ U.T).max(0) + r
    return bool((lo_obj >= hi_rob - margin).any())


def _contact_margin(A: Shape, r: float, tol: Tolerance) -> float:
    """How deep a robot may seem to touch the object and still count as touching."""
    return tol.margin(float(np.ptp(A.exterior, axis=0).max()) + 2 * r)


def _as_path(path) -> np.ndarray:
    """Validate poses: a finite (k, 3) float array."""
    try:
        Q = np.asarray(path, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"path must be numbers of shape (k, 3), got {path!r}") from None
    if Q.ndim != 2 or Q.shape[1] != 3:
        raise InvalidParameterError(f"path must have shape (k, 3), got {Q.shape}")
    if not np.isfinite(Q).all():
        raise InvalidParameterError("path must be finite")
    return Q


def check_path(shape, robots, radius, path, *, tolerance=None, require_exit: bool = True,
               max_samples: int = _MAX_SAMPLES) -> PathCheck:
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
        Poses ``(x, y, theta)``.
    tolerance : Tolerance or float, optional
        Contacts within the tolerance count as touching (allowed).
    require_exit : bool
        Also require that the last pose can leave along a straight line.
    max_samples : int
        Largest number of poses evaluated (>= 1).

    Returns
    -------
    PathCheck
        Truthy iff the motion is free (and exits, when required); ``reason``
        from :data:`PATH_REASONS`.

    Raises
    ------
    InvalidParameterError
        Bad robots, radius, path, require_exit or max_samples.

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
    Q = _as_path(path)
    require_exit = as_bool(require_exit, "require_exit")
    max_samples = as_int(max_samples, "max_samples", low=1)
    if len(Q) == 0:
        return PathCheck(ok=False, reason="empty", detail="the path has no poses",
                         clearance=-np.inf, bound=-np.inf, index=0, samples=0, exits=False)
    return _MotionCheck(A, P, r, tol, max_samples).run(Q, require_exit)


class _Pieces(NamedTuple):
    """Pieces of a motion still to certify."""

    qa: np.ndarray    #: (p, 3) first poses
    qb: np.ndarray    #: (p, 3) last poses
    ca: np.ndarray    #: (p,) clearance at qa
    cb: np.ndarray    #: (p,) clearance at qb
    seg: np.ndarray   #: (p,) the path segment each piece belongs to

    def take(self, mask: np.ndarray) -> _Pieces:
        return _Pieces(*(x[mask] for x in self))


class _MotionCheck:
    """The exact check of one motion: samples, the worst clearance, the bound."""

    def __init__(self, A: Shape, P: np.ndarray, r: float, tol: Tolerance, max_samples: int):
        ext = A.exterior
        self.A, self.P, self.r = A, P, r
        self.max_samples = max_samples
        self.rho0 = float(np.hypot(ext[:, 0], ext[:, 1]).max())
        self.margin = _contact_margin(A, r, tol)
        self.samples = 0
        self.worst = np.inf        # smallest sampled clearance ...
        self.worst_index = 0       # ... and the path segment holding it

    def _sample(self, poses: np.ndarray, seg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The smallest clearance (k,) at each pose and the robot holding it
        (k,); counts the poses and tracks the worst."""
        low, who = _min_clearances(self.A, self.P, self.r, poses)
        self.samples += len(poses)
        if len(poses):
            k = int(np.argmin(low))
            if low[k] < self.worst:
                self.worst, self.worst_index = float(low[k]), int(seg[k])
        return low, who

    def _result(self, ok: bool, reason: str, detail: str, *, index: int | None = None,
                bound: float = -np.inf, exits: bool = False) -> PathCheck:
        return PathCheck(ok=ok, reason=reason, detail=detail, clearance=self.worst,
                         bound=bound, index=self.worst_index if index is None else index,
                         samples=self.samples, exits=exits)

    def run(self, Q: np.ndarray, require_exit: bool) -> PathCheck:
        if len(self.P) == 0:
            self.samples, self.worst = len(Q), np.inf
            return self._result(True, "ok", "no robots", bound=np.inf, exits=True)
        last = max(0, len(Q) - 2)
        cmin, who = self._sample(Q, np.minimum(np.arange(len(Q)), last))
        bad = np.flatnonzero(cmin < -self.margin)
        if bad.size:
            j = int(bad[0])
            return self._result(False, "collision",
                                f"robot {int(who[j])} overlaps the object at pose {j} "
                                f"by {-cmin[j]:.6g}", index=min(j, last))
        bound = self._certify(_Pieces(Q[:-1], Q[1:], cmin[:-1], cmin[1:], np.arange(len(Q) - 1)))
        if isinstance(bound, PathCheck):
            return bound
        exits = _exits(self.A, self.P, self.r, Q[-1], self.margin)
        if require_exit and not exits:
            return self._result(False, "ends-inside",
                                "the motion is free but its last pose is not separated from "
                                "the robots by a line", bound=bound)
        return self._result(True, "ok", f"free motion, certified clearance >= {bound:.6g}",
                            bound=bound, exits=exits)

    def _certify(self, pieces: _Pieces) -> float | PathCheck:
        """The certified clearance bound over all pieces, or the failed check."""
        bound = self.worst
        first = True
        while len(pieces.qa):
            dt = np.hypot(pieces.qb[:, 0] - pieces.qa[:, 0], pieces.qb[:, 1] - pieces.qa[:, 1])
            d = dt + self.rho0 * np.abs(pieces.qb[:, 2] - pieces.qa[:, 2])
            ca, cb = pieces.ca, pieces.cb
            lb = np.maximum(0.5 * (ca + cb - d), np.maximum(ca, cb) - d)
            if first and not (lb >= -self.margin).all():
                lb = np.maximum(lb, self._translations(pieces, lb < -self.margin))
            first = False
            good = lb >= -self.margin
            if good.any():
                bound = min(bound, float(lb[good].min()))
            if good.all():
                break
            pieces, d = pieces.take(~good), d[~good]
            parts = self._parts(pieces, d)
            if self.samples + int((parts - 1).sum()) > self.max_samples:
                seg = int(pieces.seg[0])
                return self._result(False, "undecided",
                                    f"clearance near segment {seg} too small to certify within "
                                    f"{self.max_samples} samples", index=seg)
            pieces = self._subdivide(pieces, parts)
            if isinstance(pieces, PathCheck):
                return pieces
        return bound

    def _translations(self, pieces: _Pieces, open_: np.ndarray) -> np.ndarray:
        """Exact clearances (p,) over the open pieces that translate without
        turning, ``-inf`` elsewhere.

        A run of such pieces, each starting where the last ended, at one
        angle ``theta``, moves every robot center along a polyline in the
        object's frame (``R(-theta)(p - t)`` is affine in ``t``); the smallest
        distance of those polylines to the object (GEOS, exact up to
        rounding), less ``r``, is the smallest clearance over the whole run.
        A polyline that meets the object (distance zero, however deep it
        goes) and runs too big for :data:`_SWEPT_BUDGET` are left to the
        subdivision.
        """
        import shapely

        p = len(pieces.qa)
        out = np.full(p, -np.inf)
        flat = open_ & (pieces.qa[:, 2] == pieces.qb[:, 2])
        joined = flat[:-1] & flat[1:] & (pieces.qb[:-1] == pieces.qa[1:]).all(1)
        edges = self.A.n_vertices
        k = 0
        while k < p:
            if not flat[k]:
                k += 1
                continue
            e = k
            while e + 1 < p and joined[e]:
                e += 1
            T = np.r_[pieces.qa[k:e + 1, :2], pieces.qb[e:e + 1, :2]]
            if float(len(self.P)) * len(T) * edges <= _SWEPT_BUDGET:
                th = float(pieces.qa[k, 2])
                q = np.c_[T, np.full(len(T), th)]
                rel = np.swapaxes(to_frame(self.P, q), 0, 1)    # (n, m, 2)
                d = float(shapely.distance(self.A.geometry, shapely.linestrings(rel)).min())
                if d > 0:  # zero: a center path meets the object (depth unknown)
                    out[k:e + 1] = d - self.r
            k = e + 1
        return out

    @staticmethod
    def _parts(pieces: _Pieces, d: np.ndarray) -> np.ndarray:
        """Into how many parts each uncertified piece is cut."""
        ca, cb = pieces.ca, pieces.cb
        with np.errstate(over="ignore"):       # a huge ratio only means "many parts"
            m = np.ceil(d / np.maximum(ca + cb, np.finfo(float).tiny) * _SPLIT_FACTOR)
        m = np.clip(np.nan_to_num(m, nan=_MAX_SPLIT, posinf=_MAX_SPLIT), 2, _MAX_SPLIT).astype(int)
        return np.where(np.minimum(ca, cb) > 0, m, 2)

    def _subdivide(self, pieces: _Pieces, m: np.ndarray) -> _Pieces | PathCheck:
        """Cut every piece into ``m`` parts and sample the new poses."""
        reps = np.repeat(np.arange(len(pieces.qa)), m)
        offs = np.concatenate([np.arange(k) for k in m])
        mm = np.repeat(m, m)
        qa, step = pieces.qa[reps], pieces.qb[reps] - pieces.qa[reps]
        na = qa + (offs / mm)[:, None] * step
        nb = qa + ((offs + 1) / mm)[:, None] * step
        inner = offs + 1 < mm
        seg = pieces.seg[reps]
        newq = nb[inner]
        cnew = self._sample(newq, seg[inner])[0] if len(newq) else np.empty(0)
        hit = np.flatnonzero(cnew < -self.margin)
        if hit.size:
            k = int(hit[0])
            owner = int(seg[inner][k])
            return self._result(False, "collision",
                                f"the object hits a robot inside segment {owner} "
                                f"(depth {-cnew[k]:.6g})", index=owner)
        full_b = np.empty(len(nb))
        full_b[inner] = cnew
        full_b[~inner] = pieces.cb[reps[~inner]]
        full_a = np.empty(len(na))
        first = offs == 0
        full_a[first] = pieces.ca[reps[first]]
        full_a[~first] = np.roll(full_b, 1)[~first]
        return _Pieces(na, nb, full_a, full_b, seg)


class _Judge(NamedTuple):
    """The scene as :func:`check_path` sees it, for verify's own exact checks."""

    A: Shape
    P: np.ndarray
    r: float
    tol: Tolerance

    @property
    def margin(self) -> float:
        """The contact tolerance of the scene."""
        return _contact_margin(self.A, self.r, self.tol)

    def check(self, path: np.ndarray, max_samples: int = _MAX_SAMPLES) -> PathCheck:
        """The exact check of an escape path (it must end outside)."""
        return _MotionCheck(self.A, self.P, self.r, self.tol, max_samples).run(path, True)


# ============================================================================ buffers


def _circumscribing(d: float, quad_segs: int) -> float:
    """Buffer distance whose polygonal arcs (``quad_segs`` segments a quarter
    circle, vertices on the arc) enclose the true disc of radius ``d``."""
    return d / np.cos(np.pi / (4 * quad_segs))


def _grown_inside(A, s: float):
    """A polygon that provably lies inside ``A (+) D(s)``: the union of A, its
    edges thickened by ``s`` on both sides and regular polygons inscribed in
    the vertex discs."""
    import shapely

    if s <= 0:
        return A
    rings = [np.asarray(A.exterior.coords)[:-1]] + [np.asarray(h.coords)[:-1] for h in A.interiors]
    pieces = [A]
    ang = np.linspace(0.0, 2 * np.pi, 4 * _QUAD_SEGS, endpoint=False)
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


def _fewer_vertices(geom, h: float):
    """``geom`` itself, or, when it is a polygon of more than :data:`_FEWER_ABOVE`
    vertices, a polygon of at most half as many exactly inside it, within
    ``h`` of it (:func:`corral.simplify.inner`)."""
    import shapely

    from .simplify import inner

    n = int(shapely.get_num_coordinates(geom))
    if n <= _FEWER_ABOVE or not h > 0 or shapely.get_type_id(geom) != 3 or geom.is_empty:
        return geom
    try:
        shape = as_shape(geom)
    except InvalidShapeError:  # valid for GEOS, not for corral (a hole touching the outline)
        return geom
    thin = inner(shape, h).shape
    return thin.geometry if 2 * thin.n_vertices <= n else geom


# ============================================================================ the scene


class _Shapes(NamedTuple):
    """The object-side shapes of one refinement level."""

    outer: object  #: inside ``A_theta (+) D(r)`` for every theta of an interval
    inner: object  #: contains ``A_theta (+) D(r)`` for every theta of an interval


class _Free(NamedTuple):
    """The free translations of one slice."""

    parts: np.ndarray      #: (c,) polygons, the components
    unbounded: np.ndarray  #: (c,) bool, which reach the outside


def _forbidden(xy: np.ndarray, P: np.ndarray, Rt: np.ndarray) -> np.ndarray:
    """Coordinates of ``n`` copies of a geometry mapped to ``P_i - R(theta) xy``."""
    n = len(P)
    return (P[:, None, :] - (xy.reshape(n, len(xy) // n, 2) @ Rt)).reshape(-1, 2)


_SHAPES: OrderedDict = OrderedDict()
_SHAPES_LOCK = threading.Lock()


class _Scene:
    """Internal frame: the object about its bounding-box centre ``ref``,
    translations relative to the robots' centroid (small coordinates, small
    rounding), inside a box ``[-R, R]^2`` whose corner is "outside"."""

    def __init__(self, A: Shape, P: np.ndarray, r: float, resolution: int, tol: Tolerance,
                 low: Shape | None = None, high: Shape | None = None):
        import shapely

        low = A if low is None else low      # inside A: the caging proof's side
        high = A if high is None else high   # covering A: the escapes' side
        self.r = r
        self.ref = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
        ext = high.exterior - self.ref       # high covers A and low: its rho bounds theirs
        self.rho = float(np.hypot(ext[:, 0], ext[:, 1]).max())
        self.geom = shapely.Polygon(low.exterior - self.ref, [h - self.ref for h in low.holes])
        self.geom_high = (self.geom if high is low else
                          shapely.Polygon(ext, [h - self.ref for h in high.holes]))
        self.body = high.exterior
        self.L = self.rho + r
        self.shift = P.mean(0)
        self.P = P - self.shift
        self.t0 = self.ref - self.shift    # internal translation of the identity pose
        reach = float(np.hypot(*self.P.T).max()) + self.rho + r
        start = float(np.hypot(*self.t0)) + self.rho
        self.R = max(reach, start) + _BOX_PAD * self.rho + r + _BOX_SLACK * self.L
        self.box = shapely.box(-self.R, -self.R, self.R, self.R)
        self.corner = np.full(2, self.R - _CORNER_INSET * self.rho)
        self.corner_pt = shapely.Point(*self.corner)
        margin = tol.proof_margin * self.L
        step = _MARGIN_STEP * margin
        self.mu_out = margin + step * np.ceil(_COORD_ROUNDING * self.R / step)
        self.N0 = int(resolution)
        self._shapes: dict[int, _Shapes] = {}
        # everything the shapes of a level depend on besides the level
        self._key = (shapely.to_wkb(self.geom), shapely.to_wkb(self.geom_high), self.r,
                     self.rho, self.N0, self.mu_out)

    def half(self, level: int) -> float:
        return np.pi / (self.N0 * 2 ** level)

    def eps(self, level: int) -> float:
        return 2 * self.rho * np.sin(self.half(level) / 2)

    def mu_in(self, level: int) -> float:
        return _REL_MU_IN * self.eps(level) + _ABS_MU_IN * self.L

    def shapes(self, level: int) -> _Shapes:
        """The outer and inner object-side shapes for intervals of this level
        (shared by the scenes of the same object, radius, resolution and
        margin: :data:`_SHAPES_KEPT` of them are kept)."""
        if level not in self._shapes:
            key = (*self._key, level)
            with _SHAPES_LOCK:
                got = _SHAPES.get(key)
                if got is not None:
                    _SHAPES.move_to_end(key)
            if got is None:
                got = self._made_shapes(level)
                with _SHAPES_LOCK:
                    _SHAPES[key] = got
                    while len(_SHAPES) > _SHAPES_KEPT:
                        _SHAPES.popitem(last=False)
            self._shapes[level] = got
        return self._shapes[level]

    def _made_shapes(self, level: int) -> _Shapes:
        """The object-side shapes of a level, built."""
        eps = self.eps(level)
        s = self.r - eps - self.mu_out
        if s > 0:
            outer = _grown_inside(self.geom, s)
        else:
            outer = erode_verified(self.geom, -s, quad_segs=_QUAD_SEGS)
        outer = _fewer_vertices(outer, _FEWER_EPS * eps)
        grow = _circumscribing(self.r + eps + self.mu_in(level), _QUAD_SEGS_IN)
        inner = self.geom_high.buffer(grow, quad_segs=_QUAD_SEGS_IN)
        return _Shapes(outer, inner)

    def interval(self, level: int, k: int) -> tuple[float, float]:
        w = 2 * self.half(0) / 2 ** level
        a = -self.half(0) + k * w
        return a, a + w

    def free(self, geom, theta: float) -> _Free:
        """Components of the free translations and their unbounded flags."""
        import shapely

        if geom.is_empty:
            return _Free(np.array([self.box], dtype=object), np.array([True]))
        c, s = np.cos(theta), np.sin(theta)
        Rt = np.array([[c, s], [-s, c]])       # row vectors: xy @ Rt = (R xy^T)^T
        copies = np.array([geom] * len(self.P), dtype=object)
        # GEOS may divide by zero inside the overlay of near-degenerate pieces (at
        # fine resolutions) and handles the IEEE infinities itself: its flags are
        # read and dropped, none left for the next, unrelated ufunc.
        with geos_flags_dropped():
            forb = shapely.union_all(shapely.transform(copies,
                                                       partial(_forbidden, P=self.P, Rt=Rt)))
            parts = shapely.get_parts(shapely.difference(self.box, forb))
        parts = parts[shapely.area(parts) > 0]
        return _Free(parts, shapely.intersects(parts, self.corner_pt))

    def free_window(self, geom, theta: float, h: float) -> _Free:
        """The free translations of :meth:`free` inside the window ``W``, the
        square of half-side ``h`` about the start translation ``t0``; the
        flags mark the components that come within ``mu_out`` of ``W``'s
        boundary ("open": they may go on outside).

        A component of ``free & W`` that stays off the boundary of ``W`` is a
        component of the whole free space, exactly: nothing outside ``W``
        joins it.  Only the robots whose forbidden copy meets ``W`` (by
        bounding boxes) are taken, each clipped to ``W``; with many of them,
        a witness loop takes the ones nearest ``t0`` first and adds every
        other whose clipped copy meets the free space found so far, until
        none does: then the others cannot remove any of it, and the result is
        the free space of all robots.
        """
        import shapely

        x0, y0 = self.t0 - h
        x1, y1 = self.t0 + h
        win = shapely.box(x0, y0, x1, y1)
        if geom.is_empty:
            return _Free(np.array([win], dtype=object), np.array([True]))
        c, s = np.cos(theta), np.sin(theta)
        Rt = np.array([[c, s], [-s, c]])
        xy = shapely.get_coordinates(geom) @ Rt
        lo, hi = self.P - xy.max(0), self.P - xy.min(0)       # bounds of each copy
        sel = np.flatnonzero((lo[:, 0] <= x1) & (hi[:, 0] >= x0) & (lo[:, 1] <= y1)
                             & (hi[:, 1] >= y0))
        sel = sel[np.argsort(np.hypot(*(self.P[sel] - self.t0).T), kind="stable")]
        copies = np.array([geom] * len(sel), dtype=object)
        if len(sel):
            copies = shapely.transform(copies, partial(_forbidden, P=self.P[sel], Rt=Rt))
        with geos_flags_dropped():        # as in free()
            pieces = shapely.intersection(copies, win)
            pieces = pieces[~shapely.is_empty(pieces)]
            take = min(len(pieces), _WITNESS_FIRST)
            while True:
                free = shapely.difference(win, shapely.union_all(pieces[:take]))
                if take == len(pieces) or free.is_empty:
                    break
                shapely.prepare(free)
                rest = pieces[take:]
                hit = shapely.intersects(free, rest)
                if not hit.any():
                    break
                pieces = np.concatenate([pieces[:take], rest[hit], rest[~hit]])
                take += int(hit.sum())
        parts = shapely.get_parts(free)
        parts = parts[shapely.area(parts) > 0]
        return _Free(parts, shapely.dwithin(parts, win.exterior, self.mu_out))

    def to_given(self, t: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """Poses (k, 3) on the given coordinates from internal translations."""
        c, s = np.cos(theta), np.sin(theta)
        rx = c * self.ref[0] - s * self.ref[1]
        ry = s * self.ref[0] + c * self.ref[1]
        return np.c_[t[:, 0] + self.shift[0] - rx, t[:, 1] + self.shift[1] - ry, theta]


class _Slice:
    """One orientation interval ``[a, b]`` (``k``-th of its ``level``): the
    free components of the outer approximation, those of the inner one (built
    when first needed) and the memo of its links to neighbouring slices."""

    __slots__ = ("level", "k", "a", "b", "outer", "outer_unb", "inner", "inner_unb", "links")

    def __init__(self, level: int, k: int, a: float, b: float, outer: _Free | None = None,
                 inner: _Free | None = None):
        self.level, self.k, self.a, self.b = level, k, a, b
        self.outer, self.outer_unb = outer if outer is not None else (None, None)
        self.inner, self.inner_unb = inner if inner is not None else (None, None)
        self.links: dict = {}

    def holds_start(self) -> bool:
        """Whether the interval holds the start orientation 0 (mod 2 pi)."""
        return self.a <= 0.0 <= self.b or self.a <= 2 * np.pi <= self.b


# ============================================================================ the decision


def _node_offsets(slices, which: str) -> np.ndarray:
    """Start index of each slice's components in the list of all of them."""
    return np.concatenate([[0], np.cumsum([len(getattr(s, which)) for s in slices])]).astype(
        np.int64)


def _pair_links(si: _Slice, sj: _Slice, which: str, strict: bool) -> tuple:
    """The links between the components of ``si`` and those of the next interval's
    slice ``sj``: index arrays ``(u, v)`` (memoized on ``si``)."""
    import shapely

    a, b = getattr(si, which), getattr(sj, which)
    if not len(a) or not len(b):
        return np.zeros(0, np.int64), np.zeros(0, np.int64)
    key = (which, strict, sj.level, sj.k)
    memo = si.links.get(key)
    if memo is None:
        if strict:
            m = shapely.relate_pattern(a[:, None], b[None, :], "2********")
        else:
            m = shapely.intersects(a[:, None], b[None, :])
        memo = si.links[key] = np.nonzero(m)
    return memo


def _links(slices, which: str, strict: bool):
    """Edges between components of consecutive intervals (wrapping).

    Returns the node offsets and a list of ``(u, v, i, j)``: global component
    indices and the two intervals.
    """
    offs = _node_offsets(slices, which)
    edges = []
    N = len(slices)
    for i in range(N):
        j = (i + 1) % N
        u, v = _pair_links(slices[i], slices[j], which, strict)
        edges.extend((offs[i] + x, offs[j] + y, i, j) for x, y in zip(u, v))
    return offs, edges


class _Reach(NamedTuple):
    """The outer graph: which components the start's linked set holds."""

    offs: np.ndarray      #: (N + 1,) node offsets of the intervals
    edges: list           #: ``(u, v, i, j)`` outer links
    linked: np.ndarray    #: (nodes,) bool, in the start's linked set
    escapes: bool         #: the linked set holds an unbounded component


class _Decision(NamedTuple):
    """What the approximations say about the current partition."""

    status: str                     #: ``"caged"``, ``"open"`` or ``"lost"``
    reached: tuple[int, ...] = ()   #: intervals holding a linked outer component
    ambiguous: tuple[int, ...] = ()  #: intervals where the approximations disagree
    reach: _Reach | None = None     #: the outer graph (``"caged"``: the proof's linked set)


def _at_start(sc: _Scene, s: _Slice) -> np.ndarray:
    """Which outer components of slice ``s`` hold the start (none unless its
    interval holds the start orientation), (c,) bool."""
    import shapely

    if not (s.holds_start() and len(s.outer)):
        return np.zeros(len(s.outer), bool)
    return shapely.dwithin(s.outer, shapely.Point(*sc.t0), _START_REACH * sc.mu_out)


def _lazy_reach(sc: _Scene, keys, get) -> tuple | None:
    """The start's linked set in the outer graph of the partition ``keys`` (its
    intervals ``(level, k)`` in order round the circle), building only the
    slices it reaches: ``get(key)`` gives the slice of ``key``.

    A breadth-first search from the start's components: a component's links
    go only to the components of the two neighbouring intervals, so the
    intervals searched are those of the linked set and their neighbours, and
    the linked set is the one :func:`_outer_reach` finds on the whole
    partition, component for component.  Returns None when the start is lost,
    ``(escapes, slices, reach)`` otherwise: ``slices`` the slices built, in
    the partition's order, ``reach`` the linked set over them (no edges); the
    search stops at the first unbounded component (``escapes`` True, the
    linked set then partial).
    """
    count = len(keys)
    got: dict[int, _Slice] = {}

    def sl(i: int) -> _Slice:
        if i not in got:
            got[i] = get(keys[i])
        return got[i]

    linked: dict[int, np.ndarray] = {}
    queue: deque = deque()
    for i, key in enumerate(keys):
        a, b = sc.interval(*key)
        if not (a <= 0.0 <= b or a <= 2 * np.pi <= b):  # as _Slice.holds_start
            continue
        near = _at_start(sc, sl(i))
        if near.any():
            linked[i] = near.copy()
            queue.append(i)
    if not linked:
        return None
    escapes = any(bool((linked[i] & sl(i).outer_unb).any()) for i in linked)
    while queue and not escapes:
        i = queue.popleft()
        here = linked[i]
        for j in ((i + 1) % count, (i - 1) % count):
            if j == i:
                continue
            there = sl(j)
            if j == (i + 1) % count:
                u, v = _pair_links(sl(i), there, "outer", strict=False)
                new = v[here[u]]
            else:
                u, v = _pair_links(there, sl(i), "outer", strict=False)
                new = u[here[v]]
            cur = linked.setdefault(j, np.zeros(len(there.outer), bool))
            add = np.zeros(len(cur), bool)
            add[new] = True
            add &= ~cur
            if add.any():
                cur |= add
                queue.append(j)
                if (add & there.outer_unb).any():
                    escapes = True
                    break
    order = sorted(got)
    slices = [got[i] for i in order]
    offs = _node_offsets(slices, "outer")
    mask = np.concatenate([linked.get(i, np.zeros(len(got[i].outer), bool)) for i in order])
    return escapes, slices, _Reach(offs, [], mask, escapes)


def _outer_reach(sc: _Scene, slices) -> _Reach | None:
    """The start's linked set in the outer graph (None: the start is lost)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    offs, edges = _links(slices, "outer", strict=False)
    n = int(offs[-1])
    roots = []
    for i, s in enumerate(slices):
        roots.extend((offs[i] + np.flatnonzero(_at_start(sc, s))).tolist())
    if not roots:
        return None
    e = np.array([(u, v) for u, v, _, _ in edges], dtype=np.int64).reshape(-1, 2)
    g = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    _, lab = connected_components(g, directed=False)
    linked = np.isin(lab, np.unique(lab[roots]))
    unb = np.concatenate([s.outer_unb for s in slices])
    return _Reach(offs, edges, linked, bool((linked & unb).any()))


def _mismatched_components(slices, reach: _Reach, reached):
    """Intervals whose linked outer components do not hold exactly one inner
    component of the same kind (bounded or not).

    Returns ``(ambiguous, inner_of)``: the set of those interval indices and
    the inner components inside each linked outer one, keyed by ``(interval,
    outer component)``.
    """
    import shapely

    amb, inner_of = set(), {}
    for i in reached:
        s = slices[i]
        o_idx = np.flatnonzero(reach.linked[reach.offs[i]:reach.offs[i + 1]])
        if len(s.inner):
            hit = shapely.intersects(s.outer[o_idx][:, None],
                                     shapely.point_on_surface(s.inner)[None, :])
        else:
            hit = np.zeros((len(o_idx), 0), bool)
        for row, o in enumerate(o_idx):
            kids = np.flatnonzero(hit[row])
            inner_of[(i, o)] = set(kids.tolist())
            if len(kids) != 1 or bool(s.inner_unb[kids[0]]) != bool(s.outer_unb[o]):
                amb.add(i)
    return amb, inner_of


def _unmatched_links(slices, reach: _Reach, inner_of) -> set:
    """Intervals of outer links in the linked set without an inner link
    between the inner components of their two ends."""
    ioffs, iedges = _links(slices, "inner", strict=True)
    ilinks = {(int(u - ioffs[i]), int(v - ioffs[j]), i, j) for u, v, i, j in iedges}
    amb = set()
    offs = reach.offs
    for u, v, i, j in reach.edges:
        if not reach.linked[u]:
            continue
        ku = inner_of.get((i, int(u - offs[i])), set())
        kv = inner_of.get((j, int(v - offs[j])), set())
        if not any((x, y, i, j) in ilinks for x in ku for y in kv):
            amb.update((i, j))
    return amb


# ============================================================================ the slicer


class _Outcome(NamedTuple):
    """A verdict before it is timed."""

    status: str
    reason: str
    detail: str
    path: np.ndarray | None = None
    check: PathCheck | None = None
    slices: int = 0
    intervals: int = 0
    finest: float = 0.0


def _finest(slices) -> float:
    """Width (radians) of the narrowest interval."""
    return min(s.b - s.a for s in slices)


class _Slicer:
    """The partition of the orientation circle, refined until decided.

    Holds the scene, the cache of computed slices (by ``(level, k)``), the
    active partition and the refinement state (slices computed, escape paths
    tried, the decided fraction reported as progress).
    """

    def __init__(self, sc: _Scene, judge: _Judge, *, max_slices: int,
                 rng: np.random.Generator, progress):
        self.sc, self.judge = sc, judge
        self.max_slices, self.rng, self.progress = max_slices, rng, progress
        self.cache: dict[tuple[int, int], _Slice] = {}
        self.windowed: dict[tuple[int, int, float], _Slice] = {}
        self.seen: set[tuple[int, int]] = set()     # slices computed, whole or windowed
        self.active = [(0, k) for k in range(sc.N0)]
        self.tried_paths = 0
        self.rounds = 0       # rounds that went past the windows
        self.decided = 0.0    # shown as progress: never falls back
        self.proof: tuple | None = None   # (slices, reach) of a caged verdict

    def run(self) -> _Outcome:
        """Refine until a verdict; each round adds slices, at most ``max_slices``."""
        outcome = self.round()
        while outcome is None:
            outcome = self.round()
        return outcome

    @property
    def computed(self) -> int:
        """Orientation slices computed (each counted once, whole or windowed)."""
        return len(self.seen)

    def shell(self, key: tuple[int, int]) -> _Slice:
        """The slice of ``key = (level, k)``, free spaces computed or not."""
        sl = self.cache.get(key)
        if sl is None:
            a, b = self.sc.interval(*key)
            sl = self.cache[key] = _Slice(*key, a, b)
        return sl

    def slice(self, key: tuple[int, int]) -> _Slice:
        """The slice of ``key = (level, k)``, its outer free space computed once."""
        sl = self.shell(key)
        if sl.outer is None:
            sl.outer, sl.outer_unb = self.sc.free(self.sc.shapes(sl.level).outer,
                                                  0.5 * (sl.a + sl.b))
            self.seen.add(key)
        return sl

    def window_slice(self, key: tuple[int, int], h: float) -> _Slice:
        """The slice of ``key`` with the outer free space inside the window of
        half-side ``h`` (:meth:`_Scene.free_window`), open components flagged
        as unbounded."""
        sl = self.windowed.get((*key, h))
        if sl is None:
            level, k = key
            a, b = self.sc.interval(level, k)
            outer = self.sc.free_window(self.sc.shapes(level).outer, 0.5 * (a + b), h)
            sl = self.windowed[(*key, h)] = _Slice(level, k, a, b, outer=outer)
            self.seen.add(key)
        return sl

    def windowed_proof(self) -> tuple | None:
        """``(slices, reach)`` of a caging proof found inside a window about
        the start, or None (then the whole free space decides).

        Each window's outer graph treats open components as unbounded, so it
        proves caged only when the start's linked set stays inside the
        window, off its boundary.  That set is then the one of the whole free
        space, component for component: each of its components is a component
        of the whole free space (it does not reach the window's boundary),
        the start's components near ``t0`` are the same, and a component of
        the whole free space that meets a linked component ``D`` meets the
        window inside ``D``, so one of its pieces there is linked, hence not
        open, hence all of it.  The proof is the one the whole free space
        gives, at the cost of the window.
        """
        L = self.sc.L
        for rel in _WINDOWS:
            h = rel * L
            if h >= self.sc.R:
                return None
            first = [self.window_slice(key, h) for key in self.active
                     if self.sc.interval(*key)[0] <= 0.0 <= self.sc.interval(*key)[1]
                     or self.sc.interval(*key)[0] <= 2 * np.pi <= self.sc.interval(*key)[1]]
            if any(s.outer_unb.all() for s in first):
                continue          # a start slice free up to the window's edge
            found = _lazy_reach(self.sc, self.active, partial(self.window_slice, h=h))
            if found is not None and not found[0]:
                return found[1:]
        return None

    def lazy_proof(self) -> tuple | None:
        """The start's linked set in the outer graph, built from the slices it
        reaches (:func:`_lazy_reach`): ``(escapes, slices, reach)``, or None
        (the start is lost).  When it does not escape, ``(slices, reach)`` is
        a caging proof: the linked set is the whole partition's, so the proof
        is the same; a cage that holds the object's turn to a few intervals
        costs those intervals, not the circle."""
        return _lazy_reach(self.sc, self.active, self.slice)

    def lazy_escape(self) -> _Outcome | None:
        """An escape along the shortest chain of inner components from the
        start to an unbounded one, searched breadth first over the slices the
        chain may reach, each slice's inner free space built when the search
        first comes to it (:func:`_lazy_inner_chain`); None when the start's
        inner linked set is bounded or the chain's path does not check.

        Tried when the outer linked set escapes: every slice of the partition
        then needs its inner free space anyway, and an escape that turns the
        object a few intervals costs those intervals, not the circle twice.
        """
        shells = [self.shell(key) for key in self.active]
        chain = _lazy_inner_chain(self.sc, shells, self.with_inner)
        return None if chain is None else self._try_chain(shells, chain)

    def with_inner(self, sl: _Slice) -> _Slice:
        """The slice with its inner free space (computed on first need)."""
        if sl.inner is None:
            free = self.sc.free(self.sc.shapes(sl.level).inner, 0.5 * (sl.a + sl.b))
            sl.inner, sl.inner_unb = free
            self.seen.add((sl.level, sl.k))
        return sl

    def decide(self, slices) -> _Decision:
        """Caged, lost, or the intervals that the outer graph reaches and
        those where the two approximations disagree."""
        reach = _outer_reach(self.sc, slices)
        if reach is None:
            return _Decision("lost")
        if not reach.escapes:
            return _Decision("caged", reach=reach)
        owner = np.repeat(np.arange(len(slices)), np.diff(reach.offs))
        reached = sorted(set(owner[reach.linked].tolist()))
        for s in slices:                     # the inner approximation, only when needed
            self.with_inner(s)
        amb, inner_of = _mismatched_components(slices, reach, reached)
        amb |= _unmatched_links(slices, reach, inner_of)
        return _Decision("open", tuple(reached), tuple(sorted(amb)))

    def _outcome(self, status, reason, detail, slices, **kw) -> _Outcome:
        return _Outcome(status, reason, detail, slices=self.computed, intervals=len(self.active),
                        finest=_finest(slices), **kw)

    def _refinable(self, ids) -> set:
        return {i for i in ids if self.active[i][0] < _MAX_LEVEL}

    def round(self) -> _Outcome | None:
        """One round: decide the active partition, try an escape, refine.

        The windows are tried in the first round, and in every round when
        there are more robots than the witness loop starts from (with few
        robots a window that failed once tends to fail again: the free
        space it clips is the whole free space's work again)."""
        if not self.rounds or len(self.sc.P) > _WITNESS_FIRST:
            proof = self.windowed_proof()
            if proof is not None:
                return self._caged(*proof)
        self.rounds += 1
        found = self.lazy_proof()
        if found is not None and not found[0]:
            return self._caged(*found[1:])
        if found is not None:
            escape = self.lazy_escape()
            if escape is not None:
                return escape
        slices = [self.slice(key) for key in self.active]
        dec = self.decide(slices)
        if dec.status == "lost":
            return self._outcome("unknown", "lost", "the start pose was lost in the outer "
                                 "approximation (numerical trouble); no claim", slices)
        if dec.status == "caged":
            return self._caged(slices, dec.reach)
        # every interval where the approximations disagree, at once: refining
        # first only those where an unbounded outer component holds a bounded
        # inner one took a round per level down one narrow passage, each round
        # deciding the whole partition again (3x the time of proofs of loose
        # cages with small robots)
        refine = self._refinable(dec.ambiguous)
        chain = _inner_chain(self.sc, slices)
        if chain is not None:
            escape = self._try_chain(slices, chain)
            if escape is not None:
                return escape
            refine |= self._refinable(i for i, _ in chain)
        if not refine:
            refine = self._refinable(dec.reached)
        self._report(slices, refine)
        if not refine or self.computed + 2 * len(refine) > self.max_slices:
            return self._undecided(slices, refine)
        self._split(refine)
        return None

    def _caged(self, slices, reach: _Reach) -> _Outcome:
        """The caged verdict of a proof."""
        self.proof = (slices, reach)
        return self._outcome("caged", "caged-proof", (
            f"no component reachable from the start reaches beyond the robots in any of "
            f"{len(self.active)} orientation intervals (finest "
            f"{np.degrees(_finest(slices)):.3g} deg): caged, proven by the "
            "outer approximation"), slices)

    def _try_chain(self, slices, chain) -> _Outcome | None:
        """An escape along a chain of inner components, if its path checks."""
        path = _build_path(self.sc, slices, chain, self.rng if self.tried_paths else None)
        self.tried_paths += 1
        if path is None:
            return None
        chk = self.judge.check(path)
        if not chk.ok:
            return None
        return self._outcome("escapes", "path-escape", (
            f"escape path of {len(path)} poses through {len(chain)} free components, checked "
            f"exactly (certified clearance >= {chk.bound:.3g})"), slices, path=path, check=chk)

    def _report(self, slices, refine) -> None:
        """Progress: the fraction of the orientation circle no longer in question."""
        if self.progress is not None:
            open_range = sum(slices[i].b - slices[i].a for i in refine)
            self.decided = max(self.decided, 1.0 - open_range / (2 * np.pi))
            self.progress(self.decided, 1.0)

    def _undecided(self, slices, refine) -> _Outcome:
        code, why = (("budget-spent", "the slice budget is spent") if refine else
                     ("finest-resolution", "the finest resolution is reached"))
        return self._outcome("unknown", code, (
            f"undecided: {why} ({self.computed} slices, finest interval "
            f"{np.degrees(_finest(slices)):.3g} deg); the outer approximation still links the "
            "start to the outside but no exact escape path was found"), slices)

    def _split(self, refine) -> None:
        """Halve the intervals to refine."""
        nxt = []
        for i, (lv, k) in enumerate(self.active):
            if i in refine:
                nxt.extend([(lv + 1, 2 * k), (lv + 1, 2 * k + 1)])
            else:
                nxt.append((lv, k))
        self.active = nxt


# ============================================================================ escape paths


def _bfs(adj, starts, goal: np.ndarray) -> list[int] | None:
    """Shortest (fewest hops) node path from any of ``starts`` to a node with
    ``goal[node]``, or None."""
    prev = {u: -1 for u in starts}
    queue = deque(starts)
    while queue:
        u = queue.popleft()
        if goal[u]:
            path = [u]
            while prev[path[-1]] >= 0:
                path.append(prev[path[-1]])
            return path[::-1]
        for v in adj[u]:
            if v not in prev:
                prev[v] = u
                queue.append(v)
    return None


def _inner_starts(sc: _Scene, slices) -> list[tuple[int, int]]:
    """The inner components a chain starts from, (interval index, component
    index): in each interval holding the start orientation (its inner free
    space computed), the component nearest the start, those within a tie of
    the nearest of all."""
    import shapely

    pt = shapely.Point(*sc.t0)
    roots = []
    for i, s in enumerate(slices):
        if s.holds_start() and len(s.inner):
            d = shapely.distance(s.inner, pt)
            roots.append((float(d.min()), i, int(np.argmin(d))))
    if not roots:
        return []
    dmin = min(d for d, _, _ in roots)
    return [(i, c) for d, i, c in roots if d <= dmin + _START_TIE * sc.L]


def _inner_chain(sc: _Scene, slices):
    """Shortest chain of inner components from the start to an unbounded one.

    Returns a list of (interval index, component index), or None.
    """
    offs, edges = _links(slices, "inner", strict=True)
    n = int(offs[-1])
    if n == 0:
        return None
    owner = np.repeat(np.arange(len(slices)), np.diff(offs))
    adj = [[] for _ in range(n)]
    for u, v, _, _ in edges:
        adj[u].append(v)
        adj[v].append(u)
    starts = [int(offs[i]) + c for i, c in _inner_starts(sc, slices)]
    if not starts:
        return None
    nodes = _bfs(adj, starts, np.concatenate([s.inner_unb for s in slices]))
    if nodes is None:
        return None
    return [(int(owner[u]), int(u - offs[owner[u]])) for u in nodes]


def _lazy_inner_chain(sc: _Scene, slices, inner):
    """The chain of :func:`_inner_chain` found breadth first from the start,
    building a slice's inner free space (``inner(slice)``) only when the
    search reaches its interval: the same graph, so a shortest chain of it.

    ``slices`` is the whole partition in order round the circle (their inner
    free spaces computed or not).  Returns a list of (interval index,
    component index), or None.
    """
    count = len(slices)
    for s in slices:
        if s.holds_start():
            inner(s)
    prev = {node: None for node in _inner_starts(sc, slices)}
    queue = deque(prev)
    while queue:
        node = queue.popleft()
        i, c = node
        if slices[i].inner_unb[c]:
            chain = [node]
            while prev[chain[-1]] is not None:
                chain.append(prev[chain[-1]])
            return chain[::-1]
        for j in ((i + 1) % count, (i - 1) % count):
            if j == i:
                continue
            there = inner(slices[j])
            if j == (i + 1) % count:
                u, v = _pair_links(slices[i], there, "inner", strict=True)
                nxt = v[u == c]
            else:
                u, v = _pair_links(there, slices[i], "inner", strict=True)
                nxt = u[v == c]
            for d in nxt.tolist():
                if (j, d) not in prev:
                    prev[(j, d)] = node
                    queue.append((j, d))
    return None


def _triangle_graph(tris):
    """Adjacency of triangles sharing an edge, and the midpoints of those edges.

    Edges are keyed by their two end points (in either order); an edge of
    exactly two triangles links them, in the order the edges first occur
    (triangle by triangle), and each list of neighbours in that order.
    """
    import shapely

    xy = shapely.get_coordinates(tris).reshape(len(tris), 4, 2)[:, :3]
    ends = np.stack([xy, np.roll(xy, -1, axis=1)], axis=2).reshape(-1, 2, 2)  # (3t, 2, 2)
    swap = (ends[:, 0, 0] > ends[:, 1, 0]) | ((ends[:, 0, 0] == ends[:, 1, 0])
                                              & (ends[:, 0, 1] > ends[:, 1, 1]))
    key = np.where(swap[:, None, None], ends[:, ::-1], ends).reshape(-1, 4)
    occ = np.lexsort(key.T[::-1])                 # equal keys together, in order of occurrence
    new = np.r_[True, (key[occ[1:]] != key[occ[:-1]]).any(1)]
    start = np.flatnonzero(new)
    count = np.diff(np.r_[start, len(occ)])
    pairs = start[count == 2]
    pairs = pairs[np.argsort(occ[pairs], kind="stable")]   # by first occurrence
    ta, tb = occ[pairs] // 3, occ[pairs + 1] // 3
    mid = (ends[occ[pairs], 0] + ends[occ[pairs], 1]) / 2
    adj = [[] for _ in range(len(tris))]
    mids = {}
    for a, b, m in zip(ta.tolist(), tb.tolist(), mid):
        mids[(a, b)] = mids[(b, a)] = m
        adj[a].append(b)
        adj[b].append(a)
    return adj, mids


def _route(poly, p: np.ndarray, q: np.ndarray):
    """A polyline from p to q inside the polygon (through a triangulation)."""
    import shapely

    if np.allclose(p, q):
        return [p]
    if shapely.covers(poly, shapely.LineString([p, q])):
        return [p, q]
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(poly))
    if len(tris) == 0:
        return None
    tp = shapely.intersects(tris, shapely.Point(*p))
    tq = shapely.intersects(tris, shapely.Point(*q))
    if not tp.any() or not tq.any():
        return None
    adj, mids = _triangle_graph(tris)
    hops = _bfs(adj, np.flatnonzero(tp).tolist(), tq)
    if hops is None:
        return None
    return [p] + [mids[(a, b)] for a, b in zip(hops[:-1], hops[1:])] + [q]


def _straight_candidates(A: Shape, P: np.ndarray, r: float):
    """Straight escape paths at theta = 0 through the widest angular gaps
    between the robots as seen from the object's centre."""
    c = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
    d = P - c
    dist = np.hypot(d[:, 0], d[:, 1])
    rho = float(np.hypot(*(A.exterior - c).T).max())
    far = float(dist.max()) + 2 * rho + r
    ang = np.sort(np.arctan2(d[:, 1], d[:, 0]))
    gaps = np.diff(np.r_[ang, ang[0] + 2 * np.pi])
    for i in np.argsort(-gaps)[:_STRAIGHT_TRIES]:
        mid = ang[i] + 0.5 * gaps[i]
        yield np.array([[0.0, 0.0, 0.0], [far * np.cos(mid), far * np.sin(mid), 0.0]])


def _translation_escapes(sc: _Scene):
    """Escapes by a turn in place at the start and a translation: for each
    orientation of :data:`_TURNS` where the start's free component is
    unbounded, its poses and the number of orientations computed so far
    (lazily, in that order)."""
    import shapely

    mu = _TRANSLATION_MU * sc.L
    grown = sc.geom_high.buffer(_circumscribing(sc.r + mu, _QUAD_SEGS_IN),
                                quad_segs=_QUAD_SEGS_IN)
    for count, turn in enumerate(_TURNS, 1):
        theta = turn * 2 * np.pi / sc.N0
        free = sc.free(grown, theta)
        if not len(free.parts):
            continue
        k = int(np.argmin(shapely.distance(free.parts, shapely.Point(*sc.t0))))
        if not free.unbounded[k]:
            continue
        pts = _waypoints(sc, [_Slice(0, 0, theta, theta, inner=free)], [(0, k)], None, theta)
        if pts is not None:
            yield _to_poses(sc, pts, mu), count


def _interior_point(geom, rng):
    """A point inside ``geom``: random (rejection in the bounding box) with an
    rng, else (or when rejection fails) GEOS's point on surface."""
    import shapely

    if rng is not None:
        x0, y0, x1, y1 = geom.bounds
        for _ in range(_INTERIOR_TRIES):
            xy = rng.uniform([x0, y0], [x1, y1], size=(_INTERIOR_BATCH, 2))
            ok = shapely.contains_xy(geom, xy[:, 0], xy[:, 1])
            if ok.any():
                return xy[int(np.argmax(ok))]
    return np.asarray(shapely.get_coordinates(shapely.point_on_surface(geom))[0])


def _entry(sc: _Scene, comp):
    """The first waypoints: the start, and a point inside ``comp`` near it
    when the start is not inside (None: no way in)."""
    import shapely

    cur = sc.t0.copy()
    if shapely.contains_xy(comp, *cur):
        return [cur]
    near = shapely.get_coordinates(shapely.shortest_line(shapely.Point(*cur), comp))[1]
    rad = max(_ENTRY_STEP * sc.L, 2 * float(np.hypot(*(near - cur))))
    zone = shapely.intersection(comp, shapely.Point(*near).buffer(rad, quad_segs=4))
    if zone.is_empty:
        return None
    return [cur, _interior_point(zone, None)]


def _waypoints(sc: _Scene, slices, chain, rng, turn: float = 0.0):
    """Translations and orientations ``[(t, theta), ...]`` along a chain of
    inner components (internal frame), or None; with ``turn``, the object
    first turns in place at the start to that orientation (the first
    component's)."""
    import shapely

    i0, c0 = chain[0]
    entry = _entry(sc, slices[i0].inner[c0])
    if entry is None:
        return None
    pts = [(entry[0], 0.0)] if turn else []
    pts.extend((p, turn) for p in entry)
    cur, theta = entry[-1], turn
    for (i, c), (j, d) in zip(chain[:-1], chain[1:]):
        here = slices[i].inner[c]
        ov = shapely.intersection(here, slices[j].inner[d])
        if ov.is_empty:
            return None
        w = _interior_point(ov, rng)
        route = _route(here, cur, w)
        if route is None:
            return None
        pts.extend((p, theta) for p in route[1:])
        # rotate at w to the boundary angle shared by intervals i and j
        beta = slices[i].b if (i + 1) % len(slices) == j else slices[i].a
        theta = theta + (beta - theta + np.pi) % (2 * np.pi) - np.pi
        pts.append((w.copy(), theta))
        cur = w
    route = _route(slices[chain[-1][0]].inner[chain[-1][1]], cur, sc.corner)
    if route is None:
        return None
    pts.extend((p, theta) for p in route[1:])
    return pts


def _to_poses(sc: _Scene, pts, mu: float) -> np.ndarray:
    """Poses (given coordinates) from waypoints, rotations subdivided so that
    the linear interpolation of the given-coordinate pose stays within ``mu``
    of the intended rotation about ``ref``."""
    refn = float(np.hypot(*sc.ref))
    dmax = _MAX_TURN if refn == 0 else min(_MAX_TURN, np.sqrt(2 * mu / refn))
    T, TH = [pts[0][0]], [pts[0][1]]
    for (p, th) in pts[1:]:
        th0 = TH[-1]
        k = max(1, int(np.ceil(abs(th - th0) / dmax)))
        T.extend([p] * k)
        TH.extend(th0 + (th - th0) * s / k for s in range(1, k))
        TH.append(th)
    out = sc.to_given(np.asarray(T), np.asarray(TH))
    out[0] = 0.0
    return out


def _build_path(sc: _Scene, slices, chain, rng, mu=None):
    """Poses (given coordinates) along a chain of inner components, or None."""
    pts = _waypoints(sc, slices, chain, rng)
    if pts is None:
        return None
    if mu is None:
        mu = sc.mu_in(max(s.level for s in slices))
    return _to_poses(sc, pts, mu)


# ============================================================================ verify


def _check_start(A: Shape, P: np.ndarray, r: float, margin: float) -> None:
    """Raise when a robot overlaps the object at the start pose."""
    if not len(P):
        return
    low, who = _min_clearances(A, P, r, np.zeros((1, 3)))
    if low[0] < -margin:
        i = int(who[0])
        raise InvalidParameterError(
            f"robots: robot {i} at ({P[i, 0]:.6g}, {P[i, 1]:.6g}) overlaps the object "
            f"at the start pose by {-low[0]:.6g} (radius {r:.6g}); the start must be free")


def _direct_escape(A: Shape, P: np.ndarray, r: float, judge: _Judge) -> _Outcome | None:
    """The cheap escapes: already separated, or a straight translation."""
    ident = np.zeros((1, 3))
    if _exits(A, P, r, ident[0], judge.margin):
        chk = judge.check(ident, _SAMPLES_SEPARATED)
        return _Outcome("escapes", "separated",
                        "the object is already separated from the robots by a line",
                        path=ident, check=chk)
    for path in _straight_candidates(A, P, r):
        chk = judge.check(path, _SAMPLES_STRAIGHT)
        if chk.ok:
            return _Outcome("escapes", "straight-escape",
                            f"escape by a straight translation, checked exactly (certified "
                            f"clearance >= {chk.bound:.3g})", path=path, check=chk)
    return None


def _routed_translation(sc: _Scene, judge: _Judge) -> tuple[_Outcome | None, bool]:
    """An escape by a turn in place at the start (none first) and a
    translation routed through the free space (or None), and whether a path
    was built (checked or not)."""
    built = 0
    for path, count in _translation_escapes(sc):
        built += 1
        chk = judge.check(path, _SAMPLES_TRANSLATION)
        if chk.ok:
            turn = float(np.degrees(path[-1, 2]))
            how = f"a turn of {turn:.3g} deg in place and " if turn else ""
            out = _Outcome("escapes", "translation-escape",
                           f"escape by {how}translation, path of {len(path)} poses checked "
                           f"exactly (certified clearance >= {chk.bound:.3g})", path=path,
                           check=chk, slices=count, intervals=1)
            return out, True
    return None, built > 0


def verify(shape, robots, radius, *, resolution: int = 32, max_slices: int = 6000, rng=0,
           progress=None, tolerance=None, obstacles=None) -> Verdict:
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
    max_slices : int
        Largest number of orientation slices computed before answering
        ``"unknown"`` (>= ``resolution``).
    rng : numpy.random.Generator, int or None
        Randomness for re-routing an escape path whose exact check failed
        (default 0: the same input gives the same verdict and path; None:
        fresh entropy).
    progress : callable, optional
        Called as ``progress(done, 1.0)`` after each refinement round, with
        ``done`` the fraction of the orientation circle that is decided
        (no longer refined, never falling), and ``progress(1.0, 1.0)`` at the
        verdict; for a progress bar (the verifier never prints).
    tolerance : Tolerance or float, optional
        Contact tolerance for the start pose and :func:`check_path`, and the
        proof's safety margin (``Tolerance.proof_margin``, at least 1e-11).
    obstacles : sequence of (m, 2) array_like, optional
        Static obstacles, configuration-space obstacles too: a proof holds
        with discs inside them, an escape is re-checked on the polygons
        (:func:`corral.barriers.verify`).

    Returns
    -------
    Verdict
        ``status`` ``"caged"``, ``"escapes"`` (with a checked ``path``) or
        ``"unknown"``; ``reason`` from :data:`VERDICT_REASONS`; truthy iff
        caged.

    Raises
    ------
    InvalidParameterError
        Bad robots, radius, resolution, max_slices, rng, progress or
        tolerance, or a robot that overlaps the object at the start pose (the
        message names it).
    InvalidShapeError
        A bad shape.

    Examples
    --------
    >>> rect = [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]
    >>> a = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    >>> v = verify(rect, np.c_[1.6 * np.cos(a), 1.6 * np.sin(a)], 0.0)
    >>> v.status, v.reason, bool(v)
    ('caged', 'caged-proof', True)
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> loose = np.c_[1.8 * np.cos(a), 1.8 * np.sin(a)]
    >>> v = verify(rect, loose, 0.0)
    >>> v.status, v.path[0].tolist(), bool(check_path(rect, loose, 0.0, v.path))
    ('escapes', [0.0, 0.0, 0.0], True)
    """
    if obstacles is not None and len(obstacles):
        from .barriers import verify as among_walls

        return among_walls(shape, robots, radius, obstacles=obstacles, resolution=resolution,
                           max_slices=max_slices, rng=rng, progress=progress,
                           tolerance=tolerance)
    t_start = time.perf_counter()
    A, P, r, tol, resolution, max_slices = _inputs(shape, robots, radius, tolerance, resolution,
                                                   max_slices)
    rng = as_rng(rng)
    if progress is not None and not callable(progress):
        raise InvalidParameterError(f"progress must be callable or None, got {progress!r}")
    outcome, _ = _judge_scene(A, P, r, tol, resolution, max_slices, rng, progress)
    if progress is not None:
        progress(1.0, 1.0)
    path = np.zeros((0, 3)) if outcome.path is None else np.array(outcome.path, dtype=np.float64)
    return Verdict(status=outcome.status, path=path, reason=outcome.reason,
                   detail=outcome.detail, slices=outcome.slices, intervals=outcome.intervals,
                   finest=outcome.finest, elapsed=time.perf_counter() - t_start,
                   check=outcome.check)


def _inputs(shape, robots, radius, tolerance, resolution, max_slices):
    """The validated scene of :func:`verify` and :func:`caged_region`."""
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    resolution = as_int(resolution, "resolution", low=4)
    max_slices = as_int(max_slices, "max_slices", low=resolution)
    if tol.proof_margin < _MIN_PROOF_MARGIN:
        raise InvalidParameterError(
            f"tolerance.proof_margin must be >= {_MIN_PROOF_MARGIN:g} (rounding could close a "
            f"passage), got {tol.proof_margin!r}")
    return A, P, r, tol, resolution, max_slices


def _judge_scene(A: Shape, P: np.ndarray, r: float, tol: Tolerance, resolution: int,
                 max_slices: int, rng, progress):
    """The verdict's outcome, and the slicer when one ran (None: a cheap escape).

    With many robots a thinned subset (:func:`_thinned`) is tried first, on
    a share of the slice budget: its proof is one for all the robots (each
    robot removed only adds free space), its escapes are checked against
    all of them (the judge holds every robot); anything else falls back to
    the whole set.
    """
    judge = _Judge(A, P, r, tol)
    _check_start(A, P, r, judge.margin)
    outcome = _direct_escape(A, P, r, judge)
    if outcome is not None:
        return outcome, None
    progress = _Rising(progress) if progress is not None else None
    spent = 0
    few = _thinned(A, P)
    if few is not None:
        # an escape by translation: the subset's, checked against every robot;
        # when it fails that check, the whole set's (none for the subset: none)
        few_scene = _scene_at(A, P[few], r, resolution, tol, _SLICE_VERTICES[0])[0]
        outcome, found = _routed_translation(few_scene, judge)
        if outcome is None and found:
            outcome, _ = _routed_translation(
                _scene_at(A, P, r, resolution, tol, _SLICE_VERTICES[0])[0], judge)
        if outcome is not None:
            return outcome, None
        budget = min(max_slices, _THIN_SLICES * resolution)
        outcome, slicer = _sliced(A, P[few], r, tol, resolution, budget, rng, progress, judge)
        if outcome.status != "unknown":
            if outcome.status == "caged":
                outcome = outcome._replace(detail=outcome.detail + (
                    f" (proven with {len(few)} of the {len(P)} robots: the others only "
                    "remove free space)"))
            return outcome, slicer
        spent = outcome.slices
    outcome, slicer = _sliced(A, P, r, tol, resolution, max_slices, rng, progress, judge,
                              translated=few is not None)
    return outcome._replace(slices=outcome.slices + spent), slicer


def _scene_at(A: Shape, P: np.ndarray, r: float, resolution: int, tol: Tolerance,
              vertices: int):
    """The scene of robots ``P`` with the certified outlines of ``vertices``,
    and whether both outlines are the object's own."""
    low = for_pipeline(A, "inner", vertices, tol)
    high = for_pipeline(A, "outer", vertices, tol)
    return _Scene(A, P, r, resolution, tol, low.shape, high.shape), low.exact and high.exact


def _sliced(A: Shape, P: np.ndarray, r: float, tol: Tolerance, resolution: int,
            max_slices: int, rng, progress, judge: _Judge, translated: bool = False):
    """The slicer's outcome for robots ``P`` (escapes checked by ``judge``);
    ``translated``: the translation escape at the first outlines was tried
    already (by the thinned attempt)."""
    slicer = None
    for k, vertices in enumerate(_SLICE_VERTICES):
        sc, exact = _scene_at(A, P, r, resolution, tol, vertices)
        if not (translated and k == 0):
            outcome, _ = _routed_translation(sc, judge)
            if outcome is not None:
                return outcome, None
        slicer = _Slicer(sc, judge, max_slices=max_slices, rng=rng, progress=progress)
        outcome = slicer.run()
        if outcome.status != "unknown" or exact:
            break  # decided, or nothing finer to try
    return outcome, slicer


def _thinned(A: Shape, P: np.ndarray) -> np.ndarray | None:
    """Indices of a thinned subset of many robots, or None.

    A greedy net in the given order: a robot is kept unless a kept one lies
    within ``_THIN_NET`` times the width of the object's hull.  Any subset
    is sound for a proof; this one is meant to keep the cage (gaps of a
    dense ring grow to about that distance), and is used only when it drops
    at least half of the robots.
    """
    if len(P) <= _THIN_ABOVE:
        return None
    from .width import width

    i, j, _ = close_pairs(P, _THIN_NET * float(width(A.exterior).value))
    first = np.r_[i, j]
    other = np.r_[j, i]
    order = np.argsort(first, kind="stable")
    other = other[order]
    starts = np.searchsorted(first[order], np.arange(len(P) + 1))
    covered = np.zeros(len(P), dtype=bool)
    keep = []
    for k in range(len(P)):
        if not covered[k]:
            keep.append(k)
            covered[other[starts[k]:starts[k + 1]]] = True
    if len(keep) > _THIN_KEEP * len(P):
        return None
    return np.asarray(keep)


class _Rising:
    """A progress callback that never reports less than it did (the thinned
    attempt and the full run each start from nothing)."""

    def __init__(self, progress):
        self.progress, self.done = progress, 0.0

    def __call__(self, done, total) -> None:
        self.done = max(self.done, float(done))
        self.progress(self.done, total)


# ============================================================================ the caged region


#: Reason codes of :class:`CagedRegion`: ``"caged-proof"`` (the region is the
#: proof's linked set) and, when there is no region, the verdict's own code
#: (one of :data:`VERDICT_REASONS`: the object escapes or is undecided).
REGION_REASONS = VERDICT_REASONS


class _RegionParts(NamedTuple):
    """What :meth:`CagedRegion.footprint` is built from (given coordinates)."""

    body: np.ndarray      #: (m, 2) the object's exterior about its reference point
    mids: np.ndarray      #: (k,) middle orientation of each interval
    eps: np.ndarray       #: (k,) the most an object point moves within the interval
    hulls: tuple          #: k (h, 2) arrays, the convex hulls of the translations
    margin: float         #: rounding allowance added to every buffer


@dataclass(frozen=True, eq=False)
class CagedRegion:
    """The result of :func:`caged_region`; truthy iff the object is proven caged.

    Attributes
    ----------
    caged : bool
        True when the robots are proven to cage the object; every other
        field describes the caged component only then (empty otherwise).
    reason : str
        A code from :data:`REGION_REASONS`: ``"caged-proof"``, or the
        verdict's code when the object is not proven caged.
    detail : str
        A sentence on the region (intervals, reach) or on the verdict.
    center : (2,) float array, read-only
        The object's reference point (the centre of its bounding box) in the
        given coordinates: translations are where this point goes.
    intervals : (k, 2) float array, read-only
        Orientation intervals ``[a, b]`` (radians, midpoints in
        ``(-pi, pi]``) that hold a placement of the caged component.
    translations : tuple of shapely geometries
        For each interval, the positions of :attr:`center` that the caged
        component may take at orientations of the interval (an outer bound).
    max_translation : float
        Largest distance of a position in :attr:`translations` from
        :attr:`center` (an upper bound of the object's free play).
    max_rotation : float
        Largest ``|theta|`` (radians, the short way) of an interval, ``pi``
        when the component may turn half-way round or more.
    slices : int
        Orientation slices the verifier computed.
    """

    caged: bool
    reason: str
    detail: str
    center: np.ndarray
    intervals: np.ndarray
    translations: tuple = field(repr=False)
    max_translation: float
    max_rotation: float
    slices: int
    _parts: _RegionParts | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        freeze(self)

    def __bool__(self) -> bool:
        return bool(self.caged)

    def footprint(self):
        """A region holding the object at every placement of the caged component.

        For the interval ``[theta_m - delta, theta_m + delta]`` with
        translations ``T``, a placement ``(t, theta)`` puts the object point
        ``p`` at ``t + R(theta)(p - c)`` (``c`` the reference point).  Since
        ``|R(theta) v - R(theta_m) v| = 2 |v| sin(|theta - theta_m| / 2) <=
        eps = 2 rho sin(delta / 2)`` (``rho`` the object's largest distance
        from ``c``), that point lies within ``eps`` of ``t + R(theta_m)(p -
        c)``, a point of ``T (+) A_m`` with ``A_m = R(theta_m)(A - c)``.  And
        ``T (+) A_m`` lies inside ``K (+) A_m`` for the convex hull ``K`` of
        ``T``, which is exactly ``(boundary(A_m) (+) K) U (A_m + k)`` for any
        ``k`` of ``K`` (if ``x - K``, a connected set, meets ``A_m`` it meets
        its boundary or lies inside it), with holes filled (a superset): the
        union of the convex hulls of every edge swept over ``K``'s vertices,
        and the object at one vertex.  That set is buffered by ``eps`` plus a
        rounding allowance, with polygonal arcs that circumscribe the true
        ones.  The union over the intervals holds every placement of the
        caged component, since :attr:`translations` do.

        Returns
        -------
        shapely geometry
            In the given coordinates; empty when not caged.  Computed on
            first call and kept.
        """
        import shapely

        if self._parts is None:
            return shapely.Polygon()
        cached = self.__dict__.get("_footprint")
        if cached is None:
            cached = _footprint_union(self._parts, self.center)
            object.__setattr__(self, "_footprint", cached)
        return cached

    def to_dict(self) -> dict:
        """Plain-JSON form (the translations as WKT)."""
        return {
            "caged": bool(self.caged),
            "reason": self.reason,
            "detail": self.detail,
            "center": self.center.tolist(),
            "intervals": self.intervals.tolist(),
            "translations": [g.wkt for g in self.translations],
            "max_translation": float(self.max_translation),
            "max_rotation": float(self.max_rotation),
            "slices": int(self.slices),
        }


def _swept(body: np.ndarray, theta: float, hull: np.ndarray):
    """``K (+) R(theta) body`` for the convex polygon ``K`` with vertices
    ``hull``: the hulls of every edge swept over ``K`` and the body at one
    vertex."""
    import shapely

    c, s = np.cos(theta), np.sin(theta)
    X = body @ np.array([[c, s], [-s, c]])
    a, b = X, np.roll(X, -1, axis=0)
    ends = np.concatenate([a[:, None, :] + hull[None], b[:, None, :] + hull[None]], axis=1)
    sweeps = shapely.convex_hull(shapely.multipoints(ends))
    at_vertex = shapely.Polygon(X + hull[0])
    return shapely.union_all(np.concatenate([sweeps, [at_vertex]]))


def _footprint_union(parts: _RegionParts, center: np.ndarray):
    """The footprint of :meth:`CagedRegion.footprint`, in given coordinates."""
    import shapely

    pieces = []
    for theta, eps, hull in zip(parts.mids, parts.eps, parts.hulls):
        grow = _circumscribing(float(eps) + parts.margin, _QUAD_SEGS)
        pieces.append(_swept(parts.body, float(theta), hull).buffer(grow, quad_segs=_QUAD_SEGS))
    return shapely.union_all(np.array(pieces, dtype=object))


def _wrapped_extent(a: float, b: float) -> float:
    """Largest ``|theta|`` (wrapped to ``[-pi, pi]``) over ``[a, b]``."""
    if b - a >= np.pi or a <= -np.pi or b >= np.pi:
        return float(np.pi)
    return float(max(abs(a), abs(b)))


def _region(A: Shape, sc: _Scene, slices, reach: _Reach, computed: int,
            intervals: int) -> CagedRegion:
    """The caged region from the proof's linked set (``slices``: those of the
    proof, of a partition of ``intervals`` orientation intervals)."""
    import shapely

    rows, trans, hulls, eps = [], [], [], []
    for i, s in enumerate(slices):
        linked = reach.linked[reach.offs[i]:reach.offs[i + 1]]
        if not linked.any():
            continue
        a, b = s.a, s.b
        if 0.5 * (a + b) > np.pi:
            a, b = a - 2 * np.pi, b - 2 * np.pi
        T = shapely.transform(shapely.union_all(s.outer[linked]), lambda xy: xy + sc.shift)
        rows.append((a, b))
        trans.append(T)
        hulls.append(shapely.get_coordinates(shapely.convex_hull(T))[:-1])
        eps.append(sc.eps(s.level))
    order = np.argsort([a for a, _ in rows])
    rows = np.array(rows, dtype=np.float64)[order]
    trans = tuple(trans[k] for k in order)
    hulls = tuple(hulls[k] for k in order)
    pts = np.concatenate(hulls)
    reach_t = float(np.hypot(*(pts - sc.ref).T).max())
    turn = max(_wrapped_extent(a, b) for a, b in rows)
    parts = _RegionParts(sc.body - sc.ref, 0.5 * rows.sum(1), np.array(eps)[order], hulls,
                         2 * sc.mu_out)
    return CagedRegion(
        caged=True, reason="caged-proof",
        detail=(f"caged: the component of the start spans {len(rows)} of {intervals} "
                f"orientation intervals, translations within {reach_t:.6g} and rotations "
                f"within {turn:.6g} rad of the start (outer bounds)"),
        center=sc.ref.copy(), intervals=rows, translations=trans, max_translation=reach_t,
        max_rotation=turn, slices=computed, _parts=parts)


def caged_region(shape, robots, radius, *, resolution: int = 32, max_slices: int = 6000,
                 tolerance=None) -> CagedRegion:
    """The certified outer bound of the object's caged component.

    When :func:`verify` proves the robots cage the object, the proof's
    outer approximation (the free translations of every orientation interval
    that the start's linked set holds) contains every placement the object
    can reach from the start: each slice's outer free region contains the
    true free translations at every orientation of its interval, and a
    motion from the start that crosses the angle shared by two intervals
    lies in linked components of both.  Those regions, per interval, are
    :attr:`CagedRegion.translations`; :meth:`CagedRegion.footprint` turns
    them into a region of the plane that holds the object at every such
    placement.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A`` (holes allowed), at the identity pose (the start).
    robots : (n, 2) array_like
        Robot centers.
    radius : float
        Common robot radius ``r >= 0``.
    resolution : int
        Orientation intervals of the first pass (``>= 4``); a finer start
        gives a tighter region (the region widens by the largest move of an
        object point within an interval).
    max_slices : int
        Slice budget, as in :func:`verify`.
    tolerance : Tolerance or float, optional
        As in :func:`verify`.

    Returns
    -------
    CagedRegion
        Truthy iff caged; falsy with the verdict's reason otherwise.

    Raises
    ------
    InvalidParameterError
        As :func:`verify`.

    Examples
    --------
    >>> square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> region = caged_region(square, 1.6 * np.c_[np.cos(a), np.sin(a)], 0.1)
    >>> bool(region), region.reason, 0.5 <= region.max_translation < 1.0
    (True, 'caged-proof', True)
    >>> import shapely
    >>> bool(region.footprint().covers(shapely.Polygon(square)))
    True
    """
    A, P, r, tol, resolution, max_slices = _inputs(shape, robots, radius, tolerance, resolution,
                                                   max_slices)
    outcome, slicer = _judge_scene(A, P, r, tol, resolution, max_slices, as_rng(0), None)
    if slicer is None or slicer.proof is None:
        return CagedRegion(caged=False, reason=outcome.reason,
                           detail=f"no caged region: {outcome.detail}",
                           center=0.5 * (A.exterior.min(0) + A.exterior.max(0)),
                           intervals=np.zeros((0, 2)), translations=(), max_translation=np.inf,
                           max_rotation=np.inf, slices=outcome.slices)
    slices, reach = slicer.proof
    return _region(A, slicer.sc, slices, reach, slicer.computed, len(slicer.active))
