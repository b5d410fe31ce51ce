"""Certified inner and outer outlines (corral.simplify) and the pipeline on big objects."""

import numpy as np
import pytest
import shapely
from helpers import disc_mask, make_ring, random_star
from hypothesis import given, settings
from hypothesis import strategies as st

import corral
from corral.errors import InvalidParameterError
from corral.examples import frame, glyph
from corral.readers import read_image
from corral.shapes import as_shape
from corral.simplify import PIPELINE_ABOVE, for_pipeline, inner, outer, simplified


def _hole(n: int, R: float, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    t = 2 * np.pi * np.arange(n) / n
    rho = R * (1 + 0.1 * rng.uniform(-1, 1, n))
    return np.c_[rho * np.cos(t), rho * np.sin(t)][::-1]


def _shapes():
    yield "star-3000", as_shape(random_star(3000, seed=1))
    yield "star-holes", as_shape(random_star(4000, seed=2, holes=[_hole(500, 0.3, 3)]))
    yield "glyph-B", glyph("B", max_deviation=1e-6)
    yield "glyph-g", glyph("g", max_deviation=1e-6)
    yield "image-ring", read_image(disc_mask(300, 140, hole=60))
    yield "frame", frame()


CASES = dict(_shapes())


def _region_hausdorff(a, b, rel: float = 2e-3) -> float:
    """A lower estimate of the Hausdorff distance of two regions: points of
    each boundary (every ``rel`` of the extent) measured to the other region
    (0 inside)."""
    x0, y0, x1, y1 = b.bounds
    step = rel * max(x1 - x0, y1 - y0)

    def far(p, q):
        pts = shapely.get_coordinates(shapely.segmentize(p.boundary, step))
        return float(shapely.distance(q, shapely.points(pts)).max())

    return max(far(a, b), far(b, a))


@pytest.mark.parametrize("name", sorted(CASES))
@pytest.mark.parametrize("side", ["inner", "outer"])
@pytest.mark.parametrize("budget", [64, 400])
def test_side_and_bound(name, side, budget):
    A = CASES[name]
    s = simplified(A, side, 1e-4, max_vertices=budget)
    G = s.shape.geometry
    assert G.is_valid
    if side == "inner":
        assert A.geometry.covers(G)
    else:
        assert G.covers(A.geometry)
    # the bound holds against an independent (lower) estimate of the distance
    assert _region_hausdorff(G, A.geometry) <= s.hausdorff * (1 + 1e-9) + 1e-12
    if A.n_vertices > 1000:
        assert s.shape.n_vertices < A.n_vertices / 4
        assert not s.exact


@pytest.mark.parametrize("name", ["star-holes", "glyph-B", "image-ring"])
def test_holes_grow_inside_and_shrink_outside(name):
    A = CASES[name]
    I, O = inner(A, 1e-3, max_vertices=200), outer(A, 1e-3, max_vertices=200)
    filled_I = shapely.Polygon(I.shape.exterior)
    for h in A.holes:
        hole = shapely.Polygon(h)
        # every hole of A lies in a hole of I, or outside I's exterior
        assert (any(shapely.Polygon(g).covers(hole) for g in I.shape.holes)
                or not filled_I.intersects(hole.representative_point()))
    for g in O.shape.holes:  # every hole of O lies in a hole of A
        assert any(shapely.Polygon(h).covers(shapely.Polygon(g)) for h in A.holes)


def test_eps_alone_is_honoured():
    A = CASES["glyph-B"]
    for eps in (1e-2, 1e-3):
        s = inner(A, eps)
        assert s.hausdorff <= 3 * eps * (1 + 1e-6) + 1e-12  # chords eps, offset <= 2 eps
        assert A.geometry.covers(s.shape.geometry)
    assert inner(A, 1e-3).shape.n_vertices > inner(A, 1e-2).shape.n_vertices


def test_convex_inner_spends_the_budget_and_outer_is_exact():
    t = 2 * np.pi * np.arange(5000) / 5000
    ell = as_shape(np.c_[2 * np.cos(t), np.sin(t)])
    s = inner(ell, max_vertices=100)
    assert s.shape.n_vertices == 100
    assert s.shape.is_convex and ell.geometry.covers(s.shape.geometry)
    # a chord of a convex polygon never adds area: nothing to drop outside
    assert outer(ell, max_vertices=100).exact


def test_small_and_cached():
    tri = as_shape([[0, 0], [1, 0], [0, 1]])
    assert inner(tri, 0.1).exact and inner(tri, 0.1).shape is tri
    A = CASES["star-3000"]
    assert A.inner(1e-3, 100) is A.inner(1e-3, 100)
    assert for_pipeline(A, "inner", 100) is for_pipeline(A, "inner", 100)
    assert for_pipeline(frame(), "outer", 100).exact  # below PIPELINE_ABOVE
    assert frame().n_vertices <= PIPELINE_ABOVE


def test_errors():
    A = CASES["star-3000"]
    with pytest.raises(InvalidParameterError, match="eps must be a finite number >= 0, got -1.0"):
        inner(A, -1.0)
    with pytest.raises(InvalidParameterError, match="needs eps or max_vertices"):
        outer(A)
    with pytest.raises(InvalidParameterError, match="max_vertices"):
        inner(A, 0.1, max_vertices=2)
    with pytest.raises(InvalidParameterError, match="side"):
        simplified(A, "middle", 0.1)


def test_to_dict():
    d = inner(CASES["star-3000"], 0.05).to_dict()
    assert d["side"] == "inner" and d["n_input"] == 3000 and d["hausdorff"] > 0
    assert len(d["shape"]["exterior"]) < 3000


@settings(max_examples=25, deadline=None)
@given(n=st.integers(500, 3000), seed=st.integers(0, 10**6),
       amp=st.floats(0.001, 0.3), budget=st.integers(8, 300),
       side=st.sampled_from(["inner", "outer"]))
def test_property_random_stars(n, seed, amp, budget, side):
    A = as_shape(random_star(n, seed=seed, amplitude=amp))
    s = simplified(A, side, 1e-5, max_vertices=budget)
    G = s.shape.geometry
    assert G.is_valid
    assert A.geometry.covers(G) if side == "inner" else G.covers(A.geometry)
    assert _region_hausdorff(G, A.geometry) <= s.hausdorff * (1 + 1e-9) + 1e-12


@settings(max_examples=10, deadline=None)
@given(angle=st.floats(-np.pi, np.pi), dx=st.floats(-5, 5), seed=st.integers(0, 100))
def test_property_rigid_motion_keeps_the_size(angle, dx, seed):
    A = as_shape(random_star(1500, seed=seed))
    B = A.moved((dx, -dx, angle))
    a, b = inner(A, 1e-3, max_vertices=120), inner(B, 1e-3, max_vertices=120)
    assert B.geometry.covers(b.shape.geometry)
    assert abs(a.shape.area - b.shape.area) <= 0.02 * A.area


# ----------------------------------------------------------------------------- readers


def test_read_image_tolerance():
    mask = disc_mask(400, 180, hole=70)
    exact = read_image(mask)
    for tol in (1.5, 3.0):
        coarse = read_image(mask, tolerance=tol)
        assert exact.geometry.covers(coarse.geometry)
        assert coarse.n_vertices < exact.n_vertices
        assert _region_hausdorff(coarse.geometry, exact.geometry) <= 3 * tol * (1 + 1e-6)
        assert len(coarse.holes) == 1
    assert read_image(mask, tolerance=0.0).n_vertices == exact.n_vertices
    with pytest.raises(InvalidParameterError, match="tolerance"):
        read_image(mask, tolerance=-1)


# ----------------------------------------------------------------------------- pipeline


@pytest.fixture(scope="module")
def stars():
    """The same star outline sampled at 10^4 vertices and thinned to 10^3."""
    big = random_star(10_000, seed=5)
    return as_shape(big), as_shape(big["exterior"][::10])


def test_subset_of_a_big_object_is_inside_it_and_wide(stars):
    big, small = stars
    sub = corral.convex_subset(big)
    assert big.geometry.covers(shapely.Polygon(sub.polygon))
    assert sub.width == pytest.approx(corral.width(sub.polygon).value, rel=1e-12)
    lo, hi = sub.bounds
    assert lo <= sub.width <= hi
    # the width of the hull of the radius-0.95 core is a lower bound of W*
    assert sub.width > 1.8
    assert sub.width == pytest.approx(corral.convex_subset(small).width, rel=0.03)


def test_subset_of_a_big_star_is_as_wide_as_the_full_search():
    """The default search (on the inner outline) against the same search on
    the 2000-vertex outline itself: inside the object, within 1 %."""
    from corral import subsets

    A = as_shape(random_star(2000, seed=0))
    sub = corral.convex_subset(A)
    assert A.geometry.covers(shapely.Polygon(sub.polygon))
    search = subsets._Search(np.random.default_rng(0), subsets._DEFAULT_MAX_EVALS,
                             subsets._DEFAULT_SEEDS, subsets._DEFAULT_MAX_VERTICES,
                             corral.DEFAULT_TOLERANCE)
    full = subsets._search_subset(A, "best", search)
    assert A.geometry.covers(shapely.Polygon(full.polygon))
    assert sub.width >= 0.99 * full.width
    assert full.width <= sub.bounds[1] and sub.width <= full.bounds[1]


@pytest.mark.parametrize("ratio", [0.8, 1.6])
def test_verdicts_agree_across_resolutions(stars, ratio):
    big, small = stars
    r = 0.05
    W = min(corral.default_subset(big).width, corral.default_subset(small).width)
    g = ratio * (W + 2 * r)
    k = next(k for k in range(3, 100) if g / (2 * np.sin(np.pi / k)) > 1.05 + r + 0.02)
    P = make_ring(k, g / (2 * np.sin(np.pi / k)), phase=0.3)
    verdicts = [corral.verify(S, P, r) for S in (big, small)]
    assert verdicts[0].status == verdicts[1].status == ("caged" if ratio < 1 else "escapes")
    checks = [bool(corral.check_capture(S, P, r)) for S in (big, small)]
    assert checks == [ratio < 1, ratio < 1]
    if ratio > 1:
        assert corral.check_path(big, P, r, verdicts[0].path).ok


def test_robot_overlap_is_judged_on_the_true_object(stars):
    big, _ = stars
    # a robot in a valley between spikes: clear of the inner outline, not of the object
    k = int(np.argmax(np.hypot(*big.exterior.T)))
    tip = big.exterior[k]
    robot = tip * (1 - 0.01 / np.hypot(*tip))
    P = np.vstack([make_ring(11, 1.4), robot])
    res = corral.check_capture(big, P, 0.02, order="given")
    assert not res and res.reason in ("robot-overlaps-object", "not-convex", "not-simple")
    with pytest.raises(InvalidParameterError, match="overlaps the object"):
        corral.verify(big, P, 0.02)


def test_formation_and_discs_of_a_big_object(stars):
    big, _ = stars
    f = corral.formation(big, 0.05)
    assert corral.check_capture(big, f.robots, 0.05)
    assert (big.signed_distance(f.robots) >= 0.05).all()
    d = corral.capturing_discs(big, f.robots, 0.05)
    assert d and (d.radii > 0).all()


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6))
def test_soundness_sweep_big(seed):
    """check_capture "captured" never meets verify "escapes" on 10^4-vertex objects."""
    rng = np.random.default_rng(seed)
    A = as_shape(random_star(10_000, seed=seed, amplitude=float(rng.uniform(0.02, 0.2))))
    r = float(rng.uniform(0.02, 0.1))
    W = corral.default_subset(A).width
    for ratio in (0.7, 0.95, 1.05, 1.4):
        g = ratio * (W + 2 * r)
        k = next(k for k in range(3, 200) if g / (2 * np.sin(np.pi / k)) > 1.25 + r)
        P = make_ring(k, g / (2 * np.sin(np.pi / k)), phase=float(rng.uniform(0, 6.3)))
        c = corral.check_capture(A, P, r)
        v = corral.verify(A, P, r)
        if c:
            assert v.status != "escapes"
        if v.status == "escapes":
            assert corral.check_path(A, P, r, v.path).ok


def test_big_convex_object_is_its_own_subset():
    t = 2 * np.pi * np.arange(20_000) / 20_000
    ell = as_shape(np.c_[2 * np.cos(t), np.sin(t)])
    sub = corral.convex_subset(ell)
    assert len(sub.polygon) == 20_000
    assert sub.width == pytest.approx(corral.width(ell).value, rel=1e-12)
    assert sub.bounds[0] <= sub.width <= sub.bounds[1]
