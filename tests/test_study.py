"""Batch studies: the same table on every executor, resume, failure rows, files, the CLI."""

import json
import os
import signal
import subprocess
import sys
import time
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest
from click.testing import CliRunner

import corral
from corral import study
from corral.cli import cli
from corral.errors import InvalidParameterError

SMALL = ["square", "triangle", "l_shape", "u_shape", "star", "glyph_T"]
GRID = {"radius": [0.05, 0.1]}


def comparable(rows):
    """Rows without the columns that measure time."""
    return [{k: v for k, v in r.items() if k not in study.TIMING_COLUMNS} for r in rows]


def slow_square_task(shape, radius, delay=0.0):
    """A picklable task for the kill-and-resume test: it takes its time."""
    time.sleep(delay)
    return {"area": shape.area, "radius": radius}


def failing_task(shape, radius):
    if shape.area > 2:
        raise RuntimeError(f"too big: {shape.area:.3g}")
    return corral.formation(shape, radius)


@pytest.fixture(scope="module")
def inline_rows():
    res = corral.batch(SMALL, "formation", params=GRID, executor="inline")
    assert res.computed == 12 and res.reused == 0 and not res.failures
    return res.rows


# ----------------------------------------------------------------------------- executors


def test_rows_are_real_formations(inline_rows):
    for row in inline_rows:
        f = corral.formation(corral.examples.catalogue()[row["item"]], row["param.radius"])
        assert row["result.n"] == f.n and row["result.n_min_bound"] == f.n_min_bound
        assert np.allclose(row["result.robots"], f.robots)
        assert row["result.capture.captured"] is True
        assert row["status"] == "ok" and row["version"] == corral.__version__
    assert [r["index"] for r in inline_rows] == list(range(12))
    assert [r["item"] for r in inline_rows[:4]] == ["square", "square", "triangle", "triangle"]


def test_same_table_with_a_process_pool(inline_rows):
    res = corral.batch(SMALL, "formation", params=GRID, executor="process", workers=2)
    assert comparable(res.rows) == comparable(inline_rows)


def test_same_table_on_a_dask_local_cluster(inline_rows):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        res = corral.batch(SMALL, "formation", params=GRID, executor=client)
    assert comparable(res.rows) == comparable(inline_rows)


def test_same_table_with_any_executor(inline_rows):
    with ThreadPoolExecutor(2) as ex:
        res = corral.batch(SMALL, "formation", params=GRID, executor=ex)
    assert comparable(res.rows) == comparable(inline_rows)


def test_verify_rows_agree_with_verify():
    res = corral.batch(["square", "l_shape"], "verify", params={"radius": 0.1},
                       executor="inline")
    for row in res:
        shape = corral.examples.catalogue()[row["item"]]
        v = corral.verify(shape, np.array(row["result.robots"]), 0.1)
        assert row["result.status"] == v.status == "caged"
        assert row["result.formation.strategy"] == "fewest"


def test_formation_rows_with_verify():
    res = corral.batch(["square", "u_shape"], "formation",
                       params={"radius": 0.1, "verify": True}, executor="inline")
    assert [r["result.verify.status"] for r in res] == ["caged", "caged"]
    assert "result.verify.path" not in res.rows[0]
    fig = res.summary()["tasks"]["formation"]["radius=0.1 verify=True"]
    assert fig["verify"] == {"caged": 2}
    assert fig["robots_verified"] == dict(Counter(r["result.n"] for r in res))


# ----------------------------------------------------------------------------- resume


def test_interrupted_batch_resumes_with_the_missing_rows_only(tmp_path):
    out = tmp_path / "rows.jsonl"
    calls = []

    def progress(done, total, item):
        calls.append(done)
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        corral.batch(SMALL, "formation", params=GRID, executor="inline", out=out,
                     progress=progress)
    assert len(study.read_results(out)) == 3
    res = corral.batch(SMALL, "formation", params=GRID, executor="inline", out=out)
    assert (res.computed, res.reused) == (9, 3)
    assert len(study.read_results(out)) == 12
    again = corral.batch(SMALL, "formation", params=GRID, executor="inline", out=out)
    assert (again.computed, again.reused) == (0, 12)
    assert comparable(again.rows) == comparable(res.rows)


def test_killed_cli_batch_resumes(tmp_path):
    """A batch killed hard (SIGKILL) resumes: only the rows not in the file run again."""
    manifest = tmp_path / "squares.jsonl"
    with manifest.open("w") as fh:
        for k in range(8):
            s = 1 + k / 10
            fh.write(json.dumps({"name": f"sq{k}", "shape": [[0, 0], [s, 0], [s, s], [0, s]],
                                 "delay": 0.4}) + "\n")
    out = tmp_path / "rows.parquet"
    journal = tmp_path / "rows.parquet.partial.jsonl"
    script = ("import sys; sys.path.insert(0, %r); from test_study import slow_square_task; "
              "import corral; corral.batch(%r, slow_square_task, params={'radius': 0.1}, "
              "executor='inline', out=%r)" % (os.path.dirname(__file__), str(manifest), str(out)))
    proc = subprocess.Popen([sys.executable, "-c", script])
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if journal.exists() and journal.read_text().count("\n") >= 3:
                break
            time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    assert not out.exists()  # the Parquet file is written at the end only
    finished = {r["item"] for r in study.read_results(out)}
    assert 3 <= len(finished) < 8
    res = corral.batch(manifest, slow_square_task, params={"radius": 0.1}, executor="inline",
                       out=out)
    assert res.reused == len(finished) and res.computed == 8 - len(finished)
    assert [r["item"] for r in res] == [f"sq{k}" for k in range(8)]
    assert [r["result.area"] for r in res] == pytest.approx([(1 + k / 10) ** 2 for k in range(8)])
    assert not journal.exists() and len(study.read_results(out)) == 8


def test_no_resume_starts_afresh_and_failed_rows_can_be_retried(tmp_path):
    out = tmp_path / "rows.jsonl"
    res = corral.batch(["square", "rectangle"], failing_task, params={"radius": 0.1},
                       executor="inline", out=out)
    assert [r["status"] for r in res] == ["ok", "failed"]
    again = corral.batch(["square", "rectangle"], failing_task, params={"radius": 0.1},
                         executor="inline", out=out)
    assert again.computed == 0
    retried = corral.batch(["square", "rectangle"], failing_task, params={"radius": 0.1},
                           executor="inline", out=out, retry_failed=True)
    assert retried.computed == 1 and retried.reused == 1
    fresh = corral.batch(["square"], "width", executor="inline", out=out, resume=False)
    assert fresh.computed == 1 and len(study.read_results(out)) == 1


def test_rows_of_other_requests_are_kept(tmp_path):
    out = tmp_path / "rows.jsonl"
    corral.batch(["square"], "width", executor="inline", out=out)
    corral.batch(["triangle"], "width", executor="inline", out=out)
    rows = study.read_results(out)
    assert [r["item"] for r in rows] == ["triangle", "square"]


# ----------------------------------------------------------------------------- failures


def test_broken_manifest_row_is_a_failure_row(tmp_path):
    (tmp_path / "good.wkt").write_text("POLYGON ((0 0, 2 0, 2 2, 0 2, 0 0))")
    rows = [
        {"name": "good file", "path": "good.wkt"},
        {"name": "bowtie", "shape": [[0, 0], [1, 1], [1, 0], [0, 1]]},
        {"name": "missing", "path": "nowhere.json"},
        {"name": "inline", "shape": "POLYGON ((0 0, 1 0, 0 1, 0 0))", "radius": 0.2},
    ]
    manifest = tmp_path / "items.jsonl"
    manifest.write_text("\n".join(json.dumps(r) for r in rows) + "\n")
    res = corral.batch(manifest, "formation", params={"radius": 0.1}, executor="inline")
    by = {r["item"]: r for r in res}
    assert by["good file"]["status"] == "ok" and by["good file"]["result.n"] >= 3
    assert by["bowtie"]["status"] == "failed"
    assert by["bowtie"]["error"] == "InvalidShapeError"
    assert "intersect" in by["bowtie"]["message"]
    assert by["missing"]["error"] == "InvalidShapeError"
    assert "does not exist" in by["missing"]["message"]
    assert by["inline"]["param.radius"] == 0.2 and by["inline"]["status"] == "ok"
    summary = res.summary()
    assert (summary["ok"], summary["failed"]) == (2, 2)
    assert summary["failures"] == {"InvalidShapeError": 2}


def test_failing_callable_goes_on():
    res = corral.batch(["square", "rectangle", "triangle"], failing_task,
                       params={"radius": 0.1}, executor="inline")
    assert [r["status"] for r in res] == ["ok", "failed", "ok"]
    assert res.rows[1]["error"] == "RuntimeError" and res.rows[1]["message"] == "too big: 3"
    assert res.rows[0]["task"] == "test_study.failing_task"


def test_csv_manifest_and_per_row_parameters(tmp_path):
    (tmp_path / "sq.json").write_text(json.dumps([[0, 0], [1, 0], [1, 1], [0, 1]]))
    a = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    ring = json.dumps(np.round(np.c_[0.5 + 0.9 * np.cos(a), 0.5 + 0.9 * np.sin(a)], 6).tolist())
    far = json.dumps([[-3, -3], [4, -3], [4, 4], [-3, 4]])
    (tmp_path / "items.csv").write_text(
        "name,path,shape,radius,robots\n"
        f"a,sq.json,,0.1,\"{ring}\"\n"
        f"b,,\"[[0,0],[1,0],[1,1],[0,1]]\",0.2,\"{far}\"\n")
    res = corral.batch(tmp_path / "items.csv", "check", executor="inline")
    assert [r["param.radius"] for r in res] == [0.1, 0.2]
    assert [r["result.captured"] for r in res] == [True, False]
    assert res.rows[1]["result.reason"] == "gap-too-wide"


# ----------------------------------------------------------------------------- files


def test_parquet_round_trip(tmp_path):
    out = tmp_path / "rows.parquet"
    items = {"square": [[0, 0], [1, 0], [1, 1], [0, 1]], "l": corral.examples.l_shape()}
    robots = [[-0.5, -0.5], [1.5, -0.5], [1.5, 1.5], [-0.5, 1.5]]
    res = corral.batch(items, "check", params={"radius": [0.1, 0.3], "robots": robots},
                       executor="inline", out=out)
    back = study.read_results(out)
    assert back == [dict(r) for r in res]
    assert back[0]["param.robots"] == robots
    assert isinstance(back[0]["result.gaps"], list)
    import pyarrow.parquet as pq

    table = pq.read_table(out)
    assert table.num_rows == 4 and table.schema.field("param.radius").type == "double"


def test_jsonl_is_rewritten_in_expansion_order(tmp_path):
    out = tmp_path / "rows.jsonl"
    res = corral.batch(SMALL[:3], "width", executor="process", workers=2, out=out)
    lines = out.read_text().splitlines()
    assert [json.loads(x)["item"] for x in lines] == SMALL[:3]
    assert [r["result.value"] for r in res] == pytest.approx(
        [corral.width(corral.examples.catalogue()[n]).value for n in SMALL[:3]])


def test_keys_are_deterministic_across_processes():
    jobs = study.expand("examples", "formation", {"radius": [0.05, 0.1]})
    code = ("from corral import study; print(','.join(j.key for j in "
            "study.expand('examples', 'formation', {'radius': [0.05, 0.1]})))")
    other = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True).stdout.strip().split(",")
    assert other == [j.key for j in jobs] and len(set(other)) == len(jobs)


# ----------------------------------------------------------------------------- items & params


def test_grid_expansion_and_structured_parameters():
    jobs = study.expand(["square"], "transport",
                        {"radius": 0.1, "goal": [3, 0, 0.5], "n": [4, 5], "seed": [0, 1]})
    assert [(j.params["n"], j.params["seed"]) for j in jobs] == [(4, 0), (4, 1), (5, 0), (5, 1)]
    assert all(j.params["goal"] == [3, 0, 0.5] for j in jobs)
    explicit = study.expand(["square"], "transport",
                            [{"radius": 0.1, "goal": [3, 0, 0]}, {"radius": 0.1, "goal": [0, 3, 0]}])
    assert [j.params["goal"] for j in explicit] == [[3, 0, 0], [0, 3, 0]]


def test_items_from_folder_glob_and_names(tmp_path):
    for name in ("b.json", "a.wkt", "notes.txt"):
        (tmp_path / name).write_text(
            "POLYGON ((0 0, 1 0, 0 1, 0 0))" if name.endswith("wkt") else "[[0,0],[1,0],[0,1]]")
    assert [it.name for it in study.load_items(tmp_path)] == [
        str(tmp_path / "a.wkt"), str(tmp_path / "b.json")]
    assert [it.name for it in study.load_items(str(tmp_path / "*.json"))] == [
        str(tmp_path / "b.json")]
    glyphs = study.load_items("glyphs")
    assert len(glyphs) == 62 and glyphs[0].source == {"glyph": "A", "font": "DejaVu Sans"}
    assert len(study.load_items("examples")) == len(corral.examples.catalogue())


@pytest.mark.parametrize("kwargs, needle", [
    ({"items": "examples", "task": "nope"}, "task must be one of"),
    ({"items": "examples", "task": "formation"}, "needs ['radius']"),
    ({"items": "examples", "task": "formation", "params": {"radus": 0.1, "radius": 0.1}},
     "does not take ['radus']"),
    ({"items": "examples", "task": "width", "params": {"radius": []}}, "axis 'radius' is empty"),
    ({"items": "examples", "task": "width", "params": 3}, "params must be"),
    ({"items": [("a", [[0, 0], [1, 0], [0, 1]]), ("a", [[0, 0], [2, 0], [0, 2]])],
      "task": "width"}, "appear twice"),
    ({"items": "no/such/place", "task": "width"}, "is not 'examples'"),
    ({"items": "examples", "task": "width", "executor": "cloud"}, "executor must be one of"),
    ({"items": "examples", "task": "width", "out": "rows.csv"}, "out must end in"),
    ({"items": [3.5], "task": "width"}, "element 0 is a float"),
])
def test_bad_requests_are_errors_before_any_work(kwargs, needle):
    with pytest.raises(InvalidParameterError, match=None) as info:
        corral.batch(**kwargs)
    assert needle in str(info.value)


def test_summary_figures():
    res = corral.batch(["square", "l_shape", "star"], "subset", executor="inline")
    fig = res.summary()["tasks"]["subset"]["all"]
    widths = [r["result.width"] for r in res]
    assert fig["width"]["min"] == pytest.approx(min(widths))
    # the certified bounds: 2R <= W* and W <= W* <= 3R, so W / 3R <= 1
    assert fig["width_over_3R"]["max"] <= 1.0
    assert fig["width_over_2R"]["count"] == 3


# ----------------------------------------------------------------------------- CLI


def invoke(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def test_cli_batch_and_report(tmp_path):
    out = tmp_path / "rows.parquet"
    res = invoke("batch", "examples", "--task", "formation", "--radius", "0.1,0.2",
                 "--strategy", "fewest,hull", "--param", "clearance=0.0", "--workers", "1",
                 "--out", out)
    assert res.exit_code == 0, res.output
    n_items = len(corral.examples.catalogue())
    assert f"{4 * n_items} computed, 0 resumed" in res.stdout
    rows = study.read_results(out)
    assert len(rows) == 4 * n_items
    again = invoke("batch", "examples", "--task", "formation", "--radius", "0.1,0.2",
                   "--strategy", "fewest,hull", "--param", "clearance=0.0", "--workers", "1",
                   "--out", out, "--json")
    data = json.loads(again.stdout)
    assert (data["computed"], data["reused"]) == (0, 4 * n_items)
    groups = data["summary"]["tasks"]["formation"]
    assert sorted(groups) == [f"clearance=0 radius={r} strategy={s}"
                              for r in ("0.1", "0.2") for s in ("fewest", "hull")]
    hull = [r["result.n"] for r in rows if r["param.strategy"] == "hull"
            and r["param.radius"] == 0.1]
    assert groups["clearance=0 radius=0.1 strategy=hull"]["robots"] == {
        str(k): v for k, v in sorted(Counter(hull).items())}
    png = tmp_path / "summary.png"
    rep = invoke("report", out, "--plot", png)
    assert rep.exit_code == 0 and png.stat().st_size > 10_000
    assert f"{4 * n_items} ({4 * n_items} ok, 0 failed)" in rep.stdout


@pytest.mark.parametrize("args, needle", [
    (["batch", "examples", "--task", "formation", "--radius", "0.1,x"], "--radius must be a number"),
    (["batch", "examples", "--task", "formation", "--radius", "0.1", "--param", "3=4"],
     "--param must be KEY=VALUE"),
    (["batch", "examples", "--task", "formation", "--radius", "0.1", "--workers", "2",
      "--scheduler", "tcp://localhost:1"], "not both"),
    (["batch", "examples", "--task", "width", "--out", "x.csv"], "--out must end in"),
    (["batch", "nowhere", "--task", "width"], "is not 'examples'"),
    (["report", "nowhere.parquet"], "does not exist"),
])
def test_cli_bad_input(args, needle):
    res = invoke(*args)
    assert res.exit_code == 2 and needle in res.stderr and "Traceback" not in res.output


def test_cli_failed_rows_exit_1(tmp_path):
    manifest = tmp_path / "m.jsonl"
    manifest.write_text(json.dumps({"name": "bowtie", "shape": [[0, 0], [1, 1], [1, 0], [0, 1]]})
                        + "\n" + json.dumps({"name": "ok", "shape": [[0, 0], [1, 0], [0, 1]]})
                        + "\n")
    res = invoke("batch", manifest, "--task", "width")
    assert res.exit_code == 1 and "failed: InvalidShapeError" in res.stdout


def test_short_rows_are_chunked_without_changing_the_table():
    """Rows of a millisecond go to the workers in chunks; the table stays the same."""
    import operator

    items = [(f"tri{k}", [[0, 0], [1 + k, 0], [0, 1]]) for k in range(120)]
    inline = corral.batch(items, operator.attrgetter("area"), executor="inline")
    pooled = corral.batch(items, operator.attrgetter("area"), executor="process", workers=2)
    assert comparable(pooled.rows) == comparable(inline.rows)
    assert [r["result.value"] for r in pooled] == pytest.approx([(1 + k) / 2 for k in range(120)])
    chunker = study._Chunker(2)
    for _ in range(chunker.window):
        chunker.record({"seconds": 0.001})
    assert chunker.size() == study.MAX_CHUNK
    slow = study._Chunker(2)
    for _ in range(slow.window):
        slow.record({"seconds": 0.5})
    assert slow.size() == 1


def test_ctrl_c_stops_a_pool_batch_at_once_without_traceback(tmp_path):
    out = tmp_path / "rows.jsonl"
    proc = subprocess.Popen(
        [sys.executable, "-m", "corral.cli", "batch", "glyphs", "--task", "formation",
         "--radius", "0.02", "--verify", "--workers", "2", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and not (out.exists() and out.read_text().count("\n")):
        time.sleep(0.05)
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert time.monotonic() - t0 < 10  # the running rows are stopped, not awaited
    assert proc.returncode == 130 and "Traceback" not in err
    assert "run the same command again to resume" in err
    kept = study.read_results(out)
    assert 1 <= len(kept) < 62 and all(r["status"] == "ok" for r in kept)
