"""Moving-cage planning: free space, a corridor, a slalom of 10 obstacles, a door.

For each scene: success, planning time, the part spent inside OMPL (the
peer: RRTConnect in SE(2) on the cage footprint), ICD sets, path length,
and whether ``validate()`` passes.  8 robots around a square object.

    python benchmarks/bench_transport.py [--quick] [--seed 0]
"""

from __future__ import annotations

import argparse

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
    yield "door 1.1x cage", (12.0, 0.0, 0.0), [box(5, door / 2, 5.5, 30), box(5, -30, 5.5, -door / 2)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--time", type=float, default=2.0, help="OMPL budget per attempt (s)")
    args = ap.parse_args()
    centers, radii, how = cage()
    reach = float(np.hypot(*centers.T).max() + radii.max() + R)
    print(f"cage: {how}, {len(radii)} robots, min ICD radius {radii.min():.3g}, "
          f"footprint radius {reach:.3g}")
    print(f"{'scene':<24}{'ok':>4}{'plan (s)':>10}{'OMPL (s)':>10}{'sets':>7}"
          f"{'length':>9}{'valid':>7}")
    repeats = 1 if args.quick else 3
    for name, goal, obs in scenes(reach):
        for rep in range(repeats):
            p = plan_transport(SQUARE, goal, radius=R, discs=(centers, radii), obstacles=obs,
                               seed=args.seed + rep, planner_time=args.time,
                               bounds=(-8, -12, 48, 12))
            ok = bool(p.validate(icd_samples=500)) if p else False
            print(f"{name:<24}{'yes' if p else 'no':>4}{p.planning_time:>10.3f}"
                  f"{p.ompl_time:>10.3f}{p.steps:>7}{p.path_length:>9.2f}{str(ok):>7}"
                  + ("" if p else f"  {p.reason}"))


if __name__ == "__main__":
    main()
