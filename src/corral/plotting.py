"""Pictures of objects, robots and capture verdicts (matplotlib, imported lazily).

Every function takes ``ax=None`` (a new figure is made when missing) and
returns what it drew, so callers can restyle or save it.  Every picture
carries a legend that explains its colours and marks; the functions that
draw on the same axes add their entries to one legend.  Algorithms never
import this module, and nothing here changes the matplotlib backend: pyplot
chooses a headless one by itself when there is no display.

The gaps of a robot cycle are coloured by their margin ``W + 2r - gap``:

* green: ``gap < W + 2r`` with a margin of at least :data:`TIGHT` times
  ``W + 2r``;
* yellow ("tight"): ``gap < W + 2r`` by less than that;
* red ("too wide"): ``gap >= W + 2r`` within the tolerance, the capture rule
  fails there.
"""

from __future__ import annotations

import weakref

import numpy as np

__all__ = ["TIGHT", "draw_demo", "plot_capture", "plot_robots", "plot_shape", "plot_width",
           "save"]

TIGHT = 0.1
"""A gap is drawn as "tight" when its margin is below this fraction of ``W + 2r``."""

_GAP_COLORS = {"ok": "#1a9641", "tight": "#e6b800", "wide": "#d7191c", "none": "#888888"}
_OBJECT = {"facecolor": "#c9d6e8", "edgecolor": "#1f3b63"}
_ROBOT = {"facecolor": "#f2c14e", "edgecolor": "#333333"}

# The legend entries drawn so far on each axes, so that the functions that
# draw on the same axes build one legend between them.
_KEYS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


# ----------------------------------------------------------------------------- helpers


def _axes(ax, figsize=(9, 6)):
    """``ax``, or the axes of a new pyplot figure; equal aspect either way."""
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=figsize)
    ax.set_aspect("equal")
    return ax


def _shape_path(shape, pose=(0.0, 0.0, 0.0)):
    """The matplotlib Path of an object (holes included) at ``pose``."""
    from matplotlib.path import Path

    from .shapes import transform_points

    verts, codes = [], []
    for ring in (shape.exterior, *shape.holes):
        ring = transform_points(ring, pose)
        verts.extend(ring.tolist() + [ring[0].tolist()])
        codes.extend([Path.MOVETO] + [Path.LINETO] * (len(ring) - 1) + [Path.CLOSEPOLY])
    return Path(verts, codes)


def _shape_patch(shape, pose=(0.0, 0.0, 0.0), **kw):
    """A patch of the object (holes left open) at ``pose``."""
    from matplotlib.patches import PathPatch

    return PathPatch(_shape_path(shape, pose), **kw)


def _patch_key(**kw):
    """A legend proxy for a filled area."""
    from matplotlib.patches import Patch

    return Patch(**kw)


def _line_key(**kw):
    """A legend proxy for a line or a marker."""
    from matplotlib.lines import Line2D

    return Line2D([], [], **kw)


def _disc_key(facecolor, edgecolor, alpha=1.0):
    """A legend proxy for a disc (a round marker)."""
    return _line_key(marker="o", ls="none", ms=9, markerfacecolor=facecolor,
                     markeredgecolor=edgecolor, alpha=alpha)


def _add_key(ax, entries, **kw):
    """Add ``(handle, label)`` entries to the legend of ``ax`` and redraw it.

    Entries already there (same label) are kept once; the legend lists
    every entry added by any function that drew on ``ax``.  It stands to
    the right of the axes, so that it hides nothing.  Returns the Legend.
    """
    keys = _KEYS.setdefault(ax, {})
    for handle, label in entries:
        keys.setdefault(label, handle)
    opts = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "borderaxespad": 0.0,
            "fontsize": "small"}
    opts.update(kw)
    return ax.legend(handles=list(keys.values()), labels=list(keys), **opts)


def _marker_size(P, radius) -> float:
    """A visible disc radius for robots of radius ``radius`` (points for r = 0)."""
    span = float(np.ptp(P, axis=0).max()) if len(P) else 1.0
    return max(float(radius), 1e-3 * (span or 1.0))


def _gif_options(frames, fps, progress) -> tuple[int, float]:
    """Check an animation's options: ``frames`` an integer >= 2 (start and end),
    ``fps`` > 0, ``progress`` callable or None.  Returns ``(frames, fps)``."""
    from ._checks import as_positive
    from .errors import InvalidParameterError

    if isinstance(frames, (bool, np.bool_)) or not isinstance(frames, (int, np.integer)) \
            or frames < 2:
        raise InvalidParameterError(f"frames must be an integer >= 2, got {frames!r}")
    if isinstance(fps, (bool, np.bool_)):
        raise InvalidParameterError(f"fps must be a finite number > 0, got {fps!r}")
    fps = as_positive(fps, "fps")
    if progress is not None and not callable(progress):
        raise InvalidParameterError(
            f"progress must be a callable progress(done, total) or None, got {progress!r}")
    return int(frames), fps


def _write_gif(fig, draw, frames: int, path_out, fps: float, progress) -> None:
    """Render ``draw(i)`` for ``i < frames`` into a GIF at ``path_out``.

    ``progress(done, frames)`` is called after each frame is rendered.
    """
    from matplotlib.animation import PillowWriter

    writer = PillowWriter(fps=fps)
    with writer.saving(fig, str(path_out), dpi=fig.dpi):
        for i in range(frames):
            draw(i)
            writer.grab_frame()
            if progress is not None:
                progress(i + 1, frames)


def _gap_classes(margins, limit, tolerance=None) -> list[str]:
    """``"ok"``, ``"tight"`` or ``"wide"`` for each gap margin (see the module notes)."""
    from .tolerance import as_tolerance

    tol = as_tolerance(tolerance)
    margins = np.asarray(margins, float)
    gaps = limit - margins
    wide = ~np.asarray(tol.less(gaps, limit, limit))
    tight = margins < TIGHT * limit
    return ["wide" if w else "tight" if t else "ok" for w, t in zip(wide, tight)]


# ----------------------------------------------------------------------------- drawings


def plot_shape(shape, ax=None, *, facecolor=_OBJECT["facecolor"],
               edgecolor=_OBJECT["edgecolor"], label="object", **kw):
    """Draw an object (holes left open) as a filled patch.

    Parameters
    ----------
    shape : (n, 2) array_like, shapely.Polygon or Shape
        The object.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    facecolor, edgecolor : color
        Fill and outline.
    label : str
        Its legend entry.
    **kw
        More PathPatch properties.

    Returns
    -------
    matplotlib.patches.PathPatch

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> patch = plot_shape([[0, 0], [1, 0], [1, 1], [0, 1]], ax)
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['object']
    """
    from .shapes import as_shape

    s = as_shape(shape)
    ax = _axes(ax)
    patch = ax.add_patch(_shape_patch(s, facecolor=facecolor, edgecolor=edgecolor, lw=1.2,
                                      **kw))
    _add_key(ax, [(_patch_key(facecolor=facecolor, edgecolor=edgecolor), label)])
    ax.autoscale_view()
    return patch


def plot_width(points, ax=None, *, color="#b5442b", extent=None):
    """Draw the two supporting lines of the width (dashed).

    Parameters
    ----------
    points : (n, 2) array_like or Shape
        A point set; its width is measured on its convex hull.
    ax : matplotlib.axes.Axes, optional
    color : color
    extent : float, optional
        Half-length of the lines; default 3/4 of the set's extent.

    Returns
    -------
    list of two Line2D

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> lines = plot_width([[0, 0], [2, 0], [2, 1], [0, 1]], ax)
    >>> [t.get_text() for t in ax.get_legend().get_texts()]
    ['support lines of the width W = 1']
    """
    from .width import width

    pts = np.asarray(points.exterior if hasattr(points, "exterior") else points, float)
    w = width(pts)
    ax = _axes(ax)
    L = extent or 0.75 * float(np.ptp(pts, axis=0).max())
    u = np.array([np.cos(w.angle), np.sin(w.angle)])
    lines = []
    for p in (w.edge.mean(axis=0), w.vertex):
        a, b = p - L * u, p + L * u
        (ln,) = ax.plot([a[0], b[0]], [a[1], b[1]], ls="--", lw=1, color=color)
        lines.append(ln)
    _add_key(ax, [(_line_key(ls="--", lw=1, color=color),
                   f"support lines of the width W = {w.value:.4g}")])
    return lines


def plot_robots(robots, radius, ax=None, *, color=_ROBOT["edgecolor"], margins=None,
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
        :attr:`corral.CaptureResult.margins`); the gaps are grey without.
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
    (list of Circle, list of Line2D)
        The discs and the gap lines.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> P = [[0, 0], [1, 0], [0, 1]]
    >>> discs, gaps = plot_robots(P, 0.1, ax, margins=[0.5, -0.1, 0.01], limit=1.3)
    >>> [t.get_text() for t in ax.get_legend().get_texts()][1:]
    ['gap < W + 2r', 'tight: gap < W + 2r by < 10%', 'too wide: gap >= W + 2r']
    """
    from matplotlib.patches import Circle

    P = np.asarray(robots, float)
    ax = _axes(ax)
    rho = _marker_size(P, radius)
    discs = []
    for k, c in enumerate(P):
        disc = ax.add_patch(Circle(c, rho, facecolor=_ROBOT["facecolor"], edgecolor=color,
                                   lw=1, zorder=3))
        discs.append(disc)
        ax.annotate(str(k), c, ha="center", va="center", fontsize=7, zorder=4)
    entries = [(_disc_key(_ROBOT["facecolor"], color),
                f"robots (r = {float(radius):.4g}), numbered in input order")]
    order = np.arange(len(P)) if cycle is None else np.asarray(cycle, int)
    if margins is not None and limit and len(margins) == len(order):
        classes = _gap_classes(margins, float(limit), tolerance)
    else:
        classes = ["none"] * len(order)
    gaps = []
    for k, cls in enumerate(classes):
        a, b = P[order[k]], P[order[(k + 1) % len(order)]]
        (ln,) = ax.plot([a[0], b[0]], [a[1], b[1]], color=_GAP_COLORS[cls], lw=2, zorder=2)
        gaps.append(ln)
    labels = {"none": "robot cycle", "ok": "gap < W + 2r",
              "tight": f"tight: gap < W + 2r by < {TIGHT:.0%}",
              "wide": "too wide: gap >= W + 2r"}
    if classes and classes[0] == "none":
        shown = ["none"]
    else:
        shown = ["ok", "tight", "wide"]   # the whole scale, used or not
    entries += [(_line_key(color=_GAP_COLORS[c], lw=2), labels[c]) for c in shown]
    _add_key(ax, entries)
    ax.autoscale_view()
    return discs, gaps


def plot_capture(shape, robots, radius, result=None, ax=None, *, title=True):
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

    Returns
    -------
    matplotlib.axes.Axes
        With a legend for the object, the hatched subset, the dashed support
        lines, the robots and the gap colours (see the module notes).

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
    from .capture import check_capture

    if result is None:
        result = check_capture(shape, robots, radius)
    ax = _axes(ax)
    plot_shape(shape, ax)
    sub = np.asarray(result.subset)
    ax.fill(sub[:, 0], sub[:, 1], facecolor="none", edgecolor="#2b7bb5", hatch="//", lw=1)
    _add_key(ax, [(_patch_key(facecolor="none", edgecolor="#2b7bb5", hatch="//"),
                   "convex subset B (hatched)")])
    plot_width(sub, ax)
    plot_robots(robots, radius, ax, margins=result.margins,
                limit=result.width + 2 * result.radius, cycle=result.cycle)
    if title:
        verdict = "captured" if result else f"not captured ({result.reason})"
        gaps = np.asarray(result.gaps)
        worst = f", max gap {gaps.max():.4g}" if gaps.size else ""
        ax.set_title(f"{verdict}: W = {result.width:.4g}, r = {result.radius:.4g}, "
                     f"W + 2r = {result.width + 2 * result.radius:.4g}{worst}", fontsize=9)
    ax.autoscale_view()
    return ax


def draw_demo(result):
    """The demo's figure: subset, formation with its verdict, discs, transport.

    Parameters
    ----------
    result : DemoResult
        What :func:`corral.demo.run` returned.

    Returns
    -------
    matplotlib.axes.Axes
        The first panel (its figure holds all four).
    """
    import matplotlib.pyplot as plt

    from ._plot_formation import plot_discs
    from ._plot_subsets import plot_subset
    from ._plot_transport import plot_plan

    fig, axes = plt.subplots(2, 2, figsize=(16, 10), layout="constrained")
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
    """Save the figure of ``ax`` to ``path`` (PNG, SVG, PDF...) and close it.

    The saved area grows to hold the legends beside the axes.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    path : str or Path
        The format follows the extension.

    Returns
    -------
    str
        ``path``.
    """
    import matplotlib.pyplot as plt

    fig = ax.figure
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    return str(path)
