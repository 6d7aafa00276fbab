"""Isotropic consolidation of a FORM packing under stress-controlled boundaries
(thesis 8.1: "consolidation was considered complete when no further changes
occurred in the packing dimensions and the stress ratio had returned to unity").

This is balldem's built-in example (``balldem demo``) until the biaxial test of
chapter 8 exists; the same functions are its first stage.
"""

from __future__ import annotations

import csv
import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from balldem.errors import InputError
from balldem.model.model import Model
from balldem import measure
from balldem.model.packing import boundary_discs, form_count  # noqa: F401  (boundary_discs: re-exported)


@dataclass
class ConsolidationParameters:
    """Thesis 8.1.2 data (dimensionless units): stiffness 1.5e6, cell stress 4000,
    damping 0.5 0.5 0 1.  Disc radius 1 and density 1 set the length and mass units;
    the time unit follows (critical step 2√(m/k) ≈ 2.9e-3)."""

    ncols: int = 15
    nrows: int = 21
    radius: float = 1.0
    density: float = 1.0
    stiffness: float = 1.5e6
    friction: float = 0.3
    cell_stress: float = 4000.0
    damping: tuple = (0.5, 0.5, 0, 1)
    fraction: float = 0.1
    tolerance: float = 1e-6
    check_every: int = 500
    max_cycles: int = 200_000
    threads: int = 1


def build(p: ConsolidationParameters) -> tuple[Model, np.ndarray]:
    n = form_count(p.ncols, p.nrows)
    width = 2 * p.radius * p.ncols + 8 * p.radius
    height = math.sqrt(3.0) * p.radius * (p.nrows - 1) + 10 * p.radius
    m = Model(width, height, threads=p.threads, max_discs=n)
    m.set_type(1, radius=p.radius, density=p.density, normal_stiffness=p.stiffness,
               shear_stiffness=p.stiffness, friction=p.friction)
    numbers = m.form_packing(p.ncols, p.nrows, 1, x0=4 * p.radius, y0=4 * p.radius)
    horizontal, vertical, _ = boundary_discs(m, numbers)
    m.constrain_horizontally(horizontal)
    m.constrain_vertically(vertical)
    m.set_boundary_stress(p.cell_stress, p.cell_stress)
    m.set_damping(*p.damping)
    m.fraction = p.fraction
    return m, numbers


HISTORY_COLUMNS = ("cycle", "time", "width", "height", "strain_x_pct", "strain_y_pct", "strain_vol_pct",
                   "sigma_x", "sigma_y", "stress_ratio", "contacts", "kinetic_energy")


def state_row(m, w0, h0):
    """A row of HISTORY_COLUMNS from :func:`balldem.measure.sample_row` (strain_y is
    its axial strain, strain_x its lateral strain)."""
    r = measure.sample_row(m, (w0, h0))
    return (r["cycle"], r["time"], r["width"], r["height"], r["lateral_strain_pct"], r["axial_strain_pct"],
            r["volumetric_strain_pct"], r["sigma_x"], r["sigma_y"], r["stress_ratio"], r["contacts"],
            r["kinetic_energy"])


def consolidate(m, p: ConsolidationParameters, on_check=None):
    """Cycle until, over ``check_every`` cycles, W and H change by less than
    ``tolerance`` (relative) and ``|σ_y/σ_x − 1|`` < ``tolerance``; returns True if
    converged within ``max_cycles``."""
    last = measure.packing_dimensions(m)
    while m.cycles < p.max_cycles:
        m.cycle(p.check_every)
        now = measure.packing_dimensions(m)
        s = measure.stress_tensor(m)
        if on_check:
            on_check(m)
        change = max(abs(now[0] - last[0]) / now[0], abs(now[1] - last[1]) / now[1])
        last = now
        if change < p.tolerance and abs(s[1, 1] / s[0, 0] - 1.0) < p.tolerance:
            return True
    return False


def run_demo(out_dir, p: ConsolidationParameters | None = None, log=print):
    """The built-in example: consolidate a FORM packing, write history.csv,
    summary.json and pictures (assembly before/after, history curves) to ``out_dir``."""
    from balldem.plot.assembly import save_assembly_picture
    from balldem.plot.curves import consolidation_figure

    p = p or ConsolidationParameters()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    m, numbers = build(p)
    log(f"FORM {p.ncols} x {p.nrows}: {m.n} discs; cell stress {p.cell_stress}; time step {m.timestep:.4g}")
    save_assembly_picture(m, out / "assembly_initial.png", title="FORM packing, cycle 0")
    w0, h0 = measure.packing_dimensions(m)
    rows = [state_row(m, w0, h0)]
    converged = consolidate(m, p, on_check=lambda mm: rows.append(state_row(mm, w0, h0)))
    elapsed = time.perf_counter() - t0
    with open(out / "history.csv", "w", newline="") as fh:
        wr = csv.writer(fh)
        wr.writerow(HISTORY_COLUMNS)
        wr.writerows(rows)
    save_assembly_picture(m, out / "assembly_consolidated.png", contact_forces=True,
                          title=f"consolidated under {p.cell_stress:g}, cycle {m.cycles}")
    consolidation_figure(np.array(rows), HISTORY_COLUMNS).savefig(out / "history.png")
    m.save(out / "consolidated.restart.npz")
    last = dict(zip(HISTORY_COLUMNS, rows[-1]))
    summary = {"parameters": asdict(p), "discs": m.n, "converged": converged, "cycles": m.cycles,
               "seconds": elapsed, "final": last}
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    log(f"{'converged' if converged else 'NOT converged'} after {m.cycles} cycles ({elapsed:.1f} s): "
        f"stress ratio {last['stress_ratio']:.6f}, strains x {last['strain_x_pct']:.4f} %, "
        f"y {last['strain_y_pct']:.4f} %, {last['contacts']} contacts")
    log(f"wrote {out}/: history.csv, history.png, assembly_initial.png, assembly_consolidated.png, "
        f"summary.json, consolidated.restart.npz")
    if not converged:
        raise InputError(f"consolidation did not converge within max_cycles = {p.max_cycles}")
    return summary
