"""The chapter-4 series (issue 13, points 4 and 5; docs/experiments/chapter4.md):
``balldem reproduce chapter4``.

Four parts, every run one Dask task on :func:`balldem.experiments.series.run_tasks`
(a LocalCluster, an existing cluster, or in this process):

* **strength**: the table of :mod:`balldem.experiments.sphere_arrays`, array × loading
  × μ, the DEM peak σ1/σ3 beside the theory, the difference and the mechanism named;
* **loci**: stress probes at constant mean stress (:mod:`balldem.experiments.sphere_loci`),
  each point against the theory's locus on the same ray, grouped by the thesis's figures
  (:data:`FIGURES`): fig 4.4 (D′ = 2, 1, 2/3), fig 4.5 (fcc at μ = 0, 0.1, 0.3, 0.5; bcc at
  0.1, 0.3, 0.5), fig 4.6 (D′ = 2, 1.5, 1.2, 1, 0.8, 2/3, μ = 0.3), fig 4.9 (the fcc's flow
  viewed along the cone axis at μ = 0, 0.1, 0.3, 0.5, :mod:`~balldem.experiments.chapter4.axisview`)
  and fig 4.10 (the 3-D increments against the cone's axis and
  normal);
* **flow**: the strain-increment direction at each locus point against the locus normal
  and the theory's 4.10 flow;
* **softening**: the axisymmetric peak of the bct family against D′ (fig 4.12, 4.25);
* **finite**: a finite FCC sample between platens with stress-controlled boundary spheres
  (:mod:`balldem.experiments.sphere_triaxial`; Rowe 1962), R = σ1/σ3 against 2(1 + μ)/(1 − μ),
  spins held and free.

``out/results.json`` holds every result, ``out/index.html`` the self-contained report
(its pictures embedded, and also written as PNG files beside it).
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path

from balldem.experiments.chapter4.figures import D23, FIG_4_9_ARC_ANGLES, FIGURES  # noqa: F401  (its interface)
from balldem.experiments.chapter4.values import num  # noqa: F401  (part of this package's interface)

#: (packing, loading, dprime) of the strength table (as examples/sphere_arrays_table.py)
STRENGTH_SERIES = [("fcc", "axisymmetric", None), ("fcc", "plane-strain", None), ("bcc", "axisymmetric", None),
                   ("bcc", "plane-strain", None), ("bct", "axisymmetric", 1.5), ("bct", "plane-strain", 1.5),
                   ("cph", "axisymmetric", None), ("sc", "axisymmetric", None), ("sc", "plane-strain", None)]
FRICTIONS = (0.0, 0.1, 0.2, 0.3, 0.5)
QUICK_STRENGTH = [("fcc", "axisymmetric", None), ("fcc", "plane-strain", None), ("bcc", "axisymmetric", None),
                  ("bcc", "plane-strain", None), ("cph", "axisymmetric", None)]
LOCUS_MU = 0.3
#: (packing, dprime, μ) of the probed loci: μ = 0.3 for figs 4.4 and 4.6 (D′ = 2, 1.5, 1.2, 1, 0.8, 2/3;
#: balldem.theory.figures_ch4.FIG_4_6_DPRIMES), fcc and bcc at other μ for fig 4.5 (bcc not at μ = 0:
#: its locus is the point r = 0 and the frictionless array does not hold its shape in consolidation)
LOCI = [("fcc", None, 0.3), ("bcc", None, 0.3), ("bct", 1.5, 0.3), ("bct", 1.2, 0.3), ("bct", 0.8, 0.3),
        ("bct", D23, 0.3), ("fcc", None, 0.0), ("fcc", None, 0.1), ("fcc", None, 0.5), ("bcc", None, 0.1),
        ("bcc", None, 0.5), ("cph", None, 0.3)]
#: extra directions beyond default_angles: bcc in axial extension (fig 4.10; by the cubic symmetry the
#: same state as ω = 60°), and the fcc's 4.25 arc off ω = 0 at μ = 0.1, 0.3, 0.5 (fig 4.9, FIG_4_9_ARC_ANGLES)
EXTRA_ANGLES = {("bcc", None, 0.3): (180.0,), **FIG_4_9_ARC_ANGLES}
QUICK_LOCI = {("fcc", None, 0.3): (0.0, 30.0, 60.0, 90.0), ("bcc", None, 0.3): (0.0, 30.0, 60.0),
              ("bcc", None, 0.1): (30.0,), ("bcc", None, 0.5): (30.0,), ("fcc", None, 0.5): (0.0, 60.0),
              ("fcc", None, 0.0): (60.0,), ("bct", D23, 0.3): (90.0, 180.0), ("bct", 0.8, 0.3): (0.0,),
              ("bct", 1.2, 0.3): (100.0,), ("cph", None, 0.3): (0.0, 90.0, 270.0)}
#: the figures of ch. 4 and the probed loci (packing, dprime, μ) each is compared with


def _probe_rate_check(packing, dprime, mu, a, quick):
    """Which probes also run at half the rate: in the full series ω = 30° of the fcc and bcc
    loci, ω = 40° of the bct loci, the D′ = 2/3 segment point ω = 100° and the fcc's μ = 0.5
    overshoot (ω = 60°); in --quick the bcc's ω = 30° and D′ = 2/3 at ω = 90°."""
    d23 = dprime is not None and abs(dprime - D23) < 1e-9
    if quick:
        return (packing == "bcc" and a == 30.0) or (d23 and a == 90.0)
    return (a == 30.0 and packing != "cph" or (packing == "bct" and a == 40.0) or (d23 and a == 100.0)
            or (packing == "fcc" and mu == 0.5 and a == 60.0))
SOFTENING_DPRIMES = (0.7, 0.8, 1.0, 1.2, 1.5, 1.8, 2.0)
QUICK_SOFTENING = (0.8, 1.0, 1.5, 2.0)
#: μ of the finite triaxial sample (Rowe 1962; experiments.sphere_triaxial), spins held and free
FINITE_MU = (0.0, 0.1, 0.3, 0.5)
QUICK_FINITE_MU = (0.3,)


def tasks(quick=False):
    """The series' tasks: dicts with ``part`` in strength, probe, softening."""
    out = []
    for packing, loading, dprime in (QUICK_STRENGTH if quick else STRENGTH_SERIES):
        for mu in ((LOCUS_MU,) if quick else FRICTIONS):
            out.append({"part": "strength", "packing": packing, "loading": loading, "friction": mu, "dprime": dprime,
                        "rate_check": (not quick) or packing == "fcc" and loading == "axisymmetric"})
    from balldem.experiments.sphere_loci import default_angles

    for key in (QUICK_LOCI if quick else LOCI):
        packing, dprime, mu = key
        angles = QUICK_LOCI[key] if quick else tuple(default_angles(packing)) + EXTRA_ANGLES.get(key, ())
        for a in angles:
            a = float(a)
            out.append({"part": "probe", "packing": packing, "friction": mu, "omega_deg": a, "dprime": dprime,
                        "rate_check": _probe_rate_check(packing, dprime, mu, a, quick)})
    for dp in (QUICK_SOFTENING if quick else SOFTENING_DPRIMES):
        out.append({"part": "softening", "packing": "bct", "loading": "axisymmetric", "friction": LOCUS_MU,
                    "dprime": float(dp), "rate_check": not quick})
    for mu in (QUICK_FINITE_MU if quick else FINITE_MU):
        for fix in (True, False):
            out.append({"part": "finite", "packing": "fcc", "friction": mu, "fix_spin": fix,
                        "rate_check": not quick and mu == LOCUS_MU})
    return out


def task_id(t):
    if t["part"] == "finite":
        return f"finite-fcc-mu{t['friction']:g}-{'spins-held' if t['fix_spin'] else 'spins-free'}"
    if t["part"] == "probe":
        return (f"probe-{t['packing']}{'' if t['dprime'] is None else format(t['dprime'], 'g')}-w{t['omega_deg']:g}"
                + ("" if t["friction"] == LOCUS_MU else f"-mu{t['friction']:g}"))
    return f"{t['part']}-{t['packing']}{'' if t['dprime'] is None else t['dprime']}-{t['loading']}-mu{t['friction']:g}"


def _clean(obj):
    """JSON-able: numpy scalars and tuples to Python, non-finite floats kept as strings."""
    import numpy as np

    if isinstance(obj, dict):
        return {str(k): _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        return v if math.isfinite(v) else str(v)
    if isinstance(obj, (np.integer,)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    return obj


def mechanism_note(r):
    """The mechanism observed in a strength result, named (as the table of
    docs/experiments/sphere_arrays.md)."""
    th, me = r.theory, r.mechanism
    mu = r.parameters["friction"]
    note = []
    collapsed = me.get("collapsed")
    if collapsed:
        note.append(f"collapses at the held stresses (no strength beyond σ1/σ3 = {r.peak_stress_ratio:.4g}): the "
                    f"cell deformed along the mechanism until too thin for the neighbour search, at "
                    f"{collapsed['axial_strain_pct']:.2f} % axial strain (cycle {collapsed['cycle']})")
    elif th["peak_is_last_record"]:
        note.append("no peak to 0.5 %: rises elastically (no mechanism)")
    if (r.rate_check or {}).get("half_rate_collapsed"):
        note.append("at half the rate the cell collapses along the mechanism (its peak taken while the held "
                    "stresses were held)")
    if me.get("shape_held_in_consolidation") is False:
        note.append("array changed shape in consolidation")
    if me["max_shear_over_s0"] > 0.01:
        note.append(f"shear stress up to {me['max_shear_over_s0']:.2f} σ₀")
    if me["lateral_contacts_before"] and not me["lateral_contacts_after_peak"]:
        note.append("lateral contacts open")
    elif me["lateral_contacts_before"] and me["lateral_contacts_after_peak"] != me["lateral_contacts_before"]:
        note.append(f"lateral {me['lateral_contacts_before']}→{me['lateral_contacts_after_peak']}")
    if mu > 0 and math.isfinite(me["inclined_sliding_after_peak"]):
        note.append(f"inclined sliding {me['inclined_sliding_after_peak']:.2f}")
    spin = me["spin_at_peak_times_d_over_rate"]
    if spin > 0.01:
        note.append(f"spheres roll (ωD/ε̇ = {spin:.2g}): a rolling–sliding mechanism outside the theory")
    elif not th["peak_is_last_record"] and not collapsed and math.isfinite(th["exact"]):
        note.append("the theory's sliding mechanism (no rotation)")
    return "; ".join(note)


def run_task(t):
    """Run one task in this process: a JSON-able dict."""
    t0 = time.perf_counter()
    if t["part"] in ("strength", "softening"):
        from balldem.experiments.sphere_arrays import strength

        r = strength(t["packing"], t["loading"], friction=t["friction"], dprime=t["dprime"], rate_check=t["rate_check"])
        fl, ft = r.mechanism["flow_after_peak"], r.mechanism["flow_theory"]
        res = {"peak": r.peak_stress_ratio, "at_strain_pct": r.peak_axial_strain_pct, "theory": r.theory,
               "rate_check": r.rate_check, "flow": fl, "flow_theory": ft, "note": mechanism_note(r),
               "spheres": r.mechanism["spheres"]}
    elif t["part"] == "finite":
        from balldem.experiments.sphere_triaxial import finite_sample

        r = finite_sample(t["friction"], fix_spin=t["fix_spin"], rate_check=t["rate_check"])
        res = {"peak": r.peak_stress_ratio, "at_strain_pct": r.peak_axial_strain_pct, "theory": r.theory,
               "difference": r.difference, "rate_check": r.rate_check, "spheres": r.spheres,
               "boundary_spheres": r.boundary_spheres}
    else:
        from balldem.experiments.sphere_loci import probe

        r = probe(t["packing"], t["friction"], t["omega_deg"], t["dprime"], rate_check=t["rate_check"])
        res = {"point": r.point, "theory": r.theory, "flow": r.flow, "peaked": r.peaked, "rate_check": r.rate_check,
               "path": {"X": r.record["X"].tolist(), "Y": r.record["Y"].tolist()}}
    res.update(task=t, id=task_id(t), seconds=time.perf_counter() - t0, status="ok")
    return _clean(res)


def _failed(t, exc, trace):
    return {"task": t, "id": task_id(t), "status": "failed", "error": f"{type(exc).__name__}: {exc}", "trace": trace}


def run_series(out, *, quick=False, scheduler=None, workers=None, local=False, log=print):
    """Run the series and write ``out/results.json`` and ``out/index.html``: (path of
    the report, results)."""
    from balldem.experiments import series
    from balldem.experiments.chapter4 import report

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    ts = tasks(quick)
    t0 = time.perf_counter()

    def done(t, r, k, n):
        log(f"[{k}/{n}] {task_id(t)}: {r['status']} ({r.get('seconds', 0):.1f} s)")

    # the costliest first: the probes that run long and the rate-checked runs
    results, info = series.run_tasks(run_task, ts, scheduler=scheduler, workers=workers, local=local,
                                     key=lambda t: "chapter4-" + task_id(t), on_done=done, on_error=_failed)
    wall = time.perf_counter() - t0
    data = {"quick": quick, "wall_s": wall, "info": {k: str(v) for k, v in info.items()}, "results": results}
    (out / "results.json").write_text(json.dumps(data, indent=1, ensure_ascii=False))
    path = report.write(out, data)
    return path, data
