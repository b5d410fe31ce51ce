"""Batch capture checks per second (n = 8 robots), vs a shapely-based checker.

The peer is the same capture condition written the direct way with shapely
(per configuration: distance and contains for overlap, gap lengths, and the
grown object's chords on the gap lines via shapely intersections), which is
what a user would write without corral's vectorized batch.

    python benchmarks/bench_capture.py [--quick]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import shapely

import corral


def configs(k: int, rng) -> tuple[np.ndarray, np.ndarray, float]:
    a = np.linspace(0, 2 * np.pi, 7, endpoint=False)
    obj = np.c_[1.3 * np.cos(a), np.sin(a)]
    n = 8
    ang = np.linspace(0, 2 * np.pi, n, endpoint=False)[None, :] + rng.uniform(0, 6, (k, 1))
    R = rng.uniform(1.5, 2.6, (k, 1))
    P = np.stack([R * np.cos(ang), R * np.sin(ang)], -1)
    P += rng.normal(scale=0.05, size=P.shape)
    return obj, P, 0.1


def shapely_check(obj, P, r, W):
    A = shapely.Polygon(obj)
    Br = A.buffer(r, quad_segs=32)
    for p in P:
        if A.distance(shapely.Point(p)) < r or A.contains(shapely.Point(p)):
            return False
    q = np.roll(P, -1, 0)
    if (np.hypot(*(q - P).T) >= W + 2 * r).any():
        return False
    for a, b in zip(P, q):
        d = (b - a) / np.hypot(*(b - a))
        line = shapely.LineString([a - 100 * d, b + 100 * d])
        chord = Br.intersection(line)
        if chord.is_empty:
            continue
        c = shapely.get_coordinates(chord)
        t = (c - a) @ d
        if t.min() < 0 or t.max() > np.hypot(*(b - a)):
            return False
    return True


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    sizes = [10**3, 10**4] if args.quick else [10**3, 10**4, 10**5, 10**6]
    print(f"{'k':>9} {'corral (s)':>11} {'checks/s':>12} {'captured':>9} "
          f"{'shapely loop (s/1000)':>22} {'speed-up':>9}")
    for k in sizes:
        obj, P, r = configs(k, rng)
        corral.check_capture_batch(obj, P[:10], r)  # warm up
        t = time.perf_counter()
        ok = corral.check_capture_batch(obj, P, r)
        dt = time.perf_counter() - t
        m = min(k, 1000)
        W = corral.width(obj).value
        t = time.perf_counter()
        ref = np.array([shapely_check(obj, p, r, W) for p in P[:m]])
        dts = time.perf_counter() - t
        agree = (ref == ok[:m]).mean()
        print(f"{k:>9} {dt:>11.4f} {k / dt:>12.3g} {ok.mean():>9.2f} "
              f"{dts:>22.3f} {dts / m / (dt / k):>9.1f}   agree={agree:.3f}")


if __name__ == "__main__":
    main()
