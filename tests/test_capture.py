import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from corral import InvalidParameterError, check_capture, check_capture_batch, width
from corral.capture import REASONS, reason_codes
from helpers import SQUARE
from helpers import make_ring as ring


def disc_polygon(rho, m=64):
    return ring(m, rho)


# ------------------------------------------------------------------ hand-made cases


def test_square_in_octagon_ring_captured_with_exact_margins():
    res = check_capture(SQUARE, ring(8, 0.9, (0.5, 0.5)), radius=0.1)
    assert res and res.captured and res.reason == "captured"
    gap = 2 * 0.9 * np.sin(np.pi / 8)
    np.testing.assert_allclose(res.gaps, gap, rtol=1e-12)
    np.testing.assert_allclose(res.margins, 1.0 + 0.2 - gap, rtol=1e-12)
    assert res.width == pytest.approx(1.0)


def test_either_orientation():
    P = ring(8, 0.9, (0.5, 0.5))
    assert check_capture(SQUARE, P[::-1], radius=0.1)


def test_too_few_robots():
    res = check_capture(SQUARE, [[-1, 0], [2, 0]], radius=0.1)
    assert not res and res.reason == "too-few-robots"
    assert "2 robots" in res.detail


def test_not_simple_bow_tie():
    P = [[-0.5, -0.5], [1.5, 1.5], [1.5, -0.5], [-0.5, 1.5]]
    res = check_capture(SQUARE, P, radius=0.0, order="given")
    assert res.reason == "not-simple"
    # in convex position: auto order judges the square cycle (its sides of 2 are too wide)
    res = check_capture(SQUARE, P, radius=0.0)
    assert res.reason == "gap-too-wide"
    assert sorted(res.cycle.tolist()) == [0, 1, 2, 3]
    assert res.gaps.tolist() == [2.0, 2.0, 2.0, 2.0]


def test_coincident_robots_not_simple():
    P = [[-0.5, -0.5], [1.5, -0.5], [1.5, -0.5], [1.5, 1.5], [-0.5, 1.5]]
    assert check_capture(SQUARE, P, 0.0).reason == "not-simple"


def test_reflex_cycle_is_not_claimed():
    # a dent at robot 2: simple but not convex -> corral does not claim capture
    P = [[-0.3, -0.3], [1.3, -0.3], [1.1, 0.5], [1.3, 1.3], [-0.3, 1.3]]
    res = check_capture(SQUARE, P, radius=0.0)
    assert res.reason == "not-convex" and res.index == 2


def test_robot_overlapping_object():
    P = ring(8, 0.9, (0.5, 0.5))
    P[3] = [0.5, 0.5]
    res = check_capture(SQUARE, P, radius=0.0)
    assert res.reason == "robot-overlaps-object" and res.index == 3


def test_disc_overlapping_object():
    P = ring(8, 0.75, (0.5, 0.5))  # corners of the square at 0.707 from center
    res = check_capture(SQUARE, P, radius=0.1)
    assert res.reason == "robot-overlaps-object"


def test_touching_is_allowed():
    # robots touching the square's sides exactly (distance == r)
    r = 0.2
    P = np.array([[0.5, -r], [1 + r, 0.5], [0.5, 1 + r], [-r, 0.5]])
    res = check_capture(SQUARE, P, radius=r)
    assert res.reason == "captured", res.detail
    # gaps are sqrt(2) * 0.7 = 0.99 < W + 2r = 1.4


def test_gap_too_wide_names_the_gap():
    P = ring(8, 0.9, (0.5, 0.5))
    P = np.delete(P, 5, axis=0)  # merge gaps 4 and 5
    res = check_capture(SQUARE, P, radius=0.1)
    assert res.reason == "gap-too-wide" and res.index == 4
    assert "gap 4 (robots 4 -> 5)" in res.detail
    assert res.worst == 4 and res.margins[4] < 0


def test_gap_equal_to_bound_is_not_captured():
    # a square of robots exactly W + 2r apart: strict inequality fails
    r = 0.25
    g = 1.0 + 2 * r
    P = np.array([[0, 0], [g, 0], [g, g], [0, g]]) + 0.5 - g / 2
    res = check_capture(SQUARE, P, radius=r)
    assert res.reason in ("gap-too-wide", "robot-overlaps-object")
    P2 = P * (1 - 1e-7) + 0.5 * 1e-7  # strictly smaller, but robots overlap corners?
    res2 = check_capture(SQUARE, P2, radius=r)
    assert not res2 or res2.gaps.max() < 1.0 + 2 * r


def test_far_away_triangle_does_not_surround():
    P = [[10, 10], [10.5, 10], [10.2, 10.4]]
    res = check_capture(SQUARE, P, radius=0.0)
    assert res.reason == "not-surrounding"


def test_object_pokes_beyond_a_robot():
    # thin long object through a ring whose line meets it outside a gap
    obj = np.array([[-2.0, -0.3], [2.0, -0.3], [2.0, 0.3], [-2.0, 0.3]])  # W = 0.6
    P = np.array([[0.5, 0.4], [0.85, 0.95], [0.15, 0.95]])  # gaps < W + 2r = 0.8
    res = check_capture(obj, P, radius=0.1)
    assert res.reason == "not-surrounding", res.detail


def test_straddled_gaps_inner_side_captured():
    # a disc of diameter 1.1 in a 1.0 x 0.6 rectangle of robots: it pokes out of all gaps
    obj = disc_polygon(0.55)
    P = np.array([[-0.5, -0.3], [0.5, -0.3], [0.5, 0.3], [-0.5, 0.3]])
    res = check_capture(obj, P, radius=0.0)
    assert res.reason == "captured", res.detail


def test_straddled_gap_object_mostly_outside_is_rejected():
    obj = disc_polygon(0.55)
    P = np.array([[-0.5, 0.3], [0.5, 0.3], [0.5, 1.3], [-0.5, 1.3]])
    res = check_capture(obj, P, radius=0.0)
    assert res.reason == "not-surrounding" and res.index == 0


def test_straddled_gap_with_discs():
    obj = disc_polygon(0.5)
    r = 0.05
    # the grown disc (0.55) pokes through the gaps between robot centers
    P = np.array([[-0.5, -0.3], [0.5, -0.3], [0.5, 0.3], [-0.5, 0.3]])
    assert check_capture(obj, P, radius=r).reason == "captured"
    assert check_capture(obj, P + [0, 0.6], radius=r).reason == "not-surrounding"


def test_nonconvex_without_subset_needs_one_or_uses_default():
    L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    B = [[0, 0], [3, 0], [3, 1], [0, 1]]
    P = ring(12, 2.5, (1.0, 1.0))
    res = check_capture(L, P, radius=0.0, subset=B)
    assert res.width == pytest.approx(1.0)
    # no subset: the shape's default subset (computed once, shared with every other step)
    from corral import convex_hull, default_subset

    best = default_subset(L)
    res = check_capture(L, P, radius=0.0)
    np.testing.assert_array_equal(res.subset, convex_hull(best.polygon))
    assert res.width == pytest.approx(best.width, rel=1e-12)
    assert res.width > 1.4  # wider than the partition's 1 x 3 bar
    assert default_subset(L) is best


def test_subset_must_be_convex_and_inside():
    L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    P = ring(12, 2.5, (1.0, 1.0))
    with pytest.raises(InvalidParameterError, match="inside the object"):
        check_capture(L, P, 0.0, subset=[[0, 0], [3, 0], [3, 3], [0, 3]])
    with pytest.raises(InvalidParameterError, match="must be convex"):
        check_capture(L, P, 0.0, subset=L)


@pytest.mark.parametrize(
    "robots, radius, match",
    [
        ([[0, 0], [1, 0], [np.nan, 1]], 0.0, "not finite"),
        ([0, 1, 2], 0.0, r"shape \(n, 2\)"),
        ([[0, 0], [1, 0], [1, 1]], -1.0, "radius must be a finite number >= 0"),
        ([[0, 0], [1, 0], [1, 1]], "x", "radius must be a number"),
    ],
)
def test_bad_parameters(robots, radius, match):
    with pytest.raises(InvalidParameterError, match=match):
        check_capture(SQUARE, robots, radius)


def test_to_dict_is_json_ready():
    import json

    d = check_capture(SQUARE, ring(8, 0.9, (0.5, 0.5)), radius=0.1).to_dict()
    json.dumps(d)
    assert d["captured"] is True and len(d["gaps"]) == 8


# ------------------------------------------------------------------ random rings


def random_convex(rng, m):
    a = np.sort(rng.uniform(0, 2 * np.pi, m))
    rad = rng.uniform(0.5, 1.5, 2)
    pts = np.c_[rad[0] * np.cos(a), rad[1] * np.sin(a)]
    rot = rng.uniform(0, np.pi)
    c, s = np.cos(rot), np.sin(rot)
    from corral import convex_hull

    return convex_hull(pts @ np.array([[c, s], [-s, c]]))


@settings(max_examples=150, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_rings_around_convex_captured_iff_gaps_below_bound(seed):
    rng = np.random.default_rng(seed)
    B = random_convex(rng, int(rng.integers(3, 12)))
    assume(len(B) >= 3)
    r = float(rng.choice([0.0, rng.uniform(0, 0.3)]))
    rho = float(np.hypot(*B.T).max())
    n = int(rng.integers(3, 24))
    # ring far enough that every gap line misses B grown by r
    R = (rho + r) / np.cos(np.pi / n) * rng.uniform(1.01, 1.5)
    phase = rng.uniform(0, 2 * np.pi)
    a = phase + np.linspace(0, 2 * np.pi, n, endpoint=False)
    a = a + rng.uniform(-0.2, 0.2, n) * (2 * np.pi / n) * 0.3
    P = R * np.c_[np.cos(a), np.sin(a)]
    # keep the jittered ring's lines clear of B_r
    d = np.roll(P, -1, 0) - P
    nrm = np.c_[-d[:, 1], d[:, 0]] / np.hypot(*d.T)[:, None]
    assume(((P * nrm).sum(1) < -(rho + r) * 1.001).all())
    W = width(B).value
    gaps = np.hypot(*d.T)
    assume(abs(gaps.max() - (W + 2 * r)) > 1e-6 * (W + 2 * r))
    pair = np.hypot(*(P[:, None] - P[None]).transpose(2, 0, 1)) + np.eye(n) * 1e9
    assume(pair.min() > 2 * r * (1 + 1e-6))  # robots are discs: they cannot overlap
    res = check_capture(B, P, r)
    assert bool(res) == (gaps.max() < W + 2 * r), res.detail


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_verdict_invariant_under_rigid_motion_and_scale(seed):
    rng = np.random.default_rng(seed)
    B = random_convex(rng, 7)
    n = int(rng.integers(4, 12))
    P = ring(n, rng.uniform(0.9, 2.5), rng.uniform(-0.3, 0.3, 2), rng.uniform(0, 6))
    r = rng.uniform(0, 0.3)
    res = check_capture(B, P, r)
    assume(np.abs(res.margins).min() > 1e-6)
    th, t, s = rng.uniform(0, 2 * np.pi), rng.uniform(-1e6, 1e6, 2), 2.0 ** rng.integers(-20, 20)
    R = np.array([[np.cos(th), -np.sin(th)], [np.sin(th), np.cos(th)]])
    res2 = check_capture((B @ R.T) * s + t, (P @ R.T) * s + t, r * s)
    assert res2.reason == res.reason


def test_batch_matches_single():
    rng = np.random.default_rng(1)
    B = random_convex(rng, 6)
    Ps = []
    for _ in range(120):
        n = 8
        P = ring(n, rng.uniform(0.8, 2.2), rng.uniform(-0.5, 0.5, 2), rng.uniform(0, 6))
        P += rng.normal(scale=0.05, size=P.shape)
        if rng.uniform() < 0.2:
            P = P[rng.permutation(n)]
        Ps.append(P)
    Ps = np.array(Ps)
    r = 0.1
    batch = check_capture_batch(B, Ps, r)
    single = np.array([bool(check_capture(B, P, r)) for P in Ps])
    np.testing.assert_array_equal(batch, single)
    codes = reason_codes(B, Ps, r)
    assert set(REASONS[c] for c in codes) > {"captured"}
    # chunking does not change verdicts
    np.testing.assert_array_equal(check_capture_batch(B, Ps, r, chunk=7), batch)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_chords_of_grown_object_match_shapely(seed):
    """The exact chord of B + D(r) on a line against a finely buffered polygon."""
    import shapely

    from corral.capture import _chords

    rng = np.random.default_rng(seed)
    B = random_convex(rng, int(rng.integers(3, 9)))
    r = float(rng.choice([0.0, rng.uniform(0.01, 0.5)]))
    p = rng.uniform(-2, 2, 2)
    ang = rng.uniform(0, 2 * np.pi)
    d = np.array([np.cos(ang), np.sin(ang)])
    nu = np.array([-d[1], d[0]])
    t0, t1, h = _chords(B, r, p[None], d[None], nu[None])
    grown = shapely.Polygon(B).buffer(r, quad_segs=512) if r > 0 else shapely.Polygon(B)
    line = shapely.LineString([p - 50 * d, p + 50 * d])
    inter = grown.intersection(line)
    if inter.is_empty:
        assert np.isnan(t0[0]) or t1[0] - t0[0] < 1e-3
        return
    c = shapely.get_coordinates(inter)
    t = (c - p) @ d
    assert t0[0] == pytest.approx(t.min(), abs=2e-4 * (1 + r))
    assert t1[0] == pytest.approx(t.max(), abs=2e-4 * (1 + r))
    # the buffer is inscribed in B_r: our exact chord contains shapely's
    assert t0[0] <= t.min() + 1e-12 and t1[0] >= t.max() - 1e-12


@pytest.mark.parametrize("r", [1e-300, 1e-200, 1e-100, 1e-12, 1e-8])
def test_tiny_radii_agree_with_point_robots(r):
    obj = disc_polygon(0.55)
    P = np.array([[-0.5, -0.3], [0.5, -0.3], [0.5, 0.3], [-0.5, 0.3]])
    assert check_capture(obj, P, radius=0.0).reason == "captured"
    assert check_capture(obj, P, radius=r).reason == "captured"
    assert check_capture(obj, P + [0, 0.6], radius=r).reason == "not-surrounding"


def test_far_from_origin():
    obj = disc_polygon(0.55) + 1e9
    P = np.array([[-0.5, -0.3], [0.5, -0.3], [0.5, 0.3], [-0.5, 0.3]]) + 1e9
    assert check_capture(obj, P, radius=1e-3).reason == "captured"
    assert check_capture(obj, P + [0, 0.6], radius=1e-3).reason == "not-surrounding"


def test_robots_overlapping_each_other():
    P = ring(8, 0.9, (0.5, 0.5))
    P = np.insert(P, 3, P[3] + [0.05, 0.05], axis=0)
    res = check_capture(SQUARE, P, radius=0.1)
    assert res.reason == "robots-overlap" and res.index in (3, 4)
    # touching robots are fine
    a = np.linspace(0, 2 * np.pi, 40, endpoint=False)
    R = 0.2 / (2 * np.sin(np.pi / 40))  # consecutive centers exactly 2r apart
    P = 0.5 + R * np.c_[np.cos(a), np.sin(a)]
    assert check_capture(SQUARE, P, radius=0.1).reason == "captured"


def test_robots_overlap_many_robots_kdtree_path():
    a = np.linspace(0, 2 * np.pi, 100, endpoint=False)
    P = 0.5 + 1.2 * np.c_[np.cos(a), np.sin(a)]  # spacing 0.075
    assert check_capture(SQUARE, P, radius=0.03).reason == "captured"
    assert check_capture(SQUARE, P, radius=0.04).reason == "robots-overlap"


def test_reflex_cycle_captured_by_its_hull_robots():
    # a ring of 12 robots around the square with one pushed inward: the 11
    # hull robots still capture (gaps 2 * 0.9 * sin(pi / 6) * 2 < 1.2 where skipped)
    P = ring(12, 0.95, (0.5, 0.5))
    P[4] = 0.5 + 0.85 * (P[4] - 0.5)  # inward, off the hull, still outside the square
    res = check_capture(SQUARE, P, radius=0.1)
    assert res.reason == "captured", res.detail
    assert 4 not in res.cycle and len(res.cycle) == 11
    assert "convex hull" in res.detail
    assert check_capture_batch(SQUARE, P[None], radius=0.1)[0]
    # 8 robots: skipping the pushed one leaves a hull gap of 1.34 > W + 2r = 1.2
    Q = ring(8, 0.95, (0.5, 0.5))
    Q[4] = 0.5 + (0.64 / 0.95) * (Q[4] - 0.5)  # off the hull, clear of the square
    res = check_capture(SQUARE, Q, radius=0.1)
    assert res.reason == "not-convex"
    assert not check_capture_batch(SQUARE, Q[None], radius=0.1)[0]


def test_hull_robots_do_not_excuse_overlapping_robots():
    P = ring(12, 0.95, (0.5, 0.5))
    P[4] = P[5] + [0.0, 0.05]  # inward-ish and overlapping robot 5
    P[4] = 0.5 + 0.9 * (P[4] - 0.5)
    res = check_capture(SQUARE, P, radius=0.1)
    assert not res


@settings(max_examples=30, deadline=None)
@given(st.floats(0.01, 0.45))
def test_an_erosion_is_a_convex_subset_delta_inside(frac):
    """``erosion`` skips the subset checks for the eroded polygon: it must be
    convex, inside ``B`` by ``delta``, and the same polygon ``eroded_subsets``
    gives; a ``B`` that is no subset of the object is still refused."""
    import shapely

    from corral import examples
    from corral.capture import eroded_subsets, erosion, resolve_subset
    from corral.shapes import as_shape

    A = as_shape(examples.l_shape())
    B = resolve_subset(A, None)
    W = float(width(B).value)
    got = erosion(A, B, frac * W)
    if got is None:  # eroded to (almost) nothing: left out by eroded_subsets too
        assert frac > 0.4 and len(eroded_subsets(A, B, (frac,))) == 1
        return
    assert np.array_equal(got, eroded_subsets(A, B, (frac,))[1])
    assert not got.flags.writeable
    inner, outer = shapely.Polygon(got), shapely.Polygon(B)
    assert outer.covers(inner) and inner.convex_hull.equals(inner)
    ring = shapely.LinearRing(B)
    d = shapely.distance(ring, shapely.points(got))
    assert d.min() >= frac * W * (1 - 1e-9)
    with pytest.raises(InvalidParameterError, match="inside the object"):
        erosion(A, B + 5.0, 0.1)
