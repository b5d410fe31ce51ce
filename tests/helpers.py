"""Small shared pieces of the tests (the fixtures in conftest.py wrap them).

Plain functions and constants, so that module-level parametrizations and
hypothesis tests can use them too: ``from helpers import SQUARE, make_ring``.
"""

import numpy as np

#: The unit square [0, 1]^2, counter-clockwise (read-only: copy before changing).
SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
SQUARE.setflags(write=False)


def make_ring(n: int, R: float, center=(0.0, 0.0), phase: float = 0.0) -> np.ndarray:
    """``n`` points equally spaced on the circle of radius ``R`` about ``center``,
    counter-clockwise from angle ``phase``: (n, 2)."""
    a = phase + 2 * np.pi * np.arange(n) / n
    return np.c_[center[0] + R * np.cos(a), center[1] + R * np.sin(a)]


def random_star(n: int, seed: int = 0, amplitude: float = 0.05, holes=()) -> dict:
    """A star-shaped polygon of ``n`` vertices at equal angles, radius
    ``1 +- amplitude`` (uniform, seeded), as a shape dict with ``holes``."""
    rng = np.random.default_rng(seed)
    t = 2 * np.pi * np.arange(n) / n
    rho = 1 + amplitude * rng.uniform(-1, 1, n)
    return {"exterior": np.c_[rho * np.cos(t), rho * np.sin(t)], "holes": list(holes)}


def disc_mask(size: int, radius: float, hole: float = 0.0) -> np.ndarray:
    """A boolean image of a disc (and a round hole of radius ``hole``) about its centre."""
    yy, xx = np.mgrid[:size, :size]
    d2 = (xx - (size - 1) / 2) ** 2 + (yy - (size - 1) / 2) ** 2
    return (d2 < radius ** 2) & (d2 >= hole ** 2)
