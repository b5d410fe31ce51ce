"""The ``corral`` command line: parse, call the public functions, write files.

Exit codes: 0 ok / captured / caged, 1 not captured / escapes / no plan,
2 bad input (message, no traceback), 3 verify could not decide.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Optional

import numpy as np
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


@app.command("formation")
def formation_cmd(
    shape: Path,
    radius: float = typer.Option(..., "--radius", help="robot radius r >= 0"),
    strategy: str = typer.Option("fewest", help="enclosing-circle | subset-circle | hull | fewest"),
    n: Optional[int] = typer.Option(None, "--n", help="number of robots (default: fewest)"),
    clearance: float = typer.Option(0.0, help="extra distance between robots and object"),
    json_out: JsonOut = False,
    plot: PlotOut = None,
    svg_id: SvgId = None, svg_index: SvgIndex = None, tolerance: Flatten = None,
    pixel_size: PixelSize = None, foreground: Foreground = None,
):
    """Robot positions that capture SHAPE (every one passes the capture check)."""
    from .formation import formation

    obj = _load_shape(shape, svg_id, svg_index, tolerance, pixel_size, foreground)
    with console.status(f"formation ({strategy})..."):
        f = formation(obj, radius, strategy=strategy, n=n, clearance=clearance)
    if plot:
        from ._plot_formation import plot_formation
        from .plotting import save

        save(plot_formation(obj, f)["ax"], plot)
    if json_out:
        _print_json(f.to_dict())
    else:
        console.print(_table(f"formation of {shape}", [
            ("strategy", f.strategy),
            ("robots", f"{f.n} (lower bound {f.n_min_bound})"),
            ("width W", f"{f.width:.6g}"),
            ("smallest gap margin", f"{f.margin:.6g}"),
            ("capture", f.capture.reason),
        ]))


@app.command("discs")
def discs_cmd(
    shape: Path,
    robots: Optional[Path] = typer.Option(
        None, "--robots", help="JSON [[x, y], ...] or a formation's JSON; default: the "
        "formation with the largest discs (best_cage)"),
    radius: float = typer.Option(..., "--radius", help="robot radius r >= 0"),
    maximal: bool = typer.Option(False, "--maximal", help="unequal, maximal discs"),
    n: Optional[int] = typer.Option(None, "--n", help="without --robots: number of robots"),
    json_out: JsonOut = False,
    plot: PlotOut = None,
    svg_id: SvgId = None, svg_index: SvgIndex = None, tolerance: Flatten = None,
    pixel_size: PixelSize = None, foreground: Foreground = None,
):
    """Independent capturing discs: each robot may move anywhere in its disc."""
    from .discs import best_cage, capturing_discs

    obj = _load_shape(shape, svg_id, svg_index, tolerance, pixel_size, foreground)
    with console.status("capturing discs..."):
        if robots is None:
            d = best_cage(obj, radius, n=n, maximal=maximal)
        else:
            d = capturing_discs(obj, _load_robots(robots), radius, maximal=maximal)
    if plot:
        from ._plot_formation import plot_discs
        from .plotting import save

        save(plot_discs(obj, d)["ax"], plot)
    if json_out:
        _print_json(d.to_dict())
    else:
        console.print(_table("capturing discs", [
            ("kind", "maximal" if maximal else "uniform"),
            ("robots", str(len(d.radii))),
            ("smallest radius", f"{d.min_radius:.6g}"),
            ("sum of radii", f"{float(d.radii.sum()):.6g}"),
        ]))


def _parse_pose(text: str):
    try:
        q = [float(v) for v in text.split(",")]
    except ValueError:
        raise typer.BadParameter(f"--goal must be x,y,theta, got {text!r}") from None
    if len(q) != 3:
        raise typer.BadParameter(f"--goal must be x,y,theta, got {text!r}")
    return q


@app.command("verify")
def verify_cmd(
    shape: Path,
    robots: Path = typer.Option(..., "--robots", help="JSON [[x, y], ...] robot centers"),
    radius: float = typer.Option(0.0, "--radius", help="robot radius r >= 0"),
    resolution: int = typer.Option(32, "--resolution", help="initial rotation slices"),
    budget: int = typer.Option(6000, "--budget", help="largest number of slices"),
    json_out: JsonOut = False,
    plot: PlotOut = None,
    gif: Optional[Path] = typer.Option(None, "--gif", help="write a GIF of the escape"),
    svg_id: SvgId = None, svg_index: SvgIndex = None, tolerance: Flatten = None,
    pixel_size: PixelSize = None, foreground: Foreground = None,
):
    """Prove ROBOTS cage SHAPE, or find an escape (exit 0 caged, 1 escapes, 3 unknown)."""
    from rich.progress import Progress

    from .verify import verify

    obj = _load_shape(shape, svg_id, svg_index, tolerance, pixel_size, foreground)
    P = _load_robots(robots)
    with Progress(console=err_console, transient=True) as bar:
        task = bar.add_task("slicing the configuration space", total=budget)
        v = verify(obj, P, radius, resolution=resolution, budget=budget,
                   progress=lambda done, total: bar.update(task, completed=done, total=total))
    if plot:
        from ._plot_verify import plot_verdict
        from .plotting import save

        save(plot_verdict(obj, P, radius, v), plot)
    if gif:
        if v.status == "escapes":
            from ._plot_verify import animate_escape

            animate_escape(obj, P, radius, v, gif)
        else:
            err_console.print(f"no escape to animate ({v.status}); {gif} not written")
    if json_out:
        _print_json(v.to_dict())
    else:
        colour = {"caged": "green", "escapes": "red"}.get(v.status, "yellow")
        console.print(_table("verify", [
            ("verdict", f"[{colour}]{v.status}[/]"),
            ("reason", v.reason),
            ("slices", v.slices),
            ("finest interval", f"{np.degrees(v.finest):.3g} deg"),
            ("path poses", len(v.path)),
            ("time", f"{v.elapsed:.3f} s"),
        ]))
    raise typer.Exit({"caged": 0, "escapes": 1}.get(v.status, 3))


@app.command("transport")
def transport_cmd(
    shape: Path,
    goal: str = typer.Option(..., "--goal", help="x,y,theta"),
    radius: float = typer.Option(..., "--radius", help="robot radius r >= 0"),
    robots: Optional[int] = typer.Option(None, "--robots", help="number of robots"),
    obstacles: Optional[Path] = typer.Option(None, "--obstacles", help="JSON list of polygons"),
    speed: float = typer.Option(1.0, help="largest robot speed"),
    planner_time: float = typer.Option(2.0, "--planner-time", help="OMPL budget (s)"),
    seed: int = typer.Option(0, help="planner seed"),
    gif: Optional[Path] = typer.Option(None, "--gif", help="write an animation"),
    json_out: JsonOut = False,
    plot: PlotOut = None,
    svg_id: SvgId = None, svg_index: SvgIndex = None, tolerance: Flatten = None,
    pixel_size: PixelSize = None, foreground: Foreground = None,
):
    """Carry SHAPE to GOAL inside a moving cage of capturing discs (exit 1: no plan)."""
    from .transport import plan_transport

    obj = _load_shape(shape, svg_id, svg_index, tolerance, pixel_size, foreground)
    obs = []
    if obstacles:
        try:
            obs = json.loads(Path(obstacles).read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise typer.BadParameter(f"cannot read obstacles from {obstacles}: {exc}") from None
    from rich.progress import Progress

    with Progress(console=err_console, transient=True) as bar:
        task = bar.add_task("moving cage", total=5)

        def step(done, total, stage):
            bar.update(task, completed=done, total=total, description=stage)

        plan = plan_transport(obj, _parse_pose(goal), radius=radius, n_robots=robots,
                              obstacles=obs, speed=speed, planner_time=planner_time, seed=seed,
                              progress=step)
        bar.update(task, description="validating the plan")
        check = plan.validate() if plan else None
    if plot:
        from ._plot_transport import plot_plan
        from .plotting import save

        save(plot_plan(plan), plot)
    if gif and plan:
        from ._plot_transport import animate_plan

        with console.status("writing the animation..."):
            animate_plan(plan, gif)
    if json_out:
        _print_json(plan.to_dict())
    else:
        rows = plan.summary() + [("validate", check.reason if check else "-")]
        console.print(_table("moving cage", rows))
    raise typer.Exit(0 if plan else 1)


@app.command("demo")
def demo_cmd(
    out: Path = typer.Option(Path("corral-demo"), "--out", help="folder for the pictures"),
    gif: bool = typer.Option(True, "--gif/--no-gif", help="also write the transport GIF"),
    json_out: JsonOut = False,
):
    """Run the whole pipeline on a built-in object; write pictures, print a summary."""
    from .demo import run
    from .plotting import draw_demo, save

    with console.status("running the pipeline: subset, formation, discs, verify, transport..."):
        res = run()
    out.mkdir(parents=True, exist_ok=True)
    with console.status("drawing..."):
        png = save(draw_demo(res), out / "demo.png")
        files = [png]
        if gif and res.plan:
            from ._plot_transport import animate_plan

            files.append(animate_plan(res.plan, out / "transport.gif"))
    if json_out:
        _print_json(res.to_dict())
    else:
        console.print(_table("corral demo", [*res.rows, ("pictures", ", ".join(files))]))
    raise typer.Exit(0 if res.capture and res.plan else 1)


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
