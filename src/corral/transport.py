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

Poses are ``(x, y, theta)`` with ``theta`` in radians: a point ``p`` of the
object is at ``R(theta) p + (x, y)`` in the world.

Storage
-------
A plan stores its object path (a polyline of poses), the number of ICD sets on
each of its segments and the start time of every step: 8 bytes per step.  The
poses of the ICD sets, the discs and the robot waypoints are computed on
demand, vectorized, so time and memory grow linearly with the path length at
a small constant.  Plans longer than :data:`MAX_STEPS` ICD sets are refused
(reason ``"path-too-long"``), before any of them is built.

Obstacles
---------
Among obstacles the object's SE(2) path comes from OMPL (RRTConnect), with a
state valid when the cage footprint -- the object at its nominal pose and
every ICD grown by the robot radius -- is farther than ``clearance`` from the
obstacles.  OMPL checks motions at a resolution, not continuously, so the
planner asks for a little extra clearance; that margin grows from zero at the
start and at the goal (which are checked exactly, without it) to its full
value a short way from them.  The discrete cage of the final plan is then
re-checked exactly.  The planner is seeded and stops after a number of
iterations, so the same input gives the same plan on every run; a budget in
seconds is only an opt-in safety cap.  Robots never overlap each other: the
discs are shrunk, if needed, so that any two robots in two different discs
are >= 2r apart.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ._checks import as_int, as_nonnegative, as_positive
from .errors import InfeasibleError, InvalidParameterError, MissingDependencyError
from .shapes import Shape, as_pose, as_shape, signed_area, transform_points
from .tolerance import DEFAULT_TOLERANCE

__all__ = ["MAX_STEPS", "REASONS", "PlanCheck", "TransportPlan", "plan_transport"]

#: The largest number of ICD sets a plan may have; longer paths are refused
#: with reason ``"path-too-long"`` before any set is built (a plan costs about
#: 8 bytes per set, plus the work of validating it).
MAX_STEPS = 1_000_000

#: Every value of :attr:`TransportPlan.reason`.
REASONS = ("ok", "start-in-collision", "goal-in-collision", "discs-do-not-capture",
           "path-too-long", "no-path")

#: Planner attempts among obstacles; attempt ``a`` plans with the extra
#: margin halved ``a`` times.
_ATTEMPTS = 3

#: ICD sets handled at once when building or checking a plan (bounds memory).
_CHUNK = 1 << 12

#: Fraction of the footprint's reach used as the planner's extra margin.
_PAD = 0.02

#: Largest move of any disc center between consecutive ICD sets, as a
#: fraction of the smallest disc radius.
_STEP = 0.9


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

    The ICD sets are stored as a path and a schedule; :attr:`poses` and
    :attr:`waypoints` build the full arrays, the queries (:meth:`robots_at`,
    :meth:`discs_at`, :meth:`pose_at`, :meth:`set_pose`) compute only what
    they are asked for.

    Attributes
    ----------
    success : bool
        True when the plan reaches the goal.
    reason : str
        A short code, one of :data:`REASONS`: ``"ok"``,
        ``"start-in-collision"``, ``"goal-in-collision"``,
        ``"discs-do-not-capture"``, ``"path-too-long"`` or ``"no-path"``.
    detail : str
        One sentence on the outcome (which obstacle, which gap, how long).
    shape : Shape
        The object, in its own coordinates (pose ``(0, 0, 0)``).
    radius : float
        Robot radius.
    path : (P, 3) float array
        The object's path: poses ``(x, y, theta)`` (radians) joined by
        straight SE(2) segments, from the start to the goal (empty when no
        plan was found).
    segment_steps : (P - 1,) int array
        ICD sets on each segment: segment ``j`` is cut into
        ``segment_steps[j]`` equal parts whose ends are the sets' poses.
    disc_centers : (n, 2) float array
        ICD centers in object coordinates; at pose ``q`` they are
        ``R(theta) c + (x, y)`` (empty when the cage was not chosen).
    disc_radii : (n,) float array
        ICD radii.
    subset : (k, 2) float array
        The convex subset ``B`` of the object the discs capture through:
        :func:`corral.check_capture` with ``subset=plan.subset`` agrees with
        the plan (empty when the cage was not chosen).
    times : (K + 2,) float array
        Start time of each step (and the end time); step ``k`` runs from
        ``times[k]`` to ``times[k + 1]`` inside the ICD set of pose ``q_k``.
    goal : (3,) float array
        The requested goal pose.
    goal_error : (2,) float array
        Distance and angle (radians) between ``q_K`` and the goal.
    obstacles : tuple of (m, 2) arrays
        The obstacles.
    clearance : float
        The required distance between the cage footprint and the obstacles.
    speed : float
        The largest robot speed the schedule respects.
    seed : int
        Seed of the planner.
    planner_iterations : int
        Planner iterations used over all attempts (0 in free space).
    planning_time : float
        Seconds spent planning (OMPL included); a measurement, not part of
        the plan.
    ompl_time : float
        Seconds spent inside OMPL (0 in free space).
    """

    success: bool
    reason: str
    detail: str
    shape: Shape
    radius: float
    path: np.ndarray
    segment_steps: np.ndarray
    disc_centers: np.ndarray
    disc_radii: np.ndarray
    subset: np.ndarray = field(repr=False)
    times: np.ndarray = field(repr=False)
    goal: np.ndarray = field(default_factory=lambda: np.zeros(3))
    goal_error: np.ndarray = field(default_factory=lambda: np.array([np.inf, np.inf]))
    obstacles: tuple = field(default=(), repr=False)
    clearance: float = 0.0
    speed: float = 1.0
    seed: int = 0
    planner_iterations: int = 0
    planning_time: float = 0.0
    ompl_time: float = 0.0

    def __bool__(self) -> bool:
        return bool(self.success)

    # -------------------------------------------------------------- sizes
    @property
    def steps(self) -> int:
        """Number of ICD sets in the plan (``K + 1``; 0 without a plan)."""
        return int(self.segment_steps.sum()) + 1 if self.success else 0

    @property
    def duration(self) -> float:
        """Total time of the plan (0 without a plan)."""
        return float(self.times[-1]) if len(self.times) else 0.0

    @property
    def path_length(self) -> float:
        """Length of the nominal object path (translation only)."""
        if len(self.path) < 2:
            return 0.0
        return float(np.hypot(*np.diff(self.path[:, :2], axis=0).T).sum())

    @property
    def min_disc_radius(self) -> float:
        """Smallest ICD radius."""
        return float(self.disc_radii.min()) if len(self.disc_radii) else 0.0

    @property
    def poses(self) -> np.ndarray:
        """Nominal object poses ``q_0 ... q_K`` of all ICD sets, (K + 1, 3).

        Built on each access (24 bytes per set); :meth:`set_pose` gives
        only the sets asked for.  Empty without a plan.
        """
        if not self.success:
            return np.empty((0, 3))
        return self.set_pose(np.arange(self.steps))

    @property
    def waypoints(self) -> np.ndarray:
        """Robot positions at all step boundaries ``times``, (K + 2, n, 2).

        Built on each access (16 n bytes per step); :meth:`robots_at` gives
        only the times asked for.  Empty without a plan.
        """
        if not self.success:
            return np.empty((0, len(self.disc_radii), 2))
        return self._waypoints(np.arange(self.steps + 1))

    # -------------------------------------------------------------- queries
    def _require_plan(self, what: str) -> None:
        if not self.success:
            raise InfeasibleError(
                f"cannot {what}: this plan failed ({self.reason}: {self.detail})"
            )

    def _times(self, t) -> np.ndarray:
        try:
            ts = np.asarray(t, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidParameterError(f"t must be a time or an array of times, got {t!r}") \
                from None
        if not np.isfinite(ts).all():
            raise InvalidParameterError(f"t must be finite, got {t!r}")
        return np.clip(ts, 0.0, self.duration)

    def set_pose(self, k) -> np.ndarray:
        """Nominal object pose of ICD set ``k``: (3,), or (..., 3) for an array.

        Parameters
        ----------
        k : int or int array_like
            Set indices in ``[0, steps)``.

        Raises
        ------
        InfeasibleError
            The plan failed.
        InvalidParameterError
            An index is out of range.
        """
        self._require_plan("give the pose of an ICD set")
        kk = np.asarray(k)
        if kk.dtype.kind not in "iu" or (kk < 0).any() or (kk >= self.steps).any():
            raise InvalidParameterError(
                f"k must be set indices in [0, {self.steps}), got {k!r}"
            )
        return _path_poses(self.path, self.segment_steps, kk)

    def _centers(self, k) -> np.ndarray:
        """World disc centers of sets k: (..., n, 2)."""
        return transform_points(self.disc_centers, self.set_pose(k))

    def _waypoints(self, j) -> np.ndarray:
        """Robot positions at step boundaries j in [0, K + 1]."""
        return _path_waypoints(self.path, self.segment_steps, self.disc_centers, j)

    def _step(self, ts) -> np.ndarray:
        return np.clip(np.searchsorted(self.times, ts, side="right") - 1, 0, len(self.times) - 2)

    def robots_at(self, t) -> np.ndarray:
        """Robot centers (n, 2) at time ``t`` (or (..., n, 2) for an array).

        Times outside ``[0, duration]`` are clamped to it: before the start
        the robots wait at their first positions, after the end at their
        last.

        Raises
        ------
        InfeasibleError
            The plan failed: it has no robots.
        InvalidParameterError
            A time is not a finite number.
        """
        self._require_plan("place the robots")
        ts = self._times(t)
        j = self._step(ts)
        t0, t1 = self.times[j], self.times[j + 1]
        span = np.where(t1 > t0, t1 - t0, 1.0)
        s = np.where(t1 > t0, (ts - t0) / span, 1.0)
        a, b = self._waypoints(j), self._waypoints(j + 1)
        return a + np.asarray(s)[..., None, None] * (b - a)

    def set_index_at(self, t) -> np.ndarray:
        """Index ``k`` of the ICD set (pose ``q_k``) in force at time ``t``.

        Times are clamped to ``[0, duration]`` as in :meth:`robots_at`.

        Raises
        ------
        InfeasibleError
            The plan failed.
        """
        self._require_plan("give the ICD set in force")
        return self._step(self._times(t))

    def pose_at(self, t) -> np.ndarray:
        """Nominal object pose (3,) of the ICD set in force at time ``t``.

        Times are clamped to ``[0, duration]`` as in :meth:`robots_at`.

        Raises
        ------
        InfeasibleError
            The plan failed.
        """
        self._require_plan("give the object's pose")
        return self.set_pose(self.set_index_at(t))

    def discs_at(self, t) -> tuple[np.ndarray, np.ndarray]:
        """ICD centers (n, 2) and radii (n,) in force at time ``t``.

        Times are clamped to ``[0, duration]`` as in :meth:`robots_at`.

        Raises
        ------
        InfeasibleError
            The plan failed.
        """
        self._require_plan("give the discs in force")
        return transform_points(self.disc_centers, self.pose_at(t)), self.disc_radii

    # -------------------------------------------------------------- checks
    def validate(self, *, samples: int = 0, icd_samples: int = 2000, seed=0) -> PlanCheck:
        """Re-check the whole plan independently of how it was made.

        Checks: consecutive ICD sets overlap disc by disc (or coincide);
        each step's
        straight robot moves start and end inside that step's discs (hence
        stay inside: discs are convex) and respect the speed; robots of
        different discs can never touch; the cage footprint of every set is
        clear of the obstacles; the last pose is the goal.  With
        ``samples > 0`` also samples that many times and checks the robots
        lie in their discs.  The discs themselves are re-checked as
        capturing discs by :func:`corral.check_capture_batch` (with the
        plan's subset) on ``icd_samples`` random robot choices inside them
        (plus the centers): a test, not a proof -- the proof is the check of
        :func:`plan_transport` before planning.  Work and memory are linear
        in the number of sets, handled a chunk at a time.

        Raises
        ------
        InfeasibleError
            The plan failed: there is nothing to validate.
        """
        self._require_plan("validate")
        rho = self.disc_radii
        K = self.steps - 1
        scale = max(1.0, float(np.abs(self.path[:, :2]).max()) + float(
            np.hypot(*self.disc_centers.T).max()))
        tol = DEFAULT_TOLERANCE.margin(scale)
        overlap, worst_in, worst_speed = np.inf, -np.inf, -np.inf
        apart = False  # consecutive discs that moved and do not overlap
        clear = np.inf
        obs = _obstacle_union(self.obstacles)
        for a in range(0, K + 1, _CHUNK):
            b = min(K + 1, a + _CHUNK)  # steps (and sets) a .. b - 1
            ks = np.arange(a, b)
            C = self._centers(ks)
            nxt = self._centers(np.minimum(ks + 1, K))
            if K > 0:
                d = np.hypot(*(nxt - C)[: min(b, K) - a].transpose(2, 0, 1))
                overlap = min(overlap, float((2 * rho - d).min(initial=np.inf)))
                apart = apart or bool(((2 * rho - d <= 0) & (d > 0)).any())
            W = self._waypoints(np.arange(a, b + 1))
            for w in (W[:-1], W[1:]):  # step k: W[k] -> W[k + 1] inside set k
                worst_in = max(worst_in, float((np.hypot(*(w - C).transpose(2, 0, 1))
                                                - rho).max()))
            move = np.hypot(*(W[1:] - W[:-1]).transpose(2, 0, 1)).max(1)
            dur = np.diff(self.times[a:b + 1])
            worst_speed = max(worst_speed, float((move - self.speed * dur).max()))
            if obs is not None:
                clear = min(clear, float(_footprint_clearance(
                    self.shape.exterior, self.disc_centers, rho, self.radius, obs,
                    self.set_pose(ks)).min()))
        if K == 0 or overlap == np.inf:
            overlap = float(2 * rho.min())
        # robot separation inside every set: disc i and disc j never closer than 2r
        n = len(rho)
        cc = self.disc_centers
        dd = np.hypot(*(cc[:, None] - cc[None]).transpose(2, 0, 1))
        sep = dd - rho[:, None] - rho[None] - 2 * self.radius
        sep[np.arange(n), np.arange(n)] = np.inf
        min_sep = float(sep.min()) if n > 1 else np.inf
        last = self.set_pose(K)
        err = (float(np.hypot(*(last[:2] - self.goal[:2]))),
               abs(float(_wrap(last[2] - self.goal[2]))))

        def verdict(reason):
            return PlanCheck(False, reason, overlap, min_sep, clear)

        if not self._discs_capture(icd_samples, seed):
            return verdict("the discs are not capturing discs")
        if apart:
            return verdict("consecutive ICD sets do not overlap")
        if worst_in > tol:
            return verdict("a robot waypoint lies outside its disc")
        if worst_speed > tol:
            return verdict("a robot moves faster than the speed")
        if min_sep < -tol:
            return verdict("two robots can touch")
        if clear < self.clearance - tol:
            return verdict("the cage meets an obstacle")
        if samples:
            ts = np.linspace(0, self.duration, samples)
            P = self.robots_at(ts)
            C = self._centers(self.set_index_at(ts))
            if (np.hypot(*(P - C).transpose(2, 0, 1)) - rho).max() > tol:
                return verdict("a sampled robot lies outside its disc")
        if not (err[0] <= tol and err[1] <= DEFAULT_TOLERANCE.angle):
            return verdict("goal not reached")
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
        return bool(check_capture_batch(self.shape, P, self.radius, subset=self.subset).all())

    def summary(self) -> list[tuple[str, str]]:
        """Rows for a summary table."""
        return [
            ("success", f"{self.success} ({self.reason})"),
            ("detail", self.detail),
            ("robots", f"{len(self.disc_radii)} of radius {self.radius:g}"),
            ("ICD sets", str(self.steps)),
            ("path length", f"{self.path_length:.4g}"),
            ("duration", f"{self.duration:.4g}"),
            ("min ICD radius", f"{self.min_disc_radius:.4g}"),
            ("goal error", f"{self.goal_error[0]:.3g} (dist), {self.goal_error[1]:.3g} (rad)"),
            ("planner", f"{self.planner_iterations} iterations, seed {self.seed}"),
            ("planning time", f"{self.planning_time:.3f} s (OMPL {self.ompl_time:.3f} s)"),
        ]

    def to_dict(self) -> dict:
        """Plain-JSON form: every field (the poses follow from ``path`` and
        ``segment_steps``, see :meth:`set_pose`)."""
        return {
            "success": bool(self.success),
            "reason": self.reason,
            "detail": self.detail,
            "shape": self.shape.to_dict(),
            "radius": float(self.radius),
            "steps": self.steps,
            "path": self.path.tolist(),
            "segment_steps": self.segment_steps.tolist(),
            "disc_centers": self.disc_centers.tolist(),
            "disc_radii": self.disc_radii.tolist(),
            "subset": np.asarray(self.subset).tolist(),
            "times": self.times.tolist(),
            "goal": self.goal.tolist(),
            "goal_error": self.goal_error.tolist(),
            "obstacles": [np.asarray(o).tolist() for o in self.obstacles],
            "clearance": float(self.clearance),
            "speed": float(self.speed),
            "seed": int(self.seed),
            "planner_iterations": int(self.planner_iterations),
            "planning_time": float(self.planning_time),
            "ompl_time": float(self.ompl_time),
        }


# ----------------------------------------------------------------------------- checks


def _as_bounds(bounds, q_s, q_g):
    try:
        vals = list(bounds)
    except TypeError:
        vals = []
    try:
        b = np.array(vals, dtype=np.float64)
    except (TypeError, ValueError):
        b = np.empty(0)
    if b.shape != (4,) or not np.isfinite(b).all() \
            or any(isinstance(v, (bool, np.bool_)) for v in vals):
        raise InvalidParameterError(
            f"bounds must be 4 finite numbers (xmin, ymin, xmax, ymax), got {bounds!r}")
    if not (b[0] < b[2] and b[1] < b[3]):
        raise InvalidParameterError(
            f"bounds must have xmin < xmax and ymin < ymax, got {b.tolist()}")
    for q, name in ((q_s, "start"), (q_g, "goal")):
        if not (b[0] <= q[0] <= b[2] and b[1] <= q[1] <= b[3]):
            raise InvalidParameterError(
                f"bounds {b.tolist()} must contain the {name} position "
                f"({q[0]:.6g}, {q[1]:.6g})")
    return b


def _as_discs(discs, n_robots):
    """Centers (n, 2), radii (n,) and the subset a CapturingDiscs carries."""
    if hasattr(discs, "centers") and hasattr(discs, "radii"):
        centers, radii, sub = discs.centers, discs.radii, getattr(discs, "subset", None)
    else:
        try:
            centers, radii = discs
        except (TypeError, ValueError):
            raise InvalidParameterError(
                "discs must be (centers (n, 2), radii (n,)) or a CapturingDiscs, "
                f"got {type(discs).__name__}") from None
        sub = None
    try:
        centers = np.asarray(centers, dtype=np.float64)
        radii = np.asarray(radii, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError("discs must be centers (n, 2) and radii (n,) of numbers") \
            from None
    if centers.ndim != 2 or centers.shape[1] != 2 or radii.shape != (len(centers),):
        raise InvalidParameterError(
            f"discs must be centers (n, 2) and radii (n,), got {centers.shape} and "
            f"{radii.shape}")
    if len(centers) < 3:
        raise InvalidParameterError(f"discs must be at least 3, got {len(centers)}")
    if not (np.isfinite(centers).all() and np.isfinite(radii).all()):
        raise InvalidParameterError("discs: centers and radii must be finite")
    if (radii < 0).any():
        raise InvalidParameterError(
            f"disc radii must be >= 0, got {float(radii.min())!r} for disc "
            f"{int(np.argmin(radii))}")
    if n_robots is not None and n_robots != len(centers):
        raise InvalidParameterError(
            f"n_robots must match the {len(centers)} discs given, got {n_robots}")
    return centers, radii, sub


def _as_obstacles(obstacles) -> tuple:
    out = []
    for i, o in enumerate(obstacles or ()):
        out.append(as_shape(o, name=f"obstacle {i}").exterior)
    return tuple(out)


def _capture_problem(A: Shape, subset, r: float, centers, radii, sub) -> tuple:
    """(B, None) when the discs capture the object, else (B, detail)."""
    from .capture import check_capture
    from .discs import is_capturing

    res = check_capture(A, centers, r, subset=subset if subset is not None else sub)
    B = np.asarray(res.subset, dtype=np.float64)
    if not res:
        return B, f"the disc centers do not capture the object ({res.reason}: {res.detail})"
    if not is_capturing(A, centers, radii, r, subset=B):
        return B, ("the disc centers capture the object, but the discs fail the sufficient "
                   "condition of independent capturing discs (some robot choice inside "
                   "them may let it escape); corral.capturing_discs gives discs that pass")
    return B, None


# ----------------------------------------------------------------------------- geometry


def _wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def _obstacle_union(obstacles):
    if not obstacles:
        return None
    import shapely

    obs = shapely.union_all([shapely.Polygon(o) for o in obstacles])
    shapely.prepare(obs)
    return obs


def _footprint_clearance(exterior, centers, radii, r: float, obs, poses) -> np.ndarray:
    """Distance from the cage footprint at each pose (k, 3) -- the object
    and every ICD grown by r -- to the obstacles: exact for the discs
    (center distance minus radius) and for the polygonal object.  (k,)."""
    import shapely

    poses = np.atleast_2d(poses)
    C = transform_points(centers, poses)  # (k, n, 2)
    dc = (shapely.distance(obs, shapely.points(C)) - radii - r).min(1)
    rings = transform_points(exterior, poses)  # (k, m, 2)
    do = shapely.distance(obs, shapely.polygons(rings))
    return np.minimum(dc, do)


class _Footprint:
    """The cage footprint among the obstacles: exact clearance of poses, and
    a vectorized validity test that skips poses far from every obstacle."""

    def __init__(self, exterior, centers, radii, r, obstacles):
        self.exterior, self.centers, self.radii, self.r = exterior, centers, radii, r
        self.obs = _obstacle_union(obstacles)
        self.boxes = np.array([np.r_[o.min(0), o.max(0)] for o in obstacles])  # (m, 4)
        # every footprint point lies within `outer` of the pose's position
        # and moves by at most |dxy| + lever |dtheta|
        self.outer = max(float((np.hypot(*centers.T) + radii).max()) + r,
                         float(np.hypot(*exterior.T).max()))
        self.body = float(np.hypot(*exterior.T).max())  # the object's reach
        self.lever = max(float(np.hypot(*centers.T).max()), self.body)

    def clearance(self, poses) -> np.ndarray:
        """Exact clearance of the footprint at poses (k, 3): (k,)."""
        return _footprint_clearance(self.exterior, self.centers, self.radii, self.r, self.obs,
                                    poses)

    def _box_distance(self, pts) -> np.ndarray:
        """Distance of points (..., 2) to the nearest obstacle's bounding
        box, a lower bound of their distance to the obstacles: (...)."""
        b = self.boxes
        x, y = pts[..., 0, None], pts[..., 1, None]
        dx = np.maximum(np.maximum(b[:, 0] - x, x - b[:, 2]), 0.0)
        dy = np.maximum(np.maximum(b[:, 1] - y, y - b[:, 3]), 0.0)
        return np.sqrt((dx * dx + dy * dy).min(-1))

    def clear(self, poses, need) -> np.ndarray:
        """Whether the footprint at poses (k, 3) is farther than ``need``
        (scalar or (k,)) from the obstacles: (k,) bool.  Exact; the
        distance to the obstacles' bounding boxes spares the exact
        distance to every pose, disc and object far from them."""
        import shapely

        Q = np.atleast_2d(poses)
        need = np.array(np.broadcast_to(need, (len(Q),)), dtype=np.float64)
        ok = self._box_distance(Q[:, :2]) > self.outer + need  # far from every box
        near = np.flatnonzero(~ok)
        if not len(near):
            return ok
        Qn, nn = Q[near], need[near]
        C = transform_points(self.centers, Qn)  # (k, n, 2)
        room = (self.radii + self.r)[None] + nn[:, None]
        check = self._box_distance(C) <= room
        good = np.ones(len(near), bool)
        if check.any():
            kk, ii = np.nonzero(check)
            d = shapely.distance(self.obs, shapely.points(C[kk, ii]))
            np.logical_and.at(good, kk, d > room[kk, ii])
        body = self._box_distance(Qn[:, :2]) <= self.body + nn
        if body.any():
            kb = np.flatnonzero(body & good)
            rings = transform_points(self.exterior, Qn[kb])
            good[kb] &= shapely.distance(self.obs, shapely.polygons(rings)) > nn[kb]
        ok[near] = good
        return ok


def _object_collision(exterior, obstacles, q, clearance, name):
    """A sentence when the object at pose q is within ``clearance`` of an
    obstacle (touching counts), else None."""
    import shapely

    body = shapely.Polygon(transform_points(exterior, q))
    with np.errstate(all="ignore"):  # far poses: distances overflow to inf, not a collision
        d = shapely.distance(np.array([shapely.Polygon(o) for o in obstacles]), body)
    i = int(np.argmin(d))
    if d[i] > clearance:
        return None
    what = "overlaps or touches" if d[i] <= 0 else f"is {d[i]:.6g} from"
    return (f"the object at the {name} pose ({q[0]:.6g}, {q[1]:.6g}, {q[2]:.6g}) {what} "
            f"obstacle {i}" + (f" (clearance {clearance:.6g} required)" if clearance else ""))


def _path_poses(path: np.ndarray, steps: np.ndarray, k) -> np.ndarray:
    """Poses of ICD sets k (any int array) on a path cut into ``steps``
    equal parts per segment: (..., 3)."""
    kk = np.asarray(k)
    cum = np.concatenate([[0], np.cumsum(steps)])
    j = np.clip(np.searchsorted(cum, kk, side="right") - 1, 0, len(steps) - 1)
    m = steps[j][..., None]
    s = (kk - cum[j])[..., None]
    a, b = path[j], path[j + 1]
    return np.where(s == m, b, a + (b - a) * s / m)


def _path_waypoints(path: np.ndarray, steps: np.ndarray, centers: np.ndarray, j) -> np.ndarray:
    """Robot positions at step boundaries j in [0, K + 1]: the first set's
    centers, midpoints of consecutive sets' centers (inside both discs), the
    last set's centers.  (..., n, 2)."""
    K = int(steps.sum())
    j = np.asarray(j)
    lo = transform_points(centers, _path_poses(path, steps, np.clip(j - 1, 0, K)))
    hi = transform_points(centers, _path_poses(path, steps, np.clip(j, 0, K)))
    return 0.5 * (lo + hi)


def _separate(centers: np.ndarray, radii: np.ndarray, r: float) -> np.ndarray:
    """Shrink radii (uniformly) so robots in different discs stay >= 2r apart
    (None when two centers are closer than 2r)."""
    n = len(radii)
    dd = np.hypot(*(centers[:, None] - centers[None]).transpose(2, 0, 1))
    rs = radii[:, None] + radii[None]
    iu = np.triu_indices(n, 1)
    gap = dd[iu] - 2 * r
    if (gap <= 0).any():
        return None
    with np.errstate(divide="ignore"):
        need = np.where(rs[iu] > 0, gap / rs[iu], np.inf)
    s = min(1.0, float(need.min()) * (1 - 1e-9))
    return radii * s


def _segment_steps(path: np.ndarray, centers, radii) -> np.ndarray:
    """ICD sets per straight SE(2) segment of ``path`` so that every disc
    center moves by at most ``_STEP`` times the smallest radius per set
    (consecutive sets overlap with their centers' midpoint inside both
    discs).  A float array: it may exceed any integer size."""
    dxy = np.hypot(*np.diff(path[:, :2], axis=0).T)
    dth = np.abs(np.diff(path[:, 2]))
    lever = float(np.hypot(*centers.T).max())
    move = dxy + lever * dth  # bound on any center's displacement
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        return np.where(move > 0, np.maximum(1.0, np.ceil(move / (_STEP * float(radii.min())))),
                        1.0)


def _schedule(path, steps, centers, speed: float, report) -> np.ndarray:
    """Start times of every step: each step lasts as long as its farthest
    robot needs at ``speed``.  Built a chunk at a time: (K + 2,)."""
    K = int(steps.sum())
    times = np.empty(K + 2)
    times[0] = 0.0
    for a in range(0, K + 1, _CHUNK):
        b = min(K + 1, a + _CHUNK)
        W = _path_waypoints(path, steps, centers, np.arange(a, b + 1))
        times[a + 1:b + 1] = np.hypot(*(W[1:] - W[:-1]).transpose(2, 0, 1)).max(1) / speed
        report(b, K + 1)
    np.cumsum(times[1:], out=times[1:])  # durations -> end times, in place
    return times


# ----------------------------------------------------------------------------- OMPL


def _ompl_path(valid, lever, step, start, goal, bounds, max_iterations, deadline, seed):
    """An SE(2) path from OMPL's RRTConnect, simplified, yaw unwrapped, or
    None; and the planner iterations used.

    ``valid(Q)`` tells which poses (k, 3) are valid; a motion is valid when
    its end and the states between, spaced so that no footprint point moves
    more than ``step`` (a point moves at most ``|dxy| + lever |dtheta|``),
    are valid -- checked in one vectorized call per motion.
    """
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
    # before any state space, sampler or planner exists: each RNG they create
    # takes its seed from this one
    ou.RNG.setSeed(int(seed) % (2**31 - 2) + 1)
    space = ob.SE2StateSpace()
    b = ob.RealVectorBounds(2)
    b.setLow(0, float(bounds[0]))
    b.setLow(1, float(bounds[1]))
    b.setHigh(0, float(bounds[2]))
    b.setHigh(1, float(bounds[3]))
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()

    def state(s):
        return (s.getX(), s.getY(), s.getYaw())

    ss.setStateValidityChecker(lambda s: bool(valid(np.array([state(s)]))[0]))

    class Motions(ob.MotionValidator):
        def checkMotion(self, s1, s2):
            a, c = np.array(state(s1)), np.array(state(s2))
            d = c - a
            d[2] = _wrap(d[2])  # the short way, as OMPL interpolates SO(2)
            move = float(np.hypot(d[0], d[1]) + lever * abs(d[2]))
            k = max(1, math.ceil(move / step))
            Q = a + np.arange(1, k + 1)[:, None] / k * d
            return bool(valid(Q).all())

    motions = Motions(si)
    si.setMotionValidator(motions)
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
    used = [0]

    def stop() -> bool:  # evaluated by the planner once per iteration
        used[0] += 1
        if used[0] > max_iterations:
            return True
        return deadline is not None and time.perf_counter() > deadline

    ss.solve(ob.PlannerTerminationCondition(stop))
    iterations = min(used[0], max_iterations)
    if not ss.haveExactSolutionPath():
        return None, iterations
    ss.simplifySolution()
    p = ss.getSolutionPath()
    out = np.array([state(p.getState(i)) for i in range(p.getStateCount())])
    # unwrap yaw so straight interpolation follows the short way
    out[:, 2] = np.unwrap(out[:, 2])
    out[:, 2] += np.round((start[2] - out[0, 2]) / (2 * np.pi)) * 2 * np.pi
    return out, iterations


def _default_cage(shape: Shape, radius: float, n_robots, subset, progress=None):
    """The formation (strategy and number of robots) with the largest
    smallest capturing disc, and its maximal discs."""
    from .discs import best_cage

    d = best_cage(shape, radius, n=n_robots, subset=subset, maximal=True, progress=progress)
    return (np.asarray(d.centers, float), np.asarray(d.radii, float),
            np.asarray(d.subset, float))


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
    max_iterations: int = 1000,
    planner_time: float | None = None,
    bounds=None,
    seed: int = 0,
    progress=None,
) -> TransportPlan:
    """Plan a moving-cage transport of ``shape`` from ``start`` to ``goal``.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object, in its own coordinates.
    goal, start : (x, y, theta)
        Object poses, ``theta`` in radians (``world = R(theta) p + (x, y)``).
    radius : float
        Robot radius ``r >= 0``.
    n_robots : int, optional
        Robots to use (``>= 3``); default the fewest the formation needs.
        With ``discs``, it must match their number.
    obstacles : sequence of (k, 2) polygons
        Static obstacles; planning among them uses OMPL.
    speed : float
        Largest robot speed (``> 0``).
    subset : optional
        Convex subset of the object, as in :func:`corral.check_capture`;
        default the one the cage was built with (a
        :class:`~corral.discs.CapturingDiscs` carries it), else as in
        :func:`corral.check_capture`.
    discs : (centers (n, 2), radii (n,)) or CapturingDiscs, optional
        ICDs in object coordinates, radii ``>= 0``; default
        :func:`corral.best_cage`, the formation whose maximal ICDs are
        largest.  Given discs are checked before planning: their centers
        must pass :func:`corral.check_capture` and the discs corral's exact
        sufficient condition of independent capturing discs (which every
        :func:`corral.capturing_discs` result passes); otherwise the plan
        fails with reason ``"discs-do-not-capture"``.
    clearance : float
        Required distance (``>= 0``) between the cage footprint and the
        obstacles; the footprint must be strictly farther (touching counts
        as a collision).
    max_iterations : int
        Planner iterations per attempt (``>= 1``) among obstacles; with
        the seed, this budget makes the plan the same on every run.
    planner_time : float, optional
        An opt-in safety cap in seconds per planner attempt (``> 0``).
        When it cuts the search short, the outcome depends on the machine's
        speed; leave it None for reproducible plans.
    bounds : (xmin, ymin, xmax, ymax), optional
        Planning area among obstacles (it must contain the start and goal
        positions); default the box around start, goal and obstacles.
    seed : int
        Seed (``>= 0``) of the planner's random generator.
    progress : callable, optional
        ``progress(done, total, stage)``, for a progress bar; nothing is
        printed.  Stages, in order: ``"choosing the cage"`` (the steps of
        :func:`corral.best_cage`, only when ``discs`` is None), ``"planning"`` (planner
        attempts done out of 3 among obstacles; 1 of 1 in free space) and
        ``"building the cage sequence"`` (ICD sets scheduled out of all).

    Returns
    -------
    TransportPlan
        Falsy when no plan was found, with ``reason`` one of
        ``"start-in-collision"``, ``"goal-in-collision"`` (checked exactly,
        for the object before the cage is chosen and for the whole cage
        footprint after), ``"discs-do-not-capture"``, ``"path-too-long"``
        (more than :data:`MAX_STEPS` ICD sets; refused before the sets are
        built) or ``"no-path"``, and ``detail`` saying why.

    Raises
    ------
    InvalidParameterError, InvalidShapeError
        A parameter is malformed (the message names it).
    MissingDependencyError
        Obstacles are given and OMPL is not installed.

    Examples
    --------
    >>> square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> centers = 1.9 * np.c_[np.cos(a), np.sin(a)]
    >>> plan = plan_transport(square, (3.0, 0.0, 0.0), radius=0.1,
    ...                       discs=(centers, np.full(8, 0.2)))
    >>> bool(plan), plan.reason, plan.steps, bool(plan.validate())
    (True, 'ok', 18, True)
    >>> far = plan_transport(square, (1e12, 0.0, 0.0), radius=0.1,
    ...                      discs=(centers, np.full(8, 0.2)))
    >>> bool(far), far.reason
    (False, 'path-too-long')
    """
    t_start = time.perf_counter()
    # ---- parameters, all before any work
    A = as_shape(shape)
    r = as_nonnegative(radius, "radius")
    q_s, q_g = as_pose(start, name="start"), as_pose(goal, name="goal")
    if n_robots is not None:
        n_robots = as_int(n_robots, "n_robots", low=3)
    speed = as_positive(speed, "speed")
    clearance = as_nonnegative(clearance, "clearance")
    max_iterations = as_int(max_iterations, "max_iterations", low=1)
    if planner_time is not None:
        planner_time = as_positive(planner_time, "planner_time")
    seed = as_int(seed, "seed", low=0)
    if progress is not None and not callable(progress):
        raise InvalidParameterError(f"progress must be callable, got {progress!r}")
    if bounds is not None:
        bounds = _as_bounds(bounds, q_s, q_g)
    user = None if discs is None else _as_discs(discs, n_robots)
    obs = _as_obstacles(obstacles)

    def report(done, total, stage):
        if progress is not None:
            progress(done, total, stage)

    empty2 = np.empty((0, 2))
    cage = [empty2, np.empty(0), empty2]  # centers, radii, subset once chosen
    counters = {"iterations": 0, "ompl": 0.0}

    def fail(reason, detail):
        return TransportPlan(False, reason, detail, A, r, np.empty((0, 3)),
                             np.empty(0, np.int64), cage[0], cage[1], cage[2], np.empty(0),
                             q_g, np.array([np.inf, np.inf]), obs, clearance, speed, seed,
                             counters["iterations"], time.perf_counter() - t_start,
                             counters["ompl"])

    def too_long(sets):
        return fail("path-too-long",
                    f"the path needs at least {sets:.4g} ICD sets, more than the limit "
                    f"MAX_STEPS = {MAX_STEPS}; split the transport into shorter legs or "
                    "use larger discs")

    with np.errstate(over="ignore"):
        dxy = float(np.hypot(*(q_g[:2] - q_s[:2])))
    moves = bool(dxy > 0 or _wrap(q_g[2] - q_s[2]) != 0)

    # ---- far goals are refused at once: a lower bound on the sets needed
    if user is None:
        from .width import width

        # every ICD radius is below W + 2r (the gap rule), and W is at most
        # the width of the object's hull
        rho_hi = float(width(A.exterior).value) + 2 * r
    else:
        rho_hi = float(user[1].min())  # shrinking the discs only adds sets
    if rho_hi > 0:
        with np.errstate(over="ignore", invalid="ignore"):
            least = dxy / (_STEP * rho_hi)
        if not least <= MAX_STEPS:
            return too_long(least)

    # ---- the object itself at start and goal, exactly, before the cage
    if obs:
        for q, name in ((q_s, "start"), (q_g, "goal")):
            why = _object_collision(A.exterior, obs, q, clearance, name)
            if why is not None:
                return fail(f"{name}-in-collision", why)

    # ---- the cage
    if user is None:
        report(0, 1, "choosing the cage")
        centers, radii, B = _default_cage(
            A, r, n_robots, subset, lambda d, t: report(d, t, "choosing the cage"))
        report(1, 1, "choosing the cage")
        shrunk = _separate(centers, radii, r)
        if shrunk is None:  # pragma: no cover - best_cage keeps robots apart
            raise InfeasibleError("the chosen cage puts two robots closer than 2r")
        radii = shrunk
        cage[:] = [centers, radii, B]
    else:
        centers, radii, sub = user
        shrunk = _separate(centers, radii, r)  # None: centers closer than 2r
        radii = radii if shrunk is None else shrunk
        B, problem = _capture_problem(A, subset, r, centers, radii, sub)
        cage[:] = [centers, radii, B]
        if problem is None and shrunk is None:  # pragma: no cover - check_capture sees it
            problem = "two disc centers are closer than 2r: the robots would collide"
        if problem is not None:
            return fail("discs-do-not-capture", problem)
    if not radii.min() > 0 and moves:
        return fail("no-path", f"disc {int(np.argmin(radii))} has radius 0: the cage cannot "
                               "move (consecutive ICD sets would not overlap)")
    rho_min = float(radii.min())
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        least = dxy / (_STEP * rho_min) if rho_min > 0 else 0.0
    if not least <= MAX_STEPS:
        return too_long(least)

    # ---- the path of the object
    if obs:
        fp = _Footprint(A.exterior, centers, radii, r, obs)
        reach = float(np.hypot(*centers.T).max() + radii.max() + r)
        for q, name in ((q_s, "start"), (q_g, "goal")):
            c = float(fp.clearance(q)[0])
            if not c > clearance:
                return fail(f"{name}-in-collision",
                            f"the cage footprint (object and discs grown by r) at the {name} "
                            f"pose is {c:.6g} from the obstacles"
                            + (f"; clearance {clearance:.6g} required" if clearance else
                               "; it must not touch them"))
    if obs and moves:
        if bounds is None:
            allpts = np.vstack([np.concatenate(obs), [q_s[:2], q_g[:2]]])
            lo, hi = allpts.min(0) - 2 * reach, allpts.max(0) + 2 * reach
            bounds = (lo[0], lo[1], hi[0], hi[1])
        path, detail = None, None
        report(0, _ATTEMPTS, "planning")
        for attempt in range(_ATTEMPTS):
            pad = _PAD * reach * 0.5**attempt
            path, detail = _plan_among_obstacles(
                fp, q_s, q_g, bounds, clearance, pad, max_iterations, planner_time,
                seed + attempt, counters)
            report(attempt + 1, _ATTEMPTS, "planning")
            if path is not None or detail == "path-too-long":
                break
        if path is None:
            if detail == "path-too-long":
                return too_long(counters["sets"])
            cap = f" or {planner_time:g} s" if planner_time is not None else ""
            return fail("no-path",
                        f"no collision-free cage path found in {_ATTEMPTS} planner attempts "
                        f"of {max_iterations} iterations{cap} each (seed {seed})")
    else:  # a straight segment
        report(0, 1, "planning")
        g = q_g.copy()
        g[2] = q_s[2] + _wrap(q_g[2] - q_s[2])
        path = np.array([q_s, g])
        report(1, 1, "planning")
    steps = _segment_steps(path, centers, radii)
    total = float(steps.sum()) + 1
    if not total <= MAX_STEPS:
        return too_long(total)

    # ---- the schedule
    steps = steps.astype(np.int64)
    stage = "building the cage sequence"
    times = _schedule(path, steps, centers, speed, lambda done, tot: report(done, tot, stage))
    last = path[-1]
    err = np.array([float(np.hypot(*(last[:2] - q_g[:2]))), abs(float(_wrap(last[2] - q_g[2])))])
    length = float(np.hypot(*np.diff(path[:, :2], axis=0).T).sum())
    detail = (f"{int(total)} ICD sets of {len(radii)} discs carry the object along a path "
              f"of length {length:.6g} in time {float(times[-1]):.6g}")
    return TransportPlan(True, "ok", detail, A, r, path, steps, centers, radii, B, times, q_g,
                         err, obs, clearance, speed, seed, counters["iterations"],
                         time.perf_counter() - t_start, counters["ompl"])


def _plan_among_obstacles(fp, q_s, q_g, bounds, clearance, pad, max_iterations,
                          planner_time, seed, counters):
    """One planner attempt with extra margin ``pad``: (path, None), or
    (None, why) with why "no-path" or "path-too-long".

    A state's required clearance is ``clearance + pad * min(1, d_s / L,
    d_g / L)``, where ``d_s`` and ``d_g`` bound how far any footprint point
    is from where it is at the start and at the goal (``|dxy| + lever
    |dtheta|``) and ``L = 2 pad``: the start and goal need only
    ``clearance`` (they were checked exactly), and a footprint moving away
    from an obstacle outruns the margin.  Motions are checked at states
    where the footprint moves by at most ``pad / 2``, so every point of the
    path is within ``pad / 4`` of a checked state.  The poses of the cut
    path are then re-checked exactly.
    """
    ramp = 2.0 * pad

    def valid(Q):  # (k, 3) -> (k,) bool
        ds = np.hypot(Q[:, 0] - q_s[0], Q[:, 1] - q_s[1]) + fp.lever * np.abs(
            _wrap(Q[:, 2] - q_s[2]))
        dg = np.hypot(Q[:, 0] - q_g[0], Q[:, 1] - q_g[1]) + fp.lever * np.abs(
            _wrap(Q[:, 2] - q_g[2]))
        return fp.clear(Q, clearance + pad * np.minimum(1.0, np.minimum(ds, dg) / ramp))

    deadline = None if planner_time is None else time.perf_counter() + planner_time
    t0 = time.perf_counter()
    found, used = _ompl_path(valid, fp.lever, 0.5 * pad, q_s, q_g, bounds, max_iterations,
                             deadline, seed)
    counters["ompl"] += time.perf_counter() - t0
    counters["iterations"] += used
    if found is None:
        return None, "no-path"
    found[0], found[-1] = q_s, np.r_[q_g[:2], found[-1, 2]]
    steps = _segment_steps(found, fp.centers, fp.radii)
    counters["sets"] = float(steps.sum()) + 1
    if not counters["sets"] <= MAX_STEPS:
        return None, "path-too-long"
    steps = steps.astype(np.int64)
    K = int(steps.sum())
    for a in range(0, K + 1, _CHUNK):
        poses = _path_poses(found, steps, np.arange(a, min(K + 1, a + _CHUNK)))
        if not fp.clear(poses, clearance).all():
            return None, "no-path"
    return found, None
