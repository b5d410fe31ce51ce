"""Executing moving-cage plans in pymunk: open loop vs feedback vs feedback + squeeze.

Objects: the L bracket, the glyph "R" (DejaVu Sans) and the horse, each
centered on its circumscribed disc and scaled to a diameter of 2.83 (the L
bracket's), robots of radius 0.1 in the default cage (``plan_transport``'s
``best_cage``).  Scenes, sized by the cage's reach: free space, a corridor,
a slalom of 10 obstacles, a door 1.1x the cage.  N randomized runs per mode
(mass x [0.5, 2], ground friction 0.2-0.8, contact friction 0.3-0.9, the
default start offset inside the ICDs, sensing noise 1 % of the size with
feedback, 0.5 disturbances per second).  The squeeze (:func:`corral.goal_squeeze`)
is the finish of the third mode.  Printed per object, scene and mode:
arrival rate (within 2 % of the size and 2 degrees), final error (median /
95th percentile, distance and degrees), escapes, jams, runs with a capture
lapse, runs with an object-obstacle contact, simulated / real time.

    python benchmarks/bench_simulate.py [--runs 50] [--seed 0] [--workers 2]
        [--objects L,R,horse] [--scenes free,corridor,slalom,door]
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from corral import examples, plan_transport
from corral.formation import min_enclosing_circle
from corral.shapes import as_shape
from corral.simulate import goal_squeeze, simulate

R = 0.1
SIZE = 2 * 2 ** 0.5
MODES = ("open", "feedback", "fb+squeeze")


def objects():
    def centered(shape):
        c = min_enclosing_circle(shape.exterior)
        k = SIZE / (2 * c.radius)
        return as_shape((shape.exterior - c.center) * k)

    yield "L", centered(examples.l_shape())
    yield "R", centered(examples.glyph("R"))
    yield "horse", centered(examples.horse())


def box(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


def scenes(reach):
    """(name, goal, obstacles, bounds) for a cage that reaches ``reach`` from the object."""
    w = 2 * reach
    far = 6 * reach
    yield "free", (2 * reach + 3.0, 1.0, 0.5), [], None
    yield "corridor", (far + 2 * reach, 0.0, 0.0), [
        box(reach + 1, 0.75 * w, far, 0.75 * w + 1), box(reach + 1, -0.75 * w - 1, far, -0.75 * w)
    ], (-2 * reach, -3 * reach, far + 4 * reach, 3 * reach)
    step = max(3.0, reach)
    slalom = [box(reach + 2 + step * i, (1 if i % 2 else -1) * 0.6 * reach - 0.4,
                  reach + 2.6 + step * i, (1 if i % 2 else -1) * 0.6 * reach + 0.4)
              for i in range(10)]
    end = reach + 2 + step * 10 + 2 * reach
    yield "slalom", (end, 0.0, 0.0), slalom, (-2 * reach, -4 * reach, end + 2 * reach, 4 * reach)
    door = 1.1 * w
    x = reach + 2
    yield "door", (x + 3 * reach, 0.0, 0.0), [box(x, door / 2, x + 0.5, 8 * reach),
                                              box(x, -8 * reach, x + 0.5, -door / 2)], \
        (-2 * reach, -5 * reach, x + 5 * reach, 5 * reach)


def _run(job):
    plan, mode, finish, seed = job
    feedback = mode != "open"
    r = simulate(plan, rng=seed, feedback=feedback, disturbances=0.5,
                 sensing_noise=0.01 if feedback else 0.0,
                 finish=finish if mode == "fb+squeeze" else None)
    return (r.reason, r.final_error, len(r.lapses) > 0, int(r.obstacle_contacts.sum() > 0),
            r.duration, r.wall_time)


def row(name, mode, runs) -> str:
    err = np.array([r[1] for r in runs])
    sim = sum(r[4] for r in runs) / sum(r[5] for r in runs)
    ok = np.mean([r[0] == "arrived" for r in runs])
    return (f"{name:<18}{mode:<12}{ok:>8.0%}"
            f"{np.median(err[:, 0]):>9.3f}{np.percentile(err[:, 0], 95):>9.3f}"
            f"{np.degrees(np.median(err[:, 1])):>8.2f}{np.degrees(np.percentile(err[:, 1], 95)):>8.2f}"
            f"{sum(r[0] == 'escaped' for r in runs):>8}{sum(r[0] == 'jammed' for r in runs):>7}"
            f"{sum(r[2] for r in runs):>7}{sum(r[3] for r in runs):>6}{sim:>9.1f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--runs", type=int, default=50)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--objects", default="L,R,horse")
    ap.add_argument("--scenes", default="free,corridor,slalom,door")
    args = ap.parse_args()
    want_o, want_s = args.objects.split(","), args.scenes.split(",")
    print(f"{'object / scene':<18}{'mode':<12}{'arrived':>8}{'err med':>9}{'err 95%':>9}"
          f"{'deg med':>8}{'deg 95%':>8}{'escaped':>8}{'jammed':>7}{'lapses':>7}{'obst.':>6}"
          f"{'sim/real':>9}")
    with ProcessPoolExecutor(args.workers) as pool:
        for oname, shape in objects():
            if oname not in want_o:
                continue
            probe = plan_transport(shape, (3.0, 0.0, 0.0), R, rng=args.seed)
            reach = float((np.hypot(*probe.disc_centers.T) + probe.disc_radii).max()) + R
            for sname, goal, obstacles, bounds in scenes(reach):
                if sname not in want_s:
                    continue
                name = f"{oname} / {sname}"
                clock = time.perf_counter()
                kw = dict(obstacles=obstacles, bounds=bounds) if obstacles else {}
                plan = plan_transport(shape, goal, R, rng=args.seed, **kw)
                if not plan:
                    print(f"{name:<18}no plan: {plan.reason} ({plan.detail})", flush=True)
                    continue
                finish = goal_squeeze(plan, sensing_noise=0.01)
                print(f"{name:<18}plan {time.perf_counter() - clock:.1f} s, {plan.steps} sets, "
                      f"{len(plan.disc_radii)} robots, rattle clearance "
                      f"{plan.min_rattle_clearance:.3g}; squeeze {finish.reason}, final free "
                      f"play {finish.free_play[-1, 0]:.3g} / "
                      f"{np.degrees(finish.free_play[-1, 1]):.2f} deg", flush=True)
                for mode in MODES:
                    jobs = [(plan, mode, finish, args.seed + i) for i in range(args.runs)]
                    print(row(name, mode, list(pool.map(_run, jobs))), flush=True)


if __name__ == "__main__":
    main()
