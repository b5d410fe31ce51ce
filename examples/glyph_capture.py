"""
Capture a letter
================

Widest convex subset of a glyph, fewest robots, capture check.

Run it with ``python examples/glyph_capture.py [--out DIR]``.
"""

import argparse
from pathlib import Path

import corral
import corral.plot

ap = argparse.ArgumentParser()
ap.add_argument("--out", type=Path, default=Path("."))
args = ap.parse_args()

letter = corral.examples.glyph("R", size=2.0)  # DejaVu Sans outline, holes included
sub = corral.convex_subset(letter, "best", rng=0)
print(f"R: widest convex subset found W = {sub.width:.4f} ({sub.method}), "
      f"optimum in [{sub.bounds[0]:.4f}, {sub.bounds[1]:.4f}]")
f = corral.formation(letter, 0.04, subset=sub.polygon)
print(f"fewest formation: {f.n} robots (lower bound {f.n_min_bound}); {f.capture.reason}")
print("independent check:", corral.verify(letter, f.robots, 0.04).status)
ax = corral.plot.plot_formation(letter, f)
print("wrote", corral.plot.save(ax, args.out / "glyph_capture.png"))
