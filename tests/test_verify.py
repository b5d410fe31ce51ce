"""Tests of corral.verify: the caging proof, escape paths and check_path."""

from __future__ import annotations

import importlib
import json

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from corral.capture import check_capture
from corral.errors import InvalidParameterError
from corral.examples import glyph
from corral.shapes import as_shape, transform_points
from corral.tolerance import Tolerance
from corral.verify import (
    PATH_REASONS,
    STATUSES,
    VERDICT_REASONS,
    PathCheck,
    Verdict,
    _clearances,
    _grown_inside,
    _min_clearances,
    _Scene,
    check_path,
    verify,
)
from corral.width import width

verify_module = importlib.import_module("corral.verify")  # corral.verify is also the function

RECT = np.array([[-1.0, -0.5], [1.0, -0.5], [1.0, 0.5], [-1.0, 0.5]])
L_SHAPE = np.array([[0, 0], [2, 0], [2, 0.8], [0.8, 0.8], [0.8, 2], [0, 2]], float)
FRAME = {"exterior": [[-2, -2], [2, -2], [2, 2], [-2, 2]],
         "holes": [[[-1, -1], [1, -1], [1, 1], [-1, 1]]]}
_STAR_T = np.linspace(0, 2 * np.pi, 10, endpoint=False)
_STAR_R = np.where(np.arange(10) % 2 == 0, 1.0, 0.45)
STAR = np.c_[_STAR_R * np.cos(_STAR_T), _STAR_R * np.sin(_STAR_T)]
TRI = np.array([[0.0, 0.0], [1.5, 0.2], [0.4, 1.1]])
GLYPH = glyph("B", size=3.0)                          # 235 vertices, two holes
BAR = np.array([[-5.0, -0.2], [5.0, -0.2], [5.0, 0.2], [-5.0, 0.2]])


def ring(n, radius, center=(0.0, 0.0), phase=0.0):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False) + phase
    return np.c_[center[0] + radius * np.cos(a), center[1] + radius * np.sin(a)]


def ring_with_gap(shape, n, ratio, r, phase=0.1):
    """n robots on a circle about the shape's centre with gap ratio * (W + 2r)."""
    W = width(shape).value
    g = ratio * (W + 2 * r)
    c = 0.5 * (np.min(shape, 0) + np.max(shape, 0))
    return ring(n, g / (2 * np.sin(np.pi / n)), c, phase)


def assert_escape(shape, robots, r, v):
    assert v.status == "escapes", v.detail
    assert v.reason in VERDICT_REASONS[1:5]
    assert v.path.shape[1] == 3 and len(v.path) >= 1
    np.testing.assert_array_equal(v.path[0], [0.0, 0.0, 0.0])
    chk = check_path(shape, robots, r, v.path)
    assert chk.ok, chk.detail
    assert chk.exits


# ----------------------------------------------------------------------------- hand cases


def test_rectangle_tight_ring_is_caged():
    robots = ring(12, 1.6)
    assert np.hypot(*(robots[1] - robots[0])) == pytest.approx(0.8282, abs=1e-3)
    v = verify(RECT, robots, 0.0)
    assert v.status == "caged" and bool(v) and v.caged
    assert v.path.shape == (0, 3)
    assert v.reason == "caged-proof" and "proven" in v.detail
    assert v.slices >= v.intervals >= 32 and v.finest <= 2 * np.pi / 32


def test_rectangle_loose_ring_escapes():
    robots = ring(8, 1.8)
    assert np.hypot(*(robots[1] - robots[0])) == pytest.approx(1.3777, abs=1e-3)
    v = verify(RECT, robots, 0.0)
    assert not v and not v.caged
    assert_escape(RECT, robots, 0.0, v)
    assert v.reason == "translation-escape"


@pytest.mark.parametrize("n, R, status, reason", [(10, 1.7, "caged", "caged-proof"),
                                                  (6, 2.4, "escapes", "straight-escape"),
                                                  (7, 2.0, "escapes", "translation-escape")])
def test_l_shape_tight_and_loose(n, R, status, reason):
    robots = ring(n, R, (0.8, 0.8))
    v = verify(L_SHAPE, robots, 0.1)
    assert (v.status, v.reason) == (status, reason), v.detail
    if status == "escapes":
        assert_escape(L_SHAPE, robots, 0.1, v)


@pytest.mark.parametrize("r", [0.0, 0.3, 0.99])
def test_robot_inside_hole_cages(r):
    v = verify(FRAME, [[0.0, 0.0]], r)
    assert v.status == "caged", v.detail


def test_robot_outside_frame_escapes_immediately():
    v = verify(FRAME, [[3.0, 0.0]], 0.3)
    assert_escape(FRAME, [[3.0, 0.0]], 0.3, v)
    assert v.reason == "separated" and v.path.shape == (1, 3) and v.slices == 0


@pytest.mark.parametrize("g, status, reason", [(1e-6, "caged", "caged-proof"),
                                               (0.18, "caged", "caged-proof"),
                                               (0.22, "escapes", "translation-escape")])
def test_disc_ring_with_narrow_openings(g, status, reason):
    """Discs r = 0.5 whose rims are g apart around a 0.2 square (W = 0.2);
    at g = 0.22 the square turns in place to face a gap (22.5 deg), then
    slips out."""
    n, r = 8, 0.5
    robots = ring(n, (2 * r + g) / (2 * np.sin(np.pi / n)))
    sq = np.array([[-0.1, -0.1], [0.1, -0.1], [0.1, 0.1], [-0.1, 0.1]])
    v = verify(sq, robots, r)
    assert (v.status, v.reason) == (status, reason), v.detail
    if status == "escapes":
        assert_escape(sq, robots, r, v)


def test_robots_touching_the_object():
    """Four robots exactly touching the square's sides: the start is valid."""
    sq = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    r = 0.5
    robots = np.array([[1.5, 0.0], [0.0, 1.5], [-1.5, 0.0], [0.0, -1.5]])
    assert verify(sq, robots, r).status == "caged"
    v = verify(sq, robots[:2], r)
    assert_escape(sq, robots[:2], r, v)
    # three robots leave a channel exactly as wide as the square: an escape only
    # in permanent contact with two robots, which no clearance bound certifies
    assert verify(sq, robots[:3], r, max_slices=100).status in ("unknown", "escapes")


def test_point_robots_touching_a_vertex():
    v = verify(RECT, np.array([[1.0, 0.5], [-3.0, 0.0]]), 0.0)
    assert_escape(RECT, np.array([[1.0, 0.5], [-3.0, 0.0]]), 0.0, v)


def test_start_in_collision_names_the_robot():
    robots = ring(8, 1.8)
    robots[3] = [0.2, 0.1]
    with pytest.raises(InvalidParameterError, match="robot 3 .* overlaps the object"):
        verify(RECT, robots, 0.0)
    with pytest.raises(InvalidParameterError, match="robot 0 .*by 0.1"):
        verify(RECT, [[1.3, 0.0]], 0.4)


@pytest.mark.parametrize("kw, msg", [
    ({"resolution": 2}, "resolution must be an int >= 4, got 2"),
    ({"max_slices": 3}, "max_slices must be an int >= 32, got 3"),
    ({"resolution": "x"}, "resolution must be an int >= 4"),
    ({"resolution": True}, "resolution must be an int >= 4, got True"),
    ({"max_slices": 100.0}, "max_slices must be an int >= 32, got 100.0"),
    ({"rng": -1}, "rng must be a numpy Generator, an int >= 0 or None, got -1"),
    ({"rng": 1.5}, "rng must be a numpy Generator"),
    ({"progress": 3}, "progress must be callable or None, got 3"),
    ({"tolerance": Tolerance(proof_margin=0.0)}, r"tolerance.proof_margin must be >= 1e-11"),
    ({"tolerance": "tight"}, "tolerance must be a Tolerance or a float"),
])
def test_bad_parameters(kw, msg):
    with pytest.raises(InvalidParameterError, match=msg):
        verify(RECT, ring(8, 1.8), 0.0, **kw)


@pytest.mark.parametrize("radius, msg", [(-0.1, "radius must be a finite number >= 0"),
                                         (True, "radius must be a number >= 0, got True"),
                                         (None, "radius must be a number >= 0, got None")])
def test_bad_radius(radius, msg):
    with pytest.raises(InvalidParameterError, match=msg):
        verify(RECT, ring(8, 1.8), radius)
    with pytest.raises(InvalidParameterError, match=msg):
        check_path(RECT, ring(8, 1.8), radius, [[0, 0, 0]])


def test_radius_and_path_are_required():
    with pytest.raises(TypeError, match="radius"):
        verify(RECT, ring(8, 1.8))
    with pytest.raises(TypeError, match="path"):
        check_path(RECT, ring(8, 1.8), 0.0)
    with pytest.raises(TypeError):
        verify(RECT, ring(8, 1.8), 0.0, 32)   # everything after radius is keyword-only


def test_tiny_budget_gives_unknown_not_a_wrong_answer():
    robots = ring_with_gap(RECT, 12, 0.995, 0.0)
    v = verify(RECT, robots, 0.0, resolution=8, max_slices=40)
    assert (v.status, v.reason) == ("unknown", "budget-spent")
    assert "slice budget is spent" in v.detail
    assert 8 <= v.slices <= 40 and v.path.shape == (0, 3) and v.check is None
    assert not v


def test_finest_resolution_gives_unknown(monkeypatch):
    """No interval may be halved: the same ring is left undecided, for that reason."""
    monkeypatch.setattr(verify_module, "_MAX_LEVEL", 0)
    v = verify(RECT, ring_with_gap(RECT, 12, 0.995, 0.0), 0.0, resolution=8)
    assert (v.status, v.reason) == ("unknown", "finest-resolution")
    assert "finest resolution is reached" in v.detail
    assert v.slices == v.intervals == 8


def test_lost_start_gives_unknown(monkeypatch):
    """If the outer approximation ever lost the start, the answer is no claim."""
    monkeypatch.setattr(verify_module, "_outer_reach", lambda sc, slices: None)
    v = verify(RECT, ring(12, 1.6), 0.0)
    assert (v.status, v.reason) == ("unknown", "lost") and not v
    assert "no claim" in v.detail


def test_reason_codes_are_documented():
    assert STATUSES == ("caged", "escapes", "unknown")
    assert len(set(VERDICT_REASONS)) == len(VERDICT_REASONS) == 8
    assert PATH_REASONS == ("ok", "collision", "ends-inside", "undecided", "empty")


def test_verdict_is_read_only_and_repeatable():
    robots = ring(8, 1.8)
    v = verify(RECT, robots, 0.0)
    with pytest.raises(ValueError, match="read-only"):
        v.path[0, 0] = 1.0
    with pytest.raises(AttributeError):
        v.status = "caged"
    w = verify(RECT, robots, 0.0, rng=np.random.default_rng(0))
    d, e = v.to_dict(), w.to_dict()
    d.pop("elapsed"), e.pop("elapsed")
    assert d == e


def test_verdict_to_dict_is_json_and_progress_is_called():
    calls = []
    robots = ring(8, 1.8)
    v = verify(RECT, robots, 0.0)
    d = json.loads(json.dumps(v.to_dict()))
    assert d["status"] == "escapes" and len(d["path"]) == len(v.path)
    assert (d["reason"], d["detail"]) == (v.reason, v.detail)
    assert d["check"]["ok"] is True and d["check"]["reason"] == "ok"
    assert isinstance(v, Verdict) and isinstance(v.check, PathCheck)
    c = verify(RECT, ring(12, 1.6), 0.0, progress=lambda a, b: calls.append((a, b)))
    assert json.loads(json.dumps(c.to_dict()))["status"] == "caged"
    assert len(calls) >= 2                                   # a refinement round, the verdict
    # the decided fraction of the orientation circle: in [0, 1], never falling, 1 at the end
    assert calls and all(0.0 <= a <= b == 1.0 for a, b in calls)
    assert [a for a, _ in calls] == sorted(a for a, _ in calls)
    assert calls[-1] == (1.0, 1.0)


# ----------------------------------------------------------------------------- thresholds


@pytest.mark.parametrize("shape", [RECT, TRI], ids=["rect", "tri"])
@pytest.mark.parametrize("r", [0.0, 0.2])
def test_gap_threshold_for_convex_objects(shape, r):
    """Rings with gap 0.97 (W + 2r) are proven caged, 1.05 (W + 2r) escape."""
    tight = ring_with_gap(shape, 8, 0.97, r)
    assert verify(shape, tight, r).reason == "caged-proof"
    loose = ring_with_gap(shape, 8, 1.05, r)
    v = verify(shape, loose, r)
    assert_escape(shape, loose, r, v)


# ----------------------------------------------------------------------------- soundness


def _random_convex(rng):
    k = rng.integers(3, 9)
    pts = rng.normal(size=(k + 6, 2)) * rng.uniform(0.3, 1.0, size=2)
    return np.asarray(shapely.convex_hull(shapely.multipoints(pts)).exterior.coords)[:-1]


def _random_scene(rng):
    A = _random_convex(rng)
    n = int(rng.integers(4, 11))
    r = float(rng.choice([0.0, rng.uniform(0.02, 0.3)]))
    P = ring_with_gap(A, n, rng.uniform(0.7, 1.15), r, phase=rng.uniform(0, 2 * np.pi))
    P += rng.normal(scale=0.03, size=P.shape)
    return A, P, r


def _valid(A, P, r):
    return _clearances(as_shape(A), P, r, np.zeros((1, 3))).min() > 0


def _attack(seed, count, **kw):
    """``count`` random valid scenes: an escape found by verify is checked
    exactly and never contradicts a captured verdict of check_capture, and
    no captured scene is shown escaping.  Returns how many were captured."""
    rng = np.random.default_rng(seed)
    seen = captured = 0
    while seen < count:
        A, P, r = _random_scene(rng)
        if not _valid(A, P, r):
            continue
        seen += 1
        cap = check_capture(A, P, r)
        v = verify(A, P, r, **kw)
        if v.status == "escapes":
            assert check_path(A, P, r, v.path).ok
            assert not cap, f"capture.py says captured but an escape exists: {A=} {P=} {r=}"
        captured += bool(cap)
    return captured


def test_captured_is_never_escapes_random():
    assert _attack(7, 100, resolution=16, max_slices=240) >= 25


@pytest.mark.slow
def test_captured_is_never_escapes_sweep():
    _attack(11, 1500)


@settings(max_examples=8, deadline=None)
@given(x=st.floats(-50, 50), y=st.floats(-50, 50), th=st.floats(-np.pi, np.pi),
       case=st.sampled_from(["caged", "escapes"]))
def test_verdict_invariant_under_rigid_motion(x, y, th, case):
    robots = ring(12, 1.6) if case == "caged" else ring(8, 1.8)
    q = (x, y, th)
    A2 = transform_points(RECT, q)
    P2 = transform_points(robots, q)
    v = verify(A2, P2, 0.0)
    assert v.status == case
    if case == "escapes":
        assert_escape(A2, P2, 0.0, v)


@pytest.mark.parametrize("shape", [RECT, L_SHAPE, STAR, FRAME], ids=["rect", "L", "star", "frame"])
@pytest.mark.parametrize("r", [0.0, 0.05, 0.4])
@pytest.mark.parametrize("level", [0, 2])
def test_outer_slice_contains_every_free_pose(shape, r, level):
    """Random valid poses land in the outer free region of their slice."""
    rng = np.random.default_rng(3)
    A = as_shape(shape)
    P = ring(7, 2.2, (0.3, 0.2)) * [1.0, 0.8]
    P = np.vstack([P, [[0.1, 0.05]]]) if shape is FRAME else P
    if shape is FRAME:
        P = np.vstack([ring(9, 3.2), [[0.1, 0.05]]])
    sc = _Scene(A, P, r, 8, Tolerance())
    outer, _ = sc.shapes(level)
    n_int = 8 * 2 ** level
    hits = 0
    for k in rng.choice(n_int, size=3, replace=False):
        a, b = sc.interval(level, int(k))
        parts, _ = sc.free(outer, 0.5 * (a + b))
        U = shapely.union_all(parts)
        th = rng.uniform(a, b, size=400)
        t_int = rng.uniform(-sc.R * 0.9, sc.R * 0.9, size=(400, 2))
        # internal translation -> given pose
        poses = sc.to_given(t_int, th)
        cl = _clearances(A, P, r, poses).min(1)
        free = cl >= 0
        hits += int(free.sum())
        assert shapely.covers(U, shapely.points(t_int[free])).all()
    assert hits > 200


def test_outer_contains_touching_poses():
    """Poses at exact contact (r = 0 and r > 0) are inside the outer region."""
    A = as_shape(RECT)
    for r in (0.0, 0.3):
        P = np.array([[1.0 + r, 0.0], [-1.0 - r, 0.2], [0.0, 0.5 + r]])
        sc = _Scene(A, P, r, 8, Tolerance())
        for level in (0, 3):
            outer, _ = sc.shapes(level)
            for k in (0, 1, 8 * 2 ** level - 1):
                a, b = sc.interval(level, k)
                if not a <= 0 <= b:
                    continue
                parts, _ = sc.free(outer, 0.5 * (a + b))
                assert shapely.covers(shapely.union_all(parts), shapely.Point(*sc.t0))


@pytest.mark.parametrize("shape", [L_SHAPE, STAR, FRAME, GLYPH], ids=["L", "star", "frame", "B"])
@pytest.mark.parametrize("s", [0.01, 0.2, 0.7])
def test_grown_shape_lies_inside_true_sum(shape, s):
    g = as_shape(shape).geometry
    G = _grown_inside(g, s)
    pts = _sample_inside(G, 4000)
    assert (shapely.distance(g, shapely.points(pts)) <= s * (1 + 1e-12)).all()
    # and it is close to the true sum (area within 1%)
    assert G.area > 0.99 * g.buffer(s, quad_segs=64).area


@pytest.mark.parametrize("shape", [L_SHAPE, STAR, FRAME], ids=["L", "star", "frame"])
@pytest.mark.parametrize("r, level", [(0.0, 2), (0.0, 4), (0.05, 2)])
def test_eroded_outer_shape_lies_inside_true_erosion(shape, r, level):
    """With r < eps the outer shape is an erosion by eps - r (and the proof
    margin): every point of it lies that deep inside the object."""
    A = as_shape(shape)
    sc = _Scene(A, ring(9, 3.2), r, 8, Tolerance())
    e = sc.eps(level) - r
    assert e > 0
    E = sc.shapes(level).outer
    assert not E.is_empty
    pts = _sample_inside(E, 4000)
    g = sc.geom
    assert shapely.contains_xy(g, pts[:, 0], pts[:, 1]).all()
    assert (shapely.distance(g.boundary, shapely.points(pts)) >= e + sc.mu_out).all()
    # and not much smaller than the true erosion
    assert E.area > 0.99 * g.buffer(-(e + sc.mu_out), quad_segs=64).area


def test_proof_margin_is_taken_from_the_tolerance():
    A = as_shape(RECT)
    wide = _Scene(A, ring(8, 1.8), 0.1, 8, Tolerance(proof_margin=1e-3))
    default = _Scene(A, ring(8, 1.8), 0.1, 8, Tolerance())
    for sc, margin in ((wide, 1e-3), (default, 1e-8)):
        # the rounding term is rounded up to a step of the margin (scenes share shapes)
        assert margin * sc.L + 1e-12 * sc.R <= sc.mu_out
        assert sc.mu_out <= margin * sc.L * (1 + verify_module._MARGIN_STEP) + 1e-12 * sc.R
    assert wide.shapes(3).outer.area < default.shapes(3).outer.area
    # a larger margin can only make the proof harder, never wrong
    assert verify(RECT, ring(12, 1.6), 0.0, tolerance=Tolerance(proof_margin=1e-3)).status in (
        "caged", "unknown")


@pytest.mark.parametrize("level", [0, 2])
def test_a_thinned_outer_shape_lies_inside_the_true_sum(level):
    """The proof's outer shape of a glyph (hundreds of vertices once grown) is
    thinned to at most half the vertices where a fiftieth of ``eps`` allows it
    (the coarse level), still inside ``A (+) D(r - eps)`` less the proof margin,
    and within that of the unthinned one; else it is kept."""
    A = as_shape(GLYPH)
    sc = _Scene(A, ring(16, 3.0) + 1.5, 0.2, 32, Tolerance())
    s = sc.r - sc.eps(level) - sc.mu_out
    assert s > 0
    full = _grown_inside(sc.geom, s)
    E = sc.shapes(level).outer
    n, m = shapely.get_num_coordinates(E), shapely.get_num_coordinates(full)
    assert 2 * n <= m if level == 0 else n in (m, *range(m // 2 + 1))
    pts = _sample_inside(E, 4000)
    assert shapely.covers(full, shapely.points(pts)).all()
    assert (shapely.distance(sc.geom, shapely.points(pts)) <= s * (1 + 1e-12)).all()
    assert shapely.hausdorff_distance(E.exterior, full.exterior) <= 0.021 * sc.eps(level)


def test_an_outer_shape_corral_does_not_accept_is_kept_as_it_is():
    """A grown outline can come out of GEOS with a hole touching the outline at
    a vertex: valid for GEOS, refused by corral's shapes; it is used unthinned
    (the horse's squeeze once failed here)."""
    from corral.errors import InvalidShapeError
    from corral.verify import _fewer_vertices

    t = np.linspace(0, 2 * np.pi, 100, endpoint=False)
    hole = [(2.0, 0.0), (1.0, 0.3), (1.0, -0.3)]
    g = shapely.Polygon(np.c_[2 * np.cos(t), 2 * np.sin(t)], [hole])
    assert g.is_valid
    with pytest.raises(InvalidShapeError):
        as_shape(g)
    assert _fewer_vertices(g, 0.01) is g
    assert _fewer_vertices(shapely.Polygon(np.c_[2 * np.cos(t), 2 * np.sin(t)]), 0.01).area > 0


def _sample_inside(G, k):
    rng = np.random.default_rng(0)
    x0, y0, x1, y1 = G.bounds
    pts = rng.uniform([x0, y0], [x1, y1], size=(k * 4, 2))
    pts = pts[shapely.contains_xy(G, pts[:, 0], pts[:, 1])]
    # include the vertices, where the error of a polygonal buffer is largest
    return np.vstack([pts[:k], shapely.get_coordinates(G)])


# ----------------------------------------------------------------------------- check_path


SQ = np.array([[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]])


def test_check_path_analytic_clearance():
    res = check_path(SQ, [[0.0, 1.0], [0.0, -1.0]], 0.2, [[0, 0, 0], [3, 0, 0]])
    assert res.ok and res.reason == "ok" and res.exits
    assert res.clearance == pytest.approx(0.3, abs=1e-9)
    assert 0 < res.bound <= res.clearance
    assert "certified clearance" in res.detail and res.samples >= 2


def test_check_path_without_robots_is_free():
    res = check_path(SQ, np.zeros((0, 2)), 0.3, [[0, 0, 0], [1, 0, 0]])
    assert res.ok and res.exits and res.clearance == np.inf and res.samples == 2


def test_check_path_undecided_when_samples_run_out():
    """A turning motion that grazes a robot needs many samples: with few, no claim."""
    robots = [[1.0, 0.5 + 0.2 + 2e-3]]
    path = [[0, 0, 0], [2, 0, 1e-3]]
    res = check_path(SQ, robots, 0.2, path, require_exit=False, max_samples=20)
    assert not res and res.reason == "undecided" and res.bound == -np.inf
    assert "within 20 samples" in res.detail and res.samples <= 20
    full = check_path(SQ, robots, 0.2, path, require_exit=False)
    assert full.ok and 0 < full.bound <= 2e-3 and full.samples > 20


def test_check_path_grazing_translation_is_exact():
    """A pure translation is certified by the robots' exact paths in the
    object's frame: two samples, the bound equal to the true clearance."""
    robots = [[1.0, 0.5 + 0.2 + 1e-4], [1.5, -0.5 - 0.2 - 3e-4]]
    path = [[0, 0, 0], [1.0, 0, 0], [2, 0, 0]]
    res = check_path(SQ, robots, 0.2, path, require_exit=False)
    assert res.ok and res.samples == 3
    assert res.bound == pytest.approx(1e-4, abs=1e-12) and res.bound <= res.clearance
    hit = check_path(SQ, [[1.0, 0.5 + 0.2 - 1e-4]], 0.2, path, require_exit=False)
    assert not hit and hit.reason == "collision"
    # a point robot whose path crosses the object: distance zero is no clearance
    point = check_path(SQ, [[0.0, 0.0]], 0.0, [[-2, 0, 0], [2, 0, 0]], require_exit=False)
    assert not point and point.reason == "collision"


def test_check_path_finds_collision_between_samples():
    """Both poses are free but the straight motion passes through the robot."""
    res = check_path(SQ, [[2.0, 0.0]], 0.1, [[0, 0, 0], [4, 0, 0]], require_exit=False)
    assert not res and res.reason == "collision"
    assert res.index == 0 and res.clearance < 0
    assert "inside segment 0" in res.detail and res.bound == -np.inf


def test_check_path_collision_at_a_given_pose_names_robot_and_pose():
    res = check_path(SQ, [[5.0, 5.0], [2.0, 0.0]], 0.1, [[0, 0, 0], [1, 0, 0], [2, 0, 0]],
                     require_exit=False)
    assert res.reason == "collision" and res.index == 1
    assert res.detail == "robot 1 overlaps the object at pose 2 by 0.6"
    assert res.clearance == pytest.approx(-0.6)


def test_check_path_rotation_collision():
    """Rotating the square by 45 deg sweeps its corner through a robot."""
    robots = [[0.6, 0.0]]
    ok = check_path(SQ, robots, 0.0, [[0, 0, 0]], require_exit=False)
    assert ok.ok
    res = check_path(SQ, robots, 0.0, [[0, 0, 0], [0, 0, np.pi / 4]], require_exit=False)
    assert res.reason == "collision"


def test_check_path_end_inside_is_not_an_escape():
    robots = ring(8, 1.8)
    res = check_path(RECT, robots, 0.0, [[0, 0, 0], [0.1, 0, 0]])
    assert res.reason == "ends-inside" and not res.exits
    assert check_path(RECT, robots, 0.0, [[0, 0, 0], [0.1, 0, 0]], require_exit=False).ok


def test_check_path_bad_input():
    with pytest.raises(InvalidParameterError, match=r"path must have shape \(k, 3\)"):
        check_path(SQ, [[2.0, 0.0]], 0.1, [[0, 0]])
    with pytest.raises(InvalidParameterError, match="path must be finite"):
        check_path(SQ, [[2.0, 0.0]], 0.1, [[0, 0, np.nan]])
    with pytest.raises(InvalidParameterError, match="max_samples must be an int >= 1, got 0"):
        check_path(SQ, [[2.0, 0.0]], 0.1, [[0, 0, 0]], max_samples=0)
    with pytest.raises(InvalidParameterError, match="require_exit must be True or False"):
        check_path(SQ, [[2.0, 0.0]], 0.1, [[0, 0, 0]], require_exit="yes")
    empty = check_path(SQ, [[2.0, 0.0]], 0.1, np.zeros((0, 3)))
    assert not empty and empty.reason == "empty" and empty.samples == 0


# ----------------------------------------------------------------------------- plotting


def test_plot_verdict_and_gif(tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib.pyplot as plt
    from PIL import Image

    from corral.plot import animate_escape, plot_verdict

    robots = ring(8, 1.8)
    v = verify(RECT, robots, 0.0)
    fig, ax = plt.subplots()
    assert plot_verdict(RECT, robots, 0.0, v, ax=ax, ghosts=3) is ax
    assert len(ax.patches) == 1 + 3 and len(ax.lines) == 1   # object, ghosts; track
    assert len(ax.collections) == 1                          # the point robots
    np.testing.assert_allclose(ax.patches[0].get_path().vertices[:4], RECT)
    assert "escapes" in ax.get_title()
    plt.close(fig)
    out = animate_escape(RECT, robots, 0.0, v, tmp_path / "esc.gif", fps=10, frames=12)
    with Image.open(out) as im:
        assert im.n_frames == 12
    caged = verify(RECT, ring(12, 1.6), 0.0)
    with pytest.raises(InvalidParameterError, match="must be an escape"):
        animate_escape(RECT, ring(12, 1.6), 0.0, caged, tmp_path / "no.gif")


# ----------------------------------------------------------------------------- caged_region

from corral.verify import REGION_REASONS, CagedRegion, caged_region  # noqa: E402

SQ2 = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
#: Robots of radius 0.1 at the square's edge midpoints, 0.05 away, and at its
#: corners: at theta = 0 the square translates within [-0.05, 0.05]^2.
PLAY = 0.05
BOXED = np.vstack([(1.1 + PLAY) * np.array([[1, 0], [0, 1], [-1, 0], [0, -1]]),
                   1.25 * np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]])])


@pytest.fixture(scope="module")
def boxed_region():
    return caged_region(SQ2, BOXED, 0.1, resolution=128)


def test_caged_region_of_a_boxed_square(boxed_region):
    reg = boxed_region
    assert isinstance(reg, CagedRegion) and reg and reg.reason == "caged-proof"
    assert reg.reason in REGION_REASONS
    np.testing.assert_allclose(reg.center, [0.0, 0.0])
    # the analytic free play at theta = 0 is the corner of [-PLAY, PLAY]^2;
    # the outer bound holds it and is not much larger (rotation adds a little)
    assert PLAY * np.sqrt(2) <= reg.max_translation < 3 * PLAY * np.sqrt(2)
    assert 0 < reg.max_rotation < 0.45
    assert reg.intervals.shape[1] == 2 and len(reg.translations) == len(reg.intervals)
    assert not reg.intervals.flags.writeable
    assert json.loads(json.dumps(reg.to_dict()))["reason"] == "caged-proof"


def test_caged_region_footprint_covers_accepted_rattles(boxed_region):
    fp = boxed_region.footprint()
    assert fp is boxed_region.footprint()     # computed once
    assert fp.covers(shapely.Polygon(SQ2))
    gen = np.random.default_rng(0)
    accepted = 0
    for q in np.c_[gen.uniform(-0.1, 0.1, (300, 2)), gen.uniform(-0.2, 0.2, 300)]:
        if check_path(SQ2, BOXED, 0.1, [[0, 0, 0], q], require_exit=False):
            accepted += 1
            assert fp.covers(shapely.Polygon(transform_points(SQ2, q)))
            assert np.hypot(*q[:2]) <= boxed_region.max_translation
    assert accepted >= 20


def test_caged_region_of_a_spinning_square():
    reg = caged_region(SQ2, ring(8, 1.6), 0.1)
    assert reg and reg.max_rotation == pytest.approx(np.pi)
    assert reg.footprint().covers(shapely.Polygon(transform_points(SQ2, [0.0, 0.0, 0.7])))


def test_caged_region_of_an_escape_is_empty():
    reg = caged_region(RECT, ring(8, 1.8), 0.0)
    assert not reg and reg.reason in ("straight-escape", "translation-escape", "path-escape")
    assert reg.translations == () and reg.footprint().is_empty
    assert reg.max_translation == np.inf


# ----------------------------------------------------------------------------- many robots


def bar_ring(bar, n, r, open_end=False):
    """n robots evenly spaced on the bar grown by r + 0.005 (gaps below W + 2r:
    caged); open_end removes those beyond its right end (a gap just over W + 2r)."""
    curve = shapely.Polygon(bar).buffer(r + 0.005, quad_segs=64).exterior
    at = np.linspace(0.0, curve.length, n, endpoint=False)
    P = shapely.get_coordinates(shapely.line_interpolate_point(curve, at))
    return P[P[:, 0] < bar[:, 0].max()] if open_end else P


@pytest.mark.parametrize("shape", [BAR, L_SHAPE, GLYPH], ids=["bar", "L", "B"])
def test_pruned_clearance_minima_equal_the_full_matrix(shape):
    rng = np.random.default_rng(5)
    A = as_shape(shape)
    P = rng.uniform(-6, 6, size=(120, 2))
    Q = np.c_[rng.uniform(-3, 3, size=(200, 2)), rng.uniform(-4, 4, size=200)]
    full = _clearances(A, P, 0.1, Q)
    low, who = _min_clearances(A, P, 0.1, Q)
    np.testing.assert_array_equal(low, full.min(1))
    np.testing.assert_array_equal(who, full.argmin(1))


def test_check_path_with_many_robots_names_the_robot():
    P = bar_ring(BAR, 300, 0.02)
    k = int(np.argmax(P[:, 1]))                       # a robot above the bar
    res = check_path(BAR, P, 0.02, [[0, 0, 0], [0, 1.0, 0]])
    assert res.reason == "collision" and not res
    assert f"robot {k} " in res.detail or "inside segment 0" in res.detail


def test_ring_of_200_robots_around_a_bar():
    P, r = bar_ring(BAR, 200, 0.03), 0.03
    gaps = np.hypot(*np.diff(np.r_[P, P[:1]], axis=0).T)
    assert gaps.max() < 0.4 + 2 * r and gaps.min() >= 2 * r
    v = verify(BAR, P, r)
    assert (v.status, v.reason) == ("caged", "caged-proof")
    opened = bar_ring(BAR, 200, r, open_end=True)
    assert len(opened) < 200
    assert_escape(BAR, opened, r, verify(BAR, opened, r))


@pytest.mark.parametrize("name, P, r", [
    ("rect", ring(10, 1.55), 0.05),
    ("bar", bar_ring(BAR, 120, 0.05), 0.05),
    ("B", ring(15, 1.75, (1.0, 1.1)), 0.1),
], ids=["rect", "bar", "B"])
def test_windowed_proof_is_the_whole_free_space_proof(monkeypatch, name, P, r):
    """The caged region found inside a window equals the one of the whole
    free space (the windows switched off)."""
    shape = {"rect": RECT, "bar": BAR, "B": GLYPH}[name]
    calls = []
    window = verify_module._Slicer.windowed_proof
    monkeypatch.setattr(verify_module, "_WITNESS_FIRST", 0)   # windows in every round
    monkeypatch.setattr(verify_module._Slicer, "windowed_proof",
                        lambda self: calls.append(window(self)) or calls[-1])
    fast = caged_region(shape, P, r)
    assert fast.caged and calls[-1] is not None       # the window gave the proof
    monkeypatch.setattr(verify_module, "_WINDOWS", ())
    whole = caged_region(shape, P, r)
    assert whole.caged and fast.slices == whole.slices
    np.testing.assert_array_equal(fast.intervals, whole.intervals)
    for a, b in zip(fast.translations, whole.translations):
        assert shapely.symmetric_difference(a, b).area <= 1e-9 * max(b.area, 1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("n", [1000, 2000])
def test_ring_of_thousands_of_robots_around_a_long_bar(n):
    bar = BAR * [4.0, 1.0]                            # 40 x 0.4
    r = 0.3 * 80.0 / n
    P = bar_ring(bar, n, r)
    v = verify(bar, P, r)
    assert (v.status, v.reason) == ("caged", "caged-proof")
    opened = bar_ring(bar, n, r, open_end=True)
    assert_escape(bar, opened, r, verify(bar, opened, r))


def test_windows_after_the_first_round_only_with_many_robots(monkeypatch):
    """With few robots a round past the first goes straight to the whole free
    space (same verdict, same slices as with windows in every round)."""
    P, r = ring(10, 1.55), 0.05
    tried = []
    window = verify_module._Slicer.windowed_proof
    monkeypatch.setattr(verify_module._Slicer, "windowed_proof",
                        lambda self: tried.append(self.rounds) or window(self))
    v = verify(RECT, P, r)
    assert v.status == "caged" and tried == [0]
    monkeypatch.setattr(verify_module, "_WITNESS_FIRST", 0)
    tried.clear()
    w = verify(RECT, P, r)
    assert (w.status, w.slices) == (v.status, v.slices) and len(tried) > 1


def test_dense_ring_is_proven_with_a_thinned_subset():
    """Above ``_THIN_ABOVE`` robots the proof rests on a subset of them (the
    detail says how many); the same ring without thinning is caged too, and
    the open ring's escape is checked against every robot."""
    P, r = bar_ring(BAR, 400, 0.01), 0.01
    assert len(P) > verify_module._THIN_ABOVE
    few = verify_module._thinned(as_shape(BAR), P)
    assert few is not None and len(few) <= 0.5 * len(P)
    # every dropped robot lies within the net's reach of a kept one
    reach = verify_module._THIN_NET * width(BAR).value
    d = np.hypot(*(P[:, None, :] - P[few][None, :, :]).transpose(2, 0, 1)).min(1)
    assert d.max() < reach
    v = verify(BAR, P, r)
    assert (v.status, v.reason) == ("caged", "caged-proof")
    assert f"proven with {len(few)} of the {len(P)} robots" in v.detail
    opened = bar_ring(BAR, 400, r, open_end=True)
    assert_escape(BAR, opened, r, verify(BAR, opened, r))


def test_thinned_subset_that_escapes_falls_back_to_every_robot(monkeypatch):
    """A subset so thin that the object slips out of it: its escapes fail the
    check against all the robots, and the whole ring still proves the cage;
    the progress reported never falls."""
    P, r = bar_ring(BAR, 300, 0.01), 0.01
    monkeypatch.setattr(verify_module, "_THIN_NET", 6.0)     # keeps a handful
    few = verify_module._thinned(as_shape(BAR), P)
    assert few is not None and len(few) < 20
    assert verify(BAR, P[few], r).status == "escapes"
    seen = []
    v = verify(BAR, P, r, progress=lambda done, total: seen.append(done))
    assert (v.status, v.reason) == ("caged", "caged-proof")
    assert "proven with" not in v.detail
    assert seen == sorted(seen) and seen[-1] == 1.0


def _mixed_slicer(A, P, r, rounds):
    """The scene and a slicer of 16 intervals, every other one halved ``rounds`` times."""
    V = importlib.import_module("corral.verify")
    tol = Tolerance()
    sc, _ = V._scene_at(as_shape(A), P, r, 16, tol, V._SLICE_VERTICES[0])
    slicer = V._Slicer(sc, V._Judge(as_shape(A), P, r, tol), max_slices=10 ** 6,
                       rng=np.random.default_rng(0), progress=None)
    for _ in range(rounds):  # a mixed partition: every other interval halved
        slicer._split(set(range(0, len(slicer.active), 2)))
    return sc, slicer


def _partition_reaches(A, P, r, rounds):
    """The lazy linked set and the whole partition's, after ``rounds`` refinements."""
    V = importlib.import_module("corral.verify")
    sc, slicer = _mixed_slicer(A, P, r, rounds)
    lazy = V._lazy_reach(sc, slicer.active, slicer.slice)
    whole = [slicer.slice(key) for key in slicer.active]
    return lazy, whole, V._outer_reach(sc, whole)


def _along_outline(shape, n, r, gap, phase):
    """The object named ``shape`` and ``n`` robots spread along its outline
    grown by ``r + gap`` times its size, starting at ``phase`` of a spacing."""
    A = as_shape({"L": L_SHAPE, "square": np.array([[0.0, 0], [1, 0], [1, 1], [0, 1]]),
                  "R": glyph("R")}[shape])
    size = float(np.hypot(*(A.exterior.max(0) - A.exterior.min(0))))
    ring = shapely.Polygon(A.exterior).buffer(r + gap * size).exterior
    return A, shapely.get_coordinates(shapely.line_interpolate_point(
        ring, (phase + np.arange(n)) / n, normalized=True))


@settings(max_examples=30, deadline=None, derandomize=True)
@given(n=st.integers(5, 14), gap=st.floats(0.005, 0.3), r=st.floats(0.0, 0.15),
       phase=st.floats(0.0, 1.0), rounds=st.integers(0, 2),
       shape=st.sampled_from(["L", "square", "R"]))
def test_the_lazy_reach_is_the_whole_partitions(n, gap, r, phase, rounds, shape):
    """The breadth-first reach that builds only the slices it needs finds the
    start's linked set of the whole partition, component for component (robots
    spread along the object's outline grown by ``r + gap``: tight cages that
    hold the turn, loose ones that let it go round, and escapes)."""
    A, P = _along_outline(shape, n, r, gap, phase)
    lazy, whole, full = _partition_reaches(A, P, r, rounds)
    assert (lazy is None) == (full is None)
    if full is None:
        return
    escapes, built, reach = lazy
    assert escapes == full.escapes
    if escapes:
        return  # the search stopped at its first unbounded component
    index = {(s.level, s.k): i for i, s in enumerate(whole)}
    for j, s in enumerate(built):
        i = index[(s.level, s.k)]
        np.testing.assert_array_equal(reach.linked[reach.offs[j]:reach.offs[j + 1]],
                                      full.linked[full.offs[i]:full.offs[i + 1]])
    shown = {(s.level, s.k) for s in built}
    for s, i in ((s, index[(s.level, s.k)]) for s in whole if (s.level, s.k) not in shown):
        assert not full.linked[full.offs[i]:full.offs[i + 1]].any()


@settings(max_examples=30, deadline=None, derandomize=True)
@given(n=st.integers(4, 12), gap=st.floats(0.005, 0.4), r=st.floats(0.0, 0.15),
       phase=st.floats(0.0, 1.0), rounds=st.integers(0, 2),
       shape=st.sampled_from(["L", "square", "R"]))
def test_the_lazy_inner_chain_is_a_shortest_one_of_the_whole_partition(n, gap, r, phase,
                                                                     rounds, shape):
    """The escape chain searched breadth first over the slices it reaches has
    the length of the whole partition's shortest chain, links consecutive
    intervals by components that overlap with positive area and ends at an
    unbounded one; it is None exactly when the whole partition has none."""
    V = importlib.import_module("corral.verify")
    A, P = _along_outline(shape, n, r, gap, phase)
    sc, slicer = _mixed_slicer(A, P, r, rounds)
    shells = [slicer.shell(key) for key in slicer.active]
    lazy = V._lazy_inner_chain(sc, shells, slicer.with_inner)
    whole = [slicer.with_inner(s) for s in shells]
    full = V._inner_chain(sc, whole)
    assert (lazy is None) == (full is None)
    if full is None:
        return
    assert len(lazy) == len(full)
    assert whole[lazy[-1][0]].inner_unb[lazy[-1][1]]
    assert whole[lazy[0][0]].holds_start()
    for (i, c), (j, d) in zip(lazy[:-1], lazy[1:]):
        assert j in ((i + 1) % len(whole), (i - 1) % len(whole))
        assert shapely.intersection(whole[i].inner[c], whole[j].inner[d]).area > 0


def _glyph_ring(ch, r, ratio=0.9):
    """A glyph and robots along its outline grown by ``r + 0.3 W``, consecutive
    ones ``ratio (W + 2 r)`` apart (``W`` the width of its hull)."""
    A = as_shape(glyph(ch))
    W = width(A.exterior).value
    ring = shapely.Polygon(A.exterior).buffer(r + 0.3 * W).exterior
    n = int(np.ceil(ring.length / (ratio * (W + 2 * r))))
    return A, shapely.get_coordinates(shapely.line_interpolate_point(
        ring, np.arange(n) / n, normalized=True))


def test_an_escape_that_turns_a_little_is_found_on_a_few_slices():
    """Robots loosely along a glyph's outline: the object slips out after a
    small turn, and the lazy chain finds it on fewer slices than the partition
    holds (before, every slice's outer and inner free space was built); the
    path passes the exact check on its own."""
    A, P = _glyph_ring("S", 0.05)
    r = 0.05
    v = verify(A, P, r)
    assert (v.status, v.reason) == ("escapes", "path-escape")
    assert v.slices < 32
    assert check_path(A, P, r, v.path).ok
    assert np.ptp(v.path[:, 2]) > 0.01          # it turns on the way out


def test_object_side_shapes_are_shared_between_scenes_and_change_nothing(monkeypatch):
    """Two rings of robots around the same glyph: the second scene takes the
    shapes the first one built (the same margin, so the same shapes) and
    builds only levels the first did not reach, and its verdict equals the
    one it gets alone with nothing kept."""
    V = importlib.import_module("corral.verify")
    A, near = _along_outline("R", 9, 0.05, 0.05, 0.0)
    _, far = _along_outline("R", 7, 0.05, 0.12, 0.5)
    built, asked = [], []
    make, get = V._Scene._made_shapes, V._Scene.shapes
    monkeypatch.setattr(V._Scene, "_made_shapes",
                        lambda self, level: built.append(level) or make(self, level))
    monkeypatch.setattr(V._Scene, "shapes",
                        lambda self, level: asked.append(level) or get(self, level))
    V._SHAPES.clear()
    verify(A, near, 0.05)
    first = set(built)
    built.clear(), asked.clear()
    shared = verify(A, far, 0.05)
    assert first & set(asked) and not first & set(built)
    V._SHAPES.clear()
    alone = verify(A, far, 0.05)
    assert (shared.status, shared.reason, shared.slices) == (alone.status, alone.reason,
                                                              alone.slices)
    if shared.path is not None:
        np.testing.assert_array_equal(shared.path, alone.path)
    tol = Tolerance()
    sa, _ = V._scene_at(A, near, 0.05, 32, tol, V._SLICE_VERTICES[0])
    sb, _ = V._scene_at(A, far, 0.05, 32, tol, V._SLICE_VERTICES[0])
    assert sa.R != sb.R and sa.mu_out == sb.mu_out
    assert sa.mu_out >= tol.proof_margin * sa.L + V._COORD_ROUNDING * sa.R


def test_every_ambiguous_interval_is_refined_in_the_same_round():
    """Robots along the "&" glyph let it out through a narrow passage: refining
    every interval where the approximations disagree at once finds the escape
    on 84 slices (426 when the intervals where an escape is won or lost went
    first, one level per round); the path passes the exact check."""
    A, P = _glyph_ring("&", 0.1)
    v = verify(A, P, 0.1)
    assert (v.status, v.reason) == ("escapes", "path-escape")
    assert v.slices < 200
    assert check_path(A, P, 0.1, v.path).ok
