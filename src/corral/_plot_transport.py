"""Pictures and animations of moving-cage plans (matplotlib, imported lazily)."""

from __future__ import annotations

import numpy as np

from .shapes import transform_points

__all__ = ["animate_plan", "plot_plan"]


def _draw_obstacles(ax, plan):
    for o in plan.obstacles:
        ax.fill(o[:, 0], o[:, 1], color="#555555", alpha=0.8, lw=0)


def plot_plan(plan, ax=None, *, every: int | None = None):
    """Overview of a plan: obstacles, object poses along the path, start and
    goal cages, the robots' tracks.  Returns the Axes."""
    import matplotlib

    if ax is None:
        matplotlib.use("Agg", force=False)
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(8, 6))
    from matplotlib.patches import Circle, Polygon

    ax.set_aspect("equal")
    _draw_obstacles(ax, plan)
    if not plan.success:
        ax.set_title(f"no plan: {plan.reason}", fontsize=9)
        return ax
    K = len(plan.poses)
    every = every or max(1, K // 12)
    for k in sorted(set(range(0, K, every)) | {K - 1}):
        ring = transform_points(plan.shape.exterior, plan.poses[k])
        ax.add_patch(Polygon(ring, closed=True, facecolor="#c9d6e8", edgecolor="#1f3b63",
                             alpha=0.35, lw=0.6))
    for k, col in ((0, "#2b7bb5"), (K - 1, "#1a9641")):
        c = transform_points(plan.disc_centers, plan.poses[k])
        for ci, rho in zip(c, plan.disc_radii):
            ax.add_patch(Circle(ci, rho, facecolor=col, alpha=0.25, edgecolor=col))
    tracks = plan.waypoints
    for i in range(tracks.shape[1]):
        ax.plot(tracks[:, i, 0], tracks[:, i, 1], lw=0.6, color="#b5442b", alpha=0.7)
    g = plan.goal
    ax.plot([g[0]], [g[1]], marker="*", ms=12, color="#1a9641")
    ax.set_title(f"moving cage: {len(plan.disc_radii)} robots, {K} ICD sets, "
                 f"duration {plan.duration:.3g}", fontsize=9)
    ax.autoscale_view()
    return ax


def animate_plan(plan, path_out, *, frames: int = 80, fps: int = 15) -> str:
    """Write a GIF of the plan: object (nominal pose), cage discs, robots,
    obstacles and goal.  Returns the path written."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation, PillowWriter
    from matplotlib.patches import Circle, Polygon

    fig, ax = plt.subplots(figsize=(7, 5))
    ax.set_aspect("equal")
    _draw_obstacles(ax, plan)
    C = transform_points(plan.disc_centers, plan.poses)
    pts = np.concatenate([C.reshape(-1, 2), [plan.goal[:2]]])  # obstacles may be clipped
    pad = 2 * float(plan.disc_radii.max() + plan.radius) + 0.5
    ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
    ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
    g = plan.goal
    ax.plot([g[0]], [g[1]], marker="*", ms=12, color="#1a9641")
    obj = Polygon(plan.shape.exterior, closed=True, facecolor="#c9d6e8", edgecolor="#1f3b63")
    ax.add_patch(obj)
    n = len(plan.disc_radii)
    discs = [Circle((0, 0), rho, facecolor="#2b7bb5", alpha=0.2) for rho in plan.disc_radii]
    robots = [Circle((0, 0), max(plan.radius, 0.01 * pad), facecolor="#f2c14e",
                     edgecolor="#333333") for _ in range(n)]
    for a in (*discs, *robots):
        ax.add_patch(a)
    ts = np.linspace(0, plan.duration, frames)

    def update(f):
        t = ts[f]
        obj.set_xy(transform_points(plan.shape.exterior, plan.pose_at(t)))
        centers, _ = plan.discs_at(t)
        for d, c in zip(discs, centers):
            d.center = c
        for rb, p in zip(robots, plan.robots_at(t)):
            rb.center = p
        return [obj, *discs, *robots]

    anim = FuncAnimation(fig, update, frames=frames, blit=False)
    anim.save(str(path_out), writer=PillowWriter(fps=fps))
    plt.close(fig)
    return str(path_out)
