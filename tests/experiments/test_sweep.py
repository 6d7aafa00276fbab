"""balldem.sweep (issue 11 point 5): a user's experiment over a grid, in this process
and on Dask (the chapter-8 series' engine), finished points skipped on repeat, a
failing point recorded while the others finish, the table and its files, bad input."""

import csv
import itertools
import json
import math
import re
import threading
from pathlib import Path

import pytest

import balldem
from balldem import measure
from balldem.errors import InputError
from balldem.experiments import series
from balldem.experiments.consolidation import ConsolidationParameters, build
from balldem.experiments.sweep import point_key, sweep

GRID = {"friction": [0.0, 0.3], "cell_stress": [1000.0, 4000.0]}
POINTS = [dict(zip(GRID, combo)) for combo in itertools.product(*GRID.values())]
BROKEN = {"friction": -1.0, "cell_stress": 1000.0}  # a negative friction: the model refuses it
RESULTS = ["stress_ratio", "contacts", "cycles"]
GUIDE = Path(__file__).resolve().parents[2] / "docs" / "experiments" / "sweep.md"
COLUMNS = ["friction", "cell_stress", *RESULTS, "status", "skipped", "seconds", "error", "folder"]


def tiny(friction, cell_stress, folder):
    """A real, cheap experiment: 18 discs (FORM 4 x 5) under a cell stress, 300
    cycles.  Counts its calls in its folder."""
    with open(folder / "calls.txt", "a") as fh:
        fh.write("called\n")
    m, _ = build(ConsolidationParameters(ncols=4, nrows=5, friction=friction, cell_stress=cell_stress))
    m.cycle(300)
    s = measure.stress_tensor(m)
    return {"stress_ratio": s[1, 1] / s[0, 0], "contacts": m.contact_count()[0], "cycles": m.cycles}


def calls(out, point):
    return (out / "points" / point_key(point) / "calls.txt").read_text().count("called")


@pytest.fixture(scope="module")
def local(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep-local")
    lines = []
    rows = sweep(tiny, GRID, out=out, local=True, progress=lines.append, as_frame=False)
    return out, rows, lines


@pytest.fixture(scope="module")
def cluster(tmp_path_factory, local):  # after `local`: the kernels are compiled and cached
    out = tmp_path_factory.mktemp("sweep-dask")
    points = [*POINTS, BROKEN]
    first = sweep(tiny, points, out=out, workers=2, progress=False, as_frame=False)
    stamps = {point_key(p): (out / "points" / point_key(p) / "result.json").stat().st_mtime_ns for p in POINTS}
    info1 = json.loads((out / "sweep.json").read_text())
    lines = []
    second = sweep(tiny, points, out=out, local=True, progress=lines.append, as_frame=False)
    info2 = json.loads((out / "sweep.json").read_text())
    return out, first, second, stamps, info1, info2, lines


def test_local_run_gives_the_table(local):
    out, rows, lines = local
    assert [{k: r[k] for k in GRID} for r in rows] == POINTS  # the grid's order, last name fastest
    for r in rows:
        assert list(r) == COLUMNS
        assert r["status"] == "ok" and r["skipped"] is False and r["error"] is None
        assert r["cycles"] == 300 and isinstance(r["contacts"], int) and r["contacts"] > 0
        assert math.isfinite(r["stress_ratio"]) and r["stress_ratio"] > 0
        assert (out / r["folder"] / "result.json").is_file()
    assert len({r["stress_ratio"] for r in rows}) == 4
    # a line per finished point, between a first and a last line
    assert len(lines) == 6 and lines[0].startswith("sweep: 4 point(s)") and "in this process" in lines[0]
    assert lines[1].startswith("[1/4] friction=0.0 cell_stress=1000.0: ok")
    assert lines[-1].startswith("sweep: 4 ok, 0 skipped, 0 failed")


def test_files_of_the_sweep(local):
    out, rows, _ = local
    with open(out / "results.csv", newline="") as fh:
        table = list(csv.DictReader(fh))
    assert list(table[0]) == COLUMNS and len(table) == 4
    for r, t in zip(rows, table):
        assert float(t["stress_ratio"]) == r["stress_ratio"] and int(t["contacts"]) == r["contacts"]
        assert t["status"] == "ok" and t["error"] == ""
    k = point_key(POINTS[0])
    assert k.startswith("friction=0.0_cell_stress=1000.0-")
    assert json.loads((out / "points" / k / "point.json").read_text())["point"] == POINTS[0]
    res = json.loads((out / "points" / k / "result.json").read_text())
    assert res["point"] == POINTS[0] and res["result"]["contacts"] == rows[0]["contacts"]
    info = json.loads((out / "sweep.json").read_text())
    assert info["mode"] == "in-process" and info["counts"] == {"ok": 4, "skipped": 0, "failed": 0}
    assert info["function"].endswith("test_sweep.tiny") and info["grid"] == list(GRID)
    assert not [p for p in (out / "points").rglob("*") if p.name.startswith(".")]  # no temporary files


def test_dask_local_cluster_gives_the_same_numbers(local, cluster):
    _, rows, _ = local
    _, first, _, _, info1, _, _ = cluster
    assert info1["mode"] == "dask LocalCluster" and info1["workers"] == 2
    for a, b in zip(rows, first):
        assert {k: a[k] for k in COLUMNS if k != "seconds"} == {k: b[k] for k in COLUMNS if k != "seconds"}


def test_a_failing_point_is_recorded_and_the_others_finish(cluster):
    out, first, _, _, info1, _, _ = cluster
    assert [r["status"] for r in first] == ["ok"] * 4 + ["failed"]
    bad = first[-1]
    assert "friction" in bad["error"] and all(bad[c] is None for c in RESULTS)
    failed = json.loads((out / bad["folder"] / "failed.json").read_text())
    assert failed["point"] == BROKEN and "Traceback" in failed["traceback"] and failed["error"] == bad["error"]
    assert not (out / bad["folder"] / "result.json").exists()
    assert info1["counts"] == {"ok": 4, "skipped": 0, "failed": 1}


def test_a_second_call_skips_the_finished_points(cluster):
    out, first, second, stamps, _, info2, lines = cluster
    assert [r["skipped"] for r in second] == [True] * 4 + [False]
    assert [r["status"] for r in second] == ["ok"] * 4 + ["failed"]  # the failed point was tried again
    for p in POINTS:
        assert calls(out, p) == 1  # run once, in the first call
        assert (out / "points" / point_key(p) / "result.json").stat().st_mtime_ns == stamps[point_key(p)]
    assert calls(out, BROKEN) == 2
    for a, b in zip(first[:4], second[:4]):  # the table from the points' files: the same
        assert {k: a[k] for k in COLUMNS if k != "skipped"} == {k: b[k] for k in COLUMNS if k != "skipped"}
    assert info2["counts"] == {"ok": 0, "skipped": 4, "failed": 1}
    assert lines[0].startswith("sweep: 5 point(s), 4 done before (skipped), 1 to run")


def test_lambda_on_an_existing_cluster(tmp_path):
    """A lambda goes to the workers by value (cloudpickle); the cluster is given as an object."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as c:
        rows = sweep(lambda x: 2 * x, {"x": [1, 2, 3]}, out=tmp_path, scheduler=c, progress=False,
                     as_frame=False)
        info = json.loads((tmp_path / "sweep.json").read_text())
    assert [r["result"] for r in rows] == [2, 4, 6]
    assert info["mode"] == "existing cluster" and info["scheduler"] == c.scheduler_address


def square(n):
    return {"square": n * n, "half": n / 2, "name": f"n{n}", "even": n % 2 == 0, "none": None}


def test_rows_of_every_kind(tmp_path):
    rows = sweep(square, [{"n": 1}, {"n": 2}], out=tmp_path / "a", local=True, progress=False, as_frame=False)
    assert [(r["square"], r["half"], r["name"], r["even"], r["none"]) for r in rows] == [
        (1, 0.5, "n1", False, None), (4, 1.0, "n2", True, None)]
    # a single value is the column "result"; None gives no columns; clashes get "result_"
    rows = sweep(lambda n: {"n": n, "status": "x"}, {"n": [1]}, out=tmp_path / "b", local=True, progress=False,
                 as_frame=False)
    assert rows[0]["result_n"] == 1 and rows[0]["result_status"] == "x" and rows[0]["status"] == "ok"
    rows = sweep(lambda n: None, {"n": [1]}, out=tmp_path / "c", local=True, progress=False, as_frame=False)
    assert list(rows[0]) == ["n", "status", "skipped", "seconds", "error", "folder"]
    rows = sweep(lambda n: {"a": [n]}, {"n": [1]}, out=tmp_path / "d", local=True, progress=False,
                 as_frame=False)
    assert rows[0]["status"] == "failed" and "a result value must be a number" in rows[0]["error"]


def test_the_public_name_and_the_shared_engine():
    from balldem.experiments.sweep import run_tasks

    assert balldem.sweep is sweep
    assert run_tasks is series.run_tasks  # the chapter-8 series' engine


class _Locked:
    """A callable that cannot be pickled (it holds a lock)."""

    def __init__(self):
        self.lock = threading.Lock()

    def __call__(self, x):
        return x


def one(x):
    return x


@pytest.mark.parametrize("function, grid, options, message", [
    (one, {}, {}, "the grid is empty"),
    (one, [], {}, "empty list of points"),
    (one, {"x": 1}, {}, "grid['x'] must be a list of values, got 1 (int); write [1]"),
    (one, {"x": "abc"}, {}, "grid['x'] must be a list of values"),
    (one, {"x": []}, {}, "grid['x'] is an empty list"),
    (one, {"x": [object()]}, {}, "is not JSON-able"),
    (one, "x=1", {}, "the grid must be a dict"),
    (one, [{"x": 1}, 2], {}, "grid[1] must be a dict"),
    (one, [{"x": 1}, {"x": 1}], {}, "the point {'x': 1} twice"),
    (one, {"y": [1]}, {}, "does not accept the point {'y': 1}"),
    (3, {"x": [1]}, {}, "function must be callable, got 3"),
    (_Locked(), {"x": [1]}, {}, "cannot be pickled"),
    (one, {"x": [1]}, {"workers": 0}, "workers must be a positive integer"),
    (one, {"x": [1]}, {"scheduler": "nonsense"}, "cannot connect to 'nonsense'"),
    (one, {"x": [1]}, {"scheduler": "tcp://127.0.0.1:1", "connect_timeout": 0.5},
     "cannot connect to 'tcp://127.0.0.1:1'"),
    (one, {"x": [1]}, {"scheduler": 8786}, "must be a Dask scheduler address"),
])
def test_bad_input(tmp_path, function, grid, options, message):
    with pytest.raises(InputError) as e:
        sweep(function, grid, out=tmp_path, progress=False, **options)
    assert message in str(e.value)


def test_a_table_without_pandas(tmp_path):
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(InputError, match="as_frame=True needs pandas"):
            sweep(one, {"x": [1]}, out=tmp_path, local=True, as_frame=True)
        assert isinstance(sweep(one, {"x": [1]}, out=tmp_path, local=True, progress=False), list)
    else:
        frame = sweep(one, {"x": [1, 2]}, out=tmp_path, local=True, progress=False)
        assert list(frame["result"]) == [1, 2]


def test_the_guide_example_runs(tmp_path, monkeypatch, capsys):
    """The python block of docs/experiments/sweep.md, as a script (``__main__``: its
    function goes to the workers by value), run twice: the second call skips all."""
    code = re.search(r"```python\n(.*?)```", GUIDE.read_text(encoding="utf-8"), re.S)[1]
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out" / "consolidation-sweep"
    for counts in ({"ok": 3, "skipped": 0, "failed": 0}, {"ok": 0, "skipped": 3, "failed": 0}):
        exec(compile(code, str(GUIDE), "exec"), {"__name__": "__main__"})
        lines = capsys.readouterr().out.splitlines()
        assert [line.split()[:2] for line in lines] == [["1000", "ok"], ["2000", "ok"], ["4000", "ok"]]
        assert all(abs(float(line.split()[4]) - 1) < 1e-3 for line in lines)  # consolidated: ratio 1
        info = json.loads((out / "sweep.json").read_text())
        assert info["counts"] == counts
    assert len(list(out.glob("points/*/consolidated.restart.npz"))) == 3
