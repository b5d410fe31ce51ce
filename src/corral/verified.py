"""Fewer robots proven by the verifier, and how conservative the capture condition is.

The capture condition (Sudsang [1]_, Lemmas 2 and 3) is sufficient, not
necessary: it sees only a convex subset ``B`` of the object and asks every
gap to be narrower than ``W(B) + 2r``.  :func:`corral.verify` decides the
cage itself (a proof, or an escape path checked exactly), so it can accept
placements the condition rejects.  Two uses of it:

:func:`verified_formation` (``formation(..., strategy="verified")``)
    Starts from the fewest-robot formation that passes the condition and
    looks for placements with fewer robots, accepting only what ``verify``
    proves caged.  Fewest first: for ``k = 2, 3, ...`` robots, in this
    order, ``k`` robots at the points of the object's outline (grown by
    ``r`` and a small clearance) deepest inside its convex hull, a
    ``1/(2k)`` share of the outline apart (robots in the notches); ``k``
    robots spread evenly by arc length along that outline, then along the
    hull grown the same way, each at the :data:`PHASES` shifts; the first
    ``k`` with a proven placement wins.  Then robots are removed one at a
    time from that placement (or from the fewest-robot formation when none
    was found) while the verifier proves what is left, trying first the
    :data:`REMOVALS` robots whose neighbours are closest (the first part
    spends at most half of the slices).  The search is
    bounded by work, not time: at most ``max_candidates`` verifier calls
    and ``max_total_slices`` orientation slices in all, so the same input
    gives the same answer (a candidate the verifier cannot settle within
    its budget is not accepted).
    The result says which proof it rests on (``proof``: ``"verify"`` or
    ``"capture-condition"`` when nothing fewer was proven) and carries the
    verifier's verdict.  Robots never overlap the object or each other.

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

import numpy as np

from ._checks import as_int, as_positive, as_radius, as_robots, freeze
from ._geometry import close_pairs
from .errors import InvalidParameterError

__all__ = ["CANDIDATE_SLICES", "MAX_CANDIDATES", "PHASES", "REMOVALS", "RETRY_SLICES",
           "Threshold", "escape_threshold", "verified_formation"]

#: Shifts along the curve (fractions of one spacing) tried for each spread.
PHASES = (0.0, 0.5)
#: Robots tried for each removal (those whose neighbours are closest first).
REMOVALS = 4
#: The most verifier calls one verified formation makes.
MAX_CANDIDATES = 40
#: The verifier's slices per candidate of a verified formation: a tight
#: candidate it cannot settle is dropped early, leaving the search's budget
#: to other placements (fewer robots and less time than 400 on the glyphs
#: of ``bench_fewer.py``).
CANDIDATE_SLICES = 150
#: ... and the slices of the second try of each placement of fewer robots it
#: could not settle, once the search is done (fewest robots first).
RETRY_SLICES = 400
# robots sit this fraction of r (plus the clearance) away from the object
_CLEAR = 0.02
# buffer arcs of this many segments per quarter circle
_QUAD_SEGS = 16


def _spread(ring: np.ndarray, k: int, phase: float) -> np.ndarray:
    """``k`` points evenly spaced by arc length along a closed ring, shifted by ``phase``."""
    seg = np.roll(ring, -1, axis=0) - ring
    length = np.hypot(seg[:, 0], seg[:, 1])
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

    d = r + clearance + _CLEAR * max(r, 1e-3 * _size(A))
    d /= math.cos(math.pi / (4 * _QUAD_SEGS))
    out = []
    for name, geom in (("outline", shapely.Polygon(A.exterior)),
                       ("hull", shapely.Polygon(A.exterior).convex_hull)):
        g = geom.buffer(d, quad_segs=_QUAD_SEGS)
        ring = np.asarray(g.exterior.coords)[:-1]
        if shapely.LinearRing(ring).is_ccw is False:
            ring = ring[::-1]
        out.append((name, ring))
    return out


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
                       max_candidates: int = MAX_CANDIDATES, max_total_slices: int = 2000,
                       subset=None, tolerance=None):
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
        The verifier's budget per candidate: a candidate it cannot settle is
        not accepted (those of fewer robots than found get a second try
        with :data:`RETRY_SLICES` at the end, while the budget lasts).
    max_candidates : int
        The most verifier calls.
    max_total_slices : int
        The most orientation slices over all verifier calls (the search's
        budget, counted in work, not in seconds: the same answer every run).
    subset, tolerance
        As for :func:`corral.formation` (the starting formation).

    Returns
    -------
    Formation
        ``strategy="verified"``; ``proof`` is ``"verify"`` (``verdict`` is
        the proof) when fewer robots than the fewest-robot formation were
        proven, else ``"capture-condition"`` (the fewest-robot formation
        itself).  ``capture`` is the capture condition's verdict on these
        robots (often false: that is the point).  ``bool`` is true either
        way: the placement is caged, by one proof or the other.

    Examples
    --------
    A U-shaped bracket: the condition needs six robots around its convex
    subset; the verifier proves two, one in the notch and one under the
    bar (the bar cannot slip out between them).

    >>> from corral.examples import u_shape
    >>> f = verified_formation(u_shape(3.0, 2.0, 0.6), 0.2)
    >>> from corral.formation import formation
    >>> formation(u_shape(3.0, 2.0, 0.6), 0.2).n, f.n, f.proof, f.verdict.status
    (6, 2, 'verify', 'caged')
    """
    from .capture import check_capture
    from .formation import formation
    from .shapes import as_shape
    from .verify import verify

    A = as_shape(shape)
    r = as_radius(radius)
    c = as_radius(clearance, name="clearance")
    max_slices = as_int(max_slices, "max_slices", low=32)
    budget = as_int(max_candidates, "max_candidates", low=0)
    total = as_int(max_total_slices, "max_total_slices", low=0)
    f0 = formation(A, r, strategy="fewest", clearance=c, subset=subset, tolerance=tolerance)
    Af = A.filled
    curves = dict(_curves(Af, r, c))
    calls = spent = 0
    undecided = []  # (robots, curve) the verifier ran out of slices on

    def proven(P, cap, curve=None, slices=None):
        """The verifier's proof for robots P, or None (also when the budget is
        spent); ``slices``: a retry with that many slices."""
        nonlocal calls, spent
        if calls >= budget or spent >= cap or not (_apart(P, r) and _clear(Af, P, r)):
            return None
        calls += 1
        try:
            v = verify(A, P, r, max_slices=min(slices or max_slices, max(32, cap - spent)),
                       tolerance=tolerance)
        except InvalidParameterError:  # a robot touches the object within the tolerance
            return None
        spent += v.slices
        if slices is None and v.reason == "budget-spent":
            undecided.append((P, curve))
        return v if v.status == "caged" else None

    def removals(best):
        """Robots removed one by one from ``best`` (or the fewest formation)
        while the verifier proves the rest."""
        current = np.asarray(f0.robots) if best is None else best[0]
        while len(current) > 2 and calls < budget and spent < total:
            step = None
            # the robots whose neighbours are closest first: the gap their removal opens
            # is the narrowest (at most REMOVALS tries per robot removed)
            opened = np.hypot(*(np.roll(current, -1, axis=0) - np.roll(current, 1, axis=0)).T)
            for i in np.argsort(opened, kind="stable")[:REMOVALS]:
                fewer = np.delete(current, i, axis=0)
                v = proven(fewer, total)
                if v is not None:
                    step = (fewer, v)
                    break
            if step is None:
                break
            best = (step[0], step[1], best[2] if best is not None else None)
            current = step[0]
        return best

    best = None  # (robots, verdict, curve name)
    # fewest first: k robots in the notches, spread along the outline, along the hull
    # (half the slices at most: the other half is kept for the removals)
    for k in range(2, f0.n):
        for curve, P in _candidates(curves, k):
            v = proven(P, total // 2, curve)
            if v is not None:
                best = (P, v, curve)
                break
        if best is not None or calls >= budget or spent >= total // 2:
            break
    # then robots removed one by one from the fewest formation (or from what was found)
    best = removals(best)
    # the placements of fewer robots the verifier could not settle, fewest first,
    # again with RETRY_SLICES each while the budget lasts
    for P, curve in sorted(undecided, key=lambda t: len(t[0])):
        if len(P) >= (f0.n if best is None else len(best[0])):
            continue
        v = proven(P, total, curve, slices=RETRY_SLICES)
        if v is not None:
            best = removals((P, v, curve))
    if best is None:
        return replace(f0, strategy="verified")
    P, v, curve = best
    cap = check_capture(A, P, r, subset=f0.subset, tolerance=tolerance)
    return replace(f0, robots=P, strategy="verified", capture=cap,
                   curve=curves[curve] if curve is not None else f0.curve,
                   proof="verify", verdict=v)


def _candidates(curves: dict, k: int):
    """Placements of ``k`` robots, in the order they are tried: in the notches, spread
    along the outline, spread along the hull (each at the :data:`PHASES`)."""
    ring = curves["outline"]
    notch = _notches(ring, k)
    if notch is not None:
        yield "outline", notch
    for name in ("outline", "hull"):
        for ph in PHASES:
            yield name, _spread(curves[name], k, ph)


def _notches(ring: np.ndarray, k: int):
    """``k`` points of the grown outline deepest inside its convex hull, apart.

    Greedy: the deepest point, then the deepest point farther than a ``1 / (2k)``
    share of the ring's length (along it) from those taken, and so on; returned
    in ring order.  None when the ring has fewer than ``k`` pocket points.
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
    free = depth > 1e-3 * scale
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
