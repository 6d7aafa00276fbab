"""Pictures of the periodic biaxial test (:mod:`balldem.experiments.periodic`): the
stress ratio and volumetric strain against axial strain (with 8.35 and its
finite-strain correction for the hexagonal lattice), coordination and fabric
anisotropy against strain, the final assembly with its force chains and the rose
diagram of the contact normals.  Matplotlib's object API on the Agg canvas."""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure


def curves_figure(result):
    """Stress ratio and volumetric strain (left), coordination and fabric anisotropy
    (right) against the axial strain from the isotropic point."""
    rec = result.record
    fig = Figure(figsize=(10, 4.2), dpi=100)
    FigureCanvasAgg(fig)
    ax, bx = fig.subplots(1, 2)
    e = rec["axial_strain_pct"]
    ax.plot(e, rec["stress_ratio"], color="k", label="σyy/σxx (cell stress)")
    th = result.theory
    if th:
        ax.axhline(th["undeformed"], color="tab:red", ls="--", lw=1, label=f"8.35: {th['undeformed']:.3f}")
        ax.axhline(th["corrected"], color="tab:blue", ls=":", lw=1,
                   label=f"8.35 at θ = {th['contact_angle_deg_cell']:.2f}°: {th['corrected']:.3f}")
    ax.set_xlabel("axial strain from the isotropic point (%)")
    ax.set_ylabel("stress ratio σyy/σxx")
    ax2 = ax.twinx()
    ax2.plot(e, rec["volumetric_strain_pct"], color="tab:green", lw=1)
    ax2.set_ylabel("volumetric strain (%, compression +)", color="tab:green")
    ax.legend(loc="lower right", fontsize=8)
    p = result.parameters
    ax.set_title(f"{p['packing']}, μ = {p['friction']}, σc = {p['cell_stress']:g}", fontsize=10)
    bx.plot(e, rec["coordination"], color="k", label="Z")
    bx.plot(e, rec["mechanical_coordination"], color="0.5", label="Z_m")
    bx.set_xlabel("axial strain from the isotropic point (%)")
    bx.set_ylabel("coordination")
    bx2 = bx.twinx()
    bx2.plot(e, rec["fabric_anisotropy"], color="tab:purple", lw=1)
    bx2.set_ylabel("fabric anisotropy a", color="tab:purple")
    bx.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    return fig


def save_pictures(result, out):
    """curves.png, and with the final model assembly.png (force chains) and rose.png."""
    out = Path(out)
    fig = curves_figure(result)
    fig.savefig(out / "curves.png")
    paths = [out / "curves.png"]
    m = result.model
    if m is not None:
        from balldem.plot.assembly import save_assembly_picture
        from balldem.plot.rose import rose_diagram

        save_assembly_picture(m, out / "assembly.png", numbers=False, force_chains=True,
                              title="end of the test: force chains")
        paths.append(out / "assembly.png")
        rose = rose_diagram(m, title="contact normals at the end")
        rose.savefig(out / "rose.png")
        paths.append(out / "rose.png")
    return paths
