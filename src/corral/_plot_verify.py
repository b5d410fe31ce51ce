"""Drawing the verdicts of :func:`corral.verify`: a figure and an escape GIF.

matplotlib is imported inside the functions; nothing here computes a verdict.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .capture import as_radius, as_robots
from .errors import InvalidParameterError, MissingDependencyError
from .shapes import as_shape, transform_points

__all__ = ["animate_escape", "plot_verdict"]

_COLORS = {"caged": "tab:green", "escapes": "tab:red", "unknown": "tab:orange"}


def _rings_at(shape, pose):
    return [transform_points(shape.exterior, pose)] + [transform_points(h, pose)
                                                        for h in shape.holes]


def _patch(shape, pose, **kw):
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MPath

    verts, codes = [], []
    for ring in _rings_at(shape, pose):
        verts.extend(ring.tolist() + [ring[0].tolist()])
        codes.extend([MPath.MOVETO] + [MPath.LINETO] * (len(ring) - 1) + [MPath.CLOSEPOLY])
    return PathPatch(MPath(verts, codes), **kw)


def _draw_robots(ax, P, r):
    from matplotlib.patches import Circle

    out = []
    if r > 0:
        for c in P:
            out.append(ax.add_patch(Circle(c, r, fc="0.55", ec="0.2", lw=0.8, zorder=3)))
    else:
        out.append(ax.scatter(P[:, 0], P[:, 1], s=14, c="0.2", zorder=3))
    return out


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
        object at the start as the first patch, then the robots, the track of
        the object's reference point and ``ghosts`` outlines along the path.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from corral.verify import verify
    >>> sq = [[-0.5, -0.5], [0.5, -0.5], [0.5, 0.5], [-0.5, 0.5]]
    >>> v = verify(sq, [[1.0, 0.0], [-1.0, 0.0]], 0.2)
    >>> ax = plot_verdict(sq, [[1.0, 0.0], [-1.0, 0.0]], 0.2, v, ghosts=2)
    >>> len(ax.patches), len(ax.lines)   # object, 2 robot discs, 2 outlines; track
    (5, 1)
    """
    try:
        import matplotlib.pyplot as plt
    except ImportError:  # pragma: no cover
        raise MissingDependencyError("plotting needs matplotlib: pip install matplotlib") from None
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    if ax is None:
        _, ax = plt.subplots(figsize=(5, 5))
    color = _COLORS.get(verdict.status, "tab:blue")
    drawn = [ax.add_patch(_patch(A, (0, 0, 0), fc=color, ec="k", alpha=0.6, lw=1.0, zorder=2))]
    drawn += _draw_robots(ax, P, r)
    path = np.asarray(verdict.path)
    if verdict.status == "escapes" and len(path):
        ref = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
        track = np.array([transform_points(ref[None], q)[0] for q in path])
        drawn += ax.plot(track[:, 0], track[:, 1], "-", color=color, lw=1.2, zorder=4)
        rho = float(np.hypot(*(A.exterior - ref).T).max())
        for q in _resample(path, rho, int(ghosts) + 1)[1:]:
            drawn.append(ax.add_patch(_patch(A, q, fc="none", ec=color, lw=0.8,
                                             ls="--", zorder=1)))
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_title(f"verify: {verdict.status} ({verdict.slices} slices, "
                 f"{verdict.elapsed:.2f} s)")
    del drawn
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
                   frames: int = 80) -> Path:
    """Write a GIF of the object leaving along the verdict's escape path.

    Parameters
    ----------
    shape, robots, radius
        The scene, as given to :func:`corral.verify`.
    verdict : Verdict
        An ``"escapes"`` verdict.
    path_out : str or Path
        The GIF to write.
    fps : int
        Frames per second.
    frames : int
        Number of frames (the path is resampled evenly).

    Returns
    -------
    Path
        ``path_out``.

    Raises
    ------
    InvalidParameterError
        When the verdict is not an escape.
    MissingDependencyError
        When matplotlib or pillow is missing.
    """
    if verdict.status != "escapes":
        raise InvalidParameterError(
            f"verdict must be an escape to animate, got status {verdict.status!r}")
    try:
        import matplotlib
        from matplotlib.animation import FuncAnimation, PillowWriter
        from matplotlib.figure import Figure
        import PIL  # noqa: F401
    except ImportError:  # pragma: no cover
        raise MissingDependencyError(
            "the escape GIF needs matplotlib and pillow: pip install matplotlib pillow") from None
    del matplotlib
    A = as_shape(shape)
    P = as_robots(robots)
    r = as_radius(radius)
    ref = 0.5 * (A.exterior.min(0) + A.exterior.max(0))
    rho = float(np.hypot(*(A.exterior - ref).T).max())
    poses = _resample(np.asarray(verdict.path, dtype=float), rho, max(2, int(frames)))
    fig = Figure(figsize=(4, 4), dpi=80)
    ax = fig.add_subplot()
    _draw_robots(ax, P, r)
    patch = ax.add_patch(_patch(A, poses[0], fc="tab:red", ec="k", alpha=0.7, zorder=2))
    track = np.array([transform_points(ref[None], q)[0] for q in poses])
    ax.plot(track[:, 0], track[:, 1], ":", color="tab:red", lw=0.8)
    allpts = np.vstack([P, *(transform_points(A.exterior, q) for q in poses[[0, -1]])])
    lo, hi = allpts.min(0) - r - 0.1 * rho, allpts.max(0) + r + 0.1 * rho
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_title("escape path (checked)")

    def update(i):
        new = _patch(A, poses[i])
        patch.set_path(new.get_path())
        return (patch,)

    anim = FuncAnimation(fig, update, frames=len(poses), blit=False)
    out = Path(path_out)
    anim.save(str(out), writer=PillowWriter(fps=int(fps)))
    return out
