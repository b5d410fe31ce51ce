"""Benchmark of corral.width against shapely.minimum_width (GEOS), same run.

Families, each at n = 10^3 .. 10^6 vertices (seeded):

* ``star``: random star-shaped polygon, sorted angles, radii uniform in
  [0.5, 1] (small hull: the interior filter's case);
* ``circle``, ``circle shuffled``: every point on the unit circle, as an
  ordered polygon and as a shuffled point set (the hull is the input);
* ``ellipse 1000:1``, ``ellipse shuffled``: long and thin, all on the hull;
* ``rect 1000x1``: random points in a 1000 x 1 rectangle (long and thin,
  small hull).

Ours gets the ``(n, 2)`` array (``--input geometry``: the same shapely
geometry GEOS gets); GEOS gets a Polygon for the ordered families and a
MultiPoint for the point sets, built before timing.  Times are the best of
``--repeat`` runs each.  ``rel diff`` is ``|ours - GEOS| / GEOS``; ``brute``
is ours against an O(h^2) sweep of our hull (hulls of <= 4000 vertices).

Run: ``PYTHONPATH=src python benchmarks/bench_width.py [--quick] [--sizes 1e3,1e5] [--seed N]``.
"""

from __future__ import annotations

import argparse
import gc
import time

import numpy as np
import shapely

from corral.width import convex_hull, width

FAMILIES = (
    "star", "circle", "circle shuffled", "ellipse 1000:1", "ellipse shuffled", "rect 1000x1"
)
#: Families given to GEOS as a Polygon (ordered rings); the others as points.
POLYGONS = ("star", "circle", "ellipse 1000:1")
#: The speed-up asked for at 10^6 vertices.
TARGET = 5.0


def make(family: str, n: int, rng: np.random.Generator) -> np.ndarray:
    """The (n, 2) vertices of one family."""
    if family == "star":
        t = np.sort(rng.uniform(0, 2 * np.pi, n))
        r = rng.uniform(0.5, 1.0, n)
        return np.column_stack([r * np.cos(t), r * np.sin(t)])
    if family == "rect 1000x1":
        return np.column_stack([rng.uniform(0, 1000, n), rng.uniform(0, 1, n)])
    a = 1000.0 if family.startswith("ellipse") else 1.0
    t = np.sort(rng.uniform(0, 2 * np.pi, n))
    p = np.column_stack([a * np.cos(t), np.sin(t)])
    return rng.permutation(p) if family.endswith("shuffled") else p


def best_of(f, repeat: int) -> tuple[float, object]:
    best, out = np.inf, None
    for _ in range(repeat):
        gc.collect()
        t = time.perf_counter()
        out = f()
        best = min(best, time.perf_counter() - t)
    return best, out


def brute(hull: np.ndarray) -> float:
    """min over hull edges of the farthest hull vertex, O(h^2)."""
    e = np.roll(hull, -1, axis=0) - hull
    best = np.inf
    for s in range(0, len(hull), 256):
        es, hs = e[s : s + 256], hull[s : s + 256]
        c = es[:, None, 0] * (hull[None, :, 1] - hs[:, None, 1])
        c -= es[:, None, 1] * (hull[None, :, 0] - hs[:, None, 0])
        best = min(best, float((c.max(axis=1) / np.hypot(es[:, 0], es[:, 1])).min()))
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="n <= 10^4 and fewer repeats")
    ap.add_argument("--sizes", type=str, default=None, help="comma-separated n, e.g. 1e3,1e6")
    ap.add_argument("--seed", type=int, default=20240601)
    ap.add_argument("--repeat", type=int, default=None, help="runs per timing (default 3, quick 2)")
    ap.add_argument("--input", choices=("array", "geometry"), default="array",
                    help="what ours is given: the array, or GEOS's own geometry")
    ap.add_argument("--families", type=str, default=None, help="comma-separated subset")
    args = ap.parse_args()
    if args.sizes:
        sizes = [int(float(s)) for s in args.sizes.split(",")]
    else:
        sizes = [10**3, 10**4] if args.quick else [10**3, 10**4, 10**5, 10**6]
    repeat = args.repeat or (2 if args.quick else 3)
    families = [f.strip() for f in args.families.split(",")] if args.families else FAMILIES

    hdr = (f"{'family':17s} {'n':>8s} {'ours (s)':>9s} {'GEOS (s)':>9s} {'ratio':>7s} "
           f"{'rel diff':>9s} {'brute':>9s}")
    print(f"best of {repeat}; ours given the {args.input}; seed {args.seed}")
    print(hdr)
    print("-" * len(hdr))
    worst = {}
    for family in families:
        for n in sizes:
            rng = np.random.default_rng([args.seed, n, FAMILIES.index(family)])
            p = make(family, n, rng)
            geom = shapely.Polygon(p) if family in POLYGONS else shapely.MultiPoint(p)
            ours_in = p if args.input == "array" else geom
            t_ours, w = best_of(lambda: width(ours_in), repeat)
            t_geos, g = best_of(lambda: shapely.minimum_width(geom), repeat)
            ref = float(g.length)
            rel = abs(w.value - ref) / ref
            hull = convex_hull(p)
            vs_brute = abs(w.value - brute(hull)) / w.value if len(hull) <= 4000 else float("nan")
            ratio = t_geos / t_ours
            worst[family] = (n, ratio)
            print(f"{family:17s} {n:8d} {t_ours:9.4f} {t_geos:9.4f} {ratio:7.2f} {rel:9.1e} "
                  f"{vs_brute:9.1e}", flush=True)
    print()
    n_max = max(sizes)
    at_max = {f: r for f, (n, r) in worst.items() if n == n_max}
    if at_max:
        ok = all(r >= TARGET for r in at_max.values())
        print(f"at n = {n_max}: ratio >= {TARGET:g} on all families: {ok}  "
              f"(min {min(at_max.values()):.2f}, {min(at_max, key=at_max.get)})")


if __name__ == "__main__":
    main()
