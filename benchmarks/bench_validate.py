"""Polygon validity (self-intersection) checks: corral vs GEOS ``is_valid``.

Families (seeded):

* ``star``: spiky star, vertices alternating radius 1.0 and 0.3 with a small
  angular jitter -- long radial segments side by side, hard for grids and
  for GEOS;
* ``contour``: the largest marching-squares contour
  (``skimage.measure.find_contours``) of a smoothed random field, sized to
  about n vertices: short segments, a long ragged outline (a wiggly circle
  when scikit-image is missing);
* ``... +1 cross``: the same shape with one vertex moved so that the
  boundary crosses itself (not simple).

Columns: corral's ``find_self_intersection`` (method "auto") in seconds,
GEOS ``shapely.is_valid`` in seconds (skipped when predicted above
``--geos-limit``), ratio = GEOS / corral (above 1: corral is faster), and
whether corral, GEOS and the known answer all agree (``*``: GEOS skipped,
corral compared with the known answer only).

    python benchmarks/bench_validate.py [--quick] [--seed 0] [--geos-limit 60]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import shapely

from corral._simple import find_self_intersection


def spiky_star(n: int, rng: np.random.Generator) -> np.ndarray:
    a = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    a += rng.uniform(-0.1, 0.1, n) * (2.0 * np.pi / n)
    r = np.where(np.arange(n) % 2 == 0, 1.0, 0.3)
    return np.c_[r * np.cos(a), r * np.sin(a)]


def _wiggly_circle(n: int, rng: np.random.Generator) -> np.ndarray:
    t = np.linspace(0.0, 2.0 * np.pi, n, endpoint=False)
    r = n / (2 * np.pi) * 0.7 * (1 + 0.05 * np.sin(7 * t) + 0.02 * np.sin(31 * t))
    r += rng.uniform(-0.2, 0.2, n)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def _largest_contour(side: int, rng: np.random.Generator) -> np.ndarray:
    from scipy import ndimage
    from skimage import measure

    noise = ndimage.gaussian_filter(rng.standard_normal((side, side)), sigma=1.5)
    noise /= noise.std()
    yy, xx = np.mgrid[:side, :side]
    # a slight bias towards the centre keeps one big cluster; level 0 is
    # near the percolation threshold, so its outline is long and ragged
    field = noise + 0.3 * (1.0 - np.hypot(xx - side / 2, yy - side / 2) / (side / 2))
    field[[0, -1], :] = -10.0
    field[:, [0, -1]] = -10.0
    ring = max(measure.find_contours(field, 0.0), key=len)[:-1]
    keep = np.r_[True, np.any(ring[1:] != ring[:-1], axis=1)]
    return np.ascontiguousarray(ring[keep])


def blob_contour(n: int, rng: np.random.Generator) -> np.ndarray:
    """Largest marching-squares contour of a noisy blob, about n vertices."""
    try:
        import scipy.ndimage  # noqa: F401
        import skimage.measure  # noqa: F401
    except ImportError:
        return _wiggly_circle(n, rng)
    # the outline of a near-critical cluster has about 0.4 side**1.75 vertices
    side = int((n / 0.4) ** (1 / 1.75)) + 8
    ring = _largest_contour(side, rng)
    if not 0.8 < len(ring) / n < 1.25:  # one correction
        side = int(side * (n / len(ring)) ** (1 / 1.75)) + 1
        ring = _largest_contour(side, rng)
    return ring


def add_crossing(ring: np.ndarray, family: str) -> np.ndarray:
    """Move one vertex (a third of the way along the ring) across a neighbour."""
    bad = ring.copy()
    k = len(ring) // 3
    if family == "star":
        k -= k % 2  # an outer tip: put it between the next two spikes
        bad[k] = 0.5 * (ring[k + 3] + ring[k + 4])
    else:  # mirror the next vertex through the middle of the segment after it,
        # so that segment k -> k+1 crosses segment k+2 -> k+3 there
        mid = 0.5 * (ring[k + 2] + ring[k + 3])
        bad[k] = 2.0 * mid - ring[k + 1]
    return bad


def timed(fn, repeat: int):
    best, out = np.inf, None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="n = 10^3 and 10^4 only")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--geos-limit", type=float, default=60.0, help="skip GEOS when predicted above (s)"
    )
    args = ap.parse_args(argv)
    sizes = [10**3, 10**4] if args.quick else [10**3, 10**4, 10**5, 10**6]

    rows = []
    for family in ("star", "contour"):
        shapes = {}
        for n in sizes:
            rng = np.random.default_rng([args.seed, n])
            ring = spiky_star(n, rng) if family == "star" else blob_contour(n, rng)
            shapes[n] = ring
        for variant in ("", " +1 cross"):
            name = family + variant
            expect_valid = not variant
            last = None  # (n, GEOS seconds) of the previous size
            for n in sizes:
                ring = shapes[n] if expect_valid else add_crossing(shapes[n], family)
                m = len(ring)
                repeat = 3 if m <= 20_000 else 1
                ours, found = timed(lambda: find_self_intersection([ring]), repeat)
                # GEOS grows at worst quadratically here: predict, skip if too slow
                predicted = 0.0 if last is None else last[1] * (m / last[0]) ** 2
                agree = (found is None) == expect_valid
                if predicted > args.geos_limit:
                    geos_s = None
                else:
                    poly = shapely.Polygon(ring)
                    geos_s, valid = timed(lambda: shapely.is_valid(poly), repeat)
                    agree = agree and bool(valid) == expect_valid
                    last = (m, geos_s)
                rows.append((name, m, ours, geos_s, agree))
                print_row(*rows[-1], header=len(rows) == 1)


def print_row(family, n, ours, geos_s, agree, header=False) -> None:
    if header:
        cols = f"{'family':<18}{'n':>9}{'ours (s)':>11}{'GEOS is_valid (s)':>19}{'ratio':>9}"
        print(cols + "  agree")
        print("-" * 73)
    g = f"{geos_s:>19.4f}" if geos_s is not None else f"{'skipped':>19}"
    r = f"{geos_s / ours:>9.2f}" if geos_s is not None else f"{'-':>9}"
    a = str(agree) + ("" if geos_s is not None else "*")
    print(f"{family:<18}{n:>9}{ours:>11.4f}{g}{r}  {a}", flush=True)


if __name__ == "__main__":
    main()
