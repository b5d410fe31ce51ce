"""Drawing formations and capturing discs (matplotlib, imported lazily)."""

from __future__ import annotations

import numpy as np

from .plotting import _add_key, _axes, _disc_key, _line_key, _patch_key, _shape_patch
from .shapes import as_shape

__all__ = ["plot_discs", "plot_formation"]


def _draw_shape(ax, A, subset):
    """The object (holes open) and the dashed outline of its subset ``B``;
    returns the patches and their legend entries."""
    from matplotlib.patches import Polygon

    out = [ax.add_patch(_shape_patch(A, facecolor="0.85", edgecolor="0.3", lw=1))]
    entries = [(_patch_key(facecolor="0.85", edgecolor="0.3"), "object")]
    if subset is not None:
        out.append(ax.add_patch(Polygon(np.asarray(subset), closed=True, fc="none",
                                        ec="tab:green", lw=1, ls="--")))
        entries.append((_line_key(color="tab:green", lw=1, ls="--"), "convex subset B"))
    return out, entries


def plot_formation(shape, formation, ax=None):
    """Draw the object, its subset ``B``, the formation curve, the robots and their cycle.

    Parameters
    ----------
    shape : shape-like
        The object ``A``.
    formation : Formation
        A result of :func:`corral.formation`.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    dict
        ``ax`` and the artists drawn: ``shape`` (list), ``curve`` (Line2D
        or None), ``cycle``, ``robots`` (list of Circle) and ``legend``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral.formation import formation
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> f = formation(sq, 0.1, strategy="enclosing-circle")
    >>> out = plot_formation(sq, f, ax=Figure().add_subplot())
    >>> [t.get_text().split(" ")[0] for t in out["legend"].get_texts()]
    ['object', 'convex', 'formation', 'robot', 'robots']
    """
    from matplotlib.patches import Circle

    A = as_shape(shape)
    ax = _axes(ax)
    shapes, entries = _draw_shape(ax, A, formation.subset)
    drawn = {"ax": ax, "shape": shapes, "curve": None}
    curve = getattr(formation, "curve", None)
    if curve is not None and len(curve):
        cv = np.vstack([curve, curve[:1]])
        drawn["curve"] = ax.plot(cv[:, 0], cv[:, 1], ":", color="tab:purple", lw=1)[0]
        entries.append((_line_key(ls=":", color="tab:purple", lw=1),
                        f"formation curve ({formation.strategy})"))
    P = np.asarray(formation.robots)
    cyc = np.vstack([P, P[:1]])
    drawn["cycle"] = ax.plot(cyc[:, 0], cyc[:, 1], "-", color="tab:blue", lw=0.8)[0]
    entries.append((_line_key(color="tab:blue", lw=0.8), "robot cycle"))
    drawn["robots"] = [ax.add_patch(Circle(p, max(formation.radius, 1e-9), fc="tab:blue",
                                           ec="navy", alpha=0.6)) for p in P]
    entries.append((_disc_key("tab:blue", "navy", 0.6),
                    f"robots ({formation.n}, r = {formation.radius:.4g})"))
    ax.autoscale_view()
    ax.set_title(f"{formation.strategy}: {formation.n} robots (bound {formation.n_min_bound})")
    drawn["legend"] = _add_key(ax, entries)
    return drawn


def plot_discs(shape, discs, ax=None):
    """Draw the object, the independent capturing discs and the robots.

    Parameters
    ----------
    shape : shape-like
    discs : CapturingDiscs
        A result of :func:`corral.capturing_discs`.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    dict
        ``ax`` and the artists drawn: ``shape`` (list), ``discs`` (list of
        Circle), ``robots`` and ``legend``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral.discs import capturing_discs
    >>> from corral.formation import formation
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> f = formation(sq, 0.1, strategy="enclosing-circle")
    >>> out = plot_discs(sq, capturing_discs(sq, f.robots, 0.1), ax=Figure().add_subplot())
    >>> [t.get_text().split(" ")[0] for t in out["legend"].get_texts()]
    ['object', 'convex', 'independent', 'robot']
    """
    from matplotlib.patches import Circle

    A = as_shape(shape)
    ax = _axes(ax)
    shapes, entries = _draw_shape(ax, A, discs.subset)
    drawn = {"ax": ax, "shape": shapes}
    drawn["discs"] = [ax.add_patch(Circle(c, rho, fc="tab:orange", ec="tab:red", alpha=0.4))
                      for c, rho in zip(discs.centers, discs.radii)]
    kind = "maximal" if discs.maximal else "uniform"
    entries.append((_disc_key("tab:orange", "tab:red", 0.4),
                    f"independent capturing discs ({kind})"))
    P = np.asarray(discs.robots)
    drawn["robots"] = ax.plot(P[:, 0], P[:, 1], "k.", ms=3)[0]
    entries.append((_line_key(marker=".", ls="none", color="k", ms=3),
                    f"robot centers of the formation (r = {discs.radius:.4g})"))
    ax.autoscale_view()
    ax.set_title(f"{kind} ICDs: min radius {discs.min_radius:.4g}")
    drawn["legend"] = _add_key(ax, entries)
    return drawn
