"""The picture of a convex subset: the object, the partition pieces, the chosen
subset, its inscribed circle and the two supporting lines of its width."""

from __future__ import annotations

import numpy as np

from ..shapes import as_shape
from ._draw import add_key, axes, draw_shape, draw_width, line_key, patch_key

__all__ = ["plot_subset"]


def plot_subset(shape, result, ax=None):
    """Draw a :class:`~corral.subsets.ConvexSubset` over its object.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    result : ConvexSubset
        What :func:`corral.convex_subset` returned for ``shape``.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``, with the roles ``"object"``, ``"piece"`` (one line per
        partition piece), ``"subset"``, ``"inscribed-circle"`` and
        ``"width-line"`` (two), and a legend naming each.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral import convex_subset
    >>> from corral.plot import artists
    >>> L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    >>> ax = plot_subset(L, convex_subset(L, "partition"), ax=Figure().add_subplot())
    >>> len(artists(ax, "width-line"))
    2
    >>> [t.get_text().split(" ")[0] for t in ax.get_legend().get_texts()]
    ['object', 'convex', 'convex', 'inscribed', 'support']
    """
    from matplotlib.patches import Circle

    A = as_shape(shape)
    ax = axes(ax, figsize=(9, 5))
    entries = [draw_shape(ax, A, facecolor="0.88", edgecolor="0.3", lw=1.0)]
    for p in result.pieces:
        q = np.vstack([p, p[:1]])
        ax.plot(q[:, 0], q[:, 1], color="0.6", lw=0.5, gid="piece")
    if len(result.pieces):
        entries.append((line_key(color="0.6", lw=0.5), "convex partition pieces"))
    poly = np.asarray(result.polygon)
    ax.fill(poly[:, 0], poly[:, 1], facecolor="tab:blue", alpha=0.35, edgecolor="tab:blue",
            lw=1.5, gid="subset")
    entries.append((patch_key(facecolor="tab:blue", alpha=0.35, edgecolor="tab:blue"),
                    f"convex subset B ({result.method}), W = {result.width:.4g}"))
    c, r = result.circle
    ax.add_patch(Circle(c, r, fill=False, ls="--", color="tab:orange", gid="inscribed-circle"))
    entries.append((line_key(ls="--", color="tab:orange"), f"inscribed circle R = {r:.4g}"))
    span = float(np.ptp(A.exterior, axis=0).max())
    entries.append(draw_width(ax, poly, color="tab:red", extent=span, ls="-", lw=0.8,
                              label="support lines of the width of B"))
    add_key(ax, entries)
    x0, y0, x1, y1 = A.bounds
    pad = 0.05 * span
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_title(f"{result.method}: W = {result.width:.4g}, "
                 f"W / W* >= {result.fraction:.3f}")
    return ax
