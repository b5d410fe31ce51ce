"""Batch studies: one pipeline step over many shapes and parameters.

:func:`batch` runs a task (a pipeline step by name, see :data:`TASKS`, or any
picklable callable) on every item of a collection and every combination of
a parameter grid, one *row* per (item, parameters), and writes the rows to a
file as they finish, so that an interrupted study resumes where it stopped.

Rows
    Every row holds ``key`` (a digest of the item's name and source, the task
    and the parameters: the same request, the same key, on every machine),
    ``index`` (its place in the expansion order), ``item``, ``task``,
    ``status`` (``"ok"`` or ``"failed"``), ``error`` and ``message`` (the
    exception's class and text of a failed row), ``seconds`` (wall time),
    ``version`` (corral's), one ``param.<name>`` column per parameter and the
    result's ``to_dict()`` flattened into ``result.<field>.<subfield>``
    columns (lists stay lists).  A failing row never stops the batch.

Items (:func:`load_items`)
    ``"examples"`` (the catalogue of :func:`corral.examples.catalogue`),
    ``"glyphs"`` or ``"glyphs:<font>"`` (the letters and digits of a DejaVu
    font that matplotlib ships), a folder (its shape files, sorted), a glob
    pattern, a JSONL or CSV manifest, one shape file, a dict of name to shape,
    or a list of any of these.  A manifest row names a file (``path``,
    relative to the manifest) or holds the geometry inline (``shape``: points,
    ``{"exterior", "holes"}``, WKT text, ``{"example": name}`` or
    ``{"glyph": char, "font": ..., "size": ...}``), optionally a ``name``, and
    any other key is a parameter of that row (it overrides the grid).  Shapes
    are read where the row runs: an unreadable shape is a failed row.

Parameters (``params``)
    A dict is a grid: a list or tuple value is an axis (``{"radius": [0.05,
    0.1], "strategy": ["fewest", "hull"]}`` gives four rows per item), except
    for the structured parameters :data:`STRUCTURED` (robots, poses,
    obstacles), which are one value each; a list of dicts is taken as the
    rows' parameters verbatim.

Files (``out``)
    ``.jsonl``: one row per line, appended as rows finish, rewritten in
    expansion order at the end.  ``.parquet``: rows go to a journal beside it
    (``<out>.partial.jsonl``) as they finish, and the Parquet file is written
    (atomically) at the end; list and dict values are stored as JSON text,
    decoded again by :func:`read_results`.  With ``resume=True`` the rows
    already in the file or its journal are kept and only the missing rows are
    computed; rows of other requests in the file are kept too.

Executors
    ``"inline"`` (this process; the default for batches of at most
    :data:`INLINE_ROWS` rows), ``"process"`` (a local pool of ``workers``
    processes, the default otherwise), ``"dask"`` (a Dask distributed cluster
    at ``scheduler``, or a local one when no address is given), a
    ``distributed.Client``, a scheduler address ``"tcp://host:port"``, or any
    :class:`concurrent.futures.Executor`.  Each row is computed by the same
    deterministic function wherever it runs, so the table is the same for
    every executor, up to the wall-time columns :data:`TIMING_COLUMNS`.

Examples
--------
>>> res = batch(["square", "l_shape"], "formation",
...             params={"radius": [0.05, 0.1]}, executor="inline")
>>> [(r["item"], r["param.radius"], r["result.n"]) for r in res]
[('square', 0.05, 4), ('square', 0.1, 4), ('l_shape', 0.05, 6), ('l_shape', 0.1, 6)]
>>> res.summary()["failed"]
0
"""

from __future__ import annotations

import concurrent.futures as cf
import csv
import glob as globlib
import hashlib
import itertools
import json
import math
import os
import queue
import statistics
import time
from collections import Counter
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ._checks import as_bool, as_int
from .errors import InvalidParameterError, InvalidShapeError, MissingDependencyError

__all__ = [
    "CHUNK_SECONDS",
    "EXECUTORS",
    "INLINE_ROWS",
    "MAX_CHUNK",
    "STRUCTURED",
    "TASKS",
    "TIMING_COLUMNS",
    "BatchResult",
    "Item",
    "batch",
    "expand",
    "group_label",
    "load_items",
    "read_results",
    "summarize",
    "write_results",
]

#: Executors known by name (an Executor or a ``distributed.Client`` works too).
EXECUTORS = ("inline", "process", "dask")
#: Batches of at most this many rows run in-process by default.
INLINE_ROWS = 4
#: Parameters whose list value is one value (points, poses, polygons), never a grid axis.
STRUCTURED = ("robots", "goal", "start", "obstacles")
#: Columns that measure time: they differ from run to run (everything else does not).
TIMING_COLUMNS = ("seconds", "result.elapsed", "result.wall_time", "result.planning_time",
                  "result.ompl_time", "result.verify.elapsed")
#: Rows shorter than this are grouped into executor tasks of about this many seconds.
CHUNK_SECONDS = 0.2
#: The most rows in one executor task.
MAX_CHUNK = 64
#: Characters of the ``"glyphs"`` collection: the letters and digits.
GLYPHS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"

_MANIFEST_SUFFIXES = (".jsonl", ".csv")
_OUT_SUFFIXES = (".jsonl", ".parquet")
_ROW_FIELDS = ("key", "index", "item", "task", "status", "error", "message", "seconds",
               "version")
_ITEM_FIELDS = ("name", "path", "shape", "reader")
# bulky per-step arrays left out of transport and simulate rows
_BULKY = {"transport": ("shape", "path", "segment_steps", "times", "disc_centers",
                        "disc_radii", "subset", "obstacles", "rattle"),
          "simulate": ("times", "poses", "robots", "robot_speeds", "touching",
                       "robot_impulses", "obstacle_contacts", "obstacle_impulses", "leads")}


# ----------------------------------------------------------------------------- tasks


def _robots_or_formation(shape, radius, robots, strategy="fewest", n=None, clearance=0.0):
    """``robots``, or the robots of the formation the parameters ask for (and it)."""
    from .formation import formation

    if robots is not None:
        return np.asarray(robots, dtype=float), None
    f = formation(shape, radius, strategy=strategy, n=n, clearance=clearance)
    return f.robots, f


def _task_width(shape):
    from .width import width

    return width(shape)


def _task_subset(shape, method="best", seed=0):
    from .subsets import convex_subset

    return convex_subset(shape, method=method, rng=seed)


def _task_check(shape, radius, robots, order="auto"):
    from .capture import check_capture

    return check_capture(shape, np.asarray(robots, dtype=float), radius, order=order)


def _task_formation(shape, radius, strategy="fewest", n=None, clearance=0.0, verify=False,
                    resolution=32, max_slices=6000):
    from .formation import formation
    from .verify import verify as verify_fn

    f = formation(shape, radius, strategy=strategy, n=n, clearance=clearance)
    out = f.to_dict()
    if as_bool(verify, "verify"):
        v = verify_fn(shape, f.robots, radius, resolution=resolution, max_slices=max_slices)
        out["verify"] = {k: x for k, x in v.to_dict().items() if k != "path"}
    return out


def _task_discs(shape, radius, robots=None, maximal=False, n=None, strategy=None, seed=0):
    from .discs import best_cage, capturing_discs

    if robots is None and strategy is None:
        return best_cage(shape, radius, n=n, maximal=maximal, rng=seed)
    P, _ = _robots_or_formation(shape, radius, robots, strategy or "fewest", n)
    return capturing_discs(shape, P, radius, maximal=maximal, rng=seed)


def _task_verify(shape, radius, robots=None, strategy="fewest", n=None, clearance=0.0,
                 resolution=32, max_slices=6000, seed=0):
    from .verify import verify

    P, f = _robots_or_formation(shape, radius, robots, strategy, n, clearance)
    out = verify(shape, P, radius, resolution=resolution, max_slices=max_slices,
                 rng=seed).to_dict()
    out["robots"] = np.asarray(P).tolist()
    if f is not None:
        out["formation"] = {"strategy": f.strategy, "n": f.n}
    return out


def _plan(shape, radius, goal, start=(0.0, 0.0, 0.0), n=None, obstacles=(), speed=1.0,
          max_iterations=1000, seed=0):
    from .transport import plan_transport

    obs = [np.asarray(o, dtype=float) for o in obstacles or ()]
    return plan_transport(shape, goal, radius, n=n, start=start, obstacles=obs, speed=speed,
                          max_iterations=max_iterations, rng=seed)


def _task_transport(shape, radius, goal, start=(0.0, 0.0, 0.0), n=None, obstacles=(),
                    speed=1.0, max_iterations=1000, seed=0):
    plan = _plan(shape, radius, goal, start, n, obstacles, speed, max_iterations, seed)
    out = plan.to_dict()
    out["validate"] = plan.validate().to_dict() if plan else None
    return out


def _task_simulate(shape, radius, goal, start=(0.0, 0.0, 0.0), n=None, obstacles=(),
                   speed=1.0, max_iterations=1000, seed=0, feedback=False, squeeze=None,
                   noise=0.0, disturbances=0.0):
    from .simulate import goal_squeeze, simulate

    plan = _plan(shape, radius, goal, start, n, obstacles, speed, max_iterations, seed)
    if not plan:
        return {"reason": "no-plan", "detail": f"no transport plan ({plan.reason})",
                "plan_reason": plan.reason}
    closing = as_bool(feedback, "feedback") if squeeze is None else as_bool(squeeze, "squeeze")
    finish = goal_squeeze(plan) if closing else None
    e = simulate(plan, rng=seed, feedback=feedback, finish=finish, sensing_noise=noise,
                 disturbances=disturbances)
    out = e.to_dict()
    out["lapse_count"] = len(e.lapses)
    return out


_TASKS: dict[str, tuple[Callable, tuple[str, ...]]] = {
    "width": (_task_width, ()),
    "subset": (_task_subset, ()),
    "check": (_task_check, ("radius", "robots")),
    "formation": (_task_formation, ("radius",)),
    "discs": (_task_discs, ("radius",)),
    "verify": (_task_verify, ("radius",)),
    "transport": (_task_transport, ("radius", "goal")),
    "simulate": (_task_simulate, ("radius", "goal")),
}
#: The pipeline steps :func:`batch` runs by name.
TASKS = tuple(_TASKS)


def _task_params(name: str) -> tuple[set, set]:
    """Required and allowed parameters of a named task."""
    import inspect

    fn, required = _TASKS[name]
    allowed = set(list(inspect.signature(fn).parameters)[1:])
    return set(required), allowed


def _task_name(task) -> str:
    if isinstance(task, str):
        return task
    mod, qual = getattr(task, "__module__", None), getattr(task, "__qualname__", None)
    return f"{mod}.{qual}" if mod and qual else type(task).__name__


# ----------------------------------------------------------------------------- items


@dataclass(frozen=True)
class Item:
    """One object of a batch.

    Attributes
    ----------
    name : str
        Unique within the batch; the ``item`` column.
    source : object
        A file path (str), inline geometry (points, a shape dict, WKT text,
        ``{"example": name}``, ``{"glyph": char, ...}``) or a
        :class:`~corral.shapes.Shape`; read where the row runs.
    params : dict
        Parameters of this item's rows (they override the grid).
    reader : dict
        Options of :func:`corral.read_shape` for a file.
    """

    name: str
    source: object
    params: Mapping = field(default_factory=dict)
    reader: Mapping = field(default_factory=dict)

    def identity(self) -> object:
        """What the row key says about the source (JSON-able)."""
        from .shapes import Shape

        if isinstance(self.source, Shape):
            return {"digest": self.source.digest}
        if isinstance(self.source, np.ndarray):
            return {"points": self.source.tolist()}
        return _plain(self.source)


def _plain(value):
    """``value`` as plain JSON data (numpy values to Python, tuples to lists)."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    return value


def _catalogue_items() -> list[Item]:
    from .examples import catalogue

    return [Item(name, {"example": name}) for name in catalogue()]


def _glyph_items(font: str) -> list[Item]:
    return [Item(f"glyph {c}" if font == "DejaVu Sans" else f"glyph {c} ({font})",
                 {"glyph": c, "font": font}) for c in GLYPHS]


def _file_items(paths: Iterable[Path]) -> list[Item]:
    from .readers import SHAPE_SUFFIXES

    files = sorted(p for p in paths if p.is_file() and p.suffix.lower() in SHAPE_SUFFIXES)
    return [Item(str(p), str(p)) for p in files]


def _cell(text: str):
    """A CSV cell: JSON when it parses (numbers, lists, true/false), else the text."""
    try:
        return json.loads(text)
    except ValueError:
        return text


def _manifest_rows(path: Path) -> list[dict]:
    where = f"items: manifest {str(path)!r}"
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise InvalidParameterError(f"{where} cannot be read: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise InvalidParameterError(f"{where} is not UTF-8 text") from None
    if path.suffix.lower() == ".csv":
        reader = csv.DictReader(text.splitlines())
        if reader.fieldnames is None:
            raise InvalidParameterError(f"{where} is empty (expected a header row)")
        return [{k: _cell(v) for k, v in row.items() if k and v not in (None, "")}
                for row in reader]
    rows = []
    for i, line in enumerate(text.splitlines(), 1):
        if not line.strip():
            continue
        try:
            row = json.loads(line)
        except ValueError as exc:
            raise InvalidParameterError(f"{where}, line {i}: not JSON ({exc})") from None
        if not isinstance(row, dict):
            raise InvalidParameterError(
                f"{where}, line {i}: expected an object with 'path' or 'shape', got "
                f"{type(row).__name__}")
        rows.append(row)
    return rows


def _row_item(row: Mapping, where: str, base: Path | None, k: int) -> Item:
    if ("path" in row) == ("shape" in row):
        raise InvalidParameterError(f"{where}: each row needs exactly one of 'path' or "
                                    f"'shape', row {k} has keys {sorted(row)}")
    reader = row.get("reader") or {}
    if not isinstance(reader, Mapping):
        raise InvalidParameterError(f"{where}: row {k}: 'reader' must be an object of "
                                    "read_shape options")
    params = {key: v for key, v in row.items() if key not in _ITEM_FIELDS}
    if "path" in row:
        p = Path(str(row["path"]))
        if base is not None and not p.is_absolute():
            p = base / p
        return Item(str(row.get("name", p)), str(p), params, dict(reader))
    return Item(str(row.get("name", f"row {k}")), row["shape"], params, dict(reader))


def _items_from_str(text: str) -> list[Item]:
    from .readers import SHAPE_SUFFIXES

    if text in ("examples", "catalogue"):
        return _catalogue_items()
    if text == "glyphs" or text.startswith("glyphs:"):
        return _glyph_items(text.partition(":")[2] or "DejaVu Sans")
    p = Path(text)
    if p.is_dir():
        return _file_items(p.rglob("*"))
    if p.is_file():
        suffix = p.suffix.lower()
        if suffix in _MANIFEST_SUFFIXES:
            rows = _manifest_rows(p)
            where = f"items: manifest {text!r}"
            return [_row_item(row, where, p.parent, k) for k, row in enumerate(rows)]
        if suffix in SHAPE_SUFFIXES:
            return [Item(text, text)]
        raise InvalidParameterError(
            f"items: {text!r} is neither a manifest ({', '.join(_MANIFEST_SUFFIXES)}) nor a "
            f"shape file ({', '.join(SHAPE_SUFFIXES)})")
    if any(c in text for c in "*?["):
        return _file_items(Path(m) for m in globlib.glob(text, recursive=True))
    raise InvalidParameterError(
        f"items: {text!r} is not 'examples', 'glyphs', a folder, a manifest, a shape file or "
        "a glob pattern that exists")


def load_items(items) -> tuple[Item, ...]:
    """The items of a batch, in order, with unique names.

    Parameters
    ----------
    items
        See the module notes: a name (``"examples"``, ``"glyphs"``), a folder,
        a glob, a manifest, a shape file, a dict of name to shape, a list of
        these, of :class:`Item` or of manifest-like dicts.

    Returns
    -------
    tuple of Item

    Raises
    ------
    InvalidParameterError
        Nothing found, an unknown source, a malformed manifest or a name that
        appears twice.

    Examples
    --------
    >>> [it.name for it in load_items("examples")][:3]
    ['square', 'rectangle', 'triangle']
    >>> load_items({"tri": [[0, 0], [1, 0], [0, 1]]})[0].source
    [[0, 0], [1, 0], [0, 1]]
    """
    from .shapes import Shape

    if isinstance(items, (str, os.PathLike)):
        out = _items_from_str(os.fspath(items))
    elif isinstance(items, Mapping):
        out = [it if isinstance(it, Item) else Item(str(name), it) for name, it in items.items()]
    elif isinstance(items, Iterable):
        out = []
        for k, it in enumerate(items):
            if isinstance(it, Item):
                out.append(it)
            elif isinstance(it, Shape):
                out.append(Item(f"shape {k}", it))
            elif isinstance(it, (str, os.PathLike)):
                text = os.fspath(it)
                cat = _catalogue_names()
                out.extend([Item(text, {"example": text})] if text in cat
                           else _items_from_str(text))
            elif isinstance(it, tuple) and len(it) == 2 and isinstance(it[0], str):
                out.append(Item(it[0], it[1]))
            elif isinstance(it, Mapping):
                out.append(_row_item(it, "items", None, k))
            else:
                raise InvalidParameterError(
                    f"items: element {k} is a {type(it).__name__}; expected a shape, a path, "
                    "a (name, shape) pair or a manifest row")
    else:
        raise InvalidParameterError(
            f"items must be a name, a path, a dict or a list, got {type(items).__name__}")
    if not out:
        raise InvalidParameterError(f"items: no shapes found in {items!r}")
    seen = Counter(it.name for it in out)
    twice = sorted(n for n, c in seen.items() if c > 1)
    if twice:
        raise InvalidParameterError(f"items: names must be unique, {twice[:3]} appear twice")
    return tuple(out)


def _catalogue_names() -> tuple[str, ...]:
    from .examples import catalogue

    return tuple(catalogue())


def _load(source, reader: Mapping, name: str):
    """The shape of an item (in the worker)."""
    from .shapes import Shape, as_shape

    if isinstance(source, Shape):
        return source
    if isinstance(source, Mapping) and "example" in source:
        from .examples import catalogue

        cat = catalogue()
        if source["example"] not in cat:
            raise InvalidShapeError(f"{name}: no example {source['example']!r} (known: "
                                    f"{', '.join(cat)})")
        return cat[source["example"]]
    if isinstance(source, Mapping) and "glyph" in source:
        from .examples import glyph

        extra = {k: v for k, v in source.items() if k != "glyph"}
        return glyph(source["glyph"], **extra)
    if isinstance(source, str):
        head = source.lstrip()[:12].upper()
        if head.startswith(("POLYGON", "MULTIPOLYGON")):
            import shapely

            try:
                geom = shapely.from_wkt(source)
            except Exception as exc:  # noqa: BLE001 - GEOS parse errors
                raise InvalidShapeError(f"{name}: bad WKT: {exc}") from None
            return as_shape(geom, name=name)
        from .readers import read_shape

        return read_shape(source, **dict(reader))
    return as_shape(source, name=name)


# ----------------------------------------------------------------------------- rows


@dataclass(frozen=True)
class _Job:
    index: int
    key: str
    item: Item
    task: object
    params: dict


def row_key(item: Item, task_name: str, params: Mapping) -> str:
    """The deterministic key of a row: a digest of item, source, task and parameters.

    >>> it = Item("tri", [[0, 0], [1, 0], [0, 1]])
    >>> row_key(it, "width", {}) == row_key(it, "width", {})
    True
    >>> row_key(it, "width", {}) == row_key(it, "formation", {"radius": 0.1})
    False
    """
    text = json.dumps({"item": item.name, "source": item.identity(), "reader": _plain(item.reader),
                       "task": task_name, "params": _plain(dict(params))},
                      sort_keys=True, allow_nan=True)
    return hashlib.blake2b(text.encode(), digest_size=12).hexdigest()


def _grid(params) -> list[dict]:
    if params is None:
        return [{}]
    if isinstance(params, Mapping):
        keys = [str(k) for k in params]
        axes = []
        for k, v in params.items():
            if k in STRUCTURED or not isinstance(v, (list, tuple)):
                axes.append([v])
            elif len(v) == 0:
                raise InvalidParameterError(f"params: the grid axis {k!r} is empty")
            else:
                axes.append(list(v))
        return [dict(zip(keys, combo)) for combo in itertools.product(*axes)]
    if isinstance(params, Iterable) and not isinstance(params, (str, bytes)):
        rows = list(params)
        if not rows or not all(isinstance(r, Mapping) for r in rows):
            raise InvalidParameterError("params must be a dict (a grid) or a non-empty list "
                                        "of dicts (one per row)")
        return [dict(r) for r in rows]
    raise InvalidParameterError(
        f"params must be a dict (a grid) or a list of dicts, got {type(params).__name__}")


def expand(items, task, params=None) -> list[_Job]:
    """The rows of a batch, in expansion order: items, then the grid.

    A named task's parameters are checked here, before any work: a missing
    required parameter or an unknown one is an error naming it.

    >>> jobs = expand("examples", "formation", {"radius": [0.05, 0.1]})
    >>> len(jobs), jobs[1].item.name, jobs[1].params
    (42, 'square', {'radius': 0.1})
    """
    its = load_items(items)
    name = _check_task(task)
    grid = _grid(params)
    jobs = []
    for it in its:
        for g in grid:
            p = {**g, **{k: v for k, v in it.params.items()}}
            if isinstance(task, str):
                _check_params(task, p, it.name)
            p = _plain(p)
            jobs.append(_Job(len(jobs), row_key(it, name, p), it, task, p))
    return jobs


def _check_task(task) -> str:
    if isinstance(task, str):
        if task not in _TASKS:
            raise InvalidParameterError(f"task must be one of {', '.join(TASKS)} or a "
                                        f"callable, got {task!r}")
        return task
    if not callable(task):
        raise InvalidParameterError(f"task must be a name or a callable, got "
                                    f"{type(task).__name__}")
    return _task_name(task)


def _check_params(task: str, p: Mapping, where: str) -> None:
    required, allowed = _task_params(task)
    unknown = sorted(set(p) - allowed)
    if unknown:
        raise InvalidParameterError(
            f"params: task {task!r} does not take {unknown} (item {where!r}); it takes "
            f"{sorted(allowed) or 'no parameters'}")
    missing = sorted(required - {k for k, v in p.items() if v is not None})
    if missing:
        raise InvalidParameterError(
            f"params: task {task!r} needs {missing} (item {where!r}): give it in the grid or "
            "in the manifest")


def _flatten(d: Mapping, prefix: str, out: dict) -> dict:
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, Mapping) and v:
            _flatten(v, name + ".", out)
        else:
            out[name] = _plain(v) if not isinstance(v, Mapping) else None
    return out


def _as_dict(result) -> dict:
    if isinstance(result, Mapping):
        return dict(result)
    to_dict = getattr(result, "to_dict", None)
    if callable(to_dict):
        return to_dict()
    return {"value": _plain(result)}


def _run(job: _Job) -> dict:
    """Compute one row (in the worker): never raises for a failing task."""
    from . import __version__

    t0 = time.perf_counter()
    name = _task_name(job.task)
    row = {"key": job.key, "index": job.index, "item": job.item.name, "task": name,
           "status": "ok", "error": None, "message": None, "seconds": 0.0,
           "version": __version__}
    row.update({f"param.{k}": v for k, v in job.params.items()})
    try:
        shape = _load(job.item.source, job.item.reader, job.item.name)
        fn = _TASKS[job.task][0] if isinstance(job.task, str) else job.task
        d = _as_dict(fn(shape, **job.params))
        for k in _BULKY.get(name, ()):
            d.pop(k, None)
        _flatten(d, "result.", row)
    except Exception as exc:  # noqa: BLE001 - a failing row is recorded, the batch goes on
        row.update(status="failed", error=type(exc).__name__, message=str(exc))
    row["seconds"] = time.perf_counter() - t0
    return row


def _run_chunk(chunk: list[_Job]) -> list[dict]:
    """Compute the rows of a chunk, in order (one executor task)."""
    return [_run(job) for job in chunk]


class _Chunker:
    """How many rows go into one executor task.

    Rows start one per task; once a few have finished, short rows are grouped
    so that a task lasts about :data:`CHUNK_SECONDS` (the executor's cost per
    task, a few milliseconds on a Dask cluster, is then shared by the rows of
    a chunk).  Long rows stay one per task, so that the workers share them
    evenly.  Chunks change where rows run, never what they give.
    """

    def __init__(self, width: int):
        self.window = max(2 * width, 4)  # tasks in flight
        self.seconds: list[float] = []

    def record(self, row: dict) -> None:
        self.seconds.append(float(row.get("seconds") or 0.0))

    def size(self) -> int:
        if len(self.seconds) < self.window:
            return 1
        typical = statistics.median(self.seconds[-64:])
        return int(min(MAX_CHUNK, max(1, CHUNK_SECONDS // max(typical, 1e-6))))

    def take(self, waiting) -> list:
        return list(itertools.islice(waiting, self.size()))


def _lost(job: _Job, exc: BaseException) -> dict:
    """The row of a job whose worker failed (died, lost, cancelled)."""
    from . import __version__

    row = {"key": job.key, "index": job.index, "item": job.item.name,
           "task": _task_name(job.task), "status": "failed", "error": type(exc).__name__,
           "message": str(exc) or f"the worker running this row failed ({type(exc).__name__})",
           "seconds": 0.0, "version": __version__}
    row.update({f"param.{k}": v for k, v in job.params.items()})
    return row


# ----------------------------------------------------------------------------- files


def _journal(out: Path) -> Path:
    return out.with_name(out.name + ".partial.jsonl")


def _read_jsonl(path: Path) -> list[dict]:
    rows = []
    if not path.exists():
        return rows
    with path.open(encoding="utf-8") as fh:
        for line in fh:
            try:
                row = json.loads(line)
            except ValueError:  # a line cut by an interruption
                continue
            if isinstance(row, dict) and "key" in row:
                rows.append(row)
    return rows


def _encode(value):
    return json.dumps(value) if isinstance(value, (list, dict)) else value


def read_results(path) -> list[dict]:
    """The rows of a results file (``.jsonl`` or ``.parquet``), with its journal.

    List and dict cells of a Parquet file come back decoded from their JSON
    text; a column a row did not have comes back as None (Parquet) or absent
    (JSONL).  Rows are in the file's order.

    Raises
    ------
    InvalidParameterError
        Not a ``.jsonl`` or ``.parquet`` file.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in _OUT_SUFFIXES:
        raise InvalidParameterError(f"path must end in .jsonl or .parquet, got {str(p)!r}")
    if suffix == ".jsonl":
        rows = _read_jsonl(p)
    else:
        rows = _read_parquet(p) if p.exists() else []
        rows += _read_jsonl(_journal(p))
    seen, out = set(), []
    for row in rows:  # a row in the file and in the journal counts once
        if row["key"] not in seen:
            seen.add(row["key"])
            out.append(row)
    return out


def _pyarrow():
    try:
        import pyarrow
        import pyarrow.parquet
    except ImportError:
        raise MissingDependencyError(
            "Parquet files need pyarrow: pip install 'corral[batch]' (or write .jsonl)") from None
    return pyarrow


def _read_parquet(path: Path) -> list[dict]:
    pa = _pyarrow()
    try:
        table = pa.parquet.read_table(path)
    except (OSError, pa.ArrowException) as exc:
        raise InvalidParameterError(
            f"{str(path)!r} is not a readable Parquet file: {exc}") from None
    meta = table.schema.metadata or {}
    encoded = set(json.loads(meta.get(b"corral.json_columns", b"[]")))
    rows = table.to_pylist()
    for row in rows:
        for k in encoded:
            if isinstance(row.get(k), str):
                row[k] = json.loads(row[k])
    return rows


def _column_values(rows: list[dict], name: str) -> tuple[list, bool]:
    """One column's values and whether they were JSON-encoded (mixed or nested)."""
    values = [row.get(name) for row in rows]
    kinds = {_kind(v) for v in values if v is not None}
    if kinds <= {"int"} or kinds <= {"bool"} or kinds <= {"str"}:
        return values, False
    if kinds <= {"int", "float"}:
        return [None if v is None else float(v) for v in values], False
    return [None if v is None else json.dumps(v) for v in values], True


def _kind(v) -> str:
    if isinstance(v, bool):
        return "bool"
    if isinstance(v, int):
        return "int"
    if isinstance(v, float):
        return "float"
    if isinstance(v, str):
        return "str"
    return "json"


def write_results(rows, path) -> Path:
    """Write rows to ``path`` (``.jsonl`` or ``.parquet``) atomically; returns the path.

    Columns are the union of the rows' keys, the row fields first.  In
    Parquet, a column of lists, dicts or mixed types is stored as JSON text
    and named in the file's metadata (``corral.json_columns``), so that
    :func:`read_results` gives the values back.
    """
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in _OUT_SUFFIXES:
        raise InvalidParameterError(f"out must end in .jsonl or .parquet, got {str(p)!r}")
    rows = list(rows)
    tmp = p.with_name(p.name + ".tmp")
    if suffix == ".jsonl":
        with tmp.open("w", encoding="utf-8") as fh:
            for row in rows:
                fh.write(json.dumps(row) + "\n")
    else:
        pa = _pyarrow()
        names = list(_ROW_FIELDS)
        for row in rows:
            names.extend(k for k in row if k not in names)
        columns, encoded = {}, []
        for name in names:
            values, was_encoded = _column_values(rows, name)
            columns[name] = values
            if was_encoded:
                encoded.append(name)
        table = pa.table(columns).replace_schema_metadata(
            {"corral.json_columns": json.dumps(encoded)})
        pa.parquet.write_table(table, tmp)
    os.replace(tmp, p)
    return p


# ----------------------------------------------------------------------------- executors


def _workers(workers) -> int:
    if workers is None:
        try:
            return max(1, len(os.sched_getaffinity(0)))
        except AttributeError:  # pragma: no cover - not on Linux
            return max(1, os.cpu_count() or 1)
    return as_int(workers, "workers", low=1)


class _Pool:
    """One interface over the executors: ``submit(job)``, ``wait()`` -> finished pairs."""

    def __init__(self, executor, workers: int, scheduler, n_rows: int):
        self.kind, self.owned, self.client, self.cluster = "inline", False, None, None
        if executor is None:
            executor = "inline" if n_rows <= INLINE_ROWS or workers == 1 else "process"
        if isinstance(executor, str) and executor.startswith(("tcp://", "tls://", "inproc://")):
            executor, scheduler = "dask", executor
        if isinstance(executor, str):
            if executor not in EXECUTORS:
                raise InvalidParameterError(f"executor must be one of {', '.join(EXECUTORS)}, "
                                            f"an Executor or a distributed.Client, got "
                                            f"{executor!r}")
            if executor == "process":
                import multiprocessing

                # fork where there is one: workers start at once, with this
                # process's caches, and a script without a main guard works
                method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
                self.kind, self.owned = "futures", True
                self.ex = cf.ProcessPoolExecutor(
                    max_workers=workers, mp_context=multiprocessing.get_context(method),
                    initializer=_quiet_worker)
            elif executor == "dask":
                self._dask(scheduler, workers)
            self.width = workers
        elif _is_client(executor):
            self.kind, self.client = "dask", executor
            self.width = max(1, sum(executor.nthreads().values()))
        elif isinstance(executor, cf.Executor):
            self.kind, self.ex = "futures", executor
            self.width = workers
        else:
            raise InvalidParameterError(
                f"executor must be one of {', '.join(EXECUTORS)}, an Executor or a "
                f"distributed.Client, got {type(executor).__name__}")
        self.pending: dict = {}
        self.ready: list = []  # rows finished at submission (inline, or a refused submit)
        self.finished: queue.SimpleQueue = queue.SimpleQueue()  # futures, as they finish

    def _dask(self, scheduler, workers: int) -> None:
        try:
            import distributed
        except ImportError:
            raise MissingDependencyError(
                "executor='dask' needs dask.distributed: pip install 'corral[batch]'") from None
        self.kind, self.owned = "dask", True
        if _is_client(scheduler):
            self.client, self.owned = scheduler, False
        elif scheduler is None:
            self.cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                                    processes=True, dashboard_address=None)
            self.client = distributed.Client(self.cluster)
        elif isinstance(scheduler, str):
            try:
                self.client = distributed.Client(scheduler, timeout="10s")
            except OSError as exc:
                raise InvalidParameterError(f"scheduler: cannot reach the Dask scheduler at "
                                            f"{scheduler!r} ({exc})") from None
        else:
            raise InvalidParameterError(f"scheduler must be an address 'tcp://host:port' or a "
                                        f"distributed.Client, got {type(scheduler).__name__}")

    @property
    def busy(self) -> bool:
        return bool(self.pending or self.ready)

    def submit(self, chunk: list[_Job]) -> None:
        """Start the rows of ``chunk`` (one task on the executor)."""
        if self.kind == "inline":
            self.ready.extend((job, _run(job)) for job in chunk)
            return
        try:
            if self.kind == "futures":
                fut = self.ex.submit(_run_chunk, chunk)
            else:
                fut = self.client.submit(_run_chunk, chunk, key=f"corral-rows-{chunk[0].key}"
                                         f"-{len(chunk)}", pure=False)
        except Exception as exc:  # noqa: BLE001 - a broken pool fails the rows, not the batch
            self.ready.extend((job, _lost(job, exc)) for job in chunk)
            return
        self.pending[fut] = chunk
        fut.add_done_callback(self.finished.put)

    def wait(self) -> list[tuple[_Job, dict]]:
        """Rows finished since the last call (at least one while any is pending)."""
        if self.ready:
            done, self.ready = self.ready, []
            return done
        finished = [self._next()]
        while not self.finished.empty():
            finished.append(self.finished.get())
        out = []
        for fut in finished:
            chunk = self.pending.pop(fut)
            try:
                out.extend(zip(chunk, fut.result()))
            except Exception as exc:  # noqa: BLE001 - a lost worker fails its rows only
                out.extend((job, _lost(job, exc)) for job in chunk)
        out.sort(key=lambda pair: pair[0].index)
        return out

    def _next(self):
        """The next finished future (waits in short slices, so that Ctrl-C gets through)."""
        while True:
            try:
                return self.finished.get(timeout=0.2)
            except queue.Empty:
                continue

    def close(self, cancel: bool = False) -> None:
        if self.kind == "futures" and cancel:
            for fut in self.pending:
                fut.cancel()
        if self.kind == "dask" and cancel and self.pending:
            self.client.cancel(list(self.pending))
        if self.owned:
            if self.kind == "futures":
                if cancel:  # interrupted: stop the rows running now (they are not recorded)
                    for proc in list(getattr(self.ex, "_processes", {}).values()):
                        proc.terminate()
                self.ex.shutdown(wait=not cancel, cancel_futures=cancel)
            else:
                self.client.close()
                if self.cluster is not None:
                    self.cluster.close()


def _quiet_worker() -> None:
    """Pool workers leave Ctrl-C to the batch (which stops them), printing nothing."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _is_client(obj) -> bool:
    return type(obj).__name__ == "Client" and hasattr(obj, "submit") and hasattr(obj, "nthreads")


# ----------------------------------------------------------------------------- batch


@dataclass(frozen=True)
class BatchResult:
    """The rows of one batch, in expansion order; iterate for the rows.

    Attributes
    ----------
    task : str
        The task's name.
    rows : tuple of dict
        One per (item, parameters), in expansion order (see the module notes
        for the columns).
    computed : int
        Rows computed by this call.
    reused : int
        Rows taken from ``out`` (a resumed batch).
    out : str or None
        The results file.
    """

    task: str
    rows: tuple = field(repr=False)
    computed: int = 0
    reused: int = 0
    out: str | None = None

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self):
        return iter(self.rows)

    @property
    def failures(self) -> tuple:
        """The failed rows."""
        return tuple(r for r in self.rows if r["status"] != "ok")

    def column(self, name: str) -> list:
        """The values of one column, None where a row lacks it."""
        return [r.get(name) for r in self.rows]

    def summary(self) -> dict:
        """:func:`summarize` of the rows."""
        return summarize(self.rows)

    def to_dict(self) -> dict:
        """Plain-JSON form: the fields and the summary."""
        return {"task": self.task, "out": self.out, "computed": self.computed,
                "reused": self.reused, "summary": self.summary(), "rows": list(self.rows)}


def batch(items, task, *, params=None, executor=None, out=None, resume: bool = True,
          retry_failed: bool = False, workers: int | None = None, scheduler=None,
          progress=None) -> BatchResult:
    """Run ``task`` on every item and every parameter combination; one row each.

    Parameters
    ----------
    items
        The objects (see :func:`load_items`).
    task : str or callable
        One of :data:`TASKS`, or a picklable ``task(shape, **params)`` that
        returns a result with ``to_dict()``, a dict or a plain value.
    params : dict or list of dict, optional
        The parameter grid (list values are axes) or the rows' parameters.
    executor : str, Executor or distributed.Client, optional
        Where rows run (see the module notes); default in-process for at most
        :data:`INLINE_ROWS` rows, else a pool of ``workers`` processes.
    out : str or Path, optional
        ``.jsonl`` or ``.parquet`` results file, written as rows finish.
    resume : bool
        Keep the rows already in ``out`` and compute only the missing ones
        (False: start the file afresh).
    retry_failed : bool
        With ``resume``, compute again the rows that failed before.
    workers : int, optional
        Processes of the local pool (or of a local Dask cluster); default the
        cores this process may use.
    scheduler : str or distributed.Client, optional
        With ``executor="dask"``: the scheduler's address; none starts a
        local cluster for the batch.
    progress : callable, optional
        Called as ``progress(done, total, item)`` after each row.

    Returns
    -------
    BatchResult

    Raises
    ------
    InvalidParameterError
        Bad items, task, parameters, executor or output path (before any row
        runs).
    """
    jobs = expand(items, task, params)
    name = _task_name(task)
    resume, retry_failed = as_bool(resume, "resume"), as_bool(retry_failed, "retry_failed")
    n_workers = _workers(workers)
    path = None if out is None else Path(out)
    if path is not None:
        if path.suffix.lower() not in _OUT_SUFFIXES:
            raise InvalidParameterError(f"out must end in .jsonl or .parquet, got {str(path)!r}")
        if not path.parent.is_dir():
            raise InvalidParameterError(f"out: folder {str(path.parent)!r} does not exist")
        if path.suffix.lower() == ".parquet":
            _pyarrow()
    previous = read_results(path) if path is not None and resume else []
    wanted = {j.key for j in jobs}
    done: dict[str, dict] = {}
    for row in previous:
        if row["key"] in wanted and not (retry_failed and row.get("status") != "ok"):
            done[row["key"]] = row
    others = [row for row in previous if row["key"] not in wanted]
    todo = [j for j in jobs if j.key not in done]
    reused = len(done)
    journal = _start_journal(path, previous, resume)
    total = len(jobs)
    if progress is not None:
        progress(reused, total, "resumed" if reused else "starting")
    pool = _Pool(executor, n_workers, scheduler, len(todo))
    waiting = iter(todo)
    chunker = _Chunker(pool.width)
    cancel = True
    try:
        for _ in range(chunker.window):
            chunk = chunker.take(waiting)
            if chunk:
                pool.submit(chunk)
        while pool.busy:
            for job, row in pool.wait():
                row = {**row, "index": job.index}
                done[job.key] = row
                chunker.record(row)
                if journal is not None:
                    journal.write(json.dumps(row) + "\n")
                    journal.flush()
                if progress is not None:
                    progress(len(done), total, job.item.name)
            while len(pool.pending) < chunker.window:
                chunk = chunker.take(waiting)
                if not chunk:
                    break
                pool.submit(chunk)
        cancel = False
    finally:
        pool.close(cancel=cancel)
        if journal is not None:
            journal.close()
    rows = tuple(done[j.key] for j in jobs)
    if path is not None:
        write_results([*rows, *others], path)
        if path.suffix.lower() == ".parquet":
            _journal(path).unlink(missing_ok=True)
    return BatchResult(name, rows, computed=len(todo), reused=reused,
                       out=None if path is None else str(path))


def _start_journal(path: Path | None, previous: list[dict], resume: bool):
    """The file rows are appended to as they finish (None without ``out``)."""
    if path is None:
        return None
    if path.suffix.lower() == ".jsonl":
        if not resume or not path.exists():
            path.write_text("", encoding="utf-8")
        else:
            _repair_tail(path)
        return path.open("a", encoding="utf-8")
    journal = _journal(path)
    if not resume:
        journal.unlink(missing_ok=True)
        path.unlink(missing_ok=True)
    elif journal.exists():
        _repair_tail(journal)
    return journal.open("a", encoding="utf-8")


def _repair_tail(path: Path) -> None:
    """End the file with a newline (an interrupted write may have cut a line)."""
    with path.open("rb+") as fh:
        fh.seek(0, os.SEEK_END)
        if fh.tell() == 0:
            return
        fh.seek(-1, os.SEEK_END)
        if fh.read(1) != b"\n":
            fh.write(b"\n")


# ----------------------------------------------------------------------------- summary


def group_label(row: Mapping) -> str:
    """The row's scalar parameters as ``"radius=0.05 strategy=fewest"`` (its group).

    >>> group_label({"param.radius": 0.05, "param.strategy": "fewest", "param.robots": [[0, 0]]})
    'radius=0.05 strategy=fewest'
    """
    parts = []
    for k, v in row.items():
        if k.startswith("param.") and k[6:] not in STRUCTURED and not isinstance(v, (list, dict)):
            parts.append(f"{k[6:]}={_short(v)}")
    return " ".join(sorted(parts)) or "all"


def _short(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def _stats(values) -> dict | None:
    vals = [float(v) for v in values
            if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)]
    if not vals:
        return None
    return {"count": len(vals), "min": min(vals), "median": statistics.median(vals),
            "max": max(vals)}


def _figures(task: str, rows: list[dict]) -> dict:
    """Per-task figures of the successful rows, by parameter group."""
    groups: dict[str, list[dict]] = {}
    for r in rows:
        groups.setdefault(group_label(r), []).append(r)
    out = {}
    for g, rs in groups.items():
        fig: dict = {"rows": len(rs)}
        col = lambda k, rs=rs: [r.get(k) for r in rs]  # noqa: E731
        if task == "formation":
            fig["robots"] = dict(sorted(Counter(col("result.n")).items()))
            fig["robots_stats"] = _stats(col("result.n"))
            if any(r.get("result.verify.status") for r in rs):
                fig["verify"] = dict(sorted(Counter(col("result.verify.status")).items()))
                caged = [r["result.n"] for r in rs if r.get("result.verify.status") == "caged"]
                fig["robots_verified"] = dict(sorted(Counter(caged).items()))
        elif task == "subset":
            fig["width"] = _stats(col("result.width"))
            fig["width_over_2R"] = _stats(
                [r["result.width"] / r["result.bounds"][0] for r in rs
                 if r.get("result.bounds") and r["result.bounds"][0] > 0])
            fig["width_over_3R"] = _stats(
                [r["result.width"] / r["result.bounds"][1] for r in rs
                 if r.get("result.bounds") and r["result.bounds"][1] > 0])
        elif task == "width":
            fig["width"] = _stats(col("result.value"))
        elif task == "check":
            fig["captured"] = dict(Counter(bool(v) for v in col("result.captured")))
            fig["reasons"] = dict(sorted(Counter(col("result.reason")).items()))
        elif task == "verify":
            fig["status"] = dict(sorted(Counter(col("result.status")).items()))
        elif task == "discs":
            fig["min_radius"] = _stats(col("result.min_radius"))
        elif task == "transport":
            fig["success"] = dict(Counter(bool(v) for v in col("result.success")))
            fig["reasons"] = dict(sorted(Counter(col("result.reason")).items()))
        elif task == "simulate":
            fig["outcome"] = dict(sorted(Counter(col("result.reason")).items()))
        fig["seconds"] = _stats(col("seconds"))
        out[g] = fig
    return out


def summarize(rows) -> dict:
    """Counts, failures by reason and per-task figures of a batch's rows.

    Returns
    -------
    dict
        ``rows``, ``ok``, ``failed``; ``failures``: error class to count;
        ``failure_examples``: error class to the first message;
        ``seconds``: total, median and max of the wall times; ``tasks``:
        per task, per parameter group (``"radius=0.05 strategy=fewest"``),
        its figures (formation: robots needed as a histogram, and the
        verifier's verdicts with ``verify``; subset: the width and its ratio
        to 2R and 3R; verify: the verdicts; check: captured counts; discs:
        the smallest disc radius; transport: successes; simulate: outcomes).

    Examples
    --------
    >>> rows = [{"task": "formation", "status": "ok", "seconds": 0.1, "param.radius": 0.1,
    ...          "result.n": 4}, {"task": "formation", "status": "failed", "seconds": 0.0,
    ...          "param.radius": 0.1, "error": "InfeasibleError", "message": "too few"}]
    >>> s = summarize(rows)
    >>> s["failed"], s["failures"], s["tasks"]["formation"]["radius=0.1"]["robots"]
    (1, {'InfeasibleError': 1}, {4: 1})
    """
    rows = list(rows)
    ok = [r for r in rows if r.get("status") == "ok"]
    bad = [r for r in rows if r.get("status") != "ok"]
    failures = Counter(r.get("error") or "unknown" for r in bad)
    examples = {}
    for r in bad:
        examples.setdefault(r.get("error") or "unknown", f"{r.get('item')}: {r.get('message')}")
    secs = [float(r.get("seconds") or 0.0) for r in rows]
    tasks = {}
    for t in sorted({r.get("task") for r in ok}, key=str):
        tasks[t] = _figures(t, [r for r in ok if r.get("task") == t])
    return {"rows": len(rows), "ok": len(ok), "failed": len(bad),
            "failures": dict(failures.most_common()), "failure_examples": examples,
            "seconds": {"total": sum(secs), "median": statistics.median(secs) if secs else 0.0,
                        "max": max(secs, default=0.0)},
            "tasks": tasks}
