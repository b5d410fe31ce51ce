"""corral: capture (caging) of planar objects by teams of disc-shaped robots."""

from .errors import (
    CorralError,
    InfeasibleError,
    InvalidParameterError,
    InvalidShapeError,
    MissingDependencyError,
)
from .shapes import Shape, as_points, as_pose, as_shape, transform_points
from .tolerance import DEFAULT_TOLERANCE, Tolerance
from .width import Width, convex_hull, diameter_function, width

__version__ = "0.1.0"
from .capture import CaptureResult, check_capture, check_capture_batch
