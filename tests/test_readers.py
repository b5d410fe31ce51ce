"""Readers: every polygon lies inside the exact object; bad input gives clear errors."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import ndimage

from corral.errors import InvalidParameterError, InvalidShapeError
from corral.readers import (
    DEFAULT_RELATIVE_DEVIATION,
    flatten_bezier,
    from_curve,
    from_implicit,
    from_rings,
    read_image,
    read_shape,
    read_svg,
)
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
    s = read_svg(BLOB, max_deviation=0.05, flip_y=False)
    exact = shapely.Polygon(exact_blob())
    assert_inner(s, exact, 0.05)
    assert s.area > 0.99 * exact.area


@pytest.mark.parametrize("tol", [1.0, 0.1, 0.01])
def test_svg_circle_with_group_transform(tol):
    svg = ('<svg xmlns="http://www.w3.org/2000/svg"><g transform="translate(100, 50) scale(2)">'
           '<circle id="c" cx="5" cy="5" r="10"/></g></svg>')
    s = read_svg(svg, path_id="c", max_deviation=tol, flip_y=False)
    r = np.hypot(s.exterior[:, 0] - 110, s.exterior[:, 1] - 60)
    assert r.max() <= 20 - 0.99 * tol  # every vertex at least eps inside the radius-20 disc
    assert s.area > np.pi * (20 - 3 * tol) ** 2


def test_svg_rotated_ellipse_inside():
    svg = ('<svg><ellipse cx="0" cy="0" rx="3" ry="1" transform="rotate(30)"/></svg>')
    s = read_svg(svg, max_deviation=1e-3, flip_y=False)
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


def test_svg_path_data_is_mirrored_below_its_bounding_box_top():
    # picture points (0, 0), (4, 0), (4, 3): y = H - v with H = 3, the largest v
    s = read_svg("M 0 0 L 4 0 L 4 3 Z")
    assert s.bounds == (0.0, 0.0, 4.0, 3.0)
    assert sorted(map(tuple, s.exterior.tolist())) == [(0.0, 3.0), (4.0, 0.0), (4.0, 3.0)]
    raw = read_svg("M 0 0 L 4 0 L 4 3 Z", flip_y=False)
    assert sorted(map(tuple, raw.exterior.tolist())) == [(0.0, 0.0), (4.0, 0.0), (4.0, 3.0)]


def test_svg_open_path_is_an_error():
    with pytest.raises(InvalidShapeError, match="sub-path 0 is open"):
        read_svg("M 0 0 L 10 0 L 10 10")
    with pytest.raises(InvalidShapeError, match=r"sub-path 0 is open \(ends 1e-07 from its start\)"):
        read_svg("M 0 0 L 10 0 L 10 10 L 0 0.0000001")


def test_svg_path_back_at_its_start_needs_no_z():
    """Ending on its start (to rounding, 1e-9 of the extent) is a closed ring."""
    assert read_svg("M 0 0 L 10 0 L 10 10 L 0 0", flip_y=False).area == 50.0
    assert read_svg("M 0 0 L 10 0 L 10 10 L 0 0.000000001", flip_y=False).area == pytest.approx(50)


def test_svg_self_intersecting_path_is_an_error():
    with pytest.raises(InvalidShapeError, match="intersects itself"):
        read_svg("M 0 0 L 10 10 L 10 0 L 0 10 Z")


def test_svg_bad_max_deviation():
    with pytest.raises(InvalidParameterError, match="max_deviation must be a finite number > 0"):
        read_svg(BLOB, max_deviation=-1)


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
    s = from_curve(lambda t: np.c_[np.cos(t), np.sin(t)], max_deviation=eps, second_derivative=1.0,
                   t_range=(0, 2 * np.pi))
    r = np.hypot(*s.exterior.T)
    assert r.max() <= 1 - 0.99 * eps
    assert s.area > np.pi * (1 - 3 * eps) ** 2


def test_curve_nonconvex_limacon_inside_exact():
    def gamma(t):
        r = 1 + 0.7 * np.cos(t)
        return np.stack([r * np.cos(t), r * np.sin(t)], axis=-1)

    # |gamma'| <= 1.7 + 0.7 = 2.4 for this limacon
    s = from_curve(gamma, max_deviation=2e-3, lipschitz=2.4, t_range=(0, 2 * np.pi))
    exact = shapely.Polygon(gamma(np.linspace(0, 2 * np.pi, 20001)))
    assert_inner(s, exact, 2e-3 * 0.999)


def test_curve_scalar_callable():
    s = from_curve(lambda t: (2 * np.cos(t), np.sin(t)), max_deviation=1e-2, lipschitz=2.0,
                   t_range=(0, 2 * np.pi))
    assert ((s.exterior[:, 0] / 2) ** 2 + s.exterior[:, 1] ** 2).max() < 1


def test_curve_errors():
    circle = lambda t: np.c_[np.cos(t), np.sin(t)]  # noqa: E731
    with pytest.raises(InvalidParameterError, match="needs a bound"):
        from_curve(circle, max_deviation=1e-3, t_range=(0, 2 * np.pi))
    with pytest.raises(InvalidParameterError, match="non-finite point"):
        from_curve(lambda t: np.c_[np.cos(t), np.sqrt(np.sin(t) - 2)], max_deviation=1e-2,
                   lipschitz=1.0, t_range=(0, 2 * np.pi))
    with pytest.raises(InvalidShapeError, match="not closed"):
        from_curve(circle, max_deviation=1e-3, lipschitz=1.0, t_range=(0, np.pi))
    eight = lambda t: np.c_[np.sin(t), np.sin(t) * np.cos(t)]  # noqa: E731
    with pytest.raises(InvalidShapeError, match="intersects itself"):
        from_curve(eight, max_deviation=1e-3, lipschitz=2.0, t_range=(0, 2 * np.pi))
    with pytest.raises(InvalidParameterError, match="t_range must be finite"):
        from_curve(circle, max_deviation=1e-3, lipschitz=1.0, t_range=(1, 0))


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


# ----------------------------------------------------------------------------- transparency


def save_png(path, arr, mode=None):
    from PIL import Image

    Image.fromarray(arr, mode).save(path) if mode else Image.fromarray(arr).save(path)
    return path


def rgba_card(under: str) -> np.ndarray:
    """A 20 x 30 RGBA picture: an opaque grey bar (rows 2-7, columns 4-23) with a dark
    2 x 4 patch, on a transparent background whose colour is ``under``."""
    arr = np.zeros((20, 30, 4), dtype=np.uint8)
    if under == "white":
        arr[..., :3] = 255
    elif under == "noise":
        arr[..., :3] = np.random.default_rng(7).integers(0, 256, (20, 30, 3))
    elif under == "grey":  # the bar's own colour
        arr[..., :3] = 200
    arr[2:8, 4:24] = (200, 200, 200, 255)
    arr[3:5, 5:9, :3] = 10
    return arr


@pytest.mark.parametrize("under", ["black", "white", "noise", "grey"])
def test_transparent_background_png_gives_the_opaque_object(tmp_path, under):
    f = save_png(tmp_path / f"{under}.png", rgba_card(under), "RGBA")
    s = read_image(f)  # foreground="auto"
    assert s.area == 120.0 and not s.holes
    assert s.bounds == (4.0, 12.0, 24.0, 18.0)  # rows 2-7 of 20, y up
    assert read_shape(f, pixel_size=0.5).area == 30.0
    # dark and light look at the opaque pixels only
    assert read_image(f, foreground="dark").bounds == (5.0, 15.0, 9.0, 17.0)
    light = read_image(f, foreground="light")
    assert light.area == 112.0 and len(light.holes) == 1
    assert read_image(f, foreground="opaque").area == 120.0


def test_grey_alpha_png_and_float_and_16_bit_alpha(tmp_path):
    la = np.zeros((10, 10, 2), dtype=np.uint8)
    la[2:4, 2:6] = (255, 255)
    assert read_image(save_png(tmp_path / "la.png", la, "LA")).bounds == (2.0, 6.0, 6.0, 8.0)
    rgba = np.zeros((6, 6, 4))
    rgba[1:3, 1:4, 3] = 0.5  # float alpha in [0, 1]: 0.5 is opaque
    rgba[4, 4, 3] = 0.49  # not opaque
    assert read_image(rgba).area == 6.0
    wide = np.zeros((6, 6, 4), dtype=np.uint16)
    wide[..., 3] = 32767  # just under half of 65535: transparent
    wide[1:3, 1:3, 3] = 32768
    assert read_image(wide).area == 4.0


def test_palette_transparency_is_the_alpha_channel(tmp_path):
    from PIL import Image

    im = Image.new("P", (10, 10), 0)
    im.putpalette([255, 255, 255, 0, 0, 0] + [0] * 762)
    im.paste(1, (2, 2, 6, 4))  # black 4 x 2 block, columns 2-5, rows 2-3
    im.save(tmp_path / "p.gif", transparency=0)  # the white background is transparent
    assert read_image(tmp_path / "p.gif").bounds == (2.0, 6.0, 6.0, 8.0)
    im.save(tmp_path / "q.png", transparency=1)  # now the block is the transparent part
    q = read_image(tmp_path / "q.png")
    assert q.area == 92.0 and len(q.holes) == 1


def test_constant_alpha_falls_back_to_brightness(tmp_path):
    arr = np.full((12, 12, 4), 255, dtype=np.uint8)  # opaque white
    arr[3:6, 2:9, :3] = 0
    f = save_png(tmp_path / "opaque.png", arr, "RGBA")
    assert read_image(f).area == 21.0
    arr[..., 3] = 0  # uniformly transparent: alpha says nothing either
    assert read_image(arr).area == 21.0


def test_one_bit_png_is_read_as_grey_levels(tmp_path):
    bits = np.ones((10, 10), dtype=bool)  # white page
    bits[2:4, 2:6] = False  # black block
    f = save_png(tmp_path / "bits.png", bits)
    assert read_image(f).bounds == (2.0, 6.0, 6.0, 8.0)
    assert read_image(f, foreground="light").area == 92.0


def test_opaque_needs_an_alpha_channel_and_channel_counts():
    with pytest.raises(InvalidParameterError, match="'opaque' needs an image with an alpha channel"):
        read_image(np.eye(4), foreground="opaque")
    grey = np.zeros((5, 5, 1))
    grey[1:3, 1:4] = 1.0
    assert read_image(grey).area == 6.0
    for shape in ((5, 5, 5), (5, 5, 2, 2)):
        with pytest.raises(InvalidShapeError, match=r"c = 1, 2, 3 or 4 channels, got shape \(5, 5,"):
            read_image(np.ones(shape))


# ----------------------------------------------------------------------------- orientation

DRAWING = {"rect": (4, 2, 20, 6), "size": (30, 20)}  # x, y, w, h of the rect; picture w, h


def drawing_png(tmp_path, scale=1):
    (x, y, w, h), (W, H) = DRAWING["rect"], DRAWING["size"]
    arr = np.full((H * scale, W * scale), 255, dtype=np.uint8)
    arr[y * scale:(y + h) * scale, x * scale:(x + w) * scale] = 0
    return save_png(tmp_path / f"drawing{scale}.png", arr)


@pytest.mark.parametrize("root", [
    'width="30" height="20"',
    'viewBox="0 0 30 20"',
    'viewBox="-10 5 30 20"',  # the rect moved by the viewBox origin
    'viewBox="0 0 15 10" width="30" height="20"',  # drawn at half scale
])
def test_svg_rect_and_png_of_the_same_drawing_give_the_same_shape(tmp_path, root):
    (x, y, w, h) = DRAWING["rect"]
    if "-10 5" in root:
        x, y = x - 10, y + 5
    if "15 10" in root:
        x, y, w, h = x / 2, y / 2, w / 2, h / 2
    svg = tmp_path / "drawing.svg"
    svg.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" {root}>'
                   f'<rect x="{x}" y="{y}" width="{w}" height="{h}"/></svg>')
    png = drawing_png(tmp_path)
    a, b = read_shape(svg), read_shape(png)
    assert a.bounds == b.bounds == (4.0, 12.0, 24.0, 18.0)  # near the top, as drawn
    assert a.geometry.equals(b.geometry)
    ya, yb = read_shape(svg, flip_y=False), read_shape(png, flip_y=False)
    assert ya.bounds == yb.bounds == (4.0, 2.0, 24.0, 8.0)
    assert ya.geometry.equals(yb.geometry)


def test_svg_and_png_triangle_agree_to_the_pixel_and_are_not_mirrored(tmp_path):
    from PIL import Image, ImageDraw

    tri = [(10, 10), (190, 10), (10, 120)]  # right angle at the top left of the picture
    im = Image.new("L", (200, 150), 255)
    ImageDraw.Draw(im).polygon(tri, fill=0)
    im.save(tmp_path / "tri.png")
    pts = " ".join(f"{u},{v}" for u, v in tri)
    (tmp_path / "tri.svg").write_text(
        f'<svg width="200" height="150"><polygon points="{pts}"/></svg>')
    a, b = read_shape(tmp_path / "tri.svg"), read_shape(tmp_path / "tri.png")
    assert a.bounds == (10.0, 30.0, 190.0, 140.0)
    # the rasterizer fills pixels whose centres are on the edges: within two pixels
    assert shapely.hausdorff_distance(a.geometry, b.geometry) <= 2.0
    assert abs(a.area - b.area) < 0.03 * a.area
    # upright: the long edge runs from the top right to the bottom left, in both
    for s in (a, b):
        assert s.geometry.contains(shapely.Point(150, 130))
        assert not s.geometry.contains(shapely.Point(150, 20))


def test_svg_without_size_keeps_elements_in_place_above_zero():
    svg = ('<svg><rect id="a" x="0" y="0" width="2" height="1"/>'
           '<g transform="translate(0, 10)"><rect id="b" x="0" y="0" width="2" height="1"/></g></svg>')
    a, b = read_svg(svg, path_id="a"), read_svg(svg, path_id="b")
    assert a.bounds == (0.0, 10.0, 2.0, 11.0)  # H = 11, the lowest point of the drawing
    assert b.bounds == (0.0, 0.0, 2.0, 1.0)
    assert read_svg(svg, path_id="b", flip_y=False).bounds == (0.0, 10.0, 2.0, 11.0)


@pytest.mark.parametrize("reader, arg", [(read_svg, "M 0 0 L 1 0 L 1 1 Z"),
                                         (read_image, np.eye(3, dtype=bool))])
@pytest.mark.parametrize("bad", ["no", 1, None])
def test_flip_y_must_be_a_bool(reader, arg, bad):
    with pytest.raises(InvalidParameterError, match=f"flip_y must be True or False, got {bad!r}"):
        reader(arg, flip_y=bad)


def test_read_shape_passes_flip_y_to_both_picture_formats(tmp_path):
    png = drawing_png(tmp_path)
    svg = tmp_path / "d.svg"
    svg.write_text('<svg width="30" height="20"><rect x="4" y="2" width="20" height="6"/></svg>')
    for f in (png, svg):
        assert read_shape(f, flip_y=True).bounds == (4.0, 12.0, 24.0, 18.0)
        assert read_shape(f, flip_y=False).bounds == (4.0, 2.0, 24.0, 8.0)
        assert read_shape(f, flip_y=None).bounds == (4.0, 12.0, 24.0, 18.0)  # None: the default


# ----------------------------------------------------------------------------- SVG attributes


@pytest.mark.parametrize("element, match", [
    ('<rect x="5" y="5"/>', r"<rect> \(shape element 0 in document order, no id\) has no 'width'"),
    ('<rect id="r1" width="3"/>', r"<rect id='r1'> has no 'height' attribute"),
    ('<circle id="c" cx="1" cy="1"/>', r"<circle id='c'> has no 'r' attribute"),
    ('<ellipse id="e" rx="2"/>', r"<ellipse id='e'> has no 'ry' attribute"),
    ('<ellipse id="e" ry="2"/>', r"<ellipse id='e'> has no 'rx' attribute"),
    ('<polygon id="p"/>', r"<polygon id='p'> has no 'points' attribute"),
    ('<polyline/>', r"<polyline> \(shape element 0 .*\) has no 'points' attribute"),
    ('<path id="q"/>', r"<path id='q'> has no 'd' attribute"),
    ('<rect id="n" width="-2" height="1"/>', r"<rect id='n'> has width='-2', expected a length >= 0"),
    ('<circle id="z" r="big"/>', r"<circle id='z'> has r='big', expected a length"),
])
def test_svg_element_without_its_geometry_is_an_error_naming_it(tmp_path, element, match):
    text = f'<svg xmlns="http://www.w3.org/2000/svg" width="50" height="50">{element}</svg>'
    with pytest.raises(InvalidShapeError, match=match):
        read_svg(text)
    f = tmp_path / "bad.svg"
    f.write_text(text)
    with pytest.raises(InvalidShapeError, match="svg file .*bad.svg.*: " + match):
        read_shape(f)


def test_svg_element_index_in_the_message_counts_shape_elements():
    text = ('<svg><rect width="1" height="1"/><g><circle r="1"/><path d="M 0 0 L 1 0 L 0 1 Z"/>'
            '<rect y="3" width="1"/></g></svg>')
    with pytest.raises(InvalidShapeError, match=r"<rect> \(shape element 3 .*\) has no 'height'"):
        read_svg(text, index=0)  # a malformed element anywhere rejects the document


def test_svg_geometry_from_style_and_units_is_accepted():
    s = read_svg('<svg><rect x="1" y="0" style="width: 4; height:2"/></svg>', flip_y=False)
    assert s.bounds == (1.0, 0.0, 5.0, 2.0)
    c = read_svg('<svg><circle cx="0" cy="0" r="2px"/></svg>', max_deviation=1e-2)
    assert 0.98 * 4 * np.pi < c.area < 4 * np.pi
    # elements in another namespace are not SVG shapes
    t = ('<svg xmlns="http://www.w3.org/2000/svg" xmlns:x="urn:x"><x:rect/>'
         '<rect width="2" height="3"/></svg>')
    assert read_svg(t).area == 6.0


def test_svg_document_errors():
    with pytest.raises(InvalidShapeError, match="root element is <html>, not <svg>"):
        read_svg("<html><rect width='1' height='1'/></html>")
    with pytest.raises(InvalidShapeError, match="svg text could not be parsed"):
        read_svg("<svg><rect")


# ----------------------------------------------------------------------------- numeric options

SQUARE_SVG = "M 0 0 L 1 0 L 1 1 L 0 1 Z"
BOX = (-2, -2, 2, 2)
MASK = np.eye(4, dtype=bool)


def circle(t):
    return np.c_[np.cos(t), np.sin(t)]


def disc_f(x, y):
    return x**2 + y**2 - 1


CURVE = {"func": circle, "max_deviation": 1e-2, "lipschitz": 1.0}
IMPLICIT = {"f": disc_f, "box": BOX, "resolution": 32}


@pytest.mark.parametrize("reader, kw, match", [
    (read_image, {"pixel_size": True}, "pixel_size must be a number > 0, got True"),
    (read_image, {"pixel_size": np.True_}, "pixel_size must be a number > 0, got np.True_"),
    (read_image, {"pixel_size": "1"}, "pixel_size must be a number > 0, got '1'"),
    (read_image, {"pixel_size": None}, "pixel_size must be a number > 0, got None"),
    (read_image, {"pixel_size": np.inf}, "pixel_size must be a finite number > 0, got inf"),
    (read_image, {"component": True}, "component must be 'largest' or an index .* got True"),
    (read_image, {"component": 1.0}, "component must be 'largest' or an index .* got 1.0"),
    (read_image, {"path_or_array": np.eye(4), "foreground": 1}, "foreground must be one of .* got 1"),
    (read_image, {"path_or_array": np.eye(4), "foreground": True},
     "foreground=True picks the True/False pixels of a boolean array"),
    (read_svg, {"max_deviation": True}, "max_deviation must be a number > 0, got True"),
    (read_svg, {"max_deviation": "0.1"}, "max_deviation must be a number > 0, got '0.1'"),
    (read_svg, {"max_deviation": 0}, "max_deviation must be a finite number > 0, got 0"),
    (read_svg, {"index": True}, "index must be an int >= 0, got True"),
    (read_svg, {"index": 0.0}, "index must be an int >= 0, got 0.0"),
    (read_svg, {"index": -1}, "index must be an int >= 0, got -1"),
    (read_svg, {"path_id": 1}, "path_id must be a string, got 1"),
    (read_svg, {"path_or_string": 3.0},
     "path_or_string must be a file path, SVG text or path data, got float"),
    (from_curve, {"max_deviation": True}, "max_deviation must be a number > 0, got True"),
    (from_curve, {"lipschitz": True}, "lipschitz must be a number >= 0, got True"),
    (from_curve, {"lipschitz": -1.0}, "lipschitz must be a finite number >= 0, got -1.0"),
    (from_curve, {"lipschitz": None, "second_derivative": np.False_},
     "second_derivative must be a number >= 0, got np.False_"),
    (from_curve, {"t_range": (0, True)}, r"t_range must be \(t0, t1\), 2 numbers, got \(0, True\)"),
    (from_curve, {"t_range": (0,)}, r"t_range must be \(t0, t1\), 2 numbers, got \(0,\)"),
    (from_curve, {"t_range": (0, np.inf)}, r"t_range must be finite, got \(0, inf\)"),
    (from_curve, {"func": "circle"}, "func must be a callable t -> \\(x, y\\), got str"),
    (from_implicit, {"resolution": True}, r"resolution must be an int in \[4, 8192\], got True"),
    (from_implicit, {"resolution": 64.0}, r"resolution must be an int in \[4, 8192\], got 64.0"),
    (from_implicit, {"resolution": 3}, r"resolution must be an int in \[4, 8192\], got 3"),
    (from_implicit, {"lipschitz": True}, "lipschitz must be a number >= 0, got True"),
    (from_implicit, {"lipschitz": "2"}, "lipschitz must be a number >= 0, got '2'"),
    (from_implicit, {"box": (-2, -2, True, 2)}, r"box must be \(xmin, ymin, xmax, ymax\), 4 numbers"),
    (from_implicit, {"box": (-2, -2, 2)}, r"box must be \(xmin, ymin, xmax, ymax\), 4 numbers"),
    (from_implicit, {"box": 5}, r"box must be \(xmin, ymin, xmax, ymax\), 4 numbers, got 5"),
    (from_implicit, {"f": None}, "f must be a callable"),
])
def test_numeric_options_reject_booleans_and_bad_values(reader, kw, match):
    base = {read_image: {"path_or_array": MASK}, read_svg: {"path_or_string": SQUARE_SVG},
            from_curve: CURVE, from_implicit: IMPLICIT}[reader]
    args = {**base, **kw}
    with pytest.raises(InvalidParameterError, match=match):
        if reader is from_implicit:
            reader(args.pop("f"), args.pop("box"), args.pop("resolution"), **args)
        else:
            first = next(iter(base))
            reader(args.pop(first), **args)


def test_numpy_numbers_are_accepted_as_options():
    img = np.zeros((6, 6), dtype=bool)
    img[1:3, 1:4] = True
    assert read_image(img, pixel_size=np.float32(0.5), component=np.int64(0)).area == 1.5
    assert read_svg(SQUARE_SVG, index=np.int32(0), max_deviation=np.float64(0.1)).area == 1.0
    d = from_implicit(disc_f, BOX, np.int64(64), lipschitz=np.float64(4.0))
    assert 0.8 * np.pi < d.area < np.pi


@pytest.mark.parametrize("suffix, option, allowed", [
    (".png", {"path_id": "a"}, "['component', 'flip_y', 'foreground', 'pixel_size']"),
    (".svg", {"pixel_size": 2.0}, "['flip_y', 'index', 'max_deviation', 'path_id']"),
    (".json", {"flip_y": False}, "none"),
    (".wkt", {"max_deviation": 0.1, "index": 0}, "none"),
])
def test_read_shape_option_error_lists_the_allowed_keywords(tmp_path, suffix, option, allowed):
    f = tmp_path / f"x{suffix}"
    f.write_text("")  # the options are checked before the file is read
    with pytest.raises(InvalidParameterError,
                       match=rf"option\(s\) \[.*{sorted(option)[0]}.*\] do not apply to \{suffix} "
                             rf"files \(allowed: {re.escape(allowed)}\)"):
        read_shape(f, **option)


# ----------------------------------------------------------------------------- max_deviation


def test_the_old_tolerance_keyword_is_gone(tmp_path):
    """``tolerance`` means a Tolerance elsewhere; the flattening bound is max_deviation."""
    with pytest.raises(TypeError, match="tolerance"):
        read_svg(SQUARE_SVG, tolerance=0.1)
    with pytest.raises(TypeError, match="tolerance"):
        from_curve(circle, tolerance=1e-2, lipschitz=1.0, t_range=(0, 2 * np.pi))
    f = tmp_path / "x.svg"
    f.write_text("")
    with pytest.raises(InvalidParameterError, match=r"\['tolerance'\] do not apply"):
        read_shape(f, tolerance=0.1)


def test_svg_default_max_deviation_scales_with_the_drawing():
    """Scaling a drawing by 100 scales the default bound, so the shape scales exactly."""
    small = read_svg('<svg><circle cx="0" cy="0" r="1"/></svg>', flip_y=False)
    big = read_svg('<svg><circle cx="0" cy="0" r="100"/></svg>', flip_y=False)
    assert small.n_vertices == big.n_vertices
    assert big.area == pytest.approx(1e4 * small.area, rel=1e-9)
    # the inner polygon lies between the circle eroded by ~2 eps and the circle
    eps = DEFAULT_RELATIVE_DEVIATION * 2.0
    r = np.hypot(*small.exterior.T)
    assert r.max() <= 1 - eps and r.min() >= 1 - 3 * eps


def test_svg_thinner_than_twice_max_deviation_is_an_error():
    ring = "M 0 0 Q 5 0.05 10 0 L 10 0.01 Q 5 0.06 0 0.01 Z"  # a curved sliver 0.01 thick
    with pytest.raises(InvalidShapeError, match="thinner than about twice max_deviation 0.1"):
        read_svg(ring, max_deviation=0.1, flip_y=False)


# ----------------------------------------------------------------------------- from_rings


L_RING = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]


@pytest.mark.parametrize("eps", [0.01, 0.1, 0.3])
def test_from_rings_erosion_is_inside_and_keeps_its_distance(eps):
    """The verified erosion: covered by the region, boundary >= eps from its boundary
    (also at the reflex corner, where GEOS's chords cut into the arc)."""
    region = shapely.Polygon(L_RING)
    s = from_rings([L_RING], max_deviation=eps)
    assert region.covers(s.geometry)
    assert shapely.distance(s.geometry.boundary, region.boundary) >= eps
    # and it is not much deeper than asked: the eroded L has area close to the exact one
    exact = region.buffer(-eps, quad_segs=256)
    assert exact.area * (1 - 0.02) < s.area <= exact.area


def test_from_rings_even_odd_holes_and_exact_rings():
    outer = np.array([[0, 0], [4, 0], [4, 4], [0, 4], [0, 0]], float)  # closed: repeat dropped
    hole = [[1, 1], [3, 1], [3, 3], [1, 3]]
    s = from_rings([outer, hole])
    assert s.area == 12.0 and len(s.holes) == 1
    assert from_rings(outer).area == 16.0  # one (k, 2) array is one ring
    eroded = from_rings([outer, hole], max_deviation=0.25)
    assert len(eroded.holes) == 1
    assert shapely.distance(eroded.geometry.boundary, s.geometry.boundary) >= 0.25


@pytest.mark.parametrize("rings, kw, error, match", [
    ([L_RING], {"max_deviation": -1.0}, InvalidParameterError,
     "max_deviation must be a finite number >= 0, got -1.0"),
    ([L_RING], {"max_deviation": True}, InvalidParameterError,
     "max_deviation must be a number >= 0, got True"),
    ([L_RING], {"name": 3}, InvalidParameterError, "name must be a string, got 3"),
    ([[[0, 0, 0], [1, 0, 0], [0, 1, 0]]], {}, InvalidShapeError,
     r"rings: ring 0 must have shape \(k, 2\), got \(3, 3\)"),
    ([[[0, 0], [2, 2], [2, 0], [0, 2]]], {"name": "bow"}, InvalidShapeError,
     "bow: ring 0 intersects itself"),
    ([[[0, 0], [1, 0], [0, 0]]], {}, InvalidShapeError, "no closed ring with area"),
    ([L_RING], {"max_deviation": 0.6}, InvalidShapeError, "thinner than about twice"),
])
def test_from_rings_errors(rings, kw, error, match):
    with pytest.raises(error, match=match):
        from_rings(rings, **kw)


# ----------------------------------------------------------------------------- flatten_bezier


@pytest.mark.parametrize("control", [
    [[0, 0], [1, 2], [2, 0]],
    [[0, 0], [1, 3], [3, -2], [4, 1]],
    [[5, 5], [5, 6], [7, 6], [9, 2]],
])
@pytest.mark.parametrize("eps", [1e-1, 1e-3])
def test_flatten_bezier_stays_within_max_deviation(control, eps):
    """At every parameter (checked densely between the chord points) the chord
    polyline, linear in t, is within eps of the curve; and not needlessly fine."""
    from math import comb

    ctrl = np.array(control, float)
    pts = flatten_bezier(ctrl, eps)
    assert pts[0].tolist() == ctrl[0].tolist() and pts[-1].tolist() == ctrl[-1].tolist()
    m, d = len(pts) - 1, len(ctrl) - 1
    t = np.linspace(0, 1, 50 * m + 1)[:, None]
    curve = sum(comb(d, k) * (1 - t) ** (d - k) * t**k * ctrl[k] for k in range(d + 1))
    u = t[:, 0] * m
    k = np.minimum(u.astype(int), m - 1)
    chord = pts[k] + (u - k)[:, None] * (pts[k + 1] - pts[k])
    assert np.hypot(*(curve - chord).T).max() <= eps
    if m > 1:  # half as many chords would break the bound M h^2 / 8 <= eps
        dd = ctrl[2:] - 2 * ctrl[1:-1] + ctrl[:-2]
        M = d * (d - 1) * np.hypot(*dd.T).max()
        assert M / (8 * (m - 1) ** 2) > eps


def test_flatten_bezier_line_and_errors():
    assert flatten_bezier([[0, 0], [2, 1]], 1e-3).tolist() == [[0.0, 0.0], [2.0, 1.0]]
    with pytest.raises(InvalidParameterError, match=r"control must have shape \(d \+ 1, 2\)"):
        flatten_bezier([[0, 0]], 1e-3)
    with pytest.raises(InvalidParameterError, match="control points must be finite"):
        flatten_bezier([[0, 0], [np.nan, 1]], 1e-3)
    with pytest.raises(InvalidParameterError, match="max_deviation must be a finite number > 0"):
        flatten_bezier([[0, 0], [1, 1], [2, 0]], 0)
    with pytest.raises(InvalidParameterError, match="max_deviation 1e-12 needs .* chords"):
        flatten_bezier([[0, 0], [1e3, 1e3], [2e3, 0]], 1e-12)
