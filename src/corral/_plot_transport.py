"""Pictures and animations of moving-cage plans (matplotlib, imported lazily).

Only the plan's public queries are used (``pose_at``, ``robots_at``,
``discs_at``, ``set_index_at``, ``duration``...), so a plan that generates
its ICD sets lazily is drawn the same way as one that stores them.
"""

from __future__ import annotations

import textwrap

import numpy as np

from .errors import InvalidParameterError
from .plotting import (
    _OBJECT,
    _ROBOT,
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
from .shapes import transform_points

__all__ = ["animate_plan", "plot_plan"]

_START, _GOAL, _TRACK, _OBSTACLE = "#2b7bb5", "#1a9641", "#b5442b", "#555555"
_SAMPLES = 400  # times sampled for the robot tracks of the overview


def _draw_obstacles(ax, plan) -> list:
    """The obstacles, and their legend entry (none without obstacles)."""
    for o in plan.obstacles:
        o = np.asarray(o, float)
        ax.fill(o[:, 0], o[:, 1], color=_OBSTACLE, alpha=0.8, lw=0)
    if len(plan.obstacles):
        return [(_patch_key(color=_OBSTACLE, alpha=0.8), "obstacles")]
    return []


def _draw_goal(ax, plan) -> list:
    """The goal: a star at its position and the object's faint outline at the goal pose."""
    g = np.asarray(plan.goal, float)
    ax.add_patch(_shape_patch(plan.shape, g, fc="none", ec=_GOAL, lw=1.0, ls="--", alpha=0.7,
                              zorder=1))
    ax.plot([g[0]], [g[1]], marker="*", ms=12, color=_GOAL, ls="none", zorder=5)
    return [(_line_key(marker="*", ms=12, color=_GOAL, ls="none"),
             f"goal ({g[0]:.3g}, {g[1]:.3g}, {g[2]:.3g} rad)"),
            (_patch_key(fc="none", ec=_GOAL, ls="--", alpha=0.7), "object at the goal pose")]


def _start_pose(plan) -> tuple[np.ndarray, str]:
    """The start pose of a plan and its legend label: ``plan.start`` when the
    plan records it, else the object's own frame, labelled as such."""
    start = getattr(plan, "start", None)
    if start is None:
        return np.zeros(3), "object at the pose (0, 0, 0)"
    return np.asarray(start, float), "object at the start pose"


def _n_sets(plan) -> int:
    """The number of ICD sets of a successful plan."""
    steps = getattr(plan, "steps", None)
    if steps is None:
        steps = int(plan.set_index_at(plan.duration)) + 1
    return int(steps)


def _failure_title(plan) -> str:
    detail = getattr(plan, "detail", "") or ""
    text = f"no plan: {plan.reason}" + (f" -- {detail}" if detail else "")
    return "\n".join(textwrap.wrap(text, 80))


def plot_plan(plan, ax=None, *, ghosts: int = 12):
    """Overview of a moving-cage plan, or of why there is none.

    Parameters
    ----------
    plan : TransportPlan
        What :func:`corral.plan_transport` returned.
    ax : matplotlib.axes.Axes, optional
        Where to draw; a new figure's axes by default.
    ghosts : int
        Number of object outlines drawn along the path (evenly spaced in
        time, start and end included).

    Returns
    -------
    matplotlib.axes.Axes
        For a plan: the obstacles, the object along the path, the start cage
        (ICDs at ``t = 0``) and the goal cage (ICDs at the end), the robots'
        tracks and the goal (star and the object's outline at the goal
        pose).  For a failed plan: the obstacles, the object at its start
        pose, the goal and the reason as the title.  A legend names every
        mark.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral.transport import plan_transport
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
    from matplotlib.patches import Circle

    ax = _axes(ax, figsize=(11, 6))
    entries = _draw_obstacles(ax, plan)
    if not plan:
        start, label = _start_pose(plan)
        ax.add_patch(_shape_patch(plan.shape, start, fc=_OBJECT["facecolor"],
                                  ec=_OBJECT["edgecolor"], lw=1.0, zorder=2))
        entries.append((_patch_key(fc=_OBJECT["facecolor"], ec=_OBJECT["edgecolor"]), label))
        entries += _draw_goal(ax, plan)
        ax.set_title(_failure_title(plan), fontsize=9)
        ax.autoscale_view()
        _add_key(ax, entries)
        return ax
    T = float(plan.duration)
    for t in np.linspace(0.0, T, max(2, int(ghosts))):
        ax.add_patch(_shape_patch(plan.shape, plan.pose_at(t), fc=_OBJECT["facecolor"],
                                  ec=_OBJECT["edgecolor"], alpha=0.35, lw=0.6))
    entries.append((_patch_key(fc=_OBJECT["facecolor"], ec=_OBJECT["edgecolor"], alpha=0.35),
                    "object along the path"))
    for t, col, name in ((0.0, _START, "start cage"), (T, _GOAL, "goal cage")):
        centers, radii = plan.discs_at(t)
        for c, rho in zip(centers, radii):
            ax.add_patch(Circle(c, rho, facecolor=col, alpha=0.25, edgecolor=col))
        entries.append((_disc_key(col, col, 0.4), f"{name} (ICDs at t = {t:.3g} s)"))
    ts = np.linspace(0.0, T, _SAMPLES)
    tracks = np.array([plan.robots_at(t) for t in ts])
    for i in range(tracks.shape[1]):
        ax.plot(tracks[:, i, 0], tracks[:, i, 1], lw=0.6, color=_TRACK, alpha=0.7)
    entries.append((_line_key(lw=0.6, color=_TRACK), "robot tracks (robot centers)"))
    entries += _draw_goal(ax, plan)
    ax.set_title(f"moving cage: {tracks.shape[1]} robots, {_n_sets(plan)} ICD sets, "
                 f"duration {T:.3g} s", fontsize=9)
    ax.autoscale_view()
    _add_key(ax, entries)
    return ax


def _plan_frames(plan, frames: int):
    """The figure of a plan's GIF and ``draw(i)``, which sets it to frame ``i``.

    Returns ``(fig, ax, draw)``; frame ``i`` shows the plan at time
    ``t_i = i / (frames - 1) * duration``.
    """
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle

    T = float(plan.duration)
    ts = np.linspace(0.0, T, frames)
    n_sets = _n_sets(plan)
    # fixed limits: every sampled cage and object outline, the goal's too
    sample = np.linspace(0.0, T, max(frames, 50))
    poses = np.array([plan.pose_at(t) for t in sample] + [np.asarray(plan.goal, float)])
    outline = transform_points(plan.shape.exterior, poses).reshape(-1, 2)
    cages = [plan.discs_at(t) for t in sample]
    lo = np.min([c.min(0) - rho.max() for c, rho in cages] + [outline.min(0)], axis=0)
    hi = np.max([c.max(0) + rho.max() for c, rho in cages] + [outline.max(0)], axis=0)
    pad = 0.05 * float((hi - lo).max()) + 2 * float(plan.radius)
    lo, hi = lo - pad, hi + pad
    # an 8 in wide figure: 4.8 in of axes, its height following the scene's
    # aspect, 0.4 in above and below for the title and the ticks
    h = float(np.clip(0.8 + 4.8 * (hi[1] - lo[1]) / (hi[0] - lo[0]), 2.6, 7.0))
    fig = Figure(figsize=(8, h), dpi=80)
    ax = fig.add_axes((0.06, 0.4 / h, 0.6, (h - 0.8) / h))
    ax.set_aspect("equal")
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    obstacle_key = _draw_obstacles(ax, plan)
    goal_keys = _draw_goal(ax, plan)
    obj = ax.add_patch(_shape_patch(plan.shape, plan.pose_at(0.0), fc=_OBJECT["facecolor"],
                                    ec=_OBJECT["edgecolor"], zorder=2))
    entries = [(_patch_key(fc=_OBJECT["facecolor"], ec=_OBJECT["edgecolor"]),
                "object (pose of the step)")]
    centers, radii = plan.discs_at(0.0)
    discs = [ax.add_patch(Circle(c, rho, facecolor=_START, alpha=0.2, zorder=3))
             for c, rho in zip(centers, radii)]
    entries.append((_disc_key(_START, _START, 0.3), "current ICDs"))
    r_draw = max(float(plan.radius), 0.005 * float((hi - lo).max()))
    robots = [ax.add_patch(Circle(p, r_draw, facecolor=_ROBOT["facecolor"],
                                  edgecolor=_ROBOT["edgecolor"], zorder=4))
              for p in plan.robots_at(0.0)]
    entries.append((_disc_key(_ROBOT["facecolor"], _ROBOT["edgecolor"]),
                    f"robots (r = {float(plan.radius):.3g})"))
    _add_key(ax, entries + goal_keys + obstacle_key, fontsize="x-small")

    def draw(i):
        t = float(ts[i])
        obj.set_path(_shape_path(plan.shape, plan.pose_at(t)))
        centers, radii = plan.discs_at(t)
        for d, c, rho in zip(discs, centers, radii):
            d.center, d.radius = c, rho
        for rb, p in zip(robots, plan.robots_at(t)):
            rb.center = p
        k = int(plan.set_index_at(t))
        ax.set_title(f"t = {t:.2f} s, step {k + 1}/{n_sets}  (frame {i + 1}/{frames})",
                     fontsize=10)

    draw(0)
    return fig, ax, draw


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
    path_out : str or Path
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
        ``fps`` or ``progress`` is not valid.
    """
    if not plan:
        raise InvalidParameterError(
            f"plan must be a successful plan to animate, got a failed plan ({plan.reason})")
    n_frames, fps = _gif_options(frames, fps, progress)
    fig, _, draw = _plan_frames(plan, n_frames)
    _write_gif(fig, draw, n_frames, path_out, fps, progress)
    return str(path_out)
