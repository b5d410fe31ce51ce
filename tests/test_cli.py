import json
import subprocess
import sys

import numpy as np
import pytest

SQUARE = [[0, 0], [1, 0], [1, 1], [0, 1]]


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "corral.cli", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=300)


@pytest.fixture
def files(tmp_path):
    shape = tmp_path / "square.json"
    shape.write_text(json.dumps(SQUARE))
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    ring = np.c_[0.5 + 0.9 * np.cos(a), 0.5 + 0.9 * np.sin(a)]
    good = tmp_path / "ring.json"
    good.write_text(json.dumps(ring.tolist()))
    bad = tmp_path / "half.json"
    bad.write_text(json.dumps({"robots": ring[:4].tolist()}))
    return tmp_path, shape, good, bad


def test_width_json(files):
    _, shape, _, _ = files
    out = run("width", shape, "--json")
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["value"] == pytest.approx(1.0)


def test_check_exit_codes_and_plot(files):
    tmp, shape, good, bad = files
    ok = run("check", shape, "--robots", good, "--radius", 0.1, "--json", "--plot", tmp / "c.png")
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["captured"] is True
    assert (tmp / "c.png").stat().st_size > 1000
    no = run("check", shape, "--robots", bad, "--radius", 0.1)
    assert no.returncode == 1
    assert "gap-too-wide" in no.stdout


@pytest.mark.parametrize(
    "content, message",
    [
        ("[[0, 0], [1, 1], [0, 1], [1, 0]]", "self-intersects"),
        ("[[0, 0], [1, 0], [NaN, 1]]", "NaN"),
        ("not json", ""),
    ],
)
def test_bad_shape_exits_2_without_traceback(tmp_path, content, message):
    f = tmp_path / "bad.json"
    f.write_text(content)
    out = run("width", f)
    assert out.returncode == 2
    assert "Traceback" not in out.stderr
    assert message in out.stderr


def test_missing_file_and_bad_radius_exit_2(files):
    tmp, shape, good, _ = files
    assert run("width", tmp / "missing.json").returncode == 2
    out = run("check", shape, "--robots", good, "--radius", -1)
    assert out.returncode == 2 and "radius" in out.stderr and "Traceback" not in out.stderr


def test_subset_json(tmp_path):
    L = tmp_path / "L.json"
    L.write_text(json.dumps([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]))
    out = run("subset", L, "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["width"] == pytest.approx(np.sqrt(2), rel=1e-6)
    lo, hi = d["bounds"]
    assert lo <= d["width"] <= hi


def test_demo_writes_pictures(tmp_path):
    out = run("demo", "--out", tmp_path / "demo")
    assert out.returncode == 0, out.stderr + out.stdout
    assert (tmp_path / "demo" / "demo.png").stat().st_size > 1000


def test_formation_discs_verify_transport_chain(tmp_path):
    L = tmp_path / "L.json"
    L.write_text(json.dumps([[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]))
    f = run("formation", L, "--radius", 0.1, "--json", "--plot", tmp_path / "f.png")
    assert f.returncode == 0, f.stderr
    form = json.loads(f.stdout)
    (tmp_path / "f.json").write_text(f.stdout)
    assert form["capture"]["captured"] is True
    d = run("discs", L, "--robots", tmp_path / "f.json", "--radius", 0.1, "--json")
    assert d.returncode == 0, d.stderr
    assert min(json.loads(d.stdout)["radii"]) > 0
    v = run("verify", L, "--robots", tmp_path / "f.json", "--radius", 0.1, "--json")
    assert v.returncode == 0, v.stderr + v.stdout
    assert json.loads(v.stdout)["status"] == "caged"
    t = run("transport", L, "--goal", "3,1,0.5", "--radius", 0.1, "--robots", 8, "--json")
    assert t.returncode == 0, t.stderr
    assert json.loads(t.stdout)["success"] is True


def test_verify_escape_exit_1_and_gif(tmp_path):
    rect = tmp_path / "rect.json"
    rect.write_text(json.dumps([[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]))
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    (tmp_path / "r.json").write_text(json.dumps((1.8 * np.c_[np.cos(a), np.sin(a)]).tolist()))
    out = run("verify", rect, "--robots", tmp_path / "r.json", "--gif", tmp_path / "e.gif")
    assert out.returncode == 1, out.stderr
    assert "escapes" in out.stdout
    assert (tmp_path / "e.gif").stat().st_size > 1000


def test_transport_bad_goal_exit_2(tmp_path):
    sq = tmp_path / "sq.json"
    sq.write_text(json.dumps(SQUARE))
    out = run("transport", sq, "--goal", "1,2", "--radius", 0.1)
    assert out.returncode == 2 and "x,y,theta" in out.stderr


def test_discs_without_robots_uses_best_cage(tmp_path):
    sq = tmp_path / "sq.json"
    sq.write_text(json.dumps([[-1, -1], [1, -1], [1, 1], [-1, 1]]))
    out = run("discs", sq, "--radius", 0.1, "--n", 8, "--json")
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    assert len(d["radii"]) == 8 and min(d["radii"]) > 0.05
