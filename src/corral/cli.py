"""The ``corral`` command line: parse, call the public functions, write files.

Exit codes, the same for every command:

==== =====================================================================
0    yes: captured / caged / plan found / command done
1    no: not captured / escapes / infeasible / no plan
2    bad input or usage (a one-line message, never a traceback)
3    undecided (``verify`` could not decide within its budget)
130  interrupted (Ctrl-C)
==== =====================================================================

Every option is checked before any work starts (numbers, poses, output
paths); errors name the command-line flag.  Text from the user (file names,
values) is never read as markup.
"""

from __future__ import annotations

import functools
import inspect
import json
import math
import os
import re
import sys
from contextlib import contextmanager
from pathlib import Path

import click
import numpy as np

from . import __version__
from .errors import CorralError, InfeasibleError, InvalidParameterError
from .formation import STRATEGIES, VERIFIED
from .study import TASKS
from .subsets import METHODS

__all__ = ["EXIT_BAD", "EXIT_INTERRUPTED", "EXIT_NO", "EXIT_UNDECIDED", "EXIT_YES", "cli", "main"]

#: Exit code of a "yes" answer (captured, caged, plan found, command done).
EXIT_YES = 0
#: Exit code of a "no" answer (not captured, escapes, infeasible, no plan).
EXIT_NO = 1
#: Exit code of bad input or bad usage.
EXIT_BAD = 2
#: Exit code of an undecided answer (``verify``: unknown).
EXIT_UNDECIDED = 3
#: Exit code after Ctrl-C.
EXIT_INTERRUPTED = 130

_ROBOTS_SCHEMA = 'JSON [[x, y], ...] or {"robots": [[x, y], ...]}'
_OBSTACLES_SCHEMA = 'JSON [[[x, y], ...], ...] or {"obstacles": [[[x, y], ...], ...]}'
# library keywords whose command-line option has another name
_KEYWORD_OPTION = {"path_id": "svg_id", "index": "svg_index"}


# ----------------------------------------------------------------------------- output


def _shown(value) -> str:
    """``value`` as printable text: undecodable bytes of file names become U+FFFD."""
    text = os.fsdecode(value) if isinstance(value, (bytes, os.PathLike)) else str(value)
    return text.encode("utf-8", "surrogateescape").decode("utf-8", "replace")


def _console(stderr: bool = False):
    """A rich console on stdout or stderr (bound to the current streams)."""
    from rich.console import Console

    return Console(stderr=stderr, highlight=False)


def _say(message: str) -> None:
    """A plain line on stderr (never markup)."""
    click.echo(message, err=True)


def _print_json(obj) -> None:
    click.echo(json.dumps(obj, indent=2))


def _table(title: str, rows) -> None:
    """Print a two-column table; every cell is literal text (no markup)."""
    from rich.table import Table
    from rich.text import Text

    t = Table(title=Text(_shown(title)), show_header=False)
    t.add_column(style="bold")
    t.add_column()
    for key, value in rows:
        t.add_row(Text(_shown(key)), value if isinstance(value, Text) else Text(_shown(value)))
    _console().print(t)


def _verdict(text: str, good: bool | None):
    """A coloured verdict cell: green yes, red no, yellow undecided."""
    from rich.text import Text

    return Text(_shown(text), style={True: "green", False: "red"}.get(good, "yellow"))


@contextmanager
def _spinner(description: str):
    """A transient spinner on stderr for a long call without a progress callback."""
    from rich.markup import escape

    err = _console(stderr=True)
    if not err.is_terminal:
        yield
        return
    with err.status(escape(description)):
        yield


@contextmanager
def _bar(description: str):
    """A transient progress bar on stderr; yields ``update(done, total, stage=None)``."""
    from rich.markup import escape
    from rich.progress import Progress

    err = _console(stderr=True)
    with Progress(console=err, transient=True, disable=not err.is_terminal) as bar:
        task = bar.add_task(escape(description), total=None)

        def update(done, total, stage=None):
            extra = {} if stage is None else {"description": escape(_shown(stage))}
            bar.update(task, completed=float(done), total=float(total), **extra)

        yield update


def _call(description: str, fn, *args, **kwargs):
    """Call ``fn``; with a bar when it reports progress, else with a spinner."""
    if "progress" in inspect.signature(fn).parameters:
        with _bar(description) as update:
            return fn(*args, progress=update, **kwargs)
    with _spinner(description + "..."):
        return fn(*args, **kwargs)


def _picture(path: Path | None, draw, **options) -> None:
    """Write ``draw()``'s figure to ``path`` (after the verdict was printed);
    ``options`` of :func:`corral.plot.save`."""
    if path is None:
        return
    from .plot import save

    with _spinner(f"drawing {_shown(path)}"):
        save(draw(), path, **options)
    _say(f"wrote {_shown(path)}")


def _animation(path: Path, fn, *args) -> None:
    """Write an animation with ``fn(*args, path)``, with a bar over its frames."""
    _call(f"writing {_shown(path)}", fn, *args, path)
    _say(f"wrote {_shown(path)}")


# ----------------------------------------------------------------------------- errors


class _Failure(click.ClickException):
    """A library error or an unreadable input, with its exit code."""

    def __init__(self, message: str, exit_code: int = EXIT_BAD, label: str = "error"):
        super().__init__(message)
        self.exit_code = exit_code
        self.label = label


class _BadOption(click.UsageError):
    """A bad option value; the message starts with the flag."""


def _flag(param) -> str:
    if param is None:
        return "value"
    if isinstance(param, click.Option):
        return max(param.opts, key=len)
    return (param.name or "value").upper()


def _with_flags(message: str, ctx: click.Context) -> str:
    """Replace library keyword names in ``message`` by the command's flags."""
    flags = {p.name: _flag(p) for p in ctx.command.params if isinstance(p, click.Option)}
    flags.update({kw: flags[name] for kw, name in _KEYWORD_OPTION.items() if name in flags})
    for kw, flag in flags.items():
        message = re.sub(rf"^{re.escape(kw)}(?=[\s=:,])", flag, message)
        message = message.replace(f"'{kw}'", f"'{flag}'")
    return message


def _os_message(exc: OSError) -> str:
    where = f": {_shown(exc.filename)!r}" if exc.filename is not None else ""
    return f"{exc.strerror or exc}{where}"


def _silence_stdout() -> None:
    """Point stdout at the null device, so that the final flush cannot fail."""
    try:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


class _Command(click.Command):
    """A command whose library errors become one-line messages naming the flags."""

    def invoke(self, ctx):
        try:
            return super().invoke(ctx)
        except InfeasibleError as exc:
            raise _Failure(str(exc), EXIT_NO, "infeasible") from None
        except InvalidParameterError as exc:
            raise _Failure(_with_flags(str(exc), ctx)) from None
        except CorralError as exc:
            raise _Failure(str(exc)) from None
        except BrokenPipeError:  # the reader of stdout went away
            _silence_stdout()
            raise _Failure("stdout was closed before the output was written") from None
        except OSError as exc:
            raise _Failure(_os_message(exc)) from None


def _render(exc: click.ClickException) -> str:
    """One line for a click or corral error."""
    message = " ".join(_shown(exc.format_message()).split())
    if isinstance(exc, _Failure):
        return f"{exc.label}: {message}"
    ctx = getattr(exc, "ctx", None)
    hint = f" (see '{ctx.command_path} -h')" if isinstance(exc, click.UsageError) and ctx else ""
    return f"error: {message}{hint}"


class _Corral(click.Group):
    """The ``corral`` group: every outcome is an exit code, never a traceback."""

    command_class = _Command

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True, **extra):
        code = self._outcome(args, prog_name or "corral", complete_var, extra)
        if standalone_mode:
            sys.exit(code)
        return code

    def _outcome(self, args, prog_name, complete_var, extra) -> int:
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.ClickException as exc:
            _say(_render(exc))
            return exc.exit_code
        except click.Abort:
            _say("interrupted")
            return EXIT_INTERRUPTED
        except Exception as exc:  # noqa: BLE001 - the last guard of the CLI contract
            if os.environ.get("CORRAL_DEBUG"):
                raise
            _say(f"error: internal error ({type(exc).__name__}: {_shown(exc)}); please report "
                 "it with the input (set CORRAL_DEBUG=1 for the traceback)")
            return EXIT_BAD
        return rv if isinstance(rv, int) else EXIT_YES


# ----------------------------------------------------------------------------- option types


class _Number(click.ParamType):
    """A finite float, optionally bounded below (``> low`` or ``>= low``)."""

    name = "number"

    def __init__(self, low: float | None = None, *, strict: bool = False):
        self.low, self.strict = low, strict

    def convert(self, value, param, ctx):
        if isinstance(value, float) and math.isfinite(value):
            v = value
        else:
            try:
                v = float(value)
            except (TypeError, ValueError):
                raise _BadOption(f"{_flag(param)} must be a number, got {_shown(value)!r}",
                                 ctx) from None
        if not math.isfinite(v):
            raise _BadOption(f"{_flag(param)} must be a finite number, got {_shown(value)}", ctx)
        if self.low is not None and (v <= self.low if self.strict else v < self.low):
            op = ">" if self.strict else ">="
            raise _BadOption(f"{_flag(param)} must be {op} {self.low:g}, got {_shown(value)}", ctx)
        return v


class _Pose(click.ParamType):
    """``x,y,theta``: three finite numbers (theta in radians)."""

    name = "x,y,theta"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        try:
            q = tuple(float(v) for v in str(value).split(","))
        except ValueError:
            q = ()
        if len(q) != 3 or not all(map(math.isfinite, q)):
            raise _BadOption(f"{_flag(param)} must be three finite numbers x,y,theta "
                             f"(theta in radians), got {_shown(value)!r}", ctx)
        return q


class _Component(click.ParamType):
    """``largest`` or an index >= 0."""

    name = "component"

    def convert(self, value, param, ctx):
        if isinstance(value, int) or value == "largest":
            return value
        if str(value).isdigit():
            return int(value)
        raise _BadOption(f"{_flag(param)} must be 'largest' or an integer >= 0, "
                         f"got {_shown(value)!r}", ctx)


def _check_folder(folder: Path, param, ctx) -> None:
    where = _shown(folder)
    if not folder.is_dir():
        raise _BadOption(f"{_flag(param)}: folder {where!r} does not exist", ctx)
    if not os.access(folder, os.W_OK):
        raise _BadOption(f"{_flag(param)}: folder {where!r} is not writable", ctx)


class _OutputFile(click.ParamType):
    """A file to write: a known suffix, in an existing writable folder."""

    name = "file"

    def __init__(self, *suffixes: str):
        self.suffixes = suffixes

    def convert(self, value, param, ctx):
        p = Path(value)
        if p.suffix.lower() not in self.suffixes:
            allowed = " or ".join(self.suffixes)
            raise _BadOption(f"{_flag(param)} must end in {allowed} (allowed: {allowed}), "
                             f"got {_shown(p)!r}", ctx)
        if p.is_dir():
            raise _BadOption(f"{_flag(param)}: {_shown(p)!r} is a folder, expected a file", ctx)
        _check_folder(p.parent, param, ctx)
        return p


class _OutputFolder(click.ParamType):
    """A folder to write into: a folder already, or a new name in an existing folder."""

    name = "folder"

    def convert(self, value, param, ctx):
        p = Path(value)
        if p.exists() and not p.is_dir():
            raise _BadOption(f"{_flag(param)}: {_shown(p)!r} exists and is not a folder", ctx)
        _check_folder(p if p.is_dir() else p.parent, param, ctx)
        return p


_INPUT = click.Path(path_type=Path)
_RADIUS = click.option("--radius", required=True, type=_Number(0.0), metavar="R",
                       help="robot radius r >= 0, in the shape's units")
_JSON = click.option("--json", "json_out", is_flag=True, help="print the result as JSON")
_PLOT = click.option("--plot", type=_OutputFile(".png"), metavar="FILE.png",
                     help="write a picture (PNG)")


def _gif_option(help_text: str):
    return click.option("--gif", type=_OutputFile(".gif"), metavar="FILE.gif", help=help_text)


def _reader_options(fn):
    """The options of every command that reads a shape, passed on as ``reader``."""

    @functools.wraps(fn)
    def wrapper(*args, svg_id, svg_index, max_deviation, pixel_size, foreground, component,
                flip_y, **kwargs):
        given = {"path_id": svg_id, "index": svg_index, "max_deviation": max_deviation,
                 "pixel_size": pixel_size, "foreground": foreground, "component": component,
                 "flip_y": flip_y}
        return fn(*args, reader={k: v for k, v in given.items() if v is not None}, **kwargs)

    options = [
        click.option("--svg-id", metavar="ID", help="SVG: the id of the element to read"),
        click.option("--svg-index", type=click.IntRange(min=0), metavar="K",
                     help="SVG: read the K-th shape element, in document order (default 0)"),
        click.option("--max-deviation", type=_Number(0.0, strict=True), metavar="EPS",
                     help="SVG: largest distance of the flattened outline from the curves, in "
                          "the drawing's units"),
        click.option("--pixel-size", type=_Number(0.0, strict=True), metavar="S",
                     help="image: side of a pixel, in world units (default 1)"),
        click.option("--foreground", metavar="WHICH",
                     help="image: the object's pixels: auto, dark, light, nonzero or opaque "
                          "(default auto)"),
        click.option("--component", type=_Component(), metavar="K",
                     help="image: the K-th connected region by decreasing size, or largest "
                          "(default largest)"),
        click.option("--flip-y/--no-flip-y", default=None,
                     help="negate y (default: the reader's own: SVG and images come out y up)"),
    ]
    for option in reversed(options):
        wrapper = option(wrapper)
    return wrapper


# ----------------------------------------------------------------------------- inputs


def _read_shape(path: Path, reader: dict):
    from .readers import read_shape

    with _spinner(f"reading {_shown(path)}"):
        return read_shape(path, **reader)


def _read_json(path: Path, flag: str):
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise _Failure(f"{flag}: cannot read {_shown(path)!r}: {exc.strerror or exc}") from None
    except UnicodeDecodeError:
        raise _Failure(f"{flag}: {_shown(path)!r} is not UTF-8 text") from None
    try:
        return json.loads(text)
    except ValueError as exc:
        raise _Failure(f"{flag}: {_shown(path)!r} is not JSON ({exc})") from None


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_point(v) -> bool:
    return isinstance(v, list) and len(v) == 2 and all(map(_is_number, v))


def _snippet(value) -> str:
    text = json.dumps(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _unwrap(data, key: str):
    """``data[key]`` for ``{key: ...}``, else ``data``."""
    if isinstance(data, dict) and key in data:
        return data[key]
    return data


def _schema_error(flag: str, path: Path, schema: str, data, item=None) -> _Failure:
    """The error for a JSON input that does not match ``schema``, saying what came."""
    if item is not None:
        got = f"item {item} is {_snippet(data[item])}"
    elif isinstance(data, dict):
        got = f"got an object with keys {_snippet(sorted(data))}"
    else:
        got = f"got {_snippet(data)}"
    return _Failure(f"{flag} {_shown(path)!r} must hold {schema}; {got}")


def _read_robots(path: Path) -> np.ndarray:
    """Robot centers from ``[[x, y], ...]`` or ``{"robots": [[x, y], ...]}``."""
    data = _unwrap(_read_json(path, "--robots"), "robots")
    if not isinstance(data, list):
        raise _schema_error("--robots", path, _ROBOTS_SCHEMA, data)
    for i, p in enumerate(data):
        if not _is_point(p):
            raise _schema_error("--robots", path, _ROBOTS_SCHEMA, data, i)
    return np.array(data, dtype=float).reshape(-1, 2)


def _read_obstacles(path: Path | None) -> list[np.ndarray]:
    """Obstacle polygons from ``[[[x, y], ...], ...]`` or ``{"obstacles": [...]}``."""
    if path is None:
        return []
    data = _unwrap(_read_json(path, "--obstacles"), "obstacles")
    if not isinstance(data, list):
        raise _schema_error("--obstacles", path, _OBSTACLES_SCHEMA, data)
    for i, poly in enumerate(data):
        if not (isinstance(poly, list) and len(poly) >= 3 and all(map(_is_point, poly))):
            raise _schema_error("--obstacles", path, _OBSTACLES_SCHEMA, data, i)
    return [np.array(poly, dtype=float) for poly in data]


def _exit(code: int):
    click.get_current_context().exit(code)


# ----------------------------------------------------------------------------- commands

_HELP = """Capture (caging) of planar objects by disc-shaped robots.

\b
Exit codes (every command):
  0  yes: captured / caged / plan found / command done
  1  no: not captured / escapes / infeasible / no plan
  2  bad input or usage
  3  undecided (verify: unknown)

\b
Units: lengths in the shape's units, angles in radians; a pose is x,y,theta
and places the object at world = R(theta) p + (x, y).  Robots are JSON
[[x, y], ...] in cycle order (any order when they are in convex position).
"""


@click.group("corral", cls=_Corral, help=_HELP, invoke_without_command=True,
             context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100})
@click.version_option(__version__, "--version", prog_name="corral",
                      message="%(prog)s %(version)s", help="print the version and exit")
@click.pass_context
def cli(ctx: click.Context) -> None:
    if ctx.invoked_subcommand is None:
        click.echo(ctx.get_help())
        ctx.exit(EXIT_YES)


@cli.command("width", short_help="the width W of a shape")
@click.argument("shape", type=_INPUT)
@_JSON
@_reader_options
def width_cmd(shape, json_out, reader):
    """The width W of SHAPE (the minimum of its diameter function).

    Exit 0 done, 2 bad input.
    """
    from .width import width

    w = width(_read_shape(shape, reader))
    if json_out:
        _print_json(w.to_dict())
    else:
        _table(f"width of {_shown(shape)}", [
            ("W", f"{w.value:.12g}"),
            ("angle", f"{w.angle:.12g} rad"),
            ("edge", w.edge.tolist()),
            ("vertex", w.vertex.tolist()),
        ])


@cli.command("check", short_help="check the capture condition for robots")
@click.argument("shape", type=_INPUT)
@click.option("--robots", required=True, type=_INPUT, metavar="FILE",
              help=f"robot centers, {_ROBOTS_SCHEMA}, in cycle order unless they are in "
                   "convex position")
@_RADIUS
@click.option("--obstacles", type=_INPUT, metavar="FILE",
              help=f"static obstacles that close the cage with the robots (walls, corners), "
                   f"{_OBSTACLES_SCHEMA}")
@_JSON
@_PLOT
@_reader_options
def check_cmd(shape, robots, radius, obstacles, json_out, plot, reader):
    """Check the capture condition for the robots around SHAPE (with --obstacles, walls
    take part in the cycle).

    Exit 0 captured, 1 not captured, 2 bad input.
    """
    from .capture import check_capture

    P = _read_robots(robots)
    obs = _read_obstacles(obstacles)
    obj = _read_shape(shape, reader)
    with _spinner("checking the capture condition..."):
        res = check_capture(obj, P, radius, obstacles=obs)
    if obs:  # the cycle judged: robots and wall discs
        from .barriers import barrier_cycle

        P = barrier_cycle(obj, P, radius, obstacles=obs)
    if json_out:
        _print_json(res.to_dict())
    else:
        gaps, margins = np.asarray(res.gaps), np.asarray(res.margins)
        rows = [("verdict", _verdict(res.reason, bool(res))), ("detail", res.detail),
                ("W + 2r", f"{res.width + 2 * res.radius:.6g}")]
        if gaps.size:
            rows.append(("largest gap", f"{gaps.max():.6g} (gap {int(gaps.argmax())})"))
        if margins.size:
            rows.append(("smallest margin", f"{margins.min():.6g} (gap {res.worst})"))
        _table("capture check", rows)

    def draw():
        from .plot import plot_capture

        return plot_capture(obj, P, radius, res)

    _picture(plot, draw)
    _exit(EXIT_YES if res else EXIT_NO)


@cli.command("subset", short_help="the widest convex subset of a shape")
@click.argument("shape", type=_INPUT)
@click.option("--method", type=click.Choice(METHODS),
              default="best", show_default=True, help="how to search for the subset")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="seed of the local search")
@_JSON
@_PLOT
@_reader_options
def subset_cmd(shape, method, seed, json_out, plot, reader):
    """The widest convex subset of SHAPE found, with certified bounds on the optimum.

    Exit 0 done, 2 bad input.
    """
    from .subsets import convex_subset

    obj = _read_shape(shape, reader)
    res = _call(f"convex subset ({method})", convex_subset, obj, method, rng=seed)
    if json_out:
        _print_json(res.to_dict())
    else:
        _table(f"convex subset of {_shown(shape)}", [
            ("method", res.method),
            ("width W", f"{res.width:.6g}"),
            ("optimum W* in", f"[{res.bounds[0]:.6g}, {res.bounds[1]:.6g}] (2R, 3R)"),
            ("certified W / W* >=", f"{res.fraction:.3f}"),
            ("vertices", str(len(res.polygon))),
        ])

    def draw():
        from .plot import plot_subset

        return plot_subset(obj, res)

    _picture(plot, draw)


@cli.command("formation", short_help="robot positions that capture a shape")
@click.argument("shape", type=_INPUT)
@_RADIUS
@click.option("--strategy", default="fewest", show_default=True,
              type=click.Choice((*STRATEGIES, VERIFIED)),
              help="how to place the robots ('verified': fewer robots, each placement proven "
                   "by verify)")
@click.option("--n", type=click.IntRange(min=1), metavar="N",
              help="number of robots (default: the fewest the strategy needs)")
@click.option("--clearance", type=_Number(0.0), default=0.0, show_default=True, metavar="D",
              help="extra distance between the robots and the object")
@click.option("--obstacles", type=_INPUT, metavar="FILE",
              help=f"static obstacles that close the cage with the robots (the fewest robots "
                   f"for the object at --pose), {_OBSTACLES_SCHEMA}")
@click.option("--pose", type=_Pose(), metavar="X,Y,THETA",
              help="with --obstacles: the object's pose among them (default 0,0,0)")
@_JSON
@_PLOT
@_reader_options
def formation_cmd(shape, radius, strategy, n, clearance, obstacles, pose, json_out, plot,
                  reader):
    """Robot positions that capture SHAPE (every one passes the capture check).

    Exit 0 found, 1 infeasible, 2 bad input.  The --json output can be given
    to --robots of check, discs and verify.
    """
    from .formation import formation

    obs = _read_obstacles(obstacles)
    obj = _read_shape(shape, reader)
    walls = {"obstacles": obs, "pose": pose} if obs else {"pose": pose}
    f = _call(f"formation ({strategy})", formation, obj, radius, strategy=strategy, n=n,
              clearance=clearance, **walls)
    if obs:
        obj = obj.moved((0.0, 0.0, 0.0) if pose is None else pose)
    if json_out:
        _print_json(f.to_dict())
    else:
        _table(f"formation of {_shown(shape)}", [
            ("strategy", f.strategy),
            ("robots", f"{f.n} (lower bound {f.n_min_bound})" if f.n_min_bound else str(f.n)),
            ("width W", f"{f.width:.6g}"),
            ("smallest gap margin", f"{f.margin:.6g}"),
            ("capture", _verdict(f.capture.reason, bool(f.capture))),
            *([("proof", _verdict(f"verify: {f.verdict.status} ({f.verdict.reason})",
                                  bool(f)))] if f.proof == "verify" else []),
        ])

    def draw():
        if obs:  # the cycle judged: robots and the wall discs
            from .barriers import barrier_cycle
            from .plot import plot_capture

            return plot_capture(obj, barrier_cycle(obj, f.robots, radius, obstacles=obs),
                                radius, f.capture)
        from .plot import plot_formation

        return plot_formation(obj, f)

    _picture(plot, draw)


@cli.command("discs", short_help="independent capturing discs around robots")
@click.argument("shape", type=_INPUT)
@click.option("--robots", type=_INPUT, metavar="FILE",
              help=f"robot centers, {_ROBOTS_SCHEMA} (a formation's --json output works); "
                   "default: the formation with the largest discs")
@_RADIUS
@click.option("--maximal", is_flag=True, help="unequal, maximal discs (default: equal discs)")
@click.option("--n", type=click.IntRange(min=1), metavar="N",
              help="without --robots: the number of robots")
@click.option("--obstacles", type=_INPUT, metavar="FILE",
              help=f"static obstacles that close the cage with the robots (uniform discs; "
                   f"default robots: the fewest that close it with the walls), "
                   f"{_OBSTACLES_SCHEMA}")
@click.option("--pose", type=_Pose(), metavar="X,Y,THETA",
              help="with --obstacles: the object's pose among them (default 0,0,0)")
@_JSON
@_PLOT
@_reader_options
def discs_cmd(shape, robots, radius, maximal, n, obstacles, pose, json_out, plot, reader):
    """Independent capturing discs: each robot may move anywhere in its disc.

    With --obstacles the discs keep the cage closed with the walls (the robots
    in world coordinates, the object at --pose); give the result to
    transport --slide to slide the cage along its wall.
    Exit 0 found, 1 infeasible, 2 bad input.
    """
    from .discs import best_cage, capturing_discs

    if robots is not None and n is not None:
        raise _BadOption("--n applies only without --robots (the robots file fixes the number)",
                         click.get_current_context())
    obs = _read_obstacles(obstacles)
    if pose is not None and not obs:
        raise _BadOption("--pose applies only with --obstacles (the object's pose among them)",
                         click.get_current_context())
    if obs and n is not None:
        raise _BadOption("--n does not apply with --obstacles (the fewest robots that close "
                         "the cage with the walls are placed)", click.get_current_context())
    P = None if robots is None else _read_robots(robots)
    obj = _read_shape(shape, reader)
    if obs:
        d = _wall_cage(obj, radius, obs, (0.0, 0.0, 0.0) if pose is None else pose, P,
                       maximal)
    elif P is None:
        d = _call("choosing the cage", best_cage, obj, radius, n=n, maximal=maximal)
    else:
        d = _call("capturing discs", capturing_discs, obj, P, radius, maximal=maximal)
    if json_out:
        _print_json(d.to_dict())
    else:
        _table("capturing discs", [
            ("kind", "maximal" if maximal else "uniform"),
            ("robots", str(len(d.radii))),
            *([("wall discs", f"{len(d.walls)} in the cycle")] if obs else []),
            ("smallest radius", f"{d.min_radius:.6g}"),
            ("sum of radii", f"{float(np.sum(d.radii)):.6g}"),
        ])

    def draw():
        from .plot import plot_discs

        return plot_discs(obj.moved(d.pose) if obs else obj, d)

    _picture(plot, draw)


def _wall_cage(obj, radius, obs, pose, robots=None, maximal=False):
    """The capturing discs of a cage closed by the walls (a ``WallDiscs``): around
    ``robots`` (world coordinates), else the fewest robots that close it."""
    from .discs import capturing_discs
    from .formation import formation

    if robots is None:
        robots = _call("formation against the walls", formation, obj, radius, obstacles=obs,
                       pose=pose)
    return _call("capturing discs with the walls", capturing_discs, obj, robots, radius,
                 obstacles=obs, pose=pose, maximal=maximal)


@cli.command("verify", short_help="prove a cage, or find an escape")
@click.argument("shape", type=_INPUT)
@click.option("--robots", required=True, type=_INPUT, metavar="FILE",
              help=f"robot centers, {_ROBOTS_SCHEMA}, in any order")
@_RADIUS
@click.option("--resolution", type=int, default=32, show_default=True, metavar="K",
              help="initial number of rotation slices")
@click.option("--max-slices", type=int, default=6000, show_default=True, metavar="K",
              help="largest number of rotation slices before answering undecided")
@click.option("--obstacles", type=_INPUT, metavar="FILE",
              help=f"static obstacles (configuration-space obstacles too), {_OBSTACLES_SCHEMA}")
@_JSON
@_PLOT
@_gif_option("write an animation of the escape (when the object escapes)")
@_reader_options
def verify_cmd(shape, robots, radius, resolution, max_slices, obstacles, json_out, plot, gif,
               reader):
    """Prove that the robots cage SHAPE, or find an escape path.

    Exit 0 caged, 1 escapes, 3 undecided, 2 bad input.
    """
    from .verify import verify

    P = _read_robots(robots)
    obs = _read_obstacles(obstacles)
    obj = _read_shape(shape, reader)
    v = _call("orientations decided", verify, obj, P, radius, resolution=resolution,
              max_slices=max_slices, **({"obstacles": obs} if obs else {}))
    if json_out:
        _print_json(v.to_dict())
    else:
        _table("verify", [
            ("verdict", _verdict(v.status, {"caged": True, "escapes": False}.get(v.status))),
            ("reason", v.reason),
            ("detail", v.detail),
            ("slices", v.slices),
            ("finest interval", f"{np.degrees(v.finest):.3g} deg"),
            ("path poses", len(v.path)),
            ("time", f"{v.elapsed:.3f} s"),
        ])

    def draw():
        from .plot import plot_verdict

        return plot_verdict(obj, P, radius, v)

    _picture(plot, draw)
    if gif is not None:
        if v.status == "escapes":
            from .plot import animate_escape

            _animation(gif, animate_escape, obj, P, radius, v)
        else:
            _say(f"no escape to animate ({v.status}); {_shown(gif)} not written")
    _exit({"caged": EXIT_YES, "escapes": EXIT_NO}.get(v.status, EXIT_UNDECIDED))


def _cage_request(fn):
    """The arguments of a moving-cage request: SHAPE, --goal, --start, --radius, --n,
    --obstacles (transport and simulate)."""
    options = [
        click.argument("shape", type=_INPUT),
        click.option("--goal", required=True, type=_Pose(), metavar="X,Y,THETA",
                     help="goal pose of the object (theta in radians)"),
        click.option("--start", type=_Pose(), default="0,0,0", show_default=True,
                     metavar="X,Y,THETA", help="start pose of the object (theta in radians)"),
        _RADIUS,
        click.option("--n", type=click.IntRange(min=1), metavar="N",
                     help="number of robots (default: the fewest the formation needs)"),
        click.option("--obstacles", type=_INPUT, metavar="FILE",
                     help=f"static obstacles, {_OBSTACLES_SCHEMA}"),
    ]
    for option in reversed(options):
        fn = option(fn)
    return fn


@cli.command("transport", short_help="carry a shape to a goal in a moving cage")
@_cage_request
@click.option("--speed", type=_Number(0.0, strict=True), default=1.0, show_default=True,
              metavar="V", help="largest robot speed (shape units per time unit)")
@click.option("--planner-time", type=_Number(0.0, strict=True), metavar="SECONDS",
              help="opt-in cap in seconds on each planner attempt among obstacles (default: "
                   "none; the planner's iteration budget keeps plans reproducible)")
@click.option("--planner-iterations", type=click.IntRange(min=1), default=1000,
              show_default=True, metavar="N",
              help="planner iterations per attempt among obstacles (the reproducible budget)")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="planner seed")
@click.option("--slide", is_flag=True,
              help="with --obstacles: a cage closed by the walls at --start (the fewest robots "
                   "that close it with them) slides along its wall to --goal (a translation)")
@_JSON
@_PLOT
@_gif_option("write an animation of the plan")
@_reader_options
def transport_cmd(shape, goal, start, radius, n, obstacles, speed, planner_time,
                  planner_iterations, seed, slide, json_out, plot, gif, reader):
    """Carry SHAPE from --start to --goal inside a moving cage of capturing discs.

    Poses are x,y,theta with theta in radians: the object's point p is at
    R(theta) p + (x, y).  Exit 0 plan found (and validated), 1 no plan, 2 bad
    input.
    """
    from .transport import plan_transport

    obs = _read_obstacles(obstacles)
    if slide and not obs:
        raise _BadOption("--slide needs --obstacles (the walls that close the cage)",
                         click.get_current_context())
    if slide and n is not None:
        raise _BadOption("--n does not apply with --slide (the fewest robots that close the "
                         "cage with the walls are placed)", click.get_current_context())
    obj = _read_shape(shape, reader)
    cap = {} if planner_time is None else {"planner_time": planner_time}
    if slide:
        walls = _wall_cage(obj, radius, obs, start)
        plan = _call("sliding cage", plan_transport, obj, goal, radius, discs=walls,
                     start=start, speed=speed)
    else:
        plan = _call("moving cage", plan_transport, obj, goal, radius, n=n,
                     start=start, obstacles=obs, speed=speed, rng=seed,
                     max_iterations=planner_iterations, **cap)
    check = None
    if plan:
        with _spinner("validating the plan..."):
            check = plan.validate()
    if json_out:
        _print_json(plan.to_dict())
    else:
        rows = [*_plan_rows(plan, seed),
                ("validate", _verdict(check.reason, bool(check)) if check is not None else "-")]
        if check is not None and not check:
            rows.append(("validate detail", check.detail))
        _table("moving cage", rows)

    def draw():
        from .plot import plot_plan

        return plot_plan(plan)

    _picture(plot, draw)
    if gif is not None:
        if plan:
            from .plot import animate_plan

            _animation(gif, animate_plan, plan)
        else:
            _say(f"no plan to animate; {_shown(gif)} not written")
    _exit(EXIT_YES if plan and check else EXIT_NO)


@cli.command("simulate", short_help="run a transport plan in a rigid-body simulation")
@_cage_request
@click.option("--runs", type=click.IntRange(min=1, max=10_000), default=1, show_default=True,
              metavar="N", help="randomized executions (mass, friction, offsets, disturbances)")
@click.option("--feedback/--open-loop", default=False, show_default=True,
              help="re-anchor the cage on the observed object pose at every control step")
@click.option("--squeeze/--no-squeeze", default=None,
              help="close the cage at the goal (precise arrival); default with --feedback")
@click.option("--noise", type=click.FloatRange(min=0), default=0.0, show_default=True,
              help="sensing noise of the observed pose: this fraction of the size, in radians")
@click.option("--disturbances", type=click.FloatRange(min=0), default=0.0, show_default=True,
              help="random impulses on the object per second")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True,
              help="seed of the plan and of run k (run k uses seed + k)")
@_JSON
@_gif_option("write an animation of the first execution")
@_reader_options
def simulate_cmd(shape, goal, start, radius, n, obstacles, runs, feedback, squeeze, noise,
                 disturbances, seed, json_out, gif, reader):
    """Plan a moving cage for SHAPE, then execute it RUNS times in a physics engine.

    Robots are force- and speed-limited discs, the object slides with ground
    friction.  With --feedback the cage follows the observed object and, with
    the squeeze, closes around it and carries it to the goal.  Prints the
    success table.  Exit 0 when every run arrives, 1 otherwise, 2 bad input.
    """
    from .simulate import goal_squeeze, simulate
    from .transport import plan_transport

    obs = _read_obstacles(obstacles)
    obj = _read_shape(shape, reader)
    plan = _call("moving cage", plan_transport, obj, goal, radius, n=n, start=start,
                 obstacles=obs, rng=seed)
    if not plan:
        _table("simulate", _plan_rows(plan, seed))
        _exit(EXIT_NO)
    closing = feedback if squeeze is None else squeeze  # default: with feedback
    finish = (_call("squeeze", goal_squeeze, plan, sensing_noise=noise if feedback else 0.0)
              if closing else None)
    execs = []
    with _bar("executions") as update:
        for k in range(runs):
            execs.append(simulate(plan, rng=seed + k, feedback=feedback, finish=finish,
                                  sensing_noise=noise, disturbances=disturbances))
            update(k + 1, runs)
    if json_out:
        _print_json({"plan": plan.to_dict(), "executions": [e.to_dict() for e in execs]})
    else:
        _table("simulate", _execution_rows(execs, feedback, finish))
    if gif is not None:
        from .plot import animate_execution

        _animation(gif, animate_execution, execs[0])
    _exit(EXIT_YES if all(execs) else EXIT_NO)


def _execution_rows(execs, feedback: bool, finish=None) -> list[tuple[str, str]]:
    """The success table of randomized executions."""
    from .simulate import OUTCOMES

    k = len(execs)
    err = np.array([e.final_error for e in execs], dtype=float).reshape(k, 2)
    counts = {o: sum(e.reason == o for e in execs) for o in OUTCOMES}
    sim = sum(float(e.duration) for e in execs)
    wall = sum(float(e.wall_time) for e in execs)
    return [
        ("runs", f"{k} ({'feedback' if feedback else 'open loop'}"
                 f"{', squeeze ' + finish.reason if finish is not None else ''})"),
        *[(o, f"{c} ({100 * c / k:.0f} %)") for o, c in counts.items()],
        ("final error (median / 95th)",
         f"{np.median(err[:, 0]):.3g} / {np.percentile(err[:, 0], 95):.3g} (distance), "
         f"{np.degrees(np.median(err[:, 1])):.3g} / "
         f"{np.degrees(np.percentile(err[:, 1], 95)):.3g} deg"),
        ("capture lapses", str(sum(len(e.lapses) for e in execs))),
        ("obstacle contacts (steps)", str(sum(int((e.obstacle_contacts > 0).sum())
                                              for e in execs))),
        ("simulated / real time", f"{sim / wall:.1f}x" if wall > 0 else "-"),
    ]


def _plan_rows(plan, seed) -> list[tuple[str, str]]:
    """The transport summary table."""
    rows = [("success", f"{bool(plan)} ({plan.reason})"), ("detail", plan.detail)]
    if plan:
        rows += [
            ("robots", f"{len(plan.disc_radii)} of radius {plan.radius:g}"),
            ("ICD sets", str(plan.steps)),
            ("path length", f"{plan.path_length:.4g}"),
            ("duration", f"{plan.duration:.4g}"),
            ("min ICD radius", f"{plan.min_disc_radius:.4g}"),
            ("goal error", f"{plan.goal_error[0]:.3g} (dist), {plan.goal_error[1]:.3g} (rad)"),
        ]
    rows += [("planner", f"{plan.planner_iterations} iterations, seed {plan.planner_seed} "
                         f"(--seed {seed})"),
             ("planning time", f"{plan.planning_time:.3f} s (OMPL {plan.ompl_time:.3f} s)")]
    return rows


class _List(click.ParamType):
    """A comma-separated list of values of one type (a grid axis)."""

    name = "list"

    def __init__(self, item: click.ParamType):
        self.item = item

    def convert(self, value, param, ctx):
        if isinstance(value, list):
            return value
        parts = [v.strip() for v in str(value).split(",")]
        if not all(parts):
            raise _BadOption(f"{_flag(param)} must be a comma-separated list, got "
                             f"{_shown(value)!r}", ctx)
        return [self.item.convert(v, param, ctx) for v in parts]


class _Assignment(click.ParamType):
    """``KEY=VALUE``, the value JSON when it parses (numbers, lists, true), else text."""

    name = "key=value"

    def convert(self, value, param, ctx):
        if isinstance(value, tuple):
            return value
        key, eq, text = str(value).partition("=")
        if not eq or not key.strip() or not re.fullmatch(r"[A-Za-z_]\w*", key.strip()):
            raise _BadOption(f"{_flag(param)} must be KEY=VALUE (VALUE JSON or text; a JSON "
                             f"list is a grid axis), got {_shown(value)!r}", ctx)
        try:
            parsed = json.loads(text)
        except ValueError:
            parsed = text
        return key.strip(), parsed


def _batch_params(radius, strategy, n, method, clearance, maximal, verify, param) -> dict:
    """The parameter grid of ``corral batch`` (only the options given)."""
    grid = {"radius": radius, "strategy": strategy, "n": n, "method": method,
            "clearance": clearance}
    out = {k: v for k, v in grid.items() if v is not None}
    if maximal:
        out["maximal"] = True
    if verify:
        out["verify"] = True
    for key, value in param:
        if key in out:
            raise _Failure(f"--param {key}: {key} is given twice")
        out[key] = value
    return out


def _summary_rows(summary: dict) -> list[tuple[str, str]]:
    """The summary table of a batch: counts, failures, figures per parameter group."""
    rows = [("rows", f"{summary['rows']} ({summary['ok']} ok, {summary['failed']} failed)")]
    for error, count in summary["failures"].items():
        rows.append((f"failed: {error}", f"{count} (e.g. {summary['failure_examples'][error]})"))
    secs = summary["seconds"]
    rows.append(("wall time", f"{secs['total']:.3g} s in all, median {secs['median']:.3g} s, "
                              f"max {secs['max']:.3g} s per row"))
    for task, groups in summary["tasks"].items():
        for group, fig in groups.items():
            rows.append((f"{task} {group}", _figure_text(fig)))
    return rows


def _figure_text(fig: dict) -> str:
    parts = []
    for key, value in fig.items():
        if key in ("rows", "seconds") or value is None:
            continue
        if isinstance(value, dict) and "median" in value:
            parts.append(f"{key} {value['min']:.4g}..{value['max']:.4g} "
                         f"(median {value['median']:.4g})")
        elif isinstance(value, dict):
            parts.append(f"{key} " + " ".join(f"{k}:{v}" for k, v in value.items()))
    return f"{fig['rows']} rows; " + "; ".join(parts)


@cli.command("batch", short_help="one pipeline step over many shapes and parameters")
@click.argument("items", metavar="ITEMS")
@click.option("--task", required=True, type=click.Choice(TASKS), help="the pipeline step")
@click.option("--radius", type=_List(_Number(0.0)), metavar="R1,R2,...",
              help="robot radii (a grid axis)")
@click.option("--strategy", type=_List(click.Choice((*STRATEGIES, VERIFIED))),
              metavar="S1,S2,...",
              help=f"formation strategies (a grid axis): {', '.join((*STRATEGIES, VERIFIED))}")
@click.option("--n", type=_List(click.IntRange(min=1)), metavar="N1,N2,...",
              help="numbers of robots (a grid axis)")
@click.option("--method", type=_List(click.Choice(METHODS)), metavar="M1,M2,...",
              help=f"subset methods (a grid axis): {', '.join(METHODS)}")
@click.option("--clearance", type=_List(_Number(0.0)), metavar="D1,D2,...",
              help="formation clearances (a grid axis)")
@click.option("--maximal", is_flag=True, help="discs: maximal discs")
@click.option("--verify", "verify_flag", is_flag=True,
              help="formation: also run verify on each formation")
@click.option("--param", multiple=True, type=_Assignment(), metavar="KEY=VALUE",
              help="any other parameter of the task; VALUE is JSON (a list is a grid axis, "
                   "except for robots, goal, start and obstacles) or text; repeatable")
@click.option("--out", type=_OutputFile(".parquet", ".jsonl"), metavar="FILE",
              help="results file (.parquet or .jsonl), written as rows finish")
@click.option("--resume/--no-resume", default=True, show_default=True,
              help="keep the rows already in --out and compute only the missing ones")
@click.option("--retry-failed", is_flag=True, help="with --resume, compute failed rows again")
@click.option("--workers", type=click.IntRange(min=1), metavar="N",
              help="local worker processes (default: the cores; 1 runs in this process)")
@click.option("--scheduler", metavar="ADDRESS",
              help="run on the Dask cluster at ADDRESS (tcp://host:8786)")
@_JSON
def batch_cmd(items, task, radius, strategy, n, method, clearance, maximal, verify_flag, param,
              out, resume, retry_failed, workers, scheduler, json_out):
    """Run one pipeline step over every shape of ITEMS and every parameter combination.

    ITEMS is 'examples' (the built-in catalogue), 'glyphs' or 'glyphs:FONT'
    (the letters and digits of a DejaVu font), a folder of shape files, a
    glob pattern, or a JSONL/CSV manifest (rows with 'path' or 'shape', an
    optional 'name' and per-row parameters).  Comma lists are grid axes:
    --radius 0.05,0.1 --strategy fewest,hull gives four rows per shape.  A
    failing row is recorded (its error and message) and the batch goes on;
    an interrupted batch resumes with the same command.  Prints the summary
    table.  Exit 0 when every row succeeded, 1 when some failed, 2 bad input.
    """
    from .study import batch

    grid = _batch_params(radius, strategy, n, method, clearance, maximal, verify_flag, param)
    executor = None
    if scheduler is not None:
        if workers is not None:
            raise _BadOption("give --workers or --scheduler, not both",
                             click.get_current_context())
        executor = scheduler if "://" in scheduler else f"tcp://{scheduler}"
    elif workers == 1:
        executor = "inline"
    try:
        with _bar(f"{task} rows") as update:
            res = batch(items, task, params=grid, executor=executor, out=out, resume=resume,
                        retry_failed=retry_failed, workers=workers, progress=update)
    except KeyboardInterrupt:
        if out is not None:
            _say(f"interrupted: the finished rows are in {_shown(out)}; run the same command "
                 "again to resume")
        raise
    summary = res.summary()
    if json_out:
        _print_json({k: v for k, v in res.to_dict().items() if k != "rows"})
    else:
        title = f"batch {task}: {res.computed} computed, {res.reused} resumed"
        _table(title, _summary_rows(summary))
    if out is not None:
        _say(f"wrote {_shown(out)}")
    _exit(EXIT_YES if summary["failed"] == 0 else EXIT_NO)


@cli.command("report", short_help="the summary of a batch's results file")
@click.argument("results", type=_INPUT)
@click.option("--task", metavar="TASK", help="the task to draw (default: the task of most rows)")
@_JSON
@_PLOT
def report_cmd(results, task, json_out, plot):
    """Summarize a results file of 'corral batch' (.parquet or .jsonl); draw it with --plot.

    Exit 0 done, 2 bad input.
    """
    from .errors import InvalidParameterError
    from .study import read_results, summarize

    if not results.exists():
        raise _Failure(f"RESULTS: {_shown(results)!r} does not exist")
    rows = read_results(results)
    if not rows:
        raise InvalidParameterError(f"{_shown(results)!r} holds no rows")
    summary = summarize(rows)
    if json_out:
        _print_json(summary)
    else:
        _table(f"report of {_shown(results)}", _summary_rows(summary))

    def draw():
        from .plot import plot_summary

        return plot_summary(rows, task=task)

    _picture(plot, draw)


def _demo_rows(res) -> list[tuple[str, str]]:
    """The demo's summary table: one row per pipeline step."""
    s, f, d, v, p = res.subset, res.formation, res.discs, res.verdict, res.plan
    t = res.timings
    return [
        ("object", f"L-bracket, {len(res.shape.exterior)} vertices, area {res.shape.area:.3g}"),
        ("convex subset", f"W = {s.width:.4g} ({s.method}); optimum in "
                          f"[{s.bounds[0]:.4g}, {s.bounds[1]:.4g}]  [{t['subset']:.2f} s]"),
        ("formation", f"{f.n} robots of radius {f.radius:g} (bound {f.n_min_bound}), "
                      f"{res.capture.reason}  [{t['formation']:.2f} s]"),
        ("capturing discs", f"{len(d.radii)} maximal discs, smallest radius "
                            f"{d.min_radius:.3g}  [{t['discs']:.2f} s]"),
        ("verify", f"{v.status}: {v.detail}  [{t['verify']:.2f} s]"),
        ("transport", f"{'reached the goal' if p else p.reason}: {p.steps} ICD sets, "
                      f"OMPL {p.ompl_time:.2f} s  [{t['transport']:.2f} s]"),
    ] + ([] if res.execution is None else [_demo_execution_row(res.execution, t["simulate"])])


def _demo_execution_row(e, seconds: float) -> tuple[str, str]:
    """The demo's simulated execution: outcome, final error, lapses."""
    return ("simulated execution",
            f"{e.reason} (feedback and squeeze; sensing noise, disturbances): final error "
            f"{e.final_error[0]:.3g} and {np.degrees(e.final_error[1]):.2f} deg, "
            f"{len(e.lapses)} capture lapses, {e.duration:.1f} s simulated  [{seconds:.2f} s]")


@cli.command("demo", short_help="the whole pipeline on a built-in object")
@click.option("--out", type=_OutputFolder(), default="corral-demo", show_default=True,
              metavar="FOLDER", help="folder for demo.png and transport.gif")
@click.option("--gif/--no-gif", default=True, show_default=True,
              help="also write the transport animation")
@click.option("--simulate/--no-simulate", "execute", default=False, show_default=True,
              help="also execute the plan in the physics engine (about 20 s more; "
                   "execution.png, and execution.gif with --gif)")
@_JSON
def demo_cmd(out, gif, execute, json_out):
    """Run the whole pipeline on a built-in object; print a summary, write pictures.

    Exit 0 when the formation captures and the transport reaches its goal
    (and, with --simulate, the execution arrives).
    """
    from .demo import run
    from .plot import draw_demo

    steps = "subset, formation, discs, verify, transport" + (", simulation" if execute else "")
    with _spinner(f"running the pipeline: {steps}..."):
        res = run(simulate=execute)
    if json_out:
        _print_json(res.to_dict())
    else:
        _table("corral demo", _demo_rows(res))
    out.mkdir(exist_ok=True)
    _picture(out / "demo.png", lambda: draw_demo(res), tight=False)   # laid out to its size
    if gif and res.plan:
        from .plot import animate_plan

        _animation(out / "transport.gif", animate_plan, res.plan)
    if res.execution is not None:
        from .plot import plot_execution

        _picture(out / "execution.png", lambda: plot_execution(res.execution))
        if gif:
            from .plot import animate_execution

            _animation(out / "execution.gif", animate_execution, res.execution)
    arrived = res.execution is None or bool(res.execution)
    _exit(EXIT_YES if res.capture and res.plan and arrived else EXIT_NO)


@cli.command("serve", short_help="the interactive playground in the browser")
@click.argument("shape", type=_INPUT, required=False)
@click.option("--robots", type=_INPUT, metavar="FILE",
              help=f"robot centers, {_ROBOTS_SCHEMA} (default: the fewest-robot formation)")
@click.option("--radius", type=_Number(0.0), metavar="R",
              help="robot radius r >= 0 (default: a 20th of the shape's extent)")
@click.option("--port", type=click.IntRange(0, 65535), default=8765, show_default=True,
              help="the local port (0: a free one)")
@click.option("--out", type=_OutputFolder(), default="corral-scene", show_default=True,
              metavar="FOLDER", help="folder the page's export writes into")
@click.option("--show/--no-show", default=False, show_default=True,
              help="open the page in the default browser")
@_reader_options
def serve_cmd(shape, robots, radius, port, out, show, reader):
    """Serve the playground on http://127.0.0.1:PORT/ until Ctrl-C.

    SHAPE is a shape file or the name of an example (corral.examples); the
    default is the L shape.  Exit 0 after Ctrl-C, 2 bad input.
    """
    from .serve import serve

    obj = None
    if shape is not None:
        from .examples import catalogue

        examples = catalogue() if not shape.exists() else {}
        obj = examples[str(shape)] if str(shape) in examples else _read_shape(shape, reader)
    P = None if robots is None else _read_robots(robots)
    serve(obj, robots=P, radius=radius, port=port, out=out, show=show,
          ready=lambda url: _say(f"corral playground at {url} (Ctrl-C to stop)"))


def main(argv=None) -> int:
    """Run the ``corral`` command line on ``argv`` (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code (see the module's table); nothing is raised.

    Examples
    --------
    >>> main(["no-such-command"])  # the one-line message goes to stderr
    2
    """
    return cli.main(args=argv, prog_name="corral", standalone_mode=False)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
