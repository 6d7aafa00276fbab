"""Figures A.1 (rigid disc arrays, appendix A) and 8.5 (elastic hexagonal packing, § 8.1.2).

Each function returns a :class:`matplotlib.figure.Figure` (no pyplot, no global state),
titled "Fig <number> — <caption>" with the caption of the thesis' list of figures.
Strains are plotted in per cent, as in the thesis; compression positive.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from balldem.theory import hexagonal_discs as hx
from balldem.theory import rigid_discs as rd

CAPTION_A_1 = (
    "Plot of yield stress against deformation showing the points corresponding to various "
    "intermediate packing types"
)
CAPTION_8_5 = (
    "Plots of stress ratio and volumetric strain against longitudinal strain, comparing the "
    "theoretical results with those obtained from the simulation, for a frictionless packing"
)

# Standard data of chapter 8 (dimensionless units): disc stiffness, cell stress.
STIFFNESS = 1.5e6
CELL_STRESS = 4000.0

# Intermediate packings marked on fig A.1, by 2-D packing factor D' = l²/n².
_MARKED = ((3.0, "hexagonal"), (2.0, None), (1.0, "square"), (0.5, None), (1.0 / 3.0, "hexagonal, turned 90°"))


def _title(fig: Figure, number: str, caption: str) -> None:
    fig.suptitle(f"Fig {number} — {caption}", fontsize=9, wrap=True)


def figure_A_1(mu=(0.0, 0.3), num: int = 241) -> Figure:
    """Yield stress ratio σ1/σ2 of the rigid array against axial deformation (A.7, fig A.1).

    The array deforms by the slip mechanism of A.3 from the close packing ``l = √3/2``
    to ``l = 1/2``; the axial strain is ``1 − l/l0`` (:func:`rigid_discs.deformation`).
    Points mark the packings with ``D' = l²/n²`` = 3, 2, 1, 1/2, 1/3.
    """
    mu = np.atleast_1d(np.asarray(mu, dtype=float))
    l, axial, _, ratio = rd.yield_curve(mu, num=num)
    fig = Figure(figsize=(7.0, 5.0), layout="constrained")
    ax = fig.add_subplot()
    marks_l = np.array([np.sqrt(d / (1.0 + d)) for d, _ in _MARKED])
    marks_eps, _ = rd.deformation(marks_l)
    for m, r in zip(mu, ratio):
        (line,) = ax.plot(100 * axial, r, label=f"μ = {m:g}")
        ax.plot(100 * marks_eps, rd.yield_stress_ratio(marks_l, m), "o", color=line.get_color(), ms=4)
    top = float(np.nanmax(ratio[np.isfinite(ratio)])) if np.any(np.isfinite(ratio)) else 3.0
    for e in marks_eps:
        ax.axvline(100 * e, color="0.85", lw=0.8, zorder=0)
    marks = ax.secondary_xaxis("top")
    marks.set_xticks(100 * marks_eps, [f"D' = {d:.3g}" if name is None else f"D' = {d:.3g}\n{name}" for d, name in _MARKED])
    marks.tick_params(labelsize=7)
    ax.axhline(1.0, color="0.6", lw=0.8, ls=":")
    ax.set_xlabel("axial strain ε1 from the close packing, 1 − l/l0 (%)")
    ax.set_ylabel("yield stress ratio σ1/σ2 (A.7)")
    ax.set_ylim(0.0, 1.05 * top)
    ax.set_xlim(0.0, 100 * axial[-1])
    ax.legend(loc="center right", fontsize=8)
    _title(fig, "A.1", CAPTION_A_1)
    return fig


def _simulated_curves(simulated):
    """``(axial, {label: ratio}, volumetric, volumetric label)`` from the two forms of ``simulated``."""
    if isinstance(simulated, Mapping):
        eps = np.asarray(simulated["axial_strain"], dtype=float)
        ratios = {str(k): np.asarray(v, dtype=float) for k, v in simulated.get("ratios", {}).items()}
        vol = simulated.get("volumetric_strain")
        vol = None if vol is None else np.asarray(vol, dtype=float)
        return eps, ratios, vol, str(simulated.get("volumetric_label", "simulation"))
    s_eps, s_ratio, s_vol = (np.asarray(a, dtype=float) for a in simulated)
    return s_eps, {"simulation": s_ratio}, s_vol, "simulation"


# DEM curves: colour and style by position (boundary, contacts, interior, ...)
_STYLES = (dict(color="C0", lw=1.3), dict(color="C1", lw=1.1, ls="--"), dict(color="C2", lw=1.3),
           dict(color="C4", lw=1.0, ls="-."), dict(color="C5", lw=1.0, ls=":"))


def figure_8_5(
    simulated=None,
    kn: float = STIFFNESS,
    ks: float = STIFFNESS,
    cell_stress: float = CELL_STRESS,
    mu: float = 0.0,
    strain_max: float = 0.05,
    diameter: float = 1.0,
    *,
    corrected_peak=None,
    title: str | None = None,
    others=(),
) -> Figure:
    """Theoretical stress ratio and volumetric strain against axial strain (fig 8.5).

    Elastic to the peak (8.35, 8.38, 8.41, 8.42), then the rigid-plastic solution of
    appendix A (A.7); :func:`hexagonal_discs.theoretical_curve`.  Defaults: the
    frictionless packing with the standard data of chapter 8 (stiffness 1.5e6, cell
    stress 4000).  The peak ratio 8.35 is drawn as a dotted line.

    ``simulated``: the simulation beside the theory, either ``(axial_strain,
    stress_ratio, volumetric_strain)`` arrays (fractions; drawn as points), or a
    mapping with ``"axial_strain"`` (fractions, from the isotropic point where the
    theory starts), ``"ratios"`` ({legend label: stress-ratio array}, drawn as lines
    in order: boundary, contacts, interior, ...), ``"volumetric_strain"``
    (fractions, optional) and ``"volumetric_label"``.  ``corrected_peak``:
    ``(axial_strain, ratio)`` (fraction, ratio) of the finite-strain-corrected peak
    (:func:`hexagonal_discs.peak_stress_ratio_deformed` at the simulation's peak
    strains), drawn as a marker.  ``title``: the text over the ratio panel (default:
    the parameters).  ``others``: further runs on their own strain axes, each a mapping
    with ``"label"``, ``"axial_strain"``, ``"stress_ratio"`` and optionally
    ``"volumetric_strain"`` (fractions from the isotropic point), e.g. the same test in
    a periodic cell, without boundaries (:mod:`balldem.experiments.periodic`).
    """
    curve = hx.theoretical_curve(kn, ks, cell_stress, diameter, mu, strain_max)
    fig = Figure(figsize=(10.0, 7.5), layout="constrained")
    ax_r, ax_v = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    eps = 100 * curve.axial_strain
    r_peak = float(np.asarray(curve.peak_stress_ratio))
    ax_r.plot(eps, curve.stress_ratio, color="k", lw=1.6, label="theory: elastic (8.42),\nthen appendix A (A.7)")
    ax_v.plot(eps, 100 * curve.volumetric_strain, color="k", lw=1.6, label="theory: (8.41),\nthen appendix A")
    if np.isfinite(r_peak):
        ax_r.axhline(r_peak, color="k", lw=0.8, ls=":", label=f"peak (8.35) = {r_peak:.3g}")
    peak = 100 * float(np.asarray(curve.peak_axial_strain))
    if np.isfinite(peak) and peak <= eps[-1]:
        ax_r.plot([peak], [r_peak], "o", color="k", ms=5, zorder=5)
        right = peak > 0.6 * eps[-1]  # near the right edge: the text to the left of the point
        ax_r.annotate(f"theory peak {r_peak:.3g} at ε1f (8.38) = {peak:.3g} %", (peak, r_peak),
                      xytext=(-6 if right else 6, 5), textcoords="offset points", fontsize=7, va="bottom",
                      ha="right" if right else "left")
    top = r_peak if np.isfinite(r_peak) else 1.0
    if simulated is not None:
        s_eps, ratios, s_vol, v_label = _simulated_curves(simulated)
        points = not isinstance(simulated, Mapping)
        for k, (label, values) in enumerate(ratios.items()):
            style = dict(ls="none", marker=".", ms=3) if points else _STYLES[k % len(_STYLES)]
            ax_r.plot(100 * s_eps, values, label=label, **style)
            finite = values[np.isfinite(values)]
            if finite.size:
                top = max(top, float(finite.max()))
        if s_vol is not None:
            style = dict(ls="none", marker=".", ms=3) if points else dict(color="C0", lw=1.3)
            ax_v.plot(100 * s_eps, 100 * s_vol, label=v_label, **style)
    for other in others:
        o_eps = 100 * np.asarray(other["axial_strain"], float)
        o_ratio = np.asarray(other["stress_ratio"], float)
        ax_r.plot(o_eps, o_ratio, color="C3", lw=1.4, label=other["label"])
        if np.isfinite(o_ratio).any():
            top = max(top, float(np.nanmax(o_ratio)))
        if other.get("volumetric_strain") is not None:
            ax_v.plot(o_eps, 100 * np.asarray(other["volumetric_strain"], float), color="C3", lw=1.2,
                      label=other["label"].split("\n")[0])
    if corrected_peak is not None:
        c_eps, c_ratio = (float(v) for v in corrected_peak)
        if np.isfinite(c_ratio):
            ax_r.plot([100 * c_eps], [c_ratio], marker="*", color="C3", ms=11, ls="none", zorder=6,
                      label=f"8.35 at the deformed contact angle\n(DEM strains at its peak) = {c_ratio:.3g}")
            top = max(top, c_ratio)
    ax_r.set_ylabel("stress ratio σ1/σ2 (σy/σx)")
    ax_v.set_ylabel("volumetric strain εv (%, compression +)")
    ax_v.set_xlabel("axial strain ε1 (%, compression +) from the end of isotropic consolidation")
    ax_v.axhline(0.0, color="0.6", lw=0.8, ls=":")
    ax_r.set_ylim(0.0, 1.15 * top)
    ax_v.set_xlim(0.0, eps[-1])
    for ax in (ax_r, ax_v):
        ax.grid(True, color="0.9", lw=0.5)
    ax_r.set_title(title or f"K = {kn:g} (ks = {ks:g}), σ2 = {cell_stress:g}, μ = {mu:g}", fontsize=8)
    # outside, on the right: the curves fill different parts of the panel for different runs
    ax_r.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    ax_v.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)
    _title(fig, "8.5", CAPTION_8_5)
    return fig
