import os

os.environ.setdefault("MPLBACKEND", "Agg")

from hypothesis import settings  # noqa: E402

# CI runs the same examples every time (reproducible verdicts); set
# HYPOTHESIS_PROFILE=explore to search new random examples.
settings.register_profile("default", deadline=None, print_blob=True, derandomize=True)
settings.register_profile("explore", deadline=None, print_blob=True, derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "default"))


# ----------------------------------------------------------------------------- shared fixtures

import pytest  # noqa: E402
from helpers import SQUARE, make_ring  # noqa: E402


@pytest.fixture
def ring():
    """The ring factory: ``ring(n, R, center=(0, 0), phase=0)`` -> (n, 2)."""
    return make_ring


@pytest.fixture
def square():
    """The unit square [0, 1]^2, counter-clockwise: (4, 2), a fresh copy."""
    return SQUARE.copy()


@pytest.fixture(scope="session")
def catalogue():
    """corral's reference shapes by name (built once per test session)."""
    from corral import examples

    return examples.catalogue()
