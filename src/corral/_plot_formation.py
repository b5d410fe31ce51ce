"""Drawing formations and capturing discs (matplotlib, imported lazily)."""

from __future__ import annotations

import numpy as np

from .plotting import _axes
from .shapes import as_shape

__all__ = ["plot_discs", "plot_formation"]


def _draw_shape(ax, A, subset):
    from matplotlib.patches import Polygon

    out = [ax.add_patch(Polygon(A.exterior, closed=True, fc="0.85", ec="0.3", lw=1))]
    for h in A.holes:
        out.append(ax.add_patch(Polygon(h, closed=True, fc="white", ec="0.3", lw=1)))
    if subset is not None:
        out.append(ax.add_patch(Polygon(np.asarray(subset), closed=True, fc="none",
                                        ec="tab:green", lw=1, ls="--")))
    return out


def plot_formation(shape, formation, ax=None):
    """Draw the object, its subset ``B``, the robots and their cycle.

    Parameters
    ----------
    shape : shape-like
        The object ``A``.
    formation : Formation
        A result of :func:`corral.formation`.
    ax : matplotlib Axes, optional

    Returns
    -------
    dict
        ``ax`` and the artists drawn (``shape``, ``cycle``, ``robots``).
    """
    from matplotlib.patches import Circle

    A = as_shape(shape)
    ax = _axes(ax)
    drawn = {"ax": ax, "shape": _draw_shape(ax, A, formation.subset)}
    P = np.asarray(formation.robots)
    cyc = np.vstack([P, P[:1]])
    drawn["cycle"] = ax.plot(cyc[:, 0], cyc[:, 1], "-", color="tab:blue", lw=0.8)[0]
    drawn["robots"] = [ax.add_patch(Circle(p, max(formation.radius, 1e-9), fc="tab:blue",
                                           ec="navy", alpha=0.6)) for p in P]
    ax.autoscale_view()
    ax.set_title(f"{formation.strategy}: {formation.n} robots (bound {formation.n_min_bound})")
    return drawn


def plot_discs(shape, discs, ax=None):
    """Draw the object, the independent capturing discs and the robots.

    Parameters
    ----------
    shape : shape-like
    discs : CapturingDiscs
        A result of :func:`corral.capturing_discs`.
    ax : matplotlib Axes, optional

    Returns
    -------
    dict
        ``ax`` and the artists drawn (``shape``, ``discs``, ``robots``).
    """
    from matplotlib.patches import Circle

    A = as_shape(shape)
    ax = _axes(ax)
    drawn = {"ax": ax, "shape": _draw_shape(ax, A, discs.subset)}
    drawn["discs"] = [ax.add_patch(Circle(c, rho, fc="tab:orange", ec="tab:red", alpha=0.4))
                      for c, rho in zip(discs.centers, discs.radii)]
    P = np.asarray(discs.robots)
    drawn["robots"] = ax.plot(P[:, 0], P[:, 1], "k.", ms=3)[0]
    ax.autoscale_view()
    kind = "maximal" if discs.maximal else "uniform"
    ax.set_title(f"{kind} ICDs: min radius {discs.min_radius:.4g}")
    return drawn
