"""Same input, same answer: every public entry point, twice and in a second process.

Also the agreement that determinism buys: a formation passes ``check_capture``
with default arguments, and so does every robot choice inside its capturing
discs, because all of them rest on the one default subset of the shape.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

import corral
from corral import examples
from helpers import SQUARE, make_ring

# Runs in this process and in a fresh one; prints one JSON line of fingerprints.
SCENARIO = r'''
import json
import numpy as np
import corral
from corral import examples

def clean(d):
    if isinstance(d, dict):
        return {k: clean(v) for k, v in d.items() if k not in ("elapsed",)}
    if isinstance(d, list):
        return [clean(v) for v in d]
    if isinstance(d, float):
        return repr(d)
    return d

out = {}
E = examples.glyph("E")
L = examples.l_shape()
for name, A in (("E", E), ("L", L)):
    s = corral.convex_subset(A)
    out[name + "/subset"] = clean(s.to_dict())
    out[name + "/optimize"] = clean(corral.convex_subset(A, "optimize").to_dict())
    out[name + "/width"] = clean(corral.width(s.polygon).to_dict())
    f = corral.formation(A, 0.05)
    out[name + "/formation"] = clean(f.to_dict())
    out[name + "/check"] = clean(corral.check_capture(A, f.robots, 0.05).to_dict())
    out[name + "/check-shuffled"] = clean(
        corral.check_capture(A, f.robots[np.random.default_rng(1).permutation(f.n)], 0.05).to_dict())
    out[name + "/batch"] = corral.check_capture_batch(
        A, np.stack([f.robots, 1.5 * f.robots]), 0.05).tolist()
    d = corral.capturing_discs(A, f.robots, 0.05, maximal=True, max_iterations=20)
    out[name + "/discs"] = clean(d.to_dict())
    out[name + "/sample"] = d.sample(3).round(12).tolist()
    v = corral.verify(A, f.robots, 0.05)
    out[name + "/verify"] = clean(v.to_dict())
for name, kw in (("enclosing", dict(strategy="enclosing-circle")), ("hull", dict(strategy="hull")),
                 ("subset-circle", dict(strategy="subset-circle"))):
    out["E/formation-" + name] = clean(corral.formation(E, 0.05, **kw).to_dict())
a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
loose = np.c_[1.8 * np.cos(a), 1.8 * np.sin(a)]
rect = [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]
v = corral.verify(rect, loose, 0.0)
out["rect/verify-escape"] = clean(v.to_dict())
out["rect/check_path"] = clean(corral.check_path(rect, loose, 0.0, v.path).to_dict())
print(json.dumps(out, sort_keys=True))
'''


def _run_here():
    import contextlib
    import io

    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        exec(SCENARIO, {})
    return json.loads(buf.getvalue())


def _run_subprocess():
    done = subprocess.run([sys.executable, "-c", SCENARIO], capture_output=True, text=True,
                          timeout=600)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.fixture(scope="module")
def here():
    return _run_here()


def test_same_answers_twice_in_one_process(here):
    again = _run_here()
    assert sorted(again) == sorted(here)
    for key in here:
        assert again[key] == here[key], key


def test_same_answers_in_a_fresh_process(here):
    other = _run_subprocess()
    assert sorted(other) == sorted(here)
    for key in here:
        assert other[key] == here[key], key


def test_fingerprints_say_something(here):
    # the scenario computed real answers, not empty placeholders
    assert json.loads(json.dumps(here["E/check"]))["captured"] is True
    assert here["E/check-shuffled"]["captured"] is True
    assert here["E/batch"] == [True, False]
    assert here["rect/verify-escape"]["status"] == "escapes"
    assert here["L/verify"]["status"] == "caged"


def test_fresh_entropy_is_opt_in():
    E = examples.glyph("E")
    # rng=None is explicit fresh entropy; the default is seeded and cached
    assert corral.convex_subset(E) is corral.default_subset(E)
    assert corral.convex_subset(E, rng=0) is corral.default_subset(E.exterior.copy())
    seeded = corral.convex_subset(E, "best", rng=0, max_evals=299)
    again = corral.convex_subset(E, "best", rng=0, max_evals=299)
    assert seeded is not again
    np.testing.assert_array_equal(seeded.polygon, again.polygon)


def test_default_subset_is_read_only():
    s = corral.default_subset(examples.l_shape())
    with pytest.raises(ValueError):
        s.polygon[0, 0] = 1.0


# ----------------------------------------------------------------------------- agreement

AGREEMENT_SHAPES = ["l_shape", "u_shape", "star", "glyph_A", "glyph_R", "glyph_S", "ring_sector"]


@pytest.mark.parametrize("name", AGREEMENT_SHAPES)
def test_formation_and_disc_choices_pass_the_default_check(name):
    A = examples.catalogue()[name]
    r = 0.05 * float(np.ptp(A.exterior, axis=0).max())
    f = corral.formation(A, r)
    assert corral.check_capture(A, f.robots, r), name
    # discs need room: robots on a straight run of a hull formation get radius 0, so the
    # discs are built on a circle formation with two robots more than its fewest
    c = corral.formation(A, r, strategy="enclosing-circle")
    c2 = corral.formation(A, r, strategy="enclosing-circle", n=c.n + 2)
    assert corral.check_capture(A, c2.robots, r), name
    d = corral.capturing_discs(A, c2.robots, r)
    assert d.min_radius > 0
    choices = d.sample(10_000, rng=7)
    assert d.contains(choices).all()
    ok = corral.check_capture_batch(A, choices, r)
    assert ok.all(), f"{name}: {int((~ok).sum())} of 10^4 choices fail"


def test_uniform_disc_choices_pass_the_default_check():
    A = examples.glyph("R")
    f = corral.formation(A, 0.05, strategy="enclosing-circle", n=20)
    d = corral.capturing_discs(A, f.robots, 0.05)
    assert d.min_radius > 0
    ok = corral.check_capture_batch(A, d.sample(10_000, rng=3), 0.05)
    assert ok.all()


# ----------------------------------------------------------------------------- order and holes


def test_robots_in_convex_position_in_any_order():
    sq = SQUARE
    ring = make_ring(8, 0.9, (0.5, 0.5))
    perm = np.random.default_rng(0).permutation(8)
    res = corral.check_capture(sq, ring[perm], 0.1)
    assert res and res.reason == "captured"
    assert sorted(res.cycle.tolist()) == list(range(8))
    # the found cycle is the ring's order (up to rotation and direction)
    found = perm[res.cycle]
    steps = np.diff(np.r_[found, found[0]]) % 8
    assert set(steps.tolist()) <= {1} or set(steps.tolist()) <= {7}
    np.testing.assert_allclose(res.gaps, 2 * 0.9 * np.sin(np.pi / 8))
    assert corral.check_capture_batch(sq, ring[perm][None], 0.1).tolist() == [True]
    given = corral.check_capture(sq, ring[perm], 0.1, order="given")
    assert given.reason == "not-simple"


def test_out_of_order_and_not_convex_says_give_the_order():
    sq = SQUARE
    # a star-shaped (non-convex) cycle given in a crossing order
    P = np.r_[make_ring(6, 1.0, (0.5, 0.5)), make_ring(6, 0.75, (0.5, 0.5), np.pi / 6)]
    P = P[[0, 7, 2, 9, 4, 11, 6, 1, 8, 3, 10, 5]]
    res = corral.check_capture(sq, P, 0.0)
    if not res:
        assert res.reason == "not-simple"
        assert "cycle order" in res.detail


def test_order_is_validated():
    with pytest.raises(corral.InvalidParameterError, match="order must be one of"):
        corral.check_capture([[0, 0], [1, 0], [0, 1]], make_ring(4, 3), 0.1, order="sorted")


def _annulus(R=1.0, r_in=0.9, n=64):
    outer = make_ring(n, R)
    return corral.as_shape({"exterior": outer, "holes": [(r_in / R) * outer[::-1]]})


def test_annulus_with_three_outside_robots_is_captured_and_verified():
    ann = _annulus()
    P = make_ring(3, 1.15, phase=0.1)
    res = corral.check_capture(ann, P, 0.1)
    assert res and res.holes_filled
    # the filled annulus is the 64-gon: W = 2 cos(pi / 64)
    assert res.width == pytest.approx(2 * np.cos(np.pi / 64), rel=1e-12)
    assert corral.verify(ann, P, 0.1).status == "caged"


def test_robot_in_a_hole_is_judged_with_the_holes():
    ann = _annulus()
    P = np.r_[make_ring(3, 1.15, phase=0.1), [[0.0, 0.0]]]
    res = corral.check_capture(ann, P, 0.1)
    assert not res.holes_filled
    assert not res
    # one robot alone in the hole cages the annulus: the verifier proves it
    assert corral.verify(ann, [[0.0, 0.0]], 0.1).status == "caged"


def test_batch_fills_holes_per_cycle():
    ann = _annulus()
    P = make_ring(3, 1.15, phase=0.1)
    inner = np.r_[P[:2], [[0.0, 0.0]]]
    got = corral.check_capture_batch(ann, np.stack([P, inner, 2 * P]), 0.1)
    assert got.tolist() == [True, False, False]
