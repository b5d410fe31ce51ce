"""Moving-cage planning: obstacle scenes, and the cost of long paths.

Scenes: free space, a corridor, a slalom of 10 obstacles, a door.  For each:
success, planning time, the part spent inside OMPL (the peer: RRTConnect in
SE(2) on the cage footprint), planner iterations, ICD sets, path length, and
whether ``validate()`` passes.  8 robots around a square object.

Distance sweep: the same cage, given as user discs, carried 10, 100, 1000
and 10^4 units (and 10^5) in free space; planning time (best of a few runs), peak
memory of planning (tracemalloc, a separate run), ``validate()`` time, and
the cost per unit of path length.

    python benchmarks/bench_transport.py [--quick] [--seed 0]

``--seed S`` is the ``rng`` of the first repetition (``S + 1``, ... for the
next); the planner's seed is drawn from it.
"""

from __future__ import annotations

import argparse
import time
import tracemalloc

import numpy as np

from corral.transport import plan_transport

SQUARE = np.array([[-1.0, -1], [1, -1], [1, 1], [-1, 1]])
R = 0.1


def cage():
    """The cage: the 8-robot formation with the largest maximal ICDs."""
    try:
        from corral.discs import best_cage

        d = best_cage(SQUARE, R, n=8)
        return np.asarray(d.centers), np.asarray(d.radii), "best_cage (maximal ICDs)"
    except ImportError:
        a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
        return 1.9 * np.c_[np.cos(a), np.sin(a)], np.full(8, 0.2), "hand-placed ICDs"


def box(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def scenes(reach):
    w = 2 * reach
    yield "free space", (12.0, 5.0, 1.0), []
    yield "corridor", (24.0, 0.0, 0.0), [box(4, 0.75 * w, 20, 0.75 * w + 1),
                                         box(4, -0.75 * w - 1, 20, -0.75 * w)]
    slalom = [box(5 + 3 * i, (1 if i % 2 else -1) * 0.6 * reach - 0.4,
                  5.6 + 3 * i, (1 if i % 2 else -1) * 0.6 * reach + 0.4) for i in range(10)]
    yield "slalom (10 obstacles)", (38.0, 0.0, 0.0), slalom
    door = 1.1 * w
    yield "door 1.1x cage", (12.0, 0.0, 0.0), [box(5, door / 2, 5.5, 30),
                                               box(5, -30, 5.5, -door / 2)]


def obstacle_scenes(centers, radii, args) -> None:
    reach = float(np.hypot(*centers.T).max() + radii.max() + R)
    print(f"{'scene':<24}{'ok':>4}{'plan (s)':>10}{'OMPL (s)':>10}{'iters':>7}{'sets':>7}"
          f"{'length':>9}{'valid':>7}")
    repeats = 1 if args.quick else 3
    for name, goal, obs in scenes(reach):
        for rep in range(repeats):
            p = plan_transport(SQUARE, goal, R, discs=(centers, radii), obstacles=obs,
                               rng=args.seed + rep, max_iterations=args.iterations,
                               bounds=(-8, -12, 48, 12))
            ok = bool(p.validate(icd_samples=500)) if p else False
            print(f"{name:<24}{'yes' if p else 'no':>4}{p.planning_time:>10.3f}"
                  f"{p.ompl_time:>10.3f}{p.planner_iterations:>7}{p.steps:>7}"
                  f"{p.path_length:>9.2f}{str(ok):>7}" + ("" if p else f"  {p.reason}"))


def distance_sweep(centers, radii, args) -> None:
    discs = (centers, radii)
    distances = (10, 100, 1000) if args.quick else (10, 100, 1000, 10_000, 100_000)
    repeats = 1 if args.quick else 3
    plan_transport(SQUARE, (1.0, 0.0, 0.0), R, discs=discs)  # imports, caches
    print(f"\ndistance sweep in free space ({len(radii)} user discs, min radius "
          f"{radii.min():.3g}):")
    print(f"{'distance':>10}{'sets':>9}{'plan (s)':>10}{'peak (MB)':>11}{'validate (s)':>14}"
          f"{'us / unit':>11}{'bytes / unit':>14}{'sets / unit':>13}")
    rows = []
    for dist in distances:
        goal = (float(dist), 0.0, 0.5)
        best = np.inf
        for _ in range(repeats):
            t0 = time.perf_counter()
            p = plan_transport(SQUARE, goal, R, discs=discs)
            best = min(best, time.perf_counter() - t0)
        tracemalloc.start()
        plan_transport(SQUARE, goal, R, discs=discs)
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        t0 = time.perf_counter()
        ok = bool(p.validate(samples=1000, icd_samples=500))
        t_val = time.perf_counter() - t0
        rows.append((dist, best, peak))
        print(f"{dist:>10g}{p.steps:>9}{best:>10.4f}{peak / 1e6:>11.2f}{t_val:>14.4f}"
              f"{1e6 * best / dist:>11.2f}{peak / dist:>14.1f}{p.steps / dist:>13.2f}"
              + ("" if ok else "  validate failed"))
    (d0, t0, m0), (d1, t1, m1) = rows[-2], rows[-1]
    print(f"marginal cost between {d0:g} and {d1:g}: {1e6 * (t1 - t0) / (d1 - d0):.2f} us and "
          f"{(m1 - m0) / (d1 - d0):.1f} bytes of peak memory per unit of length")
    t0 = time.perf_counter()
    far = plan_transport(SQUARE, (1e12, 0.0, 0.0), R, discs=discs)
    print(f"goal 1e12 away: {far.reason} in {time.perf_counter() - t0:.4f} s")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seed", type=int, default=0, help="rng of the first repetition")
    ap.add_argument("--iterations", type=int, default=1000,
                    help="planner iterations per attempt")
    args = ap.parse_args()
    centers, radii, how = cage()
    reach = float(np.hypot(*centers.T).max() + radii.max() + R)
    print(f"cage: {how}, {len(radii)} robots, min ICD radius {radii.min():.3g}, "
          f"footprint radius {reach:.3g}")
    obstacle_scenes(centers, radii, args)
    distance_sweep(centers, radii, args)


if __name__ == "__main__":
    main()
