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
