"""Pictures of objects, robots and the width: the marks every other picture builds on.

The gaps of a robot cycle are coloured by their margin ``W + 2r - gap``
(colours in :data:`GAP_COLORS`):

* ``"ok"`` (green): ``gap < W + 2r`` with a margin of at least :data:`TIGHT`
  times ``W + 2r``;
* ``"tight"`` (yellow): ``gap < W + 2r`` by less than that;
* ``"wide"`` (red, "too wide"): ``gap >= W + 2r`` within the tolerance, the
  capture rule fails there;
* ``"none"`` (grey): no margins given.
"""

from __future__ import annotations

from types import MappingProxyType

import numpy as np

from .._checks import as_radius, as_robots
from ..tolerance import as_tolerance
from ._draw import OBJECT, ROBOT, add_key, axes, disc_key, draw_discs, draw_shape, draw_width, \
    line_key, marker_size

__all__ = ["GAP_COLORS", "TIGHT", "plot_robots", "plot_shape", "plot_width"]

TIGHT = 0.1
"""A gap is drawn as "tight" when its margin is below this fraction of ``W + 2r``."""

GAP_COLORS = MappingProxyType(
    {"ok": "#1a9641", "tight": "#e6b800", "wide": "#d7191c", "none": "#888888"})
"""The colour of a gap of each class (``"ok"``, ``"tight"``, ``"wide"``, ``"none"``)."""

_GAP_LABELS = {"none": "robot cycle", "ok": "gap < W + 2r",
               "tight": f"tight: gap < W + 2r by < {TIGHT:.0%}",
               "wide": "too wide: gap >= W + 2r"}


def plot_shape(shape, ax=None, *, facecolor=OBJECT["facecolor"], edgecolor=OBJECT["edgecolor"],
               label="object", **kw):
    """Draw an object (holes left open) as a filled patch.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    facecolor, edgecolor : color
        Fill and outline.
    label : str
        Its legend entry.
    **kw
        More PathPatch properties (``lw`` defaults to 1.2).

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``; the patch has the role ``"object"``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = plot_shape([[0, 0], [1, 0], [1, 1], [0, 1]], Figure().add_subplot())
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['object']
    """
    ax = axes(ax)
    add_key(ax, [draw_shape(ax, shape, facecolor=facecolor, edgecolor=edgecolor, label=label,
                            **kw)])
    ax.autoscale_view()
    return ax


def plot_width(points, ax=None, *, color="#b5442b", extent=None, label=None, **kw):
    """Draw the two supporting lines of the width (dashed by default).

    Parameters
    ----------
    points : (n, 2) array_like, shapely geometry or Shape
        A point set; its width is measured on its convex hull.
    ax : matplotlib.axes.Axes, optional
    color : color
    extent : float, optional
        Half-length of the lines; default 3/4 of the set's extent.
    label : str, optional
        The legend entry; default ``"support lines of the width W = ..."``.
    **kw
        More Line2D properties (``ls`` defaults to ``"--"``, ``lw`` to 1).

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``; the lines have the role ``"width-line"``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = plot_width([[0, 0], [2, 0], [2, 1], [0, 1]], Figure().add_subplot())
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['support lines of the width W = 1']
    """
    ax = axes(ax)
    add_key(ax, [draw_width(ax, points, color=color, extent=extent, label=label, **kw)])
    return ax


def _gap_classes(margins, limit: float, tolerance) -> list[str]:
    """``"ok"``, ``"tight"`` or ``"wide"`` for each gap margin (see the module notes)."""
    tol = as_tolerance(tolerance)
    margins = np.asarray(margins, float)
    wide = ~np.asarray(tol.less(limit - margins, limit, limit))
    tight = margins < TIGHT * limit
    return ["wide" if w else "tight" if t else "ok" for w, t in zip(wide, tight)]


def plot_robots(robots, radius, ax=None, *, color=ROBOT["edgecolor"], margins=None,
                limit=None, cycle=None, tolerance=None):
    """Draw robot discs and the gaps of their cycle, coloured by margin when given.

    Parameters
    ----------
    robots : (n, 2) array_like
        Robot centers (numbered in this order in the picture).
    radius : float
        Robot radius ``r`` (a dot is drawn for ``r = 0``).
    ax : matplotlib.axes.Axes, optional
    color : color
        Outline of the discs.
    margins : (c,) array_like, optional
        ``W + 2r - gap`` of each gap of the cycle (as in
        :attr:`corral.CaptureResult.margins`); the gaps are grey without
        (or when their number is not that of the cycle's gaps).
    limit : float, optional
        ``W + 2r``, needed with ``margins``.
    cycle : (c,) int array_like, optional
        The robots of the cycle, in order (gap ``k`` joins ``cycle[k]`` and
        ``cycle[k + 1]``); default every robot in the given order.
    tolerance : Tolerance or float, optional
        The tolerance that decides "too wide", as in
        :func:`corral.check_capture`.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``; the discs have the role ``"robot"``, their numbers
        ``"robot-number"`` and the gap lines ``"gap"`` (in cycle order).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> P = [[0, 0], [1, 0], [0, 1]]
    >>> ax = plot_robots(P, 0.1, Figure().add_subplot(), margins=[0.5, -0.1, 0.01], limit=1.3)
    >>> [t.get_text() for t in ax.get_legend().get_texts()][1:]
    ['gap < W + 2r', 'tight: gap < W + 2r by < 10%', 'too wide: gap >= W + 2r']
    """
    P = as_robots(robots)
    r = as_radius(radius)
    ax = axes(ax)
    draw_discs(ax, P, marker_size(P, r), facecolor=ROBOT["facecolor"], edgecolor=color, lw=1,
               zorder=3, gid="robot")
    for k, c in enumerate(P):
        ax.annotate(str(k), c, ha="center", va="center", fontsize=7, zorder=4,
                    gid="robot-number")
    entries = [(disc_key(ROBOT["facecolor"], color),
                f"robots (r = {r:.4g}), numbered in input order")]
    order = np.arange(len(P)) if cycle is None else np.asarray(cycle, int)
    if margins is not None and limit and len(margins) == len(order):
        classes = _gap_classes(margins, float(limit), tolerance)
        shown = ["ok", "tight", "wide"]   # the whole scale, used or not
    else:
        classes = ["none"] * len(order)
        shown = ["none"]
    for k, cls in enumerate(classes):
        a, b = P[order[k]], P[order[(k + 1) % len(order)]]
        ax.plot([a[0], b[0]], [a[1], b[1]], color=GAP_COLORS[cls], lw=2, zorder=2, gid="gap")
    entries += [(line_key(color=GAP_COLORS[c], lw=2), _GAP_LABELS[c]) for c in shown]
    add_key(ax, entries)
    ax.autoscale_view()
    return ax
