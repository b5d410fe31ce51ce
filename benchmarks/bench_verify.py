"""Benchmark of corral.verify against OMPL's RRTConnect in SE(2).

For a fixed set of scenes (convex and nonconvex objects of 3 to 100 vertices,
4 to 16 robots, caged and escaping placements, some narrow passages) it
prints, per scene, corral's time to a verdict and, for the escaping scenes,
the time OMPL 2.0.1 (RRTConnect, shapely-based validity checker, the same
escape question) needs to find a path, with the ratio.  A second table does the
same for full-resolution glyph outlines (DejaVu "g", "e", "a", "&", "S": 80 to
170 vertices), robots spread along the outline at 0.9 and 1.3 times ``W + 2r``
(``W``: the width of the glyph's convex hull).  A third table gives,
for rings around convex polygons, the largest gap that ``verify`` still proves
caged and the smallest it shows escaping, relative to the capture bound
``W + 2r`` of Sudsang's condition.

Run::

    PYTHONPATH=src python benchmarks/bench_verify.py [--quick] [--seed 0]

``--seed`` seeds the scene jitter, verify's ``rng`` and OMPL's generators
(OMPL's times still depend on the machine: it plans against a wall clock).
"""

from __future__ import annotations

import argparse
import collections
import statistics
import sys
import time

import numpy as np
import shapely

from corral.shapes import as_shape
from corral.verify import check_path, verify
from corral.width import width

# ----------------------------------------------------------------------------- scenes


def _regular(k, rx=1.0, ry=1.0, phase=0.0):
    t = np.linspace(0, 2 * np.pi, k, endpoint=False) + phase
    return np.c_[rx * np.cos(t), ry * np.sin(t)]


def _shapes():
    star = np.array([[np.cos(t) * (1.0 if k % 2 == 0 else 0.5),
                      np.sin(t) * (1.0 if k % 2 == 0 else 0.5)]
                     for k, t in enumerate(np.linspace(0, 2 * np.pi, 10, endpoint=False))])
    phi = np.linspace(0, 2 * np.pi, 96, endpoint=False)
    rad = 1.0 + 0.22 * np.sin(3 * phi) + 0.08 * np.cos(7 * phi)
    blob = np.c_[rad * np.cos(phi), rad * np.sin(phi)]
    return {
        "rect2x1": (np.array([[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]], float), True),
        "triangle": (np.array([[0.0, 0.0], [1.5, 0.2], [0.4, 1.1]]) - [0.63, 0.43], True),
        "hexagon": (_regular(6), True),
        "ellipse100": (_regular(100, 1.2, 0.6), True),
        "L": (np.array([[0, 0], [2, 0], [2, 0.8], [0.8, 0.8], [0.8, 2], [0, 2]], float)
              - [0.8, 0.8], False),
        "star10": (star, False),
        "blob96": (blob, False),
        "C": (np.array([[-1, -1], [1, -1], [1, -0.4], [-0.4, -0.4], [-0.4, 0.4], [1, 0.4],
                        [1, 1], [-1, 1]], float), False),
    }


def scenes(quick: bool, seed: int):
    """The fixed benchmark set: (name, shape, robots, r)."""
    rng = np.random.default_rng(seed)
    out = []
    ratios = (0.85, 0.95, 1.02, 1.1, 1.3)
    radii = (0.0, 0.1, 0.25)
    for si, (name, (S, convex)) in enumerate(_shapes().items()):
        W = width(S).value
        rho = float(np.hypot(*S.T).max())
        for k, ratio in enumerate(ratios):
            if quick and k % 2 == 1:
                continue
            r = radii[(si + k) % 3]
            g = ratio * (W + 2 * r)
            # fewest robots (4..16) on a circle that clears the object
            for n in range(4, 17):
                Rc = g / (2 * np.sin(np.pi / n))
                if Rc >= rho + r:
                    break
            a = np.linspace(0, 2 * np.pi, n, endpoint=False) + rng.uniform(0, 2 * np.pi)
            P = np.c_[Rc * np.cos(a), Rc * np.sin(a)] + rng.normal(scale=0.004 * g, size=(n, 2))
            tag = "narrow" if ratio == 1.02 else f"gap {ratio:.2f}"
            out.append((f"{name} n={n} r={r:g} {tag}", S, P, r))
    frame = {"exterior": [[-2, -2], [2, -2], [2, 2], [-2, 2]],
             "holes": [[[-1, -1], [1, -1], [1, 1], [-1, 1]]]}
    out.append(("frame+hole robot in hole", frame, np.array([[0.2, 0.1]]), 0.3))
    out.append(("frame+hole robots outside", frame, _regular(5, 3.2, 3.2), 0.3))
    return out


#: Full-resolution DejaVu glyph outlines (about 80 to 170 vertices at their natural scale).
GLYPHS = "gea&S"


def glyph_scenes(quick: bool):
    """Glyph outlines with robots spread along the outline grown by ``r + 0.3 W``,
    consecutive robots ``0.9`` or ``1.3`` times ``W + 2r`` apart along it, where
    ``W`` is the width of the glyph's convex hull (no convex subset is wider,
    and the glyph itself is at least that wide in every direction): the first
    are caged, the second may let the glyph out.  (name, shape, robots, r)."""
    from corral import examples

    out = []
    for ch in GLYPHS[:2] if quick else GLYPHS:
        A = as_shape(examples.glyph(ch))
        W = width(A.exterior).value
        for r in (0.05, 0.1):
            ring = shapely.Polygon(A.exterior).buffer(r + 0.3 * W).exterior
            for ratio in (0.9, 1.3):
                n = max(3, int(np.ceil(ring.length / (ratio * (W + 2 * r)))))
                P = shapely.get_coordinates(shapely.line_interpolate_point(
                    ring, np.arange(n) / n, normalized=True))
                out.append((f"glyph {ch} n={n} r={r:g} gap {ratio:.1f}", A, P, r))
    return out


# ----------------------------------------------------------------------------- OMPL peer


def seed_ompl(seed: int) -> None:
    """Seed OMPL's generators once, before the first planner (OMPL refuses 0)."""
    try:
        from ompl import util as ou
    except ImportError:  # pragma: no cover
        return
    ou.RNG.setSeed(int(seed) + 1)


def ompl_escape(shape, robots, r, timeout):
    """Seconds RRTConnect needs to bring the object far out, or None."""
    try:
        from ompl import base as ob
        from ompl import geometric as og
        from ompl import util as ou
    except ImportError:  # pragma: no cover
        return None, "ompl missing"
    try:
        ou.setLogLevel(ou.LogLevel.LOG_NONE)
    except Exception:  # noqa: BLE001 - the log API differs between builds
        pass
    A = as_shape(shape)
    geom = A.geometry
    shapely.prepare(geom)
    P = np.asarray(robots, float)
    m = P.mean(0)
    rho = float(np.hypot(*A.exterior.T).max())
    reach = float(np.hypot(*(P - m).T).max()) + rho + r
    half = reach + 2 * rho

    def valid(state):
        x, y, th = state.getX(), state.getY(), state.getYaw()
        c, s = np.cos(th), np.sin(th)
        d = P - (x, y)
        q = np.c_[c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]]
        if r > 0:
            return bool((shapely.distance(geom, shapely.points(q)) >= r).all())
        return not bool(shapely.contains_xy(geom, q[:, 0], q[:, 1]).any())

    space = ob.SE2StateSpace()
    b = ob.RealVectorBounds(2)
    b.setLow(0, m[0] - half)
    b.setHigh(0, m[0] + half)
    b.setLow(1, m[1] - half)
    b.setHigh(1, m[1] + half)
    space.setBounds(b)
    space.setLongestValidSegmentFraction(0.002)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(valid)
    start = space.allocState()
    start.setX(0.0)
    start.setY(0.0)
    start.setYaw(0.0)
    goal = space.allocState()
    goal.setX(m[0] + half - rho)
    goal.setY(m[1])
    goal.setYaw(0.0)
    ss.setStartAndGoalStates(start, goal)
    ss.setPlanner(og.RRTConnect(ss.getSpaceInformation()))
    t = time.perf_counter()
    solved = ss.solve(float(timeout))
    el = time.perf_counter() - t
    if solved and ss.haveExactSolutionPath():
        return el, "path"
    return None, f"none in {timeout:g}s"


def ompl_peer(A, P, r, v, elapsed, timeout):
    """For an escape: the path re-checked, OMPL's time as text and its ratio
    to ``elapsed`` (None when OMPL found none, or no escape)."""
    if v.status != "escapes":
        return "", None
    assert check_path(A, P, r, v.path).ok
    o_t, how = ompl_escape(A, P, r, timeout)
    if o_t is None:
        return how, None
    return f"{o_t:9.3f}", o_t / elapsed


# ----------------------------------------------------------------------------- tables


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer scenes, shorter OMPL timeout")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-threshold", action="store_true", help="skip the gap-threshold table")
    args = ap.parse_args(argv)
    timeout = 5.0 if args.quick else 20.0
    seed_ompl(args.seed)
    verify(_shapes()["rect2x1"][0], _regular(8, 1.8, 1.8), 0.0)  # warm-up (imports)

    rows, times, decided, ratios = [], [], 0, []
    print(f"{'scene':42s} {'verts':>5s} {'verdict':>8s} {'slices':>6s} {'corral s':>9s} "
          f"{'OMPL s':>9s} {'ratio':>7s}")
    for name, S, P, r in scenes(args.quick, args.seed):
        A = as_shape(S)
        v = verify(A, P, r, rng=args.seed)
        times.append(v.elapsed)
        decided += v.status != "unknown"
        o_txt, ratio = ompl_peer(A, P, r, v, v.elapsed, timeout)
        ratio_txt = "" if ratio is None else f"{ratio:7.1f}"
        if ratio is not None:
            ratios.append(ratio)
        rows.append((name, v))
        print(f"{name:42s} {A.n_vertices:5d} {v.status:>8s} {v.slices:6d} {v.elapsed:9.3f} "
              f"{o_txt:>9s} {ratio_txt:>7s}", flush=True)
    n = len(rows)
    print()
    print(f"scenes: {n}; decided: {decided} ({100 * decided / n:.0f}%), unknown "
          f"{n - decided} ({100 * (n - decided) / n:.0f}%)")
    counts = collections.Counter(v.reason for _, v in rows)
    print("verdict reasons: " + ", ".join(f"{code} {k}" for code, k in sorted(counts.items())))
    print(f"corral time to verdict: median {statistics.median(times):.3f} s, "
          f"max {max(times):.3f} s")
    if ratios:
        print(f"OMPL / corral on escapes: median {statistics.median(ratios):.1f}x, "
              f"min {min(ratios):.1f}x over {len(ratios)} scenes")

    glyph_table(args, timeout)
    if args.no_threshold:
        return 0
    print()
    print("Largest gap proven caged / smallest gap shown escaping, as a fraction of W + 2r")
    print(f"{'object':12s} {'n':>3s} {'r':>5s} {'caged up to':>12s} {'escapes from':>13s} "
          f"{'time s':>7s}")
    cases = [("rect2x1", 0.0), ("triangle", 0.0), ("hexagon", 0.2)]
    if not args.quick:
        cases += [("rect2x1", 0.2), ("ellipse100", 0.1), ("triangle", 0.2)]
    iters = 4 if args.quick else 6
    n = 8
    for name, r in cases:
        S = _shapes()[name][0]
        W = width(S).value
        t0 = time.perf_counter()
        lo, hi = 0.90, 1.0       # caged at lo; search the largest caged
        for _ in range(iters):
            mid = 0.5 * (lo + hi)
            if ring_status(S, W, r, n, mid) == "caged":
                lo = mid
            else:
                hi = mid
        elo, ehi = 1.0, 1.06     # escapes at ehi; search the smallest escaping
        for _ in range(iters - 2):
            mid = 0.5 * (elo + ehi)
            if ring_status(S, W, r, n, mid) == "escapes":
                ehi = mid
            else:
                elo = mid
        print(f"{name:12s} {n:3d} {r:5.2f} {lo:12.4f} {ehi:13.4f} "
              f"{time.perf_counter() - t0:7.1f}", flush=True)
    return 0


def glyph_table(args, timeout: float) -> None:
    """verify on full-resolution glyph outlines, OMPL on the escapes."""
    print()
    print("Full-resolution glyph outlines (robots along the grown outline)")
    times, ratios = [], []
    for name, A, P, r in glyph_scenes(args.quick):
        v = verify(A, P, r, rng=args.seed)
        times.append(v.elapsed)
        o_txt, ratio = ompl_peer(A, P, r, v, v.elapsed, timeout)
        if ratio is not None:
            ratios.append(ratio)
        ratio_txt = "" if ratio is None else f"{ratio:7.1f}"
        print(f"{name:42s} {A.n_vertices:5d} {v.status:>8s} {v.slices:6d} {v.elapsed:9.3f} "
              f"{o_txt:>9s} {ratio_txt:>7s}", flush=True)
    print(f"glyph outlines: median {statistics.median(times):.3f} s, max {max(times):.3f} s"
          + (f"; OMPL / corral on escapes: median {statistics.median(ratios):.1f}x over "
             f"{len(ratios)} scenes" if ratios else "; no escapes"))


def ring_status(S, W, r, n, ratio):
    """verify's status for n robots on a circle with gaps ratio * (W + 2r)."""
    g = ratio * (W + 2 * r)
    Rc = g / (2 * np.sin(np.pi / n))
    a = np.linspace(0, 2 * np.pi, n, endpoint=False) + 0.3
    return verify(S, np.c_[Rc * np.cos(a), Rc * np.sin(a)], r).status


if __name__ == "__main__":
    sys.exit(main())
