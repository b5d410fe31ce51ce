"""What a user waits for: the pipeline end to end, against the issue's targets.

Each line is one call as a user makes it (defaults, a fresh shape unless
said), timed in CPU seconds of this process (``time.process_time``: the
2-core machine is shared, and CPU time is what the call costs) and in wall
seconds; ``before`` is the figure measured before the speed-up work (the
issue's table: the same calls on the same machine, some with a second job
running, so read them as orders of magnitude); ``target`` the goal.

* ``best_cage(shape, 0.1)`` on the L bracket, the horse and five DejaVu
  glyphs at their natural scale: cold (a new shape, its default subset
  computed) and warm (the same shape again: the subset is cached).
* ``plan_transport`` with the default cage (``best_cage`` inside): 8 robots
  around a square through the 10-obstacle slalom of ``bench_transport.py``;
  the glyph "R" among 3 obstacles; four objects (square, L bracket, glyph
  R, horse) in three scenes (free space, corridor, slalom).
* ``capturing_discs(..., maximal=True)`` for 1000 robots on the enclosing
  circle of a 64-gon (radius 1, r = 0.001) and of a 1024-gon (radius 100,
  r = 0.1).
* ``verify`` for 2000 robots around a 40 x 0.4 bar (``bench_verify_big.py``):
  the closed ring (caged) and the ring open at one end (escapes).
* ``corral demo`` as a subprocess (wall seconds, imports included).

Every result is checked: cages by :func:`corral.is_capturing`, plans by
``validate()``, verdicts by their status.

Run::

    PYTHONPATH=src python benchmarks/bench_pipeline.py [--quick]

Measured (CPU seconds, two runs: the machine's speed varied about 2x between
them, CPU time included; before -> now, target)::

    best_cage, 7 shapes, warm        2-5      -> 0.32-0.55 | 0.53-0.77       0.3
    best_cage, cold (subset too)     2-5      -> 0.40-1.24 | 0.68-1.88       0.3
    transport, square, slalom of 10  -        -> 0.60 | 1.06                 1
    transport, glyph R, 3 obstacles  4.4-5.2  -> 1.58 | 3.19
    transport, 4 objects x 3 scenes  5-17     -> median 0.92 | 1.59, max 3.45 | 5.74
    maximal discs, 1000 robots       29 / 320 -> 0.38 / 0.51 | 0.56 / 0.72  2
    verify, 2000 robots (bar ring)   133      -> caged 1.31 | 2.04, escapes 1.07 | 1.71   2
    corral demo (whole process)      13       -> 5.45 | 7.91                 5

A later run (another benchmark on the second core), after the center search
of maximal discs learnt to judge many center sets in one pass::

    best_cage, 7 shapes, warm        2-5      -> 0.28-0.55, median 0.38      0.3
    best_cage, cold (subset too)     2-5      -> 0.41-1.61
    transport, square, slalom of 10  -        -> 0.73                        1
    transport, glyph R, 3 obstacles  4.4-5.2  -> 1.46
    transport, 4 objects x 3 scenes  5-17     -> median 0.94, max 3.17
    maximal discs, 1000 robots       29 / 320 -> 0.58 / 0.57                 2
    verify, 2000 robots (bar ring)   133      -> caged 1.45, escapes 1.28    2
    corral demo (whole process)      13       -> 4.20                        5

A run on a quiet machine (nothing else running), after the same-cage speed-ups
of the center search's small programs (cages section run twice: medians 0.24
and 0.20)::

    best_cage, 7 shapes, warm        2-5      -> 0.15-0.31, median 0.20      0.3
    best_cage, cold (subset too)     2-5      -> 0.21-0.73
    transport, square, slalom of 10  -        -> 0.50                        1
    transport, glyph R, 3 obstacles  4.4-5.2  -> 0.95
    transport, 4 objects x 3 scenes  5-17     -> median 0.61, max 2.93
    maximal discs, 1000 robots       29 / 320 -> 0.52 / 0.59                 2
    verify, 2000 robots (bar ring)   133      -> caged 1.24, escapes 1.20    2
    corral demo (whole process)      13       -> 2.77 wall                   5

Transports again after the planner learnt to keep the heading (and to check
long motions coarsely first)::

    transport, square, slalom of 10  -        -> 0.31                        1
    transport, glyph R, 3 obstacles  4.4-5.2  -> 1.02
    transport, 4 objects x 3 scenes  5-17     -> median 0.53, max 3.06

Against the code before this work in the same run (interleaved, two rounds):
best_cage warm L 0.77 -> 0.65, horse 0.78 -> 0.55, glyph G 1.14 -> 0.64;
the slalom 1.38 -> 1.02; the demo's pipeline 3.4 -> 2.3; verify of 1000
robots around the bar 6.1 -> 1.8 (caged), 2.05 -> 0.75 (escapes).
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from corral import examples as ex
from corral.discs import best_cage, capturing_discs, is_capturing
from corral.formation import formation
from corral.shapes import as_shape
from corral.transport import plan_transport
from corral.verify import verify

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_transport import box, scenes  # noqa: E402
from bench_verify_big import BAR, bar_ring  # noqa: E402

R = 0.1
SQUARE = np.array([[-1.0, -1], [1, -1], [1, 1], [-1, 1]])
GLYPHS = "ARSG8"
#: The issue's "now" column (seconds, the same calls before the speed-up work).
BEFORE = {
    "best_cage": "2-5",
    "transport glyph, 3 obstacles": "4.4-5.2",
    "transport 4 objects x 3 scenes": "5-17 each",
    "maximal 1000 robots, 64-gon": "29",
    "maximal 1000 robots, 1024-gon": "320",
    "verify 2000 robots": "133 (caged)",
    "corral demo": "13",
}


def timed(fn, *a, **k):
    """``fn(*a, **k)``, its CPU seconds and wall seconds."""
    c, w = time.process_time(), time.perf_counter()
    out = fn(*a, **k)
    return out, time.process_time() - c, time.perf_counter() - w


def row(what: str, cpu: float, wall: float, before: str, target: str, note: str = "") -> None:
    print(f"{what:<44}{cpu:>8.2f}{wall:>8.2f}{before:>14}{target:>9}  {note}", flush=True)


def header(title: str) -> None:
    print(f"\n## {title}")
    print(f"{'call':<44}{'cpu s':>8}{'wall s':>8}{'before s':>14}{'target':>9}")


def cages(quick: bool) -> None:
    header("best_cage(shape, 0.1), maximal discs (default)")
    makers = {"L bracket": ex.l_shape, "horse": ex.horse}
    for ch in GLYPHS[:2] if quick else GLYPHS:
        makers[f"glyph {ch}"] = lambda ch=ch: as_shape(ex.glyph(ch).exterior)
    warm_cpu = []
    for name, make in makers.items():
        A = as_shape(make().exterior)  # a new Shape: nothing cached yet
        cage, c0, w0 = timed(best_cage, A, R)
        ok = is_capturing(A, cage.centers, cage.radii, R, subset=cage.subset)
        row(f"{name}: cold", c0, w0, BEFORE["best_cage"], "0.3",
            f"{len(cage.robots)} robots, smallest disc {cage.min_radius:.4f}"
            + ("" if ok else " NOT CERTIFIED"))
        _, c1, w1 = timed(best_cage, A, R)
        warm_cpu.append(c1)
        row(f"{name}: warm (subset cached)", c1, w1, BEFORE["best_cage"], "0.3")
    print(f"median warm CPU {statistics.median(warm_cpu):.2f} s over {len(warm_cpu)} shapes")


def _scene_list(reach: float):
    return {name: (goal, obs) for name, goal, obs in scenes(reach)
            if not name.startswith("door")}


def _plan(shape, goal, obs, label: str, before: str, target: str, bounds=None) -> float:
    plan, c, w = timed(plan_transport, shape, goal, R, obstacles=obs, rng=0,
                       **({"bounds": bounds} if bounds is not None else {}))
    ok = bool(plan) and bool(plan.validate(icd_samples=200))
    row(label, c, w, before, target,
        (f"{plan.steps} ICD sets, OMPL {plan.ompl_time:.2f} s" if plan else plan.reason)
        + ("" if ok else " NOT VALID"))
    return c


def transports(quick: bool) -> None:
    header("plan_transport with the default cage (best_cage inside; OMPL imported before)")
    plan_transport(SQUARE, (3.0, 0.0, 0.0), R, n=8, rng=0)  # imports, not timed
    reach = 2.3  # the slalom of bench_transport for its 8-robot square cage
    goal, obs = _scene_list(reach)["slalom (10 obstacles)"]
    plan, c, w = timed(plan_transport, SQUARE, goal, R, n=8, obstacles=obs, rng=0,
                       bounds=(-8, -12, 48, 12))
    ok = bool(plan) and bool(plan.validate(icd_samples=200))
    row("square, 8 robots, slalom of 10", c, w, "-", "1",
        f"{plan.steps} ICD sets" + ("" if ok else " NOT VALID"))
    R_glyph = as_shape(ex.glyph("R").exterior * 2.0)
    three = [box(6.0, 1.5, 7.0, 6.0), box(10.0, -6.0, 11.0, -1.5), box(14.0, 1.5, 15.0, 6.0)]
    _plan(R_glyph, (20.0, 0.0, 0.0), three, "glyph R (x2), 3 obstacles",
          BEFORE["transport glyph, 3 obstacles"], "1", bounds=(-8, -12, 30, 12))
    if quick:
        return
    objects = {"square": SQUARE, "L bracket": ex.l_shape().exterior - 1.0,
               "glyph R (x2)": ex.glyph("R").exterior * 2.0,
               "horse (x2)": ex.horse().exterior * 2.0}
    times = []
    for oname, pts in objects.items():
        for sname, (goal, obs) in _scene_list(reach).items():
            times.append(_plan(as_shape(pts), goal, obs, f"{oname}, {sname}",
                               BEFORE["transport 4 objects x 3 scenes"], "1",
                               bounds=(-8, -12, 48, 12)))
    print(f"median CPU {statistics.median(times):.2f} s, max {max(times):.2f} s "
          f"over {len(times)} plans")


def thousand() -> None:
    header("capturing_discs(..., maximal=True), 1000 robots on the enclosing circle")
    for label, A, r in (("64-gon", ex.regular_polygon(64, 1.0), 0.001),
                        ("1024-gon", ex.regular_polygon(1024, 100.0), 0.1)):
        f = formation(A, r, strategy="enclosing-circle", n=1000)
        u = capturing_discs(A, f, r)
        m, c, w = timed(capturing_discs, A, f, r, maximal=True)
        ok = is_capturing(A, m.centers, m.radii, r, subset=m.subset)
        row(f"{label} (r = {r:g})", c, w, BEFORE[f"maximal 1000 robots, {label}"], "2",
            f"smallest disc {m.min_radius:.3g} (uniform {u.min_radius:.3g})"
            + ("" if ok else " NOT CERTIFIED"))


def many_robots() -> None:
    header("verify, 2000 robots around a 40 x 0.4 bar")
    for open_end in (False, True):
        P, r = bar_ring(2000, open_end)
        v, c, w = timed(verify, BAR, P, r)
        row("open ring" if open_end else "closed ring", c, w,
            "-" if open_end else BEFORE["verify 2000 robots"], "2",
            f"{v.status} ({v.reason}, {v.slices} slices)")


def demo() -> None:
    header("corral demo (a subprocess: imports, pipeline, picture, GIF)")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as out:
        w = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "corral.cli", "demo", "--out", out],
                              capture_output=True, text=True)
        w = time.perf_counter() - w
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    row("corral demo", cpu, w, BEFORE["corral demo"], "5",
        "exit 0" if done.returncode == 0 else f"exit {done.returncode}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    cages(args.quick)
    transports(args.quick)
    thousand()
    many_robots()
    demo()


if __name__ == "__main__":
    main()
