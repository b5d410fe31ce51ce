"""Readers: objects from files, curves and images, always *inside* the true object.

Lemma 3 of Sudsang [1]_ captures an object ``A`` through a convex subset
``B`` of it, and the paper obtains ``B`` from an *inner* polygonal
approximation of ``A`` (Section 3).  If the polygon stuck out of the true
object anywhere, the capture proof would be void.  Every reader here
therefore returns a :class:`~corral.shapes.Shape` that provably lies inside
the true object, and says how:

* **Polygons** (``.json``, ``.wkt``, ``.geojson``, SVG paths made of lines):
  exact, the polygon *is* the object.
* **Curves** (SVG Bézier curves and arcs, glyph outlines, parametric curves
  through :func:`from_curve`): every piece ``gamma`` on ``[t0, t1]`` is
  replaced by chords at parameters ``t_k`` chosen so that the chord
  polyline ``pi(t)`` (linear in ``t`` on each chord) satisfies
  ``|gamma(t) - pi(t)| <= eps`` for every ``t``.  The straight-line homotopy
  from ``pi`` to ``gamma`` then moves no point by more than ``eps``, so a
  point farther than ``eps`` from the polygon's boundary has the same
  winding number about ``gamma`` as about ``pi``: it is inside the true
  object iff it is inside the polygon.  The polygon is then eroded by
  ``eps`` (see below).  The bounds used: ``|gamma - pi| <= h^2 M / 8`` with
  ``M >= sup |gamma''|`` (Bézier: ``M = d (d - 1) max |second difference of
  the control points|``; elliptic arc: ``M = sweep^2 max(rx, ry)``), or
  ``<= h L / 2`` with a Lipschitz bound ``L >= sup |gamma'|``.  The bound
  ``eps`` is the ``max_deviation`` option of every curve reader.  The two
  steps are public for outlines read elsewhere (font glyphs,
  :func:`corral.examples.glyph`): :func:`flatten_bezier` flattens one
  Bézier piece within ``eps`` and :func:`from_rings` returns the inner
  polygon of the flattened rings.
* **Erosion.**  GEOS ``buffer(-d)`` approximates the circular arcs it
  creates at reflex corners by chords, which cut slightly *into* the
  circle: the eroded polygon can be a hair too large there.  corral offsets
  by ``d / cos(pi / 64)`` (so that the chords of 16 segments a quarter
  circle stay outside the circle of radius ``d``) and a little more, and
  then *verifies*: the eroded polygon must be covered by the original and
  its boundary must be at distance ``>= d`` from the original boundary (an
  exact segment-segment distance).  If the check fails it erodes further.
* **Images** (:func:`read_image`): the polygon is the pixel-boundary outline
  of the chosen 4-connected component of foreground pixels, i.e. exactly
  the union of those closed pixel squares, holes included.  Pixels that
  touch only diagonally (a 2x2 window ``[[1, 0], [0, 1]]``) would make the
  outline non-simple; corral drops one pixel of each such pair (a subset
  is still inside) until none is left, then keeps the largest component.
  Which pixels are the object is decided as :func:`read_image` documents;
  under ``foreground="auto"`` an alpha channel that is not constant decides
  first (opaque pixels are the object), so a transparent background works
  whatever colour lies under it.
* **Implicit regions** (:func:`from_implicit`): with a Lipschitz bound ``L``
  of ``f`` a grid cell of half-diagonal ``rho`` is certainly inside when
  ``f(center) < -L rho``; the union of such cells is traced as for images
  (certified).  Without ``L`` the marching-squares contour [2]_ is eroded by one
  cell diagonal, which is inner *under the assumption* that the zero set is
  resolved by the grid (no feature narrower than a cell); the docstring says
  so and the result is not certified.

Orientation
-----------
World y points up for every reader.  SVG documents and images are y-down
pictures (their row or ``y`` coordinate ``v`` grows downwards), so both
readers map a picture point ``(u, v)`` to ``(x, y) = (u, H - v)``, where
``H`` is the picture's height:

* an image: its height in pixels times ``pixel_size``;
* an SVG document: its ``height`` (else its ``viewBox`` height), in the
  units the drawing is scaled to; when the document states neither, and
  for bare path data, the largest ``v`` of the bounding boxes of its shape
  elements, so that every coordinate stays ``>= 0``.

The mapping is a mirror, so the shape looks as the picture does, and the
same drawing saved as SVG and rendered as an image one pixel per unit gives
the same shape up to the pixel boundary.  ``flip_y=False`` keeps the
picture's own y-down coordinates (``y = v``).

Input checks
------------
An SVG element without the attributes its geometry needs (``<rect>``
without ``width``/``height``, ``<circle>`` without ``r``, ``<ellipse>``
without ``rx``/``ry``, ``<polygon>``/``<polyline>`` without ``points``,
``<path>`` without ``d``) is an error naming the element, never a default
size.  Numeric options are real numbers, never booleans.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
.. [2] W. Lorensen and H. Cline, "Marching cubes: a high resolution 3D
   surface construction algorithm", Computer Graphics 21, 1987.
"""

from __future__ import annotations

import io
import json
import math
import os
import re
from pathlib import Path

import numpy as np

from ._checks import as_bool, as_int, as_nonnegative, as_positive, is_number
from ._geometry import cross, erode_verified, signed_area
from .errors import InvalidParameterError, InvalidShapeError, MissingDependencyError
from .shapes import Shape, as_shape

__all__ = [
    "DEFAULT_RELATIVE_DEVIATION",
    "IMAGE_SUFFIXES",
    "SHAPE_SUFFIXES",
    "flatten_bezier",
    "from_curve",
    "from_implicit",
    "from_rings",
    "read_image",
    "read_shape",
    "read_svg",
]

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".gif")
SHAPE_SUFFIXES = (".json", ".wkt", ".geojson", ".svg", *IMAGE_SUFFIXES)

#: Most chords (or parameter samples) one curve may be flattened into.
_MAX_SAMPLES = 2_000_000


# ----------------------------------------------------------------------------- erosion


def _largest_part(geom):
    """The polygon of largest area in ``geom``, or None when it has none."""
    import shapely

    if geom.is_empty:
        return None
    if isinstance(geom, shapely.Polygon):
        return geom
    parts = [g for g in getattr(geom, "geoms", []) if isinstance(g, shapely.Polygon)]
    if not parts:
        return None
    return max(parts, key=lambda g: g.area)


def _erode(poly, d: float, *, name: str = "shape"):
    """Polygon ``poly`` eroded by at least ``d``, verified; the largest part.

    Every point of the result is inside ``poly`` and at distance >= d from
    its boundary (:func:`corral._geometry.erode_verified`); a part of the
    verified region keeps both properties.
    """
    import shapely

    if d <= 0:
        return poly
    e = _largest_part(erode_verified(poly, d))
    if e is None or e.area <= 0:
        raise InvalidShapeError(
            f"{name} is thinner than about twice max_deviation {d:.3g}: "
            "nothing is left after the verified inward offset; use a smaller max_deviation"
        )
    return shapely.Polygon(e.exterior, list(e.interiors))


def _region_from_rings(rings: list[np.ndarray], name: str):
    """Even-odd region of closed rings; each ring must be simple."""
    import shapely

    region = None
    for k, ring in enumerate(rings):
        ring = np.asarray(ring, dtype=np.float64)
        if len(ring) > 1 and (ring[0] == ring[-1]).all():
            ring = ring[:-1]
        if not np.isfinite(ring).all():
            raise InvalidShapeError(f"{name}: ring {k} has non-finite coordinates")
        if len(np.unique(ring, axis=0)) < 3:
            continue  # a degenerate sub-path (a dot) encloses nothing
        lr = shapely.LinearRing(ring)
        if not lr.is_simple:
            raise InvalidShapeError(
                f"{name}: ring {k} intersects itself ({shapely.is_valid_reason(shapely.Polygon(ring))})"
            )
        p = shapely.Polygon(ring)
        if p.area <= 0:
            continue
        region = p if region is None else region.symmetric_difference(p)
    if region is None or region.is_empty:
        raise InvalidShapeError(f"{name}: no closed ring with area")
    return region


def _inner_shape(rings: list[np.ndarray], eps: float, name: str) -> Shape:
    """The validated inner polygon of the even-odd region of ``rings``.

    ``eps`` is the guaranteed parametric distance between each ring and the
    true curve it flattens (0 for exact polygons).
    """
    region = _region_from_rings(rings, name)
    if eps > 0:
        poly = _erode(region, eps, name=name)
    else:
        poly = _largest_part(region)
    return as_shape(poly, name=name)


def from_rings(rings, *, max_deviation: float = 0.0, name: str = "rings") -> Shape:
    """The inner polygon of the even-odd region of closed rings.

    The building block of the curve readers: flatten the true boundary into
    rings that stay within ``max_deviation`` of it (e.g. with
    :func:`flatten_bezier`), and this returns a shape inside the true object.

    Parameters
    ----------
    rings : sequence of (k, 2) array_like
        Closed rings (a repeated closing vertex is dropped), each simple.
        The region is their even-odd union: a ring inside another is a hole.
        Rings with fewer than 3 distinct vertices or no area are skipped.
    max_deviation : float
        ``eps >= 0``: how far each ring may lie from the true boundary it
        stands for, at every parameter (0 for exact polygons).  With
        ``eps > 0`` the region is eroded by ``eps``, verified (see the
        module notes), so that the result lies inside the true object.
    name : str
        How error messages call the input.

    Returns
    -------
    Shape
        The largest connected part of the (eroded) region.

    Raises
    ------
    InvalidShapeError
        A ring that intersects itself or is not finite, no ring with area,
        or nothing left after the erosion.
    InvalidParameterError
        A bad ``max_deviation`` or ``name``.

    Examples
    --------
    >>> outer = [[0, 0], [4, 0], [4, 4], [0, 4]]
    >>> hole = [[1, 1], [3, 1], [3, 3], [1, 3]]
    >>> from_rings([outer, hole]).area
    12.0
    >>> s = from_rings([outer], max_deviation=0.5)
    >>> bool(s.bounds[0] >= 0.5 and s.bounds[2] <= 3.5 and s.area > 8.9)
    True
    """
    eps = as_nonnegative(max_deviation, "max_deviation")
    if not isinstance(name, str):
        raise InvalidParameterError(f"name must be a string, got {name!r}")
    if isinstance(rings, np.ndarray) and rings.ndim == 2:
        rings = [rings]
    try:
        arrays = [np.asarray(r, dtype=np.float64) for r in rings]
    except (TypeError, ValueError):
        raise InvalidShapeError(f"{name} must be a sequence of (k, 2) rings of numbers") from None
    for k, r in enumerate(arrays):
        if r.ndim != 2 or r.shape[1] != 2:
            raise InvalidShapeError(f"{name}: ring {k} must have shape (k, 2), got {r.shape}")
    return _inner_shape(arrays, eps, name)


# ----------------------------------------------------------------------------- flattening

#: Default ``max_deviation`` of the SVG reader, relative to the drawing's extent.
DEFAULT_RELATIVE_DEVIATION = 1e-3


def _steps_for(M: float, eps: float, span: float = 1.0) -> int:
    """Chords on a parameter span so that ``h^2 M / 8 <= eps``."""
    if M <= 0:
        return 1
    n = int(math.ceil(span * math.sqrt(M / (8.0 * eps))))
    if n > _MAX_SAMPLES:
        raise InvalidParameterError(
            f"max_deviation {eps:.3g} needs {n} chords for one curve piece; "
            "use a larger max_deviation"
        )
    return max(n, 1)


def _bezier_points(ctrl: np.ndarray, eps: float) -> np.ndarray:
    """:func:`flatten_bezier` of trusted input (float (d + 1, 2), ``eps > 0``)."""
    deg = len(ctrl) - 1
    if deg <= 1:
        return ctrl[[0, -1]]
    dd = ctrl[2:] - 2 * ctrl[1:-1] + ctrl[:-2]
    M = deg * (deg - 1) * float(np.hypot(dd[:, 0], dd[:, 1]).max())
    n = _steps_for(M, eps)
    t = np.linspace(0.0, 1.0, n + 1)[:, None]
    # Bernstein form, exact at both ends
    pts = sum(math.comb(deg, k) * (1 - t) ** (deg - k) * t**k * ctrl[k] for k in range(deg + 1))
    pts[0], pts[-1] = ctrl[0], ctrl[-1]
    return pts


def flatten_bezier(control, max_deviation: float) -> np.ndarray:
    """Chord points of a Bézier curve, within ``max_deviation`` of it.

    ``|B''| <= d (d - 1) max_k |P_{k+2} - 2 P_{k+1} + P_k|`` for a curve of
    degree ``d``, so chords at ``m`` uniform parameters with
    ``h^2 |B''| / 8 <= max_deviation`` (``h = 1 / m``) stay within
    ``max_deviation`` of the curve at every parameter.

    Parameters
    ----------
    control : (d + 1, 2) array_like
        The control points, ``d >= 1`` (a line, a quadratic, a cubic...).
    max_deviation : float
        ``eps > 0``, in the units of the control points.

    Returns
    -------
    (m + 1, 2) float array
        The curve at the parameters ``k / m``; the first and last rows are
        the end control points, exactly.

    Raises
    ------
    InvalidParameterError
        Fewer than 2 control points or not finite, a bad ``max_deviation``,
        or more than two million chords needed.

    Examples
    --------
    >>> pts = flatten_bezier([[0, 0], [1, 2], [2, 0]], 0.01)
    >>> len(pts), pts[0].tolist(), pts[-1].tolist(), pts[5].tolist()
    (11, [0.0, 0.0], [2.0, 0.0], [1.0, 1.0])
    """
    eps = as_positive(max_deviation, "max_deviation")
    try:
        ctrl = np.array(control, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError("control must be numbers of shape (d + 1, 2)") from None
    if ctrl.ndim != 2 or ctrl.shape[1] != 2 or len(ctrl) < 2:
        raise InvalidParameterError(f"control must have shape (d + 1, 2) with d >= 1, got {ctrl.shape}")
    if not np.isfinite(ctrl).all():
        raise InvalidParameterError("control points must be finite")
    return _bezier_points(ctrl, eps)


def _check_max_deviation(max_deviation, extent: float) -> float:
    """``max_deviation`` checked, or the default for a drawing of this extent."""
    if max_deviation is None:
        return DEFAULT_RELATIVE_DEVIATION * extent
    return as_positive(max_deviation, "max_deviation")


def _numbers(values, count: int, name: str, form: str) -> tuple[float, ...]:
    """``count`` finite numbers (no booleans), or an error naming ``name``."""
    try:
        items = list(values)
    except TypeError:
        items = None
    if items is None or len(items) != count or not all(is_number(v) for v in items):
        raise InvalidParameterError(f"{name} must be {form}, {count} numbers, got {values!r}")
    out = tuple(float(v) for v in items)
    if not all(math.isfinite(v) for v in out):
        raise InvalidParameterError(f"{name} must be finite, got {values!r}")
    return out


# ----------------------------------------------------------------------------- SVG


def _svg_module():
    try:
        import svgelements
    except ImportError:  # pragma: no cover - installed in the dev environment
        raise MissingDependencyError(
            "reading SVG needs svgelements: pip install 'corral[svg]'"
        ) from None
    return svgelements


_SVG_NS = "http://www.w3.org/2000/svg"
#: A sub-path without ``Z`` whose end lies farther than this fraction of its
#: extent from its start is open (an error).  Nearer, the gap is rounding of
#: the transforms; the SVG fill closes it with a straight line, as the
#: polygon does, so nothing is lost.
_OPEN_GAP = 1e-9
#: The SVG elements read as shapes, in the order the ``index`` option counts them.
_SVG_SHAPE_TAGS = ("path", "rect", "circle", "ellipse", "line", "polyline", "polygon")
#: Attributes without which an element has no defined geometry.
_SVG_REQUIRED = {
    "rect": ("width", "height"),
    "circle": ("r",),
    "ellipse": ("rx", "ry"),
    "polygon": ("points",),
    "polyline": ("points",),
    "path": ("d",),
}
#: Required attributes that are lengths (numbers >= 0, optionally with a unit);
#: SVG 2 also lets them come from the element's ``style``.
_SVG_LENGTHS = ("width", "height", "r", "rx", "ry")
_SVG_LENGTH = re.compile(
    r"(?P<num>[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)\s*(?:px|pt|pc|mm|cm|in|em|ex|%)?"
)


def _svg_tag(el) -> str | None:
    """The local name of an element in the SVG namespace (or none), else None."""
    tag = el.tag
    if not isinstance(tag, str):  # comments and processing instructions
        return None
    if tag.startswith("{"):
        ns, _, local = tag[1:].partition("}")
        return local if ns == _SVG_NS else None
    return tag


def _svg_style(el) -> dict[str, str]:
    """The declarations of an element's own ``style`` attribute."""
    out = {}
    for decl in (el.get("style") or "").split(";"):
        key, sep, value = decl.partition(":")
        if sep:
            out[key.strip()] = value.strip()
    return out


def _check_svg_elements(root, name: str) -> None:
    """Every shape element of the document has the attributes its geometry needs.

    The raw XML is checked because the SVG library fills in defaults (a
    ``<rect>`` without a size would become the size of the document, a
    ``<circle>`` without ``r`` a unit circle).  A malformed element anywhere
    in the document is an error, whichever element is read.
    """
    root_tag = _svg_tag(root)
    if root_tag != "svg":
        raise InvalidShapeError(f"{name}: the root element is <{root_tag or root.tag}>, not <svg>")
    k = -1
    for el in root.iter():
        tag = _svg_tag(el)
        if tag not in _SVG_SHAPE_TAGS:
            continue
        k += 1
        required = _SVG_REQUIRED.get(tag, ())
        style = _svg_style(el) if any(a in _SVG_LENGTHS for a in required) else {}
        which = (f"<{tag} id={el.get('id')!r}>" if el.get("id")
                 else f"<{tag}> (shape element {k} in document order, no id)")
        for attr in required:
            raw = el.get(attr)
            if raw is None and attr in _SVG_LENGTHS:
                raw = style.get(attr)
            if raw is None:
                raise InvalidShapeError(f"{name}: {which} has no {attr!r} attribute")
            if attr not in _SVG_LENGTHS:
                continue
            m = _SVG_LENGTH.fullmatch(raw.strip())
            if m is None:
                raise InvalidShapeError(
                    f"{name}: {which} has {attr}={raw!r}, expected a length such as '10' or '2.5mm'"
                )
            if float(m.group("num")) < 0:
                raise InvalidShapeError(
                    f"{name}: {which} has {attr}={raw!r}, expected a length >= 0"
                )


def _parse_svg_xml(source, name: str):
    """The root element of an SVG file (a path) or text."""
    import xml.etree.ElementTree as ET

    try:
        if isinstance(source, str):
            return ET.fromstring(source)
        return ET.parse(source).getroot()
    except (ET.ParseError, OSError, ValueError) as exc:
        raise InvalidShapeError(f"{name} could not be parsed: {exc}") from None


def _svg_viewport_height(root, svg) -> float | None:
    """The document's height in output units, if the document states one."""
    if root.get("viewBox") is None and root.get("height") is None:
        return None
    try:
        h = float(svg.height)
    except (TypeError, ValueError):
        return None
    return h if math.isfinite(h) and h > 0 else None


def _svg_bbox_top(elements) -> float:
    """The largest y (picture coordinates) of the elements' bounding boxes."""
    tops = [float(b[3]) for b in (e.bbox() for e in elements) if b is not None]
    tops = [t for t in tops if math.isfinite(t)]
    return max(tops) if tops else 0.0


def _svg_subpaths(path, se) -> list[list]:
    """Split a reified svgelements Path into sub-paths of segments."""
    subs: list[list] = []
    cur: list = []
    for seg in path:
        if isinstance(seg, se.Move):
            if cur:
                subs.append(cur)
            cur = [seg]
        else:
            if not cur:
                cur = [se.Move(seg.start)]
            cur.append(seg)
    if cur:
        subs.append(cur)
    return subs


def _pt(p) -> np.ndarray:
    return np.array([float(p.x), float(p.y)])


def _flatten_svg_subpath(sub, se, eps: float, k: int, name: str) -> np.ndarray | None:
    pts = []
    start = None
    closed = False
    drawn = False
    for seg in sub:
        if isinstance(seg, se.Move):
            start = _pt(seg.end)
            pts.append(start[None])
            continue
        if isinstance(seg, se.Close):
            closed = True
            pts.append(_pt(seg.end)[None])
            break
        drawn = True
        if isinstance(seg, se.Line):
            pts.append(_pt(seg.end)[None])
        elif isinstance(seg, se.QuadraticBezier):
            c = np.array([_pt(seg.start), _pt(seg.control), _pt(seg.end)])
            pts.append(_bezier_points(c, eps)[1:])
        elif isinstance(seg, se.CubicBezier):
            c = np.array([_pt(seg.start), _pt(seg.control1), _pt(seg.control2), _pt(seg.end)])
            pts.append(_bezier_points(c, eps)[1:])
        elif isinstance(seg, se.Arc):
            c = _pt(seg.center)
            rmax = max(np.hypot(*(_pt(seg.prx) - c)), np.hypot(*(_pt(seg.pry) - c)))
            n = _steps_for(float(seg.sweep) ** 2 * rmax, eps)
            arc = np.array([_pt(seg.point(t)) for t in np.linspace(0, 1, n + 1)[1:]])
            arc[-1] = _pt(seg.end)
            pts.append(arc)
        else:  # pragma: no cover - svgelements has no other segment kinds
            raise InvalidShapeError(f"{name}: unsupported SVG segment {type(seg).__name__}")
    if not drawn:
        return None
    ring = np.concatenate(pts)
    if not closed:
        gap = float(np.hypot(*(ring[-1] - ring[0])))
        scale = float(np.ptp(ring, axis=0).max()) or 1.0
        if gap > _OPEN_GAP * scale:
            raise InvalidShapeError(
                f"{name}: sub-path {k} is open (ends {gap:.6g} from its start); "
                "close it with Z to describe a region"
            )
    return ring


def _svg_elements(path_or_string, se):
    """``(name, shape elements, picture height or None)`` of an SVG source.

    The height is the document's viewport height when the root states a
    ``height`` or a ``viewBox``; None otherwise (and for bare path data).
    """
    if isinstance(path_or_string, os.PathLike) or (
        isinstance(path_or_string, str)
        and not path_or_string.lstrip().startswith("<")
        and os.path.exists(path_or_string)
    ):
        name = f"svg file {os.fspath(path_or_string)!r}"
        source = os.fspath(path_or_string)
        root = _parse_svg_xml(Path(source), name)
    elif isinstance(path_or_string, str) and path_or_string.lstrip().startswith("<"):
        name = "svg text"
        source = io.StringIO(path_or_string)
        root = _parse_svg_xml(path_or_string, name)
    elif isinstance(path_or_string, str):
        try:
            return "svg path data", [se.Path(path_or_string)], None
        except Exception as exc:  # noqa: BLE001 - svgelements raises many kinds
            raise InvalidShapeError(f"svg path data could not be parsed: {exc}") from None
    else:
        raise InvalidParameterError(
            f"path_or_string must be a file path, SVG text or path data, got "
            f"{type(path_or_string).__name__}"
        )
    _check_svg_elements(root, name)
    try:
        svg = se.SVG.parse(source)
    except Exception as exc:  # noqa: BLE001 - svgelements raises many kinds
        raise InvalidShapeError(f"{name} could not be parsed: {exc}") from None
    elements = [e for e in svg.elements() if isinstance(e, se.Shape)]
    return name, elements, _svg_viewport_height(root, svg)


def read_svg(path_or_string, *, path_id: str | None = None, index: int = 0,
             max_deviation: float | None = None, flip_y: bool = True) -> Shape:
    """Read one closed path (or basic shape) of an SVG as an inner polygon.

    Parameters
    ----------
    path_or_string : str or os.PathLike
        An SVG file, SVG text (starting with ``<``), or path data (``"M 0 0 L ..."``).
    path_id : str, optional
        The ``id`` of the element to read.  Default: the ``index``-th shape.
    index : int
        Which shape element (path, rect, circle, ellipse, line, polyline,
        polygon) in document order, when ``path_id`` is not given.
    max_deviation : float, optional
        Flattening bound ``eps > 0``: the chords of every curve stay within
        ``eps`` of it, in user units after transforms (default
        :data:`DEFAULT_RELATIVE_DEVIATION` times the extent of the
        element's end points).  A polygon with curves is eroded by ``eps``,
        so it lies inside the true filled region.
    flip_y : bool
        True (default): world y points up, as for every reader.  SVG
        pictures are y-down, so a point at picture height ``v`` becomes
        ``y = H - v``: ``H`` is the document's height (its ``height``, else
        its ``viewBox`` height, in the units the drawing is scaled to), or,
        when the document states neither (and for bare path data), the
        largest ``v`` of the shape elements' bounding boxes, so that the
        drawing keeps ``y >= 0``.  The picture looks upright and matches
        :func:`read_image` of the same drawing rendered one pixel per unit.
        False: the picture's own y-down coordinates, unchanged.

    Returns
    -------
    Shape
        The largest connected part of the element's even-odd filled region,
        with group transforms applied, curves flattened and eroded.

    Raises
    ------
    InvalidShapeError
        No such element, an element without the attributes its geometry
        needs (a ``<rect>`` without ``width``, a ``<circle>`` without ``r``,
        an ``<ellipse>`` without ``rx`` or ``ry``, a ``<polygon>`` or
        ``<polyline>`` without ``points``, a ``<path>`` without ``d``, a
        negative or unreadable length; anywhere in the document), an open
        sub-path, a self-intersecting ring.
    InvalidParameterError
        A bad ``index``, ``max_deviation``, ``path_id`` or ``flip_y``.

    Examples
    --------
    >>> s = read_svg("M 0 0 L 4 0 L 4 3 L 0 3 Z", flip_y=False)
    >>> s.area
    12.0
    >>> disc = read_svg('<svg><circle cx="0" cy="0" r="1"/></svg>', max_deviation=1e-3)
    >>> bool(0.99 * np.pi < disc.area < np.pi)
    True

    A rectangle near the top of a 10 x 10 picture is near the top in y-up
    coordinates too:

    >>> doc = '<svg width="10" height="10"><rect x="1" y="1" width="4" height="2"/></svg>'
    >>> read_svg(doc).bounds
    (1.0, 7.0, 5.0, 9.0)
    """
    se = _svg_module()
    flip = as_bool(flip_y, "flip_y")
    if path_id is not None and not isinstance(path_id, str):
        raise InvalidParameterError(f"path_id must be a string, got {path_id!r}")
    name, elements, height = _svg_elements(path_or_string, se)
    if path_id is not None:
        found = [e for e in elements if getattr(e, "id", None) == path_id]
        if not found:
            ids = sorted(str(e.id) for e in elements if getattr(e, "id", None))
            raise InvalidShapeError(f"{name}: no shape with id {path_id!r} (ids: {ids})")
        el = found[0]
    else:
        k = as_int(index, "index", low=0)
        if k >= len(elements):
            raise InvalidShapeError(
                f"{name}: shape index {k!r} out of range, it has {len(elements)} shapes"
            )
        el = elements[k]
    path = se.Path(el)
    path.reify()
    subs = _svg_subpaths(path, se)
    # the default max_deviation scales with the extent of the end points
    ctrl = [_pt(p) for seg in path for p in (seg.start, seg.end) if p is not None]
    if not ctrl:
        raise InvalidShapeError(f"{name}: the element is empty")
    extent = float(np.ptp(np.array(ctrl), axis=0).max()) or 1.0
    eps = _check_max_deviation(max_deviation, extent)
    rings = []
    exact = True
    for k, sub in enumerate(subs):
        if any(isinstance(s, (se.QuadraticBezier, se.CubicBezier, se.Arc)) for s in sub):
            exact = False
        ring = _flatten_svg_subpath(sub, se, eps, k, name)
        if ring is not None:
            rings.append(ring)
    if not rings:
        raise InvalidShapeError(f"{name}: the element draws nothing")
    if flip:
        top = _svg_bbox_top(elements) if height is None else height
        rings = [np.c_[r[:, 0], top - r[:, 1]] for r in rings]
    return _inner_shape(rings, 0.0 if exact else eps, name)


# ----------------------------------------------------------------------------- images

#: pillow modes converted on reading: 1-bit to grey levels (so that "auto"
#: decides by brightness, not by True = white), palettes and premultiplied
#: alpha to RGBA, padded and other colour spaces to RGB.
_PIL_CONVERT = {"1": "L", "P": "RGBA", "PA": "RGBA", "RGBa": "RGBA", "La": "LA",
                "RGBX": "RGB", "CMYK": "RGB", "YCbCr": "RGB", "LAB": "RGB", "HSV": "RGB"}
_FOREGROUNDS = ("auto", "dark", "light", "nonzero", "opaque")
_IMAGE_SHAPE = "image must be (h, w) or (h, w, c) with c = 1, 2, 3 or 4 channels, got shape {}"


def _load_image(path_or_array) -> np.ndarray:
    if isinstance(path_or_array, (str, os.PathLike)):
        p = Path(path_or_array)
        if not p.exists():
            raise InvalidShapeError(f"image file {str(p)!r} does not exist")
        try:
            from PIL import Image
        except ImportError:  # pragma: no cover
            raise MissingDependencyError("reading images needs pillow: pip install 'corral[image]'") from None
        try:
            with Image.open(p) as im:
                im.load()
                if im.mode in _PIL_CONVERT:
                    im = im.convert(_PIL_CONVERT[im.mode])
                arr = np.asarray(im)
        except Exception as exc:  # noqa: BLE001 - PIL raises many kinds
            raise InvalidShapeError(f"image file {str(p)!r} could not be read: {exc}") from None
        return arr
    return np.asarray(path_or_array)


def _opaque_mask(alpha: np.ndarray) -> np.ndarray:
    """Pixels at least half opaque: alpha >= half the integer type's full
    scale, or >= 0.5 for float alpha in [0, 1]."""
    if alpha.dtype.kind in "ui":
        return alpha.astype(np.float64) >= 0.5 * float(np.iinfo(alpha.dtype).max)
    return alpha.astype(np.float64) >= 0.5


def _check_foreground(foreground, boolean: bool) -> None:
    if isinstance(foreground, (bool, np.bool_)) or (
        isinstance(foreground, str) and foreground in ("true", "false")
    ):
        if not boolean:
            raise InvalidParameterError(
                f"foreground={foreground!r} picks the True/False pixels of a boolean array; "
                "for this image use 'auto', 'dark', 'light', 'nonzero' or 'opaque'"
            )
        return
    if not (isinstance(foreground, str) and foreground in _FOREGROUNDS):
        raise InvalidParameterError(
            f"foreground must be one of 'auto', 'dark', 'light', 'nonzero', 'opaque', "
            f"True, False; got {foreground!r}"
        )


def _foreground_mask(img: np.ndarray, foreground) -> np.ndarray:
    """The object's pixels; the rules are those of :func:`read_image`."""
    if img.size == 0 or img.ndim < 2 or min(img.shape[:2]) == 0:
        raise InvalidShapeError(f"image is empty (shape {img.shape})")
    boolean = img.dtype == bool and img.ndim == 2
    _check_foreground(foreground, boolean)
    if boolean:
        if isinstance(foreground, (bool, np.bool_)):
            return img if foreground else ~img
        if foreground in ("auto", "true", "false"):
            return img if foreground != "false" else ~img
    alpha = None
    if img.ndim == 3:
        if img.shape[2] not in (1, 2, 3, 4):
            raise InvalidShapeError(_IMAGE_SHAPE.format(img.shape))
        if img.shape[2] in (2, 4):  # grey + alpha, RGB + alpha
            img, alpha = img[..., :-1], img[..., -1]
        gray = img.astype(np.float64).mean(axis=2)
    elif img.ndim == 2:
        gray = img.astype(np.float64)
    else:
        raise InvalidShapeError(_IMAGE_SHAPE.format(img.shape))
    if not np.isfinite(gray).all() or (alpha is not None
                                       and not np.isfinite(alpha.astype(np.float64)).all()):
        raise InvalidShapeError("image has non-finite values")
    if foreground == "opaque":
        if alpha is None:
            raise InvalidParameterError(
                "foreground='opaque' needs an image with an alpha channel (RGBA or grey + alpha)"
            )
        return _opaque_mask(alpha)
    # with a varying alpha channel, transparent pixels are never the object
    opaque = None if alpha is None or alpha.min() == alpha.max() else _opaque_mask(alpha)
    if opaque is not None and foreground == "auto":
        return opaque
    seen = gray if opaque is None else gray[opaque]
    if seen.size == 0:
        return np.zeros(gray.shape, dtype=bool)
    lo, hi = float(seen.min()), float(seen.max())
    mid = 0.5 * (lo + hi)
    if foreground == "dark":
        mask = gray < mid
    elif foreground == "light":
        mask = gray > mid
    elif foreground == "nonzero":
        mask = gray != 0
    elif lo == hi:  # "auto" on a uniform image
        mask = np.zeros(gray.shape, dtype=bool)
    else:  # "auto": the class that does not dominate the border
        border = np.concatenate([gray[0], gray[-1], gray[:, 0], gray[:, -1]])
        light_border = np.mean(border > mid) >= 0.5
        mask = gray < mid if light_border else gray > mid
    return mask if opaque is None else mask & opaque


def _remove_pinches(mask: np.ndarray) -> np.ndarray:
    """Drop pixels until no two foreground pixels touch only at a corner."""
    m = mask.copy()
    for _ in range(m.size + 1):
        a, b = m[:-1, :-1], m[:-1, 1:]
        c, d = m[1:, :-1], m[1:, 1:]
        p1 = a & d & ~b & ~c  # [[1, 0], [0, 1]]
        p2 = b & c & ~a & ~d  # [[0, 1], [1, 0]]
        if not (p1.any() or p2.any()):
            return m
        i, j = np.nonzero(p1)
        m[i, j] = False  # drop the upper-left pixel of each pinch
        i, j = np.nonzero(p2)
        m[i, j + 1] = False  # drop the upper-right pixel
    return m  # pragma: no cover


def _trace_pixels(mask: np.ndarray) -> list[np.ndarray]:
    """Boundary rings (interior on the left) of the union of True pixels.

    Pixel ``(i, j)`` is the square ``[j, j + 1] x [H - 1 - i, H - i]``.  The
    mask must be pinch-free, so every corner has at most one outgoing edge.
    Collinear vertices are dropped.
    """
    H, W = mask.shape
    m = np.pad(mask, 1)
    # x = j, y = H - i in corner coordinates; pixel (i, j) has corners
    # (j, H-1-i) .. (j+1, H-i).  Edges oriented with the pixel on the left.
    inner = m[1:-1, 1:-1]
    edges = []
    ii, jj = np.nonzero(inner & ~m[2:, 1:-1])  # bottom side, left to right
    edges.append(np.c_[jj, H - 1 - ii, jj + 1, H - 1 - ii])
    ii, jj = np.nonzero(inner & ~m[1:-1, 2:])  # right side, upward
    edges.append(np.c_[jj + 1, H - 1 - ii, jj + 1, H - ii])
    ii, jj = np.nonzero(inner & ~m[:-2, 1:-1])  # top side, right to left
    edges.append(np.c_[jj + 1, H - ii, jj, H - ii])
    ii, jj = np.nonzero(inner & ~m[1:-1, :-2])  # left side, downward
    edges.append(np.c_[jj, H - ii, jj, H - 1 - ii])
    e = np.concatenate(edges).astype(np.int64)
    key = lambda x, y: x * (H + 3) + y  # noqa: E731
    nxt = {int(k): idx for idx, k in enumerate(key(e[:, 0], e[:, 1]))}
    end_keys = key(e[:, 2], e[:, 3])
    used = np.zeros(len(e), dtype=bool)
    rings = []
    for s in range(len(e)):
        if used[s]:
            continue
        ring = []
        k = s
        while not used[k]:
            used[k] = True
            ring.append(e[k, :2])
            k = nxt[int(end_keys[k])]
        r = np.array(ring, dtype=np.float64)
        # drop collinear vertices (axis-aligned: direction unchanged)
        turn = cross(np.roll(r, 1, axis=0), r, np.roll(r, -1, axis=0))
        rings.append(r[turn != 0])
    return rings


def _mask_to_shape(mask: np.ndarray, pixel_size: float, component, name: str,
                   flip_y: bool = True) -> Shape:
    """The traced component of ``mask``, y up (``flip_y``) or y down as the rows."""
    from scipy import ndimage

    if not mask.any():
        raise InvalidShapeError(f"{name}: no foreground pixels")
    mask = _remove_pinches(mask)
    four = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]])
    labels, n = ndimage.label(mask, structure=four)
    if n == 0:  # pragma: no cover - a pinch-free non-empty mask has pixels
        raise InvalidShapeError(f"{name}: no foreground pixels")
    sizes = np.bincount(labels.ravel())[1:]
    if component == "largest":
        lab = int(np.argmax(sizes)) + 1
    elif (isinstance(component, (int, np.integer)) and not isinstance(component, (bool, np.bool_))
          and 0 <= component < n):
        order = np.argsort(-sizes, kind="stable")
        lab = int(order[component]) + 1
    else:
        raise InvalidParameterError(
            f"component must be 'largest' or an index in [0, {n}) (by decreasing size), "
            f"got {component!r}"
        )
    rings = _trace_pixels(labels == lab)
    if not flip_y:  # row i spans y in [i, i + 1]: the picture's own y-down coordinates
        rings = [np.c_[r[:, 0], mask.shape[0] - r[:, 1]] for r in rings]
    k = int(np.argmax([abs(signed_area(r)) for r in rings]))  # the outer ring encloses the most
    ext = rings[k] * pixel_size
    holes = [r * pixel_size for i, r in enumerate(rings) if i != k]
    return as_shape({"exterior": ext, "holes": holes}, name=name)


def _check_pixel_size(pixel_size) -> float:
    return as_positive(pixel_size, "pixel_size")


def read_image(path_or_array, *, foreground="auto", pixel_size: float = 1.0,
               component="largest", flip_y: bool = True, tolerance: float = 0.0) -> Shape:
    """The outline of one connected component of an image's foreground.

    Parameters
    ----------
    path_or_array : str, os.PathLike or (h, w) / (h, w, c) array
        An image file (PNG, JPEG, BMP, TIFF, GIF... read with pillow) or an
        array with ``c`` = 1 (grey), 2 (grey + alpha), 3 (RGB) or 4 (RGBA)
        channels.  A 1-bit file is read as grey levels (black 0, white 255);
        palette files become RGBA (their transparency is the alpha channel).
    foreground : {"auto", "dark", "light", "nonzero", "opaque"} or bool
        Which pixels are the object.  Alpha is "opaque" when it is at least
        half the full scale (``>= 128`` for 8 bits, ``>= 0.5`` for float
        images, whose alpha is taken in ``[0, 1]``); grey is the mean of the
        colour channels.

        * ``"auto"`` (default): the True pixels of a boolean array;
          otherwise, when the image has an alpha channel that is not
          constant, the opaque pixels, whatever the colour under the
          transparent ones; otherwise the class (darker or lighter than the
          middle grey level) that does not dominate the image border.
        * ``"dark"`` / ``"light"``: darker / lighter than the middle of the
          darkest and lightest grey levels.
        * ``"nonzero"``: grey level not 0.
        * ``"opaque"``: the opaque pixels (needs an alpha channel).
        * ``True`` / ``False``: the True / False pixels of a boolean array.

        With a non-constant alpha channel, ``"dark"``, ``"light"`` and
        ``"nonzero"`` look at the opaque pixels only (the grey levels are
        those of the opaque pixels, and a transparent pixel is never the
        object), e.g. to pick a dark object drawn on an opaque light card
        that itself lies on a transparent background.
    pixel_size : float
        Side of a pixel in world units, > 0.
    component : "largest" or int
        The 4-connected component to keep: the largest, or the ``k``-th by
        decreasing pixel count.
    flip_y : bool
        True (default): world y points up, as for every reader: the image
        is upright, a point at picture row coordinate ``v`` (rows counted
        from the top, times ``pixel_size``) becomes ``y = H - v`` with ``H``
        the image height ``h * pixel_size``, the same mapping as
        :func:`read_svg`.  False: the picture's y-down coordinates,
        ``y = v``.
    tolerance : float
        In pixels, ``>= 0``.  0 (default): the exact outline.  Above: a
        coarser outline with fewer vertices, still inside the exact one and
        within ``tolerance`` pixels of it (:func:`corral.simplify.inner`,
        checked exactly), to trade vertices for speed knowingly.

    Returns
    -------
    Shape
        Exactly the union of the component's closed pixel squares (holes
        included), pixel ``(i, j)`` (row ``i`` from the top) being
        ``[j, j + 1] x [h - 1 - i, h - i]`` times ``pixel_size`` (y up), or
        ``[j, j + 1] x [i, i + 1]`` times ``pixel_size`` with
        ``flip_y=False``.  Pixels that touch the rest only at a corner are
        dropped first, so the rings are simple.  With ``tolerance`` a
        polygon inside that union (holes grown).

    Raises
    ------
    InvalidShapeError
        An empty or unreadable image, no foreground.
    InvalidParameterError
        A bad ``foreground``, ``pixel_size``, ``component`` or ``flip_y``.

    Examples
    --------
    >>> img = np.zeros((4, 5), dtype=bool)
    >>> img[1:3, 1:4] = True
    >>> s = read_image(img, pixel_size=0.5)
    >>> s.area, s.bounds
    (1.5, (0.5, 0.5, 2.0, 1.5))

    A transparent background, whatever its colour, is not the object:

    >>> rgba = np.zeros((4, 5, 4), dtype=np.uint8)
    >>> rgba[1, 1:4] = (0, 0, 0, 255)  # one opaque black row near the top
    >>> read_image(rgba).bounds
    (1.0, 2.0, 4.0, 3.0)
    >>> read_image(rgba, flip_y=False).bounds
    (1.0, 1.0, 4.0, 2.0)

    A staircase edge, coarser but inside:

    >>> yy, xx = np.mgrid[:200, :200]
    >>> disc = (xx - 99.5) ** 2 + (yy - 99.5) ** 2 < 90 ** 2
    >>> exact, coarse = read_image(disc), read_image(disc, tolerance=2.0)
    >>> exact.n_vertices, coarse.n_vertices
    (420, 76)
    >>> bool(exact.geometry.covers(coarse.geometry))
    True
    """
    s = _check_pixel_size(pixel_size)
    flip = as_bool(flip_y, "flip_y")
    tol = as_nonnegative(tolerance, "tolerance")
    img = _load_image(path_or_array)
    name = f"image {os.fspath(path_or_array)!r}" if isinstance(path_or_array, (str, os.PathLike)) else "image"
    mask = _foreground_mask(img, foreground)
    shape = _mask_to_shape(mask, s, component, name, flip)
    if tol > 0:
        from .simplify import inner

        shape = inner(shape, tol * s).shape
    return shape


# ----------------------------------------------------------------------------- curves


def _call_curve(func, t: np.ndarray) -> np.ndarray:
    try:
        with np.errstate(all="ignore"):
            out = np.asarray(func(t), dtype=np.float64)
        vectorized = out.shape in ((len(t), 2), (2, len(t)))
    except Exception:  # noqa: BLE001 - fall back to scalar calls
        vectorized = False
    if vectorized:
        pts = out if out.shape == (len(t), 2) else out.T
        if len(t) == 2 and out.shape == (2, 2):
            # ambiguous: evaluate pointwise
            pts = np.array([np.asarray(func(float(x)), dtype=np.float64) for x in t])
    else:
        try:
            with np.errstate(all="ignore"):
                pts = np.array([np.asarray(func(float(x)), dtype=np.float64) for x in t])
        except (TypeError, ValueError) as exc:
            raise InvalidParameterError(f"func must map t to (x, y): {exc}") from None
        if pts.shape != (len(t), 2):
            raise InvalidParameterError(f"func must map t to (x, y), got values of shape {pts.shape[1:]}")
    bad = ~np.isfinite(pts).all(axis=1)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise InvalidParameterError(f"func returned a non-finite point {pts[k].tolist()} at t={t[k]!r}")
    return pts


def from_curve(func, *, max_deviation: float, lipschitz: float | None = None,
               second_derivative: float | None = None,
               t_range: tuple[float, float] = (0.0, 1.0)) -> Shape:
    """The inner polygon of the region bounded by a closed parametric curve.

    Parameters
    ----------
    func : callable
        ``t -> (x, y)``; vectorized (``(k,) -> (k, 2)`` or ``(2, k)``) or
        scalar.  ``func(t_range[0]) == func(t_range[1])`` (closed).
    max_deviation : float
        ``eps > 0``: the chord polyline is within ``eps`` of the curve at
        every parameter, and the polygon is then eroded by ``eps``.
    lipschitz : float, optional
        ``L >= sup |gamma'(t)|`` (speed bound); chords of parameter length
        ``h = 2 eps / L`` (``|gamma - pi| <= h L / 2``).
    second_derivative : float, optional
        ``M >= sup |gamma''(t)|`` (for an arc-length parameter, a curvature
        bound); chords of ``h = sqrt(8 eps / M)``.  Give one of the two;
        with both the coarser admissible step is used.
    t_range : (float, float)
        The parameter interval.

    Returns
    -------
    Shape
        Inside the region of winding number 1 of the curve (the interior of
        a simple curve), guaranteed under the stated bound.

    Raises
    ------
    InvalidParameterError
        No bound, a bad ``max_deviation``, a non-finite value of ``func``.
    InvalidShapeError
        The curve is not closed, or its polygon intersects itself.

    Examples
    --------
    >>> circle = lambda t: np.c_[np.cos(t), np.sin(t)]
    >>> s = from_curve(circle, max_deviation=1e-3, second_derivative=1.0,
    ...                t_range=(0, 2 * np.pi))
    >>> bool(s.geometry.buffer(0).within(__import__("shapely").Point(0, 0).buffer(1.0, 256)))
    True
    """
    if not callable(func):
        raise InvalidParameterError(f"func must be a callable t -> (x, y), got {type(func).__name__}")
    eps = as_positive(max_deviation, "max_deviation")
    t0, t1 = _numbers(t_range, 2, "t_range", "(t0, t1)")
    if not t1 > t0:
        raise InvalidParameterError(f"t_range must be finite with t0 < t1, got {t_range!r}")
    span = t1 - t0
    steps = []
    for nm, val in (("lipschitz", lipschitz), ("second_derivative", second_derivative)):
        if val is None:
            continue
        v = as_nonnegative(val, nm)
        if nm == "lipschitz":
            steps.append(int(math.ceil(span * v / (2 * eps))) if v > 0 else 1)
        else:
            steps.append(_steps_for(v, eps, span))
    if not steps:
        raise InvalidParameterError(
            "from_curve needs a bound to certify the polygon: pass lipschitz= "
            "(sup |gamma'|) or second_derivative= (sup |gamma''|)"
        )
    n = max(3, min(steps))
    if n > _MAX_SAMPLES:
        raise InvalidParameterError(
            f"max_deviation {eps:.3g} needs {n} chords; use a larger max_deviation")
    t = np.linspace(t0, t1, n + 1)
    pts = _call_curve(func, t)
    gap = float(np.hypot(*(pts[-1] - pts[0])))
    if gap > eps:
        raise InvalidShapeError(
            f"curve is not closed: func(t1) is {gap:.6g} from func(t0) (max_deviation {eps:.3g})"
        )
    return _inner_shape([pts[:-1]], eps, "curve")


def from_implicit(f, box, resolution: int = 256, *, lipschitz: float | None = None) -> Shape:
    """The inner polygon of the region ``f(x, y) <= 0`` inside a box.

    Parameters
    ----------
    f : callable
        ``f(X, Y)`` on arrays (or scalars, then called point by point).
    box : (xmin, ymin, xmax, ymax)
        The region must lie strictly inside the box.
    resolution : int
        Grid cells along the longer side of the box.
    lipschitz : float, optional
        ``L >= sup |grad f|``.  With it the result is *certified*: the union
        of grid cells with ``f(center) < -L * half_diagonal``.  Without it,
        the marching-squares contour of ``f = 0`` eroded by one cell
        diagonal; inner only if the grid resolves the region (no feature of
        the boundary smaller than a cell).

    Returns
    -------
    Shape
        The largest connected part.

    Raises
    ------
    InvalidParameterError
        Bad box or resolution, a non-finite value of ``f``.
    InvalidShapeError
        The region is empty on the grid or touches the box.

    Examples
    --------
    >>> disc = from_implicit(lambda x, y: x**2 + y**2 - 1, (-2, -2, 2, 2), 200, lipschitz=4.0)
    >>> bool(disc.geometry.within(__import__("shapely").Point(0, 0).buffer(1.0, 256)))
    True
    """
    if not callable(f):
        raise InvalidParameterError(f"f must be a callable (x, y) -> value, got {type(f).__name__}")
    x0, y0, x1, y1 = _numbers(box, 4, "box", "(xmin, ymin, xmax, ymax)")
    if not (x1 > x0 and y1 > y0):
        raise InvalidParameterError(f"box must be finite with xmin < xmax, ymin < ymax, got {box!r}")
    resolution = as_int(resolution, "resolution", low=4, high=8192)
    L = None if lipschitz is None else as_nonnegative(lipschitz, "lipschitz")
    h = max(x1 - x0, y1 - y0) / resolution
    nx, ny = max(2, int(math.ceil((x1 - x0) / h))), max(2, int(math.ceil((y1 - y0) / h)))

    if L is not None:
        return _implicit_certified(f, (x0, y0), (nx, ny), h, L)
    return _implicit_contour(f, (x0, y0), (nx, ny), h)


def _evaluate_implicit(f, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """``f`` on the grid ``(X, Y)`` (vectorized, else point by point), finite."""
    with np.errstate(all="ignore"):  # a NaN of f is reported below, clearly
        try:
            V = np.asarray(f(X, Y), dtype=np.float64)
            if V.shape != X.shape:
                V = np.broadcast_to(V, X.shape).copy()
        except Exception:  # noqa: BLE001 - scalar fallback
            V = np.array([float(f(a, b)) for a, b in zip(X.ravel(), Y.ravel())]).reshape(X.shape)
    if not np.isfinite(V).all():
        k = np.argwhere(~np.isfinite(V))[0]
        raise InvalidParameterError(
            f"f returned a non-finite value at (x, y) = ({X[tuple(k)]:.6g}, {Y[tuple(k)]:.6g})"
        )
    return V


def _implicit_certified(f, origin, cells, h: float, L: float) -> Shape:
    """The union of the grid cells where ``f(center) < -L * half_diagonal``."""
    (x0, y0), (nx, ny) = origin, cells
    # cell centers; row i from the top so the mask is image-like
    xc = x0 + (np.arange(nx) + 0.5) * h
    yc = y0 + (np.arange(ny)[::-1] + 0.5) * h
    V = _evaluate_implicit(f, *np.meshgrid(xc, yc))
    mask = V < -L * h * math.sqrt(0.5)
    if not mask.any():
        raise InvalidShapeError("implicit region: no grid cell is certainly inside (f <= 0); "
                                "raise resolution or check f and the box")
    s = _mask_to_shape(mask, 1.0, "largest", "implicit region")
    return as_shape({"exterior": s.exterior * h + [x0, y0],
                     "holes": [r * h + [x0, y0] for r in s.holes]}, name="implicit region")


def _implicit_contour(f, origin, cells, h: float) -> Shape:
    """The marching-squares contour of ``f = 0``, eroded by one cell diagonal."""
    from skimage import measure

    (x0, y0), (nx, ny) = origin, cells
    xs = x0 + np.arange(nx + 1) * h
    ys = y0 + np.arange(ny + 1) * h
    V = _evaluate_implicit(f, *np.meshgrid(xs, ys))  # rows = y
    if (V <= 0).all():
        raise InvalidShapeError("implicit region covers the whole box; enlarge the box")
    if not (V < 0).any():
        raise InvalidShapeError("implicit region is empty on the grid (f > 0 at every sample)")
    edge = np.concatenate([V[0], V[-1], V[:, 0], V[:, -1]])
    if (edge <= 0).any():
        raise InvalidShapeError("implicit region touches the box; enlarge the box")
    rings = []
    for c in measure.find_contours(V, 0.0):
        ring = np.c_[x0 + c[:, 1] * h, y0 + c[:, 0] * h]
        if len(ring) >= 4:
            rings.append(ring)
    return _inner_shape(rings, h * math.sqrt(2.0), "implicit region")


# ----------------------------------------------------------------------------- dispatch


def _read_json(path: Path):
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise InvalidShapeError(f"json file {str(path)!r} could not be read: {exc}") from None
    if isinstance(data, dict) and data.get("type") in ("Feature", "FeatureCollection", "Polygon",
                                                       "MultiPolygon"):
        return _geojson_geometry(data, str(path))
    if isinstance(data, dict) and "exterior" not in data:
        raise InvalidShapeError(
            f"json file {str(path)!r}: expected [[x, y], ...] or "
            "{\"exterior\": [...], \"holes\": [...]}"
        )
    return data


def _geojson_geometry(data, where: str):
    import shapely.geometry

    kind = data.get("type") if isinstance(data, dict) else None
    if kind == "FeatureCollection":
        feats = [f for f in data.get("features", []) if f.get("geometry")]
        polys = [f for f in feats if f["geometry"].get("type") in ("Polygon", "MultiPolygon")]
        if len(polys) != 1:
            raise InvalidShapeError(
                f"{where}: a FeatureCollection must hold exactly one polygon, it has {len(polys)}"
            )
        data = polys[0]["geometry"]
    elif kind == "Feature":
        data = data.get("geometry") or {}
    if not isinstance(data, dict) or data.get("type") not in ("Polygon", "MultiPolygon"):
        got = data.get("type") if isinstance(data, dict) else type(data).__name__
        raise InvalidShapeError(f"{where}: expected a Polygon geometry, got {got}")
    try:
        return shapely.geometry.shape(data)
    except Exception as exc:  # noqa: BLE001
        raise InvalidShapeError(f"{where}: bad polygon coordinates: {exc}") from None


def read_shape(path, **options) -> Shape:
    """Read an object from a file, dispatching on the suffix.

    Parameters
    ----------
    path : str or os.PathLike
        ``.json`` (``[[x, y], ...]`` or ``{"exterior": ..., "holes": ...}``),
        ``.wkt``, ``.geojson`` (a Feature, a FeatureCollection of one polygon,
        or a bare Polygon), ``.svg`` (see :func:`read_svg`), or an image
        (``.png .jpg .jpeg .bmp .tif .tiff .gif``, see :func:`read_image`).
    **options
        Passed to :func:`read_svg` (``path_id``, ``index``, ``max_deviation``,
        ``flip_y``) or :func:`read_image` (``foreground``, ``pixel_size``,
        ``component``, ``flip_y``).  An option given as None is left out (the
        reader's default applies); any other option that does not apply to
        the format is an error whose message lists the allowed keywords.
        ``flip_y`` (default True) gives both picture formats the same y-up
        convention, see the module notes; polygon formats are read as they
        are, already in world coordinates.

    Returns
    -------
    Shape
        Validated, inside the true object (exact for polygon formats).

    Raises
    ------
    InvalidShapeError
        Unknown suffix, missing or malformed file.
    InvalidParameterError
        An option the format does not take.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "tri.wkt"
    >>> _ = p.write_text("POLYGON ((0 0, 2 0, 0 2, 0 0))")
    >>> read_shape(p).area
    2.0
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in SHAPE_SUFFIXES:
        raise InvalidShapeError(
            f"cannot read {str(p)!r}: suffix {suffix!r} not one of {', '.join(SHAPE_SUFFIXES)}"
        )
    if not p.exists():
        raise InvalidShapeError(f"shape file {str(p)!r} does not exist")
    allowed = {
        ".svg": {"path_id", "index", "max_deviation", "flip_y"},
    }.get(suffix, {"foreground", "pixel_size", "component", "flip_y"} if suffix in IMAGE_SUFFIXES
          else set())
    extra = {k for k, v in options.items() if v is not None} - allowed
    if extra:
        raise InvalidParameterError(
            f"option(s) {sorted(extra)} do not apply to {suffix} files "
            f"(allowed: {sorted(allowed) or 'none'})"
        )
    opts = {k: v for k, v in options.items() if v is not None}
    name = f"shape file {str(p)!r}"
    if suffix == ".svg":
        return read_svg(p, **opts)
    if suffix in IMAGE_SUFFIXES:
        return read_image(p, **opts)
    if suffix == ".wkt":
        import shapely

        try:
            geom = shapely.from_wkt(p.read_text().strip())
        except Exception as exc:  # noqa: BLE001 - GEOS parse errors
            raise InvalidShapeError(f"{name}: bad WKT: {exc}") from None
        return as_shape(geom, name=name)
    if suffix == ".geojson":
        try:
            data = json.loads(p.read_text())
        except (OSError, ValueError) as exc:
            raise InvalidShapeError(f"{name}: bad JSON: {exc}") from None
        return as_shape(_geojson_geometry(data, name), name=name)
    return as_shape(_read_json(p), name=name)
