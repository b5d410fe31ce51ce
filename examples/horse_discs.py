"""
Independent capturing discs around the scikit-image horse
=========================================================

Uniform discs (the paper's) against maximal discs of unequal radii.

Run it with ``python examples/horse_discs.py [--out DIR]``.
"""

import argparse
from pathlib import Path

import corral
import corral.plot

ap = argparse.ArgumentParser()
ap.add_argument("--out", type=Path, default=Path("."))
args = ap.parse_args()

horse = corral.examples.horse()  # the silhouette that ships with scikit-image
r = 0.02 * (horse.bounds[2] - horse.bounds[0])
f = corral.formation(horse, r, strategy="enclosing-circle")
uni = corral.capturing_discs(horse, f.robots, r)
mx = corral.capturing_discs(horse, f.robots, r, maximal=True)
print(f"{f.n} robots; smallest disc: uniform {uni.min_radius:.4g}, maximal {mx.min_radius:.4g}")
samples = mx.sample(2000, rng=0)
print("2000 random robot choices inside the discs all captured:",
      bool(corral.check_capture_batch(horse, samples, r, subset=f.subset).all()))
ax = corral.plot.plot_discs(horse, mx)
print("wrote", corral.plot.save(ax, args.out / "horse_discs.png"))
