"""The playground: corral in the browser (``corral serve``).

A local web page where robots are points to drag around an object while the
capture verdict, the gaps coloured by their margin, the convex subset ``B``
and its width ``W`` follow live; buttons ask for a formation, capturing
discs, :func:`~corral.verify` (its escape path animated), a moving-cage
transport to a clicked goal among drawn obstacles and its simulated
execution, and the scene is exported as the files the command line reads.

Why Bokeh (a Bokeh server application): every callback is Python on the
server, so the page calls corral's public functions directly and no
JavaScript is written for it; its drawing tools do what the playground
needs out of the box (``PointDrawTool``: add, drag and delete points;
``PolyDrawTool``: draw polygons); its JavaScript and CSS ship inside the
Python package and the server serves them itself (``resources="server"``),
so the page works without a network; and it is a mature, maintained
NumFOCUS project with a stable server API.  Panel would add a layer on top
of the same library; Dash and Streamlit have no drag-a-point tool without
custom JavaScript (Streamlit also reruns the whole script on every event).

:func:`make_document` builds the page on any Bokeh document (tests call it
without a browser or a server); :func:`serve` runs a
:class:`bokeh.server.server.Server` on ``127.0.0.1``.  Bokeh is imported
only inside these functions; without it they raise
:class:`~corral.errors.MissingDependencyError`.

Long work (formation, discs, verify, transport, simulation) runs in a worker
thread, one job at a time per page, with a busy message and its progress in
the page; a bad input or a failed request shows a one-line message, never a
traceback.

Examples
--------
>>> from corral.serve import scene_files
>>> files = scene_files([[0, 0], [1, 0], [1, 1], [0, 1]], [[-1, -1], [2, -1], [2, 2], [-1, 2]])
>>> sorted(files)
['obstacles.json', 'robots.json', 'shape.json']
>>> files["robots.json"]["robots"][0]
[-1.0, -1.0]
"""

from __future__ import annotations

import base64
import functools
import json
import math
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from .errors import CorralError, InvalidParameterError, MissingDependencyError

__all__ = ["EXAMPLE", "FRAMES", "FRAME_MS", "Playground", "UPLOAD_SUFFIXES", "make_document",
           "scene_files", "serve"]

#: The example shown when the page opens without a shape.
EXAMPLE = "l_shape"
#: The number of frames of an animation (escape, transport, execution).
FRAMES = 60
#: Milliseconds between two frames of an animation.
FRAME_MS = 60
#: Suffixes an uploaded shape file may have (those :func:`corral.read_shape` reads).
UPLOAD_SUFFIXES = (".json", ".wkt", ".geojson", ".svg", ".png", ".jpg", ".jpeg", ".bmp",
                   ".tif", ".tiff", ".gif")
_BOKEH_MIN = (3, 4)
_PLOT_NAME = "corral-plot"
_VERDICT_COLORS = {True: "#1a9641", False: "#d7191c", None: "#b8860b"}


def _bokeh():
    """The bokeh package, or a clear error naming the extra to install."""
    try:
        import bokeh
    except ImportError:
        raise MissingDependencyError(
            "corral serve needs bokeh >= 3.4: pip install 'corral[serve]'") from None
    version = tuple(int(v) for v in bokeh.__version__.split(".")[:2] if v.isdigit())
    if version < _BOKEH_MIN:
        raise MissingDependencyError(
            f"corral serve needs bokeh >= 3.4, found {bokeh.__version__}: "
            "pip install 'corral[serve]'")
    return bokeh


# ----------------------------------------------------------------------------- pure helpers


def scene_files(shape, robots, obstacles=()) -> dict[str, dict]:
    """The scene as the JSON documents the command line reads.

    Parameters
    ----------
    shape : (m, 2) array_like, shapely.Polygon or Shape
        The object (``SHAPE`` of every command).
    robots : (n, 2) array_like
        Robot centers (``--robots``).
    obstacles : sequence of (k, 2) array_like
        Obstacle polygons (``--obstacles``).

    Returns
    -------
    dict of str to dict
        ``{"shape.json": {"exterior": ..., "holes": ...}, "robots.json":
        {"robots": ...}, "obstacles.json": {"obstacles": ...}}``.

    Examples
    --------
    >>> scene_files([[0, 0], [1, 0], [0, 1]], [])["shape.json"]["holes"]
    []
    """
    from .shapes import as_shape

    P = np.asarray(robots, dtype=float).reshape(-1, 2)
    return {
        "shape.json": as_shape(shape).to_dict(),
        "robots.json": {"robots": P.tolist()},
        "obstacles.json": {"obstacles": [np.asarray(o, dtype=float).tolist()
                                         for o in obstacles]},
    }


def _rings_xy(shape) -> tuple[list, list]:
    """``xs, ys`` of one polygon with holes, in Bokeh's multi-polygon nesting."""
    rings = [shape.exterior, *shape.holes]
    return ([[[r[:, 0].tolist() for r in rings]]], [[[r[:, 1].tolist() for r in rings]]])


def _extent(shape) -> float:
    x0, y0, x1, y1 = shape.bounds
    return float(max(x1 - x0, y1 - y0))


def _nice(value: float) -> float:
    """``value`` rounded down to 1, 2 or 5 times a power of ten."""
    if value <= 0:
        return 0.0
    e = 10.0 ** math.floor(math.log10(value))
    return max(m * e for m in (1, 2, 5) if m * e <= value)


def _default_radius(shape) -> float:
    """A robot radius that suits the object's size (a 20th of its extent, rounded)."""
    return _nice(_extent(shape) / 20)


def _html_escape(text) -> str:
    import html

    return html.escape(str(text))


def _message(exc: BaseException) -> str:
    """One line for an error shown in the page."""
    if isinstance(exc, CorralError):
        return " ".join(str(exc).split())
    return f"internal error ({type(exc).__name__}: {' '.join(str(exc).split())})"


# ----------------------------------------------------------------------------- the page


class Playground:
    """The models and state of one playground page (one per browser tab).

    Build it with :func:`make_document`.  Every widget callback is also a
    method, so tests drive the page without a browser: :meth:`load_example`,
    :meth:`set_robots`, :meth:`set_radius`, :meth:`place_formation`,
    :meth:`find_discs`, :meth:`run_verify`, :meth:`run_transport`,
    :meth:`run_simulation`, :meth:`upload`, :meth:`export`.

    Parameters
    ----------
    doc : bokeh.document.Document
        The document the page is built on.
    shape : Shape, optional
        The object; default the example :data:`EXAMPLE`.
    robots : (n, 2) array_like, optional
        Robot centers; default the fewest-robot formation.
    radius : float, optional
        Robot radius; default a 20th of the object's extent, rounded.
    out : str or os.PathLike, optional
        Folder the export writes into (default: a new temporary folder, made
        at the first export).
    threaded : bool
        Run long work in a worker thread (a server page); False runs it at
        once and shows an animation's last frame (tests).
    files_url : str, optional
        The URL under which the server serves ``out`` (links in the page).
    """

    def __init__(self, doc, *, shape=None, robots=None, radius=None, out=None,
                 threaded: bool = True, files_url: str | None = None):
        _bokeh()
        from . import examples

        self.doc = doc
        self.threaded = threaded
        self.files_url = files_url
        self.out = None if out is None else Path(out)
        self._catalogue = examples.catalogue()
        self._pool = ThreadPoolExecutor(max_workers=1) if threaded else None
        self._busy = False
        self._frames: list = []
        self._frame = 0
        self._anim_cb = None
        self._loading = False
        self._version = 0  # counts the changes of the scene (a job's result may be stale)
        self.shape = None
        self.radius = 0.0
        self.capture = None
        self.plan = None
        self._build()
        if shape is None:
            self.load_example(EXAMPLE, robots=robots, radius=radius)
        else:
            from .shapes import as_shape

            self._load(as_shape(shape), robots=robots, radius=radius, name="given shape")
        doc.add_root(self.layout)
        doc.title = "corral playground"
        doc.on_session_destroyed(lambda context: self.close())

    # ------------------------------------------------------------------ construction

    def _build(self) -> None:
        from bokeh.layouts import column, row
        from bokeh.models import (
            Button,
            CheckboxGroup,
            ColumnDataSource,
            Div,
            FileInput,
            PointDrawTool,
            PolyDrawTool,
            Range1d,
            Select,
            Slider,
            Spinner,
        )
        from bokeh.plotting import figure

        from .formation import STRATEGIES

        src = ColumnDataSource
        self.shape_src = src(data={"xs": [], "ys": []})
        self.subset_src = src(data={"x": [], "y": []})
        self.gaps_src = src(data={"x0": [], "y0": [], "x1": [], "y1": [], "color": [],
                                  "margin": []})
        self.robots_src = src(data={"x": [], "y": []})
        self.discs_src = src(data={"x": [], "y": [], "rho": []})
        self.obstacles_src = src(data={"xs": [], "ys": []})
        self.goal_src = src(data={"x": [], "y": []})
        self.ghost_src = src(data={"xs": [], "ys": []})
        self.moving_src = src(data={"xs": [], "ys": []})
        self.moving_robots_src = src(data={"x": [], "y": []})
        self.trace_src = src(data={"x": [], "y": []})

        p = figure(name=_PLOT_NAME, frame_width=620, frame_height=620,
                   x_range=Range1d(-1, 1), y_range=Range1d(-1, 1),
                   tools="pan,wheel_zoom,reset,save", active_scroll="wheel_zoom",
                   toolbar_location="above", output_backend="canvas")
        p.grid.grid_line_alpha = 0.3
        p.multi_polygons("xs", "ys", source=self.shape_src, fill_color="#9ecae1",
                         line_color="#3182bd", legend_label="object")
        p.patch("x", "y", source=self.subset_src, fill_color="#74c476", fill_alpha=0.45,
                line_color="#238b45", legend_label="convex subset B")
        p.patches("xs", "ys", source=self.ghost_src, fill_alpha=0.0, line_color="#6a51a3",
                  line_dash="dashed", legend_label="goal")
        obstacles = p.patches("xs", "ys", source=self.obstacles_src, fill_color="#636363",
                              fill_alpha=0.6, line_color="#252525", legend_label="obstacles",
                              name="obstacles")
        p.circle("x", "y", radius="rho", source=self.discs_src, fill_color="#fdae6b",
                 fill_alpha=0.25, line_color="#e6550d", line_dash="dashed",
                 legend_label="capturing discs")
        p.segment("x0", "y0", "x1", "y1", source=self.gaps_src, line_color="color",
                  line_width=3, legend_label="gaps (colour: margin)")
        p.line("x", "y", source=self.trace_src, line_color="#756bb1", line_width=2,
               legend_label="path")
        p.multi_polygons("xs", "ys", source=self.moving_src, fill_color="#bcbddc",
                         fill_alpha=0.6, line_color="#54278f")
        self.moving_discs = p.circle("x", "y", radius=0.0, source=self.moving_robots_src,
                                     fill_color="#969696", fill_alpha=0.5, line_color="#252525")
        self.robot_discs = p.circle("x", "y", radius=0.0, source=self.robots_src,
                                    fill_color="#fd8d3c", fill_alpha=0.35, line_color="#a63603")
        robots = p.scatter("x", "y", source=self.robots_src, size=11, color="#a63603",
                           name="robots",
                           legend_label="robots (drag, click to add)")
        goal = p.scatter("x", "y", source=self.goal_src, size=16, marker="star",
                         color="#6a51a3")
        p.legend.location = "top_left"
        p.legend.click_policy = "hide"
        p.legend.label_text_font_size = "9pt"
        p.legend.background_fill_alpha = 0.6
        draw_robots = PointDrawTool(renderers=[robots], add=True, drag=True,
                                    description="robots: click to add, drag, Backspace deletes")
        draw_goal = PointDrawTool(renderers=[goal], num_objects=1,
                                  description="transport goal: click to place")
        draw_obstacles = PolyDrawTool(renderers=[obstacles],
                                      description="obstacles: press and hold at the first "
                                                  "corner, click the next ones, press and "
                                                  "hold at the last")
        p.add_tools(draw_robots, draw_goal, draw_obstacles)
        p.toolbar.active_tap = draw_robots
        p.toolbar.active_drag = draw_robots
        self.plot = p
        self.tools = {"robots": draw_robots, "goal": draw_goal, "obstacles": draw_obstacles}

        names = sorted(self._catalogue)
        self.example_select = Select(title="example shape", options=names, value=EXAMPLE,
                                     name="example")
        self.upload_input = FileInput(title="or upload a shape file",
                                      accept=",".join(UPLOAD_SUFFIXES), name="upload")
        self.radius_slider = Slider(title="robot radius r", start=0.0, end=1.0, step=0.01,
                                    value=0.1, name="radius")
        self.strategy_select = Select(title="strategy", options=list(STRATEGIES),
                                      value="fewest", name="strategy")
        self.n_spinner = Spinner(title="robots n (0: fewest)", low=0, high=200, step=1,
                                 value=0, name="n", width=120)
        self.formation_button = Button(label="place a formation", button_type="primary",
                                       name="formation")
        self.discs_select = Select(title="capturing discs", options=["uniform", "maximal"],
                                   value="maximal", name="discs-kind")
        self.discs_button = Button(label="capturing discs", name="discs")
        self.verify_button = Button(label="verify", button_type="warning", name="verify")
        self.goal_angle = Slider(title="goal angle (degrees)", start=-180, end=180, step=5,
                                 value=0, name="goal-angle")
        self.transport_button = Button(label="transport to the goal", name="transport")
        self.simulate_button = Button(label="simulate the transport", name="simulate")
        self.feedback_box = CheckboxGroup(labels=["simulate with feedback (slower)"],
                                          active=[], name="feedback")
        self.clear_button = Button(label="clear robots", name="clear-robots")
        self.clear_obstacles_button = Button(label="clear obstacles", name="clear-obstacles")
        self.export_button = Button(label="export the scene (JSON + PNG)", name="export")

        self.verdict_div = Div(text="", name="verdict", width=420)
        self.result_div = Div(text="", name="result", width=420)
        self.message_div = Div(text="", name="message", width=420)
        self.export_div = Div(text="", name="export-links", width=420)
        help_div = Div(width=420, text=(
            "<b>Robots</b>: with the robot tool, click to add one, drag to move it, "
            "select one and press Backspace to delete it.  <b>Goal</b>: pick the star "
            "tool and click.  <b>Obstacles</b>: pick the polygon tool, press and hold "
            "at the first corner, click the next ones, press and hold at the last "
            "(Esc ends a polygon too; select one and press Backspace to delete it)."))

        self.example_select.on_change("value", self._guard(
            lambda attr, old, new: self.load_example(new)))
        self.upload_input.on_change("value", self._guard(self._uploaded))
        self.radius_slider.on_change("value", self._guard(
            lambda attr, old, new: self.set_radius(new)))
        self.robots_src.on_change("data", self._guard(lambda attr, old, new: self._changed()))
        self.goal_src.on_change("data", self._guard(lambda attr, old, new: self._goal_moved()))
        self.goal_angle.on_change("value", self._guard(lambda attr, old, new: self._goal_moved()))
        self.obstacles_src.on_change("data", self._guard(
            lambda attr, old, new: self._clear_plan()))
        self.formation_button.on_click(self._guard(self.place_formation))
        self.discs_button.on_click(self._guard(self.find_discs))
        self.verify_button.on_click(self._guard(self.run_verify))
        self.transport_button.on_click(self._guard(self.run_transport))
        self.simulate_button.on_click(self._guard(self.run_simulation))
        self.clear_button.on_click(self._guard(lambda: self.set_robots(np.empty((0, 2)))))
        self.clear_obstacles_button.on_click(self._guard(
            lambda: self.obstacles_src.data.update(xs=[], ys=[])))
        self.export_button.on_click(self._guard(self.export))

        self.job_buttons = [self.formation_button, self.discs_button, self.verify_button,
                            self.transport_button, self.simulate_button]
        controls = column(
            self.verdict_div, self.message_div,
            row(self.example_select, self.upload_input),
            self.radius_slider,
            row(self.strategy_select, self.n_spinner), self.formation_button,
            row(self.discs_select, self.discs_button),
            self.verify_button,
            self.goal_angle, row(self.transport_button, self.simulate_button),
            self.feedback_box,
            row(self.clear_button, self.clear_obstacles_button),
            self.export_button, self.export_div, self.result_div, help_div,
        )
        self.layout = row(p, controls, name="playground")

    # ------------------------------------------------------------------ errors and jobs

    def _guard(self, fn):
        """``fn`` whose errors become a message in the page."""

        @functools.wraps(fn)
        def guarded(*args):
            try:
                return fn(*args)
            except Exception as exc:  # noqa: BLE001 - the page shows every failure
                self.say(_message(exc), error=True)

        return guarded

    def say(self, text: str, *, error: bool = False) -> None:
        """Show a one-line message (red for an error; empty text clears it)."""
        color = "#d7191c" if error else "#444444"
        label = "error: " if error else ""
        self.message_div.text = (f'<span class="corral-message" style="color:{color}">'
                                 f"{label}{_html_escape(text)}</span>" if text else "")

    def _job(self, label: str, work, done) -> None:
        """Run ``work(progress)`` (a worker thread on a server page), then ``done(result)``.

        ``progress(done, total)`` updates the busy message; an error of
        ``work`` or ``done`` becomes a message.
        """
        if self._busy:
            self.say(f"busy: wait for the running job to finish before {label}")
            return
        self._stop_animation()
        if not self.threaded:
            done(work(lambda *a, **k: None))
            return
        self._set_busy(True, label)
        doc, version = self.doc, self._version

        def progress(k, total, stage=None):
            frac = float(k) / float(total) if total else 0.0
            doc.add_next_tick_callback(functools.partial(self._progress, label, frac))

        def finish(result, error):
            self._set_busy(False)
            if error is not None:
                self.say(_message(error), error=True)
                return
            if self._version != version:
                self.say(f"the scene changed while {label} ran: ask again")
                return
            self.say("")
            try:
                done(result)
            except Exception as exc:  # noqa: BLE001
                self.say(_message(exc), error=True)

        def run():
            try:
                result, error = work(progress), None
            except Exception as exc:  # noqa: BLE001
                result, error = None, exc
            doc.add_next_tick_callback(functools.partial(finish, result, error))

        self._pool.submit(run)

    def _progress(self, label: str, frac: float) -> None:
        if self._busy:
            self.say(f"working: {label}... {100 * frac:.0f} %")

    def _set_busy(self, busy: bool, label: str = "") -> None:
        self._busy = busy
        for b in self.job_buttons:
            b.disabled = busy
        if busy:
            self.say(f"working: {label}...")

    def close(self) -> None:
        """Stop the worker thread (when the browser tab closes)."""
        if self._pool is not None:
            self._pool.shutdown(wait=False, cancel_futures=True)

    # ------------------------------------------------------------------ the scene

    @property
    def robots(self) -> np.ndarray:
        """The robot centers on the page, ``(n, 2)``."""
        d = self.robots_src.data
        return np.c_[np.asarray(d["x"], float), np.asarray(d["y"], float)].reshape(-1, 2)

    @property
    def obstacles(self) -> list[np.ndarray]:
        """The obstacle polygons drawn on the page (those of >= 3 corners)."""
        d = self.obstacles_src.data
        polys = [np.c_[np.asarray(x, float), np.asarray(y, float)]
                 for x, y in zip(d["xs"], d["ys"], strict=True)]
        return [q for q in polys if len(q) >= 3]

    @property
    def goal(self) -> np.ndarray | None:
        """The transport goal pose ``(x, y, theta)`` (the object's centroid at the
        clicked point), or None before a click."""
        d = self.goal_src.data
        if not len(d["x"]):
            return None
        theta = math.radians(float(self.goal_angle.value))
        c = np.asarray(self.shape.geometry.centroid.coords[0])
        rot = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
        x, y = np.array([float(d["x"][-1]), float(d["y"][-1])]) - rot @ c
        return np.array([x, y, theta])

    def load_example(self, name: str, *, robots=None, radius=None) -> None:
        """Show the example ``name`` of :func:`corral.examples.catalogue`."""
        if name not in self._catalogue:
            raise InvalidParameterError(
                f"example must be one of {', '.join(sorted(self._catalogue))}, got {name!r}")
        if self.example_select.value != name:
            self.example_select.value = name  # its callback loads it
            return
        self._load(self._catalogue[name], robots=robots, radius=radius, name=name)

    def upload(self, filename: str, content: bytes) -> None:
        """Read an uploaded shape file (any format :func:`corral.read_shape` reads)."""
        from .readers import read_shape

        name = Path(str(filename)).name or "upload"
        suffix = Path(name).suffix.lower()
        if suffix not in UPLOAD_SUFFIXES:
            raise InvalidParameterError(
                f"cannot read {name!r}: the file name must end in one of "
                f"{', '.join(UPLOAD_SUFFIXES)}")
        with tempfile.TemporaryDirectory() as folder:
            path = Path(folder) / f"upload{suffix}"
            path.write_bytes(content)
            try:
                shape = read_shape(path)
            except CorralError as exc:
                raise type(exc)(str(exc).replace(str(path), name)) from None
        self._load(shape, name=name)

    def _uploaded(self, attr, old, new) -> None:
        # the browser sets value, filename and mime type in this order: read them
        # once all are set (on the next tick of a server page)
        if self.threaded:
            self.doc.add_next_tick_callback(self._guard(self._read_upload))
        else:
            self._read_upload()

    def _read_upload(self) -> None:
        from bokeh.core.property.descriptors import UnsetValueError

        try:  # both are unset before the first upload
            value, filename = self.upload_input.value, self.upload_input.filename
        except UnsetValueError:
            return
        value = value[0] if isinstance(value, list) else value
        filename = (filename[0] if isinstance(filename, list) else filename) or "upload.json"
        if not value:
            return
        try:
            content = base64.b64decode(value, validate=True)
        except ValueError:
            raise InvalidParameterError(f"the upload of {filename!r} was not readable") from None
        self.upload(filename, content)

    def _load(self, shape, *, robots=None, radius=None, name: str) -> None:
        from .formation import formation

        self._stop_animation()
        self._loading = True
        try:
            self._reset(shape, radius)
        finally:
            self._loading = False
        note = ""
        if robots is None:
            try:
                robots = formation(shape, self.radius).robots
            except CorralError as exc:  # the shape is shown all the same
                robots, note = np.empty((0, 2)), f" (no formation: {_message(exc)})"
        self.say(f"loaded {name}{note}")
        self.set_robots(robots)
        self.check()  # also when the robots are the same as before

    def _reset(self, shape, radius) -> None:
        """Show ``shape`` and fit the view and the radius slider to it."""
        from ._checks import as_radius

        r = _default_radius(shape) if radius is None else as_radius(radius)
        self.shape, self.radius = shape, r
        self._version += 1
        self.shape_src.data = dict(zip(("xs", "ys"), _rings_xy(shape), strict=True))
        size = _extent(shape)
        end = max(_nice(size / 4) * 2, 2 * r, 1e-6)
        self.radius_slider.update(start=0.0, end=end, step=end / 200, value=r)
        self.robot_discs.glyph.radius = r
        self.moving_discs.glyph.radius = r
        x0, y0, x1, y1 = shape.bounds
        cx, cy, half = (x0 + x1) / 2, (y0 + y1) / 2, 1.3 * size + 4 * r
        self.plot.x_range.update(start=cx - half, end=cx + half)
        self.plot.y_range.update(start=cy - half, end=cy + half)
        for s in (self.goal_src, self.obstacles_src):
            s.data = {k: [] for k in s.data}
        self._clear_results()

    def set_robots(self, robots) -> None:
        """Put robots at ``robots`` ``(n, 2)`` (the page's verdict follows)."""
        from .shapes import as_points

        P = as_points(robots, name="robots") if len(robots) else np.empty((0, 2))
        self.robots_src.data = {"x": P[:, 0].tolist(), "y": P[:, 1].tolist()}  # -> _changed

    def set_radius(self, radius: float) -> None:
        """Set the robot radius (the slider)."""
        if self.radius_slider.value != radius:
            self.radius_slider.value = radius  # its callback comes back here
            return
        self.radius = float(radius)
        self.robot_discs.glyph.radius = self.radius
        self.moving_discs.glyph.radius = self.radius
        self._changed()

    def _changed(self) -> None:
        """Robots or radius moved: the live verdict, the gaps, B and W."""
        self._version += 1
        if self._loading:
            return
        self._stop_animation()
        self._clear_results()
        self.check()

    def _clear_results(self) -> None:
        for s in (self.discs_src, self.moving_src, self.moving_robots_src, self.trace_src):
            s.data = {k: [] for k in s.data}
        self.result_div.text = ""
        self.plan = None

    def _clear_plan(self) -> None:
        self._version += 1
        self.plan = None

    def check(self):
        """Check the capture condition for the robots on the page and show it.

        Returns
        -------
        CaptureResult or None
            None when there are fewer than two robots to judge.
        """
        from .capture import check_capture
        from .plot.shapes import GAP_COLORS, _gap_classes

        P = self.robots
        if len(P) < 1:
            self.capture = None
            self.gaps_src.data = {k: [] for k in self.gaps_src.data}
            self.verdict_div.text = self._verdict_html(None, "no robots: click to add some")
            return None
        res = check_capture(self.shape, P, self.radius)
        self.capture = res
        sub = np.asarray(res.subset)
        self.subset_src.data = {"x": sub[:, 0].tolist(), "y": sub[:, 1].tolist()}
        cyc = np.asarray(res.cycle if res.cycle is not None else np.arange(len(P)), int)
        margins = np.asarray(res.margins, float)
        if len(cyc) >= 2 and len(margins) == len(cyc):
            a, b = P[cyc], P[np.roll(cyc, -1)]
            limit = res.width + 2 * res.radius
            colors = [GAP_COLORS[c] for c in _gap_classes(margins, limit, None)]
            self.gaps_src.data = {"x0": a[:, 0].tolist(), "y0": a[:, 1].tolist(),
                                  "x1": b[:, 0].tolist(), "y1": b[:, 1].tolist(),
                                  "color": colors, "margin": margins.tolist()}
        else:
            self.gaps_src.data = {k: [] for k in self.gaps_src.data}
        self.verdict_div.text = self._verdict_html(res)
        return res

    def _verdict_html(self, res, text: str | None = None) -> str:
        if res is None:
            return f'<div class="corral-verdict">verdict: {_html_escape(text)}</div>'
        word = "captured" if res else f"not captured ({res.reason})"
        rows = [f'<b style="color:{_VERDICT_COLORS[bool(res)]}">verdict: {word}</b>',
                _html_escape(res.detail),
                f"W = {res.width:.4g}, r = {res.radius:.4g}, W + 2r = "
                f"{res.width + 2 * res.radius:.4g}, {len(self.robots)} robots"]
        if len(res.margins):
            rows.append(f"smallest margin W + 2r - gap: {float(np.min(res.margins)):.4g}")
        return '<div class="corral-verdict">' + "<br>".join(rows) + "</div>"

    def _result(self, title: str, lines, good: bool | None = None) -> None:
        color = _VERDICT_COLORS[good]
        body = "<br>".join(_html_escape(x) for x in lines)
        self.result_div.text = (f'<div class="corral-result"><b style="color:{color}">'
                                f"{_html_escape(title)}</b><br>{body}</div>")

    # ------------------------------------------------------------------ buttons

    def place_formation(self) -> None:
        """Place a formation (the strategy and n of the page)."""
        from .formation import formation

        shape, r = self.shape, self.radius
        strategy, n = self.strategy_select.value, int(self.n_spinner.value or 0) or None

        def done(f):
            self.set_robots(f.robots)
            self._result(f"formation ({f.strategy})", [
                f"{len(f.robots)} robots of radius {f.radius:g}; at least "
                f"{f.n_min_bound} are needed"], True)

        self._job("formation", lambda progress: formation(shape, r, strategy=strategy, n=n),
                  done)

    def find_discs(self) -> None:
        """Capturing discs around the robots (uniform or maximal)."""
        from .discs import capturing_discs

        shape, P, r = self.shape, self.robots, self.radius
        maximal = self.discs_select.value == "maximal"

        def done(d):
            c = np.asarray(d.centers)
            self.discs_src.data = {"x": c[:, 0].tolist(), "y": c[:, 1].tolist(),
                                   "rho": np.asarray(d.radii, float).tolist()}
            self._result(f"capturing discs ({'maximal' if maximal else 'uniform'})", [
                f"{len(d.radii)} discs, smallest radius {d.min_radius:.4g}: with one robot "
                "anywhere in each disc (the discs need not hold the robots as they are now) "
                "the object is captured"], True)

        self._job("capturing discs", lambda progress: capturing_discs(
            shape, P, r, maximal=maximal, progress=progress), done)

    def run_verify(self) -> None:
        """Ask :func:`corral.verify` for a proof or an escape (animated)."""
        from .verify import verify

        shape, P, r = self.shape, self.robots, self.radius

        def done(v):
            good = {"caged": True, "escapes": False}.get(v.status)
            self._result(f"verify: {v.status}", [
                f"{v.reason}: {v.detail}",
                f"{v.slices} orientation slices, {v.elapsed:.2f} s"], good)
            if v.status == "escapes" and len(v.path):
                path = np.asarray(v.path, float)
                idx = np.linspace(0, len(path) - 1, FRAMES).round().astype(int)
                frames = [(path[i], None) for i in idx]
                self._trace(path)
                self._animate(frames)

        self._job("verify", lambda progress: verify(shape, P, r, progress=progress), done)

    def run_transport(self) -> None:
        """Plan a moving cage to the clicked goal among the drawn obstacles (animated)."""
        from .transport import plan_transport

        goal = self.goal
        if goal is None:
            raise InvalidParameterError(
                "goal: pick the star tool and click where the object should go")
        shape, r, obstacles = self.shape, self.radius, self.obstacles
        n = int(self.n_spinner.value or 0) or None

        def done(plan):
            self.plan = plan
            if not plan:
                self._result(f"transport: no plan ({plan.reason})", [plan.detail], False)
                return
            self._result("transport: plan found", [
                f"{len(plan.disc_radii)} robots, {plan.steps} capturing-disc sets, path "
                f"length {plan.path_length:.3g}, smallest disc radius "
                f"{plan.min_disc_radius:.3g}"], True)
            ts = np.linspace(0.0, float(plan.duration), FRAMES)
            frames = [(plan.pose_at(t), plan.robots_at(t)) for t in ts]
            self._trace(np.asarray([f[0] for f in frames]))
            self._animate(frames)

        self._job("transport", lambda progress: plan_transport(
            shape, goal, r, n=n, obstacles=obstacles), done)

    def run_simulation(self) -> None:
        """Execute the last transport plan in the physics simulation (animated)."""
        from .simulate import simulate

        plan = self.plan
        if not plan:
            raise InvalidParameterError("simulate: plan a transport first")
        feedback = 0 in self.feedback_box.active

        def done(ex):
            distance, angle = np.asarray(ex.final_error, float)
            self._result(f"simulation ({'feedback' if feedback else 'open loop'}): {ex.reason}",
                         [ex.detail, f"final error {distance:.3g} (distance), "
                          f"{math.degrees(angle):.3g} deg; {len(ex.lapses)} capture lapses"],
                         bool(ex))
            poses, robots = np.asarray(ex.poses), np.asarray(ex.robots)
            idx = np.linspace(0, len(poses) - 1, FRAMES).round().astype(int)
            self._trace(poses)
            self._animate([(poses[i], robots[i]) for i in idx])

        self._job("simulation", lambda progress: simulate(plan, feedback=feedback), done)

    def export(self) -> dict[str, Path]:
        """Write the scene into the export folder: the CLI's JSON files and a PNG.

        Returns
        -------
        dict of str to Path
            The files written, by name.
        """
        from matplotlib.figure import Figure
        from matplotlib.patches import Polygon

        from .plot import plot_capture

        if self.out is None:
            self.out = Path(tempfile.mkdtemp(prefix="corral-scene-"))
        self.out.mkdir(parents=True, exist_ok=True)
        written = {}
        for name, data in scene_files(self.shape, self.robots, self.obstacles).items():
            path = self.out / name
            path.write_text(json.dumps(data, indent=1))
            written[name] = path
        ax = Figure(figsize=(7, 7)).add_subplot()
        if len(self.robots):
            plot_capture(self.shape, self.robots, self.radius, self.capture, ax=ax)
        else:
            from .plot import plot_shape

            plot_shape(self.shape, ax=ax)
        for q in self.obstacles:
            ax.add_patch(Polygon(q, closed=True, facecolor="#636363", alpha=0.6))
        ax.autoscale_view()
        ax.set_aspect("equal")
        path = self.out / "scene.png"
        ax.figure.savefig(path, dpi=100, bbox_inches="tight")
        written["scene.png"] = path
        links = []
        for name in written:
            where = (f'<a href="{self.files_url}/{name}" download="{name}">{name}</a>'
                     if self.files_url else _html_escape(written[name]))
            links.append(where)
        command = (f"corral check shape.json --robots robots.json --radius {self.radius:g}")
        self.export_div.text = ('<div class="corral-export">exported: ' + ", ".join(links)
                                + f"<br>then: <code>{_html_escape(command)}</code></div>")
        return written

    # ------------------------------------------------------------------ animation

    def _goal_moved(self) -> None:
        self._clear_plan()
        goal = self.goal
        if goal is None:
            self.ghost_src.data = {"xs": [], "ys": []}
            return
        moved = self.shape.moved(goal)
        self.ghost_src.data = {"xs": [moved.exterior[:, 0].tolist()],
                               "ys": [moved.exterior[:, 1].tolist()]}

    def _trace(self, poses: np.ndarray) -> None:
        c = np.asarray(self.shape.geometry.centroid.coords[0])
        cos, sin = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        x = poses[:, 0] + cos * c[0] - sin * c[1]
        y = poses[:, 1] + sin * c[0] + cos * c[1]
        self.trace_src.data = {"x": x.tolist(), "y": y.tolist()}

    def _show_frame(self, k: int) -> None:
        pose, robots = self._frames[k]
        moved = self.shape.moved(pose)
        self.moving_src.data = dict(zip(("xs", "ys"), _rings_xy(moved), strict=True))
        if robots is None:
            self.moving_robots_src.data = {"x": [], "y": []}
        else:
            R = np.asarray(robots, float).reshape(-1, 2)
            self.moving_robots_src.data = {"x": R[:, 0].tolist(), "y": R[:, 1].tolist()}

    def _animate(self, frames: list) -> None:
        """Play ``frames`` of ``(pose, robots or None)`` (the last one only, unthreaded)."""
        self._stop_animation()
        self._frames = frames
        if not self.threaded:
            self._show_frame(len(frames) - 1)
            return
        self._frame = 0
        self._anim_cb = self.doc.add_periodic_callback(self._next_frame, FRAME_MS)

    def _next_frame(self) -> None:
        self._show_frame(self._frame)
        self._frame += 1
        if self._frame >= len(self._frames):
            self._stop_animation()

    def _stop_animation(self) -> None:
        if self._anim_cb is not None:
            try:
                self.doc.remove_periodic_callback(self._anim_cb)
            except ValueError:  # already removed
                pass
            self._anim_cb = None


def make_document(doc, *, shape=None, robots=None, radius=None, out=None,
                  threaded: bool = False, files_url: str | None = None) -> Playground:
    """Build the playground page on a Bokeh document.

    Parameters
    ----------
    doc : bokeh.document.Document
        The document (a server session's, or a new one in tests).
    shape, robots, radius, out, files_url
        See :class:`Playground`.
    threaded : bool
        Long work in a worker thread (True on a server).

    Returns
    -------
    Playground
        The page's models and state.

    Raises
    ------
    MissingDependencyError
        Bokeh is not installed.

    Examples
    --------
    >>> import pytest
    >>> Document = pytest.importorskip("bokeh.document").Document
    >>> page = make_document(Document(), radius=0.1)
    >>> "verdict: captured" in page.verdict_div.text
    True
    >>> page.set_robots([[-1, -1], [4, -1], [4, 4], [-1, 4]])
    >>> "not captured (gap-too-wide)" in page.verdict_div.text
    True
    """
    return Playground(doc, shape=shape, robots=robots, radius=radius, out=out,
                      threaded=threaded, files_url=files_url)


def serve(shape=None, *, robots=None, radius=None, port: int = 8765,
          address: str = "127.0.0.1", out=None, show: bool = False, ready=None) -> None:
    """Run the playground on a local Bokeh server until interrupted.

    Bokeh's JavaScript and CSS are served by the server itself, so the page
    works without a network.

    Parameters
    ----------
    shape : Shape, optional
        The object shown first (default the example :data:`EXAMPLE`).
    robots : (n, 2) array_like, optional
        Its robots (default the fewest-robot formation).
    radius : float, optional
        The robot radius (default a 20th of the object's extent).
    port : int
        The port (0: a free one).
    address : str
        The address to listen on (default the loopback only).
    out : str or os.PathLike, optional
        The folder the page's export writes into, also served under
        ``/files/`` (default ``corral-scene`` in the working folder).
    show : bool
        Open the page in the default browser.
    ready : callable, optional
        Called as ``ready(url)`` once the server listens.

    Raises
    ------
    MissingDependencyError
        Bokeh is not installed.
    """
    _bokeh()
    import socket

    from bokeh import settings
    from bokeh.application import Application
    from bokeh.application.handlers.function import FunctionHandler
    from bokeh.server.server import Server
    from tornado.web import StaticFileHandler

    if port == 0:
        with socket.socket() as s:
            s.bind((address, 0))
            port = s.getsockname()[1]
    folder = Path("corral-scene" if out is None else out).resolve()
    settings.settings.resources.set_value("server")  # BokehJS from this server: no CDN
    app = Application(FunctionHandler(functools.partial(
        make_document, shape=shape, robots=robots, radius=radius, out=folder, threaded=True,
        files_url="/files")))
    origins = [f"localhost:{port}", f"127.0.0.1:{port}", f"{address}:{port}"]
    server = Server({"/": app}, port=port, address=address, allow_websocket_origin=origins,
                    extra_patterns=[(r"/files/(.*)", StaticFileHandler,
                                     {"path": str(folder)})])
    server.start()
    url = f"http://{address}:{port}/"
    if ready is not None:
        ready(url)
    if show:
        server.io_loop.add_callback(server.show, "/")
    try:
        server.io_loop.start()
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
