import dataclasses
import hashlib
import json
import math
import subprocess
import sys
import time

import numpy as np
import pytest

import corral.transport as transport
from corral import (
    InfeasibleError,
    InvalidParameterError,
    Tolerance,
    as_shape,
    check_capture,
    check_capture_batch,
)
from corral.shapes import transform_points
from corral.transport import CHECK_REASONS, MAX_STEPS, REASONS, CageDiscs, plan_transport

SQUARE = np.array([[-1.0, -1], [1, -1], [1, 1], [-1, 1]])
A8 = np.linspace(0, 2 * np.pi, 8, endpoint=False)
CAGE = (1.9 * np.c_[np.cos(A8), np.sin(A8)], np.full(8, 0.2))
R = 0.1
#: The footprint of CAGE reaches 1.9 + 0.2 + 0.1 from the object's center.
REACH = 2.2
#: The planner's full extra margin for CAGE.
PAD = transport._PAD * REACH


def to_object_frame(P, poses):
    """Robot centers (k, n, 2) in the object's own coordinates."""
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    d = P - poses[:, None, :2]
    return np.stack([c[:, None] * d[..., 0] + s[:, None] * d[..., 1],
                     -s[:, None] * d[..., 0] + c[:, None] * d[..., 1]], -1)


def check_plan_by_sampling(plan, samples=1000):
    assert plan.validate(samples=samples)
    ts = np.linspace(0, plan.duration, samples)
    P = plan.robots_at(ts)
    poses = plan.pose_at(ts)
    # the object at its nominal pose is captured by the robots at every
    # sampled time, judged with the subset the plan rests on
    local = to_object_frame(P, poses)
    assert check_capture_batch(plan.shape, local, plan.radius, subset=plan.subset).all()
    for k in range(0, samples, samples // 5):
        assert check_capture(plan.shape, local[k], plan.radius, subset=plan.subset)
    # every robot inside its current disc
    for t, p in zip(ts[::50], P[::50]):
        c, rho = plan.discs_at(t)
        assert (np.hypot(*(p - c).T) <= rho * (1 + 1e-9)).all()
    # robots never overlap each other
    d = np.hypot(*(P[:, :, None] - P[:, None]).transpose(3, 0, 1, 2))
    d[:, np.arange(P.shape[1]), np.arange(P.shape[1])] = np.inf
    assert d.min() >= 2 * plan.radius
    # no robot meets an obstacle
    if plan.obstacles:
        import shapely

        obs = shapely.union_all([shapely.Polygon(o) for o in plan.obstacles])
        dist = shapely.distance(obs, shapely.points(P.reshape(-1, 2)))
        assert dist.min() >= plan.radius


def box(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def no_cage(*args, **kwargs):
    raise AssertionError("the cage must not be chosen")


def fingerprint(plan) -> str:
    """A digest of everything in a plan except the time it took, and of its
    robot waypoints."""
    d = plan.to_dict()
    for key in ("planning_time", "ompl_time"):
        d.pop(key)
    h = hashlib.sha256(json.dumps(d, sort_keys=True).encode())
    if plan:
        h.update(np.ascontiguousarray(plan.waypoints).tobytes())
    return h.hexdigest()


SLALOM = [box(5 + 3 * i, y - 0.5, 5.5 + 3 * i, y + 0.5)
          for i, y in enumerate([1.2, -2.1, 0.4, 2.5, -0.8, 1.9])]


# ----------------------------------------------------------------------------- plans


def test_free_space_plan_reaches_goal_and_stays_captured():
    goal = (4.0, -2.0, 1.2)
    plan = plan_transport(SQUARE, goal, radius=R, discs=CAGE)
    assert plan and plan.reason == "ok" and "ICD sets" in plan.detail
    np.testing.assert_allclose(plan.poses[-1], goal, atol=1e-12)
    np.testing.assert_allclose(plan.poses[0], [0, 0, 0])
    assert plan.goal_error.max() < 1e-9
    check_plan_by_sampling(plan)
    # consecutive ICD centers move less than one radius per step
    C = np.array([plan.discs_at(t)[0] for t in plan.times[:-1]])
    assert (np.hypot(*(np.diff(C, axis=0)).transpose(2, 0, 1)) < 0.2).all()
    # the robots never exceed the speed
    W = plan.waypoints
    move = np.hypot(*np.diff(W, axis=0).transpose(2, 0, 1)).max(1)
    assert (move <= np.diff(plan.times) * plan.speed * (1 + 1e-12)).all()


def test_lazy_queries_match_the_full_arrays():
    plan = plan_transport(SQUARE, (3.0, 1.0, -0.7), radius=R, discs=CAGE)
    poses, W = plan.poses, plan.waypoints
    assert poses.shape == (plan.steps, 3) and W.shape == (plan.steps + 1, 8, 2)
    np.testing.assert_array_equal(plan.set_pose(np.arange(plan.steps)), poses)
    np.testing.assert_allclose(plan.robots_at(plan.times), W, atol=1e-12)
    np.testing.assert_array_equal(plan.pose_at(plan.times[:-1]), poses)
    with pytest.raises(InvalidParameterError, match=r"k must be set indices in \[0, "):
        plan.set_pose(plan.steps)


def test_times_outside_the_plan_are_clamped():
    plan = plan_transport(SQUARE, (2.0, 0.0, 0.0), radius=R, discs=CAGE)
    np.testing.assert_array_equal(plan.robots_at(-5.0), plan.robots_at(0.0))
    np.testing.assert_array_equal(plan.robots_at(plan.duration + 9), plan.waypoints[-1])
    np.testing.assert_array_equal(plan.pose_at(1e9), [2.0, 0.0, 0.0])
    assert int(plan.set_index_at(-1.0)) == 0
    with pytest.raises(InvalidParameterError, match="t must be finite"):
        plan.robots_at(np.nan)


def test_rotation_takes_the_short_way():
    plan = plan_transport(SQUARE, (0.0, 0.0, 2 * np.pi - 0.3), radius=R, discs=CAGE)
    assert plan.poses[-1, 2] == pytest.approx(-0.3)
    assert plan.validate()


def test_start_equal_to_goal():
    plan = plan_transport(SQUARE, (1.0, 2.0, 0.5), start=(1.0, 2.0, 0.5), radius=R, discs=CAGE,
                          obstacles=[box(6, 6, 7, 7)])
    assert plan and plan.steps == 2 and plan.duration == 0.0
    np.testing.assert_array_equal(plan.robots_at(0.0), plan.robots_at(1.0))
    assert plan.validate(samples=10)


def test_plan_among_obstacles():
    plan = plan_transport(SQUARE, (26.0, 0.0, 0.5), R, discs=CAGE, obstacles=SLALOM, rng=3)
    assert plan, plan.detail
    check_plan_by_sampling(plan)
    assert plan.validate().min_obstacle_clearance > 0
    assert plan.ompl_time > 0 and 0 < plan.planner_iterations <= 3 * 1000


def test_start_and_goal_are_not_rotated_by_the_planner():
    plan = plan_transport(SQUARE, (26.0, 0.0, 3.0), start=(0.0, 0.0, -3.0), radius=R,
                          discs=CAGE, obstacles=SLALOM)
    assert plan, plan.detail
    np.testing.assert_allclose(plan.set_pose(0), [0.0, 0.0, -3.0])
    assert plan.goal_error.max() < 1e-9 and plan.validate()


@pytest.mark.parametrize("gap", [0.2 * PAD, 1e-9])
def test_start_and_goal_touching_the_planning_margin(gap):
    # clear of the obstacles, but closer to them than the smallest planner
    # margin of every attempt (PAD / 4)
    near_start = box(REACH + gap, -6, REACH + gap + 1, 6)
    near_goal = box(-8 - REACH - gap - 1, -6, -8 - REACH - gap, 6)
    plan = plan_transport(SQUARE, (-8.0, 0.0, 0.0), radius=R, discs=CAGE,
                          obstacles=[near_start, near_goal], jam_free=False)
    assert plan, plan.detail
    check = plan.validate(samples=200)
    assert check and check.min_obstacle_clearance == pytest.approx(gap, abs=1e-9)


def test_walled_off_goal_is_a_failed_result():
    wall = box(3.0, -50.0, 3.5, 50.0)
    plan = plan_transport(SQUARE, (8.0, 0.0, 0.0), radius=R, discs=CAGE, obstacles=[wall],
                          max_iterations=30, bounds=(-6, -10, 12, 10), rng=1)
    assert not plan and plan.reason == "no-path"
    assert "30 iterations" in plan.detail and f"planner seed {plan.planner_seed}" in plan.detail
    assert plan.planner_iterations == 3 * 2 * 30  # keeping the heading, then turning
    assert plan.steps == 0 and plan.poses.shape == (0, 3)


def test_object_in_collision_is_found_before_the_cage(monkeypatch):
    monkeypatch.setattr(transport, "_default_cage", no_cage)
    post = box(7.0, -1.0, 9.0, 1.0)
    plan = plan_transport(SQUARE, (8.0, 0.0, 0.0), radius=R, obstacles=[post])
    assert not plan and plan.reason == "goal-in-collision"
    assert "obstacle 0" in plan.detail and len(plan.disc_radii) == 0
    plan = plan_transport(SQUARE, (20.0, 0.0, 0.0), start=(8.5, 0.5, 0.3), radius=R,
                          obstacles=[box(30, 0, 31, 1), post])
    assert not plan and plan.reason == "start-in-collision" and "obstacle 1" in plan.detail
    # touching counts, and so does coming closer than the clearance
    edge = box(1.0, -5.0, 3.0, 5.0)
    plan = plan_transport(SQUARE, (-5.0, 0.0, 0.0), radius=R, obstacles=[edge])
    assert plan.reason == "start-in-collision" and "touches" in plan.detail
    plan = plan_transport(SQUARE, (-5.0, 0.0, 0.0), radius=R, obstacles=[box(1.5, -5, 3, 5)],
                          clearance=0.6)
    assert plan.reason == "start-in-collision" and "clearance 0.6" in plan.detail


def test_cage_footprint_in_collision_at_the_goal():
    # the object fits, the discs grown by r do not
    post = box(9.5, -0.5, 10.5, 0.5)
    plan = plan_transport(SQUARE, (12.0, 0.0, 0.0), radius=R, discs=CAGE, obstacles=[post])
    assert not plan and plan.reason == "goal-in-collision"
    assert "cage footprint" in plan.detail
    assert len(plan.disc_radii) == 8  # the cage was chosen


# ----------------------------------------------------------------------------- long paths


def test_long_free_path_is_linear_in_its_length():
    plans = {d: plan_transport(SQUARE, (d, 0.0, 0.5), radius=R, discs=CAGE)
             for d in (1e3, 1e4)}
    lever = 1.9
    for d, plan in plans.items():
        assert plan, plan.detail
        # sets: the cut of the straight segment, no more
        assert plan.steps == math.ceil((d + lever * 0.5) / (0.9 * 0.2)) + 1
        # stored: the path and one start time per step
        stored = plan.path.nbytes + plan.segment_steps.nbytes + plan.times.nbytes
        assert stored <= 8 * (plan.steps + 2) + 100
    assert plans[1e4].steps - 1 == pytest.approx(10 * (plans[1e3].steps - 1), rel=1e-3)
    far = plans[1e4]
    check = far.validate(samples=2000, icd_samples=200)
    assert check, check.reason
    ts = np.linspace(0, far.duration, 300)
    local = to_object_frame(far.robots_at(ts), far.pose_at(ts))
    assert check_capture_batch(far.shape, local, R, subset=far.subset).all()
    assert far.pose_at(far.duration) == pytest.approx([1e4, 0.0, 0.5])


@pytest.mark.parametrize("obstacles", [(), [box(5, 5, 6, 6)]])
def test_far_goal_is_refused_at_once(monkeypatch, obstacles):
    monkeypatch.setattr(transport, "_default_cage", no_cage)
    t0 = time.perf_counter()
    for kw in (dict(discs=CAGE), dict()):
        plan = plan_transport(SQUARE, (1e12, 0.0, 0.0), radius=R, obstacles=obstacles, **kw)
        assert not plan and plan.reason == "path-too-long"
        assert f"MAX_STEPS = {MAX_STEPS}" in plan.detail
    assert time.perf_counter() - t0 < 5.0
    plan = plan_transport(SQUARE, (1.7e308, 1.7e308, 0.0), radius=R, discs=CAGE)
    assert plan.reason == "path-too-long"


def test_limit_applies_to_the_exact_number_of_sets(monkeypatch):
    needed = math.ceil(20.0 / (0.9 * 0.2)) + 1
    monkeypatch.setattr(transport, "MAX_STEPS", needed)
    assert plan_transport(SQUARE, (20.0, 0.0, 0.0), radius=R, discs=CAGE).steps == needed
    monkeypatch.setattr(transport, "MAX_STEPS", needed - 1)
    plan = plan_transport(SQUARE, (20.0, 0.0, 0.0), radius=R, discs=CAGE)
    assert plan.reason == "path-too-long"
    # among obstacles, the planned path is measured before its sets are built
    monkeypatch.setattr(transport, "MAX_STEPS", 150)
    plan = plan_transport(SQUARE, (26.0, 0.0, 0.0), radius=R, discs=CAGE, obstacles=SLALOM)
    assert plan.reason == "path-too-long" and plan.planner_iterations > 0


# ----------------------------------------------------------------------------- the discs


def test_user_discs_that_do_not_capture_are_a_failed_result():
    corners = np.array([[-1.5, -1.5], [1.5, -1.5], [1.5, 1.5], [-1.5, 1.5]])
    plan = plan_transport(SQUARE, (3.0, 0.0, 0.0), radius=R, discs=(corners, np.full(4, 0.1)))
    assert not plan and plan.reason == "discs-do-not-capture"
    assert "gap-too-wide" in plan.detail
    with pytest.raises(InfeasibleError, match="discs-do-not-capture"):
        plan.validate()


def test_user_discs_too_large_to_be_independent():
    # the centers capture, but robots anywhere in discs this large may not
    plan = plan_transport(SQUARE, (3.0, 0.0, 0.0), radius=R, discs=(CAGE[0], np.full(8, 0.35)))
    assert check_capture(SQUARE, CAGE[0], R)
    assert not plan and plan.reason == "discs-do-not-capture"
    assert "sufficient condition" in plan.detail


def test_discs_shrunk_so_robots_cannot_collide():
    centers = CAGE[0]
    plan = plan_transport(SQUARE, (1.0, 0.0, 0.0), radius=R, discs=(centers, np.full(8, 5.0)))
    gap = np.hypot(*(centers[1] - centers[0]))
    assert 2 * plan.disc_radii.max() + 2 * R <= gap * (1 + 1e-9)
    # the shrink keeps a relative margin of tolerance.rel of the room between discs
    room = gap - 2 * R - 2 * plan.disc_radii.max()
    assert room == pytest.approx(1e-9 * (gap - 2 * R), rel=1e-3)
    assert plan.reason == "discs-do-not-capture"  # still far too large to capture
    # without a relative margin, robots are still kept strictly apart
    exact = plan_transport(SQUARE, (1.0, 0.0, 0.0), R, discs=(centers, np.full(8, 5.0)),
                           tolerance=Tolerance(rel=0.0))
    assert 2 * exact.disc_radii.max() + 2 * R < gap


def test_capturing_discs_carry_their_subset():
    from corral import capturing_discs, formation

    L = np.array([[0.0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]])
    f = formation(L, R)
    icd = capturing_discs(L, f.robots, R, maximal=False)
    plan = plan_transport(L, (2.0, 1.0, 0.3), radius=R, discs=icd)
    assert plan, plan.detail
    np.testing.assert_array_equal(plan.subset, icd.subset)
    check_plan_by_sampling(plan, samples=200)


def test_zero_radius_discs_cannot_move():
    a = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    ring = np.c_[np.cos(a), np.sin(a)] * 1.8
    plan = plan_transport(SQUARE, (1.0, 0.0, 0.0), radius=R, discs=(ring, np.zeros(6)))
    assert not plan and plan.reason == "no-path" and "radius 0" in plan.detail
    stay = plan_transport(SQUARE, (0.0, 0.0, 0.0), radius=R, discs=(ring, np.zeros(6)))
    assert stay and stay.steps == 2 and stay.validate(samples=5)


# ----------------------------------------------------------------------------- validation


@pytest.fixture(scope="module")
def free_plan():
    return plan_transport(SQUARE, (3.0, 1.0, 0.4), R, discs=CAGE)


def test_validate_passes_a_plan_with_its_numbers(free_plan):
    check = free_plan.validate(samples=50)
    assert check and check.reason == "ok" and str(free_plan.steps) in check.detail
    # the 8 discs of radius 0.2 sit 2 * 1.9 * sin(pi / 8) apart
    gap = 2 * 1.9 * np.sin(np.pi / 8)
    assert check.min_robot_separation == pytest.approx(gap - 0.4 - 2 * R)
    assert 0 < check.min_disc_overlap < 0.4 and check.min_obstacle_clearance == np.inf
    assert json.loads(json.dumps(check.to_dict()))["reason"] == "ok"


@pytest.mark.parametrize("change, reason", [
    (dict(goal=np.array([3.0, 1.0 + 1e-6, 0.4])), "goal-missed"),
    (dict(goal=np.array([3.0, 1.0, 0.4 + 1e-6])), "goal-missed"),
    (dict(start=np.array([0.0, 1e-6, 0.0])), "start-missed"),
    (dict(speed=0.5), "too-fast"),
    (dict(disc_radii=np.full(8, 0.06)), "sets-not-overlapping"),
    (dict(shape=as_shape(2 * SQUARE)), "discs-not-capturing"),
])
def test_validate_finds_a_tampered_plan(free_plan, change, reason):
    # the plan's own goal error is zero: only the requested pose moved
    assert free_plan.validate()
    check = dataclasses.replace(free_plan, **change).validate()
    assert not check and check.reason == reason and check.reason in CHECK_REASONS
    assert check.detail and check.reason not in check.detail


def test_validate_finds_robots_that_can_touch(free_plan):
    # discs this large capture at their centers, but robots in two of them can touch
    big = dataclasses.replace(free_plan, disc_radii=np.full(8, 0.7))
    check = big.validate(icd_samples=0)
    assert check.reason == "robots-can-touch"
    assert check.min_robot_separation == pytest.approx(2 * 1.9 * np.sin(np.pi / 8) - 1.6)


def test_validate_finds_a_cage_too_close_to_an_obstacle():
    plan = plan_transport(SQUARE, (4.0, 0.0, 0.0), R, discs=CAGE, obstacles=[box(0, 5, 4, 6)],
                          clearance=0.5, jam_free=False)
    check = plan.validate()
    assert check and check.min_obstacle_clearance == pytest.approx(5 - REACH)
    stricter = dataclasses.replace(plan, clearance=5 - REACH + 0.1).validate()
    assert stricter.reason == "meets-obstacle" and "clearance" in stricter.detail


def test_validate_parameters_and_tolerance(free_plan):
    with pytest.raises(InvalidParameterError, match="samples must be an int >= 0, got -1"):
        free_plan.validate(samples=-1)
    with pytest.raises(InvalidParameterError, match="icd_samples must be an int >= 0"):
        free_plan.validate(icd_samples=2.5)
    with pytest.raises(InvalidParameterError, match="rng must be a numpy Generator"):
        free_plan.validate(rng="seed")
    # a goal 1e-6 off passes under a looser policy, given to validate or to the plan
    off = dataclasses.replace(free_plan, goal=np.array([3.0, 1.0 + 1e-6, 0.4]))
    assert off.validate(tolerance=Tolerance(rel=1e-5))
    assert not off.validate(tolerance=Tolerance(rel=1e-9))
    loose = dataclasses.replace(off, tolerance=Tolerance(rel=1e-5))
    assert loose.validate()


def test_tolerance_is_kept_by_the_plan():
    plan = plan_transport(SQUARE, (1.0, 0.0, 0.0), R, discs=CAGE, tolerance=1e-7)
    assert plan.tolerance == Tolerance(rel=1e-7)
    assert plan_transport(SQUARE, (1.0, 0.0, 0.0), R, discs=CAGE).tolerance == Tolerance()


# ----------------------------------------------------------------------------- failed plans


@pytest.mark.parametrize("query", [
    lambda p: p.robots_at(0.0),
    lambda p: p.discs_at(0.0),
    lambda p: p.pose_at(0.0),
    lambda p: p.set_index_at(0.0),
    lambda p: p.set_pose(0),
    lambda p: p.validate(),
])
def test_queries_on_a_failed_plan_raise(query):
    post = box(7.0, -1.0, 9.0, 1.0)
    plan = plan_transport(SQUARE, (8.0, 0.0, 0.0), radius=R, discs=CAGE, obstacles=[post])
    assert not plan
    with pytest.raises(InfeasibleError, match=r"this plan failed \(goal-in-collision: "):
        query(plan)


# ----------------------------------------------------------------------------- parameters


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(speed=0.0), "speed must be a finite number > 0"),
        (dict(speed=True), "speed must be a number > 0, got True"),
        (dict(planner_time=-1), "planner_time must be a finite number > 0, got -1"),
        (dict(planner_time=0.0), "planner_time must be a finite number > 0"),
        (dict(n=True), "n must be an int >= 3, got True"),
        (dict(n=2), "n must be an int >= 3, got 2"),
        (dict(n=8.0), "n must be an int >= 3"),
        (dict(n=5), "n must match the 8 discs given, got 5"),
        (dict(radius=True), "radius must be a number >= 0, got True"),
        (dict(radius=-0.1), "radius must be a finite number >= 0"),
        (dict(radius=1e200), r"radius must be <= 1e\+150"),
        (dict(clearance=-1.0), "clearance must be a finite number >= 0"),
        (dict(clearance=np.nan), "clearance must be a finite number >= 0"),
        (dict(rng=-1), "rng must be a numpy Generator, an int >= 0 or None, got -1"),
        (dict(rng=1.5), "rng must be a numpy Generator, an int >= 0 or None, got 1.5"),
        (dict(rng=True), "rng must be a numpy Generator, an int >= 0 or None, got True"),
        (dict(tolerance="tight"), "tolerance must be a Tolerance or a float, got str"),
        (dict(max_iterations=0), "max_iterations must be an int >= 1"),
        (dict(bounds=(0, 0, 1)), r"bounds must be 4 finite numbers \(xmin, ymin, xmax, ymax\)"),
        (dict(bounds=(0, 0, np.inf, 1)), "bounds must be 4 finite numbers"),
        (dict(bounds=(True, 0, 5, 5)), "bounds must be 4 finite numbers"),
        (dict(bounds=(5, -5, -5, 5)), "xmin < xmax and ymin < ymax"),
        (dict(bounds=(-5, -5, 0.5, 5)), r"must contain the goal position \(1, 0\)"),
        (dict(discs=(np.zeros((3, 2)), np.ones(2))), r"centers \(n, 2\) and radii \(n,\)"),
        (dict(discs=(np.zeros((3, 2)), -np.ones(3))), "disc radii must be >= 0"),
        (dict(discs=(np.zeros((2, 2)), np.ones(2))), "discs must be at least 3"),
        (dict(discs="ring"), "discs must be"),
        (dict(start=(0, 0)), "start must be"),
        (dict(start=(np.nan, 0, 0)), "start must be finite"),
        (dict(progress=3), "progress must be callable"),
    ],
)
def test_bad_parameters(kw, match):
    args = dict(radius=R, discs=CAGE)
    args.update(kw)
    with pytest.raises(InvalidParameterError, match=match):
        plan_transport(SQUARE, (1.0, 0.0, 0.0), **args)


def test_bad_goal():
    with pytest.raises(InvalidParameterError, match="goal must be finite"):
        plan_transport(SQUARE, (np.inf, 0.0, 0.0), radius=R, discs=CAGE)


# ----------------------------------------------------------------------------- determinism


def test_same_input_same_plan():
    a = plan_transport(SQUARE, (26.0, 0.0, 0.5), R, discs=CAGE, obstacles=SLALOM)
    b = plan_transport(SQUARE, (26.0, 0.0, 0.5), R, discs=CAGE, obstacles=SLALOM)
    # the default rng is 0: the planner's seed is the first draw of that generator
    assert a and a.planner_seed == int(np.random.default_rng(0).integers(2**31))
    np.testing.assert_array_equal(a.path, b.path)
    np.testing.assert_array_equal(a.waypoints, b.waypoints)
    assert fingerprint(a) == fingerprint(b)
    other = plan_transport(SQUARE, (26.0, 0.0, 0.5), R, discs=CAGE, obstacles=SLALOM, rng=5)
    assert other and other.planner_seed != a.planner_seed
    assert fingerprint(other) != fingerprint(a)
    # a Generator gives the same plan as the seed it was made from
    same = plan_transport(SQUARE, (26.0, 0.0, 0.5), R, discs=CAGE, obstacles=SLALOM,
                          rng=np.random.default_rng(5))
    assert fingerprint(same) == fingerprint(other)


def test_same_plan_in_another_process():
    here = plan_transport(SQUARE, (26.0, 0.0, 0.5), radius=R, discs=CAGE, obstacles=SLALOM)
    code = (
        "import sys; sys.path.insert(0, sys.argv[1])\n"
        "import test_transport as t\n"
        "p = t.plan_transport(t.SQUARE, (26.0, 0.0, 0.5), radius=t.R, discs=t.CAGE,"
        " obstacles=t.SLALOM)\n"
        "print(t.fingerprint(p))\n"
    )
    out = subprocess.run([sys.executable, "-c", code, str(__import__("pathlib").Path(
        __file__).parent)], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == fingerprint(here)
    assert "leaked" not in out.stderr


# ----------------------------------------------------------------------------- output


def test_to_dict_json():
    plan = plan_transport(SQUARE, (1.0, 1.0, 0.0), radius=R, discs=CAGE)
    d = json.loads(json.dumps(plan.to_dict()))
    assert d["success"] and d["reason"] == "ok" and d["steps"] == plan.steps
    assert set(d) >= {"detail", "path", "segment_steps", "times", "subset", "planner_seed",
                      "speed", "disc_centers", "disc_radii", "start", "goal", "obstacles",
                      "planner_iterations", "tolerance"}
    assert d["start"] == [0.0, 0.0, 0.0] and d["goal"] == [1.0, 1.0, 0.0]
    assert Tolerance(**d["tolerance"]) == plan.tolerance
    # the poses follow from the path and its cut
    rebuilt = transport._path_poses(np.array(d["path"]), np.array(d["segment_steps"]),
                                    np.arange(d["steps"]))
    np.testing.assert_array_equal(rebuilt, plan.poses)
    failed = plan_transport(SQUARE, (1e12, 0.0, 0.0), radius=R, discs=CAGE)
    f = json.loads(json.dumps(failed.to_dict()))
    assert f["reason"] == "path-too-long" and f["reason"] in REASONS and f["steps"] == 0


def test_plans_are_read_only_and_leave_the_inputs_alone():
    centers, radii = CAGE[0].copy(), CAGE[1].copy()
    goal = np.array([2.0, 1.0, 0.3])
    plan = plan_transport(SQUARE, goal, R, discs=(centers, radii), obstacles=[box(6, 6, 7, 7)])
    assert plan
    for name in ("start", "goal", "path", "segment_steps", "times", "disc_centers",
                 "disc_radii", "subset", "goal_error"):
        arr = getattr(plan, name)
        assert not arr.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            arr[...] = 0
    assert not plan.obstacles[0].flags.writeable
    assert centers.flags.writeable and radii.flags.writeable and goal.flags.writeable
    goal[0] = 5.0  # the plan kept its own copy
    np.testing.assert_array_equal(plan.goal, [2.0, 1.0, 0.3])
    assert not hasattr(plan, "summary")  # display text lives in the command line


def test_discs_at_is_a_named_pair():
    plan = plan_transport(SQUARE, (2.0, 0.0, 0.0), R, discs=CAGE)
    discs = plan.discs_at(plan.duration)
    assert isinstance(discs, CageDiscs)
    np.testing.assert_allclose(discs.centers, CAGE[0] + [2.0, 0.0], atol=1e-12)
    np.testing.assert_array_equal(discs.radii, CAGE[1])
    centers, radii = plan.discs_at(np.array([0.0, plan.duration]))
    assert centers.shape == (2, 8, 2) and radii.shape == (8,)
    np.testing.assert_allclose(centers[0], CAGE[0], atol=1e-12)


def test_default_cage_from_formation():
    # a goal 10^4 away: the cost is the cage choice, the sets are cheap
    plan = plan_transport(SQUARE, (1e4, 1.0, 0.4), radius=0.15)
    assert plan, plan.detail
    assert plan.steps > 10_000 and plan.pose_at(plan.duration) == pytest.approx([1e4, 1, 0.4])
    check_plan_by_sampling(plan, samples=300)


def test_progress_reports_every_stage_with_its_own_count():
    seen = []
    plan = plan_transport(SQUARE, (60.0, 0.0, 0.0), radius=R, discs=CAGE,
                          progress=lambda done, total, stage: seen.append((done, total, stage)))
    assert plan
    stages = [s for _, _, s in seen]
    assert stages[0] == "planning" and stages[-1] == "building the cage sequence"
    assert "choosing the cage" not in stages  # the discs were given
    build = [(d, t) for d, t, s in seen if s == "building the cage sequence"]
    assert build[-1] == (plan.steps, plan.steps)
    seen.clear()
    plan = plan_transport(SQUARE, (26.0, 0.0, 0.5), radius=R, discs=CAGE, obstacles=SLALOM,
                          progress=lambda done, total, stage: seen.append((done, total, stage)))
    planning = [(d, t) for d, t, s in seen if s == "planning"]
    assert planning[0] == (0, 3) and all(t == 3 for _, t in planning) and planning[-1][0] >= 1


def test_progress_while_choosing_the_cage(monkeypatch):
    monkeypatch.setattr(transport, "_default_cage",
                        lambda *a: transport._Cage(CAGE[0].copy(), CAGE[1].copy(), SQUARE.copy()))
    seen = []
    plan = plan_transport(SQUARE, (2.0, 0.0, 0.0), radius=R,
                          progress=lambda done, total, stage: seen.append((done, total, stage)))
    assert plan
    assert seen[:2] == [(0, 1, "choosing the cage"), (1, 1, "choosing the cage")]


# ----------------------------------------------------------------------------- jam-free plans


@pytest.fixture(scope="module")
def slalom_pair():
    """The same slalom planned with and without the rattle region."""
    old = plan_transport(SQUARE, (26.0, 0.0, 0.5), R, discs=CAGE, obstacles=SLALOM, rng=3,
                         jam_free=False)
    new = plan_transport(SQUARE, (26.0, 0.0, 0.5), R, discs=CAGE, obstacles=SLALOM, rng=3)
    return old, new


def test_jam_free_is_the_default_among_obstacles(slalom_pair, free_plan):
    old, new = slalom_pair
    assert new.jam_free and not old.jam_free and not free_plan.jam_free
    assert math.isnan(old.min_rattle_clearance) and len(old.rattle) == 0
    # discs shrunk to half the robot radius, the core what is left of r
    assert new.disc_radii.max() == pytest.approx(transport._JAM_DISC * R)
    assert new.rattle_radius == pytest.approx(R - 0.05 - 0.5 * transport._STEP * 0.05)


def test_jam_free_plan_keeps_its_rattle_region_clear(slalom_pair):
    _, plan = slalom_pair
    assert plan, plan.detail
    assert plan.min_rattle_clearance >= plan.clearance
    check = plan.validate(samples=200)
    assert check, check.detail
    assert check.min_rattle_clearance == pytest.approx(plan.min_rattle_clearance)
    stricter = dataclasses.replace(plan, clearance=plan.min_rattle_clearance + 0.01).validate()
    assert stricter.reason == "rattle-hits-obstacle"


def test_rattle_region_holds_sampled_rattles(slalom_pair):
    """Random robots inside the (shrunk) discs, the object moved from its
    nominal pose along random straight motions that check_path accepts: every
    accepted placement lies inside the rattle ring."""
    import shapely

    from corral.verify import check_path

    _, plan = slalom_pair
    ring = shapely.Polygon(plan.rattle)
    gen = np.random.default_rng(1)
    c, rho = plan.disc_centers, plan.disc_radii
    accepted = 0
    for _ in range(60):
        ang = gen.uniform(0, 2 * np.pi, len(rho))
        robots = c + (rho * np.sqrt(gen.uniform(0, 1, len(rho))))[:, None] * np.c_[
            np.cos(ang), np.sin(ang)]
        goal = np.r_[gen.normal(0, 0.3, 2), gen.normal(0, 0.6)]
        res = check_path(SQUARE, robots, R, [[0, 0, 0], goal], require_exit=False)
        if res:
            accepted += 1
            body = shapely.Polygon(transform_points(SQUARE, goal))
            assert ring.covers(body)
    assert accepted >= 10


def test_old_plan_rattle_hits_an_obstacle_the_jam_free_plan_refuses():
    # a post in the gap between two robots: clear of every robot's disc, but
    # a corner of the square, turned and pushed between the robots, reaches it
    x, y = 2.35 * np.cos(np.pi / 8), 2.35 * np.sin(np.pi / 8)
    post = box(x - 0.05, y - 0.05, x + 0.05, y + 0.05)
    old = plan_transport(SQUARE, (0.0, 0.0, 0.0), R, discs=CAGE, obstacles=[post],
                         jam_free=False)
    assert old and old.validate()
    far = plan_transport(SQUARE, (0.0, 0.0, 0.0), R, discs=CAGE, obstacles=[box(9, 9, 10, 10)])
    obs = transport._obstacle_union(old.obstacles)
    assert transport._rattle_clearance(far.rattle, obs, old.path, old.segment_steps) <= 0
    new = plan_transport(SQUARE, (0.0, 0.0, 0.0), R, discs=CAGE, obstacles=[post])
    assert not new and new.reason == "start-in-collision" and "rattle" in new.detail


@pytest.fixture()
def loose_default(monkeypatch):
    """The default cage replaced by the loose 8-disc ring: a corner of the
    square pokes out between two robots, to 2.62 from its center."""
    monkeypatch.setattr(transport, "_default_cage",
                        lambda *a: transport._Cage(CAGE[0].copy(), CAGE[1].copy(), SQUARE.copy()))


def _door(half):
    return [box(2.5, half, 3.0, 6.0), box(2.5, -6.0, 3.0, -half)]


def test_a_door_too_narrow_for_the_default_cage_takes_a_tighter_one(loose_default):
    kw = dict(obstacles=_door(1.9), bounds=(-4, -5, 8, 5), max_iterations=300)
    given = plan_transport(SQUARE, (6.0, 0.0, 0.0), R, discs=CAGE, **kw)
    assert not given and given.reason == "no-path"  # given discs are never replaced
    assert np.hypot(*given.rattle.T).max() > 2.6
    plan = plan_transport(SQUARE, (6.0, 0.0, 0.0), R, **kw)
    assert plan, plan.detail
    assert "a tighter cage of 4 robots" in plan.detail and "not 2.61842" in plan.detail
    # the new footprint (rattle ring; discs grown by r), carried without a
    # turn, fits through the door
    assert np.allclose(plan.path[:, 2], 0.0)
    discs = (np.abs(plan.disc_centers[:, 1]) + plan.disc_radii).max() + R
    assert max(np.abs(plan.rattle[:, 1]).max(), discs) < 1.9
    assert plan.min_rattle_clearance > plan.clearance
    assert plan.disc_radii.min() >= transport._TIGHT_DISC * transport._JAM_DISC * R
    check = plan.validate(samples=100)
    assert check, check.detail
    assert check.min_rattle_clearance == pytest.approx(plan.min_rattle_clearance)


def test_no_cage_through_a_door_narrower_than_the_object(loose_default):
    plan = plan_transport(SQUARE, (6.0, 0.0, 0.0), R, obstacles=_door(1.0),
                          bounds=(-4, -5, 8, 5), max_iterations=300)
    assert not plan and plan.reason == "no-path"
    assert "then a tighter cage of 4 robots (footprint reach 1.96769)" in plan.detail


def test_rattle_unbounded_for_point_robots():
    plan = plan_transport(SQUARE, (4.0, 0.0, 0.0), 0.0, discs=CAGE, obstacles=[box(9, 9, 10, 10)])
    assert not plan and plan.reason == "rattle-unbounded" and "core" in plan.detail
    assert plan_transport(SQUARE, (4.0, 0.0, 0.0), 0.0, discs=CAGE,
                          obstacles=[box(9, 9, 10, 10)], jam_free=False)


def test_object_clearance_in_its_own_frame_equals_the_placed_object():
    """The footprint's object test with the obstacles brought into the object's
    frame decides as the object placed among the obstacles does."""
    import shapely

    from corral.transport import _Footprint

    L = np.array([[0, 0], [2, 0], [2, 0.8], [0.8, 0.8], [0.8, 2], [0, 2]], float) - 1.0
    many = np.c_[np.cos(np.linspace(0, 2 * np.pi, 40, endpoint=False)),
                 np.sin(np.linspace(0, 2 * np.pi, 40, endpoint=False))] * 1.2
    obstacles = [np.array([[2.0, -1], [3, -1], [3, 1], [2, 1]]),
                 np.array([[-1.0, 2.2], [1, 2.2], [1, 3], [-1, 3]])]
    gen = np.random.default_rng(3)
    Q = np.c_[gen.uniform(-1.5, 1.5, (400, 2)), gen.uniform(-np.pi, np.pi, 400)]
    need = gen.uniform(0.0, 0.5, 400)
    union = shapely.union_all([shapely.Polygon(o) for o in obstacles])
    for body in (L, many):  # 6 vertices (placed among the obstacles), 40 (their frame)
        fp = _Footprint(body, np.zeros((1, 2)), np.zeros(1), 0.1, obstacles)
        placed = shapely.dwithin(union, shapely.polygons(transform_points(body, Q)), need)
        np.testing.assert_array_equal(fp._body_near(Q, need), placed)
        assert 50 < placed.sum() < 350


def test_among_obstacles_the_path_keeps_the_heading():
    """A loose cage cannot make the object follow a turn: among obstacles the
    planner first looks for a path that keeps the start's heading, and turns
    the object on the spot at the goal (RRTConnect in SE(2) turned it at random
    on the way)."""
    posts = [box(4.0, -4.0, 4.6, 0.8), box(9.0, -0.8, 9.6, 4.0)]
    plan = plan_transport(SQUARE, (14.0, 0.0, 0.8), radius=R, discs=CAGE, obstacles=posts,
                          bounds=(-4, -8, 18, 8))
    assert plan, plan.detail
    P = plan.poses
    at_goal = np.hypot(P[:, 0] - 14.0, P[:, 1]) < 1e-9
    assert np.all(P[~at_goal, 2] == 0.0)            # the heading kept on the way
    assert P[-1, 2] == pytest.approx(0.8)           # the turn at the goal
    assert np.ptp(P[:, 1]) > 1.0                    # and the way did go round the posts
    assert plan.validate(samples=100)


def test_a_turn_the_obstacles_force_is_planned_in_se2():
    """A bar 4 long caged by 16 robots along its sides, to be parked upright in
    a slot narrower than the cage is long: no path keeps the heading, and the
    SE(2) search turns the cage before the slot."""
    from corral import capturing_discs, formation

    bar = np.array([[-2, -0.25], [2, -0.25], [2, 0.25], [-2, 0.25]])
    cage = capturing_discs(bar, formation(bar, R, strategy="hull", n=16).robots, R,
                           maximal=True)
    slot = [box(-4.0, 4.0, -1.55, 9.0), box(1.55, 4.0, 4.0, 9.0)]
    plan = plan_transport(bar, (0.0, 6.5, np.pi / 2), radius=R, discs=cage, obstacles=slot,
                          bounds=(-6, -4, 6, 10))
    assert plan, plan.detail
    P = plan.poses
    before = P[:, 1] < 4.0 - 1.2  # the footprint still below the slot
    assert P[before, 2].max() > 1.0  # turned most of the way before it
    assert P[-1, 2] == pytest.approx(np.pi / 2)
    assert plan.validate(samples=100)
