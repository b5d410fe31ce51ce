"""Tests of corral._simple: exact self-intersection of polygon rings.

Three independent judges: hand-made cases with known answers, a brute-force
O(n^2) oracle in exact rational arithmetic (written here, sharing no code
with the module), and GEOS (``shapely.LinearRing.is_simple``).

Known difference with GEOS: ``shapely.Polygon(ext, holes).is_valid`` accepts
a hole that touches the exterior (or another hole) at a single point, which
the strict rule of corral rejects; see ``test_hole_touching_at_a_point``.  For
single rings, ``LinearRing.is_simple`` follows the same strict rule as corral
(self-touching at a vertex, collinear overlaps and fold-backs are not
simple), so those comparisons expect exact agreement.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from corral.errors import InvalidParameterError, InvalidShapeError
from corral._simple import (
    SelfIntersection,
    _orient,
    _orient_signs,
    find_self_intersection,
)

METHODS = ["auto", "grid", "sweep"]
EXPLICIT = ["grid", "sweep"]


# ---------------------------------------------------------------------------
# An independent oracle: every pair of segments, exact rationals
# ---------------------------------------------------------------------------
def _cross(o, a, b):
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _on_segment(p, a, b):
    return (
        _cross(a, b, p) == 0
        and min(a[0], b[0]) <= p[0] <= max(a[0], b[0])
        and min(a[1], b[1]) <= p[1] <= max(a[1], b[1])
    )


def _closed_segments_meet(a, b, c, d):
    s1, s2 = np.sign(_cross(a, b, c)), np.sign(_cross(a, b, d))
    s3, s4 = np.sign(_cross(c, d, a)), np.sign(_cross(c, d, b))
    if s1 * s2 < 0 and s3 * s4 < 0:
        return True
    return any(
        (
            _on_segment(c, a, b),
            _on_segment(d, a, b),
            _on_segment(a, c, d),
            _on_segment(b, c, d),
        )
    )


def oracle_is_valid(rings) -> bool:
    """True when no two segments share a point, except consecutive segments
    sharing only their common vertex."""
    segs = []
    for r, ring in enumerate(rings):
        pts = [(Fraction(float(x)), Fraction(float(y))) for x, y in ring]
        n = len(pts)
        segs += [(r, k, n, pts[k], pts[(k + 1) % n]) for k in range(n)]
    for (r1, k1, n1, a, b), (r2, k2, _, c, d) in itertools.combinations(segs, 2):
        if r1 == r2 and (k1 + 1) % n1 == k2:  # a-b then b-d
            v, p, q = b, a, d
        elif r1 == r2 and (k2 + 1) % n1 == k1:  # c-a then a-b
            v, p, q = a, b, c
        else:
            if _closed_segments_meet(a, b, c, d):
                return False
            continue
        dot = (p[0] - v[0]) * (q[0] - v[0]) + (p[1] - v[1]) * (q[1] - v[1])
        if _cross(v, p, q) == 0 and dot > 0:
            return False
    return True


# ---------------------------------------------------------------------------
# Shapes
# ---------------------------------------------------------------------------
def clean(ring) -> np.ndarray:
    """Drop consecutive duplicates, including the closing one."""
    out = []
    for p in np.asarray(ring, float):
        if not out or not np.array_equal(p, out[-1]):
            out.append(p)
    while len(out) > 1 and np.array_equal(out[0], out[-1]):
        out.pop()
    return np.array(out, float).reshape(-1, 2)


def square(lo, hi, ccw=True):
    r = np.array([[lo, lo], [hi, lo], [hi, hi], [lo, hi]], float)
    return r if ccw else r[::-1].copy()


def star_shaped(rng, n, center=(0.0, 0.0), radius=1.0):
    """A random polygon star-shaped from `center`: simple, since consecutive
    angles are less than pi apart (for n >= 4; a triangle is simple anyway)."""
    a = (np.arange(n) + rng.uniform(0.0, 0.9, n)) * (2 * np.pi / n)
    r = radius * rng.uniform(0.2, 1.0, n)
    return np.c_[center[0] + r * np.cos(a), center[1] + r * np.sin(a)]


def spiky_star(n, rng, jitter=0.1):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    a += rng.uniform(-jitter, jitter, n) * (2 * np.pi / n)
    r = np.where(np.arange(n) % 2 == 0, 1.0, 0.3)
    return np.c_[r * np.cos(a), r * np.sin(a)]


TRANSFORMS = {
    "identity": lambda r: r,
    # exact transformations of small integer coordinates
    "offset 1e9": lambda r: r + 1e9,
    "scale 2**-30": lambda r: r * 2.0**-30,
    "rotate 90": lambda r: np.c_[-r[:, 1], r[:, 0]],
    "mirror": lambda r: np.c_[-r[:, 0], r[:, 1]],
}

# name: (rings, words one of which the description contains, or None if valid,
#        point the report must be at, or None)
CASES = {
    "square": ([square(0, 1)], None, None),
    "bow-tie": ([np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)], ["cross"], (1, 1)),
    "vertex on edge": (
        [np.array([[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]], float)],
        ["vertex 3 touches segment 0"],
        (2, 0),
    ),
    "fold-back spike": (
        [np.array([[0, 0], [4, 0], [4, 2], [6, 2], [5, 2], [4, 4], [0, 4]], float)],
        ["folds back at vertex 3"],
        (6, 2),
    ),
    "three collinear points": ([np.array([[0, 0], [1, 0], [2, 0]], float)], ["folds back"], None),
    "collinear overlap": (
        [np.array([[0, 0], [4, 0], [4, 2], [3, 2], [3, 0], [1, 0], [1, 2], [0, 2]], float)],
        ["segments 0 and 4 overlap", "touches segment 0"],
        None,
    ),
    "repeated vertex (figure eight)": (
        [np.array([[0, 0], [2, 1], [4, 0], [4, 2], [2, 1], [0, 2]], float)],
        ["vertices 1 and 4 coincide"],
        (2, 1),
    ),
    "three segments through one point": (
        [np.array([[-2, -1], [2, 1], [2, -1], [-2, 1], [0, 2], [0, -2]], float)],
        ["cross"],
        (0, 0),
    ),
    "nested valid hole": ([square(0, 10), square(2, 8, ccw=False)], None, None),
    "two disjoint holes": (
        [square(0, 10), square(1, 4, ccw=False), square(5, 9, ccw=False)],
        None,
        None,
    ),
    "hole touching exterior at a point": (
        [square(0, 4), np.array([[0, 2], [2, 1], [2, 3]], float)],
        ["ring 0 touches ring 1"],
        (0, 2),
    ),
    "hole sharing a vertex with exterior": (
        [square(0, 4), np.array([[0, 0], [2, 1], [1, 2]], float)],
        ["ring 0 touches ring 1"],
        (0, 0),
    ),
    "hole crossing exterior": (
        [square(0, 4), np.array([[3, 1], [5, 2], [3, 3]], float)],
        ["ring 0 crosses ring 1"],
        None,
    ),
    "two holes crossing": (
        [square(0, 10), square(1, 4, ccw=False), square(3, 6, ccw=False)],
        ["ring 1 crosses ring 2"],
        None,
    ),
    "hole edge on exterior edge": (
        [square(0, 4), np.array([[1, 0], [3, 0], [2, 1]], float)],
        ["ring 0 overlaps ring 1", "ring 0 touches ring 1"],
        None,
    ),
}


@pytest.mark.parametrize("transform", TRANSFORMS)
@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("case", CASES)
def test_hand_cases(case, method, transform):
    rings, words, point = CASES[case]
    f = TRANSFORMS[transform]
    got = find_self_intersection([f(r) for r in rings], method=method)
    if words is None:
        assert got is None
        return
    assert isinstance(got, SelfIntersection)
    assert any(w in got.what for w in words), got.what
    if point is not None:
        expected = f(np.array([point], float))[0]
        scale = max(1.0, float(np.abs(expected).max()))
        assert np.allclose((got.x, got.y), expected, rtol=0, atol=1e-12 * scale)


def test_bowtie_report_and_result_type():
    got = find_self_intersection([np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)])
    assert got == (1.0, 1.0, "ring 0 segments 0 and 2 cross")
    assert got.to_dict() == {"x": 1.0, "y": 1.0, "what": "ring 0 segments 0 and 2 cross"}


def test_hole_touching_at_a_point():
    """GEOS calls this polygon valid; the strict rule does not."""
    ext, hole = square(0, 4), np.array([[0, 2], [2, 1], [2, 3]], float)
    assert shapely.is_valid(shapely.Polygon(ext, [hole]))
    assert find_self_intersection([ext, hole]) is not None


@pytest.mark.parametrize(
    "delta, expected",
    [(0.0, "touch"), (1.0, None), (-1.0, "cross")],
)
@pytest.mark.parametrize("method", EXPLICIT)
def test_one_ulp_decides(method, delta, expected):
    """A vertex on, one ulp above, or one ulp below a slanted edge far from
    the origin; float64 alone cannot tell these apart."""
    a = 1e9
    ulp = np.spacing(a)
    # the edge (a, a) -> (a + 3, a + 1) passes through (a + 1.5, a + 0.5)
    ring = np.array(
        [[a, a], [a + 3, a + 1], [a + 3, a + 4], [a + 1.5, a + 0.5 + delta * ulp], [a, a + 4]]
    )
    got = find_self_intersection([ring], method=method)
    assert oracle_is_valid([ring]) == (got is None)
    if expected is None:
        assert got is None
    else:
        assert expected in got.what


# ---------------------------------------------------------------------------
# The orientation predicate
# ---------------------------------------------------------------------------
def _exact_orient(a, b, c):
    a, b, c = ([Fraction(float(v)) for v in p] for p in (a, b, c))
    return int(np.sign(_cross(a, b, c)))


finite = st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False)


@settings(max_examples=200, deadline=None)
@given(
    a=st.tuples(finite, finite),
    b=st.tuples(finite, finite),
    t=st.floats(-2, 3),
    nudge=st.tuples(st.integers(-3, 3), st.integers(-3, 3)),
    exponent=st.sampled_from([-520, -300, -30, 0, 30, 300, 520]),
)
def test_orientation_is_exact(a, b, t, nudge, exponent):
    scale = 2.0**exponent
    a = [v * scale for v in a]
    b = [v * scale for v in b]
    c = [p + t * (q - p) for p, q in zip(a, b)]  # on, or a hair off, the line
    for k in range(2):
        for _ in range(abs(nudge[k])):
            c[k] = float(np.nextafter(c[k], np.inf if nudge[k] > 0 else -np.inf))
    expected = _exact_orient(a, b, c)
    assert _orient(*a, *b, *c) == expected
    cols = [np.array([v]) for v in (*a, *b, *c)]
    with np.errstate(all="ignore"):  # as inside find_self_intersection
        assert _orient_signs(*cols)[0] == expected


def test_orientation_vectorized_many_near_collinear():
    rng = np.random.default_rng(7)
    m = 2000
    a = rng.uniform(-1, 1, (m, 2)) * 10.0 ** rng.integers(-9, 10, (m, 1))
    a += rng.choice([0.0, 1e9], (m, 1))
    b = a + rng.uniform(-1, 1, (m, 2)) * 10.0 ** rng.integers(-9, 3, (m, 1))
    c = a + rng.uniform(-1, 2, (m, 1)) * (b - a)
    c[::3] = np.nextafter(c[::3], np.inf)
    # half of them on a pixel grid, where the differences are exact
    a[::2], b[::2], c[::2] = np.round(a[::2]), np.round(b[::2]), np.round(c[::2])
    got = _orient_signs(a[:, 0], a[:, 1], b[:, 0], b[:, 1], c[:, 0], c[:, 1])
    expected = [_exact_orient(*p) for p in zip(a, b, c)]
    assert got.tolist() == expected


def test_orientation_extreme_magnitudes():
    # products overflow to inf or underflow below the normal range
    for s in (1e200, 1e-200, 1e-310):
        a, b, c = (0.0, 0.0), (3 * s, 1 * s), (1.5 * s, 0.5 * s)
        assert _orient(*a, *b, *c) == _exact_orient(a, b, c)
        c2 = (c[0], float(np.nextafter(c[1], np.inf)))
        assert _orient(*a, *b, *c2) == _exact_orient(a, b, c2)


# ---------------------------------------------------------------------------
# Properties against the oracle and GEOS
# ---------------------------------------------------------------------------
small_int_ring = st.lists(
    st.tuples(st.integers(0, 5), st.integers(0, 5)), min_size=3, max_size=9
).map(clean)


@settings(max_examples=250, deadline=None)
@given(
    rings=st.lists(small_int_ring, min_size=1, max_size=3),
    transform=st.sampled_from(list(TRANSFORMS)),
)
def test_small_integer_rings_match_oracle(rings, transform):
    rings = [TRANSFORMS[transform](r) for r in rings if len(r) >= 3]
    if not rings:
        return
    expected = oracle_is_valid(rings)
    for method in EXPLICIT:
        assert (find_self_intersection(rings, method=method) is None) == expected


@settings(max_examples=250, deadline=None)
@given(ring=small_int_ring)
def test_single_ring_matches_geos(ring):
    if len(ring) < 3:
        return
    expected = shapely.LinearRing(ring).is_simple
    for method in EXPLICIT:
        assert (find_self_intersection([ring], method=method) is None) == expected


@settings(max_examples=150, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(3, 40),
    swaps=st.integers(0, 2),
    on_grid=st.booleans(),
)
def test_star_shaped_and_permuted_match_geos(seed, n, swaps, on_grid):
    rng = np.random.default_rng(seed)
    ring = star_shaped(rng, n, radius=8.0 if on_grid else 1.0)
    for _ in range(swaps):
        i, j = rng.integers(0, n, 2)
        ring[[i, j]] = ring[[j, i]]
    if on_grid:
        ring = np.round(ring)
    ring = clean(ring)
    if len(ring) < 3:
        return
    expected = shapely.LinearRing(ring).is_simple
    if swaps == 0 and not on_grid:
        assert expected
    for method in EXPLICIT:
        assert (find_self_intersection([ring], method=method) is None) == expected


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), holes=st.integers(1, 3), on_grid=st.booleans())
def test_polygons_with_holes_match_oracle(seed, holes, on_grid):
    rng = np.random.default_rng(seed)
    scale = 12.0 if on_grid else 1.0
    rings = [star_shaped(rng, int(rng.integers(3, 12)), radius=scale)]
    for _ in range(holes):
        c = rng.uniform(-0.4, 0.4, 2) * scale
        hole = star_shaped(rng, int(rng.integers(3, 7)), center=c, radius=0.35 * scale)
        rings.append(hole[::-1])
    if on_grid:
        rings = [np.round(r) for r in rings]
    rings = [clean(r) for r in rings]
    rings = [r for r in rings if len(r) >= 3]
    expected = oracle_is_valid(rings)
    for method in EXPLICIT:
        assert (find_self_intersection(rings, method=method) is None) == expected


@pytest.mark.parametrize("seed", range(6))
def test_grid_and_sweep_agree_on_larger_polygons(seed):
    rng = np.random.default_rng(seed)
    ring = star_shaped(rng, 600)
    if seed % 2:
        ring = np.round(ring * 200)
    if seed % 3:
        k = int(rng.integers(0, len(ring)))
        ring[k] *= 1.4  # usually creates a crossing or a touch
    ring = clean(ring)
    expected = shapely.LinearRing(ring).is_simple
    for method in METHODS:
        assert (find_self_intersection([ring], method=method) is None) == expected


@pytest.mark.parametrize("method", METHODS)
def test_spiky_star(method):
    rng = np.random.default_rng(3)
    ring = spiky_star(2000, rng)
    assert find_self_intersection([ring], method=method) is None
    bad = ring.copy()
    bad[700] = 0.5 * (ring[703] + ring[704])  # the tip lands between two spikes
    got = find_self_intersection([bad], method=method)
    assert got is not None and "cross" in got.what
    assert not shapely.LinearRing(bad).is_simple


@pytest.mark.parametrize("seed", range(4))
def test_sweep_status_split_into_many_blocks(monkeypatch, seed):
    """Blocks of at most 4 records: locating, replacing, inserting and removing
    records cross block boundaries all the time; the answers stay GEOS's."""
    import corral._simple as simple

    monkeypatch.setattr(simple, "_SWEEP_BLOCK", 2)
    rng = np.random.default_rng(seed)
    good = spiky_star(600, rng) if seed % 2 else clean(star_shaped(rng, 400))
    bad = good.copy()
    k = 2 * int(rng.integers(0, len(good) // 2 - 3))
    bad[k] = 0.5 * (good[k + 3] + good[k + 4])
    hole = 0.1 * square(-1, 1, ccw=False)  # well inside the inner radius 0.2
    for rings in ([good], [bad], [good, hole], [bad, hole]):
        expected = shapely.Polygon(rings[0], rings[1:]).is_valid
        assert (find_self_intersection(rings, method="sweep") is None) == expected
        assert (find_self_intersection(rings, method="grid") is None) == expected
    assert not shapely.Polygon(bad).is_valid  # the moved vertex made a crossing


def toothed_bars(k, t, tooth):
    """``k`` bars ``[0, 10] x [2j, 2j + 1]``; bar ``t`` has a triangular tooth of
    height ``|tooth|`` on its top (``tooth > 0``) or bottom side, which reaches
    into the next bar when it is longer than 1 (then it crosses that bar's edge,
    the only crossing)."""
    rings = []
    for j in range(k):
        y0, y1 = 2.0 * j, 2.0 * j + 1
        a, b, c = 4 + 0.3 * j, 4.1 + 0.3 * j, 4.2 + 0.3 * j
        bottom, top = [[0, y0], [10, y0]], [[10, y1], [0, y1]]
        if j == t and tooth < 0:
            bottom = [[0, y0], [a, y0], [b, y0 + tooth], [c, y0], [10, y0]]
        elif j == t:
            top = [[10, y1], [c, y1], [b, y1 + tooth], [a, y1], [0, y1]]
        rings.append(np.array(bottom + top, float))
    return rings


@pytest.mark.parametrize("transpose", [False, True])
@pytest.mark.parametrize("tooth", [1.5, -1.5, 0.5, -0.5])
def test_sweep_finds_a_crossing_next_to_a_block_boundary(monkeypatch, tooth, transpose):
    """With blocks of at most 4 records, the one crossing pair becomes adjacent
    across a block boundary for some position of the tooth: a neighbour looked
    up in the wrong block would miss it."""
    import corral._simple as simple

    monkeypatch.setattr(simple, "_SWEEP_BLOCK", 2)
    for t in range(1, 11):
        rings = toothed_bars(12, t, tooth)
        if transpose:  # x and y swapped (and the rings reversed to stay CCW)
            rings = [r[::-1, ::-1].copy() for r in rings]
        got = find_self_intersection(rings, method="sweep")
        if abs(tooth) > 1:
            assert got is not None and "crosses" in got.what, (t, got)
        else:
            assert got is None, (t, got)
        assert (find_self_intersection(rings, method="grid") is None) == (got is None)


def pixel_rings(img) -> list[np.ndarray]:
    """Boundary of a pixel set as rings of unit steps (every corner kept)."""
    edges = {}
    for r, c in zip(*np.nonzero(img)):
        corners = [(c, r), (c + 1, r), (c + 1, r + 1), (c, r + 1)]
        for p, q in zip(corners, corners[1:] + corners[:1]):
            if edges.get(q, {}).pop(p, None) is None:  # shared edges cancel
                edges.setdefault(p, {})[q] = True
    rings = []
    while any(edges.values()):
        start = next(p for p, out in edges.items() if out)
        ring, p = [], start
        while True:
            ring.append(p)
            p = next(iter(edges[ring[-1]]))
            del edges[ring[-1]][p]
            if p == start:
                break
        rings.append(np.array(ring, float))
    return rings


@pytest.mark.parametrize("method", METHODS)
def test_pixel_outline(method):
    """A pixel-boundary outline: axis-parallel unit steps, many collinear."""
    img = np.zeros((14, 14), bool)
    img[2:12, 3:11] = True
    img[4:6, 3:7] = False  # a notch
    img[8:10, 5:8] = False  # a hole
    (ring, hole) = sorted(pixel_rings(img), key=len, reverse=True)
    assert len(ring) == 2 * (10 + 8) + 2 * 4  # every unit corner is a vertex
    assert find_self_intersection([ring, hole], method=method) is None
    assert shapely.is_valid(shapely.Polygon(ring, [hole]))
    # a pixel of the hole set diagonal to another: the hole touches itself
    img[10, 8] = False
    rings = sorted(pixel_rings(img), key=len, reverse=True)
    got = find_self_intersection(rings, method=method)
    assert got is not None and (got.x, got.y) == (8.0, 10.0)


# ---------------------------------------------------------------------------
# Input errors
# ---------------------------------------------------------------------------
@pytest.mark.parametrize(
    "rings, match",
    [
        ([np.zeros((2, 2))], "at least 3 vertices"),
        ([np.zeros((4, 3))], r"shape \(n, 2\)"),
        ([np.array([[0, 0], [1, 0], [np.nan, 1]])], "non-finite"),
        ([], "at least one ring"),
    ],
)
def test_bad_input(rings, match):
    with pytest.raises(InvalidShapeError, match=match):
        find_self_intersection(rings)


def test_bad_method():
    with pytest.raises(InvalidParameterError,
                       match="^method must be one of 'auto', 'grid', 'sweep'; got 'fast'$"):
        find_self_intersection([square(0, 1)], method="fast")


def test_consecutive_duplicate_is_reported():
    ring = np.array([[0, 0], [1, 0], [1, 0], [1, 1]], float)
    got = find_self_intersection([ring])
    assert got is not None and "coincide" in got.what
