"""Benchmark of corral.discs: best_cage, maximal discs for 1000 robots, and
how the smallest disc grows with the number of robots (Sudsang 2002, Fig. 10c).

Peers measured in the same run: the paper's uniform discs (Section 4.1)
against corral's maximal discs, on the same formations.  The times before
this module's rewrite (the same machine, the same calls) are printed beside
ours for reference; they are constants, not re-measured.

Tables:

1. ``best_cage(shape, 0.1)`` on the L bracket, the horse and DejaVu glyphs at
   their natural scale (``corral.examples``): median CPU time of ``--repeat``
   calls, with the default convex subset computed beforehand (it is cached
   per shape; its one-time cost, a matter of :mod:`corral.subsets`, is
   printed apart), and the winner.
2. Uniform and maximal discs for 1000 robots on the enclosing circle of a
   64-gon (radius 1, r = 0.001) and of a 1024-gon (radius 100, r = 0.1).
3. Smallest uniform / maximal disc for ``n = n_min ... n_min + 6`` robots
   evenly spread on the enclosing circle, and ``best_cage(shape, r, n=n)``.
4. The demo's disc step (``corral demo``: best_cage on its L bracket).

Every disc set is re-checked by :func:`corral.is_capturing`.

Run::

    PYTHONPATH=src python benchmarks/bench_discs.py [--quick] [--repeat 3]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from corral import examples as ex
from corral.discs import best_cage, capturing_discs, is_capturing
from corral.formation import formation
from corral.subsets import default_subset

R = 0.1  # robot radius of tables 1 and 3

#: best_cage seconds before the rewrite, measured on the 2-core machine (issue text).
BEFORE_BEST_CAGE = "2-5 s (L 4.0, horse 5.9, glyph A 4.1, R 6.1, S 9.6 under load)"
#: maximal-disc seconds for 1000 robots before the rewrite (issue text).
BEFORE_THOUSAND = {"64-gon": 29.0, "1024-gon": 320.0}


def _cpu(fn, *a, **k):
    t = time.process_time()
    out = fn(*a, **k)
    return out, time.process_time() - t


def _checked(A, icd, r) -> str:
    return "" if is_capturing(A, icd.centers, icd.radii, r, subset=icd.subset) else " NOT CERTIFIED"


def _shapes(quick: bool) -> dict:
    out = {"L bracket": ex.l_shape(), "horse": ex.horse()}
    for ch in ("AR" if quick else "ABORST"):
        out[f"glyph {ch}"] = ex.glyph(ch)
    return out


def table_best_cage(shapes: dict, repeat: int) -> None:
    print(f"\n## best_cage(shape, r={R}): CPU seconds, median of {repeat} "
          f"(before: {BEFORE_BEST_CAGE})")
    print(f"{'shape':<11}{'subset once':>12}{'best_cage':>11}{'n':>4}  {'winner':<17}"
          f"{'smallest disc':>14}")
    for name, A in shapes.items():
        _, t_sub = _cpu(default_subset, A.filled)
        times, cage = [], None
        for _ in range(repeat):
            cage, t = _cpu(best_cage, A, R)
            times.append(t)
        print(f"{name:<11}{t_sub:>11.3f}s{statistics.median(times):>10.3f}s{len(cage.robots):>4}  "
              f"{cage.strategy:<17}{cage.min_radius:>14.5f}{_checked(A, cage, R)}")


def table_thousand() -> None:
    print("\n## 1000 robots on the enclosing circle: uniform vs maximal discs (CPU seconds)")
    print(f"{'object':<24}{'uniform':>10}{'time':>8}{'maximal':>10}{'time':>8}{'ratio':>7}"
          f"{'before':>9}")
    for label, A, r in (("64-gon", ex.regular_polygon(64, 1.0), 0.001),
                        ("1024-gon", ex.regular_polygon(1024, 100.0), 0.1)):
        f = formation(A, r, strategy="enclosing-circle", n=1000)
        u, tu = _cpu(capturing_discs, A, f, r)
        m, tm = _cpu(capturing_discs, A, f, r, maximal=True)
        print(f"{label + f' (r = {r:g})':<24}{u.min_radius:>10.3g}{tu:>7.2f}s{m.min_radius:>10.3g}"
              f"{tm:>7.2f}s{m.min_radius / u.min_radius:>7.2f}{BEFORE_THOUSAND[label]:>8.0f}s"
              f"{_checked(A, m, r)}")


def table_growth(shapes: dict, quick: bool) -> None:
    print(f"\n## Smallest disc vs robots (r = {R}): uniform / maximal on the enclosing circle "
          f"(evenly spread); best_cage(n) maximal")
    extra = 3 if quick else 6
    for name, A in shapes.items():
        n0 = formation(A, R, strategy="enclosing-circle").n
        cells, best = [], []
        for n in range(n0, n0 + extra + 1):
            f = formation(A, R, strategy="enclosing-circle", n=n)
            u = capturing_discs(A, f, R)
            m = capturing_discs(A, f, R, maximal=True)
            ok = _checked(A, u, R) + _checked(A, m, R)
            cells.append(f"{n:>2}: {u.min_radius:.4f} / {m.min_radius:.4f}{ok}")
            c = best_cage(A, R, n=n)
            best.append(f"{n:>2}: {c.min_radius:.4f} ({c.strategy}){_checked(A, c, R)}")
        D = f.width + 2 * R
        print(f"{name} (W + 2r = {D:.4f})")
        print("   enclosing circle  " + " | ".join(cells))
        print("   best_cage(n)      " + " | ".join(best))


def table_demo() -> None:
    from corral.demo import demo_object
    from corral.subsets import convex_subset

    A = demo_object()
    sub = convex_subset(A, "best", rng=0)
    cage, t = _cpu(best_cage, A, 0.1, subset=sub.polygon)
    print(f"\n## corral demo's disc step: best_cage on its L bracket: {t:.3f}s CPU "
          f"(before: 4.3 s), {len(cage.robots)} robots ({cage.strategy}), smallest disc "
          f"{cage.min_radius:.4f}{_checked(A, cage, 0.1)}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    np.random.seed(0)  # nothing here draws at random; seeded all the same
    shapes = _shapes(args.quick)
    table_best_cage(shapes, 1 if args.quick else args.repeat)
    table_thousand()
    growth = {"square": ex.rectangle(1.0, 1.0), "disc (64-gon)": ex.regular_polygon(64, 1.0),
              **shapes}
    table_growth(growth if not args.quick else dict(list(growth.items())[:3]), args.quick)
    table_demo()


if __name__ == "__main__":
    main()
