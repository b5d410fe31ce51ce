"""Benchmark of corral.convex_subset over a fixed public set of shapes.

Shapes: analytic figures, >= 20 DejaVu Sans glyphs (shipped with matplotlib),
the scikit-image horse, and >= 20 seeded random star-shaped polygons.  For
each: the width per method (partition = the paper's route, optimize, best),
width / (2R) and width / (3R) of best (3R: certified upper bound on the
optimum), the widest piece of the exact minimum convex partition
(polygons without holes, <= 300 vertices), the time per method, and the peer: the widest piece of pymunk's
``autogeometry.convex_decomposition`` (measured in the same run).

Run: ``PYTHONPATH=src python benchmarks/bench_subset.py [--quick] [--seed N]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import shapely

from corral import examples as ex
from corral.shapes import as_shape
from corral.subsets import convex_subset

GLYPHS = "ABCDEFGHKLMNPRSTUVWXYZ4&"


def random_star(rng, n):
    a = np.sort(rng.uniform(0, 2 * np.pi, n))
    r = rng.uniform(0.25, 1.0, n)
    return as_shape(np.c_[r * np.cos(a), r * np.sin(a)], name="random")


def shapes(quick: bool, seed: int):
    out = {
        "ellipse": ex.ellipse(1.0, 0.5, 64),
        "superellipse": ex.superellipse(1.0, 0.7, 4.0, 96),
        "star5": ex.star(5, 1.0, 0.4),
        "star8": ex.star(8, 1.0, 0.6),
        "l_shape": ex.l_shape(3, 3, 1),
        "u_shape": ex.u_shape(3, 2, 0.6),
        "ring_sector": ex.ring_sector(0.5, 1.0, 1.5 * np.pi, 36),
        "gear": ex.gear(12, 0.8, 1.0),
        "frame": ex.frame(2, 1),
        "horse": ex.horse(downsample=2),
    }
    for ch in GLYPHS[: 6 if quick else None]:
        out[f"glyph {ch}"] = ex.glyph(ch)
    rng = np.random.default_rng(seed)
    for k in range(5 if quick else 20):
        out[f"random {k:02d}"] = random_star(rng, int(rng.integers(8, 60)))
    return out


def peer_width(A) -> tuple[float, float]:
    """Widest convex piece of pymunk's decomposition (pieces inside A only)."""
    from pymunk.autogeometry import convex_decomposition

    t = time.perf_counter()
    ring = [tuple(p) for p in A.exterior] + [tuple(A.exterior[0])]
    pieces = convex_decomposition(ring, 1e-6 * float(np.ptp(A.exterior)))
    dt = time.perf_counter() - t
    best = 0.0
    for pc in pieces:
        poly = shapely.Polygon([(v.x, v.y) for v in pc])
        if poly.area > 0 and A.geometry.buffer(1e-9 * float(np.ptp(A.exterior))).covers(poly):
            best = max(best, float(shapely.minimum_width(poly).length))
    return best, dt


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer shapes")
    ap.add_argument("--seed", type=int, default=20240601)
    args = ap.parse_args()
    rows = []
    for name, A in shapes(args.quick, args.seed).items():
        row = {"name": name, "n": A.n_vertices}
        for m in ("partition", "optimal-partition", "optimize", "best"):
            if m == "optimal-partition" and (A.holes or len(A.exterior) > 300):
                row[m], row[f"t_{m}"] = float("nan"), float("nan")
                continue
            t = time.perf_counter()
            res = convex_subset(A, m, rng=0)
            row[f"t_{m}"] = time.perf_counter() - t
            row[m] = res.width
        row["2R"], row["3R"] = res.bounds
        row["peer"], row["t_peer"] = peer_width(A) if not A.holes else (float("nan"), 0.0)
        rows.append(row)
    hdr = (f"{'shape':13s} {'n':>4s} {'peer':>7s} {'part':>7s} {'minpart':>7s} {'optim':>7s} "
           f"{'best':>7s} {'b/2R':>6s} {'b/3R':>6s} {'o/p':>6s} {'t_part':>7s} {'t_minp':>7s} "
           f"{'t_opt':>7s} {'t_best':>7s} {'t_peer':>7s}")
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        print(f"{r['name']:13s} {r['n']:4d} {r['peer']:7.4f} {r['partition']:7.4f} "
              f"{r['optimal-partition']:7.4f} {r['optimize']:7.4f} {r['best']:7.4f} "
              f"{r['best'] / r['2R']:6.3f} {r['best'] / r['3R']:6.3f} "
              f"{r['optimize'] / r['partition']:6.3f} {r['t_partition']:7.3f} "
              f"{r['t_optimal-partition']:7.3f} {r['t_optimize']:7.3f} {r['t_best']:7.3f} "
              f"{r['t_peer']:7.4f}")
    cos64 = np.cos(np.pi / 64)
    glyphs = [r for r in rows if r["name"].startswith("glyph")]
    print()
    print(f"shapes: {len(rows)}  glyphs: {len(glyphs)}")
    print(f"optimize >= partition on all: {all(r['optimize'] >= r['partition'] * (1 - 1e-12) for r in rows)}")
    print(f"optimize > partition (strictly, +0.1%) on glyphs: "
          f"{sum(r['optimize'] > r['partition'] * 1.001 for r in glyphs)}/{len(glyphs)}")
    print(f"best >= 2R cos(pi/64) on all: {all(r['best'] >= r['2R'] * cos64 * (1 - 1e-9) for r in rows)}")
    print(f"median best/3R (certified fraction of optimum): {np.median([r['best'] / r['3R'] for r in rows]):.3f}")
    print(f"median best/peer: {np.nanmedian([r['best'] / r['peer'] for r in rows if r['peer'] > 0]):.3f}")
    mp = [r for r in rows if r["optimal-partition"] == r["optimal-partition"]]
    print(f"min-partition piece wider than Hertel-Mehlhorn's: "
          f"{sum(r['optimal-partition'] > r['partition'] * 1.001 for r in mp)}/{len(mp)}, "
          f"narrower: {sum(r['optimal-partition'] < r['partition'] * 0.999 for r in mp)}/{len(mp)}")
    small = [r for r in rows if r["n"] <= 500]
    print(f"max t_best (n <= 500): {max(r['t_best'] for r in small):.3f} s")


if __name__ == "__main__":
    main()
