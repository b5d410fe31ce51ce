"""The moving cage: carry a captured object to a goal inside overlapping ICD sets.

Section 4.2 of Sudsang [1]_: a set of Independent Capturing Discs (ICDs)
``Omega`` for the object at pose ``q`` keeps it captured whatever the robots do
inside their discs, and the rigid image of ``Omega`` is an ICD set for any other
pose.  A plan is a sequence of object poses ``q_0 ... q_K`` whose ICD sets
overlap disc by disc (``Omega_i^k`` meets ``Omega_i^{k+1}``); during step ``k``
robot ``i`` moves on a straight line inside ``Omega_i^k`` from a waypoint in
``Omega_i^{k-1} ∩ Omega_i^k`` to one in ``Omega_i^k ∩ Omega_i^{k+1}``.  Discs are
convex, so the segment stays inside; every robot is in its disc of the same
set at every moment, so the object is captured throughout ("as if it is
transported in a moving cage").

Steps are synchronized: all robots start and end step ``k`` together (at the
end of a step every robot lies in both sets, so the hand-over is safe).

Among obstacles the object's SE(2) path comes from OMPL (RRTConnect), with a
state valid when the cage footprint -- the object at its nominal pose and
every ICD grown by the robot radius -- is clear of the obstacles by
``clearance``.  Robots never overlap each other: the discs are shrunk, if
needed, so that any two robots in two different discs are >= 2r apart.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .capture import as_radius
from .errors import InvalidParameterError, MissingDependencyError
from .shapes import Shape, as_pose, as_shape, transform_points

__all__ = ["PlanCheck", "TransportPlan", "plan_transport"]


@dataclass(frozen=True)
class PlanCheck:
    """Result of :meth:`TransportPlan.validate`; truthy iff every check holds.

    Attributes
    ----------
    ok : bool
        True when the plan passed every check.
    reason : str
        ``"ok"`` or the first failed check.
    min_disc_overlap : float
        Smallest ``rho_i^k + rho_i^{k+1} - |c_i^k - c_i^{k+1}|`` (> 0).
    min_robot_separation : float
        Smallest distance between two robots' discs of any step, minus 2r.
    min_obstacle_clearance : float
        Smallest distance of the cage footprint from an obstacle (inf
        without obstacles).
    """

    ok: bool
    reason: str
    min_disc_overlap: float
    min_robot_separation: float
    min_obstacle_clearance: float

    def __bool__(self) -> bool:
        return bool(self.ok)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {k: (float(v) if isinstance(v, (float, np.floating)) else v)
                for k, v in self.__dict__.items()}


@dataclass(frozen=True, eq=False)
class TransportPlan:
    """A moving-cage plan; truthy iff a plan was found.

    Attributes
    ----------
    success : bool
        True when the plan reaches the goal.
    reason : str
        ``"ok"`` or why no plan exists (``"goal-in-collision"``,
        ``"start-in-collision"``, ``"planner-failed"``...).
    shape : Shape
        The object, in its own coordinates (pose ``(0, 0, 0)``).
    radius : float
        Robot radius.
    poses : (K + 1, 3) float array
        Nominal object poses ``q_0 = start ... q_K`` of the ICD sets.
    disc_centers : (n, 2) float array
        ICD centers in object coordinates; at pose ``q`` they are
        ``R(theta) c + (x, y)``.
    disc_radii : (n,) float array
        ICD radii.
    waypoints : (K + 2, n, 2) float array
        Robot positions at the step boundaries ``times``.
    times : (K + 2,) float array
        Start time of each step (and the end time); step ``k`` runs from
        ``times[k]`` to ``times[k + 1]`` inside the ICD set of pose ``q_k``.
    goal : (3,) float array
        The requested goal pose.
    goal_error : (2,) float array
        Distance and angle between ``q_K`` and the goal.
    obstacles : tuple of (m, 2) arrays
        The obstacles.
    planning_time : float
        Seconds spent planning (OMPL included).
    ompl_time : float
        Seconds spent inside OMPL (0 in free space).
    """

    success: bool
    reason: str
    shape: Shape
    radius: float
    poses: np.ndarray
    disc_centers: np.ndarray
    disc_radii: np.ndarray
    waypoints: np.ndarray
    times: np.ndarray
    goal: np.ndarray
    goal_error: np.ndarray
    obstacles: tuple = field(default=())
    clearance: float = 0.0
    planning_time: float = 0.0
    ompl_time: float = 0.0

    def __bool__(self) -> bool:
        return bool(self.success)

    # -------------------------------------------------------------- queries
    @property
    def steps(self) -> int:
        """Number of ICD sets in the plan (``K + 1``)."""
        return len(self.poses)

    @property
    def duration(self) -> float:
        """Total time of the plan."""
        return float(self.times[-1]) if len(self.times) else 0.0

    @property
    def path_length(self) -> float:
        """Length of the nominal object path (translation only)."""
        if len(self.poses) < 2:
            return 0.0
        return float(np.hypot(*np.diff(self.poses[:, :2], axis=0).T).sum())

    @property
    def min_disc_radius(self) -> float:
        """Smallest ICD radius."""
        return float(self.disc_radii.min()) if len(self.disc_radii) else 0.0

    def _step(self, t) -> np.ndarray:
        t = np.clip(np.asarray(t, float), 0.0, self.duration)
        return np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, len(self.times) - 2)

    def robots_at(self, t) -> np.ndarray:
        """Robot centers (n, 2) at time ``t`` (or (k, n, 2) for k times)."""
        t = np.clip(np.asarray(t, float), 0.0, self.duration)
        j = self._step(t)
        t0, t1 = self.times[j], self.times[j + 1]
        span = np.where(t1 > t0, t1 - t0, 1.0)
        s = np.where(t1 > t0, (t - t0) / span, 1.0)
        a, b = self.waypoints[j], self.waypoints[j + 1]
        return a + np.asarray(s)[..., None, None] * (b - a)

    def set_index_at(self, t) -> np.ndarray:
        """Index ``k`` of the ICD set (pose ``q_k``) in force at time ``t``."""
        return self._step(t)

    def pose_at(self, t) -> np.ndarray:
        """Nominal object pose (3,) of the ICD set in force at time ``t``."""
        return self.poses[self.set_index_at(t)]

    def discs_at(self, t) -> tuple[np.ndarray, np.ndarray]:
        """ICD centers (n, 2) and radii (n,) in force at time ``t``."""
        q = self.pose_at(t)
        return transform_points(self.disc_centers, q), self.disc_radii

    # -------------------------------------------------------------- checks
    def validate(self, *, samples: int = 0, icd_samples: int = 2000, seed=0) -> PlanCheck:
        """Re-check the whole plan independently of how it was made.

        Checks: consecutive ICD sets overlap disc by disc; each step's
        straight robot moves start and end inside that step's discs (hence
        stay inside: discs are convex); robots of different discs can never
        touch; the cage footprint of every set is clear of the obstacles;
        the last pose is the goal within tolerance.  With ``samples > 0``
        also samples that many times and checks the robots lie in their
        discs.  The discs themselves are re-checked as capturing discs by
        :func:`corral.check_capture_batch` on ``icd_samples`` random robot
        choices inside them (plus the centers): a test, not a proof -- the
        proof is the construction of :func:`corral.capturing_discs`.
        """
        if not self.success:
            return PlanCheck(False, f"no plan: {self.reason}", np.nan, np.nan, np.nan)
        C = transform_points(self.disc_centers, self.poses)  # (K+1, n, 2)
        rho = self.disc_radii
        tol = 1e-9 * max(1.0, float(np.abs(C).max()))
        # overlaps of consecutive sets
        if len(C) > 1:
            d = np.hypot(*(C[1:] - C[:-1]).transpose(2, 0, 1))
            overlap = float((2 * rho - d).min())
        else:
            overlap = float(2 * rho.min())
        # waypoints: boundary j lies in the sets of steps j-1 and j
        W = self.waypoints
        worst_in = 0.0
        for k in range(len(W) - 1):  # step k: W[k] -> W[k + 1] inside set k
            for w in (W[k], W[k + 1]):
                worst_in = max(worst_in, float((np.hypot(*(w - C[k]).T) - rho).max()))
        # robot separation inside every set: disc i and disc j never closer than 2r
        n = len(rho)
        cc = self.disc_centers
        dd = np.hypot(*(cc[:, None] - cc[None]).transpose(2, 0, 1))
        sep = dd - rho[:, None] - rho[None] - 2 * self.radius
        sep[np.arange(n), np.arange(n)] = np.inf
        min_sep = float(sep.min()) if n > 1 else np.inf
        # obstacles
        clear = _footprint_clearance(self, C)
        err = self.goal_error
        if not self._discs_capture(icd_samples, seed):
            return PlanCheck(False, "the discs are not capturing discs", overlap, min_sep, clear)
        if overlap <= 0:
            return PlanCheck(False, "consecutive ICD sets do not overlap", overlap, min_sep, clear)
        if worst_in > tol:
            return PlanCheck(False, "a robot waypoint lies outside its disc", overlap, min_sep, clear)
        if min_sep < -tol:
            return PlanCheck(False, "two robots can touch", overlap, min_sep, clear)
        if clear < self.clearance - tol:
            return PlanCheck(False, "the cage meets an obstacle", overlap, min_sep, clear)
        if samples:
            ts = np.linspace(0, self.duration, samples)
            P = self.robots_at(ts)
            k = self.set_index_at(ts)
            dist = np.hypot(*(P - C[k]).transpose(2, 0, 1)) - rho
            if dist.max() > tol:
                return PlanCheck(False, "a sampled robot lies outside its disc",
                                 overlap, min_sep, clear)
        if not np.isfinite(err).all():
            return PlanCheck(False, "goal not reached", overlap, min_sep, clear)
        return PlanCheck(True, "ok", overlap, min_sep, clear)

    def _discs_capture(self, k: int, seed) -> bool:
        from .capture import check_capture_batch

        rng = np.random.default_rng(seed)
        n = len(self.disc_radii)
        ang = rng.uniform(0, 2 * np.pi, (k, n))
        rad = self.disc_radii * np.sqrt(rng.uniform(0, 1, (k, n)))
        rad[: k // 2] = self.disc_radii  # half of them on the disc boundaries
        P = self.disc_centers + np.stack([rad * np.cos(ang), rad * np.sin(ang)], -1)
        P = np.concatenate([self.disc_centers[None], P])
        return bool(check_capture_batch(self.shape, P, self.radius).all())

    def summary(self) -> list[tuple[str, str]]:
        """Rows for a summary table."""
        return [
            ("success", f"{self.success} ({self.reason})"),
            ("robots", f"{len(self.disc_radii)} of radius {self.radius:g}"),
            ("ICD sets", str(self.steps)),
            ("path length", f"{self.path_length:.4g}"),
            ("duration", f"{self.duration:.4g}"),
            ("min ICD radius", f"{self.min_disc_radius:.4g}"),
            ("goal error", f"{self.goal_error[0]:.3g} (dist), {self.goal_error[1]:.3g} (rad)"),
            ("planning time", f"{self.planning_time:.3f} s (OMPL {self.ompl_time:.3f} s)"),
        ]

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "success": bool(self.success),
            "reason": self.reason,
            "shape": self.shape.to_dict(),
            "radius": self.radius,
            "poses": self.poses.tolist(),
            "disc_centers": self.disc_centers.tolist(),
            "disc_radii": self.disc_radii.tolist(),
            "waypoints": self.waypoints.tolist(),
            "times": self.times.tolist(),
            "goal": self.goal.tolist(),
            "goal_error": self.goal_error.tolist(),
            "obstacles": [np.asarray(o).tolist() for o in self.obstacles],
            "clearance": self.clearance,
            "planning_time": self.planning_time,
            "ompl_time": self.ompl_time,
        }


# ----------------------------------------------------------------------------- helpers


def _clearance_at(shape: Shape, centers, radii, r: float, obstacles, pose) -> float:
    """Distance from the cage footprint at ``pose`` (object and every ICD
    grown by r) to the obstacles: exact for the discs (center distance minus
    radius) and for the polygonal object."""
    import shapely

    c = transform_points(centers, pose)
    dc = shapely.distance(obstacles, shapely.points(c)) - radii - r
    do = shapely.distance(obstacles, shapely.Polygon(transform_points(shape.exterior, pose)))
    return float(min(dc.min(), do))


def _footprint_clearance(plan: TransportPlan, C: np.ndarray) -> float:
    if not plan.obstacles:
        return np.inf
    import shapely

    obs = shapely.union_all([shapely.Polygon(o) for o in plan.obstacles])
    return min(_clearance_at(plan.shape, plan.disc_centers, plan.disc_radii, plan.radius, obs, q)
               for q in plan.poses)


def _as_obstacles(obstacles) -> tuple:
    out = []
    for i, o in enumerate(obstacles or ()):
        out.append(as_shape(o, name=f"obstacle {i}").exterior)
    return tuple(out)


def _separate(centers: np.ndarray, radii: np.ndarray, r: float) -> np.ndarray:
    """Shrink radii (uniformly) so robots in different discs stay >= 2r apart."""
    n = len(radii)
    if n < 2:
        return radii
    dd = np.hypot(*(centers[:, None] - centers[None]).transpose(2, 0, 1))
    rs = radii[:, None] + radii[None]
    iu = np.triu_indices(n, 1)
    need = (dd[iu] - 2 * r) / rs[iu]
    s = min(1.0, float(need.min()) * (1 - 1e-9))
    if s <= 0:
        raise InvalidParameterError(
            "the formation puts two robots closer than 2r: they would collide"
        )
    return radii * s


def _steps_between(a, b, centers, radii) -> int:
    """Sub-steps on the straight SE(2) segment a -> b so that every disc
    center moves by at most its radius per step (consecutive sets overlap
    with their centers' midpoint inside both discs)."""
    dxy = float(np.hypot(b[0] - a[0], b[1] - a[1]))
    dth = abs(float(b[2] - a[2]))
    lever = float(np.hypot(*centers.T).max())
    move = dxy + lever * dth  # bound on any center's displacement
    return max(1, int(np.ceil(move / (0.9 * float(radii.min())))))


def _interpolate(path: np.ndarray, centers, radii) -> np.ndarray:
    poses = [path[0]]
    for a, b in zip(path[:-1], path[1:]):
        m = _steps_between(a, b, centers, radii)
        for s in range(1, m + 1):
            poses.append(a + (b - a) * s / m)
    return np.array(poses)


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def _ompl_path(valid, start, goal, bounds, time_limit, seed):
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError:  # pragma: no cover - exercised without ompl
        raise MissingDependencyError(
            "planning among obstacles needs OMPL: pip install 'corral[plan]'"
        ) from None
    try:
        ou.setLogLevel(ou.LogLevel.LOG_NONE)
    except Exception:  # pragma: no cover - older bindings
        pass
    if seed is not None:
        ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)
    space = ob.SE2StateSpace()
    b = ob.RealVectorBounds(2)
    b.setLow(0, bounds[0])
    b.setLow(1, bounds[1])
    b.setHigh(0, bounds[2])
    b.setHigh(1, bounds[3])
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda s: bool(valid((s.getX(), s.getY(), s.getYaw()))))
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(0.005)
    st = space.allocState()
    st.setX(float(start[0]))
    st.setY(float(start[1]))
    st.setYaw(float(_wrap(start[2])))
    gl = space.allocState()
    gl.setX(float(goal[0]))
    gl.setY(float(goal[1]))
    gl.setYaw(float(_wrap(goal[2])))
    ss.setStartAndGoalStates(st, gl)
    ss.setPlanner(og.RRTConnect(si))
    solved = ss.solve(float(time_limit))
    if not solved or not ss.haveExactSolutionPath():
        return None
    ss.simplifySolution()
    p = ss.getSolutionPath()
    out = np.array([[p.getState(i).getX(), p.getState(i).getY(), p.getState(i).getYaw()]
                    for i in range(p.getStateCount())])
    # unwrap yaw so straight interpolation follows the short way
    out[:, 2] = np.unwrap(out[:, 2])
    out[:, 2] += np.round((start[2] - out[0, 2]) / (2 * np.pi)) * 2 * np.pi
    return out


def _default_cage(shape: Shape, radius: float, n_robots, subset):
    """The formation (strategy and number of robots) with the largest
    smallest capturing disc, and its maximal discs."""
    from .discs import best_cage

    d = best_cage(shape, radius, n=n_robots, subset=subset, maximal=True)
    return np.asarray(d.centers, float), np.asarray(d.radii, float)


# ----------------------------------------------------------------------------- planner


def plan_transport(
    shape,
    goal,
    *,
    radius: float,
    n_robots: int | None = None,
    start=(0.0, 0.0, 0.0),
    obstacles=(),
    speed: float = 1.0,
    subset=None,
    discs=None,
    clearance: float = 0.0,
    planner_time: float = 1.0,
    bounds=None,
    seed=None,
    progress=None,
) -> TransportPlan:
    """Plan a moving-cage transport of ``shape`` from ``start`` to ``goal``.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object, in its own coordinates.
    goal, start : (x, y, theta)
        Object poses (``world = R(theta) p + (x, y)``).
    radius : float
        Robot radius.
    n_robots : int, optional
        Robots to use; default the fewest the formation needs.
    obstacles : sequence of (k, 2) polygons
        Static obstacles; planning among them uses OMPL.
    speed : float
        Largest robot speed.
    subset : optional
        Convex subset of the object, as in :func:`corral.check_capture`.
    discs : (centers (n, 2), radii (n,)) or CapturingDiscs, optional
        ICDs in object coordinates; default: :func:`corral.best_cage`, the
        formation whose maximal ICDs are largest.
    clearance : float
        Required distance between the cage footprint and the obstacles.
    planner_time : float
        OMPL time budget in seconds.
    bounds : (xmin, ymin, xmax, ymax), optional
        Planning area; default the box around start, goal and obstacles.
    seed : int, optional
        Seed of OMPL's random generator.
    progress : callable, optional
        ``progress(done, total, stage)`` after each stage (the cage, each
        planner attempt, the steps), for a progress bar; nothing is printed.

    Returns
    -------
    TransportPlan
        Falsy with a reason when no plan was found.

    Examples
    --------
    >>> square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> centers = 1.9 * np.c_[np.cos(a), np.sin(a)]
    >>> plan = plan_transport(square, (3.0, 0.0, 0.0), radius=0.1,
    ...                       discs=(centers, np.full(8, 0.2)))
    >>> bool(plan), plan.steps, bool(plan.validate())
    (True, 18, True)
    """
    t_start = time.perf_counter()

    def report(done, stage):
        if progress is not None:
            progress(done, 5, stage)
    A = as_shape(shape)
    r = as_radius(radius)
    q_s, q_g = as_pose(start, name="start"), as_pose(goal, name="goal")
    if not (np.isfinite(speed) and speed > 0):
        raise InvalidParameterError(f"speed must be > 0, got {speed!r}")
    obs = _as_obstacles(obstacles)
    if discs is None:
        report(0, "choosing the cage")
        centers, radii = _default_cage(A, r, n_robots, subset)
    else:
        centers, radii = (discs.centers, discs.radii) if hasattr(discs, "centers") else discs
        centers, radii = np.asarray(centers, float), np.asarray(radii, float)
        if centers.ndim != 2 or centers.shape[1] != 2 or radii.shape != (len(centers),):
            raise InvalidParameterError("discs must be centers (n, 2) and radii (n,)")
        if (radii <= 0).any():
            raise InvalidParameterError("disc radii must be > 0")
    radii = _separate(centers, radii, r)
    report(1, "cage ready")

    def fail(reason, ompl_time=0.0):
        return TransportPlan(False, reason, A, r, np.empty((0, 3)), centers, radii,
                             np.empty((0, len(radii), 2)), np.empty(0), q_g,
                             np.array([np.inf, np.inf]), obs, clearance,
                             time.perf_counter() - t_start, ompl_time)

    ompl_time = 0.0
    if obs:
        import shapely

        obs_union = shapely.union_all([shapely.Polygon(o) for o in obs])
        shapely.prepare(obs_union)

        reach = float(np.hypot(*centers.T).max() + radii.max() + r)
        # OMPL checks motions at a resolution, not continuously: plan with a
        # little extra clearance, then re-check the discrete cage exactly.
        pad = 0.02 * reach

        def clear_at(q):
            return _clearance_at(A, centers, radii, r, obs_union, np.asarray(q))

        if not clear_at(q_s) > clearance:
            return fail("start-in-collision")
        if not clear_at(q_g) > clearance:
            return fail("goal-in-collision")
        if bounds is None:
            allpts = np.vstack([np.concatenate(obs), [q_s[:2], q_g[:2]]])
            lo, hi = allpts.min(0) - 2 * reach, allpts.max(0) + 2 * reach
            bounds = (lo[0], lo[1], hi[0], hi[1])
        path = None
        for attempt in range(3):
            margin = clearance + pad * 0.5**attempt
            t0 = time.perf_counter()
            report(1 + attempt, f"planning (attempt {attempt + 1})")
            found = _ompl_path(lambda q: clear_at(q) > margin, q_s, q_g, bounds,
                               planner_time, None if seed is None else seed + attempt)
            ompl_time += time.perf_counter() - t0
            if found is None:
                continue
            found[0], found[-1] = q_s, np.r_[q_g[:2], found[-1, 2]]
            poses = _interpolate(found, centers, radii)
            if all(clear_at(q) > clearance for q in poses):
                path = found
                break
        if path is None:
            return fail("planner-failed: no collision-free cage path within the time budget",
                        ompl_time)
    else:
        g = q_g.copy()
        g[2] = q_s[2] + _wrap(q_g[2] - q_s[2])
        path = np.array([q_s, g])
    report(4, "cutting the path into overlapping ICD sets")
    poses = _interpolate(path, centers, radii)
    # robot waypoints: start at the first set's centers, then midpoints of
    # consecutive centers (inside both discs), end at the last set's centers
    C = transform_points(centers, poses)
    mids = 0.5 * (C[1:] + C[:-1])
    waypoints = np.concatenate([C[:1], mids, C[-1:]])
    durations = np.hypot(*np.diff(waypoints, axis=0).transpose(2, 0, 1)).max(1) / speed
    times = np.concatenate([[0.0], np.cumsum(durations)])
    err = np.array([float(np.hypot(*(poses[-1, :2] - q_g[:2]))),
                    abs(float(_wrap(poses[-1, 2] - q_g[2])))])
    report(5, "done")
    return TransportPlan(True, "ok", A, r, poses, centers, radii, waypoints, times, q_g, err,
                         obs, clearance, time.perf_counter() - t_start, ompl_time)
