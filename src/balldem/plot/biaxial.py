"""Pictures of a biaxial test (thesis chapter 8): the stress ratio, volumetric
strain and contact numbers against strain (figs 8.5, 8.47, 8.48) and the
deformation pictures (figs 8.10–8.45, 8.49–8.54, 8.57) — discs with their
numbers, the platens, the gaps at the original horizontal contacts highlighted
(the thesis reads its shear bands from those gaps, 8.2, 8.4) and optionally the
contact forces as lines of width proportional to the normal force (fig 8.57).

Matplotlib's object API with the Agg canvas (no pyplot, no display); every
function returns a :class:`matplotlib.figure.Figure`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import LineCollection, PatchCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from balldem.errors import InputError
from balldem.measure import shear_bands as sb
from balldem.model.validate import real

GAP_COLOUR = "tab:red"
FORCE_COLOUR = "tab:blue"
HORIZONTAL_FORCE_COLOUR = "darkgreen"
PLATEN_COLOUR = "black"


def _new_figure(figsize, dpi):
    fig = Figure(figsize=figsize, dpi=dpi)
    FigureCanvasAgg(fig)
    return fig


# ---------------------------------------------------------------------- curves
def strain_curves_figure(result, report=None, *, gap_threshold=sb.DEFAULT_GAP_THRESHOLD, title=None,
                         figsize=(7.5, 8.0), dpi=100):
    """Stress ratio σ_y/σ_x, volumetric strain and contact numbers on one axial
    strain axis (thesis figs 8.5, 8.47, 8.48; cycles on the top axis as in 8.47).

    Marked on every panel: the first gap at an original horizontal contact
    (initiation), the first platen-to-platen band of gaps and the peak stress
    ratio (thesis 8.3.1 claims the last two coincide).  The bottom panel shows
    the contacts carrying force and, on the right axis, the open original
    horizontal contacts.  ``report``: a :class:`ShearBandReport` (computed with
    ``gap_threshold`` if not given)."""
    record, *_ = sb.check_result(result)
    if report is None:
        report = sb.shear_band_report(result, gap_threshold)
    elif not isinstance(report, sb.ShearBandReport):
        raise InputError(f"report must be a ShearBandReport, got {report!r}")
    hist = sb.opening_history(result, report.gap_threshold, same_row=report.same_row_links)
    e = np.asarray(record["axial_strain_pct"], float)
    fig = _new_figure(figsize, dpi)
    ax1, ax2, ax3 = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [2.2, 1, 1.2]})
    ax1.plot(e, record["stress_ratio"], color="C0", lw=1.5)
    ax1.set_ylabel("stress ratio σy/σx")
    ax1.plot([report.peak_strain_pct], [report.peak_stress_ratio], "o", color="C0", ms=5)
    ax2.plot(e, record["volumetric_strain_pct"], color="C2", lw=1.3)
    ax2.axhline(0.0, color="0.7", lw=0.6)
    ax2.set_ylabel("volumetric strain %\n(compression +)")
    if "contacts" in record.dtype.names:
        ax3.plot(e, record["contacts"], color="C4", lw=1.3, label="contacts carrying force")
    ax3.set_ylabel("contacts", color="C4")
    ax3b = ax3.twinx()
    ax3b.step(e, hist["n_open"], where="post", color=GAP_COLOUR, lw=1.2, label="open horizontal contacts")
    ax3b.set_ylabel(f"open of {report.n_horizontal}\nhorizontal contacts", color=GAP_COLOUR)
    ax3.set_xlabel("axial strain % (compression +)")
    marks = [(report.initiation_strain_pct, "first gap", "tab:orange", "--"),
             (report.path_strain_pct, "platen-to-platen band", GAP_COLOUR, "-"),
             (report.peak_strain_pct, "peak stress ratio", "black", ":")]
    for ax in (ax1, ax2, ax3):
        for s, label, colour, ls in marks:
            if s is not None:
                ax.axvline(s, color=colour, ls=ls, lw=1.0, label=label if ax is ax1 else None)
        ax.grid(True, color="0.9", lw=0.5)
    ax1.legend(loc="lower right", fontsize=8)
    h1, l1 = ax3.get_legend_handles_labels()
    h2, l2 = ax3b.get_legend_handles_labels()
    ax3.legend(h1 + h2, l1 + l2, loc="center right", fontsize=8)
    cycles = np.asarray(record["cycle"], float)
    if e.size > 1 and np.all(np.diff(e) > 0) and np.all(np.diff(cycles) > 0):
        top = ax1.secondary_xaxis("top", functions=(lambda s: np.interp(s, e, cycles),
                                                    lambda c: np.interp(c, cycles, e)))
        top.set_xlabel("calculation cycles")
    if title is None:
        title = "Biaxial test: " + _describe(result)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def _describe(result):
    p = getattr(result, "parameters", {}) or {}
    n = len(np.asarray(result.radius))
    bits = [f"{n} discs"]
    for key, label in (("friction", "μ"), ("disc_friction", "μ"), ("platen_friction", "platen μ"),
                       ("cell_stress", "σ_cell")):
        if key in p:
            bits.append(f"{label} = {p[key]:g}")
    return ", ".join(bits)


# ---------------------------------------------------------------------- deformation
def snapshot_at(result, strain_pct=None, index=None):
    """The snapshot of ``result`` nearest ``strain_pct`` (or number ``index``):
    the thesis draws its deformation pictures at chosen strains (figs 8.10–8.45)."""
    snaps = list(getattr(result, "snapshots", []) or [])
    if not snaps:
        raise InputError("result.snapshots is empty: the test recorded no positions to draw")
    if index is not None:
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)) or not -len(snaps) <= index < len(snaps):
            raise InputError(f"index must be an integer from 0 to {len(snaps) - 1}, got {index!r}")
        return snaps[int(index)]
    if strain_pct is None:
        return snaps[-1]
    s = real("strain_pct", strain_pct)
    return snaps[int(np.argmin([abs(sn.axial_strain_pct - s) for sn in snaps]))]


def _check_snapshot(snapshot, n):
    for attr in ("x", "y", "rotation"):
        a = np.asarray(getattr(snapshot, attr, None), float)
        if a.shape != (n,):
            raise InputError(f"snapshot.{attr} must have shape ({n},) like result.radius, got {a.shape}")
    pairs = np.asarray(snapshot.contact_pairs)
    fn = np.asarray(snapshot.contact_fn, float)
    if pairs.size == 0:
        pairs = pairs.reshape(0, 2)
    if pairs.ndim != 2 or pairs.shape[1] != 2 or fn.shape != (pairs.shape[0],):
        raise InputError(f"snapshot.contact_pairs must be (C, 2) with contact_fn (C,), got {pairs.shape} "
                         f"and {fn.shape}")
    if pairs.size and (pairs.min() < 1 or pairs.max() > n):
        raise InputError(f"snapshot.contact_pairs names disc {int(pairs.max())}, discs are numbered 1 to {n}")
    if len(tuple(snapshot.platen_y)) != 2:
        raise InputError(f"snapshot.platen_y must be (bottom, top), got {snapshot.platen_y!r}")
    return pairs.astype(np.int64), fn


def snapshot_gaps(result, snapshot):
    """(H,) gaps of the original horizontal contacts in ``snapshot`` (centre
    distance − r₁ − r₂ from its positions; thesis 8.2)."""
    _, pairs, _, _, radius, _, _ = sb.check_result(result)
    x, y = np.asarray(snapshot.x, float), np.asarray(snapshot.y, float)
    i, j = pairs[:, 0] - 1, pairs[:, 1] - 1
    return np.hypot(x[j] - x[i], y[j] - y[i]) - radius[i] - radius[j]


def deformation_figure(result, snapshot=None, *, strain_pct=None, gap_threshold=sb.DEFAULT_GAP_THRESHOLD,
                       numbers=True, gaps=True, contact_forces=False, horizontal_forces=False,
                       force_tolerance=sb.DEFAULT_FORCE_TOLERANCE, window=None, title=None, ax=None,
                       figsize=None, dpi=100):
    """A deformation picture as the thesis draws it (figs 8.10–8.45, 8.57).

    snapshot: a :class:`Snapshot` of ``result`` (default: the one nearest
    ``strain_pct``, or the last).  Drawn: each disc as a circle with its radius
    vector at its rotation and its number inside; the platens as thick lines at
    their centre lines; with ``gaps``, every original horizontal contact whose gap
    exceeds ``gap_threshold`` × radius as a red bar between the two centres (the
    shear bands, 8.2); with ``contact_forces``, all contacts carrying force as
    blue lines of width ∝ normal force; with ``horizontal_forces`` (fig 8.57),
    the original horizontal contacts still carrying more than ``force_tolerance``
    × their mean force at the start of shearing as green lines of width ∝ force.
    window: (xl, xu, yl, yu); default the packing and platens with a margin.
    figsize: default 7 inches wide and as high as the window's shape needs."""
    record, pairs, _, fn_hist, radius, _, _ = sb.check_result(result)
    thr = real("gap_threshold", gap_threshold, nonnegative=True)
    tol = real("force_tolerance", force_tolerance, nonnegative=True)
    if snapshot is None:
        snapshot = snapshot_at(result, strain_pct)
    n = radius.shape[0]
    cpairs, cfn = _check_snapshot(snapshot, n)
    x, y, rot = (np.asarray(snapshot.x, float), np.asarray(snapshot.y, float),
                 np.asarray(snapshot.rotation, float))
    yb, yt = (float(v) for v in snapshot.platen_y)
    rmax = float(radius.max())
    xl0, xu0 = float((x - radius).min()) - rmax, float((x + radius).max()) + rmax
    if window is None:
        pad = 1.5 * rmax
        window = (xl0 - pad, xu0 + pad, min(yb, float((y - radius).min())) - pad,
                  max(yt, float((y + radius).max())) + pad)
    xl, xu, yl, yu = (real(f"window[{k}]", v) for k, v in enumerate(window))
    if not (xu > xl and yu > yl):
        raise InputError(f"window must be (xl, xu, yl, yu) with xu > xl and yu > yl, got {window!r}")
    if ax is None:
        if figsize is None:
            figsize = (7.0, float(np.clip(6.0 * (yu - yl) / (xu - xl) + 1.2, 3.0, 11.0)))
        fig = _new_figure(figsize, dpi)
        ax = fig.add_subplot(1, 1, 1)
        fig.subplots_adjust(left=0.09, right=0.97, bottom=0.07, top=0.9)
    else:
        fig = ax.figure
    ax.set_xlim(xl, xu)
    ax.set_ylim(yl, yu)
    ax.set_aspect("equal")
    ax.set_xlabel("x [length]")
    ax.set_ylabel("y [length]")
    handles = []

    circles = [Circle((float(a), float(b)), float(r)) for a, b, r in zip(x, y, radius)]
    ax.add_collection(PatchCollection(circles, facecolor="none", edgecolor="black", linewidth=0.8, zorder=2,
                                     label="discs"))
    ends = np.stack([x + radius * np.cos(rot), y + radius * np.sin(rot)], 1)
    ax.add_collection(LineCollection(np.stack([np.stack([x, y], 1), ends], 1), colors="0.6", linewidths=0.5,
                                     zorder=2, label="rotation"))
    if numbers:
        bbox = ax.get_position()
        inches_per_unit = bbox.width * fig.get_figwidth() / (xu - xl)
        size = float(np.clip(0.8 * float(radius.min()) * inches_per_unit * 72.0, 2.0, 12.0))
        inside = np.flatnonzero((x >= xl) & (x <= xu) & (y >= yl) & (y <= yu))
        for k in inside:
            ax.text(float(x[k]), float(y[k]), str(k + 1), ha="center", va="center", fontsize=size, zorder=3,
                    clip_on=True)

    ax.add_collection(LineCollection([[(xl0, yb), (xu0, yb)], [(xl0, yt), (xu0, yt)]], colors=PLATEN_COLOUR,
                                     linewidths=3.0, zorder=4, label="platens"))
    names = tuple(getattr(result, "platen_names", ("BOT", "TOP")))
    for yy, name, va in ((yb, names[0], "top"), (yt, names[-1], "bottom")):
        ax.text(xu0, yy, " " + str(name), fontsize=7, ha="left", va=va, clip_on=True, zorder=4)

    def segments(p, half=None):
        """Centre-to-centre segments, or with ``half`` the part within ``half`` of
        the contact point (so that the disc numbers stay readable)."""
        i, j = p[:, 0] - 1, p[:, 1] - 1
        a, b = np.stack([x[i], y[i]], 1), np.stack([x[j], y[j]], 1)
        if half is not None:
            d = b - a
            u = d / np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)[:, None]
            c = a + u * radius[i][:, None] + 0.5 * (d - u * (radius[i] + radius[j])[:, None])
            a, b = c - half * u, c + half * u
        return np.stack([a, b], 1)

    n_open = 0
    if pairs.shape[0]:
        g = snapshot_gaps(result, snapshot)
        rp = 0.5 * (radius[pairs[:, 0] - 1] + radius[pairs[:, 1] - 1])
        is_open = g > thr * rp
        n_open = int(is_open.sum())
        if gaps and n_open:
            ax.add_collection(LineCollection(segments(pairs[is_open], 0.45 * rmax), colors=GAP_COLOUR, linewidths=3.5,
                                             zorder=5, capstyle="round", label="gaps"))
            handles.append(Line2D([], [], color=GAP_COLOUR, lw=3,
                                  label=f"gap at original horizontal contact ({n_open})"))
    if contact_forces and cpairs.shape[0]:
        f = np.abs(cfn)
        fmax = float(f.max()) or 1.0
        ax.add_collection(LineCollection(segments(cpairs), colors=FORCE_COLOUR, alpha=0.8,
                                         linewidths=0.2 + 3.0 * f / fmax, zorder=1,
                                         label="contact_forces"))
        handles.append(Line2D([], [], color=FORCE_COLOUR, lw=2, label=f"contact force (max {fmax:.4g})"))
    if horizontal_forces and pairs.shape[0]:
        lookup = {}
        for (a, b), v in zip(cpairs.tolist(), np.abs(cfn).tolist()):
            lookup[(a, b)] = lookup[(b, a)] = v
        f = np.array([lookup.get((int(a), int(b)), 0.0) for a, b in pairs])
        ref = float(np.mean(np.abs(fn_hist[0])))
        loaded = f > tol * ref
        if loaded.any():
            fmax = float(f[loaded].max())
            ax.add_collection(LineCollection(segments(pairs[loaded], 0.45 * rmax), colors=HORIZONTAL_FORCE_COLOUR,
                                             linewidths=0.5 + 3.0 * f[loaded] / fmax, zorder=5,
                                             label="horizontal_forces"))
        handles.append(Line2D([], [], color=HORIZONTAL_FORCE_COLOUR, lw=2,
                              label=f"horizontal contact force ({int(loaded.sum())} of {pairs.shape[0]})"))
    if handles:
        ax.legend(handles=handles, loc="upper left", fontsize=7, framealpha=0.8)
    if title is None:
        title = (f"{_describe(result)}: {snapshot.axial_strain_pct:.2f} % strain, cycle {snapshot.cycle}\n"
                 f"{n_open} of {pairs.shape[0]} original horizontal contacts open")
    ax.set_title(title, fontsize=10)
    return fig


def save_biaxial_pictures(result, out_dir, *, strains=None, gap_threshold=sb.DEFAULT_GAP_THRESHOLD,
                          contact_forces=False, format="png", prefix=""):
    """Write the strain curves (``<prefix>curves.<format>``) and one deformation
    picture per snapshot, or per snapshot nearest each of ``strains``
    (``<prefix>deformation_<strain>pct.<format>``) into ``out_dir``.  Returns the
    paths written (thesis figs 8.47/8.48 and 8.34–8.45)."""
    if format not in ("png", "pdf", "svg"):
        raise InputError(f"format must be one of png, pdf, svg, got {format!r}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    report = sb.shear_band_report(result, gap_threshold)
    paths = []
    fig = strain_curves_figure(result, report)
    paths.append(out / f"{prefix}curves.{format}")
    fig.savefig(paths[-1], format=format)
    if strains is None:
        snaps = list(result.snapshots)
    else:
        snaps = [snapshot_at(result, s) for s in strains]
    seen = set()
    for sn in snaps:
        if id(sn) in seen:
            continue
        seen.add(id(sn))
        fig = deformation_figure(result, sn, gap_threshold=gap_threshold, contact_forces=contact_forces)
        paths.append(out / f"{prefix}deformation_{sn.axial_strain_pct:06.3f}pct_c{sn.cycle}.{format}")
        fig.savefig(paths[-1], format=format)
    return paths
