"""Readers: every polygon lies inside the exact object; bad input gives clear errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from corral.errors import InvalidParameterError, InvalidShapeError
from corral.readers import from_curve, from_implicit, read_image, read_shape, read_svg
from corral.shapes import Shape


def dense_region(rings):
    """Even-odd region of densely sampled exact rings."""
    region = None
    for r in rings:
        p = shapely.Polygon(r)
        region = p if region is None else region.symmetric_difference(p)
    return region


def assert_inner(shape: Shape, exact, eps: float):
    """shape is strictly inside ``exact`` (its boundary keeps a positive gap) and
    no looser than the flattening allows (the Hausdorff gap is below ~3 eps)."""
    assert exact.covers(shape.geometry)
    if eps > 0:
        assert shapely.distance(shape.geometry.boundary, exact.boundary) > 0
        assert shapely.hausdorff_distance(shape.geometry.boundary, exact.boundary) < 3 * eps


# ----------------------------------------------------------------------------- SVG

BLOB = "M 0 0 C 30 -20 60 20 90 0 Q 110 40 90 80 A 45 40 0 0 1 0 80 Z"


def exact_blob():
    """The blob sampled independently of corral's flattening (numpy formulas)."""
    t = np.linspace(0, 1, 4001)[:, None]
    p0, p1, p2, p3 = map(np.array, ([0, 0], [30, -20], [60, 20], [90, 0]))
    cubic = (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t**2 * p2 + t**3 * p3
    q0, q1, q2 = map(np.array, ([90, 0], [110, 40], [90, 80]))
    quad = (1 - t) ** 2 * q0 + 2 * (1 - t) * t * q1 + t**2 * q2
    # arc from (90, 80) to (0, 80), rx=45, ry=40, sweep flag 1: centre (45, 80), bulging to +y
    a = np.linspace(0, np.pi, 4001)
    arc = np.c_[45 + 45 * np.cos(a), 80 + 40 * np.sin(a)]
    return np.concatenate([cubic, quad[1:], arc[1:]])


def test_svg_path_curves_inside_exact_blob():
    s = read_svg(BLOB, tolerance=0.05, flip_y=False)
    exact = shapely.Polygon(exact_blob())
    assert_inner(s, exact, 0.05)
    assert s.area > 0.99 * exact.area


@pytest.mark.parametrize("tol", [1.0, 0.1, 0.01])
def test_svg_circle_with_group_transform(tol):
    svg = ('<svg xmlns="http://www.w3.org/2000/svg"><g transform="translate(100, 50) scale(2)">'
           '<circle id="c" cx="5" cy="5" r="10"/></g></svg>')
    s = read_svg(svg, path_id="c", tolerance=tol, flip_y=False)
    r = np.hypot(s.exterior[:, 0] - 110, s.exterior[:, 1] - 60)
    assert r.max() <= 20 - 0.99 * tol  # every vertex at least eps inside the radius-20 disc
    assert s.area > np.pi * (20 - 3 * tol) ** 2


def test_svg_rotated_ellipse_inside():
    svg = ('<svg><ellipse cx="0" cy="0" rx="3" ry="1" transform="rotate(30)"/></svg>')
    s = read_svg(svg, tolerance=1e-3, flip_y=False)
    c, sn = np.cos(np.radians(-30)), np.sin(np.radians(-30))
    x = c * s.exterior[:, 0] - sn * s.exterior[:, 1]
    y = sn * s.exterior[:, 0] + c * s.exterior[:, 1]
    assert ((x / 3) ** 2 + y**2).max() < 1.0
    assert s.area > 0.995 * 3 * np.pi


def test_svg_file_choice_by_id_and_index_and_holes(tmp_path):
    f = tmp_path / "two.svg"
    f.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg">'
        '<rect id="r" x="0" y="0" width="4" height="2"/>'
        '<path id="ring" d="M 0 0 L 10 0 L 10 10 L 0 10 Z M 2 2 L 2 8 L 8 8 L 8 2 Z"/>'
        "</svg>"
    )
    assert read_svg(f, index=0).area == 8.0
    ring = read_svg(f, path_id="ring")
    assert len(ring.holes) == 1 and ring.area == 64.0
    assert read_shape(f, path_id="ring").area == 64.0
    with pytest.raises(InvalidShapeError, match="no shape with id 'nope'"):
        read_svg(f, path_id="nope")
    with pytest.raises(InvalidShapeError, match="shape index 5 out of range, it has 2"):
        read_svg(f, index=5)


def test_svg_flip_y_keeps_orientation():
    s = read_svg("M 0 0 L 4 0 L 4 3 Z")
    assert s.bounds == (0.0, -3.0, 4.0, 0.0)


def test_svg_open_path_is_an_error():
    with pytest.raises(InvalidShapeError, match="sub-path 0 is open"):
        read_svg("M 0 0 L 10 0 L 10 10")


def test_svg_self_intersecting_path_is_an_error():
    with pytest.raises(InvalidShapeError, match="intersects itself"):
        read_svg("M 0 0 L 10 10 L 10 0 L 0 10 Z")


def test_svg_bad_tolerance():
    with pytest.raises(InvalidParameterError, match="tolerance must be a finite number > 0"):
        read_svg(BLOB, tolerance=-1)


# ----------------------------------------------------------------------------- images


def test_image_rectangle_exact_area_and_pixel_size():
    img = np.zeros((10, 12), dtype=bool)
    img[2:5, 3:9] = True
    s = read_image(img, pixel_size=0.25)
    assert s.area == 18 * 0.0625
    assert s.bounds == (0.75, 1.25, 2.25, 2.0)
    assert len(s.exterior) == 4


def test_image_hole_and_component_choice():
    img = np.zeros((12, 12), dtype=bool)
    img[1:6, 1:6] = True
    img[3, 3] = False  # a one-pixel hole
    img[8:11, 8:10] = True  # a smaller second component
    s = read_image(img)
    assert len(s.holes) == 1 and s.area == 24.0
    assert read_image(img, component=1).area == 6.0
    with pytest.raises(InvalidParameterError, match="component must be 'largest' or an index"):
        read_image(img, component=2)


def test_image_diagonal_pinch_is_resolved():
    img = np.zeros((5, 5), dtype=bool)
    img[1, 1:4] = img[1:4, 1] = True
    img[2, 3] = img[3, 2] = True  # a ring around (2, 2) pinched at the corner of (2, 3), (3, 2)
    s = read_image(img)
    assert shapely.is_valid(s.geometry) and not s.holes
    assert s.area == 6.0  # one pixel of the pinch dropped: a 4-connected set, simple outline
    assert pixel_union(img).covers(s.geometry)


def pixel_union(mask):
    boxes = [shapely.box(j, mask.shape[0] - 1 - i, j + 1, mask.shape[0] - i)
             for i, j in zip(*np.nonzero(mask))]
    return shapely.union_all(boxes)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.booleans(), min_size=49, max_size=49))
def test_image_outline_is_inside_foreground_pixels(bits):
    mask = np.array(bits).reshape(7, 7)
    if not mask.any():
        with pytest.raises(InvalidShapeError, match="no foreground"):
            read_image(mask)
        return
    s = read_image(mask)
    union = pixel_union(mask)
    assert union.covers(s.geometry)
    # a 4-connected component (after pinch removal) of the pixels: area is an integer
    assert s.area == round(s.area) and s.area >= 1
    lab, n = ndimage.label(mask)
    assert s.area <= np.bincount(lab.ravel())[1:].max()


def test_png_roundtrip_dark_on_light(tmp_path):
    from PIL import Image

    arr = np.full((20, 30), 255, dtype=np.uint8)
    arr[5:15, 4:24] = 0
    f = tmp_path / "obj.png"
    Image.fromarray(arr).save(f)
    s = read_shape(f, pixel_size=0.1)
    assert abs(s.area - 200 * 0.01) < 1e-12
    assert read_image(f, foreground="light").area == pytest.approx(600 - 200)


def test_rgba_opaque_foreground():
    arr = np.zeros((8, 8, 4), dtype=np.uint8)
    arr[2:6, 2:5, 3] = 255
    assert read_image(arr, foreground="opaque").area == 12.0


def test_image_errors(tmp_path):
    with pytest.raises(InvalidShapeError, match="image is empty"):
        read_image(np.zeros((0, 5)))
    with pytest.raises(InvalidShapeError, match="no foreground pixels"):
        read_image(np.zeros((5, 5), dtype=bool))
    with pytest.raises(InvalidShapeError, match="no foreground pixels"):
        read_image(np.full((5, 5), 7.0))
    with pytest.raises(InvalidParameterError, match="foreground must be one of"):
        read_image(np.eye(5), foreground="purple")
    with pytest.raises(InvalidParameterError, match="pixel_size must be a finite number > 0"):
        read_image(np.eye(5, dtype=bool), pixel_size=0)
    with pytest.raises(InvalidShapeError, match="does not exist"):
        read_image(tmp_path / "missing.png")
    bad = tmp_path / "bad.png"
    bad.write_bytes(b"not a png")
    with pytest.raises(InvalidShapeError, match="could not be read"):
        read_image(bad)


# ----------------------------------------------------------------------------- curves


def test_curve_circle_inside_and_close():
    eps = 1e-3
    s = from_curve(lambda t: np.c_[np.cos(t), np.sin(t)], tolerance=eps, second_derivative=1.0,
                   t_range=(0, 2 * np.pi))
    r = np.hypot(*s.exterior.T)
    assert r.max() <= 1 - 0.99 * eps
    assert s.area > np.pi * (1 - 3 * eps) ** 2


def test_curve_nonconvex_limacon_inside_exact():
    def gamma(t):
        r = 1 + 0.7 * np.cos(t)
        return np.stack([r * np.cos(t), r * np.sin(t)], axis=-1)

    # |gamma'| <= 1.7 + 0.7 = 2.4 for this limacon
    s = from_curve(gamma, tolerance=2e-3, lipschitz=2.4, t_range=(0, 2 * np.pi))
    exact = shapely.Polygon(gamma(np.linspace(0, 2 * np.pi, 20001)))
    assert_inner(s, exact, 2e-3 * 0.999)


def test_curve_scalar_callable():
    s = from_curve(lambda t: (2 * np.cos(t), np.sin(t)), tolerance=1e-2, lipschitz=2.0,
                   t_range=(0, 2 * np.pi))
    assert ((s.exterior[:, 0] / 2) ** 2 + s.exterior[:, 1] ** 2).max() < 1


def test_curve_errors():
    circle = lambda t: np.c_[np.cos(t), np.sin(t)]  # noqa: E731
    with pytest.raises(InvalidParameterError, match="needs a bound"):
        from_curve(circle, tolerance=1e-3, t_range=(0, 2 * np.pi))
    with pytest.raises(InvalidParameterError, match="non-finite point"):
        from_curve(lambda t: np.c_[np.cos(t), np.sqrt(np.sin(t) - 2)], tolerance=1e-2,
                   lipschitz=1.0, t_range=(0, 2 * np.pi))
    with pytest.raises(InvalidShapeError, match="not closed"):
        from_curve(circle, tolerance=1e-3, lipschitz=1.0, t_range=(0, np.pi))
    eight = lambda t: np.c_[np.sin(t), np.sin(t) * np.cos(t)]  # noqa: E731
    with pytest.raises(InvalidShapeError, match="intersects itself"):
        from_curve(eight, tolerance=1e-3, lipschitz=2.0, t_range=(0, 2 * np.pi))
    with pytest.raises(InvalidParameterError, match="t_range must be finite"):
        from_curve(circle, tolerance=1e-3, lipschitz=1.0, t_range=(1, 0))


# ----------------------------------------------------------------------------- implicit


@pytest.mark.parametrize("lip", [None, 2.0])
def test_implicit_disc_inside(lip):
    # f = sqrt(x^2 + y^2) - 1 has |grad f| = 1 <= lip
    s = from_implicit(lambda x, y: np.hypot(x, y) - 1, (-1.5, -1.5, 1.5, 1.5), 120, lipschitz=lip)
    assert np.hypot(*s.exterior.T).max() <= 1.0
    assert s.area > 0.85 * np.pi


def test_implicit_annulus_has_hole_certified():
    s = from_implicit(lambda x, y: np.abs(np.hypot(x, y) - 1) - 0.3, (-2, -2, 2, 2), 100,
                      lipschitz=1.0)
    assert len(s.holes) == 1
    assert shapely.Point(0, 0).buffer(1.3, 256).covers(s.geometry)
    assert not shapely.Point(0, 0).buffer(0.7, 256).intersects(shapely.Polygon(s.holes[0]).exterior)


def test_implicit_errors():
    with pytest.raises(InvalidShapeError, match="touches the box"):
        from_implicit(lambda x, y: x**2 + y**2 - 4, (-1, -1, 3, 3), 50)
    with pytest.raises(InvalidShapeError, match="empty on the grid"):
        from_implicit(lambda x, y: x**2 + y**2 + 1, (-1, -1, 1, 1), 50)
    with pytest.raises(InvalidParameterError, match="non-finite value"):
        from_implicit(lambda x, y: np.log(x), (-1, -1, 1, 1), 20)
    with pytest.raises(InvalidParameterError, match="box must be finite"):
        from_implicit(lambda x, y: x, (1, 1, 0, 0), 20)


# ----------------------------------------------------------------------------- dispatch


def test_read_shape_polygon_formats(tmp_path):
    sq = [[0, 0], [2, 0], [2, 2], [0, 2]]
    hole = [[0.5, 0.5], [1, 0.5], [1, 1], [0.5, 1]]
    (tmp_path / "a.json").write_text(json.dumps(sq))
    (tmp_path / "b.json").write_text(json.dumps({"exterior": sq, "holes": [hole]}))
    (tmp_path / "c.wkt").write_text(shapely.Polygon(sq, [hole]).wkt)
    geom = shapely.geometry.mapping(shapely.Polygon(sq, [hole]))
    (tmp_path / "d.geojson").write_text(json.dumps({"type": "Feature", "geometry": geom,
                                                     "properties": {}}))
    (tmp_path / "e.geojson").write_text(json.dumps(
        {"type": "FeatureCollection",
         "features": [{"type": "Feature", "geometry": geom, "properties": {}}]}))
    (tmp_path / "f.geojson").write_text(json.dumps(geom))
    assert read_shape(tmp_path / "a.json").area == 4.0
    for name in ("b.json", "c.wkt", "d.geojson", "e.geojson", "f.geojson"):
        s = read_shape(tmp_path / name)
        assert s.area == 3.75 and len(s.holes) == 1, name


def test_read_shape_errors(tmp_path):
    with pytest.raises(InvalidShapeError, match="suffix '.txt' not one of"):
        read_shape(tmp_path / "x.txt")
    with pytest.raises(InvalidShapeError, match="does not exist"):
        read_shape(tmp_path / "x.json")
    (tmp_path / "bad.wkt").write_text("POLYGON ((0 0, 1")
    with pytest.raises(InvalidShapeError, match="bad WKT"):
        read_shape(tmp_path / "bad.wkt")
    (tmp_path / "two.geojson").write_text(json.dumps({"type": "FeatureCollection", "features": []}))
    with pytest.raises(InvalidShapeError, match="exactly one polygon, it has 0"):
        read_shape(tmp_path / "two.geojson")
    (tmp_path / "pt.geojson").write_text(json.dumps({"type": "Point", "coordinates": [0, 0]}))
    with pytest.raises(InvalidShapeError, match="expected a Polygon geometry, got Point"):
        read_shape(tmp_path / "pt.geojson")
    (tmp_path / "ok.json").write_text("[[0, 0], [1, 0], [0, 1]]")
    with pytest.raises(InvalidParameterError, match=r"option\(s\) \['pixel_size'\] do not apply"):
        read_shape(tmp_path / "ok.json", pixel_size=2.0)
    (tmp_path / "bow.json").write_text("[[0, 0], [1, 1], [1, 0], [0, 1]]")
    with pytest.raises(InvalidShapeError, match="self-intersects"):
        read_shape(tmp_path / "bow.json")
