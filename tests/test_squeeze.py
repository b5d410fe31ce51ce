"""The closing cage: every step captures, the robots reach contact."""

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest
import shapely

import corral
from corral import examples
from corral.squeeze import REASONS, Squeeze, squeeze

R_SQUARE, R_L = 0.1, 0.2

CASES = [
    ("square", "fewest", R_SQUARE),
    ("square", "enclosing-circle", R_SQUARE),
    ("l", "fewest", R_L),
    pytest.param("l", "enclosing-circle", R_L, marks=pytest.mark.slow),
]


def _has_bound():
    import importlib

    return hasattr(importlib.import_module("corral.verify"), "caged_region")


def _shape(name, square):
    return square if name == "square" else examples.l_shape()


def _run(runs, name, strategy, r):
    if (name, strategy) not in runs:
        from helpers import SQUARE

        A = _shape(name, SQUARE)
        P = corral.formation(A, r, strategy=strategy).robots
        runs[name, strategy] = (A, P, r, squeeze(A, P, r, steps=6))
    return runs[name, strategy]


@pytest.fixture(scope="module")
def runs():
    """One squeeze per case (shape, strategy, radius), computed once."""
    from helpers import SQUARE

    out = {}
    for case in CASES:
        name, strategy, r = getattr(case, "values", case)
        if (name, strategy) == ("l", "enclosing-circle"):
            continue  # the slow case runs in its own test
        A = _shape(name, SQUARE)
        f = corral.formation(A, r, strategy=strategy)
        out[name, strategy] = (A, f.robots, r, squeeze(A, f.robots, r, steps=6))
    return out


@pytest.mark.parametrize("name,strategy,r", CASES)
def test_every_step_captures_and_is_caged(runs, name, strategy, r):
    A, P, _, s = _run(runs, name, strategy, r)
    assert s.robots.shape == (s.steps, len(P), 2) and s.steps >= 7
    np.testing.assert_array_equal(s.robots[0], P)
    assert s.certifier.shape == (s.steps,) and s.certifier[0] == 0
    for X, k in zip(s.robots, s.certifier):
        assert corral.check_capture(A, X, r, subset=s.subsets[k]), X
        assert corral.as_shape(A).geometry.covers(shapely.Polygon(s.subsets[k]))
    assert s.caged.all()
    assert corral.verify(A, s.robots[0], r).caged and corral.verify(A, s.robots[-1], r).caged


@pytest.mark.parametrize("name,strategy,r", CASES)
def test_midpoints_capture_and_nothing_overlaps(runs, name, strategy, r):
    A, _, _, s = _run(runs, name, strategy, r)
    shape = corral.as_shape(A)
    for k in range(s.steps - 1):
        for u in (0.25, 0.5, 0.75):
            X = (1 - u) * s.robots[k] + u * s.robots[k + 1]
            assert corral.check_capture(A, X, r, subset=s.subsets[s.certifier[k + 1]])
            assert (shape.signed_distance(X) >= r - 1e-12).all()
            d = np.hypot(*(X[:, None] - X[None]).transpose(2, 0, 1))
            assert (d[np.triu_indices(len(X), 1)] >= 2 * r - 1e-12).all()


@pytest.mark.parametrize("name,strategy,r", CASES)
def test_robots_close_in_to_contact(runs, name, strategy, r):
    A, P, _, s = _run(runs, name, strategy, r)
    shape = corral.as_shape(A)
    gap = shape.signed_distance(s.robots[-1]) - r
    assert (gap >= -1e-12).all() and (gap <= 1e-5).all()
    assert s.contacts == len(P) >= 4
    # every robot's clearance never grows
    assert (np.diff(s.clearance, axis=0) <= 1e-12).all()
    np.testing.assert_allclose(s.clearance[-1], np.maximum(gap, 0), atol=1e-12)
    assert 0 < s.touch < 1e-5


@pytest.mark.parametrize("name,strategy,r", CASES)
def test_free_play_shrinks_to_the_target(runs, name, strategy, r):
    *_, s = _run(runs, name, strategy, r)
    if not _has_bound():
        assert s.reason == "caged" and not s
        assert np.isinf(s.free_play).all() and "no certified bound" in s.detail
        return
    assert np.isfinite(s.free_play).all()
    assert (np.diff(s.free_play, axis=0) <= 1e-12).all()  # non-increasing
    assert s.reason == "held" and s and "within the target" in s.detail
    assert (s.free_play[-1] <= s.target).all()
    assert s.free_play[-1, 0] <= 0.02 * s.size and s.free_play[-1, 1] <= math.radians(2)


def test_free_play_unknown_without_the_bound(square, monkeypatch):
    import importlib

    monkeypatch.delattr(importlib.import_module("corral.verify"), "caged_region", raising=False)
    ring = [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]]
    s = squeeze(square, ring, R_SQUARE, steps=2)
    assert s.reason == "caged" and not s and s.caged.all()
    assert np.isinf(s.free_play).all() and "no certified bound" in s.detail
    assert s.to_dict()["free_play"] == [[None, None]] * s.steps


def test_square_midpoints_exactly(square):
    ring = [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]]
    s = squeeze(square, ring, R_SQUARE, steps=4, max_resolution=32)
    np.testing.assert_allclose(s.robots[-1], [[1.1, 0.5], [0.5, 1.1], [-0.1, 0.5], [0.5, -0.1]],
                               atol=1e-5)
    # four equal moves of 0.05 each (the last a hair shorter)
    moves = np.hypot(*np.diff(s.robots, axis=0).transpose(2, 0, 1))
    np.testing.assert_allclose(moves, 0.05, atol=1e-5)
    assert s.size == pytest.approx(math.sqrt(2))
    np.testing.assert_allclose(s.target, [0.02 * math.sqrt(2), math.radians(2)])


def test_duration_and_robots_at(square):
    ring = [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]]
    s = squeeze(square, ring, R_SQUARE, steps=4, speed=0.5, max_resolution=32)
    assert s.duration == pytest.approx(0.2 / 0.5, abs=1e-5)
    np.testing.assert_array_equal(s.robots_at(0.0), s.robots[0])
    np.testing.assert_array_equal(s.robots_at(s.duration), s.robots[-1])
    np.testing.assert_array_equal(s.robots_at(-1.0), s.robots[0])  # clamped
    np.testing.assert_array_equal(s.robots_at(1e9), s.robots[-1])
    np.testing.assert_allclose(s.robots_at(s.times[1] / 2), 0.5 * (s.robots[0] + s.robots[1]))
    np.testing.assert_allclose(s.robots_at(s.times[2]), s.robots[2])
    with pytest.raises(corral.InvalidParameterError, match="t must be a finite number"):
        s.robots_at(float("nan"))


def test_result_is_read_only_and_serializes(square):
    ring = [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]]
    s = squeeze(square, ring, R_SQUARE, steps=2, max_resolution=32)
    assert isinstance(s, Squeeze) and s.reason in REASONS
    for a in (s.robots, s.free_play, s.caged, s.clearance, s.times):
        with pytest.raises(ValueError):
            a.flat[0] = 0
    d = s.to_dict()
    assert d["reason"] == s.reason and len(d["robots"]) == s.steps
    assert d["duration"] == pytest.approx(s.duration)
    json.dumps(d)


def _fake_region(scale):
    """A stand-in for verify.caged_region: free play proportional to the
    largest robot clearance of the formation (to exercise the held logic)."""

    def region(shape, robots, radius, **_):
        gap = corral.as_shape(shape).signed_distance(robots) - radius
        t = scale * float(gap.max())
        return SimpleNamespace(max_translation=t, max_rotation=t)

    return region


@pytest.mark.parametrize("scale,held", [(1.0, True), (1e9, False)])
def test_held_with_a_free_play_bound(square, monkeypatch, scale, held):
    import importlib

    judge = importlib.import_module("corral.verify")
    monkeypatch.setattr(judge, "caged_region", _fake_region(scale), raising=False)
    ring = [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]]
    s = squeeze(square, ring, R_SQUARE, steps=4)
    assert np.isfinite(s.free_play).all()
    assert (np.diff(s.free_play, axis=0) <= 1e-12).all()  # non-increasing
    assert bool(s) is held and s.reason == ("held" if held else "caged")
    assert ("within the target" in s.detail) is held


def test_deterministic(runs):
    A, P, r, s = _run(runs, "l", "fewest", R_L)
    again = squeeze(A, P, r, steps=6)
    np.testing.assert_array_equal(again.robots, s.robots)
    np.testing.assert_array_equal(again.free_play, s.free_play)
    assert again.detail == s.detail


def test_robots_already_touching_have_no_room(square):
    touching = [[1.1, 0.5], [0.5, 1.1], [-0.1, 0.5], [0.5, -0.1]]
    s = squeeze(square, touching, R_SQUARE, max_resolution=32)
    assert s.reason == "no-room" and s.steps == 1 and s.duration == 0.0
    np.testing.assert_array_equal(s.robots_at(0.0), touching)


def test_not_capturing_raises(square):
    far = [[3.0, 0.5], [0.5, 3.0], [-2.0, 0.5], [0.5, -2.0]]
    with pytest.raises(corral.InfeasibleError, match="do not capture.*gap-too-wide"):
        squeeze(square, far, R_SQUARE)


@pytest.mark.parametrize("kw,match", [
    ({"steps": 0}, "steps must be an int >= 1"),
    ({"steps": 2.0}, "steps must be an int >= 1"),
    ({"speed": 0}, "speed must be a finite number > 0"),
    ({"target": (0.02,)}, "target must be two finite numbers > 0"),
    ({"target": (0.02, -1)}, "target must be two finite numbers > 0"),
    ({"target": "tight"}, "target must be two finite numbers > 0"),
    ({"max_slices": 0}, "max_slices must be an int >= 1"),
    ({"resolution": 2}, "resolution must be an int >= 4"),
    ({"resolution": 64, "max_resolution": 32}, "max_resolution must be an int >= 64"),
    ({"margin": -0.01}, "margin must be a finite number >= 0"),
    ({"margin": 0.2}, "margin must be at most the radius 0.1"),
])
def test_bad_parameters(square, kw, match):
    ring = [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]]
    with pytest.raises(corral.InvalidParameterError, match=match):
        squeeze(square, ring, R_SQUARE, **kw)


def test_bad_robots_and_radius(square):
    with pytest.raises(corral.InvalidParameterError, match=r"formation_robots must have shape \(n, 2\)"):
        squeeze(square, [1.0, 2.0], R_SQUARE)
    with pytest.raises(corral.InvalidParameterError, match="radius must be a number >= 0"):
        squeeze(square, [[1.3, 0.5], [0.5, 1.3], [-0.3, 0.5], [0.5, -0.3]], True)


def test_margin_certifies_smaller_robots_placed_for_the_full_radius(square, runs):
    """With a margin the robots still close in to contact at radius r, but every
    formation is certified, and its free play bounded, for robots of r - margin:
    the bound is looser than without the margin."""
    A, P, r, exact = _run(runs, "square", "fewest", R_SQUARE)
    s = squeeze(A, P, r, steps=6, margin=0.04)
    assert s.margin == 0.04 and s.radius == r and s.caged.all()
    small = r - 0.04
    for X, k in zip(s.robots, s.certifier):
        assert corral.check_capture(A, X, small, subset=s.subsets[k]), X
    assert corral.verify(A, s.robots[-1], small).caged
    assert (s.clearance[-1] <= s.touch).all()  # touching at the full radius
    assert (s.free_play[-1] >= exact.free_play[-1]).all()
    assert json.loads(json.dumps(s.to_dict()))["margin"] == 0.04


def test_robots_pressing_on_the_subset_are_certified_through_its_erosion():
    """Eight robots round a square close in on it: near contact the robots at the
    edges press on ``B`` (the square itself) and fail its surrounding rule;
    through ``B`` eroded by a few per cent of its width every step is certified,
    all eight robots touch and the square is held (through ``B`` alone they
    stopped 0.04-0.08 short, free play 0.1 and 21 degrees)."""
    square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    s = squeeze(square, 1.9 * np.c_[np.cos(a), np.sin(a)], 0.1)
    assert s.reason == "held" and s.contacts == 8
    assert s.certifier.max() >= 1  # an erosion certified the last steps
    for X, k in zip(s.robots, s.certifier):
        assert corral.check_capture(square, X, 0.1, subset=s.subsets[k])
    assert corral.verify(square, s.robots[-1], 0.1).caged
