"""The built-in demonstration: the whole pipeline on one example object.

:func:`run` computes and returns; the CLI prints and saves.  Later stages of
the pipeline join here as they land.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .capture import CaptureResult, check_capture
from .shapes import Shape, as_shape
from .width import Width, width

__all__ = ["DemoResult", "demo_object", "ring_formation", "run"]


def demo_object() -> Shape:
    """The demo's object: a convex, slightly irregular heptagon."""
    a = np.linspace(0, 2 * np.pi, 7, endpoint=False) + 0.1
    rad = np.array([1.0, 0.9, 1.1, 0.95, 1.05, 0.85, 1.0])
    return as_shape(np.c_[1.6 * rad * np.cos(a), rad * np.sin(a)])


def ring_formation(shape, radius: float, *, clearance: float = 0.05, slack: float = 0.98):
    """Robots equally spaced on the object's smallest enclosing circle grown by
    ``radius + clearance``, as few as the gap bound allows (Fig. 9b of the
    paper), for a convex object.  Returns (robots (n, 2), Width)."""
    import shapely

    s = as_shape(shape)
    w = width(s)
    circ = shapely.minimum_bounding_circle(s.geometry)
    c = np.asarray(circ.centroid.coords[0])
    R = float(np.max(np.hypot(*(s.exterior - c).T))) + radius + clearance
    limit = slack * (w.value + 2 * radius)
    n = max(3, int(np.ceil(np.pi / np.arcsin(min(1.0, limit / (2 * R))))))
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return c + R * np.c_[np.cos(a), np.sin(a)], w


@dataclass(frozen=True)
class DemoResult:
    """What the demo computed.

    Attributes
    ----------
    shape : Shape
        The object.
    width : Width
        Its width.
    robots : (n, 2) float array
        The formation.
    radius : float
        Robot radius.
    capture : CaptureResult
        The capture check of the formation.
    rows : list of (str, str)
        Summary lines for a table.
    """

    shape: Shape
    width: Width
    robots: np.ndarray
    radius: float
    capture: CaptureResult
    rows: list = field(default_factory=list)

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "shape": self.shape.to_dict(),
            "width": self.width.to_dict(),
            "robots": self.robots.tolist(),
            "radius": self.radius,
            "capture": self.capture.to_dict(),
        }


def run(radius: float = 0.15) -> DemoResult:
    """Run the demonstration pipeline and return its results."""
    shape = demo_object()
    robots, w = ring_formation(shape, radius)
    cap = check_capture(shape, robots, radius)
    rows = [
        ("object", f"{len(shape.exterior)}-gon, area {shape.area:.4g}"),
        ("width W", f"{w.value:.6g} at {np.degrees(w.angle):.2f} deg"),
        ("robots", f"{len(robots)} discs of radius {radius:g}"),
        ("largest gap", f"{cap.gaps.max():.6g} < W + 2r = {w.value + 2 * radius:.6g}"),
        ("capture", f"{cap.reason}"),
    ]
    return DemoResult(shape, w, robots, radius, cap, rows)
