"""Plot a convex subset: the object, the partition pieces, the chosen subset,
the inscribed circle and the two supporting lines of the subset's width."""

from __future__ import annotations

import numpy as np

from .plotting import _add_key, _axes, _line_key, _patch_key, _shape_patch
from .shapes import as_shape
from .width import width

__all__ = ["plot_subset"]


def plot_subset(shape, result, ax=None) -> dict:
    """Draw a :class:`~corral.subsets.ConvexSubset` over its object.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object ``A``.
    result : ConvexSubset
        What :func:`corral.subsets.convex_subset` returned for ``shape``.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.

    Returns
    -------
    dict
        The artists: ``"object"``, ``"pieces"`` (list), ``"subset"``,
        ``"circle"``, ``"width_lines"`` (list of two lines), ``"legend"``
        and ``"ax"``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral.subsets import convex_subset
    >>> L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    >>> art = plot_subset(L, convex_subset(L, "partition"), ax=Figure().add_subplot())
    >>> len(art["width_lines"])
    2
    >>> [t.get_text().split(" ")[0] for t in art["legend"].get_texts()]
    ['object', 'convex', 'convex', 'inscribed', 'support']
    """
    from matplotlib.patches import Circle

    A = as_shape(shape)
    ax = _axes(ax, figsize=(9, 5))
    obj = ax.add_patch(_shape_patch(A, facecolor="0.88", edgecolor="0.3", lw=1.0))
    entries = [(_patch_key(facecolor="0.88", edgecolor="0.3"), "object")]
    pieces = []
    for p in result.pieces:
        q = np.vstack([p, p[:1]])
        (ln,) = ax.plot(q[:, 0], q[:, 1], color="0.6", lw=0.5)
        pieces.append(ln)
    if pieces:
        entries.append((_line_key(color="0.6", lw=0.5), "convex partition pieces"))
    poly = np.asarray(result.polygon)
    sub = ax.fill(poly[:, 0], poly[:, 1], facecolor="tab:blue", alpha=0.35,
                  edgecolor="tab:blue", lw=1.5)[0]
    entries.append((_patch_key(facecolor="tab:blue", alpha=0.35, edgecolor="tab:blue"),
                    f"convex subset B ({result.method}), W = {result.width:.4g}"))
    c, r = result.circle
    circ = ax.add_patch(Circle(c, r, fill=False, ls="--", color="tab:orange"))
    entries.append((_line_key(ls="--", color="tab:orange"), f"inscribed circle R = {r:.4g}"))
    w = width(poly)
    u = np.array([np.cos(w.angle), np.sin(w.angle)])
    span = float(np.ptp(A.exterior, axis=0).max())
    lines = []
    for p0 in (w.edge[0], w.vertex):
        seg = np.array([p0 - span * u, p0 + span * u])
        (ln,) = ax.plot(seg[:, 0], seg[:, 1], color="tab:red", lw=0.8)
        lines.append(ln)
    entries.append((_line_key(color="tab:red", lw=0.8), "support lines of the width of B"))
    x0, y0, x1, y1 = A.bounds
    pad = 0.05 * span
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_title(f"{result.method}: W = {result.width:.4g}, "
                 f"W / W* >= {result.fraction:.3f}")
    legend = _add_key(ax, entries)
    return {"object": obj, "pieces": pieces, "subset": sub, "circle": circ,
            "width_lines": lines, "legend": legend, "ax": ax}
