"""Tests of corral.width: the convex hull, the diameter function and the width.

Every width is compared with an analytic value or with an independent method:
a brute force over all pairs of points (no hull needed: the width is the
narrowest strip over the directions of all point pairs, since ``d`` is at
least ``W`` everywhere and equals it along a hull edge), an ``O(h^2)`` sweep
over GEOS's hull, and GEOS's own ``minimum_width``.
"""

from __future__ import annotations

import dataclasses
import importlib
import json
import math

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from corral import (
    InvalidParameterError,
    InvalidShapeError,
    Width,
    as_shape,
    convex_hull,
    diameter_function,
    width,
)
from corral import examples

width_module = importlib.import_module("corral.width")

EPS = np.finfo(np.float64).eps
#: Agreement asked of two exact methods, relative to the width.
REL = 1e-12
#: What float arithmetic on the coordinates can resolve, relative to their
#: extent: brute force and GEOS are no better than this.
ROUNDING = 64 * EPS

CATALOGUE = examples.catalogue()
SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


# -- independent references ---------------------------------------------------


def brute_width(points) -> float:
    """Narrowest strip over the directions of all pairs of points: O(n^3)."""
    p = np.unique(np.asarray(points, dtype=np.float64), axis=0)
    if len(p) < 3:
        return 0.0
    best = math.inf
    for i in range(len(p) - 1):
        e = p[i + 1 :] - p[i]
        d = p - p[i]
        c = e[:, None, 0] * d[None, :, 1] - e[:, None, 1] * d[None, :, 0]
        strip = (c.max(axis=1) - c.min(axis=1)) / np.hypot(e[:, 0], e[:, 1])
        best = min(best, float(strip.min()))
    return best


def geos_hull(points) -> np.ndarray:
    """GEOS's hull vertices (h, 2), or fewer than 3 rows when degenerate."""
    g = shapely.convex_hull(shapely.MultiPoint(np.asarray(points, dtype=np.float64)))
    if isinstance(g, shapely.Polygon):
        return np.asarray(g.exterior.coords)[:-1]
    return np.unique(shapely.get_coordinates(g), axis=0)


def hull_width(points) -> float:
    """min over GEOS's hull edges of the farthest hull vertex: O(h^2)."""
    h = geos_hull(points)
    if len(h) < 3:
        return 0.0
    e = np.roll(h, -1, axis=0) - h  # differences of the points as given: one rounding each
    best = math.inf
    for s in range(0, len(h), 256):
        es, hs = e[s : s + 256], h[s : s + 256]
        c = es[:, None, 0] * (h[None, :, 1] - hs[:, None, 1])
        c -= es[:, None, 1] * (h[None, :, 0] - hs[:, None, 0])
        # the vertices are all on one side of a hull edge (GEOS rings are CW)
        best = min(best, float((np.abs(c).max(axis=1) / np.hypot(es[:, 0], es[:, 1])).min()))
    return best


def geos_width(points) -> float:
    points = shapely.MultiPoint(np.asarray(points, dtype=np.float64))
    return float(shapely.minimum_width(points).length)


def extent(points) -> float:
    p = np.asarray(points, dtype=np.float64)
    return float(np.ptp(p, axis=0).max()) if len(p) else 0.0


def assert_close(value, expected, scale, rel=REL):
    """|value - expected| within ``rel`` of the width plus float resolution
    of coordinates of size ``scale``."""
    assert abs(value - expected) <= rel * abs(expected) + ROUNDING * scale, (value, expected)


def same_line_angle(a, b, tol=1e-12) -> bool:
    """Two line directions agree modulo pi."""
    return abs(math.sin(a - b)) <= tol


def rotation(phi):
    c, s = math.cos(phi), math.sin(phi)
    return np.array([[c, -s], [s, c]])


def regular(n, radius=1.0, phase=0.0):
    t = phase + 2 * np.pi * np.arange(n) / n
    return radius * np.column_stack([np.cos(t), np.sin(t)])


# -- point sets for hypothesis --------------------------------------------------

coordinate = st.one_of(
    st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False, allow_subnormal=False),
    st.integers(-4, 4).map(float),  # grids: duplicates and collinear points
)
point_sets = st.lists(st.tuples(coordinate, coordinate), min_size=1, max_size=40).map(
    lambda rows: np.array(rows, dtype=np.float64)
)
# GEOS loses the width when a squared hull edge underflows (an edge of
# 1e-162 next to edges of 1 gave 1.39 for 0.89): no tiny coordinates for it
geos_coordinate = st.one_of(
    st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False).filter(
        lambda v: v == 0 or abs(v) > 1e-100
    ),
    st.integers(-4, 4).map(float),
)
geos_point_sets = st.lists(
    st.tuples(geos_coordinate, geos_coordinate), min_size=1, max_size=40
).map(lambda rows: np.array(rows, dtype=np.float64))
# dyadic coordinates: translations by integers up to 1e9 stay exact
dyadic_sets = st.lists(
    st.tuples(st.integers(-2**12, 2**12), st.integers(-2**12, 2**12)), min_size=1, max_size=40
).map(lambda rows: np.array(rows, dtype=np.float64) / 64.0)


# -- seeded families, the benchmark's among them ---------------------------------


def family(name: str, n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    if name == "star":  # star-shaped polygon, vertices in angular order
        t = np.sort(rng.uniform(0, 2 * np.pi, n))
        r = rng.uniform(0.5, 1.0, n)
        return np.column_stack([r * np.cos(t), r * np.sin(t)])
    if name in ("circle", "circle_shuffled"):
        p = regular(n, phase=0.1) if name == "circle" else rng.permutation(regular(n))
        return p
    if name == "ellipse_1000":
        t = np.sort(rng.uniform(0, 2 * np.pi, n))
        return np.column_stack([1000 * np.cos(t), np.sin(t)])
    if name == "rect_1000":
        return np.column_stack([rng.uniform(0, 1000, n), rng.uniform(0, 1, n)])
    if name == "disk":
        r, t = np.sqrt(rng.uniform(size=n)), rng.uniform(0, 2 * np.pi, n)
        return np.column_stack([r * np.cos(t), r * np.sin(t)])
    if name == "grid":
        return rng.integers(0, 50, size=(n, 2)).astype(np.float64)
    if name == "arc_and_far_point":  # peeling alone would eat the arc one by one
        t = np.sort(rng.uniform(np.pi, 2 * np.pi, n - 1))
        return np.vstack([np.column_stack([np.cos(t), np.sin(t)]), [[50.0, -30.0]]])
    raise AssertionError(name)


ALL_ON_HULL = ("circle", "circle_shuffled", "ellipse_1000")
FAMILIES = ["star", "circle", "circle_shuffled", "ellipse_1000", "rect_1000", "disk", "grid",
            "arc_and_far_point"]


# -- known widths -----------------------------------------------------------------


def test_unit_square():
    w = width(SQUARE)
    assert w.value == 1.0
    assert same_line_angle(w.angle, 0.0) or same_line_angle(w.angle, np.pi / 2)
    assert diameter_function(SQUARE, w.angle) == pytest.approx(1.0, rel=REL)


@pytest.mark.parametrize("a, b", [(3.0, 1.0), (1.0, 3.0), (2.0, 2.0), (1000.0, 1.0), (1.0, 1e-6)])
@pytest.mark.parametrize("phi", np.linspace(0, 2 * np.pi, 24, endpoint=False) + 0.05)
def test_rotated_rectangle(a, b, phi):
    corners = np.array([[0, 0], [a, 0], [a, b], [0, b]]) @ rotation(phi).T + [3.0, -7.0]
    w = width(corners)
    assert_close(w.value, min(a, b), max(a, b) + 10)
    assert 0.0 <= w.angle < np.pi
    if a > b:
        assert same_line_angle(w.angle, phi)
    elif a < b:
        assert same_line_angle(w.angle, phi + np.pi / 2)
    else:
        assert same_line_angle(w.angle, phi) or same_line_angle(w.angle, phi + np.pi / 2)
    assert_close(diameter_function(corners, w.angle), w.value, max(a, b) + 10)


@pytest.mark.parametrize("n", [3, 4, 5, 6, 7, 8, 9, 12, 17, 64, 101, 1000, 4097])
def test_regular_polygon(n):
    radius = 2.5
    expected = radius * (1 + math.cos(math.pi / n)) if n % 2 else 2 * radius * math.cos(math.pi / n)
    p = regular(n, radius, phase=0.3)
    assert_close(width(p).value, expected, radius)
    assert_close(width(np.random.default_rng(n).permutation(p)).value, expected, radius)


@pytest.mark.parametrize("side", [1.0, 3.0, 1e-9, 1e6])
def test_equilateral_triangle(side):
    p = side * np.array([[0.0, 0.0], [1.0, 0.0], [0.5, math.sqrt(3) / 2]])
    assert_close(width(p).value, math.sqrt(3) / 2 * side, side)


def test_thin_triangle():
    w = width([[0.0, 0.0], [1.0, 0.0], [0.5, 1e-6]])
    assert w.value == pytest.approx(1e-6, rel=REL)
    assert w.angle == 0.0
    assert sorted(map(tuple, w.edge.tolist())) == [(0.0, 0.0), (1.0, 0.0)]
    assert w.vertex.tolist() == [0.5, 1e-6]


def test_disc_polygon():
    assert_close(width(regular(512)).value, 2 * math.cos(math.pi / 512), 1.0)


def test_segment():
    w = width([[1.0, 2.0], [4.0, 6.0], [2.5, 4.0]])
    assert w.value == 0.0
    assert w.angle == pytest.approx(math.atan2(4, 3))
    assert sorted(map(tuple, w.edge.tolist())) == [(1.0, 2.0), (4.0, 6.0)]
    assert diameter_function([[1.0, 2.0], [4.0, 6.0]], w.angle) == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("n", [1, 5, 10_000])
def test_single_point(n):
    w = width(np.tile([[3.0, -1.0]], (n, 1)))
    assert (w.value, w.angle) == (0.0, 0.0)
    assert w.edge.tolist() == [[3.0, -1.0], [3.0, -1.0]]
    assert w.vertex.tolist() == [3.0, -1.0]
    assert convex_hull(np.tile([[3.0, -1.0]], (n, 1))).tolist() == [[3.0, -1.0]]


@pytest.mark.parametrize("n", [3, 50, 20_000])
def test_collinear_points_have_width_zero(n):
    t = np.random.default_rng(n).integers(-1000, 1000, n) / 8.0
    p = np.column_stack([t, 3 * t + 1])  # exactly on a line
    w = width(p)
    assert w.value == 0.0
    assert same_line_angle(w.angle, math.atan2(3, 1))
    assert convex_hull(p).tolist() == [[t.min(), 3 * t.min() + 1], [t.max(), 3 * t.max() + 1]]


@pytest.mark.parametrize("name", list(CATALOGUE))
def test_catalogue_against_brute_force_and_geos(name):
    shape = CATALOGUE[name]
    w = width(shape)
    scale = extent(shape.exterior)
    assert_close(w.value, brute_width(shape.exterior), scale)
    assert_close(w.value, float(shapely.minimum_width(shape.geometry).length), scale)
    assert width(shape.exterior).value == w.value
    assert width(shape.geometry).value == w.value
    assert width(convex_hull(shape)).value == w.value
    assert_close(diameter_function(shape, w.angle), w.value, scale)


# -- independent methods on random sets ------------------------------------------------


@settings(max_examples=150)
@given(point_sets)
def test_matches_brute_force(p):
    assert_close(width(p).value, brute_width(p), extent(p))


@settings(max_examples=150)
@given(geos_point_sets)
def test_matches_geos(p):
    assert_close(width(p).value, geos_width(p), extent(p))


@given(point_sets)
def test_width_of_hull_is_width_of_points(p):
    assert width(convex_hull(p)).value == width(p).value


@pytest.mark.parametrize("name", FAMILIES)
@pytest.mark.parametrize("n", [5000, 40_000])
def test_large_families(name, n):
    if name in ALL_ON_HULL:
        n = min(n, 5000)  # keep the O(h^2) reference small
    p = family(name, n)
    w = width(p)
    scale = extent(p)
    assert_close(w.value, hull_width(p), scale)
    assert_close(w.value, geos_width(p), scale)
    hull = convex_hull(p)
    assert set(map(tuple, hull.tolist())) == set(map(tuple, geos_hull(p).tolist()))


@pytest.mark.parametrize("name", FAMILIES)
def test_polygon_input_equals_array_input(name):
    p = family(name, 6000)
    geometry = shapely.Polygon(p) if name == "star" else shapely.MultiPoint(p)
    assert width(geometry).value == width(p).value


@pytest.mark.parametrize(
    "patch",
    [
        {"_PEEL_WORK_FACTOR": 0},  # sequential scan
        {"_GALLOP_MIN_CHAIN": 3, "_GALLOP_MAX_BAD": 10**9},  # gallop every round
        {"_FILTER_MIN_POINTS": 16, "_FILTER_MAX_HULL_FRACTION": 1.0},  # filter always
        {"_SEARCH_MERGE_MIN": 0, "_PAIRWISE_HULL": 3},  # merged antipodal search
        {"_FILTER_MIN_POINTS": 10**9},  # never filter
    ],
    ids=["scan", "gallop", "filter", "merge", "no-filter"],
)
@pytest.mark.parametrize(
    "name", ["star", "circle_shuffled", "grid", "arc_and_far_point", "rect_1000"]
)
def test_every_internal_path_gives_the_same_hull(monkeypatch, patch, name):
    p = family(name, 6000, seed=3)
    hull, value = convex_hull(p), width(p).value
    for key, v in patch.items():
        monkeypatch.setattr(width_module, key, v)
    assert np.array_equal(convex_hull(p), hull)
    assert_close(width(p).value, value, extent(p))


# -- invariance -------------------------------------------------------------------------


@given(point_sets, st.floats(0, 2 * np.pi))
def test_rotation_invariance(p, phi):
    scale = extent(p) + float(np.abs(p).max())
    assert_close(width(p @ rotation(phi).T).value, width(p).value, scale)


@given(dyadic_sets, st.integers(-10**9, 10**9), st.integers(-10**9, 10**9))
def test_exact_translation_invariance(p, tx, ty):
    assert width(p + [tx, ty]).value == width(p).value


@given(point_sets, st.floats(-1e9, 1e9))
def test_translation_invariance(p, offset):
    moved = p + [offset, -offset]
    assert_close(width(moved).value, width(p).value, extent(p) + abs(offset))


@given(point_sets, st.sampled_from([1e-9, 1e-6, 3.7e-3, 1.5, 1e3, 1e6]))
def test_scaling(p, s):
    assert_close(width(s * p).value, s * width(p).value, s * extent(p))


@given(point_sets, st.sampled_from([-500, -60, -1, 1, 60, 500]))
def test_power_of_two_scaling_is_exact(p, k):
    s = 2.0**k
    # exact only while nothing (coordinates, the width) falls into or below
    # the subnormal range, before or after scaling
    tiny = 2.0**-1000
    nz = np.abs(p[p != 0])
    assume(nz.size == 0 or (nz.min() >= tiny and nz.min() * s >= tiny))
    w, ws = width(p), width(s * p)
    assume(w.value == 0 or (w.value >= tiny and w.value * s >= tiny))
    assert ws.value == s * w.value
    assert ws.angle == w.angle
    assert np.array_equal(ws.edge, s * w.edge) and np.array_equal(ws.vertex, s * w.vertex)


@pytest.mark.parametrize("offset", [1e9, -3e9])
@pytest.mark.parametrize("scale", [1e-9, 1.0])
def test_large_offsets_small_scales(offset, scale):
    p = family("star", 10_000, seed=4) * scale
    expected = width(p).value
    moved = p + offset
    assert_close(width(moved).value, expected, scale + abs(offset))
    assert_close(width(moved).value, hull_width(moved), scale + abs(offset))


# -- the diameter function ----------------------------------------------------------------


def projection_width(p, theta):
    """max - min of the projections on the normal (brute force, relative to p[0])."""
    q = np.asarray(p, dtype=np.float64) - p[0]
    t = np.atleast_1d(theta)
    proj = -q[:, :1] * np.sin(t) + q[:, 1:] * np.cos(t)
    return proj.max(axis=0) - proj.min(axis=0)


@given(point_sets, st.floats(-10, 10))
def test_diameter_function_is_pi_periodic(p, theta):
    assert_close(diameter_function(p, theta + np.pi), diameter_function(p, theta), extent(p))


@given(point_sets)
def test_diameter_function_is_at_least_the_width(p):
    w = width(p)
    theta = np.linspace(0, np.pi, 721)
    assert (diameter_function(p, theta) >= w.value - ROUNDING * extent(p)).all()
    assert_close(diameter_function(p, w.angle), w.value, extent(p))


@given(point_sets, st.lists(st.floats(-10, 10), min_size=1, max_size=20))
def test_diameter_function_is_projection_extent(p, theta):
    got = diameter_function(p, theta)
    expected = projection_width(p, np.array(theta))
    assert np.allclose(got, expected, rtol=REL, atol=ROUNDING * extent(p))


@pytest.mark.parametrize("name", ["circle", "ellipse_1000", "star"])
def test_diameter_function_on_large_hulls(name):
    """Hull size times angles past the brute-force block: antipodal search."""
    p = family(name, 20_000, seed=5)
    theta = np.random.default_rng(6).uniform(-7, 7, 400)
    assert np.allclose(diameter_function(p, theta), projection_width(p, theta), rtol=REL,
                       atol=ROUNDING * extent(p))


def test_diameter_function_keeps_the_shape_of_angles():
    assert isinstance(diameter_function(SQUARE, 0.0), float)
    assert isinstance(diameter_function(SQUARE, np.float64(1.0)), float)
    assert isinstance(diameter_function(SQUARE, np.array(0.5)), float)
    assert diameter_function(SQUARE, [0.0, 1.0, 2.0]).shape == (3,)
    assert diameter_function(SQUARE, np.zeros((4, 5))).shape == (4, 5)
    assert diameter_function(SQUARE, np.zeros((0,))).shape == (0,)
    assert diameter_function(SQUARE, np.pi / 4) == pytest.approx(math.sqrt(2), rel=REL)


# -- where the width is attained ---------------------------------------------------------------


def check_contacts(p, w: Width):
    hull_rows = set(map(tuple, convex_hull(p).tolist()))
    input_rows = set(map(tuple, np.asarray(p, dtype=np.float64).tolist()))
    for q in (*w.edge.tolist(), w.vertex.tolist()):
        assert tuple(q) in hull_rows and tuple(q) in input_rows
    scale = extent(p)
    n = np.array([-math.sin(w.angle), math.cos(w.angle)])
    edge_dir = w.edge[1] - w.edge[0]
    if w.value > 0:  # the edge lies on the line at w.angle
        assert abs(math.sin(math.atan2(edge_dir[1], edge_dir[0]) - w.angle)) <= 1e-9
    offset = float((w.vertex - w.edge[0]) @ n)
    assert_close(abs(offset), w.value, scale)
    proj = (np.asarray(p, dtype=np.float64) - w.edge[0]) @ n * (1.0 if offset >= 0 else -1.0)
    assert proj.min() >= -ROUNDING * scale
    assert proj.max() <= w.value + ROUNDING * scale


@given(point_sets)
def test_contacts(p):
    check_contacts(p, width(p))


@pytest.mark.parametrize("name", list(CATALOGUE))
def test_catalogue_contacts(name):
    check_contacts(CATALOGUE[name].exterior, width(CATALOGUE[name]))


def test_width_is_a_small_immutable_value():
    w = width(SQUARE)
    assert float(w) == w.value
    with pytest.raises(dataclasses.FrozenInstanceError):
        w.value = 2.0
    d = json.loads(json.dumps(w.to_dict()))
    assert d == {
        "value": 1.0, "angle": w.angle, "edge": w.edge.tolist(), "vertex": w.vertex.tolist()
    }
    for arr in (w.edge, w.vertex):
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 5.0
    lines = w.lines
    assert lines.shape == (2, 2, 2)
    assert np.array_equal(lines[0, 0], w.edge[0]) and np.array_equal(lines[1, 0], w.vertex)
    assert np.allclose(np.hypot(lines[:, 1, 0], lines[:, 1, 1]), 1.0)


# -- the hull ------------------------------------------------------------------------


grid_sets = st.lists(
    st.tuples(st.integers(-50, 50), st.integers(-50, 50)), min_size=1, max_size=60
).map(lambda rows: np.array(rows, dtype=np.float64))


@given(grid_sets)
def test_hull_on_grids_is_geos_hull_ccw_and_strictly_convex(p):
    """Small integers: every cross product is exact, so the hulls must agree."""
    hull = convex_hull(p)
    assert set(map(tuple, hull.tolist())) == set(map(tuple, geos_hull(p).tolist()))
    assert tuple(hull[0]) == min(map(tuple, p.tolist()))
    if len(hull) >= 3:
        e = np.roll(hull, -1, axis=0) - hull
        turn = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
        assert (turn > 0).all()


@given(geos_point_sets)
def test_hull_is_geos_hull_up_to_rounding(p):
    """Where a vertex is within rounding of collinear the two may differ,
    by no more than that rounding."""
    hull = convex_hull(p)
    assert set(map(tuple, hull.tolist())) <= set(map(tuple, p.tolist()))
    ours, geos = shapely.MultiPoint(hull).convex_hull, shapely.MultiPoint(geos_hull(p)).convex_hull
    tol = ROUNDING * extent(p)
    for v in geos_hull(p):
        assert ours.distance(shapely.Point(v)) <= tol
    for v in hull:
        assert geos.distance(shapely.Point(v)) <= tol


def test_hull_accepts_shapes_and_geometries():
    ring = [[0, 0], [2, 0], [1, 1], [2, 2], [0, 2]]
    expected = [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
    assert convex_hull(ring).tolist() == expected
    assert convex_hull(as_shape(ring)).tolist() == expected
    assert convex_hull(shapely.Polygon(ring)).tolist() == expected
    assert convex_hull({"exterior": ring}).tolist() == expected
    assert convex_hull(np.array(ring, dtype=np.int32)).tolist() == expected


# -- input errors ------------------------------------------------------------------------


@pytest.mark.parametrize(
    "bad, match",
    [
        ([[0, 0], [np.nan, 1]], "{name}: row 1 is NaN"),
        (np.array([[0.0, 0.0], [1.0, 1.0], [np.inf, 0.0]]), "{name}: row 2 is infinite"),
        (np.array([[0.0, 0.0], [1.0, 1.0], [0.0, -np.inf]]), "{name}: row 2 is infinite"),
        (np.zeros((3, 3)), r"{name} must have shape \(n, 2\), got \(3, 3\)"),
        ([1, 2, 3], r"{name} must have shape \(n, 2\)"),
        ("abc", r"{name} must be numbers of shape \(n, 2\)"),
        (np.empty((0, 2)), "{name} is empty"),
        (shapely.Polygon(), "{name} is an empty geometry"),
    ],
)
def test_bad_shapes_have_clear_messages(bad, match):
    with pytest.raises(InvalidShapeError, match=match.format(name="shape")):
        width(bad)
    with pytest.raises(InvalidShapeError, match=match.format(name="shape")):
        diameter_function(bad, 0.0)
    with pytest.raises(InvalidShapeError, match=match.format(name="points")):
        convex_hull(bad)


def test_nan_deep_in_a_large_array_is_found():
    p = family("star", 50_000)
    p[31_337, 1] = np.nan
    with pytest.raises(InvalidShapeError, match="row 31337 is NaN"):
        width(p)


@pytest.mark.parametrize("angles", [np.nan, [0.0, np.inf], np.array([[1.0, -np.inf]])])
def test_non_finite_angles(angles):
    with pytest.raises(InvalidParameterError, match="angles must be finite"):
        diameter_function(SQUARE, angles)


def test_errors_are_value_errors():
    with pytest.raises(ValueError):
        width([[np.nan, 0.0]])
    with pytest.raises(ValueError):
        diameter_function(SQUARE, np.nan)
