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
