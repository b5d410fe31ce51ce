"""corral: capture (caging) of planar objects by teams of disc-shaped robots.

The pipeline, in the order the data flows: shapes in (:mod:`corral.readers`),
a convex subset (:func:`convex_subset`), its width (:func:`width`), the capture
condition (:func:`check_capture`), robot placements (:func:`formation`),
independent capturing discs (:func:`capturing_discs`) and the moving cage
(:func:`plan_transport`); :func:`verify` judges any placement independently,
and :func:`batch` runs any step over a collection of shapes.
"""

from . import examples, plot, simplify
from .barrier_discs import WallDiscs
from .capture import REASONS, CaptureResult, check_capture, check_capture_batch
from .discs import CapturingDiscs, best_cage, capturing_discs, is_capturing
from .errors import (
    CorralError,
    InfeasibleError,
    InvalidParameterError,
    InvalidShapeError,
    MissingDependencyError,
)
from .formation import STRATEGIES, Formation, formation, min_enclosing_circle
from .readers import from_curve, from_implicit, read_image, read_shape, read_svg
from .shapes import Shape, as_points, as_pose, as_shape, transform_points
from .simulate import OUTCOMES, CageController, Execution, goal_squeeze, simulate
from .squeeze import REASONS as SQUEEZE_REASONS
from .study import BatchResult, batch, read_results, summarize
from .squeeze import Squeeze, squeeze
from .subsets import (
    METHODS,
    Circle,
    ConvexSubset,
    Inradius,
    convex_pieces,
    convex_subset,
    default_subset,
    inradius_bounds,
    minimum_convex_partition,
)
from .tolerance import DEFAULT_TOLERANCE, Tolerance
from .transport import CageDiscs, PlanCheck, TransportPlan, plan_transport
from .verified import Threshold, escape_threshold, verified_formation
from .verify import (
    PATH_REASONS,
    REGION_REASONS,
    STATUSES,
    VERDICT_REASONS,
    CagedRegion,
    PathCheck,
    Verdict,
    caged_region,
    check_path,
    verify,
)
from .width import Width, convex_hull, diameter_function, width

__version__ = "0.1.0"

__all__ = [
    "DEFAULT_TOLERANCE",
    "METHODS",
    "OUTCOMES",
    "PATH_REASONS",
    "REASONS",
    "REGION_REASONS",
    "SQUEEZE_REASONS",
    "STATUSES",
    "STRATEGIES",
    "VERDICT_REASONS",
    "BatchResult",
    "CageController",
    "CageDiscs",
    "CagedRegion",
    "CaptureResult",
    "CapturingDiscs",
    "Circle",
    "ConvexSubset",
    "CorralError",
    "Execution",
    "Formation",
    "InfeasibleError",
    "Inradius",
    "InvalidParameterError",
    "InvalidShapeError",
    "MissingDependencyError",
    "PathCheck",
    "PlanCheck",
    "Shape",
    "Squeeze",
    "Threshold",
    "Tolerance",
    "TransportPlan",
    "Verdict",
    "WallDiscs",
    "Width",
    "as_points",
    "as_pose",
    "as_shape",
    "batch",
    "best_cage",
    "caged_region",
    "capturing_discs",
    "check_capture",
    "check_capture_batch",
    "check_path",
    "convex_hull",
    "convex_pieces",
    "convex_subset",
    "default_subset",
    "diameter_function",
    "escape_threshold",
    "examples",
    "formation",
    "from_curve",
    "from_implicit",
    "goal_squeeze",
    "inradius_bounds",
    "is_capturing",
    "min_enclosing_circle",
    "minimum_convex_partition",
    "plan_transport",
    "plot",
    "read_image",
    "read_results",
    "read_shape",
    "read_svg",
    "simplify",
    "simulate",
    "squeeze",
    "summarize",
    "transform_points",
    "verified_formation",
    "verify",
    "width",
]
