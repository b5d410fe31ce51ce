"""
Judge a placement
=================

A ring of 8 point robots lets a 2 x 1 rectangle escape.

Run it with ``python examples/escape.py [--out DIR]``.
"""

import argparse
from pathlib import Path

import numpy as np

import corral
import corral.plot

ap = argparse.ArgumentParser()
ap.add_argument("--out", type=Path, default=Path("."))
args = ap.parse_args()

rect = [[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]
for n, R in ((12, 1.6), (8, 1.8)):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = R * np.c_[np.cos(a), np.sin(a)]
    v = corral.verify(rect, ring, 0.0)
    rule = corral.check_capture(rect, ring, 0.0)
    print(f"{n} robots on radius {R}: capture rule says {rule.reason}, verify says {v.status} "
          f"({v.slices} orientation slices)")
    if v.status == "escapes":
        ok = corral.check_path(rect, ring, 0.0, v.path)
        print(f"  escape path of {len(v.path)} poses re-checked: {bool(ok)}")
        print("  wrote", corral.plot.animate_escape(rect, ring, 0.0, v, args.out / "escape.gif",
                                                      frames=40))
