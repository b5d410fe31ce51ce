"""Benchmark of the pipeline on big outlines: 10^3 to 10^6 vertices.

Families, each built to about ``n`` vertices (seeded; the table prints the
exact count):

* ``star``: random star-shaped polygon, radius ``1 +- 5 %`` at equal angles
  (every other vertex a notch: the hardest case for simplification);
* ``image``: the pixel outline (:func:`corral.read_image`) of a noisy blob,
  a disc whose radius jumps at random from one angular sector to the next;
* ``svg``: a flower of 24 cubic Bézier petals (:func:`corral.read_svg`),
  flattened finely enough to reach ``n`` vertices.

Each row times, once and in this order: reading the shape (``as_shape`` of
the array, ``read_image`` of the mask, ``read_svg`` of the text), the
default ``convex_subset`` (cold: computed and cached on the shape), then
``check_capture``, ``formation`` and ``capturing_discs`` (which reuse the
cached subset, as every call on the same shape does) and ``verify``, for 12
robots of radius ``0.05 rho`` on the circle of radius ``1.3 rho`` about the
bounding-box centre (``rho`` the object's largest distance from it).  The
peer, measured in the same run: GEOS's ``simplify`` (Douglas–Peucker,
topology preserving, no side guaranteed) to the same Hausdorff distance as
our certified inner outline (``inner s``).  ``W full`` is the width of the
subset searched on the full outline (no simplification) where ``n <=
--full-max`` (default ``FULL_MAX``, which covers the 10^4 rows),
``W/W full`` the ratio.  The last lines fit the exponent of
time against ``n`` per step (least squares in log-log over the sizes run).

Run::

    PYTHONPATH=src python benchmarks/bench_big.py [--sizes 1e3,1e4,1e5] [--families star]
        [--full-max 2e4]

A 2-core machine shared with other work: expect noise of some 20 % and more.

Measured (seconds; read, subset, capture, formation, discs, verify; one run
of the default sizes and ``--full-max``)::

    star   1000     0.04  0.50  0.00  0.09  0.01  0.39   W/W full 1.0001
    star   10000    0.08  0.69  0.01  0.28  0.02  0.24   W/W full 0.9991
    star   100000   0.92  0.79  0.01  0.84  0.04  0.41
    star   1000000 12.86  2.86  0.09  6.86  0.28  3.57
    image  1298     0.12  0.52  0.00  0.09  0.01  0.11   W/W full 1.0077
    image  9724     0.04  0.61  0.00  0.48  0.01  0.14   W/W full 1.0030
    image  85816    0.59  0.54  0.01  0.27  0.03  0.29
    image  396496   6.98  1.52  0.05  1.83  0.22  1.29
    svg    1464     0.02  0.49  0.00  0.12  0.01  0.29   W/W full 1.0009
    svg    7800     0.11  0.57  0.00  0.27  0.01  0.49   W/W full 0.9998
    svg    71232    1.34  0.75  0.01  0.88  0.06  0.90
    svg    705504  10.22  1.70  0.09  3.37  0.27  2.74

Fitted exponents over the four sizes: 0.15-0.23 (subset), 0.31-1.02 (the
others).  The subset search costs 0.5-0.8 s at 10^3-10^5 vertices in this
run (0.25-0.8 s in a quieter one, up to 1.1 s at 10^5 on a busier machine),
down from 1.9-3.0 s: the local search evaluates a move only when the cut by
its lines is wider than the best region (most moves are not), which spares
most overlays with the inner outline; the widths are those of before (the
10^3 star: +0.01 %).  At 10^6 the subset's cost is mostly the inner outline
itself (``inner s``).
``W full`` at 10^4 (the default ``--full-max``) is the full search on the
outline of 7800-10^4 vertices itself (1-30 s; the same widths as the search
before the change, which took 3-75 s).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import shapely

import corral
from corral import subsets
from corral.shapes import as_shape
from corral.simplify import for_pipeline, inner as simplify_inner

FAMILIES = ("star", "image", "svg")
STEPS = ("read", "subset", "capture", "formation", "discs", "verify")
#: Targets: seconds per step at 10^5 and 10^6 vertices, and the exponent.
TARGETS = {10**5: 2.0, 10**6: 20.0}
TARGET_EXPONENT = 1.2
#: The full outline is searched too (for ``W/W full``) up to this many vertices.
FULL_MAX = 2e4


def star(n: int, rng: np.random.Generator) -> np.ndarray:
    t = 2 * np.pi * np.arange(n) / n
    rho = 1 + 0.05 * rng.uniform(-1, 1, n)
    return np.c_[rho * np.cos(t), rho * np.sin(t)]


def blob_mask(n: int, rng: np.random.Generator) -> np.ndarray:
    """A disc of radius ``R (1 +- 4 %)`` per angular sector: the radial jumps
    between sectors are staircases, some ``0.025 R`` vertices a sector, so
    the sector count follows ``n`` (sectors of about a pixel at most)."""
    R = float(np.clip(np.sqrt(10 * n), 60.0, 2500.0))
    sectors = int(np.clip(n / (0.025 * R), 16, 6 * R))
    size = int(2 * R * 1.1) + 4
    yy, xx = np.mgrid[:size, :size].astype(np.float32)
    c = (size - 1) / 2
    ang = np.arctan2(yy - c, xx - c)
    k = ((ang + np.pi) / (2 * np.pi) * sectors).astype(np.int64) % sectors
    radius = (R * (1 + 0.04 * rng.uniform(-1, 1, sectors))).astype(np.float32)
    return (xx - c) ** 2 + (yy - c) ** 2 < radius[k] ** 2


def flower_svg(petals: int = 24) -> str:
    """Path data of a flower: one cubic Bézier per petal around the origin."""
    a = 2 * np.pi * np.arange(petals + 1) / petals
    parts = [f"M {np.cos(a[0]):.9f} {np.sin(a[0]):.9f}"]
    for a0, a1 in zip(a[:-1], a[1:]):
        m = 0.5 * (a0 + a1)
        c1 = 1.6 * np.array([np.cos(m - 0.12), np.sin(m - 0.12)])
        c2 = 1.6 * np.array([np.cos(m + 0.12), np.sin(m + 0.12)])
        parts.append(f"C {c1[0]:.9f} {c1[1]:.9f} {c2[0]:.9f} {c2[1]:.9f} "
                     f"{np.cos(a1):.9f} {np.sin(a1):.9f}")
    return " ".join(parts) + " Z"


def build(family: str, n: int, rng: np.random.Generator):
    """(how to read it, timed) for about ``n`` vertices."""
    if family == "star":
        P = star(n, rng)
        return lambda: as_shape(P)
    if family == "image":
        mask = blob_mask(n, rng)
        return lambda: corral.read_image(mask)
    text = flower_svg()
    # vertices grow as 1 / sqrt(eps): one trial, then the eps for n
    trial = 1e-4
    m = corral.read_svg(text, max_deviation=trial).n_vertices
    eps = trial * (m / n) ** 2
    return lambda: corral.read_svg(text, max_deviation=eps)


def timed(f):
    t = time.perf_counter()
    out = f()
    return time.perf_counter() - t, out


def scene(S):
    c = 0.5 * (S.exterior.min(0) + S.exterior.max(0))
    rho = float(np.hypot(*(S.exterior - c).T).max())
    a = 2 * np.pi * np.arange(12) / 12 + 0.1
    return c + 1.3 * rho * np.c_[np.cos(a), np.sin(a)], 0.05 * rho


def full_width(S) -> float:
    """The default search on the outline itself (no simplification)."""
    search = subsets._Search(np.random.default_rng(0), subsets._DEFAULT_MAX_EVALS,
                             subsets._DEFAULT_SEEDS, subsets._DEFAULT_MAX_VERTICES,
                             corral.DEFAULT_TOLERANCE)
    return subsets._search_subset(S, "best", search).width


def row(family: str, n: int, full_max: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    read = build(family, n, rng)
    t = {}
    t["read"], S = timed(read)
    t["subset"], sub = timed(lambda: corral.convex_subset(S))
    P, r = scene(S)
    t["capture"], cap = timed(lambda: corral.check_capture(S, P, r))
    t["formation"], form = timed(lambda: corral.formation(S, r))
    t["discs"], discs = timed(lambda: corral.capturing_discs(S, P, r))
    t["verify"], ver = timed(lambda: corral.verify(S, P, r))
    inner = for_pipeline(S, "inner", subsets._SEARCH_VERTICES)
    peer_t, peer = timed(lambda: shapely.simplify(S.geometry, inner.hausdorff,
                                                  preserve_topology=True))
    ours_t, _ = timed(lambda: simplify_inner(S, inner.hausdorff * 0.5,
                                                    max_vertices=subsets._SEARCH_VERTICES))
    W_full = full_width(S) if S.n_vertices <= full_max else None
    if ver.status == "escapes":
        assert corral.check_path(S, P, r, ver.path).ok
    return {"family": family, "n": S.n_vertices, "t": t, "width": sub.width, "full": W_full,
            "captured": bool(cap), "verdict": ver.status, "formation_n": len(form.robots),
            "discs": bool(discs), "inner_n": inner.shape.n_vertices,
            "hausdorff": inner.hausdorff, "peer_t": peer_t, "ours_t": ours_t,
            "peer_n": int(shapely.get_num_coordinates(peer))}


def exponent(ns, ts) -> float:
    x, y = np.log(np.asarray(ns, float)), np.log(np.maximum(np.asarray(ts, float), 1e-4))
    return float(np.polyfit(x, y, 1)[0]) if len(ns) >= 2 else float("nan")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1e3,1e4,1e5,1e6",
                    help="comma-separated vertex counts (default 1e3,1e4,1e5,1e6)")
    ap.add_argument("--families", default=",".join(FAMILIES))
    ap.add_argument("--full-max", type=float, default=FULL_MAX,
                    help="search the full outline too up to this many vertices "
                         f"(default {FULL_MAX:.0e}: the 10^4 rows, some 40 s for the star)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    fams = [f.strip() for f in args.families.split(",")]
    head = (f"{'family':>6s} {'n':>8s} " + " ".join(f"{s:>9s}" for s in STEPS)
            + f" {'W':>8s} {'W/W full':>8s} {'cap':>4s} {'verdict':>8s} {'inner n':>7s}"
            f" {'H':>8s} {'inner s':>7s} {'GEOS s':>7s} {'GEOS n':>7s}")
    print("seconds per step (subset cold, then cached for capture, formation, discs)")
    print(head)
    rows = []
    for fam in fams:
        for n in sizes:
            d = row(fam, n, int(args.full_max), args.seed)
            rows.append(d)
            ratio = "" if d["full"] is None else f"{d['width'] / d['full']:8.4f}"
            print(f"{fam:>6s} {d['n']:8d} " + " ".join(f"{d['t'][s]:9.2f}" for s in STEPS)
                  + f" {d['width']:8.4g} {ratio:>8s} {str(d['captured'])[0]:>4s}"
                  f" {d['verdict']:>8s} {d['inner_n']:7d} {d['hausdorff']:8.2g}"
                  f" {d['ours_t']:7.2f} {d['peer_t']:7.2f} {d['peer_n']:7d}", flush=True)
    print()
    print("fitted exponent of time vs n (target <= %.1f); worst step time vs target" % TARGET_EXPONENT)
    for fam in fams:
        rs = [d for d in rows if d["family"] == fam]
        ex = {s: exponent([d["n"] for d in rs], [d["t"][s] for d in rs]) for s in STEPS}
        print(f"{fam:>6s} " + " ".join(f"{s}={ex[s]:.2f}" for s in STEPS))
        for d in rs:
            for size, limit in TARGETS.items():
                if 0.5 * size <= d["n"] <= 2 * size:
                    worst = max(STEPS, key=lambda s: d["t"][s])
                    print(f"{'':>6s} n={d['n']}: slowest {worst} {d['t'][worst]:.2f} s "
                          f"(target <= {limit:g} s)")


if __name__ == "__main__":
    main()
