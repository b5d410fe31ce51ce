"""Working with drawn pictures: the role of every artist, finding artists, saving.

Every artist that a function of :mod:`corral.plot` draws carries its role,
one of :data:`ROLES`, as its matplotlib ``gid``, so that a caller can find
it again to restyle it or to test it: ``artists(ax, "robot")``.
"""

from __future__ import annotations

from .._checks import as_choice
from ._draw import DPI

__all__ = ["ROLES", "artists", "save"]

ROLES = (
    "batch-row",         # the rows of a batch study in its summary picture
    "bound-line",        # a certified bound drawn in a summary picture
    "cycle",             # the robot cycle of a formation
    "escape-path",       # the track of the object along an escape
    "formation-curve",   # the curve a formation places its robots on
    "gap",               # one gap of a robot cycle, coloured by its margin
    "ghost",             # the object at a pose along a path
    "goal",              # the goal marker of a plan
    "goal-cage",         # an ICD of a plan's last set
    "goal-outline",      # the object at the goal pose
    "icd",               # an independent capturing disc
    "median",            # the median of a group of batch rows
    "inscribed-circle",  # the inscribed circle of a convex subset
    "object",            # the object (at its start, for a plan or an escape)
    "obstacle",          # an obstacle of a plan
    "piece",             # a piece of a convex partition
    "robot",             # a robot disc (or the dots of point robots)
    "robot-center",      # the robot centers a set of ICDs was built on
    "robot-number",      # the index written on a robot
    "start-cage",        # an ICD of a plan's first set
    "start-outline",     # the object at the start of an escape
    "subset",            # the convex subset B
    "track",             # a robot's track along a plan
    "width-line",        # a supporting line of the width
)
"""The roles of drawn artists (their ``gid``), see :func:`artists`."""


def artists(ax, role: str) -> list:
    """The artists of ``ax`` drawn in the role ``role``, in drawing order.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes a function of :mod:`corral.plot` drew on.
    role : str
        One of :data:`ROLES`.

    Returns
    -------
    list of matplotlib.artist.Artist
        Patches, lines, collections and texts whose ``gid`` is ``role``.

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> from corral.plot import plot_robots
    >>> ax = plot_robots([[0, 0], [1, 0], [0, 1]], 0.1, Figure().add_subplot())
    >>> len(artists(ax, "robot")), len(artists(ax, "gap"))
    (3, 3)
    """
    as_choice(role, "role", ROLES)
    return [a for a in ax.get_children() if a.get_gid() == role]


def save(ax, path, *, tight: bool = True) -> str:
    """Save the figure of ``ax`` to ``path`` (PNG, SVG, PDF...) and close it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    path : str or os.PathLike
        The format follows the extension.
    tight : bool
        Fit the saved area to what is drawn, so that it holds the legends
        beside the axes (this costs a drawing more).  False saves the
        figure at its size, for a figure laid out to hold everything (as
        :func:`corral.plot.draw_demo`'s is).

    Returns
    -------
    str
        ``path``.

    Examples
    --------
    >>> import os, tempfile
    >>> from corral.plot import plot_shape
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     out = os.path.join(folder, "square.png")
    ...     save(plot_shape([[0, 0], [1, 0], [1, 1], [0, 1]]), out) == out
    True
    """
    import matplotlib.pyplot as plt

    fig = ax.figure
    # zlib level 3 instead of 6: half the time to encode a PNG, a tenth bigger
    png = {"pil_kwargs": {"compress_level": 3}} if str(path).lower().endswith(".png") else {}
    fig.savefig(path, dpi=DPI, bbox_inches="tight" if tight else None, **png)
    plt.close(fig)
    return str(path)
