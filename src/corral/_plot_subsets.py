"""Plot a convex subset: the object, the partition pieces, the chosen subset,
the inscribed circle and the two supporting lines of the subset's width."""

from __future__ import annotations

import numpy as np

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
        ``"circle"``, ``"width_lines"`` (list of two lines) and ``"ax"``.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from corral.subsets import convex_subset
    >>> L = [[0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]]
    >>> art = plot_subset(L, convex_subset(L, "partition"))
    >>> len(art["width_lines"])
    2
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, PathPatch
    from matplotlib.path import Path as MPath

    A = as_shape(shape)
    if ax is None:
        _, ax = plt.subplots()
    rings = [A.exterior, *A.holes]
    verts = np.concatenate([np.vstack([r, r[:1]]) for r in rings])
    codes = np.concatenate([[MPath.MOVETO] + [MPath.LINETO] * (len(r) - 1) + [MPath.CLOSEPOLY]
                            for r in rings])
    obj = ax.add_patch(PathPatch(MPath(verts, codes), facecolor="0.88", edgecolor="0.3",
                                 lw=1.0, label="object"))
    pieces = []
    for p in result.pieces:
        q = np.vstack([p, p[:1]])
        (ln,) = ax.plot(q[:, 0], q[:, 1], color="0.6", lw=0.5)
        pieces.append(ln)
    poly = np.asarray(result.polygon)
    sub = ax.fill(poly[:, 0], poly[:, 1], facecolor="tab:blue", alpha=0.35,
                  edgecolor="tab:blue", lw=1.5, label=f"subset W={result.width:.4g}")[0]
    c, r = result.circle
    circ = ax.add_patch(Circle(c, r, fill=False, ls="--", color="tab:orange",
                               label=f"inscribed circle R={r:.4g}"))
    w = width(poly)
    u = np.array([np.cos(w.angle), np.sin(w.angle)])
    span = float(np.ptp(A.exterior, axis=0).max())
    lines = []
    for p0 in (w.edge[0], w.vertex):
        seg = np.array([p0 - span * u, p0 + span * u])
        (ln,) = ax.plot(seg[:, 0], seg[:, 1], color="tab:red", lw=0.8)
        lines.append(ln)
    x0, y0, x1, y1 = A.bounds
    pad = 0.05 * span
    ax.set_xlim(x0 - pad, x1 + pad)
    ax.set_ylim(y0 - pad, y1 + pad)
    ax.set_aspect("equal")
    ax.set_title(f"{result.method}: W = {result.width:.4g}, "
                 f"W / W* >= {result.fraction:.3f}")
    ax.legend(loc="best", fontsize="small")
    return {"object": obj, "pieces": pieces, "subset": sub, "circle": circ,
            "width_lines": lines, "ax": ax}
