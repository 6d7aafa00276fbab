"""``balldem reproduce``: rerun the thesis's simulated tests and write a report.

* ``balldem reproduce chapter8 [--out DIR] [--quick] [--scheduler ADDRESS] [--workers N]
  [--only ID ...] [--shape DISCS=NCOLSxNROWS ...] [--rate-check] [--list]``: every test of thesis
  chapter 8 in parallel with Dask (a local cluster, or the cluster ADDRESS names),
  one folder per test under DIR/tests/, and DIR/index.html.  Finished tests are not
  rerun; failed ones are reported and retried on the next run.
* ``balldem reproduce example [--out DIR] [--rate-check]``: the built-in example, the 124-disc test of
  thesis 8.3.1 (μ = 0.3, frictionless platens), run in this process: its curve,
  deformation pictures, animation, VTK series and report in DIR.
* ``balldem reproduce periodic [--out DIR] [--quick] [--rate-check]``: the biaxial test in a
  periodic cell (issue 12): a dense random polydisperse assembly and the hexagonal lattice
  of thesis 8.1.2 with no boundary, their curves, pictures and DIR/index.html.
* ``balldem reproduce chapter4 [--out DIR] [--quick] [--scheduler ADDRESS] [--workers N]``:
  the sphere arrays of chapter 4 (issue 13): the strength table, the yield loci by stress
  probing, the flow at failure and the softening of the bct family, on Dask, with
  DIR/index.html (:mod:`balldem.experiments.chapter4`).
* ``--rate-check`` (issue 10, point 4): each selected test is run a second time at half its
  platen velocity (``<id>.half-rate``); the report's "Rate convergence" section and
  DIR/rate_check.json compare the peaks, and one line a pair is printed.
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace

from balldem.errors import InputError


def register(subparsers):
    p = subparsers.add_parser("reproduce", help="rerun the thesis's simulated tests (chapter 8) and write a report",
                              description=__doc__.splitlines()[0].replace("``", ""))
    p.set_defaults(func=lambda args: (p.print_help(), 2)[1])
    sub = p.add_subparsers(dest="reproduce_command", metavar="SERIES")

    c = sub.add_parser("chapter8", help="every test of thesis chapter 8, in parallel with Dask; DIR/index.html")
    c.add_argument("--out", default="out/chapter8", metavar="DIR", help="output folder (default out/chapter8)")
    c.add_argument("--quick", action="store_true",
                   help="the reduced series for CI: six tests, about 15 s on 2 cores")
    c.add_argument("--force", action="store_true", help="rerun tests even when their results exist")
    c.add_argument("--scheduler", metavar="ADDRESS", help="use the existing Dask cluster at ADDRESS "
                   "(e.g. tcp://host:8786; its workers must see DIR) instead of a local cluster")
    c.add_argument("--workers", metavar="N", help="worker processes of the local cluster (default: one per core)")
    c.add_argument("--only", nargs="+", metavar="ID", help="run only these tests (see --list)")
    c.add_argument("--shape", action="append", default=[], metavar="DISCS=NCOLSxNROWS",
                   help="packing shape for a disc count, e.g. 124=10x13 (default: 18=4x5 74=11x7 86=5x19 "
                        "95=11x9 124=7x19 410=11x39)")
    c.add_argument("--rate-check", action="store_true", help=_RATE_HELP)
    c.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", dest="settings",
                   help="change a parameter of every test, e.g. density=12, lateral_loading=all-row-ends, "
                        "fraction=0.05 (to examine which protocol detail a result depends on; the report and "
                        "each test's note say what was changed)")
    c.add_argument("--list", action="store_true", help="list the tests and exit")
    c.set_defaults(func=run_chapter8)

    e = sub.add_parser("example", help="the built-in example: 124 discs, μ = 0.3, frictionless platens (8.3.1)")
    e.add_argument("--out", default="out/example", metavar="DIR", help="output folder (default out/example)")
    e.add_argument("--force", action="store_true", help="rerun the test even when its results exist")
    e.add_argument("--rate-check", action="store_true", help=_RATE_HELP)
    e.set_defaults(func=run_example)

    q = sub.add_parser("periodic", help="the biaxial test in a periodic cell: a random polydisperse assembly and "
                       "the boundary-free hexagonal lattice of 8.1.2; DIR/index.html")
    q.add_argument("--out", default="out/periodic", metavar="DIR", help="output folder (default out/periodic)")
    q.add_argument("--quick", action="store_true", help="300 discs to 10 %% at I = 1e-3 (about 30 s)")
    q.add_argument("--rate-check", action="store_true",
                   help="also run each test at half its strain rate and compare the peaks")
    q.set_defaults(func=run_periodic)

    f = sub.add_parser("chapter4", help="the sphere arrays of thesis chapter 4 (issue 13): strength table, yield "
                       "loci by stress probing, flow at failure, bct softening, on Dask; DIR/index.html")
    f.add_argument("--out", default="out/chapter4", metavar="DIR", help="output folder (default out/chapter4)")
    f.add_argument("--quick", action="store_true", help="the reduced series: μ = 0.3, fcc and bcc loci, four D′ "
                   "(under a minute on 2 cores)")
    f.add_argument("--scheduler", metavar="ADDRESS", help="use the existing Dask cluster at ADDRESS instead of a "
                   "local cluster")
    f.add_argument("--workers", metavar="N", help="worker processes of the local cluster (default: one per core)")
    f.set_defaults(func=run_chapter4)


_RATE_HELP = ("also run each test at half its platen velocity and compare the peak stress ratio "
              "(converged: less than 0.5 %% change); the report's rate section, DIR/rate_check.json")


def _print_rate_check(report, out, tests):
    """One line per pair of the rate check: the peaks at v and v/2 and the verdict."""
    for r in report.rate_rows(out, tests):
        if r["verdict"] == "not measured":
            print(f"rate check {r['id']}: {r['verdict_text']}")
            continue
        verdict = r["verdict"] if r["converged"] else f"{r['verdict']} (more than {r['tolerance_pct']:g} %)"
        print(f"rate check {r['id']}: peak {r['peak']:.4f} at v, {r['peak_half']:.4f} at v/2 "
              f"({r['change_pct']:+.2f} %): {verdict}")


def _workers(text):
    if text is None:
        return None
    try:
        n = int(text)
    except ValueError:
        raise InputError(f"--workers must be a positive integer, got {text!r}") from None
    if n < 1:
        raise InputError(f"--workers must be a positive integer, got {text!r}")
    return n


def _out(text):
    if not text or not str(text).strip():
        raise InputError(f"--out must name a folder, got {text!r}")
    return text


def run_chapter8(args):
    from balldem.experiments import chapter8 as c8
    from balldem.experiments import report, series

    shapes = dict(c8.parse_shape(s) for s in args.shape)
    tests = c8.chapter8_series(shapes)
    if args.quick:
        tests = c8.select(tests, c8.QUICK)
    if args.only:
        tests = c8.select(tests, args.only)
    tests = c8.with_settings(tests, dict(c8.parse_setting(s) for s in args.settings))
    if args.rate_check:
        tests = tests + c8.rate_check_series(tests)
    if args.list:
        for t in tests:
            print(f"{t.id:22s} §{t.section:6s} {t.parameters.discs:4d} discs  figs {', '.join(t.figures)}")
        return 0
    workers = _workers(args.workers)
    out = _out(args.out)
    if args.scheduler is not None and not str(args.scheduler).strip():
        raise InputError(f"--scheduler must be a Dask scheduler address, got {args.scheduler!r}")
    print(f"balldem reproduce chapter8: {len(tests)} test(s) -> {out}")
    info = series.run_series(tests, out, scheduler=args.scheduler, workers=workers, log=print, force=args.force)
    path, verdicts = report.write_report(out, tests, series_info=info, command="balldem " + " ".join(sys.argv[1:]))
    failed = [i for i, s in info["tests"].items() if s["status"] == "failed"]
    n = {k: sum(v.verdict == k for v in verdicts.values()) for k in ("agrees", "disagrees", "not measured")}
    print(f"{info['wall_s']:.1f} s; report {path}; observations: {n['agrees']} agree, {n['disagrees']} disagree, "
          f"{n['not measured']} not measured" + (f"; FAILED: {', '.join(failed)}" if failed else ""))
    if args.rate_check:
        _print_rate_check(report, out, tests)
    return 1 if failed else 0


def run_example(args):
    from balldem.experiments import chapter8 as c8
    from balldem.experiments import report, series

    out = _out(args.out)
    (test,) = c8.select(c8.chapter8_series(), [c8.EXAMPLE])
    # frames for the animation and the VTK series: about 60 over the test
    p = test.parameters
    test = replace(test, parameters=replace(p, snapshot_every=max(1, p.record_every * (c8.TARGET_ROWS // 60))))
    tests = [test] + (c8.rate_check_series([test]) if args.rate_check else [])
    t0 = time.perf_counter()
    print(f"balldem reproduce example: {test.title} -> {out}")
    info = series.run_series(tests, out, local=True, log=print, extras=True, force=args.force)
    path, verdicts = report.write_report(out, tests, series_info=info, title="balldem example: " + test.title,
                                         command="balldem " + " ".join(sys.argv[1:]))
    failed = [i for i, s in info["tests"].items() if s["status"] == "failed"]
    print(f"{time.perf_counter() - t0:.1f} s; {info['tests'][test.id]['status']}; report {path}"
          + (f"; FAILED: {', '.join(failed)}" if failed else ""))
    if args.rate_check:
        _print_rate_check(report, out, tests)
    return 1 if failed else 0


def run_periodic(args):
    from balldem.experiments import periodic

    out = _out(args.out)
    t0 = time.perf_counter()
    print(f"balldem reproduce periodic -> {out}")
    periodic.run_series(out, quick=args.quick, rate_check=args.rate_check)
    print(f"{time.perf_counter() - t0:.1f} s; report {out}/index.html")
    return 0


def run_chapter4(args):
    from balldem.experiments import chapter4

    out = _out(args.out)
    if args.scheduler is not None and not str(args.scheduler).strip():
        raise InputError(f"--scheduler must be a Dask scheduler address, got {args.scheduler!r}")
    workers = _workers(args.workers)
    print(f"balldem reproduce chapter4{' --quick' if args.quick else ''} -> {out}")
    path, data = chapter4.run_series(out, quick=args.quick, scheduler=args.scheduler, workers=workers, log=print)
    failed = [r["id"] for r in data["results"] if r["status"] != "ok"]
    print(f"{data['wall_s']:.1f} s; report {path}" + (f"; FAILED: {', '.join(failed)}" if failed else ""))
    return 1 if failed else 0
