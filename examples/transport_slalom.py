"""Carry a square through a slalom of obstacles inside a moving cage.

    python examples/transport_slalom.py [--out DIR]
"""

import argparse
from pathlib import Path

import corral
from corral._plot_transport import animate_plan, plot_plan
from corral.plotting import save

ap = argparse.ArgumentParser()
ap.add_argument("--out", type=Path, default=Path("."))
args = ap.parse_args()

square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
posts = [[[5 + 4 * i, y - 0.5], [5.6 + 4 * i, y - 0.5], [5.6 + 4 * i, y + 0.5], [5 + 4 * i, y + 0.5]]
         for i, y in enumerate([1.5, -1.5, 1.5, -1.5])]
plan = corral.plan_transport(square, (22.0, 0.0, 1.0), radius=0.1, n_robots=8,
                             obstacles=posts, seed=0)
for key, value in plan.summary():
    print(f"{key:>15}: {value}")
print("validate:", plan.validate(samples=500).reason)
print("wrote", save(plot_plan(plan), args.out / "transport_slalom.png"))
print("wrote", animate_plan(plan, args.out / "transport_slalom.gif", frames=40))
