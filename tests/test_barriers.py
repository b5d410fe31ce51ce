"""Walls and corners in the cage: obstacles as barriers, cross-checked by the verifier."""

import numpy as np
import pytest
import shapely

import corral
from corral import barriers
from corral.errors import InfeasibleError, InvalidParameterError

FLOOR = [[-1, -1], [3, -1], [3, 0], [-1, 0]]
SIDE = [[-1, -1], [0, -1], [0, 3], [-1, 3]]
UNIT = [[0, 0], [1, 0], [1, 1], [0, 1]]
SQ = corral.as_shape(UNIT).moved((0.05, 0.05, 0.0))  # a unit square in the corner
TWO = [[1.55, 1.0], [1.0, 1.55]]


def test_two_robots_and_a_corner_capture_a_square():
    res = corral.check_capture(SQ, TWO, 0.1, obstacles=[FLOOR, SIDE])
    assert bool(res) and "2 robots and" in res.detail
    assert not corral.check_capture(SQ, TWO, 0.1)
    v = corral.verify(SQ, TWO, 0.1, obstacles=[FLOOR, SIDE])
    assert v.status == "caged"
    free = corral.verify(SQ, TWO, 0.1)
    assert free.status == "escapes" and corral.check_path(SQ, TWO, 0.1, free.path)


def test_wall_discs_lie_inside_their_obstacles():
    for r in (0.05, 0.2):
        c = barriers.wall_discs([FLOOR, SIDE], r)
        union = shapely.union_all([shapely.Polygon(FLOOR), shapely.Polygon(SIDE)])
        assert shapely.contains_xy(union, c[:, 0], c[:, 1]).all()
        assert (shapely.distance(union.boundary, shapely.points(c)) >= r * (1 - 1e-9)).all()
        d = np.hypot(*(c[:, None] - c[None]).transpose(2, 0, 1))
        np.fill_diagonal(d, np.inf)
        assert d.min() >= 2 * r  # the capture rule's no-overlap holds for them too
    thin = [[0, 0], [5, 0], [5, 0.1], [0, 0.1]]
    assert len(barriers.wall_discs([thin], 0.1)) == 0  # too thin: takes no part


def test_a_square_in_a_corner_needs_fewer_robots_than_in_free_space():
    f = corral.formation(UNIT, 0.1, obstacles=[FLOOR, SIDE], pose=(0.05, 0.05, 0.0))
    free = corral.formation(UNIT, 0.1)
    assert f.n < free.n and f.n == 2
    union = shapely.union_all([shapely.Polygon(FLOOR), shapely.Polygon(SIDE)])
    assert (shapely.distance(union, shapely.points(f.robots)) >= 0.1).all()
    assert bool(f.capture)
    assert corral.verify(SQ, f.robots, 0.1, obstacles=[FLOOR, SIDE]).status == "caged"
    wall = [[-3, -1], [4, -1], [4, 0], [-3, 0]]
    g = corral.formation(UNIT, 0.1, obstacles=[wall], pose=(0.0, 0.05, 0.0))
    assert 2 < g.n < free.n


@pytest.mark.parametrize("trials", [10])
def test_captured_with_walls_is_never_an_escape(trials):
    """Random convex objects near a wall or in a corner, robots of the formation
    against the walls jittered: every 'captured' of the rule with obstacles is
    checked by the verifier (no escape may exist)."""
    rng = np.random.default_rng(3)
    checked = placed = 0
    for trial in range(trials):
        k = rng.integers(3, 7)
        a = np.sort(rng.uniform(0, 2 * np.pi, k))
        body = np.c_[0.5 * np.cos(a), 0.5 * np.sin(a)] * rng.uniform(0.6, 1.2, (k, 1))
        hull = shapely.Polygon(body).convex_hull
        if hull.area < 0.05:
            continue
        obstacles = [FLOOR] if trial % 2 else [FLOOR, SIDE]
        x0, y0, _, _ = hull.bounds
        shape = corral.as_shape(np.asarray(hull.exterior.coords)[:-1] - [x0, y0])
        pose = (0.5 if trial % 2 else 0.03 + 0.05 * rng.uniform(), 0.03 + 0.05 * rng.uniform(),
                0.0)
        try:
            f = corral.formation(shape, 0.05, obstacles=obstacles, pose=pose)
        except InfeasibleError:  # the rule with walls is conservative: it may find none
            continue
        placed += 1
        moved = shape.moved(pose)
        for jitter in (0.0, 0.01, 0.02):
            P = f.robots + rng.normal(0, jitter, f.robots.shape)
            try:
                res = corral.check_capture(moved, P, 0.05, obstacles=obstacles)
            except InvalidParameterError:
                continue  # a jittered robot overlaps the object or a wall
            if res:
                v = corral.verify(moved, P, 0.05, obstacles=obstacles, max_slices=800)
                assert v.status != "escapes", (trial, v.detail)
                checked += 1
    assert checked >= trials // 2 and placed >= trials // 2


def test_an_escape_among_obstacles_is_checked_on_the_polygons():
    # a corridor open on the right; robots only on the left: the square slides out
    top = [[-2, 1.2], [6, 1.2], [6, 2], [-2, 2]]
    bottom = [[-2, -1], [6, -1], [6, -0.2], [-2, -0.2]]
    back = [[-2, -1], [-1, -1], [-1, 2], [-2, 2]]
    sq = corral.as_shape(UNIT)
    v = corral.verify(sq, [[-0.5, 0.5]], 0.1, obstacles=[top, bottom, back])
    assert v.status == "escapes"
    union = shapely.union_all([shapely.Polygon(o) for o in (top, bottom, back)])
    for a, b in zip(v.path[:-1], v.path[1:]):
        for s in np.linspace(0, 1, 20):
            moved = sq.moved(a + s * (b - a)).geometry
            assert shapely.intersection(moved, union).area < 1e-9
    closed = corral.verify(sq, [[1.5, 0.5]], 0.1, obstacles=[top, bottom, back])
    assert closed.status == "caged"


def test_bad_scenes_are_errors():
    with pytest.raises(InvalidParameterError, match="robot 0 overlaps obstacles"):
        corral.check_capture(SQ, [[0.5, -0.05], [1.5, 1.5]], 0.1, obstacles=[FLOOR])
    with pytest.raises(InvalidParameterError, match="the object overlaps obstacles"):
        corral.check_capture(corral.as_shape(UNIT).moved((0, -0.5, 0)), TWO, 0.1,
                             obstacles=[FLOOR])
    with pytest.raises(InvalidParameterError, match="obstacles\\[0\\] must be a polygon"):
        corral.check_capture(SQ, TWO, 0.1, obstacles=[[[0, 0], [1, 1]]])
    with pytest.raises(InvalidParameterError, match="pose applies only with obstacles"):
        corral.formation(UNIT, 0.1, pose=(1, 0, 0))


def test_cli_with_obstacles(tmp_path):
    import json

    from click.testing import CliRunner

    from corral.cli import cli

    (tmp_path / "unit.json").write_text(json.dumps(UNIT))
    (tmp_path / "sq.json").write_text(json.dumps(SQ.exterior.tolist()))
    (tmp_path / "corner.json").write_text(json.dumps({"obstacles": [FLOOR, SIDE]}))
    run = CliRunner()
    f = run.invoke(cli, ["formation", str(tmp_path / "unit.json"), "--radius", "0.1",
                         "--obstacles", str(tmp_path / "corner.json"), "--pose", "0.05,0.05,0",
                         "--json"])
    assert f.exit_code == 0, f.output
    robots = json.loads(f.stdout)["robots"]
    assert len(robots) == 2
    (tmp_path / "robots.json").write_text(json.dumps(robots))
    args = [str(tmp_path / "sq.json"), "--robots", str(tmp_path / "robots.json"), "--radius",
            "0.1"]
    assert run.invoke(cli, ["check", *args, "--obstacles", str(tmp_path / "corner.json")]
                      ).exit_code == 0
    assert run.invoke(cli, ["check", *args]).exit_code == 1
    v = run.invoke(cli, ["verify", *args, "--obstacles", str(tmp_path / "corner.json")])
    assert v.exit_code == 0 and "caged" in v.stdout
    bad = run.invoke(cli, ["formation", str(tmp_path / "unit.json"), "--radius", "0.1",
                           "--pose", "1,0,0"])
    assert bad.exit_code == 2 and "pose applies only with obstacles" in bad.stderr


@pytest.mark.parametrize("pose", [(0.0, 0.0, 0.0), (0.3, 5.0, 0.7)])
def test_formation_against_a_wall_for_a_nonconvex_object(pose):
    """The horse's default subset is resolved as the capture condition does
    (its hull), placed at the pose: the formation closes the cage with the
    wall, and the capture condition with the wall holds for it."""
    horse = corral.examples.horse()
    y = float(horse.moved(pose).exterior[:, 1].min()) - 0.01
    wall = [[[-20, y - 2], [20, y - 2], [20, y], [-20, y]]]
    f = corral.formation(horse, 0.03, obstacles=wall, pose=pose)
    assert f.n >= 1
    placed = horse.moved(pose)
    assert corral.check_capture(placed, f.robots, 0.03, obstacles=wall)


def _glyph_on_a_floor(char: str):
    """The glyph scaled to a bounding-box diagonal of 2, resting 0.005 above a long floor."""
    g = corral.examples.glyph(char)
    x0, y0, x1, y1 = g.bounds
    k = 2.0 / np.hypot(x1 - x0, y1 - y0)
    shape = corral.as_shape((g.exterior - [(x0 + x1) / 2, (y0 + y1) / 2]) * k)
    y = shape.bounds[1] - 0.005
    return shape, [[[-10, y - 2], [10, y - 2], [10, y], [-10, y]]]


def test_no_closing_placement_is_an_error_naming_the_robots_tried():
    """A thin bar in a cavity of a block whose only way out is a channel
    narrower than a robot (2r) but wider than the bar: no robot fits near the
    bar, the bar can leave through the channel, so no placement closes the
    cage (the error says so, not that a robot count could not be placed)."""
    bar = np.array([[-0.5, -0.025], [0.5, -0.025], [0.5, 0.025], [-0.5, 0.025]])
    cavity = shapely.Polygon(bar).buffer(0.03, join_style="mitre")
    block = shapely.box(-5, -5, 5, 5).difference(cavity.union(shapely.box(0.4, 0, 0.5, 6)))
    with pytest.raises(InfeasibleError, match=r"closes the cage with the walls \(tried \d+ to"):
        corral.formation(bar, 0.1, obstacles=[np.asarray(block.exterior.coords)[:-1]])


@pytest.mark.parametrize("char, obstacles", [("C", "floor"), ("J", "floor"), ("C", "corner")])
def test_robots_close_the_cage_where_the_wall_cuts_the_free_formation(char, obstacles):
    """Glyphs whose free-space formation loses robots to the walls and whose
    remaining robots stand too far from them (before the robots followed the
    curves past the walls: no placement at all).  The placement closes the
    cage with the walls, its robots clear the object and the obstacles."""
    shape, floor = _glyph_on_a_floor(char)
    r = 0.12 if char == "C" else 0.06
    walls = floor
    if obstacles == "corner":
        x = shape.bounds[0] - 0.005
        walls = floor + [[[x - 2, -10], [x, -10], [x, 10], [x - 2, 10]]]
    f = corral.formation(shape, r, obstacles=walls)
    res = corral.check_capture(shape, f.robots, r, obstacles=walls)
    assert res and res.reason == "captured"
    union = shapely.union_all([shapely.Polygon(w) for w in walls])
    assert (shapely.distance(union, shapely.points(f.robots)) >= r).all()
    assert (shapely.distance(shape.geometry, shapely.points(f.robots)) >= r).all()
    assert f.n <= corral.formation(shape, r).n + 1


def test_a_glyph_on_a_floor_needs_fewer_robots():
    shape, floor = _glyph_on_a_floor("S")
    f = corral.formation(shape, 0.06, obstacles=floor)
    assert f.n < corral.formation(shape, 0.06).n
    assert corral.check_capture(shape, f.robots, 0.06, obstacles=floor)
    wall = shapely.Polygon(floor[0])
    assert (shapely.distance(wall, shapely.points(f.robots)) >= 0.06).all()
    assert (shapely.distance(shape.geometry, shapely.points(f.robots)) >= 0.06).all()


def test_a_glyph_on_a_floor_is_proven_by_the_verifier():
    shape, floor = _glyph_on_a_floor("S")
    f = corral.formation(shape, 0.12, obstacles=floor)
    assert corral.verify(shape, f.robots, 0.12, obstacles=floor).status == "caged"
