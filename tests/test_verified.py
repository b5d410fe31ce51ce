"""Fewer robots proven by the verifier; the escape threshold of a scaled formation."""

import math

import numpy as np
import pytest
import shapely

import corral
from corral import examples
from corral.errors import InvalidParameterError
from corral.verified import MAX_WORK, escape_threshold, verified_formation, work

R = 0.1


@pytest.fixture(scope="module")
def cases():
    shapes = {"u": examples.u_shape(3.0, 2.0, 0.6), "l": examples.l_shape(3.0, 3.0, 1.0),
              "T": examples.glyph("T"), "square": examples.rectangle(1.0, 1.0)}
    return {name: (s, verified_formation(s, R)) for name, s in shapes.items()}


def test_verified_formations_are_proven_by_an_independent_verify(cases):
    for name, (shape, f) in cases.items():
        assert bool(f), name
        if f.proof == "verify":
            # a second, independent run of the verifier (another resolution) agrees
            v = corral.verify(shape, f.robots, R, resolution=48)
            assert v.status == "caged", (name, v.reason, v.detail)
            assert f.verdict.status == "caged"
        else:
            assert f.proof == "capture-condition" and bool(f.capture)


def test_verified_robots_clear_the_object_and_each_other(cases):
    for name, (shape, f) in cases.items():
        P = np.asarray(f.robots)
        d = shapely.distance(shape.geometry, shapely.points(P))
        assert (d > R).all(), name
        gaps = np.hypot(*(P[:, None] - P[None]).transpose(2, 0, 1))
        np.fill_diagonal(gaps, np.inf)
        assert gaps.min() >= 2 * R, name


def test_fewer_robots_than_the_condition_where_the_verifier_proves_them(cases):
    fewest = {name: corral.formation(s, R).n for name, (s, _) in cases.items()}
    got = {name: f.n for name, (_, f) in cases.items()}
    assert fewest["u"] == 6 and got["u"] == 2  # within the default budget
    assert got["l"] < fewest["l"] and got["T"] < fewest["T"]
    assert all(got[k] <= fewest[k] for k in got)
    u = cases["u"][1]
    assert u.strategy == "verified" and not u.capture  # the condition alone rejects it


def test_more_work_proves_fewer_robots_around_the_u(cases):
    """A budget of 300 cuts the U's search at four robots; the default budget
    finds two, one in the notch and one under the bar, within it."""
    shape, f = cases["u"]
    less = verified_formation(shape, R, max_work=300.0)
    assert less.n == 4 and less.proof == "verify" and less.search.cut
    assert less.search.work <= 300.0
    assert f.n == 2 and f.proof == "verify" and not f.search.cut
    assert f.search.work <= MAX_WORK
    assert corral.verify(shape, f.robots, R, resolution=48).status == "caged"


@pytest.mark.parametrize("max_work, max_candidates", [(0.0, 40), (120.0, 40), (MAX_WORK, 3)])
def test_the_search_stays_within_its_budget(max_work, max_candidates):
    """Work and calls never exceed the budget; what comes back is still proven."""
    shape = examples.glyph("T")
    f = verified_formation(shape, R, max_work=max_work, max_candidates=max_candidates)
    assert f.search.work <= max_work and f.search.calls <= max_candidates
    assert f.search.max_work == max_work and bool(f)
    if f.proof == "verify":
        assert f.verdict.status == "caged"
        assert corral.verify(shape, f.robots, R, resolution=48).status == "caged"
    else:
        assert f.n == corral.formation(shape, R).n and bool(f.capture)
    if max_work == 0:  # no call fits: the fewest formation, and the record says so
        assert f.search.calls == 0 and f.search.cut and f.proof == "capture-condition"
        assert "budget ran out" in f.search.detail


def test_the_same_input_gives_the_same_formation():
    """Bounded by counts, not by time: two runs agree exactly."""
    shape = examples.glyph("K")
    a, b = (verified_formation(shape, 0.06) for _ in range(2))
    assert a.n == b.n and np.array_equal(a.robots, b.robots) and a.proof == b.proof
    assert a.search == b.search and a.verdict.slices == b.verdict.slices


def test_work_counts_slices_weighted_by_robots_and_vertices():
    assert work(2, 0, 100) == 132  # the first round is charged twice (its windows)
    assert work(2, 256, 100) == 2 * 132  # 512 robot-vertex pairs: one more unit per slice
    assert work(5, 1000, 0) == 0 and work(3, 10, 1) == pytest.approx(1 + 30 / 512)
    with pytest.raises(InvalidParameterError, match="max_work"):
        verified_formation(examples.glyph("T"), R, max_work=-1)


def test_verified_through_formation_and_to_dict(cases):
    shape = cases["T"][0]
    f = corral.formation(shape, R, strategy="verified")
    assert f.n == cases["T"][1].n and np.allclose(f.robots, cases["T"][1].robots)
    d = f.to_dict()
    assert d["proof"] == "verify" and d["verdict"]["status"] == "caged"
    assert "path" not in d["verdict"]
    assert d["search"]["calls"] == f.search.calls and isinstance(d["search"]["cut"], bool)
    plain = corral.formation(shape, R).to_dict()
    assert plain["proof"] == "capture-condition" and plain["verdict"] is None
    assert plain["search"] is None
    with pytest.raises(InvalidParameterError, match="n does not apply"):
        corral.formation(shape, R, strategy="verified", n=3)


def test_escape_threshold_of_a_square_in_a_ring_of_points():
    """Hand-computed: 8 point robots on a circle of radius s around a unit square
    satisfy the condition while the chord 2 s sin(pi/8) < 1."""
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    ring = np.c_[np.cos(a), np.sin(a)]
    square = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    t = escape_threshold(square, ring, 0.0, max_slices=800)
    s_star = 1 / (2 * math.sin(math.pi / 8))
    assert t.condition == pytest.approx(s_star, rel=1e-4)
    assert t.condition <= s_star <= t.condition_fails
    # certified ends: caged at t.caged (a proof), an escape at t.escapes (a checked path)
    assert t.caged >= t.condition and t.ratio >= 1
    assert s_star <= t.escapes <= 1.05 * s_star
    escaped = [s for s, v in t.verdicts if v == "escapes"]
    assert min(escaped) == t.escapes
    v = corral.verify(square, s_star * 1.03 * ring, 0.0)
    assert v.status == "escapes" and corral.check_path(square, s_star * 1.03 * ring, 0.0, v.path)


def test_escape_threshold_of_a_nonconvex_object_goes_beyond_the_condition():
    """A T's fewest formation: the verifier proves the cage at larger scales than
    the condition admits (the condition only sees the convex subset)."""
    T = examples.glyph("T")
    f = corral.formation(T, R)
    t = escape_threshold(T, f.robots, R, rel_tol=0.05, max_slices=300, max_steps=6)
    assert t.condition >= 1 and t.caged_by == "verify"
    assert t.ratio > 1.2 and t.caged < t.escapes
    scaled = t.center + t.caged * (f.robots - t.center)
    assert corral.verify(T, scaled, R, resolution=48).status == "caged"
    assert not corral.check_capture(T, scaled, R)
    out = t.center + t.escapes * (f.robots - t.center)
    v = corral.verify(T, out, R)
    assert v.status == "escapes" and corral.check_path(T, out, R, v.path)
    assert t.to_dict()["caged_by"] == "verify" and t.reason in ("bracketed", "unknown", "steps")


def test_escape_threshold_checks_its_arguments():
    with pytest.raises(InvalidParameterError, match="rel_tol"):
        escape_threshold([[0, 0], [1, 0], [0, 1]], [[2, 2], [-1, 2], [0, -1]], 0.1, rel_tol=0)
    with pytest.raises(InvalidParameterError, match="center"):
        escape_threshold([[0, 0], [1, 0], [0, 1]], [[2, 2], [-1, 2], [0, -1]], 0.1,
                         center=[np.nan, 0])


def _l_in_a_corner():
    floor = [[-3, -3], [5, -3], [5, -0.02], [-3, -0.02]]
    side = [[-3, -3], [-0.02, -3], [-0.02, 5], [-3, 5]]
    return corral.examples.l_shape(), [floor, side]


def test_verified_among_walls_is_proven_again_and_uses_fewer_robots():
    """The L bracket in a corner: one robot in its notch, proven among the walls;
    an independent verify (more slices, every wall disc) agrees, and the robot
    clears the object and both walls."""
    L, walls = _l_in_a_corner()
    cond = corral.formation(L, 0.1, obstacles=walls)
    f = corral.formation(L, 0.1, obstacles=walls, strategy="verified")
    assert cond.n == 2 and f.n == 1 and f.proof == "verify"
    assert f.verdict.status == "caged" and f.search.work <= MAX_WORK
    again = corral.verify(L, f.robots, 0.1, obstacles=walls, max_slices=3000)
    assert again.status == "caged"
    union = shapely.union_all([shapely.Polygon(w) for w in walls])
    assert (shapely.distance(union, shapely.points(f.robots)) >= 0.1).all()
    assert (shapely.distance(L.geometry, shapely.points(f.robots)) >= 0.1).all()
    # without the side wall the same robot does not cage it: the bracket slides away
    assert corral.verify(L, f.robots, 0.1, obstacles=walls[:1]).status == "escapes"


@pytest.mark.parametrize("char, corner", [("K", True), ("K", False), ("A", True)])
def test_verified_among_walls_never_returns_an_unproven_placement(char, corner):
    """Glyphs on a floor (and in a corner): whatever the search returns is
    caged among the walls by an independent verify with a larger budget, or
    rests on the capture condition with the walls."""
    g = corral.examples.glyph(char)
    x0, y0, x1, y1 = g.bounds
    k = 2.0 / np.hypot(x1 - x0, y1 - y0)
    shape = corral.as_shape((g.exterior - [(x0 + x1) / 2, (y0 + y1) / 2]) * k)
    x0, y0, _, _ = shape.bounds
    walls = [[[-10, y0 - 2.005], [10, y0 - 2.005], [10, y0 - 0.005], [-10, y0 - 0.005]]]
    if corner:
        walls.append([[x0 - 2.005, y0 - 2.005], [x0 - 0.005, y0 - 2.005], [x0 - 0.005, 10],
                      [x0 - 2.005, 10]])
    f = corral.formation(shape, 0.12, obstacles=walls, strategy="verified")
    cond = corral.formation(shape, 0.12, obstacles=walls)
    assert f.n <= cond.n
    if f.proof == "verify":
        assert corral.verify(shape, f.robots, 0.12, obstacles=walls,
                             max_slices=3000).status == "caged"
    else:
        assert f.n == cond.n
        assert corral.check_capture(shape, f.robots, 0.12, obstacles=walls)
