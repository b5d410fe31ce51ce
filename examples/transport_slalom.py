"""
Carry a square through a slalom of obstacles inside a moving cage
=================================================================

Run it with ``python examples/transport_slalom.py [--out DIR]``.
"""

import argparse
from pathlib import Path

import corral
import corral.plot

ap = argparse.ArgumentParser()
ap.add_argument("--out", type=Path, default=Path("."))
args = ap.parse_args()

square = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
posts = [[[x, y - 0.5], [x + 0.6, y - 0.5], [x + 0.6, y + 0.5], [x, y + 0.5]]
         for x, y in zip([5, 9, 13, 17], [1.5, -1.5, 1.5, -1.5])]
cage = corral.best_cage(square, 0.1, n=8)  # 8 robots, the largest smallest ICD
plan = corral.plan_transport(square, (22.0, 0.0, 1.0), radius=0.1, discs=cage, obstacles=posts)
print(f"plan: {plan.reason} ({plan.detail})")
print(f"  {len(plan.disc_radii)} robots of radius {plan.radius:g}, {plan.steps} ICD sets, "
      f"path length {plan.path_length:.4g}, duration {plan.duration:.4g}, "
      f"smallest ICD {plan.min_disc_radius:.4g}")
print("validate:", plan.validate(samples=500).reason)
print("wrote", corral.plot.save(corral.plot.plot_plan(plan), args.out / "transport_slalom.png"))
print("wrote", corral.plot.animate_plan(plan, args.out / "transport_slalom.gif", frames=40))
