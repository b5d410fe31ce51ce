"""The summary picture of a batch study (:func:`corral.study.batch`)."""

from __future__ import annotations

from collections import Counter

import numpy as np

__all__ = ["plot_summary"]

# verifier verdicts, and rows with no verdict
_STATUS_COLORS = {"caged": "#2e7d32", "escapes": "#c62828", "unknown": "#f9a825",
                  None: "#546e7a"}


def _axes(ax):
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(9, 5), layout="constrained")
    return ax


def _ok(rows, task=None):
    return [r for r in rows if r.get("status") == "ok" and (task is None or r.get("task") == task)]


def plot_summary(rows, ax=None, *, task: str | None = None):
    """Draw the figures of a batch's rows on one axes.

    * ``formation``: robots needed per parameter group (one marker per row,
      its size the number of rows with that count, its colour the verifier's
      verdict when the rows carry one), the median as a bar;
    * ``subset``: the width of the convex subset found against the certified
      inradius ``R``, with the lines ``W = 2R`` and ``W = 3R`` (the optimum
      lies between them);
    * any other task: the wall time of each row per parameter group.

    Parameters
    ----------
    rows : iterable of dict
        Rows of :func:`corral.study.batch` or :func:`corral.study.read_results`.
    ax : matplotlib.axes.Axes, optional
    task : str, optional
        Which task's rows to draw (default: the task of most rows).

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> rows = [{"task": "formation", "status": "ok", "param.radius": 0.1, "result.n": n,
    ...          "seconds": 0.1} for n in (3, 4, 4)]
    >>> ax = plot_summary(rows, Figure().add_subplot())
    >>> ax.get_ylabel()
    'robots needed'
    """
    from ..study import group_label

    rows = list(rows)
    ax = _axes(ax)
    if task is None:
        counts = Counter(r.get("task") for r in rows)
        task = counts.most_common(1)[0][0] if counts else None
    ok = _ok(rows, task)
    failed = sum(1 for r in rows if r.get("task") == task and r.get("status") != "ok")
    title = f"{task}: {len(ok)} rows" + (f", {failed} failed" if failed else "")
    if task == "subset":
        _subset(ax, ok)
    else:
        groups: dict[str, list] = {}
        for r in ok:
            groups.setdefault(group_label(r), []).append(r)
        names = sorted(groups)
        if task == "formation":
            _formation(ax, names, groups)
        else:
            _seconds(ax, names, groups)
        # parameters shared by every group go to the title, the rest label the groups
        parts = [set(g.split()) for g in names]
        common = set.intersection(*parts) if len(parts) > 1 else set()
        labels = [" ".join(p for p in g.split() if p not in common) or g for g in names]
        ax.set_xticks(range(len(names)), labels, rotation=30, ha="right", fontsize=8)
        if common:
            title += " (" + ", ".join(sorted(common)) + ")"
    ax.set_title(title, fontsize=10)
    return ax


def _formation(ax, names, groups) -> None:
    shown = set()
    for x, g in enumerate(names):
        rs = groups[g]
        keyed = Counter((r.get("result.n"), r.get("result.verify.status")) for r in rs)
        for (n, status), c in sorted(keyed.items(), key=lambda kv: (kv[0][0], str(kv[0][1]))):
            label = None
            if status not in shown:
                label = f"verify: {status}" if status else "rows (not verified)"
                shown.add(status)
            offset = {"caged": -0.12, "escapes": 0.12, "unknown": 0.0, None: 0.0}.get(status, 0)
            ax.scatter([x + offset], [n], s=20 + 12 * c, alpha=0.8, label=label, zorder=3,
                       color=_STATUS_COLORS.get(status, "#546e7a"), gid="batch-row")
        med = float(np.median([r["result.n"] for r in rs]))
        ax.hlines(med, x - 0.3, x + 0.3, color="black", lw=2,
                  label="median" if x == 0 else None, gid="median")
    ax.set_ylabel("robots needed")
    ax.legend(fontsize=8, loc="upper left")


def _seconds(ax, names, groups) -> None:
    for x, g in enumerate(names):
        secs = [float(r.get("seconds") or 0.0) for r in groups[g]]
        ax.scatter(np.full(len(secs), x), secs, s=14, color="#1565c0", alpha=0.6,
                   label="rows" if x == 0 else None, gid="batch-row")
    ax.set_ylabel("wall time per row (s)")
    if names:
        ax.legend(fontsize=8, loc="upper left")


def _subset(ax, rows) -> None:
    R = np.array([r["result.inradius"] for r in rows if r.get("result.inradius") is not None])
    W = np.array([r["result.width"] for r in rows if r.get("result.inradius") is not None])
    ax.scatter(R, W, s=18, color="#1565c0", alpha=0.7, label="convex subset found", zorder=3,
               gid="batch-row")
    hi = float(R.max()) * 1.1 if len(R) else 1.0
    xs = np.array([0.0, hi])
    ax.plot(xs, 2 * xs, color="#2e7d32", ls="--", label="W = 2R (certified lower bound)",
            gid="bound-line")
    ax.plot(xs, 3 * xs, color="#c62828", ls="--", label="W = 3R (certified upper bound)",
            gid="bound-line")
    ax.set_xlabel("inradius R (certified lower value)")
    ax.set_ylabel("width W of the convex subset")
    ax.legend(fontsize=8, loc="upper left")
