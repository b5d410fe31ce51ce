"""corral.plot: one public package, Axes returned, legends, GIF frames, failed plans,
progress, saving, lazy matplotlib and no backend switching."""

import ast
import importlib.util
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
Image = pytest.importorskip("PIL.Image")

import matplotlib.pyplot as plt  # noqa: E402
from helpers import make_ring  # noqa: E402
from matplotlib.colors import to_hex  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import corral.plot  # noqa: E402
from corral import InvalidParameterError, capturing_discs, check_capture, formation  # noqa: E402
from corral import STRATEGIES, best_cage, convex_subset, plan_transport, verify  # noqa: E402
from corral.plot import (  # noqa: E402
    GAP_COLORS,
    ROLES,
    TIGHT,
    animate_escape,
    animate_plan,
    artists,
    plot_capture,
    plot_discs,
    plot_formation,
    plot_plan,
    plot_robots,
    plot_shape,
    plot_subset,
    plot_summary,
    plot_verdict,
    plot_width,
    save,
)
from corral.plot.transport import _PlanMovie  # noqa: E402
from corral.shapes import as_shape, transform_points  # noqa: E402

SRC = Path(corral.plot.__file__).resolve().parent.parent
CENTERED = np.array([[-1.0, -1], [1, -1], [1, 1], [-1, 1]])   # the square [-1, 1]^2
L_SHAPE = np.array([[0.0, 0], [3, 0], [3, 1], [1, 1], [1, 3], [0, 3]])
RING8 = make_ring(8, 1.9)
CAGE = (RING8, np.full(8, 0.2))
R = 0.1
GAP_LABELS = ["gap < W + 2r", f"tight: gap < W + 2r by < {TIGHT:.0%}", "too wide: gap >= W + 2r"]
WALL = np.array([[4.0, -1.0], [5.0, -1.0], [5.0, 1.0], [4.0, 1.0]])
START = (-2.0, 1.0, np.pi / 4)


def new_ax():
    """Axes of a figure that pyplot does not track (nothing to close)."""
    return Figure().add_subplot()


def labels(ax):
    legend = ax.get_legend()
    assert legend is not None, "the picture has no legend"
    return [t.get_text() for t in legend.get_texts()]


@pytest.fixture(scope="module")
def plan():
    p = plan_transport(CENTERED, (3.0, 1.0, 0.5), radius=R, discs=CAGE)
    assert p
    return p


@pytest.fixture(scope="module")
def failed_plan():
    p = plan_transport(CENTERED, (4.5, 0.0, 0.0), radius=R, discs=CAGE, obstacles=[WALL],
                       start=START)
    assert not p and p.reason == "goal-in-collision"
    return p


@pytest.fixture(scope="module")
def escape():
    robots = make_ring(5, 2.6)
    v = verify(CENTERED, robots, R)
    assert v.status == "escapes"
    return robots, v


# ----------------------------------------------------------------------------- the package


def test_importing_corral_imports_no_matplotlib():
    code = ("import sys, corral; a = sorted(m for m in sys.modules if m.startswith('matplotlib'));"
            "import corral.plot; b = sorted(m for m in sys.modules if m.startswith('matplotlib'));"
            "print(len(a), len(b))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["0", "0"]


def test_the_package_exports_its_sorted_public_names():
    names = corral.plot.__all__
    assert names == sorted(names)
    assert {"plot_shape", "plot_capture", "plot_subset", "plot_formation", "plot_discs",
            "plot_verdict", "animate_escape", "plot_plan", "animate_plan", "draw_demo",
            "save"} <= set(names)
    for name in names:
        assert getattr(corral.plot, name) is not None
        assert not name.startswith("_")


@pytest.mark.parametrize("old", ["plotting", "_plot_formation", "_plot_subsets",
                                 "_plot_transport", "_plot_verify"])
def test_the_old_private_plotting_modules_are_gone(old):
    assert importlib.util.find_spec(f"corral.{old}") is None


def test_no_backend_switching_in_the_library():
    offenders = [str(p.relative_to(SRC)) for p in SRC.rglob("*.py")
                 if "matplotlib.use(" in p.read_text() or "switch_backend" in p.read_text()]
    assert offenders == []


def _imports(path):
    """``(level, module, name)`` of every ``from ... import name`` in ``path``."""
    tree = ast.parse(path.read_text())
    return [(node.level, node.module or "", alias.name) for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) for alias in node.names]


@pytest.mark.parametrize("path", sorted((SRC / "plot").glob("*.py")), ids=lambda p: p.stem)
def test_the_plot_modules_import_no_private_names(path):
    for level, module, name in _imports(path):
        assert not name.startswith("_"), f"{path.name} imports {name} from {module}"
        if level >= 2:   # another corral module: public, or the shared validators
            assert not module.startswith("_") or module == "_checks", (path.name, module)
        if level == 0 and module.startswith("corral"):
            assert all(not part.startswith("_") for part in module.split(".")), module


# ----------------------------------------------------------------------------- one return type


def _drawings(plan, escape):
    """Every plot_* call of the package, on fresh axes: ``(name, call)``."""
    robots, v = escape
    f = formation(CENTERED, R, strategy="enclosing-circle", n=7)
    icd = capturing_discs(CENTERED, f.robots, R)
    return [
        ("plot_shape", lambda ax: plot_shape(L_SHAPE, ax)),
        ("plot_width", lambda ax: plot_width(L_SHAPE, ax)),
        ("plot_robots", lambda ax: plot_robots(RING8, R, ax)),
        ("plot_capture", lambda ax: plot_capture(CENTERED, RING8, R, ax=ax)),
        ("plot_subset", lambda ax: plot_subset(L_SHAPE, convex_subset(L_SHAPE, "partition"),
                                               ax=ax)),
        ("plot_formation", lambda ax: plot_formation(CENTERED, f, ax=ax)),
        ("plot_discs", lambda ax: plot_discs(CENTERED, icd, ax=ax)),
        ("plot_verdict", lambda ax: plot_verdict(CENTERED, robots, R, v, ax=ax)),
        ("plot_plan", lambda ax: plot_plan(plan, ax=ax)),
        ("plot_summary", lambda ax: plot_summary(_BATCH_ROWS, ax=ax)),
    ]


# rows of a formation batch, two with the verifier's verdict
_BATCH_ROWS = [{"task": "formation", "status": "ok", "param.radius": r, "result.n": n,
                "result.verify.status": s, "seconds": 0.1}
               for r, n, s in ((0.1, 4, "caged"), (0.1, 5, None), (0.2, 3, "escapes"))]


def test_every_plot_function_returns_the_axes_it_drew_on(plan, escape):
    calls = _drawings(plan, escape)
    # plot_execution is checked in tests/test_simulate.py, beside the simulations it draws
    assert sorted(name for name, _ in calls) == sorted(
        n for n in corral.plot.__all__ if n.startswith("plot_") and n != "plot_execution")
    for name, call in calls:
        ax = new_ax()
        assert call(ax) is ax, name
        roles = {a.get_gid() for a in ax.get_children() if a.get_gid() is not None}
        assert roles and roles <= set(ROLES), (name, roles - set(ROLES))
        assert ax.get_legend() is not None, name


def test_artists_finds_by_role_and_checks_the_role():
    ax = plot_robots(RING8, R, new_ax())
    assert len(artists(ax, "robot")) == 8 and len(artists(ax, "gap")) == 8
    assert [t.get_text() for t in artists(ax, "robot-number")] == [str(k) for k in range(8)]
    assert artists(ax, "icd") == []
    with pytest.raises(InvalidParameterError, match="role must be one of 'batch-row'"):
        artists(ax, "robots")


# ----------------------------------------------------------------------------- static pictures


def test_plot_shape_and_width_have_legend_entries():
    ax = plot_shape(L_SHAPE, new_ax())
    assert plot_width(CENTERED, ax) is ax
    assert labels(ax) == ["object", "support lines of the width W = 2"]
    lines = artists(ax, "width-line")
    assert len(lines) == 2 and all(ln.get_linestyle() == "--" for ln in lines)
    np.testing.assert_allclose([ln.get_ydata() for ln in lines],
                               [[-1.0, -1.0], [1.0, 1.0]])   # the lines y = -1 and y = 1
    (patch,) = artists(ax, "object")
    np.testing.assert_allclose(patch.get_path().vertices[:6], L_SHAPE)


def test_plot_shape_leaves_holes_open():
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from shapely.geometry import Polygon

    ring = np.array([[-2.0, -2], [2, -2], [2, 2], [-2, 2]])
    fig = Figure(figsize=(3, 3), dpi=50)
    ax = fig.add_subplot()
    plot_shape(as_shape(Polygon(ring, [CENTERED])), ax, facecolor="black")
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[..., :3]

    def pixel(x, y):
        px, py = ax.transData.transform((x, y))
        return img[img.shape[0] - int(round(py)), int(round(px))]

    assert pixel(1.5, 0.0).max() < 60          # the material is filled
    assert pixel(0.0, 0.0).min() > 200         # the hole is not


def test_gap_colours_follow_the_margin_scale():
    P = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    limit = 2.0
    # margins: comfortable, tight, too wide (negative), too wide within the tolerance
    margins = [0.5, 0.5 * TIGHT * limit, -0.1, 1e-13]
    ax = plot_robots(P, 0.1, new_ax(), margins=margins, limit=limit)
    discs = artists(ax, "robot")
    assert len(discs) == 4 and discs[0].get_radius() == pytest.approx(0.1)
    got = [to_hex(g.get_color()) for g in artists(ax, "gap")]
    assert got == [GAP_COLORS["ok"], GAP_COLORS["tight"], GAP_COLORS["wide"], GAP_COLORS["wide"]]
    assert labels(ax) == ["robots (r = 0.1), numbered in input order", *GAP_LABELS]
    # without margins the gaps are grey and the legend says so
    ax2 = plot_robots(P, 0.0, new_ax())
    assert {to_hex(g.get_color()) for g in artists(ax2, "gap")} == {GAP_COLORS["none"]}
    assert labels(ax2)[1:] == ["robot cycle"]
    # point robots are drawn as dots of a visible size
    assert artists(ax2, "robot")[0].get_radius() == pytest.approx(1e-3)


def test_gap_colours_are_read_only():
    with pytest.raises(TypeError):
        GAP_COLORS["ok"] = "black"


def test_plot_capture_legend_and_title_for_a_capture():
    res = check_capture(CENTERED, RING8, R)
    assert res
    ax = plot_capture(CENTERED, RING8, R, res, ax=new_ax())
    assert labels(ax) == ["object", "convex subset B (hatched)",
                          "support lines of the width W = 2",
                          "robots (r = 0.1), numbered in input order", *GAP_LABELS]
    assert ax.get_title().startswith("captured: W = 2, r = 0.1, W + 2r = 2.2")
    (hatched,) = artists(ax, "subset")
    assert hatched.get_hatch() == "//"
    gap_lines = artists(ax, "gap")
    assert len(gap_lines) == 8
    assert {to_hex(g.get_color()) for g in gap_lines} == {GAP_COLORS["ok"]}


def test_plot_capture_marks_the_wide_gap_of_a_failure():
    four = RING8[::2]
    res = check_capture(CENTERED, four, R)
    assert not res and res.reason == "gap-too-wide"
    ax = plot_capture(CENTERED, four, R, res, ax=new_ax())
    assert "not captured (gap-too-wide)" in ax.get_title()
    colours = [to_hex(ln.get_color()) for ln in artists(ax, "gap")]
    assert colours == [GAP_COLORS["wide"]] * 4   # 2.69 > W + 2r = 2.2 everywhere


def test_plot_capture_computes_the_verdict_with_the_given_tolerance():
    four = make_ring(4, 1.5)              # gaps 2.12 < W + 2r = 2.8: a margin of 24 %
    ax = plot_capture(CENTERED, four, 0.4, ax=new_ax())
    assert ax.get_title().startswith("captured: W = 2, r = 0.4, W + 2r = 2.8, max gap 2.121")
    assert {to_hex(g.get_color()) for g in artists(ax, "gap")} == {GAP_COLORS["ok"]}
    # a tolerance above the margin: the same gaps are too wide, in the title and the colours
    ax = plot_capture(CENTERED, four, 0.4, ax=new_ax(), tolerance=0.3)
    assert ax.get_title().startswith("not captured (gap-too-wide)")
    assert {to_hex(g.get_color()) for g in artists(ax, "gap")} == {GAP_COLORS["wide"]}


def test_plot_capture_draws_the_gaps_of_the_cycle_it_was_judged_on():
    """An extra robot inside the hull: the verdict rests on the hull cycle."""
    a1 = 2 * np.pi / 8
    P = np.insert(RING8, 1, 1.75 * np.array([np.cos(a1 / 2), np.sin(a1 / 2)]), axis=0)
    res = check_capture(CENTERED, P, R)
    ax = plot_capture(CENTERED, P, R, res, ax=new_ax())
    gap_lines = artists(ax, "gap")
    assert len(gap_lines) == len(res.cycle) == len(res.margins) == 8
    ends = {tuple(np.round(np.r_[ln.get_xdata()[0], ln.get_ydata()[0]], 9))
            for ln in gap_lines}
    assert ends == {tuple(np.round(P[i], 9)) for i in res.cycle}
    assert 1 not in set(res.cycle.tolist())


def test_plot_subset_legend():
    res = convex_subset(L_SHAPE, "partition")
    ax = plot_subset(L_SHAPE, res, ax=new_ax())
    assert labels(ax) == [
        "object", "convex partition pieces",
        f"convex subset B (partition), W = {res.width:.4g}",
        f"inscribed circle R = {res.circle[1]:.4g}", "support lines of the width of B"]
    assert len(artists(ax, "piece")) == len(res.pieces) >= 2
    assert len(artists(ax, "width-line")) == 2
    (circle,) = artists(ax, "inscribed-circle")
    assert circle.get_radius() == pytest.approx(res.circle[1])


def test_plot_formation_and_discs_legends():
    f = formation(CENTERED, R, strategy="enclosing-circle", n=7)
    ax = plot_formation(CENTERED, f, ax=new_ax())
    assert labels(ax) == ["object", "convex subset B", "formation curve (enclosing-circle)",
                          "robot cycle", "robots (7, r = 0.1)"]
    (curve,) = artists(ax, "formation-curve")
    np.testing.assert_allclose(curve.get_xydata()[:-1], f.curve)
    np.testing.assert_allclose([d.center for d in artists(ax, "robot")], f.robots)
    icd = capturing_discs(CENTERED, f.robots, R, maximal=True)
    ax = plot_discs(CENTERED, icd, ax=new_ax())
    assert labels(ax) == ["object", "convex subset B",
                          "independent capturing discs (maximal)",
                          "robot centers of the formation (r = 0.1)"]
    assert [d.get_radius() for d in artists(ax, "icd")] == pytest.approx(icd.radii)
    assert ax.get_title() == f"maximal ICDs: min radius {icd.min_radius:.4g}"


def test_plot_discs_names_the_strategy_of_a_best_cage():
    cage = best_cage(CENTERED, R, n=6)
    assert cage.strategy in STRATEGIES
    ax = plot_discs(CENTERED, cage, ax=new_ax())
    assert ax.get_title() == (f"maximal ICDs ({cage.strategy} formation): "
                              f"min radius {cage.min_radius:.4g}")


def test_formation_and_discs_share_one_legend_on_one_axes():
    f = formation(CENTERED, R, strategy="enclosing-circle", n=7)
    ax = plot_formation(CENTERED, f, ax=new_ax())
    plot_discs(CENTERED, capturing_discs(CENTERED, f.robots, R), ax=ax)
    keys = labels(ax)
    assert keys.count("object") == 1 and keys.count("convex subset B") == 1
    assert keys[-2:] == ["independent capturing discs (uniform)",
                         "robot centers of the formation (r = 0.1)"]


def test_plot_verdict_legends(escape):
    robots, v = escape
    ax = plot_verdict(CENTERED, robots, R, v, ax=new_ax(), ghosts=3)
    assert labels(ax) == ["object: escapes (the path is checked exactly)", "robots (5, r = 0.1)",
                          "escape path (the object's box center)", "object along the escape path"]
    assert len(artists(ax, "ghost")) == 3 and len(artists(ax, "escape-path")) == 1
    assert "elapsed" not in ax.get_title() and " s)" not in ax.get_title()
    caged = verify(CENTERED, RING8, R)
    assert caged.status == "caged"
    ax = plot_verdict(CENTERED, RING8, R, caged, ax=new_ax())
    assert labels(ax) == ["object: caged (proven: no motion frees it)", "robots (8, r = 0.1)"]
    assert to_hex(ax.patches[0].get_facecolor()) == to_hex("tab:green")
    assert artists(ax, "ghost") == [] and artists(ax, "escape-path") == []


def test_plot_verdict_escape_path_starts_at_the_given_object(escape):
    robots, v = escape
    ax = plot_verdict(CENTERED, robots, R, v, ax=new_ax(), ghosts=2)
    (track,) = artists(ax, "escape-path")
    np.testing.assert_allclose(track.get_xydata()[0], [0.0, 0.0])   # the box center at start
    np.testing.assert_allclose(track.get_xydata()[-1], v.path[-1, :2])
    last = transform_points(CENTERED, v.path[-1])
    np.testing.assert_allclose(artists(ax, "ghost")[-1].get_path().vertices[:4], last)


@pytest.mark.parametrize(("call", "match"), [
    (lambda plan, esc: plot_plan(plan, ax=new_ax(), ghosts=1), "ghosts must be an int >= 2"),
    (lambda plan, esc: plot_verdict(CENTERED, esc[0], R, esc[1], ax=new_ax(), ghosts=-1),
     "ghosts must be an int >= 0"),
    (lambda plan, esc: plot_verdict(CENTERED, esc[0], True, esc[1], ax=new_ax()),
     "radius must be a number >= 0, got True"),
    (lambda plan, esc: plot_robots([1.0, 2.0], R, new_ax()), r"robots must have shape \(n, 2\)"),
])
def test_picture_options_are_validated(plan, escape, call, match):
    with pytest.raises(InvalidParameterError, match=match):
        call(plan, escape)


def test_plot_plan_overview_legend(plan):
    ax = plot_plan(plan, ax=new_ax(), ghosts=4)
    T = plan.duration
    assert labels(ax) == ["object along the path", "start cage (ICDs at t = 0 s)",
                          f"goal cage (ICDs at t = {T:.3g} s)", "robot tracks (robot centers)",
                          "goal (3, 1, 0.5 rad)", "object at the goal pose"]
    assert "8 robots" in ax.get_title() and f"{plan.steps} ICD sets" in ax.get_title()
    assert len(artists(ax, "ghost")) == 4
    (star,) = artists(ax, "goal")
    assert star.get_marker() == "*" and star.get_xydata().tolist() == [[3.0, 1.0]]
    np.testing.assert_allclose([c.center for c in artists(ax, "start-cage")],
                               plan.discs_at(0.0)[0])
    np.testing.assert_allclose([c.center for c in artists(ax, "goal-cage")],
                               plan.discs_at(T)[0])
    # the robot tracks start and end at the robots' first and last positions
    tracks = artists(ax, "track")
    assert len(tracks) == 8
    np.testing.assert_allclose([t.get_xydata()[0] for t in tracks], plan.robots_at(0.0))
    np.testing.assert_allclose([t.get_xydata()[-1] for t in tracks], plan.robots_at(T))


def test_failed_plan_shows_object_goal_obstacles_and_reason(failed_plan):
    ax = plot_plan(failed_plan, ax=new_ax())
    assert ax.get_title().startswith(f"no plan: {failed_plan.reason}")
    assert labels(ax) == ["obstacles", "object at the start pose", "goal (4.5, 0, 0 rad)",
                          "object at the goal pose"]
    (obj,) = artists(ax, "object")
    np.testing.assert_allclose(obj.get_path().vertices[:4], transform_points(CENTERED, START))
    (goal,) = artists(ax, "goal-outline")
    np.testing.assert_allclose(goal.get_path().vertices[:4], CENTERED + [4.5, 0.0])
    (wall,) = artists(ax, "obstacle")
    np.testing.assert_allclose(wall.get_path().vertices[:4], WALL)
    assert [ln.get_marker() for ln in ax.lines] == ["*"]


class _FailedPlan(SimpleNamespace):
    """A failed plan with only the public attributes a picture may use."""

    def __bool__(self):
        return False


def test_failed_plan_uses_its_start_pose_and_detail():
    stub = _FailedPlan(success=False, reason="no-path", shape=as_shape(CENTERED),
                       goal=np.array([6.0, 0.0, 0.0]), start=np.array([-2.0, 1.0, np.pi / 4]),
                       obstacles=(), detail="no collision-free cage path within 1000 iterations")
    ax = plot_plan(stub, ax=new_ax())
    title = ax.get_title().replace("\n", " ")
    assert title == "no plan: no-path -- no collision-free cage path within 1000 iterations"
    (obj,) = artists(ax, "object")
    np.testing.assert_allclose(obj.get_path().vertices[:4], transform_points(CENTERED, stub.start))
    assert "obstacles" not in labels(ax)


def test_demo_figure_has_four_panels_with_legends_and_titles(plan):
    f = formation(CENTERED, R, strategy="enclosing-circle", n=8)
    demo = SimpleNamespace(shape=as_shape(CENTERED), subset=convex_subset(CENTERED),
                           formation=f, capture=f.capture,
                           discs=capturing_discs(CENTERED, f.robots, R, maximal=True),
                           verdict=verify(CENTERED, f.robots, R), plan=plan)
    ax = corral.plot.draw_demo(demo)
    try:
        panels = ax.figure.axes
        assert len(panels) == 4 and panels[0] is ax
        assert all(p.get_legend() is not None for p in panels)
        assert panels[1].get_title() == "fewest-robot formation: captured; verify: caged"
        assert panels[2].get_title().startswith("maximal capturing discs (smallest ")
        assert panels[3].get_title().startswith("moving cage: 8 robots")
        assert len(artists(panels[0], "subset")) == 1 and len(artists(panels[2], "icd")) == 8
    finally:
        plt.close(ax.figure)


# ----------------------------------------------------------------------------- animations


def test_plan_gif_frames_time_step_and_progress(plan, tmp_path):
    calls = []
    out = animate_plan(plan, tmp_path / "plan.gif", frames=5, fps=10,
                       progress=lambda done, total: calls.append((done, total)))
    assert out == str(tmp_path / "plan.gif")
    assert calls == [(1, 5), (2, 5), (3, 5), (4, 5), (5, 5)]
    with Image.open(out) as im:
        assert im.n_frames == 5
        frames = []
        for i in range(5):
            im.seek(i)
            frames.append(np.asarray(im.convert("RGB")))
    assert all(not np.array_equal(a, b) for a, b in zip(frames, frames[1:]))


def test_plan_frame_shows_time_step_icds_robots_and_goal(plan):
    movie = _PlanMovie(plan, 5)
    ax = movie.ax
    T = plan.duration
    movie.draw(2)
    t = 0.5 * T
    k = int(plan.set_index_at(t))
    assert ax.get_title() == f"t = {t:.2f} s, step {k + 1}/{plan.steps}  (frame 3/5)"
    centers, radii = plan.discs_at(t)
    icds, robots = artists(ax, "icd"), artists(ax, "robot")
    np.testing.assert_allclose([c.center for c in icds], centers)
    np.testing.assert_allclose([c.get_radius() for c in icds], radii)
    np.testing.assert_allclose([c.center for c in robots], plan.robots_at(t))
    (obj,) = artists(ax, "object")
    np.testing.assert_allclose(obj.get_path().vertices[:4],
                               transform_points(CENTERED, plan.pose_at(t)))
    assert labels(ax) == ["object (pose of the step)", "current ICDs", "robots (r = 0.1)",
                          "goal (3, 1, 0.5 rad)", "object at the goal pose"]
    movie.draw(4)
    assert ax.get_title().startswith(f"t = {T:.2f} s, step {plan.steps}/{plan.steps}")


def test_escape_gif_frames_and_progress(escape, tmp_path):
    robots, v = escape
    calls = []
    out = animate_escape(CENTERED, robots, R, v, tmp_path / "esc.gif", frames=4,
                         progress=lambda done, total: calls.append((done, total)))
    assert out == str(tmp_path / "esc.gif")
    assert calls == [(1, 4), (2, 4), (3, 4), (4, 4)]
    with Image.open(out) as im:
        assert im.n_frames == 4


@pytest.mark.parametrize(("kw", "match"), [
    ({"frames": 1}, r"frames must be an int >= 2, got 1"),
    ({"frames": True}, r"frames must be an int >= 2, got True"),
    ({"frames": 2.5}, r"frames must be an int >= 2, got 2.5"),
    ({"fps": 0}, r"fps must be a finite number > 0, got 0"),
    ({"fps": True}, r"fps must be a number > 0, got True"),
    ({"progress": "bar"}, r"progress must be a callable progress\(done, total\) or None"),
])
def test_animation_options_are_validated_before_any_work(plan, escape, tmp_path, kw, match):
    robots, v = escape
    with pytest.raises(InvalidParameterError, match=match):
        animate_plan(plan, tmp_path / "a.gif", **kw)
    with pytest.raises(InvalidParameterError, match=match):
        animate_escape(CENTERED, robots, R, v, tmp_path / "b.gif", **kw)
    assert not (tmp_path / "a.gif").exists() and not (tmp_path / "b.gif").exists()


def test_a_failed_plan_cannot_be_animated(failed_plan, tmp_path):
    with pytest.raises(InvalidParameterError, match="plan must be a successful plan to animate, "
                                                     "got a failed plan"):
        animate_plan(failed_plan, tmp_path / "x.gif")


def test_a_caged_verdict_cannot_be_animated(tmp_path):
    caged = verify(CENTERED, RING8, R)
    with pytest.raises(InvalidParameterError, match="verdict must be an escape to animate, "
                                                     "got status 'caged'"):
        animate_escape(CENTERED, RING8, R, caged, tmp_path / "x.gif")
    assert not (tmp_path / "x.gif").exists()


# ----------------------------------------------------------------------------- saving


def test_saved_png_is_a_picture_and_the_figure_is_closed(tmp_path):
    before = set(plt.get_fignums())
    ax = plot_capture(CENTERED, RING8, R)             # a pyplot figure of its own
    assert ax.figure.number not in before
    out = save(ax, tmp_path / "c.png")
    assert out == str(tmp_path / "c.png")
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
