"""Pictures of objects, robots and capture verdicts (matplotlib, imported lazily).

Every function takes ``ax=None`` (a new figure is made when missing) and
returns what it drew, so callers can restyle or save it.  Algorithms never
import this module.
"""

from __future__ import annotations

import numpy as np

__all__ = ["draw_demo", "plot_capture", "plot_robots", "plot_shape", "plot_width", "save"]


def _axes(ax):
    import matplotlib

    if ax is None:
        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(6, 6))
    ax.set_aspect("equal")
    return ax


def plot_shape(shape, ax=None, *, facecolor="#c9d6e8", edgecolor="#1f3b63", **kw):
    """Draw an object (with holes) as a filled patch; returns the patch."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path

    from .shapes import as_shape

    s = as_shape(shape)
    ax = _axes(ax)
    verts, codes = [], []
    for ring in (s.exterior, *s.holes):
        verts += [*ring.tolist(), ring[0].tolist()]
        codes += [Path.MOVETO] + [Path.LINETO] * (len(ring) - 1) + [Path.CLOSEPOLY]
    patch = PathPatch(Path(verts, codes), facecolor=facecolor, edgecolor=edgecolor,
                      lw=1.2, **kw)
    ax.add_patch(patch)
    ax.autoscale_view()
    return patch


def plot_width(points, ax=None, *, color="#b5442b", extent=None):
    """Draw the two supporting lines of the width; returns the two lines."""
    from .width import width

    w = width(points)
    ax = _axes(ax)
    pts = np.asarray(points if not hasattr(points, "exterior") else points.exterior, float)
    L = extent or 0.75 * float(np.ptp(pts, axis=0).max())
    u = np.array([np.cos(w.angle), np.sin(w.angle)])
    lines = []
    for p in (w.edge.mean(axis=0), w.vertex):
        a, b = p - L * u, p + L * u
        (ln,) = ax.plot([a[0], b[0]], [a[1], b[1]], ls="--", lw=1, color=color)
        lines.append(ln)
    return lines


def plot_robots(robots, radius, ax=None, *, color="#333333", margins=None, limit=None):
    """Draw robot discs and the cycle's gaps, coloured by margin when given.

    Returns ``(discs, gaps)`` lists of artists.
    """
    from matplotlib import colormaps
    from matplotlib.patches import Circle

    P = np.asarray(robots, float)
    ax = _axes(ax)
    discs = []
    for k, c in enumerate(P):
        disc = Circle(c, max(radius, 1e-3 * float(np.ptp(P, axis=0).max() or 1.0)),
                      facecolor="#f2c14e", edgecolor=color, lw=1, zorder=3)
        ax.add_patch(disc)
        discs.append(disc)
        ax.annotate(str(k), c, ha="center", va="center", fontsize=7, zorder=4)
    gaps = []
    cmap = colormaps["RdYlGn"]
    for k in range(len(P)):
        a, b = P[k], P[(k + 1) % len(P)]
        if margins is not None and limit:
            col = cmap(float(np.clip(margins[k] / limit, 0.0, 1.0)) * 0.9 + 0.05)
            if margins[k] <= 0:
                col = "#d7191c"
        else:
            col = "#888888"
        (ln,) = ax.plot([a[0], b[0]], [a[1], b[1]], color=col, lw=2, zorder=2)
        gaps.append(ln)
    ax.autoscale_view()
    return discs, gaps


def plot_capture(shape, robots, radius, result=None, ax=None, *, title=True):
    """Object, convex subset, robots, gaps coloured by margin, width lines.

    Parameters
    ----------
    shape, robots, radius
        As in :func:`corral.check_capture`.
    result : CaptureResult, optional
        Computed when missing.
    ax : matplotlib Axes, optional

    Returns
    -------
    matplotlib Axes
    """
    from .capture import check_capture

    if result is None:
        result = check_capture(shape, robots, radius)
    ax = _axes(ax)
    plot_shape(shape, ax)
    sub = np.asarray(result.subset)
    ax.fill(sub[:, 0], sub[:, 1], facecolor="none", edgecolor="#2b7bb5", hatch="//",
            lw=1, label="convex subset B")
    plot_width(sub, ax)
    plot_robots(robots, radius, ax, margins=result.margins,
                limit=result.width + 2 * result.radius)
    if title:
        verdict = "captured" if result else f"not captured ({result.reason})"
        ax.set_title(f"{verdict}: W = {result.width:.4g}, r = {result.radius:.4g}, "
                     f"max gap {np.max(result.gaps):.4g}", fontsize=9)
    ax.autoscale_view()
    return ax


def draw_demo(result):
    """The demo's figure: subset, formation with discs, verdict, transport.

    Returns the Axes of the first panel (its figure holds all four)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from ._plot_formation import plot_discs
    from ._plot_subsets import plot_subset
    from ._plot_transport import plot_plan

    fig, axes = plt.subplots(2, 2, figsize=(12, 10))
    plot_subset(result.shape, result.subset, ax=axes[0, 0])
    plot_capture(result.shape, result.formation.robots, result.formation.radius,
                 result.capture, ax=axes[0, 1])
    plot_discs(result.shape, result.discs, ax=axes[1, 0])
    axes[1, 0].set_title(f"maximal capturing discs (smallest {result.discs.min_radius:.3g})",
                         fontsize=9)
    axes[0, 1].set_title(f"fewest-robot formation: {result.capture.reason}; "
                         f"verify: {result.verdict.status}", fontsize=9)
    plot_plan(result.plan, ax=axes[1, 1])
    return axes[0, 0]


def save(ax, path) -> str:
    """Save the figure of ``ax`` to ``path`` (PNG, SVG, PDF...) and close it."""
    import matplotlib.pyplot as plt

    fig = ax.figure
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return str(path)
