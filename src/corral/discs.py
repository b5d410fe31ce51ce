"""Independent Capturing Discs: how far each robot may wander.

Sudsang [1]_ (Section 4.1) gives every robot of a capturing formation a disc
``Omega_i`` such that *any* choice of robot centers, one in each disc, still
captures the object: the robots then move independently.  corral computes
the paper's uniform discs and, beyond the paper, maximal discs of unequal
radii with moved centers.

The guarantee
-------------
Let ``c_i`` and ``rho_i`` be the disc centers and radii (counter-clockwise),
``D = W + 2r`` and ``K = B_r = B + D(r)``.  A choice ``x_i`` in every disc
passes every rule of :func:`corral.capture.check_capture` when:

b. **No overlap**: ``distance(c_i, A) >= rho_i + r``.
o. **Robots apart** (rule ``"robots-overlap"``):
   ``|c_i - c_j| >= rho_i + rho_j + 2r`` for every pair
   ``i != j`` (touching allowed): robots anywhere in their discs never
   overlap each other.  Only pairs with
   ``|c_i - c_j| < 2r + 2D`` get a row: the gap rows give ``rho_i < D``, so
   the others hold anyway.
c. **Gaps**: ``|c_i - c_{i+1}| + rho_i + rho_{i+1} < D``.
a, d. **Convex cycle**.  The *line bound*: if a line meets the discs of
   radii ``rho_a, rho_b`` around ``c_a, c_b`` (``g = |c_b - c_a|``), a point
   ``y`` at distance ``h >= 0`` to one side of the line ``c_a c_b``, whose
   foot is at ``c_a + t (c_b - c_a)``, stays strictly on that side when
   ``h (1 - (rho_a + rho_b) / g) > |1 - t| rho_a + |t| rho_b``: the line
   passes within ``|1 - t| rho_a + |t| rho_b`` of the foot and is tilted by
   ``tau`` with ``sin tau <= (rho_a + rho_b) / g``, so the distance is at
   least ``h cos tau - ...`` and ``cos tau >= 1 - sin tau``.  Applied to
   disc ``i`` and the line through discs ``i - 1, i + 1`` (``y`` any point of
   disc ``i``, so ``h`` is reduced by ``rho_i``), every robot is a strictly
   convex vertex for every choice; the total turning is then continuous in
   the choice, a multiple of ``2 pi`` and ``2 pi`` at the centers, so every
   choice is a simple convex cycle.
e. **Surrounding**, gap ``i`` (discs ``i, i + 1``), by either of:

   I. *Enclosed*: the line bound keeps every point of ``K`` strictly inside
      (applied to the vertices of ``B`` with ``h`` reduced by ``r``).  Then
      ``K`` never meets the gap line.
   II. *Straddling*: with unit normals ``nu_i`` and support values
      ``beta_i = h_B(nu_i) + r`` (so ``K`` lies in ``H_i = {nu_i . x <=
      beta_i}``): disc ``i`` lies strictly outside ``H_i`` and disc ``i + 1``
      inside it, and vice versa; the apex ``o`` of the wedge
      ``H_i ∩ H_{i+1}`` lies strictly outside every gap line (line bound);
      the innermost point of ``K`` lies strictly inside every gap line (line
      bound); and ``|c_i - o| + rho_i < D``, ``|c_{i+1} - o| + rho_{i+1} <
      D``.  Then for robots ``a, b``: the rays of the line beyond ``a`` and
      beyond ``b`` leave ``H_i``, resp. ``H_{i+1}``, so ``K`` meets the line
      only between the robots; ``K`` has a point inside, so the wedge crosses
      the line and the part of ``K`` beyond it lies in the triangle
      ``(o, a*, b*)`` inside ``conv(o, a, b)``, of diameter ``< D``.  Had the
      normals of that part turned by ``pi`` or more it would contain two
      support points of ``K`` at distance ``>= D``, the width of ``K``
      (Lemma 1).

All constraints are linear in the radii for fixed centers: the maximal discs
solve a linear program (:func:`scipy.optimize.linprog`, HiGHS) for the
largest smallest radius, then the largest sum, and move the centers by a
seeded local search.  Strict inequalities keep a relative slack of ``1e-7``.

References
----------
.. [1] A. Sudsang, "A sufficient condition for capturing an object in the
   plane with disc-shaped robots", IEEE ICRA 2002.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ._checks import as_int
from ._geometry import nearest_on_polygon
from .capture import as_radius, as_robots, check_capture
from .errors import InfeasibleError, InvalidParameterError
from .formation import STRATEGIES, formation
from .shapes import as_shape, signed_area
from .tolerance import as_tolerance
from .width import width

__all__ = ["CapturingDiscs", "best_cage", "capturing_discs", "is_capturing"]

_SLACK = 1e-7


@dataclass(frozen=True, eq=False)
class CapturingDiscs:
    """Independent capturing discs returned by :func:`capturing_discs`.

    Attributes
    ----------
    centers : (n, 2) float array
        Disc centers, in the order of the given robots.
    radii : (n,) float array
        Disc radii (``>= 0``); a robot center may be anywhere in its disc.
    robots : (n, 2) float array
        The formation the discs were built from.
    radius : float
        The robot radius ``r``.
    subset : (k, 2) float array
        The convex subset ``B`` of the capture condition.
    width : float
        ``W``, the width of ``B``.
    maximal : bool
        True for maximal discs, False for the paper's uniform discs.
    """

    centers: np.ndarray
    radii: np.ndarray
    robots: np.ndarray
    radius: float
    subset: np.ndarray = field(repr=False)
    width: float = 0.0
    maximal: bool = False

    @property
    def min_radius(self) -> float:
        """The smallest disc radius."""
        return float(self.radii.min())

    def contains(self, positions):
        """Whether robot centers lie in their discs.

        Parameters
        ----------
        positions : (n, 2) or (k, n, 2) array_like

        Returns
        -------
        bool or (k,) bool array
        """
        P = np.asarray(positions, dtype=np.float64)
        if P.shape[-2:] != self.centers.shape or P.ndim not in (2, 3):
            raise InvalidParameterError(
                f"positions must have shape ({len(self.centers)}, 2) or "
                f"(k, {len(self.centers)}, 2), got {P.shape}"
            )
        d = np.hypot(*(P - self.centers).transpose(-1, *range(P.ndim - 1)))
        inside = (d <= self.radii).all(-1)
        return bool(inside) if P.ndim == 2 else inside

    def sample(self, k: int, rng=0) -> np.ndarray:
        """``k`` random robot choices, uniform in the discs: (k, n, 2).

        ``rng`` (a Generator, a seed, or None for fresh entropy) defaults to
        0: the same choices every call.
        """
        g = np.random.default_rng(rng)
        n = len(self.centers)
        rad = self.radii * np.sqrt(g.random((k, n)))
        ang = 2 * np.pi * g.random((k, n))
        return self.centers + rad[..., None] * np.stack([np.cos(ang), np.sin(ang)], -1)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "maximal": bool(self.maximal),
            "radius": float(self.radius),
            "width": float(self.width),
            "min_radius": self.min_radius,
            "centers": self.centers.tolist(),
            "radii": self.radii.tolist(),
            "robots": np.asarray(self.robots).tolist(),
            "subset": np.asarray(self.subset).tolist(),
        }


# ----------------------------------------------------------------------------- constraints


def _unit(v):
    return v / np.maximum(np.hypot(v[..., 0], v[..., 1]), 1e-300)[..., None]


def _bisectors(C):
    e1 = _unit(C - np.roll(C, 1, axis=0))
    e2 = _unit(np.roll(C, -1, axis=0) - C)
    right = lambda e: np.stack([e[..., 1], -e[..., 0]], -1)  # noqa: E731
    return _unit(right(e1) + right(e2))


def _line_terms(ca, cb, y, side):
    """h, t of points y (..., 2) to the directed lines ca -> cb (n, 2).

    side=+1 measures to the left, -1 to the right.  Returns h, t, g with
    broadcasting y (n, m, 2) or (n, 2).
    """
    e = cb - ca
    g = np.hypot(e[:, 0], e[:, 1])
    d = e / g[:, None]
    lam = side * np.stack([-d[:, 1], d[:, 0]], -1)
    if y.ndim == 3:
        rel = y - ca[:, None, :]
        h = (rel * lam[:, None, :]).sum(-1)
        t = (rel * d[:, None, :]).sum(-1) / g[:, None]
    else:
        rel = y - ca
        h = (rel * lam).sum(-1)
        t = (rel * d).sum(-1) / g
    return h, t, g


@dataclass
class _Rows:
    """Constraint rows ``sum_k a_k rho_{j_k} <= b`` (at most 3 terms each)."""

    idx: np.ndarray  # (R, 3) int, -1 unused
    coef: np.ndarray  # (R, 3)
    b: np.ndarray  # (R,)

    def value(self, rho):
        v = np.where(self.idx >= 0, self.coef * rho[np.maximum(self.idx, 0)], 0.0)
        return v.sum(1)

    def ok(self, rho):
        return self.value(rho) <= self.b

    def common(self):
        """Largest common radius each row allows (inf when unconstrained)."""
        s = np.where(self.idx >= 0, self.coef, 0.0).sum(1)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(s > 0, self.b / s, np.where(self.b >= 0, np.inf, -np.inf))


def _rows(idx, coef, b) -> _Rows:
    idx = np.asarray(idx, dtype=np.int64).reshape(len(b), -1)
    coef = np.asarray(coef, dtype=np.float64).reshape(len(b), -1)
    pad = 3 - idx.shape[1]
    if pad:
        idx = np.concatenate([idx, -np.ones((len(b), pad), np.int64)], 1)
        coef = np.concatenate([coef, np.zeros((len(b), pad))], 1)
    return _Rows(idx, coef, np.asarray(b, dtype=np.float64))


def _nearest_on_polygon(pts, poly):
    """Nearest points of the closed polygon boundary to pts (n, 2)."""
    return np.stack(nearest_on_polygon(pts[:, 0], pts[:, 1], poly), -1)


def _normal_at(B, r, Y):
    """Outward unit normals of K = B + D(r) near boundary points Y (n, 2)."""
    q = _nearest_on_polygon(Y, B)
    v = Y - q
    dist = np.hypot(v[:, 0], v[:, 1])
    # points on B itself (r = 0): the normal of the nearest edge
    e = np.roll(B, -1, axis=0) - B
    o = _unit(np.stack([e[:, 1], -e[:, 0]], -1))
    rel = Y[:, None, :] - B[None]
    d = np.abs(rel[..., 0] * e[None, :, 1] - rel[..., 1] * e[None, :, 0]) / np.hypot(*e.T)[None]
    edge_n = o[np.argmin(d, 1)]
    return np.where((dist > 1e-12)[:, None], _unit(v), edge_n)


@lru_cache(maxsize=16)
def _grown(data: bytes, shape: tuple, r: float) -> np.ndarray:
    import shapely

    B = np.frombuffer(data).reshape(shape)
    return np.asarray(shapely.Polygon(B).buffer(r, quad_segs=8).exterior.coords)[:-1]


def _chord_normals(B, r, C, nxt):
    """Normals of K where the gap lines enter and leave it (nan if they miss)."""
    K = _grown(B.tobytes(), B.shape, r) if r > 0 else B
    e = nxt - C
    g = np.hypot(e[:, 0], e[:, 1])
    d = e / g[:, None]
    lam = np.stack([-d[:, 1], d[:, 0]], -1)
    rel = K[None] - C[:, None]
    h = (rel * lam[:, None]).sum(-1)
    s = (rel * d[:, None]).sum(-1)
    h2, s2 = np.roll(h, -1, 1), np.roll(s, -1, 1)
    cross = (h > 0) != (h2 > 0)
    lamb = np.where(cross, h / np.where(h != h2, h - h2, 1.0), np.nan)
    sc = s + np.nan_to_num(lamb) * (s2 - s)
    s_in = np.where(cross, sc, np.inf).min(1)
    s_out = np.where(cross, sc, -np.inf).max(1)
    hit = np.isfinite(s_in)
    ya = C + np.where(hit, s_in, 0.0)[:, None] * d
    yb = C + np.where(hit, s_out, 0.0)[:, None] * d
    na, nb = _normal_at(B, r, ya), _normal_at(B, r, yb)
    return hit, na, nb


def _normal_candidates(B, r, C):
    nxt = np.roll(C, -1, axis=0)
    bis = _bisectors(C)
    near = _unit(C - _nearest_on_polygon(C, B))
    hit, na, nb = _chord_normals(B, r, C, nxt)
    ca = [near, bis, np.where(hit[:, None], na, near)]
    cb = [np.roll(near, -1, 0), np.roll(bis, -1, 0),
          np.where(hit[:, None], nb, np.roll(near, -1, 0))]
    return ca, cb


def _cols(*cols):
    return np.stack(cols, 1)


def _support(B, r, nu):
    return (nu @ B.T).max(1) + r


def _option_two(B, r, D, C, nxt, nu, nuj, z_h, z_t, m, beta, betaj) -> _Rows:
    n = len(C)
    i = np.arange(n)
    j = (i + 1) % n
    sep_i = (nu * C).sum(1) - beta - m
    sep_j = (nuj * nxt).sum(1) - betaj - m
    w_j = beta - (nu * nxt).sum(1)
    w_i = betaj - (nuj * C).sum(1)
    det = nu[:, 0] * nuj[:, 1] - nu[:, 1] * nuj[:, 0]
    ok_det = np.abs(det) > 1e-12
    sdet = np.where(ok_det, det, 1.0)
    o = np.stack([(beta * nuj[:, 1] - betaj * nu[:, 1]) / sdet,
                  (nu[:, 0] * betaj - nuj[:, 0] * beta) / sdet], -1)
    ho, to, go = _line_terms(C, nxt, o, -1)
    d_i = D - np.hypot(*(C - o).T) - m
    d_j = D - np.hypot(*(nxt - o).T) - m
    bad = np.where(ok_det, 0.0, -np.inf)
    one, zero = np.ones(n), np.zeros(n)
    ij = np.stack([i, j], 1)
    blocks = [
        (ij, _cols(one, zero), sep_i + bad),
        (ij, _cols(zero, one), sep_j + bad),
        (ij, _cols(zero, one), w_j + bad),
        (ij, _cols(one, zero), w_i + bad),
        (ij, _cols(ho / go + np.abs(1 - to), ho / go + np.abs(to)),
         np.where(ho > 0, ho - m, -np.inf) + bad),
        (ij, _cols(z_h / go + np.abs(1 - z_t), z_h / go + np.abs(z_t)),
         np.where(z_h > 0, z_h - m, -np.inf)),
        (ij, _cols(one, zero), d_i + bad),
        (ij, _cols(zero, one), d_j + bad),
    ]
    return _rows(np.concatenate([b[0] for b in blocks]), np.concatenate([b[1] for b in blocks]),
                 np.concatenate([b[2] for b in blocks]))


def _close_pairs(C, reach):
    """Index pairs i < j of centers closer than ``reach`` and their distances."""
    n = len(C)
    if n <= 512:
        i, j = np.triu_indices(n, 1)
        d = np.hypot(*(C[i] - C[j]).T)
        keep = d < reach
        return i[keep], j[keep], d[keep]
    from scipy.spatial import cKDTree

    pairs = cKDTree(C).query_pairs(reach, output_type="ndarray")
    if len(pairs) == 0:
        z = np.zeros(0, np.int64)
        return z, z, np.zeros(0)
    return pairs[:, 0], pairs[:, 1], np.hypot(*(C[pairs[:, 0]] - C[pairs[:, 1]]).T)


def _constraints(A, B, r, D, C):
    """Rows of every family for centers C (n, 2) CCW.

    Returns (common, gapI, gapII): ``common`` must all hold; for every gap
    ``i`` the rows of option I (``gapI[i]``) or of option II must hold.
    gapI / gapII are (_Rows, owner gap index array).
    """
    n = len(C)
    i = np.arange(n)
    j = (i + 1) % n
    p = (i - 1) % n
    m = _SLACK * D
    nxt, prv = C[j], C[p]
    rows = []
    # b. no overlap
    dA = A.signed_distance(C)
    rows.append(_rows(i[:, None], np.ones((n, 1)), dA - r))
    # o. robots apart: rho_i + rho_j <= |c_i - c_j| - 2r for every pair that
    # could bind.  The other rows bound each radius: rho_i <= dA_i - r (b) and
    # rho_i <= D - g for both gaps at i (c, with rho >= 0), so a pair farther
    # apart than 2r + u_i + u_j cannot bind; search within 2r + 2 max(u).
    if r > 0:
        g_next = np.hypot(*(nxt - C).T)
        u = np.minimum(dA - r, D - np.maximum(g_next, np.roll(g_next, 1)))
        u = max(float(np.max(u, initial=0.0)), 0.0)
        pi_, pj_, dij = _close_pairs(C, 2 * r + 2 * min(u, D) * (1 + 1e-9) + 1e-12 * D)
        if len(pi_):
            # a contact, not a strict rule: only a rounding hair of slack
            rows.append(_rows(np.c_[pi_, pj_], np.ones((len(pi_), 2)),
                              dij - 2 * r - 1e-12 * D))
    # c. gaps
    g = np.hypot(*(nxt - C).T)
    rows.append(_rows(np.c_[i, j], np.ones((n, 2)), D - g - m))
    # d. convexity at every vertex: C[i] right of prv -> nxt
    h, t, L = _line_terms(prv, nxt, C, -1)
    rows.append(_rows(np.c_[p, i, j],
                      np.c_[h / L + np.abs(1 - t), np.ones(n), h / L + np.abs(t)],
                      np.where(h > 0, h - m, -np.inf)))
    common = _Rows(*(np.concatenate([getattr(R, f) for R in rows]) for f in ("idx", "coef", "b")))
    # e. option I: every vertex of B left of every gap line by more than r
    hv, tv, gv = _line_terms(C, nxt, np.broadcast_to(B, (n,) + B.shape), +1)
    kk = B.shape[0]
    ci = hv / gv[:, None] + np.abs(1 - tv)
    cj = hv / gv[:, None] + np.abs(tv)
    bI = np.where(hv - r > 0, hv - r - m, -np.inf)
    gapI = _rows(np.stack([np.repeat(i, kk), np.repeat(j, kk)], 1), np.c_[ci.ravel(), cj.ravel()],
                 bI.ravel())
    ownerI = np.repeat(i, kk)
    # e. option II, with the best pair of separating normals per gap
    z_h = hv.max(1) + r
    z_t = tv[i, np.argmax(hv, 1)]
    cands_a, cands_b = _normal_candidates(B, r, C)
    best, best_val = None, np.full(n, -np.inf)
    beta_a = [_support(B, r, nu) for nu in cands_a]
    beta_b = [_support(B, r, nu) for nu in cands_b]
    for nu_a, be_a in zip(cands_a, beta_a):
        for nu_b, be_b in zip(cands_b, beta_b):
            rows2 = _option_two(B, r, D, C, nxt, nu_a, nu_b, z_h, z_t, m, be_a, be_b)
            val = _per_gap_common(rows2, np.tile(i, 8), n)
            better = val > best_val
            if best is None:
                best = rows2
            else:
                sel = np.tile(better, 8)
                best = _Rows(np.where(sel[:, None], rows2.idx, best.idx),
                             np.where(sel[:, None], rows2.coef, best.coef),
                             np.where(sel, rows2.b, best.b))
            best_val = np.maximum(best_val, val)
    gapII, ownerII = best, np.tile(i, 8)
    return common, (gapI, ownerI), (gapII, ownerII)


def _feasible(cons, rho, n):
    common, (gI, oI), (gII, oII) = cons
    if not common.ok(rho).all():
        return False
    okI = np.ones(n, bool)
    np.logical_and.at(okI, oI, gI.ok(rho))
    okII = np.ones(n, bool)
    np.logical_and.at(okII, oII, gII.ok(rho))
    return bool((okI | okII).all())


def _per_gap_common(rows: _Rows, owner, n):
    out = np.full(n, np.inf)
    np.minimum.at(out, owner, rows.common())
    return out


# ----------------------------------------------------------------------------- solvers


def _uniform(A, B, r, D, P, rel=1e-6):
    u = _bisectors(P)

    def feas(rho):
        C = P + rho * u
        return _feasible(_constraints(A, B, r, D, C), np.full(len(P), rho), len(P))

    if not feas(0.0):
        return P.copy(), np.zeros(len(P))
    lo, hi = 0.0, D / 2
    while feas(hi) and hi < 1e6 * D:  # pragma: no cover - discs are bounded by the gaps
        lo, hi = hi, 2 * hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if feas(mid):
            lo = mid
        else:
            hi = mid
        if hi - lo <= rel * max(lo, 1e-6 * D):
            break
    return P + lo * u, np.full(len(P), lo)


def _lp(A, B, r, D, C):
    """Max-min then max-sum radii for fixed centers: (rho, t) or (None, -1)."""
    import scipy.sparse as sp
    from scipy.optimize import linprog

    n = len(C)
    common, (gI, oI), (gII, oII) = _constraints(A, B, r, D, C)
    cI = _per_gap_common(gI, oI, n)
    cII = _per_gap_common(gII, oII, n)
    useI = cI >= cII
    parts = [common]
    for rows, owner, use in ((gI, oI, useI), (gII, oII, ~useI)):
        keep = use[owner]
        parts.append(_Rows(rows.idx[keep], rows.coef[keep], rows.b[keep]))
    idx = np.concatenate([q.idx for q in parts])
    coef = np.concatenate([q.coef for q in parts])
    b = np.concatenate([q.b for q in parts])
    if np.isneginf(b).any():
        return None, -1.0
    live = idx >= 0
    rr = np.repeat(np.arange(len(b)), 3).reshape(-1, 3)
    M = sp.csr_matrix((coef[live], (rr[live], idx[live])), shape=(len(b), n))
    # max t: variables (rho, t); rho_i >= t  <=>  t - rho_i <= 0
    Mt = sp.hstack([M, sp.csr_matrix((len(b), 1))])
    Et = sp.hstack([-sp.identity(n), sp.csr_matrix(np.ones((n, 1)))])
    res = linprog(np.r_[np.zeros(n), -1.0], A_ub=sp.vstack([Mt, Et]).tocsr(),
                  b_ub=np.r_[b, np.zeros(n)], bounds=[(0, None)] * (n + 1), method="highs")
    if res.status != 0:
        return None, -1.0
    t = float(res.x[-1]) * (1 - 1e-9)
    res2 = linprog(-np.ones(n), A_ub=M, b_ub=b, bounds=[(t, None)] * n, method="highs")
    rho = res2.x if res2.status == 0 else res.x[:n]
    rho = np.maximum(rho, 0.0)
    # guard against solver rounding: shrink until every row holds
    for _ in range(8):
        if _feasible(_constraints(A, B, r, D, C), rho, n):
            return rho, float(rho.min())
        rho = rho * (1 - 1e-6) - 1e-12 * D
        rho = np.maximum(rho, 0.0)
    return None, -1.0


def _maximal(A, B, r, D, C0, rho0, rng, iters, progress=None):
    g = np.random.default_rng(rng)
    best_C = C0
    best_rho, best_t = _lp(A, B, r, D, C0)
    if best_rho is None or best_t < rho0.min():
        best_C, best_rho, best_t = C0, rho0, float(rho0.min())
    n = len(C0)
    step = 0.25 * max(best_t, 1e-3 * D)
    score = (best_t, best_rho.sum())
    for it in range(iters):
        if progress is not None:
            progress(it, iters)
        C = best_C.copy()
        which = g.random(n) < max(2.0 / n, 0.3)
        C[which] += g.normal(scale=step, size=(int(which.sum()), 2))
        try:
            rho, t = _lp(A, B, r, D, C)
        except ValueError:
            rho = None
        if rho is not None and (t > score[0] * (1 + 1e-9) or
                                (t >= score[0] * (1 - 1e-12) and rho.sum() > score[1] * (1 + 1e-9))):
            best_C, best_rho, score = C, rho, (t, rho.sum())
            step *= 1.3
        else:
            step *= 0.93
        if step < 1e-7 * D:
            break
    if progress is not None:
        progress(iters, iters)
    return best_C, best_rho


def capturing_discs(shape, robots, radius, *, subset=None, maximal: bool = False,
                    tolerance=None, rng=0, iterations: int = 100,
                    progress=None) -> CapturingDiscs:
    """Independent capturing discs for a formation.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    robots : (n, 2) array_like
        A capturing formation (must pass :func:`~corral.capture.check_capture`).
    radius : float
        Robot radius ``r``.
    subset : (k, 2) array_like, optional
        Convex subset ``B`` (default as in :func:`~corral.capture.check_capture`).
    maximal : bool
        False: the paper's uniform discs, one radius ``rho``, disc ``i``
        touching the formation from outside at robot ``i`` (center moved by
        ``rho`` along the outer bisector), ``rho`` as large as the guarantee
        allows.  True: unequal radii and moved centers, maximizing the
        smallest radius and then the sum (never smaller than uniform).
    tolerance : Tolerance or float, optional
        For the initial capture check.
    rng : numpy.random.Generator, int or None
        Seed of the local search over centers (maximal only).
    iterations : int
        Local-search steps (maximal only).
    progress : callable, optional
        ``progress(done, total)`` after each local-search step (maximal
        only), for a progress bar; nothing is printed.

    Returns
    -------
    CapturingDiscs
        Every choice of robot centers inside the discs passes
        :func:`~corral.capture.check_capture` (module docstring).  Radii are
        0 where the guarantee leaves no room (e.g. collinear robots).

    Raises
    ------
    InfeasibleError
        The robots do not capture the object.

    Examples
    --------
    >>> a = 2 * np.pi * np.arange(6) / 6
    >>> ring = np.c_[np.cos(a), np.sin(a)] * 1.2
    >>> sq = [[-.7, -.7], [.7, -.7], [.7, .7], [-.7, .7]]
    >>> icd = capturing_discs(sq, ring, 0.05)
    >>> round(icd.min_radius, 4), icd.contains(icd.centers)
    (0.0869, True)
    """
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    tol = as_tolerance(tolerance)
    iterations = as_int(iterations, "iterations", low=0)
    res = check_capture(A, P, r, subset=subset, tolerance=tol, order="given")
    order = np.arange(len(P))
    if res.reason == "not-simple":  # robots in convex position, out of order
        alt = check_capture(A, P, r, subset=subset, tolerance=tol)
        if alt and len(alt.cycle) == len(P):
            res, order = alt, alt.cycle
    if not res:
        raise InfeasibleError(f"robots do not capture the object ({res.reason}: {res.detail})")
    if res.holes_filled:  # robots outside can never reach a hole
        A = A.filled
    B = np.asarray(res.subset, dtype=np.float64)
    W = float(width(B).value)
    D = W + 2 * r
    Q = P[order]
    if signed_area(Q) < 0:
        order = order[::-1]
        Q = P[order]
    C, rho = _uniform(A, B, r, D, Q)
    if maximal:
        C, rho = _maximal(A, B, r, D, C, rho, rng, int(iterations), progress)
    back = np.argsort(order)  # disc k belongs to robot order[k]
    C, rho = C[back], rho[back]
    return CapturingDiscs(centers=np.ascontiguousarray(C), radii=np.ascontiguousarray(rho),
                          robots=P, radius=r, subset=B, width=W, maximal=bool(maximal))


def is_capturing(shape, centers, radii, radius, *, subset=None, tolerance=None) -> bool:
    """Whether discs are independent capturing discs by corral's exact test.

    True when the disc centers capture the object (:func:`check_capture`,
    in the given cycle order) and the discs pass the sufficient condition
    that :func:`capturing_discs` builds them with: then every choice of robot
    centers inside the discs captures the object with the same subset and no
    two robots can overlap.  False is "not proven", not "escapes".

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    centers : (n, 2) array_like
        Disc centers, in cycle order.
    radii : (n,) array_like
        Disc radii, ``>= 0``.
    radius : float
        Robot radius ``r``.
    subset, tolerance
        As in :func:`check_capture`.

    Examples
    --------
    >>> square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> t = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> robots = np.c_[0.5 + 0.9 * np.cos(t), 0.5 + 0.9 * np.sin(t)]
    >>> icd = capturing_discs(square, robots, 0.1)
    >>> ok = is_capturing(square, icd.centers, icd.radii, 0.1)
    >>> too_big = is_capturing(square, icd.centers, 2 * icd.radii, 0.1)
    >>> ok, too_big
    (True, False)
    """
    A = as_shape(shape)
    C = as_robots(centers, name="centers")
    rho = np.asarray(radii, dtype=np.float64)
    if rho.shape != (len(C),) or not (np.isfinite(rho).all() and (rho >= 0).all()):
        raise InvalidParameterError(
            f"radii must be {len(C)} finite numbers >= 0, one per center, got shape {rho.shape}")
    r = as_radius(radius)
    res = check_capture(A, C, r, subset=subset, tolerance=tolerance, order="given")
    if not res:
        return False
    if res.holes_filled:
        A = A.filled
    B = np.asarray(res.subset, dtype=np.float64)
    if signed_area(C) < 0:
        C, rho = C[::-1], rho[::-1]
    D = float(res.width) + 2 * r
    return _feasible(_constraints(A, B, r, D, np.ascontiguousarray(C)), rho, len(C))


def _ccw_robots(P):
    return P[::-1].copy() if signed_area(P) < 0 else P


def best_cage(shape, radius, *, n: int | None = None, subset=None, maximal: bool = True,
              candidates=("fewest", "enclosing-circle", "subset-circle", "hull"),
              tolerance=None, rng=0, iterations: int = 40, extra: int = 4,
              clearances=(0.0, 0.1, 0.25), progress=None) -> CapturingDiscs:
    """The formation with the largest smallest disc, and its capturing discs.

    For transport, the robots should be free to wander as far as possible.
    Every strategy of ``candidates`` is tried with ``n`` robots, or with
    every ``n`` from the strategy's minimum to minimum ``+ extra``; each
    formation gets the paper's uniform discs, screened with a coarse
    bisection whose three best are re-solved exactly; the formation with the
    largest uniform radius (fewer robots on ties) then gets maximal discs
    (when ``maximal``; if the plain ``formation(shape, radius)`` has larger
    maximal discs, those are returned, so the result is never worse than
    the plain formation).

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    radius : float
        Robot radius ``r``.
    n : int, optional
        Number of robots; default: try the range above.
    subset : (k, 2) array_like, optional
        Convex subset ``B`` (default as in :func:`~corral.formation.formation`).
    maximal : bool
        Maximal discs for the chosen formation (else its uniform discs).
    candidates : sequence of str
        Strategies of :func:`~corral.formation.formation` to try.
    tolerance : Tolerance or float, optional
        Passed to :func:`~corral.formation.formation`.
    rng : numpy.random.Generator, int or None
        Seed of the maximal-disc search.
    iterations : int
        Local-search steps of the maximal discs.
    extra : int
        How many robots beyond each strategy's minimum to try (``n=None``).
    clearances : sequence of float
        Extra clearances between robots and object tried for the two circle
        strategies, as fractions of ``W + 2r``: a circle a little farther
        out leaves the discs room to grow toward the object.
    progress : callable, optional
        ``progress(done, total)`` after each candidate strategy and clearance,
        the screening, and each maximal-disc step; for a progress bar.

    Returns
    -------
    CapturingDiscs
        Discs of the chosen formation (``.robots``), with the guarantee of
        :func:`capturing_discs`; its smallest radius is at least that of
        the plain ``formation(shape, radius)`` with the same kind of discs.

    Raises
    ------
    InfeasibleError
        No candidate strategy gives a formation.
    InvalidParameterError
        Unknown strategy in ``candidates``, or bad ``n`` / ``extra``.

    See Also
    --------
    corral.formation.formation, capturing_discs

    Examples
    --------
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> cage = best_cage(sq, 0.1, maximal=False)
    >>> plain = capturing_discs(sq, formation(sq, 0.1).robots, 0.1)
    >>> bool(cage.min_radius >= plain.min_radius > 0)
    True
    """
    A = as_shape(shape).filled  # formations place robots outside: holes do not matter
    r = as_radius(radius)
    cands = tuple(candidates)
    if not cands or any(c not in STRATEGIES for c in cands):
        raise InvalidParameterError(
            f"candidates must be strategies among {', '.join(map(repr, STRATEGIES))}; "
            f"got {cands!r}"
        )
    extra = as_int(extra, "extra", low=0)
    iterations = as_int(iterations, "iterations", low=0)
    combos = [(st, c) for st in cands
              for c in (clearances if st in ("enclosing-circle", "subset-circle") else (0.0,))]
    total = len(combos) + 1 + (2 * int(iterations) if maximal else 0)
    done = 0

    def tick(k=1):
        nonlocal done
        done += k
        if progress is not None:
            progress(min(done, total), total)

    forms, errors = [], []
    # the plain formation fixes the subset B for all (computed once)
    try:
        plain = formation(A, r, n=n, subset=subset, tolerance=tolerance)
    except InfeasibleError as e:
        plain = None
        errors.append(f"fewest: {e}")
    else:
        subset = plain.subset
    scale = float(plain.width + 2 * r) if plain is not None else 0.0
    for strategy, c in combos:
        tick()
        if c and not scale > 0:
            continue
        try:
            f0 = (plain if strategy == "fewest" and plain is not None else
                  formation(A, r, strategy=strategy, n=n, subset=subset,
                            clearance=c * scale, tolerance=tolerance))
        except InfeasibleError as e:
            errors.append(f"{strategy}: {e}")
            continue
        forms.append(f0)
        if n is None:
            for k in range(f0.n + 1, f0.n + int(extra) + 1):
                try:
                    forms.append(formation(A, r, strategy=strategy, n=k, subset=subset,
                                           clearance=c * scale, tolerance=tolerance))
                except InfeasibleError:
                    break  # more robots do not fit on this strategy's curves
    if not forms:
        raise InfeasibleError("no candidate strategy gives a formation: " + "; ".join(errors))

    def uniform_radius(f, rel):
        B = np.asarray(f.subset, dtype=np.float64)
        return float(_uniform(A, B, r, f.width + 2 * r, _ccw_robots(f.robots), rel=rel)[1].min())

    # coarse screening, then the best three exactly
    coarse = [uniform_radius(f, 1e-2) for f in forms]
    order = sorted(range(len(forms)), key=lambda k: (-coarse[k], forms[k].n))[:3]
    exact = {k: uniform_radius(forms[k], 1e-6) for k in order}
    best = max(order, key=lambda k: (exact[k], -forms[k].n))
    tick()
    f = forms[best]

    def steps(i, total_i):
        if progress is not None and i:
            tick()

    out = capturing_discs(A, f.robots, r, subset=f.subset, maximal=maximal,
                          tolerance=tolerance, rng=rng, iterations=iterations, progress=steps)
    if maximal and plain is not None and f is not plain:
        # maximal discs of the plain formation may still beat ours: keep the larger
        alt = capturing_discs(A, plain.robots, r, subset=plain.subset, maximal=True,
                              tolerance=tolerance, rng=rng, iterations=iterations,
                              progress=steps)
        if alt.min_radius > out.min_radius:
            out = alt
    done = total - 1
    tick()
    return out
