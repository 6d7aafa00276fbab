"""The pictures of a chapter-8 series (issue 5), drawn with matplotlib.

* :func:`test_pictures` draws the pictures of one test on the worker that ran it
  (:func:`balldem.experiments.series.run_test` calls it): curves, deformation
  pictures with the gaps at the original horizontal contacts, horizontal forces
  (fig 8.57), and on request an animation and a VTK series.  It uses
  :mod:`balldem.plot.biaxial`, :mod:`balldem.plot.animation` and :mod:`balldem.io.vtk`.
* :data:`DRAW` draws the figures that combine tests (comparisons of stress-ratio
  curves, relaxation, the theory beside a run, fig 8.5);
  :func:`balldem.experiments.report.write_report` calls them;
  :func:`figure_notes` says in words how far fig 8.5's run is from the § 8.1.2
  theory (:func:`theory_comparison` has the numbers).

This module imports neither :mod:`~balldem.experiments.series` nor
:mod:`~balldem.experiments.report`: both import it (imports run one way, issue 8).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from balldem.experiments import chapter8 as c8


def fig_name(number):
    """File name of a thesis figure's picture: ``8.10`` -> ``fig_8_10.png``."""
    return "fig_" + number.replace(".", "_") + ".png"


def save(fig, path):
    """Write a matplotlib figure as PNG at 100 dpi (with an Agg canvas: no display needed)."""
    if fig.canvas is None or not isinstance(fig.canvas, FigureCanvasAgg):
        FigureCanvasAgg(fig)
    fig.savefig(path, dpi=100)


# ---------------------------------------------------------------------- per-test pictures (worker)
def _figures_of(test_id):
    return [f for f in c8.chapter8_figures() if test_id in f.tests]


def test_pictures(test, result, folder, *, extras=False):
    """Draw the pictures of one test into ``folder``; returns ({name: file name},
    [gap, ...]): ``curves`` (stress ratio, volumetric strain, contacts against
    strain; figs 8.9, 8.12, ..., 8.47, 8.48), ``fig_8_N`` for each deformation
    picture (and fig 8.57's horizontal forces), and with ``extras`` an animation
    (``animation.gif``) and a VTK series (``vtk/``)."""
    folder = Path(folder)
    pics, gaps = {}, []
    try:
        from balldem.plot import biaxial as pb
    except ImportError as exc:
        return pics, [f"pictures not drawn: balldem.plot.biaxial is not available ({exc})"]
    try:
        fig = pb.strain_curves_figure(result, title=f"{test.title} (thesis §{test.section})")
        save(fig, folder / "curves.png")
        pics["curves"] = "curves.png"
    except Exception as exc:  # noqa: BLE001
        gaps.append(f"curves not drawn: {type(exc).__name__}: {exc}")
    have = [s.axial_strain_pct for s in result.snapshots]
    for f in _figures_of(test.id):
        if f.kind not in ("deformation", "forces"):
            continue
        near = [h for h in have if abs(h - f.strain) < 0.1]
        if not near:
            gaps.append(f"fig {f.number} not drawn: the test recorded no positions near {f.strain:g} % strain "
                        f"(it ended at {result.record['axial_strain_pct'][-1]:.3g} %)")
            continue
        try:
            fig = pb.deformation_figure(
                result, strain_pct=f.strain, horizontal_forces=f.kind == "forces", gaps=f.kind != "forces",
                title=f"Fig {f.number} (ours): {test.title}\nat {min(near, key=lambda h: abs(h - f.strain)):.2f} % "
                      f"strain; red: gaps at original horizontal contacts" +
                      ("; green: horizontal contact forces" if f.kind == "forces" else ""))
            save(fig, folder / fig_name(f.number))
            pics[f"fig {f.number}"] = fig_name(f.number)
        except Exception as exc:  # noqa: BLE001
            gaps.append(f"fig {f.number} not drawn: {type(exc).__name__}: {exc}")
    if extras:
        try:
            from balldem.plot.animation import write_animation

            write_animation(result, folder / "animation.gif")
            pics["animation"] = "animation.gif"
        except Exception as exc:  # noqa: BLE001 - reported gap
            gaps.append(f"animation not written: {type(exc).__name__}: {exc}")
        try:
            from balldem.io.vtk import write_vtk_series

            written = write_vtk_series(result, folder / "vtk")
            pvd = [p for p in (written or []) if str(p).endswith(".pvd")]
            pics["vtk"] = str(Path(pvd[0]).relative_to(folder)) if pvd else "vtk"
        except Exception as exc:  # noqa: BLE001 - reported gap
            gaps.append(f"VTK series not written: {type(exc).__name__}: {exc}")
    return pics, gaps


# ---------------------------------------------------------------------- figures combining tests
def _new(figsize):
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def _title(fig, number):
    fig.suptitle(f"Fig {number} (ours) — {c8.CAPTIONS[number]}", fontsize=9, wrap=True)


def draw_comparison(spec, data):
    n = len(spec.panels)
    fig = _new((6.5 * n, 4.8))
    axes = fig.subplots(1, n, squeeze=False)[0]
    for ax, (title, members) in zip(axes, spec.panels):
        for tid, label in members:
            if not data.ok(tid):
                ax.plot([], [], label=f"{label} (not run)")
                continue
            rec = data.record(tid)
            ax.plot(rec["axial_strain_pct"], rec["stress_ratio"], lw=1.1, label=label)
        ax.set_xlabel("axial strain % (compression +)")
        ax.set_ylabel("stress ratio σy/σx")
        ax.set_title(title, fontsize=9)
        ax.grid(True, color="0.9", lw=0.5)
        ax.legend(fontsize=8, loc="lower right")
    _title(fig, spec.number)
    fig.tight_layout()
    return fig


def draw_relaxation(spec, data):
    tid = spec.tests[0]
    rec = data.record(tid)
    k = c8.relaxation_start(rec)
    fig = _new((7, 4.5))
    ax = fig.subplots()
    c0 = rec["cycle"][k]
    ax.plot(rec["cycle"][k:] - c0, rec["stress_ratio"][k:], lw=1.2)
    ax.set_xlabel(f"relaxation cycles after the platens stopped at {rec['axial_strain_pct'][k]:.2f} % strain")
    ax.set_ylabel("stress ratio σy/σx")
    ax.grid(True, color="0.9", lw=0.5)
    _title(fig, spec.number)
    fig.tight_layout()
    return fig


# ---------------------------------------------------------------------- fig 8.5: the § 8.1.2 theory beside a run
#: The stress ratios of the record drawn on fig 8.5, with their legend labels (issue 10).
RATIO_COLUMNS = (
    ("stress_ratio", "boundary", "DEM boundary: platen stress /\napplied cell stress (the thesis')"),
    ("stress_ratio_contacts", "contact", "DEM contacts: Σ l_y f_y / Σ l_x f_x\nover all disc–disc contacts"),
    ("stress_ratio_interior", "interior", "DEM interior: the same over the\ndiscs ≥ 2 D inside the boundary"),
)


def _from_point(values, k, frac):
    """Engineering strains (per cent) re-referred to the state between rows k − 1 and k."""
    at = values[k] if k == 0 else values[k - 1] + frac * (values[k] - values[k - 1])
    return 100.0 * (1.0 - (1.0 - values / 100.0) / (1.0 - at / 100.0))


def isotropic_point_strains(rec):
    """Axial, lateral and volumetric strains (per cent, compression positive) from the
    isotropic point, where the platen stress first reaches the applied cell stress
    (:func:`balldem.experiments.biaxial.isotropic_strain`; the § 8.1.2 theory's start),
    each referred to the sample's dimensions there.  Returns ``(axial, lateral,
    volumetric, offset)``, ``offset`` the axial strain of the isotropic point after
    PLATTEN; where the record has no isotropic point the strains from PLATTEN and
    offset 0."""
    a = np.asarray(rec["axial_strain_pct"], float)
    lat = np.asarray(rec["lateral_strain_pct"], float)
    vol = np.asarray(rec["volumetric_strain_pct"], float)
    iso = np.asarray(rec["axial_strain_iso_pct"], float) if "axial_strain_iso_pct" in rec.dtype.names else a * np.nan
    offsets = a - iso
    if not np.any(np.isfinite(offsets)):
        return a, lat, vol, 0.0
    offset = float(np.nanmedian(offsets))
    after = np.flatnonzero(a >= offset)
    if not after.size:
        return a, lat, vol, 0.0
    k = int(after[0])
    frac = 0.0 if k == 0 or a[k] == a[k - 1] else (offset - a[k - 1]) / (a[k] - a[k - 1])
    return _from_point(a, k, frac), _from_point(lat, k, frac), _from_point(vol, k, frac), offset


def inclined_contact_angle(snapshot, depth=None, platen_y=None):
    """Mean angle (degrees from the rows, folded into 0–90°) of the inclined contacts
    (branch vectors more than 30° from the rows) carrying force in ``snapshot``
    (:class:`balldem.model.snapshot.Snapshot`), from the branch vectors (centre to
    centre, which for discs is the contact normal at any overlap).  With ``depth``
    (a length, e.g. two diameters) only the discs at least ``depth`` inside count —
    from the outermost disc centres on the sides and from the platen lines plus half
    a diameter at the bottom and top (``platen_y``, default the snapshot's), as
    :func:`balldem.measure.ratios.interior_discs` — each contact weighted by half the
    number of its counted discs.  NaN if no contact counts."""
    x, y = np.asarray(snapshot.x, float), np.asarray(snapshot.y, float)
    pairs = np.asarray(snapshot.contact_pairs, int).reshape(-1, 2) - 1
    if not len(pairs):
        return math.nan
    i, j = pairs[:, 0], pairs[:, 1]
    dx, dy = np.abs(x[j] - x[i]), np.abs(y[j] - y[i])
    angle = np.degrees(np.arctan2(dy, dx))
    weight = (angle > 30.0).astype(float)
    if depth is not None:
        d_mean = float(np.median(np.hypot(dx, dy)))  # touching discs: the mean diameter, less the overlap
        bottom, top = platen_y if platen_y is not None else snapshot.platen_y
        inside = ((x - x.min() >= depth) & (x.max() - x >= depth) & (y - (bottom + 0.5 * d_mean) >= depth)
                  & ((top - 0.5 * d_mean) - y >= depth)).astype(float)
        weight = weight * 0.5 * (inside[i] + inside[j])
    if not weight.sum() > 0:
        return math.nan
    return float(np.sum(weight * angle) / weight.sum())


def theory_comparison(rec, parameters, snapshots=()):
    """The numbers of fig 8.5 from one run's record: for each ratio of
    :data:`RATIO_COLUMNS` in the record its peak, the row and the strains (per cent,
    from the isotropic point) there; the § 8.1.2 theory (8.35, 8.38, 8.40, 8.42); the
    finite-strain-corrected peak (:func:`hexagonal_discs.peak_stress_ratio_deformed`)
    and the affine contact angle at the strains of the reference peak (the interior
    ratio's, else the contact ratio's, else the boundary's); and, where a snapshot
    lies within 0.05 % strain of that peak, the measured mean inclined-contact angle
    of the interior discs (:func:`inclined_contact_angle`).  A plain dict."""
    from balldem.theory import hexagonal_discs as hx

    kn = float(parameters["stiffness"])
    ks = float(parameters.get("shear_stiffness") or kn)
    sigma = float(parameters["cell_stress"])
    mu = float(parameters["friction"])
    axial, lateral, vol, offset = isotropic_point_strains(rec)
    names = rec.dtype.names
    peaks = {}
    for col, short, label in RATIO_COLUMNS:
        if col not in names or not np.any(np.isfinite(rec[col])):
            continue
        k = int(np.nanargmax(rec[col]))
        peaks[col] = dict(short=short, label=label, value=float(rec[col][k]), row=k, axial=float(axial[k]),
                          lateral=float(lateral[k]), volumetric=float(vol[k]),
                          axial_platten=float(rec["axial_strain_pct"][k]))
    fail = hx.failure_strains(sigma, kn, ks, mu)
    out = dict(mu=mu, kn=kn, ks=ks, cell_stress=sigma, offset=offset, peaks=peaks, axial=axial, lateral=lateral,
               volumetric=vol, theory_peak=float(hx.peak_stress_ratio(mu)), theory_axial=100 * float(fail.axial),
               theory_lateral=100 * float(fail.lateral), theory_volumetric=100 * float(fail.volumetric),
               modulus=float(hx.stress_ratio_modulus(sigma, kn, ks, mu)), reference=None, corrected=math.nan,
               angle_affine=math.nan, angle_measured=None)
    ref = next((c for c in ("stress_ratio_interior", "stress_ratio_contacts", "stress_ratio") if c in peaks), None)
    if ref is not None:
        a, lat = peaks[ref]["axial"] / 100, peaks[ref]["lateral"] / 100
        out.update(reference=ref, corrected=float(hx.peak_stress_ratio_deformed(mu, a, lat)),
                   angle_affine=math.degrees(float(hx.deformed_contact_angle(a, lat))))
        at = peaks[ref]["axial_platten"]
        near = [sn for sn in snapshots if sn.cycle >= 0 and abs(sn.axial_strain_pct - at) <= 0.05]
        if near:
            sn = min(near, key=lambda q: abs(q.axial_strain_pct - at))
            d_mean = 2.0 * float(parameters.get("radius", 0.0)) or None
            if d_mean:
                angle = inclined_contact_angle(sn, depth=2.0 * d_mean)
                ratio = float(hx.peak_stress_ratio_at_angle(mu, math.radians(angle))) if 0 < angle < 90 else math.nan
                out["angle_measured"] = dict(angle=angle, ratio=ratio, axial_platten=float(sn.axial_strain_pct))
    return out


def boundary_free(parameters, max_axial_strain_pct):
    """The same test without boundaries (issue 12, point 2): the hexagonal lattice of
    the run's μ, stiffnesses, cell stress, radius and density in a periodic cell
    (:func:`balldem.experiments.periodic.biaxial`), to the run's largest strain; cached
    per parameters (a second or two)."""
    p = parameters
    key = tuple(float(p.get(k) or 0.0) for k in ("friction", "stiffness", "shear_stiffness", "cell_stress",
                                                  "radius", "density")) + (round(float(max_axial_strain_pct), 3),)
    if key not in _BOUNDARY_FREE:
        from balldem.experiments.periodic import biaxial

        mu, kn, ks, sc, r, rho, strain = key
        _BOUNDARY_FREE[key] = biaxial(packing="hexagonal", friction=mu, stiffness=kn, shear_stiffness=ks or None,
                                      cell_stress=sc, radius=r or 1.0, density=rho or 1.0,
                                      max_axial_strain=max(strain, 0.5), keep_model=False)
    return _BOUNDARY_FREE[key]


_BOUNDARY_FREE = {}


def draw_theory(spec, data):
    """Fig 8.5: the § 8.1.2 theory (8.42 then A.7, the peak 8.35) beside the run's
    boundary, contact and interior stress ratios and its volumetric strain, strains
    from the isotropic point; the star marks 8.35 at the deformed contact angle of
    the DEM peak strains (:func:`theory_comparison`)."""
    from balldem.theory.figures_appendix import figure_8_5

    tid = spec.tests[0]
    rec = data.record(tid)
    p = data.result(tid).parameters
    n = theory_comparison(rec, p)
    step = max(1, len(rec) // 600)
    ratios = {info["label"] + f", peak {info['value']:.3g}": rec[col][::step] for col, info in n["peaks"].items()}
    sim = {"axial_strain": n["axial"][::step] / 100, "ratios": ratios,
           "volumetric_strain": n["volumetric"][::step] / 100, "volumetric_label": "DEM (boundary W·H)"}
    corrected = None
    if n["reference"] is not None and math.isfinite(n["corrected"]):
        corrected = (n["peaks"][n["reference"]]["axial"] / 100, n["corrected"])
    conv = ", ".join(str(p[k]) for k in ("lateral_loading", "lateral_shares") if p.get(k))
    title = (f"{len(data.result(tid).radius)} discs, K = {n['kn']:g}, σx = {n['cell_stress']:g}, μ = {n['mu']:g}"
             + (f" ({conv})" if conv else "") + f"\nDEM strains from the isotropic point "
             f"({n['offset']:.3g} % after PLATTEN)")
    strain_max = max(0.01, float(np.nanmax(n["axial"])) / 100)
    free = boundary_free(p, float(np.nanmax(n["axial"])))
    others = [{"label": f"the same test in a periodic cell\n(no boundary), peak {free.peak_stress_ratio:.3g}",
               "axial_strain": free.record["axial_strain_pct"] / 100, "stress_ratio": free.record["stress_ratio"],
               "volumetric_strain": free.record["volumetric_strain_pct"] / 100}]
    return figure_8_5(simulated=sim, kn=n["kn"], ks=n["ks"], cell_stress=n["cell_stress"], mu=n["mu"],
                      strain_max=strain_max, corrected_peak=corrected, title=title, others=others)


def _pct(value, ref):
    """'3.0 % below' / '1.2 % above' (value against ref)."""
    d = 100.0 * (value / ref - 1.0)
    return f"{abs(d):.1f} % {'below' if d < 0 else 'above'}"


def figure_notes(figure, data):
    """A short text on a combined figure, or None: for fig 8.5 (kind ``theory``) one
    sentence on each difference between the run and the § 8.1.2 theory, with its size
    (:func:`theory_comparison`).  ``figure``: its :class:`FigureSpec` (or the number,
    "8.5"); ``data``: the series data (``record(id)``, ``result(id)``)."""
    number = getattr(figure, "number", figure)
    kind = getattr(figure, "kind", "theory" if number == "8.5" else None)
    if kind != "theory":
        return None
    tid = figure.tests[0] if hasattr(figure, "tests") else "size-124"
    result = data.result(tid)
    n = theory_comparison(data.record(tid), result.parameters, getattr(result, "snapshots", ()))
    r0, rc = n["theory_peak"], n["corrected"]
    out = [f"DEM strains are counted from the isotropic point ({n['offset']:.3g} % axial strain after PLATTEN), "
           "where the theory starts."]
    for col, info in n["peaks"].items():
        s = (f"The {info['short']} ratio peaks at {info['value']:.3g} (at {info['axial']:.3g} % axial strain), "
             f"{_pct(info['value'], r0)} 8.35's {r0:.3g}")
        if math.isfinite(rc):
            s += f" and {_pct(info['value'], rc)} the finite-strain-corrected {rc:.3g}"
        out.append(s + ".")
    if n["reference"] is not None and math.isfinite(rc):
        ref = n["peaks"][n["reference"]]
        out.append(f"Finite-strain correction: at the {ref['short']} peak (axial {ref['axial']:.3g} %, lateral "
                   f"{ref['lateral']:.3g} %) the affinely deformed inclined contacts are at "
                   f"{n['angle_affine']:.2f}° instead of 60°, which puts 8.35 at {rc:.3g}, {_pct(rc, r0)} {r0:.3g}.")
        m = n["angle_measured"]
        if m is not None and math.isfinite(m["angle"]):
            out.append(f"Measured from the interior branch vectors at {m['axial_platten']:.3g} % (after PLATTEN) the "
                       f"mean inclined-contact angle is {m['angle']:.2f}° (affine formula from the boundary strains: "
                       f"{n['angle_affine']:.2f}°), where 8.35 gives {m['ratio']:.3g}.")
    if "stress_ratio" in n["peaks"]:
        b = n["peaks"]["stress_ratio"]
        if math.isfinite(n["theory_axial"]):
            out.append(f"The boundary peak is at {b['axial']:.3g} % axial strain, 8.38's ε1f is "
                       f"{n['theory_axial']:.3g} %; the volumetric strain there is {b['volumetric']:.3g} % against "
                       f"8.40's {n['theory_volumetric']:.3g} % at ε1f.")
            rec = data.record(tid)
            half = 0.5 * n["theory_axial"]
            pre = n["axial"] <= b["axial"]
            if np.count_nonzero(pre) > 1 and n["axial"][pre].max() >= half:
                order = np.argsort(n["axial"][pre])
                r_half = float(np.interp(half, n["axial"][pre][order], rec["stress_ratio"][pre][order]))
                r_th = 1.0 + n["modulus"] * half / 100
                out.append(f"Pre-peak, at half ε1f ({half:.3g} %), the boundary ratio is {r_half:.3g}, "
                           f"{_pct(r_half, r_th)} the elastic line 8.42's {r_th:.3g}.")
    free = boundary_free(result.parameters, float(np.nanmax(n["axial"])))
    t = free.theory
    out.append(f"The same test without boundaries (the lattice in a periodic cell at constant lateral stress, "
               f"red line): peak {free.peak_stress_ratio:.4g} at {free.peak_axial_strain_pct:.3g} %, "
               f"{_pct(free.peak_stress_ratio, t['undeformed'])} 8.35's {t['undeformed']:.4g} and "
               f"{abs(100 * t['difference_from_corrected']):.2g} % from 8.35 at its deformed contact angle "
               f"{t['contact_angle_deg_cell']:.2f}° ({t['corrected']:.4g}); the horizontal contacts open "
               f"({free.failure['horizontal_contacts_before']} → {free.failure['horizontal_contacts_after_peak']}) "
               "at the peak" + (f" and {100 * free.failure['inclined_sliding_after_peak']:.0f} % of the inclined "
                                "ones slide" if t["friction"] > 0 else "") + ".")
    return " ".join(out)


DRAW = {"comparison": draw_comparison, "relaxation": draw_relaxation, "theory": draw_theory}
