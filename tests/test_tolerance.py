import pytest

from corral import InvalidParameterError, Tolerance
from corral.tolerance import as_tolerance


def test_strict_is_conservative_contact_is_tolerant():
    t = Tolerance(rel=1e-6)
    assert t.less(1.0 - 2e-6, 1.0, scale=1.0)
    assert not t.less(1.0 - 5e-7, 1.0, scale=1.0)
    assert t.at_least(1.0 - 5e-7, 1.0, scale=1.0)
    assert not t.at_least(1.0 - 2e-6, 1.0, scale=1.0)


def test_margin_scales():
    t = Tolerance(rel=1e-9, abs=1e-12)
    assert t.margin(1000.0) == pytest.approx(1e-6)
    assert t.margin(1e-6) == pytest.approx(1e-12)


@pytest.mark.parametrize("field", ["rel", "abs", "angle", "collinear"])
def test_negative_rejected(field):
    with pytest.raises(InvalidParameterError, match=f"tolerance.{field}"):
        Tolerance(**{field: -1.0})


def test_as_tolerance():
    assert as_tolerance(None) == Tolerance()
    assert as_tolerance(1e-6).rel == 1e-6
    with pytest.raises(InvalidParameterError, match="Tolerance or a float"):
        as_tolerance("x")
