"""Executing moving-cage plans in pymunk: open loop vs feedback vs feedback + squeeze.

The L bracket (``corral.examples.l_shape()``), 10 robots of radius 0.1
(the default cage), in free space and through a door 1.6x the cage, N
randomized runs per mode (mass x [0.5, 2], ground friction 0.2-0.8, contact
friction 0.3-0.9, the default start offset inside the ICDs, sensing noise
1 % of the size with feedback, 0.5 disturbances per second).  The squeeze
(:func:`corral.squeeze` of the plan's robots at the goal) is the ``finish``
phase.  Printed per scene and mode: arrival rate (within 2 % of the size
and 2 degrees), final error (median / 95th percentile, and the median
angle), escapes, jams, runs with a lapse, runs with obstacle contacts,
simulated / real time.

    python benchmarks/bench_simulate.py [--runs 10] [--seed 0]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from corral import examples, plan_transport, squeeze
from corral.shapes import as_pose
from corral.simulate import simulate

R = 0.1
MODES = ("open", "feedback", "fb+squeeze")


def scenes():
    yield "free space", (6.0, 1.0, 0.5), []
    door = 2 * 3.3 * 1.6
    yield "door 1.6x cage", (9.0, 1.0, 0.0), [
        [[4, 1 + door / 2], [4.5, 1 + door / 2], [4.5, 20], [4, 20]],
        [[4, -20], [4.5, -20], [4.5, 1 - door / 2], [4, 1 - door / 2]]]


def goal_squeeze(plan):
    """The squeeze of the plan's last robots, in the frame of the goal."""
    g = as_pose(plan.goal)
    c, s = np.cos(g[2]), np.sin(g[2])
    local = (plan.robots_at(plan.duration) - g[:2]) @ np.array([[c, -s], [s, c]])
    return squeeze(plan.shape, local, R, speed=float(plan.speed))


def row(name, mode, runs) -> str:
    err = np.array([r.final_error for r in runs])
    sim = sum(r.duration for r in runs) / sum(r.wall_time for r in runs)
    return (f"{name:<16}{mode:<12}{np.mean([bool(r) for r in runs]):>8.0%}"
            f"{np.median(err[:, 0]):>9.3f}{np.percentile(err[:, 0], 95):>9.3f}"
            f"{np.degrees(np.median(err[:, 1])):>9.2f}"
            f"{sum(r.reason == 'escaped' for r in runs):>8}"
            f"{sum(r.reason == 'jammed' for r in runs):>7}"
            f"{sum(len(r.lapses) > 0 for r in runs):>7}"
            f"{sum(int(r.obstacle_contacts.sum() > 0) for r in runs):>6}{sim:>9.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    shape = examples.l_shape()
    print(f"{'scene':<16}{'mode':<12}{'arrived':>8}{'err med':>9}{'err 95%':>9}{'deg med':>9}"
          f"{'escaped':>8}{'jammed':>7}{'lapses':>7}{'obst.':>6}{'sim/real':>9}")
    for name, goal, obstacles in scenes():
        kw = dict(obstacles=obstacles, bounds=(-6, -10, 16, 12)) if obstacles else {}
        plan = plan_transport(shape, goal, R, rng=args.seed, **kw)
        if not plan:
            print(f"{name:<16}no plan: {plan.reason}")
            continue
        clock = time.perf_counter()
        sq = goal_squeeze(plan)
        print(f"{name:<16}squeeze: {sq.reason}, {sq.duration:.2f} s "
              f"({time.perf_counter() - clock:.1f} s to compute)")
        for mode in MODES:
            feedback = mode != "open"
            finish = sq if (mode == "fb+squeeze" and sq) else None
            runs = [simulate(plan, rng=args.seed + i, feedback=feedback, disturbances=0.5,
                             sensing_noise=0.01 if feedback else 0.0, finish=finish)
                    for i in range(args.runs)]
            print(row(name, mode, runs), flush=True)


if __name__ == "__main__":
    main()
