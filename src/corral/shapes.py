"""The shape model: validated polygons with holes, point sets and poses.

Everything that enters corral passes through this module once.  Inside, a
shape is a :class:`Shape`: an exterior ring as a ``(n, 2)`` float64 array in
counter-clockwise order without a repeated closing vertex, and holes as
``(m, 2)`` arrays in clockwise order (interior on the left of every ring).

Poses are ``(x, y, theta)`` and act on the *given* coordinates:
``world = R(theta) @ p + (x, y)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ._geometry import geos_flags_dropped, signed_area
from .errors import InvalidParameterError, InvalidShapeError

#: Above this many edges, :meth:`Shape.boundary_distance` finds the nearest
#: edge through a tree (GEOS STRtree), below it compares every edge.
TREE_EDGES = 400
#: Point-edge pairs compared at once by the all-edges distance.
_DISTANCE_CHUNK = 2_000_000

__all__ = [
    "TREE_EDGES",
    "Shape",
    "as_points",
    "as_pose",
    "as_shape",
    "signed_area",
    "to_frame",
    "transform_points",
]


def _as_float_array(obj, name: str) -> np.ndarray:
    try:
        arr = np.asarray(obj, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise InvalidShapeError(f"{name} must be numbers of shape (n, 2): {exc}") from None
    if arr.size == 0:
        arr = arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise InvalidShapeError(f"{name} must have shape (n, 2), got {arr.shape}")
    if not np.isfinite(arr).all():  # locate the bad row only on failure
        row = int(np.flatnonzero(~np.isfinite(arr).all(axis=1))[0])
        kind = "NaN" if np.isnan(arr[row]).any() else "infinite"
        raise InvalidShapeError(f"{name}: row {row} is {kind}")
    return arr


def _clean_ring(arr: np.ndarray, name: str) -> np.ndarray:
    """Drop a repeated closing vertex and consecutive duplicates; check >= 3."""
    if len(arr) == 0:
        raise InvalidShapeError(f"{name}: 0 distinct vertices, need >= 3")
    keep = np.ones(len(arr), dtype=bool)
    keep[1:] = (arr[1:] != arr[:-1]).any(axis=1)
    arr = arr[keep]
    while len(arr) > 1 and (arr[-1] == arr[0]).all():
        arr = arr[:-1]
    n_distinct = len(np.unique(arr, axis=0))
    if n_distinct < 3:
        raise InvalidShapeError(f"{name}: {n_distinct} distinct vertices, need >= 3")
    return arr


def _ring_area_checked(ring: np.ndarray, name: str) -> float:
    """Signed area; zero area of a collinear ring is reported here, zero area
    of a crossing ring (a bow-tie) is left to the simplicity test."""
    area = signed_area(ring)
    extent = float(np.ptp(ring, axis=0).max())
    if not abs(area) > 1e-14 * extent * extent:
        d = ring - ring[0]
        e = d[np.argmax(np.hypot(d[:, 0], d[:, 1]))]
        off = np.abs(e[0] * d[:, 1] - e[1] * d[:, 0]).max()
        if off <= 1e-14 * extent * extent:
            raise InvalidShapeError(f"{name} has zero area")
    return area


def _find_self_intersection(rings: list[np.ndarray]):
    from ._simple import find_self_intersection

    return find_self_intersection(rings)


def _point_in_ring(points: np.ndarray, ring: np.ndarray) -> np.ndarray:
    """Even-odd test of ``points`` (k, 2) against one ring (vectorized)."""
    import shapely

    return shapely.contains_xy(shapely.Polygon(ring), points[:, 0], points[:, 1])


@dataclass(frozen=True, eq=False)
class Shape:
    """A validated polygonal object, possibly with holes.

    Build one with :func:`as_shape`; the constructor does not validate.

    Attributes
    ----------
    exterior : (n, 2) float64 array
        The outer ring, counter-clockwise, no repeated closing vertex.
    holes : tuple of (m, 2) float64 arrays
        The holes, each clockwise, inside the exterior and pairwise disjoint.
    """

    exterior: np.ndarray
    holes: tuple[np.ndarray, ...] = field(default=())

    @cached_property
    def area(self) -> float:
        """Area of the object (exterior minus holes)."""
        return signed_area(self.exterior) + sum(signed_area(h) for h in self.holes)

    @cached_property
    def bounds(self) -> tuple[float, float, float, float]:
        """``(xmin, ymin, xmax, ymax)`` of the exterior."""
        lo = self.exterior.min(axis=0)
        hi = self.exterior.max(axis=0)
        return (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))

    @cached_property
    def is_convex(self) -> bool:
        """True when the object has no holes and no reflex vertex."""
        if self.holes:
            return False
        p = self.exterior
        e = np.roll(p, -1, axis=0) - p
        cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
        return bool((cross >= 0).all())

    @property
    def n_vertices(self) -> int:
        """Number of vertices over all rings."""
        return len(self.exterior) + sum(len(h) for h in self.holes)

    @cached_property
    def geometry(self):
        """The shape as a :class:`shapely.Polygon` (built once, cached)."""
        import shapely

        return shapely.Polygon(self.exterior, list(self.holes))

    @cached_property
    def edges(self) -> tuple[np.ndarray, np.ndarray]:
        """Start and end points (m, 2) of every edge of every ring."""
        rings = [self.exterior, *self.holes]
        return (np.concatenate(rings),
                np.concatenate([np.roll(x, -1, axis=0) for x in rings]))

    @cached_property
    def edge_tree(self):
        """A GEOS STRtree of every edge (as segments), built once."""
        import shapely

        a, b = self.edges
        return shapely.STRtree(shapely.linestrings(np.stack([a, b], axis=1)))

    def boundary_distance(self, points) -> np.ndarray:
        """Distance of points (k, 2) to the boundary (every ring).

        Up to :data:`TREE_EDGES` edges every edge is measured, above it the
        nearest edge comes from :attr:`edge_tree` (``O(log n)`` a point near
        the boundary); both measure point-segment distances exactly up to
        rounding.

        >>> as_shape([[0, 0], [2, 0], [2, 2], [0, 2]]).boundary_distance([[1, 0.5]]).tolist()
        [0.5]
        """
        from ._geometry import point_segment_distance

        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        if not len(pts):
            return np.zeros(0)
        a, b = self.edges
        if len(a) > TREE_EDGES:
            import shapely

            idx, d = self.edge_tree.query_nearest(shapely.points(pts), return_distance=True,
                                                  all_matches=False)
            out = np.empty(len(pts))
            out[idx[0]] = d
            return out
        parts = max(1, len(pts) * len(a) // _DISTANCE_CHUNK)
        if parts == 1:
            return point_segment_distance(pts, a, b).min(-1)
        return np.concatenate([point_segment_distance(c, a, b).min(-1)
                               for c in np.array_split(pts, parts)])

    def signed_distance(self, points) -> np.ndarray:
        """Distance of points (k, 2) to the boundary, negative inside the object.

        >>> as_shape([[0, 0], [2, 0], [2, 2], [0, 2]]).signed_distance([[1, 1], [3, 1]]).tolist()
        [-1.0, 1.0]
        """
        import shapely

        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        with geos_flags_dropped():
            if len(self.edges[0]) > TREE_EDGES:
                d = self.boundary_distance(pts)
            else:
                d = shapely.distance(self.geometry.boundary, shapely.points(pts))
            inside = shapely.contains_xy(self.geometry, pts[:, 0], pts[:, 1])
        return np.where(inside, -d, d)

    @cached_property
    def digest(self) -> str:
        """A hex digest of the coordinates: equal shapes, equal digests.

        Results computed once per shape (the default convex subset) are
        cached under it, so a shape passed again as a fresh array is found.
        """
        import hashlib

        h = hashlib.blake2b(digest_size=16)
        for ring in (self.exterior, *self.holes):
            h.update(np.int64(len(ring)).tobytes())
            h.update(np.ascontiguousarray(ring, dtype=np.float64).tobytes())
        return h.hexdigest()

    @cached_property
    def filled(self) -> Shape:
        """The shape with its holes filled (itself when it has none).

        Robots that start outside the exterior ring can never reach a hole
        (they would have to cross the object's material), so for them the
        object and its filled version are the same obstacle.

        >>> ring = as_shape({"exterior": [[0, 0], [4, 0], [4, 4], [0, 4]],
        ...                  "holes": [[[1, 1], [1, 3], [3, 3], [3, 1]]]})
        >>> ring.area, ring.filled.area
        (12.0, 16.0)
        """
        if not self.holes:
            return self
        return Shape(self.exterior)

    def inner(self, eps: float | None = None, max_vertices: int | None = None):
        """A polygon inside the shape with fewer vertices, computed once per
        argument pair (:func:`corral.simplify.inner`).

        >>> bump = as_shape([[0, 0], [1, 0], [1, -0.001], [2, 0], [2, 2], [0, 2]])
        >>> bump.inner(0.01) is bump.inner(0.01), bump.inner(0.01).shape.n_vertices
        (True, 4)
        """
        return self._simplified("inner", eps, max_vertices)

    def outer(self, eps: float | None = None, max_vertices: int | None = None):
        """A polygon covering the shape with fewer vertices, computed once per
        argument pair (:func:`corral.simplify.outer`)."""
        return self._simplified("outer", eps, max_vertices)

    def _simplified(self, side: str, eps, max_vertices):
        from .simplify import simplified

        cache = self.__dict__.setdefault("_simplified_cache", {})
        key = (side, eps, max_vertices)
        got = cache.get(key)
        if got is None:
            got = cache[key] = simplified(self, side, eps, max_vertices=max_vertices)
        return got

    def to_shapely(self):
        """The shape as a :class:`shapely.Polygon`."""
        return self.geometry

    def moved(self, pose) -> Shape:
        """The shape placed at ``pose = (x, y, theta)`` (no re-validation)."""
        q = as_pose(pose)
        return Shape(
            _readonly(transform_points(self.exterior, q)),
            tuple(_readonly(transform_points(h, q)) for h in self.holes),
        )

    def to_dict(self) -> dict:
        """``{"exterior": [[x, y], ...], "holes": [[[x, y], ...], ...]}``."""
        return {
            "exterior": self.exterior.tolist(),
            "holes": [h.tolist() for h in self.holes],
        }

    def __repr__(self) -> str:
        return (
            f"Shape({len(self.exterior)} vertices, {len(self.holes)} holes, "
            f"area={self.area:.6g})"
        )


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def _rings_from(obj) -> tuple[object, list]:
    """Split an input into raw exterior and hole coordinate lists."""
    if isinstance(obj, Shape):
        return obj.exterior, list(obj.holes)
    try:
        import shapely
    except ImportError:  # pragma: no cover - shapely is a hard dependency
        shapely = None
    if shapely is not None and isinstance(obj, shapely.geometry.base.BaseGeometry):
        if isinstance(obj, shapely.MultiPolygon):
            if len(obj.geoms) != 1:
                raise InvalidShapeError(
                    f"shape is a MultiPolygon of {len(obj.geoms)} parts; pass one polygon"
                )
            obj = obj.geoms[0]
        if isinstance(obj, shapely.LinearRing):
            obj = shapely.Polygon(obj)
        if not isinstance(obj, shapely.Polygon):
            raise InvalidShapeError(f"shape must be a Polygon, got a {obj.geom_type}")
        if obj.is_empty:
            raise InvalidShapeError("shape is an empty polygon")
        return (
            np.asarray(obj.exterior.coords),
            [np.asarray(r.coords) for r in obj.interiors],
        )
    if isinstance(obj, dict):
        if "exterior" not in obj:
            raise InvalidShapeError("a shape dict needs an 'exterior' key")
        return obj["exterior"], list(obj.get("holes", []) or [])
    return obj, []


def as_shape(obj, *, name: str = "shape", check_simple: bool = True) -> Shape:
    """Validate an object and return it as a :class:`Shape`.

    Parameters
    ----------
    obj : (n, 2) array_like, shapely.Polygon, dict or Shape
        The object.  A dict is ``{"exterior": [[x, y], ...], "holes": [...]}``.
        A :class:`Shape` is returned as it is.
    name : str
        How error messages call the argument.
    check_simple : bool
        Check that the rings do not intersect themselves or each other.
        Turn off only for input already known to be valid.

    Returns
    -------
    Shape
        Exterior counter-clockwise, holes clockwise, float64, read-only.

    Raises
    ------
    InvalidShapeError
        Non-finite numbers, fewer than 3 distinct vertices, zero area,
        self-intersection, holes outside the exterior or touching each other.

    Examples
    --------
    >>> s = as_shape([[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]])  # clockwise, closed
    >>> s.exterior.tolist()
    [[1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.0, 0.0]]
    >>> as_shape([[0, 0], [1, 1], [0, 1], [1, 0]])
    Traceback (most recent call last):
    ...
    corral.errors.InvalidShapeError: shape self-intersects near (0.5, 0.5): ring 0 segments 0 and 2 cross
    """
    if isinstance(obj, Shape):
        return obj
    raw_ext, raw_holes = _rings_from(obj)
    ext_name = f"{name} exterior" if raw_holes else name
    ext = _clean_ring(_as_float_array(raw_ext, ext_name), ext_name)
    if _ring_area_checked(ext, ext_name) < 0:
        ext = ext[::-1]
    holes = []
    for i, h in enumerate(raw_holes):
        hname = f"{name} hole {i}"
        hr = _clean_ring(_as_float_array(h, hname), hname)
        if _ring_area_checked(hr, hname) > 0:
            hr = hr[::-1]
        holes.append(hr)
    if check_simple:
        hit = _find_self_intersection([ext, *holes])
        if hit is not None:
            x, y, what = hit
            raise InvalidShapeError(f"{name} self-intersects near ({x:.6g}, {y:.6g}): {what}")
    for ring, rname in zip([ext, *holes], [ext_name] + [f"{name} hole {i}" for i in range(len(holes))]):
        if not abs(signed_area(ring)) > 0:
            raise InvalidShapeError(f"{rname} has zero area")
    if holes:
        firsts = np.array([h[0] for h in holes])
        inside = _point_in_ring(firsts, ext)
        if not inside.all():
            i = int(np.flatnonzero(~inside)[0])
            raise InvalidShapeError(f"{name} hole {i} lies outside the exterior")
        for i, h in enumerate(holes):
            others = np.delete(firsts, i, axis=0)
            if len(others) and _point_in_ring(others, h).any():
                j = int(np.flatnonzero(_point_in_ring(others, h))[0])
                j = j if j < i else j + 1
                raise InvalidShapeError(f"{name} hole {j} lies inside hole {i}")
    return Shape(_readonly(ext), tuple(_readonly(h) for h in holes))


def as_points(obj, *, name: str = "points") -> np.ndarray:
    """Return any finite point set, or the exterior of a shape, as (n, 2).

    No simplicity check: this is the entry of functions that depend only on
    the convex hull (the width, the diameter function).

    >>> as_points([[0, 0], [1, 0], [1, 1]]).shape
    (3, 2)
    """
    if isinstance(obj, Shape):
        return obj.exterior
    try:
        import shapely
    except ImportError:  # pragma: no cover
        shapely = None
    if shapely is not None and isinstance(obj, shapely.geometry.base.BaseGeometry):
        if obj.is_empty:
            raise InvalidShapeError(f"{name} is an empty geometry")
        return _as_float_array(shapely.get_coordinates(obj), name)
    if isinstance(obj, dict):
        obj = obj.get("exterior", obj)
    arr = _as_float_array(obj, name)
    if len(arr) == 0:
        raise InvalidShapeError(f"{name} is empty, need >= 1 point")
    return arr


def as_pose(pose, *, name: str = "pose") -> np.ndarray:
    """Validate a pose ``(x, y, theta)`` and return it as a (3,) float array.

    >>> as_pose((1, 2, 0.5)).tolist()
    [1.0, 2.0, 0.5]
    """
    try:
        q = np.asarray(pose, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"{name} must be (x, y, theta), got {pose!r}") from None
    if q.shape != (3,):
        raise InvalidParameterError(f"{name} must be (x, y, theta), got shape {q.shape}")
    if not np.isfinite(q).all():
        raise InvalidParameterError(f"{name} must be finite, got {q.tolist()}")
    return q


def _pose_terms(points, pose):
    """The points as floats and ``cos theta, sin theta, x, y`` of one pose or
    several (k, 3), shaped to broadcast against the points (n, 2)."""
    q = np.asarray(pose, dtype=np.float64)
    p = np.asarray(points, dtype=np.float64)
    c, s = np.cos(q[..., 2]), np.sin(q[..., 2])
    if q.ndim == 2:
        return p, c[:, None], s[:, None], q[:, 0, None], q[:, 1, None]
    return p, c, s, q[0], q[1]


def transform_points(points: np.ndarray, pose) -> np.ndarray:
    """Apply ``world = R(theta) @ p + (x, y)`` to points (..., 2).

    Several poses (k, 3) against points (n, 2) give (k, n, 2).

    >>> transform_points(np.array([[1.0, 0.0]]), (0.0, 0.0, np.pi / 2)).round(12).tolist()
    [[0.0, 1.0]]
    """
    p, c, s, x, y = _pose_terms(points, pose)
    px, py = p[..., 0], p[..., 1]
    return np.stack([c * px - s * py + x, s * px + c * py + y], axis=-1)


def to_frame(points: np.ndarray, pose) -> np.ndarray:
    """World points (..., 2) in the frame of ``pose``: ``R(-theta) (p - (x, y))``,
    the inverse of :func:`transform_points`.

    Several poses (k, 3) against points (n, 2) give (k, n, 2).

    >>> to_frame(np.array([[0.0, 1.0]]), (0.0, 0.0, np.pi / 2)).round(12).tolist()
    [[1.0, 0.0]]
    """
    p, c, s, x, y = _pose_terms(points, pose)
    dx, dy = p[..., 0] - x, p[..., 1] - y
    return np.stack([c * dx + s * dy, -s * dx + c * dy], axis=-1)
