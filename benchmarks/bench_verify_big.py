"""Benchmark of corral.verify on many robots and on detailed outlines.

Two tables:

* **Rings around a bar.**  ``n`` = 100, 500, 1000, 2000 robots evenly spaced
  on the bar ``40 x 0.4`` grown by ``r + 0.005`` (``r = 0.3 * 80 / n``, so
  consecutive gaps lie in ``[2r, W + 2r)``: caged), and the same ring with
  the robots beyond the bar's right end removed (a gap just over ``W + 2r``
  opens there: escapes).  Each row prints the verdict, slices, the median
  time of ``--repeat`` runs, and the time measured at the branch start
  (``BEFORE``, the same scenes on this machine before the speed-up work,
  medians of 3 runs; a 2-core machine shared with other work, so expect
  noise of some 20 %).
* **Glyph outlines.**  DejaVu Sans glyphs of 100 to 320 vertices
  (:func:`corral.examples.glyph`, full resolution) with the fewest robots
  (4 to 64) on a circle about the bounding-box centre whose gaps are
  ``ratio * (W + 2r)``, ratios 0.9 and 1.3, ``r = 0.05``, for ``W`` the
  width of the glyph's hull (as in ``bench_verify.py``: some escape) and
  the width of its default convex subset (the capture condition's ``W``:
  all caged).  Verify's median time, and for the escapes OMPL's RRTConnect
  (``bench_verify.ompl_escape``) with the ratio.

Run::

    PYTHONPATH=src python benchmarks/bench_verify_big.py [--quick] [--repeat 3]

Before (branch start, median of 3 runs; bar rings, seconds)::

    n      caged   escapes
    100     0.38     0.11
    500     2.31     0.76
    1000    3.95     1.57
    2000   17.35     7.88

and on the glyph table: median 0.10 s (hull W, escapes 0.35 to 7.8 s) and
0.77 s (subset W, all caged).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import shapely

from corral.examples import glyph
from corral.subsets import default_subset
from corral.verify import check_path, verify
from corral.width import width

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_verify import ompl_peer, seed_ompl  # noqa: E402

BAR = np.array([[-20, -0.2], [20, -0.2], [20, 0.2], [-20, 0.2]], float)
SIZES = (100, 500, 1000, 2000)
#: Seconds at the branch start (median of 3 runs): n -> (caged, escapes).
BEFORE = {100: (0.38, 0.11), 500: (2.31, 0.76), 1000: (3.95, 1.57), 2000: (17.35, 7.88)}
GLYPHS = "BRSGgO&3a8Q"


def bar_ring(n: int, open_end: bool = False):
    """``n`` robots around the bar (radius ``0.3 * 80 / n``); with
    ``open_end`` the robots beyond its right end are removed."""
    r = 0.3 * 80.0 / n
    curve = shapely.Polygon(BAR).buffer(r + 0.005, quad_segs=64).exterior
    at = np.linspace(0.0, curve.length, n, endpoint=False)
    P = shapely.get_coordinates(shapely.line_interpolate_point(curve, at))
    if open_end:
        P = P[P[:, 0] < 20.0]
    return P, r


def glyph_ring(S, W: float, ratio: float, r: float):
    """The fewest robots (4..64) on a circle about the glyph with gaps ratio * (W + 2r)."""
    c = 0.5 * (S.exterior.min(0) + S.exterior.max(0))
    rho = float(np.hypot(*(S.exterior - c).T).max())
    g = ratio * (W + 2 * r)
    for n in range(4, 65):
        Rc = g / (2 * np.sin(np.pi / n))
        if Rc >= rho + r + 0.01:
            break
    a = np.linspace(0, 2 * np.pi, n, endpoint=False) + 0.3
    return c + np.c_[Rc * np.cos(a), Rc * np.sin(a)]


def timed(shape, P, r, repeat: int):
    """The verdict and the median time of ``repeat`` runs."""
    runs = [verify(shape, P, r) for _ in range(repeat)]
    return runs[0], statistics.median(v.elapsed for v in runs)


def bar_table(repeat: int, sizes) -> None:
    print("Rings around a 40 x 0.4 bar")
    print(f"{'n':>5s} {'r':>6s} {'scene':>8s} {'verdict':>8s} {'reason':>19s} {'slices':>6s} "
          f"{'before s':>9s} {'after s':>8s} {'speed-up':>8s}")
    for n in sizes:
        for k, open_end in enumerate((False, True)):
            P, r = bar_ring(n, open_end)
            v, t = timed(BAR, P, r, repeat)
            if v.status == "escapes":
                assert check_path(BAR, P, r, v.path).ok
            before = BEFORE.get(n, (None, None))[k]
            b_txt = "" if before is None else f"{before:9.2f}"
            s_txt = "" if before is None else f"{before / t:7.1f}x"
            print(f"{n:5d} {r:6.3f} {'open' if open_end else 'ring':>8s} {v.status:>8s} "
                  f"{v.reason:>19s} {v.slices:6d} {b_txt:>9s} {t:8.2f} {s_txt:>8s}", flush=True)


def glyph_table(repeat: int, chars: str, timeout: float) -> None:
    r = 0.05
    print()
    print("Glyph outlines (DejaVu Sans), rings of gaps ratio * (W + 2r), r = 0.05")
    print(f"{'glyph':>5s} {'verts':>5s} {'W of':>6s} {'ratio':>5s} {'n':>3s} {'verdict':>8s} "
          f"{'reason':>18s} {'slices':>6s} {'corral s':>8s} {'OMPL s':>9s} {'ratio':>7s}")
    for which in ("hull", "subset"):
        times, ratios = [], []
        for ch in chars:
            S = glyph(ch)
            W = width(S.exterior).value if which == "hull" else default_subset(S).width
            for ratio in (0.9, 1.3):
                P = glyph_ring(S, W, ratio, r)
                v, t = timed(S, P, r, repeat)
                times.append(t)
                o_txt, peer = ompl_peer(S, P, r, v, t, timeout)
                q_txt = "" if peer is None else f"{peer:6.1f}x"
                if peer is not None:
                    ratios.append(peer)
                print(f"{ch:>5s} {S.n_vertices:5d} {which:>6s} {ratio:5.2f} {len(P):3d} "
                      f"{v.status:>8s} {v.reason:>18s} {v.slices:6d} {t:8.3f} {o_txt:>9s} "
                      f"{q_txt:>7s}", flush=True)
        line = f"W of the {which}: verify median {statistics.median(times):.3f} s"
        if ratios:
            line += (f"; OMPL / corral on escapes: median {statistics.median(ratios):.1f}x, "
                     f"min {min(ratios):.1f}x over {len(ratios)}")
        print(line)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer sizes and glyphs, one run each")
    ap.add_argument("--repeat", type=int, default=3, help="runs per scene (median)")
    ap.add_argument("--seed", type=int, default=0, help="OMPL's seed")
    args = ap.parse_args(argv)
    repeat = 1 if args.quick else max(1, args.repeat)
    seed_ompl(args.seed)
    verify(BAR, bar_ring(100)[0], bar_ring(100)[1])        # warm-up (imports)
    t0 = time.perf_counter()
    bar_table(repeat, SIZES[:2] if args.quick else SIZES)
    glyph_table(repeat, GLYPHS[:4] if args.quick else GLYPHS, 5.0 if args.quick else 20.0)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
