"""The report of a chapter-8 series: ``DIR/index.html`` (issue 5).

It holds every chapter-8 figure under its thesis number and caption (pictures of
one test in ``tests/<id>/``, figures that combine tests in ``figures/``), the
parameters of each test, and the observation table: each statement of chapter 8
that a run can measure (:func:`balldem.experiments.chapter8.chapter8_observations`)
beside what our run measured, with "agrees", "disagrees" or "not measured" said
plainly.  Every link is relative, so the folder works opened from disk or from a
web server; :func:`linked_files` lists them (a test checks that each exists).

This module gathers what the report says; the markup is the Jinja2 template
``templates/report.html`` (with ``report.css``), rendered with autoescaping on, so
every title, note and error message is HTML-escaped.  The pictures are drawn by
:mod:`balldem.experiments.pictures` (per test on the worker, the figures combining
tests here).  Imports run one way: report -> series, pictures, chapter8.
"""

from __future__ import annotations

import json
import time
from html.parser import HTMLParser
from pathlib import Path

import jinja2

from balldem.experiments import chapter8 as c8
from balldem.experiments import pictures as P
from balldem.experiments import series as S


# ---------------------------------------------------------------------- formatting (template filters)
def _quasi_static(inertial):
    """The quasi-static criterion of :mod:`balldem.experiments.biaxial`, said plainly."""
    from balldem.experiments.biaxial import QUASI_STATIC_INERTIAL_NUMBER as LIMIT

    if inertial < LIMIT:
        return f"quasi-static: below {LIMIT:g}"
    return f"NOT quasi-static: above {LIMIT:g}, the loading is too fast for the criterion"


def _val(v):
    if isinstance(v, float):
        return f"{v:g}"
    if isinstance(v, (list, tuple)):
        return ", ".join(_val(x) for x in v) if v else "–"
    return "–" if v is None else str(v)


_ENV = jinja2.Environment(
    loader=jinja2.PackageLoader("balldem.experiments", "templates"),
    autoescape=True, undefined=jinja2.StrictUndefined, trim_blocks=True, lstrip_blocks=True)
_ENV.filters.update(fmt=format, val=_val, quasi_static=_quasi_static, strain=c8._f)


def render(**context):
    """The report's HTML from ``templates/report.html`` (autoescaped); see
    :func:`write_report` for what ``context`` holds."""
    return _ENV.get_template("report.html").render(**context)


# ---------------------------------------------------------------------- links
class _Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.links = []

    def handle_starttag(self, tag, attrs):
        self.links += [v for k, v in attrs if k in ("href", "src") and v]


def linked_files(index_path):
    """Relative paths of every href/src in a report (anchors and absolute links excluded)."""
    parser = _Links()
    parser.feed(Path(index_path).read_text(encoding="utf-8"))
    return [link for link in parser.links if not link.startswith("#")]


# ---------------------------------------------------------------------- what the report says
def _figure_rows(out, figures, in_series, ok, data):
    """One row per figure: {figure, src (relative path or None), note, members};
    draws the figures that combine tests into ``out/figures/``."""
    rows = []

    def row(f, src, note, members):
        rows.append({"figure": f, "src": src, "note": note, "members": members})

    for f in figures:
        members = f.tests
        if not any(m in in_series for m in members):
            row(f, None, "not in this series (run without --quick for the whole chapter)", [])
            continue
        missing = [m for m in members if m not in ok]
        if f.kind in P.DRAW:
            if f.kind != "comparison" and missing:
                row(f, None, f"not drawn: test {', '.join(missing)} not run or failed", members)
                continue
            if f.kind == "comparison" and len(missing) == len(members):
                row(f, None, "not drawn: none of its tests ran", members)
                continue
            try:
                fig = P.DRAW[f.kind](f, data)
                P.save(fig, out / "figures" / P.fig_name(f.number))
                note = f"without {', '.join(missing)} (not run or failed)" if missing else ""
                row(f, f"figures/{P.fig_name(f.number)}", note, members)
            except Exception as exc:  # noqa: BLE001 - reported in the report
                row(f, None, f"not drawn: {type(exc).__name__}: {exc}", members)
            continue
        tid = members[0]
        if tid not in ok:
            row(f, None, f"not drawn: test {tid} not run or failed", members)
            continue
        key = "curves" if f.kind in ("curve", "contacts") else f"fig {f.number}"
        pic = ok[tid].get("pictures", {}).get(key)
        if pic and (S.test_dir(out, tid) / pic).is_file():
            row(f, f"tests/{tid}/{pic}", "", members)
        else:
            why = [g for g in ok[tid].get("gaps", []) if f.number in g or "pictures not drawn" in g
                   or (key == "curves" and g.startswith("curves"))]
            row(f, None, "not drawn: " + ("; ".join(why) if why else "no picture recorded"), members)
    return rows


def _observation_rows(observations, in_series, data):
    """([(observation, verdict)] of those this series measures — all of whose tests it
    ran —, [ids of the others], {id: verdict} of all)."""
    verdicts, rows, outside = {}, [], []
    for o in observations:
        if not all(t in in_series for t in o.tests):
            missing = ", ".join(t for t in o.tests if t not in in_series)
            v = c8.Verdict(f"not measured: its tests {missing} are not in this series", c8.NOT_MEASURED)
            outside.append(o.id)
        else:
            v = c8.evaluate(o, data)
            rows.append((o, v))
        verdicts[o.id] = v
    return rows, outside, verdicts


def _test_rows(tests, statuses):
    """One row per test: {test, status (summary, failure record or None), links
    [(label, file in tests/<id>/)], parameters [(name, value)]}."""
    rows = []
    for t in tests:
        s = statuses.get(t.id)
        links = []
        if s is not None and s.get("status") != "failed":
            links = [("record.csv", "record.csv")]
            if s.get("full_record_rows"):
                links.append((f"record of every cycle ({s['full_record_rows']} rows)", "record_full.csv.gz"))
            links += [("result.npz", "result.npz"), ("summary.json", "summary.json")]
            links += list(s.get("pictures", {}).items())
        rows.append({"test": t, "status": s, "links": links, "parameters": S.parameters_table(t)})
    return rows


def _gaps(statuses, ok):
    gaps = []
    for tid, s in ok.items():
        gaps += [f"{tid}: {g}" for g in s.get("gaps", [])]
    for tid, s in statuses.items():
        if s and s.get("status") == "failed":
            gaps.append(f"{tid}: failed ({s.get('error')})")
    gaps.append("figs 8.1 and 8.4 are sketches (the initial packing, forces on a disc), not results: not drawn")
    gaps.append("O-8.29: the two adjacent bands from each corner of the 410-disc test are not measured, only "
                "where the first gaps open")
    return gaps


def write_report(out, tests, *, series_info=None, title="Thesis chapter 8 reproduced", command=None,
                 figures=None, observations=None):
    """Write ``out/index.html`` (and ``out/figures/``, ``out/observations.json``) for
    ``tests``; returns the path and the verdicts {observation id: Verdict}."""
    out = Path(out)
    (out / "figures").mkdir(parents=True, exist_ok=True)
    figures = c8.chapter8_figures() if figures is None else figures
    observations = c8.chapter8_observations() if observations is None else observations
    series_info = series_info or {}
    statuses = {t.id: S.read_status(out, t.id) for t in tests}
    ok = {i: s for i, s in statuses.items() if s and s.get("status") == "ok"}
    data = c8.SeriesData(lambda tid: S.load_result(S.test_dir(out, tid)), ok)
    in_series = {t.id for t in tests}

    fig_rows = _figure_rows(out, figures, in_series, ok, data)
    absent = [r["figure"].number for r in fig_rows if r["src"] is None and r["note"].startswith("not in this series")]
    obs_rows, outside, verdicts = _observation_rows(observations, in_series, data)
    counts = {k: sum(v.verdict == k for v in verdicts.values()) for k in (c8.AGREES, c8.DISAGREES, c8.NOT_MEASURED)}
    text = render(
        title=title, command=command, series_info=series_info,
        n={"tests": len(tests), "ok": len(ok),
           "failed": sum(1 for s in statuses.values() if s and s.get("status") == "failed"),
           "missing": sum(1 for s in statuses.values() if s is None),
           "skipped": sum(1 for s in series_info.get("tests", {}).values() if s.get("status") == "skipped")},
        counts={"agrees": counts[c8.AGREES], "disagrees": counts[c8.DISAGREES],
                "not_measured": counts[c8.NOT_MEASURED]},
        shapes=sorted({(t.parameters.discs, t.parameters.ncols, t.parameters.nrows) for t in tests}),
        written=time.strftime("%Y-%m-%d %H:%M:%S"),
        about_rel=c8.ABOUT_REL, about_abs=c8.ABOUT_ABS,
        observations=obs_rows, outside=outside,
        absent=absent,
        figures=[dict(r, members=[m for m in r["members"] if m in in_series])
                 for r in fig_rows if r["figure"].number not in absent],
        tests=_test_rows(tests, statuses), failed_file=S.FAILED,
        gaps=_gaps(statuses, ok))

    path = out / "index.html"
    tmp = path.with_name(".index.html.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    with open(out / "observations.json", "w", encoding="utf-8") as fh:
        json.dump({o.id: {"section": o.section, "figures": o.figures, "thesis": o.thesis, "criterion": o.criterion,
                          "measured": v.measured, "verdict": v.verdict} for o, v in obs_rows}, fh, indent=1,
                  default=str)
    return path, verdicts
