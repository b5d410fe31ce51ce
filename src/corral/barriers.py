"""Walls and corners in the cage: static obstacles as barriers beside the robots.

An object lying against a wall or in a corner needs fewer robots: the wall is
a barrier that costs nothing.  corral lets obstacles take part in the cage
by a reduction to what is already proven, never by a new geometric rule.

The reduction
    Inside every obstacle ``O`` lie discs of the robots' radius ``r``
    centred on the boundary of ``O`` eroded by ``r`` (:func:`wall_discs`):
    such a disc is contained in ``O``.  The object can never enter an
    obstacle, so it can never enter one of these *wall discs* either: they
    are robots that never move.  Hence

    * the capture condition with obstacles (:func:`check_capture` with
      ``obstacles=``) is the capture condition of the cycle made of the
      robots and the wall discs near the object (every rule of
      :func:`corral.check_capture` as it is: gaps below ``W + 2r``, the
      cycle surrounds ``B``, no overlaps), consecutive wall discs ``2r``
      apart; when it holds, the object is captured by robots and walls
      together (Lemma 2 applied to a cycle some of whose discs are walls).
      Obstacles thinner than ``2r`` hold no wall disc and take no part: the
      answer is then "not captured", never a wrong "captured".  When a gap
      between a robot and a wall disc fails the surrounding rule, or the
      cycle turns the wrong way next to a wall disc, that wall disc is
      dropped (the robot then meets the next one) and the cycle judged
      again: a sub-cycle of barriers that captures proves the capture,
      since fewer barriers can only free the object less.
    * the verifier with obstacles (:func:`verify` with ``obstacles=``) proves
      a cage with the wall discs as extra robots, spaced ``1.5 r`` along the
      eroded boundaries (neighbours overlap, so no object passes between
      them), those within reach of the object and its robots only (the union
      of the discs kept is a subset of the obstacles, so the free space only
      grows: a proof of the cage holds for the true obstacles).  An escape
      found that way is checked again on the true
      obstacle polygons: the whole motion (clearances at sampled poses, with
      the certified bound between samples that :func:`corral.check_path`
      uses) and a straight exit separated from every robot and every
      obstacle vertex by a line; if that fails, the verifier runs again with
      every wall disc (the escape may have passed a wall left out), and if
      that escape fails too, the answer is ``"unknown"``.

Capturing discs with walls
    :func:`corral.capturing_discs` with ``obstacles=`` (computed in
    :mod:`corral.barrier_discs`) gives each robot a disc in which it may move
    independently while the capture with the walls holds.  *Rule*: take the
    cycle of robots and wall discs judged captured above; the wall discs are
    robots whose disc has radius 0; the rows of the guarantee of
    :mod:`corral.discs` (no overlap with the object, robots apart, gaps,
    strict convexity, surrounding) are required for every vertex, pair and
    gap that a robot takes part in; a vertex, pair or gap made of wall discs
    only needs nothing more; and every robot disc keeps the robot clear of
    the obstacles: ``rho <= distance(c, obstacles) - r``.  *Proof*: a rule
    of :func:`corral.check_capture` about wall discs only (a gap, its
    surrounding, a turn, a distance) depends on fixed points and the fixed
    ``B`` alone, so it holds for every choice because it holds at the
    centers; the rows hold every other rule for every choice, exactly as in
    :mod:`corral.discs`.  Convexity: every vertex with a robot among it and
    its neighbours turns strictly convexly for every choice, a vertex of
    three wall discs turns by a fixed angle in ``[0, pi)``, so the total
    turning is continuous in the choice, a multiple of ``2 pi`` and ``2 pi``
    at the centers: every choice is a convex cycle that passes every rule,
    so the robots and the wall discs (inside the obstacles) capture the
    object (the reduction above).  A robot left out of the judged cycle
    keeps radius 0 and the others keep ``2r`` from it.

Sliding along a wall
    :func:`corral.plan_transport` with ``discs=`` such a result (planned by
    :func:`corral.barrier_discs.plan_slide`) carries the cage by a
    translation.  In the object's frame the robots' discs and the wall
    discs of the cycle are fixed, so the guarantee above holds at every
    pose where every wall disc still lies inside the obstacles: the slide
    requires each wall disc's swept segment inside the obstacles and at
    distance ``>= r`` from their boundary (so the motion runs along a
    straight wall or a corridor, as far as the walls last; out of a corner
    it fails at once), and the robots' discs grown by ``r`` and the object
    clear of the obstacles along their swept paths; else the plan fails
    with reason ``"no-path"``.  At every ICD set the robots at both ends of
    its step are judged again by :func:`check_capture` with the obstacles
    (an independent, conservative check).  A rotation is refused
    (:class:`~corral.errors.InvalidParameterError` naming ``goal``).

The object at its pose must not overlap an obstacle, and no robot disc may
overlap one: such a scene is an error (:class:`~corral.errors.InvalidParameterError`
naming the robot or the obstacle).

:func:`formation_against` places the fewest robots that close the cage
together with the walls, from two kinds of candidates: robots along the
curves of the fewest-robot formation (:mod:`corral.formation`) with the
stretches near the walls left to the walls (the robots at both ends of such
a stretch stand next to the wall, every other gap obeys the formation's gap
rule), and the fewest-robot formation around the object at its pose (more
robots when needed) without the robots that would overlap an obstacle.  From
each candidate that passes the capture condition with the walls, robots are
removed one at a time while it holds; the fewest robots win, then the
smallest largest gap (the most room for the capturing discs).  Only a
search: every placement returned passes :func:`check_capture` with the
obstacles, and ``InfeasibleError`` means that none of the candidates did.
"""

from __future__ import annotations

import functools
import math
from dataclasses import replace

import numpy as np

from ._checks import as_radius, as_robots
from .errors import InfeasibleError, InvalidParameterError

__all__ = ["barrier_cycle", "check_capture", "formation_against", "verify", "wall_discs"]

# wall discs of the capture condition are this factor over 2r apart
_APART = 1.0 + 1e-9
# robots the formation adds (beyond the free-space fewest) looking for a closing cycle
_EXTRA = 8
# candidate laps past the walls judged (fewest first), and the robots the free-space
# formation adds once one of them closes the cage
_WALL_LAPS = 6
_EXTRA_AFTER_LAP = 2
# the verifier among obstacles keeps the wall discs within the reach of the object
# and its robots and this fraction of the object's size beyond (see _near_walls)
_WALL_REACH = 0.25
# ... spaced this many r along the eroded boundaries (below 2: neighbours overlap)
_WALL_SPACING = 1.5
# obstacle sets whose wall discs are kept (see _rings)
_RING_CACHE = 8
# failed rules of the cycle with the walls that dropping a wall disc may repair
_REPAIRED = ("not-surrounding", "not-convex")


def _polygons(obstacles) -> list:
    import shapely

    out = []
    for k, o in enumerate(obstacles or ()):
        if isinstance(o, shapely.geometry.base.BaseGeometry):
            g = o
        else:
            a = np.asarray(o, dtype=float)
            if a.ndim != 2 or a.shape[1] != 2 or len(a) < 3 or not np.isfinite(a).all():
                raise InvalidParameterError(
                    f"obstacles[{k}] must be a polygon: (m >= 3, 2) finite numbers")
            g = shapely.Polygon(a)
        if not g.is_valid or g.is_empty or g.area <= 0:
            raise InvalidParameterError(f"obstacles[{k}] is not a valid polygon")
        out.append(g)
    return out


def wall_discs(obstacles, radius, *, spacing=None) -> np.ndarray:
    """Centres of discs of radius ``radius`` inside the obstacles, along their boundaries.

    The union of the obstacles is eroded by ``radius`` and every ring of it
    walked: a centre is kept when it lies ``spacing`` or more (a straight
    distance) from the last one kept (default spacing ``2 radius``, so that
    no two discs overlap; for ``radius = 0``, a hundredth of the obstacle's
    size).  Every disc lies inside an obstacle (checked).

    Parameters
    ----------
    obstacles : sequence of (m, 2) array_like or shapely polygons
    radius : float
    spacing : float, optional

    Returns
    -------
    (k, 2) float array

    Examples
    --------
    >>> wall = [[0, -1], [4, -1], [4, 0], [0, 0]]
    >>> c = wall_discs([wall], 0.25)
    >>> bool((c[:, 1] <= -0.25 + 1e-12).all()), len(c)
    (True, 14)
    """
    r = as_radius(radius)
    polys = _polygons(obstacles)
    if not polys:
        return np.zeros((0, 2))
    rings = _rings(polys, r, spacing)
    return np.concatenate(rings) if rings else np.zeros((0, 2))


def _scene(shape, robots, radius, obstacles, tolerance):
    """The validated scene: shape, robots, radius, tolerance, obstacle polygons."""
    from .shapes import as_shape
    from .tolerance import as_tolerance

    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    polys = _polygons(obstacles)
    _check_scene(A, P, r, polys, tol)
    return A, P, r, tol, polys


def _check_scene(A, P: np.ndarray, r: float, polys: list, tol) -> None:
    """The object and the robots clear of every obstacle (else an error naming them)."""
    import shapely

    margin = tol.margin(max(1.0, float(np.ptp(A.exterior, axis=0).max())))
    for k, g in enumerate(polys):
        if shapely.intersects(A.geometry, g) and shapely.intersection(
                A.geometry, g).area > margin ** 2:
            raise InvalidParameterError(f"the object overlaps obstacles[{k}]")
        if len(P):
            d = shapely.distance(g, shapely.points(P))
            bad = np.nonzero(d < r - margin)[0]
            if len(bad):
                raise InvalidParameterError(
                    f"robot {int(bad[0])} overlaps obstacles[{k}] (its disc reaches "
                    f"{r - float(d[bad[0]]):.3g} into it)")


def _rings(obstacles, r: float, spacing=None) -> list[np.ndarray]:
    """The wall discs of every ring of the eroded union, each in ring order
    (read-only arrays, cached for the last few obstacle sets: every check of
    a cage sliding among the same obstacles erodes them only once)."""
    return list(_cached_rings(tuple(g.wkb for g in obstacles), float(r),
                              None if spacing is None else float(spacing)))


@functools.lru_cache(maxsize=_RING_CACHE)
def _cached_rings(wkbs: tuple, r: float, spacing) -> tuple:
    import shapely

    out = _eroded_rings([shapely.from_wkb(w) for w in wkbs], r, spacing)
    for a in out:
        a.setflags(write=False)
    return tuple(out)


def _eroded_rings(obstacles, r: float, spacing=None) -> list[np.ndarray]:
    import shapely

    union = shapely.union_all(obstacles)
    out = []
    for g in getattr(union, "geoms", [union]):
        core = g.buffer(-r, quad_segs=16) if r > 0 else g
        for part in getattr(core, "geoms", [core]):
            if part.is_empty:
                continue
            for ring in (part.exterior, *part.interiors):
                d = _ring_discs(g, ring, r, spacing)
                if len(d):
                    out.append(d)
    return out


def _ring_discs(g, ring, r: float, spacing=None) -> np.ndarray:
    """Wall discs along one ring of ``g`` eroded by ``r``, in ring order: each kept
    ``2r`` or more (straight distance) from the last (default), or sampled every
    ``spacing`` along the ring (overlapping discs allowed)."""
    import shapely

    x0, y0, x1, y1 = g.bounds
    s = 2 * r * _APART if r > 0 else 0.01 * math.hypot(x1 - x0, y1 - y0)
    L = ring.length
    m = max(8, int(math.ceil(16 * L / s))) if spacing is None else max(
        3, int(math.ceil(L / spacing)))
    xy = shapely.get_coordinates(shapely.line_interpolate_point(ring, np.arange(m) * (L / m)))
    if r > 0:  # the erosion's chords may cut inside: keep the discs that fit
        deep = shapely.distance(g.boundary, shapely.points(xy)) >= r * (1 - 1e-12)
        xy = xy[deep & shapely.contains_xy(g, xy[:, 0], xy[:, 1])]
    if spacing is not None:
        return xy.reshape(-1, 2)
    kept = []
    for p in xy:
        if not kept or math.dist(p, kept[-1]) >= s:
            kept.append(p)
    while len(kept) > 1 and math.dist(kept[-1], kept[0]) < s:
        kept.pop()
    return np.array(kept).reshape(-1, 2)


def _angle(X: np.ndarray, c: np.ndarray) -> np.ndarray:
    return np.mod(np.arctan2(X[:, 1] - c[1], X[:, 0] - c[0]), 2 * np.pi)


def _cycle(A, P: np.ndarray, rings: list, D: float) -> np.ndarray:
    """The cycle of robots and wall discs: robots by angle about the object, and
    where two consecutive robots are ``D`` or more apart, the wall chain between them
    (from the disc nearest the first, along its ring, to the disc nearest the second,
    each attached by a gap below ``D``; a chain that would turn the cycle the wrong
    way is left to the capture rule, which then says "not captured").  Without
    robots: a ring around the object.  Returns the centres in cycle order (empty when no cycle closes)."""
    import shapely

    c = np.asarray(A.geometry.centroid.coords[0])
    if len(P) == 0:
        for ring in rings:
            if len(ring) >= 3 and shapely.Polygon(ring).contains(A.geometry):
                return ring
        return np.zeros((0, 2))
    P = P[np.argsort(_angle(P, c), kind="stable")]
    out = []
    k = len(P)
    for i in range(k):
        a, b = P[i], P[(i + 1) % k]
        out.append(a)
        span = (_angle(b[None], c)[0] - _angle(a[None], c)[0]) % (2 * np.pi)
        if k > 1 and math.dist(a, b) < D and span < np.pi:  # a gap of a cycle around c
            continue
        chain = _chain(a, b, rings, c, D, full=(k == 1))
        if chain is None:
            return np.zeros((0, 2))
        out.extend(chain)
    return np.array(out)


def _hull_in_order(X: np.ndarray) -> np.ndarray:
    """Indices of the convex-hull vertices of the points X, in the order of X."""
    from scipy.spatial import ConvexHull, QhullError

    try:
        return np.sort(ConvexHull(X).vertices)
    except QhullError:
        return np.zeros(0, dtype=int)


def _chain(a, b, rings, c, D: float, full: bool):
    """Wall discs from near robot ``a`` to near robot ``b``, CCW about ``c``, or None."""
    ta, tb = _angle(a[None], c)[0], _angle(b[None], c)[0]
    span = 2 * np.pi if full else (tb - ta) % (2 * np.pi)
    best = None
    for ring in rings:
        t = (_angle(ring, c) - ta) % (2 * np.pi)
        inside = (t > 0) & (t < span)
        da = np.hypot(*(ring - a).T)
        db = np.hypot(*(ring - b).T)
        sa = np.nonzero(inside & (da < D))[0]
        sb = np.nonzero(inside & (db < D))[0]
        if not len(sa) or not len(sb):
            continue
        i, j = sa[np.argmin(da[sa])], sb[np.argmin(db[sb])]  # attached nearest the robots
        if t[i] > t[j]:
            continue
        for step in (1, -1):  # along the ring, the way that stays between a and b
            idx = [i]
            while idx[-1] != j and len(idx) <= len(ring):
                idx.append((idx[-1] + step) % len(ring))
            if idx[-1] == j and inside[idx].all() and np.all(np.diff(t[idx]) > -1e-12):
                if best is None or len(idx) < len(best):
                    best = ring[idx]
    return best


def check_capture(shape, robots, radius, *, obstacles, subset=None, tolerance=None):
    """The capture condition with obstacles as barriers (see the module notes).

    Parameters
    ----------
    shape, robots, radius, subset, tolerance
        As for :func:`corral.check_capture` (robots in any order: the cycle
        is ordered by angle about the object's centroid).
    obstacles : sequence of (m, 2) array_like or shapely polygons
        Static obstacles.

    Returns
    -------
    CaptureResult
        The verdict of the cycle of robots and wall discs; ``cycle`` indexes
        that cycle, whose robots come first in the detail's count.

    Examples
    --------
    A unit square in a corner: two walls and two robots capture it.

    >>> floor = [[-1, -1], [3, -1], [3, 0], [-1, 0]]
    >>> side = [[-1, -1], [0, -1], [0, 3], [-1, 3]]
    >>> sq = [[0.05, 0.05], [1.05, 0.05], [1.05, 1.05], [0.05, 1.05]]
    >>> res = check_capture(sq, [[1.55, 1.0], [1.0, 1.55]], 0.1, obstacles=[floor, side])
    >>> bool(res), res.reason
    (True, 'captured')
    """
    return _judge(shape, robots, radius, obstacles, subset, tolerance)[0]


def barrier_cycle(shape, robots, radius, *, obstacles, subset=None, tolerance=None):
    """The cycle :func:`check_capture` with ``obstacles`` judged: robot and wall-disc
    centres in cycle order (``result.gaps`` and ``result.cycle`` refer to it).

    >>> floor = [[-1, -1], [3, -1], [3, 0], [-1, 0]]
    >>> sq = [[0.05, 0.05], [1.05, 0.05], [1.05, 1.05], [0.05, 1.05]]
    >>> barrier_cycle(sq, [[1.3, 0.6], [0.6, 1.3], [-0.2, 0.6]], 0.1, obstacles=[floor]).shape
    (11, 2)
    """
    return _judge(shape, robots, radius, obstacles, subset, tolerance)[1]


def _judge(shape, robots, radius, obstacles, subset, tolerance):
    """The verdict of the cycle with the walls, and that cycle."""
    from .capture import check_capture as capture
    from .capture import resolve_subset, subset_width

    A, P, r, tol, polys = _scene(shape, robots, radius, obstacles, tolerance)
    W = subset_width(resolve_subset(A.filled, subset))
    X = _cycle(A, P, _rings(polys, r), W + 2 * r) if polys else P
    if len(X) < 3:  # no closing cycle with the walls: the robots' own verdict
        X = P
    res = capture(A, X, r, subset=subset, tolerance=tol, order="given")
    if not res and X is not P:
        res, X = _repaired(A, P, X, r, subset, tol, res)
    if not res and res.reason == "not-convex" and len(X) > 3:
        # fewer barriers can only free the object less: the cycle's convex-hull
        # elements, in cycle order, are a cycle of barriers too
        hull = _hull_in_order(X)
        if len(hull) >= 3:
            alt = capture(A, X[hull], r, subset=subset, tolerance=tol, order="given")
            if alt:
                res, X = alt, X[hull]
    n_walls = len(X) - len(P) if X is not P else 0
    return replace(res, detail=f"{res.detail} [cycle of {len(P)} robots and {n_walls} wall "
                              f"discs inside {len(polys)} obstacles]"), X


def _repaired(A, P: np.ndarray, X: np.ndarray, r: float, subset, tol, res):
    """The cycle with wall discs dropped, one at a time, where it fails the
    surrounding rule at a gap between a robot and a wall disc, or turns the
    wrong way at a vertex next to a wall disc: a sub-cycle of barriers that
    captures proves the capture (fewer barriers free the object less).  Of
    the wall discs that the failed rule names, the first whose removal
    captures is taken, else the first that leaves no gap too wide.  Returns
    the verdict and its cycle, or ``res`` and ``X`` when none captures."""
    from .capture import check_capture as capture

    first = (res, X)
    robot = np.array([(P == x).all(1).any() for x in X])
    while not res and res.reason in _REPAIRED and res.index is not None and len(X) > 3:
        k, m = int(res.index), len(X)
        if res.reason == "not-surrounding":  # gap k: X[k] -> X[k + 1]
            named = [k, (k + 1) % m] if robot[k] != robot[(k + 1) % m] else []
        else:  # vertex k and its neighbours
            named = [(k - 1) % m, k, (k + 1) % m]
        tried = []
        for i in dict.fromkeys(named):
            if robot[i]:
                continue
            Y = np.delete(X, i, axis=0)
            alt = capture(A, Y, r, subset=subset, tolerance=tol, order="given")
            tried.append((alt, Y, i))
            if alt:
                break
        good = [t for t in tried if t[0] or t[0].reason != "gap-too-wide"]
        if not good:
            break
        res, X, i = next((t for t in good if t[0]), good[0])
        robot = np.delete(robot, i)
    return (res, X) if res else first


def _size(A) -> float:
    x0, y0, x1, y1 = A.bounds
    return float(math.hypot(x1 - x0, y1 - y0))


def _placed_subset(A, B: np.ndarray, tol) -> np.ndarray:
    """The convex subset ``B`` of the object, placed with it as ``A``: the
    rounding of the placement may put a vertex of ``B`` a hair outside ``A``;
    ``B`` is then shrunk toward its centroid by the relative margin of ``tol``
    (a smaller convex subset serves the capture condition as well, Lemma 3)."""
    import shapely

    if A.filled.geometry.covers(shapely.Polygon(B)):
        return B
    c = B.mean(0)
    return c + (B - c) * (1.0 - tol.rel)


def formation_against(shape, radius, *, obstacles, pose=(0.0, 0.0, 0.0), clearance=0.0,
                      subset=None, tolerance=None):
    """The fewest robots that close the cage together with the walls (see the module notes).

    Parameters
    ----------
    shape : array_like, shapely.Polygon or Shape
        The object in its own coordinates.
    radius : float
        Robot radius.
    obstacles : sequence of (m, 2) array_like
        Static obstacles, in world coordinates.
    pose : (3,) array_like
        The object's pose ``(x, y, theta)`` among them.
    clearance, subset, tolerance
        As for :func:`corral.formation` (``subset`` in the object's own
        coordinates).

    Returns
    -------
    Formation
        Robots in world coordinates, their capture with the walls as
        ``capture`` (truthy), ``n_min_bound`` 0 (the free-space bound does
        not hold against walls).

    Raises
    ------
    InfeasibleError
        No placement closes the cage with the walls.
    """
    import shapely

    from .capture import resolve_subset
    from .formation import formation
    from .shapes import as_pose, as_shape, transform_points
    from .tolerance import as_tolerance
    from .width import convex_hull

    A0 = as_shape(shape)
    q = as_pose(pose)
    A = A0.moved(q)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    polys = _polygons(obstacles)
    _check_scene(A, np.zeros((0, 2)), r, polys, tol)
    # B as the capture condition resolves it (the hull of the default subset), placed
    B = _placed_subset(A, convex_hull(transform_points(resolve_subset(A0.filled, subset), q)),
                       tol)
    base = formation(A, r, clearance=clearance, subset=B, tolerance=tol)
    union = shapely.union_all(polys)
    best = None  # (robots, (count, largest gap), capture): fewest robots, then widest slack

    def consider(P: np.ndarray) -> None:
        nonlocal best
        if not check_capture(A, P, r, obstacles=polys, subset=B, tolerance=tol):
            return
        P = _thin(A, P, r, polys, B, tol)
        cap = check_capture(A, P, r, obstacles=polys, subset=B, tolerance=tol)
        key = (len(P), float(np.max(cap.gaps)))
        if best is None or key < best[1]:
            best = (P, key, cap)

    for P in _wall_laps(A, r, union, clearance, B, tol)[:_WALL_LAPS]:
        if best is None or len(P) <= best[1][0]:
            consider(P)
    tried = base.n
    for extra in range(0, _EXTRA + 1):
        if best is not None and extra > _EXTRA_AFTER_LAP:
            break
        tried = base.n + extra
        try:
            f = base if extra == 0 else formation(A, r, n=base.n + extra, clearance=clearance,
                                                   subset=B, tolerance=tol)
        except InfeasibleError:
            tried -= 1
            break  # no more robots fit around the object
        P = np.asarray(f.robots)
        keep = shapely.distance(union, shapely.points(P)) >= r + clearance + tol.margin(
            max(1.0, _size(A)))
        if not keep.any():
            break  # every robot around the object would stand in an obstacle
        consider(P[keep])
    if best is None:
        raise InfeasibleError("no placement of robots closes the cage with the walls (tried "
                              f"{base.n} to {tried} robots around the object)")
    best, _, cap = best
    return replace(base, robots=best, capture=cap, n_min_bound=0, subset=B)


def _wall_laps(A, r: float, union, clearance: float, B: np.ndarray, tol) -> list:
    """Robots along the curves of the fewest-robot formation (:mod:`corral.formation`:
    offsets of ``B`` and of the hull of ``A``, circles about ``B``) that leave the
    stretches near the walls to them, fewest first.  On each sampled curve the
    samples within reach of an obstacle are taken out and the two allowed
    samples around such a stretch joined by a free jump (the wall closes it);
    every other jump obeys the formation's gap rule, and the formation's search
    (greedy farthest jumps, the exact search) finds the fewest robots.
    Candidates only: each is judged by :func:`check_capture` with the obstacles."""
    import shapely

    from .formation import _curve_family, _greedy
    from .formation import _scene as formation_scene

    S = formation_scene(A, r, clearance, B, tol)
    laps = []
    for fallback in (False, True):
        for kind in ("hull", "ahull", "subset-circle"):
            for X in _curve_family(S, kind, fallback):
                gap = shapely.distance(union, shapely.points(X))
                near = gap < S.need
                if not near.any() or near.all():
                    continue
                cv = _past_walls(S, X, near, gap + 2 * r < S.Dp)
                lap = None if cv is None else _greedy(cv, S.Dp)
                if lap is not None:
                    laps.append((lap.count, len(laps), cv.X[np.sort(lap.idx)]))
        if laps:
            break
    return [P for _, _, P in sorted(laps, key=lambda t: t[:2])]


def _past_walls(S, X: np.ndarray, near: np.ndarray, reach: np.ndarray):
    """The sampled curve ``X`` without its samples ``near`` the walls (a
    formation ``_Curve``), each stretch of them a free jump between the allowed
    samples around it when both are within ``reach`` of a wall disc; it starts
    just past a wall.  None if nothing is allowed."""
    from .formation import _allowed, _Curve, _requirements

    M = len(X)
    ok = _allowed(S.A, X, S.need) & ~near
    req = _requirements(X, ok, S)
    w = req.shape[1]
    keep = np.flatnonzero(~near)
    first = np.flatnonzero(ok[keep] & near[keep - 1])
    if not len(first):
        return None
    keep = np.roll(keep, -int(first[0]))
    m = len(keep)
    wc = min(w, m - 1)
    if wc < 1:
        return None
    kc = np.arange(m)[:, None]
    dc = np.arange(1, wc + 1)[None, :]
    kf, jf = keep[kc], keep[(kc + dc) % m]
    dfull = (jf - kf) % M
    okk = ok[keep]
    cum = np.concatenate([[0], np.cumsum(np.concatenate([okk, okk]))])
    between = cum[kc + dc] - cum[kc + 1]  # allowed samples strictly between
    plain = dfull == dc  # no wall sample skipped
    inner = req[kf, np.clip(dfull - 1, 0, w - 1)]
    out = np.where(plain & (dfull <= w), inner, np.inf)
    rk = okk & reach[keep]
    out = np.where(~plain & (between == 0) & rk[kc] & rk[(kc + dc) % m], 0.0, out)
    seg = np.hypot(*(X[keep] - X[np.roll(keep, -1)]).T)
    length = float(seg[np.roll(keep, -1) == (keep + 1) % M].sum())
    return _Curve(X[keep], okk, out, length, S.sep)


def _thin(A, P: np.ndarray, r: float, polys, B, tol) -> np.ndarray:
    """Remove robots one at a time while the capture with the walls holds."""
    i = 0
    while i < len(P):
        Q = np.delete(P, i, axis=0)
        if len(Q) and check_capture(A, Q, r, obstacles=polys, subset=B, tolerance=tol):
            P = Q
        else:
            i += 1
    return P


# ----------------------------------------------------------------------------- verify


def verify(shape, robots, radius, *, obstacles, resolution: int = 32, max_slices: int = 6000,
           rng=0, progress=None, tolerance=None):
    """:func:`corral.verify` among static obstacles (see the module notes).

    Returns
    -------
    Verdict
        ``"caged"`` (proven with the wall discs, a subset of the obstacles),
        ``"escapes"`` (the path re-checked on the true obstacles and robots)
        or ``"unknown"``.
    """
    return _verify(shape, robots, radius, obstacles, resolution, max_slices, rng, progress,
                   tolerance, retry=True)


def _verify(shape, robots, radius, obstacles, resolution, max_slices, rng, progress, tolerance,
            retry: bool):
    """:func:`verify`; ``retry``: an escape that fails its re-check is sought again
    with every wall disc (else the answer is "unknown" at once)."""
    from .verify import check_path
    from .verify import verify as judge

    A, P, r, tol, polys = _scene(shape, robots, radius, obstacles, tolerance)
    every = _verifier_walls(A, polys, r)
    near = _near_walls(A, P, r, every)
    for walls in (near, every) if retry and len(near) < len(every) else (near,):
        X = np.concatenate([P, walls]) if len(walls) else P
        v = judge(A, X, r, resolution=resolution, max_slices=max_slices, rng=rng,
                  progress=progress, tolerance=tol)
        note = f" [{len(P)} robots and {len(walls)} wall discs inside {len(polys)} obstacles]"
        if v.status != "escapes":
            return replace(v, detail=v.detail + note)
        robots_ok = check_path(A, P, r, v.path, tolerance=tol, require_exit=False)
        clear = _clear_of_obstacles(A, polys, np.asarray(v.path), tol)
        exits = _exits_all(A, P, r, polys, np.asarray(v.path)[-1])
        if robots_ok and clear and exits:
            return replace(v, detail=v.detail + note + "; re-checked on the obstacle polygons")
        # an escape past the walls left out may be blocked by them: again with all of them
    why = ("touches an obstacle" if not clear else "has no straight exit past the obstacles"
           if not exits else "fails the robots' check")
    return replace(v, status="unknown", reason="lost", path=np.zeros((0, 3)), check=None,
                   detail=f"the escape found with the wall discs {why} on the true obstacles; "
                          "undecided" + note)


def _verifier_walls(A, polys, r: float) -> np.ndarray:
    """Every wall disc the verifier among ``polys`` may use: :data:`_WALL_SPACING`
    ``r`` apart (a hundredth of the object's size for point robots)."""
    return wall_discs(polys, r, spacing=_WALL_SPACING * r if r > 0 else 0.01 * _size(A))


def _near_walls(A, P: np.ndarray, r: float, walls: np.ndarray) -> np.ndarray:
    """The wall discs that can take part in a cage about the object: within the
    object's or the robots' reach from its centroid, grown by ``2r`` and
    :data:`_WALL_REACH` of its size.  Fewer discs only free the object more, so a
    proof with these holds with all of them (and an escape is re-checked on the
    true obstacles anyway); the verifier's work grows with every disc."""
    if not len(walls):
        return walls
    c = np.asarray(A.geometry.centroid.coords[0])
    reach = float(np.hypot(*(A.exterior - c).T).max())
    if len(P):
        reach = max(reach, float(np.hypot(*(P - c).T).max()))
    keep = np.hypot(*(walls - c).T) <= reach + 2 * r + _WALL_REACH * _size(A)
    return walls[keep]


def _clear_of_obstacles(A, polys, path: np.ndarray, tol, max_samples: int = 20000) -> bool:
    """The motion (linear in x, y, theta) never overlaps an obstacle (certified).

    Between two poses no object point moves more than ``|dt| + rho |dtheta|``,
    so the distance to a fixed set changes by at most that; pieces whose
    bound is not positive are halved, up to ``max_samples`` poses.  The
    distances are those of the object's outline with its holes filled (never
    larger than the object's own), all pieces of a round at once.
    """
    import shapely

    if not polys:
        return True
    union = shapely.union_all(polys)
    shapely.prepare(union)
    ring = np.asarray(A.exterior, dtype=float)
    rho = float(np.max(np.hypot(*ring.T)))
    margin = -tol.margin(max(1.0, _size(A)))  # touching within the tolerance is allowed

    def dist(Q: np.ndarray) -> np.ndarray:
        c, s = np.cos(Q[:, 2])[:, None], np.sin(Q[:, 2])[:, None]
        X = np.stack([ring[:, 0] * c - ring[:, 1] * s + Q[:, :1],
                      ring[:, 0] * s + ring[:, 1] * c + Q[:, 1:2]], axis=-1)
        return shapely.distance(shapely.polygons(X), union)

    path = np.asarray(path, dtype=float).reshape(-1, 3)
    if not len(path):
        return True
    d = dist(path)
    if d[0] < margin:
        return False
    a, b, da, db = path[:-1], path[1:], d[:-1], d[1:]
    samples = len(path)
    while len(a):
        if (np.minimum(da, db) < margin).any():
            return False
        move = np.hypot(*(b[:, :2] - a[:, :2]).T) + rho * np.abs(b[:, 2] - a[:, 2])
        split = 0.5 * (da + db - move) <= margin
        a, b, da, db = a[split], b[split], da[split], db[split]
        samples += len(a)
        if samples > max_samples:
            return False
        m = 0.5 * (a + b)
        dm = dist(m) if len(m) else np.zeros(0)
        a, b = np.concatenate([a, m]), np.concatenate([m, b])
        da, db = np.concatenate([da, dm]), np.concatenate([dm, db])
    return True


def _exits_all(A, P: np.ndarray, r: float, polys, q: np.ndarray, directions: int = 720) -> bool:
    """A line separates the object at ``q`` from every robot disc and every obstacle:
    the object leaves along its normal to infinity."""
    X = A.moved(q).exterior
    V = np.concatenate([np.asarray(g.exterior.coords) for g in polys]) if polys else None
    ang = np.linspace(0, 2 * np.pi, directions, endpoint=False)
    U = np.c_[np.cos(ang), np.sin(ang)]
    lo = (X @ U.T).min(0)
    hi = np.full(directions, -np.inf)
    if len(P):
        hi = np.maximum(hi, (P @ U.T).max(0) + r)
    if V is not None:
        hi = np.maximum(hi, (V @ U.T).max(0))
    return bool((lo > hi).any())
