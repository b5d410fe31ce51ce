"""Capturing discs and the wall slide for cages closed by walls.

The rule and its proof are in :mod:`corral.barriers` ("Capturing discs with
walls", "Sliding along a wall"); this module computes them.

:func:`capturing_discs` reads the rows of the disc guarantee of
:mod:`corral.discs` (``_frame``, ``_constraints``: rules b, c, d, o, e for
fixed centers, every coefficient ``>= 0``) for the cycle of robots and wall
discs, with the radii of the wall discs fixed at 0, and takes the largest
common robot radius they allow itself: the public uniform discs cannot take
a per-disc cap of 0, and their rule d would refuse the collinear wall discs
of a straight wall.  :func:`plan_slide` carries such a cage along one
straight wall.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ._checks import as_bool, as_radius, as_robots
from .discs import CapturingDiscs
from .errors import InfeasibleError, InvalidParameterError

__all__ = ["WallDiscs", "capturing_discs", "plan_slide", "slide_captures"]

# relative shrink of the largest radius the rows allow, before it is certified
_HAIR = 1e-9
# bisection of the radius of discs moved out along the bisectors: at most this many
# rounds, stopping at this relative precision (at least this fraction of W + 2r)
_ROUNDS = 48
_PRECISION, _FLOOR = 1e-7, 1e-6
# a wall disc's center this fraction of r short of r from the free space is a rounding hair
_DEEP = 1e-12
# two subsets are the same when their vertices agree within this fraction of the size
_SAME = 1e-9


@dataclass(frozen=True, eq=False)
class WallDiscs(CapturingDiscs):
    """Capturing discs of a cage closed by robots and walls (:func:`capturing_discs`).

    Every choice of robot centers inside the discs, together with the fixed
    wall discs, passes :func:`corral.check_capture` in the recorded cycle
    order, and no robot inside its disc overlaps an obstacle, the object or
    another robot.  ``bool(discs)`` is always true.  Arrays are read-only.

    Attributes
    ----------
    centers : (n, 2) float array
        Disc centers of the robots (world coordinates), in the order given.
    radii : (n,) float array
        Disc radii (``>= 0``).
    robots : (n, 2) float array
        The robots the discs were built from.
    radius : float
        The robot radius ``r`` (also the radius of the wall discs).
    subset : (k, 2) float array
        The convex subset ``B`` (world coordinates).
    shape : Shape
        The object at its pose (world coordinates).
    width : float
        ``W``, the width of ``B``.
    walls : (m, 2) float array
        Centers of the wall discs of the cycle (inside the obstacles; they
        never move: radius 0 as capturing discs).
    cycle : (n' + m,) int array
        The cycle, counter-clockwise, as indices into ``[centers; walls]``
        (robot ``i`` is ``i``, wall disc ``j`` is ``n + j``).  Robots left
        out of it (inside the hull of the cycle) have radius 0.
    obstacles : tuple of (k, 2) float arrays
        The obstacles, world coordinates.
    pose : (3,) float array
        The object's pose among them.
    maximal : bool
        Always False (uniform discs).
    strategy, clearance
        As for :class:`corral.CapturingDiscs` (from a Formation), else None.
    """

    shape: object = field(default=None, repr=False)
    walls: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    cycle: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    obstacles: tuple = field(default=(), repr=False)
    pose: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def full_cycle(self, positions) -> np.ndarray:
        """The cycle's centers for robot centers ``positions`` (n, 2) or (k, n, 2):
        the robots there and the wall discs fixed, in cycle order."""
        P = np.asarray(positions, dtype=np.float64)
        if P.shape[-2:] != self.centers.shape or P.ndim not in (2, 3):
            raise InvalidParameterError(
                f"positions must have shape ({len(self.centers)}, 2) or "
                f"(k, {len(self.centers)}, 2), got {P.shape}")
        W = np.broadcast_to(self.walls, P.shape[:-2] + self.walls.shape)
        return np.concatenate([P, W], axis=-2)[..., self.cycle, :]

    def captures(self, positions, tolerance=None):
        """:func:`corral.check_capture` of the cycle (robots at ``positions``,
        the wall discs fixed), in cycle order: a bool, or (k,) bools."""
        from .capture import check_capture_batch

        X = self.full_cycle(positions)
        out = check_capture_batch(self.shape, X.reshape(-1, *X.shape[-2:]), self.radius,
                                  subset=self.subset, tolerance=tolerance, order="given")
        return bool(out[0]) if X.ndim == 2 else out

    def to_dict(self) -> dict:
        """Plain-JSON form (with the walls, the cycle, the obstacles and the pose)."""
        return {**super().to_dict(), "shape": self.shape.to_dict(),
                "walls": self.walls.tolist(), "cycle": self.cycle.tolist(),
                "obstacles": [np.asarray(o).tolist() for o in self.obstacles],
                "pose": self.pose.tolist()}


# ----------------------------------------------------------------------------- discs


def _allowed_rows(R, mobile: np.ndarray) -> np.ndarray:
    """The largest common robot radius each row of ``R`` allows when the wall
    discs keep radius 0: ``b / (sum of the robots' coefficients)``; a row with
    no robot among its discs is fixed, checked by the capture of the centers
    (inf); a row whose robot coefficients are 0 holds or fails as ``0 <= b``."""
    used = R.idx >= 0
    part = used & mobile[np.maximum(R.idx, 0)]
    s = np.where(part, R.coef, 0.0).sum(1)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(s > 0, R.b / np.where(s > 0, s, 1.0), np.where(R.b >= 0, np.inf, -np.inf))
    return np.where(part.any(1), a, np.inf)


class _Cycle:
    """The cycle of robots and wall discs, counter-clockwise, and what bounds
    its robots' common disc radius besides the rows: the obstacles and the
    robots left out of the cycle."""

    def __init__(self, A, X, mobile, extra, r, union, F):
        self.A, self.X, self.mobile, self.extra, self.r = A, X, mobile, extra, r
        self.union, self.F = union, F
        self.contact = F.tol.disc_contact * F.D

    def allowance(self, C: np.ndarray) -> float:
        """The largest common radius of the robots' discs about C (the cycle's
        centers, world coordinates; walls as in ``X``)."""
        import shapely

        from .discs import _OPTION_TWO_BLOCKS, _constraints

        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            cons = _constraints(self.F, np.ascontiguousarray(C - self.F.origin))
            n = len(C)
            common = _allowed_rows(cons.common, self.mobile)
            one = np.full(n, np.inf)
            np.minimum.at(one, cons.one_owner, _allowed_rows(cons.one, self.mobile))
            two = np.full(n, -np.inf)
            if len(cons.two_gaps):
                two[cons.two_gaps] = _allowed_rows(cons.two, self.mobile).reshape(
                    -1, _OPTION_TWO_BLOCKS).min(1)
        t = min(float(common.min(initial=np.inf)), float(np.maximum(one, two).min()))
        M = C[self.mobile]
        walls = shapely.distance(self.union, shapely.points(M)) - self.r - self.contact
        t = min(t, float(walls.min(initial=np.inf)))
        if len(self.extra):
            d = np.hypot(*(M[:, None] - self.extra[None]).transpose(2, 0, 1))
            t = min(t, float((d - 2 * self.r - self.contact).min()))
        return -np.inf if np.isnan(t) else t

    def moved(self, t: float) -> np.ndarray:
        """The centers with every robot moved out by ``t`` along its bisector."""
        from .discs import _bisectors

        u = _bisectors(self.X)
        return self.X + t * u * self.mobile[:, None]


def _largest(cyc: _Cycle) -> tuple[np.ndarray, float]:
    """Disc centers and the common robot radius: discs about the robots, or
    (Sudsang's uniform discs) touching them from outside, whichever is larger."""
    best_C, best_t = cyc.X, cyc.allowance(cyc.X)
    D = cyc.F.D
    lo, hi = 0.0, 0.5 * D  # the gap rows keep every common radius below (W + 2r) / 2
    if cyc.allowance(cyc.moved(hi)) >= hi:
        lo = hi
    for _ in range(_ROUNDS):
        if hi - lo <= _PRECISION * max(lo, _FLOOR * D):
            break
        mid = 0.5 * (lo + hi)
        if cyc.allowance(cyc.moved(mid)) >= mid:
            lo = mid
        else:
            hi = mid
    if lo > best_t:
        best_C, best_t = cyc.moved(lo), lo
    return best_C, best_t


def capturing_discs(shape, robots, radius, *, obstacles, pose=None, subset=None,
                    maximal: bool = False, tolerance=None) -> WallDiscs:
    """Independent capturing discs of robots that capture an object together with walls.

    See :mod:`corral.barriers` ("Capturing discs with walls") for the rule
    and its proof: the wall discs of the cycle are robots with discs of
    radius 0, the guarantee of :mod:`corral.discs` holds for every part of
    the cycle that a robot takes part in, and every disc keeps its robot
    clear of the obstacles.

    Parameters
    ----------
    shape : array_like, shapely.Polygon or Shape
        The object in its own coordinates (placed at ``pose``).
    robots : (n, 2) array_like or Formation
        Robot centers, world coordinates (any order); a Formation (e.g. of
        :func:`corral.formation` with ``obstacles``) also gives its subset,
        strategy and clearance.
    radius : float
        Robot radius ``r``.
    obstacles : sequence of (m, 2) array_like or shapely polygons
        Static obstacles, world coordinates.
    pose : (3,) array_like, optional
        The object's pose among them (default ``(0, 0, 0)``: ``shape`` is in
        world coordinates).
    subset : (k, 2) array_like, optional
        Convex subset ``B``, in the object's own coordinates (a Formation's
        subset is already in world coordinates).
    maximal : bool
        Must be False: only uniform discs exist with walls.
    tolerance : Tolerance or float, optional

    Returns
    -------
    WallDiscs

    Raises
    ------
    InfeasibleError
        The robots and walls do not capture the object.
    InvalidParameterError
        A bad argument (the message names it), a robot or the object
        overlapping an obstacle, or ``maximal=True``.

    Examples
    --------
    >>> floor = [[-1, -1], [3, -1], [3, 0], [-1, 0]]
    >>> side = [[-1, -1], [0, -1], [0, 3], [-1, 3]]
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> d = capturing_discs(sq, [[1.55, 1.0], [1.0, 1.55]], 0.1, obstacles=[floor, side],
    ...                     pose=(0.05, 0.05, 0.0))
    >>> len(d.walls) > 0, d.min_radius > 0.01, bool(d.captures(d.centers))
    (True, True, True)
    """
    import shapely

    from ._geometry import signed_area
    from .barriers import _judge, _polygons
    from .capture import check_capture
    from .discs import _frame
    from .formation import Formation
    from .shapes import as_pose, as_shape, transform_points
    from .tolerance import as_tolerance

    if as_bool(maximal, "maximal"):
        raise InvalidParameterError("maximal must be False with obstacles: only uniform discs "
                                    "are computed for a cage closed by walls")
    q = as_pose((0.0, 0.0, 0.0) if pose is None else pose)
    A = as_shape(shape).moved(q)
    source = robots if isinstance(robots, Formation) else None
    P = as_robots(source.robots if source is not None else robots)
    if subset is not None:
        B = transform_points(np.asarray(subset, dtype=np.float64), q)
    else:
        B = None if source is None else np.asarray(source.subset, dtype=np.float64)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    polys = _polygons(obstacles)
    if not polys:
        raise InvalidParameterError("obstacles must hold at least one polygon "
                                    "(without walls use corral.capturing_discs)")
    res, X = _judge(A, P, r, polys, B, tol)
    if not res:
        raise InfeasibleError("the robots and walls do not capture the object "
                              f"({res.reason}: {res.detail})")
    n = len(P)
    kind = np.array([int(np.flatnonzero((P == x).all(1))[0]) if (P == x).all(1).any() else -1
                     for x in X], dtype=np.int64)
    walls = X[kind < 0]
    cycle = np.where(kind >= 0, kind, n + np.cumsum(kind < 0) - 1)
    if signed_area(X) < 0:
        X, kind, cycle = X[::-1], kind[::-1], cycle[::-1]
    cap = check_capture(A, X, r, subset=B, tolerance=tol, order="given")
    if not cap:  # pragma: no cover - the cycle was judged so
        raise InfeasibleError(f"the cycle of robots and walls does not capture ({cap.reason})")
    mobile = kind >= 0
    extra = P[np.setdiff1d(np.arange(n), kind[mobile])]
    cyc = _Cycle(A, np.ascontiguousarray(X), mobile, extra, r, shapely.union_all(polys),
                 _frame(A, cap, r, tol))
    C, t = _largest(cyc)
    rho = max(t * (1 - _HAIR), 0.0)
    if rho == 0.0 or not check_capture(A, C, r, subset=B, tolerance=tol, order="given"):
        C, rho = X, max(cyc.allowance(X) * (1 - _HAIR), 0.0)
    centers, radii = P.copy(), np.zeros(n)
    centers[kind[mobile]] = C[mobile]
    radii[kind[mobile]] = rho
    return WallDiscs(centers=centers, radii=radii, robots=P, radius=r,
                     subset=np.asarray(cap.subset, dtype=np.float64), shape=A,
                     width=float(cap.width), walls=np.ascontiguousarray(walls),
                     cycle=np.ascontiguousarray(cycle), obstacles=tuple(
                         np.asarray(g.exterior.coords)[:-1] for g in polys),
                     pose=q, strategy=None if source is None else source.strategy,
                     clearance=None if source is None else float(source.clearance))


# ----------------------------------------------------------------------------- slide


def _swept_clear(union, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of the segments a[i] -> b[i] (k, 2) to ``union``: (k,)."""
    import shapely

    segs = shapely.linestrings(np.stack([a, b], 1))
    return shapely.distance(union, segs)


def _walls_inside(union, walls: np.ndarray, delta: np.ndarray, r: float) -> np.ndarray:
    """Which wall discs stay inside ``union`` while their centers move by
    ``delta``: the swept segment inside it, ``r`` or more from its boundary."""
    import shapely

    segs = shapely.linestrings(np.stack([walls, walls + delta], 1))
    deep = shapely.distance(union.boundary, segs) >= r * (1 - _DEEP)
    return deep & shapely.contains(union, segs)


def _object_swept(A, delta: np.ndarray):
    """The region the polygon ``A`` (world) sweeps under the translation ``delta``."""
    import shapely

    X = A.exterior
    Y = np.roll(X, -1, axis=0)
    quads = [shapely.Polygon(np.array([p, q, q + delta, p + delta])).convex_hull
             for p, q in zip(X, Y)]
    return shapely.union_all([A.geometry, shapely.Polygon(X + delta), *quads])


def _step_failure(plan, tol):
    """The first ICD set (index, why) at which the capture with the walls fails,
    checked at the set's pose with the robots at both ends of its step, by
    :func:`corral.check_capture` with the plan's obstacles; or None."""
    from .barriers import check_capture as with_walls

    obstacles = list(plan.obstacles)
    for k in range(plan.steps):
        q = plan.set_pose(k)
        A = plan.shape.moved(q)
        for P in plan._waypoints(np.array([k, k + 1])):
            res = with_walls(A, P, plan.radius, obstacles=obstacles,
                             subset=_moved_points(plan.subset, q), tolerance=tol)
            if not res:
                return k, f"{res.reason}: {res.detail}"
    return None


def _moved_points(X, q):
    from .shapes import transform_points

    return transform_points(np.asarray(X, dtype=np.float64), q)


def _own_subset(A0, sub: np.ndarray) -> np.ndarray:
    """The subset in the object's own coordinates: the default subset of ``A0``
    itself when ``sub`` is that one moved back (rounding would put it a hair
    outside the object), else ``sub``."""
    from .capture import resolve_subset

    own = np.asarray(resolve_subset(A0.filled, None), dtype=np.float64)
    size = max(1.0, float(np.abs(A0.exterior).max()))
    if own.shape == sub.shape:
        gap = np.hypot(*(own[:, None] - sub[None]).transpose(2, 0, 1)).min(0)
        if gap.max() <= _SAME * size:  # the same vertices (maybe from another one)
            return own
    return sub


def slide_captures(plan, k: int, rng, tol) -> bool:
    """:meth:`corral.TransportPlan.validate`'s capture check of a slide: ``k``
    random robot choices inside the discs (half on their boundaries) and the
    centers pass :func:`corral.check_capture` in the cycle with the fixed wall
    discs; every wall disc stays inside the obstacles along the path; and the
    robots at every step boundary capture with the walls at every set's pose
    (:func:`corral.check_capture` with ``obstacles``)."""
    import shapely

    from .capture import check_capture_batch

    P = plan._disc_choices(k, rng)
    W = np.broadcast_to(plan.walls, (len(P), *plan.walls.shape))
    X = np.concatenate([P, W], axis=1)[:, plan.wall_cycle]
    if not check_capture_batch(plan.shape, X, plan.radius, subset=plan.subset, tolerance=tol,
                               order="given").all():
        return False
    union = shapely.union_all([shapely.Polygon(o) for o in plan.obstacles])
    for a, b in zip(plan.path[:-1], plan.path[1:]):
        if a[2] != b[2]:
            return False  # a slide never turns
        w = _moved_points(plan.walls, a)
        if not _walls_inside(union, w, b[:2] - a[:2], plan.radius).all():
            return False
    return _step_failure(plan, tol) is None


def plan_slide(shape, goal, radius, *, discs, n=None, start=(0.0, 0.0, 0.0), obstacles=(),
               speed: float = 1.0, subset=None, clearance: float = 0.0, tolerance=None,
               progress=None, jam_free=None):
    """Carry a cage closed by walls to ``goal`` by sliding along them.

    :func:`corral.plan_transport` calls this when ``discs`` is a
    :class:`WallDiscs`.  The object translates from ``start`` (the pose the
    discs were built at) to ``goal`` on a straight segment; the robots' discs
    and the wall discs of the cycle move with it (see :mod:`corral.barriers`,
    "Sliding along a wall").  Checked before the plan is returned: every
    wall disc stays inside the obstacles over the whole translation (so the
    goal lies along a straight wall, or a corridor, and the walls last
    that far; in a corner any translation fails this), the
    robots' discs grown by ``r`` and the object stay farther than
    ``clearance`` from the obstacles along their swept paths, and at every
    ICD set the robots at both ends of its step capture the object with the
    walls (:func:`corral.check_capture` with ``obstacles``).
    :meth:`corral.TransportPlan.validate` checks it all again.

    Parameters
    ----------
    shape, goal, radius, start, speed, clearance, tolerance, progress
        As for :func:`corral.plan_transport`.
    discs : WallDiscs
        The cage, from :func:`corral.capturing_discs` with ``obstacles``.
    n : int, optional
        Must match the robots of ``discs``.
    obstacles : sequence of (k, 2) polygons
        Default the obstacles of ``discs``.
    subset : None
        The discs carry their subset.
    jam_free : None or False
        Jam-free plans are not available with walls.

    Returns
    -------
    TransportPlan
        Falsy with reason ``"no-path"`` when a wall disc would leave the
        obstacles (the goal off the wall, past its end, out of a corner) or
        the cage footprint meet them, ``"discs-do-not-capture"``
        when a step fails the capture with the walls, ``"path-too-long"``
        beyond :data:`corral.transport.MAX_STEPS` sets.

    Raises
    ------
    InvalidParameterError
        ``goal`` turns (a cage closed by walls only translates), ``start``
        is not ``discs.pose``, or ``n``, ``subset``, ``jam_free``,
        ``shape``, ``radius`` disagree with the discs.

    Examples
    --------
    >>> import corral
    >>> wall = [[-3, -1], [8, -1], [8, 0], [-3, 0]]
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> f = corral.formation(sq, 0.1, obstacles=[wall], pose=(0, 0.05, 0))
    >>> d = corral.capturing_discs(sq, f, 0.1, obstacles=[wall], pose=(0, 0.05, 0))
    >>> plan = corral.plan_transport(sq, (2.0, 0.05, 0.0), 0.1, discs=d, start=(0, 0.05, 0))
    >>> bool(plan), bool(plan.validate())
    (True, True)
    """
    import time

    import shapely

    from . import transport as tp
    from ._checks import as_int, as_nonnegative, as_positive
    from .shapes import as_pose, as_shape, transform_points
    from .tolerance import as_tolerance

    clock = time.perf_counter()
    if not isinstance(discs, WallDiscs):
        raise InvalidParameterError(f"discs must be a WallDiscs, got {type(discs).__name__}")
    A0 = as_shape(shape)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    q_s, q_g = as_pose(start, name="start"), as_pose(goal, name="goal")
    speed = as_positive(speed, "speed")
    clearance = as_nonnegative(clearance, "clearance")
    if progress is not None and not callable(progress):
        raise InvalidParameterError(f"progress must be callable, got {progress!r}")
    if n is not None and as_int(n, "n", low=1) != len(discs.radii):
        raise InvalidParameterError(f"n must match the {len(discs.radii)} discs given, got {n}")
    if subset is not None:
        raise InvalidParameterError("subset must be None with a WallDiscs: the discs carry "
                                    "the subset they capture through")
    if jam_free:
        raise InvalidParameterError("jam_free is not available for a cage closed by walls "
                                    "(the rattle region is proven with robots only)")
    if r != discs.radius:
        raise InvalidParameterError(f"radius must be the discs' robot radius {discs.radius:g}, "
                                    f"got {r:g}")
    scale = max(1.0, float(np.abs(q_s[:2]).max()), float(np.abs(q_g[:2]).max()))
    margin = tol.margin(scale)
    if not (np.abs(q_s[:2] - discs.pose[:2]).max() <= margin
            and abs(tp._wrap(q_s[2] - discs.pose[2])) <= tol.angle):
        raise InvalidParameterError(
            f"start must be the pose the discs were built at, discs.pose = "
            f"{discs.pose.tolist()}, got {q_s.tolist()}")
    if np.abs(A0.moved(q_s).exterior - discs.shape.exterior).max(initial=0.0) > margin \
            or A0.n_vertices != discs.shape.n_vertices:
        raise InvalidParameterError("shape must be the object the discs were built for")
    if abs(tp._wrap(q_g[2] - q_s[2])) > tol.angle:
        raise InvalidParameterError(
            f"goal must keep the start's orientation {q_s[2]:.6g}: a cage closed by walls "
            f"only translates (got {q_g[2]:.6g})")
    obs = tp._as_obstacles(obstacles if obstacles is not None and len(obstacles)
                           else discs.obstacles)
    union = shapely.union_all([shapely.Polygon(o) for o in obs])
    delta = q_g[:2] - q_s[:2]
    shift = float(np.hypot(*delta))
    goal_ = np.array([q_g[0], q_g[1], q_s[2]])
    path = np.array([q_s, goal_])
    back = (-q_s[0], -q_s[1], 0.0)  # world -> object coordinates (then unturned)
    turn = (0.0, 0.0, -q_s[2])
    centers = transform_points(transform_points(discs.centers, back), turn)
    walls = transform_points(transform_points(discs.walls, back), turn)
    sub = _own_subset(A0, transform_points(transform_points(discs.subset, back), turn))
    rho = np.array(discs.radii, dtype=np.float64)

    def fail(reason, detail):
        return tp.TransportPlan(
            success=False, reason=reason, detail=detail, shape=A0, radius=r, start=q_s,
            goal=q_g, path=np.empty((0, 3)), segment_steps=np.empty(0, np.int64),
            times=np.empty(0), disc_centers=centers, disc_radii=rho, subset=sub,
            goal_error=np.array([np.inf, np.inf]), obstacles=obs, clearance=clearance,
            speed=speed, tolerance=tol, planner_seed=0, planner_iterations=0,
            planning_time=time.perf_counter() - clock, ompl_time=0.0, walls=walls,
            wall_cycle=np.array(discs.cycle))

    inside = _walls_inside(union, discs.walls, delta, r)
    if not inside.all():
        k = int(np.flatnonzero(~inside)[0])
        return fail("no-path", f"wall disc {k} of the cage would leave the obstacles on the "
                               "way: a cage closed by walls slides only where its wall discs "
                               "stay inside them (along a straight wall or a corridor, "
                               "while it lasts)")
    room = _swept_clear(union, discs.centers, discs.centers + delta) - rho - r
    if not room.min() > clearance:
        k = int(np.argmin(room))
        return fail("no-path", f"disc {k} grown by r comes {room[k]:.6g} from the obstacles "
                               f"on the way (clearance {clearance:.6g} required)")
    body = float(shapely.distance(union, _object_swept(discs.shape, delta)))
    if not body > clearance:
        return fail("no-path", f"the object comes {body:.6g} from the obstacles on the way "
                               f"(clearance {clearance:.6g} required)")
    if shift > 0 and not rho.min() > 0:
        return fail("no-path", f"disc {int(np.argmin(rho))} has radius 0: the cage cannot "
                               "move (consecutive ICD sets would not overlap)")
    steps = tp._segment_steps(path, centers, rho)
    if not float(steps.sum()) + 1 <= tp.MAX_STEPS:
        return fail("path-too-long", f"the slide needs {float(steps.sum()) + 1:.4g} ICD "
                                     f"sets, more than MAX_STEPS = {tp.MAX_STEPS}")
    steps = steps.astype(np.int64)
    report = (lambda done, total: progress(done, total, tp._BUILDING)) if progress else (
        lambda done, total: None)
    times = tp._schedule(path, steps, centers, speed, report)
    plan = tp.TransportPlan(
        success=True, reason="ok",
        detail=(f"{int(steps.sum()) + 1} ICD sets of {len(rho)} discs and {len(walls)} wall "
                f"discs slide the object {shift:.6g} along the wall in time "
                f"{float(times[-1]):.6g}"),
        shape=A0, radius=r, start=q_s, goal=q_g, path=path, segment_steps=steps, times=times,
        disc_centers=centers, disc_radii=rho, subset=sub,
        goal_error=np.array(tp._pose_error(path[-1], q_g)), obstacles=obs,
        clearance=clearance, speed=speed, tolerance=tol, planner_seed=0,
        planner_iterations=0, planning_time=0.0, ompl_time=0.0, walls=walls,
        wall_cycle=np.array(discs.cycle))
    failed = _step_failure(plan, tol)
    if failed is not None:
        return fail("discs-do-not-capture", f"at ICD set {failed[0]} the robots and walls do "
                                            f"not capture the object ({failed[1]})")
    from dataclasses import replace

    return replace(plan, planning_time=time.perf_counter() - clock)
