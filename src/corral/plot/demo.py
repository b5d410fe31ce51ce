"""The figure of the built-in demonstration (:func:`corral.demo.run`)."""

from __future__ import annotations

import numpy as np

from ._draw import DPI
from .capture import plot_capture
from .formation import plot_discs
from .subsets import plot_subset
from .transport import plot_plan

__all__ = ["draw_demo"]

# Inches that each panel keeps for its y tick labels (left), its x tick labels
# (below) and its title (above), and between its legend and the next panel.
_LEFT, _BELOW, _ABOVE, _GAP = 0.6, 0.4, 0.35, 0.3
_TICKS = 4   # at most this many intervals between the ticks of an axis


def _arrange(fig, axes) -> None:
    """Place ``axes`` ((rows, cols) array) in the cells of ``fig``: each at the
    left of its cell, its legend beside it.

    The tick labels and titles get the fixed margins above; only the
    legends are measured (a column is as wide as its widest legend needs).
    A constrained layout would measure every text, at every drawing.
    """
    W, H = fig.get_size_inches()
    rows, cols = axes.shape
    cw, ch = W / cols, H / rows
    legend = [max(ax.get_legend().get_window_extent().width for ax in axes[:, c]) / fig.dpi
              for c in range(cols)]
    for (r, c), ax in np.ndenumerate(axes):
        x, w = c * cw + _LEFT, cw - _LEFT - legend[c] - _GAP
        y, h = (rows - 1 - r) * ch + _BELOW, ch - _BELOW - _ABOVE
        ax.set_position((x / W, y / H, w / W, h / H))
        ax.set_anchor("W")          # an equal-aspect map keeps to the left, by its legend


def draw_demo(result):
    """The demo's figure: subset, formation with its verdict, discs, transport.

    Parameters
    ----------
    result : DemoResult
        What :func:`corral.demo.run` returned.

    Returns
    -------
    matplotlib.axes.Axes
        The first panel (the convex subset); its figure holds all four,
        each with its legend, within its size: ``save(ax, path,
        tight=False)`` saves it as it is, for a drawing less.
    """
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 2, figsize=(16, 10), dpi=DPI)
    plot_subset(result.shape, result.subset, ax=axes[0, 0])
    plot_capture(result.shape, result.formation.robots, result.formation.radius,
                 result.capture, ax=axes[0, 1])
    axes[0, 1].set_title(f"fewest-robot formation: {result.capture.reason}; "
                         f"verify: {result.verdict.status}", fontsize=9)
    plot_discs(result.shape, result.discs, ax=axes[1, 0])
    axes[1, 0].set_title(f"maximal capturing discs (smallest {result.discs.min_radius:.3g})",
                         fontsize=9)
    plot_plan(result.plan, ax=axes[1, 1])
    for ax in axes.flat:
        ax.locator_params(nbins=_TICKS)   # a map's scale needs few ticks (each costs a text)
        # a title at a fixed height (there are no ticks on top to clear): matplotlib
        # measures the y axis to place an automatic one, at each drawing
        ax.set_title(ax.get_title(), fontsize=ax.title.get_fontsize(), y=1.0)
    _arrange(fig, axes)
    return axes[0, 0]
