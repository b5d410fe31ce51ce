"""The picture of a capture verdict: object, convex subset, width, robots and gaps."""

from __future__ import annotations

import numpy as np

from ..capture import check_capture
from ._draw import add_key, axes, draw_shape, draw_width, patch_key
from .shapes import plot_robots

__all__ = ["plot_capture"]

_SUBSET = "#2b7bb5"


def plot_capture(shape, robots, radius, result=None, ax=None, *, title=True,
                 tolerance=None):
    """Object, convex subset, robots, gaps coloured by margin, width lines.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    robots : (n, 2) array_like
        Robot centers.
    radius : float
        Robot radius ``r``.
    result : CaptureResult, optional
        :func:`corral.check_capture` of this scene; computed when missing.
        Its gaps are drawn along its ``cycle``.
    ax : matplotlib.axes.Axes, optional
    title : bool
        Write the verdict as the title.
    tolerance : Tolerance or float, optional
        As in :func:`corral.check_capture`: it decides the verdict computed
        when ``result`` is missing and which gaps are drawn "too wide".

    Returns
    -------
    matplotlib.axes.Axes
        With a legend for the object, the hatched subset (role
        ``"subset"``), the dashed support lines, the robots and the gap
        colours (see :mod:`corral.plot.shapes`).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> sq = [[0, 0], [1, 0], [1, 1], [0, 1]]
    >>> ring = [[0.5 + 0.9 * np.cos(a), 0.5 + 0.9 * np.sin(a)]
    ...         for a in np.linspace(0, 2 * np.pi, 8, endpoint=False)]
    >>> ax = plot_capture(sq, ring, 0.1, ax=Figure().add_subplot())
    >>> ax.get_title().split(":")[0]
    'captured'
    >>> len(ax.get_legend().get_texts())
    7
    """
    if result is None:
        result = check_capture(shape, robots, radius, tolerance=tolerance)
    ax = axes(ax)
    entries = [draw_shape(ax, shape)]
    sub = np.asarray(result.subset)
    ax.fill(sub[:, 0], sub[:, 1], facecolor="none", edgecolor=_SUBSET, hatch="//", lw=1,
            gid="subset")
    entries.append((patch_key(facecolor="none", edgecolor=_SUBSET, hatch="//"),
                    "convex subset B (hatched)"))
    entries.append(draw_width(ax, sub))
    add_key(ax, entries)
    limit = result.width + 2 * result.radius
    plot_robots(robots, radius, ax, margins=result.margins, limit=limit, cycle=result.cycle,
                tolerance=tolerance)
    if title:
        verdict = "captured" if result else f"not captured ({result.reason})"
        gaps = np.asarray(result.gaps)
        worst = f", max gap {gaps.max():.4g}" if gaps.size else ""
        ax.set_title(f"{verdict}: W = {result.width:.4g}, r = {result.radius:.4g}, "
                     f"W + 2r = {limit:.4g}{worst}", fontsize=9)
    ax.autoscale_view()
    return ax
