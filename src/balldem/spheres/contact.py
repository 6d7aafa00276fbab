"""Sphere–sphere and sphere–wall contact forces: the force–displacement law of
Cundall & Strack (1979), Géotechnique 29(1) 47–65, as the 2-D engine uses it
(:mod:`balldem.kernels.contact2d`, thesis 6.3.2), with the shear force a 3-D vector.

Per contact, with unit normal n from body i to body j (from the wall to the sphere):

* overlap U = r_i + r_j − d; the contact point is the middle of the overlap (thesis
  6.2.2), at lever arm a_i = r_i − U/2 from the centre of i (a_j likewise);
* normal force on j: F_n = k_n U (linear spring) plus the dashpot −β k_n v_n (Rayleigh
  stiffness-proportional damping, thesis 8.1.1);
* relative velocity of j's contact point to i's: v = (v_j − v_i) − (a_i ω_i + a_j ω_j) × n,
  v_n = v·n, v_t = v − v_n n;
* shear force: incremental, carried per contact as a vector F_s.  Each step it is
  first carried with the contact plane as the normal turns, then incremented,
  F_s ← F_s − k_s v_t Δt.  The carrying is the two-step rigid-rotation correction of
  Šmilauer et al., *Yade documentation*, "DEM formulation" (2015), §"Contact
  model: shear force" (``ScGeom::rotate``; also Šmilauer & Chareyre 2010, and the PFC3D
  manual, "Contact models: linear", which rotates the shear force the same way):

  1. F_s is turned by the rotation vector n_old × n, the rotation that takes the old
     normal to the new;
  2. F_s is turned by ½Δt ((ω_i + ω_j)·n) n, the rigid twist about n at the mean spin;

  Yade applies the two turns one after the other, each linearised, F_s ← F_s − F_s × θ;
  here they are composed into one rotation vector θ = n_old × n + ½Δt((ω_i + ω_j)·n) n
  (the same to first order in the step, as Yade's) and F_s is turned by the rotation
  itself (Rodrigues' formula with its factors to second order in the angle,
  :func:`rotate`), which keeps the size of F_s as a rigid rotation must (the linearised
  form grows it by 1 + O(θ²) a step: 0.3 % over a quarter turn in 400 steps,
  tests/spheres/test_collisions.py).  The normal component left over by the
  approximations of n_old × n below is then removed, so F_s stays exactly in the
  contact plane.  n_old, the normal of the previous step, is not
  stored: central differences moved the centres by exactly v Δt, so d_old = d − Δv Δt
  and n_old × n = (d_old × d)/(‖d_old‖ ‖d‖) ≈ Δt (d × Δv)/d² (the sine of the angle times
  the axis, with d² for ‖d_old‖ ‖d‖: the difference is of second order in the step);
* Coulomb limit ‖F_s‖ ≤ μ F_n + c (cohesion c) on the elastic normal force: beyond
  it F_s is scaled back onto the limit; the shear dashpot −β k_s v_t is not applied
  while sliding (thesis 8.1.1);
* k_n, k_s are the two bodies' stiffnesses in series and μ, c the smaller of the two
  (thesis 6.3.2 step 8), from the per-pair-of-types tables.

The force on j is F = F_n n + F_s (total, with the dashpots); on i, −F.  The moment
about j's centre is (−a_j n) × F = −a_j n × F_s, about i's (a_i n) × (−F) = −a_i n × F_s;
with d = a_i + a_j the pair's moments and the forces' moment d n × F_s cancel, so
angular momentum is conserved exactly (up to rounding).  Kernels accumulate into a
force buffer ``out`` of shape (6, N): force x, y, z, moment x, y, z.
"""

import numpy as np
from numba import njit

from balldem.spheres.layout import (
    E_CONTACT_DAMPING, E_FRICTION, E_WALL_WORK, NPAIR, P_FN, P_FSX, P_FSY, P_FSZ, RADIUS, VX, VY, VZ,
    W_FX, W_FY, W_FZ, W_NX, W_NY, W_NZ, W_PX, W_PY, W_PZ, W_VX, W_VY, W_VZ, WX, WY, WZ, X, Y, Z,
)

assert NPAIR == 4


@njit(cache=True, inline="always", error_model="numpy", fastmath={"nsz", "contract"})
def rotate(fx, fy, fz, ax, ay, az):
    """(fx, fy, fz) turned by the rotation vector a (angle φ = ‖a‖ about a/φ): Rodrigues'
    formula F' = F + (sin φ/φ) a × F + ((1 − cos φ)/φ²) a × (a × F), the two factors by
    their series to φ² (1 − φ²/6 and 1/2 − φ²/24: a rotation to O(φ⁵), so the size of F is
    kept to O(φ⁶) a step).  Its linearisation F + a × F = F − F × a is Yade's form."""
    p2 = ax * ax + ay * ay + az * az
    c1 = 1.0 - p2 * (1.0 / 6.0)
    c2 = 0.5 - p2 * (1.0 / 24.0)
    ux = ay * fz - az * fy
    uy = az * fx - ax * fz
    uz = ax * fy - ay * fx
    wx = ay * uz - az * uy
    wy = az * ux - ax * uz
    wz = ax * uy - ay * ux
    return fx + c1 * ux + c2 * wx, fy + c1 * uy + c2 * wy, fz + c1 * uz + c2 * wz


@njit(cache=True, inline="always", error_model="numpy", fastmath={"nsz", "contract"})
def shear_update(fx, fy, fz, rx, ry, rz, tw, nx, ny, nz, vtx, vty, vtz, ks, dt):
    """The shear force carried from the last step (fx, fy, fz), turned by the rotation
    (rx, ry, rz) = n_old × n, then twisted about n by the angle ``tw``, projected onto the
    plane normal to n, and incremented by −k_s v_t Δt (see the module docstring)."""
    # the two turns composed into one rotation vector (to first order, as each is taken):
    # n_old × n, which takes the old normal to the new, and the rigid twist tw n about n
    bx, by, bz = rotate(fx, fy, fz, rx + tw * nx, ry + tw * ny, rz + tw * nz)
    # the normal component left (n_old × n is the sine of the angle, and d² stands for |d_old||d|)
    p = bx * nx + by * ny + bz * nz
    return bx - p * nx - ks * vtx * dt, by - p * ny - ks * vty * dt, bz - p * nz - ks * vtz * dt


@njit(cache=True, inline="always", error_model="numpy", fastmath={"nsz", "contract"})
def coulomb(fx, fy, fz, fmax, ks, vtx, vty, vtz, beta, track_energy):
    """The Coulomb limit ‖F_s‖ ≤ fmax on the shear force: returns the stored shear force,
    the total one (with the dashpot −β k_s v_t unless sliding) and the friction
    dissipation fmax (‖F_trial‖ − fmax)/k_s of the step (as :func:`balldem.kernels.contact2d.contact_law`)."""
    f2 = fx * fx + fy * fy + fz * fz
    if f2 > fmax * fmax:
        f = np.sqrt(f2)
        s = fmax / f
        e = fmax * (f - fmax) / ks if track_energy else 0.0
        fx *= s
        fy *= s
        fz *= s
        return fx, fy, fz, fx, fy, fz, e, True
    bk = beta * ks
    return fx, fy, fz, fx - bk * vtx, fy - bk * vty, fz - bk * vtz, 0.0, False


# The pair kernel works on blocks of PB pairs in contact, in three passes: the gather
# (positions, velocities, spins, radii, materials and the stored shear force of each
# pair into the scratch ``W``), the contact law over the block (a loop over scratch
# columns alone, without branches: the compiler runs it on SIMD lanes), and the scatter
# (forces and moments summed into ``out`` in the order of the list).  ``W`` is one flat
# array with a row of PB columns per quantity, the row at a constant offset, so that the
# compiler sees the rows of a block cannot overlap.
PB = 64
# the rows' offsets in ``W`` (row × PB), unsigned, as every index of the kernels: numba then
# indexes without the negative-index wraparound (a compare and a select per load or store)
_ROWS = [np.uint64(k * PB) for k in range(40)]
(Q_DX, Q_DY, Q_DZ, Q_RI, Q_RJ, Q_KN, Q_KS, Q_MU, Q_COH, Q_DVX, Q_DVY, Q_DVZ, Q_WIX, Q_WIY, Q_WIZ,
 Q_WJX, Q_WJY, Q_WJZ, Q_FSX, Q_FSY, Q_FSZ) = _ROWS[:21]
# the law's results (the stored shear force over its input)
(Q_FX, Q_FY, Q_FZ, Q_QX, Q_QY, Q_QZ, Q_AI, Q_AJ, Q_FN, Q_OV, Q_EF, Q_ED, Q_ET) = _ROWS[21:34]
# the unit normal (the deforming cell's sums, :func:`cell_pairs_blocked`, and the Coulomb pass), and for
# the Coulomb pass the trial shear force's square, the limit and the total normal force
(Q_NX, Q_NY, Q_NZ, Q_F2, Q_FMAX, Q_FNT) = _ROWS[34:40]
NQ = 40
# after the rows, the cell's NSUMS sums (:mod:`balldem.spheres.cellkernels`) as they are summed
Q_SUMS = np.uint64(NQ * PB)
NSUMS_W = 15
NW = NQ * PB + 16  # the scratch's length
U1 = np.uint64(1)


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _store_force(W, q, fnt, nx, ny, nz, ftx, fty, ftz):
    """Pair q's total force on j, F = F_n n + F_t (F_t the shear force with its dashpot), and
    n × F_t, whose products with the lever arms are the moments (the module docstring)."""
    W[Q_FX + q] = fnt * nx + ftx
    W[Q_FY + q] = fnt * ny + fty
    W[Q_FZ + q] = fnt * nz + ftz
    W[Q_QX + q] = ny * ftz - nz * fty
    W[Q_QY + q] = nz * ftx - nx * ftz
    W[Q_QZ + q] = nx * fty - ny * ftx


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _block_law(W, nq, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0, r0, dashpots=True):
    """The contact law (module docstring) of the nq pairs gathered in ``W``; ``uniform``:
    every pair has the materials kn0, ks0, mu0, coh0 and both spheres the radius r0 (one
    type: a type has one radius), not gathered; the gather then keeps ω_i + ω_j in the
    rows of ω_j, and the lever arms being equal, a (ω_i + ω_j) stands for a_i ω_i + a_j ω_j
    (the same to rounding) and a_j is not stored; ``dashpots`` false (β = 0): the dashpot
    terms left out, the same numbers (x − 0·y is x), used on the path without energy tracking.

    The block is taken as sticking in one loop without branches (SIMD); the pairs beyond
    the Coulomb limit are then taken again, one by one, by :func:`_block_slip` (only in
    blocks that have one): the square root and the division of the limit are not paid on
    the lanes of the pairs that stick, and every number is that of one pass with the limit
    inside (x·1 is x, and a pair that slides has no shear dashpot, so its values are
    recomputed from the trial force alone)."""
    slips = 0
    for q in range(nq):
        dx = W[Q_DX + q]
        dy = W[Q_DY + q]
        dz = W[Q_DZ + q]
        if uniform:
            ri = r0
            rj = r0
        else:
            ri = W[Q_RI + q]
            rj = W[Q_RJ + q]
        d = np.sqrt(dx * dx + dy * dy + dz * dz)
        inv = 1.0 / d
        u = (ri + rj) - d
        if uniform:
            kn = kn0
            ks = ks0
            mu = mu0
            coh = coh0
        else:
            kn = W[Q_KN + q]
            ks = W[Q_KS + q]
            mu = W[Q_MU + q]
            coh = W[Q_COH + q]
        dvx = W[Q_DVX + q]
        dvy = W[Q_DVY + q]
        dvz = W[Q_DVZ + q]
        nx = dx * inv
        ny = dy * inv
        nz = dz * inv
        ai = ri - 0.5 * u
        aj = rj - 0.5 * u
        s = dt * inv * inv
        rx = s * (dy * dvz - dz * dvy)
        ry = s * (dz * dvx - dx * dvz)
        rz = s * (dx * dvy - dy * dvx)
        if uniform:
            # ω_i + ω_j, gathered so
            sx = W[Q_WJX + q]
            sy = W[Q_WJY + q]
            sz = W[Q_WJZ + q]
            tw = 0.5 * dt * (sx * nx + sy * ny + sz * nz)
            cx = ai * sx
            cy = ai * sy
            cz = ai * sz
        else:
            wxi = W[Q_WIX + q]
            wyi = W[Q_WIY + q]
            wzi = W[Q_WIZ + q]
            wxj = W[Q_WJX + q]
            wyj = W[Q_WJY + q]
            wzj = W[Q_WJZ + q]
            tw = 0.5 * dt * ((wxi + wxj) * nx + (wyi + wyj) * ny + (wzi + wzj) * nz)
            cx = ai * wxi + aj * wxj
            cy = ai * wyi + aj * wyj
            cz = ai * wzi + aj * wzj
        vx = dvx - (cy * nz - cz * ny)
        vy = dvy - (cz * nx - cx * nz)
        vz = dvz - (cx * ny - cy * nx)
        vn = vx * nx + vy * ny + vz * nz
        vtx = vx - vn * nx
        vty = vy - vn * ny
        vtz = vz - vn * nz
        fsx, fsy, fsz = shear_update(W[Q_FSX + q], W[Q_FSY + q], W[Q_FSZ + q], rx, ry, rz, tw,
                                     nx, ny, nz, vtx, vty, vtz, ks, dt)
        fn = kn * u
        fmax = mu * fn + coh
        # the Coulomb limit (:func:`coulomb`): here the test alone, the slip in _block_slip
        f2 = fsx * fsx + fsy * fsy + fsz * fsz
        slips += f2 > fmax * fmax
        if dashpots:
            bk = beta * ks
            ftx = fsx - bk * vtx
            fty = fsy - bk * vty
            ftz = fsz - bk * vtz
            fnt = fn - beta * kn * vn
        else:
            ftx = fsx
            fty = fsy
            ftz = fsz
            fnt = fn
        W[Q_FSX + q] = fsx
        W[Q_FSY + q] = fsy
        W[Q_FSZ + q] = fsz
        W[Q_FN + q] = fn
        _store_force(W, q, fnt, nx, ny, nz, ftx, fty, ftz)
        W[Q_AI + q] = ai
        if not uniform:
            W[Q_AJ + q] = aj
        W[Q_OV + q] = u - overlap_limit * min(ri, rj)
        if track_energy:
            W[Q_EF + q] = 0.0
            W[Q_ED + q] = beta * kn * vn * vn * dt
            W[Q_ET + q] = beta * ks * (vtx * vtx + vty * vty + vtz * vtz) * dt
        W[Q_NX + q] = nx
        W[Q_NY + q] = ny
        W[Q_NZ + q] = nz
        W[Q_F2 + q] = f2
        W[Q_FMAX + q] = fmax
        W[Q_FNT + q] = fnt
    if slips > 0:
        _block_slip(W, nq, track_energy, uniform, ks0)


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _block_slip(W, nq, track_energy, uniform, ks0):
    """The pairs of the block beyond the Coulomb limit (thesis 6.3.2; :func:`coulomb`),
    ‖F_s‖ > μ F_n + c: the trial shear force scaled back onto the limit, no shear dashpot
    (thesis 8.1.1), the total force and its moment arm recomputed, and the friction
    dissipation fmax (‖F_trial‖ − fmax)/k_s of the step."""
    for q in range(nq):
        f2 = W[Q_F2 + q]
        fmax = W[Q_FMAX + q]
        if not f2 > fmax * fmax:
            continue
        f = np.sqrt(f2)
        scale = fmax / f
        fsx = W[Q_FSX + q] * scale
        fsy = W[Q_FSY + q] * scale
        fsz = W[Q_FSZ + q] * scale
        nx = W[Q_NX + q]
        ny = W[Q_NY + q]
        nz = W[Q_NZ + q]
        fnt = W[Q_FNT + q]
        W[Q_FSX + q] = fsx
        W[Q_FSY + q] = fsy
        W[Q_FSZ + q] = fsz
        _store_force(W, q, fnt, nx, ny, nz, fsx, fsy, fsz)
        if track_energy:
            ks = ks0 if uniform else W[Q_KS + q]
            W[Q_EF + q] = fmax * (f - fmax) / ks
            W[Q_ET + q] = 0.0


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _block_scatter(W, WK, nq, start, pj, P, out, bad, track_energy, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric,
                   e_damp, store, sums=0, uniform=True, kn0=0.0, ks0=0.0):
    """Sums the forces of the nq pairs of the block into ``out`` in the list's order: on j
    as each pair comes, on i (``row``, its sums carried in fxi … mzi) when its row ends;
    the shear forces stored in the list's record every step (the contact's history), the
    normal force (an output: no step reads it) when ``store``, the call's last step;
    ``sums`` ≥ 1: the deforming cell's sums too, in the list's order (those of
    :func:`cell_pairs_blocked`, kept in ``W`` after its rows).
    Every index is unsigned (no wraparound code); ``row_end`` is the end of row's pairs."""
    row_end = np.uint64(start[row + U1])
    for q in range(nq):
        k = WK[q]
        j = np.uint64(pj[k])
        if k >= row_end:
            # (a row without contacts adds zeros)
            out[0, row] += fxi
            out[1, row] += fyi
            out[2, row] += fzi
            out[3, row] += mxi
            out[4, row] += myi
            out[5, row] += mzi
            row += U1
            row_end = np.uint64(start[row + U1])
            while k >= row_end:
                row += U1
                row_end = np.uint64(start[row + U1])
            fxi = 0.0
            fyi = 0.0
            fzi = 0.0
            mxi = 0.0
            myi = 0.0
            mzi = 0.0
        P[P_FSX, k] = W[Q_FSX + q]
        P[P_FSY, k] = W[Q_FSY + q]
        P[P_FSZ, k] = W[Q_FSZ + q]
        if store:
            P[P_FN, k] = W[Q_FN + q]
        if track_energy:
            e_fric += W[Q_EF + q]
            e_damp += W[Q_ED + q]
            e_damp += W[Q_ET + q]
        if W[Q_OV + q] > 0.0:
            bad[0] = k + U1
        fx = W[Q_FX + q]
        fy = W[Q_FY + q]
        fz = W[Q_FZ + q]
        qx = W[Q_QX + q]
        qy = W[Q_QY + q]
        qz = W[Q_QZ + q]
        ai = W[Q_AI + q]
        aj = ai if uniform else W[Q_AJ + q]
        out[0, j] += fx
        out[1, j] += fy
        out[2, j] += fz
        out[3, j] -= aj * qx
        out[4, j] -= aj * qy
        out[5, j] -= aj * qz
        fxi -= fx
        fyi -= fy
        fzi -= fz
        mxi -= ai * qx
        myi -= ai * qy
        mzi -= ai * qz
        if sums > 0:
            # the elastic force on j (the stress of measure.stress_tensor)
            dx = W[Q_DX + q]
            dy = W[Q_DY + q]
            dz = W[Q_DZ + q]
            nx = W[Q_NX + q]
            ny = W[Q_NY + q]
            nz = W[Q_NZ + q]
            fn = W[Q_FN + q]
            ex = fn * nx + W[Q_FSX + q]
            ey = fn * ny + W[Q_FSY + q]
            ez = fn * nz + W[Q_FSZ + q]
            W[Q_SUMS + 0] += dx * ex
            W[Q_SUMS + 1] += dx * ey
            W[Q_SUMS + 2] += dx * ez
            W[Q_SUMS + 3] += dy * ex
            W[Q_SUMS + 4] += dy * ey
            W[Q_SUMS + 5] += dy * ez
            W[Q_SUMS + 6] += dz * ex
            W[Q_SUMS + 7] += dz * ey
            W[Q_SUMS + 8] += dz * ez
            if sums > 1:
                # k_n a_n² + k_s ‖a_t‖² = k_s ‖a‖² + (k_n − k_s) a_n², a = E_c·d
                if uniform:
                    kn = kn0
                    ks = ks0
                else:
                    kn = W[Q_KN + q]
                    ks = W[Q_KS + q]
                dk = kn - ks
                a = nx * dx
                W[Q_SUMS + 9] += ks * dx * dx + dk * a * a
                a = ny * dy
                W[Q_SUMS + 10] += ks * dy * dy + dk * a * a
                a = nz * dz
                W[Q_SUMS + 11] += ks * dz * dz + dk * a * a
                a = nx * dy + ny * dx
                W[Q_SUMS + 12] += 0.5 * (ks * (dx * dx + dy * dy) + dk * a * a)
                a = nx * dz + nz * dx
                W[Q_SUMS + 13] += 0.5 * (ks * (dx * dx + dz * dz) + dk * a * a)
                a = ny * dz + nz * dy
                W[Q_SUMS + 14] += 0.5 * (ks * (dy * dy + dz * dz) + dk * a * a)
    return row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _law(W, nq, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0, r0):
    """:func:`_block_law` of a gathered block, compiled for each case of its flags."""
    if uniform:
        if track_energy:
            _block_law(W, nq, dt, beta, overlap_limit, True, True, kn0, ks0, mu0, coh0, r0)
        elif beta == 0.0:
            _block_law(W, nq, dt, beta, overlap_limit, False, True, kn0, ks0, mu0, coh0, r0, False)
        else:
            _block_law(W, nq, dt, beta, overlap_limit, False, True, kn0, ks0, mu0, coh0, r0)
    elif track_energy:
        _block_law(W, nq, dt, beta, overlap_limit, True, False, kn0, ks0, mu0, coh0, r0)
    else:
        _block_law(W, nq, dt, beta, overlap_limit, False, False, kn0, ks0, mu0, coh0, r0)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _block(W, WK, nq, start, pj, P, out, bad, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0, r0, row,
           fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp, store):
    """The law of a gathered block (:func:`_law`) and its scatter."""
    _law(W, nq, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0, r0)
    return _block_scatter(W, WK, nq, start, pj, P, out, bad, track_energy, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp,
                          store, 0, uniform)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _block_cell(W, WK, nq, start, pj, P, out, bad, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0,
                r0, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp, store, sums):
    """:func:`_block` in the deforming cell, the cell's sums (``sums`` ≥ 1) with the scatter."""
    _law(W, nq, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0, r0)
    return _block_scatter(W, WK, nq, start, pj, P, out, bad, track_energy, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric,
                          e_damp, store, sums, uniform, kn0, ks0)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def sphere_pairs_range(i0, i1, D, dtype, start, pj, pimg, P, SHIFT, KN, KS, MU, COH, dt, beta, out, energy,
                       track_energy, overlap_limit, bad, W, WK, store=True):
    """Forces of the neighbour pairs of spheres i0 ≤ i < i1 (half list, j > i; the image
    of j shifted by ``SHIFT[pimg[k]]`` in a periodic box).  ``bad[0]`` receives 1 + the
    index of a pair whose overlap exceeds ``overlap_limit`` × the smaller radius.

    The pairs in contact are gathered into the scratch ``W`` (NQ·PB floats) and ``WK``
    (PB pair indices) a block of PB at a time, the law is applied to the block
    in one loop without branches (SIMD) and the results are scattered in the list's
    order, so that the sums, and the results, are those of one pair after the other.
    ``store`` false: the pairs' normal forces, an output no step reads, are not written
    (the cycle writes them on a call's last step, :func:`balldem.spheres.cycle.run_cycles`)."""
    _pairs(i0, i1, D, dtype, start, pj, pimg, P, SHIFT, KN, KS, MU, COH, dt, beta, out, energy, track_energy,
           overlap_limit, bad, W, WK, False, SHIFT, SHIFT[0], 0, store)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def cell_pairs_blocked(i0, i1, D, dtype, start, pj, pimg, P, SHIFT, KN, KS, MU, COH, dt, beta, out, energy,
                       track_energy, overlap_limit, bad, W, WK, L, csum, sums, store=True):
    """:func:`sphere_pairs_range` in the deforming periodic cell (:mod:`balldem.spheres.cellkernels`):
    the relative velocity gains the mean field L·d (velocities are fluctuations; also in
    the turn of the normal, d_old = d − (Δu + L·d)Δt).  ``sums`` ≥ 1: ``csum`` receives the
    Love–Weber sums Σ d_a f_b of the elastic forces on the second sphere (for the
    controller and the cell's work); 2: also the affine stiffness sums of the six
    components that :func:`balldem.spheres.cellkernels.cell_control` reads.  The same
    operations in the same order as the pair-by-pair kernel it replaced
    (``cellkernels.cell_pairs_range`` up to commit eb3bbf6), so the same results bit for
    bit (tests/spheres/test_pinned_states.py, the cell under mixed control)."""
    _pairs(i0, i1, D, dtype, start, pj, pimg, P, SHIFT, KN, KS, MU, COH, dt, beta, out, energy, track_energy,
           overlap_limit, bad, W, WK, True, L, csum, sums, store)


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def _pairs(i0, i1, D, dtype, start, pj, pimg, P, SHIFT, KN, KS, MU, COH, dt, beta, out, energy, track_energy,
           overlap_limit, bad, W, WK, moving, L, csum, sums, store):
    """The body of :func:`sphere_pairs_range` (``moving`` false) and of :func:`cell_pairs_blocked`."""
    e_fric = 0.0
    e_damp = 0.0
    row = np.uint64(i0)  # the row of the sums fxi … mzi (a row's pairs follow those of the rows before)
    fxi = 0.0
    fyi = 0.0
    fzi = 0.0
    mxi = 0.0
    myi = 0.0
    mzi = 0.0
    nq = np.uint64(0)
    # one type of pair (one material): its constants, not a gather per pair
    uniform = KN.shape[0] == 1 and KN.shape[1] == 1
    kn0 = KN[0, 0]
    ks0 = KS[0, 0]
    mu0 = MU[0, 0]
    coh0 = COH[0, 0]
    # (one type, one radius: Model.set_type sets a type's radius on all its spheres)
    r0 = D[RADIUS, i0] if i1 > i0 else 0.0
    # the image table flat (the shift of code c at 3c: its address without a multiply by a stride)
    SH = SHIFT.reshape(SHIFT.size)
    centre = np.uint64(0)
    for c in range(SHIFT.shape[0]):
        if SHIFT[c, 0] == 0.0 and SHIFT[c, 1] == 0.0 and SHIFT[c, 2] == 0.0:
            centre = np.uint64(c)
            break
    # the deforming cell's L, read once (the compiler cannot tell that the stores leave it alone)
    l00 = l01 = l02 = l10 = l11 = l12 = l20 = l21 = l22 = 0.0
    if moving:
        l00 = L[0, 0]
        l01 = L[0, 1]
        l02 = L[0, 2]
        l10 = L[1, 0]
        l11 = L[1, 1]
        l12 = L[1, 2]
        l20 = L[2, 0]
        l21 = L[2, 1]
        l22 = L[2, 2]
        if sums > 0:
            for q in range(NSUMS_W):
                W[Q_SUMS + q] = 0.0
    # every index unsigned: numba indexes with it without the negative-index wraparound
    for i in range(np.uint64(i0), np.uint64(i1)):
        k0 = np.uint64(start[i])
        k1 = np.uint64(start[i + U1])
        if k0 == k1:
            continue
        xi = D[X, i]
        yi = D[Y, i]
        zi = D[Z, i]
        ri = D[RADIUS, i]
        vxi = D[VX, i]
        vyi = D[VY, i]
        vzi = D[VZ, i]
        wxi = D[WX, i]
        wyi = D[WY, i]
        wzi = D[WZ, i]
        ti = dtype[i]
        for k in range(k0, k1):
            j = np.uint64(pj[k])
            img = np.uint64(pimg[k])
            if img == centre:
                dx = D[X, j] - xi
                dy = D[Y, j] - yi
                dz = D[Z, j] - zi
            else:
                c = np.uint64(3) * img
                dx = D[X, j] + SH[c] - xi
                dy = D[Y, j] + SH[c + U1] - yi
                dz = D[Z, j] + SH[c + np.uint64(2)] - zi
            rj = r0 if uniform else D[RADIUS, j]
            rs = ri + rj
            d2 = dx * dx + dy * dy + dz * dz
            if d2 >= rs * rs:
                P[P_FSX, k] = 0.0
                P[P_FSY, k] = 0.0
                P[P_FSZ, k] = 0.0
                if store:
                    P[P_FN, k] = 0.0
                continue
            if not uniform:
                tj = dtype[j]
                W[Q_KN + nq] = KN[ti, tj]
                W[Q_KS + nq] = KS[ti, tj]
                W[Q_MU + nq] = MU[ti, tj]
                W[Q_COH + nq] = COH[ti, tj]
            W[Q_DX + nq] = dx
            W[Q_DY + nq] = dy
            W[Q_DZ + nq] = dz
            if not uniform:
                W[Q_RI + nq] = ri
                W[Q_RJ + nq] = rj
            if moving:
                # the fluctuations' difference plus the mean field's L·d
                W[Q_DVX + nq] = D[VX, j] - vxi + l00 * dx + l01 * dy + l02 * dz
                W[Q_DVY + nq] = D[VY, j] - vyi + l10 * dx + l11 * dy + l12 * dz
                W[Q_DVZ + nq] = D[VZ, j] - vzi + l20 * dx + l21 * dy + l22 * dz
            else:
                W[Q_DVX + nq] = D[VX, j] - vxi
                W[Q_DVY + nq] = D[VY, j] - vyi
                W[Q_DVZ + nq] = D[VZ, j] - vzi
            if uniform:
                # the law needs only ω_i + ω_j (the lever arms are equal)
                W[Q_WJX + nq] = wxi + D[WX, j]
                W[Q_WJY + nq] = wyi + D[WY, j]
                W[Q_WJZ + nq] = wzi + D[WZ, j]
            else:
                W[Q_WIX + nq] = wxi
                W[Q_WIY + nq] = wyi
                W[Q_WIZ + nq] = wzi
                W[Q_WJX + nq] = D[WX, j]
                W[Q_WJY + nq] = D[WY, j]
                W[Q_WJZ + nq] = D[WZ, j]
            W[Q_FSX + nq] = P[P_FSX, k]
            W[Q_FSY + nq] = P[P_FSY, k]
            W[Q_FSZ + nq] = P[P_FSZ, k]
            WK[nq] = k
            nq += U1
            if nq == PB:
                if moving:
                    row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp = _block_cell(
                        W, WK, nq, start, pj, P, out, bad, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0,
                        coh0, r0, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp, store, sums)
                else:
                    row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp = _block(
                        W, WK, nq, start, pj, P, out, bad, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0,
                        coh0, r0, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp, store)
                nq = np.uint64(0)
    if nq > 0:
        if moving:
            row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp = _block_cell(
                W, WK, nq, start, pj, P, out, bad, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0,
                r0, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp, store, sums)
        else:
            row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp = _block(
                W, WK, nq, start, pj, P, out, bad, dt, beta, overlap_limit, track_energy, uniform, kn0, ks0, mu0, coh0,
                r0, row, fxi, fyi, fzi, mxi, myi, mzi, e_fric, e_damp, store)
    if row < np.uint64(i1):
        out[0, row] += fxi
        out[1, row] += fyi
        out[2, row] += fzi
        out[3, row] += mxi
        out[4, row] += myi
        out[5, row] += mzi
    if moving and sums > 0:
        for q in range(NSUMS_W):
            csum[q] += W[Q_SUMS + q]
    if track_energy:
        energy[E_FRICTION] += e_fric
        energy[E_CONTACT_DAMPING] += e_damp


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath={"nsz", "contract"})
def sphere_walls(D, dtype, wtype, WL, wc_sphere, wc_wall, WP, KN, KS, MU, COH, dt, beta, out, energy, track_energy,
                 overlap_limit, bad):
    """Forces of the sphere–wall candidates.  A wall is an infinite plane through p with
    unit normal n towards the spheres, translating with velocity v_w (no spin): a
    sphere of radius r at signed distance h = (x − p)·n overlaps it by U = r − h.  The
    same law as the pairs with the wall as body i (a_i = 0, ω_i = 0; its normal does not
    turn, so only the twist carries the shear force).  Reactions are summed on the walls;
    the work the walls do on the spheres goes to E_WALL_WORK."""
    e_fric = 0.0
    e_damp = 0.0
    e_work = 0.0
    for k in range(wc_sphere.shape[0]):
        i = wc_sphere[k]
        w = wc_wall[k]
        nx = WL[W_NX, w]
        ny = WL[W_NY, w]
        nz = WL[W_NZ, w]
        ri = D[RADIUS, i]
        h = (D[X, i] - WL[W_PX, w]) * nx + (D[Y, i] - WL[W_PY, w]) * ny + (D[Z, i] - WL[W_PZ, w]) * nz
        if h >= ri:
            WP[P_FSX, k] = 0.0
            WP[P_FSY, k] = 0.0
            WP[P_FSZ, k] = 0.0
            WP[P_FN, k] = 0.0
            continue
        u = ri - h
        ti = dtype[i]
        tw_ = wtype[w]
        kn = KN[ti, tw_]
        ks = KS[ti, tw_]
        a = ri - 0.5 * u
        wx = D[WX, i]
        wy = D[WY, i]
        wz = D[WZ, i]
        # sphere contact point velocity v + ω × (−a n), relative to the wall's
        vx = D[VX, i] - a * (wy * nz - wz * ny) - WL[W_VX, w]
        vy = D[VY, i] - a * (wz * nx - wx * nz) - WL[W_VY, w]
        vz = D[VZ, i] - a * (wx * ny - wy * nx) - WL[W_VZ, w]
        vn = vx * nx + vy * ny + vz * nz
        vtx = vx - vn * nx
        vty = vy - vn * ny
        vtz = vz - vn * nz
        tw = 0.5 * dt * (wx * nx + wy * ny + wz * nz)
        fsx, fsy, fsz = shear_update(WP[P_FSX, k], WP[P_FSY, k], WP[P_FSZ, k], 0.0, 0.0, 0.0, tw, nx, ny, nz,
                                     vtx, vty, vtz, ks, dt)
        fn = kn * u
        fsx, fsy, fsz, ftx, fty, ftz, de, sliding = coulomb(fsx, fsy, fsz, MU[ti, tw_] * fn + COH[ti, tw_], ks,
                                                            vtx, vty, vtz, beta, track_energy)
        WP[P_FSX, k] = fsx
        WP[P_FSY, k] = fsy
        WP[P_FSZ, k] = fsz
        WP[P_FN, k] = fn
        fnt = fn - beta * kn * vn
        if track_energy:
            e_fric += de
            e_damp += beta * kn * vn * vn * dt
            if not sliding:
                e_damp += beta * ks * (vtx * vtx + vty * vty + vtz * vtz) * dt
        if u > overlap_limit * ri:
            bad[0] = -(k + 1)
        fx = fnt * nx + ftx
        fy = fnt * ny + fty
        fz = fnt * nz + ftz
        out[0, i] += fx
        out[1, i] += fy
        out[2, i] += fz
        out[3, i] -= a * (ny * ftz - nz * fty)
        out[4, i] -= a * (nz * ftx - nx * ftz)
        out[5, i] -= a * (nx * fty - ny * ftx)
        WL[W_FX, w] -= fx
        WL[W_FY, w] -= fy
        WL[W_FZ, w] -= fz
        if track_energy:
            e_work += (fx * WL[W_VX, w] + fy * WL[W_VY, w] + fz * WL[W_VZ, w]) * dt
    if track_energy:
        energy[E_FRICTION] += e_fric
        energy[E_CONTACT_DAMPING] += e_damp
        energy[E_WALL_WORK] += e_work
