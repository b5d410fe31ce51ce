"""The figure of the built-in demonstration (:func:`corral.demo.run`)."""

from __future__ import annotations

from .capture import plot_capture
from .formation import plot_discs
from .subsets import plot_subset
from .transport import plot_plan

__all__ = ["draw_demo"]


def draw_demo(result):
    """The demo's figure: subset, formation with its verdict, discs, transport.

    Parameters
    ----------
    result : DemoResult
        What :func:`corral.demo.run` returned.

    Returns
    -------
    matplotlib.axes.Axes
        The first panel (the convex subset); its figure holds all four.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(16, 10), layout="constrained")
    plot_subset(result.shape, result.subset, ax=axes[0, 0])
    plot_capture(result.shape, result.formation.robots, result.formation.radius,
                 result.capture, ax=axes[0, 1])
    axes[0, 1].set_title(f"fewest-robot formation: {result.capture.reason}; "
                         f"verify: {result.verdict.status}", fontsize=9)
    plot_discs(result.shape, result.discs, ax=axes[1, 0])
    axes[1, 0].set_title(f"maximal capturing discs (smallest {result.discs.min_radius:.3g})",
                         fontsize=9)
    plot_plan(result.plan, ax=axes[1, 1])
    return axes[0, 0]
