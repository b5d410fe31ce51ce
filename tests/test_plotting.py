"""Pictures and animations: legends, GIF frames, failed plans, progress, saving."""

from types import SimpleNamespace

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from corral import InvalidParameterError, capturing_discs, check_capture, formation  # noqa: E402
from corral import convex_subset, verify  # noqa: E402
from corral._plot_formation import plot_discs, plot_formation  # noqa: E402
from corral._plot_subsets import plot_subset  # noqa: E402
from corral._plot_transport import _plan_frames, animate_plan, plot_plan  # noqa: E402
from corral._plot_verify import animate_escape, plot_verdict  # noqa: E402
from corral.plotting import (  # noqa: E402
    _GAP_COLORS,
    TIGHT,
    plot_capture,
    plot_robots,
    plot_shape,
    plot_width,
    save,
)
from corral.shapes import as_shape, transform_points  # noqa: E402
from corral.transport import plan_transport  # noqa: E402

SQUARE = np.array([[-1.0, -1], [1, -1], [1, 1], [-1, 1]])
L_SHAPE = np.array([[0.0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]])
A8 = np.linspace(0, 2 * np.pi, 8, endpoint=False)
RING8 = 1.9 * np.c_[np.cos(A8), np.sin(A8)]
CAGE = (RING8, np.full(8, 0.2))
R = 0.1
GAP_LABELS = ["gap < W + 2r", f"tight: gap < W + 2r by < {TIGHT:.0%}", "too wide: gap >= W + 2r"]


def new_ax():
    """Axes of a figure that pyplot does not track (nothing to close)."""
    return Figure().add_subplot()


def labels(ax):
    legend = ax.get_legend()
    assert legend is not None, "the picture has no legend"
    return [t.get_text() for t in legend.get_texts()]


@pytest.fixture(scope="module")
def plan():
    p = plan_transport(SQUARE, (3.0, 1.0, 0.5), radius=R, discs=CAGE)
    assert p
    return p


WALL = np.array([[4.0, -1.0], [5.0, -1.0], [5.0, 1.0], [4.0, 1.0]])


@pytest.fixture(scope="module")
def failed_plan():
    p = plan_transport(SQUARE, (4.5, 0.0, 0.0), radius=R, discs=CAGE, obstacles=[WALL])
    assert not p
    return p


@pytest.fixture(scope="module")
def escape():
    robots = 2.6 * np.c_[np.cos(A8[:5] * 8 / 5), np.sin(A8[:5] * 8 / 5)]
    v = verify(SQUARE, robots, R)
    assert v.status == "escapes"
    return robots, v


# ----------------------------------------------------------------------------- static pictures


def test_plot_shape_and_width_have_legend_entries():
    ax = new_ax()
    patch = plot_shape(L_SHAPE, ax)
    lines = plot_width(SQUARE, ax)
    assert labels(ax) == ["object", "support lines of the width W = 2"]
    assert len(lines) == 2 and all(ln.get_linestyle() == "--" for ln in lines)
    np.testing.assert_allclose(patch.get_path().vertices[:6], L_SHAPE)


def test_plot_shape_leaves_holes_open():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from shapely.geometry import Polygon

    ring = np.array([[-2.0, -2], [2, -2], [2, 2], [-2, 2]])
    fig = Figure(figsize=(3, 3), dpi=50)
    ax = fig.add_subplot()
    plot_shape(as_shape(Polygon(ring, [SQUARE])), ax, facecolor="black")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[..., :3]

    def pixel(x, y):
        px, py = ax.transData.transform((x, y))
        return img[img.shape[0] - int(round(py)), int(round(px))]

    assert pixel(1.5, 0.0).max() < 60          # the material is filled
    assert pixel(0.0, 0.0).min() > 200         # the hole is not


def test_gap_colours_follow_the_margin_scale():
    ax = new_ax()
    P = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    limit = 2.0
    # margins: comfortable, tight, too wide (negative), too wide within the tolerance
    margins = [0.5, 0.5 * TIGHT * limit, -0.1, 1e-13]
    discs, gaps = plot_robots(P, 0.1, ax, margins=margins, limit=limit)
    assert len(discs) == 4 and discs[0].get_radius() == pytest.approx(0.1)
    got = [to_hex(g.get_color()) for g in gaps]
    assert got == [_GAP_COLORS["ok"], _GAP_COLORS["tight"], _GAP_COLORS["wide"],
                   _GAP_COLORS["wide"]]
    assert labels(ax) == ["robots (r = 0.1), numbered in input order", *GAP_LABELS]
    # without margins the gaps are grey and the legend says so
    ax2 = new_ax()
    _, gaps = plot_robots(P, 0.0, ax2)
    assert {to_hex(g.get_color()) for g in gaps} == {_GAP_COLORS["none"]}
    assert labels(ax2)[1:] == ["robot cycle"]


def test_plot_capture_legend_and_title_for_a_capture():
    res = check_capture(SQUARE, RING8, R)
    assert res
    ax = plot_capture(SQUARE, RING8, R, res, ax=new_ax())
    assert labels(ax) == ["object", "convex subset B (hatched)",
                          "support lines of the width W = 2",
                          "robots (r = 0.1), numbered in input order", *GAP_LABELS]
    assert ax.get_title().startswith("captured: W = 2, r = 0.1, W + 2r = 2.2")
    hatched = [p for p in ax.patches if p.get_hatch() == "//"]
    assert len(hatched) == 1
    gap_lines = [ln for ln in ax.lines if ln.get_linewidth() == 2]
    assert len(gap_lines) == 8
    assert {to_hex(g.get_color()) for g in gap_lines} == {_GAP_COLORS["ok"]}


def test_plot_capture_marks_the_wide_gap_of_a_failure():
    four = 1.9 * np.c_[np.cos(A8[::2]), np.sin(A8[::2])]
    res = check_capture(SQUARE, four, R)
    assert not res and res.reason == "gap-too-wide"
    ax = plot_capture(SQUARE, four, R, res, ax=new_ax())
    assert "not captured (gap-too-wide)" in ax.get_title()
    colours = [to_hex(ln.get_color()) for ln in ax.lines if ln.get_linewidth() == 2]
    assert colours == [_GAP_COLORS["wide"]] * 4   # 2.69 > W + 2r = 2.2 everywhere


def test_plot_capture_draws_the_gaps_of_the_cycle_it_was_judged_on():
    """An extra robot inside the hull: the verdict rests on the hull cycle."""
    P = np.insert(RING8, 1, 1.75 * np.array([np.cos(A8[1] / 2), np.sin(A8[1] / 2)]), axis=0)
    res = check_capture(SQUARE, P, R)
    ax = plot_capture(SQUARE, P, R, res, ax=new_ax())
    gap_lines = [ln for ln in ax.lines if ln.get_linewidth() == 2]
    assert len(gap_lines) == len(res.cycle) == len(res.margins)
    ends = {tuple(np.round(np.r_[ln.get_xdata()[0], ln.get_ydata()[0]], 9))
            for ln in gap_lines}
    assert ends == {tuple(np.round(P[i], 9)) for i in res.cycle}


def test_plot_subset_legend():
    res = convex_subset(L_SHAPE, "partition")
    art = plot_subset(L_SHAPE, res, ax=new_ax())
    assert labels(art["ax"]) == [
        "object", "convex partition pieces",
        f"convex subset B (partition), W = {res.width:.4g}",
        f"inscribed circle R = {res.circle[1]:.4g}", "support lines of the width of B"]
    assert len(art["pieces"]) == len(res.pieces) >= 2


def test_plot_formation_and_discs_legends():
    f = formation(SQUARE, R, strategy="enclosing-circle", n=7)
    out = plot_formation(SQUARE, f, ax=new_ax())
    assert labels(out["ax"]) == ["object", "convex subset B", "formation curve (enclosing-circle)",
                                 "robot cycle", "robots (7, r = 0.1)"]
    np.testing.assert_allclose(out["curve"].get_xydata()[:-1], f.curve)
    icd = capturing_discs(SQUARE, f.robots, R, maximal=True)
    out = plot_discs(SQUARE, icd, ax=new_ax())
    assert labels(out["ax"]) == ["object", "convex subset B",
                                 "independent capturing discs (maximal)",
                                 "robot centers of the formation (r = 0.1)"]
    assert [d.get_radius() for d in out["discs"]] == pytest.approx(icd.radii)


def test_plot_verdict_legends(escape):
    robots, v = escape
    ax = plot_verdict(SQUARE, robots, R, v, ax=new_ax(), ghosts=3)
    assert labels(ax) == ["object: escapes (the path is checked exactly)", "robots (5, r = 0.1)",
                          "escape path (the object's box center)", "object along the escape path"]
    assert "elapsed" not in ax.get_title() and " s)" not in ax.get_title()
    caged = verify(SQUARE, RING8, R)
    assert caged.status == "caged"
    ax = plot_verdict(SQUARE, RING8, R, caged, ax=new_ax())
    assert labels(ax) == ["object: caged (proven: no motion frees it)", "robots (8, r = 0.1)"]
    assert to_hex(ax.patches[0].get_facecolor()) == to_hex("tab:green")


def test_plot_plan_overview_legend(plan):
    ax = plot_plan(plan, ax=new_ax(), ghosts=4)
    T = plan.duration
    assert labels(ax) == ["object along the path", "start cage (ICDs at t = 0 s)",
                          f"goal cage (ICDs at t = {T:.3g} s)", "robot tracks (robot centers)",
                          "goal (3, 1, 0.5 rad)", "object at the goal pose"]
    assert "8 robots" in ax.get_title() and f"{plan.steps} ICD sets" in ax.get_title()
    star = [ln for ln in ax.lines if ln.get_marker() == "*"]
    assert len(star) == 1 and star[0].get_xydata().tolist() == [[3.0, 1.0]]
    # the robot tracks start and end at the robots' first and last positions
    tracks = [ln for ln in ax.lines if ln.get_marker() != "*"]
    assert len(tracks) == 8
    np.testing.assert_allclose([t.get_xydata()[0] for t in tracks], plan.robots_at(0.0))
    np.testing.assert_allclose([t.get_xydata()[-1] for t in tracks], plan.robots_at(T))


def test_failed_plan_shows_object_goal_obstacles_and_reason(failed_plan):
    ax = plot_plan(failed_plan, ax=new_ax())
    assert ax.get_title().startswith(f"no plan: {failed_plan.reason}")
    start_label = ("object at the start pose" if hasattr(failed_plan, "start")
                   else "object at the pose (0, 0, 0)")
    assert labels(ax) == ["obstacles", start_label, "goal (4.5, 0, 0 rad)",
                          "object at the goal pose"]
    verts = [p.get_path().vertices[:4] for p in ax.patches]
    assert any(np.allclose(v, SQUARE) for v in verts)                      # start (0, 0, 0)
    assert any(np.allclose(v, SQUARE + [4.5, 0.0]) for v in verts)         # goal outline
    assert any(np.allclose(v, WALL) for v in verts)                        # the obstacle
    assert [ln.get_marker() for ln in ax.lines] == ["*"]


class _FailedPlan(SimpleNamespace):
    """A failed plan with only the public attributes a picture may use."""

    def __bool__(self):
        return False


def test_failed_plan_uses_its_start_pose_and_detail():
    stub = _FailedPlan(success=False, reason="planner-failed", shape=as_shape(SQUARE),
                       goal=np.array([6.0, 0.0, 0.0]), start=np.array([-2.0, 1.0, np.pi / 4]),
                       obstacles=(), detail="no collision-free cage path within 1 s")
    ax = plot_plan(stub, ax=new_ax())
    title = ax.get_title().replace("\n", " ")
    assert title == "no plan: planner-failed -- no collision-free cage path within 1 s"
    start = transform_points(SQUARE, stub.start)
    assert any(np.allclose(p.get_path().vertices[:4], start) for p in ax.patches)
    assert "obstacles" not in labels(ax)


# ----------------------------------------------------------------------------- animations


def test_plan_gif_frames_time_step_and_progress(plan, tmp_path):
    calls = []
    out = animate_plan(plan, tmp_path / "plan.gif", frames=5, fps=10,
                       progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 5), (2, 5), (3, 5), (4, 5), (5, 5)]
    with Image.open(out) as im:
        assert im.n_frames == 5
        frames = []
        for i in range(5):
            im.seek(i)
            frames.append(np.asarray(im.convert("RGB")))
    assert all(not np.array_equal(a, b) for a, b in zip(frames, frames[1:]))


def test_plan_frame_shows_time_step_icds_robots_and_goal(plan):
    fig, ax, draw = _plan_frames(plan, 5)
    T = plan.duration
    draw(2)
    t = 0.5 * T
    k = int(plan.set_index_at(t))
    assert ax.get_title() == f"t = {t:.2f} s, step {k + 1}/{plan.steps}  (frame 3/5)"
    centers, radii = plan.discs_at(t)
    circles = [p for p in ax.patches if hasattr(p, "get_radius")]
    icds, robots = circles[:8], circles[8:]
    np.testing.assert_allclose([c.center for c in icds], centers)
    np.testing.assert_allclose([c.get_radius() for c in icds], radii)
    np.testing.assert_allclose([c.center for c in robots], plan.robots_at(t))
    obj = transform_points(SQUARE, plan.pose_at(t))
    assert any(np.allclose(p.get_path().vertices[:4], obj) for p in ax.patches)
    assert labels(ax) == ["object (pose of the step)", "current ICDs", "robots (r = 0.1)",
                          "goal (3, 1, 0.5 rad)", "object at the goal pose"]
    draw(4)
    assert ax.get_title().startswith(f"t = {T:.2f} s, step {plan.steps}/{plan.steps}")


def test_escape_gif_frames_and_progress(escape, tmp_path):
    robots, v = escape
    calls = []
    out = animate_escape(SQUARE, robots, R, v, tmp_path / "esc.gif", frames=4,
                         progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 4), (2, 4), (3, 4), (4, 4)]
    with Image.open(out) as im:
        assert im.n_frames == 4


@pytest.mark.parametrize(("kw", "match"), [
    ({"frames": 1}, r"frames must be an integer >= 2, got 1"),
    ({"frames": True}, r"frames must be an integer >= 2, got True"),
    ({"frames": 2.5}, r"frames must be an integer >= 2, got 2.5"),
    ({"fps": 0}, r"fps must be a finite number > 0, got 0"),
    ({"fps": True}, r"fps must be a finite number > 0, got True"),
    ({"progress": "bar"}, r"progress must be a callable progress\(done, total\) or None"),
])
def test_animation_options_are_validated_before_any_work(plan, escape, tmp_path, kw, match):
    robots, v = escape
    with pytest.raises(InvalidParameterError, match=match):
        animate_plan(plan, tmp_path / "a.gif", **kw)
    with pytest.raises(InvalidParameterError, match=match):
        animate_escape(SQUARE, robots, R, v, tmp_path / "b.gif", **kw)
    assert not (tmp_path / "a.gif").exists() and not (tmp_path / "b.gif").exists()


def test_a_failed_plan_cannot_be_animated(failed_plan, tmp_path):
    with pytest.raises(InvalidParameterError, match="plan must be a successful plan to animate, "
                                                     "got a failed plan"):
        animate_plan(failed_plan, tmp_path / "x.gif")


# ----------------------------------------------------------------------------- saving


def test_saved_png_is_a_picture_and_the_figure_is_closed(tmp_path):
    before = set(plt.get_fignums())
    ax = plot_capture(SQUARE, RING8, R)             # a pyplot figure of its own
    assert ax.figure.number not in before
    out = save(ax, tmp_path / "c.png")
    assert set(plt.get_fignums()) == before
    with Image.open(out) as im:
        lo, hi = zip(*im.convert("RGB").getextrema())
        assert im.width > 100 and im.height > 100 and max(hi) - min(lo) > 100
        # the legend beside the axes is inside the saved area: its right edge is not blank
        right = np.asarray(im.convert("L"))[:, -int(0.3 * im.width):]
        assert right.min() < 128


def test_drawings_are_deterministic(tmp_path):
    a = save(plot_capture(L_SHAPE, formation(L_SHAPE, R).robots, R), tmp_path / "a.png")
    b = save(plot_capture(L_SHAPE, formation(L_SHAPE, R).robots, R), tmp_path / "b.png")
    with Image.open(a) as ia, Image.open(b) as ib:
        assert np.array_equal(np.asarray(ia), np.asarray(ib))


def test_plotting_keeps_the_users_backend(plan, tmp_path):
    old = matplotlib.get_backend()
    matplotlib.use("svg")
    try:
        save(plot_plan(plan), tmp_path / "p.png")
        animate_plan(plan, tmp_path / "p.gif", frames=2)
        assert matplotlib.get_backend() == "svg"
    finally:
        matplotlib.use(old)
