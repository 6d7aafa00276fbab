"""Run your own experiment over a grid of parameters, in parallel (issue 11):
:func:`sweep`, also ``balldem.sweep``.

The engine is the chapter-8 series' (:func:`balldem.experiments.series.run_tasks`):
a Dask ``LocalCluster`` on this machine (one single-threaded worker process per core,
at most one per point), an existing Dask cluster, or this process.

Files, under ``out``:

* ``points/<key>/`` for each point, ``<key>`` a readable slug of the point and a
  short hash of its JSON (``cell_stress=1000-3f2a9c0b1d``): ``point.json`` (the
  point), then ``result.json`` (the function's row, its time and host) or
  ``failed.json`` (the error and its traceback); each written atomically, so a file
  is whole or absent.  The function's own files go there too when it takes a
  ``folder`` keyword.
* ``results.csv``: one row per point, in the grid's order: the grid's columns, the
  result's columns, then ``status``, ``skipped``, ``seconds``, ``error``, ``folder``.
* ``sweep.json``: the last call: each point's status (``ok``, ``skipped``, ``failed``),
  wall-clock time, where it ran and on how many workers.

A point whose ``result.json`` exists for the same point is not run again, so
repeating the call continues an interrupted sweep; a failed point is tried again.
Two sweeps must not write into the same ``out`` at the same time.
"""

from __future__ import annotations

import csv
import hashlib
import inspect
import io
import itertools
import json
import os
import platform
import re
import sys
import time
import traceback
from pathlib import Path

from balldem.atomic import atomic_write_bytes
from balldem.errors import InputError
from balldem.experiments.series import run_tasks
from balldem.model.progress import interactive

POINT, RESULT, FAILED = "point.json", "result.json", "failed.json"
#: the columns every row ends with, after the grid's and the result's
STATUS_COLUMNS = ("status", "skipped", "seconds", "error", "folder")
_SCALARS = (bool, int, float, str, type(None))


def sweep(function, grid, *, out, scheduler=None, workers=None, local=False, progress=None, as_frame=None,
          connect_timeout=20):
    """Run ``function(**point)`` for every point of ``grid``, in parallel, and
    return the table of results (also written to ``out/results.csv``).

    Parameters
    ----------
    function : callable
        Your experiment: called with a point's parameters as keywords, and with
        ``folder`` (a :class:`pathlib.Path`, the point's folder, for files of its own)
        when its signature has a parameter of that name.  It returns the point's row:
        a dict of numbers, strings, booleans or None (numpy scalars are converted),
        or a single such value (the column ``result``), or None (no result columns).
        An exception, or a row of other values, marks the point failed.  On Dask
        workers the function must be picklable: a function of a module the workers
        can import is pickled by name, others (a lambda, a function of ``__main__``)
        by value through cloudpickle.
    grid : dict or list of dict
        A dict of parameter name to a list of values (a list, tuple, range or 1-d
        numpy array): every combination is a point, the last name varying fastest.
        Or a list of dicts: the points themselves.  Values must be JSON-able (numbers,
        strings, booleans, None, and lists or dicts of them): a point is written to
        ``point.json`` and its JSON names its folder (so ``1000`` and ``1000.0`` are
        two points).
    out : str or pathlib.Path
        The sweep's folder (made if missing).  With an existing cluster the workers
        must see it (a shared file system).
    scheduler : str, distributed.Client, cluster or None
        None: a Dask LocalCluster made for the call.  A scheduler address
        (``tcp://host:8786``), a cluster object or a ``Client``: that cluster's
        workers, which must have balldem and the function's module installed.
    workers : int or None
        The LocalCluster's number of worker processes: by default one per core, at
        most one per point to run.
    local : bool
        Run the points one after another in this process, without Dask (for a
        debugger, or a function that cannot be pickled).
    progress : bool, callable or None
        A line per finished point: True to stderr, False silent, None to stderr where
        a person is watching (a terminal or a Jupyter kernel:
        :func:`balldem.model.progress.interactive`); a callable receives each line
        instead.
    as_frame : bool or None
        The type of the table: a ``pandas.DataFrame`` (True), a list of dicts
        (False), or None: a DataFrame when pandas is installed (it is not a
        dependency of balldem), else the list.
    connect_timeout : float
        Seconds to wait for a scheduler given by its address.

    Returns
    -------
    pandas.DataFrame or list of dict
        One row per point in the grid's order: the grid's columns, the result's
        columns (a result name that is also a grid or status column gets the prefix
        ``result_``), then ``status`` (``"ok"`` or ``"failed"``), ``skipped`` (True:
        the result comes from an earlier call), ``seconds`` (the function's time),
        ``error`` (the failure, else None) and ``folder`` (``points/<key>``, relative
        to ``out``).  Missing values are None.

    Raises
    ------
    balldem.errors.InputError
        An empty grid, a grid value that is not a list, a point the function does
        not accept, a function that is not callable or cannot be pickled, an
        unreachable scheduler, pandas missing for ``as_frame=True``.

    Examples
    --------
    >>> import balldem
    >>> def area(width, height):
    ...     return {"area": width * height}
    >>> table = balldem.sweep(area, {"width": [1, 2], "height": [3]}, out="out/areas",
    ...                       local=True, as_frame=False)  # doctest: +SKIP
    >>> [row["area"] for row in table]  # doctest: +SKIP
    [3, 6]
    """
    if not callable(function):
        raise InputError(f"sweep: function must be callable, got {function!r} ({type(function).__name__})")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise InputError(f"sweep: workers must be a positive integer, got {workers!r}")
    if as_frame is True:
        _pandas(required=True)
    points = grid_points(grid)
    takes_folder = _check_signature(function, points)
    names = list(dict.fromkeys(n for p in points for n in p))
    keys = [point_key(p) for p in points]
    seen = {}
    for k, p in zip(keys, points):
        if k in seen:
            raise InputError(f"sweep: the grid has the point {p!r} twice")
        seen[k] = p
    if out is None or not str(out).strip():
        raise InputError(f"sweep: out must name a folder, got {out!r}")
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise InputError(f"sweep: out must name a folder, got the file {str(out)!r}")
    if not local:
        _check_picklable(function, scheduler)
    say = _reporter(progress)
    t0 = time.perf_counter()
    (out / "points").mkdir(parents=True, exist_ok=True)

    status, todo = {}, []
    for k, p in zip(keys, points):
        done = read_result(out, k, p)
        if done is not None:
            status[k] = {**done, "status": "skipped"}
        else:
            _write_json(out / "points" / k / POINT, {"key": k, "point": p})
            todo.append((k, p))
    n_skipped = len(points) - len(todo)

    def started(info):
        where = ("in this process" if info["mode"] == "in-process"
                 else f"on {info['workers']} Dask worker(s) ({info['mode']})")
        say(f"sweep: {len(points)} point(s), {n_skipped} done before (skipped), {len(todo)} to run {where}")

    def finished(task, s, k, n):
        status[task[0]] = s
        line = f"[{k}/{n}] {point_label(task[1])}: {s['status']} ({s.get('seconds') or 0:.1f} s)"
        say(line + (f": {s['error'].splitlines()[0][:200]}" if s["status"] == "failed" and s["error"] else ""))

    def lost(task, exc, trace):  # the task could not run, or its worker died
        key, point = task
        error = f"{type(exc).__name__}: {exc}"
        if isinstance(exc, (ImportError, AttributeError, EOFError)) or "pickl" in error.lower():
            error += ("; the workers could not load the function: define it in a module the workers can "
                      "import, or run with local=True")
        return _record_failure(out / "points" / key, key, point, error, trace, None)

    if not todo:
        started({"mode": "none", "workers": 0})
    tag = os.urandom(4).hex()
    _, info = run_tasks(run_point, todo, args=(function, str(out), takes_folder), scheduler=scheduler,
                        workers=workers, local=local, key=lambda t: f"balldem-sweep-{t[0]}-{tag}",
                        on_start=started, on_done=finished, on_error=lost, connect_timeout=connect_timeout,
                        argument="sweep: scheduler")
    wall = time.perf_counter() - t0

    rows, columns = _table(points, keys, names, status)
    atomic_write_bytes(out / "results.csv", lambda fh: fh.write(_csv(rows, columns).encode("utf-8")))
    counts = {c: sum(s["status"] == c for s in status.values()) for c in ("ok", "skipped", "failed")}
    _write_json(out / "sweep.json", {
        "function": f"{getattr(function, '__module__', '?')}.{getattr(function, '__qualname__', repr(function))}",
        "wall_s": round(wall, 2), **info, "finished": time.strftime("%Y-%m-%d %H:%M:%S"),
        "cpu_count": os.cpu_count(), "host": platform.node(), "counts": counts, "grid": names,
        "columns": columns,
        "points": {k: {"status": status[k]["status"], "point": p, "seconds": status[k].get("seconds"),
                       **({"error": status[k]["error"]} if status[k]["status"] == "failed" else {})}
                   for k, p in zip(keys, points)}})
    say(f"sweep: {counts['ok']} ok, {counts['skipped']} skipped, {counts['failed']} failed in {wall:.1f} s; "
        f"table {out / 'results.csv'}")
    use_frame = as_frame if as_frame is not None else _pandas() is not None
    if use_frame:
        return _pandas(required=True).DataFrame(rows, columns=columns)
    return rows


# ---------------------------------------------------------------------- the grid
def grid_points(grid):
    """The points of a grid (see :func:`sweep`) as a list of dicts, checked."""
    if isinstance(grid, dict):
        if not grid:
            raise InputError("sweep: the grid is empty; give each parameter a list of values, "
                             "e.g. {'friction': [0.1, 0.3]}")
        lists = {}
        for name, values in grid.items():
            _check_name(name)
            if hasattr(values, "ndim") and hasattr(values, "tolist"):  # a numpy array
                if values.ndim != 1:
                    raise InputError(f"sweep: grid[{name!r}] must be a 1-d list of values, got an array of "
                                     f"shape {values.shape}")
                values = values.tolist()
            if not isinstance(values, (list, tuple, range)):
                raise InputError(f"sweep: grid[{name!r}] must be a list of values, got {values!r} "
                                 f"({type(values).__name__}); write [{values!r}] for a single value")
            if len(values) == 0:
                raise InputError(f"sweep: grid[{name!r}] is an empty list: the grid has no point")
            lists[name] = [_plain(v, name) for v in values]
        return [dict(zip(lists, combo)) for combo in itertools.product(*lists.values())]
    if isinstance(grid, (list, tuple)):
        if not grid:
            raise InputError("sweep: the grid is an empty list of points")
        points = []
        for i, p in enumerate(grid):
            if not isinstance(p, dict):
                raise InputError(f"sweep: grid[{i}] must be a dict of parameter values (a point), got {p!r}")
            for name in p:
                _check_name(name)
            points.append({name: _plain(v, name) for name, v in p.items()})
        return points
    raise InputError(f"sweep: the grid must be a dict of parameter name -> list of values, or a list of "
                     f"points (dicts), got {type(grid).__name__}")


def _check_name(name):
    if not isinstance(name, str) or not name.isidentifier():
        raise InputError(f"sweep: a grid parameter name must be a Python identifier (a keyword of the "
                         f"function), got {name!r}")


def _plain(value, name):
    """``value`` with numpy scalars as Python ones; InputError unless JSON-able."""
    if hasattr(value, "item") and hasattr(value, "dtype") and getattr(value, "ndim", 1) == 0:
        value = value.item()
    try:
        json.dumps(value, allow_nan=True)
    except (TypeError, ValueError):
        raise InputError(f"sweep: the value {value!r} of {name!r} is not JSON-able (numbers, strings, "
                         f"booleans, None, lists and dicts of them): each point is written to point.json"
                         ) from None
    return value


def _canonical(point):
    return json.dumps(point, sort_keys=True, separators=(",", ":"), allow_nan=True)


def point_key(point):
    """The name of a point's folder: a readable slug and a 10-digit hash of its JSON."""
    digest = hashlib.sha256(_canonical(point).encode("utf-8")).hexdigest()[:10]
    slug = re.sub(r"[^A-Za-z0-9._=+-]+", "_", "_".join(f"{k}={_short(v)}" for k, v in point.items()))
    slug = slug.strip("_.")[:48].rstrip("_.")
    return f"{slug}-{digest}" if slug else digest


def point_label(point):
    """A point as a line of progress: ``cell_stress=1000 friction=0.3``."""
    return " ".join(f"{k}={_short(v)}" for k, v in point.items()) or "{}"


def _short(v):
    return v if isinstance(v, str) else json.dumps(v, allow_nan=True)


def _check_signature(function, points):
    """Whether ``function`` takes ``folder``; InputError for a point it does not accept."""
    try:
        sig = inspect.signature(function)
    except (TypeError, ValueError):  # a builtin without a signature: find out when it runs
        return False
    takes_folder = "folder" in sig.parameters and sig.parameters["folder"].kind in (
        inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)
    for p in points:
        if takes_folder and "folder" in p:
            raise InputError("sweep: 'folder' cannot be a grid parameter: the function's folder keyword "
                             "receives the point's folder")
        try:
            sig.bind(**p, **({"folder": None} if takes_folder else {}))
        except TypeError as exc:
            name = getattr(function, "__name__", repr(function))
            raise InputError(f"sweep: {name}{sig} does not accept the point {p!r} ({exc})") from None
    return takes_folder


def _check_picklable(function, scheduler):
    try:
        import cloudpickle
    except ImportError:  # pragma: no cover - a dependency of dask.distributed
        return
    try:
        cloudpickle.dumps(function)
    except Exception as exc:  # noqa: BLE001 - any failure to pickle
        where = "a Dask cluster" if scheduler is None else f"the Dask cluster {scheduler!r}"
        raise InputError(f"sweep: the function {function!r} cannot be pickled to send it to {where} "
                         f"({type(exc).__name__}: {exc}); define it at module level in a module the workers "
                         f"can import, or run with local=True") from None


# ---------------------------------------------------------------------- one point (runs on a worker)
def run_point(task, function, out, takes_folder):
    """Run one point ``task = (key, point)`` and write its result.json or
    failed.json; never raises for a failing function.  Returns the point's status:
    ``{"key", "status": "ok"|"failed", "seconds", "result" or "error"}``."""
    key, point = task
    folder = Path(out) / "points" / key
    folder.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        value = function(**point, folder=folder) if takes_folder else function(**point)
        row = result_row(value)
    except Exception as exc:  # noqa: BLE001 - a failing point is recorded, the sweep goes on
        return _record_failure(folder, key, point, f"{type(exc).__name__}: {exc}", traceback.format_exc(),
                               time.perf_counter() - t0)
    seconds = round(time.perf_counter() - t0, 3)
    _write_json(folder / RESULT, {"status": "ok", "key": key, "point": point, "result": row,
                                  "seconds": seconds, "host": platform.node(),
                                  "finished": time.strftime("%Y-%m-%d %H:%M:%S")})
    _remove(folder / FAILED)
    return {"key": key, "status": "ok", "seconds": seconds, "result": row}


def result_row(value):
    """The function's return value as a row: a dict of str -> scalar (see :func:`sweep`)."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        value = {"result": value}
    row = {}
    for name, v in value.items():
        if not isinstance(name, str):
            raise TypeError(f"the function returned a dict with the key {name!r}: a result name must be a string")
        if hasattr(v, "item") and hasattr(v, "dtype") and getattr(v, "ndim", 1) == 0:
            v = v.item()  # numpy scalars
        if not isinstance(v, _SCALARS):
            raise TypeError(f"the function returned {type(v).__name__} for {name!r}: a result value must be a "
                            f"number, string, boolean or None (write arrays and other data to its folder)")
        row[name] = v
    return row


def _record_failure(folder, key, point, error, trace, seconds):
    seconds = None if seconds is None else round(seconds, 3)
    _write_json(Path(folder) / FAILED, {"status": "failed", "key": key, "point": point, "error": error,
                                        "traceback": trace, "seconds": seconds, "host": platform.node(),
                                        "finished": time.strftime("%Y-%m-%d %H:%M:%S")})
    _remove(Path(folder) / RESULT)
    return {"key": key, "status": "failed", "seconds": seconds, "error": error}


def read_result(out, key, point):
    """The status of a point done before (its result.json, for this very point), or None."""
    path = Path(out) / "points" / key / RESULT
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(data, dict) or data.get("status") != "ok" or not isinstance(data.get("result"), dict):
        return None
    if data.get("key") != key or _canonical(data.get("point")) != _canonical(point):
        return None
    return {"key": key, "status": "ok", "seconds": data.get("seconds"), "result": data["result"]}


# ---------------------------------------------------------------------- the table
def _table(points, keys, names, status):
    reserved = set(names) | set(STATUS_COLUMNS)
    rename = {}
    for k in keys:
        for r in (status[k].get("result") or {}):
            rename.setdefault(r, f"result_{r}" if r in reserved else r)
    columns = [*names, *rename.values(), *STATUS_COLUMNS]
    rows = []
    for k, p in zip(keys, points):
        s = status[k]
        row = dict.fromkeys(columns)
        row.update(p)
        for r, v in (s.get("result") or {}).items():
            row[rename[r]] = v
        row.update(status="failed" if s["status"] == "failed" else "ok", skipped=s["status"] == "skipped",
                   seconds=s.get("seconds"), error=s.get("error"), folder=f"points/{k}")
        rows.append(row)
    return rows, columns


def _csv(rows, columns):
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns)
    for row in rows:
        w.writerow(["" if row[c] is None else json.dumps(row[c]) if isinstance(row[c], (list, dict))
                    else repr(row[c]) if isinstance(row[c], float) else row[c] for c in columns])
    return buf.getvalue()


def _pandas(required=False):
    try:
        import pandas
    except ImportError:
        if required:
            raise InputError("sweep: as_frame=True needs pandas (not a dependency of balldem): pip install "
                             "pandas, or use as_frame=False for a list of dicts") from None
        return None
    return pandas


# ---------------------------------------------------------------------- files and progress
def _write_json(path, data):
    text = json.dumps(data, indent=1, allow_nan=True, default=str) + "\n"
    atomic_write_bytes(path, lambda fh: fh.write(text.encode("utf-8")))


def _remove(path):
    try:
        os.remove(path)
    except FileNotFoundError:
        pass


def _reporter(progress):
    """The function that shows a line of progress (one place, to swap for a
    progress bar)."""
    if callable(progress):
        return progress
    on = interactive(sys.stderr) if progress is None else bool(progress)
    if not on:
        return lambda line: None
    from tqdm.auto import tqdm

    return lambda line: tqdm.write(line, file=sys.stderr)  # above any progress bar in view
