"""Drawing primitives shared by the modules of :mod:`corral.plot`.

Axes, object patches at a pose, the object and width marks that several
pictures share (each returns its legend entry, so that a picture builds its
legend once), legend proxies and the one legend per axes that every picture
function adds to, the checks of animation options and the GIF writer.  matplotlib and
Pillow are imported inside the functions; nothing here changes the backend.
"""

from __future__ import annotations

import weakref
from typing import NamedTuple

import numpy as np

from .._checks import as_int, as_positive
from ..errors import InvalidParameterError, MissingDependencyError
from ..shapes import as_points, as_shape, transform_points
from ..width import width

__all__ = [
    "DPI",
    "OBJECT",
    "ROBOT",
    "add_key",
    "axes",
    "check_animation",
    "disc_key",
    "draw_discs",
    "draw_shape",
    "draw_width",
    "line_key",
    "marker_size",
    "patch_key",
    "require_pillow",
    "shape_patch",
    "shape_path",
    "write_gif",
]

#: Dots per inch of the saved pictures (:func:`corral.plot.save`).
DPI = 120

#: Colours of the object and of the robots, shared by every picture.
OBJECT = {"facecolor": "#c9d6e8", "edgecolor": "#1f3b63"}
ROBOT = {"facecolor": "#f2c14e", "edgecolor": "#333333"}

# The smallest drawn disc radius, as a fraction of the scene's span (robots of
# radius 0 are drawn as dots of this size).
_MIN_MARKER = 1e-3

# The legend entries drawn so far on each axes, so that the functions that
# draw on the same axes build one legend between them.
_KEYS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def axes(ax, figsize=(9, 6)):
    """``ax``, or the axes of a new pyplot figure of ``figsize`` inches; equal
    aspect either way.

    >>> from matplotlib.figure import Figure
    >>> axes(Figure().add_subplot()).get_aspect()
    1.0
    """
    if ax is None:
        try:
            import matplotlib.pyplot as plt
        except ImportError:  # pragma: no cover - matplotlib is installed for the tests
            raise MissingDependencyError(
                "pictures need matplotlib: pip install matplotlib") from None
        _, ax = plt.subplots(figsize=figsize)
    ax.set_aspect("equal")
    return ax


def require_pillow() -> None:
    """Raise :class:`~corral.errors.MissingDependencyError` without pillow (GIFs need it)."""
    try:
        import PIL  # noqa: F401
    except ImportError:  # pragma: no cover - pillow is installed for the tests
        raise MissingDependencyError(
            "animations need matplotlib and pillow: pip install matplotlib pillow") from None


def shape_path(shape, pose=(0.0, 0.0, 0.0)):
    """The matplotlib Path of a :class:`~corral.shapes.Shape` (holes included) at ``pose``.

    >>> from corral.shapes import as_shape
    >>> shape_path(as_shape([[0, 0], [1, 0], [0, 1]]), (1, 0, 0)).vertices[:3].tolist()
    [[1.0, 0.0], [2.0, 0.0], [1.0, 1.0]]
    """
    from matplotlib.path import Path

    verts, codes = [], []
    for ring in (shape.exterior, *shape.holes):
        ring = transform_points(ring, pose)
        verts.extend(ring.tolist() + [ring[0].tolist()])
        codes.extend([Path.MOVETO] + [Path.LINETO] * (len(ring) - 1) + [Path.CLOSEPOLY])
    return Path(verts, codes)


def shape_patch(shape, pose=(0.0, 0.0, 0.0), **kw):
    """A PathPatch of a Shape (holes left open) at ``pose``; ``kw`` are its properties."""
    from matplotlib.patches import PathPatch

    return PathPatch(shape_path(shape, pose), **kw)


def patch_key(**kw):
    """A legend proxy for a filled area."""
    from matplotlib.patches import Patch

    return Patch(**kw)


def line_key(**kw):
    """A legend proxy for a line or a marker."""
    from matplotlib.lines import Line2D

    return Line2D([], [], **kw)


def disc_key(facecolor, edgecolor, alpha=1.0):
    """A legend proxy for a disc (a round marker)."""
    return line_key(marker="o", ls="none", ms=9, markerfacecolor=facecolor,
                    markeredgecolor=edgecolor, alpha=alpha)


def add_key(ax, entries, **kw):
    """Add ``(handle, label)`` entries to the legend of ``ax`` and redraw it.

    Entries already there (same label) are kept once; the legend lists
    every entry added by any function that drew on ``ax``.  It stands to
    the right of the axes, so that it hides nothing.  ``kw`` are more
    options of ``ax.legend``.  Returns the Legend.

    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> _ = add_key(ax, [(line_key(color="k"), "a")])
    >>> [t.get_text() for t in add_key(ax, [(line_key(color="r"), "b")]).get_texts()]
    ['a', 'b']
    """
    keys = _KEYS.setdefault(ax, {})
    for handle, label in entries:
        keys.setdefault(label, handle)
    opts = {"loc": "upper left", "bbox_to_anchor": (1.02, 1.0), "borderaxespad": 0.0,
            "fontsize": "small"}
    opts.update(kw)
    return ax.legend(handles=list(keys.values()), labels=list(keys), **opts)


def draw_shape(ax, shape, *, facecolor=OBJECT["facecolor"], edgecolor=OBJECT["edgecolor"],
               label="object", **kw):
    """Add an object's patch (holes left open, role ``"object"``) to ``ax``;
    returns its legend entry.  ``kw`` are more PathPatch properties (``lw``
    defaults to 1.2)."""
    kw.setdefault("lw", 1.2)
    ax.add_patch(shape_patch(as_shape(shape), facecolor=facecolor, edgecolor=edgecolor,
                             gid="object", **kw))
    return patch_key(facecolor=facecolor, edgecolor=edgecolor, alpha=kw.get("alpha")), label


def draw_discs(ax, centers, radii, **kw) -> list:
    """Add a disc (a Circle patch) at each of ``centers`` ((n, 2) array) to
    ``ax``, of radius ``radii`` ((n,) array, or one radius); returns them.

    ``kw`` are their properties (``gid`` their role).  The data limits grow
    once to the discs' boxes: what ``ax.add_patch`` finds for each circle,
    for a tenth of its cost (the discs are added as ``ax.add_artist``
    artists, which ``ax.relim()`` leaves out).

    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> len(draw_discs(ax, [[0, 0], [2, 1]], 0.5)), ax.dataLim.extents.tolist()
    (2, [-0.5, -0.5, 2.5, 1.5])
    """
    from matplotlib.patches import Circle

    c = np.asarray(centers, float).reshape(-1, 2)
    r = np.broadcast_to(np.asarray(radii, float), (len(c),))
    discs = [ax.add_artist(Circle(p, rho, **kw)) for p, rho in zip(c, r)]
    if len(c):
        ax.update_datalim(np.vstack([c - r[:, None], c + r[:, None]]))
    return discs


def draw_width(ax, points, *, color="#b5442b", extent=None, label=None, **kw):
    """Add the two supporting lines of the width of ``points`` (role
    ``"width-line"``) to ``ax``; returns their legend entry.

    ``extent`` is the half-length of the lines (default 3/4 of the set's
    extent), ``kw`` are more Line2D properties (``ls`` defaults to ``"--"``,
    ``lw`` to 1).
    """
    pts = as_points(points)
    w = width(pts)
    kw.setdefault("ls", "--")
    kw.setdefault("lw", 1)
    half = extent or 0.75 * float(np.ptp(pts, axis=0).max())
    u = np.array([np.cos(w.angle), np.sin(w.angle)])
    for p in (w.edge.mean(axis=0), w.vertex):
        a, b = p - half * u, p + half * u
        ax.plot([a[0], b[0]], [a[1], b[1]], color=color, gid="width-line", **kw)
    return line_key(color=color, **kw), label or f"support lines of the width W = {w.value:.4g}"


#: Colours of obstacles and of the goal, in every picture of a plan or an execution.
OBSTACLE, GOAL = "#555555", "#1a9641"


def draw_obstacles(ax, obstacles) -> list:
    """Static obstacles (polygons), and their legend entry (none without obstacles)."""
    for o in obstacles:
        ax.fill(*np.asarray(o, float).T, color=OBSTACLE, alpha=0.8, lw=0, gid="obstacle")
    return [(patch_key(color=OBSTACLE, alpha=0.8), "obstacles")] if len(obstacles) else []


def draw_goal(ax, shape, goal, *, star_label: str, outline_label: str) -> list:
    """The goal: a star at its position and the object's faint outline at the goal
    pose; their legend entries under the given labels."""
    g = np.asarray(goal, float)
    ax.add_patch(shape_patch(shape, g, fc="none", ec=GOAL, lw=1.0, ls="--", alpha=0.7,
                             zorder=1, gid="goal-outline"))
    ax.plot([g[0]], [g[1]], marker="*", ms=12, color=GOAL, ls="none", zorder=5, gid="goal")
    return [(line_key(marker="*", ms=12, color=GOAL, ls="none"), star_label),
            (patch_key(fc="none", ec=GOAL, ls="--", alpha=0.7), outline_label)]


def marker_size(points, radius) -> float:
    """A visible disc radius for robots of radius ``radius`` at ``points``
    ((n, 2) array): ``radius``, or a dot for ``radius = 0``.

    >>> marker_size(np.array([[0.0, 0.0], [10.0, 0.0]]), 0.0)
    0.01
    """
    span = float(np.ptp(points, axis=0).max()) if len(points) else 1.0
    return max(float(radius), _MIN_MARKER * (span or 1.0))


def check_animation(frames, fps, progress) -> tuple[int, float]:
    """Check an animation's options: ``frames`` an int >= 2 (start and end),
    ``fps`` a number > 0, ``progress`` callable or None.  Returns ``(frames, fps)``.

    >>> check_animation(np.int64(5), 10, None)
    (5, 10.0)
    """
    frames = as_int(frames, "frames", low=2)
    fps = as_positive(fps, "fps")
    if progress is not None and not callable(progress):
        raise InvalidParameterError(
            f"progress must be a callable progress(done, total) or None, got {progress!r}")
    return frames, fps


# Horizontal anchors of Pillow for matplotlib's alignments (texts on their baseline).
_PIL_ANCHOR = {"left": "ls", "center": "ms", "right": "rs"}


class _Stamp(NamedTuple):
    """A text as Pillow draws it over a frame."""

    xy: tuple[float, float]
    """Its anchor in the frame's pixels (origin top left)."""
    text: str
    font: object
    """The Pillow font: matplotlib's font file at matplotlib's size in pixels."""
    fill: tuple[int, int, int, int]
    anchor: str
    """Pillow's anchor: horizontal alignment and ``"s"`` (the baseline)."""


def _pillow_text(text, dpi: float):
    """``text`` (a matplotlib Text) as a :class:`_Stamp` that Pillow draws as Agg
    would; ``()`` when it draws nothing (empty or hidden); None when Pillow
    cannot draw it alike: several lines, wrapped, rotated, clipped, boxed,
    mathtext or TeX, not opaque, not ASCII, not on its baseline."""
    from matplotlib.colors import to_rgba
    from matplotlib.font_manager import findfont
    from matplotlib.text import Text
    from PIL import ImageFont

    s = text.get_text()
    if not s or not text.get_visible():
        return ()
    rgba = to_rgba(text.get_color(), text.get_alpha())
    if (type(text) is not Text or "\n" in s or "$" in s or not s.isascii()
            or text.get_usetex() or text.get_wrap() or text.get_rotation() % 360
            or text.get_va() != "baseline" or text.get_ha() not in _PIL_ANCHOR
            or text.get_bbox_patch() is not None or text.get_path_effects()
            or text.get_clip_box() is not None or text.get_clip_path() is not None
            or not text.get_antialiased() or rgba[3] != 1.0):
        return None
    try:
        font = ImageFont.truetype(findfont(text.get_fontproperties()),
                                  text.get_fontsize() * dpi / 72)
    except (OSError, TypeError):   # a font Pillow cannot read; a size it cannot take
        return None
    x, y = text.get_transform().transform(text.get_unitless_position())
    return _Stamp((float(x), float(text.figure.bbox.height - y)), s, font,
                  tuple(round(255 * c) for c in rgba), _PIL_ANCHOR[text.get_ha()])


class _Palette:
    """One palette for every frame of a GIF, and the exact map of colours to it.

    The palette is the most frequent colours (at most 255) of the first
    frame; a colour of a later frame that is not in it maps to its nearest
    palette colour, found once per colour.  Colours are ``R + G << 8 + B << 16``
    keys, as an RGBA buffer read as little-endian 32-bit words gives them
    (alpha masked off: the frames are opaque).
    """

    def __init__(self, keys: np.ndarray):
        colours, counts = np.unique(keys, return_counts=True)
        self.keys = colours[np.argsort(-counts, kind="stable")[:255]]
        # index + 1 of every colour seen so far, 0 for one not seen (the zeros
        # of the 2**24 table are only touched where there is a colour)
        self._lut = np.zeros(1 << 24, np.uint8)
        self._lut[self.keys] = np.arange(1, len(self.keys) + 1)
        self._rgb = self._channels(self.keys)

    @staticmethod
    def _channels(keys: np.ndarray) -> np.ndarray:
        return np.stack([keys & 255, (keys >> 8) & 255, (keys >> 16) & 255], 1).astype(np.int32)

    def palette(self) -> bytes:
        """The palette as Pillow takes it (RGB triples)."""
        return self._rgb.astype(np.uint8).tobytes()

    def indices(self, keys: np.ndarray) -> np.ndarray:
        """The palette index (uint8) of each colour key."""
        idx = np.take(self._lut, keys)
        if not idx.all():                    # colours not seen yet
            at = np.flatnonzero(idx == 0)
            new = keys.ravel()[at]
            fresh = np.unique(new)
            d = ((self._channels(fresh)[:, None, :] - self._rgb[None]) ** 2).sum(2)
            self._lut[fresh] = d.argmin(1) + 1
            idx.ravel()[at] = np.take(self._lut, new)
        idx -= 1
        return idx


def _frame_keys(canvas, stamps) -> np.ndarray:
    """The colour keys (h, w) of the canvas (see :class:`_Palette`), with the
    texts ``stamps`` (:class:`_Stamp`) drawn over it by Pillow (in the band
    of rows that they cover, copied out of the canvas)."""
    from PIL import Image, ImageDraw

    w, h = canvas.get_width_height()
    buf = canvas.buffer_rgba()
    keys = np.frombuffer(buf, "<u4").reshape(h, w) & np.uint32(0xFFFFFF)
    boxes = [st.font.getbbox(st.text, anchor=st.anchor) for st in stamps]
    top = max(0, min((int(np.floor(st.xy[1] + b[1])) for st, b in zip(stamps, boxes)),
                     default=h + 1) - 1)
    bottom = min(h, max((int(np.ceil(st.xy[1] + b[3])) for st, b in zip(stamps, boxes)),
                        default=0) + 1)
    if top < bottom:                         # texts in the frame
        band = Image.fromarray(np.frombuffer(buf, np.uint8).reshape(h, w, 4)[top:bottom])
        pen = ImageDraw.Draw(band)
        for st in stamps:
            pen.text((st.xy[0], st.xy[1] - top), st.text, font=st.font, fill=st.fill,
                     anchor=st.anchor)
        keys[top:bottom] = np.asarray(band).view("<u4")[..., 0] & np.uint32(0xFFFFFF)
    return keys


def write_gif(fig, draw, frames: int, path_out, fps: float, progress, moving=None) -> str:
    """Render ``draw(i)`` for ``i < frames`` into a GIF at ``path_out``; returns the path.

    ``progress(done, frames)`` is called after each frame is rendered.
    ``moving``: the artists ``draw`` changes (all others stay as they are),
    or None.  With them, the still part of the figure is rendered once and
    each frame draws only the moving artists over it (blitting), in zorder;
    the moving texts that Pillow draws alike (see :func:`_pillow_text`: one
    opaque line on its baseline, as titles are) are drawn last by Pillow,
    with the same font, size and colour (matplotlib's text layout costs
    more than the rest of a frame).  The frames share one palette (see
    :class:`_Palette`); the figure is opaque.
    """
    if moving is None:
        from matplotlib.animation import PillowWriter

        writer = PillowWriter(fps=fps)
        with writer.saving(fig, str(path_out), dpi=fig.dpi):
            for i in range(frames):
                draw(i)
                writer.grab_frame()
                if progress is not None:
                    progress(i + 1, frames)
        return str(path_out)
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.text import Text
    from PIL import Image

    canvas = FigureCanvasAgg(fig)
    moving = sorted(moving, key=lambda a: a.get_zorder())
    for a in moving:
        a.set_animated(True)
    canvas.draw()                            # the still part: animated artists are skipped
    still = canvas.copy_from_bbox(fig.bbox)
    texts = [a for a in moving if isinstance(a, Text)]
    palette, images = None, []
    for i in range(frames):
        draw(i)
        canvas.restore_region(still)
        stamps = {a: _pillow_text(a, fig.dpi) for a in texts}
        renderer = canvas.get_renderer()
        for a in moving:
            if stamps.get(a) is None:        # not a text, or one Pillow cannot draw alike
                a.draw(renderer)
        keys = _frame_keys(canvas, [st for st in stamps.values() if st])
        if palette is None:
            palette = _Palette(keys)
        im = Image.fromarray(palette.indices(keys), "P")
        im.putpalette(palette.palette())
        images.append(im)
        if progress is not None:
            progress(i + 1, frames)
    images[0].save(str(path_out), save_all=True, append_images=images[1:],
                   duration=int(1000 / fps), loop=0, optimize=False)
    return str(path_out)
