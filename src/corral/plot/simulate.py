"""Pictures and animations of simulated executions (:func:`corral.simulate`).

A frame shows the recorded state at one record ``k``: the object at its
actual pose, the plan's ICDs anchored at that pose (where a re-anchored cage
keeps the robots), the robots at their actual centers (those touching the
object outlined in red), the goal, the obstacles (the object outlined in
red while it touches one), and the time and step as the title.
"""

from __future__ import annotations

import numpy as np

from ..errors import InvalidParameterError
from ..shapes import transform_points
from ._draw import OBJECT, ROBOT, add_key, axes, check_animation, disc_key, draw_discs, \
    draw_goal, draw_obstacles, line_key, patch_key, require_pillow, shape_patch, shape_path, \
    write_gif

__all__ = ["animate_execution", "plot_execution"]

_ICD, _CONTACT, _TRACK = "#2b7bb5", "#d7191c", "#b5442b"


def _scene(ax, plan) -> list:
    """The obstacles and the goal (a star, the object's dashed outline); legend entries."""
    return draw_obstacles(ax, plan.obstacles) + draw_goal(
        ax, plan.shape, plan.goal, star_label="goal", outline_label="object at the goal")


def _as_execution(execution):
    if not (hasattr(execution, "poses") and hasattr(execution, "plan")):
        raise InvalidParameterError(
            f"execution must be a corral.simulate result, got {type(execution).__name__}")
    return execution


def _limits(run) -> tuple[np.ndarray, np.ndarray]:
    """Fixed limits: every recorded robot and object outline, the goal's too."""
    plan = run.plan
    poses = np.vstack([run.poses, np.asarray(plan.goal, float)[None]])
    outline = transform_points(plan.shape.exterior, poses).reshape(-1, 2)
    pts = np.vstack([outline, run.robots.reshape(-1, 2)])
    pad = 0.05 * float(np.ptp(pts, 0).max()) + 2 * float(plan.radius)
    return pts.min(0) - pad, pts.max(0) + pad


class _Frame:
    """The artists of one execution's picture; :meth:`show` sets them to record ``k``."""

    def __init__(self, ax, run):
        self.ax, self.run, plan = ax, run, run.plan
        scene_keys = _scene(ax, plan)
        self.object = ax.add_patch(shape_patch(plan.shape, run.poses[0], fc=OBJECT["facecolor"],
                                               ec=OBJECT["edgecolor"], zorder=2, gid="object"))
        self.discs = draw_discs(ax, plan.disc_centers, plan.disc_radii, facecolor=_ICD,
                                alpha=0.2, zorder=3, gid="icd")
        r = float(plan.radius)
        self.robots = draw_discs(ax, run.robots[0], r, facecolor=ROBOT["facecolor"],
                                 edgecolor=ROBOT["edgecolor"], zorder=4, gid="robot")
        self.keys = [(patch_key(fc=OBJECT["facecolor"], ec=OBJECT["edgecolor"]),
                      "object (actual pose)"),
                     (disc_key(_ICD, _ICD, 0.3), "current ICDs (anchored at the object)"),
                     (disc_key(ROBOT["facecolor"], ROBOT["edgecolor"]), f"robots (r = {r:.3g})"),
                     (disc_key(ROBOT["facecolor"], _CONTACT), "robot touching the object"),
                     (patch_key(fc="none", ec=_CONTACT), "object touching an obstacle"),
                     *scene_keys]

    def show(self, k: int) -> None:
        run, plan = self.run, self.run.plan
        pose = run.poses[k]
        self.object.set_path(shape_path(plan.shape, pose))
        self.object.set_edgecolor(_CONTACT if run.obstacle_contacts[k] else OBJECT["edgecolor"])
        for d, c in zip(self.discs, transform_points(plan.disc_centers, pose)):
            d.center = c
        for rb, p, touch in zip(self.robots, run.robots[k], run.touching[k]):
            rb.center = p
            rb.set_edgecolor(_CONTACT if touch else ROBOT["edgecolor"])
            rb.set_linewidth(1.6 if touch else 1.0)
        K = len(run.times)
        self.ax.set_title(f"t = {run.times[k]:.2f} s, step {k + 1}/{K}  ({run.reason})",
                          fontsize=10)


def plot_execution(execution, ax=None):
    """The last state of a simulated execution, with the object's track.

    Parameters
    ----------
    execution : Execution
        What :func:`corral.simulate` returned.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``: the obstacles (role ``"obstacle"``), the goal (``"goal"``,
        ``"goal-outline"``), the object's track (``"track"``), the object at
        its last pose (``"object"``), the plan's ICDs anchored there
        (``"icd"``) and the robots (``"robot"``, touching ones outlined in
        red); the title gives the time, the record and the outcome.  A
        legend names every mark.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral import plan_transport, simulate
    >>> sq = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> plan = plan_transport(sq, (1.0, 0.0, 0.0), 0.1,
    ...                       discs=(1.9 * np.c_[np.cos(a), np.sin(a)], np.full(8, 0.2)))
    >>> run = simulate(plan, max_time=0.5)
    >>> ax = plot_execution(run, ax=Figure().add_subplot())
    >>> ax.get_title()
    't = 0.50 s, step 31/31  (timeout)'
    """
    run = _as_execution(execution)
    ax = axes(ax, figsize=(9, 6))
    frame = _Frame(ax, run)
    ax.plot(run.poses[:, 0], run.poses[:, 1], color=_TRACK, lw=0.8, gid="track")
    frame.show(len(run.times) - 1)
    ax.set_aspect("equal")
    ax.autoscale_view()
    add_key(ax, [*frame.keys, (line_key(color=_TRACK, lw=0.8), "object's track")])
    return ax


def animate_execution(execution, path_out, *, frames: int = 60, fps: float = 15,
                      progress=None) -> str:
    """Write a GIF of a simulated execution.

    Each frame shows a record (evenly spaced over the execution, the first
    and the last included): the object at its actual pose, the current ICDs
    (the plan's, anchored at that pose), the robots (outlined in red while
    they touch the object), the goal and the obstacles, with a legend and
    the title ``t = 1.23 s, step k/K`` (record ``k`` of ``K``).

    Parameters
    ----------
    execution : Execution
        What :func:`corral.simulate` returned.
    path_out : str or os.PathLike
        The GIF to write.
    frames : int
        Number of frames (>= 2); at most one per record.
    fps : float
        Frames per second (> 0).
    progress : callable, optional
        Called as ``progress(done, total)`` after each frame is rendered.

    Returns
    -------
    str
        ``path_out``.

    Raises
    ------
    InvalidParameterError
        ``execution``, ``frames``, ``fps`` or ``progress`` is not valid.
    MissingDependencyError
        When matplotlib or pillow is missing.
    """
    from matplotlib.figure import Figure

    run = _as_execution(execution)
    frames, fps = check_animation(frames, fps, progress)
    require_pillow()
    records = np.unique(np.linspace(0, len(run.times) - 1, frames).round().astype(int))
    lo, hi = _limits(run)
    h = float(np.clip(0.8 + 4.8 * (hi[1] - lo[1]) / (hi[0] - lo[0]), 2.6, 7.0))
    fig = Figure(figsize=(8, h), dpi=80)
    ax = fig.add_axes((0.06, 0.4 / h, 0.6, (h - 0.8) / h))
    ax.set_aspect("equal")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    frame = _Frame(ax, run)
    add_key(ax, frame.keys, fontsize="x-small")
    return write_gif(fig, lambda i: frame.show(int(records[i])), len(records), path_out, fps,
                     progress, moving=[frame.object, *frame.discs, *frame.robots, ax.title])
