"""The calculation cycle for spheres (thesis 6.3.2; Cundall & Strack 1979), compiled:
the 3-D sibling of :func:`balldem.kernels.cycle2d.run_cycles`.

One cycle, at time t with positions x(t) and velocities v(t − Δt/2):

1. contact forces of the listed sphere pairs (in parallel over chunks of spheres of
   about equal pair counts, each chunk scattering into its own force buffer, so the
   order of summation depends only on the chunk count: bit-identical reruns), then of
   the sphere–wall candidates (:mod:`balldem.spheres.contact`);
2. motion: central differences with Rayleigh mass-proportional damping α
   (Cundall & Strack 1979, eqs 9–10),
   v(t+Δt/2) = [v(t−Δt/2)(1 − αΔt/2) + (F/m + g)Δt] / (1 + αΔt/2), x(t+Δt) = x(t) + v(t+Δt/2)Δt,
   the same for the spin with the moment of inertia (a sphere's is isotropic, so
   Euler's equations reduce to ω̇ = M/I); optionally the local non-viscous damping of
   PFC/YADE, F ← F − α_l abs(F) sign(v) per component (Cundall 1987);
   in a deforming periodic cell, the controller between the two sets the cell's velocity
   gradient L on its steps (every ``cell.control_every``, by default :data:`balldem.spheres.cellkernels.CONTROL_EVERY`) and
   moves the cell every step (:mod:`balldem.spheres.cellkernels`), and the spheres follow
   its mean field;
3. walls translate with their velocities;
4. the neighbour list is declared stale when a sphere has moved more than half the
   skin since the last build, or a sphere plus a wall more than the skin; a sphere
   that moved more than the whole skin stops the run (contacts may have been missed).

The driver returns early when the list is stale or the run went unstable, so that
Python rebuilds and calls again; nothing is allocated per cycle.
"""

import numpy as np
from numba import njit, prange

from balldem.spheres.boundarykernels import boundary_forces
from balldem.spheres.cellkernels import (
    C_K0, C_WORK_ESTIMATE, NCOMP, STIFFNESS_EVERY_CONTROL, STRESS, affine_since_build, cell_control,
)
from balldem.spheres.contact import cell_pairs_blocked, sphere_pairs_range, sphere_walls
from balldem.spheres.layout import (
    AFX, AFY, AFZ, E_CELL_WORK, E_GLOBAL_DAMPING, E_WALL_WORK, FIX_SPIN, FIX_X, FIX_Y, FIX_Z, FX, FY, FZ, INV_INERTIA, INV_MASS, MX, MY, MZ,
    NEEDS_REBUILD, NOT_FINITE, OK, OUTSIDE, OVERLAP_TOO_LARGE, TOO_FAST, VX, VY, VZ, W_FX, W_FY, W_FZ, W_NX, W_NY, W_NZ, W_PX,
    W_PX_REF, W_PY, W_PY_REF, W_PZ, W_PZ_REF, W_VX, W_VY, W_VZ, WX, WY, WZ, X, X_REF, Y, Y_REF, Z, Z_REF,
)


@njit(cache=True, inline="always")
def _damped(f, v, local):
    """Local damping of one force component (Cundall 1987): f − α_l abs(f) sign(v)."""
    return f - local * abs(f) * np.sign(v)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def motion_range(i0, i1, D, fix, F, dt, c1, c2, alpha, local, gx, gy, gz, track_energy, lo, hi, moving, Lc, store=True):
    """Central-difference update of spheres i0 ≤ i < i1 from the sum of the per-chunk
    force buffers ``F`` (zeroed here for the next cycle).  Returns (largest squared
    displacement since the last build, or −1 − i at a non-finite value of sphere i;
    global damping work; first sphere whose centre left the box lo..hi, or −1).
    In a deforming periodic cell (``moving``) the velocities are fluctuations and the
    spheres also follow the cell's mean field, x ← x + (u + L·x)Δt, their reference
    positions with them (so that the rebuild test sees the fluctuations alone;
    :mod:`balldem.spheres.cellkernels`).  ``store``: the force and moment sums written to
    the spheres' rows FX … MZ (an output no step reads: the cycle asks for them on a
    call's last step)."""
    nt = F.shape[0]
    dmax = 0.0
    e_glob = 0.0
    outside = -1
    # unsigned indices: numba indexes without the negative-index wraparound
    for i in range(np.uint64(i0), np.uint64(i1)):
        fx = D[AFX, i]
        fy = D[AFY, i]
        fz = D[AFZ, i]
        mx = 0.0
        my = 0.0
        mz = 0.0
        for t in range(np.uint64(nt)):
            fx += F[t, 0, i]
            fy += F[t, 1, i]
            fz += F[t, 2, i]
            mx += F[t, 3, i]
            my += F[t, 4, i]
            mz += F[t, 5, i]
            F[t, 0, i] = 0.0
            F[t, 1, i] = 0.0
            F[t, 2, i] = 0.0
            F[t, 3, i] = 0.0
            F[t, 4, i] = 0.0
            F[t, 5, i] = 0.0
        if store:
            D[FX, i] = fx
            D[FY, i] = fy
            D[FZ, i] = fz
            D[MX, i] = mx
            D[MY, i] = my
            D[MZ, i] = mz
        # the undamped sums, for the local damping's work
        ufx = fx
        ufy = fy
        ufz = fz
        umx = mx
        umy = my
        umz = mz
        im = D[INV_MASS, i]
        ii = D[INV_INERTIA, i]
        vx = D[VX, i]
        vy = D[VY, i]
        vz = D[VZ, i]
        wx = D[WX, i]
        wy = D[WY, i]
        wz = D[WZ, i]
        ax = gx
        ay = gy
        az = gz
        if local > 0.0:
            # the damping acts on the whole unbalanced force, gravity included
            fx = _damped(fx + gx / im, vx, local)
            fy = _damped(fy + gy / im, vy, local)
            fz = _damped(fz + gz / im, vz, local)
            mx = _damped(mx, wx, local)
            my = _damped(my, wy, local)
            mz = _damped(mz, wz, local)
            ax = 0.0
            ay = 0.0
            az = 0.0
        flags = fix[i]
        nvx = 0.0 if flags & FIX_X else c1 * vx + c2 * (fx * im + ax)
        nvy = 0.0 if flags & FIX_Y else c1 * vy + c2 * (fy * im + ay)
        nvz = 0.0 if flags & FIX_Z else c1 * vz + c2 * (fz * im + az)
        if flags & FIX_SPIN:
            nwx = 0.0
            nwy = 0.0
            nwz = 0.0
        else:
            nwx = c1 * wx + c2 * mx * ii
            nwy = c1 * wy + c2 * my * ii
            nwz = c1 * wz + c2 * mz * ii
        D[VX, i] = nvx
        D[VY, i] = nvy
        D[VZ, i] = nvz
        D[WX, i] = nwx
        D[WY, i] = nwy
        D[WZ, i] = nwz
        x = D[X, i] + nvx * dt
        y = D[Y, i] + nvy * dt
        z = D[Z, i] + nvz * dt
        if moving:
            xo = D[X, i]
            yo = D[Y, i]
            zo = D[Z, i]
            x += (Lc[0, 0] * xo + Lc[0, 1] * yo + Lc[0, 2] * zo) * dt
            y += (Lc[1, 0] * xo + Lc[1, 1] * yo + Lc[1, 2] * zo) * dt
            z += (Lc[2, 0] * xo + Lc[2, 1] * yo + Lc[2, 2] * zo) * dt
            xr = D[X_REF, i]
            yr = D[Y_REF, i]
            zr = D[Z_REF, i]
            D[X_REF, i] = xr + (Lc[0, 0] * xr + Lc[0, 1] * yr + Lc[0, 2] * zr) * dt
            D[Y_REF, i] = yr + (Lc[1, 0] * xr + Lc[1, 1] * yr + Lc[1, 2] * zr) * dt
            D[Z_REF, i] = zr + (Lc[2, 0] * xr + Lc[2, 1] * yr + Lc[2, 2] * zr) * dt
        D[X, i] = x
        D[Y, i] = y
        D[Z, i] = z
        # one test for both stops (NaN fails every comparison; the bounds are finite)
        if not (x >= lo[0] and x <= hi[0] and y >= lo[1] and y <= hi[1] and z >= lo[2] and z <= hi[2]
                and abs(nwx) + abs(nwy) + abs(nwz) < 1e300):
            if not (abs(x) + abs(y) + abs(z) + abs(nwx) + abs(nwy) + abs(nwz) < 1e300):
                return -1.0 - np.int64(i), e_glob, outside
            if outside < 0:
                outside = np.int64(i)
        ddx = x - D[X_REF, i]
        ddy = y - D[Y_REF, i]
        ddz = z - D[Z_REF, i]
        dmax = max(dmax, ddx * ddx + ddy * ddy + ddz * ddz)
        if track_energy and im > 0.0:
            # global damping: power α m v² at mid-step (the α-terms of the update), and the local damping's
            hx = 0.5 * (vx + nvx)
            hy = 0.5 * (vy + nvy)
            hz = 0.5 * (vz + nvz)
            qx = 0.5 * (wx + nwx)
            qy = 0.5 * (wy + nwy)
            qz = 0.5 * (wz + nwz)
            e_glob += alpha * ((hx * hx + hy * hy + hz * hz) / im + (qx * qx + qy * qy + qz * qz) / ii) * dt
            if local > 0.0:
                # local damping: α_l abs(F) against the motion, at mid-step (the undamped force, gravity included)
                e_glob += local * (abs((ufx + gx / im) * hx) + abs((ufy + gy / im) * hy)
                                   + abs((ufz + gz / im) * hz) + abs(umx * qx) + abs(umy * qy)
                                   + abs(umz * qz)) * dt
    return dmax, e_glob, outside


@njit(cache=True, parallel=True, boundscheck=False, error_model="numpy")
def run_cycles(ncycles, spheres, pairs, walls, materials, motion, work, cell, boundary):
    """Run up to ``ncycles`` cycles; returns (cycles done, status).

    Bundles (NamedTuples of :mod:`balldem.spheres.stepper`): ``spheres`` (D, type
    index, fixity, n), ``pairs`` (the CSR list, image codes, per-pair record, chunks,
    the image shift table), ``walls`` (wall data, type indices, the wall candidates
    and their records), ``materials`` (the pair tables), ``motion`` (Δt, damping,
    gravity, skin, limits), ``work`` (per-chunk force buffers, energy, info), ``cell``
    (the periodic cell and its mixed controller, :class:`balldem.spheres.cell.CellKernel`;
    inactive unless the model is periodic in all three directions), ``boundary``
    (the stress-controlled boundary spheres, :class:`balldem.spheres.boundary.SphereBoundaryKernel`:
    their forces are added after the contact pass, from the current dimensions, and
    their work F·v at mid-step goes to the wall-work account).
    ``work.info[0]`` receives the offending sphere or pair of an instability.

    The cell at rest (no component held or moving) runs the fixed box's pair kernel
    with the image table h·k; a moving cell runs the same blocked kernel with L·d in the
    relative velocity and, on the controller's steps (every
    :data:`balldem.spheres.cellkernels.CONTROL_EVERY`, counted from the model's first
    step; every step while the energy is tracked), the stress sums in its scatter, the
    stiffness sums every :data:`balldem.spheres.cellkernels.STIFFNESS_EVERY_CONTROL` control steps
    (:func:`balldem.spheres.contact.cell_pairs_blocked`); then the controller and the
    cell's step after the contact pass and before the motion
    (:func:`balldem.spheres.cellkernels.cell_control`; the schedule is the 2-D cycle's,
    :func:`balldem.kernels.cycle2d.run_cycles`, whose controller runs after the motion).
    """
    n = spheres.n
    D = spheres.D
    dtype = spheres.type_index
    F = work.F
    energy = work.energy
    info = work.info
    WL = walls.data
    KN, KS, MU, COH = materials.kn, materials.ks, materials.mu, materials.cohesion
    dt = motion.dt
    track = motion.track_energy
    nt = F.shape[0]
    half = 0.5 * motion.alpha * dt
    c1 = (1.0 - half) / (1.0 + half)
    c2 = dt / (1.0 + half)
    nwall = WL.shape[1]
    bad = np.zeros(nt, np.int64)
    outside = np.zeros(nt, np.int64)
    dmax = np.zeros(nt)
    eg = np.zeros(nt)
    # the cell: 0 at rest, 1 moving at prescribed rates only, 2 holding a stress (the
    # controller needs the stiffnesses too)
    cell_sums = 0
    if cell.active:
        for c in range(NCOMP):
            if cell.mode[c] == STRESS:
                cell_sums = 2
            elif cell.target[c] != 0.0 and cell_sums == 0:
                cell_sums = 1
        if cell_sums == 0:
            for a in range(3):
                for b in range(3):
                    cell.vel[a, b] = 0.0
    moving = cell_sums > 0
    for cyc in range(ncycles):
        # the controller's steps, every cell.control_every from the model's first step (a restart
        # keeps the schedule), and its stiffness sums on their schedule or while it has none.
        # What the contact pass sums (``level``): on a control step the stress (1) and, when
        # the stiffnesses are due, those too (2); on the others the stress (1) only while the
        # energy is tracked (the cell's work), else nothing (0)
        step = cell.step0 + cyc
        sample = moving and step % cell.control_every == 0
        new_k = False
        if sample and cell_sums == 2:
            new_k = (step // cell.control_every) % STIFFNESS_EVERY_CONTROL == 0
            if not new_k:
                kz = True
                for c in range(NCOMP):
                    if cell.status[C_K0 + c] != 0.0:
                        kz = False
                new_k = kz
        level = 2 if new_k else (1 if sample or (moving and track) else 0)
        # the outputs no step reads (the pairs' normal forces, the spheres' force sums) on the call's
        # last step only: what a caller reads after the call is the same, and the other steps save
        # their stores (an instability's early return leaves those of the call before)
        store = cyc == ncycles - 1
        for w in range(nwall):
            WL[W_FX, w] = 0.0
            WL[W_FY, w] = 0.0
            WL[W_FZ, w] = 0.0
        # 1. contact forces: pairs in parallel chunks, then the walls
        for t in prange(nt):
            if moving:
                cell_pairs_blocked(pairs.chunks[t], pairs.chunks[t + 1], D, dtype, pairs.start, pairs.pj, pairs.img,
                                   pairs.P, pairs.shift, KN, KS, MU, COH, dt, motion.beta, F[t], energy[t], track,
                                   motion.overlap_limit, bad[t:t + 1], work.W[t], work.WK[t], cell.vel, cell.sums[t],
                                   level, store)
            else:
                sphere_pairs_range(pairs.chunks[t], pairs.chunks[t + 1], D, dtype, pairs.start, pairs.pj,
                                   pairs.img, pairs.P, pairs.shift, KN, KS, MU, COH, dt, motion.beta, F[t],
                                   energy[t], track, motion.overlap_limit, bad[t:t + 1], work.W[t], work.WK[t], store)
        if walls.sphere.shape[0] > 0:
            sphere_walls(D, dtype, walls.type_index, WL, walls.sphere, walls.wall, walls.P, KN, KS, MU, COH, dt,
                         motion.beta, F[0], energy[0], track, motion.overlap_limit, bad[0:1])
        # the stress-controlled boundary spheres (thesis 7.3.2 in 3-D, :mod:`balldem.spheres.boundary`)
        if boundary.active:
            boundary_forces(D, boundary.entries, boundary.face_start, boundary.ref, boundary.base,
                            boundary.normals, boundary.shares,
                            boundary.stress, boundary.axis, WL, boundary.platens, boundary.inset, boundary.d,
                            boundary.widths, F[0], boundary.force)
            if track:
                for e in range(boundary.entries.shape[0]):
                    i = boundary.entries[e]
                    boundary.vold[e, 0] = D[VX, i]
                    boundary.vold[e, 1] = D[VY, i]
                    boundary.vold[e, 2] = D[VZ, i]
        # the periodic cell's controller: on its steps L of the coming steps from this cycle's
        # stress; the cell's step and its work (exact when tracked, else the estimate from the
        # control steps, kept in the cell's status)
        if moving:
            wcell = cell_control(cell, nt, dt, sample, new_k, track)
            if track:
                energy[0, E_CELL_WORK] += wcell
            else:
                cell.status[C_WORK_ESTIMATE] += wcell
        # 2. motion
        for t in prange(nt):
            i0 = (t * n) // nt
            i1 = ((t + 1) * n) // nt
            r = motion_range(i0, i1, D, spheres.fix, F, dt, c1, c2, motion.alpha, motion.local_damping,
                             motion.gx, motion.gy, motion.gz, track, motion.lo, motion.hi, moving, cell.vel, store)
            dmax[t] = r[0]
            eg[t] = r[1]
            outside[t] = r[2]
        dm = 0.0
        for t in range(nt):
            if dmax[t] < 0.0:
                info[0] = -1.0 - dmax[t]
                return cyc + 1, NOT_FINITE
            dm = max(dm, dmax[t])
            if track:
                energy[t, E_GLOBAL_DAMPING] += eg[t]
        if boundary.active and track:
            # the boundary's work on the spheres, F · v(t) Δt with v(t) the mean of the half steps
            wb = 0.0
            for e in range(boundary.entries.shape[0]):
                i = boundary.entries[e]
                wb += (boundary.force[e, 0] * (boundary.vold[e, 0] + D[VX, i])
                       + boundary.force[e, 1] * (boundary.vold[e, 1] + D[VY, i])
                       + boundary.force[e, 2] * (boundary.vold[e, 2] + D[VZ, i])) * 0.5 * dt
            energy[0, E_WALL_WORK] += wb
            boundary.work[0] += wb
        for t in range(nt):
            if bad[t] != 0:
                info[0] = bad[t]
                return cyc + 1, OVERLAP_TOO_LARGE
        # 3. walls translate (and the work they did on the spheres this cycle, −F_w·v_w Δt from the
        # reactions on them, goes to the energy guard, tracked or not)
        wmax = 0.0
        wwork = 0.0
        for w in range(nwall):
            wwork -= (WL[W_FX, w] * WL[W_VX, w] + WL[W_FY, w] * WL[W_VY, w] + WL[W_FZ, w] * WL[W_VZ, w]) * dt
            WL[W_PX, w] += WL[W_VX, w] * dt
            WL[W_PY, w] += WL[W_VY, w] * dt
            WL[W_PZ, w] += WL[W_VZ, w] * dt
            # (only the normal part of a plane's motion changes its gaps)
            dn = ((WL[W_PX, w] - WL[W_PX_REF, w]) * WL[W_NX, w] + (WL[W_PY, w] - WL[W_PY_REF, w]) * WL[W_NY, w]
                  + (WL[W_PZ, w] - WL[W_PZ_REF, w]) * WL[W_NZ, w])
            wmax = max(wmax, abs(dn))
        work.wall_work[0] += wwork
        # 4. is the neighbour list still valid for the next cycle?
        dm = np.sqrt(dm)
        if dm > motion.skin:
            return cyc + 1, TOO_FAST
        for t in range(nt):
            if outside[t] >= 0:
                info[0] = outside[t]
                return cyc + 1, OUTSIDE
        if 2.0 * dm > motion.skin or dm + wmax > motion.skin:
            return cyc + 1, NEEDS_REBUILD
        if cell.active and 2.0 * dm + affine_since_build(cell) > motion.skin:
            return cyc + 1, NEEDS_REBUILD
    return ncycles, OK
