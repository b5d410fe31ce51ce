import numpy as np
import pytest
import shapely

import corral
from corral import InvalidParameterError, InvalidShapeError, as_pose, as_shape, transform_points
from corral.shapes import signed_area
from helpers import SQUARE


def test_normalizes_to_ccw_float_and_drops_closing_vertex():
    s = as_shape([[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]])
    assert s.exterior.dtype == np.float64
    assert s.exterior.shape == (4, 2)
    assert signed_area(s.exterior) == pytest.approx(1.0)
    assert not s.exterior.flags.writeable


def test_consecutive_duplicates_dropped():
    s = as_shape([[0, 0], [1, 0], [1, 0], [1, 1], [0, 1], [0, 1]])
    assert len(s.exterior) == 4


def test_holes_are_clockwise_and_area_subtracts():
    hole = [[0.25, 0.25], [0.75, 0.25], [0.75, 0.75], [0.25, 0.75]]  # CCW given
    s = as_shape({"exterior": SQUARE, "holes": [hole]})
    assert signed_area(s.holes[0]) == pytest.approx(-0.25)
    assert s.area == pytest.approx(0.75)
    assert not s.is_convex


def test_accepts_shapely_polygon_with_holes():
    p = shapely.Polygon(SQUARE, [[[0.2, 0.2], [0.4, 0.2], [0.4, 0.4]]])
    s = as_shape(p)
    assert s.area == pytest.approx(p.area)
    assert len(s.holes) == 1


@pytest.mark.parametrize(
    "bad, match",
    [
        ([[0, 0], [1, 0], [np.nan, 1]], "row 2 is NaN"),
        ([[0, 0], [np.inf, 0], [1, 1]], "row 1 is infinite"),
        ([[0, 0], [1, 0], [0, 0]], "2 distinct vertices, need >= 3"),
        ([[0, 0], [1, 1], [2, 2]], "zero area"),
        ([[0, 0], [1, 1], [0, 1], [1, 0]], r"self-intersects near \(0\.5, 0\.5\)"),
        ([1, 2, 3], r"shape \(n, 2\)"),
        ("abc", "numbers of shape"),
        ([], "0 distinct vertices"),
    ],
)
def test_bad_inputs_have_clear_messages(bad, match):
    with pytest.raises(InvalidShapeError, match=match):
        as_shape(bad)


def test_invalid_shape_error_is_value_error():
    with pytest.raises(ValueError):
        as_shape([[0, 0], [1, 1], [2, 2]])


def test_hole_outside_and_nested_holes_rejected():
    far = [[5, 5], [6, 5], [6, 6]]
    with pytest.raises(InvalidShapeError, match="hole 0 lies outside"):
        as_shape({"exterior": SQUARE, "holes": [far]})
    big = [[0.1, 0.1], [0.9, 0.1], [0.9, 0.9], [0.1, 0.9]]
    small = [[0.3, 0.3], [0.6, 0.3], [0.6, 0.6]]
    with pytest.raises(InvalidShapeError, match="hole 1 lies inside hole 0"):
        as_shape({"exterior": SQUARE, "holes": [big, small]})


def test_hole_crossing_exterior_rejected():
    hole = [[0.5, 0.5], [1.5, 0.5], [1.5, 0.7]]
    with pytest.raises(InvalidShapeError, match="self-intersects"):
        as_shape({"exterior": SQUARE, "holes": [hole]})


def test_multipolygon_rejected():
    mp = shapely.MultiPolygon([shapely.box(0, 0, 1, 1), shapely.box(2, 2, 3, 3)])
    with pytest.raises(InvalidShapeError, match="MultiPolygon of 2 parts"):
        as_shape(mp)


def test_pose_applies_rotation_then_translation():
    p = np.array([[1.0, 0.0], [0.0, 2.0]])
    w = transform_points(p, (1.0, -1.0, np.pi / 2))
    np.testing.assert_allclose(w, [[1.0, 0.0], [-1.0, -1.0]], atol=1e-12)
    many = transform_points(p, np.array([[0, 0, 0], [1.0, -1.0, np.pi / 2]]))
    assert many.shape == (2, 2, 2)
    np.testing.assert_allclose(many[1], w, atol=1e-12)


def test_moved_shape_keeps_area():
    s = as_shape(SQUARE).moved((3.0, 4.0, 0.7))
    assert s.area == pytest.approx(1.0)


@pytest.mark.parametrize("bad", [(1, 2), (1, 2, np.nan), "xyz"])
def test_bad_pose(bad):
    with pytest.raises(InvalidParameterError, match="pose"):
        as_pose(bad)


def test_to_dict_round_trip():
    s = as_shape({"exterior": SQUARE, "holes": [[[0.2, 0.2], [0.4, 0.2], [0.4, 0.4]]]})
    t = as_shape(s.to_dict())
    np.testing.assert_array_equal(s.exterior, t.exterior)
    np.testing.assert_array_equal(s.holes[0], t.holes[0])


def test_point_sets_need_no_simplicity():
    pts = corral.as_points([[0, 0], [1, 1], [0, 1], [1, 0]])  # a bow-tie order
    assert pts.shape == (4, 2)
    with pytest.raises(InvalidShapeError, match="empty"):
        corral.as_points(np.zeros((0, 2)))
