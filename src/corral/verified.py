"""Fewer robots proven by the verifier, and how conservative the capture condition is.

The capture condition (Sudsang [1]_, Lemmas 2 and 3) is sufficient, not
necessary: it sees only a convex subset ``B`` of the object and asks every
gap to be narrower than ``W(B) + 2r``.  :func:`corral.verify` decides the
cage itself (a proof, or an escape path checked exactly), so it can accept
placements the condition rejects.  Two uses of it:

:func:`verified_formation` (``formation(..., strategy="verified")``)
    Starts from the fewest-robot formation that passes the condition (``n``
    robots) and looks for placements with fewer robots, accepting only what
    ``verify`` proves caged.  A *rung* ``k`` tries the first :data:`RUNG`
    placements of ``k`` robots on the object's outline (grown by ``r`` and
    a small clearance): at the points deepest inside its convex hull, a
    ``1/(2k)`` share of the outline apart (robots in the notches), then
    spread evenly by arc length along it (from its first point, then shifted
    by the :data:`PHASES`; then along the hull grown the same way).
    Rung 2 comes first (a quick escape rejects most two-robot placements,
    and a proof is the largest saving); then the fewest ``k`` with a proven
    rung is bisected between 2 and ``n`` (a rung that escapes, or that the
    verifier cannot settle, counts as failed: the search goes up; placements
    just short of enough robots are the ones the verifier rarely settles and
    the most costly, where a fewest-first ladder would spend its budget).  Robots
    are then removed one at a time from the best placement (or from the
    fewest-robot formation when none was found) while the verifier proves
    what is left, trying first the :data:`REMOVALS` robots whose neighbours
    are closest.  Last, the placements of fewer robots the verifier could
    not settle get a second try with :data:`RETRY_SLICES`, fewest first.
    The search is bounded by work, not time: at most ``max_candidates``
    verifier calls and ``max_work`` units of verifier work (:func:`work`:
    orientation slices, weighted by the robots and the object's vertices
    that each slice handles), so the same input gives the same answer.  A
    call that would not fit is not made; the fewest robots proven by then
    are returned, and :attr:`Search.cut` says so.  A candidate the verifier
    cannot settle within its slices is not accepted.
    The result says which proof it rests on (``proof``: ``"verify"`` or
    ``"capture-condition"`` when nothing fewer was proven), carries the
    verifier's verdict and the :class:`Search` record.  Robots never overlap
    the object or each other.

    *Among obstacles* (``obstacles=``, ``pose=``): the search starts from the
    fewest robots that close the cage with the walls
    (:func:`corral.barriers.formation_against`), candidates are spread only
    along the parts of the curves where a robot clears the obstacles (and the
    rungs start at one robot: a wall may do the rest), and the proofs are
    :func:`corral.barriers.verify`'s, with the wall discs inside the obstacles
    (an escape that fails its re-check on the obstacles just leaves the
    candidate unproven).  The wall discs count :data:`WALL_WEIGHT` robots each
    in the work.

:func:`escape_threshold`
    Scales a formation about a centre and brackets the scale at which the
    cage opens, both ends certified: the largest scale found that ``verify``
    proves caged and the smallest at which it finds an escape (its path
    re-checked exactly).  Beside it, the scale at which the capture
    condition stops holding.  Their ratio measures, per object, how
    conservative the sufficient condition is.  The verdict need not be
    monotone in the scale for a nonconvex object; the bracket is the one the
    bisection found, between two certified verdicts.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import partial
from itertools import islice

import numpy as np

from ._checks import (as_int, as_nonnegative, as_positive, as_radius, as_robots, freeze,
                      plain_fields)
from ._geometry import close_pairs
from .errors import InvalidParameterError

__all__ = ["CANDIDATE_SLICES", "MAX_CANDIDATES", "MAX_WORK", "PAIRS_PER_UNIT", "PHASES",
           "REMOVALS", "RESOLUTION", "RETRY_SLICES", "RUNG", "Search", "Threshold", "WALL_WEIGHT",
           "escape_threshold", "verified_formation", "work"]

#: Shifts along the curve (fractions of one spacing) tried for each spread.
PHASES = (0.0, 0.5)
#: Placements tried per number of robots (the first of :func:`_candidates`:
#: in the notches, then spread along the outline).
RUNG = 2
#: Robots tried for each removal (those whose neighbours are closest first).
REMOVALS = 4
#: The most verifier calls one verified formation makes.
MAX_CANDIDATES = 40
#: The verifier's slices per candidate of a verified formation: a tight
#: candidate it cannot settle is dropped, leaving the work to other placements.
CANDIDATE_SLICES = 150
#: ... and the slices of the second try of each placement of fewer robots it
#: could not settle, once the search is done (fewest robots first).
RETRY_SLICES = 400
#: The verifier work (:func:`work`) one verified formation spends at most:
#: about 2 s on the <= 200-vertex shapes of ``bench_fewer.py``.
MAX_WORK = 700.0
#: Robot-vertex pairs that cost the verifier about as much per slice as the
#: slice itself (each robot's forbidden region is a copy of the object: a
#: slice handles robots x vertices edges); measured on the shapes of
#: ``bench_fewer.py``, the unit of :func:`work`.
PAIRS_PER_UNIT = 512
#: What a wall disc of a verifier call among obstacles counts in :func:`work`, in
#: robots: the wall discs overlap, so their forbidden copies cost the slice's
#: union more than separate robots do (measured on the wall and corner scenes
#: of ``bench_fewer.py``: about 8x per unit of work at weight 1).
WALL_WEIGHT = 8
#: The verifier's orientation intervals of the first round (its default); the
#: first round also builds its windows about the start, so :func:`work`
#: charges it twice.
RESOLUTION = 32
# robots sit this fraction of r (plus the clearance) away from the object
_CLEAR = 0.02
# buffer arcs of this many segments per quarter circle
_QUAD_SEGS = 16


def work(robots: int, vertices: int, slices: int) -> float:
    """The verifier work of one call: the unit of ``verified_formation``'s budget.

    ``(1 + robots * vertices / PAIRS_PER_UNIT) * (slices + RESOLUTION)``
    for a call that sliced (``slices >= RESOLUTION``); without slicing (a
    quick escape: ``slices`` 0 or 1) the extra round is not charged.  A
    count, not a time: the same input spends the same work on every machine
    (a few milliseconds per unit on the shapes of ``bench_fewer.py``, within
    a factor of about two either way).

    Parameters
    ----------
    robots : int
        The robots of the call.
    vertices : int
        The object's vertices.
    slices : int
        The orientation slices the verdict reports.

    Returns
    -------
    float

    Examples
    --------
    >>> work(4, 128, 100), work(4, 128, 1)
    (264.0, 2.0)
    """
    extra = RESOLUTION if slices >= RESOLUTION else 0
    return _per_slice(robots, vertices) * (slices + extra)


def _per_slice(robots: int, vertices: int) -> float:
    """The work of one slice of ``robots`` robots around ``vertices`` vertices."""
    return 1 + robots * vertices / PAIRS_PER_UNIT


@dataclass(frozen=True)
class Search:
    """How the search of :func:`verified_formation` went.

    Attributes
    ----------
    calls : int
        Verifier calls made.
    work : float
        Verifier work spent (:func:`work`).
    max_work : float
        The work budget.
    cut : bool
        True when the budget (``max_work`` or ``max_candidates``) ran out
        before the search was done: the result is the fewest robots proven
        by then, and a larger budget may find fewer.
    detail : str
        The same in words.
    """

    calls: int
    work: float
    max_work: float
    cut: bool
    detail: str

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return plain_fields(self)


def _spread(ring: np.ndarray, free, k: int, phase: float) -> np.ndarray:
    """``k`` points evenly spaced by arc length along a closed ring, shifted by
    ``phase``; with a mask ``free`` of the ring's points, along its free pieces only
    (the edges between two free points)."""
    seg = np.roll(ring, -1, axis=0) - ring
    length = np.hypot(seg[:, 0], seg[:, 1])
    if free is not None:
        length = np.where(free & np.roll(free, -1), length, 0.0)
        if not length.any():
            return np.zeros((0, 2))
    cum = np.concatenate([[0.0], np.cumsum(length)])
    s = (np.arange(k) + phase) * cum[-1] / k
    i = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(ring) - 1)
    t = (s - cum[i]) / np.where(length[i] > 0, length[i], 1.0)
    return ring[i] + t[:, None] * seg[i]


def _curves(A, r: float, clearance: float) -> list[tuple[str, np.ndarray]]:
    """The outline and the hull of ``A`` (holes filled) grown so that robots clear it.

    The buffer's chords cut inside its arcs by at most ``d (1 - cos(pi / (4 q)))``;
    the distance is inflated by that, so every point of the ring is at least
    ``r + clearance`` (and a small margin) from ``A``.
    """
    import shapely

    d = _standoff(A, r, clearance) / math.cos(math.pi / (4 * _QUAD_SEGS))
    out = []
    for name, geom in (("outline", shapely.Polygon(A.exterior)),
                       ("hull", shapely.Polygon(A.exterior).convex_hull)):
        g = geom.buffer(d, quad_segs=_QUAD_SEGS)
        ring = np.asarray(g.exterior.coords)[:-1]
        if shapely.LinearRing(ring).is_ccw is False:
            ring = ring[::-1]
        out.append((name, ring))
    return out


def _standoff(A, r: float, clearance: float) -> float:
    """How far a candidate robot's centre keeps from the object (and from the
    obstacles): ``r``, the clearance and :data:`_CLEAR` of ``r``."""
    return r + clearance + _CLEAR * max(r, 1e-3 * _size(A))


def _size(A) -> float:
    x0, y0, x1, y1 = A.bounds
    return float(math.hypot(x1 - x0, y1 - y0))


def _apart(P: np.ndarray, r: float) -> bool:
    """No two robot discs overlap."""
    return len(close_pairs(P, 2 * r)[0]) == 0


def _clear(A, P: np.ndarray, r: float) -> bool:
    """Every robot disc lies outside the object."""
    import shapely

    inside = shapely.contains_xy(A.geometry, P[:, 0], P[:, 1])
    dist = shapely.distance(A.geometry.boundary, shapely.points(P))
    return bool((~inside & (dist > r)).all())


def verified_formation(shape, radius, *, clearance: float = 0.0,
                       max_slices: int = CANDIDATE_SLICES,
                       max_candidates: int = MAX_CANDIDATES, max_work: float = MAX_WORK,
                       subset=None, tolerance=None, obstacles=None, pose=None):
    """The fewest robots found that ``verify`` proves caged (see the module notes).

    Parameters
    ----------
    shape : array_like, shapely.Polygon or Shape
        The object.
    radius : float
        Robot radius ``r``.
    clearance : float
        Extra distance between the robot discs and the object.
    max_slices : int
        The verifier's slices per candidate: a candidate it cannot settle is
        not accepted (those of fewer robots than found get a second try
        with :data:`RETRY_SLICES` at the end, while the budget lasts).
    max_candidates : int
        The most verifier calls.
    max_work : float
        The most verifier work over all calls (:func:`work`): the search's
        budget, counted in slices, not in seconds, so the same answer every
        run.  Each call gets at most the slices that still fit.
    subset, tolerance
        As for :func:`corral.formation` (the starting formation).
    obstacles : sequence of (m, 2) array_like, optional
        Static obstacles (world coordinates) that close the cage beside the
        robots (:mod:`corral.barriers`): the search starts from the fewest
        robots that close it with the walls (:func:`corral.formation` with
        ``obstacles``), places candidates only where their discs clear the
        obstacles, and accepts what :func:`corral.barriers.verify` proves
        caged among them.
    pose : (3,) array_like, optional
        With ``obstacles``: the object's pose among them (default
        ``(0, 0, 0)``); the robots are in world coordinates.

    Returns
    -------
    Formation
        ``strategy="verified"``; ``proof`` is ``"verify"`` (``verdict`` is
        the proof) when fewer robots than the fewest-robot formation were
        proven, else ``"capture-condition"`` (the fewest-robot formation
        itself).  ``capture`` is the capture condition's verdict on these
        robots (often false: that is the point).  ``search`` is the
        :class:`Search` record (``search.cut``: the budget ran out).
        ``bool`` is true either way: the placement is caged, by one proof
        or the other.

    Examples
    --------
    A U-shaped bracket: the condition needs six robots around its convex
    subset; within the default budget the verifier proves two, one in the
    notch and one under the bar (the bar cannot slip out between them), and
    with less work four.

    >>> from corral.examples import u_shape
    >>> from corral.formation import formation
    >>> u = u_shape(3.0, 2.0, 0.6)
    >>> f = verified_formation(u, 0.2)
    >>> formation(u, 0.2).n, f.n, f.proof, f.verdict.status, f.search.cut
    (6, 2, 'verify', 'caged', False)
    >>> f = verified_formation(u, 0.2, max_work=300)
    >>> f.n, f.search.cut, f.search.work <= 300
    (4, True, True)

    The L bracket in a corner: the condition with the walls needs two robots;
    the verifier proves one, in the notch (the walls keep the bracket from
    turning, the robot from sliding out).

    >>> from corral.examples import l_shape
    >>> floor = [[-3, -3], [5, -3], [5, -0.02], [-3, -0.02]]
    >>> side = [[-3, -3], [-0.02, -3], [-0.02, 5], [-3, 5]]
    >>> formation(l_shape(), 0.1, obstacles=[floor, side]).n
    2
    >>> f = verified_formation(l_shape(), 0.1, obstacles=[floor, side])
    >>> f.n, f.proof, f.verdict.status, f.robots.round(2).tolist()
    (1, 'verify', 'caged', [[1.1, 1.1]])
    """
    from .capture import check_capture
    from .formation import formation
    from .shapes import as_pose, as_shape

    A = as_shape(shape)
    r = as_radius(radius)
    c = as_radius(clearance, name="clearance")
    max_slices = as_int(max_slices, "max_slices", low=RESOLUTION)
    max_calls = as_int(max_candidates, "max_candidates", low=0)
    max_work = as_nonnegative(max_work, "max_work")
    polys = []
    if obstacles is not None and len(obstacles):
        from .barriers import _polygons
        from .barriers import check_capture as check_with_walls

        polys = _polygons(obstacles)
        f0 = formation(A, r, clearance=c, subset=subset, tolerance=tolerance,
                       obstacles=polys, pose=pose)
        A = A.moved(as_pose((0.0, 0.0, 0.0) if pose is None else pose))
        check_capture = partial(check_with_walls, obstacles=polys)
    else:
        if pose is not None:
            raise InvalidParameterError("pose applies only with obstacles (the object's pose "
                                        "among them)")
        f0 = formation(A, r, strategy="fewest", clearance=c, subset=subset,
                       tolerance=tolerance)
    s = _Search(A, r, tolerance, max_calls, max_work, polys, c)
    curves = {name: s.free_on(ring) for name, ring in _curves(A.filled, r, c)}

    def rung(k):
        """The first proven of the rung's placements of k robots, or None."""
        for curve, P in islice(_candidates(curves, k), RUNG):
            v = s.proven(P, max_slices, curve)
            if v is not None:
                return P, v, curve
        return None

    def removals(best):
        """Robots removed one by one from ``best`` (or the fewest formation)
        while the verifier proves the rest."""
        current = np.asarray(f0.robots) if best is None else best[0]
        while len(current) > fewest and not s.exhausted():
            step = None
            # the robots whose neighbours are closest first: the gap their removal opens
            # is the narrowest (at most REMOVALS tries per robot removed)
            opened = np.hypot(*(np.roll(current, -1, axis=0) - np.roll(current, 1, axis=0)).T)
            for i in np.argsort(opened, kind="stable")[:REMOVALS]:
                fewer = np.delete(current, i, axis=0)
                v = s.proven(fewer, max_slices)
                if v is not None:
                    step = (fewer, v)
                    break
            if step is None:
                break
            best = (step[0], step[1], best[2] if best is not None else None)
            current = step[0]
        return best

    best = None  # (robots, verdict, curve name)
    # rung 2 (with walls 1) first, then bisection: lo failed, hi proven (n: by the condition)
    fewest = 1 if polys else 2
    lo, hi, k = fewest - 1, f0.n, fewest
    while lo < k < hi and not s.exhausted():
        found = rung(k)
        if found is not None:
            best, hi = found, k
        else:
            lo = k
        k = (lo + hi) // 2
    best = removals(best)
    # the placements of fewer robots the verifier could not settle, fewest first,
    # again with RETRY_SLICES each while the budget lasts
    for P, curve in sorted(s.undecided, key=lambda t: len(t[0])):
        if len(P) >= (f0.n if best is None else len(best[0])):
            continue
        v = s.proven(P, RETRY_SLICES, curve, retry=True)
        if v is not None:
            best = removals((P, v, curve))
    search = s.record()
    if best is None:
        return replace(f0, strategy="verified", search=search)
    P, v, curve = best
    cap = check_capture(A, P, r, subset=f0.subset, tolerance=tolerance)
    return replace(f0, robots=P, strategy="verified", capture=cap,
                   curve=curves[curve][0] if curve is not None else f0.curve,
                   proof="verify", verdict=v, search=search)


class _Search:
    """The verifier calls of one verified formation, within its budget.

    Counts the calls and the work (:func:`work`), keeps the placements the
    verifier could not settle, and notes when a call did not fit (``cut``).
    """

    def __init__(self, A, r: float, tolerance, max_calls: int, max_work: float,
                 polys: list = (), clearance: float = 0.0):
        self.A, self.Af, self.r, self.tolerance = A, A.filled, r, tolerance
        self.max_calls, self.max_work = max_calls, max_work
        self.calls, self.work, self.cut = 0, 0.0, False
        self.undecided: list[tuple[np.ndarray, str | None]] = []
        self.polys = list(polys)
        self.walls = np.zeros((0, 2))
        if self.polys:
            import shapely

            from .barriers import _verifier_walls

            self.union = shapely.union_all(self.polys)
            # robots keep from the obstacles what they keep from the object
            self.need = _standoff(A, r, clearance)
            self.walls = _verifier_walls(A, self.polys, r)

    def free_on(self, ring: np.ndarray):
        """``ring`` and which of its points a robot may take: without obstacles
        the ring as it is and None (all); with them, the ring split into edges of
        at most ``r / 2`` and the points clear of the obstacles."""
        if not self.polys:
            return ring, None
        import shapely

        step = 0.5 * self.r if self.r > 0 else 0.005 * _size(self.A)
        ring = np.asarray(shapely.segmentize(shapely.LinearRing(ring), step).coords)[:-1]
        return ring, self._clear_of_walls(ring)

    def _clear_of_walls(self, P: np.ndarray) -> np.ndarray:
        import shapely

        return shapely.distance(self.union, shapely.points(P)) >= self.need

    def _robots(self, P: np.ndarray) -> int:
        """The discs the verifier handles for robots ``P``: with the wall discs it keeps."""
        if not self.polys:
            return len(P)
        from .barriers import _near_walls

        return len(P) + WALL_WEIGHT * len(_near_walls(self.A, P, self.r, self.walls))

    def exhausted(self) -> bool:
        """No further call fits (a call needs one round of slices); the search
        stops there, so it is marked cut."""
        out = self.calls >= self.max_calls or self._fits(2) < RESOLUTION
        self.cut |= out
        return out

    def _fits(self, robots: int) -> int:
        """The most slices a call with ``robots`` robots may still spend."""
        per = _per_slice(robots, self.A.n_vertices)
        return int((self.max_work - self.work) / per) - RESOLUTION

    def proven(self, P: np.ndarray, slices: int, curve: str | None = None, *,
               retry: bool = False):
        """The verifier's proof for robots ``P`` within ``slices`` (fewer if
        the budget is short), or None: not proven, or no call fits."""
        from .verify import verify

        if len(P) == 0 or not (_apart(P, self.r) and _clear(self.Af, P, self.r)):
            return None
        if self.polys:
            if not self._clear_of_walls(P).all():
                return None
            from .barriers import _verify

            def verify(A, P, r, *, resolution, max_slices, tolerance):
                # an escape that fails its re-check on the obstacles is not sought again
                # with every wall disc: the placement is not proven either way
                return _verify(A, P, r, self.polys, resolution, max_slices, 0, None, tolerance,
                               retry=False)
        robots = self._robots(P)
        cap = min(slices, self._fits(robots))
        if self.calls >= self.max_calls or cap < RESOLUTION:
            self.cut = True
            return None
        self.calls += 1
        try:
            v = verify(self.A, P, self.r, resolution=RESOLUTION, max_slices=cap,
                       tolerance=self.tolerance)
        except InvalidParameterError:  # a robot touches the object within the tolerance
            return None
        self.work += work(robots, self.A.n_vertices, v.slices)
        if not retry and v.reason == "budget-spent":
            self.undecided.append((P, curve))
        return v if v.status == "caged" else None

    def record(self) -> Search:
        """The :class:`Search` of the calls made."""
        why = ("the budget ran out before the search was done: the fewest robots proven "
               "by then" if self.cut else "the search was done within the budget")
        return Search(calls=self.calls, work=float(self.work), max_work=float(self.max_work),
                      cut=self.cut, detail=f"{self.calls} verifier calls, work "
                      f"{self.work:.0f} of {self.max_work:.0f}; {why}")


def _candidates(curves: dict, k: int):
    """Placements of ``k`` robots, most promising first: in the notches, spread along
    the outline, spread along the hull (each at the :data:`PHASES`); a rung of
    :func:`verified_formation` tries the first :data:`RUNG` of them.  ``curves``
    maps a name to its ring and the mask of the points robots may take (None:
    all), and only those are used."""
    ring, free = curves["outline"]
    notch = _notches(ring, k, free)
    if notch is not None:
        yield "outline", notch
    for name in ("outline", "hull"):
        for ph in PHASES:
            yield name, _spread(*curves[name], k, ph)


def _notches(ring: np.ndarray, k: int, free=None):
    """``k`` points of the grown outline deepest inside its convex hull, apart.

    Greedy: the deepest point, then the deepest point farther than a ``1 / (2k)``
    share of the ring's length (along it) from those taken, and so on; returned
    in ring order.  None when the ring has fewer than ``k`` pocket points (among
    the ``free`` ones, when a mask is given).
    """
    import shapely

    hull = shapely.Polygon(ring).convex_hull.exterior
    depth = shapely.distance(hull, shapely.points(ring))
    seg = np.hypot(*(np.roll(ring, -1, axis=0) - ring).T)
    pos = np.concatenate([[0.0], np.cumsum(seg)[:-1]])
    L = float(seg.sum())
    scale = float(depth.max()) if len(depth) else 0.0
    if scale <= 0:
        return None
    taken = []
    free = (depth > 1e-3 * scale) & (True if free is None else free)
    while len(taken) < k and free.any():
        i = int(np.argmax(np.where(free, depth, -np.inf)))
        taken.append(i)
        along = np.abs(pos - pos[i])
        free &= np.minimum(along, L - along) > L / (2 * k)
    if len(taken) < k:
        return None
    return ring[np.sort(taken)]


# ----------------------------------------------------------------------------- thresholds


@dataclass(frozen=True, eq=False)
class Threshold:
    """Where a scaled formation stops caging: :func:`escape_threshold`.

    Attributes
    ----------
    caged : float
        The largest scale found at which the cage is proven (nan if none
        was found): by ``verify``, or by the capture condition (a proof too)
        where the verifier cannot settle the scales beyond it.
    caged_by : str
        ``"verify"`` or ``"capture-condition"``: the proof at ``caged``.
    escapes : float
        The smallest scale found at which ``verify`` finds an escape, its path
        checked exactly (nan if none was found).
    condition : float
        The largest scale found at which the capture condition holds (nan if
        it holds at none of the scales tried).
    condition_fails : float
        The smallest scale found above ``condition`` at which it fails.
    ratio : float
        ``caged / condition``: how much further than the condition the cage
        is proven (>= 1; nan when either is nan).
    center : (2,) float array
        The centre of the scaling.
    verdicts : tuple of (float, str)
        Every scale the verifier was asked about and its status, in order.
    reason : str
        ``"bracketed"`` (both ends found within ``rel_tol``), ``"unknown"``
        (the verifier could not settle a scale inside the bracket: it stops
        there), ``"steps"`` (the step budget ran out) or ``"no-cage"`` /
        ``"no-escape"`` (one end was never found).
    """

    caged: float
    escapes: float
    condition: float
    condition_fails: float
    ratio: float
    caged_by: str
    center: np.ndarray
    verdicts: tuple = field(repr=False)
    reason: str

    def __post_init__(self) -> None:
        freeze(self)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {"caged": self.caged, "escapes": self.escapes, "condition": self.condition,
                "condition_fails": self.condition_fails, "ratio": self.ratio,
                "caged_by": self.caged_by,
                "center": np.asarray(self.center).tolist(),
                "verdicts": [[float(s), v] for s, v in self.verdicts], "reason": self.reason}


def _bracket(judge, lo_ok: bool, grow: float, max_steps: int):
    """From scale 1, step by ``grow`` until the judge flips; returns (ok scale, bad scale).

    ``judge(s)`` is True, False or None (undecided, or no valid scale).
    """
    s, ok, bad = 1.0, math.nan, math.nan
    first = judge(s)
    if first is True:
        ok = s
        for _ in range(max_steps):
            s *= grow
            j = judge(s)
            if j is True:
                ok = s
            elif j is False:
                return ok, s
        return ok, bad
    if first is False:
        bad = s
    for _ in range(max_steps):
        s /= grow
        j = judge(s)
        if j is True:
            return s, bad
        if j is False:
            bad = s
        if j is None and s < 1e-6:
            break
    return ok, bad


def escape_threshold(shape, robots, radius, *, center=None, rel_tol: float = 2e-3,
                     max_slices: int = 2000, max_steps: int = 24, tolerance=None) -> Threshold:
    """Bracket the scale of a formation at which the cage opens (see the module notes).

    Parameters
    ----------
    shape : array_like, shapely.Polygon or Shape
        The object.
    robots : (n, 2) array_like
        The formation at scale 1, in cycle order.
    radius : float
        Robot radius ``r`` (not scaled).
    center : (2,) array_like, optional
        Centre of the scaling; default the mean of the robots.
    rel_tol : float
        Stop when ``escapes / caged - 1 <= rel_tol`` (and the same for the
        condition).
    max_slices : int
        The verifier's budget per scale.
    max_steps : int
        The most verifier calls for the bracketing and for the bisection
        (each).
    tolerance
        As for :func:`corral.verify` and :func:`corral.check_capture`.

    Returns
    -------
    Threshold

    Examples
    --------
    Eight point robots around a unit square: the condition holds while the
    gaps are shorter than the width, up to the ring radius ``1 / (2 sin(pi/8))``.
    For a convex object that is the true threshold: just beyond it the
    cage is too tight for the verifier to settle (with 400 slices), and it
    finds an escape within 5 %.

    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> ring = np.c_[np.cos(a), np.sin(a)]
    >>> t = escape_threshold([[-.5, -.5], [.5, -.5], [.5, .5], [-.5, .5]], ring, 0.0,
    ...                      max_slices=400)
    >>> round(t.condition, 4), round(1 / (2 * math.sin(math.pi / 8)), 4)
    (1.3066, 1.3066)
    >>> bool(t.condition <= t.caged < t.escapes < 1.4), t.caged_by
    (True, 'capture-condition')
    """
    from .capture import check_capture
    from .shapes import as_shape
    from .verify import verify

    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    rel_tol = as_positive(rel_tol, "rel_tol")
    max_slices = as_int(max_slices, "max_slices", low=32)
    max_steps = as_int(max_steps, "max_steps", low=1)
    c = P.mean(axis=0) if center is None else np.asarray(center, dtype=float).reshape(2)
    if not np.isfinite(c).all():
        raise InvalidParameterError(f"center must be two finite numbers, got {center!r}")
    Af = A.filled

    def at(s):
        return c + s * (P - c)

    verdicts = []

    def by_verify(s):
        Q = at(s)
        if not _clear(Af, Q, r):
            return None
        try:
            v = verify(A, Q, r, max_slices=max_slices, tolerance=tolerance)
        except InvalidParameterError:
            return None
        verdicts.append((float(s), v.status))
        return {"caged": True, "escapes": False}.get(v.status)

    def by_condition(s):
        Q = at(s)
        if not _clear(Af, Q, r):
            return None
        return bool(check_capture(A, Q, r, tolerance=tolerance))

    cond_ok, cond_bad = _bracket(by_condition, True, 1.05, 200)
    cond_ok, cond_bad, _ = _bisect(by_condition, cond_ok, cond_bad, rel_tol * 1e-2, 80)
    ok, bad = _bracket(by_verify, True, 1.25, max_steps)
    caged_by = "verify"
    if not math.isnan(cond_ok) and (math.isnan(ok) or cond_ok > ok) and (
            math.isnan(bad) or cond_ok < bad):
        ok, caged_by = cond_ok, "capture-condition"  # the condition is a proof too
    ok, bad, reason = _bisect(by_verify, ok, bad, rel_tol, max_steps)
    if caged_by == "capture-condition" and any(s == ok and v == "caged" for s, v in verdicts):
        caged_by = "verify"
    if math.isnan(ok):
        reason = "no-cage"
    elif math.isnan(bad):
        reason = "no-escape"
    ratio = ok / cond_ok if not (math.isnan(ok) or math.isnan(cond_ok)) else math.nan
    return Threshold(caged=float(ok), escapes=float(bad), condition=float(cond_ok),
                     condition_fails=float(cond_bad), ratio=float(ratio), caged_by=caged_by,
                     center=np.array(c, dtype=float), verdicts=tuple(verdicts), reason=reason)


def _bisect(judge, ok: float, bad: float, rel_tol: float, max_steps: int):
    """Shrink ``[ok, bad]`` (judge True at ok, False at bad) to ``rel_tol``.

    A scale the judge cannot settle (None) is not certified either way: the
    search goes on below it (raising ``ok`` as far as it can be proven) and
    ``bad`` stays the smallest certified failure; the reason is then
    ``"unknown"``.
    """
    if math.isnan(ok) or math.isnan(bad):
        return ok, bad, "bracketed"
    hi = bad  # the search's upper end: bad, or the lowest unsettled scale
    for _ in range(max_steps):
        if abs(hi / ok - 1) <= rel_tol:
            break
        m = 0.5 * (ok + hi)
        j = judge(m)
        if j is True:
            ok = m
        elif j is False:
            bad = hi = m
        else:
            hi = m
    if abs(hi / ok - 1) > rel_tol:
        return ok, bad, "steps"
    return ok, bad, ("bracketed" if hi == bad else "unknown")
