"""The built-in demonstration: the whole pipeline on one nonconvex object.

:func:`run` computes and returns; the CLI prints and draws.  The steps:
convex subset of the object, fewest-robot formation, maximal capturing discs,
an independent :func:`corral.verify` of the formation, a moving-cage
transport among obstacles and, on request, its execution in the physics
engine (feedback and the closing squeeze, randomized as in the benchmark).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from .capture import CaptureResult
from .shapes import Shape

__all__ = ["DEMO_DISTURBANCES", "DEMO_NOISE", "DEMO_OBSTACLES", "DemoResult", "demo_object",
           "run"]

#: The obstacles of the demo's transport: a wall with a door, and two posts.  The door
#: leaves room for the jam-free cage (the region the object can rattle in keeps clear of
#: the obstacles), which needs more room than the cage's discs alone.
DEMO_OBSTACLES = (
    [[6.0, 3.6], [6.6, 3.6], [6.6, 12.0], [6.0, 12.0]],
    [[6.0, -12.0], [6.6, -12.0], [6.6, -3.6], [6.0, -3.6]],
    [[10.5, -5.0], [11.5, -5.0], [11.5, -4.0], [10.5, -4.0]],
    [[13.5, 4.0], [14.5, 4.0], [14.5, 5.0], [13.5, 5.0]],
)


def demo_object() -> Shape:
    """The demo's object: an L-shaped bracket (nonconvex)."""
    from .examples import l_shape

    return l_shape(width=2.0, height=2.0, thickness=0.8)


@dataclass(frozen=True, eq=False)
class DemoResult:
    """What the demo computed (each field is the result of one step).

    Attributes
    ----------
    shape : Shape
        The object.
    subset : ConvexSubset
        Its widest convex subset found.
    formation : Formation
        The fewest-robot formation around it.
    capture : CaptureResult
        The capture check of the formation.
    discs : CapturingDiscs
        Maximal capturing discs of the cage used for transport.
    verdict : Verdict
        The verifier's judgement of the formation.
    plan : TransportPlan
        The moving-cage transport among :data:`DEMO_OBSTACLES`.
    execution : Execution or None
        The plan executed by :func:`corral.simulate` (``simulate=True``),
        else None.
    timings : dict
        Seconds per step.
    """

    shape: Shape
    subset: object
    formation: object
    capture: CaptureResult
    discs: object
    verdict: object
    plan: object
    timings: dict = field(default_factory=dict)
    execution: object = None

    def to_dict(self) -> dict:
        """Plain-JSON form."""
        return {
            "shape": self.shape.to_dict(),
            "subset": self.subset.to_dict(),
            "formation": self.formation.to_dict(),
            "capture": self.capture.to_dict(),
            "discs": self.discs.to_dict(),
            "verdict": self.verdict.to_dict(),
            "plan": self.plan.to_dict(),
            "execution": None if self.execution is None else self.execution.to_dict(),
            "timings": dict(self.timings),
        }


#: The demo execution's randomization: sensing noise (a fraction of the size) and
#: disturbance impulses per second, as in the simulation benchmark.
DEMO_NOISE, DEMO_DISTURBANCES = 0.01, 0.5


def run(radius: float = 0.1, *, goal=(19.0, 0.0, np.pi / 2), rng: int = 0,
        simulate: bool = False) -> DemoResult:
    """Run the demonstration pipeline and return every step's result (``rng``:
    the seed of every randomized step).

    With ``simulate`` the plan is also executed in the physics engine:
    feedback, :data:`DEMO_NOISE` sensing noise, :data:`DEMO_DISTURBANCES`
    disturbances a second and the squeeze at the goal (about 20 s more).
    """
    from .discs import best_cage
    from .formation import formation
    from .subsets import convex_subset
    from .transport import plan_transport
    from .verify import verify

    timings = {}
    shape = demo_object()
    t = time.perf_counter()
    sub = convex_subset(shape, "best", rng=rng)
    timings["subset"] = time.perf_counter() - t
    t = time.perf_counter()
    f = formation(shape, radius, strategy="fewest", subset=sub.polygon)
    timings["formation"] = time.perf_counter() - t
    t = time.perf_counter()
    discs = best_cage(shape, radius, subset=sub.polygon)
    timings["discs"] = time.perf_counter() - t
    t = time.perf_counter()
    verdict = verify(shape, f.robots, radius, rng=rng)
    timings["verify"] = time.perf_counter() - t
    t = time.perf_counter()
    plan = plan_transport(shape, goal, radius, discs=discs, obstacles=DEMO_OBSTACLES,
                          rng=rng, bounds=(-5, -9, 25, 9))
    timings["transport"] = time.perf_counter() - t
    execution = None
    if simulate and plan:
        from .simulate import simulate as execute

        t = time.perf_counter()
        execution = execute(plan, rng=rng, feedback=True, finish="squeeze",
                            sensing_noise=DEMO_NOISE, disturbances=DEMO_DISTURBANCES)
        timings["simulate"] = time.perf_counter() - t
    return DemoResult(shape, sub, f, f.capture, discs, verdict, plan, timings, execution)
