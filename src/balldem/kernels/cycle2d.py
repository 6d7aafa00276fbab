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
   per component (Cundall 1987);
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
    S_WORK, S_XX, S_XY, S_YX, S_YY, fluctuation, refresh_total_velocities, split_image_pairs, total_velocity,
    write_fluctuations,
)
from balldem.kernels.contact2d import disc_pairs_range, disc_walls, rolling_pairs_range, rolling_walls
from balldem.kernels.history2d import history_row
from balldem.kernels.intrinsics import float_of_bits, ordered_bits
from balldem.kernels.servo2d import servo_update
from balldem.kernels.layout import (
    APPLIED_FX,
    APPLIED_FY,
    APPLIED_MOMENT,
    BOUNDARY_COLLAPSED,
    E_APPLIED_WORK,
    E_CELL_WORK,
    E_GLOBAL_DAMPING,
    E_GRAVITY_WORK,
    FIX_SPIN,
    FIX_X,
    FIX_Y,
    FX,
    FY,
    INV_INERTIA,
    INV_MASS,
    MOMENT,
    NEEDS_REBUILD,
    NOT_FINITE,
    OK,
    OUTSIDE,
    OVERLAP_TOO_LARGE,
    ROT,
    SPIN,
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
    X,
    X_REF,
    Y,
    Y_REF,
)


@njit(cache=True, inline="always")
def _sign(v):
    """sign(v) ∈ {−1, 0, 1} as two selects, without branches (numpy's sign branches, and the
    signs of a packing's small velocities are a coin toss for the branch predictor); 0 for NaN,
    where numpy's is NaN (the velocity itself is then NaN, and the step stops on it)."""
    return (1.0 if v > 0.0 else 0.0) - (1.0 if v < 0.0 else 0.0)


#: the cell matrices the box's motion is given and never reads (a constant: no allocation per call)
_NO_CELL = np.zeros((2, 2))


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _box_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, track_energy, xmin, xmax,
                ymin, ymax):
    """:func:`_motion_core` outside a periodic cell (its own compiled function, so that the
    cell's loops do not change how the box's is compiled): with energy tracking the loop
    with its sums (scalar), else the loop without sums, which the compiler vectorises, with
    the threads' force buffers summed inline for one or two threads and beforehand for more
    (:func:`_sum_forces`)."""
    if track_energy:
        return _motion_core(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, True,
                            xmin, xmax, ymin, ymax, False, _NO_CELL, _NO_CELL, _NO_CELL, 0, True, -1, True)
    if nt == 1:
        return _motion_core(i0, i1, D, fix, F, 1, dt, c1, c2, alpha, local_damping, gx, gy, energy, False,
                            xmin, xmax, ymin, ymax, False, _NO_CELL, _NO_CELL, _NO_CELL, 0, True, 1, False)
    if nt == 2:
        return _motion_core(i0, i1, D, fix, F, 2, dt, c1, c2, alpha, local_damping, gx, gy, energy, False,
                            xmin, xmax, ymin, ymax, False, _NO_CELL, _NO_CELL, _NO_CELL, 0, True, 2, False)
    _sum_forces(i0, i1, D, F, nt)
    return _motion_core(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, False,
                        xmin, xmax, ymin, ymax, False, _NO_CELL, _NO_CELL, _NO_CELL, 0, True, 0, False)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _cell_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, track_energy, xmin, xmax,
                 ymin, ymax, Lc, Fc, Lp, disc_stress, store_u):
    """:func:`_motion_core` in a periodic cell: with energy tracking, the discs' stress sums
    (``disc_stress``) or the fluctuations stored (``store_u``: for the compiled history,
    which reads them) the loop with its sums (scalar), else the vectorised loop, as
    :func:`_box_motion`."""
    if track_energy or disc_stress or store_u:
        return _motion_core(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, track_energy,
                            xmin, xmax, ymin, ymax, True, Lc, Fc, Lp, disc_stress, store_u, -1, True)
    if nt == 1:
        return _motion_core(i0, i1, D, fix, F, 1, dt, c1, c2, alpha, local_damping, gx, gy, energy, False,
                            xmin, xmax, ymin, ymax, True, Lc, Fc, Lp, 0, False, 1, False)
    if nt == 2:
        return _motion_core(i0, i1, D, fix, F, 2, dt, c1, c2, alpha, local_damping, gx, gy, energy, False,
                            xmin, xmax, ymin, ymax, True, Lc, Fc, Lp, 0, False, 2, False)
    _sum_forces(i0, i1, D, F, nt)
    return _motion_core(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, False,
                        xmin, xmax, ymin, ymax, True, Lc, Fc, Lp, 0, False, 0, False)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _sum_forces(i0, i1, D, F, nt):
    """The forces on discs i0 ≤ i < i1, applied plus every thread's buffer, into the rows
    FX, FY, MOMENT, the buffers zeroed: one pass a buffer (each vectorised), summed in the
    order the motion's inline sum takes, (((applied + F₀) + F₁) + …), so the result is the
    same bit for bit."""
    for i in range(np.uint64(i0), np.uint64(i1)):
        D[FX, i] = D[APPLIED_FX, i]
        D[FY, i] = D[APPLIED_FY, i]
        D[MOMENT, i] = D[APPLIED_MOMENT, i]
    for t in range(nt):
        for i in range(np.uint64(i0), np.uint64(i1)):
            D[FX, i] += F[t, 0, i]
            D[FY, i] += F[t, 1, i]
            D[MOMENT, i] += F[t, 2, i]
            F[t, 0, i] = 0.0
            F[t, 1, i] = 0.0
            F[t, 2, i] = 0.0


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _motion_core(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy,
                 energy, track_energy, xmin, xmax, ymin, ymax, periodic, Lc, Fc, Lp, disc_stress, store_u, nforce,
                 sums):
    """Central-difference update of discs i0 ≤ i < i1; returns the largest squared
    displacement since the last neighbour build, or −1 − i at a non-finite value of
    disc i (the first such disc), the energy terms, and the first disc whose new
    centre lies outside the working space xmin ≤ x ≤ xmax, ymin ≤ y ≤ ymax (−1: none).
    Every disc is updated either way, so the cycle completes.  In a periodic cell
    (``periodic``) the velocities are fluctuations and the discs also follow the cell's mean field,
    x ← x + (u + L·x)Δt, their reference positions with them (so that the rebuild
    test sees the fluctuations alone; :mod:`balldem.kernels.cell2d`); the state read and
    stored is the total velocity w = u + L·x (u = w − L_p·x read with the L of the last
    step, the contact pass's), and u itself is stored only with ``store_u``.  Returned
    last, the discs' shares of the cell's sums (:func:`~balldem.kernels.cell2d.cell_pairs_range`
    sums the image pairs' shares; x_i the positions of this cycle's contact pass, F_i the
    contact forces): with energy tracking the mean field's power Σ_i F_i·(L_p·x_i)
    (``Lp`` the L of the contact pass), and with ``disc_stress`` Σ_i x_i ⊗ F_i
    (xx, xy, yx, yy).

    Compiled as variants, by constants: ``nforce`` 1 or 2 sums that many force buffers
    inline, 0 reads the forces :func:`_sum_forces` summed into the rows FX, FY, MOMENT, −1
    sums ``nt`` buffers in a loop; without ``sums`` (no energy, no stress sums, u not
    stored) the loop has no reduction but the largest displacement (an integer maximum of
    the bits of the non-negative squares, which orders them as the numbers) and the flag
    of the two stops (found again after the loop), and no branch, and the compiler
    vectorises it.  Every variant makes the same arithmetic on each disc, so the state is
    the same bit for bit whichever runs; the loop's index is unsigned, which removes
    numba's negative-index wrap-around from every load and store (what kept the loop
    from vectorising)."""
    dbits = np.int64(0)
    flagged = False
    power = 0.0
    sxx = 0.0
    sxy = 0.0
    syx = 0.0
    syy = 0.0
    l00 = Lc[0, 0]
    l01 = Lc[0, 1]
    l10 = Lc[1, 0]
    l11 = Lc[1, 1]
    p00 = Lp[0, 0]
    p01 = Lp[0, 1]
    p10 = Lp[1, 0]
    p11 = Lp[1, 1]
    # read once: the compiler can't tell D's stores from Fc, and would reload it for every disc
    f00 = Fc[0, 0]
    f01 = Fc[0, 1]
    f10 = Fc[1, 0]
    f11 = Fc[1, 1]
    e_glob = 0.0
    e_app = 0.0
    e_grav = 0.0
    damp = local_damping > 0.0
    for i in range(np.uint64(i0), np.uint64(i1)):
        if nforce == 0:
            fx = D[FX, i]
            fy = D[FY, i]
            mz = D[MOMENT, i]
        else:
            fx = D[APPLIED_FX, i]
            fy = D[APPLIED_FY, i]
            mz = D[APPLIED_MOMENT, i]
            for t in range(nt if nforce < 0 else nforce):
                fx += F[t, 0, i]
                fy += F[t, 1, i]
                mz += F[t, 2, i]
                F[t, 0, i] = 0.0
                F[t, 1, i] = 0.0
                F[t, 2, i] = 0.0
            D[FX, i] = fx
            D[FY, i] = fy
            D[MOMENT, i] = mz
        xo = D[X, i]
        yo = D[Y, i]
        if periodic:
            # the cell's state is the total velocity w (stored by the last motion with its L, the contact pass's)
            vx, vy = fluctuation(D[VX_TOTAL, i], D[VY_TOTAL, i], xo, yo, p00, p01, p10, p11)
        else:
            vx = D[VX, i]
            vy = D[VY, i]
        w = D[SPIN, i]
        im = D[INV_MASS, i]
        ii = D[INV_INERTIA, i]
        ax = gx
        ay = gy
        if damp:
            # the damping acts on the whole unbalanced force, gravity included
            fx += gx / im
            fy += gy / im
            ax = 0.0
            ay = 0.0
            fx -= local_damping * abs(fx) * _sign(vx)
            fy -= local_damping * abs(fy) * _sign(vy)
            mz -= local_damping * abs(mz) * _sign(w)
        flags = fix[i]
        nvx = 0.0 if flags & FIX_X else c1 * vx + c2 * (fx * im + ax)
        nvy = 0.0 if flags & FIX_Y else c1 * vy + c2 * (fy * im + ay)
        nw = 0.0 if flags & FIX_SPIN else c1 * w + c2 * mz * ii
        if store_u:
            D[VX, i] = nvx
            D[VY, i] = nvy
        D[SPIN, i] = nw
        if periodic:
            # the whole velocity u + L·x, as two fused multiply-adds per component
            x = xo + ((nvx + l00 * xo) + l01 * yo) * dt
            y = yo + ((nvy + l10 * xo) + l11 * yo) * dt
            if sums:
                if track_energy:
                    power += D[FX, i] * (p00 * xo + p01 * yo) + D[FY, i] * (p10 * xo + p11 * yo)
                if disc_stress:
                    sxx += xo * D[FX, i]
                    sxy += xo * D[FY, i]
                    syx += yo * D[FX, i]
                    syy += yo * D[FY, i]
            D[VX_TOTAL, i], D[VY_TOTAL, i] = total_velocity(nvx, nvy, x, y, l00, l01, l10, l11)
        else:
            x = xo + nvx * dt
            y = yo + nvy * dt
        D[X, i] = x
        D[Y, i] = y
        D[ROT, i] += nw * dt
        # one flag for both stops (NaN fails every comparison; the bounds are finite, ±1e300 when the
        # working space is no bound, so an infinite x or y fails it too): which stop, after the loop
        flagged |= not ((x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax) & (abs(nw) < 1e300))
        if periodic:
            # the reference position carried by the cell's deformation since the build, F·x_ref
            xr = D[X_REF, i]
            yr = D[Y_REF, i]
            ddx = (x - f00 * xr) - f01 * yr
            ddy = (y - f10 * xr) - f11 * yr
        else:
            ddx = x - D[X_REF, i]
            ddy = y - D[Y_REF, i]
        dbits = max(dbits, ordered_bits(ddx * ddx + ddy * ddy))
        if sums and track_energy and im > 0.0:
            mx = 0.5 * (vx + nvx)
            my = 0.5 * (vy + nvy)
            mw = 0.5 * (w + nw)
            m = 1.0 / im
            inertia = 1.0 / ii
            # global damping: the α-terms of the update, power α m v² (v at mid-step)
            e_glob += alpha * (m * (mx * mx + my * my) + inertia * mw * mw) * dt
            if damp:
                e_glob += local_damping * (abs((D[FX, i] + m * gx) * mx) + abs((D[FY, i] + m * gy) * my)
                                           + abs(D[MOMENT, i] * mw)) * dt
            e_app += (D[APPLIED_FX, i] * mx + D[APPLIED_FY, i] * my + D[APPLIED_MOMENT, i] * mw) * dt
            e_grav += m * (gx * mx + gy * my) * dt
    outside = -1
    if flagged:
        # the stops, in the loop's order: the first non-finite disc, else the first outside the working space
        for i in range(i0, i1):
            x = D[X, i]
            y = D[Y, i]
            if not (abs(x) + abs(y) + abs(D[SPIN, i]) < 1e300):
                return -1.0 - i, e_glob, e_app, e_grav, outside, power, sxx, sxy, syx, syy
        for i in range(i0, i1):
            x = D[X, i]
            y = D[Y, i]
            if not (x >= xmin and x <= xmax and y >= ymin and y <= ymax):
                outside = i
                break
    return float_of_bits(dbits), e_glob, e_app, e_grav, outside, power, sxx, sxy, syx, syy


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
                r = _cell_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, motion.local_damping, motion.gx, motion.gy,
                                 energy[t], track_energy, motion.xmin, motion.xmax, motion.ymin, motion.ymax, cell.vel,
                                 fcell, lpass, flags & 4, store_u)
            else:
                r = _box_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, motion.local_damping, motion.gx, motion.gy,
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
