"""Benchmark of fewer robots: the capture condition against the verifier.

For each shape (the L bracket, the horse, ``--glyphs`` DejaVu Sans glyphs and
``--stars`` random star-shaped polygons, all scaled to a bounding-box
diagonal of 2) and robot radii ``r`` = 0.03 and 0.06 of that diagonal:

* ``cond``: robots of the fewest-robot formation that passes the capture
  condition (:func:`corral.formation`, ``strategy="fewest"``);
* ``verif``: robots of ``strategy="verified"`` (fewer robots while
  :func:`corral.verify` proves the cage) and the proof it rests on;
* ``t verif``: seconds for the verified formation (target <= 2 s for
  shapes of <= 200 vertices); ``cut``: its work budget ran out
  (:attr:`corral.verified.Search.cut`: a larger ``max_work`` may prove
  fewer robots);
* ``ratio``: :func:`corral.escape_threshold` of the fewest formation, the
  largest scale proven caged over the scale at which the condition stops
  holding (the paper's conservativeness per object; the verifier's budget
  300 slices per scale, bisection to 5 %), and its time.

* ``wall`` / ``corner``: robots of ``formation(shape, r, obstacles=...)``
  with the object resting ``0.005`` above a long wall (a box under it), and
  in the corner of that wall and a second one ``0.005`` left of it (the
  walls close the cage beside the robots, :mod:`corral.barriers`); ``-``
  where no placement closing the cage with the walls was found.
* ``wall v`` / ``corn v``: robots of ``strategy="verified"`` in the same two
  scenes (fewer robots proven by the verifier among the walls), ``t wv`` the
  longer of the two times.

Run::

    PYTHONPATH=src python benchmarks/bench_fewer.py [--glyphs 20] [--stars 4] [--no-threshold]
        [--verified-only] [--no-walls-verified]

(``--verified-only``: the verified column alone, no threshold, wall or corner.)

Measured (the defaults; the code before the work budget, 57ee8ca, ran beside it
on the 2-core machine)::

    against a wall: fewer robots than in free space on 23 of 52; in a corner: on 37 of 52
        (since the robots follow the formation's curves past the walls: 26 and 40 of 52,
        and a placement in each of the 104 wall and corner scenes, 8 had none)
    verified among the walls: fewer robots than the condition with the walls on 27 of 104
        scenes (79 robots in all); time (<= 200 vertices) median 0.67 s, max 2.95 s,
        86 of 96 within 2 s (beside a simulation benchmark on the other core)
    verified formations: 33 of 52 use fewer robots than the condition (median saving 2,
        max 11; 123 robots in all)
    time per verified formation (<= 200 vertices): median 0.32 s, max 1.76 s, 48 of 48 within 2 s
    escape threshold / condition threshold: median 1.061, range 1.000..2.043

The code before, in the same run: 35 of 52 use fewer robots (124 in all), median 0.35 s,
max 14.12 s (glyph C, nothing fewer proven), 38 of 48 within 2 s.  The budget cuts the
search of 16 of the 52 (``cut``).  Fewer robots than before on glyph C (14 -> 8, 10 -> 6);
more on glyphs G (4 -> 6, 4 -> 5), R (3 -> 4 twice), S (4 -> 8 at r = 0.06), B and the
horse (one each), whose proofs take more slices than the budget holds.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

import corral
from corral import examples

GLYPHS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"


def _scaled(shape, diag: float = 2.0):
    x0, y0, x1, y1 = shape.bounds
    k = diag / float(np.hypot(x1 - x0, y1 - y0))
    c = np.array([(x0 + x1) / 2, (y0 + y1) / 2])
    return corral.as_shape({"exterior": (shape.exterior - c) * k,
                            "holes": [(h - c) * k for h in shape.holes]})


def _star(rng, n: int = 40):
    a = np.sort(rng.uniform(0, 2 * np.pi, n))
    rad = rng.uniform(0.45, 1.0, n)
    return corral.as_shape(np.c_[rad * np.cos(a), rad * np.sin(a)])


def shapes(glyphs: int, stars: int) -> dict:
    out = {"L bracket": examples.l_shape(), "horse": examples.horse()}
    for c in GLYPHS[:glyphs]:
        out[f"glyph {c}"] = examples.glyph(c)
    rng = np.random.default_rng(0)
    for k in range(stars):
        out[f"star {k}"] = _star(rng)
    return {name: _scaled(s) for name, s in out.items()}


#: Gap between the object and the walls of the wall and corner scenes.
GAP = 0.005


def walls(s) -> tuple[list, list]:
    """The wall under the object and the corner of that wall and one on its left."""
    x0, y0, x1, y1 = s.bounds
    floor = [[-10.0, y0 - GAP - 2.0], [10.0, y0 - GAP - 2.0], [10.0, y0 - GAP], [-10.0, y0 - GAP]]
    side = [[x0 - GAP - 2.0, y0 - GAP - 2.0], [x0 - GAP, y0 - GAP - 2.0], [x0 - GAP, 10.0],
            [x0 - GAP - 2.0, 10.0]]
    return [floor], [floor, side]


def against(s, r: float, obstacles, strategy: str = "fewest") -> tuple[str, float]:
    """Robots of the formation closed by the walls, or "-", and its seconds."""
    t0 = time.perf_counter()
    try:
        n = str(corral.formation(s, r, obstacles=obstacles, strategy=strategy).n)
    except corral.InfeasibleError:
        n = "-"
    return n, time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--glyphs", type=int, default=20)
    ap.add_argument("--stars", type=int, default=4)
    ap.add_argument("--no-threshold", action="store_true", help="skip escape_threshold")
    ap.add_argument("--verified-only", action="store_true",
                    help="only the verified formations (no threshold, wall or corner)")
    ap.add_argument("--no-walls-verified", action="store_true",
                    help="skip the verified formations against the wall and in the corner")
    args = ap.parse_args()
    if args.verified_only:
        args.no_threshold = True

    print(f"{'shape':<10} {'verts':>5} {'r':>5} {'cond':>4} {'verif':>5} {'proof':<8} "
          f"{'t verif':>7} {'cut':>3} {'wall':>5} {'corner':>6} {'wall v':>6} {'corn v':>6} "
          f"{'t wv':>5} {'ratio':>6} {'t thr':>6}")
    times, saved, ratios, fewer_wall, fewer_corner = [], [], [], [], []
    wall_saved, wall_times = [], []
    for name, s in shapes(args.glyphs, args.stars).items():
        for rho in (0.03, 0.06):
            r = 2.0 * rho
            try:
                f0 = corral.formation(s, r)
            except corral.InfeasibleError as exc:
                print(f"{name:<10} {s.n_vertices:>5} {r:5.2f} infeasible: {exc}")
                continue
            t0 = time.perf_counter()
            fv = corral.formation(s, r, strategy="verified")
            tv = time.perf_counter() - t0
            times.append((s.n_vertices, tv))
            saved.append(f0.n - fv.n)
            ratio, tt = float("nan"), 0.0
            if not args.no_threshold:
                t0 = time.perf_counter()
                th = corral.escape_threshold(s, f0.robots, r, rel_tol=0.05, max_slices=300,
                                             max_steps=6)
                tt = time.perf_counter() - t0
                ratio = th.ratio
                ratios.append(ratio)
            proof = "verify" if fv.proof == "verify" else "cond"
            search = getattr(fv, "search", None)  # None before the search record existed
            cut = "cut" if search is not None and search.cut else ""
            wall = corner = wv = cv = "."
            twv = 0.0
            if not args.verified_only:
                (wall, _), (corner, _) = (against(s, r, obs) for obs in walls(s))
                fewer_wall.append(wall != "-" and int(wall) < f0.n)
                fewer_corner.append(corner != "-" and int(corner) < f0.n)
                if not args.no_walls_verified:
                    for cond, obs in zip((wall, corner), walls(s)):
                        n, t = against(s, r, obs, "verified")
                        wall_times.append((s.n_vertices, t))
                        twv = max(twv, t)
                        if cond != "-" and n != "-":
                            wall_saved.append(int(cond) - int(n))
                        wv, cv = (n, cv) if wv == "." else (wv, n)
            print(f"{name:<10} {s.n_vertices:>5} {r:5.2f} {f0.n:>4} {fv.n:>5} {proof:<8} "
                  f"{tv:7.2f} {cut:>3} {wall:>5} {corner:>6} {wv:>6} {cv:>6} {twv:5.2f} "
                  f"{ratio:6.3f} {tt:6.2f}", flush=True)
    if fewer_wall:
        print(f"against a wall: fewer robots than in free space on {sum(fewer_wall)} of "
              f"{len(fewer_wall)}; in a corner: on {sum(fewer_corner)} of {len(fewer_corner)}")
    if wall_saved:
        wt = [t for v, t in wall_times if v <= 200]
        print(f"verified among the walls: fewer robots than the condition with the walls on "
              f"{sum(d > 0 for d in wall_saved)} of {len(wall_saved)} scenes "
              f"({sum(wall_saved)} robots in all); time (<= 200 vertices) median "
              f"{statistics.median(wt):.2f} s, max {max(wt):.2f} s, "
              f"{sum(t <= 2 for t in wt)} of {len(wt)} within 2 s")
    small = [t for v, t in times if v <= 200]
    print()
    print(f"verified formations: {sum(1 for d in saved if d > 0)} of {len(saved)} use fewer "
          f"robots than the condition (median saving {statistics.median(saved):g}, "
          f"max {max(saved)}; {sum(saved)} robots in all)")
    if small:
        print(f"time per verified formation (<= 200 vertices): median "
              f"{statistics.median(small):.2f} s, max {max(small):.2f} s, "
              f"{sum(t <= 2 for t in small)} of {len(small)} within 2 s")
    if ratios:
        finite = [x for x in ratios if np.isfinite(x)]
        print(f"escape threshold / condition threshold: median {statistics.median(finite):.3f}, "
              f"range {min(finite):.3f}..{max(finite):.3f}")


if __name__ == "__main__":
    main()
