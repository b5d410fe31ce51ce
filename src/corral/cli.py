"""The ``corral`` command line: parse, call the public functions, write files.

Exit codes: 0 ok / captured, 1 not captured, 2 bad input (message, no traceback).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Optional

import typer
from rich.console import Console
from rich.table import Table

from .errors import CorralError

app = typer.Typer(add_completion=False, no_args_is_help=True,
                  help="Capture (caging) of planar objects by disc-shaped robots.")
console = Console()
err_console = Console(stderr=True)


def _load_shape(path: Path, **options):
    from .readers import read_shape

    return read_shape(path, **options)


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
def width_cmd(shape: Path, json_out: bool = typer.Option(False, "--json", help="JSON on stdout")):
    """The width W of SHAPE (minimum of its diameter function)."""
    from .width import width

    w = width(_load_shape(shape))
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
    json_out: bool = typer.Option(False, "--json", help="JSON on stdout"),
    plot: Optional[Path] = typer.Option(None, "--plot", help="write a PNG"),
):
    """Check the capture condition for ROBOTS around SHAPE (exit 1 if not captured)."""
    from .capture import check_capture

    obj = _load_shape(shape)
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
        app(standalone_mode=False)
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


if __name__ == "__main__":  # pragma: no cover
    main()
