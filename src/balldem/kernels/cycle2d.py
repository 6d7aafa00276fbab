"""The calculation cycle (thesis 6.3.2; Cundall & Strack 1979), compiled.

One cycle, at time t with positions x(t) and velocities v(t − Δt/2), is this fixed
sequence (the neighbour update happens between calls, in Python, when step 5 asks
for it; the Python writers run between calls too, see :mod:`balldem.model.cycle`):

1. boundary controllers: the servo walls set their velocities from the forces on
   them in the last cycle (:func:`balldem.kernels.servo2d.servo_update`; before the
   walls' force sums are zeroed, so the velocity holds through the whole cycle:
   contact law, wall work, wall motion); then the stress-controlled boundary forces
   from the current packing dimensions (thesis 7.3.2, 7.3.3; see
   :func:`boundary_forces`).  These depend on positions only, so they could as well
   follow step 2; they come first because the order of summation into the force
   buffers is part of bit-identity;
2. contact forces of all listed disc pairs (parallel over chunks of discs, each
   thread scattering into its own force buffer) and of disc–wall contacts; then,
   only when a pair of types has rolling friction, the rolling moments of the same
   contacts (:func:`balldem.kernels.contact2d.rolling_pairs_range`; docs/engine.md,
   "Rolling resistance");
3. motion: central differences with Rayleigh mass-proportional (global) damping α
   (Cundall & Strack 1979, eqs 9–10),
   v(t+Δt/2) = [v(t−Δt/2)(1 − αΔt/2) + (F/m + g)Δt] / (1 + αΔt/2),
   x(t+Δt) = x(t) + v(t+Δt/2)Δt, the same for spin with the moment of inertia;
   optionally the local non-viscous damping of PFC/YADE, ``F ← F − α_l |F| sign(v)``
   per component (Cundall 1987); :mod:`balldem.kernels.motion2d`;
4. walls move with their velocities (prescribed, or the servo's of step 1);
5. the compiled history writer, when one is attached, records the cycle;
6. the neighbour list is declared stale when a disc has moved more than half the
   skin since the last build, or a disc plus a wall more than the skin; a disc
   that moved more than the whole skin (so that contacts may have been missed)
   stops the run as unstable, and so does a disc whose centre left the working
   space in this cycle (tested in the motion loop, step 3, with the finiteness test).

The driver runs up to ``ncycles`` cycles and returns early when the list is
stale or the run went unstable, so Python rebuilds and calls again; nothing is
allocated per cycle.
"""

import numpy as np
from numba import njit, prange

from balldem.kernels.boundary2d import boundary_forces
from balldem.kernels.cell2d import (
    C_KXX, C_KYY, CONTROL_EVERY, STIFFNESS_EVERY, STRESS, advance_cell, affine_since_build, cell_control, cell_pairs_range,
    S_WORK, S_XX, S_XY, S_YX, S_YY, refresh_total_velocities, split_image_pairs,
    write_fluctuations,
)
from balldem.kernels.contact2d import disc_pairs_range, disc_walls, rolling_pairs_range, rolling_walls
from balldem.kernels.history2d import history_row
from balldem.kernels.motion2d import box_motion, cell_motion
from balldem.kernels.servo2d import servo_update
from balldem.kernels.layout import (
    BOUNDARY_COLLAPSED,
    E_APPLIED_WORK,
    E_CELL_WORK,
    E_GLOBAL_DAMPING,
    E_GRAVITY_WORK,
    NEEDS_REBUILD,
    NOT_FINITE,
    OK,
    OUTSIDE,
    OVERLAP_TOO_LARGE,
    TOO_FAST,
    VX,
    VX_TOTAL,
    VY,
    VY_TOTAL,
    W_ANGLE,
    W_ANGLE_REF,
    W_FX,
    W_FY,
    W_H1,
    W_H2,
    W_MOMENT,
    W_SPIN,
    W_VX,
    W_VY,
    W_XC,
    W_XC_REF,
    W_YC,
    W_YC_REF,
)


@njit(cache=True)
def run_cycles(ncycles, discs, pairs, wall_contacts, walls, materials, boundary, servo, cell, motion, work, hist):
    """Run up to ``ncycles`` cycles.  Returns (cycles done, status).

    The arguments are bundles (NamedTuples) owned by the model's components:
    ``discs`` (:class:`balldem.model.discs.DiscKernel`), ``pairs`` and
    ``wall_contacts`` (:mod:`balldem.model.contacts`), ``walls`` (wall data and type
    indices), ``materials`` (the pair tables kn, ks, μ, cohesion, k_r, μ_r and the
    rolling flag), ``boundary`` (the
    stress-boundary controller, :class:`balldem.model.boundary.StressBoundaryKernel`),
    ``servo`` (the servo-wall controller, :class:`balldem.model.servo.ServoKernel`),
    ``cell`` (the periodic cell and its mixed controller,
    :class:`balldem.model.cell.CellKernel`; inactive outside a periodic model),
    ``motion`` (Δt, damping, gravity, skin, overlap limit, energy tracking) and
    ``work`` (per-thread force buffers, energy accumulators, ``info``).

    ``hist``: a :class:`balldem.model.history.HistoryKernel`; with rows, row k of
    ``hist.rows`` receives the history of cycle k of this call
    (:mod:`balldem.kernels.history2d`), ``hist.weight`` the per-slot weights of its
    weighted contact sums.

    ``work.info``: [0] index of the offending disc/pair for an instability status,
    [1], [2] the packing width and height of the last boundary update.
    ``work.guard``: [0] receives the work the walls did on the discs, every cycle
    (one product per wall: what the energy guard, :mod:`balldem.model.guard`, needs).
    """
    ran, status = _cycles(ncycles, discs, pairs, wall_contacts, walls, materials, boundary, servo, cell, motion, work,
                          hist)
    if cell.active:
        write_fluctuations(discs.n, discs.D, discs.fix, cell.vel)
    return ran, status


@njit(cache=True, parallel=True, boundscheck=False, error_model="numpy")
def _cycles(ncycles, discs, pairs, wall_contacts, walls, materials, boundary, servo, cell, motion, work, hist):
    """The cycles of :func:`run_cycles` (which writes out the fluctuations after them, in a
    periodic cell)."""
    n = discs.n
    D = discs.D
    dtype = discs.type_index
    fix = discs.fix
    WL = walls.data
    F = work.F
    energy = work.energy
    out_info = work.info
    dt = motion.dt
    alpha = motion.alpha
    track_energy = motion.track_energy
    KN, KS, MU, COH = materials.kn, materials.ks, materials.mu, materials.cohesion
    sides = boundary.sides
    shares = boundary.shares
    bforce = boundary.force
    use_boundary = boundary.active
    nt = F.shape[0]
    half = 0.5 * alpha * dt
    c1 = (1.0 - half) / (1.0 + half)
    c2 = dt / (1.0 + half)
    nwall = WL.shape[1]
    guard = work.guard
    bad = np.zeros(nt, np.int64)
    outside = np.zeros(nt, np.int64)
    dmax = np.zeros(nt)
    cpart = np.zeros((nt, 5))  # the discs' shares of the cell's sums: power, Σ x ⊗ F (the motion's returns)
    eg = np.zeros((nt, 3))
    nb = sides.shape[0]
    vold = np.zeros((nb, 2))
    fcell = np.eye(2)  # the periodic cell's deformation since the last neighbour build, h·h_ref⁻¹
    lpass = np.zeros((2, 2))  # the cell's L in this cycle's contact pass (the motion's is the next one)
    # the fluctuations u (rows VX, VY) are stored every step outside the cell, and inside it only for the
    # compiled history (which reads them): the cell's state is w (rows VX_TOTAL, VY_TOTAL), whose u
    # run_cycles writes out at the end of the call
    store_u = not cell.active or hist.rows.shape[0] > 0
    if cell.active:
        refresh_total_velocities(n, D, cell.vel)
    cell_area = 1.0
    # what the contact pass sums for the cell on its control steps: the stress (bit 1) when the cell
    # moves or holds a stress, the stiffnesses (bit 2) when it holds one (the gain)
    cell_sums = 0
    for c in range(3):
        if cell.mode[c] == STRESS:
            cell_sums = 3
        elif cell.target[c] != 0.0 and cell_sums == 0:
            cell_sums = 1
    if cell_sums & 1 and motion.beta == 0.0:
        # no contact dashpots: the whole forces are the elastic ones, and the stress sums go by the discs,
        # Σ_i x_i ⊗ F_i in the motion plus the image pairs' Σ (h·k) ⊗ f (bit 4; cell2d.cell_pairs_range)
        cell_sums = cell_sums - 1 + 4
    if cell.active:
        plain_pj, image_entries, image_rows = split_image_pairs(n, pairs.start, pairs.pj, pairs.image)
    else:
        plain_pj, image_entries, image_rows = pairs.pj, np.zeros(0, np.int64), np.zeros(0, np.int64)
    for cyc in range(ncycles):
        # 1. boundary controllers: the servo walls' velocities from the last cycle's forces ...
        if servo.active:
            servo_update(WL, wall_contacts.disc, wall_contacts.wall, wall_contacts.fn, dtype, walls.type_index, KN,
                         servo, dt)
        for w in range(nwall):
            WL[W_FX, w] = 0.0
            WL[W_FY, w] = 0.0
            WL[W_MOMENT, w] = 0.0
        # ... and the stress-boundary forces from the current packing dimensions
        if use_boundary:
            width, height = boundary_forces(D, sides, boundary.side_start, boundary.side_axis, boundary.side_sign,
                                            shares, boundary.stress, F[0], bforce, WL, boundary.platens,
                                            boundary.platen_inset, boundary.outer)
            out_info[1] = width
            out_info[2] = height
            if not (width > 0.0 and height > 0.0):
                return cyc + 1, BOUNDARY_COLLAPSED
            if track_energy:
                for k in range(nb):
                    vold[k, 0] = D[VX, sides[k]]
                    vold[k, 1] = D[VY, sides[k]]
        # the cell's control steps (its stress summed), and its stiffness sums on their schedule or while it
        # has none (both counted from the model's first step: a restart keeps the schedule)
        step = cell.step0 + cyc
        sample = cell.active and step % CONTROL_EVERY == 0
        new_k = sample and (step % STIFFNESS_EVERY == 0 or (cell.status[C_KXX] == 0.0 and cell.status[C_KYY] == 0.0))
        flags = (cell_sums if new_k else cell_sums & 5) if sample else 0
        # 2. contact forces: disc pairs in parallel chunks, then disc–wall contacts
        for t in prange(nt):
            if cell.active:
                cell_pairs_range(pairs.chunks[t], pairs.chunks[t + 1], D, dtype, pairs.start, pairs.pj, pairs.image,
                                 plain_pj, image_entries, image_rows, pairs.fs, pairs.fn, KN, KS, MU, COH, dt, motion.beta, F[t], energy[t], track_energy,
                                 motion.overlap_limit, bad[t:t + 1], cell.h, cell.vel, cell.sums[t], flags)
            else:
                disc_pairs_range(pairs.chunks[t], pairs.chunks[t + 1], D, dtype, pairs.start, pairs.pj, pairs.fs,
                                 pairs.fn, KN, KS, MU, COH, dt, motion.beta, F[t], energy[t], track_energy,
                                 motion.overlap_limit, bad[t:t + 1])
            if materials.rolling:
                rolling_pairs_range(pairs.chunks[t], pairs.chunks[t + 1], D, dtype, pairs.start, pairs.pj, pairs.fn,
                                    pairs.mr, materials.kr, KS, materials.mur, dt, F[t], energy[t], track_energy)
        if wall_contacts.disc.shape[0] > 0:
            disc_walls(D, dtype, walls.type_index, WL, wall_contacts.disc, wall_contacts.wall, wall_contacts.fs,
                       wall_contacts.fn, KN, KS, MU, COH, dt, motion.beta, F[0], energy[0], track_energy,
                       motion.overlap_limit, bad[0:1])
        if materials.rolling and wall_contacts.disc.shape[0] > 0:
            rolling_walls(D, dtype, walls.type_index, WL, wall_contacts.disc, wall_contacts.wall, wall_contacts.fn,
                          wall_contacts.mr, materials.kr, KS, materials.mur, dt, F[0], energy[0], track_energy)
        # the periodic cell's step (with the L its controller set at the end of the last cycle)
        if cell.active:
            lpass[:, :] = cell.vel
            cell_area = advance_cell(cell, dt, fcell)
        # 3. motion of the discs
        for t in prange(nt):
            i0 = (t * n) // nt
            i1 = ((t + 1) * n) // nt
            if cell.active:
                r = cell_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, motion.local_damping, motion.gx, motion.gy,
                                 energy[t], track_energy, motion.xmin, motion.xmax, motion.ymin, motion.ymax, cell.vel,
                                 fcell, lpass, flags & 4, store_u)
            else:
                r = box_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, motion.local_damping, motion.gx, motion.gy,
                                energy[t], track_energy, motion.xmin, motion.xmax, motion.ymin, motion.ymax)
            dmax[t] = r[0]
            eg[t, 0] = r[1]
            eg[t, 1] = r[2]
            eg[t, 2] = r[3]
            outside[t] = r[4]
            cpart[t, 0] = r[5]
            cpart[t, 1] = r[6]
            cpart[t, 2] = r[7]
            cpart[t, 3] = r[8]
            cpart[t, 4] = r[9]
        # the periodic cell's controller: this cycle's stress, the cell's work, L of the next step
        if cell.active:
            for t in range(nt):
                cell.sums[t, S_WORK] += cpart[t, 0]
                cell.sums[t, S_XX] += cpart[t, 1]
                cell.sums[t, S_XY] += cpart[t, 2]
                cell.sums[t, S_YX] += cpart[t, 3]
                cell.sums[t, S_YY] += cpart[t, 4]
            wcell = cell_control(cell, nt, dt, sample, new_k, cell_area, track_energy)
            guard[0] += wcell
            if track_energy:
                energy[0, E_CELL_WORK] += wcell
        dm = 0.0
        for t in range(nt):
            if dmax[t] < 0.0:
                out_info[0] = -1.0 - dmax[t]
                return cyc + 1, NOT_FINITE
            dm = max(dm, dmax[t])
            if track_energy:
                energy[t, E_GLOBAL_DAMPING] += eg[t, 0]
                energy[t, E_APPLIED_WORK] += eg[t, 1]
                energy[t, E_GRAVITY_WORK] += eg[t, 2]
        if use_boundary and track_energy:
            wb = 0.0
            for k in range(nb):
                i = sides[k]
                wb += (bforce[k, 0] * (vold[k, 0] + D[VX, i]) + bforce[k, 1] * (vold[k, 1] + D[VY, i])) * 0.5 * dt
            energy[0, E_APPLIED_WORK] += wb
        for t in range(nt):
            if bad[t] != 0:
                out_info[0] = bad[t]
                return cyc + 1, OVERLAP_TOO_LARGE
        # 4. walls move with their velocities, prescribed or the servo's (and the work they did on the
        # discs this cycle, −(F·v + M·ω)Δt from the reactions on them, goes to the guard)
        wmax = 0.0
        wwork = 0.0
        for w in range(nwall):
            wwork -= (WL[W_FX, w] * WL[W_VX, w] + WL[W_FY, w] * WL[W_VY, w] + WL[W_MOMENT, w] * WL[W_SPIN, w]) * dt
            WL[W_XC, w] += WL[W_VX, w] * dt
            WL[W_YC, w] += WL[W_VY, w] * dt
            WL[W_ANGLE, w] += WL[W_SPIN, w] * dt
            dc = np.sqrt((WL[W_XC, w] - WL[W_XC_REF, w]) ** 2 + (WL[W_YC, w] - WL[W_YC_REF, w]) ** 2)
            dc += abs(WL[W_ANGLE, w] - WL[W_ANGLE_REF, w]) * max(WL[W_H1, w], WL[W_H2, w])
            wmax = max(wmax, dc)
        guard[0] += wwork
        # 5. the compiled history writer
        if hist.rows.shape[0] > 0:
            history_row(n, D, pairs.start, pairs.pj, pairs.image, cell.h, pairs.fs, pairs.fn, wall_contacts.disc, wall_contacts.wall,
                        wall_contacts.fs, wall_contacts.fn, WL, sides, boundary.side_start, boundary.side_axis,
                        shares, boundary.platens, boundary.platen_inset, boundary.has_box, hist.weight,
                        hist.rows[cyc])
        # 6. neighbour test: is the list still valid for the next cycle?
        dm = np.sqrt(dm)
        if dm > motion.skin:
            # moved more than the whole skin since the last check: contacts may be missed
            return cyc + 1, TOO_FAST
        for t in range(nt):
            if outside[t] >= 0:
                out_info[0] = outside[t]
                return cyc + 1, OUTSIDE
        if 2.0 * dm > motion.skin or dm + wmax > motion.skin:
            return cyc + 1, NEEDS_REBUILD
        if cell.active and 2.0 * dm + affine_since_build(cell, fcell) > motion.skin:
            return cyc + 1, NEEDS_REBUILD
    return ncycles, OK
