"""Scalar validators: real numbers only (never booleans), messages that name the argument."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from corral import check_capture
from corral._checks import (
    MAX_RADIUS,
    as_bool,
    as_choice,
    as_int,
    as_nonnegative,
    as_positive,
    as_radius,
    as_rng,
    as_robots,
    freeze,
    is_number,
    plain_fields,
)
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
def test_check_capture_rejects_a_boolean_radius(radius, shown, square):
    robots = [[0.5, -0.2], [1.2, 0.5], [0.5, 1.2], [-0.2, 0.5]]
    with pytest.raises(InvalidParameterError, match=f"^radius must be a number >= 0, got {shown}$"):
        check_capture(square, robots, radius)


# ----------------------------------------------------------------------------- radius, robots


def test_as_radius_bounds():
    assert as_radius(0) == 0.0 and as_radius(MAX_RADIUS) == MAX_RADIUS
    with pytest.raises(InvalidParameterError, match=r"^radius must be <= 1e\+150 .* got 1e\+151$"):
        as_radius(1e151)
    with pytest.raises(InvalidParameterError, match="^r_robot must be a finite number >= 0, got -1$"):
        as_radius(-1, name="r_robot")


@pytest.mark.parametrize("robots, kw, match", [
    ([[0, 0], [1]], {}, r"^robots must be numbers of shape \(n, 2\)$"),
    ([[0, 0, 0]], {}, r"^robots must have shape \(n, 2\), got \(1, 3\)$"),
    ([[0, 0], [1, 1]], {"batch": True}, r"^robots must have shape \(k, n, 2\), got \(2, 2\)$"),
    ([[0, 0], [np.nan, 1]], {}, r"^robots: entry \(1,\) is not finite$"),
    ([[[0, 0]], [[1, np.inf]]], {"batch": True, "name": "cages"},
     r"^cages: entry \(1, 0\) is not finite$"),
])
def test_as_robots_rejects(robots, kw, match):
    with pytest.raises(InvalidParameterError, match=match):
        as_robots(robots, **kw)


def test_as_robots_accepts_and_converts():
    out = as_robots([[0, 1], [2, 3]])
    assert out.dtype == np.float64 and out.tolist() == [[0.0, 1.0], [2.0, 3.0]]
    assert as_robots(np.zeros((3, 4, 2)), batch=True).shape == (3, 4, 2)


# ----------------------------------------------------------------------------- options, rng


def test_as_choice():
    assert as_choice("grid", "method", ("auto", "grid")) == "grid"
    for bad, shown in (("fast", "'fast'"), (None, "None"), (1, "1"), ("Grid", "'Grid'")):
        with pytest.raises(InvalidParameterError,
                           match=f"^method must be one of 'auto', 'grid'; got {shown}$"):
            as_choice(bad, "method", ("auto", "grid"))


def test_as_rng_seeds_generators_and_fresh_entropy():
    g = np.random.default_rng(5)
    assert as_rng(g) is g  # a Generator is used as it is (its stream goes on)
    assert as_rng(7).random(3).tolist() == np.random.default_rng(7).random(3).tolist()
    assert as_rng(np.int64(7)).random() == np.random.default_rng(7).random()
    a, b = as_rng(None), as_rng(None)
    assert isinstance(a, np.random.Generator) and a is not b


@pytest.mark.parametrize("bad, shown", [(-1, "-1"), (True, "True"), (1.0, "1.0"), ("0", "'0'"),
                                        (np.random.RandomState(0), "RandomState.*")])
def test_as_rng_rejects(bad, shown):
    with pytest.raises(InvalidParameterError,
                       match=f"^seed must be a numpy Generator, an int >= 0 or None, got {shown}"):
        as_rng(bad, "seed")


# ----------------------------------------------------------------------------- results


def test_freeze_locks_arrays_also_inside_tuples_and_plain_fields_serialize():
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Result:
        points: np.ndarray
        pair: tuple
        count: np.int64
        label: str

        def __post_init__(self):
            freeze(self)

    inner = np.array([1.0, 2.0])
    r = Result(np.zeros((2, 2)), (inner, 3.0), np.int64(4), "ok")
    for arr in (r.points, inner):
        with pytest.raises(ValueError, match="read-only"):
            arr[0] = 1.0
    assert plain_fields(r) == {"points": [[0.0, 0.0], [0.0, 0.0]], "pair": [[1.0, 2.0], 3.0],
                               "count": 4, "label": "ok"}
    assert type(plain_fields(r)["count"]) is int
