"""Capturing discs of cages closed by walls, and the slide along a wall.

Every robot choice inside the discs (corners of the disc product and random
samples) must keep the capture with the walls, by the recorded cycle and by
the independent check_capture(obstacles=), be cross-checked by the verifier
on a few samples, and keep the robots clear of the obstacles.
"""

import itertools
import json

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

import corral
from corral import barrier_discs
from corral.errors import InfeasibleError, InvalidParameterError

R = 0.1
FLOOR = [[-1, -1], [3, -1], [3, 0], [-1, 0]]
SIDE = [[-1, -1], [0, -1], [0, 3], [-1, 3]]
LONG = [[-3, -1], [8, -1], [8, 0], [-3, 0]]
UNIT = [[0, 0], [1, 0], [1, 1], [0, 1]]
CORNER_POSE = (0.05, 0.05, 0.0)
WALL_POSE = (0.0, 0.05, 0.0)


def _corners(d, k=6):
    """Every combination of k points on each robot's disc boundary (a rounding hair
    inside): (k^n, n, 2)."""
    a = 2 * np.pi * np.arange(k) / k
    ring = np.c_[np.cos(a), np.sin(a)]
    out = [d.centers + (1 - 1e-12) * d.radii[:, None] * ring[list(pick)]
           for pick in itertools.product(range(k), repeat=len(d.centers))]
    return np.array(out)


def _check_choices(d, obstacles, choices, verify_some=0):
    """Every choice captures with the walls (cycle and independent check), keeps
    the robots off the obstacles and the object; the verifier finds no escape
    from ``verify_some`` of them (about 5 s each)."""
    union = shapely.union_all([shapely.Polygon(o) for o in obstacles])
    assert d.contains(choices).all()
    assert d.captures(choices).all()
    for P in choices:
        assert corral.check_capture(d.shape, P, d.radius, obstacles=obstacles), P
    clear = shapely.distance(union, shapely.points(choices.reshape(-1, 2)))
    assert clear.min() >= d.radius * (1 - 1e-9)
    body = shapely.distance(d.shape.geometry, shapely.points(choices.reshape(-1, 2)))
    assert body.min() >= d.radius * (1 - 1e-9)
    for P in choices[:verify_some]:
        v = corral.verify(d.shape, P, d.radius, obstacles=obstacles, max_slices=800)
        assert v.status == "caged", v.detail  # never "escapes"; here proven


def _corner():
    return corral.capturing_discs(UNIT, [[1.55, 1.0], [1.0, 1.55]], R, obstacles=[FLOOR, SIDE],
                                  pose=CORNER_POSE), [FLOOR, SIDE]


def _wall():
    f = corral.formation(UNIT, R, obstacles=[LONG], pose=WALL_POSE)
    return corral.capturing_discs(UNIT, f, R, obstacles=[LONG], pose=WALL_POSE), [LONG]


def _hexagon():
    a = 2 * np.pi * np.arange(6) / 6 + 0.3
    hexagon = 0.5 * np.c_[np.cos(a), np.sin(a)]
    hexagon -= hexagon.min(0)  # in the corner's quadrant
    f = corral.formation(hexagon, R, obstacles=[FLOOR, SIDE], pose=CORNER_POSE)
    return corral.capturing_discs(hexagon, f, R, obstacles=[FLOOR, SIDE],
                                  pose=CORNER_POSE), [FLOOR, SIDE]


def test_two_robots_in_a_corner_get_discs_that_keep_the_capture():
    d, _ = _corner()
    assert isinstance(d, barrier_discs.WallDiscs) and len(d.walls) > 0
    assert d.min_radius > 0.05  # the gap to the wall leaves 0.095
    choices = np.concatenate([_corners(d, 8), d.sample(100, rng=1)])
    _check_choices(d, [FLOOR, SIDE], choices)
    # twice the radius breaks the guarantee: some corner choice no longer captures
    big = barrier_discs.WallDiscs(**{**d.__dict__, "radii": 2 * np.asarray(d.radii)})
    assert not big.captures(_corners(big, 8)).all()


def test_a_square_against_a_wall():
    d, _ = _wall()
    assert len(d.radii) == 3 and d.min_radius > 0.01
    choices = np.concatenate([_corners(d, 5), d.sample(60, rng=2)])
    _check_choices(d, [LONG], choices)


def test_a_convex_object_in_a_right_angle_corner():
    d, _ = _hexagon()
    assert d.min_radius > 0
    choices = np.concatenate([_corners(d, 6), d.sample(100, rng=3)])
    _check_choices(d, [FLOOR, SIDE], choices)


@pytest.mark.parametrize("scene", [_corner, _wall, _hexagon])
def test_the_verifier_finds_no_escape_from_choices_in_the_discs(scene):
    """Two choices per scene (a corner of the disc product, a random one)."""
    d, obstacles = scene()
    choices = np.concatenate([_corners(d, 4)[-1:], d.sample(1, rng=5)])
    _check_choices(d, obstacles, choices, verify_some=2)


def test_wall_discs_lie_inside_the_obstacles_and_to_dict_records_them():
    d = corral.capturing_discs(UNIT, [[1.55, 1.0], [1.0, 1.55]], R, obstacles=[FLOOR, SIDE],
                               pose=CORNER_POSE)
    union = shapely.union_all([shapely.Polygon(FLOOR), shapely.Polygon(SIDE)])
    assert shapely.contains_xy(union, *d.walls.T).all()
    assert (shapely.distance(union.boundary, shapely.points(d.walls)) >= R * (1 - 1e-9)).all()
    out = json.loads(json.dumps(d.to_dict()))
    assert {"walls", "cycle", "obstacles", "pose", "shape"} <= set(out)
    assert sorted(out["cycle"]) == list(range(2 + len(d.walls)))
    X = d.full_cycle(d.centers)
    assert bool(corral.check_capture(d.shape, X, R, order="given"))


def test_bad_input_is_an_error_naming_the_argument():
    robots = [[1.55, 1.0], [1.0, 1.55]]
    with pytest.raises(InvalidParameterError, match="maximal"):
        corral.capturing_discs(UNIT, robots, R, obstacles=[FLOOR, SIDE], pose=CORNER_POSE,
                               maximal=True)
    with pytest.raises(InvalidParameterError, match="pose applies only with obstacles"):
        corral.capturing_discs(UNIT, robots, R, pose=CORNER_POSE)
    with pytest.raises(InvalidParameterError, match=r"obstacles\[0\] must be a polygon"):
        corral.capturing_discs(UNIT, robots, R, obstacles=[[[0, 0], [1, 1]]],
                               pose=CORNER_POSE)
    with pytest.raises(InvalidParameterError, match="robot 0 overlaps obstacles"):
        corral.capturing_discs(UNIT, [[0.5, -0.02], [1.5, 1.5]], R, obstacles=[FLOOR],
                               pose=CORNER_POSE)
    with pytest.raises(InfeasibleError, match="do not capture"):
        corral.capturing_discs(UNIT, robots, R, obstacles=[FLOOR], pose=CORNER_POSE)


@settings(max_examples=10, deadline=None)
@given(angle=st.floats(0, 2 * np.pi), k=st.integers(3, 7), extra=st.integers(0, 3),
       seed=st.integers(0, 2**16))
def test_random_walls_and_convex_objects(angle, k, extra, seed):
    """A random convex object beside a wall at a random angle, the robots of a
    free formation with ``extra`` more robots than the fewest, those on the
    wall's side dropped: when robots and wall capture, every sampled choice in
    the discs keeps the capture and stays off the wall."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0, 2 * np.pi, k))
    body = np.c_[0.5 * np.cos(t), 0.5 * np.sin(t)] * rng.uniform(0.6, 1.2, (k, 1))
    hull = shapely.Polygon(body).convex_hull
    if hull.area < 0.05:
        return
    shape = np.asarray(hull.exterior.coords)[:-1]
    c, s = np.cos(angle), np.sin(angle)
    Rm = np.array([[c, -s], [s, c]])
    # the wall below the object's lowest point, turned by `angle` about the origin
    low = shape[:, 1].min() - 0.04
    wall = np.array([[-4, low - 1], [4, low - 1], [4, low], [-4, low]]) @ Rm.T
    moved = corral.as_shape(shape).moved((0.0, 0.0, angle))
    fewest = corral.formation(moved, 0.05).n
    P = corral.formation(moved, 0.05, n=fewest + extra).robots
    union = shapely.Polygon(wall)
    P = P[shapely.distance(union, shapely.points(P)) > 0.1]  # room to move
    if len(P) == 0 or not corral.check_capture(moved, P, 0.05, obstacles=[wall]):
        return
    d = corral.capturing_discs(moved, P, 0.05, obstacles=[wall])
    choices = np.concatenate([d.centers[None], d.sample(30, rng=seed)])
    assert d.captures(choices).all()
    assert shapely.distance(union, shapely.points(choices.reshape(-1, 2))).min() >= 0.05 * (
        1 - 1e-9)
    for P in choices[:6]:
        assert corral.check_capture(d.shape, P, 0.05, obstacles=[wall])


# ----------------------------------------------------------------------------- the slide


def _tilted(angle):
    """The long wall and the square against it, both turned by ``angle``."""
    c, s = np.cos(angle), np.sin(angle)
    Rm = np.array([[c, -s], [s, c]])
    wall = np.asarray(LONG, float) @ Rm.T
    pose = (*(Rm @ WALL_POSE[:2]), angle)
    f = corral.formation(UNIT, R, obstacles=[wall], pose=pose)
    d = corral.capturing_discs(UNIT, f, R, obstacles=[wall], pose=pose)
    return d, wall, np.array(pose), Rm


@pytest.mark.parametrize("angle", [0.0, 0.7])
def test_a_square_slides_along_a_wall(angle):
    d, wall, start, Rm = _tilted(angle)
    goal = start + np.r_[Rm @ [2.0, 0.0], 0.0]
    plan = corral.plan_transport(UNIT, goal, R, discs=d, start=start)
    assert plan and plan.reason == "ok" and len(plan.walls) == len(d.walls)
    check = plan.validate(samples=20)
    assert check, check.detail
    # independently: robots at sampled times capture with the walls at the pose in
    # force, and stay off the wall
    union = shapely.Polygon(wall)
    for t in np.linspace(0, plan.duration, 9):
        P = plan.robots_at(t)
        A = plan.shape.moved(plan.pose_at(t))
        assert corral.check_capture(A, P, R, obstacles=[wall])
        assert shapely.distance(union, shapely.points(P)).min() >= R
    assert np.allclose(plan.set_pose(plan.steps - 1), goal)
    out = json.loads(json.dumps(plan.to_dict()))
    assert len(out["walls"]) == len(d.walls) and out["wall_cycle"] == d.cycle.tolist()


def test_a_slide_past_the_wall_end_fails_and_validate_catches_moved_walls():
    d, wall, start, _ = _tilted(0.0)
    off = corral.plan_transport(UNIT, (7.5, 0.05, 0.0), R, discs=d, start=start)
    assert not off and off.reason == "no-path" and "leave the obstacles" in off.detail
    plan = corral.plan_transport(UNIT, (1.0, 0.05, 0.0), R, discs=d, start=start)
    assert plan
    from dataclasses import replace

    lifted = replace(plan, walls=np.asarray(plan.walls) + [0.0, 0.3])  # out of the wall
    assert lifted.validate().reason == "discs-not-capturing"


def test_off_the_wall_and_out_of_a_corner_there_is_no_slide():
    d, wall, start, _ = _tilted(0.0)
    up = corral.plan_transport(UNIT, (1.0, 0.5, 0.0), R, discs=d, start=start)
    assert not up and up.reason == "no-path" and "leave the obstacles" in up.detail
    corner, _ = _corner()
    for goal in ((1.0, 0.05, 0.0), (0.05, 1.0, 0.0)):
        out = corral.plan_transport(UNIT, goal, R, discs=corner, start=CORNER_POSE)
        assert not out and out.reason == "no-path" and "leave the obstacles" in out.detail


def test_a_square_slides_along_a_corridor():
    floor = [[-3, -1], [8, -1], [8, 0], [-3, 0]]
    ceiling = [[-3, 1.1], [8, 1.1], [8, 2], [-3, 2]]
    robots = [[-0.2, 0.55], [1.2, 0.55]]
    d = corral.capturing_discs(UNIT, robots, R, obstacles=[floor, ceiling], pose=WALL_POSE)
    assert d.min_radius > 0.01 and len(d.walls) > 0
    _check_choices(d, [floor, ceiling], np.concatenate([_corners(d, 6), d.sample(40)]))
    plan = corral.plan_transport(UNIT, (1.0, 0.05, 0.0), R, discs=d, start=WALL_POSE)
    assert plan and plan.validate(samples=10)


def test_what_cannot_slide_is_an_error_naming_the_argument():
    d, wall, start, _ = _tilted(0.0)
    with pytest.raises(InvalidParameterError, match="goal must keep the start's orientation"):
        corral.plan_transport(UNIT, (1.0, 0.05, 0.3), R, discs=d, start=start)
    with pytest.raises(InvalidParameterError, match="start must be the pose"):
        corral.plan_transport(UNIT, (1.0, 0.05, 0.0), R, discs=d, start=(0.5, 0.05, 0.0))
    with pytest.raises(InvalidParameterError, match="jam_free"):
        corral.plan_transport(UNIT, (1.0, 0.05, 0.0), R, discs=d, start=start, jam_free=True)
    with pytest.raises(InvalidParameterError, match="n must match"):
        corral.plan_transport(UNIT, (1.0, 0.05, 0.0), R, discs=d, start=start, n=5)


def test_cli_discs_with_walls_and_the_slide(tmp_path):
    """``discs --obstacles --pose`` gives the discs of the cage closed by the floor
    (drawn with the obstacles and the wall discs); ``transport --slide`` slides
    that cage along the floor (validated), and refuses a goal off the floor or a
    slide without obstacles."""
    from click.testing import CliRunner
    from matplotlib.figure import Figure

    from corral.cli import cli
    from corral.plot import plot_discs

    (tmp_path / "unit.json").write_text(json.dumps(UNIT))
    (tmp_path / "floor.json").write_text(json.dumps([LONG]))
    shape, floor = str(tmp_path / "unit.json"), str(tmp_path / "floor.json")
    run = CliRunner()
    d = run.invoke(cli, ["discs", shape, "--radius", "0.1", "--obstacles", floor,
                         "--pose", "0,0.05,0", "--json"])
    assert d.exit_code == 0, d.output
    out = json.loads(d.stdout)
    assert len(out["radii"]) == 3 and len(out["walls"]) > 0 and min(out["radii"]) > 0.01
    walls = corral.capturing_discs(UNIT, np.asarray(out["robots"]), R, obstacles=[LONG],
                                   pose=(0, 0.05, 0))
    ax = plot_discs(corral.as_shape(UNIT).moved((0, 0.05, 0)), walls, ax=Figure().add_subplot())
    roles = {a.get_gid() for a in [*ax.patches, *ax.artists, *ax.collections]}
    assert {"obstacle", "wall-disc", "icd"} <= roles
    args = ["transport", shape, "--radius", "0.1", "--obstacles", floor, "--start", "0,0.05,0"]
    ok = run.invoke(cli, [*args, "--goal", "3,0.05,0", "--slide", "--json"])
    assert ok.exit_code == 0, ok.output
    plan = json.loads(ok.stdout)
    assert plan["reason"] == "ok" and len(plan["walls"]) == len(out["walls"])
    off = run.invoke(cli, [*args, "--goal", "3,1,0", "--slide"])
    assert off.exit_code == 1 and "leave the obstacles" in off.stdout
    bare = run.invoke(cli, ["transport", shape, "--radius", "0.1", "--goal", "3,0,0", "--slide"])
    assert bare.exit_code == 2 and "--slide needs --obstacles" in bare.stderr
    nopose = run.invoke(cli, ["discs", shape, "--radius", "0.1", "--pose", "1,0,0"])
    assert nopose.exit_code == 2 and "--pose applies only with --obstacles" in nopose.stderr
