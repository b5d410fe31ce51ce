"""Pictures and animations of corral's results (matplotlib, imported lazily).

One module per kind of result, every public name re-exported here:

* :mod:`corral.plot.shapes`: objects, robots and their gaps, the width
  (:func:`plot_shape`, :func:`plot_robots`, :func:`plot_width`);
* :mod:`corral.plot.capture`: a capture verdict (:func:`plot_capture`);
* :mod:`corral.plot.subsets`: a convex subset (:func:`plot_subset`);
* :mod:`corral.plot.formation`: formations and their capturing discs
  (:func:`plot_formation`, :func:`plot_discs`);
* :mod:`corral.plot.verify`: a verifier's verdict and its escape
  (:func:`plot_verdict`, :func:`animate_escape`);
* :mod:`corral.plot.transport`: a moving-cage plan (:func:`plot_plan`,
  :func:`animate_plan`);
* :mod:`corral.plot.simulate`: a simulated execution (:func:`plot_execution`,
  :func:`animate_execution`);
* :mod:`corral.plot.demo`: the demonstration's figure (:func:`draw_demo`);
* :mod:`corral.plot.study`: the summary of a batch study (:func:`plot_summary`);
* :mod:`corral.plot.figures`: the role of every drawn artist
  (:data:`ROLES`, :func:`artists`) and :func:`save`.

Conventions: every ``plot_*`` function takes ``ax=None`` (a new pyplot
figure's axes when missing) and returns the matplotlib Axes it drew on;
every ``animate_*`` function writes a GIF and returns its path.  Every
picture carries a legend for its colours and marks, one legend per axes
that the functions drawing on the same axes add to.  Every drawn artist
carries its role as its ``gid`` (see :func:`artists`).  Importing this
package does not import matplotlib, and nothing here changes the
matplotlib backend: pyplot chooses a headless one by itself when there is
no display.  Algorithms never import this package.

Examples
--------
>>> from matplotlib.figure import Figure
>>> import corral.plot
>>> ax = corral.plot.plot_capture([[0, 0], [1, 0], [1, 1], [0, 1]],
...                               [[-1, -1], [2, -1], [2, 2], [-1, 2]], 0.1,
...                               ax=Figure().add_subplot())
>>> ax.get_title().split(":")[0]
'not captured (gap-too-wide)'
"""

from .capture import plot_capture
from .demo import draw_demo
from .figures import ROLES, artists, save
from .formation import plot_discs, plot_formation
from .shapes import GAP_COLORS, TIGHT, plot_robots, plot_shape, plot_width
from .simulate import animate_execution, plot_execution
from .study import plot_summary
from .subsets import plot_subset
from .transport import animate_plan, plot_plan
from .verify import animate_escape, plot_verdict

__all__ = [
    "GAP_COLORS",
    "ROLES",
    "TIGHT",
    "animate_escape",
    "animate_execution",
    "animate_plan",
    "artists",
    "draw_demo",
    "plot_capture",
    "plot_discs",
    "plot_execution",
    "plot_formation",
    "plot_plan",
    "plot_robots",
    "plot_shape",
    "plot_subset",
    "plot_summary",
    "plot_verdict",
    "plot_width",
    "save",
]
