"""The ``corral`` command line: parse, call the public functions, write files.

Exit codes: 0 ok / captured, 1 not captured, 2 bad input (message, no traceback).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Optional

import typer
from rich.console import Console
from rich.table import Table

from .errors import CorralError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Capture (caging) of planar objects by disc-shaped robots.")
console = Console()
err_console = Console(stderr=True)


# reader options shared by every command that reads a shape
SvgId = Annotated[Optional[str], typer.Option("--svg-id", help="SVG: the path's id")]
SvgIndex = Annotated[Optional[int], typer.Option("--svg-index", help="SVG: the path's index")]
Flatten = Annotated[Optional[float], typer.Option("--tolerance", help="SVG: curve flattening tolerance")]
PixelSize = Annotated[Optional[float], typer.Option("--pixel-size", help="image: pixel size in world units")]
Foreground = Annotated[Optional[str], typer.Option("--foreground", help="image: auto|dark|light|<value>")]
JsonOut = Annotated[bool, typer.Option("--json", help="print the result as JSON")]
PlotOut = Annotated[Optional[Path], typer.Option("--plot", help="write a PNG")]


def _load_shape(path: Path, svg_id=None, svg_index=None, tolerance=None, pixel_size=None,
                foreground=None):
    from .readers import read_shape

    return read_shape(path, path_id=svg_id, index=svg_index, tolerance=tolerance,
                      pixel_size=pixel_size, foreground=foreground)


def _load_robots(path: Path):
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise typer.BadParameter(f"cannot read robots from {path}: {exc}") from None
    if isinstance(data, dict):
        data = data.get("robots", data)
    return data


def _print_json(obj) -> None:
    sys.stdout.write(json.dumps(obj, indent=2) + "\n")


def _table(title: str, rows) -> Table:
    t = Table(title=title, show_header=False)
    t.add_column(style="bold")
    t.add_column()
    for k, v in rows:
        t.add_row(str(k), str(v))
    return t


@app.command("width")
def width_cmd(shape: Path, json_out: JsonOut = False, svg_id: SvgId = None,
              svg_index: SvgIndex = None, tolerance: Flatten = None,
              pixel_size: PixelSize = None, foreground: Foreground = None):
    """The width W of SHAPE (minimum of its diameter function)."""
    from .width import width

    w = width(_load_shape(shape, svg_id, svg_index, tolerance, pixel_size, foreground))
    if json_out:
        _print_json(w.to_dict())
    else:
        console.print(_table(f"width of {shape}", [
            ("W", f"{w.value:.12g}"),
            ("angle", f"{w.angle:.12g} rad"),
            ("edge", w.edge.tolist()),
            ("vertex", w.vertex.tolist()),
        ]))


@app.command("check")
def check_cmd(
    shape: Path,
    robots: Path = typer.Option(..., "--robots", help="JSON [[x, y], ...] in cycle order"),
    radius: float = typer.Option(0.0, "--radius", help="robot radius r >= 0"),
    json_out: JsonOut = False,
    plot: PlotOut = None,
    svg_id: SvgId = None, svg_index: SvgIndex = None, tolerance: Flatten = None,
    pixel_size: PixelSize = None, foreground: Foreground = None,
):
    """Check the capture condition for ROBOTS around SHAPE (exit 1 if not captured)."""
    from .capture import check_capture

    obj = _load_shape(shape, svg_id, svg_index, tolerance, pixel_size, foreground)
    P = _load_robots(robots)
    res = check_capture(obj, P, radius)
    if plot:
        from .plotting import plot_capture, save

        save(plot_capture(obj, P, radius, res), plot)
    if json_out:
        _print_json(res.to_dict())
    else:
        console.print(_table("capture check", [
            ("verdict", "[green]captured[/]" if res else f"[red]{res.reason}[/]"),
            ("detail", res.detail),
            ("W + 2r", f"{res.width + 2 * res.radius:.6g}"),
            ("largest gap", f"{res.gaps.max():.6g} (gap {int(res.gaps.argmax())})"),
            ("smallest margin", f"{res.margins.min():.6g} (gap {res.worst})"),
        ]))
    raise typer.Exit(0 if res else 1)


@app.command("subset")
def subset_cmd(
    shape: Path,
    method: str = typer.Option("best", help="best | partition | optimal-partition | optimize"),
    seed: int = typer.Option(0, help="seed of the local search"),
    json_out: JsonOut = False,
    plot: PlotOut = None,
    svg_id: SvgId = None, svg_index: SvgIndex = None, tolerance: Flatten = None,
    pixel_size: PixelSize = None, foreground: Foreground = None,
):
    """The widest convex subset of SHAPE found, with certified bounds on the optimum."""
    from .subsets import convex_subset

    obj = _load_shape(shape, svg_id, svg_index, tolerance, pixel_size, foreground)
    with console.status(f"convex subset ({method})..."):
        res = convex_subset(obj, method, rng=seed)
    if plot:
        from ._plot_subsets import plot_subset
        from .plotting import save

        save(plot_subset(obj, res)["ax"], plot)
    if json_out:
        _print_json(res.to_dict())
    else:
        console.print(_table(f"convex subset of {shape}", [
            ("method", res.method),
            ("width W", f"{res.width:.6g}"),
            ("optimum W* in", f"[{res.bounds[0]:.6g}, {res.bounds[1]:.6g}] (2R, 3R)"),
            ("certified W / W* >=", f"{res.fraction:.3f}"),
            ("vertices", str(len(res.polygon))),
        ]))


@app.command("demo")
def demo_cmd(
    out: Path = typer.Option(Path("corral-demo"), "--out", help="folder for the pictures"),
    json_out: bool = typer.Option(False, "--json", help="JSON on stdout"),
):
    """Run the whole pipeline on a built-in object; write pictures, print a summary."""
    from .demo import run
    from .plotting import plot_capture, save

    with console.status("running the demo pipeline..."):
        res = run()
        out.mkdir(parents=True, exist_ok=True)
        png = save(plot_capture(res.shape, res.robots, res.radius, res.capture),
                   out / "demo.png")
    if json_out:
        _print_json(res.to_dict())
    else:
        console.print(_table("corral demo", [*res.rows, ("picture", png)]))
    raise typer.Exit(0 if res.capture else 1)


def main() -> None:
    """Entry point of the ``corral`` script: bad input exits 2 without a traceback."""
    try:
        rc = app(standalone_mode=False)
    except CorralError as exc:
        err_console.print(f"[red]error:[/] {exc}")
        sys.exit(2)
    except (typer.BadParameter, FileNotFoundError, IsADirectoryError) as exc:
        err_console.print(f"[red]error:[/] {exc}")
        sys.exit(2)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except Exception as exc:  # click usage errors
        import click

        if isinstance(exc, click.exceptions.ClickException):
            exc.show()
            sys.exit(2)
        if isinstance(exc, click.exceptions.Abort):
            sys.exit(130)
        raise
    sys.exit(rc if isinstance(rc, int) else 0)


if __name__ == "__main__":  # pragma: no cover
    main()
