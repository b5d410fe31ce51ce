"""Benchmark: robots per formation strategy (also for thin shapes), ICD radii, and scale.

Peers measured in the same run: the paper's placements (enclosing-circle,
subset-circle, hull; Sudsang 2002, Fig. 9) against ``fewest``, and the paper's
uniform ICDs (Section 4.1) against maximal ICDs.

Usage: ``python benchmarks/bench_formation.py [--quick]``
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from corral import examples as ex
from corral.capture import check_capture, check_capture_batch
from corral.discs import best_cage, capturing_discs
from corral.formation import STRATEGIES, formation


def _timed(fn, *a, **k):
    t = time.perf_counter()
    out = fn(*a, **k)
    return out, time.perf_counter() - t


def table_strategies(names, r):
    cat = ex.catalogue()
    print(f"\n## Robots needed per strategy (r = {r}); fewest: n (bound), time")
    print(f"{'shape':<15}" + "".join(f"{s:>18}" for s in STRATEGIES) + f"{'bound':>7}")
    for name in names:
        A = cat[name]
        row, bound = [], None
        for s in STRATEGIES:
            try:
                f, dt = _timed(formation, A, r, strategy=s)
                row.append(f"{f.n:>7d} {dt * 1e3:>8.0f}ms")
                if s == "fewest":
                    bound = f.n_min_bound
            except Exception as e:  # report, keep going
                row.append(f"{type(e).__name__[:16]:>18}")
        print(f"{name:<15}" + "".join(f"{c:>18}" for c in row) + f"{bound!s:>7}")


THIN = {
    "bar 1 x 0.001": [[0, 0], [1, 0], [1, 0.001], [0, 0.001]],
    "triangle 10 x 0.3": [[0, 0], [10, 0], [0, 0.3]],
    "sliver rect 1e-3": [[0, 0], [1, 0], [1, 1e-3], [0, 1e-3]],
    "sliver tri 1e-3": [[0, 0], [1, 0], [0.5, 1e-3]],
}


def table_thin(cases):
    """Robots per strategy for thin shapes, where the gap window [2r, W + 2r)
    is narrow or the ends of B_r are too sharp for the tightest curve."""
    print("\n## Thin shapes: robots per strategy (W + 2r window), time; all re-checked")
    print(f"{'shape':<19}{'r':>7}{'W/(W+2r)':>10}" + "".join(f"{s:>18}" for s in STRATEGIES)
          + f"{'bound':>7}")
    for name, r in cases:
        A = THIN[name]
        W = float(formation(A, r, strategy="enclosing-circle").width)
        row, bound = [], None
        for s in STRATEGIES:
            try:
                f, dt = _timed(formation, A, r, strategy=s)
                ok = bool(check_capture(A, f.robots, r))
                row.append(f"{f.n:>7d}{'' if ok else '!'} {dt * 1e3:>7.0f}ms")
                bound = f.n_min_bound if s == "fewest" else bound
            except Exception as e:  # report, keep going
                row.append(f"{type(e).__name__[:16]:>18}")
        print(f"{name:<19}{r:>7g}{W / (W + 2 * r):>10.4f}" + "".join(f"{c:>18}" for c in row)
              + f"{bound!s:>7}")


def table_icds(names, r, extra, iters, samples):
    cat = ex.catalogue()
    print(f"\n## Min ICD radius, uniform (paper) vs maximal, r = {r}; "
          f"{samples} sampled choices per case all re-checked")
    for strategy in ("enclosing-circle", "fewest"):
        for name in names:
            A = cat[name]
            n0 = formation(A, r, strategy=strategy).n
            cells = []
            for n in range(n0, n0 + extra + 1):
                f = formation(A, r, strategy=strategy, n=n)
                u, tu = _timed(capturing_discs, A, f.robots, r, subset=f.subset)
                m, tm = _timed(capturing_discs, A, f.robots, r, subset=f.subset,
                               maximal=True, max_iterations=iters)
                ok = all(check_capture_batch(A, d.sample(samples, rng=1), r, subset=f.subset).all()
                         for d in (u, m))
                cells.append(f"n={n}: {u.min_radius:.4f}/{m.min_radius:.4f}"
                             f"{'' if ok else ' FAIL'} ({tu:.2f}s/{tm:.2f}s)")
            print(f"{strategy:<17}{name:<12}" + " | ".join(cells))


def _min_pair(P):
    i, j = np.triu_indices(len(P), 1)
    return float(np.hypot(*(P[i] - P[j]).T).min())


def table_separation(names, r):
    cat = ex.catalogue()
    print(f"\n## Smallest robot distance / 2r per strategy (r = {r}; must be >= 1)")
    print(f"{'shape':<15}" + "".join(f"{s:>18}" for s in STRATEGIES))
    for name in names:
        cells = []
        for s in STRATEGIES:
            try:
                f = formation(cat[name], r, strategy=s)
                cells.append(f"{_min_pair(f.robots) / (2 * r):>18.3f}")
            except Exception as e:  # report, keep going
                cells.append(f"{type(e).__name__[:16]:>18}")
        print(f"{name:<15}" + "".join(cells))


def table_best_cage(names, r, iters):
    cat = ex.catalogue()
    print(f"\n## best_cage vs plain formation + maximal ICDs (r = {r}, {iters} iterations)")
    print(f"{'shape':<12}{'plain n':>8}{'plain rho':>11}{'time':>8}"
          f"{'best n':>8}{'best rho':>11}{'time':>8}  winner (clearance)")
    for name in names:
        A = cat[name]
        t = time.perf_counter()
        f = formation(A, r)
        p = capturing_discs(A, f, r, maximal=True, max_iterations=iters)
        tp = time.perf_counter() - t
        c, tc = _timed(best_cage, A, r, max_iterations=iters)
        print(f"{name:<12}{f.n:>8d}{p.min_radius:>11.4f}{tp:>7.2f}s"
              f"{len(c.robots):>8d}{c.min_radius:>11.4f}{tc:>7.2f}s"
              f"  {c.strategy} ({c.clearance:.3g})")


def table_scale():
    print("\n## Scale: 1000-robot formation + uniform ICDs")
    A = ex.regular_polygon(16, 100.0)
    f, t1 = _timed(formation, A, 0.25, strategy="enclosing-circle", n=1000)
    d, t2 = _timed(capturing_discs, A, f.robots, 0.25)
    print(f"16-gon R=100, r=0.25, enclosing-circle n=1000: formation {t1:.3f}s, "
          f"uniform ICDs {t2:.3f}s (rho={d.min_radius:.4g}), total {t1 + t2:.3f}s")
    A = ex.rectangle(500.0, 1.0)
    f, t1 = _timed(formation, A, 0.01)
    print(f"rectangle 500 x 1, r=0.01, fewest: n={f.n} (bound {f.n_min_bound}) in {t1:.3f}s; "
          f"enclosing-circle needs {formation(A, 0.01, strategy='enclosing-circle').n}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    thin = [("bar 1 x 0.001", 0.1), ("triangle 10 x 0.3", 0.05), ("triangle 10 x 0.3", 0.5),
            ("sliver rect 1e-3", 0.01), ("sliver rect 1e-3", 1.0), ("sliver tri 1e-3", 0.1)]
    if args.quick:
        table_strategies(["square", "rectangle", "ellipse", "l_shape", "glyph_A"], 0.05)
        table_thin(thin)
        table_icds(["hexagon", "ellipse"], 0.05, 2, 30, 2000)
        table_separation(["l_shape", "u_shape", "glyph_O"], 0.2)
        table_best_cage(["square", "l_shape", "glyph_A"], 0.05, 20)
    else:
        names = list(ex.catalogue())
        table_strategies(names, 0.05)
        table_thin(thin + [("sliver rect 1e-3", 0.1), ("sliver tri 1e-3", 0.001),
                           ("sliver tri 1e-3", 1.0)])
        table_icds(["square", "hexagon", "ellipse", "l_shape", "glyph_A"], 0.05, 6, 100, 10000)
        table_separation(names, 0.2)
        table_best_cage(["square", "l_shape", "glyph_A", "ellipse", "u_shape"], 0.05, 40)
    table_scale()


if __name__ == "__main__":
    main()
