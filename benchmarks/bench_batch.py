"""Benchmark of corral.batch: rows per second on 1 and 2 workers, and the Dask overhead.

Two tables:

* **Throughput.**  ``formation`` (``r = 0.05``, fewest) and ``verify`` (of
  that formation) over the glyph study's objects (DejaVu Sans letters and
  digits; ``--glyphs K`` takes the first K), run by: a hand-written loop
  (the peer: ``for g in glyphs: corral.formation(g, r)``, what a study
  looked like before), ``batch`` in-process, ``batch`` on a process pool of
  1 and 2 workers, and ``batch`` on a 2-worker ``distributed.LocalCluster``
  (cluster start-up not timed).  Every configuration runs in a fresh Python
  process, so that no run inherits the per-shape caches of another.
  Speed-up = rows/s over the in-process rows/s; the target is >= 1.7x on 2
  cores for rows of >= 50 ms.
* **Per-row overhead.**  A task that does nothing, ``--rows`` rows of one
  square: seconds per row of ``batch`` in-process, on a 2-process pool and on
  the LocalCluster (target <= 5 ms per row on the Dask path).

Run::

    PYTHONPATH=src python benchmarks/bench_batch.py [--glyphs 20] [--rows 400]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

CONFIGS = ("loop", "inline", "process-1", "process-2", "dask-2")


GLYPHS = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789"


def _measure(config: str, task: str, k: int, rows: int) -> dict:
    """One configuration, in this (fresh) process: wall seconds and rows."""
    import importlib
    import operator

    import corral

    if task == "nothing":  # a picklable task that does (almost) nothing: the area
        square = [[0, 0], [1, 0], [1, 1], [0, 1]]
        items, fn, params = [(f"sq{i}", square) for i in range(rows)], operator.attrgetter(
            "area"), None
    else:
        items = [{"name": f"glyph {c}", "shape": {"glyph": c}} for c in GLYPHS[:k]]
        fn, params = task, {"radius": 0.05}
    client = cluster = None
    if config == "dask-2":
        import distributed

        cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                           dashboard_address=None)
        client = distributed.Client(cluster)
        client.run(importlib.import_module, "corral.study")  # workers up, corral imported
    t0 = time.perf_counter()
    if config == "loop":  # the peer: the hand-written loop
        for c in GLYPHS[:k]:
            shape = corral.examples.glyph(c)
            f = corral.formation(shape, 0.05)
            if task == "verify":
                corral.verify(shape, f.robots, 0.05)
        n = k
    else:
        executor = {"inline": "inline", "process-1": "process", "process-2": "process",
                    "dask-2": client}[config]
        workers = {"process-1": 1, "process-2": 2}.get(config)
        res = corral.batch(items, fn, params=params, executor=executor, workers=workers)
        n = len(res)
        assert not res.failures, res.failures[0]
    wall = time.perf_counter() - t0
    if client is not None:
        client.close()
        cluster.close()
    return {"wall": wall, "rows": n}


def _fresh(config: str, task: str, k: int, rows: int) -> dict:
    code = (f"import sys; sys.path.insert(0, {str(__file__.rsplit('/', 1)[0])!r}); "
            f"import json, bench_batch; print(json.dumps(bench_batch._measure("
            f"{config!r}, {task!r}, {k}, {rows})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit(f"{config} {task} failed:\n{out.stderr}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--glyphs", type=int, default=20, help="glyphs per throughput run")
    ap.add_argument("--rows", type=int, default=400, help="rows of the overhead table")
    args = ap.parse_args()

    print(f"throughput: {args.glyphs} glyphs, r = 0.05 (rows/s; speed-up over in-process)")
    print(f"{'task':<10} {'config':<10} {'wall s':>8} {'rows/s':>8} {'ms/row':>8} {'speed-up':>9}")
    for task in ("formation", "verify"):
        base = None
        for config in CONFIGS:
            m = _fresh(config, task, args.glyphs, args.rows)
            rate = m["rows"] / m["wall"]
            if config == "inline":
                base = rate
            up = f"{rate / base:.2f}x" if base else "-"
            print(f"{task:<10} {config:<10} {m['wall']:8.2f} {rate:8.2f} "
                  f"{1000 * m['wall'] / m['rows']:8.1f} {up:>9}")
    print()
    print(f"per-row overhead: a task that does nothing, {args.rows} rows")
    print(f"{'config':<10} {'wall s':>8} {'ms/row':>8}")
    for config in ("inline", "process-2", "dask-2"):
        walls = [_fresh(config, "nothing", 0, args.rows)["wall"] for _ in range(2)]
        w = statistics.median(walls)
        print(f"{config:<10} {w:8.3f} {1000 * w / args.rows:8.2f}")


if __name__ == "__main__":
    main()
