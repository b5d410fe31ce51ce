"""The playground (corral.serve): its document logic without a browser, then the page
in a real headless browser against a running ``corral serve``."""

import base64
import importlib
import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

import corral
from corral.cli import cli as corral_cli
from corral.cli import main as cli_main
from helpers import make_ring
from corral.errors import InvalidParameterError, MissingDependencyError

bokeh_document = pytest.importorskip("bokeh.document", reason="the playground needs bokeh")
from corral.serve import Playground, make_document, scene_files  # noqa: E402

SRC = Path(__file__).resolve().parent.parent / "src"
L_RING = make_ring(6, 3.0, (1.5, 1.5))  # around the L shape, gaps too wide


@pytest.fixture
def page(tmp_path) -> Playground:
    """A playground on a fresh document: the L shape, r = 0.1, export into tmp_path."""
    return make_document(bokeh_document.Document(), radius=0.1, out=tmp_path)


def browser_upload(pg: Playground, name: str, content: bytes) -> None:
    """What the browser sends for a file chosen in the upload widget."""
    pg.upload_input.set_from_json("filename", name)
    pg.upload_input.set_from_json("value", base64.b64encode(content).decode())


def verdict(pg: Playground) -> str:
    return pg.verdict_div.text


# ----------------------------------------------------------------------------- document logic


def test_the_page_opens_captured_with_the_subset_and_the_gaps(page):
    assert "verdict: captured" in verdict(page)
    assert page.capture and len(page.robots) == len(page.gaps_src.data["x0"])
    assert len(page.subset_src.data["x"]) >= 3
    assert page.example_select.value == "l_shape"
    assert f"W = {page.capture.width:.4g}" in verdict(page)


def test_moving_a_robot_away_breaks_the_capture_and_colours_its_gaps_red(page):
    from corral.plot import GAP_COLORS

    page.set_robots(make_ring(12, 2.4, (1.5, 1.5)))
    assert "verdict: captured" in verdict(page)
    page.set_robots(make_ring(8, 3.0, (1.5, 1.5)))
    assert "not captured (gap-too-wide)" in verdict(page)
    assert GAP_COLORS["wide"] in page.gaps_src.data["color"]
    assert np.min(page.gaps_src.data["margin"]) < 0


def test_the_radius_slider_moves_the_verdict_and_the_robot_discs(page):
    page.radius_slider.value = 0.0
    assert page.robot_discs.glyph.radius == 0.0 and "r = 0," in verdict(page)
    page.set_radius(0.9)  # the robots now overlap the object
    assert "not captured" in verdict(page)
    assert page.radius_slider.value == 0.9


def test_no_robots_says_so(page):
    page.set_robots(np.empty((0, 2)))
    assert "no robots" in verdict(page) and page.capture is None


@pytest.mark.parametrize("strategy, n", [("fewest", 0), ("hull", 8), ("enclosing-circle", 0)])
def test_a_formation_button_places_robots_that_capture(page, strategy, n):
    page.set_robots(np.empty((0, 2)))
    page.strategy_select.value, page.n_spinner.value = strategy, n
    page.place_formation()
    assert "verdict: captured" in verdict(page)
    assert n == 0 or len(page.robots) == n
    assert strategy in page.result_div.text


@pytest.mark.parametrize("kind", ["uniform", "maximal"])
def test_capturing_discs_are_drawn_around_the_robots(page, kind):
    page.discs_select.value = kind
    page.find_discs()
    d = page.discs_src.data
    assert len(d["x"]) == len(page.robots) and min(d["rho"]) > 0
    assert f"capturing discs ({kind})" in page.result_div.text
    page.set_robots(page.robots)  # a change of robots clears the discs
    assert not page.discs_src.data["x"]


def test_verify_proves_the_formation_and_animates_an_escape(page):
    page.run_verify()
    assert "verify: caged" in page.result_div.text and not page.moving_src.data["xs"]
    page.set_robots(L_RING)
    page.run_verify()
    assert "verify: escapes" in page.result_div.text
    assert page.moving_src.data["xs"] and len(page.trace_src.data["x"]) > 1


def test_a_transport_to_the_clicked_goal_and_its_simulation(page, monkeypatch):
    with pytest.raises(InvalidParameterError, match="goal: pick the star tool"):
        page.run_transport()
    page.goal_angle.value = 90
    page.goal_src.data = {"x": [8.0], "y": [1.0]}
    assert page.ghost_src.data["xs"]  # the object drawn at the goal
    goal = page.goal
    centroid = corral.transform_points(np.array([page.shape.geometry.centroid.coords[0]]), goal)
    np.testing.assert_allclose(centroid[0], [8.0, 1.0], atol=1e-12)
    assert goal[2] == pytest.approx(np.pi / 2)
    page.goal_angle.value = 0  # a turn makes the plan longer and the test slower
    page.run_transport()
    assert "transport: plan found" in page.result_div.text and page.plan
    assert page.moving_robots_src.data["x"]
    # the physics runs in the browser test (in the server's process): a simulation leaves
    # this process in a state where a later GEOS call reports a stray divide-by-zero
    simulate = importlib.import_module("corral.simulate")
    plan = page.plan
    monkeypatch.setattr(simulate, "simulate", lambda p, feedback: FakeExecution(plan, feedback))
    page.feedback_box.active = [0]
    page.run_simulation()
    assert "simulation (feedback): arrived" in page.result_div.text
    assert "0 capture lapses" in page.result_div.text
    assert len(page.trace_src.data["x"]) == 5 and page.moving_src.data["xs"]


class FakeExecution:
    """What the page reads of an :class:`corral.Execution`: the plan's poses, as if run."""

    reason, detail, lapses = "arrived", "the object came to rest", np.empty((0, 2))
    final_error = np.zeros(2)

    def __init__(self, plan, feedback):
        assert feedback is True
        ts = np.linspace(0, plan.duration, 5)
        self.poses = np.array([plan.pose_at(t) for t in ts])
        self.robots = np.array([plan.robots_at(t) for t in ts])

    def __bool__(self):
        return True


def test_an_obstacle_in_the_way_gives_a_failed_plan_with_its_reason(page):
    page.obstacles_src.data = {"xs": [[-1, 4, 4, -1]], "ys": [[-0.3, -0.3, 0.3, 0.3]]}
    page.goal_src.data = {"x": [8.0], "y": [1.0]}
    page.run_transport()
    assert "transport: no plan (start-in-collision)" in page.result_div.text


def test_simulate_needs_a_plan(page):
    with pytest.raises(InvalidParameterError, match="plan a transport first"):
        page.run_simulation()


def test_a_malformed_upload_is_a_message_not_a_traceback(page):
    browser_upload(page, "bad.json", b"[[0, 0], [1,")
    text = page.message_div.text
    assert "error:" in text and "bad.json" in text and "Traceback" not in text
    assert page.example_select.value == "l_shape" and "verdict: captured" in verdict(page)


def test_an_unknown_suffix_is_refused_by_name(page):
    with pytest.raises(InvalidParameterError, match=r"'shape.doc'.*must end in one of"):
        page.upload("shape.doc", b"")


def test_an_uploaded_shape_replaces_the_object(page):
    browser_upload(page, "tri.wkt", b"POLYGON ((0 0, 4 0, 0 4, 0 0))")
    assert page.shape.area == 8.0 and "loaded tri.wkt" in page.message_div.text
    assert "verdict: captured" in verdict(page)


def test_a_shape_without_a_formation_is_shown_without_robots(page, monkeypatch):
    formation = importlib.import_module("corral.formation")  # corral.formation is a function

    def infeasible(*args, **kwargs):
        raise corral.InfeasibleError("no room for the robots")

    monkeypatch.setattr(formation, "formation", infeasible)
    page.upload("tri.wkt", b"POLYGON ((0 0, 4 0, 0 4, 0 0))")
    assert page.shape.area == 8.0 and "no room for the robots" in page.message_div.text
    assert "no robots" in verdict(page)


def test_a_bad_radius_is_refused_by_name(tmp_path):
    with pytest.raises(InvalidParameterError, match="radius"):
        make_document(bokeh_document.Document(), radius=-1.0, out=tmp_path)


def test_choosing_an_example_loads_it(page):
    page.example_select.value = "square"
    assert page.shape.area == 1.0 and "verdict: captured" in verdict(page)
    with pytest.raises(InvalidParameterError, match="example must be one of"):
        page.load_example("no-such-shape")


def test_the_export_writes_what_the_cli_reads(page, tmp_path):
    page.obstacles_src.data = {"xs": [[5, 6, 6]], "ys": [[0, 0, 1]]}
    files = page.export()
    assert sorted(files) == ["obstacles.json", "robots.json", "scene.png", "shape.json"]
    assert files["scene.png"].stat().st_size > 10_000
    assert json.loads(files["obstacles.json"].read_text())["obstacles"] == [[[5, 0], [6, 0],
                                                                            [6, 1]]]
    assert corral.read_shape(files["shape.json"]).area == page.shape.area
    code = cli_main(["check", str(files["shape.json"]), "--robots",
                            str(files["robots.json"]), "--radius", "0.1"])
    assert code == 0
    assert "corral check shape.json" in page.export_div.text


def test_scene_files_round_trip():
    files = scene_files([[0, 0], [2, 0], [0, 2]], [[1, 1]], [[[3, 3], [4, 3], [4, 4]]])
    assert files["robots.json"] == {"robots": [[1.0, 1.0]]}
    assert files["shape.json"]["exterior"][1] == [2.0, 0.0]


def test_a_given_shape_robots_and_radius(tmp_path):
    pg = make_document(bokeh_document.Document(), shape=[[0, 0], [1, 0], [1, 1], [0, 1]],
                       robots=[[-1, -1], [2, -1], [2, 2], [-1, 2]], radius=0.05, out=tmp_path)
    assert "not captured (gap-too-wide)" in verdict(pg) and pg.radius == 0.05


def test_without_bokeh_a_clear_error(monkeypatch):
    from corral import serve

    monkeypatch.setitem(sys.modules, "bokeh", None)
    with pytest.raises(MissingDependencyError, match=r"pip install 'corral\[serve\]'"):
        serve._bokeh()


def test_the_serve_command_has_help_with_its_exit_codes():
    from click.testing import CliRunner

    res = CliRunner().invoke(corral_cli, ["serve", "-h"])
    assert res.exit_code == 0 and res.stdout.startswith("Usage: corral serve [OPTIONS] [SHAPE]")
    assert "Exit 0" in res.stdout and "--port" in res.stdout


@pytest.mark.parametrize("args, message", [
    (["none.json"], "does not exist"),
    (["--port", "70000"], "--port"),
    (["--radius", "-1"], "--radius must be >= 0"),
    (["l_shape", "--robots", "none.json"], "--robots"),
])
def test_the_cli_refuses_bad_input_before_serving(tmp_path, monkeypatch, capsys, args, message):
    monkeypatch.chdir(tmp_path)
    assert cli_main(["serve", *args]) == 2
    assert message in capsys.readouterr().err


# ----------------------------------------------------------------------------- in a browser

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    """``corral serve l_shape --radius 0.1`` in a subprocess; yields its URL."""
    port, out = _free_port(), tmp_path_factory.mktemp("scene")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH",
                                                                                  "")])}
    proc = subprocess.Popen([sys.executable, "-m", "corral.cli", "serve", "l_shape",
                             "--radius", "0.1", "--port", str(port), "--out", str(out)],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    url = f"http://127.0.0.1:{port}/"
    try:
        for _ in range(300):  # at most 30 s
            if proc.poll() is not None:
                pytest.fail(f"corral serve stopped: {proc.stdout.read().decode()}")
            try:
                urllib.request.urlopen(url, timeout=1).close()
                break
            except OSError:
                time.sleep(0.1)
        yield url
    finally:
        proc.terminate()
        proc.wait(timeout=10)
        proc.stdout.close()


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api", reason="the browser tests need "
                                   "playwright (pip install 'corral[test]')")
    if CHROMIUM is None:
        pytest.skip("no Chromium to drive: apt-get install chromium chromium-driver")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        yield b
        b.close()


@pytest.fixture(scope="module")
def web(server, browser):
    """One page (one server session) for the browser tests, which run in file order, each
    leaving the object captured; ``web.requests`` lists every URL the page asked for.
    (A page takes seconds to load on a busy 2-core machine: one load keeps the tests
    short.)"""
    pg = browser.new_page(viewport={"width": 1300, "height": 1000})
    pg.requests = []
    pg.on("request", lambda r: pg.requests.append(r.url))
    t = time.perf_counter()
    pg.goto(server)
    pg.wait_for_selector(".corral-verdict", timeout=30_000)
    pg.load_time = time.perf_counter() - t
    yield pg
    pg.close()


_ROBOTS_ON_SCREEN = """() => {
  const doc = Bokeh.documents[0];
  const plot = doc.get_model_by_name('corral-plot');
  const view = Bokeh.index.get_one(plot);
  const box = view.el.getBoundingClientRect();
  const data = doc.get_model_by_name('robots').data_source.data;
  const to = (x, y) => [box.left + view.frame.x_scale.compute(x),
                        box.top + view.frame.y_scale.compute(y)];
  return {robots: Array.from(data.x, (x, i) => to(x, data.y[i])),
          center: to(1.5, 1.5), unit: to(1, 0)[0] - to(0, 0)[0]};
}"""


def _verdict_text(web) -> str:
    return web.inner_text(".corral-verdict")


def _wait_for(web, selector: str, text: str, timeout: float = 20_000):
    web.wait_for_function(
        """([sel, text]) => { const pierce = (root) => { for (const el of
             root.querySelectorAll('*')) { if (el.matches(sel) && el.textContent.includes(text))
             return true; if (el.shadowRoot && pierce(el.shadowRoot)) return true; }
             return false; }; return pierce(document); }""",
        arg=[selector, text], timeout=timeout)


def _drag(web, a, b) -> None:
    web.mouse.move(*a)
    web.mouse.down()
    web.mouse.move(*b, steps=8)
    web.mouse.up()


def test_the_page_loads_offline_with_the_verdict(web, server):
    assert "verdict: captured" in _verdict_text(web)
    assert web.load_time < 30
    outside = [u for u in web.requests if not u.startswith(server.rstrip("/"))
               and not u.startswith("ws://127.0.0.1")]
    assert not outside, f"the page asked beyond the local server: {outside}"


def test_a_drag_breaks_the_capture_and_dragging_back_restores_it(web):
    scene = web.evaluate(_ROBOTS_ON_SCREEN)
    a = scene["robots"][0]
    c = scene["center"]
    far = [c[0] + 4 * (a[0] - c[0]), c[1] + 4 * (a[1] - c[1])]
    _drag(web, a, far)
    _wait_for(web, ".corral-verdict", "not captured")
    _drag(web, far, a)
    _wait_for(web, ".corral-verdict", "verdict: captured")


def test_the_formation_button_places_robots_the_page_reports_captured(web):
    web.get_by_role("button", name="clear robots").click()
    _wait_for(web, ".corral-verdict", "no robots")
    web.get_by_role("button", name="place a formation").click()
    _wait_for(web, ".corral-result", "formation (fewest)")
    assert "verdict: captured" in _verdict_text(web)
    assert len(web.evaluate(_ROBOTS_ON_SCREEN)["robots"]) >= 3


def test_verify_shows_its_verdict(web):
    web.get_by_role("button", name="verify").click()
    _wait_for(web, ".corral-result", "verify: caged")


def test_a_transport_to_a_clicked_goal_among_drawn_obstacles(web):
    # zoom out first: a loose cage's footprint (where the object may rattle) is large
    web.mouse.move(*web.evaluate(_ROBOTS_ON_SCREEN)["center"])
    web.mouse.wheel(0, 400)
    web.wait_for_timeout(300)
    scene = web.evaluate(_ROBOTS_ON_SCREEN)
    (x0, y0), unit = scene["center"], scene["unit"]

    def at(x, y):  # page pixels of the world point (1.5 + x, 1.5 + y)
        return x0 + x * unit, y0 - y * unit

    def press(x, y):  # press and hold: the polygon tool's first and last corner
        web.mouse.move(*at(x, y))
        web.mouse.down()
        web.wait_for_timeout(450)
        web.mouse.up()

    web.locator('[title^="obstacles: press and hold"]').click()
    press(-0.5, -7)
    web.mouse.click(*at(0.5, -7))
    press(0, -6.5)
    web.locator('[title="transport goal: click to place"]').click()
    web.mouse.click(*at(3.5, 0))
    web.get_by_role("button", name="transport to the goal").click()
    _wait_for(web, ".corral-result", "transport: plan found", timeout=40_000)
    xs = web.evaluate("() => Bokeh.documents[0].get_model_by_name('obstacles').data_source.data.xs")
    assert len(xs) == 1 and len(xs[0]) == 3  # the triangle drawn, sent to the server
    web.get_by_role("button", name="simulate the transport").click()
    _wait_for(web, ".corral-result", "simulation (open loop):", timeout=40_000)
    web.locator('[title="robots: click to add, drag, Backspace deletes"]').click()


def test_a_malformed_upload_shows_an_error_message(web):
    web.locator("input[type=file]").set_input_files(
        files=[{"name": "bad.json", "mimeType": "application/json", "buffer": b"[[0, 0], [1,"}])
    _wait_for(web, ".corral-message", "error:")
    text = web.inner_text(".corral-message")
    assert "bad.json" in text and "Traceback" not in text


def test_the_export_is_linked_in_the_page(web, server):
    web.get_by_role("button", name="export the scene (JSON + PNG)").click()
    _wait_for(web, ".corral-export", "scene.png")
    robots = web.request.get(server + "files/robots.json").json()["robots"]
    assert len(robots) == len(web.evaluate(_ROBOTS_ON_SCREEN)["robots"])
    assert web.request.get(server + "files/scene.png").body()[:4] == b"\x89PNG"


def test_a_screenshot_shows_the_scene(web, tmp_path):
    from PIL import Image

    path = tmp_path / "page.png"
    web.screenshot(path=str(path))
    img = np.asarray(Image.open(path).convert("RGB"))
    assert img.shape[0] > 500 and img.shape[1] > 1000
    colours = np.unique(img.reshape(-1, 3), axis=0)
    assert len(colours) > 50  # not a blank page: the object, robots, gaps, widgets
