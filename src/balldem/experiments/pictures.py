"""The pictures of a chapter-8 series (issue 5), drawn with matplotlib.

* :func:`test_pictures` draws the pictures of one test on the worker that ran it
  (:func:`balldem.experiments.series.run_test` calls it): curves, deformation
  pictures with the gaps at the original horizontal contacts, horizontal forces
  (fig 8.57), and on request an animation and a VTK series.  It uses
  :mod:`balldem.plot.biaxial`, :mod:`balldem.plot.animation` and :mod:`balldem.io.vtk`.
* :data:`DRAW` draws the figures that combine tests (comparisons of stress-ratio
  curves, relaxation, the theory beside a run, fig 8.5);
  :func:`balldem.experiments.report.write_report` calls them.

This module imports neither :mod:`~balldem.experiments.series` nor
:mod:`~balldem.experiments.report`: both import it (imports run one way, issue 8).
"""

from __future__ import annotations

from pathlib import Path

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


def draw_theory(spec, data):
    from balldem.theory.figures_appendix import figure_8_5

    tid = spec.tests[0]
    rec = data.record(tid)
    p = data.result(tid).parameters
    step = max(1, len(rec) // 400)
    r = rec[::step]
    fig = figure_8_5(simulated=(r["axial_strain_pct"] / 100, r["stress_ratio"], r["volumetric_strain_pct"] / 100),
                     kn=p["stiffness"], ks=p.get("shear_stiffness") or p["stiffness"], cell_stress=p["cell_stress"],
                     mu=p["friction"], strain_max=max(0.01, float(rec["axial_strain_pct"][-1]) / 100))
    return fig


DRAW = {"comparison": draw_comparison, "relaxation": draw_relaxation, "theory": draw_theory}
