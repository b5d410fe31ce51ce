"""
A batch study over a font
=========================

How many robots does each glyph of a font need, and how wide is its convex subset?

Run it with ``python examples/glyph_study.py [--out DIR] [--all] [--workers N]``.

By default a sample of three glyphs at two radii (under a minute); ``--all`` runs the
study of the README: every letter and digit of DejaVu Sans at three robot
radii, every formation strategy that passes the capture condition and the
``verified`` one (fewer robots, proven by the verifier), each formation
checked again by ``verify`` (a budget of 1500 orientation slices: a tight cage
it cannot settle within it is ``unknown``), and the widest convex subset of
every glyph against its certified bounds 2R and 3R.
The rows go to Parquet files in DIR as they finish: run it again after an
interruption and only the missing rows are computed.
"""

import argparse
from pathlib import Path

import corral
import corral.plot

ap = argparse.ArgumentParser()
ap.add_argument("--out", type=Path, default=Path("."))
ap.add_argument("--all", action="store_true", help="every glyph, three radii (the README study)")
ap.add_argument("--workers", type=int, default=None)
args = ap.parse_args()
args.out.mkdir(parents=True, exist_ok=True)

if args.all:
    items, radii = "glyphs", [0.02, 0.05, 0.1]
else:
    items, radii = [{"name": f"glyph {c}", "shape": {"glyph": c}} for c in "ALT"], [0.05, 0.1]

subsets = corral.batch(items, "subset", out=args.out / "glyph-subsets.parquet",
                       workers=args.workers)
formations = corral.batch(items, "formation", out=args.out / "glyph-formations.parquet",
                          params={"radius": radii,
                                  "strategy": [*corral.STRATEGIES, "verified"],
                                  "verify": True, "max_slices": 1500},
                          workers=args.workers)

summary = formations.summary()
print(f"{summary['rows']} formations ({summary['failed']} failed), "
      f"{formations.computed} computed now, {formations.reused} resumed")
for group, fig in summary["tasks"].get("formation", {}).items():
    stats = fig["robots_stats"]
    print(f"  {group}: robots {stats['min']:.0f}..{stats['max']:.0f} "
          f"(median {stats['median']:g}), verify {fig.get('verify')}")
fig = subsets.summary()["tasks"]["subset"]["all"]
print(f"subset width / 2R: median {fig['width_over_2R']['median']:.3f}; "
      f"width / 3R: median {fig['width_over_3R']['median']:.3f}")

import matplotlib.pyplot as plt  # noqa: E402

figure, (left, right) = plt.subplots(1, 2, figsize=(15, 5.5), layout="constrained",
                                     width_ratios=(2.2, 1))
corral.plot.plot_summary(formations.rows, left)
corral.plot.plot_summary(subsets.rows, right)
print("wrote", corral.plot.save(left, args.out / "glyph-study.png"))
