import dataclasses
import errno
import importlib
import json
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

import corral
from corral import cli as cli_module
from corral.cli import cli, main
from helpers import SQUARE as _SQUARE

SQUARE = _SQUARE.tolist()  # written to JSON files
L_SHAPE = [[0, 0], [2, 0], [2, 1], [1, 1], [1, 2], [0, 2]]
COMMANDS = ["width", "check", "subset", "formation", "discs", "verify", "transport", "simulate",
            "batch", "report", "demo"]
ROBOTS_SCHEMA = 'JSON [[x, y], ...] or {"robots": [[x, y], ...]}'


def module(name):
    """A corral module (``corral.verify`` is also the name of a function)."""
    return importlib.import_module(f"corral.{name}")


def run(*args, cwd=None):
    """The CLI in a fresh process, as a user runs it."""
    return subprocess.run([sys.executable, "-m", "corral.cli", *map(str, args)],
                          capture_output=True, text=True, encoding="utf-8", cwd=cwd, timeout=300)


def invoke(*args):
    """The CLI in this process (cheaper; stdout and stderr kept apart)."""
    return CliRunner().invoke(cli, [str(a) for a in args])


def no_traceback(result):
    text = (result.stdout or "") + (result.stderr or "")
    return "Traceback" not in text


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


# ----------------------------------------------------------------------------- the contract


@pytest.mark.parametrize(
    "args, code, out, err",
    [
        ([], 0, "Usage: corral", ""),
        (["-h"], 0, "Exit codes", ""),
        (["--help"], 0, "transport", ""),
        (["--version"], 0, f"corral {corral.__version__}\n", ""),
        (["no-such-command"], 2, "", "error: No such command 'no-such-command'"),
        (["width", "--no-such-option", "x.json"], 2, "", "--no-such-option"),
        (["width"], 2, "", "Missing argument 'SHAPE'"),
    ],
)
def test_usage_in_a_fresh_process(args, code, out, err):
    res = run(*args)
    assert res.returncode == code, res.stderr
    assert out in res.stdout and err in res.stderr
    assert no_traceback(res)
    if code == 2:
        assert res.stdout == "" and len(res.stderr.strip().splitlines()) == 1


def test_version_is_the_whole_line():
    assert run("--version").stdout == f"corral {corral.__version__}\n"


@pytest.mark.parametrize("command", COMMANDS)
@pytest.mark.parametrize("flag", ["-h", "--help"])
def test_help_on_every_command(command, flag):
    res = invoke(command, flag)
    assert res.exit_code == 0
    assert res.stdout.startswith(f"Usage: corral {command} [OPTIONS]")


def test_every_command_states_its_exit_codes():
    for command in COMMANDS:
        assert "Exit 0" in invoke(command, "-h").stdout, command


def test_units_and_cycle_order_in_help():
    text = invoke("-h").stdout
    assert "radians" in text and "R(theta) p + (x, y)" in text and "cycle order" in text
    assert "[[x, y], ...]" in text  # brackets survive
    assert "theta in radians" in invoke("transport", "-h").stdout


@pytest.mark.parametrize(
    "args, needle",
    [
        (["check", "{shape}", "--radius", "0.1"], "Missing option '--robots'"),
        (["check", "{shape}", "--robots", "{good}"], "Missing option '--radius'"),
        (["verify", "{shape}", "--robots", "{good}"], "Missing option '--radius'"),
        (["formation", "{shape}"], "Missing option '--radius'"),
        (["discs", "{shape}"], "Missing option '--radius'"),
        (["transport", "{shape}", "--goal", "1,0,0"], "Missing option '--radius'"),
        (["check", "{shape}", "--robots", "{good}", "--radius", "abc"],
         "--radius must be a number, got 'abc'"),
        (["check", "{shape}", "--robots", "{good}", "--radius", "-1"], "--radius must be >= 0"),
        (["check", "{shape}", "--robots", "{good}", "--radius", "inf"],
         "--radius must be a finite number, got inf"),
        (["width", "{shape}", "--pixel-size", "-1"], "--pixel-size must be > 0, got -1"),
        (["width", "{shape}", "--max-deviation", "0"], "--max-deviation must be > 0, got 0"),
        (["width", "{shape}", "--svg-index", "-1"], "--svg-index"),
        (["width", "{shape}", "--component", "-1"],
         "--component must be 'largest' or an integer >= 0, got '-1'"),
        (["subset", "{shape}", "--seed", "-5"], "--seed"),
        (["formation", "{shape}", "--radius", "0.1", "--n", "x"], "--n"),
        (["formation", "{shape}", "--radius", "0.1", "--strategy", "nope"], "fewest"),
        (["subset", "{shape}", "--method", "nope"], "optimal-partition"),
        (["transport", "{shape}", "--goal", "1,2", "--radius", "0.1"], "x,y,theta"),
        (["transport", "{shape}", "--goal", "nan,0,0", "--radius", "0.1"], "got 'nan,0,0'"),
        (["transport", "{shape}", "--goal", "1,0,0", "--start", "0,0,inf", "--radius", "0.1"],
         "--start must be three finite numbers x,y,theta (theta in radians), got '0,0,inf'"),
        (["transport", "{shape}", "--goal", "1,0,0", "--radius", "0.1", "--planner-time", "0"],
         "--planner-time must be > 0, got 0"),
        (["transport", "{shape}", "--goal", "1,0,0", "--radius", "0.1", "--speed", "-2"],
         "--speed must be > 0, got -2"),
        (["transport", "{shape}", "--goal", "1,0,0", "--radius", "0.1", "--robots", "8"],
         "No such option '--robots'"),
        (["discs", "{shape}", "--robots", "{good}", "--radius", "0.1", "--n", "8"],
         "--n applies only without --robots"),
        (["verify", "{shape}", "--robots", "{good}", "--radius", "0.1", "--resolution", "2"],
         "--resolution must be"),
    ],
)
def test_bad_options_exit_2_naming_the_flag(files, args, needle):
    tmp, shape, good, _ = files
    res = invoke(*[a.format(shape=shape, good=good) for a in args])
    assert res.exit_code == 2, res.stdout
    assert needle in res.stderr
    assert res.stderr.startswith("error: ") and len(res.stderr.splitlines()) == 1
    assert res.stdout == ""


@pytest.mark.parametrize("name", ["nosuch[/x].json", "ü.json", "[red]no[/red].json"])
def test_missing_files_with_awkward_names_print_literally(files, name):
    tmp, shape, good, _ = files
    res = run("width", name, cwd=tmp)
    assert res.returncode == 2 and no_traceback(res)
    assert f"error: shape file '{name}' does not exist" in res.stderr
    res = run("check", shape, "--robots", name, "--radius", 0.1, cwd=tmp)
    assert res.returncode == 2 and no_traceback(res)
    assert f"--robots: cannot read '{name}'" in res.stderr


def test_existing_file_with_markup_in_its_name(tmp_path):
    f = tmp_path / "[bold]sq ü.json"
    f.write_text(json.dumps(SQUARE))
    res = run("width", f.name, cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    assert "[bold]sq ü.json" in res.stdout


@pytest.mark.parametrize(
    "content, got",
    [
        ([[1, 2, 3]], "item 0 is [1, 2, 3]"),
        ([[0, 0], [1, True]], "item 1 is [1, true]"),
        ([[0, 0], ["1", 2]], 'item 1 is ["1", 2]'),
        ({"robot": [[0, 0]]}, 'got an object with keys ["robot"]'),
        (5, "got 5"),
        ({"robots": {"x": 1}}, 'got an object with keys ["x"]'),
    ],
)
def test_bad_robots_schema_exits_2_and_shows_the_schema(files, content, got):
    tmp, shape, _, _ = files
    r = tmp / "robots.json"
    r.write_text(json.dumps(content))
    for command in ("check", "verify", "discs"):
        res = invoke(command, shape, "--robots", r, "--radius", 0.1)
        assert res.exit_code == 2, (command, res.stdout)
        assert ROBOTS_SCHEMA in res.stderr and got in res.stderr


@pytest.mark.parametrize("content", ["not json", "[[0, 0],"])
def test_robots_file_that_is_not_json(files, content):
    tmp, shape, _, _ = files
    r = tmp / "robots.json"
    r.write_text(content)
    res = invoke("check", shape, "--robots", r, "--radius", 0.1)
    assert res.exit_code == 2
    assert res.stderr.startswith(f"error: --robots: {str(r)!r} is not JSON")


def test_robots_file_that_is_a_folder(files):
    tmp, shape, _, _ = files
    res = invoke("check", shape, "--robots", tmp, "--radius", 0.1)
    assert res.exit_code == 2 and res.stderr.startswith("error: --robots: cannot read")


@pytest.mark.parametrize(
    "content, got",
    [
        ([[0, 0], [1, 0], [0, 1]], "item 0 is [0, 0]"),
        ([[[0, 0], [1, 0]]], "item 0 is [[0, 0], [1, 0]]"),
        ({"obstacle": []}, "keys"),
    ],
)
def test_bad_obstacles_schema(files, content, got):
    tmp, shape, _, _ = files
    o = tmp / "obs.json"
    o.write_text(json.dumps(content))
    res = invoke("transport", shape, "--goal", "3,0,0", "--radius", 0.1, "--obstacles", o)
    assert res.exit_code == 2
    assert 'JSON [[[x, y], ...], ...] or {"obstacles": [[[x, y], ...], ...]}' in res.stderr
    assert got in res.stderr


def test_obstacles_wrapped_in_an_object_are_read(files, monkeypatch):
    tmp, shape, _, _ = files
    o = tmp / "obs.json"
    box = [[5, 5], [6, 5], [6, 6], [5, 6]]
    o.write_text(json.dumps({"obstacles": [box]}))
    seen = {}

    def fake(*args, **kwargs):
        seen.update(kwargs)
        raise corral.InvalidParameterError("speed must be > 0, got 0")

    monkeypatch.setattr(module("transport"), "plan_transport", fake)
    res = invoke("transport", shape, "--goal", "3,0,0", "--radius", 0.1, "--obstacles", o)
    assert res.exit_code == 2 and res.stderr == "error: --speed must be > 0, got 0\n"
    assert [ob.tolist() for ob in seen["obstacles"]] == [box]
    assert seen["start"] == (0.0, 0.0, 0.0) and seen["n"] is None


# ----------------------------------------------------------------------------- output paths


def _forbid_work(monkeypatch):
    """Make reading any shape fail the test: output paths must be checked first."""
    def no(*args, **kwargs):
        raise AssertionError("work started before the output paths were checked")

    monkeypatch.setattr(module("readers"), "read_shape", no)
    monkeypatch.setattr(module("demo"), "run", no)


@pytest.mark.parametrize(
    "args, needle",
    [
        (["check", "{shape}", "--robots", "{good}", "--radius", "0.1", "--plot", "out.xyz"],
         "--plot must end in .png (allowed: .png), got 'out.xyz'"),
        (["check", "{shape}", "--robots", "{good}", "--radius", "0.1", "--plot",
          "missing-dir/x.png"], "--plot: folder 'missing-dir' does not exist"),
        (["check", "{shape}", "--robots", "{good}", "--radius", "0.1", "--plot", "{tmp}"],
         "--plot must end in .png"),
        (["check", "{shape}", "--robots", "{good}", "--radius", "0.1", "--plot", "{tmp}/d.png"],
         "is a folder, expected a file"),
        (["verify", "{shape}", "--robots", "{good}", "--radius", "0.1", "--gif", "e.png"],
         "--gif must end in .gif (allowed: .gif), got 'e.png'"),
        (["transport", "{shape}", "--goal", "1,0,0", "--radius", "0.1", "--gif", "a/b.gif"],
         "--gif: folder 'a' does not exist"),
        (["subset", "{shape}", "--plot", "s.PNG.txt"], "--plot must end in .png"),
        (["demo", "--out", "{shape}"], "exists and is not a folder"),
        (["demo", "--out", "missing-dir/demo"], "--out: folder 'missing-dir' does not exist"),
    ],
)
def test_bad_output_paths_exit_2_before_any_work(files, monkeypatch, args, needle):
    tmp, shape, good, _ = files
    (tmp / "d.png").mkdir()
    _forbid_work(monkeypatch)
    monkeypatch.chdir(tmp)
    res = invoke(*[a.format(shape=shape, good=good, tmp=tmp) for a in args])
    assert res.exit_code == 2, res.output
    assert needle in res.stderr and res.stdout == ""


def test_bad_output_path_in_a_fresh_process(files):
    tmp, shape, good, _ = files
    res = run("check", shape, "--robots", good, "--radius", 0.1, "--plot", "out.xyz", cwd=tmp)
    assert res.returncode == 2 and no_traceback(res) and ".png" in res.stderr
    res = run("demo", "--out", shape, cwd=tmp)
    assert res.returncode == 2 and no_traceback(res) and "not a folder" in res.stderr


def test_plot_suffix_is_case_insensitive(files):
    tmp, shape, good, _ = files
    res = invoke("check", shape, "--robots", good, "--radius", 0.1, "--plot", tmp / "C.PNG")
    assert res.exit_code == 0, res.stderr
    assert (tmp / "C.PNG").stat().st_size > 1000


def test_failed_picture_prints_the_verdict_first(files, monkeypatch):
    tmp, shape, good, _ = files

    def full(ax, path):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(module("plot"), "save", full)
    res = invoke("check", shape, "--robots", good, "--radius", 0.1, "--plot", tmp / "c.png")
    assert res.exit_code == 2
    assert "captured" in res.stdout
    assert res.stderr == f"error: No space left on device: {str(tmp / 'c.png')!r}\n"
    assert res.output.index("captured") < res.output.index("No space left")


# ----------------------------------------------------------------------------- exit codes


def test_check_exit_codes_and_plot(files):
    tmp, shape, good, bad = files
    ok = run("check", shape, "--robots", good, "--radius", 0.1, "--json", "--plot", tmp / "c.png")
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["captured"] is True
    assert (tmp / "c.png").stat().st_size > 1000
    assert f"wrote {tmp / 'c.png'}" in ok.stderr
    no = run("check", shape, "--robots", bad, "--radius", 0.1)
    assert no.returncode == 1
    assert "gap-too-wide" in no.stdout


def test_check_accepts_a_formation_json(files):
    tmp, shape, good, _ = files
    f = tmp / "f.json"
    f.write_text(json.dumps({"robots": json.loads(good.read_text()), "radius": 0.1}))
    res = invoke("check", shape, "--robots", f, "--radius", 0.1, "--json")
    assert res.exit_code == 0 and json.loads(res.stdout)["captured"] is True


def test_width_json(files):
    _, shape, _, _ = files
    out = invoke("width", shape, "--json")
    assert out.exit_code == 0, out.stderr
    assert json.loads(out.stdout)["value"] == pytest.approx(1.0)


@pytest.mark.parametrize(
    "content, message",
    [
        ("[[0, 0], [1, 1], [0, 1], [1, 0]]", "self-intersects"),
        ("[[0, 0], [1, 0], [NaN, 1]]", "NaN"),
        ("not json", "could not be read"),
        ('{"vertices": [[0, 0], [1, 0], [0, 1]]}', '{"exterior": [...], "holes": [...]}'),
    ],
)
def test_bad_shape_exits_2_without_traceback(tmp_path, content, message):
    f = tmp_path / "bad.json"
    f.write_text(content)
    out = run("width", f)
    assert out.returncode == 2 and no_traceback(out)
    assert out.stderr.startswith("error: ") and message in out.stderr


def test_reader_option_that_does_not_apply_names_the_flag(files):
    _, shape, _, _ = files
    res = invoke("width", shape, "--pixel-size", 2)
    assert res.exit_code == 2
    assert "--pixel-size" in res.stderr and "pixel_size" not in res.stderr


@pytest.mark.parametrize(
    "args, given",
    [
        ([], {}),
        (["--flip-y"], {"flip_y": True}),
        (["--no-flip-y"], {"flip_y": False}),
        (["--svg-id", "g[1]", "--max-deviation", "0.01"], {"path_id": "g[1]", "max_deviation": 0.01}),
        (["--svg-index", "2"], {"index": 2}),
        (["--pixel-size", "0.5", "--foreground", "dark"], {"pixel_size": 0.5,
                                                           "foreground": "dark"}),
        (["--component", "2"], {"component": 2}),
        (["--component", "largest"], {"component": "largest"}),
    ],
)
def test_reader_options_are_passed_only_when_given(files, monkeypatch, args, given):
    tmp, _, _, _ = files
    seen = {}

    def fake(path, **options):
        seen.update(options)
        return corral.as_shape(SQUARE)

    monkeypatch.setattr(module("readers"), "read_shape", fake)
    res = invoke("width", tmp / "x.svg", *args, "--json")
    assert res.exit_code == 0, res.stderr
    assert seen == given


def test_missing_file_and_bad_radius_exit_2(files):
    tmp, shape, good, _ = files
    assert run("width", tmp / "missing.json").returncode == 2
    out = run("check", shape, "--robots", good, "--radius", -1)
    assert out.returncode == 2 and "--radius" in out.stderr and no_traceback(out)


def test_library_parameter_errors_name_the_flag(files):
    _, shape, _, _ = files
    res = invoke("formation", shape, "--radius", 0.1, "--n", 2)
    assert res.exit_code == 2
    assert res.stderr.startswith("error: --n ") and "got 2" in res.stderr


def test_infeasible_exits_1_with_its_message(files):
    _, shape, _, bad = files
    res = invoke("discs", shape, "--robots", bad, "--radius", 0.1)
    assert res.exit_code == 1, res.stderr
    assert res.stderr.startswith("infeasible: ") and "do not capture" in res.stderr


def test_infeasible_formation_exits_1(files, monkeypatch):
    _, shape, _, _ = files

    def fake(*args, **kwargs):
        raise corral.InfeasibleError("strategy 'hull' found no placement of robots")

    monkeypatch.setattr(module("formation"), "formation", fake)
    res = invoke("formation", shape, "--radius", 0.1)
    assert res.exit_code == 1
    assert res.stderr == "infeasible: strategy 'hull' found no placement of robots\n"


def test_interrupt_exits_130_and_internal_errors_exit_2(files, monkeypatch):
    _, shape, _, _ = files

    def interrupted(_):
        raise KeyboardInterrupt

    monkeypatch.setattr(module("width"), "width", interrupted)
    assert main(["width", str(shape)]) == 130

    def broken(_):
        raise RuntimeError("boom [x]")

    monkeypatch.setattr(module("width"), "width", broken)
    monkeypatch.delenv("CORRAL_DEBUG", raising=False)
    res = invoke("width", shape)
    assert res.exit_code == 2 and "internal error (RuntimeError: boom [x])" in res.stderr
    assert len(res.stderr.splitlines()) == 1 and "Traceback" not in res.output


def test_main_returns_the_exit_code(files):
    tmp, shape, good, bad = files
    assert main(["check", str(shape), "--robots", str(good), "--radius", "0.1", "--json"]) == 0
    assert main(["check", str(shape), "--robots", str(bad), "--radius", "0.1", "--json"]) == 1
    assert main(["nope"]) == 2
    assert main([]) == 0


# ----------------------------------------------------------------------------- progress


def test_progress_callbacks_get_a_bar_and_others_a_spinner():
    calls = []

    def with_progress(x, *, progress=None):
        progress(0.25, 1.0)
        progress(1, 2, "a stage [with brackets]")
        calls.append(("bar", x))
        return x

    def without(x):
        calls.append(("spinner", x))
        return x

    assert cli_module._call("work", with_progress, 1) == 1
    assert cli_module._call("work", without, 2) == 2
    assert calls == [("bar", 1), ("spinner", 2)]


def test_verify_reports_progress(files, monkeypatch):
    tmp, shape, good, _ = files
    reported = []
    real = module("verify").verify

    def spy(*args, progress=None, **kwargs):
        def relay(done, total):
            reported.append((done, total))
            progress(done, total)

        return real(*args, progress=relay, **kwargs)

    monkeypatch.setattr(module("verify"), "verify", spy)
    res = invoke("verify", shape, "--robots", good, "--radius", 0.1, "--json")
    assert res.exit_code == 0, res.stderr
    assert reported and all(0 <= d <= t for d, t in reported)


# ----------------------------------------------------------------------------- pipelines


def test_subset_json(tmp_path):
    L = tmp_path / "L.json"
    L.write_text(json.dumps(L_SHAPE))
    out = invoke("subset", L, "--json")
    assert out.exit_code == 0, out.stderr
    d = json.loads(out.stdout)
    assert d["width"] == pytest.approx(np.sqrt(2), rel=1e-6)
    lo, hi = d["bounds"]
    assert lo <= d["width"] <= hi


def test_demo_simulates_the_plan(tmp_path):
    out = run("demo", "--out", tmp_path / "demo", "--simulate", "--no-gif", "--json")
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)["execution"]
    assert got["reason"] == "arrived" and got["feedback"] and len(got["lapses"]) == 0
    size = 2 * 2 ** 0.5  # the demo's L bracket, 2 x 2
    assert got["final_error"][0] <= 0.02 * size and got["final_error"][1] <= np.radians(2)
    assert (tmp_path / "demo" / "execution.png").stat().st_size > 1000
    assert not (tmp_path / "demo" / "execution.gif").exists()


def test_demo_writes_pictures(tmp_path):
    out = run("demo", "--out", tmp_path / "demo")
    assert out.returncode == 0, out.stderr + out.stdout
    assert (tmp_path / "demo" / "demo.png").stat().st_size > 1000
    assert (tmp_path / "demo" / "transport.gif").stat().st_size > 1000
    assert "corral demo" in out.stdout and no_traceback(out)


def test_formation_discs_verify_transport_chain(tmp_path):
    L = tmp_path / "L.json"
    L.write_text(json.dumps(L_SHAPE))
    f = run("formation", L, "--radius", 0.1, "--json", "--plot", tmp_path / "f.png")
    assert f.returncode == 0, f.stderr
    form = json.loads(f.stdout)
    (tmp_path / "f.json").write_text(f.stdout)
    assert form["capture"]["captured"] is True
    assert (tmp_path / "f.png").stat().st_size > 1000
    c = run("check", L, "--robots", tmp_path / "f.json", "--radius", 0.1, "--json")
    assert c.returncode == 0, c.stderr + c.stdout
    d = run("discs", L, "--robots", tmp_path / "f.json", "--radius", 0.1, "--json")
    assert d.returncode == 0, d.stderr
    assert min(json.loads(d.stdout)["radii"]) > 0
    v = run("verify", L, "--robots", tmp_path / "f.json", "--radius", 0.1, "--json")
    assert v.returncode == 0, v.stderr + v.stdout
    assert json.loads(v.stdout)["status"] == "caged"
    t = run("transport", L, "--start", "1,-1,0", "--goal", "3,1,0.5", "--radius", 0.1,
            "--n", 8, "--json")
    assert t.returncode == 0, t.stderr
    plan = json.loads(t.stdout)
    assert plan["success"] is True
    assert plan["path"][0] == pytest.approx([1, -1, 0])
    assert plan["path"][-1] == pytest.approx([3, 1, 0.5])


def test_verify_escape_exit_1_and_gif(tmp_path):
    rect = tmp_path / "rect.json"
    rect.write_text(json.dumps([[-1, -0.5], [1, -0.5], [1, 0.5], [-1, 0.5]]))
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    (tmp_path / "r.json").write_text(json.dumps((1.8 * np.c_[np.cos(a), np.sin(a)]).tolist()))
    out = run("verify", rect, "--robots", tmp_path / "r.json", "--radius", 0,
              "--gif", tmp_path / "e.gif")
    assert out.returncode == 1, out.stderr
    assert "escapes" in out.stdout
    assert (tmp_path / "e.gif").stat().st_size > 1000


def test_verify_undecided_exits_3(files, monkeypatch):
    tmp, shape, good, _ = files
    real = module("verify").verify

    def undecided(*args, **kwargs):
        return dataclasses.replace(real(*args, **kwargs), status="unknown")

    monkeypatch.setattr(module("verify"), "verify", undecided)
    res = invoke("verify", shape, "--robots", good, "--radius", 0.1, "--gif", tmp / "x.gif")
    assert res.exit_code == 3, res.stderr
    assert "unknown" in res.stdout and "no escape to animate (unknown)" in res.stderr


def test_discs_without_robots_uses_best_cage(tmp_path):
    sq = tmp_path / "sq.json"
    sq.write_text(json.dumps([[-1, -1], [1, -1], [1, 1], [-1, 1]]))
    out = invoke("discs", sq, "--radius", 0.1, "--n", 8, "--json")
    assert out.exit_code == 0, out.stderr
    d = json.loads(out.stdout)
    assert len(d["radii"]) == 8 and min(d["radii"]) > 0.05


# ----------------------------------------------------------------------------- README


def _readme_json_blocks():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    section = text.split("## File formats", 1)[1].split("\n## ", 1)[0]
    return [json.loads(b.split("```", 1)[0]) for b in section.split("```json\n")[1:]]


def test_readme_file_format_examples_work(tmp_path, monkeypatch):
    shape, robots, wrapped, obstacles = _readme_json_blocks()
    (tmp_path / "frame.json").write_text(json.dumps(shape))
    monkeypatch.chdir(tmp_path)
    for content in (robots, wrapped):
        (tmp_path / "six.json").write_text(json.dumps(content))
        res = invoke("check", "frame.json", "--robots", "six.json", "--radius", 0.1, "--json")
        assert res.exit_code == 0, res.stdout + res.stderr
        assert json.loads(res.stdout)["captured"] is True
    res = invoke("verify", "frame.json", "--robots", "six.json", "--radius", 0.1)
    assert res.exit_code == 0 and "caged" in res.stdout
    (tmp_path / "obs.json").write_text(json.dumps(obstacles))
    polys = cli_module._read_obstacles(tmp_path / "obs.json")
    assert [p.shape for p in polys] == [(4, 2), (4, 2)]


def test_closed_stdout_exits_2_with_a_message(files):
    tmp, shape, good, _ = files
    with subprocess.Popen([sys.executable, "-m", "corral.cli", "check", str(shape), "--robots",
                           str(good), "--radius", "0.1", "--json"],
                          stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) as p:
        p.stdout.close()
        err = p.stderr.read()
        assert p.wait(timeout=60) == 2
    assert err == "error: stdout was closed before the output was written\n"


def test_simulate_runs_and_reports(tmp_path):
    shape = tmp_path / "sq.json"
    shape.write_text(json.dumps([[-1, -1], [1, -1], [1, 1], [-1, 1]]))
    out = run("simulate", shape, "--goal", "1,0,0", "--radius", "0.1", "--runs", "2", "--json")
    assert out.returncode in (0, 1), out.stderr
    assert "Traceback" not in out.stdout + out.stderr
    data = json.loads(out.stdout)
    assert len(data["executions"]) == 2
    reasons = {e["reason"] for e in data["executions"]}
    assert reasons <= {"arrived", "escaped", "jammed", "timeout"}
    assert out.returncode == (0 if reasons == {"arrived"} else 1)
    # escapes would be a soundness failure of the cage: the simulator never sees one here
    assert "escaped" not in reasons
    bad = run("simulate", shape, "--goal", "1,0,0", "--radius", "0.1", "--runs", "0")
    assert bad.returncode == 2 and "--runs" in bad.stderr
