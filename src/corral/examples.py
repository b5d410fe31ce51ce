"""Example objects for tests, docs and demos, from sources that ship with corral's dependencies.

Every function returns a validated :class:`~corral.shapes.Shape` that lies
inside the exact figure it names (the paper's inner polygonal approximation,
Sudsang [1]_ Section 3):

* polygons (:func:`rectangle`, :func:`regular_polygon`, :func:`star`,
  :func:`l_shape`, :func:`u_shape`, :func:`gear`) are exact;
* convex curved figures (:func:`ellipse`, :func:`superellipse` with
  ``p >= 1``) have their vertices on the curve, pulled in by a relative
  ``1e-12`` against rounding: every chord of a convex figure is inside it;
* :func:`ring_sector` puts the outer vertices on the outer circle (chords of
  a disc stay in it) and the inner ones at radius ``r_in / cos(delta / 2)``
  so that the inner chords are tangent to, never inside, the inner circle;
* :func:`glyph` flattens the TrueType outline of a DejaVu font that
  matplotlib ships within a certified flattening bound (``max_deviation``)
  and erodes it by that bound (see :mod:`corral.readers`);
* :func:`horse` is the pixel outline of ``skimage.data.horse()`` (an image
  that ships inside scikit-image), optionally coarsened so that a coarse
  pixel is foreground only when all its fine pixels are.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

from ._checks import as_int, as_positive
from .errors import InvalidParameterError, InvalidShapeError, MissingDependencyError
from .readers import DEFAULT_RELATIVE_DEVIATION, flatten_bezier, from_rings, read_image
from .shapes import Shape, as_shape

__all__ = [
    "catalogue",
    "ellipse",
    "frame",
    "gear",
    "glyph",
    "horse",
    "l_shape",
    "rectangle",
    "regular_polygon",
    "ring_sector",
    "star",
    "superellipse",
    "u_shape",
]

#: Vertices on a convex curve are pulled in by ``_INWARD`` against the
#: rounding of their coordinates, so that the chords stay inside the exact
#: figure; the inner vertices of a ring sector, which must stay outside the
#: inner circle, are pushed out by ``_OUTWARD``.
_INWARD = 1.0 - 1e-12
_OUTWARD = 1.0 + 1e-12


def rectangle(width: float = 2.0, height: float = 1.0) -> Shape:
    """The axis-aligned rectangle ``[0, width] x [0, height]``.

    >>> rectangle(2, 1).area
    2.0
    """
    w, h = as_positive(width, "width"), as_positive(height, "height")
    return as_shape([[0, 0], [w, 0], [w, h], [0, h]], name="rectangle")


def regular_polygon(n: int = 6, radius: float = 1.0) -> Shape:
    """The regular ``n``-gon with circumradius ``radius``, a vertex on the +x axis.

    >>> round(regular_polygon(4, 1.0).area, 12)
    2.0
    """
    n = as_int(n, "n", low=3)
    r = as_positive(radius, "radius")
    a = 2 * np.pi * np.arange(n) / n
    return as_shape(np.c_[r * np.cos(a), r * np.sin(a)], name="regular_polygon")


def ellipse(a: float = 1.0, b: float = 0.6, n: int = 64) -> Shape:
    """An ``n``-gon inscribed in the ellipse ``(x/a)^2 + (y/b)^2 <= 1``.

    >>> s = ellipse(2.0, 1.0, 256)
    >>> bool(0.999 * 2 * np.pi < s.area < 2 * np.pi)
    True
    """
    a, b = as_positive(a, "a"), as_positive(b, "b")
    n = as_int(n, "n", low=3)
    t = 2 * np.pi * np.arange(n) / n
    return as_shape(_INWARD * np.c_[a * np.cos(t), b * np.sin(t)], name="ellipse")


def superellipse(a: float = 1.0, b: float = 1.0, p: float = 4.0, n: int = 128) -> Shape:
    """An ``n``-gon inscribed in ``|x/a|^p + |y/b|^p <= 1`` (convex for ``p >= 1``).

    >>> s = superellipse(1, 1, 2, 512)   # p = 2: the unit disc
    >>> bool(0.9999 * np.pi < s.area < np.pi)
    True
    """
    a, b, p = as_positive(a, "a"), as_positive(b, "b"), as_positive(p, "p")
    if p < 1:
        raise InvalidParameterError(
            f"p must be >= 1 (convex superellipse; chords of a concave one leave it), got {p!r}"
        )
    n = as_int(n, "n", low=4)
    t = 2 * np.pi * np.arange(n) / n
    c, s = np.cos(t), np.sin(t)
    x = a * np.sign(c) * np.abs(c) ** (2 / p)
    y = b * np.sign(s) * np.abs(s) ** (2 / p)
    return as_shape(_INWARD * np.c_[x, y], name="superellipse")


def star(points: int = 5, outer: float = 1.0, inner: float = 0.4) -> Shape:
    """A star polygon with ``points`` tips at radius ``outer``, notches at ``inner``.

    >>> star(5).n_vertices
    10
    """
    k = as_int(points, "points", low=3)
    ro, ri = as_positive(outer, "outer"), as_positive(inner, "inner")
    if ri >= ro:
        raise InvalidParameterError(f"inner must be < outer, got inner={ri}, outer={ro}")
    a = np.pi / 2 + np.pi * np.arange(2 * k) / k
    r = np.where(np.arange(2 * k) % 2 == 0, ro, ri)
    return as_shape(np.c_[r * np.cos(a), r * np.sin(a)], name="star")


def l_shape(width: float = 2.0, height: float = 2.0, thickness: float = 1.0) -> Shape:
    """An L: ``[0, width] x [0, thickness]`` joined with ``[0, thickness] x [0, height]``.

    >>> l_shape(2, 2, 1).area
    3.0
    """
    w, h, t = as_positive(width, "width"), as_positive(height, "height"), as_positive(thickness, "thickness")
    if t >= min(w, h):
        raise InvalidParameterError(f"thickness must be < width and height, got {t}")
    return as_shape([[0, 0], [w, 0], [w, t], [t, t], [t, h], [0, h]], name="l_shape")


def u_shape(width: float = 3.0, height: float = 2.0, thickness: float = 0.5) -> Shape:
    """A U: a bar ``[0, width] x [0, thickness]`` with two arms of ``height``.

    >>> u_shape(3, 2, 0.5).area
    3.0
    """
    w, h, t = as_positive(width, "width"), as_positive(height, "height"), as_positive(thickness, "thickness")
    if not (2 * t < w and t < h):
        raise InvalidParameterError(f"thickness must be < width / 2 and < height, got {t}")
    return as_shape(
        [[0, 0], [w, 0], [w, h], [w - t, h], [w - t, t], [t, t], [t, h], [0, h]], name="u_shape"
    )


def frame(outer: float = 2.0, inner: float = 1.0) -> Shape:
    """A square of side ``outer`` with a centred square hole of side ``inner``.

    >>> frame(2, 1).area
    3.0
    """
    o, i = as_positive(outer, "outer"), as_positive(inner, "inner")
    if i >= o:
        raise InvalidParameterError(f"inner must be < outer, got inner={i}, outer={o}")
    m = (o - i) / 2
    return as_shape({"exterior": [[0, 0], [o, 0], [o, o], [0, o]],
                     "holes": [[[m, m], [m, m + i], [m + i, m + i], [m + i, m]]]}, name="frame")


def ring_sector(r_inner: float = 0.5, r_outer: float = 1.0, angle: float = 1.5 * np.pi,
                n: int = 48) -> Shape:
    """The annular sector ``r_inner <= r <= r_outer``, ``0 <= phi <= angle``, inscribed.

    Outer vertices lie on the outer circle; inner vertices at
    ``r_inner / cos(delta / 2)`` (``delta`` the angular step) so the inner
    chords touch the inner circle from outside.

    >>> s = ring_sector(0.5, 1.0, np.pi, 64)
    >>> bool(s.area < 0.5 * np.pi * (1.0 - 0.25))
    True
    """
    ri, ro = as_positive(r_inner, "r_inner"), as_positive(r_outer, "r_outer")
    ang = as_positive(angle, "angle")
    n = as_int(n, "n", low=2)
    if ang >= 2 * np.pi:
        raise InvalidParameterError(f"angle must be < 2 pi, got {ang!r}")
    delta = ang / n
    rin = ri / math.cos(delta / 2) * _OUTWARD
    if rin >= ro:
        raise InvalidParameterError("r_inner too close to r_outer for n chords; raise n")
    phi = np.linspace(0.0, ang, n + 1)
    outer = _INWARD * ro * np.c_[np.cos(phi), np.sin(phi)]
    inner = rin * np.c_[np.cos(phi), np.sin(phi)][::-1]
    return as_shape(np.concatenate([outer, inner]), name="ring_sector")


def gear(teeth: int = 12, r_root: float = 0.8, r_tip: float = 1.0, duty: float = 0.5) -> Shape:
    """A gear polygon: a ``2 * teeth``-gon root with trapezoidal teeth.

    ``duty`` is the fraction of each period that a tooth's base occupies;
    the tip is half as wide as the base.  The figure is this polygon (exact).

    >>> gear(10).n_vertices
    40
    """
    k = as_int(teeth, "teeth", low=3)
    r0, r1 = as_positive(r_root, "r_root"), as_positive(r_tip, "r_tip")
    d = as_positive(duty, "duty")
    if r1 <= r0 or d >= 1:
        raise InvalidParameterError("need r_tip > r_root and 0 < duty < 1")
    period = 2 * np.pi / k
    pts = []
    for i in range(k):
        c = i * period
        hb, ht = d * period / 2, d * period / 4
        pts += [(r0, c - hb), (r1, c - ht), (r1, c + ht), (r0, c + hb)]
    r, a = np.array(pts).T
    return as_shape(np.c_[r * np.cos(a), r * np.sin(a)], name="gear")


def _font_path(font: str) -> str:
    from matplotlib.font_manager import FontProperties, findfont

    try:
        return findfont(FontProperties(family=font), fallback_to_default=False)
    except ValueError:
        raise InvalidParameterError(
            f"font {font!r} not found; matplotlib ships 'DejaVu Sans', 'DejaVu Serif', "
            "'DejaVu Sans Mono'"
        ) from None


@lru_cache(maxsize=256)
def _glyph_cached(char: str, size: float, font: str, max_deviation: float | None) -> Shape:
    from matplotlib.font_manager import FontProperties
    from matplotlib.path import Path as MPath
    from matplotlib.textpath import TextPath

    prop = FontProperties(fname=_font_path(font))
    tp = TextPath((0, 0), char, size=size, prop=prop)
    eps = max_deviation if max_deviation is not None else DEFAULT_RELATIVE_DEVIATION * size
    rings, cur, last = [], [], None
    curved = False
    for verts, code in tp.iter_segments(curves=True, simplify=False):
        v = np.asarray(verts, dtype=np.float64).reshape(-1, 2)
        if code == MPath.MOVETO:
            if len(cur) > 1:
                rings.append(np.concatenate(cur))
            cur, last = [v[-1:]], v[-1]
        elif code == MPath.LINETO:
            cur.append(v[-1:])
            last = v[-1]
        elif code in (MPath.CURVE3, MPath.CURVE4):
            curved = True
            cur.append(flatten_bezier(np.vstack([last[None], v]), eps)[1:])
            last = v[-1]
        elif code == MPath.CLOSEPOLY:
            if len(cur) > 1:
                rings.append(np.concatenate(cur))
            cur, last = [], None
    if len(cur) > 1:
        rings.append(np.concatenate(cur))
    if not rings:
        raise InvalidShapeError(f"glyph {char!r} of {font!r} has no outline")
    return from_rings(rings, max_deviation=eps if curved else 0.0, name=f"glyph {char!r}")


def glyph(char: str, *, size: float = 1.0, font: str = "DejaVu Sans",
          max_deviation: float | None = None) -> Shape:
    """The outline of one character of a font that matplotlib ships, inner.

    Parameters
    ----------
    char : str
        One character.  Letters with holes (A, B, O, R, ...) give holes.
    size : float
        Font size in world units (the em square).
    font : str
        A font family found by matplotlib's font manager without fallback.
    max_deviation : float, optional
        Certified flattening bound: the chords stay within it of the
        outline's curves, default ``1e-3 * size``
        (:data:`~corral.readers.DEFAULT_RELATIVE_DEVIATION`); the flattened
        outline is eroded by it (see :mod:`corral.readers`).

    Returns
    -------
    Shape
        The largest connected part (the dot of ``i`` is dropped).

    Examples
    --------
    >>> b = glyph("B")
    >>> len(b.holes)
    2
    """
    if not isinstance(char, str) or len(char) != 1 or char.isspace():
        raise InvalidParameterError(f"char must be one visible character, got {char!r}")
    s = as_positive(size, "size")
    eps = None if max_deviation is None else as_positive(max_deviation, "max_deviation")
    return _glyph_cached(char, s, str(font), eps)


@lru_cache(maxsize=8)
def _horse_cached(downsample: int, size: float) -> Shape:
    try:
        from skimage import data
    except ImportError:  # pragma: no cover
        raise MissingDependencyError("horse() needs scikit-image: pip install 'corral[image]'") from None
    fg = ~data.horse()  # the image is True on the background
    k = downsample
    H, W = fg.shape
    Hc, Wc = H // k, W // k
    coarse = fg[: Hc * k, : Wc * k].reshape(Hc, k, Wc, k).all(axis=(1, 3))
    return read_image(coarse, pixel_size=size * k / W)


def horse(*, downsample: int = 2, size: float = 1.0) -> Shape:
    """The horse silhouette of ``skimage.data.horse()`` as a pixel outline.

    Parameters
    ----------
    downsample : int
        Block size ``k``: a coarse pixel is foreground only when all its
        ``k x k`` fine pixels are, so the outline stays inside the fine one.
    size : float
        Width of the (full) image in world units.

    Examples
    --------
    >>> h = horse(downsample=4)
    >>> h.is_convex, bool(0.2 < h.area < 0.3)
    (False, True)
    """
    k = as_int(downsample, "downsample", low=1)
    return _horse_cached(k, as_positive(size, "size"))


def catalogue() -> dict[str, Shape]:
    """Reference shapes shared by the tests of the whole project.

    Returns
    -------
    dict of str to Shape
        Square, regular n-gons, a thin triangle, L, U, a star, glyphs with
        and without holes, the horse, a ring sector, a gear, a frame with a
        hole, an ellipse and a superellipse.

    Examples
    --------
    >>> cat = catalogue()
    >>> cat["square"].area, len(cat["frame"].holes)
    (1.0, 1)
    """
    return {
        "square": rectangle(1.0, 1.0),
        "rectangle": rectangle(3.0, 1.0),
        "triangle": regular_polygon(3),
        "hexagon": regular_polygon(6),
        "dodecagon": regular_polygon(12),
        "thin_triangle": as_shape([[0, 0], [10, 0], [5, 0.3]], name="thin_triangle"),
        "ellipse": ellipse(1.0, 0.5, 64),
        "superellipse": superellipse(1.0, 0.7, 4.0, 96),
        "l_shape": l_shape(3.0, 3.0, 1.0),
        "u_shape": u_shape(3.0, 2.0, 0.6),
        "star": star(5, 1.0, 0.4),
        "ring_sector": ring_sector(0.5, 1.0, 1.5 * np.pi, 36),
        "gear": gear(12, 0.8, 1.0),
        "frame": frame(2.0, 1.0),
        "glyph_A": glyph("A"),
        "glyph_B": glyph("B"),
        "glyph_O": glyph("O"),
        "glyph_R": glyph("R"),
        "glyph_S": glyph("S"),
        "glyph_T": glyph("T"),
        "horse": horse(downsample=4),
    }
