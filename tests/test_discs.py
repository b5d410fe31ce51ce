"""Tests of corral.discs: every choice inside the discs captures."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from helpers import make_ring

from corral import discs as discs_module
from corral import examples as ex
from corral.capture import check_capture, check_capture_batch
from corral.discs import best_cage, capturing_discs, is_capturing
from corral.errors import InfeasibleError, InvalidParameterError
from corral.formation import STRATEGIES, formation
from corral.tolerance import Tolerance, as_tolerance

L_SUBSET = [[0, 0], [2, 0], [2, 1], [0, 1]]

CASES = [  # (name, shape, radius, strategy, extra robots, subset)
    ("square-circle", ex.rectangle(1.0, 1.0), 0.1, "enclosing-circle", 2, None),
    ("hexagon-fewest", ex.regular_polygon(6), 0.05, "fewest", 0, None),
    ("ellipse-fewest", ex.ellipse(), 0.05, "fewest", 1, None),
    ("ellipse-circle-r0", ex.ellipse(), 0.0, "subset-circle", 3, None),
    ("l-shape-subset", ex.l_shape(), 0.1, "subset-circle", 2, L_SUBSET),
    ("triangle-hull", ex.catalogue()["triangle"], 0.02, "hull", 1, None),
    # 10 robots of radius 0.3 around the unit square: the robots-apart rows bind
    ("square-crowded", ex.rectangle(1.0, 1.0), 0.3, "enclosing-circle", 6, None),
    ("l-reflex-fewest", np.array([[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]], float), 0.1,
     "fewest", 2, None),
]


def _min_pair_distance(X):
    """Smallest distance between two robots of each choice X (k, n, 2), brute force."""
    n = X.shape[1]
    d = np.hypot(X[:, :, None, 0] - X[:, None, :, 0], X[:, :, None, 1] - X[:, None, :, 1])
    d[:, np.arange(n), np.arange(n)] = np.inf
    return d.min((1, 2))


def _samples(icd, k, rng):
    """Uniform samples plus samples on the disc boundaries (the worst case)."""
    g = np.random.default_rng(rng)
    X = icd.sample(k // 2, rng=g)
    ang = 2 * np.pi * g.random((k - k // 2, len(icd.radii)))
    rad = icd.radii * (1 - 1e-12)
    Y = icd.centers + rad[:, None] * np.stack([np.cos(ang), np.sin(ang)], -1)
    return np.concatenate([X, Y])


def _formation(shape, r, strategy, extra, subset):
    f = formation(shape, r, strategy=strategy, subset=subset)
    if extra:
        f = formation(shape, r, strategy=strategy, subset=subset, n=f.n + extra)
    return f


@pytest.fixture(scope="module", params=CASES, ids=[c[0] for c in CASES])
def case(request):
    name, shape, r, strategy, extra, subset = request.param
    f = _formation(shape, r, strategy, extra, subset)
    uni = capturing_discs(shape, f.robots, r, subset=f.subset)
    mx = capturing_discs(shape, f.robots, r, subset=f.subset, maximal=True, max_iterations=40)
    return shape, r, f, uni, mx


@pytest.mark.parametrize("kind", ["uniform", "maximal"])
def test_every_choice_captures(case, kind):
    shape, r, f, uni, mx = case
    icd = uni if kind == "uniform" else mx
    assert icd.min_radius > 0
    X = _samples(icd, 10_000, rng=7)
    assert icd.contains(X).all()
    ok = check_capture_batch(shape, X, r, subset=f.subset)
    assert ok.all(), f"{(~ok).sum()} of {len(X)} choices fail"
    # robots anywhere in their discs never overlap each other
    assert _min_pair_distance(X).min() >= 2 * r * (1 - 1e-9)


def test_maximal_not_smaller(case):
    _, _, _, uni, mx = case
    assert mx.min_radius >= uni.min_radius * (1 - 1e-9)
    assert mx.radii.sum() >= uni.radii.sum() * (1 - 1e-9)
    assert mx.maximal and not uni.maximal


def test_uniform_touches_formation(case):
    _, _, f, uni, _ = case
    # the paper's uniform discs: one radius, each touching its robot from outside
    assert np.ptp(uni.radii) == 0
    assert np.hypot(*(uni.centers - f.robots).T) == pytest.approx(uni.radii, rel=1e-9)


def test_gap_bound_analytic():
    # regular n-gon formation around a disc-like 64-gon: the gap rule caps rho at
    # (D - 2 (R + rho) sin(pi/n)) / 2 for centers moved out to radius R + rho
    A = ex.regular_polygon(64, 1.0)
    r = 0.05
    f = formation(A, r, strategy="enclosing-circle", n=12)
    R = float(np.hypot(*f.robots[0]))
    D = f.width + 2 * r
    s = np.sin(np.pi / 12)
    cap = (D - 2 * R * s) / (2 * s + 2)
    icd = capturing_discs(A, f.robots, r)
    assert 0 < icd.min_radius <= cap
    # and the sampled guarantee
    assert check_capture_batch(A, _samples(icd, 4000, 3), r).all()


def test_growth_with_n():
    # more robots, larger discs (Fig. 10c) while the gaps bind; with many robots
    # the convex-cycle rule binds instead (a robot may move inward only by about
    # half its height over its neighbours' line, ~ R (pi / n)^2), so the growth
    # stops: corral claims capture for convex cycles only.
    A = ex.regular_polygon(12, 1.0)
    r = 0.05
    n0 = formation(A, r, strategy="enclosing-circle").n
    rad = [capturing_discs(A, formation(A, r, strategy="enclosing-circle", n=n).robots,
                           r).min_radius for n in range(n0, n0 + 3)]
    assert all(b > a for a, b in zip(rad, rad[1:])), rad
    big = formation(A, r, strategy="enclosing-circle", n=60)
    h = float(np.hypot(*big.robots[0])) * (1 - np.cos(2 * np.pi / 60))
    assert capturing_discs(A, big.robots, r).min_radius < h / 2


def test_collinear_robots_get_zero_discs():
    # robots on the offset rectangle: collinear runs leave no room for uniform discs
    A = ex.rectangle(3.0, 1.0)
    f = formation(A, 0.05, strategy="hull")
    icd = capturing_discs(A, f.robots, 0.05)
    assert icd.min_radius == 0
    assert check_capture(A, icd.centers, 0.05)
    # maximal discs move the centers off the lines and get room
    mx = capturing_discs(A, f.robots, 0.05, maximal=True, max_iterations=60)
    assert mx.radii.sum() > 0
    assert check_capture_batch(A, _samples(mx, 2000, 5), 0.05).all()


def test_clockwise_input():
    A = ex.ellipse()
    f = formation(A, 0.05, strategy="enclosing-circle", n=9)
    a = capturing_discs(A, f.robots, 0.05)
    b = capturing_discs(A, f.robots[::-1], 0.05)
    assert b.radii[::-1] == pytest.approx(a.radii)
    assert b.centers[::-1] == pytest.approx(a.centers)


def test_not_captured_raises():
    A = ex.rectangle(1.0, 1.0)
    with pytest.raises(InfeasibleError, match="robots do not capture the object"):
        capturing_discs(A, make_ring(4, 3.0), 0.0)


def test_contains_and_dict():
    A = ex.ellipse()
    f = formation(A, 0.05, strategy="enclosing-circle", n=8)
    icd = capturing_discs(A, f.robots, 0.05)
    assert icd.contains(icd.centers) is True
    far = icd.centers + 2 * icd.radii[:, None] + 1e-3
    assert icd.contains(far) is False
    got = icd.contains(np.stack([icd.centers, far]))
    assert got.tolist() == [True, False]
    with pytest.raises(InvalidParameterError, match=r"positions must have shape \(8, 2\)"):
        icd.contains(np.zeros((7, 2)))
    d = json.loads(json.dumps(icd.to_dict()))
    assert d["min_radius"] == pytest.approx(icd.min_radius)
    assert len(d["centers"]) == 8


def test_seeded():
    A = ex.ellipse()
    f = formation(A, 0.05, strategy="enclosing-circle", n=7)
    a = capturing_discs(A, f.robots, 0.05, maximal=True, max_iterations=20, rng=3)
    b = capturing_discs(A, f.robots, 0.05, maximal=True, max_iterations=20, rng=3)
    assert np.array_equal(a.radii, b.radii) and np.array_equal(a.centers, b.centers)
    # a Generator drives the same search as its seed
    c = capturing_discs(A, f.robots, 0.05, maximal=True, max_iterations=20,
                        rng=np.random.default_rng(3))
    assert np.array_equal(a.radii, c.radii) and np.array_equal(a.centers, c.centers)


def test_robots_apart_analytic():
    # 10 robots equally spaced on radius R around the unit square, r = 0.3:
    # uniform discs move the centers out to R + rho; two neighbours stay 2r
    # apart iff 2 rho <= 2 (R + rho) sin(pi / 10) - 2r, i.e.
    # rho <= (R sin - r) / (1 - sin); this binds before the gap rule does
    A = ex.rectangle(1.0, 1.0)
    r = 0.3
    f = formation(A, r, strategy="enclosing-circle", n=10)
    R = float(np.hypot(*(f.robots - 0.5).T).mean())
    s = np.sin(np.pi / 10)
    cap = (R * s - r) / (1 - s)
    icd = capturing_discs(A, f.robots, r)
    assert icd.min_radius == pytest.approx(cap, rel=1e-5)
    assert icd.min_radius <= cap * (1 + 1e-12)
    X = _samples(icd, 10_000, rng=11)
    assert _min_pair_distance(X).min() >= 2 * r * (1 - 1e-9)
    mx = capturing_discs(A, f.robots, r, maximal=True, max_iterations=30)
    C = mx.centers
    i, j = np.triu_indices(10, 1)
    assert (np.hypot(*(C[i] - C[j]).T) >= mx.radii[i] + mx.radii[j] + 2 * r - 1e-12).all()
    assert _min_pair_distance(_samples(mx, 10_000, rng=12)).min() >= 2 * r * (1 - 1e-9)


def test_overlapping_robots_raise():
    # a ring that would capture as points, but the discs of radius 0.3 overlap
    A = ex.rectangle(1.0, 1.0)
    ring = make_ring(12, 1.0, center=(0.5, 0.5))
    with pytest.raises(InfeasibleError, match="robots-overlap"):
        capturing_discs(A, ring, 0.3)


@pytest.mark.parametrize("name", ["square", "l_shape", "glyph_A"])
def test_best_cage_beats_plain(name):
    A = ex.catalogue()[name]
    r = 0.05
    cage = best_cage(A, r, max_iterations=20)
    f = formation(A, r)
    plain = capturing_discs(A, f.robots, r, subset=f.subset, maximal=True, max_iterations=20)
    assert cage.maximal and cage.min_radius >= plain.min_radius * (1 - 1e-12) > 0
    X = _samples(cage, 10_000, rng=5)
    assert check_capture_batch(A, X, r, subset=cage.subset).all()
    assert _min_pair_distance(X).min() >= 2 * r * (1 - 1e-9)


def test_best_cage_uniform_and_fixed_n():
    A = ex.catalogue()["l_shape"]
    r = 0.05
    f = formation(A, r)
    plain = capturing_discs(A, f.robots, r, subset=f.subset)
    cage = best_cage(A, r, maximal=False)
    # uniform: the best of >= 5 formations per strategy, the plain one among them
    assert not cage.maximal and np.ptp(cage.radii) == 0
    assert cage.min_radius >= plain.min_radius * (1 - 1e-9)
    assert cage.min_radius > 2 * plain.min_radius  # the L's fewest formation is cramped
    one = best_cage(A, r, n=8, maximal=False, candidates=("enclosing-circle", "fewest"))
    assert len(one.robots) == 8
    with pytest.raises(InvalidParameterError, match="candidates must be strategies"):
        best_cage(A, r, candidates=("circle",))
    with pytest.raises(InfeasibleError, match="no candidate strategy gives a formation"):
        best_cage(ex.rectangle(1.0, 1.0), 0.3, n=3, candidates=("enclosing-circle",))


# ----------------------------------------------------------------------------- results


def test_a_formation_passes_its_strategy_through():
    A = ex.l_shape()
    f = formation(A, 0.1, strategy="subset-circle", clearance=0.05)
    icd = capturing_discs(A, f, 0.1)
    assert icd.strategy == "subset-circle" and icd.clearance == pytest.approx(0.05)
    assert np.array_equal(icd.subset, f.subset) and np.array_equal(icd.robots, f.robots)
    same = capturing_discs(A, f.robots, 0.1, subset=f.subset)
    assert same.strategy is None and same.clearance is None
    assert np.array_equal(icd.radii, same.radii) and np.array_equal(icd.centers, same.centers)
    d = json.loads(json.dumps(icd.to_dict()))
    assert d["strategy"] == "subset-circle" and d["clearance"] == pytest.approx(0.05)
    assert json.loads(json.dumps(same.to_dict()))["strategy"] is None


def test_discs_are_read_only_and_truthy():
    A = ex.ellipse()
    icd = capturing_discs(A, formation(A, 0.05, strategy="enclosing-circle", n=8), 0.05)
    assert bool(icd) is True
    for name in ("centers", "radii", "robots", "subset"):
        assert not getattr(icd, name).flags.writeable, name
    with pytest.raises(ValueError, match="read-only"):
        icd.radii[0] = 1.0


def test_best_cage_names_the_winner():
    # the winner is rebuilt from its strategy, robot count and clearance
    A = ex.catalogue()["l_shape"]
    r = 0.05
    cage = best_cage(A, r, maximal=False)
    assert cage.strategy in STRATEGIES and cage.clearance >= 0
    again = formation(A, r, strategy=cage.strategy, n=len(cage.robots),
                      clearance=cage.clearance, subset=cage.subset)
    assert np.array_equal(again.robots, cage.robots)
    assert np.array_equal(capturing_discs(A, again, r).radii, cage.radii)


def test_best_cage_progress_counts_to_its_total():
    calls = []
    best_cage(ex.rectangle(1.0, 1.0), 0.1, max_iterations=3, max_extra_robots=1,
              candidates=("fewest", "enclosing-circle"), clearances=(0.0,),
              progress=lambda done, total: calls.append((done, total)))
    total = calls[-1][1]
    # two strategies, the screening, and 3 steps for each search (the best few and the plain)
    assert calls[-1] == (total, total) and total == 2 + 1 + (discs_module._REFINED + 1) * 3
    done = [c[0] for c in calls]
    assert done == sorted(done) and all(t == total for _, t in calls)


@pytest.mark.parametrize("call,match", [
    (lambda A, P: capturing_discs(A, P, 0.05, max_iterations=-1),
     "max_iterations must be an int >= 0, got -1"),
    (lambda A, P: capturing_discs(A, P, 0.05, rng=-1), "rng must be a numpy Generator"),
    (lambda A, P: capturing_discs(A, P, 0.05, maximal="yes"), "maximal must be True or False"),
    (lambda A, P: best_cage(A, 0.05, max_extra_robots=-1),
     "max_extra_robots must be an int >= 0, got -1"),
    (lambda A, P: best_cage(A, 0.05, max_iterations=1.5), "max_iterations must be an int"),
    (lambda A, P: best_cage(A, 0.05, rng="x"), "rng must be a numpy Generator"),
])
def test_parameters_are_validated(call, match):
    A = ex.rectangle(1.0, 1.0)
    P = make_ring(8, 1.0, center=(0.5, 0.5))
    with pytest.raises(InvalidParameterError, match=match):
        call(A, P)


# ----------------------------------------------------------------------------- tolerance


def test_disc_slack_is_passed_down():
    # 12 robots around a near-disc: the default discs leave no slack to spare
    # on their binding rows, so a larger slack rejects them and shrinks new ones
    A = ex.regular_polygon(64, 1.0)
    r = 0.05
    f = formation(A, r, strategy="enclosing-circle", n=12)
    icd = capturing_discs(A, f.robots, r)
    wide = Tolerance(disc_slack=1e-3)
    assert is_capturing(A, icd.centers, icd.radii, r)
    assert not is_capturing(A, icd.centers, icd.radii, r, tolerance=wide)
    small = capturing_discs(A, f.robots, r, tolerance=wide)
    assert 0 < small.min_radius < icd.min_radius
    assert is_capturing(A, small.centers, small.radii, r, tolerance=wide)


def test_disc_contact_keeps_robots_apart():
    # 10 robots of radius 0.3 around the unit square: the robots-apart rows
    # bind, so a contact margin of 1e-3 (W + 2r) costs half of it per disc
    A = ex.rectangle(1.0, 1.0)
    r = 0.3
    f = formation(A, r, strategy="enclosing-circle", n=10)
    a = capturing_discs(A, f.robots, r)
    b = capturing_discs(A, f.robots, r, tolerance=Tolerance(disc_contact=1e-3))
    R = float(np.hypot(*(f.robots - 0.5).T).mean())
    s = np.sin(np.pi / 10)
    # two neighbours moved out to R + rho: 2 (R + rho) s >= 2 rho + 2r + 1e-3 D
    cap = (R * s - r - 0.5e-3 * (f.width + 2 * r)) / (1 - s)
    assert b.min_radius == pytest.approx(cap, rel=1e-5) and b.min_radius <= cap * (1 + 1e-12)
    assert b.min_radius < a.min_radius


# ----------------------------------------------------------------------------- the rows


def _frame_and_robots(shape, r, n, strategy="enclosing-circle"):
    f = formation(shape, r, strategy=strategy, n=n)
    F = discs_module._frame(shape, f.capture, r, as_tolerance(None))
    return F, f.robots - F.origin


def _wobbled(P, scale, seed, about=0.1):
    """The robots moved outward (up to ``scale``) and about at random."""
    g = np.random.default_rng(seed)
    u = discs_module._bisectors(P)
    return P + u * scale * g.random((len(P), 1)) + about * scale * g.normal(size=P.shape)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), which=st.sampled_from(["L", "hexagon", "64-gon"]))
def test_implied_rows_are_implied(seed, which):
    # the rows dropped as implied by the radius bounds change no verdict: the
    # same radii pass or fail with every row kept (_IMPLIED = inf keeps all)
    shape = {"L": ex.l_shape(), "hexagon": ex.regular_polygon(6),
             "64-gon": ex.regular_polygon(64)}[which]
    g = np.random.default_rng(seed)
    n = int(g.integers(6, 13))
    F, P = _frame_and_robots(shape, 0.1, n)
    C = _wobbled(P, 0.3 * F.D, seed)
    pruned = discs_module._constraints(F, C)
    t = float(discs_module._allowances(pruned, n).min())
    if not t > 0:
        return
    saved = discs_module._IMPLIED
    discs_module._IMPLIED = np.inf
    try:
        full = discs_module._constraints(F, C)
    finally:
        discs_module._IMPLIED = saved
    assert len(full.one.b) >= len(pruned.one.b)
    assert float(discs_module._allowances(full, n).min()) == pytest.approx(t, rel=1e-12)
    for _ in range(20):
        rho = t * g.random(n) * 3
        assert discs_module._feasible(pruned, rho) == discs_module._feasible(full, rho)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), which=st.sampled_from(["L", "hexagon", "64-gon"]),
       k=st.integers(2, 12))
def test_many_center_sets_in_one_pass_allow_what_each_allows_alone(seed, which, k):
    # _looks stacks k cycles into one pass over the rules (the search's
    # gradients and scans): each cycle's allowances must be those of _look
    # bit for bit, robots-apart rows never pairing robots of two cycles
    shape = {"L": ex.l_shape(), "hexagon": ex.regular_polygon(6),
             "64-gon": ex.regular_polygon(64)}[which]
    g = np.random.default_rng(seed)
    n = int(g.integers(6, 13))
    F, P = _frame_and_robots(shape, 0.1, n)
    Cs = np.stack([_wobbled(P, 0.3 * F.D, seed + s) for s in range(k)])
    Cs[0] = Cs[1]  # two cycles on the same spot: their robots overlap each other's
    for one, many in zip([discs_module._look(F, C) for C in Cs], discs_module._looks(F, Cs)):
        assert np.array_equal(one.allow, many.allow) and one.t == many.t


def test_windows_read_the_same_rows_as_all_vertices():
    # a 1024-gon: rows from windows of B's vertices near each gap line (found by
    # edge-normal angles) against rows from every vertex
    A = ex.regular_polygon(1024, 1.0)
    F, P = _frame_and_robots(A, 0.05, 40)
    tried = 0
    for seed in range(8):
        C = _wobbled(P, 0.003 * F.D, seed, about=0.05)
        win = discs_module._constraints(F, C)
        saved = discs_module._GRID_VERTICES
        discs_module._GRID_VERTICES = 10**9
        try:
            grid = discs_module._constraints(F, C)
        finally:
            discs_module._GRID_VERTICES = saved
        a, b = discs_module._allowances(win, 40), discs_module._allowances(grid, 40)
        assert a.min() == pytest.approx(b.min(), rel=1e-9)
        if not a.min() > 0:
            continue
        tried += 1
        g = np.random.default_rng(seed)
        for _ in range(20):
            rho = a.min() * g.random(40) * 2
            assert discs_module._feasible(win, rho) == discs_module._feasible(grid, rho)
    assert tried >= 4


def test_closed_form_max_min_matches_a_linear_program():
    # for fixed centers the largest smallest radius is the smallest allowance
    # (coefficients >= 0): the same as maximizing t with rho_i >= t by HiGHS
    import scipy.sparse as sp
    from scipy.optimize import linprog

    for shape, n in ((ex.l_shape(), 9), (ex.glyph("A"), 8), (ex.rectangle(1.0, 1.0), 7)):
        F, P = _frame_and_robots(shape, 0.1, n)
        C = P + 0.05 * F.D * discs_module._bisectors(P)
        cons = discs_module._constraints(F, C)
        t = float(discs_module._allowances(cons, n).min())
        M, b = discs_module._linear_rows(cons, n)
        A_ub = sp.vstack([sp.hstack([M, sp.csr_matrix((M.shape[0], 1))]),
                          sp.hstack([-sp.identity(n), sp.csr_matrix(np.ones((n, 1)))])])
        res = linprog(np.r_[np.zeros(n), -1.0], A_ub=A_ub.tocsr(), b_ub=np.r_[b, np.zeros(n)],
                      bounds=[(0, None)] * (n + 1), method="highs")
        assert res.status == 0 and res.x[-1] == pytest.approx(t, rel=1e-7)


# ----------------------------------------------------------------------------- maximal discs


def test_maximal_grows_with_robots_on_a_disc():
    # Fig. 10c: more robots on the ring, shorter gaps, larger discs; from the
    # fewest (3) to three more, the smallest maximal disc grows strictly, and
    # beats the paper's uniform discs
    A = ex.regular_polygon(64, 1.0)
    r = 0.1
    n0 = formation(A, r, strategy="enclosing-circle").n
    assert n0 == 3
    got = []
    for n in range(n0, n0 + 4):
        f = formation(A, r, strategy="enclosing-circle", n=n)
        mx = capturing_discs(A, f, r, maximal=True, max_iterations=30)
        uni = capturing_discs(A, f, r)
        assert mx.min_radius >= uni.min_radius
        assert is_capturing(A, mx.centers, mx.radii, r, subset=mx.subset)
        got.append(mx.min_radius)
    assert all(b > a * 1.05 for a, b in zip(got, got[1:])), got
    # reference values of this search (W + 2r = 2.2): 0.079, 0.188, 0.215, 0.244
    assert got[0] > 0.075 and got[-1] > 0.24


def test_convexity_caps_the_discs_of_many_robots():
    # every robot must stick out of its neighbours' chord by more than twice the
    # smallest radius (rule d for every choice) while the gaps stay below W + 2r
    # and the turning sums to 2 pi: rho <= D sin(2 pi / n) / (2 (1 + sin(2 pi / n)))
    A = ex.regular_polygon(64, 1.0)
    r = 0.1
    for n in (8, 12, 20):
        f = formation(A, r, strategy="enclosing-circle", n=n)
        mx = capturing_discs(A, f, r, maximal=True, max_iterations=20)
        s = np.sin(2 * np.pi / n)
        assert 0 < mx.min_radius <= (f.width + 2 * r) * s / (2 * (1 + s))


def test_maximal_discs_move_the_ring_out():
    # the paper's uniform discs stay on the formation's ring; maximal discs find
    # the better ring radius along the bisectors (6 robots around a disc: 0.145 -> 0.244)
    A = ex.regular_polygon(64, 1.0)
    f = formation(A, 0.1, strategy="enclosing-circle", n=6)
    uni = capturing_discs(A, f, 0.1)
    mx = capturing_discs(A, f, 0.1, maximal=True, max_iterations=10)
    assert uni.min_radius == pytest.approx(0.1453, abs=1e-4)
    assert mx.min_radius > 1.6 * uni.min_radius
    assert np.hypot(*mx.centers.T).mean() > np.hypot(*uni.centers.T).mean()


@pytest.mark.parametrize("name", ["square", "l_shape", "glyph_A", "horse"])
def test_best_cage_is_certified_and_deterministic(name):
    A = ex.catalogue()[name]
    a = best_cage(A, 0.1, max_iterations=15)
    b = best_cage(A, 0.1, max_iterations=15)
    assert np.array_equal(a.centers, b.centers) and np.array_equal(a.radii, b.radii)
    assert is_capturing(A, a.centers, a.radii, 0.1, subset=a.subset)
    assert a.min_radius > 0


def test_every_returned_disc_set_passes_is_capturing(case):
    shape, r, f, uni, mx = case
    for icd in (uni, mx):
        assert is_capturing(shape, icd.centers, icd.radii, r, subset=f.subset)


def test_zero_discs_are_the_robots_themselves():
    # collinear robots leave uniform discs no room: radius 0, and the robots,
    # the only choice, capture
    A = ex.rectangle(3.0, 1.0)
    f = formation(A, 0.05, strategy="hull")
    icd = capturing_discs(A, f.robots, 0.05)
    assert icd.min_radius == 0
    assert is_capturing(A, icd.centers, icd.radii, 0.05, subset=icd.subset)
    # maximal discs move the robots off the lines: every disc gets room
    mx = capturing_discs(A, f.robots, 0.05, maximal=True, max_iterations=40)
    assert mx.min_radius > 0.005
    assert is_capturing(A, mx.centers, mx.radii, 0.05, subset=mx.subset)


@settings(max_examples=15, deadline=None)
@given(angle=st.floats(0, 2 * np.pi), dx=st.floats(-1e6, 1e6), dy=st.floats(-1e6, 1e6))
def test_uniform_discs_move_with_the_scene(angle, dx, dy):
    # rotating and translating the object and the robots moves the discs along
    A = ex.ellipse(1.0, 0.6, 32)
    f = formation(A, 0.1, strategy="enclosing-circle", n=9)
    c, s = np.cos(angle), np.sin(angle)
    R = np.array([[c, -s], [s, c]])
    a = capturing_discs(A, f.robots, 0.1)
    b = capturing_discs(A.exterior @ R.T + [dx, dy], f.robots @ R.T + [dx, dy], 0.1)
    assert b.min_radius == pytest.approx(a.min_radius, rel=1e-5)


@pytest.mark.slow
@pytest.mark.parametrize("sides,R,r", [(64, 1.0, 0.001), (1024, 100.0, 0.1)])
def test_maximal_discs_for_a_thousand_robots(sides, R, r):
    import time

    A = ex.regular_polygon(sides, R)
    f = formation(A, r, strategy="enclosing-circle", n=1000)
    t = time.perf_counter()
    mx = capturing_discs(A, f, r, maximal=True)
    took = time.perf_counter() - t
    uni = capturing_discs(A, f, r)
    assert mx.min_radius > 2 * uni.min_radius
    assert is_capturing(A, mx.centers, mx.radii, r, subset=mx.subset)
    assert took < 10  # 0.7 s and 1.3 s on the 2-core machine; a loose bound against hangs
