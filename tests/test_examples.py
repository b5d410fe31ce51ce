"""Example shapes: valid, inside their exact figures, stable catalogue."""

from __future__ import annotations

import numpy as np
import pytest
import shapely
from scipy import ndimage

from corral import examples as ex
from corral.errors import InvalidParameterError
from corral.shapes import Shape


def test_catalogue_is_valid_and_named():
    cat = ex.catalogue()
    for name in ("square", "triangle", "hexagon", "thin_triangle", "l_shape", "u_shape", "star",
                 "glyph_A", "glyph_B", "horse", "ring_sector", "gear", "frame"):
        assert name in cat
    for name, s in cat.items():
        assert isinstance(s, Shape)
        assert shapely.is_valid(s.geometry), name
        assert s.area > 0
    assert cat["frame"].holes and cat["glyph_B"].holes
    assert not cat["l_shape"].is_convex and cat["hexagon"].is_convex


@pytest.mark.parametrize("a,b,n", [(1, 1, 16), (2, 0.5, 64), (0.3, 3, 7)])
def test_ellipse_inside_exact(a, b, n):
    s = ex.ellipse(a, b, n)
    assert s.is_convex
    assert ((s.exterior[:, 0] / a) ** 2 + (s.exterior[:, 1] / b) ** 2).max() <= 1.0


@pytest.mark.parametrize("p", [1.0, 2.5, 4.0, 10.0])
def test_superellipse_inside_exact(p):
    s = ex.superellipse(1.5, 1.0, p, 96)
    assert s.is_convex or p == 1.0  # p = 1: collinear vertices, rounding may tip a turn
    v = np.abs(s.exterior[:, 0] / 1.5) ** p + np.abs(s.exterior[:, 1]) ** p
    assert v.max() <= 1.0
    with pytest.raises(InvalidParameterError, match="p must be >= 1"):
        ex.superellipse(p=0.5)


def test_ring_sector_inside_annulus_and_angle():
    ri, ro, ang = 0.5, 1.0, 1.5 * np.pi
    s = ex.ring_sector(ri, ro, ang, 24)
    # exact figure, built densely: annulus sector
    phi = np.linspace(0, ang, 20001)
    exact = shapely.Polygon(np.concatenate([ro * np.c_[np.cos(phi), np.sin(phi)],
                                            ri * np.c_[np.cos(phi), np.sin(phi)][::-1]]))
    # the outer chords are inside the disc; the inner chords are tangent to the inner circle
    assert np.hypot(*s.exterior.T).max() <= ro
    seg = shapely.linestrings(np.stack([s.exterior, np.roll(s.exterior, -1, axis=0)], axis=1))
    assert shapely.distance(shapely.Point(0, 0), seg).min() >= ri * (1 - 1e-12)
    assert s.area > 0.99 * exact.area


def test_polygons_exact_areas():
    assert ex.l_shape(3, 2, 0.5).area == 3 * 0.5 + 1.5 * 0.5
    assert ex.u_shape(3, 2, 0.5).area == 3.0
    assert ex.frame(3, 1).area == 8.0
    assert ex.rectangle(2, 3).area == 6.0
    n = 7
    assert ex.regular_polygon(n, 1).area == pytest.approx(0.5 * n * np.sin(2 * np.pi / n))
    st = ex.star(5, 1, 0.5)
    assert np.hypot(*st.exterior.T)[::2] == pytest.approx(1.0)
    g = ex.gear(8, 0.8, 1.0)
    assert np.hypot(*g.exterior.T).min() == pytest.approx(0.8)


@pytest.mark.parametrize("char,holes", [("A", 1), ("B", 2), ("O", 1), ("R", 1), ("T", 0),
                                        ("S", 0), ("8", 2), ("g", 1)])
def test_glyph_holes(char, holes):
    assert len(ex.glyph(char).holes) == holes


def exact_glyph_region(char, size=1.0):
    """The glyph's exact outline, sampled with matplotlib's own Bezier code."""
    from matplotlib.font_manager import FontProperties, findfont
    from matplotlib.textpath import TextPath

    prop = FontProperties(fname=findfont(FontProperties(family="DejaVu Sans"),
                                         fallback_to_default=False))
    tp = TextPath((0, 0), char, size=size, prop=prop)
    rings, cur = [], []
    t = np.linspace(0, 1, 400)
    for bez, code in tp.iter_bezier():
        if code == 1:  # MOVETO
            if len(cur) > 2:
                rings.append(np.concatenate(cur))
            cur = [bez.control_points[-1:]]
        elif code == 79:  # CLOSEPOLY
            cur.append(bez.control_points[-1:])
            rings.append(np.concatenate(cur))
            cur = []
        else:
            cur.append(bez(t)[1:])
    region = None
    for r in rings:
        p = shapely.Polygon(r)
        region = p if region is None else region.symmetric_difference(p)
    return region


@pytest.mark.parametrize("char", ["B", "O", "S", "g", "@"])
def test_glyph_inside_exact_outline(char):
    s = ex.glyph(char, size=2.0)
    exact = exact_glyph_region(char, 2.0)
    assert exact.covers(s.geometry)
    assert shapely.distance(s.geometry.boundary, exact.boundary) > 0
    part = max(getattr(exact, "geoms", [exact]), key=lambda g: g.area)
    assert s.area > 0.95 * part.area  # thin strokes lose ~2 eps of width


def test_glyph_inside_its_rasterization():
    """Against an independent rasterization: an inner glyph's centre pixels are ink."""
    s = ex.glyph("R", size=1.0)
    exact = exact_glyph_region("R")
    xs = np.linspace(*s.bounds[::2], 120)
    ys = np.linspace(*s.bounds[1::2], 120)
    X, Y = np.meshgrid(xs, ys)
    ours = shapely.contains_xy(s.geometry, X, Y)
    ink = shapely.contains_xy(exact, X, Y)
    assert not (ours & ~ink).any()
    assert ours.sum() > 0.9 * ink.sum()


def test_glyph_max_deviation_bounds_the_outline():
    exact = exact_glyph_region("O")
    coarse, fine = ex.glyph("O", max_deviation=0.02), ex.glyph("O")
    for s, eps in ((coarse, 0.02), (fine, 1e-3)):
        assert exact.covers(s.geometry)
        assert shapely.hausdorff_distance(s.geometry.boundary, exact.boundary) < 3 * eps
    assert coarse.n_vertices < fine.n_vertices
    assert coarse.area < fine.area


def test_glyph_errors():
    with pytest.raises(InvalidParameterError, match="one visible character"):
        ex.glyph("AB")
    with pytest.raises(InvalidParameterError, match="font 'No Such Font' not found"):
        ex.glyph("A", font="No Such Font")
    with pytest.raises(InvalidParameterError, match="max_deviation must be a finite number > 0"):
        ex.glyph("A", max_deviation=0)
    with pytest.raises(TypeError, match="tolerance"):
        ex.glyph("A", tolerance=1e-3)


def test_horse_is_the_pixel_union():
    from skimage import data

    fg = ~data.horse()
    lab, _ = ndimage.label(fg)
    biggest = np.bincount(lab.ravel())[1:].max()
    s = ex.horse(downsample=1, size=float(fg.shape[1]))
    assert s.area <= biggest  # pinch pixels dropped, nothing added
    assert s.area > 0.99 * biggest
    coarse = ex.horse(downsample=4, size=float(fg.shape[1]))
    assert s.geometry.covers(coarse.geometry)


def test_bad_parameters():
    with pytest.raises(InvalidParameterError, match="thickness must be < width and height"):
        ex.l_shape(1, 1, 2)
    with pytest.raises(InvalidParameterError, match="inner must be < outer"):
        ex.star(5, 1, 2)
    with pytest.raises(InvalidParameterError, match="^n must be an int >= 3, got 2$"):
        ex.regular_polygon(2)
    with pytest.raises(InvalidParameterError, match="^n must be an int >= 3, got True$"):
        ex.regular_polygon(True)
    with pytest.raises(InvalidParameterError, match="^downsample must be an int >= 1, got 2.0$"):
        ex.horse(downsample=2.0)
    with pytest.raises(InvalidParameterError, match="a must be a finite number > 0"):
        ex.ellipse(-1, 1)
