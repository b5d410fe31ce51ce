"""Tests of corral.simulate: invariants of every execution, outcomes, determinism, errors."""

from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("pymunk")

from corral import plan_transport  # noqa: E402
from corral.errors import InvalidParameterError  # noqa: E402
from corral.shapes import as_shape, transform_points  # noqa: E402
from corral.simulate import OUTCOMES, CageController, Execution, simulate  # noqa: E402

SQUARE = [[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]
_A = np.linspace(0, 2 * np.pi, 8, endpoint=False)
DISCS = (1.9 * np.c_[np.cos(_A), np.sin(_A)], np.full(8, 0.2))
R = 0.1


@pytest.fixture(scope="module")
def plan():
    return plan_transport(SQUARE, (2.0, 0.0, 0.3), R, discs=DISCS)


@pytest.fixture(scope="module")
def door_plan():
    pytest.importorskip("ompl")
    door = 2 * (1.9 + 0.2 + R) * 1.6
    obstacles = [[[3, door / 2], [3.5, door / 2], [3.5, 12], [3, 12]],
                 [[3, -12], [3.5, -12], [3.5, -door / 2], [3, -door / 2]]]
    return plan_transport(SQUARE, (7.0, 0.0, 0.0), R, discs=DISCS, obstacles=obstacles,
                          bounds=(-4, -8, 12, 8), max_iterations=500)


def _penetrations(run: Execution):
    """Deepest robot-object and object-obstacle penetration over the records."""
    import shapely

    shape = as_shape(run.plan.shape)
    r = float(run.plan.radius)
    deepest = 0.0
    for robots, pose in zip(run.robots, run.poses):
        local = robots - pose[:2]
        c, s = np.cos(pose[2]), np.sin(pose[2])
        local = local @ np.array([[c, -s], [s, c]])
        deepest = max(deepest, float((r - shape.signed_distance(local)).max()))
    obstacle = 0.0
    for o in run.plan.obstacles:
        og = shapely.Polygon(o)
        for pose in run.poses:
            body = shapely.Polygon(transform_points(shape.exterior, pose))
            if body.intersects(og):
                inter = body.intersection(og)
                obstacle = max(obstacle, float(np.sqrt(inter.area)))
    return deepest, obstacle


def _check_invariants(run: Execution) -> None:
    assert run.reason in OUTCOMES
    T = len(run.times)
    n = len(run.plan.disc_radii)
    assert run.poses.shape == (T, 3) and run.robots.shape == (T, n, 2)
    assert np.all(np.diff(run.times) > 0)
    # the speed limit: the drive's clamp, and the records' displacements
    # the speed limit: the drive's clamp, up to the engine's contact correction
    dt = float(np.diff(run.times).max())
    assert run.robot_speeds.max() <= run.max_speed * (1 + 1e-9) + 4 * run.slop / dt
    step = np.hypot(*np.diff(run.robots, axis=0).transpose(2, 0, 1)).max()
    assert step == pytest.approx(run.robot_speeds.max() * dt)
    robot, obstacle = _penetrations(run)
    assert robot <= 4 * run.slop
    assert obstacle <= 4 * run.slop
    assert not run.robots.flags.writeable and not run.poses.flags.writeable


def test_open_loop_invariants_and_record(plan):
    run = simulate(plan, rng=1, disturbances=1.0)
    _check_invariants(run)
    assert run.duration == pytest.approx(run.times[-1])
    assert bool(run) == (run.reason == "arrived")
    assert 0.5 * 4 <= run.mass <= 2 * 4 and 0.2 <= run.ground_friction <= 0.8
    assert run.final_error.shape == (2,)
    # the default force limit: twice the heaviest friction force
    assert run.max_force == pytest.approx(2 * 2.0 * 4.0 * 0.8 * 9.81)
    assert run.touching.any()  # the robots push the object
    json.dumps(run.to_dict())


def test_pushes_the_object_along(plan):
    run = simulate(plan, rng=0, start_offset=0.0, arrive_within=(0.8, 0.35))
    assert run.reason == "arrived"
    assert np.hypot(*(run.poses[-1, :2] - run.poses[0, :2])) > 1.0
    assert np.array_equal(run.start_offset, np.zeros(3))


@pytest.mark.parametrize("noise", [0.0, 0.005, 0.01])
def test_feedback_has_no_lapses_and_arrives(plan, noise):
    run = simulate(plan, feedback=True, rng=0, sensing_noise=noise, arrive_within=(0.15, np.pi))
    _check_invariants(run)
    assert len(run.lapses) == 0
    assert len(run.leads) > 0 and run.leads.max() <= 16.0
    assert run.feedback
    # free space, a short plan: the object is pushed to the goal; without the
    # squeeze the loose ring (ICDs of radius 0.2, 1.9 from the center) leaves it
    # its rattle room there: within about a tenth of its size
    assert run.reason in ("arrived", "timeout")
    assert run.final_error[0] <= 0.35


def test_a_pushing_cage_is_proved(plan):
    # the rear robot touches the square's left face, its neighbors lie beyond
    # the tangent: the capture condition cannot judge it, the verifier proves it
    from corral import check_capture

    ctl = CageController(plan)
    robots = DISCS[0].copy()
    robots[4] = (-1.0 - R, 0.0)
    assert not check_capture(SQUARE, robots, R, subset=plan.subset)  # not convex
    assert ctl.captures(robots, (0.0, 0.0, 0.0))
    robots[4] = (-1.0 - R + 0.01, 0.0)
    assert not ctl.captures(robots, (0.0, 0.0, 0.0))  # overlaps the object
    assert not ctl.captures(DISCS[0] * [1.0, 2.0], (0.0, 0.0, 0.0))  # gaps too wide


def test_determinism(plan):
    a = simulate(plan, rng=3, disturbances=2.0, feedback=True, sensing_noise=0.01)
    b = simulate(plan, rng=3, disturbances=2.0, feedback=True, sensing_noise=0.01)
    for name in ("times", "poses", "robots", "robot_impulses", "touching", "lapses", "leads"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert a.reason == b.reason and a.mass == b.mass
    c = simulate(plan, rng=4, disturbances=2.0)
    assert c.mass != a.mass


class _Leave:
    """A finish phase in which every robot walks away to one side: no cage at all."""

    duration = 1.0

    def robots_at(self, tau):
        return DISCS[0] + [12.0 * tau, 0.0]


def test_escape_is_seen(plan):
    run = simulate(plan, rng=0, finish=_Leave(), max_speed=20.0, disturbances=2.0)
    assert run.reason == "escaped"
    assert not run
    assert "outside the robots' enclosing disc" in run.detail


def test_finish_phase_runs_after_the_plan(plan):
    class Stay:
        duration = 0.5

        def robots_at(self, tau):
            return DISCS[0]

    run = simulate(plan, rng=0, finish=Stay(), max_time=plan.duration + 0.6)
    assert run.duration >= plan.duration + 0.5 or run.reason != "timeout"
    ctl = CageController(plan, finish=Stay())
    assert np.allclose(ctl.open_loop(plan.duration + 0.25),
                       transform_points(DISCS[0], plan.goal))


@pytest.mark.slow
def test_door_plan_no_obstacle_penetration(door_plan):
    assert door_plan
    run = simulate(door_plan, rng=0, feedback=False)
    _check_invariants(run)


@pytest.mark.parametrize("kw, match", [
    (dict(mass=(2.0, 1.0)), "mass must be a pair"),
    (dict(mass=0.0), "mass must be factors > 0"),
    (dict(dt=0.0), "dt must be a finite number > 0"),
    (dict(substeps=0), "substeps must be an int >= 1"),
    (dict(control_rate=-1.0), "control_rate"),
    (dict(ground_friction=(0.1, 0.2, 0.3)), "ground_friction must be a number or a pair"),
    (dict(arrive_within=0.1), "arrive_within must be a pair"),
    (dict(feedback="yes"), "feedback must be True or False"),
    (dict(finish=object()), "finish must have a duration and robots_at"),
    (dict(sensing_noise=-0.1), "sensing_noise must be a finite number >= 0"),
])
def test_bad_parameters(plan, kw, match):
    with pytest.raises(InvalidParameterError, match=match):
        simulate(plan, **kw)


def test_failed_plan_is_refused():
    far = plan_transport(SQUARE, (1e12, 0.0, 0.0), R, discs=DISCS)
    with pytest.raises(InvalidParameterError, match="successful plan"):
        simulate(far)


@pytest.fixture(scope="module")
def short_run(plan):
    return simulate(plan, rng=0, feedback=True, max_time=0.6)


def test_plot_execution_legend_and_title(short_run):
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from corral.plot import artists
    from corral.plot.simulate import plot_execution

    ax = plot_execution(short_run, ax=Figure().add_subplot())
    keys = [t.get_text() for t in ax.get_legend().get_texts()]
    assert keys == ["object (actual pose)", "current ICDs (anchored at the object)",
                    "robots (r = 0.1)", "robot touching the object",
                    "object touching an obstacle", "goal", "object at the goal",
                    "object's track"]
    K = len(short_run.times)
    assert ax.get_title() == f"t = {short_run.times[-1]:.2f} s, step {K}/{K}  (timeout)"
    assert len(artists(ax, "robot")) == 8 and len(artists(ax, "icd")) == 8
    icd = artists(ax, "icd")[0]
    expected = transform_points(short_run.plan.disc_centers, short_run.poses[-1])[0]
    assert np.allclose(icd.center, expected)


def test_animate_execution_frames(short_run, tmp_path):
    pytest.importorskip("matplotlib")
    PIL = pytest.importorskip("PIL.Image")
    from corral.plot.simulate import animate_execution

    calls = []
    out = animate_execution(short_run, tmp_path / "run.gif", frames=7, fps=10,
                            progress=lambda d, t: calls.append((d, t)))
    with PIL.open(out) as im:
        assert im.n_frames == 7
    assert calls[-1] == (7, 7)
    with pytest.raises(InvalidParameterError, match="frames"):
        animate_execution(short_run, tmp_path / "x.gif", frames=1)
    with pytest.raises(InvalidParameterError, match="execution must be"):
        animate_execution(object(), tmp_path / "x.gif")


# ---------------------------------------------------------------- precise arrival


@pytest.fixture(scope="module")
def l_plans():
    """The L bracket carried 6 to the right and turned, in free space and through a
    door 1.6 times its cage, with the squeeze that closes each cage at the goal."""
    from corral import examples
    from corral.simulate import goal_squeeze

    shape = examples.l_shape()
    free = plan_transport(shape, (6.0, 1.0, 0.5), R, rng=0)
    door = 2 * 3.3 * 1.6
    obstacles = [[[4, 1 + door / 2], [4.5, 1 + door / 2], [4.5, 20], [4, 20]],
                 [[4, -20], [4.5, -20], [4.5, 1 - door / 2], [4, 1 - door / 2]]]
    through = plan_transport(shape, (9.0, 1.0, 0.0), R, rng=0, obstacles=obstacles,
                             bounds=(-6, -10, 16, 12))
    assert free and through
    return [(plan, goal_squeeze(plan, sensing_noise=0.01)) for plan in (free, through)]


def test_goal_squeeze_certifies_the_robots_the_controller_checks(l_plans):
    """Certified for the plan's radius less the contacts' sink and the smoothed
    estimate's noise (1 % of the size): the controller can then judge every
    closing formation at the object's exact pose; for the plan's own radius
    the final formation holds the L bracket within the target."""
    from corral.simulate import _PENETRATION, _SLOP, SMOOTHING, goal_squeeze

    plan, closing = l_plans[0]
    size = 2 * 2 ** 0.5
    sink = size * (_PENETRATION * _SLOP + np.sqrt(SMOOTHING / (2 - SMOOTHING)) * 0.01)
    assert closing.margin == pytest.approx(sink) and closing.radius == plan.radius
    assert closing.caged.all()
    ctl = CageController(plan, finish=closing, margin=_PENETRATION * _SLOP * size,
                         noise=(0.01 * size, 0.01), smoothing=SMOOTHING)
    ctl.phase = "close"  # past the plan: the smoothed estimate's noise
    assert ctl.sink == pytest.approx(sink)
    for robots in closing.robots:
        local, _ = ctl.pushed_out(robots[None])
        assert ctl._choose(local, np.ones(1, bool)) == 0
    exact = goal_squeeze(plan, margin=0.0)
    assert exact.reason == "held" and exact.margin == 0.0
    assert (exact.free_play[-1] <= closing.free_play[-1]).all()


@pytest.mark.parametrize("which", [0, 1], ids=["free space", "through a door"])
def test_feedback_and_squeeze_arrive_precisely(l_plans, which):
    plan, closing = l_plans[which]
    assert closing.caged.all()
    run = simulate(plan, rng=1, feedback=True, finish=closing, sensing_noise=0.01,
                   disturbances=0.5)
    _check_invariants(run)
    assert len(run.lapses) == 0
    # the target: within 2 % of the object's size and 2 degrees
    size = 2 * 2 ** 0.5  # the L bracket's circumscribed disc
    assert run.reason == "arrived", run.detail
    assert run.final_error[0] <= 0.02 * size and run.final_error[1] <= np.radians(2.0)
    # closer than the plan alone gets it: the closed cage holds the object
    assert run.final_error[0] <= closing.free_play[-1, 0] + 4 * run.slop + 0.03 * size
    assert run.obstacle_contacts.sum() == 0


@pytest.fixture(scope="module")
def turn_plan():
    """The L bracket carried 5 to the right among obstacles and turned a quarter
    on the spot at the goal (the planner keeps the heading, then turns)."""
    from corral import examples

    plan = plan_transport(examples.l_shape(), (5.0, 0.0, np.pi / 2), R, rng=0,
                          obstacles=[[[2, 6], [3, 6], [3, 7], [2, 7]]])
    assert plan and np.allclose(plan.path[-2], [5.0, 0.0, 0.0])
    return plan


def test_the_finish_takes_over_the_turn_on_the_spot(turn_plan):
    """A loose cage cannot turn the object on the spot; the closed cage can: with
    a finish the controller hands over where the plan's last turn starts, and
    the squeeze closes there and carries the closed cage through the turn."""
    from corral.simulate import _handover, goal_squeeze

    plan = turn_plan
    closing = goal_squeeze(plan, sensing_noise=0.01)
    k = int(plan.segment_steps[:-1].sum())
    ctl = CageController(plan, finish=closing)
    assert ctl.handover == pytest.approx(plan.times[k]) and ctl.handover < plan.duration
    assert np.allclose(ctl._handover_pose, plan.path[-2])
    assert _handover(plan, None) == (plan.duration, pytest.approx(plan.goal))
    size = 2 * 2 ** 0.5
    for seed in (0, 1):
        run = simulate(plan, rng=seed, feedback=True, finish=closing, sensing_noise=0.01,
                       disturbances=0.5)
        _check_invariants(run)
        assert len(run.lapses) == 0
        assert run.reason == "arrived", run.detail
        assert run.final_error[0] <= 0.02 * size and run.final_error[1] <= np.radians(2.0)


def test_without_squeeze_the_angle_is_not_controlled(l_plans):
    plan, _ = l_plans[0]
    run = simulate(plan, rng=1, feedback=True, sensing_noise=0.01, disturbances=0.5)
    assert len(run.lapses) == 0
    assert run.reason != "arrived"  # the loose cage cannot turn the L to 2 degrees


def test_finish_squeeze_by_name(plan):
    with pytest.raises(InvalidParameterError, match='finish must be "squeeze"'):
        simulate(plan, finish="grasp")
    run = simulate(plan, rng=0, feedback=True, finish="squeeze", max_time=0.3)
    assert run.duration == pytest.approx(0.3, abs=0.02)


def test_controller_waits_for_the_object(plan):
    ctl = CageController(plan)
    start = np.asarray(plan.pose_at(0.0), float)
    for _ in range(60):  # the object never moves: the cage leaves it what room the
        ctl.step(start, 0.05)  # cage has, then the plan clock stops
    clock = ctl.clock
    assert 0.5 < clock < 1.5 and ctl.behind >= 0.9 * ctl.push
    for _ in range(20):  # a second more: the clock waits (the remaining plan turned
        ctl.step(start, 0.05)  # toward the object's heading lets it creep a little)
    assert ctl.clock - clock < 0.05 and ctl.behind >= 0.9 * ctl.push
    nominal = plan.pose_at(ctl.clock)[2]
    assert -nominal <= ctl.yaw <= 0.0  # toward the object's heading, never beyond it
    ctl2 = CageController(plan)
    for k in range(10):  # the object follows the plan: the clock runs with time
        ctl2.step(plan.pose_at(0.05 * k), 0.05)
    assert ctl2.clock == pytest.approx(0.5)


def test_the_remaining_plan_turns_toward_a_spun_object(plan):
    """An object turned 1 rad in its loose cage, held where the plan started: the
    clock stops, and after STALL steps the remaining plan turns toward the
    object's heading, at most TRACK push at the farthest robot a step; among
    obstacles only where the turned footprint stays clear of them."""
    from corral.simulate import STALL, TRACK

    spun = np.asarray(plan.pose_at(0.0), float) + [0.0, 0.0, 1.0]
    ctl = CageController(plan)
    reach = np.hypot(*(DISCS[0] - ctl.center).T).max()
    yaws = []
    for _ in range(40):
        ctl.step(spun, 0.05)
        yaws.append(ctl.yaw)
    assert yaws[STALL - 2] == 0.0 and 0.0 < yaws[-1] <= 1.0
    assert np.diff(yaws).max() <= TRACK * ctl.push / reach * (1 + 1e-9)
    # a post behind the start, in the gap between two discs: a turn of the cage by
    # 22.5 degrees puts a disc on it
    x, y = 2.05 * np.cos(np.radians(157.5)), 2.05 * np.sin(np.radians(157.5))
    post = [[x - 0.05, y - 0.05], [x + 0.05, y - 0.05], [x + 0.05, y + 0.05], [x - 0.05, y + 0.05]]
    walled = plan_transport(SQUARE, (2.0, 0.0, 0.0), R, discs=DISCS, obstacles=[post],
                            jam_free=False)
    assert walled, walled.detail
    ctl = CageController(walled)
    q0 = walled.set_pose(0)
    assert ctl._clear(q0, 0.0) and not ctl._clear(q0, np.radians(22.5))
    for _ in range(60):
        ctl.step(np.asarray(q0, float) + [0.0, 0.0, 1.0], 0.05)
    assert 0.0 < ctl.yaw < np.radians(22.5)  # it turned, but stopped short of the post


def test_proof_cache_covers_by_containment():
    from corral.simulate import ProofCache

    cache = ProofCache()
    X = DISCS[0]
    cache.add(X, 0.05)
    moved = X + [0.03, 0.0]
    assert cache.covers(moved[None], 0.1).tolist() == [True]    # 0.03 <= 0.1 - 0.05
    assert cache.covers(moved[None], 0.07).tolist() == [False]  # 0.03 > 0.07 - 0.05
    assert cache.covers((X[:4])[None], 0.1).tolist() == [False]  # another team
    # a covered set is a cage indeed: verify agrees
    from corral import verify

    assert verify(SQUARE, X, 0.05) and verify(SQUARE, moved, 0.1)


#: Robots round the L bracket (object frame) pushing it during a feedback run of
#: the free-space plan: robot 5 presses on the convex subset's corner.
PUSHING = [[3.515, 0.72], [2.983, 1.857], [1.85, 2.399], [0.632, 2.1], [-0.099, 1.073],
           [0.02, -0.18], [0.911, -1.066], [2.159, -1.192], [3.204, -0.496]]


def test_a_robot_pressing_on_the_subset_is_certified_by_a_deeper_erosion(l_plans):
    """B and the fixed erosions fail (robot 5 presses on B), B eroded by the depth
    the bisection finds passes, and the verifier agrees that the robots cage."""
    from corral import check_capture, verify

    plan, _ = l_plans[0]
    ctl = CageController(plan, margin=0.01)
    local = np.array(PUSHING)
    fixed = [check_capture(plan.shape, local, ctl.radius, subset=b).reason for b in ctl.subsets]
    assert fixed[0] == "not-surrounding" and "captured" not in fixed
    assert ctl.by_erosion(local)
    assert ctl.captures(local, (0.0, 0.0, 0.0)) and len(ctl.cache) == 0  # no proof asked
    assert verify(plan.shape, local, ctl.radius)
    # robots spread 30 % farther apart: the gaps are too wide for B, so for any erosion
    wide = 1.3 * (local - local.mean(0)) + local.mean(0)
    assert check_capture(plan.shape, wide, ctl.radius, subset=plan.subset).reason == \
        "gap-too-wide"
    assert not ctl.by_erosion(wide)


def test_the_finish_brings_the_cage_to_the_object_without_jumps(l_plans):
    """The plan leaves the object turned in its loose last cage: the finish brings
    the cage to the object first, no target faster than ``push`` a control step
    (it used to jump there by the cage's reach times the turn, and the robots
    in transit spun the object), then closes around it."""
    from corral.shapes import to_frame

    plan, closing = l_plans[0]
    ctl = CageController(plan, finish=closing)
    c = np.asarray(plan.shape.geometry.centroid.coords[0])
    g = np.asarray(plan.goal, float)
    last = np.asarray(plan.robots_at(plan.duration), float)

    def turned(a):  # the goal pose turned by a about the object's centroid
        pivot = transform_points(c, g)
        rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        xy = pivot + rot @ (g[:2] - pivot)
        return np.r_[xy, g[2] + a]

    # the farthest turn at which the last cage still captures the object
    off = next(turned(a) for a in (-0.8, -0.6, -0.4, -0.2)
               if ctl.first_certified(to_frame(last, turned(a))[None]) == 0)
    while ctl.phase == "plan":  # the object goes as planned ...
        targets = ctl.step(plan.pose_at(min(ctl.clock, plan.duration)), 0.05)
    moves = []
    for _ in range(40):  # ... and lies turned in the last cage when the finish starts
        new = ctl.step(off, 0.05)
        moves.append(float(np.hypot(*(new - targets).T).max()))
        targets = new
    assert max(moves) <= ctl.push * (1 + 1e-9)
    assert np.allclose(ctl.anchor, off)          # the cage reached the object
    assert ctl.clock > plan.duration + 0.5       # and closed around it


@pytest.mark.slow
def test_bench_free_scene_seed_0_has_no_lapses_and_arrives():
    """benchmarks/bench_simulate.py's L bracket in free space, run 0 of fb+squeeze:
    the plan leaves the object turned about 52 degrees in its loose cage; the
    finish's jump to it used to spin the object (165 lapses in the carry, a
    timeout 0.9 from the goal)."""
    from corral import examples

    shape = as_shape(examples.l_shape().exterior - 1.0)  # centered on its circumscribed disc
    plan = plan_transport(shape, (7.677568512451402, 1.0, 0.5), R, rng=0)
    run = simulate(plan, rng=0, feedback=True, finish="squeeze", sensing_noise=0.01,
                   disturbances=0.5)
    assert len(run.lapses) == 0
    assert run.reason == "arrived", run.detail
    size = 2 * 2 ** 0.5
    assert run.final_error[0] <= 0.02 * size and run.final_error[1] <= np.radians(2.0)


def test_no_jump_when_the_object_turns_past_half_a_turn(l_plans):
    """The object about half a turn off the plan's cage: the wrapped turn toward
    the nominal cage flips sign as the object turns on, and every led cage with
    it (the robots jumped by the lead's turn times the cage's reach, 1.9 here,
    and the cage was open while they crossed).  The controller keeps the side it
    led on and unwinds its lead: no target moves much more than ``push`` a call
    (the object's own turn comes on top of the unwinding, and the nearest
    certified cage may lie a little beyond ``push``)."""
    plan = l_plans[0][0]
    ctl = CageController(plan)
    t = 1.0
    q = np.asarray(plan.pose_at(t), float)
    turns = [np.pi - 0.3] * 30 + list(np.pi - 0.3 + 0.01 * np.arange(1, 60))
    last = None
    for k, turn in enumerate(turns):  # the cage leads the turn, then the object turns on
        seen = q + [0.0, 0.0, turn]
        got = ctl.targets(t, seen)
        if k == 29:
            assert ctl._turn_lead * abs(ctl._turn) * 2.0 > ctl.push  # a lead worth a jump
        if k > 1:
            assert np.hypot(*(got - last).T).max() <= 1.5 * ctl.push
        last = got
    assert abs(ctl._turn) > np.pi  # on the side it led on, past half a turn
    assert ctl.captures(last, seen)


def test_a_cage_closed_by_a_wall_is_checked_with_the_wall():
    """A slide along a wall (3 robots and the wall): open loop, every control
    step's capture check takes the wall as a barrier (without it, each of the 80
    checks was a lapse); feedback and the finish are refused with a reason."""
    import corral

    wall = [[-3, -1], [8, -1], [8, 0], [-3, 0]]
    sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    f = corral.formation(sq, R, obstacles=[wall], pose=(0, 0.05, 0))
    d = corral.capturing_discs(sq, f, R, obstacles=[wall], pose=(0, 0.05, 0))
    plan = plan_transport(sq, (2.0, 0.05, 0.0), R, discs=d, start=(0, 0.05, 0))
    assert plan and len(plan.walls) and len(plan.disc_radii) == 3
    run = simulate(plan, rng=0)
    assert len(run.leads) == 80 and len(run.lapses) == 0
    assert run.reason != "escaped" and run.obstacle_contacts.sum() == 0
    _check_invariants(run)
    with pytest.raises(InvalidParameterError, match="closed by walls"):
        simulate(plan, feedback=True)
    with pytest.raises(InvalidParameterError, match="closed by walls"):
        simulate(plan, finish="squeeze")


def test_the_engine_is_freed_when_simulate_returns(plan):
    """The physics engine's objects refer to each other, so only the cyclic
    garbage collector frees them, and their C destructors raise floating-point
    flags: freed at some later allocation inside a numpy or shapely ufunc, they
    made that ufunc report a stray "divide by zero" (a later test failed so in
    CI).  simulate frees them before it returns: none is left for later."""
    import gc

    import pymunk

    simulate(plan, rng=0)
    assert not [o for o in gc.get_objects() if isinstance(o, (pymunk.Space, pymunk.Body))]


@pytest.mark.parametrize("kick", [(0.3, 0.3, -0.8), (0.0, 0.0, 1.0), (0.0, 0.0, -1.2),
                                  (0.5, 0.5, 0.6)])
def test_no_target_jumps_when_the_object_is_kicked(l_plans, kick):
    """The object suddenly seen turned in the cage (a kick): no cage within
    ``push`` of the last targets captures it, and the robots used to be sent to
    the nearest certified cage at once (0.23-1.5 here) -- in transit at their
    own speeds they spread, and the L bracket spun on them in the slalom
    (lapses).  Now every target moves at most ``push`` a call, the whole
    formation the same share of its way, until a certified cage is reached."""
    from corral.shapes import to_frame

    plan = l_plans[0][0]
    ctl = CageController(plan)
    t = 1.0
    for _ in range(5):  # the object as planned
        last = ctl.targets(t, plan.pose_at(t))
    seen = np.asarray(plan.pose_at(t), float) + kick
    moves = []
    for _ in range(40):
        got = ctl.targets(t, seen)
        moves.append(float(np.hypot(*(got - last).T).max()))
        last = got
    assert max(moves) <= ctl.push * (1 + 1e-9)
    assert moves[0] == pytest.approx(ctl.push)  # it had to go farther than a step
    local = ctl.pushed_out(to_frame(last, seen))[0]
    assert ctl._choose(local[None], np.ones(1, bool)) == 0  # and reached a certified cage


def test_a_held_back_robot_gets_its_target_from_where_it_is(l_plans):
    """A robot observed more than ``push`` from its last target (held back by the
    object) gets its next target within ``push`` of where it is, so its target
    never gets more than ``2 push`` away; the others move within ``push`` of
    their last targets.  Without the robots' positions the
    targets ran on ``push`` a step, and in the R slalom a held-back robot's
    target got 2 units away, the robots in between forming no cage (lapses)."""
    plan = l_plans[0][0]
    ctl = CageController(plan)
    t = 1.0
    for _ in range(3):
        last = ctl.step(plan.pose_at(t), 0.05, robots=None)
    robots = last.copy()
    robots[0] += [5 * ctl.push, 0.0]  # robot 0 is five steps away from its target
    seen = np.asarray(plan.pose_at(t), float) + [0.0, 0.0, 0.8]  # and the object turned
    got = ctl.step(seen, 0.05, robots=robots)
    assert np.hypot(*(got[0] - robots[0])) <= ctl.push * (1 + 1e-9)  # from where it is
    last = got
    for _ in range(5):
        got = ctl.step(seen, 0.05, robots=robots)
        assert np.hypot(*(got[0] - robots[0])) <= 2 * ctl.push * (1 + 1e-9)
        assert np.hypot(*(got[1:] - last[1:]).T).max() <= ctl.push * (1 + 1e-9)
        last = got
        robots[1:] = got[1:]  # the others follow; robot 0 stays held back
    with pytest.raises(InvalidParameterError, match="robots"):
        ctl.step(seen, 0.05, robots=np.zeros((3, 2)))


def test_a_pushing_robot_is_not_held_back(l_plans):
    """A robot whose target lies inside the object stands where the target, pushed
    out onto the object, is: it is not held back however deep its target lies
    (counted as held back, one pushing robot kept pressing in the L bracket's
    slalom while the clock stood still); a robot far from that place is."""
    from corral.shapes import to_frame

    plan = l_plans[0][0]
    ctl = CageController(plan)
    q = np.asarray(plan.pose_at(1.0), float)
    last = ctl.targets(1.0, q)
    local = to_frame(last, q)
    inner = ctl.center + 0.3 * (local[0] - ctl.center)  # robot 0's target deep inside
    ctl._last = last.copy()
    ctl._last[0] = transform_points(inner[None], q)[0]
    assert ctl.pushed_out(inner[None])[1][0] > 2 * ctl.push
    stand = transform_points(ctl.pushed_out(inner[None])[0], q)[0]
    robots = last.copy()
    robots[0] = stand
    ctl._observe_robots(robots)
    assert np.array_equal(ctl._base(q), ctl._last)  # pushing, not held back
    centroid = transform_points(ctl.center[None], q)[0]
    out = (stand - centroid) / np.hypot(*(stand - centroid))
    robots[0] = stand + 3 * ctl.push * out  # farther out: held back (by another robot)
    assert ctl.pushed_out(to_frame(robots[:1], q))[1][0] == 0
    ctl._observe_robots(robots)
    base = ctl._base(q)
    assert np.array_equal(base[0], robots[0]) and np.array_equal(base[1:], ctl._last[1:])


def test_the_noise_allowance_shrinks_once_observations_are_smoothed(plan):
    """The checks give up one standard deviation of the judged pose: the
    observation's while the plan runs, the smoothed estimate's (sqrt(alpha /
    (2 - alpha)) of it) after the plan's time; without smoothing it stays."""
    ctl = CageController(plan, margin=0.01, noise=(0.02, 0.005), smoothing=0.3)
    assert ctl.sink == pytest.approx(0.03) and ctl.radius == pytest.approx(R - 0.03)
    assert ctl.spread == pytest.approx((0.02, 0.005))
    ctl.clock = float(plan.duration)
    f = np.sqrt(0.3 / 1.7)
    assert ctl.spread == pytest.approx((0.02 * f, 0.005 * f))
    assert ctl.radius == pytest.approx(R - 0.01 - 0.02 * f)
    raw = CageController(plan, margin=0.01, noise=(0.02, 0.005))
    raw.clock = float(plan.duration)
    assert raw.radius == pytest.approx(R - 0.03)
    assert CageController(plan).spread == (0.0, 0.0)


@pytest.mark.parametrize("noise", [(-0.1, 0.0), (0.1,), "big", (np.nan, 0.0)])
def test_bad_noise_is_refused(plan, noise):
    with pytest.raises(InvalidParameterError, match="noise"):
        CageController(plan, noise=noise)
