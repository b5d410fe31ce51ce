import numpy as np
import pytest

from corral import InvalidParameterError, check_capture_batch
from corral.transport import plan_transport

SQUARE = np.array([[-1.0, -1], [1, -1], [1, 1], [-1, 1]])
A8 = np.linspace(0, 2 * np.pi, 8, endpoint=False)
CAGE = (1.9 * np.c_[np.cos(A8), np.sin(A8)], np.full(8, 0.2))
R = 0.1


def to_object_frame(P, poses):
    """Robot centers (k, n, 2) in the object's own coordinates."""
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    d = P - poses[:, None, :2]
    return np.stack([c[:, None] * d[..., 0] + s[:, None] * d[..., 1],
                     -s[:, None] * d[..., 0] + c[:, None] * d[..., 1]], -1)


def check_plan_by_sampling(plan, samples=1000):
    assert plan.validate(samples=samples)
    ts = np.linspace(0, plan.duration, samples)
    P = plan.robots_at(ts)
    poses = np.array([plan.pose_at(t) for t in ts])
    # the object at its nominal pose is captured by the robots at every sampled time
    assert check_capture_batch(plan.shape, to_object_frame(P, poses), plan.radius).all()
    # every robot inside its current disc
    for t, p in zip(ts[::50], P[::50]):
        c, rho = plan.discs_at(t)
        assert (np.hypot(*(p - c).T) <= rho * (1 + 1e-9)).all()
    # robots never overlap each other
    d = np.hypot(*(P[:, :, None] - P[:, None]).transpose(3, 0, 1, 2))
    d[:, np.arange(P.shape[1]), np.arange(P.shape[1])] = np.inf
    assert d.min() >= 2 * plan.radius
    # no robot meets an obstacle
    if plan.obstacles:
        import shapely

        obs = shapely.union_all([shapely.Polygon(o) for o in plan.obstacles])
        dist = shapely.distance(obs, shapely.points(P.reshape(-1, 2)))
        assert dist.min() >= plan.radius


def test_free_space_plan_reaches_goal_and_stays_captured():
    goal = (4.0, -2.0, 1.2)
    plan = plan_transport(SQUARE, goal, radius=R, discs=CAGE)
    assert plan and plan.reason == "ok"
    np.testing.assert_allclose(plan.poses[-1], goal, atol=1e-12)
    np.testing.assert_allclose(plan.poses[0], [0, 0, 0])
    assert plan.goal_error.max() < 1e-9
    check_plan_by_sampling(plan)
    # consecutive ICD centers move less than one radius per step
    C = np.array([plan.discs_at(t)[0] for t in plan.times[:-1]])
    assert (np.hypot(*np.diff(C, axis=0).transpose(2, 0, 1)) < 0.2).all()


def test_rotation_takes_the_short_way():
    plan = plan_transport(SQUARE, (0.0, 0.0, 2 * np.pi - 0.3), radius=R, discs=CAGE)
    assert plan.poses[-1, 2] == pytest.approx(-0.3)


def test_plan_among_obstacles():
    rng = np.random.default_rng(0)
    obstacles = []
    for i in range(6):
        x, y = 6 + 3 * i, rng.uniform(-3, 3)
        obstacles.append([[x, y - 0.5], [x + 0.5, y - 0.5], [x + 0.5, y + 0.5], [x, y + 0.5]])
    plan = plan_transport(SQUARE, (26.0, 0.0, 0.5), radius=R, discs=CAGE,
                          obstacles=obstacles, seed=3)
    assert plan, plan.reason
    check_plan_by_sampling(plan)
    assert plan.validate().min_obstacle_clearance > 0
    assert plan.ompl_time > 0


def test_walled_off_goal_is_a_failed_result():
    wall = [[3.0, -50.0], [3.5, -50.0], [3.5, 50.0], [3.0, 50.0]]
    plan = plan_transport(SQUARE, (8.0, 0.0, 0.0), radius=R, discs=CAGE, obstacles=[wall],
                          planner_time=0.2, bounds=(-6, -10, 12, 10), seed=1)
    assert not plan and plan.reason.startswith("planner-failed")
    assert not plan.validate()


def test_goal_in_collision():
    box = [[7.0, -1.0], [9.0, -1.0], [9.0, 1.0], [7.0, 1.0]]
    plan = plan_transport(SQUARE, (8.0, 0.0, 0.0), radius=R, discs=CAGE, obstacles=[box])
    assert not plan and plan.reason == "goal-in-collision"


def test_discs_shrunk_so_robots_cannot_collide():
    centers = CAGE[0]
    plan = plan_transport(SQUARE, (1.0, 0.0, 0.0), radius=R, discs=(centers, np.full(8, 5.0)))
    gap = np.hypot(*(centers[1] - centers[0]))
    assert 2 * plan.disc_radii.max() + 2 * R <= gap * (1 + 1e-9)


@pytest.mark.parametrize(
    "kw, match",
    [
        (dict(speed=0.0), "speed must be > 0"),
        (dict(discs=(np.zeros((3, 2)), np.ones(2))), r"centers \(n, 2\) and radii"),
        (dict(discs=(np.zeros((3, 2)), -np.ones(3))), "radii must be > 0"),
        (dict(start=(0, 0)), "start must be"),
    ],
)
def test_bad_parameters(kw, match):
    args = dict(radius=R, discs=CAGE)
    args.update(kw)
    with pytest.raises(InvalidParameterError, match=match):
        plan_transport(SQUARE, (1.0, 0.0, 0.0), **args)


def test_to_dict_json():
    import json

    plan = plan_transport(SQUARE, (1.0, 1.0, 0.0), radius=R, discs=CAGE)
    d = json.loads(json.dumps(plan.to_dict()))
    assert d["success"] and len(d["poses"]) == plan.steps


def test_default_cage_from_formation():
    pytest.importorskip("corral.discs")
    pytest.importorskip("corral.formation")
    plan = plan_transport(SQUARE, (3.0, 1.0, 0.4), radius=0.15)
    assert plan, plan.reason
    check_plan_by_sampling(plan, samples=300)


def test_progress_callback_reports_stages():
    seen = []
    plan = plan_transport(SQUARE, (2.0, 0.0, 0.0), radius=R, discs=CAGE,
                          progress=lambda done, total, stage: seen.append((done, total, stage)))
    assert plan
    assert seen[0][0] == 1 and seen[-1] == (5, 5, "done")
    assert all(t == 5 for _, t, _ in seen)
