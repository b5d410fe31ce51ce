"""Convex subsets: convex, inside A, avoid holes, width re-checked, bounds hold."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from corral import examples as ex
from corral.capture import check_capture
from corral.errors import InvalidParameterError
from corral.shapes import as_shape, signed_area
from corral.subsets import (
    SOURCES,
    Circle,
    ConvexSubset,
    Inradius,
    convex_pieces,
    convex_subset,
    default_subset,
    inradius_bounds,
    _Grower,
    _quick_width,
    minimum_convex_partition,
)
from corral.tolerance import DEFAULT_TOLERANCE, Tolerance

CAT = ex.catalogue()
NONCONVEX = [k for k, s in CAT.items() if not s.is_convex]
COS64 = np.cos(np.pi / 64)


def independent_width(poly) -> float:
    return float(shapely.minimum_width(shapely.Polygon(poly)).length)


def assert_valid_subset(A, res: ConvexSubset):
    P = np.asarray(res.polygon)
    # convex, counter-clockwise
    e = np.roll(P, -1, axis=0) - P
    turn = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    scale = float(np.ptp(P, axis=0).max()) ** 2
    assert (turn > -1e-12 * scale).all()  # left turns (up to rounding of this re-check)
    assert shapely.convex_hull(shapely.MultiPoint(P)).area == pytest.approx(
        abs(signed_area(P)), rel=1e-12)
    assert A.geometry.covers(shapely.Polygon(P))
    for h in A.holes:  # avoids the holes' interiors
        assert shapely.intersection(shapely.Polygon(h), shapely.Polygon(P)).area == 0
    assert res.width == pytest.approx(independent_width(P), rel=1e-9, abs=1e-12)
    lo, hi = res.bounds
    assert lo <= hi
    assert res.width <= hi * (1 + 1e-12)
    assert res.fraction == pytest.approx(res.width / hi)


@pytest.mark.parametrize("name", list(CAT))
@pytest.mark.parametrize("method", ["partition", "optimal-partition", "optimize", "best"])
def test_subset_valid_on_catalogue(name, method):
    A = CAT[name]
    if method == "optimal-partition" and A.holes:
        with pytest.raises(InvalidParameterError, match="without holes"):
            convex_subset(A, method)
        return
    res = convex_subset(A, method, rng=0)
    assert_valid_subset(A, res)
    assert res.method in SOURCES
    if method in ("partition", "optimal-partition"):
        assert res.method == method


@pytest.mark.parametrize("name", list(CAT))
def test_best_dominates_and_meets_the_circle_target(name):
    A = CAT[name]
    part = convex_subset(A, "partition")
    opt = convex_subset(A, "optimize", rng=0)
    best = convex_subset(A, "best", rng=0)
    assert best.width >= part.width * (1 - 1e-12)
    assert best.width >= opt.width * (1 - 1e-12)
    assert opt.width >= part.width * (1 - 1e-12)
    if not A.is_convex:  # a convex A is itself the optimum (width may be below 2R cos)
        assert best.width >= best.bounds[0] * COS64 * (1 - 1e-9)
    if not A.holes and len(A.exterior) <= 150:
        exact = convex_subset(A, "optimal-partition")
        assert best.width >= exact.width * (1 - 1e-12)


def test_convex_object_is_its_own_subset():
    A = CAT["hexagon"]
    res = convex_subset(A)
    assert res.width == pytest.approx(np.sqrt(3))
    assert abs(signed_area(res.polygon)) == pytest.approx(A.area)


def test_l_shape_analytic():
    """Arms of thickness 1: pieces have width 1; the corner triangle x+y <= 2 has sqrt 2."""
    L = ex.l_shape(3, 3, 1)
    part = convex_subset(L, "partition")
    assert part.width == pytest.approx(1.0)
    best = convex_subset(L, rng=0)
    assert best.width >= np.sqrt(2) * (1 - 1e-9)
    R = np.sqrt(2) / (1 + np.sqrt(2))  # circle touching both outer sides and the inner corner
    assert best.inradius <= R <= best.inradius_upper
    assert best.bounds == pytest.approx((2 * best.inradius, 3 * best.inradius_upper))


@pytest.mark.parametrize("shape,R", [
    ([[0, 0], [4, 0], [4, 2], [0, 2]], 1.0),
    ([[0, 0], [1, 0], [0.5, np.sqrt(3) / 2]], np.sqrt(3) / 6),
    (ex.frame(2, 1), None),
])
def test_inradius_bounds_analytic(shape, R):
    c, lo, hi = inradius_bounds(shape, rel=1e-4)
    A = as_shape(shape)
    assert shapely.distance(A.geometry.boundary, shapely.Point(c)) == pytest.approx(lo)
    assert A.geometry.covers(shapely.Point(c).buffer(lo * (1 - 1e-9), 64))
    assert hi <= lo * (1 + 1e-4) * (1 + 1e-9)
    if R is None:  # the frame: in a corner, touching two outer sides and a hole corner
        R = 0.5 * np.sqrt(2) / (1 + np.sqrt(2))
    assert lo <= R * (1 + 1e-12) and R <= hi * (1 + 1e-12)


def test_holes_are_avoided():
    F = ex.frame(2.0, 1.0)
    res = convex_subset(F, rng=0)
    assert_valid_subset(F, res)
    # the hole [0.5, 1.5]^2 is not touched in the interior
    assert not shapely.Polygon(res.polygon).intersection(shapely.box(0.5, 0.5, 1.5, 1.5)).area


def test_partition_pieces_tile_the_object():
    for name in ("glyph_B", "u_shape", "star", "frame"):
        A = CAT[name]
        pieces = convex_pieces(A)
        assert sum(signed_area(p) for p in pieces) == pytest.approx(A.area, rel=1e-9)
        for p in pieces:
            assert signed_area(p) > 0
            assert A.geometry.buffer(1e-9).covers(shapely.Polygon(p))
            hull = shapely.convex_hull(shapely.MultiPoint(p))
            assert hull.area == pytest.approx(signed_area(p), rel=1e-9)


@pytest.mark.parametrize("name", ["l_shape", "u_shape", "star", "glyph_S", "horse"])
def test_pymunk_second_opinion(name):
    """pymunk's approximate decomposition: its pieces are no wider than our best."""
    from pymunk.autogeometry import convex_decomposition

    A = CAT[name]
    ring = [tuple(p) for p in A.exterior] + [tuple(A.exterior[0])]
    pieces = convex_decomposition(ring, 1e-6 * float(np.ptp(A.exterior)))
    assert pieces
    best = convex_subset(A, rng=0)
    widest = 0.0
    for pc in pieces:
        poly = shapely.Polygon([(v.x, v.y) for v in pc])
        if poly.area > 0 and A.geometry.buffer(1e-6).covers(poly):
            widest = max(widest, independent_width(np.asarray(poly.exterior.coords)[:-1]))
    assert widest > 0
    assert best.width >= widest * (1 - 1e-4)


def brute_force_min_pieces(P):
    """Fewest convex pieces by trying every set of non-crossing diagonals."""
    import itertools

    n = len(P)
    A = shapely.Polygon(P)
    diags = [(i, j) for i in range(n) for j in range(i + 2, n)
             if not (i == 0 and j == n - 1)
             and A.relate_pattern(shapely.LineString([P[i], P[j]]), "T**F**F**")]
    ring = shapely.LinearRing(P)
    for d in range(len(diags) + 1):
        for sub in itertools.combinations(diags, d):
            segs = [shapely.LineString([P[i], P[j]]) for i, j in sub]
            if any(a.crosses(b) for a, b in itertools.combinations(segs, 2)):
                continue
            faces = shapely.polygonize([shapely.union_all([ring, *segs])]).geoms
            if all(abs(f.area - f.convex_hull.area) < 1e-12 for f in faces):
                return d + 1
    raise AssertionError("no convex partition")  # pragma: no cover


def test_minimum_convex_partition_matches_brute_force():
    rng = np.random.default_rng(11)
    checked = 0
    while checked < 60:
        n = int(rng.integers(6, 11))
        P = star_polygon(rng.uniform(0.1, 1.0, n))
        A = as_shape(P)
        pieces = minimum_convex_partition(A)
        assert sum(signed_area(p) for p in pieces) == pytest.approx(A.area, rel=1e-9)
        for p in pieces:
            assert shapely.convex_hull(shapely.MultiPoint(p)).area == pytest.approx(signed_area(p))
        assert len(pieces) == brute_force_min_pieces(A.exterior)
        assert len(pieces) <= len(convex_pieces(A))
        checked += 1


@pytest.mark.parametrize("name", ["l_shape", "u_shape", "star", "gear", "glyph_S", "glyph_T"])
def test_minimum_partition_no_more_pieces_than_hertel_mehlhorn(name):
    A = CAT[name]
    exact = minimum_convex_partition(A)
    hm = convex_pieces(A)
    assert len(exact) <= len(hm) <= 4 * len(exact)
    assert sum(signed_area(p) for p in exact) == pytest.approx(A.area, rel=1e-9)


def test_minimum_partition_analytic_counts():
    assert len(minimum_convex_partition(CAT["l_shape"])) == 2
    assert len(minimum_convex_partition(CAT["u_shape"])) == 3
    # 5 reflex notches, a diagonal resolves at most 2: >= 3 diagonals, 4 pieces
    assert len(minimum_convex_partition(CAT["star"])) == 4


def test_deterministic_with_seed():
    a = convex_subset(CAT["glyph_R"], rng=3)
    b = convex_subset(CAT["glyph_R"], rng=3)
    assert np.array_equal(a.polygon, b.polygon)


def test_to_dict_is_json():
    import json

    res = convex_subset(CAT["l_shape"], rng=0)
    back = json.loads(json.dumps(res.to_dict()))
    assert back["polygon"] == res.polygon.tolist() and len(back["polygon"]) >= 3
    assert back["width"] == res.width and back["method"] == res.method
    assert back["circle"] == {"center": res.circle.center.tolist(), "radius": res.inradius}
    assert back["bounds"] == list(res.bounds) and back["fraction"] == res.fraction
    assert back["pieces"] == [p.tolist() for p in res.pieces]
    assert back["candidates"]["best"] == res.width


def test_inradius_bounds_is_a_named_triple():
    got = inradius_bounds([[0, 0], [4, 0], [4, 2], [0, 2]])
    assert isinstance(got, Inradius)
    c, lo, hi = got  # still unpacks as (center, lower, upper)
    assert (got.center is c) and got.lower == lo and got.upper == hi
    assert got.center.shape == (2,) and lo <= 1.0 <= hi


def test_results_are_read_only_and_circle_is_named():
    res = convex_subset(CAT["u_shape"], "optimize", rng=1)
    assert isinstance(res.circle, Circle) and res.circle.radius == res.inradius
    for arr in (res.polygon, res.circle.center, *res.pieces):
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 0.0


def test_method_names_the_winning_candidate():
    """The gear's partition piece is already the widest: "optimize" says so."""
    gear = CAT["gear"]
    res = convex_subset(gear, "optimize", rng=0)
    assert res.method == "partition"
    assert res.width == res.candidates["partition"] >= res.candidates["optimize"]
    L = convex_subset(CAT["l_shape"], "optimize", rng=0)
    assert L.method == "optimize" and L.width > L.candidates["partition"]


def _cut_fresh(g, piv):
    """``_Grower._cut`` without its trie: the box clipped by every line anew."""
    Q = g.box
    for k, t in piv.items():
        n = g._normal(k, t)
        Q = g._clip(Q, n, float(n @ g.pos[k]))
        if len(Q) < 3:
            return None
    return Q


def _random_lines(g, rng, count):
    """``count`` supporting lines at distinct reflex vertices, random angles."""
    ks = rng.choice(len(g.pos), size=min(count, len(g.pos)), replace=False)
    return {int(k): float(t) for k, t in zip(ks, rng.uniform(0, 1, len(ks)))}


@pytest.mark.parametrize("name", ["gear", "horse", "glyph_R"])
def test_cut_lookup_is_the_fresh_clip(name):
    """The trie of cuts gives, bit for bit, the box clipped anew line by line."""
    A = CAT[name]
    g = _Grower(A, DEFAULT_TOLERANCE)
    _, grown = g.region(inradius_bounds(A).center, {})  # the lines the search starts from
    rng = np.random.default_rng(3)
    seen = 0
    for _ in range(40):
        piv = {**grown, **_random_lines(g, rng, 2)}
        g._cut(piv)
        k = list(piv)[len(piv) // 2]  # one line in the middle moves: the first ones are looked up
        moved = {**piv, k: float(rng.uniform())}
        got, fresh = g._cut(moved), _cut_fresh(g, moved)
        assert (got is None) == (fresh is None)
        if got is not None:
            np.testing.assert_array_equal(got, fresh)
            seen += 1
    assert seen >= 10


@pytest.mark.parametrize("name", ["star", "gear", "horse", "glyph_B"])
def test_no_region_is_wider_than_its_cut(name):
    """The local search skips a move whose cut is no wider than the best region:
    sound because the region grown in a cut never exceeds the cut's width."""
    A = CAT[name]
    g = _Grower(A, DEFAULT_TOLERANCE)
    c = inradius_bounds(A).center
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(60):
        piv = _random_lines(g, rng, int(rng.integers(0, 5)))
        Q = g._cut(piv)
        poly, _ = g.region(c, piv)
        if Q is None or poly is None:
            continue
        w_cut, w_region = _quick_width(Q), _quick_width(poly)
        assert w_region <= w_cut * (1 + 1e-9)
        if piv:  # as the search cuts it: the other lines first, the moved one last
            k = list(piv)[0]
            n = g._normal(k, piv[k])
            last = g._clip(_cut_fresh(g, {j: u for j, u in piv.items() if j != k}), n,
                           float(n @ g.pos[k]))
            assert _quick_width(last) == pytest.approx(w_cut, rel=1e-9)
        assert shapely.Polygon(Q).buffer(1e-9 * w_cut).covers(shapely.Polygon(poly))
        checked += 1
    assert checked >= 10


def test_tolerance_is_passed_to_the_search():
    L = CAT["l_shape"]
    assert convex_subset(L, tolerance=Tolerance()) is default_subset(L)
    assert convex_subset(L, tolerance=1e-9) is default_subset(L)  # the same margins
    S = CAT["glyph_S"]
    coarse = convex_subset(S, tolerance=Tolerance(rel=0.05))
    assert coarse is not default_subset(S)
    assert_valid_subset(S, coarse)
    # the margins steer the search (here it stops short of the default's region),
    # never the certificate
    assert coarse.candidates["optimize"] != default_subset(S).candidates["optimize"]


def test_errors():
    with pytest.raises(InvalidParameterError, match="exceed max_vertices=10"):
        convex_subset(CAT["glyph_S"], "optimal-partition", max_vertices=10)
    with pytest.raises(InvalidParameterError, match="without holes .* this one has 2"):
        minimum_convex_partition(CAT["glyph_B"])
    with pytest.raises(InvalidParameterError,
                       match="^method must be one of 'best', 'partition', 'optimal-partition', "
                             "'optimize'; got 'widest'$"):
        convex_subset(CAT["l_shape"], "widest")
    with pytest.raises(InvalidParameterError, match="^max_evals must be an int >= 0, got -1$"):
        convex_subset(CAT["l_shape"], max_evals=-1)
    with pytest.raises(InvalidParameterError, match="^rng must be a numpy Generator, an int >= 0 "
                                                    "or None, got 1.5$"):
        convex_subset(CAT["l_shape"], rng=1.5)
    with pytest.raises(InvalidParameterError, match="^tolerance must be a Tolerance or a float"):
        convex_subset(CAT["l_shape"], tolerance="tight")
    with pytest.raises(InvalidParameterError, match="^max_vertices must be an int >= 3, got 2$"):
        minimum_convex_partition(CAT["l_shape"], max_vertices=2)


def star_polygon(radii):
    radii = np.asarray(radii)
    a = 2 * np.pi * np.arange(len(radii)) / len(radii)
    return np.c_[radii * np.cos(a), radii * np.sin(a)]


@settings(max_examples=15, deadline=None)
@given(st.lists(st.floats(0.2, 1.0), min_size=5, max_size=30), st.floats(0, 2 * np.pi),
       st.floats(-5, 5), st.floats(-5, 5))
def test_random_star_polygons(radii, theta, dx, dy):
    A = as_shape(star_polygon(radii))
    res = convex_subset(A, rng=0, max_evals=60)
    assert_valid_subset(A, res)
    if not A.is_convex:
        assert res.width >= res.bounds[0] * COS64 * (1 - 1e-9)
    # rigid motion: the certified bounds of the moved copy bracket the same optimum
    B = A.moved((dx, dy, theta))
    r2 = convex_subset(B, "partition")
    assert r2.bounds[0] <= res.bounds[1] * (1 + 1e-9) and res.bounds[0] <= r2.bounds[1] * (1 + 1e-9)


# ----------------------------------------------------------------------------- capture


def test_check_capture_uses_best_subset_for_nonconvex(ring):
    L = ex.l_shape(3, 3, 1)
    robots = ring(12, 2.4, center=(1.2, 1.2))  # gap 2*2.4*sin(pi/12) = 1.242
    r = 0.05
    best = convex_subset(L, rng=0)
    part = convex_subset(L, "partition")
    gap = 2 * 2.4 * np.sin(np.pi / 12)
    assert part.width + 2 * r < gap < best.width + 2 * r
    res = check_capture(L, robots, r)
    assert res.captured, res.detail
    assert res.width == pytest.approx(best.width, rel=1e-9)
    # the paper's partition piece alone is too narrow for this ring
    assert check_capture(L, robots, r, subset=part.polygon).reason == "gap-too-wide"
    # and a sparser ring is not captured by any subset
    assert not check_capture(L, ring(9, 2.4, center=(1.2, 1.2)), r)
