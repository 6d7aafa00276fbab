"""Energy balance of a run (thesis: BALL's CHECK gives kinetic energy and momentum).

Since :func:`start_energy_tracking`, with E_k kinetic energy (half-step
velocities), E_s strain energy stored in the contact springs (Σ F_n²/2k_n + F_s²/2k_s,
plus Σ M_r²/2k_r of the rolling springs when rolling resistance is on):

    work in  = wall work + applied-force work (incl. stress boundaries) + gravity work + cell work
    work out = ΔE_k + ΔE_s + friction + contact damping + global damping + rolling dissipation

The cell work is that of a periodic cell on the discs, −A σ:L Δt per step
(:mod:`balldem.kernels.cell2d`).  Friction dissipation is F_max × slip per sliding step, rolling dissipation likewise
M_max × plastic rolling rotation (docs/engine.md, "Rolling resistance"); damping
dissipation the dashpot power integrated over time.  With central differences the balance closes
to O(Δt); ``residual`` = work in − work out, and ``relative_residual`` divides it
by the largest term.
"""

from __future__ import annotations

from balldem.kernels import layout as L
from balldem.kernels.measure2d import rolling_energy as _rolling_energy
from balldem.kernels.measure2d import strain_energy as _strain_energy
from balldem.measure.motion import kinetic_energy


def strain_energy(model):
    """Energy stored in the contact springs, Σ F_n²/(2k_n) + F_s²/(2k_s), and in the
    rolling springs, Σ M_r²/(2k_r) (zero with rolling resistance off)."""
    model.ensure_lists()
    s = model.state
    KN, KS, _, _ = model.types.pair_tables()
    p, w = s.contacts.pairs(), s.contacts.wall_contacts()
    wtype = model.wall_type_index()
    e = float(_strain_energy(s.discs.n, s.discs.type_index, p.start, p.pj, p.fs, p.fn, w.disc, w.wall,
                             wtype, w.fs, w.fn, KN, KS))
    if p.mr.shape[0] or w.mr.shape[0]:
        KR, _, _ = model.types.rolling_tables()
        e += float(_rolling_energy(s.discs.n, s.discs.D, s.discs.type_index, p.start, p.pj, p.mr, w.disc,
                                   w.wall, wtype, w.mr, KR, KS))
    return e


def start_energy_tracking(model):
    """Zero the model's energy accumulators, switch tracking on (it costs a little
    per cycle) and record the current stored energy as the baseline."""
    model.prepare()
    model.energy_accumulators[:] = 0.0
    model.track_energy = True
    model.energy_baseline = kinetic_energy(model) + strain_energy(model)


def energy_balance(model):
    """The terms of the balance since :func:`start_energy_tracking` (a dict)."""
    acc = model.energy_accumulators.sum(axis=0)
    kinetic = kinetic_energy(model)
    strain = strain_energy(model)
    out = {
        "kinetic": kinetic,
        "strain": strain,
        "friction": float(acc[L.E_FRICTION]),
        "contact_damping": float(acc[L.E_CONTACT_DAMPING]),
        "global_damping": float(acc[L.E_GLOBAL_DAMPING]),
        "wall_work": float(acc[L.E_WALL_WORK]),
        "applied_work": float(acc[L.E_APPLIED_WORK]),
        "gravity_work": float(acc[L.E_GRAVITY_WORK]),
        "rolling": float(acc[L.E_ROLLING]),
        "cell_work": float(acc[L.E_CELL_WORK]),
        "initial_stored": model.energy_baseline,
    }
    work_in = out["wall_work"] + out["applied_work"] + out["gravity_work"] + out["cell_work"]
    work_out = (kinetic + strain - model.energy_baseline + out["friction"] + out["contact_damping"]
                + out["global_damping"] + out["rolling"])
    out["work_in"] = work_in
    out["work_out"] = work_out
    out["residual"] = work_in - work_out
    scale = max(abs(v) for v in (work_in, kinetic, strain, out["friction"], out["contact_damping"],
                                 out["global_damping"], out["rolling"], model.energy_baseline, 1e-300))
    out["relative_residual"] = out["residual"] / scale
    return out
