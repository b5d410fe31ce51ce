"""Tests of corral.formation: every strategy captures, fewest is fewest, bounds hold."""

import json
import math
import re

import numpy as np
import pytest
import shapely
from helpers import SQUARE, make_ring
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from corral import examples as ex
from corral.capture import check_capture
from corral.errors import InfeasibleError, InvalidParameterError
from corral.formation import STRATEGIES, formation, min_enclosing_circle
from corral.shapes import as_shape
from corral.subsets import Circle
from corral.tolerance import Tolerance

TOL = Tolerance()
L_SHAPE = ex.l_shape()  # (0,0)-(2,0)-(2,1)-(1,1)-(1,2)-(0,2)
L_SUBSET = [[0, 0], [2, 0], [2, 1], [0, 1]]  # its big rectangle
CONVEX = {
    "square": ex.rectangle(1.0, 1.0),
    "rectangle": ex.rectangle(3.0, 1.0),
    "hexagon": ex.regular_polygon(6),
    "ellipse": ex.ellipse(),
    "thin_triangle": ex.catalogue()["thin_triangle"],
}


def _convex_ccw(P, tol=1e-12):
    e = np.roll(P, -1, 0) - P
    crs = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    lens = np.hypot(*e.T) * np.roll(np.hypot(*e.T), -1)
    return bool((crs >= -tol * lens).all()) and shapely.Polygon(P).is_valid


@pytest.mark.parametrize("name", list(CONVEX))
@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("r", [0.0, 0.07])
def test_convex_every_strategy_captures(name, strategy, r):
    A = CONVEX[name]
    f = formation(A, r, strategy=strategy)
    # independent re-check with a fresh call and the default subset
    assert check_capture(A, f.robots, r)
    assert _convex_ccw(f.robots)
    assert f.n == len(f.robots) >= f.n_min_bound >= 3
    assert f.capture.margins.min() > 0
    # every robot disc clears the object
    d = shapely.distance(A.geometry, shapely.points(f.robots))
    assert (d >= r - 1e-12).all()


NONCONVEX = [(name, s) for name in ("l_shape", "u_shape", "frame", "glyph_A", "glyph_R")
             for s in STRATEGIES] + [("star", "fewest"), ("horse", "fewest")]


@pytest.mark.parametrize("name,strategy", NONCONVEX)
def test_nonconvex_default_subset(name, strategy):
    A = ex.catalogue()[name]
    f = formation(A, 0.05, strategy=strategy)
    assert check_capture(A, f.robots, 0.05, subset=f.subset)
    assert _convex_ccw(f.robots)
    assert f.n >= f.n_min_bound


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_l_shape_explicit_subset(strategy):
    f = formation(L_SHAPE, 0.1, strategy=strategy, subset=L_SUBSET)
    assert check_capture(L_SHAPE, f.robots, 0.1, subset=L_SUBSET)
    # the subset is the big rectangle: W = 1
    assert f.width == pytest.approx(1.0)
    d = shapely.distance(L_SHAPE.geometry, shapely.points(f.robots))
    assert (d >= 0.1 - 1e-12).all()


@pytest.mark.parametrize("name", ["rectangle", "ellipse", "thin_triangle"])
def test_fewest_is_fewest(name):
    A = CONVEX[name]
    counts = {s: formation(A, 0.05, strategy=s).n for s in STRATEGIES}
    assert counts["fewest"] == min(counts.values())
    assert counts["fewest"] < counts["enclosing-circle"]


@pytest.mark.parametrize("name", ["l_shape", "u_shape", "glyph_A"])
def test_fewest_is_fewest_nonconvex(name):
    A = ex.catalogue()[name]
    counts = {s: formation(A, 0.05, strategy=s).n for s in STRATEGIES}
    assert counts["fewest"] == min(counts.values())


@pytest.mark.parametrize("r", [0.0, 0.1, 0.3])
def test_enclosing_circle_analytic(r):
    # the unit square: circle radius sqrt(2)/2 + r (+ the offset margin of D = 1 + 2r)
    f = formation(SQUARE, r, strategy="enclosing-circle")
    D = 1 + 2 * r
    R = math.sqrt(0.5) + r + TOL.formation_offset * D
    n = 3
    while 2 * R * math.sin(math.pi / n) >= D * (1 - TOL.formation_slack):
        n += 1
    assert f.n == n == f.n_min_bound
    assert np.hypot(*(f.robots - 0.5).T) == pytest.approx(np.full(n, R))
    assert f.capture.gaps == pytest.approx(np.full(n, 2 * R * math.sin(math.pi / n)))


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_too_few_robots(strategy):
    f = formation(CONVEX["rectangle"], 0.05, strategy=strategy)
    with pytest.raises(InfeasibleError, match=rf"n={f.n - 1} .*smallest feasible n is {f.n}"):
        formation(CONVEX["rectangle"], 0.05, strategy=strategy, n=f.n - 1)


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_more_robots_spread(strategy):
    A = CONVEX["rectangle"]
    f0 = formation(A, 0.05, strategy=strategy)
    f1 = formation(A, 0.05, strategy=strategy, n=f0.n + 3)
    assert f1.n == f0.n + 3
    assert check_capture(A, f1.robots, 0.05)
    assert f1.margin > f0.margin
    # spread: the largest gap is not much above the mean gap
    g = f1.capture.gaps
    assert g.max() <= 1.5 * g.mean()


def test_lower_bound_formula():
    # rectangle 3 x 1, r = 0.05: perimeter(B_r) = 8 + 2 pi r, D = 1.1
    f = formation(CONVEX["rectangle"], 0.05)
    L = 8 + 2 * math.pi * 0.05
    assert f.n_min_bound == max(3, math.floor(L / 1.1 - 3) + 1)
    # near optimal: within the bound's additive slack (+3) and discretization
    assert f.n <= f.n_min_bound + 5


# radii below ~1e-100 are left out: check_capture's normals degenerate there
# (it answers "not captured", which is sound; reported upstream)
@settings(max_examples=15)
@given(st.floats(0.2, 5.0), st.one_of(st.just(0.0), st.floats(1e-6, 0.5)), st.floats(-3, 3),
       st.floats(0, 2 * math.pi))
def test_rigid_motion_invariance(aspect, r, shift, theta):
    A = ex.rectangle(aspect, 1.0).exterior
    c, s = math.cos(theta), math.sin(theta)
    moved = A @ np.array([[c, s], [-s, c]]) + shift
    f0 = formation(A, r, strategy="enclosing-circle")
    f1 = formation(moved, r, strategy="enclosing-circle")
    assert f0.n == f1.n
    g0 = formation(A, r)
    g1 = formation(moved, r)
    assert abs(g0.n - g1.n) <= 1  # sampling of the curve may differ by a rounding
    assert check_capture(moved, g1.robots, r)


@settings(max_examples=30)
@given(st.lists(st.tuples(st.floats(-10, 10), st.floats(-10, 10)), min_size=3, max_size=30,
                unique=True))
def test_min_enclosing_circle(points):
    P = np.asarray(points)
    i, j = np.triu_indices(len(P), 1)
    # near-duplicates: shapely's reference divides by ~0 there
    assume(np.ptp(P, 0).min() >= 1e-6 and np.hypot(*(P[i] - P[j]).T).min() >= 1e-6)
    c, R = min_enclosing_circle(P)
    assert (np.hypot(*(P - c).T) <= R + 1e-9).all()
    ref = shapely.minimum_bounding_radius(shapely.MultiPoint(P))
    assert R == pytest.approx(ref, rel=1e-9, abs=1e-9)


def test_errors():
    with pytest.raises(InvalidParameterError, match="strategy must be one of"):
        formation(SQUARE, 0.1, strategy="circle")
    with pytest.raises(InvalidParameterError, match=r"n must be an int in \[3, 100000\], got 2"):
        formation(SQUARE, 0.1, n=2)
    with pytest.raises(InvalidParameterError, match="radius must be a finite number >= 0"):
        formation(SQUARE, -1)
    with pytest.raises(InvalidParameterError, match="subset must be convex"):
        formation(L_SHAPE, 0.1, subset=L_SHAPE)
    with pytest.raises(InvalidParameterError, match="subset must lie inside"):
        formation(L_SHAPE, 0.1, subset=[[0, 0], [2, 0], [2, 2], [0, 2]])


def test_to_dict_json():
    f = formation(SQUARE, 0.1)
    d = json.loads(json.dumps(f.to_dict()))
    assert d["n"] == f.n and d["strategy"] == "fewest"
    assert np.allclose(d["robots"], f.robots)
    assert d["capture"]["captured"] is True


@pytest.mark.parametrize("name,strategy", [("square", "fewest"), ("l_shape", "fewest"),
                                           ("glyph_A", "hull"), ("ellipse", "enclosing-circle")])
def test_verify_caged(name, strategy):
    from corral.verify import verify

    A = ex.catalogue()[name]
    f = formation(A, 0.05, strategy=strategy)
    assert verify(A, f.robots, 0.05).status == "caged"


# ----------------------------------------------------------------------------- separation


def _pair_distances(P):
    """All pairwise center distances, brute force (independent of corral)."""
    i, j = np.triu_indices(len(P), 1)
    return np.hypot(*(P[i] - P[j]).T)


def _assert_separated(A, f, r):
    d = _pair_distances(f.robots)
    assert d.min() >= 2 * r * (1 - 1e-9), f"robots {d.min():.6g} apart < 2r = {2 * r}"
    res = check_capture(A, f.robots, r, subset=f.subset)
    assert res, res.reason


L_REFLEX = np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]], dtype=float)


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_l_reflex_corner_robots_apart(strategy):
    # the reported case: two robots 0.066 apart near the reflex corner (1, 1)
    f = formation(L_REFLEX, 0.1, strategy=strategy)
    _assert_separated(L_REFLEX, f, 0.1)
    assert f.n >= f.n_min_bound


@pytest.mark.parametrize("name", list(ex.catalogue()))
@pytest.mark.parametrize("strategy", STRATEGIES)
def test_catalogue_robots_apart(name, strategy, catalogue):
    A = catalogue[name]
    r = 0.1
    f = formation(A, r, strategy=strategy)  # every strategy places robots here
    _assert_separated(A, f, r)
    assert f.n >= f.n_min_bound


@pytest.mark.slow
@pytest.mark.parametrize("name", list(ex.catalogue()))
@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("r", [0.02, 0.2, 0.3])
def test_catalogue_robots_apart_sweep(name, strategy, r, catalogue):
    A = catalogue[name]
    f = formation(A, r, strategy=strategy)  # every strategy places robots here
    _assert_separated(A, f, r)
    try:  # more robots: spread on the same curves (may not exist: _spread is greedy)
        g = formation(A, r, strategy=strategy, n=f.n + 2)
    except InfeasibleError as e:
        assert re.search(r"no placement|overlap|too many", str(e)), str(e)
        return
    _assert_separated(A, g, r)


@pytest.mark.parametrize("strategy", ["hull", "fewest", "subset-circle"])
def test_tight_window_exact_search(strategy):
    # W + 2r = 0.502 and 2r = 0.4: every gap must lie in [0.4, 0.502); greedy
    # farthest jumps miss the closing window, the exact search finds it
    A = ex.catalogue()["glyph_O"]
    f = formation(A, 0.2, strategy=strategy)
    _assert_separated(A, f, 0.2)
    g = f.capture.gaps
    assert (g >= 0.4 * (1 - 1e-9)).all() and (g < f.width + 0.4).all()


def test_enclosing_circle_grows_for_more_robots():
    # unit square, r = 0.3: equal spacing on R0 = sqrt(.5) + r + 1e-3 D keeps
    # 2r apart up to n_max = floor(pi / asin(r / R0)) robots; beyond, the
    # circle grows until the gaps are 2% (of 2r, at most of the window
    # [2r, W + 2r)) above 2r
    r = 0.3
    slack = TOL.formation_slack
    R0 = math.sqrt(0.5) + r + TOL.formation_offset * (1 + 2 * r)
    n_max = math.floor(math.pi / math.asin(r * (1 + slack) / R0))
    f = formation(SQUARE, r, strategy="enclosing-circle", n=n_max)
    assert np.hypot(*(f.robots - 0.5).T) == pytest.approx(np.full(n_max, R0))
    assert _pair_distances(f.robots).min() >= 2 * r
    g = formation(SQUARE, r, strategy="enclosing-circle", n=n_max + 1)
    sep, Dp = 2 * r * (1 + slack), 1.6 * (1 - slack)
    gap = sep + 0.02 * min(Dp - sep, sep)
    R = gap / (2 * math.sin(math.pi / (n_max + 1)))
    assert R > R0
    assert np.hypot(*(g.robots - 0.5).T) == pytest.approx(np.full(n_max + 1, R))
    assert g.capture.gaps == pytest.approx(np.full(n_max + 1, gap))
    assert _pair_distances(g.robots).min() >= 2 * r
    assert check_capture(SQUARE, g.robots, r)


def test_hull_grows_for_many_robots():
    # 60 robots 2r = 0.6 apart do not fit around B_r (perimeter 4 + 0.6 pi):
    # they go on a larger offset of B, with every gap in [2r, W + 2r)
    r = 0.3
    f = formation(SQUARE, r, strategy="hull", n=60)
    assert f.n == 60
    _assert_separated(SQUARE, f, r)
    assert check_capture(SQUARE, f.robots, r)
    g = f.capture.gaps
    assert (g >= 2 * r).all() and (g < 1 + 2 * r).all()
    assert shapely.distance(shapely.Polygon(SQUARE), shapely.points(f.robots)).min() > 1.0


@settings(max_examples=15, deadline=None)
@given(st.floats(0.3, 4.0), st.floats(0.01, 0.6), st.integers(0, 4))
def test_separated_property(aspect, r, extra):
    A = ex.rectangle(aspect, 1.0)
    f = formation(A, r)
    try:
        g = formation(A, r, n=f.n + extra)
    except InfeasibleError as e:
        assert "at least 2r apart" in str(e)
        return
    _assert_separated(A, f, r)
    _assert_separated(A, g, r)


# ----------------------------------------------------------------------------- thin shapes

BAR = np.array([[0, 0], [1, 0], [1, 0.001], [0, 0.001]], dtype=float)
LONG_TRIANGLE = np.array([[0, 0], [10, 0], [0, 0.3]], dtype=float)
SLIVER_RECT = np.array([[0, 0], [1, 0], [1, 1e-3], [0, 1e-3]], dtype=float)
SLIVER_TRIANGLE = np.array([[0, 0], [1, 0], [0.5, 1e-3]], dtype=float)
THIN = [("bar", BAR, 0.1), ("bar", BAR, 1.0),
        ("long_triangle", LONG_TRIANGLE, 0.05), ("long_triangle", LONG_TRIANGLE, 0.5),
        ("sliver_rect", SLIVER_RECT, 0.01), ("sliver_rect", SLIVER_RECT, 0.1),
        ("sliver_rect", SLIVER_RECT, 1.0), ("sliver_triangle", SLIVER_TRIANGLE, 0.002),
        ("sliver_triangle", SLIVER_TRIANGLE, 0.1), ("sliver_triangle", SLIVER_TRIANGLE, 1.0),
        ("bar_tiny", BAR * 1e-6, 1e-7), ("bar_huge", BAR * 1e6, 1e5),
        ("sliver_triangle_tiny", SLIVER_TRIANGLE * 1e-6, 1e-7)]


def _assert_thin_formation(A, f, r):
    """Captured by check_capture with its defaults; discs apart and clear of A
    (brute force and shapely, independent of the formation's own checks)."""
    res = check_capture(A, f.robots, r)
    assert res, res.detail
    d = _pair_distances(f.robots)
    assert d.min() >= 2 * r * (1 - 1e-9), f"robots {d.min():.9g} apart < 2r = {2 * r}"
    clear = shapely.distance(shapely.Polygon(A), shapely.points(f.robots))
    assert clear.min() >= r * (1 - 1e-9)


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("name,A,r", THIN, ids=[f"{t[0]}-r{t[2]:g}" for t in THIN])
def test_thin_shapes_every_strategy(name, A, r, strategy):
    f = formation(A, r, strategy=strategy)
    _assert_thin_formation(A, f, r)
    assert f.n >= f.n_min_bound >= 3
    # gaps within the window [2r, W + 2r)
    assert (f.capture.gaps >= 2 * r * (1 - 1e-9)).all()
    assert (f.capture.gaps < f.width + 2 * r).all()


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_thin_bar_counts(strategy):
    # W = 0.001, r = 0.1: gaps in [0.2, 0.201); B_r is a stadium of perimeter
    # 2 + 0.2 pi, so rings of 14 robots (the hand-placed count) are the
    # tightest; equally spaced on circles around the bar, 19
    f = formation(BAR, 0.1, strategy=strategy)
    assert f.n == {"enclosing-circle": 19, "subset-circle": 19, "hull": 14, "fewest": 14}[strategy]
    # floor((2 + 0.2 pi) / 0.201 - 3) + 1; the circle's own minimum for its strategy
    assert f.n_min_bound == (19 if strategy == "enclosing-circle" else 11)
    g = formation(BAR, 0.1, strategy=strategy, n=f.n + 2)
    _assert_thin_formation(BAR, g, 0.1)
    with pytest.raises(InfeasibleError, match=rf"n={f.n - 1} robots are too few for strategy "
                                              rf"'{strategy}': the smallest feasible n is {f.n}"):
        formation(BAR, 0.1, strategy=strategy, n=f.n - 1)


def test_thin_bar_verified_caged():
    from corral.verify import verify

    f = formation(BAR, 0.1)
    assert verify(BAR, f.robots, 0.1).status == "caged"


@pytest.mark.parametrize("scale", [1e-6, 1e6])
@pytest.mark.parametrize("strategy", STRATEGIES)
def test_thin_scale_invariance(scale, strategy):
    f = formation(LONG_TRIANGLE, 0.5, strategy=strategy)
    g = formation(LONG_TRIANGLE * scale, 0.5 * scale, strategy=strategy)
    assert g.n == f.n
    assert g.robots / scale == pytest.approx(f.robots, rel=1e-6, abs=1e-9)
    _assert_thin_formation(LONG_TRIANGLE * scale, g, 0.5 * scale)


@pytest.mark.parametrize("strategy", STRATEGIES)
def test_no_room_between_2r_and_w_plus_2r(strategy):
    # W = 1e-8 < 2 * 1e-7 * 2r: no gap is both >= 2r (and a hair) and < W + 2r
    # (less a hair); the message names the strategy, n and the reason
    bar = [[0, 0], [1, 0], [1, 1e-8], [0, 1e-8]]
    with pytest.raises(InfeasibleError, match=rf"strategy '{strategy}' cannot place any number "
                                              r"of robots of radius 0\.1: .*2r = 0\.2 apart"
                                              r".*W \+ 2r = 0\.2 apart"):
        formation(bar, 0.1, strategy=strategy)
    with pytest.raises(InfeasibleError, match=rf"strategy '{strategy}' cannot place n=20 "):
        formation(bar, 0.1, strategy=strategy, n=20)


# ----------------------------------------------------------------------------- holes


def _annulus(outer=1.0, inner=0.9, m=64):
    return as_shape({"exterior": make_ring(m, outer).tolist(),
                     "holes": [make_ring(m, inner)[::-1].tolist()]})


@pytest.mark.parametrize("strategy", STRATEGIES)
@pytest.mark.parametrize("r", [0.05, 0.3])
def test_annulus_robots_outside(strategy, r):
    A = _annulus()
    f = formation(A, r, strategy=strategy)
    # never inside the exterior ring (so never in the hole), discs clear of it
    outer = shapely.Polygon(A.exterior)
    assert not shapely.contains_xy(outer, f.robots[:, 0], f.robots[:, 1]).any()
    assert shapely.distance(outer, shapely.points(f.robots)).min() >= r * (1 - 1e-9)
    assert f.n <= 4
    res = check_capture(A, f.robots, r)
    assert res and res.holes_filled
    # the subset is that of the filled annulus: a disc of width ~2
    assert f.width == pytest.approx(2 * math.cos(math.pi / 64), rel=1e-6)


def test_annulus_verified_caged():
    from corral.verify import verify

    A = _annulus()
    f = formation(A, 0.1)
    assert f.n == 3
    assert verify(A, f.robots, 0.1).status == "caged"


def test_frame_robots_outside():
    # the catalogue's frame: a square with a square hole; robots stay outside
    A = ex.catalogue()["frame"]
    f = formation(A, 0.1, strategy="hull")
    assert not shapely.contains_xy(shapely.Polygon(A.exterior), f.robots[:, 0],
                                   f.robots[:, 1]).any()
    assert check_capture(A, f.robots, 0.1)


# ----------------------------------------------------------------------------- determinism

_DET_CASES = [("glyph_A", "fewest"), ("l_shape", "hull"), ("u_shape", "subset-circle"),
              ("star", "fewest")]


def _det_robots():
    out = {}
    for name, strategy in _DET_CASES:
        out[f"{name}/{strategy}"] = formation(ex.catalogue()[name], 0.05,
                                              strategy=strategy).robots.tolist()
    out["bar/fewest"] = formation(BAR, 0.1).robots.tolist()
    return out


def test_deterministic_in_process_and_across_processes():
    import subprocess
    import sys

    first, second = _det_robots(), _det_robots()
    assert first == second
    code = ("import json, numpy as np\n"
            "from corral import examples as ex\n"
            "from corral.formation import formation\n"
            f"cases = {_DET_CASES!r}\n"
            "out = {f'{n}/{s}': formation(ex.catalogue()[n], 0.05, strategy=s).robots.tolist()"
            " for n, s in cases}\n"
            f"out['bar/fewest'] = formation({BAR.tolist()!r}, 0.1).robots.tolist()\n"
            "print(json.dumps(out))\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, timeout=120)
    assert json.loads(done.stdout) == first
    for name, strategy in _DET_CASES:  # and the default check agrees
        A = ex.catalogue()[name]
        assert check_capture(A, first[f"{name}/{strategy}"], 0.05)


# ----------------------------------------------------------------------------- results


def test_formation_is_read_only_and_truthy(square):
    f = formation(square, 0.1, strategy="hull")
    assert bool(f) is True and f.capture
    for name in ("robots", "subset", "curve"):
        arr = getattr(f, name)
        assert not arr.flags.writeable, name
        with pytest.raises(ValueError, match="read-only"):
            arr[0, 0] = 5.0
    assert f.curve.shape[1] == 2 and len(f.curve) > f.n


def test_min_enclosing_circle_is_a_circle():
    P = make_ring(7, 2.0, center=(1.0, -3.0), phase=0.3)
    circle = min_enclosing_circle(P)
    assert isinstance(circle, Circle)
    center, R = circle  # unpacks
    assert center is circle.center and R == circle.radius
    assert center == pytest.approx([1.0, -3.0], abs=1e-12) and R == pytest.approx(2.0, rel=1e-12)
    assert not center.flags.writeable
    # the order of the construction does not change the circle
    other = min_enclosing_circle(P, rng=np.random.default_rng(5))
    assert other.center == pytest.approx(center, abs=1e-12)
    assert other.radius == pytest.approx(R, rel=1e-12)
    with pytest.raises(InvalidParameterError, match="rng must be a numpy Generator"):
        min_enclosing_circle(P, rng=-1)
    with pytest.raises(InvalidParameterError, match=r"points must have shape \(n, 2\)"):
        min_enclosing_circle([1.0, 2.0, 3.0])


# ----------------------------------------------------------------------------- tolerance


@pytest.mark.parametrize("offset", [0.0, 0.01, 0.1])
def test_tolerance_offset_moves_the_circle(square, offset):
    # the enclosing circle of the unit square grows by formation_offset (W + 2r)
    r = 0.1
    f = formation(square, r, strategy="enclosing-circle",
                  tolerance=Tolerance(formation_offset=offset))
    R = math.sqrt(0.5) + r + offset * (1 + 2 * r)
    assert np.hypot(*(f.robots - 0.5).T) == pytest.approx(np.full(f.n, R), rel=1e-12)


def test_tolerance_slack_empties_the_window(square):
    # 2r = 2 and W + 2r = 3: a slack of 25% on both sides leaves no gap length
    slack = Tolerance(formation_slack=0.25)
    with pytest.raises(InfeasibleError, match=r"no room .*tolerance\.formation_slack = 0\.25"):
        formation(square, 1.0, tolerance=slack)
    f = formation(square, 1.0, tolerance=Tolerance(formation_slack=0.1))  # 2.2 < 2.7: room
    g = f.capture.gaps
    assert (g >= 2.2).all() and (g < 2.7).all()


def test_tolerance_turn_needs_more_robots():
    # gaps whose arcs turn by less than pi - 3 = 0.14 rad around a near-disc
    disc = ex.regular_polygon(64, 1.0)
    plain = formation(disc, 0.01, strategy="hull")
    f = formation(disc, 0.01, strategy="hull", tolerance=Tolerance(formation_turn=3.0))
    assert plain.n <= 4 and f.n >= 30
    assert check_capture(disc, f.robots, 0.01)


def test_tolerance_margin_of_the_check_is_kept():
    # a check margin of 1e-3 (W + 2r) narrows the bar's window [0.2, 0.201):
    # the formation keeps its gaps below it; 1e-2 leaves no room at all
    tol = Tolerance(rel=1e-3)
    f = formation(BAR, 0.1, tolerance=tol)
    assert check_capture(BAR, f.robots, 0.1, tolerance=tol)
    assert f.capture.gaps.max() < 0.201 * (1 - 1e-3)
    with pytest.raises(InfeasibleError, match="cannot place any number of robots.*margin 0.00201"):
        formation(BAR, 0.1, tolerance=Tolerance(rel=1e-2))
