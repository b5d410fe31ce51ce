"""Drawing the verdicts of :func:`corral.verify`: a figure and an escape GIF.

matplotlib is imported inside the functions; nothing here computes a verdict.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .capture import as_radius, as_robots
from .errors import InvalidParameterError, MissingDependencyError
from .plotting import (
    _add_key,
    _axes,
    _disc_key,
    _gif_options,
    _line_key,
    _patch_key,
    _shape_patch,
    _shape_path,
    _write_gif,
)
from .shapes import as_shape, transform_points

__all__ = ["animate_escape", "plot_verdict"]

_COLORS = {"caged": "tab:green", "escapes": "tab:red", "unknown": "tab:orange"}
_STATUS_TEXT = {"caged": "caged (proven: no motion frees it)",
                "escapes": "escapes (the path is checked exactly)",
                "unknown": "undecided (the slice budget ended first)"}


def _draw_robots(ax, P, r):
    """Robot discs (points for r = 0); returns the artists and their legend entry."""
    from matplotlib.patches import Circle

    out = []
    if r > 0:
        for c in P:
            out.append(ax.add_patch(Circle(c, r, fc="0.55", ec="0.2", lw=0.8, zorder=3)))
        key = _disc_key("0.55", "0.2")
    else:
        out.append(ax.scatter(P[:, 0], P[:, 1], s=14, c="0.2", zorder=3))
        key = _line_key(marker="o", ls="none", ms=4, color="0.2")
    return out, (key, f"robots ({len(P)}, r = {r:.4g})")


def plot_verdict(shape, robots, radius, verdict, ax=None, *, ghosts: int = 6):
    """Draw the object, the robots and, for an escape, the path.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object at its given coordinates.
    robots : (n, 2) array_like
        Robot centers.
    radius : float
        Robot radius.
    verdict : Verdict
        The result of :func:`corral.verify` for this scene.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure when None.
    ghosts : int
        Number of object outlines drawn along an escape path (evenly spaced,
        the last pose included).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on (like :func:`corral.plotting.plot_capture`): the
        object at the start as the first patch (coloured by the verdict),
        then the robots, the track of the object's reference point and
        ``ghosts`` outlines along the path; the legend names each of them
        and the verdict.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral.verify import verify
    >>> sq = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    >>> v = verify(sq, [[1.0, 0.0], [-1.0, 0.0]], 0.2)
    >>> ax = plot_verdict(sq, [[1.0, 0.0], [-1.0, 0.0]], 0.2, v, ghosts=2,
    ...                   ax=Figure().add_subplot())
    >>> len(ax.patches), len(ax.lines)   # object, 2 robot discs, 2 outlines; track
    (5, 1)
    >>> [t.get_text().split(" (")[0] for t in ax.get_legend().get_texts()]
    ['object: escapes', 'robots', 'escape path', 'object along the escape path']
    """
    try:
        import matplotlib  # noqa: F401
    except ImportError:  # pragma: no cover
        raise MissingDependencyError("plotting needs matplotlib: pip install matplotlib") from None
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    ax = _axes(ax, figsize=(8, 5))
    color = _COLORS.get(verdict.status, "tab:blue")
    ax.add_patch(_shape_patch(A, fc=color, ec="k", alpha=0.6, lw=1.0, zorder=2))
    status = _STATUS_TEXT.get(verdict.status, verdict.status)
    entries = [(_patch_key(fc=color, ec="k", alpha=0.6), f"object: {status}")]
    _, robot_key = _draw_robots(ax, P, r)
    entries.append(robot_key)
    path = np.asarray(verdict.path)
    if verdict.status == "escapes" and len(path):
        ref = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
        track = transform_points(ref[None], path)[:, 0]
        ax.plot(track[:, 0], track[:, 1], "-", color=color, lw=1.2, zorder=4)
        entries.append((_line_key(color=color, lw=1.2),
                        "escape path (the object's box center)"))
        rho = float(np.hypot(*(A.exterior - ref).T).max())
        for q in _resample(path, rho, int(ghosts) + 1)[1:]:
            ax.add_patch(_shape_patch(A, q, fc="none", ec=color, lw=0.8, ls="--", zorder=1))
        if int(ghosts) > 0:
            entries.append((_patch_key(fc="none", ec=color, lw=0.8, ls="--"),
                            "object along the escape path"))
    ax.autoscale_view()
    ax.set_title(f"verify: {verdict.status} ({verdict.slices} slices)")
    _add_key(ax, entries)
    return ax


def _resample(path: np.ndarray, rho: float, frames: int) -> np.ndarray:
    """Poses at even steps of |dt| + rho |dtheta| along the path."""
    if len(path) == 1:
        return np.repeat(path, frames, axis=0)
    seg = np.hypot(*np.diff(path[:, :2], axis=0).T) + rho * np.abs(np.diff(path[:, 2]))
    s = np.r_[0.0, np.cumsum(seg)]
    if s[-1] == 0:
        return np.repeat(path[:1], frames, axis=0)
    u = np.linspace(0.0, s[-1], frames)
    return np.stack([np.interp(u, s, path[:, k]) for k in range(3)], axis=1)


def animate_escape(shape, robots, radius, verdict, path_out, *, fps: int = 20,
                   frames: int = 80, progress=None) -> Path:
    """Write a GIF of the object leaving along the verdict's escape path.

    Parameters
    ----------
    shape, robots, radius
        The scene, as given to :func:`corral.verify`.
    verdict : Verdict
        An ``"escapes"`` verdict.
    path_out : str or Path
        The GIF to write.
    fps : float
        Frames per second (> 0).
    frames : int
        Number of frames (>= 2; the path is resampled evenly, its start and
        end included).  Each frame's title gives its step, ``step i/frames``.
    progress : callable, optional
        Called as ``progress(done, total)`` after each frame is rendered
        (``done`` frames of ``total``), for a progress bar; nothing is
        printed.

    Returns
    -------
    Path
        ``path_out``.

    Raises
    ------
    InvalidParameterError
        When the verdict is not an escape, or ``frames``, ``fps`` or
        ``progress`` is not valid.
    MissingDependencyError
        When matplotlib or pillow is missing.
    """
    if verdict.status != "escapes":
        raise InvalidParameterError(
            f"verdict must be an escape to animate, got status {verdict.status!r}")
    n_frames, fps = _gif_options(frames, fps, progress)
    try:
        from matplotlib.figure import Figure
        import PIL  # noqa: F401
    except ImportError:  # pragma: no cover
        raise MissingDependencyError(
            "the escape GIF needs matplotlib and pillow: pip install matplotlib pillow") from None
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    ref = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
    rho = float(np.hypot(*(A.exterior - ref).T).max())
    poses = _resample(np.asarray(verdict.path, dtype=float), rho, n_frames)
    fig = Figure(figsize=(7, 4.5), dpi=80)
    ax = fig.add_axes((0.07, 0.08, 0.55, 0.82))
    _, robot_key = _draw_robots(ax, P, r)
    ax.add_patch(_shape_patch(A, poses[0], fc="none", ec="0.4", lw=0.8, ls="--", zorder=1))
    patch = ax.add_patch(_shape_patch(A, poses[0], fc="tab:red", ec="k", alpha=0.7, zorder=2))
    track = transform_points(ref[None], poses)[:, 0]
    ax.plot(track[:, 0], track[:, 1], ":", color="tab:red", lw=0.8)
    allpts = np.vstack([P, transform_points(A.exterior, poses).reshape(-1, 2)])
    lo, hi = allpts.min(0) - r - 0.1 * rho, allpts.max(0) + r + 0.1 * rho
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    _add_key(ax, [(_patch_key(fc="tab:red", ec="k", alpha=0.7), "object (escaping)"),
                  (_patch_key(fc="none", ec="0.4", lw=0.8, ls="--"), "object at the start"),
                  robot_key,
                  (_line_key(ls=":", color="tab:red", lw=0.8),
                   "escape path (the object's box center)")],
             fontsize="x-small")

    def draw(i):
        patch.set_path(_shape_path(A, poses[i]))
        ax.set_title(f"escape (checked path): step {i + 1}/{n_frames}", fontsize=9)

    out = Path(path_out)
    _write_gif(fig, draw, n_frames, out, fps, progress)
    return out
