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

:func:`plan_transport` runs in small steps, each of which may end the run
with a failed plan (a falsy :class:`TransportPlan` whose ``reason`` is one of
:data:`REASONS`): far goals are refused from a lower bound on the sets they
need; the object is checked at the start and goal; the cage is chosen
(:func:`corral.best_cage`) or the given discs are checked; the object's path
is planned (a straight SE(2) segment in free space, OMPL among obstacles);
the path is cut into ICD sets and scheduled.  :meth:`TransportPlan.validate`
re-checks a plan independently and answers with a :class:`PlanCheck`.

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
Among obstacles the object's path comes from OMPL (RRTConnect): first a path
that keeps the start's heading, searched in the plane (turning, if it must, on
the spot at the goal), and only when none is found an SE(2) path.  A loose
cage carries an object along but cannot make it follow a turn, and RRTConnect
in SE(2) samples headings at random (an L bracket's slalom plan turned it by 5
radians on the way).  A state is valid when the cage footprint -- the object
at its nominal pose and every ICD grown by the robot radius -- is farther than
``clearance`` from the obstacles.  OMPL checks motions at a resolution, not
continuously, so the planner asks for a little extra clearance; that margin
grows from zero at the start and at the goal (which are checked exactly,
without it) to its full value a short way from them.  The discrete cage of the final plan is then
re-checked exactly.  The planner's seed is drawn from ``rng`` and it stops
after a number of iterations, so the same input gives the same plan on every
run; a budget in seconds is only an opt-in safety cap.  Robots never overlap
each other: the discs are shrunk, if needed, so that any two robots in two
different discs are >= 2r apart.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import partial
from typing import NamedTuple

import numpy as np

from ._checks import (as_bool, as_int, as_nonnegative, as_positive, as_radius, as_rng, freeze,
                      plain_fields)
from ._geometry import close_pairs, signed_area
from .capture import check_capture, check_capture_batch
from .discs import best_cage, is_capturing
from .errors import InfeasibleError, InvalidParameterError, MissingDependencyError
from .shapes import Shape, as_pose, as_shape, to_frame, transform_points
from .tolerance import Tolerance, as_tolerance
from .verify import caged_region
from .width import width

__all__ = [
    "CHECK_REASONS",
    "MAX_STEPS",
    "REASONS",
    "CageDiscs",
    "PlanCheck",
    "TransportPlan",
    "plan_transport",
]

#: The largest number of ICD sets a plan may have; longer paths are refused
#: with reason ``"path-too-long"`` before any set is built (a plan costs about
#: 8 bytes per set, plus the work of validating it).
MAX_STEPS = 1_000_000

#: Every value of :attr:`TransportPlan.reason`: ``"ok"`` (a plan), or why
#: there is none: ``"start-in-collision"`` and ``"goal-in-collision"`` (the
#: object or the cage footprint meets an obstacle there),
#: ``"discs-do-not-capture"`` (given discs fail the capture check or the
#: independent-discs condition), ``"path-too-long"`` (more than
#: :data:`MAX_STEPS` ICD sets) and ``"no-path"`` (no collision-free path
#: found, or discs of radius 0 that cannot move) and ``"rattle-unbounded"``
#: (a jam-free plan was asked for, but the rattle region could not be
#: certified: robots too small for their discs, or the robots' cores do not
#: cage the object).
REASONS = ("ok", "start-in-collision", "goal-in-collision", "discs-do-not-capture",
           "path-too-long", "no-path", "rattle-unbounded")

#: Every value of :attr:`PlanCheck.reason`, in the order the checks run:
#: ``"ok"``, ``"discs-not-capturing"`` (a sampled robot choice inside the
#: discs does not capture), ``"sets-not-overlapping"`` (a disc moves off its
#: previous set), ``"waypoint-outside-disc"``, ``"too-fast"`` (a robot would
#: exceed the speed), ``"robots-can-touch"``, ``"meets-obstacle"``,
#: ``"sample-outside-disc"`` (a robot sampled in time lies outside its
#: disc), ``"start-missed"`` and ``"goal-missed"`` (the first or last set's
#: pose is not the start or the goal within the tolerance) and, for jam-free
#: plans, ``"rattle-hits-obstacle"`` (the rattle region, moved with the cage,
#: comes closer to an obstacle than the clearance).
CHECK_REASONS = ("ok", "discs-not-capturing", "sets-not-overlapping", "waypoint-outside-disc",
                 "too-fast", "robots-can-touch", "meets-obstacle", "sample-outside-disc",
                 "start-missed", "goal-missed", "rattle-hits-obstacle")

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

#: Smallest relative shrink of the discs that keep robots apart, whatever the
#: tolerance: a few rounding errors of the shrunk radii.
_SHRINK_FLOOR = 4 * np.finfo(float).eps

#: Planner seeds are drawn in ``[0, _SEED_RANGE)``; OMPL takes seeds in
#: ``[1, _SEED_RANGE - 1]``.
_SEED_RANGE = 2**31

#: A long motion's poses are first checked at this stride (a blocked motion
#: usually shows there), then all of them.
_COARSE_STRIDE = 16

#: Jam-free plans keep every disc radius at most this fraction of the robot radius,
#: so that each robot's body always covers a core about its disc's center.
_JAM_DISC = 0.5

#: A jam-free plan whose default cage finds no way among the obstacles tries
#: a tighter one: every strategy and clearance (fractions of ``W + 2r``) with
#: up to this many robots beyond the strategy's fewest.
_TIGHT_EXTRA = 6
_TIGHT_CLEARANCES = (0.0, 0.1, 0.25)

#: The tighter cage's smallest (uniform) disc, as a fraction of the jam-free
#: radius ``_JAM_DISC r``: smaller discs would need many more ICD sets.
_TIGHT_DISC = 0.5

#: Rattle regions proved, at most, while choosing the tighter cage.
_TIGHT_PROOFS = 12

#: Orientation intervals of the first pass of the rattle region's proof.
_RATTLE_RESOLUTION = 64

#: The rattle ring is simplified within this fraction of its reach (and grown back).
_RATTLE_SIMPLIFY = 0.005

#: Progress stages of :func:`plan_transport`, in order.
_CHOOSING, _PLANNING, _BUILDING = "choosing the cage", "planning", "building the cage sequence"


class CageDiscs(NamedTuple):
    """The ICDs in force at some time, in world coordinates (see
    :meth:`TransportPlan.discs_at`).

    Attributes
    ----------
    centers : (n, 2) float array
        Disc centers; ``(..., n, 2)`` when asked for an array of times.
    radii : (n,) float array
        Disc radii (the same at every time).
    """

    centers: np.ndarray
    radii: np.ndarray


@dataclass(frozen=True)
class PlanCheck:
    """Result of :meth:`TransportPlan.validate`; truthy iff every check holds.

    Attributes
    ----------
    ok : bool
        True when the plan passed every check.
    reason : str
        ``"ok"`` or the first failed check, one of :data:`CHECK_REASONS`.
    detail : str
        One sentence on the outcome (by how much a check failed).
    min_disc_overlap : float
        Smallest ``rho_i^k + rho_i^{k+1} - |c_i^k - c_i^{k+1}|`` (> 0).
    min_robot_separation : float
        Smallest distance between two robots' discs of any step, minus 2r.
    min_obstacle_clearance : float
        Smallest distance of the cage footprint from an obstacle (inf
        without obstacles).
    min_rattle_clearance : float
        Smallest distance of the rattle region from an obstacle over the
        whole motion (see :attr:`TransportPlan.rattle`; inf without
        obstacles, nan for a plan that is not jam-free).
    """

    ok: bool
    reason: str
    detail: str
    min_disc_overlap: float
    min_robot_separation: float
    min_obstacle_clearance: float
    min_rattle_clearance: float = float("nan")

    def __bool__(self) -> bool:
        return bool(self.ok)

    def to_dict(self) -> dict:
        """Plain-JSON form (infinite clearances stay ``inf`` floats)."""
        return plain_fields(self)


class _SetScan(NamedTuple):
    """The worst values over all ICD sets of a plan (see :meth:`TransportPlan.validate`)."""

    overlap: float  # smallest 2 rho_i - |c_i^k - c_i^{k+1}|
    apart: bool  # some disc moved and does not meet its next set's disc
    outside: float  # largest waypoint distance from its disc's center, minus the radius
    overspeed: float  # largest move minus speed times the step's duration
    clearance: float  # smallest footprint clearance (inf without obstacles)

    @staticmethod
    def merge(a: _SetScan, b: _SetScan) -> _SetScan:
        return _SetScan(min(a.overlap, b.overlap), a.apart or b.apart,
                        max(a.outside, b.outside), max(a.overspeed, b.overspeed),
                        min(a.clearance, b.clearance))


@dataclass(frozen=True, eq=False)
class TransportPlan:
    """A moving-cage plan; truthy iff a plan was found.

    The ICD sets are stored as a path and a schedule; :attr:`poses` and
    :attr:`waypoints` build the full arrays, the queries (:meth:`robots_at`,
    :meth:`discs_at`, :meth:`pose_at`, :meth:`set_pose`) compute only what
    they are asked for.  Arrays are read-only.

    Attributes
    ----------
    success : bool
        True when the plan reaches the goal.
    reason : str
        A short code, one of :data:`REASONS`.
    detail : str
        One sentence on the outcome (which obstacle, which gap, how long).
    shape : Shape
        The object, in its own coordinates (pose ``(0, 0, 0)``).
    radius : float
        Robot radius.
    start, goal : (3,) float array
        The requested start and goal poses.
    path : (P, 3) float array
        The object's path: poses ``(x, y, theta)`` (radians) joined by
        straight SE(2) segments, from the start to the goal (empty when no
        plan was found).
    segment_steps : (P - 1,) int array
        ICD sets on each segment: segment ``j`` is cut into
        ``segment_steps[j]`` equal parts whose ends are the sets' poses.
    times : (K + 2,) float array
        Start time of each step (and the end time); step ``k`` runs from
        ``times[k]`` to ``times[k + 1]`` inside the ICD set of pose ``q_k``.
    disc_centers : (n, 2) float array
        ICD centers in object coordinates; at pose ``q`` they are
        ``R(theta) c + (x, y)`` (empty when the cage was not chosen).
    disc_radii : (n,) float array
        ICD radii.
    subset : (k, 2) float array
        The convex subset ``B`` of the object the discs capture through:
        :func:`corral.check_capture` with ``subset=plan.subset`` agrees with
        the plan (empty when the cage was not chosen).
    goal_error : (2,) float array
        Distance and angle (radians) between ``q_K`` and the goal (inf
        without a plan).
    obstacles : tuple of (m, 2) float arrays
        The obstacles.
    clearance : float
        The required distance between the cage footprint and the obstacles.
    speed : float
        The largest robot speed the schedule respects.
    tolerance : Tolerance
        The tolerance policy the plan was made with (and is validated with).
    planner_seed : int
        The seed of the planner among obstacles, drawn from ``rng``.
    planner_iterations : int
        Planner iterations used over all attempts (0 in free space).
    planning_time : float
        Seconds spent planning (OMPL included); a measurement, not part of
        the plan.
    ompl_time : float
        Seconds spent inside OMPL (0 in free space); a measurement.
    jam_free : bool
        Whether the plan keeps the rattle region clear of the obstacles.
    rattle : (m, 2) float array
        The rattle region in object coordinates (a closed ring, no repeated
        vertex): every placement the object can reach inside the cage, moved
        with the cage (see :func:`plan_transport`); empty when not jam-free.
    rattle_radius : float
        The core radius the rattle region was proven with (0 when not
        jam-free).
    min_rattle_clearance : float
        Smallest distance of the rattle region from the obstacles over the
        whole motion (inf without obstacles, nan when not jam-free).
    walls : (m, 2) float array
        For a cage closed by walls (:func:`corral.barrier_discs.plan_slide`):
        the wall discs of its cycle in object coordinates, radius ``r``,
        fixed in the cage (empty otherwise).
    wall_cycle : (n + m,) int array
        That cycle, as indices into ``[disc_centers; walls]`` (empty otherwise).
    """

    success: bool
    reason: str
    detail: str
    shape: Shape = field(repr=False)
    radius: float
    start: np.ndarray
    goal: np.ndarray
    path: np.ndarray = field(repr=False)
    segment_steps: np.ndarray = field(repr=False)
    times: np.ndarray = field(repr=False)
    disc_centers: np.ndarray
    disc_radii: np.ndarray
    subset: np.ndarray = field(repr=False)
    goal_error: np.ndarray
    obstacles: tuple = field(repr=False)
    clearance: float
    speed: float
    tolerance: Tolerance = field(repr=False)
    planner_seed: int
    planner_iterations: int
    planning_time: float
    ompl_time: float
    jam_free: bool = False
    rattle: np.ndarray = field(default_factory=lambda: np.empty((0, 2)), repr=False)
    rattle_radius: float = 0.0
    min_rattle_clearance: float = float("nan")
    walls: np.ndarray = field(default_factory=lambda: np.empty((0, 2)), repr=False)
    wall_cycle: np.ndarray = field(default_factory=lambda: np.empty(0, np.int64), repr=False)

    def __post_init__(self) -> None:
        freeze(self)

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

    def discs_at(self, t) -> CageDiscs:
        """The ICDs in force at time ``t``, in world coordinates.

        Times are clamped to ``[0, duration]`` as in :meth:`robots_at`.

        Returns
        -------
        CageDiscs
            ``(centers, radii)``: centers (n, 2), or (..., n, 2) for an
            array of times, and radii (n,).

        Raises
        ------
        InfeasibleError
            The plan failed.
        """
        self._require_plan("give the discs in force")
        return CageDiscs(transform_points(self.disc_centers, self.pose_at(t)), self.disc_radii)

    # -------------------------------------------------------------- checks
    def validate(self, *, samples: int = 0, icd_samples: int = 2000, rng=0,
                 tolerance=None) -> PlanCheck:
        """Re-check the whole plan independently of how it was made.

        Checks, in the order of :data:`CHECK_REASONS`: the discs are
        capturing discs, re-checked by :func:`corral.check_capture_batch`
        (with the plan's subset) on ``icd_samples`` random robot choices
        inside them (plus the centers) -- a test, not a proof: the proof is
        the check of :func:`plan_transport` before planning; consecutive ICD
        sets overlap disc by disc (or coincide); each step's straight robot
        moves start and end inside that step's discs (hence stay inside:
        discs are convex) and respect the speed; robots of different discs
        can never touch; the cage footprint of every set is clear of the
        obstacles; with ``samples > 0``, the robots at that many times lie
        in their discs; the first set's pose is the start and the last
        set's pose the goal, within the tolerance (distance within its
        margin at the scale of the plan, angle within ``tolerance.angle``).
        Work and memory are linear in the number of sets, handled a chunk
        at a time.

        Parameters
        ----------
        samples : int
            Times (``>= 0``) at which the robots are placed and checked.
        icd_samples : int
            Random robot choices (``>= 0``) inside the discs to check.
        rng : numpy.random.Generator, int or None
            Randomness of the robot choices (default 0: the same check
            every time).
        tolerance : Tolerance or float, optional
            The tolerance policy; default the plan's own.

        Returns
        -------
        PlanCheck
            Truthy iff every check holds.

        Raises
        ------
        InfeasibleError
            The plan failed: there is nothing to validate.
        InvalidParameterError
            A parameter is malformed.
        """
        self._require_plan("validate")
        samples = as_int(samples, "samples", low=0)
        icd_samples = as_int(icd_samples, "icd_samples", low=0)
        gen = as_rng(rng)
        tol = self.tolerance if tolerance is None else as_tolerance(tolerance)
        scan = self._scan()
        separation = _robot_separation(self.disc_centers, self.disc_radii, self.radius)
        rattle = self._rattle_clearance()
        failure = (self._first_failure(scan, separation, tol, samples, icd_samples, gen)
                   or self._rattle_failure(rattle, tol))
        reason, detail = failure or ("ok", f"all {self.steps} ICD sets of the plan pass "
                                           "every check")
        return PlanCheck(ok=failure is None, reason=reason, detail=detail,
                         min_disc_overlap=scan.overlap, min_robot_separation=separation,
                         min_obstacle_clearance=scan.clearance, min_rattle_clearance=rattle)

    def _rattle_clearance(self) -> float:
        """The rattle region's smallest clearance over the motion (nan when
        not jam-free, inf without obstacles)."""
        if not self.jam_free:
            return float("nan")
        return _rattle_clearance(self.rattle, _obstacle_union(self.obstacles), self.path,
                                 self.segment_steps)

    def _rattle_failure(self, rattle: float, tol: Tolerance):
        """The rattle check as (code, detail), or None."""
        if not self.jam_free or not rattle < self.clearance - tol.margin(self._scale()):
            return None
        return ("rattle-hits-obstacle", f"the rattle region comes {rattle:.6g} from the "
                                        f"obstacles; clearance {self.clearance:.6g} required")

    def _scale(self) -> float:
        """The length scale of the plan's comparisons."""
        return max(1.0, float(np.abs(self.path[:, :2]).max())
                   + float(np.hypot(*self.disc_centers.T).max()))

    def _first_failure(self, scan: _SetScan, separation: float, tol: Tolerance, samples: int,
                       icd_samples: int, rng: np.random.Generator):
        """The first failed check as (code, detail), or None."""
        margin = tol.margin(self._scale())
        if not self._discs_capture(icd_samples, rng, tol):
            return ("discs-not-capturing", f"some of {icd_samples} robot choices inside the "
                                           "discs do not capture the object")
        if scan.apart:
            return ("sets-not-overlapping", "a disc moves off its disc of the previous ICD set")
        if scan.outside > margin:
            return ("waypoint-outside-disc",
                    f"a robot waypoint lies {scan.outside:.3g} outside its disc")
        if scan.overspeed > margin:
            return ("too-fast", f"a robot moves {scan.overspeed:.3g} farther in a step than "
                                f"speed {self.speed:g} allows")
        if separation < -margin:
            return ("robots-can-touch",
                    f"robots in two discs can come {-separation:.3g} closer than 2r")
        if scan.clearance < self.clearance - margin:
            return ("meets-obstacle", f"the cage footprint comes {scan.clearance:.6g} from the "
                                      f"obstacles; clearance {self.clearance:.6g} required")
        if samples:
            outside = self._sampled_outside(samples)
            if outside > margin:
                return ("sample-outside-disc",
                        f"a robot sampled in time lies {outside:.3g} outside its disc")
        for k, end, pose in ((0, "start", self.start), (self.steps - 1, "goal", self.goal)):
            dist, angle = _pose_error(self.set_pose(k), pose)
            if not (dist <= margin and angle <= tol.angle):
                return (f"{end}-missed", f"ICD set {k} is {dist:.3g} and {angle:.3g} rad from "
                                         f"the {end} pose")
        return None

    def _scan(self) -> _SetScan:
        """The worst values over every ICD set, a chunk of sets at a time."""
        K = self.steps - 1
        obs = _obstacle_union(self.obstacles)
        scan = _SetScan(np.inf, False, -np.inf, -np.inf, np.inf)
        for a in range(0, K + 1, _CHUNK):
            scan = _SetScan.merge(scan, self._scan_chunk(a, min(K + 1, a + _CHUNK), obs))
        if K == 0 or scan.overlap == np.inf:
            scan = scan._replace(overlap=float(2 * self.disc_radii.min()))
        return scan

    def _scan_chunk(self, a: int, b: int, obs) -> _SetScan:
        """The worst values over steps (and sets) ``a .. b - 1``."""
        rho, K = self.disc_radii, self.steps - 1
        ks = np.arange(a, b)
        both = self._centers(np.minimum(np.arange(a, b + 1), K))  # sets a .. b (K at most)
        C = both[:-1]
        overlap, apart = np.inf, False
        if K > 0:
            d = np.hypot(*(both[1:] - C)[: min(b, K) - a].transpose(2, 0, 1))
            overlap = float((2 * rho - d).min(initial=np.inf))
            apart = bool(((2 * rho - d <= 0) & (d > 0)).any())
        W = self._waypoints(np.arange(a, b + 1))  # step k: W[k] -> W[k + 1] inside set k
        outside = max(float((np.hypot(*(w - C).transpose(2, 0, 1)) - rho).max())
                      for w in (W[:-1], W[1:]))
        move = np.hypot(*(W[1:] - W[:-1]).transpose(2, 0, 1)).max(1)
        overspeed = float((move - self.speed * np.diff(self.times[a:b + 1])).max())
        clearance = np.inf
        if obs is not None:
            clearance = float(_footprint_clearance(self.shape.exterior, self.disc_centers, rho,
                                                   self.radius, obs, self.set_pose(ks)).min())
        return _SetScan(overlap, apart, outside, overspeed, clearance)

    def _sampled_outside(self, samples: int) -> float:
        """Largest distance of a robot, at ``samples`` times, outside its disc."""
        ts = np.linspace(0, self.duration, samples)
        P = self.robots_at(ts)
        C = self._centers(self.set_index_at(ts))
        return float((np.hypot(*(P - C).transpose(2, 0, 1)) - self.disc_radii).max())

    def _disc_choices(self, k: int, rng: np.random.Generator) -> np.ndarray:
        """The centers and ``k`` random robot choices inside the discs, half
        of them on the disc boundaries: (k + 1, n, 2)."""
        n = len(self.disc_radii)
        ang = rng.uniform(0, 2 * np.pi, (k, n))
        rad = self.disc_radii * np.sqrt(rng.uniform(0, 1, (k, n)))
        rad[: k // 2] = self.disc_radii
        P = self.disc_centers + np.stack([rad * np.cos(ang), rad * np.sin(ang)], -1)
        return np.concatenate([self.disc_centers[None], P])

    def _discs_capture(self, k: int, rng: np.random.Generator, tol: Tolerance) -> bool:
        """Whether ``k`` random robot choices inside the discs (half of them on
        the disc boundaries), and the centers, all capture the object."""
        if len(self.walls):  # a cage closed by walls: its cycle, and every step
            from .barrier_discs import slide_captures

            return slide_captures(self, k, rng, tol)
        return bool(check_capture_batch(self.shape, self._disc_choices(k, rng), self.radius,
                                        subset=self.subset, tolerance=tol).all())

    def to_dict(self) -> dict:
        """Plain-JSON form: every field (the poses follow from ``path`` and
        ``segment_steps``, see :meth:`set_pose`), and ``steps``."""
        return {
            "success": bool(self.success),
            "reason": self.reason,
            "detail": self.detail,
            "shape": self.shape.to_dict(),
            "radius": float(self.radius),
            "start": self.start.tolist(),
            "goal": self.goal.tolist(),
            "steps": self.steps,
            "path": self.path.tolist(),
            "segment_steps": self.segment_steps.tolist(),
            "times": self.times.tolist(),
            "disc_centers": self.disc_centers.tolist(),
            "disc_radii": self.disc_radii.tolist(),
            "subset": self.subset.tolist(),
            "goal_error": self.goal_error.tolist(),
            "obstacles": [o.tolist() for o in self.obstacles],
            "clearance": float(self.clearance),
            "speed": float(self.speed),
            "tolerance": self.tolerance.to_dict(),
            "planner_seed": int(self.planner_seed),
            "planner_iterations": int(self.planner_iterations),
            "planning_time": float(self.planning_time),
            "ompl_time": float(self.ompl_time),
            "jam_free": bool(self.jam_free),
            "rattle": self.rattle.tolist(),
            "rattle_radius": float(self.rattle_radius),
            "min_rattle_clearance": float(self.min_rattle_clearance),
            "walls": self.walls.tolist(),
            "wall_cycle": self.wall_cycle.tolist(),
        }


def _robot_separation(centers: np.ndarray, radii: np.ndarray, r: float) -> float:
    """Smallest distance between two discs, minus 2r: how close robots in two
    different discs can come, beyond touching (inf for fewer than 2 discs)."""
    i, j, d = close_pairs(centers, np.inf)  # every pair
    return float((d - radii[i] - radii[j] - 2 * r).min(initial=np.inf))


def _pose_error(q: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    """Distance and angle (radians, the short way) from pose q to target."""
    return (float(np.hypot(*(q[:2] - target[:2]))), abs(float(_wrap(q[2] - target[2]))))


# ----------------------------------------------------------------------------- request


class _Cage(NamedTuple):
    """ICDs in object coordinates and the convex subset they capture through."""

    centers: np.ndarray  # (n, 2)
    radii: np.ndarray  # (n,)
    subset: np.ndarray | None  # (k, 2); None for given discs without a subset

    @staticmethod
    def none() -> _Cage:
        return _Cage(np.empty((0, 2)), np.empty(0), np.empty((0, 2)))


class _Request(NamedTuple):
    """The validated parameters of :func:`plan_transport`."""

    shape: Shape
    radius: float
    start: np.ndarray
    goal: np.ndarray
    n: int | None
    obstacles: tuple
    speed: float
    subset: object
    given: _Cage | None  # the discs passed in, if any
    clearance: float
    max_iterations: int
    planner_time: float | None
    bounds: np.ndarray | None
    seed: int
    tolerance: Tolerance
    jam_free: bool


def _request(shape, goal, radius, *, n, start, obstacles, speed, subset, discs, clearance,
             max_iterations, planner_time, bounds, rng, tolerance, progress,
             jam_free) -> _Request:
    """Every parameter checked, before any work; arrays are private copies."""
    A, r = as_shape(shape), as_radius(radius)
    q_s = np.array(as_pose(start, name="start"))
    q_g = np.array(as_pose(goal, name="goal"))
    if n is not None:
        n = as_int(n, "n", low=3)
    speed = as_positive(speed, "speed")
    clearance = as_nonnegative(clearance, "clearance")
    max_iterations = as_int(max_iterations, "max_iterations", low=1)
    if planner_time is not None:
        planner_time = as_positive(planner_time, "planner_time")
    seed = int(as_rng(rng).integers(_SEED_RANGE))
    if progress is not None and not callable(progress):
        raise InvalidParameterError(f"progress must be callable, got {progress!r}")
    obstacles = _as_obstacles(obstacles)
    jam_free = bool(obstacles) if jam_free is None else as_bool(jam_free, "jam_free")
    return _Request(
        shape=A, radius=r, start=q_s, goal=q_g, n=n, obstacles=obstacles, jam_free=jam_free,
        speed=speed, subset=subset, given=None if discs is None else _as_discs(discs, n),
        clearance=clearance, max_iterations=max_iterations, planner_time=planner_time,
        bounds=None if bounds is None else _as_bounds(bounds, q_s, q_g), seed=seed,
        tolerance=as_tolerance(tolerance))


def _as_bounds(bounds, q_s, q_g) -> np.ndarray:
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


def _disc_arrays(discs):
    """Centers, radii and subset of ``discs`` as given (a CapturingDiscs or a pair)."""
    if hasattr(discs, "centers") and hasattr(discs, "radii"):
        return discs.centers, discs.radii, getattr(discs, "subset", None)
    try:
        centers, radii = discs
    except (TypeError, ValueError):
        raise InvalidParameterError(
            "discs must be (centers (n, 2), radii (n,)) or a CapturingDiscs, "
            f"got {type(discs).__name__}") from None
    return centers, radii, None


def _as_discs(discs, n) -> _Cage:
    """The given discs, checked, as private float arrays."""
    centers, radii, sub = _disc_arrays(discs)
    try:
        centers = np.array(centers, dtype=np.float64)
        radii = np.array(radii, dtype=np.float64)
        sub = None if sub is None else np.array(sub, dtype=np.float64)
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
    if n is not None and n != len(centers):
        raise InvalidParameterError(f"n must match the {len(centers)} discs given, got {n}")
    return _Cage(centers, radii, sub)


def _as_obstacles(obstacles) -> tuple:
    return tuple(np.array(as_shape(o, name=f"obstacle {i}").exterior)
                 for i, o in enumerate(obstacles or ()))


def _capture_problem(A: Shape, subset, r: float, centers, radii, tol: Tolerance):
    """The subset the discs capture through, and None when they are
    independent capturing discs, else a sentence on what fails."""
    res = check_capture(A, centers, r, subset=subset, tolerance=tol)
    B = np.array(res.subset, dtype=np.float64)
    if not res:
        return B, f"the disc centers do not capture the object ({res.reason}: {res.detail})"
    if not is_capturing(A, centers, radii, r, subset=B, tolerance=tol):
        return B, ("the disc centers capture the object, but the discs fail the sufficient "
                   "condition of independent capturing discs (some robot choice inside "
                   "them may let it escape); corral.capturing_discs gives discs that pass")
    return B, None


def _default_cage(shape: Shape, radius: float, n, subset, tolerance: Tolerance,
                  progress=None) -> _Cage:
    """The formation (strategy and number of robots) with the largest
    smallest capturing disc, and its maximal discs."""
    d = best_cage(shape, radius, n=n, subset=subset, maximal=True, tolerance=tolerance,
                  progress=progress)
    return _Cage(np.array(d.centers, float), np.array(d.radii, float), np.array(d.subset, float))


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


def _rattle_clearance(ring: np.ndarray, obs, path: np.ndarray, steps: np.ndarray) -> float:
    """Smallest distance of the rattle ring, carried by the cage, from the
    obstacles over the whole motion: at each set pose, minus half the
    largest move of a ring point to a neighbouring set (the cage frame
    sweeps from one half-way pose to the next during a step)."""
    import shapely

    if obs is None:
        return float("inf")
    K = int(steps.sum())
    arm = float(np.hypot(*ring.T).max())
    out = np.inf
    for a in range(0, K + 1, _CHUNK):
        ks = np.arange(max(0, a - 1), min(K + 1, a + _CHUNK + 1))
        Q = _path_poses(path, steps, ks)
        move = np.hypot(*np.diff(Q[:, :2], axis=0).T) + arm * np.abs(np.diff(Q[:, 2]))
        sweep = 0.5 * np.maximum(np.r_[0.0, move], np.r_[move, 0.0])
        inner = (ks >= a) & (ks < a + _CHUNK)
        d = shapely.distance(obs, shapely.polygons(transform_points(ring, Q[inner])))
        out = min(out, float((d - sweep[inner]).min()))
    return out


def _rattle_ring(geom, reach: float) -> np.ndarray:
    """A simple ring (m, 2) whose polygon contains ``geom``: its outer
    boundary (holes filled; the convex hull when it has several parts),
    simplified within ``_RATTLE_SIMPLIFY * reach`` and grown back by that
    much with mitred corners (which contain the rounded offset)."""
    import shapely

    if geom.geom_type != "Polygon":
        geom = geom.convex_hull
    tol = _RATTLE_SIMPLIFY * reach
    body = shapely.Polygon(geom.exterior).simplify(tol, preserve_topology=True)
    grown = body.buffer(tol * (1 + 1e-6), join_style="mitre", mitre_limit=10.0)
    if grown.geom_type != "Polygon":  # pragma: no cover - a buffered polygon is one piece
        grown = grown.convex_hull
    ring = shapely.get_coordinates(shapely.Polygon(grown.exterior).normalize().exterior)[:-1]
    return np.ascontiguousarray(ring[::-1] if signed_area(ring) < 0 else ring)


class _Footprint:
    """The cage footprint among the obstacles: exact clearance of poses, and
    a vectorized validity test that skips poses far from every obstacle."""

    def __init__(self, exterior, centers, radii, r, obstacles):
        import shapely

        self.exterior, self.centers, self.radii, self.r = exterior, centers, radii, r
        self.obs = _obstacle_union(obstacles)
        self.boxes = np.array([np.r_[o.min(0), o.max(0)] for o in obstacles])  # (m, 4)
        # every footprint point lies within `outer` of the pose's position
        # and moves by at most |dxy| + lever |dtheta|
        self.outer = max(float((np.hypot(*centers.T) + radii).max()) + r,
                         float(np.hypot(*exterior.T).max()))
        self.body = float(np.hypot(*exterior.T).max())  # the object's reach
        self.lever = max(float(np.hypot(*centers.T).max()), self.body)
        # the discs' reach: the scale of the planner's margin and default bounds
        self.reach = float(np.hypot(*centers.T).max() + radii.max() + r)
        # for the object's distance in its own frame: the obstacles, the object prepared
        self.rings = [np.asarray(o, dtype=np.float64) for o in obstacles]
        self.shape = shapely.Polygon(exterior)
        shapely.prepare(self.shape)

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
            # distance > room, decided by the prepared obstacles (dwithin: <=)
            far = ~shapely.dwithin(self.obs, shapely.points(C[kk, ii]), room[kk, ii])
            np.logical_and.at(good, kk, far)
        body = good & (self._box_distance(Qn[:, :2]) <= self.body + nn)
        if body.any():  # the object's circumscribed disc clear: the object is
            kb = np.flatnonzero(body)
            body[kb] = shapely.dwithin(self.obs, shapely.points(Qn[kb, :2]), self.body + nn[kb])
        if body.any():
            kb = np.flatnonzero(body)
            good[kb] &= ~self._body_near(Qn[kb], nn[kb])
        ok[near] = good
        return ok

    def _body_near(self, Q: np.ndarray, need: np.ndarray) -> np.ndarray:
        """Whether the object at poses Q (k, 3) comes within ``need`` (k,) of
        an obstacle: the object placed among the prepared obstacles, or (when
        the obstacles have fewer vertices) the obstacles brought into the
        object's frame, beside the prepared object (distances do not change
        under a rigid motion)."""
        import shapely

        if sum(len(o) for o in self.rings) >= len(self.exterior):
            return shapely.dwithin(self.obs, shapely.polygons(
                transform_points(self.exterior, Q)), need)
        near = np.zeros(len(Q), bool)
        for ring in self.rings:
            near |= shapely.dwithin(self.shape, shapely.polygons(to_frame(ring, Q)), need)
        return near


class _RampedValidity:
    """The planner's validity test: the footprint must be farther than
    ``clearance + pad * min(1, d_s / L, d_g / L)`` from the obstacles.

    ``d_s`` and ``d_g`` bound how far any footprint point is from where it
    is at the start and at the goal (``|dxy| + lever |dtheta|``) and ``L =
    2 pad``: the start and goal need only ``clearance`` (they were checked
    exactly), and a footprint moving away from an obstacle outruns the
    margin.
    """

    def __init__(self, fp: _Footprint, start, goal, clearance: float, pad: float):
        self.fp, self.start, self.goal = fp, start, goal
        self.clearance, self.pad, self.ramp = clearance, pad, 2.0 * pad

    def _away(self, Q, q) -> np.ndarray:
        return np.hypot(Q[:, 0] - q[0], Q[:, 1] - q[1]) + self.fp.lever * np.abs(
            _wrap(Q[:, 2] - q[2]))

    def __call__(self, Q) -> np.ndarray:
        """Which poses (k, 3) are valid: (k,) bool."""
        near = np.minimum(self._away(Q, self.start), self._away(Q, self.goal))
        return self.fp.clear(Q, self.clearance + self.pad * np.minimum(1.0, near / self.ramp))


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


def _separate(centers: np.ndarray, radii: np.ndarray, r: float, tol: Tolerance):
    """Radii shrunk (uniformly) so robots in different discs stay >= 2r
    apart, with a relative margin of ``tol.rel`` (at most half) of the room
    between two discs (None when two centers are at most 2r apart)."""
    margin = min(max(tol.rel, _SHRINK_FLOOR), 0.5)
    # discs more than 4 (r + max radius) apart have room >= 2 (rho_i + rho_j):
    # they need no shrink, whatever the margin
    reach = max(4.0 * (r + float(radii.max())), np.finfo(float).tiny)
    i, j, d = close_pairs(centers, reach)
    room = d - 2 * r
    if (room <= 0).any():
        return None
    rs = radii[i] + radii[j]
    with np.errstate(divide="ignore"):
        need = np.where(rs > 0, room / rs, np.inf)
    return radii * min(1.0, float(need.min(initial=np.inf)) * (1.0 - margin))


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


class _Search(NamedTuple):
    """What one OMPL search found."""

    path: np.ndarray | None  # (P, 3) poses, yaw unwrapped; None when no path
    iterations: int  # planner iterations used


class _IterationBudget:
    """The planner's termination condition: at most ``max_iterations``
    iterations, and an optional wall-clock deadline."""

    def __init__(self, max_iterations: int, deadline: float | None):
        self.max_iterations, self.deadline, self.used = max_iterations, deadline, 0

    def __call__(self) -> bool:  # evaluated by the planner once per iteration
        self.used += 1
        if self.used > self.max_iterations:
            return True
        return self.deadline is not None and time.perf_counter() > self.deadline


def _ompl():
    """OMPL's base, geometric and util modules, logging silenced."""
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
    return ob, og, ou


def _state(s) -> tuple[float, float, float]:
    return (s.getX(), s.getY(), s.getYaw())


def _se2_state(space, q):
    st = space.allocState()
    st.setX(float(q[0]))
    st.setY(float(q[1]))
    st.setYaw(float(_wrap(q[2])))
    return st


def _bounded(ob, space, bounds):
    """``space`` with its plane bounded by ``(xmin, ymin, xmax, ymax)``."""
    b = ob.RealVectorBounds(2)
    b.setLow(0, float(bounds[0]))
    b.setLow(1, float(bounds[1]))
    b.setHigh(0, float(bounds[2]))
    b.setHigh(1, float(bounds[3]))
    space.setBounds(b)
    return space


def _se2_space(ob, bounds):
    return _bounded(ob, ob.SE2StateSpace(), bounds)


def _motion_validator(ob, si, valid, lever: float, step: float):
    """A motion is valid when its end and the states between, spaced so that
    no footprint point moves more than ``step`` (a point moves at most
    ``|dxy| + lever |dtheta|``), are valid -- one vectorized call per motion."""

    class Motions(ob.MotionValidator):
        def checkMotion(self, s1, s2):
            a, c = np.array(_state(s1)), np.array(_state(s2))
            d = c - a
            d[2] = _wrap(d[2])  # the short way, as OMPL interpolates SO(2)
            return _straight_valid(valid, lever, step, a, d)

    return Motions(si)


def _ompl_path(valid, lever, step, start, goal, bounds, max_iterations, deadline,
               seed) -> _Search:
    """A path that keeps the start's heading (:func:`_translation_path`) when
    one is found within the budget, else an SE(2) path
    (:func:`_turning_path`); yaw unwrapped.

    ``valid(Q)`` tells which poses (k, 3) are valid; motions are checked by
    :func:`_motion_validator` at resolution ``step``.
    """
    flat = _translation_path(valid, lever, step, start, goal, bounds, max_iterations,
                             deadline, seed)
    if flat.path is not None:
        return flat
    got = _turning_path(valid, lever, step, start, goal, bounds, max_iterations, deadline,
                        seed)
    return _Search(got.path, flat.iterations + got.iterations)


def _straight_valid(valid, lever: float, step: float, a: np.ndarray, d: np.ndarray) -> bool:
    """Whether the straight motion from ``a`` by ``d`` (yaw as given) is valid:
    its poses after ``a``, spaced so that no footprint point moves more than
    ``step`` between them (a point moves at most ``|dxy| + lever |dtheta|``),
    one vectorized call."""
    k = max(1, math.ceil(float(np.hypot(d[0], d[1]) + lever * abs(d[2])) / step))
    Q = a + np.arange(1, k + 1)[:, None] / k * d
    if k > 4 * _COARSE_STRIDE and not valid(Q[_COARSE_STRIDE - 1::_COARSE_STRIDE]).all():
        return False  # a blocked motion is seen in a coarse pass first
    return bool(valid(Q).all())


def _solved(ob, og, ss, max_iterations: int, deadline):
    """RRTConnect on the set-up problem ``ss`` within the budget: the
    simplified solution path (or None) and the iterations used."""
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    budget = _IterationBudget(max_iterations, deadline)
    ss.solve(ob.PlannerTerminationCondition(budget))
    iterations = min(budget.used, max_iterations)
    if not ss.haveExactSolutionPath():
        return None, iterations
    ss.simplifySolution()
    return ss.getSolutionPath(), iterations


def _translation_path(valid, lever, step, start, goal, bounds, max_iterations, deadline,
                      seed) -> _Search:
    """A path that keeps the start's heading (RRTConnect in the plane,
    simplified) and turns the object, if it must, on the spot at the goal.

    A loose cage carries an object along but cannot make it follow a turn
    (it lags, and the plan waits for it), and RRTConnect in SE(2) samples
    headings at random: an L bracket's slalom plan turned it by 5 radians on
    the way.  None (``path``) when no such path is found within
    ``max_iterations`` or the turn at the goal is blocked."""
    ob, og, ou = _ompl()
    ou.RNG.setSeed(int(seed) % (_SEED_RANGE - 2) + 1)
    yaw = float(start[2])
    turn = yaw + float(_wrap(goal[2] - start[2]))
    end = np.array([goal[0], goal[1], yaw], float)
    if turn != yaw and not _straight_valid(valid, lever, step, end, np.r_[0.0, 0.0, turn - yaw]):
        return _Search(None, 0)
    space = _bounded(ob, ob.RealVectorStateSpace(2), bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    ss.setStateValidityChecker(lambda s: bool(valid(np.array([[s[0], s[1], yaw]]))[0]))

    class Motions(ob.MotionValidator):
        def checkMotion(self, s1, s2):
            return _straight_valid(valid, lever, step, np.array([s1[0], s1[1], yaw]),
                                   np.array([s2[0] - s1[0], s2[1] - s1[1], 0.0]))

    si.setMotionValidator(Motions(si))
    a, c = space.allocState(), space.allocState()
    a[0], a[1], c[0], c[1] = float(start[0]), float(start[1]), float(goal[0]), float(goal[1])
    ss.setStartAndGoalStates(a, c)
    p, iterations = _solved(ob, og, ss, max_iterations, deadline)
    if p is None:
        return _Search(None, iterations)
    out = np.array([[p.getState(i)[0], p.getState(i)[1], yaw]
                    for i in range(p.getStateCount())])
    if turn != yaw:
        out = np.vstack([out, np.r_[out[-1, :2], turn]])
    return _Search(out, iterations)


def _turning_path(valid, lever, step, start, goal, bounds, max_iterations, deadline,
                  seed) -> _Search:
    """An SE(2) path from OMPL's RRTConnect, simplified, yaw unwrapped."""
    ob, og, ou = _ompl()
    # before any state space, sampler or planner exists: each RNG they create
    # takes its seed from this one
    ou.RNG.setSeed(int(seed) % (_SEED_RANGE - 2) + 1)
    space = _se2_space(ob, bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    ss.setStateValidityChecker(lambda s: bool(valid(np.array([_state(s)]))[0]))
    motions = _motion_validator(ob, si, valid, lever, step)
    si.setMotionValidator(motions)
    ss.setStartAndGoalStates(_se2_state(space, start), _se2_state(space, goal))
    p, iterations = _solved(ob, og, ss, max_iterations, deadline)
    if p is None:
        return _Search(None, iterations)
    out = np.array([_state(p.getState(i)) for i in range(p.getStateCount())])
    # unwrap yaw so straight interpolation follows the short way
    out[:, 2] = np.unwrap(out[:, 2])
    out[:, 2] += np.round((start[2] - out[0, 2]) / (2 * np.pi)) * 2 * np.pi
    return _Search(out, iterations)


class _Attempt(NamedTuple):
    """One planner attempt among obstacles."""

    path: np.ndarray | None  # the cut-ready path, None when refused
    sets: float  # ICD sets the found path needs (0 when none was found)
    iterations: int  # planner iterations used
    seconds: float  # time spent inside OMPL


def _attempt(fp: _Footprint, req: _Request, bounds, pad: float, seed: int,
             clearance: float) -> _Attempt:
    """One planner attempt with extra margin ``pad`` (see :class:`_RampedValidity`).

    Motions are checked at states where the footprint moves by at most
    ``pad / 2``, so every point of the path is within ``pad / 4`` of a
    checked state.  The poses of the cut path are then re-checked exactly;
    a path of more than :data:`MAX_STEPS` sets is refused before they are
    built.
    """
    valid = _RampedValidity(fp, req.start, req.goal, clearance, pad)
    deadline = None if req.planner_time is None else time.perf_counter() + req.planner_time
    t0 = time.perf_counter()
    found = _ompl_path(valid, fp.lever, 0.5 * pad, req.start, req.goal, bounds,
                       req.max_iterations, deadline, seed)
    spent = time.perf_counter() - t0
    if found.path is None:
        return _Attempt(None, 0.0, found.iterations, spent)
    path = found.path
    path[0], path[-1] = req.start, np.r_[req.goal[:2], path[-1, 2]]
    steps = _segment_steps(path, fp.centers, fp.radii)
    sets = float(steps.sum()) + 1
    if not sets <= MAX_STEPS or not _path_clear(fp, path, steps.astype(np.int64), clearance):
        return _Attempt(None, sets, found.iterations, spent)
    return _Attempt(path, sets, found.iterations, spent)


def _path_clear(fp: _Footprint, path, steps, clearance: float) -> bool:
    """Whether the footprint at every ICD set of the cut path is farther than
    ``clearance`` from the obstacles, exactly, a chunk of sets at a time."""
    K = int(steps.sum())
    for a in range(0, K + 1, _CHUNK):
        poses = _path_poses(path, steps, np.arange(a, min(K + 1, a + _CHUNK)))
        if not fp.clear(poses, clearance).all():
            return False
    return True


# ----------------------------------------------------------------------------- planner


class _Rattle(NamedTuple):
    """A jam-free cage: the discs shrunk, the robots' core radius, the
    rattle ring and the sweep the planner adds to the clearance."""

    cage: _Cage
    core: float
    ring: np.ndarray
    sweep: float

    @staticmethod
    def of(req: _Request, cage: _Cage):
        """The rattle of ``cage`` (see :func:`plan_transport`), or why none
        (a str)."""
        radii = np.minimum(cage.radii, _JAM_DISC * req.radius)
        core = req.radius - float(radii.max()) - 0.5 * _STEP * float(radii.min())
        if not core > 0:
            return (f"robots of radius {req.radius:.6g} have no core: the rattle region "
                    "cannot be bounded")
        region = caged_region(req.shape, cage.centers, core, resolution=_RATTLE_RESOLUTION,
                              tolerance=req.tolerance)
        if not region:
            return (f"the robots' cores (radius {core:.6g} at the disc centers) do not cage "
                    f"the object: {region.detail}")
        reach = float(np.hypot(*req.shape.exterior.T).max())
        ring = _rattle_ring(region.footprint(), reach)
        arm = float(np.hypot(*ring.T).max())
        lever = max(float(np.hypot(*cage.centers.T).max()), reach)
        sweep = 0.5 * _STEP * float(radii.min()) * max(1.0, arm / lever)
        return _Rattle(cage._replace(radii=radii), core, ring, sweep)


def _tight_cages(req: _Request, progress):
    """Candidate cages for a jam-free plan, nearest the object first: every
    formation strategy but ``"verified"``, at each of ``_TIGHT_CLEARANCES``,
    with ``req.n`` robots or the strategy's fewest to ``_TIGHT_EXTRA``
    more, with uniform discs whose smallest radius is at least
    ``_TIGHT_DISC * _JAM_DISC * r``.  Yields ``(cage, reach)``, ``reach``
    the farthest point of a robot in its shrunk disc, ascending (fewer
    robots on ties)."""
    from .discs import capturing_discs
    from .formation import formation

    A, r, tol = req.shape.filled, req.radius, req.tolerance
    try:
        plain = formation(A, r, n=req.n, subset=req.subset, tolerance=tol)
    except InfeasibleError:
        return
    scale = float(plain.width + 2 * r)
    combos = [(st, c) for st in ("enclosing-circle", "subset-circle", "hull", "fewest")
              for c in _TIGHT_CLEARANCES]
    found = []
    for k, (strategy, c) in enumerate(combos):
        progress(k, len(combos))
        try:
            f0 = formation(A, r, strategy=strategy, n=req.n, subset=plain.subset,
                           clearance=c * scale, tolerance=tol)
        except InfeasibleError:
            continue
        counts = (f0.n,) if req.n is not None else range(f0.n, f0.n + _TIGHT_EXTRA + 1)
        for n in counts:
            try:
                f = f0 if n == f0.n else formation(A, r, strategy=strategy, n=n,
                                                   subset=plain.subset, clearance=c * scale,
                                                   tolerance=tol)
            except InfeasibleError:
                break
            d = capturing_discs(A, f, r, subset=f.subset, maximal=False, tolerance=tol)
            radii = np.minimum(np.asarray(d.radii, float), _JAM_DISC * r)
            centers = np.asarray(d.centers, float)
            if not radii.min() >= _TIGHT_DISC * _JAM_DISC * r:
                continue
            shrunk = _separate(centers, radii, r, tol)
            if shrunk is None:  # pragma: no cover - formations keep robots apart
                continue
            reach = float((np.hypot(*centers.T) + shrunk).max()) + r
            found.append((reach, len(shrunk), len(found),
                          _Cage(centers, shrunk, np.asarray(d.subset, float))))
    progress(len(combos), len(combos))
    for reach, _, _, cage in sorted(found, key=lambda x: x[:3]):
        yield cage, reach


class _Refused(Exception):
    """Ends a planning run with a failed plan (never leaves this module)."""

    def __init__(self, reason: str, detail: str):
        super().__init__(reason)
        self.reason, self.detail = reason, detail


def _too_long(sets: float) -> _Refused:
    return _Refused("path-too-long",
                    f"the path needs at least {sets:.4g} ICD sets, more than the limit "
                    f"MAX_STEPS = {MAX_STEPS}; split the transport into shorter legs or "
                    "use larger discs")


class _Transport:
    """One run of :func:`plan_transport`: the request, the cage once chosen
    and the planner's effort, carried from step to step."""

    def __init__(self, req: _Request, progress, clock: float):
        self.req, self.progress, self.clock = req, progress, clock
        self.cage = _Cage.none()
        self.body = req.shape.exterior     # the object, or its rattle ring when jam-free
        self.need = req.clearance          # the footprint's clearance, plus the sweep
        self.core = 0.0
        self.tight = None                  # (default footprint reach, tighter one) if taken
        self.iterations, self.ompl_time = 0, 0.0
        with np.errstate(over="ignore"):
            self.shift = float(np.hypot(*(req.goal[:2] - req.start[:2])))
        self.moves = bool(self.shift > 0 or _wrap(req.goal[2] - req.start[2]) != 0)

    def report(self, done, total, stage: str) -> None:
        if self.progress is not None:
            self.progress(done, total, stage)

    def run(self) -> TransportPlan:
        try:
            self._refuse_far_goal(self._disc_radius_bound())
            self._check_object_at_ends()
            self._take_cage()
            try:
                if self.req.jam_free:
                    self._bound_rattle()
                path = self._path()
            except _Refused as first:
                if not self._may_tighten(first):
                    raise
                self._tighter(first)
                try:
                    path = self._path()
                except _Refused as second:
                    raise _Refused(second.reason, (
                        f"{first.detail}; then a tighter cage of {len(self.cage.radii)} robots "
                        f"(footprint reach {self.tight[1]:.6g}): {second.detail}")) from None
            steps = self._cut(path)
        except _Refused as stop:
            return self._result(success=False, reason=stop.reason, detail=stop.detail)
        return self._finish(path, steps)

    def _may_tighten(self, refused: _Refused) -> bool:
        """Whether a jam-free plan with the default cage may try a tighter
        one: the footprint (rattle region and discs) met the obstacles."""
        req = self.req
        return (req.jam_free and bool(req.obstacles) and req.given is None
                and refused.reason in ("no-path", "start-in-collision", "goal-in-collision",
                                       "rattle-unbounded"))

    # ---- the steps
    def _disc_radius_bound(self) -> float:
        """An upper bound on the smallest ICD radius the cage can have."""
        if self.req.given is not None:
            return float(self.req.given.radii.min())  # shrinking the discs only adds sets
        # every ICD radius is below W + 2r (the gap rule), and W is at most
        # the width of the object's hull
        return float(width(self.req.shape.exterior).value) + 2 * self.req.radius

    def _refuse_far_goal(self, rho: float) -> None:
        """Refuse at once a goal that needs more than MAX_STEPS sets of discs
        of radius at most ``rho``."""
        if rho > 0:
            with np.errstate(over="ignore", invalid="ignore"):
                least = self.shift / (_STEP * rho)
            if not least <= MAX_STEPS:
                raise _too_long(least)

    def _check_object_at_ends(self) -> None:
        """The object itself at the start and goal, exactly, before the cage."""
        req = self.req
        if not req.obstacles:
            return
        for q, name in ((req.start, "start"), (req.goal, "goal")):
            why = _object_collision(req.shape.exterior, req.obstacles, q, req.clearance, name)
            if why is not None:
                raise _Refused(f"{name}-in-collision", why)

    def _take_cage(self) -> None:
        """The cage: chosen, or the given discs checked; then refuse what it
        cannot carry."""
        if self.req.given is None:
            self._choose_cage()
        else:
            self._check_given_cage()
        radii = self.cage.radii
        if not radii.min() > 0 and self.moves:
            raise _Refused("no-path", f"disc {int(np.argmin(radii))} has radius 0: the cage "
                                      "cannot move (consecutive ICD sets would not overlap)")
        self._refuse_far_goal(float(radii.min()))

    def _bound_rattle(self) -> None:
        """Shrink the discs to ``_JAM_DISC r`` and prove the rattle region
        with the robots' cores (see :func:`plan_transport`)."""
        rattle = _Rattle.of(self.req, self.cage)
        if isinstance(rattle, str):
            raise _Refused("rattle-unbounded", rattle)
        self._take_rattle(rattle)

    def _take_rattle(self, rattle: _Rattle) -> None:
        self.cage, self.body, self.core = rattle.cage, rattle.ring, rattle.core
        self.need = self.req.clearance + rattle.sweep

    def _tighter(self, first: _Refused) -> None:
        """After the default cage found no way (``first``): the cage of
        :func:`_tight_cages` whose footprint reaches least far, when it
        reaches less far than the one that failed."""
        req = self.req
        reach = _Footprint(self.body, self.cage.centers, self.cage.radii, req.radius,
                           req.obstacles).outer
        best = None
        for k, (cage, disc_reach) in enumerate(_tight_cages(req, partial(self.report,
                                                                          stage=_CHOOSING))):
            if k == _TIGHT_PROOFS or (best is not None and best[0] <= disc_reach):
                break  # sorted by the discs' reach: no later cage can do better
            rattle = _Rattle.of(req, cage)
            if isinstance(rattle, str):
                continue
            foot = max(disc_reach, float(np.hypot(*rattle.ring.T).max()))
            if best is None or (foot, len(cage.radii)) < (best[0], len(best[1].cage.radii)):
                best = (foot, rattle)
        if best is None or not best[0] < reach:
            raise _Refused(first.reason, first.detail + "; no tighter cage reaches less far "
                                                        f"than its footprint ({reach:.6g})")
        self._take_rattle(best[1])
        self.tight = (reach, best[0])

    def _choose_cage(self) -> None:
        req = self.req
        self.report(0, 1, _CHOOSING)
        cage = _default_cage(req.shape, req.radius, req.n, req.subset, req.tolerance,
                             partial(self.report, stage=_CHOOSING))
        self.report(1, 1, _CHOOSING)
        shrunk = _separate(cage.centers, cage.radii, req.radius, req.tolerance)
        if shrunk is None:  # pragma: no cover - best_cage keeps robots apart
            raise InfeasibleError("the chosen cage puts two robots closer than 2r")
        self.cage = cage._replace(radii=shrunk)

    def _check_given_cage(self) -> None:
        req = self.req
        centers, radii, sub = req.given
        shrunk = _separate(centers, radii, req.radius, req.tolerance)  # None: centers too close
        radii = radii if shrunk is None else shrunk
        B, problem = _capture_problem(req.shape, sub if req.subset is None else req.subset,
                                      req.radius, centers, radii, req.tolerance)
        self.cage = _Cage(centers, radii, B)
        if problem is None and shrunk is None:  # pragma: no cover - check_capture sees it
            problem = "two disc centers are closer than 2r: the robots would collide"
        if problem is not None:
            raise _Refused("discs-do-not-capture", problem)

    def _path(self) -> np.ndarray:
        """The object's path: planned among obstacles, else a straight segment."""
        if self.req.obstacles:
            fp = _Footprint(self.body, self.cage.centers, self.cage.radii,
                            self.req.radius, self.req.obstacles)
            self._check_footprint_at_ends(fp)
            if self.moves:
                return self._plan_among_obstacles(fp)
        return self._straight_path()

    def _check_footprint_at_ends(self, fp: _Footprint) -> None:
        req = self.req
        for q, name in ((req.start, "start"), (req.goal, "goal")):
            c = float(fp.clearance(q)[0])
            if not c > self.need:
                what = "rattle region" if req.jam_free else "object"
                raise _Refused(
                    f"{name}-in-collision",
                    f"the cage footprint ({what} and discs grown by r) at the {name} pose is "
                    f"{c:.6g} from the obstacles"
                    + (f"; clearance {self.need:.6g} required" if self.need else
                       "; it must not touch them"))

    def _default_bounds(self, reach: float) -> np.ndarray:
        """The box around the start, goal and obstacles, 2 reach wider."""
        req = self.req
        pts = np.vstack([np.concatenate(req.obstacles), [req.start[:2], req.goal[:2]]])
        lo, hi = pts.min(0) - 2 * reach, pts.max(0) + 2 * reach
        return np.array([lo[0], lo[1], hi[0], hi[1]])

    def _plan_among_obstacles(self, fp: _Footprint) -> np.ndarray:
        req = self.req
        bounds = self._default_bounds(fp.reach) if req.bounds is None else req.bounds
        self.report(0, _ATTEMPTS, _PLANNING)
        for attempt in range(_ATTEMPTS):
            found = _attempt(fp, req, bounds, _PAD * fp.reach * 0.5**attempt, req.seed + attempt,
                             self.need)
            self.iterations += found.iterations
            self.ompl_time += found.seconds
            self.report(attempt + 1, _ATTEMPTS, _PLANNING)
            if not found.sets <= MAX_STEPS:
                raise _too_long(found.sets)
            if found.path is not None:
                return found.path
        cap = f" or {req.planner_time:g} s" if req.planner_time is not None else ""
        raise _Refused("no-path", f"no collision-free cage path found in {_ATTEMPTS} planner "
                                  f"attempts of {req.max_iterations} iterations{cap} each "
                                  "for a path that keeps the heading and for one that turns "
                                  f"(planner seed {req.seed})")

    def _straight_path(self) -> np.ndarray:
        """The straight SE(2) segment, turning the short way."""
        q_s, q_g = self.req.start, self.req.goal
        self.report(0, 1, _PLANNING)
        g = q_g.copy()
        g[2] = q_s[2] + _wrap(q_g[2] - q_s[2])
        self.report(1, 1, _PLANNING)
        return np.array([q_s, g])

    def _cut(self, path: np.ndarray) -> np.ndarray:
        """ICD sets per path segment, refused above MAX_STEPS in all."""
        steps = _segment_steps(path, self.cage.centers, self.cage.radii)
        total = float(steps.sum()) + 1
        if not total <= MAX_STEPS:
            raise _too_long(total)
        return steps.astype(np.int64)

    def _finish(self, path: np.ndarray, steps: np.ndarray) -> TransportPlan:
        """The schedule, and the plan."""
        req, cage = self.req, self.cage
        times = _schedule(path, steps, cage.centers, req.speed,
                          partial(self.report, stage=_BUILDING))
        error = np.array(_pose_error(path[-1], req.goal))
        length = float(np.hypot(*np.diff(path[:, :2], axis=0).T).sum())
        detail = (f"{int(steps.sum()) + 1} ICD sets of {len(cage.radii)} discs carry the object "
                  f"along a path of length {length:.6g} in time {float(times[-1]):.6g}")
        rattle = float("nan")
        if req.jam_free:
            rattle = _rattle_clearance(self.body, _obstacle_union(req.obstacles), path, steps)
            detail += f", rattle region at least {rattle:.6g} from the obstacles"
        if self.tight is not None:
            detail += (f"; a tighter cage of {len(cage.radii)} robots (footprint reach "
                       f"{self.tight[1]:.6g}, not {self.tight[0]:.6g}): the default found no way")
        return self._result(success=True, reason="ok", detail=detail, path=path, steps=steps,
                            times=times, goal_error=error, rattle=rattle)

    def _result(self, *, success: bool, reason: str, detail: str, path=None, steps=None,
                times=None, goal_error=None, rattle=float("nan")) -> TransportPlan:
        req, cage = self.req, self.cage
        return TransportPlan(
            success=success, reason=reason, detail=detail, shape=req.shape, radius=req.radius,
            start=req.start, goal=req.goal,
            path=np.empty((0, 3)) if path is None else path,
            segment_steps=np.empty(0, np.int64) if steps is None else steps,
            times=np.empty(0) if times is None else times,
            disc_centers=cage.centers, disc_radii=cage.radii,
            subset=np.empty((0, 2)) if cage.subset is None else cage.subset,
            goal_error=np.array([np.inf, np.inf]) if goal_error is None else goal_error,
            obstacles=req.obstacles, clearance=req.clearance, speed=req.speed,
            tolerance=req.tolerance, planner_seed=req.seed, planner_iterations=self.iterations,
            planning_time=time.perf_counter() - self.clock, ompl_time=self.ompl_time,
            jam_free=req.jam_free, rattle=self.body if req.jam_free else np.empty((0, 2)),
            rattle_radius=self.core, min_rattle_clearance=rattle)


def plan_transport(
    shape,
    goal,
    radius: float,
    *,
    n: int | None = None,
    start=(0.0, 0.0, 0.0),
    obstacles=(),
    speed: float = 1.0,
    subset=None,
    discs=None,
    clearance: float = 0.0,
    max_iterations: int = 1000,
    planner_time: float | None = None,
    bounds=None,
    rng=0,
    tolerance=None,
    progress=None,
    jam_free: bool | None = None,
) -> TransportPlan:
    """Plan a moving-cage transport of ``shape`` from ``start`` to ``goal``.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object, in its own coordinates.
    goal, start : (3,) array_like
        Object poses ``(x, y, theta)``, ``theta`` in radians
        (``world = R(theta) p + (x, y)``).
    radius : float
        Robot radius ``r >= 0``.
    n : int, optional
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
    discs : (centers (n, 2), radii (n,)), CapturingDiscs or WallDiscs, optional
        ICDs in object coordinates, radii ``>= 0``; a
        :class:`~corral.barrier_discs.WallDiscs` (a cage closed by walls,
        from :func:`corral.capturing_discs` with ``obstacles``) is carried
        by :func:`corral.barrier_discs.plan_slide` along its wall (a
        translation; the planner's options do not apply); default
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
        Planner iterations per search (``>= 1``) among obstacles: each
        attempt searches a path that keeps the heading, then, when none is
        found, an SE(2) path; with the seed, this budget makes the plan the
        same on every run.
    planner_time : float, optional
        An opt-in safety cap in seconds per planner attempt (``> 0``).
        When it cuts the search short, the outcome depends on the machine's
        speed; leave it None for reproducible plans.
    bounds : (xmin, ymin, xmax, ymax), optional
        Planning area among obstacles (it must contain the start and goal
        positions); default the box around start, goal and obstacles.
    rng : numpy.random.Generator, int or None
        Randomness of the planner among obstacles: one seed is drawn from
        it (``plan.planner_seed``).  Default 0: the same plan every run;
        None asks for fresh entropy.  The default cage is chosen by
        :func:`corral.best_cage` with its own deterministic default.
    tolerance : Tolerance or float, optional
        The tolerance policy (a float is a relative margin), passed to the
        capture checks and the cage choice and kept by the plan for
        :meth:`TransportPlan.validate`; its relative margin also keeps the
        robots of two discs strictly apart when the discs are shrunk.
    jam_free : bool, optional
        Keep the rattle region clear of the obstacles (default: True when
        obstacles are given).  See Notes.
    progress : callable, optional
        ``progress(done, total, stage)``, for a progress bar; nothing is
        printed.  Stages, in order: ``"choosing the cage"`` (the steps of
        :func:`corral.best_cage`, only when ``discs`` is None; again for a
        tighter cage, see Notes), ``"planning"`` (planner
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

    Notes
    -----
    **Jam-free plans.**  The rattle region is a ring ``plan.rattle`` in
    object coordinates such that, carried by the cage, it holds the object
    at every moment, whatever the robots do inside their discs.  The discs
    are shrunk to radii ``rho_i <= r / 2``; the per-set move of any disc
    center is at most ``delta = 0.9 min rho`` (how the path is cut).  Take
    the moving frame ``f(t)`` that runs, during step ``k``, along the
    straight SE(2) segment from the pose half-way between sets ``k - 1`` and
    ``k`` to the one half-way between ``k`` and ``k + 1`` (the start and
    goal at the ends): it is continuous, and the disc centers it carries
    stay within ``delta / 2`` of those of set ``k``.  A robot anywhere in
    its disc of set ``k`` is within ``rho_max + delta / 2`` of the carried
    center, so its body covers the *core* disc of radius ``r_c = r -
    rho_max - delta / 2`` about it.  Seen from ``f(t)``, the object's pose
    ``g(t) = f(t)^-1 q(t)`` is continuous and never overlaps a core (it
    never overlaps a robot), and the cores are fixed in that frame; so
    ``g(t)`` never leaves the component of the identity (the start) in the
    free space of the cores.  :func:`corral.verify.caged_region` proves
    that component bounded and gives a footprint holding every placement of
    it; ``plan.rattle`` contains that footprint (outer boundary, simplified
    and grown back).  At every moment of step ``k`` the object thus lies in
    the ring carried to ``f(t)``, within half the largest move of a ring
    point to a neighbouring set of the ring at set ``k``: the planner keeps
    ``clearance`` plus that sweep, ``plan.min_rattle_clearance`` and
    :meth:`TransportPlan.validate` measure it exactly at every set.  The
    plan fails with ``"rattle-unbounded"`` when ``r_c <= 0`` (point robots)
    or the cores do not cage the object.  The guarantee assumes the object
    starts at the start pose and the robots stay inside their discs.

    **A tighter cage.**  The default cage has the largest discs, but a
    jam-free plan shrinks them to ``r / 2`` anyway, and its rattle region
    can reach far beyond the robots: a thin part of the object slips out
    between two of them.  When such a plan finds no way among the obstacles
    (or the footprint meets them at the start or goal, or the rattle region
    cannot be bounded), and ``discs`` is None, it tries once more with the
    cage whose footprint (the rattle ring and the discs grown by ``r``)
    reaches least far from the object's reference point: every strategy of
    :func:`corral.formation.formation` but ``"verified"``, with clearances
    0, 0.1 and 0.25 of ``W + 2r`` and up to 6 robots beyond each strategy's
    fewest (only ``n`` when given), uniform discs of radius at least
    ``r / 4``; the rattle regions of at most 12 of them, nearest first, are
    proved.  ``detail`` says so when it is taken.  It is a deterministic
    second choice, not a search for the best cage for the obstacles.

    Examples
    --------
    >>> square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> discs = (1.9 * np.c_[np.cos(a), np.sin(a)], np.full(8, 0.2))
    >>> plan = plan_transport(square, (3.0, 0.0, 0.0), 0.1, discs=discs)
    >>> bool(plan), plan.reason, plan.steps, bool(plan.validate())
    (True, 'ok', 18, True)
    >>> centers, radii = plan.discs_at(plan.duration)
    >>> centers.shape, float(radii.min())
    ((8, 2), 0.2)
    >>> far = plan_transport(square, (1e12, 0.0, 0.0), 0.1, discs=discs)
    >>> bool(far), far.reason
    (False, 'path-too-long')
    """
    if getattr(discs, "walls", None) is not None:
        from .barrier_discs import plan_slide

        return plan_slide(shape, goal, radius, discs=discs, n=n, start=start,
                          obstacles=obstacles, speed=speed, subset=subset, clearance=clearance,
                          tolerance=tolerance, progress=progress, jam_free=jam_free)
    clock = time.perf_counter()
    req = _request(shape, goal, radius, n=n, start=start, obstacles=obstacles, speed=speed,
                   subset=subset, discs=discs, clearance=clearance,
                   max_iterations=max_iterations, planner_time=planner_time, bounds=bounds,
                   rng=rng, tolerance=tolerance, progress=progress, jam_free=jam_free)
    return _Transport(req, progress, clock).run()
