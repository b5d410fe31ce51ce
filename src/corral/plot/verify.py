"""Pictures of the verdicts of :func:`corral.verify`: a figure and an escape GIF.

Nothing here computes a verdict: the pictures draw what the verdict holds.
"""

from __future__ import annotations

import numpy as np

from .._checks import as_int, as_radius, as_robots
from ..errors import InvalidParameterError
from ..shapes import as_shape, transform_points
from ._draw import add_key, axes, check_animation, disc_key, draw_discs, line_key, patch_key, \
    require_pillow, shape_patch, shape_path, write_gif

__all__ = ["animate_escape", "plot_verdict"]

_COLORS = {"caged": "tab:green", "escapes": "tab:red", "unknown": "tab:orange"}
_STATUS_TEXT = {"caged": "caged (proven: no motion frees it)",
                "escapes": "escapes (the path is checked exactly)",
                "unknown": "undecided (the slice budget ended first)"}
_PATH_LABEL = "escape path (the object's box center)"


class _Scene:
    """The checked scene of a verdict: the object, the robots, the radius, and
    the reference point whose track draws the escape path."""

    def __init__(self, shape, robots, radius):
        self.shape = as_shape(shape)
        self.robots = as_robots(robots)
        self.radius = as_radius(radius)
        ext = self.shape.exterior
        self.ref = 0.5 * (ext.min(0) + ext.max(0))
        # the lever arm that converts a turn into a length along the path
        self.lever = float(np.hypot(*(ext - self.ref).T).max())

    def track(self, poses: np.ndarray) -> np.ndarray:
        """The reference point at each pose, (k, 2)."""
        return transform_points(self.ref[None], poses)[:, 0]

    def resample(self, path: np.ndarray, count: int) -> np.ndarray:
        """``count`` poses at even steps of ``|dt| + lever |dtheta|`` along ``path``."""
        if len(path) == 1:
            return np.repeat(path, count, axis=0)
        seg = np.hypot(*np.diff(path[:, :2], axis=0).T) + self.lever * np.abs(
            np.diff(path[:, 2]))
        s = np.r_[0.0, np.cumsum(seg)]
        if s[-1] == 0:
            return np.repeat(path[:1], count, axis=0)
        u = np.linspace(0.0, s[-1], count)
        return np.stack([np.interp(u, s, path[:, k]) for k in range(3)], axis=1)

    def draw_robots(self, ax):
        """Robot discs (dots for r = 0); returns their legend entry."""
        P, r = self.robots, self.radius
        if r > 0:
            draw_discs(ax, P, r, fc="0.55", ec="0.2", lw=0.8, zorder=3, gid="robot")
            key = disc_key("0.55", "0.2")
        else:
            ax.scatter(P[:, 0], P[:, 1], s=14, c="0.2", zorder=3, gid="robot")
            key = line_key(marker="o", ls="none", ms=4, color="0.2")
        return key, f"robots ({len(P)}, r = {r:.4g})"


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
        Number (>= 0) of object outlines drawn along an escape path (evenly
        spaced, the last pose included).

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``: the object at the start as the first patch (role
        ``"object"``, coloured by the verdict), the robots (``"robot"``),
        for an escape the track of the object's reference point
        (``"escape-path"``) and ``ghosts`` outlines along the path
        (``"ghost"``); the legend names each of them and the verdict.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral import verify
    >>> sq = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    >>> v = verify(sq, [[1.0, 0.0], [-1.0, 0.0]], 0.2)
    >>> ax = plot_verdict(sq, [[1.0, 0.0], [-1.0, 0.0]], 0.2, v, ghosts=2,
    ...                   ax=Figure().add_subplot())
    >>> len(ax.patches), len(ax.lines)   # object, 2 robot discs, 2 outlines; track
    (5, 1)
    >>> [t.get_text().split(" (")[0] for t in ax.get_legend().get_texts()]
    ['object: escapes', 'robots', 'escape path', 'object along the escape path']
    """
    scene = _Scene(shape, robots, radius)
    ghosts = as_int(ghosts, "ghosts", low=0)
    ax = axes(ax, figsize=(8, 5))
    color = _COLORS.get(verdict.status, "tab:blue")
    ax.add_patch(shape_patch(scene.shape, fc=color, ec="k", alpha=0.6, lw=1.0, zorder=2,
                             gid="object"))
    status = _STATUS_TEXT.get(verdict.status, verdict.status)
    entries = [(patch_key(fc=color, ec="k", alpha=0.6), f"object: {status}"),
               scene.draw_robots(ax)]
    path = np.asarray(verdict.path)
    if verdict.status == "escapes" and len(path):
        track = scene.track(path)
        ax.plot(track[:, 0], track[:, 1], "-", color=color, lw=1.2, zorder=4,
                gid="escape-path")
        entries.append((line_key(color=color, lw=1.2), _PATH_LABEL))
        for q in scene.resample(path, ghosts + 1)[1:]:
            ax.add_patch(shape_patch(scene.shape, q, fc="none", ec=color, lw=0.8, ls="--",
                                     zorder=1, gid="ghost"))
        if ghosts > 0:
            entries.append((patch_key(fc="none", ec=color, lw=0.8, ls="--"),
                            "object along the escape path"))
    ax.autoscale_view()
    ax.set_title(f"verify: {verdict.status} ({verdict.slices} slices)")
    add_key(ax, entries)
    return ax


class _EscapeMovie:
    """The figure of an escape GIF; :meth:`draw` sets it to frame ``i``."""

    def __init__(self, scene: _Scene, path: np.ndarray, frames: int):
        from matplotlib.figure import Figure

        self.frames = frames
        self.scene = scene
        self.poses = scene.resample(path, frames)
        self.fig = Figure(figsize=(7, 4.5), dpi=80)
        self.ax = ax = self.fig.add_axes((0.07, 0.08, 0.55, 0.82))
        A, P, r = scene.shape, scene.robots, scene.radius
        robot_key = scene.draw_robots(ax)
        ax.add_patch(shape_patch(A, self.poses[0], fc="none", ec="0.4", lw=0.8, ls="--",
                                 zorder=1, gid="start-outline"))
        self.patch = ax.add_patch(shape_patch(A, self.poses[0], fc="tab:red", ec="k",
                                              alpha=0.7, zorder=2, gid="object"))
        track = scene.track(self.poses)
        ax.plot(track[:, 0], track[:, 1], ":", color="tab:red", lw=0.8, gid="escape-path")
        every = np.vstack([P, transform_points(A.exterior, self.poses).reshape(-1, 2)])
        pad = r + 0.1 * scene.lever
        lo, hi = every.min(0) - pad, every.max(0) + pad
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        add_key(ax, [(patch_key(fc="tab:red", ec="k", alpha=0.7), "object (escaping)"),
                     (patch_key(fc="none", ec="0.4", lw=0.8, ls="--"), "object at the start"),
                     robot_key,
                     (line_key(ls=":", color="tab:red", lw=0.8), _PATH_LABEL)],
                fontsize="x-small")

    def draw(self, i: int) -> None:
        """Show frame ``i``: the object at the ``i``-th resampled pose, and the step."""
        self.patch.set_path(shape_path(self.scene.shape, self.poses[i]))
        self.ax.set_title(f"escape (checked path): step {i + 1}/{self.frames}", fontsize=9)


def animate_escape(shape, robots, radius, verdict, path_out, *, fps: float = 20,
                   frames: int = 80, progress=None) -> str:
    """Write a GIF of the object leaving along the verdict's escape path.

    Parameters
    ----------
    shape, robots, radius
        The scene, as given to :func:`corral.verify`.
    verdict : Verdict
        An ``"escapes"`` verdict.
    path_out : str or os.PathLike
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
    str
        ``path_out``.

    Raises
    ------
    InvalidParameterError
        When the verdict is not an escape, or ``frames``, ``fps`` or
        ``progress`` is not valid (checked before any work).
    MissingDependencyError
        When matplotlib or pillow is missing.
    """
    if verdict.status != "escapes":
        raise InvalidParameterError(
            f"verdict must be an escape to animate, got status {verdict.status!r}")
    frames, fps = check_animation(frames, fps, progress)
    require_pillow()
    movie = _EscapeMovie(_Scene(shape, robots, radius), np.asarray(verdict.path, float), frames)
    return write_gif(movie.fig, movie.draw, frames, path_out, fps, progress,
                     moving=[movie.patch, movie.ax.title])
