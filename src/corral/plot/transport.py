"""Pictures and animations of moving-cage plans.

Only the plan's public queries are used (``pose_at``, ``robots_at``,
``discs_at``, ``set_index_at``, ``duration``, ``steps``...), so a plan that
builds its ICD sets lazily is drawn the same way as one that stores them.
"""

from __future__ import annotations

import textwrap

import numpy as np

from .._checks import as_int
from ..errors import InvalidParameterError
from ..shapes import transform_points
from ._draw import GOAL, OBJECT, ROBOT, add_key, axes, check_animation, disc_key, draw_discs, \
    draw_goal, draw_obstacles, line_key, patch_key, require_pillow, shape_patch, shape_path, \
    write_gif

__all__ = ["animate_plan", "plot_plan"]

_START, _GOAL, _TRACK = "#2b7bb5", GOAL, "#b5442b"
_TRACK_SAMPLES = 400   # times sampled for the robot tracks of the overview
_FRAME_SAMPLES = 50    # times sampled (at least) for the fixed limits of a GIF
_TITLE_WIDTH = 80      # characters per line of a failed plan's title
_GIF_DOT = 0.005       # smallest robot drawn in a GIF, as a fraction of the scene's span


def _draw_obstacles(ax, plan) -> list:
    return draw_obstacles(ax, plan.obstacles)


def _draw_goal(ax, plan) -> list:
    g = np.asarray(plan.goal, float)
    return draw_goal(ax, plan.shape, g,
                     star_label=f"goal ({g[0]:.3g}, {g[1]:.3g}, {g[2]:.3g} rad)",
                     outline_label="object at the goal pose")


def _failure_title(plan) -> str:
    """The reason code and the detail sentence of a failed plan, wrapped."""
    text = f"no plan: {plan.reason}" + (f" -- {plan.detail}" if plan.detail else "")
    return "\n".join(textwrap.wrap(text, _TITLE_WIDTH))


def _plot_failure(plan, ax):
    """A failed plan: the obstacles, the object at its start, the goal, the reason."""
    entries = _draw_obstacles(ax, plan)
    ax.add_patch(shape_patch(plan.shape, plan.start, fc=OBJECT["facecolor"],
                             ec=OBJECT["edgecolor"], lw=1.0, zorder=2, gid="object"))
    entries.append((patch_key(fc=OBJECT["facecolor"], ec=OBJECT["edgecolor"]),
                    "object at the start pose"))
    entries += _draw_goal(ax, plan)
    ax.set_title(_failure_title(plan), fontsize=9)
    ax.autoscale_view()
    add_key(ax, entries)
    return ax


def _draw_cages(ax, plan) -> list:
    """The ICDs at the start and at the end; their legend entries."""
    entries = []
    T = float(plan.duration)
    for t, col, name in ((0.0, _START, "start cage"), (T, _GOAL, "goal cage")):
        centers, radii = plan.discs_at(t)
        draw_discs(ax, centers, radii, facecolor=col, alpha=0.25, edgecolor=col,
                   gid=name.replace(" ", "-"))
        entries.append((disc_key(col, col, 0.4), f"{name} (ICDs at t = {t:.3g} s)"))
    return entries


def plot_plan(plan, ax=None, *, ghosts: int = 12):
    """Overview of a moving-cage plan, or of why there is none.

    Parameters
    ----------
    plan : TransportPlan
        What :func:`corral.plan_transport` returned.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    ghosts : int
        Number (>= 2) of object outlines drawn along the path (evenly spaced
        in time, start and end included).

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.  For a plan: the obstacles (role ``"obstacle"``), the object
        along the path (``"ghost"``), the start cage (``"start-cage"``, the
        ICDs at ``t = 0``) and the goal cage (``"goal-cage"``, the ICDs at
        the end), the robots' tracks (``"track"``) and the goal (``"goal"``,
        a star, and ``"goal-outline"``, the object at the goal pose).  For a
        failed plan: the obstacles, the object at its start pose
        (``"object"``), the goal and the reason as the title.  A legend names
        every mark.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral import plan_transport
    >>> sq = [[-1, -1], [1, -1], [1, 1], [-1, 1]]
    >>> a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    >>> discs = (1.9 * np.c_[np.cos(a), np.sin(a)], np.full(8, 0.2))
    >>> plan = plan_transport(sq, (3.0, 0.0, 0.0), radius=0.1, discs=discs)
    >>> ax = plot_plan(plan, ax=Figure().add_subplot(), ghosts=3)
    >>> keys = [t.get_text().split(" (")[0] for t in ax.get_legend().get_texts()]
    >>> keys[:4]
    ['object along the path', 'start cage', 'goal cage', 'robot tracks']
    >>> keys[4:]
    ['goal', 'object at the goal pose']
    """
    ghosts = as_int(ghosts, "ghosts", low=2)
    ax = axes(ax, figsize=(11, 6))
    if not plan:
        return _plot_failure(plan, ax)
    entries = _draw_obstacles(ax, plan)
    T = float(plan.duration)
    for pose in plan.pose_at(np.linspace(0.0, T, ghosts)):
        ax.add_patch(shape_patch(plan.shape, pose, fc=OBJECT["facecolor"],
                                 ec=OBJECT["edgecolor"], alpha=0.35, lw=0.6, gid="ghost"))
    entries.append((patch_key(fc=OBJECT["facecolor"], ec=OBJECT["edgecolor"], alpha=0.35),
                    "object along the path"))
    entries += _draw_cages(ax, plan)
    tracks = plan.robots_at(np.linspace(0.0, T, _TRACK_SAMPLES))   # (samples, n, 2)
    for i in range(tracks.shape[1]):
        ax.plot(tracks[:, i, 0], tracks[:, i, 1], lw=0.6, color=_TRACK, alpha=0.7, gid="track")
    entries.append((line_key(lw=0.6, color=_TRACK), "robot tracks (robot centers)"))
    entries += _draw_goal(ax, plan)
    ax.set_title(f"moving cage: {tracks.shape[1]} robots, {plan.steps} ICD sets, "
                 f"duration {T:.3g} s", fontsize=9)
    ax.autoscale_view()
    add_key(ax, entries)
    return ax


def _scene_limits(plan, frames: int) -> tuple[np.ndarray, np.ndarray]:
    """Fixed limits of a plan's GIF: every sampled cage and object outline, the goal's too."""
    sample = np.linspace(0.0, float(plan.duration), max(frames, _FRAME_SAMPLES))
    poses = np.vstack([plan.pose_at(sample), np.asarray(plan.goal, float)])
    outline = transform_points(plan.shape.exterior, poses).reshape(-1, 2)
    centers, radii = plan.discs_at(sample)          # (samples, n, 2), (n,)
    centers = centers.reshape(-1, 2)
    rho = float(radii.max())
    lo = np.minimum(centers.min(0) - rho, outline.min(0))
    hi = np.maximum(centers.max(0) + rho, outline.max(0))
    pad = 0.05 * float((hi - lo).max()) + 2 * float(plan.radius)
    return lo - pad, hi + pad


class _PlanMovie:
    """The figure of a plan's GIF; :meth:`draw` sets it to frame ``i``.

    Frame ``i`` shows the plan at time ``t_i = i / (frames - 1) * duration``.
    """

    def __init__(self, plan, frames: int):
        from matplotlib.figure import Figure

        self.plan, self.frames = plan, frames
        self.times = t = np.linspace(0.0, float(plan.duration), frames)
        # every frame's state, queried once for all the times
        self.poses, self.robot_centers = plan.pose_at(t), plan.robots_at(t)
        self.disc_centers, radii = plan.discs_at(t)
        self.set_index = plan.set_index_at(t)
        lo, hi = _scene_limits(plan, frames)
        # an 8 in wide figure: 4.8 in of axes, its height following the scene's
        # aspect, 0.4 in above and below for the title and the ticks
        h = float(np.clip(0.8 + 4.8 * (hi[1] - lo[1]) / (hi[0] - lo[0]), 2.6, 7.0))
        self.fig = Figure(figsize=(8, h), dpi=80)
        self.ax = ax = self.fig.add_axes((0.06, 0.4 / h, 0.6, (h - 0.8) / h))
        ax.set_aspect("equal")
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        obstacle_keys = _draw_obstacles(ax, plan)
        goal_keys = _draw_goal(ax, plan)
        self.object = ax.add_patch(shape_patch(plan.shape, self.poses[0],
                                               fc=OBJECT["facecolor"], ec=OBJECT["edgecolor"],
                                               zorder=2, gid="object"))
        self.discs = draw_discs(ax, self.disc_centers[0], radii, facecolor=_START, alpha=0.2,
                                zorder=3, gid="icd")
        r_draw = max(float(plan.radius), _GIF_DOT * float((hi - lo).max()))
        self.robots = draw_discs(ax, self.robot_centers[0], r_draw, facecolor=ROBOT["facecolor"],
                                 edgecolor=ROBOT["edgecolor"], zorder=4, gid="robot")
        add_key(ax, [(patch_key(fc=OBJECT["facecolor"], ec=OBJECT["edgecolor"]),
                      "object (pose of the step)"),
                     (disc_key(_START, _START, 0.3), "current ICDs"),
                     (disc_key(ROBOT["facecolor"], ROBOT["edgecolor"]),
                      f"robots (r = {float(plan.radius):.3g})"),
                     *goal_keys, *obstacle_keys], fontsize="x-small")
        self.draw(0)

    def draw(self, i: int) -> None:
        """Show frame ``i``: object, ICDs and robots at ``t_i``; time and step as the title."""
        plan, t = self.plan, float(self.times[i])
        self.object.set_path(shape_path(plan.shape, self.poses[i]))
        for d, c in zip(self.discs, self.disc_centers[i]):   # the radii stay
            d.center = c
        for rb, p in zip(self.robots, self.robot_centers[i]):
            rb.center = p
        k = int(self.set_index[i])
        self.ax.set_title(f"t = {t:.2f} s, step {k + 1}/{plan.steps}  "
                          f"(frame {i + 1}/{self.frames})", fontsize=10)


def animate_plan(plan, path_out, *, frames: int = 80, fps: float = 15, progress=None) -> str:
    """Write a GIF of a moving-cage plan.

    Each frame shows the time and the step (``t = 1.23 s, step 5/40``: the
    ICD set in force and the number of sets), the current ICDs, the robots,
    the object at its pose, the obstacles and the goal (a star and the
    object's faint outline at the goal pose), with a legend.

    Parameters
    ----------
    plan : TransportPlan
        A successful plan of :func:`corral.plan_transport`.
    path_out : str or os.PathLike
        The GIF to write.
    frames : int
        Number of frames (>= 2), evenly spaced in time from 0 to the end.
    fps : float
        Frames per second (> 0).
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
        When the plan failed (there is nothing to animate), or ``frames``,
        ``fps`` or ``progress`` is not valid (checked before any work).
    MissingDependencyError
        When matplotlib or pillow is missing.
    """
    if not plan:
        raise InvalidParameterError(
            f"plan must be a successful plan to animate, got a failed plan ({plan.reason})")
    frames, fps = check_animation(frames, fps, progress)
    require_pillow()
    movie = _PlanMovie(plan, frames)
    return write_gif(movie.fig, movie.draw, frames, path_out, fps, progress,
                     moving=[movie.object, *movie.discs, *movie.robots, movie.ax.title])
