"""Scalar validators: real numbers only (never booleans), messages that name the argument."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from corral import check_capture
from corral._checks import as_bool, as_int, as_nonnegative, as_positive, is_number
from corral.errors import InvalidParameterError

VALIDATORS = [(as_positive, "> 0"), (as_nonnegative, ">= 0")]
NOT_NUMBERS = [
    (True, "True"),
    (False, "False"),
    (np.True_, "np.True_"),
    (np.bool_(False), "np.False_"),
    (np.array(True), r"array\(True\)"),
    (None, "None"),
    ("1.5", "'1.5'"),
    ("x", "'x'"),
    ("", "''"),
    ([1.0], r"\[1.0\]"),
    (np.array([1.0]), r"array\(\[1.\]\)"),
    (1 + 0j, r"\(1\+0j\)"),
    (object, "<class 'object'>"),
]


@pytest.mark.parametrize("check, what", VALIDATORS)
@pytest.mark.parametrize("value, shown", NOT_NUMBERS)
def test_non_numbers_are_rejected_naming_the_argument(check, what, value, shown):
    with pytest.raises(InvalidParameterError, match=rf"^radius must be a number {what}, got {shown}$"):
        check(value, "radius")


@pytest.mark.parametrize("check, what", VALIDATORS)
@pytest.mark.parametrize("value, shown", [(np.nan, "nan"), (np.inf, "inf"), (-np.inf, "-inf"),
                                          (-1, "-1"), (np.float32(-0.5), r"np.float32\(-0.5\)"),
                                          (-(10**400), "-1000.*")])
def test_bad_numbers_are_rejected_naming_the_argument(check, what, value, shown):
    with pytest.raises(InvalidParameterError, match=rf"^r must be a finite number {what}, got {shown}"):
        check(value, "r")


@pytest.mark.parametrize("value", [10**400, float("inf")])
def test_huge_numbers_are_not_finite(value):
    with pytest.raises(InvalidParameterError, match="must be a finite number > 0"):
        as_positive(value, "pixel_size")


def test_a_number_too_long_to_print_still_gives_a_message():
    with pytest.raises(InvalidParameterError, match=r"^n must be a finite number > 0, got <int>$"):
        as_positive(10**5000, "n")


@pytest.mark.parametrize("value, expected", [
    (2, 2.0), (0.25, 0.25), (np.float32(0.5), 0.5), (np.int64(3), 3.0), (np.uint8(7), 7.0),
    (np.array(1.5), 1.5), (np.array(4, dtype=np.int16), 4.0), (Fraction(1, 4), 0.25),
])
def test_real_numbers_are_accepted_as_floats(value, expected):
    for check in (as_positive, as_nonnegative):
        out = check(value, "x")
        assert type(out) is float and out == expected


def test_zero_is_nonnegative_not_positive():
    assert as_nonnegative(0, "radius") == 0.0
    assert as_nonnegative(-0.0, "radius") == 0.0
    with pytest.raises(InvalidParameterError, match="^pixel_size must be a finite number > 0, got 0$"):
        as_positive(0, "pixel_size")


@pytest.mark.parametrize("value, expected", [
    (1, True), (1.0, True), (np.float16(2), True), (np.array(2.0), True), (Fraction(1, 2), True),
    (True, False), (np.False_, False), (np.array(True), False), ("2", False), (None, False),
    (2j, False), (np.array([2.0]), False), (np.array("2"), False),
])
def test_is_number(value, expected):
    assert is_number(value) is expected


@pytest.mark.parametrize("value, kw, message", [
    (True, {"low": 0}, "index must be an int >= 0, got True"),
    (np.True_, {}, "index must be an int, got np.True_"),
    (1.0, {"low": 0}, r"index must be an int >= 0, got 1.0"),
    ("1", {}, "index must be an int, got '1'"),
    (None, {"high": 9}, "index must be an int <= 9, got None"),
    (-1, {"low": 0}, "index must be an int >= 0, got -1"),
    (8193, {"low": 4, "high": 8192}, r"index must be an int in \[4, 8192\], got 8193"),
    (3, {"low": 4, "high": 8192}, r"index must be an int in \[4, 8192\], got 3"),
])
def test_as_int_rejects(value, kw, message):
    with pytest.raises(InvalidParameterError, match=f"^{message}$"):
        as_int(value, "index", **kw)


@pytest.mark.parametrize("value", [0, 4, np.int8(4), np.uint64(8192)])
def test_as_int_accepts_integers(value):
    out = as_int(value, "resolution", low=0, high=8192)
    assert type(out) is int and out == int(value)


@pytest.mark.parametrize("value", [True, False, np.True_, np.False_])
def test_as_bool_accepts_booleans(value):
    out = as_bool(value, "flip_y")
    assert type(out) is bool and out == bool(value)


@pytest.mark.parametrize("value, shown", [(1, "1"), (0, "0"), ("yes", "'yes'"), ("False", "'False'"),
                                          (None, "None")])
def test_as_bool_rejects_everything_else(value, shown):
    with pytest.raises(InvalidParameterError, match=f"^flip_y must be True or False, got {shown}$"):
        as_bool(value, "flip_y")


@pytest.mark.parametrize("radius, shown", [(True, "True"), (np.True_, "np.True_"), (None, "None"),
                                           ("0.1", "'0.1'")])
def test_check_capture_rejects_a_boolean_radius(radius, shown):
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    robots = [[0.5, -0.2], [1.2, 0.5], [0.5, 1.2], [-0.2, 0.5]]
    with pytest.raises(InvalidParameterError, match=f"^radius must be a number >= 0, got {shown}$"):
        check_capture(square, robots, radius)
