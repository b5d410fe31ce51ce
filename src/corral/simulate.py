"""The moving cage in a rigid-body world: execute a plan with force- and speed-limited robots.

:func:`simulate` runs a :class:`~corral.transport.TransportPlan` in pymunk
(Chipmunk2D) [1]_ and answers with an :class:`Execution`: what the object
actually did, where the robots actually were, the contacts, and the outcome.

The world
---------
* **Robots** are dynamic discs of radius ``r``, each pulled by a pivot joint
  from a kinematic *target body* with at most ``max_force`` (the usual pymunk
  idiom for a controlled body; never an infinite force).  The target body
  moves toward the controller's target at most ``max_speed``, and the
  robot's own speed is clamped to ``max_speed`` before each position update
  (the drive's speed limit).
* **The object** is one dynamic body made of the exact convex pieces of the
  shape (:func:`corral.convex_pieces`: nonconvex outlines and holes are
  decomposed exactly), its mass spread over them by area.  Planar ground
  friction is a pivot joint and a gear joint to the static body without
  position correction, with ``max_force = mu m g`` and
  ``max_torque = mu m g rho``, where ``rho`` is the object's radius of
  gyration about its center of gravity (the exact Coulomb torque of a
  uniform pressure is ``mu g`` times the mean distance of the mass from the
  center, which the radius of gyration bounds from above).
* **Obstacles** are static convex pieces too.

Time advances in fixed steps ``dt``, each split into ``substeps`` engine
steps (pymunk's sub-stepping); nothing reads the wall clock, so the same
``rng`` gives the same execution on every run.

Control
-------
The robots follow a :class:`CageController`.  Open loop, the targets are the
plan's robot positions.  With ``feedback=True`` the controller sees the
object's pose (plus sensing noise) at ``control_rate`` and re-anchors the
cage on it: it places the plan's robot formation at a *cage pose* on the
line from the observed pose toward the plan's nominal one (and beyond it, up
to 16 times the way), as far as the robots still capture the object at its
observed pose -- by the capture condition (:func:`corral.check_capture_batch`,
with the plan's subset or an erosion of it: those of
:data:`corral.capture.EROSIONS`, then the depth a pushing robot needs, found
by bisection), a cached proof, or a new proof of :func:`corral.verify` for
the pushing formations the condition cannot judge at all -- and no robot
reaches deeper than one control step's reach into the object.  Robots that
would reach into the object are pushed back onto its boundary for the
check, so the certified formation is the one the robots take when they
push.  The remaining sets are always taken relative to where the object is,
so errors do not accumulate.  Three rules keep this stable:

* **The plan waits for the object.**  The controller runs on its own clock,
  which stops while the certified cage is a ``push`` or more behind the
  nominal one.
* **No jumps.**  Between control steps no robot target moves more than
  ``push`` (what a robot covers in a control step at its top speed): robots
  in transit between two distant cages form neither, and robots that lag far
  behind their targets push the object around (sent across a turned L
  bracket, they spun it).  When no cage within ``push`` is certified, the
  formation moves toward the certified cage nearest to it, every robot the
  same share of its way and none more than ``push``.  A robot seen more than
  ``push`` from its last target (held back by the object it would have to
  pass through; for a pushing robot, from that target pushed out onto the
  object) is counted from where it is, so that its target stays within
  ``2 push`` of it (in the R slalom the targets ran on and got 2 units ahead
  of such a robot, the robots in between capturing nothing).  At the goal the last
  targets are first held while they still capture the object at its
  observed pose (a noisy observation of an object resting in a loose cage
  must not send the robots anywhere).  The finish prefers cages within
  ``push`` too, but may still jump to the nearest certified one.
* **A finish closes, then carries.**  With ``finish`` (e.g. ``"squeeze"``) the
  cage closes around the object: the closing cage starts where the plan's
  last cage stands (which may be far from the object: a loose cage holds it
  anywhere in its free play) and is first brought to the object's observed
  pose, no target faster than ``push`` a step; it then closes, each step only
  when the object lies within the certified free play of the formation
  approached (the cage following the object by at most :data:`TRACK`
  ``push`` a step), and the closed cage is carried to the goal (moved
  toward the object when it slips or stalls).  A loose transport cage cannot
  turn the object to a precise angle; the closed one can.  So when the plan
  ends with a turn on the spot (the planner among obstacles keeps the
  heading, then turns at the goal), the finish takes over where that turn
  starts (:attr:`CageController.handover`): the cage closes there and the
  closed cage makes the turn.

Every control step the robots' *actual* positions are checked against the
object's *actual* pose in the same way (radii shrunk by the contact slop);
a failure is recorded in :attr:`Execution.lapses`.  Sensing noise shrinks
the controller's radii by one standard deviation of the pose it judges:
the observation's while the plan runs, the estimate's once the plan's time
is over (the finish, or the last cage held at the goal), when the observed
poses are smoothed (:data:`SMOOTHING`; 0.42 of the observation's).

Outcomes
--------
``"arrived"``: after the plan (and ``finish``) the object came to rest within
``arrive_within`` of the goal; ``"escaped"``: the object's circumscribed
disc no longer meets the robots' enclosing disc (centered at the robots'
centroid, through the farthest robot: it contains their smallest enclosing
disc, so the object is certainly out); ``"jammed"``: a robot saturated its
force while the object did not move, for longer than ``jam_time``;
``"timeout"``: none of these by ``max_time``.

References
----------
.. [1] S. Lembcke, Chipmunk2D; V. Blomqvist, pymunk.
.. [2] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

import gc
import math
import time
from dataclasses import dataclass, field
from functools import partial
from typing import NamedTuple

import numpy as np

from ._checks import as_bool, as_int, as_nonnegative, as_positive, as_rng, freeze, plain_fields
from ._geometry import (PolygonNearest, clear_flags, geos_flags_dropped, nearest_on_polygon,
                        signed_area)
from .capture import check_capture, check_capture_batch, eroded_subsets, erosion
from .errors import InvalidParameterError, MissingDependencyError
from .shapes import as_pose, to_frame, transform_points
from .subsets import convex_pieces
from .tolerance import as_tolerance
from .verify import verify

__all__ = ["GRAVITY", "OUTCOMES", "CageController", "Execution", "ProofCache",
           "goal_squeeze", "simulate"]

#: Every value of :attr:`Execution.reason`, see the module's Outcomes.
OUTCOMES = ("arrived", "escaped", "jammed", "timeout")

#: Gravitational acceleration of the ground friction ``mu m g``.
GRAVITY = 9.81

#: The cage poses a :class:`CageController` tries, as fractions of the way
#: from the observed pose to the nominal one, finer near 0 (the largest that
#: captures wins; 0 keeps the robots in the ICDs of the observed pose).
LEADS = tuple(float(v) for v in 16.0 * (np.arange(64, -1, -1) / 64.0) ** 2)

#: The smoothing gain :func:`simulate` gives a feedback controller under
#: sensing noise (the finish's estimate has 0.4 times the noise).
SMOOTHING = 0.3

#: Control steps without progress after which the finish moves its cage toward
#: the observed pose (a cage pressing on an object that does not move would jam).
STALL = 8

#: The most a finish's cage pose moves toward the observed pose per control
#: step, as a fraction of ``push`` (the robots' targets move at most ``push``
#: a step, which the robots follow at their top speed: the rest is left to
#: the closing or the carrying).
TRACK = 0.5

#: Bisection steps of :meth:`CageController.by_erosion`, the erosion of ``B``
#: sought between 0 and the largest the gaps allow.
ERODE_STEPS = 8

_OBJECT, _ROBOT, _OBSTACLE = 1, 2, 3  # collision types
_SLOP = 1e-3          # the engine's collision slop, as a fraction of the object's size
_PENETRATION = 4.0    # contacts may sink this many slops (the capture checks allow it)
_ITERATIONS = 20      # solver iterations per engine step
_ROBOT_MASS = 1.0     # all robots together weigh this many nominal object masses
_FORCE_FACTOR = 2.0   # default max_force: this many times the heaviest friction force
_SATURATED = 0.98     # a joint at this fraction of its force limit is saturated
_STILL = 0.01         # "not moving": slower than this many sizes per second
_SETTLE = 2.0         # default max_time: the plan, then this many seconds or half the plan
_NEAR_GROWTH = 1.25   # pushed_out measures the robots within this many r of the object ...
_NEAR_SLACK = 1e-9    # ... plus this much of its largest coordinate (GEOS's rounding)
_GRID_EDGES = 24      # outlines of more edges: pushed_out's nearest points from a grid ...
_GRID_CELL = 0.25     # ... of cells of this many r (PolygonNearest)
_SPEED_SLACK = 1e-6   # robots this much (relative, squared) below max_speed get the exact test


class _Finish(NamedTuple):
    duration: float
    robots_at: object
    free_play: object = None   # (S, 2) certified bounds per formation, if stated
    times: object = None       # (S,) when each formation is reached


@dataclass(frozen=True, eq=False)
class Execution:
    """What happened when a plan was executed by :func:`simulate`; truthy iff it arrived.

    Attributes
    ----------
    reason : str
        The outcome, one of :data:`OUTCOMES`.
    detail : str
        One sentence on the outcome.
    times : (T,) float array
        Simulated time of each record (every ``dt``, the first at 0).
    poses : (T, 3) float array
        The object's actual pose ``(x, y, theta)`` at each record (theta
        is continuous, not wrapped).
    robots : (T, n, 2) float array
        The robots' actual centers.
    robot_speeds : (T,) float array
        The largest robot speed over the step before each record (its move
        over ``dt``; 0 at the first record).
    touching : (T, n) bool array
        Robots in contact with the object during the step before the record.
    robot_impulses : (T,) float array
        The largest robot-object contact impulse of that step (0 without contact).
    obstacle_contacts : (T,) int array
        Object-obstacle contacts (arbiters) during that step.
    obstacle_impulses : (T,) float array
        The largest object-obstacle contact impulse of that step.
    lapses : (L,) float array
        Times of the control steps at which the robots' actual positions did
        not capture the object at its actual pose (a lapse of the cage).
    leads : (C,) float array
        The lead of every control step (1 open loop; see :class:`CageController`).
    final_error : (2,) float array
        Distance and angle (radians) between the last pose and the goal.
    duration : float
        Simulated time.
    wall_time : float
        Seconds of computation (a measurement, not part of the result).
    feedback : bool
        Whether the cage was re-anchored on the observed pose.
    mass, ground_friction, contact_friction : float
        The object's mass and the friction coefficients of this run.
    start_offset : (3,) float array
        The object's start pose minus the plan's.
    disturbance_times : (D,) float array
        Times of the disturbance impulses applied.
    max_force, max_speed, slop : float
        The robots' limits and the engine's collision slop.
    plan : TransportPlan
        The executed plan (not in :meth:`to_dict`).
    """

    reason: str
    detail: str
    times: np.ndarray = field(repr=False)
    poses: np.ndarray = field(repr=False)
    robots: np.ndarray = field(repr=False)
    robot_speeds: np.ndarray = field(repr=False)
    touching: np.ndarray = field(repr=False)
    robot_impulses: np.ndarray = field(repr=False)
    obstacle_contacts: np.ndarray = field(repr=False)
    obstacle_impulses: np.ndarray = field(repr=False)
    lapses: np.ndarray
    leads: np.ndarray = field(repr=False)
    final_error: np.ndarray
    duration: float
    wall_time: float
    feedback: bool
    mass: float
    ground_friction: float
    contact_friction: float
    start_offset: np.ndarray
    disturbance_times: np.ndarray
    max_force: float
    max_speed: float
    slop: float
    plan: object = field(repr=False)

    def __post_init__(self) -> None:
        freeze(self)

    def __bool__(self) -> bool:
        return self.reason == "arrived"

    def to_dict(self) -> dict:
        """Plain-JSON form of every field but ``plan``."""
        out = plain_fields(self)
        del out["plan"]
        return out


def _wrap(a):
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def _check_plan(plan) -> None:
    if not plan:
        raise InvalidParameterError(
            f"plan must be a successful plan, got a failed plan ({plan.reason})")


def _as_finish(finish):
    if finish is None:
        return None
    if not (hasattr(finish, "duration") and callable(getattr(finish, "robots_at", None))):
        raise InvalidParameterError(
            "finish must have a duration and robots_at(t) (robots relative to the goal "
            f"pose), got {type(finish).__name__}")
    play, times = getattr(finish, "free_play", None), getattr(finish, "times", None)
    if play is not None and times is not None:
        play, times = np.asarray(play, float), np.asarray(times, float)
        if play.ndim != 2 or play.shape[1] != 2 or times.shape != (len(play),):
            raise InvalidParameterError(
                "finish.free_play must be (S, 2) and finish.times (S,), got shapes "
                f"{play.shape} and {times.shape}")
    else:
        play = times = None
    return _Finish(as_nonnegative(finish.duration, "finish.duration"), finish.robots_at,
                   play, times)


def _handover(plan, finish) -> tuple[float, np.ndarray]:
    """When :meth:`CageController.step` hands over to ``finish``, on the plan's
    clock, and the plan's pose then: where the plan's last segment, a turn on
    the spot, starts (a loose cage cannot turn the object; the closed cage
    can), else at its end, at the goal."""
    goal = np.asarray(plan.goal, float)
    T = float(plan.duration)
    path = np.asarray(plan.path, float)
    if finish is None or len(path) < 2 or np.any(path[-1, :2] != path[-2, :2]):
        return T, goal
    k = int(np.sum(plan.segment_steps[:-1]))  # the set where the turn starts
    return float(plan.times[k]), np.asarray(plan.set_pose(k), float)


class ProofCache:
    """Cages proven by :func:`corral.verify`, each covering the robot sets near it.

    A proof that robots of radius ``rho`` at centers ``X`` (object frame) cage
    the object also holds for robots of any radius ``rho' > rho`` at centers
    ``Y`` with ``|Y_i - X_i| <= rho' - rho`` for every ``i`` that do not
    overlap the object: each new disc contains the old one, so the free
    placements of the object only shrink, and the component of its present
    placement stays inside the old, bounded one.  :meth:`covers` applies
    this rule; :class:`CageController` proves with smaller radii than its own
    (points first, at most ``radius - COVER * r``) so that a proof serves the
    next control steps too.

    Examples
    --------
    >>> cache = ProofCache()
    >>> cache.add(np.zeros((3, 2)), 0.5)
    >>> cache.covers(np.array([np.full((3, 2), 0.05), np.full((3, 2), 0.2)]), 0.6).tolist()
    [True, False]
    """

    #: The radius given up by a cached proof, as a fraction of the robot radius.
    COVER = 0.25

    def __init__(self):
        self.centers: list[np.ndarray] = []
        self.radii: list[float] = []

    def __len__(self) -> int:
        return len(self.radii)

    def add(self, centers, radius: float) -> None:
        """Record a proof for robots of ``radius`` at ``centers`` (n, 2)."""
        self.centers.append(np.array(centers, float))
        self.radii.append(float(radius))

    def covers(self, robots, radius: float) -> np.ndarray:
        """Which robot sets (k, n, 2), of ``radius`` and not overlapping the
        object, a recorded proof covers (k,) bool."""
        Y = np.asarray(robots, float)
        out = np.zeros(len(Y), bool)
        for X, rho in zip(self.centers, self.radii):
            room = (radius - rho) * (1.0 - 1e-9)
            if room > 0 and X.shape == Y.shape[1:]:
                out |= np.hypot(*(Y - X).transpose(2, 0, 1)).max(-1) <= room
        return out


class CageController:
    """Robot targets for a plan, re-anchored on an observed object pose.

    :meth:`targets` places the plan's robots -- expressed in the frame of
    the ICD set in force (after the plan, ``finish``'s robots in the goal's
    frame) -- at the *cage pose* ``q_obs + lambda (q_nom - q_obs)`` for the
    largest ``lambda`` of :data:`LEADS` (the turn led by at most 2, 1 or 0
    times) whose robots capture the object at the observed pose, and on
    whose way from ``lambda = 0`` no target reaches deeper than ``push``
    into the object.  The robots thus reach at most ``push`` into the
    object and push it.  Capture is judged by the capture condition
    (:func:`corral.check_capture_batch`, radii ``radius - margin``) with the
    plan's subset ``B`` or one of its erosions (:data:`corral.capture.EROSIONS`,
    then :meth:`by_erosion`), a robot that would reach into the object pushed
    back onto its boundary for the check, so the certified formation is the
    one the robots take when they push.  ``lambda = 1`` is the plan itself; ``lambda = 0`` keeps every
    robot in its ICD of the observed pose, which captures by the ICD
    property.

    :meth:`step` does the same on the controller's own clock, which stops
    while the cage is far behind the nominal one (the plan waits for the
    object), moves no target more than ``push`` between calls (toward the
    nearest certified cage when none within ``push`` is), and runs the
    finish (e.g. a :func:`corral.squeeze`): it brings the plan's last cage to
    the object, closes it there, then carries the closed cage to the goal
    (see the module's Control).  Usable outside the simulator: feed it any
    observed pose.

    Parameters
    ----------
    plan : TransportPlan
        A successful plan.
    finish : optional
        An object with ``duration`` and ``robots_at(tau)``: (n, 2) robot
        positions relative to the goal pose for ``tau`` in ``[0, duration]``,
        executed after the plan.
    margin : float
        Robot radius (``>= 0``) given up in the checks: contacts may sink
        this deep, and smaller robots only capture less.
    noise : (2,) float, optional
        Standard deviations (``>= 0``) of the observed position and heading.
        The checks give up one standard deviation of the pose they judge
        besides ``margin``: the observation's, and once observations are
        smoothed (see ``smoothing``) the estimate's, ``sqrt(alpha / (2 -
        alpha))`` of it (0.42 for 0.3); the certified free play of the
        finish is widened by as much.  Default none.
    push : float, optional
        How deep (``>= 0``) a target may reach into the observed object
        (the drive's push), and how far a target may move between calls
        of :meth:`targets` (the finish may exceed it when no cage within it
        is certified); default a 20 Hz step at twice the
        plan's speed (the simulator's robots' top speed).
    proofs : int
        Candidates beyond the best certified one that :func:`corral.verify` may
        prove per call (``>= 0``; default 2).  The capture condition rejects
        a robot pressing on a flat side of ``B`` whose neighbors are farther
        from that side (the lines of its gaps cut ``B + D(r)`` beyond it); the
        verifier proves such pushing cages (0.1-0.3 s each for 9 robots around
        the L bracket), first with point robots, and the proof then covers the
        robot sets near it (:class:`ProofCache`), so that the next control
        steps need no new proof.

    smoothing : float, optional
        The gain ``alpha`` in ``(0, 1]`` of the exponential smoothing that
        :meth:`step` applies to the observed poses once the plan's time is over
        (the finish, or the last cage held at the goal), where the object is
        held or at rest (``estimate += alpha (observed -
        estimate)``; with noise of standard deviation ``s`` the estimate's is
        ``s sqrt(alpha / (2 - alpha))``, 0.4 s for 0.3); default none.  No
        smoothing while the plan runs: a lagging estimate would let the cage
        fall behind a moving object, and an extrapolating one would let it
        drive the object on.

    Attributes
    ----------
    estimate : (3,) float array or None
        The pose estimate of the last :meth:`step`.
    clock : float
        The plan time reached by :meth:`step` (starts at 0).
    lead : float
        The lead of the last call.
    behind : float
        How far the cage of the last call was behind the nominal one: the
        distance of their poses, ``(1 - lead) (|dx, dy| + reach |dtheta|)``
        (``dx, dy``: the move of the object's centroid, ``reach``: the
        farthest robot from it), 0 for a lead of 1 or more; ``inf`` while the
        finish waits for the object.
    proved : int
        The :func:`corral.verify` calls of the last call.
    phase : str
        ``"plan"``, then with a finish ``"close"``, ``"carry"`` and ``"done"``.
    anchor : (3,) float array or None
        The finish's cage pose: where the closing formations stand (while
        closing; it starts where the plan's last cage stands), where the carry
        of the closed cage started (while carrying).
    cache : ProofCache
        The proofs found so far.
    yaw : float
        The turn (radians, about the object's centroid) that :meth:`step`
        gave the remaining plan toward the object's heading: when the heading
        kept the cage behind for :data:`STALL` control steps, by at most
        :data:`TRACK` ``push`` at the farthest robot a step, where the turned
        footprint keeps the plan's clearance from the obstacles (0: the
        plan's own headings).
    handover : float
        The plan time at which :meth:`step` hands over to ``finish``: where
        the plan's last segment, a turn on the spot, starts, else the plan's
        end (always the end without a finish).

    Examples
    --------
    >>> from corral import plan_transport
    >>> sq = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> plan = plan_transport(sq, (3.0, 0.0, 0.0), 0.1,
    ...                       discs=(1.9 * np.c_[np.cos(a), np.sin(a)], np.full(8, 0.2)))
    >>> ctl = CageController(plan)
    >>> bool(np.allclose(ctl.targets(1.0, plan.pose_at(1.0)), plan.robots_at(1.0)))
    True
    >>> _ = ctl.step(plan.pose_at(0.0), 0.05)  # the object where the plan wants it
    >>> ctl.clock, ctl.lead >= 1
    (0.05, True)
    """

    def __init__(self, plan, *, finish=None, margin: float = 0.0, push: float | None = None,
                 proofs: int = 2, smoothing=None, noise=None):
        _check_plan(plan)
        self.plan, self.finish = plan, _as_finish(finish)
        self.margin = as_nonnegative(margin, "margin")
        self.outline = np.asarray(plan.shape.exterior)
        self.solid = plan.shape.filled.geometry
        self.tolerance = as_tolerance(plan.tolerance)
        self.subsets = eroded_subsets(plan.shape, plan.subset)
        self._width = None  # B's width, measured when first needed
        c = plan.shape.geometry.centroid
        self.center = np.array([c.x, c.y])  # the object turns about its centroid
        self.push = (0.1 * float(plan.speed) if push is None  # a 20 Hz step at twice its speed
                     else as_nonnegative(push, "push"))
        self.proofs = as_int(proofs, "proofs", low=0)
        self.smoothing = None if smoothing is None else _as_smoothing(smoothing)
        self.noise = _as_noise(noise)
        self.pose_margin = (0.0, 0.0)
        self.estimate = None
        self.cache = ProofCache()
        self._level = self._calls = 0
        self._certifier = 0  # the subset of the last capture certified by captures()
        self._turn = None  # the last turn of targets() toward the nominal cage ...
        self._turn_lead = 0.0  # ... and the share of it its cage led the object by
        self.clock = 0.0
        self.lead = 1.0
        self.behind = 0.0
        self.phase = "plan"
        self._last = None
        self._cage = None  # the last cage pose of targets() and its ICD set's pose
        self._waiting = 0
        self.anchor = None
        self.carry_time = 0.0
        self._held_reach = None  # the closed cage's reach from the centroid, once asked
        self.proved = 0
        self.handover, self._handover_pose = _handover(plan, self.finish)
        self.yaw = 0.0  # the turn of the remaining plan toward the object's heading
        self._stalled = 0  # control steps of the plan phase with the clock stopped
        self._footprint = None  # the plan's footprint among its obstacles, once asked
        self._robots = None  # the robots' observed positions of the last call, if given
        self._zone = None  # the object grown beyond the robots' radius, once asked ...
        self._nearest = partial(nearest_on_polygon, poly=self.outline)  # ... its nearest points

    @property
    def radius(self) -> float:
        """The robots' radius in the checks: the plan's less :attr:`sink` (at least 0)."""
        return max(0.0, float(self.plan.radius) - self.sink)

    @property
    def sink(self) -> float:
        """How deep a robot may reach into the object in the checks: ``margin``
        plus one standard deviation of the judged position (:attr:`spread`)."""
        return self.margin + self.spread[0]

    @property
    def spread(self) -> tuple[float, float]:
        """The standard deviations of the judged pose (position, heading): the
        observation's ``noise``, scaled by ``sqrt(alpha / (2 - alpha))`` once
        observations are smoothed with gain ``alpha``."""
        f = 1.0
        if self.smoothing is not None and self._smoothed():
            f = _estimate_share(self.smoothing)
        return (f * self.noise[0], f * self.noise[1])

    def _smoothed(self) -> bool:
        """Whether :meth:`step` smooths the observed poses now: once the plan's
        time is over (the finish, or the last cage held at the goal)."""
        return not (self.phase == "plan" and self.clock < self.handover)

    @property
    def end(self) -> float:
        """The plan's duration plus the finish's (and, once :meth:`step` started
        the finish, the time to carry the closed cage to the goal)."""
        return float(self.plan.duration) + (self.finish.duration + self.carry_time
                                             if self.finish else 0.0)

    @property
    def done(self) -> bool:
        """Whether :meth:`step` went through the whole plan (and finish)."""
        return self.clock >= self.end - 1e-9 and (self.finish is None or self.phase == "done")

    def nominal(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """The robots in the frame of the nominal cage at time ``t`` (n, 2), and its pose (3,)."""
        plan, T = self.plan, float(self.plan.duration)
        if self.finish is not None and t > T:
            tau = min(t - T, self.finish.duration)
            return np.asarray(self.finish.robots_at(tau), float), np.asarray(plan.goal, float)
        q = plan.set_pose(plan.set_index_at(t))
        return to_frame(plan.robots_at(t), q), q

    def open_loop(self, t: float) -> np.ndarray:
        """The plan's robots (n, 2) at time ``t`` (and ``finish``'s after it)."""
        v, q = self.nominal(t)
        return transform_points(v, q)

    def targets(self, t: float, observed_pose, robots=None) -> np.ndarray:
        """Robot targets (n, 2) at time ``t`` for the object observed at ``observed_pose``
        (``robots``: the robots' observed positions (n, 2), see :meth:`step`)."""
        q_obs = as_pose(observed_pose, name="observed_pose")
        self._observe_robots(robots)
        v, q_set = self.nominal(float(t))
        q_nom = self._turned(q_set, self.yaw) if self.yaw else q_set
        d = self._diff(q_obs, q_nom)
        reach = float(np.hypot(*(v - self.center).T).max())
        d[2], most = self._unflipped(d[2], reach)
        length = math.hypot(d[0], d[1]) + reach * abs(d[2])
        leads = _lead_table(length, self.push, min(self.lead, LEADS[0]))
        if np.isfinite(most):  # unwinding the turn's lead (always keeps the turn 0)
            leads = leads[leads[:, 2] * abs(d[2]) <= most]
        if t >= float(self.plan.duration):  # at the goal: lead at most push beyond it
            leads = leads[(leads[:, 0] - 1.0) * length <= self.push]  # (or it pushes to and fro)
        poses = self._move(q_obs, d, leads[:, 0], leads[:, 2])
        P = transform_points(v, poses)  # (L, n, 2)
        local, depth = self.pushed_out(to_frame(P, q_obs))
        near = _clear_ways(leads, depth.max(-1) > self.push)
        enough = int(np.sum(leads[:, 0] >= 1.0)) - 1
        base = self._base(q_obs)
        if base is None:
            i = self._choose(local, near, enough)
        else:  # no jumps: the robots in transit between two cages form no certified one
            move = np.hypot(*(P - base).transpose(2, 0, 1)).max(-1)
            i = self._choose(local, near & (move <= self.push), enough)
            if i < 0 and t >= float(self.plan.duration) and self._holds(q_obs):
                return self._last  # at the goal: else hold the last cage while it captures
            if i < 0:  # else the certified cage the robots reach with the least move
                order = np.argsort(move, kind="stable")
                k = self._choose(local[order], near[order])
                i = int(order[k]) if k >= 0 else -1
        i = i if i >= 0 else len(leads) - 1
        self.lead = float(leads[i, 0])
        self._turn_lead = float(leads[i, 2])
        self.behind = (1.0 - min(1.0, self.lead)) * float(length)
        self._cage = (poses[i], q_set)
        goal = P[i]
        if base is not None and move[i] > self.push:  # in transit
            goal = base + (self.push / move[i]) * (P[i] - base)
        self._last = goal
        return goal

    def _observe_robots(self, robots) -> None:
        """Keep the robots' observed positions of this call (None: not observed)."""
        if robots is None:
            self._robots = None
            return
        robots = np.asarray(robots, float)
        n = len(self.plan.disc_radii)
        if robots.shape != (n, 2) or not np.all(np.isfinite(robots)):
            raise InvalidParameterError(
                f"robots must be a finite ({n}, 2) array of robot positions, got shape "
                f"{robots.shape}")
        self._robots = robots

    def _base(self, q_obs: np.ndarray) -> np.ndarray | None:
        """Where the next targets are measured from (no target more than ``push``
        from it): the last targets, except that a robot observed more than ``push``
        from its target (held back: by the object, which it would have to pass
        through, or by another robot) counts from where it is.  Measured from
        the last targets alone, the targets of a held-back robot ran on ``push``
        a step and its lag grew to twice the object's size, the robots in
        between forming no cage; None before the first targets.

        A pushing robot's target lies inside the object (up to ``push``): its
        lag is measured from that target pushed out onto the object observed at
        ``q_obs``, where the robot stands while it pushes (measured from the
        target itself, every pushing robot counted as held back, and in the L
        bracket's slalom one kept pressing while the clock stood still)."""
        if self._last is None or self._robots is None:
            return self._last
        stand = transform_points(self.pushed_out(to_frame(self._last, q_obs))[0], q_obs)
        lag = np.hypot(*(self._robots - stand).T)
        return np.where((lag > self.push)[:, None], self._robots, self._last)

    def _holds(self, q_obs: np.ndarray) -> bool:
        """Whether the last targets, held where they are, capture the object at
        ``q_obs`` and reach at most ``push`` into it."""
        local, depth = self.pushed_out(to_frame(self._last, q_obs))
        if not depth.max() <= self.push:
            return False
        asked = self.proved
        held = self._choose(local[None], np.ones(1, bool)) == 0
        self.proved += asked
        return held

    def _unflipped(self, turn: float, reach: float) -> tuple[float, float]:
        """The turn toward the nominal cage, and the most the next cage may lead the
        object's turn by (radians; inf: no limit).

        With the object about half a turn off the nominal cage, the wrapped turn
        flips sign between calls, and with it every led cage: each robot would
        jump by up to the lead's turn times ``reach``.  When it flips while the
        last cage led the turn by more than ``TRACK * push`` at ``reach``, the turn
        stays on the last side and the lead unwinds by that much a call (the rest
        of ``push`` is left to the object's own motion), until the switch to the
        short way costs no jump."""
        last, led = self._turn, self._turn_lead * abs(self._turn or 0.0)
        step = TRACK * self.push / max(reach, 1e-300)
        if last is not None and abs(turn - last) > math.pi and led > step:
            self._turn = turn + math.copysign(2 * math.pi, last - turn)
            return self._turn, led - step
        self._turn = turn
        return turn, math.inf

    def _first_of(self, q_obs: np.ndarray, options) -> tuple[int, np.ndarray]:
        """The first of ``options`` (robots (n, 2) in the object frame, the pose they
        are placed at) that captures the object at ``q_obs``, reaches at most
        ``push`` into it and moves no target more than ``push`` from the last
        ones (no jumps; else the certified one with the least move), and its
        targets (n, 2); ``(-1, last targets)`` when none is certified."""
        P = np.stack([transform_points(v, pose) for v, pose in options])
        local, depth = self.pushed_out(to_frame(P, q_obs))
        near = depth.max(-1) <= self.push
        base = self._base(q_obs)
        if base is None:
            i = self._choose(local, near)
        else:
            move = np.hypot(*(P - base).transpose(2, 0, 1)).max(-1)
            i = self._choose(local, near & (move <= self.push * (1.0 + 1e-9)))
            if i < 0:
                order = np.argsort(move, kind="stable")
                k = self._choose(local[order], near[order])
                i = int(order[k]) if k >= 0 else -1
        if i >= 0:
            self._last = P[i]
        return i, self._last

    def _toward(self, pose, q_obs: np.ndarray, robots: np.ndarray, share: float = TRACK
                ) -> tuple[np.ndarray, bool]:
        """``pose`` moved toward ``q_obs`` (the centroid's move and the turn of
        :meth:`_diff`, in proportion) so that none of ``robots`` (n, 2, placed at
        ``pose``) moves more than ``share * push``: a cage the robots can follow
        in one control step; and whether it reached ``q_obs``."""
        d = self._diff(pose, q_obs)
        reach = float(np.hypot(*(robots - self.center).T).max())
        length = math.hypot(d[0], d[1]) + reach * abs(d[2])
        if length <= share * self.push:
            return np.array(q_obs, float), True
        f = share * self.push / length
        return self._move(pose, d, f, f), False

    def _plan_cage(self) -> np.ndarray:
        """The pose at which the finish's first robots (goal frame) stand where the
        plan's last targets do: the last cage pose of :meth:`targets` with the
        frame of the set at :attr:`handover` (the goal's, or where the plan's
        last turn on the spot starts: the same formation) in place of its ICD
        set's (that pose itself before any)."""
        g = self._handover_pose
        if self._cage is None:
            return g.copy()
        c, s = self._cage
        xy = transform_points(to_frame(g[:2], s), c)
        return np.r_[xy, c[2] - s[2] + g[2]]

    def within(self, pose, anchor, tau: float):
        """Whether ``pose`` lies within the finish's certified free play about
        ``anchor`` at its time ``tau`` (the bound of the formation being
        approached), grown by :attr:`pose_margin`; None when the finish states
        no free play."""
        fin = self.finish
        if fin is None or fin.free_play is None:
            return None
        k = min(int(np.searchsorted(fin.times, tau - 1e-12)), len(fin.free_play) - 1)
        err = _pose_error(np.asarray(pose, float), np.asarray(anchor, float))
        play = fin.free_play[k]
        spread = self.spread
        return bool(err[0] <= play[0] + self.pose_margin[0] + spread[0]
                    and err[1] <= play[1] + self.pose_margin[1] + spread[1])

    def _start_carry(self, anchor: np.ndarray) -> None:
        """The cage is closed around ``anchor``: carry it from there to the goal."""
        self.anchor = np.array(anchor, float)
        self._carry, self._mu = self._diff(self.anchor, self.plan.goal), 0.0
        self.carry_time = self._length(self._carry) / max(float(self.plan.speed), 1e-12)
        self.phase = "carry" if np.any(self._carry != 0) else "done"

    def _finish_step(self, q: np.ndarray, period: float) -> np.ndarray:
        """One control step of the finish: close the cage around the object (its
        anchor starts where the plan's last cage stands), then carry the closed
        cage to the goal.  Each step the cage pose either stays or moves toward
        the observed pose by at most :data:`TRACK` ``push`` (:meth:`_toward`;
        first when the object is outside the certified free play of the
        formation approached, or after :data:`STALL` steps without progress),
        and the cage goes ahead only when the cage ahead captures the object at
        the observed pose, no target moves more than ``push``, and the object
        lies within that free play."""
        fin, g = self.finish, np.asarray(self.plan.goal, float)
        if self.phase == "plan":
            self.phase, self.anchor, self._tau, self._mu = "close", self._plan_cage(), 0.0, 0.0
            if self._last is None:
                self._last = transform_points(np.asarray(fin.robots_at(0.0), float), self.anchor)
        T, D = float(self.plan.duration), fin.duration
        if self.phase == "close":
            tau = min(self._tau + period, D)
            now, ahead = (np.asarray(fin.robots_at(x), float) for x in (self._tau, tau))
            toward, there = self._toward(self.anchor, q, now)
            if there:  # the cage is around the object: close it there
                options = [(ahead, toward), (ahead, self.anchor), (now, toward),
                           (now, self.anchor)]
            else:      # first bring the cage to the object, as fast as the robots follow
                options = [(now, self._toward(self.anchor, q, now, 1.0)[0]), (now, toward),
                           (now, self.anchor)]
            i, goal = self._first_of(q, options)
            if i >= 0:
                self.anchor = np.array(options[i][1], float)
            went = there and i in (0, 1) and self.within(q, self.anchor, tau) is not False
            self._progress(went)
            if went:
                self._tau = tau
                if tau >= D:
                    self._start_carry(self.anchor)
            self.clock = T + self._tau
            return goal
        last = np.asarray(fin.robots_at(D), float)
        cage = self._move(self.anchor, self._carry, self._mu, self._mu)
        toward, _ = self._toward(cage, q, last)
        d = self._diff(toward, g)
        fresh = self._step(d, period)
        mu = min(self._mu + self._step(self._carry, period), 1.0)
        # (pose, on the carry's line, ahead): on along the line, or from toward the object
        line = [(self._move(self.anchor, self._carry, mu, mu), True, True), (cage, True, False)]
        track = [(self._move(toward, d, fresh, fresh), False, True),
                 (self._toward(cage, q, last, 1.0)[0], False, False)]
        first, second = self._order(self.within(q, cage, D), line, track)
        options = [first[0], second[0], first[1], second[1]]
        i, goal = self._first_of(q, [(last, o[0]) for o in options])
        if i < 0:
            self._progress(False)
            return goal
        pose, on_line, ahead = options[i]
        if not on_line:  # the object slipped in the cage: carry it on from toward it
            self._start_carry(toward if ahead else pose)
            mu = fresh
        went = ahead and self.within(q, pose, D) is not False
        self._progress(went)
        if went:
            self._mu = mu
            if mu >= 1.0:
                self.phase = "done"
        elif not on_line:
            self._mu = 0.0
        self.clock = T + D + self._mu * self.carry_time
        return goal

    def _order(self, held, stay, move) -> tuple:
        """The finish's two choices, the preferred first: ``stay`` (the cage where it
        is) while the object lies within the free play about it (``held`` not
        False) and the finish makes progress, else ``move`` (toward the object)."""
        return (move, stay) if held is False or self._waiting >= STALL else (stay, move)

    def _progress(self, went: bool) -> None:
        """Count the finish's control steps without progress (:data:`STALL`); the
        lead is 1 while the finish goes ahead, else 0 (and :attr:`behind` inf)."""
        self._waiting = 0 if went else self._waiting + 1
        self.lead, self.behind = (1.0, 0.0) if went else (0.0, np.inf)

    def _diff(self, q_from, q_to) -> np.ndarray:
        """The way from pose ``q_from`` to ``q_to``: the move of the object's centroid
        and the turn (wrapped to ``[-pi, pi)``), (3,)."""
        a, b = np.asarray(q_from, float), np.asarray(q_to, float)
        return np.r_[transform_points(self.center, b) - transform_points(self.center, a),
                     _wrap(b[2] - a[2])]

    def _move(self, q, d: np.ndarray, lam, turn) -> np.ndarray:
        """Pose ``q`` moved ``lam`` of the way ``d`` (:meth:`_diff`) and turned ``turn``
        of its turn about the object's centroid; (3,) or (k, 3) for arrays."""
        q = np.asarray(q, float)
        lam, turn = np.asarray(lam, float), np.asarray(turn, float)
        c = transform_points(self.center, q) + lam[..., None] * d[:2]
        th = q[2] + turn * d[2]
        cos, sin = np.cos(th), np.sin(th)
        x = c[..., 0] - (cos * self.center[0] - sin * self.center[1])
        y = c[..., 1] - (sin * self.center[0] + cos * self.center[1])
        return np.stack([x, y, th], -1)

    def _length(self, d: np.ndarray) -> float:
        """The length of the way ``d`` (:meth:`_diff`) for the closed cage: the
        centroid's move plus the turn times the farthest robot's reach."""
        if self._held_reach is None:
            last = np.asarray(self.finish.robots_at(self.finish.duration), float)
            self._held_reach = float(np.hypot(*(last - self.center).T).max())
        return math.hypot(d[0], d[1]) + self._held_reach * abs(d[2])

    def _step(self, d: np.ndarray, period: float) -> float:
        """The fraction of the way ``d`` (a pose difference) the closed cage moves
        in ``period`` at the plan's speed (1 when there is no way to go)."""
        length = self._length(d)
        return min(1.0, float(self.plan.speed) * period / length) if length > 0 else 1.0

    def _choose(self, local: np.ndarray, near: np.ndarray, enough: int = 0) -> int:
        """The first candidate (k, n, 2; object frame) where ``near`` that is certified:
        by the capture condition, a cached proof, or a new proof (at most
        ``proofs``, none when a candidate up to index ``enough`` is certified
        without one); -1 when none is."""
        i = self.first_certified(local, near)
        self.proved = 0
        ahead = np.flatnonzero(near[: i if i >= 0 else None])
        covered = ahead[self.cache.covers(local[ahead], self.radius)] if len(self.cache) else ()
        i = int(covered[0]) if len(covered) else i
        if 0 <= i <= enough:
            return i
        for j in self._worth_proving(near, i):  # candidates beyond the certified, best first
            if self.by_erosion(local[j]):
                return j
            self.proved += 1
            if self._proves(local[j]):
                return j
        return i

    def by_erosion(self, local: np.ndarray) -> bool:
        """Whether the capture condition certifies robots ``local`` (n, 2; object
        frame, in cycle order) with ``B`` eroded by some ``delta`` (Lemma 3: any
        convex subset will do), found by bisection in :data:`ERODE_STEPS` steps.

        A robot pressing on ``B`` fails the surrounding rule for ``B`` and passes
        for ``B`` eroded by about its depth, while the gaps must stay below the
        eroded width plus ``2 r``: a wide gap says ``delta`` is too large, a
        robot on the wrong side of a gap line that it is too small.  The
        search starts below ``(W + 2 r - g) / 2`` for the largest gap ``g``
        (erosion by ``delta`` takes at least ``2 delta`` off the width).
        """
        B = self.subsets[0]
        W = self._width if self._width is not None else self._measure_width(B)
        gap = float(np.hypot(*(np.roll(local, -1, 0) - local).T).max())
        lo, hi = 0.0, (W + 2 * self.radius - gap) / (2 * W)
        for _ in range(ERODE_STEPS if hi > 0 else 0):
            f = 0.5 * (lo + hi)
            sub = erosion(self.plan.shape, B, f * W)
            if sub is None:  # B vanished
                hi = f
                continue
            got = check_capture(self.plan.shape, local, self.radius, subset=sub,
                                tolerance=self.tolerance, order="given")
            if got:
                return True
            if got.reason == "gap-too-wide":
                hi = f
            elif got.reason == "not-surrounding":
                lo = f
            else:  # erosion does not help
                return False
        return False

    def _measure_width(self, B: np.ndarray) -> float:
        from .width import width

        self._width = float(width(B).value)
        return self._width

    def step(self, observed_pose, period: float, robots=None) -> np.ndarray:
        """Robot targets (n, 2) for the control period ahead, on the controller's clock.

        ``robots``: the robots' observed positions (n, 2), optional.  A robot
        more than ``push`` from where its last target puts it (that target pushed
        out onto the object: a pushing robot stands there) is held back and gets
        its next target within ``push`` of where it is (:meth:`_base`).

        With ``smoothing``, the observed pose is first smoothed during the
        finish (:attr:`estimate`).  The targets are
        those of :meth:`targets` at ``clock + period``; the
        clock then advances by ``period * max(0, 1 - behind / push)``: at full
        rate while the cage follows the nominal one, not at all once the cage
        is ``push`` or more behind it (:attr:`behind`).
        """
        period = as_positive(period, "period")
        q = as_pose(observed_pose, name="observed_pose")
        if self.smoothing is not None:
            q = self._filter(q)
        self._observe_robots(robots)
        if self.finish is None or (self.phase == "plan"
                                   and self.clock + period <= self.handover):
            goal = self.targets(self.clock + period, q, self._robots)
            self.clock += period * max(0.0, 1.0 - float(self.behind) / max(self.push, 1e-12))
            self._stalled = self._stalled + 1 if self.behind >= self.push else 0
            if self._stalled >= STALL and self.clock + period < float(self.plan.duration):
                self._follow_heading(q)
            return goal
        return self._finish_step(q, period)

    def _turned(self, q: np.ndarray, yaw: float) -> np.ndarray:
        """Pose ``q`` turned by ``yaw`` about the object's centroid."""
        return self._move(q, np.r_[0.0, 0.0, yaw], 0.0, 1.0)

    def _follow_heading(self, q: np.ndarray) -> None:
        """Turn the remaining plan toward the object's heading ``q[2]``, by at most
        :data:`TRACK` ``push`` at the farthest robot, when the heading keeps the
        cage a ``push`` or more behind the nominal one.

        A loose cage cannot turn back an object that spun inside it: the
        certified cages near the nominal heading cannot push it on, and those at
        the object's heading are a jump away, so the clock would stop.  The
        turned plan is taken only where its footprint (the rattle ring or the
        object, and the discs grown by ``r``) keeps the plan's clearance from its
        obstacles; the capture checks judge every cage as before."""
        v, q_set = self.nominal(self.clock)
        reach = max(float(np.hypot(*(v - self.center).T).max()), 1e-300)
        err = float(_wrap(q[2] - q_set[2] - self.yaw))
        if abs(err) * reach <= self.push:
            return  # the heading is not what holds the cage back
        step = TRACK * self.push / reach
        yaw = self.yaw + min(max(err, -step), step)
        if self.plan.obstacles and not self._clear(q_set, yaw):
            return
        self.yaw = yaw

    def _clear(self, q: np.ndarray, yaw: float) -> bool:
        """Whether the plan's footprint at pose ``q`` turned by ``yaw`` about the
        centroid keeps the plan's clearance from its obstacles."""
        plan = self.plan
        if self._footprint is None:
            from .transport import _Footprint

            body = plan.rattle if plan.jam_free and len(plan.rattle) else self.outline
            self._footprint = _Footprint(np.asarray(body, float), plan.disc_centers,
                                         plan.disc_radii, float(plan.radius), plan.obstacles)
        pose = self._turned(q, yaw)
        return bool(self._footprint.clearance(pose[None])[0] > float(plan.clearance))

    def _filter(self, q: np.ndarray) -> np.ndarray:
        """The pose estimate after observing ``q``: ``q`` itself while the plan
        runs, exponentially smoothed once its time is over (the finish, or the
        last cage held at the goal)."""
        if self.estimate is None or not self._smoothed():
            self.estimate = q.copy()
            return q
        miss = q - self.estimate
        miss[2] = _wrap(miss[2])
        self.estimate = self.estimate + self.smoothing * miss
        return self.estimate.copy()

    def first_certified(self, local: np.ndarray, among=None) -> int:
        """The first of the robot sets (k, n, 2; object frame, outside the object)
        that the capture condition certifies with ``B`` or one of its erosions
        (radii ``radius``), among those where ``among`` (k,) bool is true (default
        all); -1 when none is."""
        todo = np.ones(len(local), bool) if among is None else np.asarray(among, bool)
        best = len(local)
        for sub in self.subsets:  # B for all, each erosion for the sets ahead of the best
            rows = np.flatnonzero(todo[:best])
            if not len(rows):
                break
            ok = check_capture_batch(self.plan.shape, local[rows], self.radius, subset=sub,
                                     tolerance=self.tolerance)
            if ok.any():
                best = int(rows[int(np.argmax(ok))])
        return best if best < len(local) else -1

    def _worth_proving(self, near: np.ndarray, i: int) -> list[int]:
        """At most ``proofs`` candidates ahead of candidate ``i`` (all when ``i < 0``):
        the first, then halfway."""
        ahead = np.flatnonzero(near[: i if i >= 0 else None])
        picks = sorted({int(ahead[k]) for k in
                        np.linspace(0, len(ahead) - 1, self.proofs).round().astype(int)}
                       ) if len(ahead) and self.proofs else []
        return picks

    def _proves(self, local: np.ndarray, exact: bool = False) -> bool:
        """Whether :func:`corral.verify` proves that robots ``local`` (object frame)
        cage the object, trying radii that cover more first (see
        :class:`ProofCache`): points, half of ``radius``, ``radius - COVER * r``
        (each proof recorded in :attr:`cache`), and, ``exact``, ``radius``.  A call
        starts at the level that last succeeded, every eighth one level below."""
        import shapely

        r = float(self.plan.radius)
        levels = [0.0, 0.5 * self.radius, max(0.0, self.radius - ProofCache.COVER * r)] + \
            ([self.radius] if exact else [])
        # robots pushed out of a notch may still sit closer than r to its other side:
        # radii they overlap are no start at all (verify refuses them)
        clear = float(shapely.distance(self.solid, shapely.points(local)).min())
        levels = [rho for rho in levels if rho < clear * (1.0 - 1e-9)]
        self._calls += 1
        probe = 1 if self._calls % 8 == 0 else 0
        try:
            for k in range(min(max(self._level - probe, 0), max(len(levels) - 1, 0)),
                           len(levels)):
                with np.errstate(divide="ignore", invalid="ignore"):  # degenerate unions
                    if verify(self.plan.shape, local, levels[k], tolerance=self.tolerance):
                        if levels[k] < self.radius:
                            self.cache.add(local, levels[k])
                        self._level = k
                        return True
            self._level = 0
            return False
        finally:
            clear_flags()  # the flags verify's GEOS calls leave raised stay here

    def pushed_out(self, local: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Robots (..., n, 2) in the object's frame, those closer than ``r`` to the
        object (or inside it) moved to distance ``r`` from its outline; and how deep
        each reached into the object (..., n), 0 for robots clear of it.  Only the
        robots in :meth:`_near_zone` are measured: the others stay as they are."""
        import shapely

        out = np.array(local, float)
        depth = np.zeros(out.shape[:-1])
        near = shapely.intersects_xy(self._near_zone(), out[..., 0], out[..., 1])
        x, y = out[near, 0], out[near, 1]
        nx, ny = self._nearest(x, y)
        dx, dy = x - nx, y - ny
        d = np.hypot(dx, dy)
        inside = shapely.contains_xy(self.solid, x, y)
        r = float(self.plan.radius)
        move = (inside | (d < r)) & (d > 0)
        sign = np.where(inside, -1.0, 1.0)
        scale = np.where(move, sign * r / np.where(d > 0, d, 1.0), 1.0)
        out[near] = np.stack([np.where(move, nx + scale * dx, x),
                              np.where(move, ny + scale * dy, y)], -1)
        depth[near] = np.where(inside, r + d, np.maximum(r - d, 0.0))
        return out, depth

    def _near_zone(self):
        """The object grown by :data:`_NEAR_GROWTH` ``r`` (prepared, built once): it
        holds every point inside the object or closer than ``r`` to it, the only
        robots that :meth:`pushed_out` moves (GEOS's buffer lies within 2 % of its
        distance, its arcs cut by chords and its input simplified by 1 %).  For an
        outline of more than :data:`_GRID_EDGES` edges, the nearest outline points
        (``_nearest``) then come from a :class:`corral._geometry.PolygonNearest`
        grid over the zone: the same points."""
        if self._zone is None:
            import shapely

            r = float(self.plan.radius)
            self._zone = (self.solid if r == 0 else
                          self.solid.buffer(_NEAR_GROWTH * r
                                            + _NEAR_SLACK * float(np.abs(self.outline).max())))
            shapely.prepare(self._zone)
            if len(self.outline) > _GRID_EDGES:
                self._nearest = PolygonNearest(self.outline, self._zone.bounds,
                                               _GRID_CELL * r)
        return self._zone

    def captures(self, robots, pose) -> bool:
        """Whether ``robots`` (n, 2, world) capture the object at ``pose`` (radii
        ``radius``): by the capture condition with ``B`` or an erosion of it, or else
        by a proof of :func:`corral.verify` (robots reaching deeper than ``margin``
        into the object do not capture).  The floating-point flags its GEOS calls
        leave raised are dropped (:func:`corral._geometry.clear_flags`)."""
        try:
            return self._captures(robots, pose)
        finally:
            clear_flags()

    def _captures(self, robots, pose) -> bool:
        """:meth:`captures` itself."""
        local = to_frame(np.asarray(robots, float), as_pose(pose))
        if len(self.plan.walls):
            return self._captures_with_walls(local, as_pose(pose))
        k = len(self.subsets)
        for j in range(k):  # B and its erosions, the one that certified last first
            sub = self.subsets[(self._certifier + j) % k]
            if check_capture_batch(self.plan.shape, local[None], self.radius, subset=sub,
                                   tolerance=self.tolerance)[0]:
                self._certifier = (self._certifier + j) % k
                return True
        _, depth = self.pushed_out(local)
        if not depth.max() <= self.sink:
            return False
        return bool(self.cache.covers(local[None], self.radius)[0]) \
            or self.by_erosion(local) or self._proves(local, exact=True)

    def _captures_with_walls(self, local: np.ndarray, pose: np.ndarray) -> bool:
        """:meth:`captures` for a cage closed by walls: the robots (object frame)
        and the plan's obstacles brought into the object's frame, judged by the
        capture condition with the walls as barriers, else by :func:`corral.verify`
        among the obstacles (:mod:`corral.barriers`)."""
        from .barriers import check_capture as capture_with_walls
        from .barriers import verify as verify_with_walls

        walls = [to_frame(np.asarray(o, float), pose) for o in self.plan.obstacles]
        with geos_flags_dropped():  # after physics steps GEOS may leave its flags raised
            if capture_with_walls(self.plan.shape, local, self.radius, obstacles=walls,
                                  subset=self.plan.subset, tolerance=self.tolerance):
                return True
            _, depth = self.pushed_out(local)
            if not depth.max() <= self.sink:
                return False
            return bool(verify_with_walls(self.plan.shape, local, self.radius, obstacles=walls,
                                          tolerance=self.tolerance))


_LEADS = np.unique(np.array(LEADS))
_FINE_STEPS = np.arange(-16, 33)
_TURNS = np.array([2.0, 1.0, 0.0])


def _lead_table(distance: float, push: float, around: float = 0.0) -> np.ndarray:
    """The candidate cage poses of :meth:`CageController.targets`, best first: rows
    ``(lambda, lambda, turn)`` multiplying the pose difference (the turn led by at
    most 2, 1 or 0 times), for the ``lambda`` of :data:`LEADS`, those that move
    the cage ``j push / 4`` (``j = 1 ... 32``) along a difference of length
    ``distance``, and those ``j push / 4`` (``j = -16 ... 32``) from the lead
    ``around`` (the last one: the cage moves on from where it was); (k, 3)."""
    values = _LEADS
    if distance > 0:
        fine = 0.25 * push * _FINE_STEPS / distance
        more = np.r_[fine[fine > 0], around + fine]
        values = np.unique(np.r_[values, more[(more >= 0) & (more <= LEADS[0])]])
    lam = np.repeat(values[::-1], 3)  # larger lambda first, then larger turn
    most = np.tile(_TURNS, len(values))
    turn = np.minimum(lam, most)
    # each (lambda, turn) once: min(lambda, 1) is min(lambda, 2) for lambda <= 1,
    # and 0 is min(lambda, 1) for lambda = 0
    once = (most == 2.0) | (turn < np.r_[np.inf, turn[:-1]])
    lam, turn = lam[once], turn[once]
    return np.stack([lam, lam, turn], -1)


def _clear_ways(leads: np.ndarray, deep: np.ndarray) -> np.ndarray:
    """For each candidate of :func:`_lead_table`, whether none of the candidates on
    its way is ``deep`` (k,) bool.  On the straight way to ``(l, l, min(l, t))``
    lie ``(l', l', l')`` for ``l' <= min(l, t)`` and ``(l', l', t)`` beyond (the
    candidate itself included)."""
    lam, turn = leads[:, 0], leads[:, 2]
    kinds, kind = np.unique(turn, return_inverse=True)
    shallowest = np.full(len(kinds), np.inf)  # the smallest deep lambda per turn
    np.minimum.at(shallowest, kind[deep], lam[deep])
    straight = lam[deep & (turn == lam)].min(initial=np.inf)
    return ~((shallowest[kind] <= lam) | (straight <= turn))


def _as_noise(value) -> tuple[float, float]:
    """``noise`` as two standard deviations (position, heading), (0, 0) for None."""
    if value is None:
        return (0.0, 0.0)
    v = np.asarray(value, dtype=float) if not isinstance(value, str) else np.array([np.nan])
    if v.shape != (2,) or not np.all(np.isfinite(v)) or np.any(v < 0):
        raise InvalidParameterError(
            f"noise must be two finite standard deviations >= 0 (position, heading), "
            f"got {value!r}")
    return (float(v[0]), float(v[1]))


def _estimate_share(alpha: float) -> float:
    """The standard deviation of an exponentially smoothed estimate (gain
    ``alpha``) of a fixed pose, as a share of the observations' own."""
    return math.sqrt(alpha / (2.0 - alpha))


def _as_smoothing(value) -> float:
    a = as_positive(value, "smoothing")
    if a > 1:
        raise InvalidParameterError(f"smoothing must be in (0, 1], got {value!r}")
    return float(a)


def _as_range(value, name: str) -> tuple[float, float]:
    """A number ``v`` as ``(v, v)``, or a pair ``(lo, hi)`` with ``0 <= lo <= hi``."""
    if isinstance(value, (tuple, list)):
        if len(value) != 2:
            raise InvalidParameterError(f"{name} must be a number or a pair (low, high), "
                                        f"got {len(value)} values")
        lo, hi = (as_nonnegative(v, name) for v in value)
        if lo > hi:
            raise InvalidParameterError(f"{name} must be a pair (low, high) with low <= high, "
                                        f"got {tuple(value)!r}")
        return lo, hi
    v = as_nonnegative(value, name)
    return v, v


class _Setup(NamedTuple):
    """The validated parameters of one run and the values drawn for it."""

    mass: float
    ground_friction: float
    contact_friction: float
    offset: np.ndarray          # start pose minus the plan's
    kicks: tuple                # (times (D,), impulses (D, 2), local points (D, 2))
    max_force: float
    max_speed: float
    dt: float
    substeps: int
    every: int                  # records per control step
    max_time: float
    noise: tuple                # (position std, angle std)
    arrive: tuple               # (distance, angle)
    jam_time: float
    slop: float
    circle: tuple               # the object's circumscribed disc: (center (2,), radius)
    feedback: bool


def _circumscribed(shape) -> tuple[np.ndarray, float]:
    from .formation import min_enclosing_circle

    c = min_enclosing_circle(shape.exterior)
    return np.asarray(c.center, float), float(c.radius)


def _default_offset(controller: CageController) -> float:
    """Half the smallest room of the start robots inside their ICDs."""
    plan = controller.plan
    v, _ = controller.nominal(0.0)
    room = plan.disc_radii - np.hypot(*(v - plan.disc_centers).T)
    return 0.5 * max(0.0, float(room.min()))


def _draw_offset(gen, size: float, controller: CageController) -> np.ndarray:
    """A pose offset that moves no start robot, in the object's frame, by more than ``size``."""
    v, _ = controller.nominal(0.0)
    reach = max(float(np.hypot(*v.T).max()), 1e-12)
    a = gen.uniform(0, 2 * np.pi)
    d = 0.5 * size * gen.uniform(0, 1)
    return np.array([d * np.cos(a), d * np.sin(a), 0.5 * size / reach * gen.uniform(-1, 1)])


def _draw_kicks(gen, rate: float, speed: float, mass: float, max_time: float, outline):
    """Disturbance impulses: Poisson times of ``rate`` per second, random directions,
    magnitudes ``mass * speed * U(0.5, 1)``, at random vertices of the outline."""
    count = int(gen.poisson(rate * max_time)) if rate > 0 else 0
    times = np.sort(gen.uniform(0, max_time, count))
    ang = gen.uniform(0, 2 * np.pi, count)
    mag = mass * speed * gen.uniform(0.5, 1.0, count)
    points = outline[gen.integers(0, len(outline), count)]
    return times, np.c_[mag * np.cos(ang), mag * np.sin(ang)], points


def _setup(plan, controller, gen, o: dict) -> _Setup:
    """Validate the options of :func:`simulate` and draw the run's random values."""
    area = float(plan.shape.area)
    center, rho = _circumscribed(plan.shape)
    size = 2 * rho
    m_lo, m_hi = _as_range(o["mass"], "mass")
    if not m_lo > 0:
        raise InvalidParameterError(f"mass must be factors > 0, got {o['mass']!r}")
    g_lo, g_hi = _as_range(o["ground_friction"], "ground_friction")
    c_lo, c_hi = _as_range(o["contact_friction"], "contact_friction")
    dt = as_positive(o["dt"], "dt")
    substeps = as_int(o["substeps"], "substeps", low=1)
    rate = as_positive(o["control_rate"], "control_rate")
    every = max(1, int(round(1.0 / (rate * dt))))
    total = float(plan.duration) + (controller.finish.duration if controller.finish else 0.0)
    settle = max(_SETTLE, total if o["feedback"] else 0.5 * total)
    max_time = (total + settle if o["max_time"] is None
                else as_positive(o["max_time"], "max_time"))
    max_speed = (2.0 * float(plan.speed) if o["max_speed"] is None
                 else as_positive(o["max_speed"], "max_speed"))
    max_force = (_FORCE_FACTOR * m_hi * area * max(g_hi, 0.1) * GRAVITY if o["max_force"] is None
                 else as_positive(o["max_force"], "max_force"))
    noise = as_nonnegative(o["sensing_noise"], "sensing_noise")
    rate_d = as_nonnegative(o["disturbances"], "disturbances")
    kick = (float(plan.speed) if o["disturbance_speed"] is None
            else as_nonnegative(o["disturbance_speed"], "disturbance_speed"))
    arrive = _as_arrive(o["arrive_within"], size)
    jam_time = as_positive(o["jam_time"], "jam_time")
    offset_size = (_default_offset(controller) if o["start_offset"] is None
                   else as_nonnegative(o["start_offset"], "start_offset"))
    mass = area * float(gen.uniform(m_lo, m_hi))
    mu_g, mu_c = float(gen.uniform(g_lo, g_hi)), float(gen.uniform(c_lo, c_hi))
    offset = _draw_offset(gen, offset_size, controller)
    kicks = _draw_kicks(gen, rate_d, kick, mass, max_time, np.asarray(plan.shape.exterior))
    return _Setup(mass, mu_g, mu_c, offset, kicks, max_force, max_speed, dt, substeps, every,
                  max_time, (noise * size, noise), arrive, jam_time, _SLOP * size,
                  (center, rho), as_bool(o["feedback"], "feedback"))


def _as_arrive(value, size: float) -> tuple[float, float]:
    if value is None:
        return 0.02 * size, math.radians(2.0)
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise InvalidParameterError(
            f"arrive_within must be a pair (distance, angle in radians), got {value!r}")
    return (as_nonnegative(value[0], "arrive_within distance"),
            as_nonnegative(value[1], "arrive_within angle"))


def _pymunk():
    try:
        import pymunk
        import pymunk.batch  # noqa: F401 - the robots' velocities in one call
    except ImportError:  # pragma: no cover - pymunk is installed for the tests
        raise MissingDependencyError(
            'simulate needs pymunk: pip install "corral[physics]"') from None
    return pymunk


class _Contacts:
    """Contact statistics of the current step, filled by the engine's callbacks."""

    def __init__(self, robot_shapes):
        self.index = {s: i for i, s in enumerate(robot_shapes)}
        self.reset()

    def reset(self) -> None:
        self.touching = np.zeros(len(self.index), bool)
        self.robot_impulse = 0.0
        self.obstacle_count = 0
        self.obstacle_impulse = 0.0

    def robot(self, arbiter, space, data) -> None:
        for s in arbiter.shapes:
            i = self.index.get(s)
            if i is not None:
                self.touching[i] = True
        self.robot_impulse = max(self.robot_impulse, arbiter.total_impulse.length)

    def obstacle(self, arbiter, space, data) -> None:
        self.obstacle_count += 1
        self.obstacle_impulse = max(self.obstacle_impulse, arbiter.total_impulse.length)


class _World:
    """The pymunk space of one run: the object, its ground friction, the robots, the obstacles."""

    def __init__(self, pm, plan, s: _Setup, pose: np.ndarray, robots: np.ndarray):
        self.pm, self.s = pm, s
        self.space = space = pm.Space()
        space.gravity = (0.0, 0.0)
        space.iterations = _ITERATIONS
        space.collision_slop = s.slop
        self.body = self._object(plan.shape, pose)
        self._ground()
        self._robots(float(plan.radius), robots)
        for o in plan.obstacles:
            for piece in convex_pieces(o):
                poly = pm.Poly(space.static_body, piece.tolist())
                poly.friction, poly.collision_type = 1.0, _OBSTACLE
                space.add(poly)
        self.contacts = _Contacts(self.robot_shapes)
        space.on_collision(_OBJECT, _ROBOT, post_solve=self.contacts.robot)
        space.on_collision(_OBJECT, _OBSTACLE, post_solve=self.contacts.obstacle)

    def _object(self, shape, pose):
        pm, s = self.pm, self.s
        body = pm.Body()
        body.position, body.angle = (float(pose[0]), float(pose[1])), float(pose[2])
        pieces = convex_pieces(shape)
        areas = [abs(signed_area(p)) for p in pieces]
        polys = []
        for p, a in zip(pieces, areas):
            poly = pm.Poly(body, p.tolist())
            poly.mass = s.mass * a / sum(areas)
            poly.friction, poly.collision_type = s.contact_friction, _OBJECT
            polys.append(poly)
        self.space.add(body, *polys)
        return body

    def _ground(self) -> None:
        """Planar ground friction: velocity-only pivot and gear joints to the static body."""
        pm, body, s = self.pm, self.body, self.s
        force = s.ground_friction * s.mass * GRAVITY
        gyration = math.sqrt(body.moment / body.mass)
        slide = pm.PivotJoint(self.space.static_body, body, (0, 0), body.center_of_gravity)
        turn = pm.GearJoint(self.space.static_body, body, 0.0, 1.0)
        for joint, limit in ((slide, force), (turn, force * gyration)):
            joint.max_bias, joint.max_force = 0.0, limit
        self.space.add(slide, turn)

    def _robots(self, r: float, robots: np.ndarray) -> None:
        pm, s = self.pm, self.s
        m = _ROBOT_MASS * s.mass / len(robots)
        self.targets, self.robot_bodies, self.robot_shapes, self.joints = [], [], [], []
        for p in robots:
            target = pm.Body(body_type=pm.Body.KINEMATIC)
            target.position = tuple(map(float, p))
            robot = pm.Body(m, pm.moment_for_circle(m, 0, r))
            robot.position = target.position
            disc = pm.Circle(robot, r)
            disc.friction, disc.collision_type = 1.0, _ROBOT
            joint = pm.PivotJoint(target, robot, (0, 0), (0, 0))
            joint.max_force, joint.max_bias = s.max_force, s.max_speed
            self.space.add(target, robot, disc, joint)
            self.targets.append(target)
            self.robot_bodies.append(robot)
            self.robot_shapes.append(disc)
            self.joints.append(joint)
        # the robots' rows in the batches of _limit_speeds (the bodies keep their
        # order: none is added or removed during a run, none sleeps)
        self._velocities = pm.batch.Buffer()
        pm.batch.get_space_bodies(self.space, pm.batch.BodyFields.BODY_ID, self._velocities)
        ids = np.frombuffer(self._velocities.int_buf(), np.uintp).tolist()
        self._robot_rows = np.array([ids.index(b.id) for b in self.robot_bodies])

    def drive(self, goal: np.ndarray, time_left: float) -> None:
        """Move the target bodies toward ``goal`` (n, 2), to arrive in ``time_left``
        at most ``max_speed``."""
        pos = np.array([tuple(t.position) for t in self.targets])
        v = (goal - pos) / max(time_left, self.s.dt)
        speed = np.hypot(*v.T)
        v *= np.minimum(1.0, self.s.max_speed / np.maximum(speed, 1e-300))[:, None]
        for t, vi in zip(self.targets, v):
            t.velocity = (float(vi[0]), float(vi[1]))

    def step(self) -> None:
        self.contacts.reset()
        h = self.s.dt / self.s.substeps
        for _ in range(self.s.substeps):
            self.space.step(h)
            self._limit_speeds()

    def _limit_speeds(self) -> None:
        """Clamp each robot's speed to ``max_speed`` (the drive's speed limit).

        Done after each engine step, which leaves the velocities that the next
        one integrates the positions with first: the same as a position update
        that clamps the speed before integrating, without a Python callback per
        robot and engine step.  The velocities of all bodies come in one batch;
        the robots near the limit (:data:`_SPEED_SLACK`) are clamped exactly as
        :class:`pymunk.Vec2d` arithmetic does.
        """
        buf, vmax = self._velocities, self.s.max_speed
        buf.clear()
        self.pm.batch.get_space_bodies(self.space, self.pm.batch.BodyFields.VELOCITY, buf)
        v = np.frombuffer(buf.float_buf()).reshape(-1, 2)[self._robot_rows]
        near = (v * v).sum(1) > (1.0 - _SPEED_SLACK) * vmax * vmax
        for i in np.flatnonzero(near).tolist():
            body = self.robot_bodies[i]
            vel = body.velocity
            speed = vel.length
            if speed > vmax:
                body.velocity = vel * (vmax / speed)

    def pose(self) -> np.ndarray:
        b = self.body
        return np.array([b.position.x, b.position.y, b.angle])

    def robots(self) -> np.ndarray:
        return np.array([tuple(b.position) for b in self.robot_bodies])

    def saturated(self) -> bool:
        h = self.s.dt / self.s.substeps
        return any(j.impulse >= _SATURATED * j.max_force * h for j in self.joints)

    def still(self, rho: float, speed: float) -> bool:
        b = self.body
        return b.velocity.length < speed and abs(b.angular_velocity) * rho < speed



class _Record:
    """The arrays of an execution, filled one record at a time."""

    def __init__(self, size: int, n: int):
        self.times = np.zeros(size)
        self.poses = np.zeros((size, 3))
        self.robots = np.zeros((size, n, 2))
        self.speeds = np.zeros(size)
        self.touching = np.zeros((size, n), bool)
        self.robot_impulses = np.zeros(size)
        self.obstacle_contacts = np.zeros(size, np.int64)
        self.obstacle_impulses = np.zeros(size)
        self.count = 0

    def add(self, t: float, world: _World) -> None:
        j, c = self.count, world.contacts
        self.times[j] = t
        self.poses[j] = world.pose()
        self.robots[j] = world.robots()
        if j:
            moves = np.hypot(*(self.robots[j] - self.robots[j - 1]).T)
            self.speeds[j] = float(moves.max()) / (t - self.times[j - 1])
        self.touching[j] = c.touching
        self.robot_impulses[j] = c.robot_impulse
        self.obstacle_contacts[j] = c.obstacle_count
        self.obstacle_impulses[j] = c.obstacle_impulse
        self.count += 1

    def arrays(self) -> dict:
        k = self.count
        return {"times": self.times[:k], "poses": self.poses[:k], "robots": self.robots[:k],
                "robot_speeds": self.speeds[:k], "touching": self.touching[:k],
                "robot_impulses": self.robot_impulses[:k],
                "obstacle_contacts": self.obstacle_contacts[:k],
                "obstacle_impulses": self.obstacle_impulses[:k]}


def _pose_error(pose: np.ndarray, goal: np.ndarray) -> np.ndarray:
    return np.array([math.hypot(*(pose[:2] - goal[:2])), abs(float(_wrap(pose[2] - goal[2])))])


class _Run:
    """One execution: the control loop, the records and the outcome checks."""

    def __init__(self, plan, controller: CageController, s: _Setup, gen):
        self.plan, self.ctl, self.s, self.gen = plan, controller, s, gen
        self.goal = np.asarray(plan.goal, float)
        self.end = controller.end
        self.clock = 0.0  # the plan time reached: t open loop, the controller's with feedback
        start = np.asarray(plan.set_pose(0), float) + s.offset
        self.world = _World(_pymunk(), plan, s, start, controller.open_loop(0.0))
        steps = int(math.ceil(s.max_time / s.dt - 1e-9))
        self.steps = steps
        self.rec = _Record(steps + 1, len(plan.disc_radii))
        self.lapses, self.leads = [], []
        self.kick = 0
        self.jam = 0.0
        self.check = CageController(plan, finish=controller.finish,
                                    margin=_PENETRATION * s.slop)
        self.check.cache = controller.cache  # the controller's proofs serve the check too

    def run(self) -> tuple[str, str]:
        s, rec = self.s, self.rec
        rec.add(0.0, self.world)
        goal = None
        for j in range(self.steps):
            t = j * s.dt
            if j % s.every == 0:
                goal = self._control(t)
            self.world.drive(goal, (s.every - j % s.every) * s.dt)
            self._disturb(t + s.dt)
            self.world.step()
            rec.add(t + s.dt, self.world)
            outcome = self._outcome(t + s.dt)
            if outcome is not None:
                return outcome
        err = _pose_error(rec.poses[rec.count - 1], self.goal)
        return "timeout", (f"the object did not come to rest within {s.arrive[0]:.3g} and "
                           f"{s.arrive[1]:.3g} rad of the goal by t = {s.max_time:.3g} s "
                           f"(it is {err[0]:.3g} and {err[1]:.3g} rad away)")

    def _control(self, t: float) -> np.ndarray:
        """The targets for the next control period; the lapse check of the cage now."""
        s, pose, robots = self.s, self.world.pose(), self.world.robots()
        if not self.check.captures(robots, pose):
            self.lapses.append(t)
        period = s.every * s.dt
        if not s.feedback:
            self.leads.append(1.0)
            self.clock = t + period
            return self.ctl.open_loop(t + period)
        noise = self.gen.normal(0.0, 1.0, 3) * np.array([s.noise[0], s.noise[0], s.noise[1]])
        goal = self.ctl.step(pose + noise, period, robots)
        self.clock = self.ctl.clock
        self.leads.append(self.ctl.lead)
        return goal

    def _disturb(self, t: float) -> None:
        times, impulses, points = self.s.kicks
        while self.kick < len(times) and times[self.kick] <= t:
            i = self.kick
            self.world.body.apply_impulse_at_local_point(tuple(impulses[i]), tuple(points[i]))
            self.kick += 1

    def _outcome(self, t: float):
        """``(reason, detail)`` when the run ends at ``t``, else None."""
        s, pose, robots = self.s, self.rec.poses[self.rec.count - 1], \
            self.rec.robots[self.rec.count - 1]
        center, rho = s.circle
        c_obj = transform_points(center, pose)
        mid = robots.mean(0)
        reach = float(np.hypot(*(robots - mid).T).max()) + float(self.plan.radius)
        gap = float(np.hypot(*(c_obj - mid))) - rho - reach
        if gap > 0:
            return "escaped", (f"at t = {t:.3g} s the object's circumscribed disc is {gap:.3g} "
                               "outside the robots' enclosing disc")
        still = self.world.still(rho, _STILL * 2 * rho)
        self.jam = self.jam + s.dt if (still and self.world.saturated()) else 0.0
        if self.jam > s.jam_time:
            return "jammed", (f"at t = {t:.3g} s a robot had saturated its force "
                              f"{s.max_force:.3g} for {self.jam:.3g} s while the object "
                              "did not move")
        done = self.ctl.done if s.feedback else self.clock >= self.end - 1e-9
        if done and still:
            err = _pose_error(pose, self.goal)
            if err[0] <= s.arrive[0] and err[1] <= s.arrive[1]:
                return "arrived", (f"the object came to rest {err[0]:.3g} and {err[1]:.3g} rad "
                                   f"from the goal at t = {t:.3g} s")
        return None

    def execution(self, reason: str, detail: str, clock: float) -> Execution:
        s, rec = self.s, self.rec
        arrays = rec.arrays()
        return Execution(
            reason=reason, detail=detail, **arrays, lapses=np.array(self.lapses, float),
            leads=np.array(self.leads, float),
            final_error=_pose_error(arrays["poses"][-1], self.goal),
            duration=float(arrays["times"][-1]), wall_time=time.perf_counter() - clock,
            feedback=s.feedback, mass=s.mass, ground_friction=s.ground_friction,
            contact_friction=s.contact_friction, start_offset=s.offset.copy(),
            disturbance_times=s.kicks[0][: self.kick].copy(), max_force=s.max_force,
            max_speed=s.max_speed, slop=s.slop, plan=self.plan)


def goal_squeeze(plan, *, sensing_noise: float = 0.0, **options):
    """The closing cage at the goal of ``plan``: :func:`corral.squeeze` of its last
    robots in the goal's frame (speed and convex subset of the plan;
    ``options`` go to :func:`corral.squeeze`).

    The robots are placed for the plan's radius, but the formations are
    certified (squeeze's ``margin``) for robots smaller by what
    :func:`simulate`'s controller gives up in its checks after the plan (see
    the module's Control): the contacts' sink and one standard deviation of
    the smoothed pose estimate under ``sensing_noise`` (a fraction of the
    object's size, as in :func:`simulate`).  Certified for the plan's own
    radius, a closing formation whose proof has little room to spare would
    fail the controller's check even with the object exactly in place, and
    the closing would stall there.

    Examples
    --------
    >>> from corral import plan_transport
    >>> sq = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> plan = plan_transport(sq, (3.0, 0.0, 0.0), 0.1,
    ...                       discs=(1.9 * np.c_[np.cos(a), np.sin(a)], np.full(8, 0.2)))
    >>> closing = goal_squeeze(plan)
    >>> closing.reason, closing.robots.shape[1:], closing.contacts
    ('caged', (8, 2), 8)
    >>> bool(closing.radius == plan.radius > closing.margin > 0)
    True

    Certified for the full radius (no margin), the same robots hold the square:

    >>> goal_squeeze(plan, margin=0.0).reason
    'held'
    """
    from .squeeze import squeeze

    _check_plan(plan)
    goal = as_pose(plan.goal)
    local = to_frame(np.asarray(plan.robots_at(plan.duration), float), goal)
    options.setdefault("speed", float(plan.speed))
    options.setdefault("subset", plan.subset)
    noise = as_nonnegative(sensing_noise, "sensing_noise")
    size = 2.0 * _circumscribed(plan.shape)[1]
    sink = size * (_PENETRATION * _SLOP + _estimate_share(SMOOTHING) * noise)
    options.setdefault("margin", min(sink, float(plan.radius)))
    return squeeze(plan.shape, local, float(plan.radius), **options)


def simulate(
    plan,
    *,
    rng=0,
    feedback: bool = False,
    control_rate: float = 20.0,
    max_force: float | None = None,
    max_speed: float | None = None,
    mass=(0.5, 2.0),
    ground_friction=(0.2, 0.8),
    contact_friction=(0.3, 0.9),
    start_offset: float | None = None,
    sensing_noise: float = 0.0,
    disturbances: float = 0.0,
    disturbance_speed: float | None = None,
    arrive_within=None,
    jam_time: float = 1.0,
    dt: float = 1 / 60,
    substeps: int = 10,
    max_time: float | None = None,
    finish=None,
) -> Execution:
    """Execute a moving-cage plan in a rigid-body simulation.

    Parameters
    ----------
    plan : TransportPlan
        A successful plan of :func:`corral.plan_transport` (robots of radius > 0).
    rng : numpy.random.Generator, int or None
        The randomness of the run, drawn in a fixed order: the mass factor,
        the friction coefficients, the start offset, the disturbances, then
        the sensing noise of each control step.  Default 0.
    feedback : bool
        Re-anchor the cage on the observed object pose (see :class:`CageController`).
    control_rate : float
        Control steps per second (rounded to a whole number of ``dt``); at
        each, the cage's capture of the object is also checked (``lapses``).
    max_force : float, optional
        Largest force of each robot's drive; default twice the heaviest
        ground friction force of the ranges (``2 m_max mu_max g``, with
        ``mu_max`` at least 0.1).
    max_speed : float, optional
        Largest robot speed; default twice the plan's speed.
    mass : float or (low, high)
        Mass of the object per unit area (uniform factor); default
        ``(0.5, 2)``.
    ground_friction, contact_friction : float or (low, high)
        Coefficient of the ground friction (default ``(0.2, 0.8)``) and of
        the robot-object and object-obstacle contacts (default ``(0.3, 0.9)``).
    start_offset : float, optional
        How far (``>= 0``) the object's start pose may be off the plan's,
        measured as the largest move of a start robot in the object's frame
        (half by translation, half by rotation at most); default half the
        smallest room of the start robots in their ICDs, so the start is
        still certified captured.  0 starts exactly at the plan's pose.
    sensing_noise : float
        Standard deviation of the observed pose (feedback): this fraction of
        the object's size in position, this many radians in angle.
    disturbances : float
        Expected disturbance impulses per second (Poisson times, random
        directions, at random vertices); default 0.
    disturbance_speed : float, optional
        Each impulse changes the object's speed by ``U(0.5, 1)`` times this;
        default the plan's speed.
    arrive_within : (distance, angle), optional
        The arrival tolerance; default 2 % of the object's size (the
        diameter of its circumscribed disc) and 2 degrees.
    jam_time : float
        How long (> 0, seconds) a saturated robot and a still object make a jam.
    dt : float
        Record step (> 0, seconds), split into ``substeps`` engine steps.
    substeps : int
        Engine steps per record step (``>= 1``).
    max_time : float, optional
        When to give up (``"timeout"``); default the plan (and ``finish``)
        plus ``max(2 s, half of it)``.
    finish : "squeeze" or optional
        A final phase after the plan: ``"squeeze"`` for :func:`goal_squeeze`
        of the plan, or an object with ``duration`` and ``robots_at(tau)``
        ((n, 2) robot positions relative to the goal pose, ``tau`` in
        ``[0, duration]``; with ``free_play`` and ``times`` as a
        :class:`corral.Squeeze` has, the feedback controller closes it only
        as far as the object follows).  With ``feedback`` the finish closes
        the cage around the object where the plan left it, then carries the
        closed cage to the goal (:class:`CageController`): the precise
        arrival.

    Returns
    -------
    Execution
        Truthy iff the object arrived; ``reason`` one of :data:`OUTCOMES`.

    Raises
    ------
    InvalidParameterError
        A parameter is malformed (the message names it) or the plan failed.
    MissingDependencyError
        pymunk is not installed.

    Examples
    --------
    >>> from corral import plan_transport
    >>> sq = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> plan = plan_transport(sq, (2.0, 0.0, 0.0), 0.1,
    ...                       discs=(1.9 * np.c_[np.cos(a), np.sin(a)], np.full(8, 0.2)))
    >>> run = simulate(plan, arrive_within=(0.8, 0.1))  # doctest: +SKIP
    >>> run.reason, run.robots.shape[1:], bool(run.robot_speeds.max() <= 1.01 * run.max_speed)
    ... # doctest: +SKIP
    ('arrived', (8, 2), True)
    """
    clock = time.perf_counter()
    _check_plan(plan)
    if not float(plan.radius) > 0:
        raise InvalidParameterError("plan must have robots of radius > 0 to simulate, got "
                                    f"radius {float(plan.radius):g}")
    if len(plan.walls) and (as_bool(feedback, "feedback") or finish is not None):
        raise InvalidParameterError(
            "feedback and finish are not available for a cage closed by walls (plan.walls): "
            "the controller re-anchors and closes cages of robots alone; run it open loop")
    if isinstance(finish, str):
        if finish != "squeeze":
            raise InvalidParameterError(
                f'finish must be "squeeze", None or an object with duration and robots_at, '
                f"got {finish!r}")
        finish = goal_squeeze(plan, sensing_noise=sensing_noise if feedback else 0.0)
    controller = CageController(plan, finish=finish)
    gen = as_rng(rng)
    s = _setup(plan, controller, gen, dict(
        feedback=feedback, control_rate=control_rate, max_force=max_force,
        max_speed=max_speed, mass=mass, ground_friction=ground_friction,
        contact_friction=contact_friction, start_offset=start_offset,
        sensing_noise=sensing_noise, disturbances=disturbances,
        disturbance_speed=disturbance_speed, arrive_within=arrive_within, jam_time=jam_time,
        dt=dt, substeps=substeps, max_time=max_time))
    controller.margin = _PENETRATION * s.slop
    controller.noise = (float(s.noise[0]), float(s.noise[1]))
    controller.pose_margin = (_PENETRATION * s.slop, 0.0)
    if s.noise[0] > 0 or s.noise[1] > 0:
        controller.smoothing = SMOOTHING
    run = _Run(plan, controller, s, gen)
    reason, detail = run.run()
    execution = run.execution(reason, detail, clock)
    del run, s
    _free_engine()
    return execution


def _free_engine() -> None:
    """Free the physics engine's objects of a finished run now and drop the
    floating-point flags their C destructors raise.  The engine's bodies, shapes
    and space refer to each other, so only the cyclic garbage collector frees
    them; left to it, they are freed at some later allocation, possibly inside a
    numpy or shapely ufunc, which then reports a stray "divide by zero" (seen in
    the test suite, in the first ufunc of a later test)."""
    gc.collect()
    clear_flags()
