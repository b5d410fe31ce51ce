"""Pictures of formations and of their independent capturing discs (ICDs)."""

from __future__ import annotations

import numpy as np

from ._draw import (add_key, axes, disc_key, draw_discs, draw_obstacles, draw_shape, line_key,
                    marker_size)

__all__ = ["plot_discs", "plot_formation"]


def _walls(ax, discs) -> list:
    """The obstacles and the wall discs of a cage closed by walls, the view kept
    on the cage (the obstacles may reach far); their legend entries."""
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    pad = 2.0 * float(discs.radius) + 0.05 * max(x1 - x0, y1 - y0)
    entries = draw_obstacles(ax, discs.obstacles)
    W = np.asarray(discs.walls, float).reshape(-1, 2)
    if len(W):
        draw_discs(ax, W, float(discs.radius), fc="none", ec="0.15", lw=0.6, ls=":",
                   gid="wall-disc")
        entries.append((disc_key("none", "0.15", 1.0),
                        "wall discs of the cycle (inside the obstacles)"))
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    return entries


def _object_and_subset(shape, subset, ax) -> list:
    """The object (holes open, grey) and the dashed outline of its subset ``B``;
    returns their legend entries."""
    from matplotlib.patches import Polygon

    entries = [draw_shape(ax, shape, facecolor="0.85", edgecolor="0.3", lw=1)]
    if subset is not None:
        ax.add_patch(Polygon(np.asarray(subset), closed=True, fc="none", ec="tab:green", lw=1,
                             ls="--", gid="subset"))
        entries.append((line_key(color="tab:green", lw=1, ls="--"), "convex subset B"))
    return entries


def plot_formation(shape, formation, ax=None):
    """Draw the object, its subset ``B``, the formation curve, the robots and their cycle.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    formation : Formation
        A result of :func:`corral.formation`.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, with the roles ``"object"``, ``"subset"``,
        ``"formation-curve"`` (when the formation has a curve), ``"cycle"``
        and ``"robot"`` (one disc per robot), and a legend naming each.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral import formation
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> f = formation(sq, 0.1, strategy="enclosing-circle")
    >>> ax = plot_formation(sq, f, ax=Figure().add_subplot())
    >>> [t.get_text().split(" ")[0] for t in ax.get_legend().get_texts()]
    ['object', 'convex', 'formation', 'robot', 'robots']
    """
    ax = axes(ax)
    entries = _object_and_subset(shape, formation.subset, ax)
    curve = formation.curve
    if curve is not None and len(curve):
        cv = np.vstack([curve, curve[:1]])
        ax.plot(cv[:, 0], cv[:, 1], ":", color="tab:purple", lw=1, gid="formation-curve")
        entries.append((line_key(ls=":", color="tab:purple", lw=1),
                        f"formation curve ({formation.strategy})"))
    P = np.asarray(formation.robots)
    cyc = np.vstack([P, P[:1]])
    ax.plot(cyc[:, 0], cyc[:, 1], "-", color="tab:blue", lw=0.8, gid="cycle")
    entries.append((line_key(color="tab:blue", lw=0.8), "robot cycle"))
    draw_discs(ax, P, marker_size(P, formation.radius), fc="tab:blue", ec="navy", alpha=0.6,
               gid="robot")
    entries.append((disc_key("tab:blue", "navy", 0.6),
                    f"robots ({formation.n}, r = {formation.radius:.4g})"))
    ax.autoscale_view()
    ax.set_title(f"{formation.strategy}: {formation.n} robots (bound {formation.n_min_bound})")
    add_key(ax, entries)
    return ax


def plot_discs(shape, discs, ax=None):
    """Draw the object, the independent capturing discs and the robots.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    discs : CapturingDiscs
        A result of :func:`corral.capturing_discs` or :func:`corral.best_cage`.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, with the roles ``"object"``, ``"subset"``, ``"icd"`` (one
        disc per robot, in the robots' order) and ``"robot-center"``, and a
        legend naming each.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral import capturing_discs, formation
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> f = formation(sq, 0.1, strategy="enclosing-circle")
    >>> ax = plot_discs(sq, capturing_discs(sq, f.robots, 0.1), ax=Figure().add_subplot())
    >>> [t.get_text().split(" ")[0] for t in ax.get_legend().get_texts()]
    ['object', 'convex', 'independent', 'robot']
    """
    ax = axes(ax)
    entries = _object_and_subset(shape, discs.subset, ax)
    draw_discs(ax, discs.centers, discs.radii, fc="tab:orange", ec="tab:red", alpha=0.4,
               gid="icd")
    kind = "maximal" if discs.maximal else "uniform"
    entries.append((disc_key("tab:orange", "tab:red", 0.4),
                    f"independent capturing discs ({kind})"))
    P = np.asarray(discs.robots)
    ax.plot(P[:, 0], P[:, 1], "k.", ms=3, gid="robot-center")
    entries.append((line_key(marker=".", ls="none", color="k", ms=3),
                    f"robot centers of the formation (r = {discs.radius:.4g})"))
    ax.autoscale_view()
    obstacles = getattr(discs, "obstacles", None)  # a cage closed by walls (WallDiscs)
    if obstacles is not None and len(obstacles):
        entries += _walls(ax, discs)
    # the strategy the robots came from, when the discs record it
    strategy = getattr(discs, "strategy", None)
    source = f" ({strategy} formation)" if strategy else ""
    ax.set_title(f"{kind} ICDs{source}: min radius {discs.min_radius:.4g}")
    add_key(ax, entries)
    return ax
