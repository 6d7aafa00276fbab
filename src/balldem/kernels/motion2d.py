"""The motion of the discs, step 3 of the cycle (:mod:`balldem.kernels.cycle2d`), compiled.

Central differences with Rayleigh mass-proportional (global) damping α (Cundall &
Strack 1979, eqs 9–10),

    v(t+Δt/2) = [v(t−Δt/2)(1 − αΔt/2) + (F/m + g)Δt] / (1 + αΔt/2),   x(t+Δt) = x(t) + v(t+Δt/2)Δt,

the same for spin with the moment of inertia; optionally the local non-viscous damping of
PFC/YADE, ``F ← F − α_l |F| sign(v)`` per component (Cundall 1987).  In a periodic cell
the velocities are fluctuations u about the mean field L·x and a disc moves by
x ← x + (u + L·x)Δt (:mod:`balldem.kernels.cell2d`).

Two forms of one arithmetic (the per-disc helpers below are shared, so each disc's new
state is the same bit for bit whichever form runs):

* :func:`_strip_motion`, the usual one: the discs in blocks of :data:`BLOCK`, each block
  through two loops, the velocities then the positions, each with few enough rows of the
  disc array that the compiler vectorises it (its memory checks), the block staying in the
  level-1 cache between them;
* :func:`_summing_motion`, one scalar loop with the energy terms (energy tracking) and
  the fluctuations stored (the compiled history reads them): floating-point sums taken
  disc after disc, which a vectorised loop would take in another order.

In both, the loop index is unsigned: it removes numba's negative-index wrap-around from
every load and store, which kept the loops from vectorising.
"""

import numpy as np
from numba import njit

from balldem.kernels.cell2d import fluctuation, total_velocity
from balldem.kernels.intrinsics import float_of_bits, ordered_bits
from balldem.kernels.layout import (
    APPLIED_FX, APPLIED_FY, APPLIED_MOMENT, FIX_SPIN, FIX_X, FIX_Y, FX, FY, INV_INERTIA, INV_MASS, MOMENT, ROT, SPIN,
    VX, VX_TOTAL, VY, VY_TOTAL, X, X_REF, Y, Y_REF,
)

#: discs a block of the vectorised motion: its rows (19 × 8 bytes a disc) fit the level-1 cache
BLOCK = 256
_FAST = {"nsz", "contract"}

#: the cell matrices the box's motion is given and never reads (a constant: no allocation per call)
_NO_CELL = np.zeros((2, 2))


@njit(cache=True, inline="always")
def _sign(v):
    """sign(v) ∈ {−1, 0, 1} as two selects, without branches (numpy's sign branches, and the
    signs of a packing's small velocities are a coin toss for the branch predictor); 0 for NaN,
    where numpy's is NaN (the velocity itself is then NaN, and the step stops on it)."""
    return (1.0 if v > 0.0 else 0.0) - (1.0 if v < 0.0 else 0.0)


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _forces(i, D, F, nt, nforce):
    """The force and moment on disc i, applied plus the threads' buffers (which are zeroed),
    stored in the rows FX, FY, MOMENT; ``nforce`` (a constant) 1 or 2 sums that many buffers
    (unrolled: the loop stays innermost, which its vectorisation needs), −1 sums ``nt`` in a
    loop."""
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
    return fx, fy, mz


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _new_velocity(fx, fy, mz, vx, vy, w, im, ii, flags, c1, c2, local_damping, gx, gy):
    """The velocity and spin at t + Δt/2 from those at t − Δt/2 (c1 = (1 − αΔt/2)/(1 + αΔt/2),
    c2 = Δt/(1 + αΔt/2)), zero on the fixed components; local damping when
    ``local_damping`` > 0 (it acts on the whole unbalanced force, gravity included)."""
    ax = gx
    ay = gy
    if local_damping > 0.0:
        fx += gx / im
        fy += gy / im
        ax = 0.0
        ay = 0.0
        fx -= local_damping * abs(fx) * _sign(vx)
        fy -= local_damping * abs(fy) * _sign(vy)
        mz -= local_damping * abs(mz) * _sign(w)
    nvx = 0.0 if flags & FIX_X else c1 * vx + c2 * (fx * im + ax)
    nvy = 0.0 if flags & FIX_Y else c1 * vy + c2 * (fy * im + ay)
    nw = 0.0 if flags & FIX_SPIN else c1 * w + c2 * mz * ii
    return nvx, nvy, nw


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _cell_position(xo, yo, nvx, nvy, dt, l00, l01, l10, l11):
    """x + (u + L·x)Δt: the fluctuation and the mean field, two fused multiply-adds a component."""
    return xo + ((nvx + l00 * xo) + l01 * yo) * dt, yo + ((nvy + l10 * xo) + l11 * yo) * dt


@njit(cache=True, inline="always")
def _cell_matrices(Lc, Lp, Fc):
    """The cell's matrices as twelve numbers (L of this step, L of the contact pass, the
    deformation since the build), read once: the compiler can't tell the disc array's stores
    from them, and would reload them for every disc."""
    return (Lc[0, 0], Lc[0, 1], Lc[1, 0], Lc[1, 1], Lp[0, 0], Lp[0, 1], Lp[1, 0], Lp[1, 1],
            Fc[0, 0], Fc[0, 1], Fc[1, 0], Fc[1, 1])


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _moved_bits(i, x, y, D, periodic, f00, f01, f10, f11):
    """The squared displacement of disc i (now at x, y) since the last neighbour build, as
    :func:`~balldem.kernels.intrinsics.ordered_bits` (an integer maximum of them is the
    maximum of the squares, and vectorises); in the cell from its reference position carried
    by the cell's deformation since the build, F·x_ref, so that it is the fluctuations'."""
    xr = D[X_REF, i]
    yr = D[Y_REF, i]
    if periodic:
        ddx = (x - f00 * xr) - f01 * yr
        ddy = (y - f10 * xr) - f11 * yr
    else:
        ddx = x - xr
        ddy = y - yr
    return ordered_bits(ddx * ddx + ddy * ddy)


@njit(cache=True, inline="always")
def _bad(x, y, nw, xmin, xmax, ymin, ymax):
    """One test for both stops (NaN fails every comparison; the bounds are finite, ±1e300
    when the working space is no bound, so an infinite x or y fails it too): which of them,
    :func:`_stops` tells after the loop."""
    return not ((x >= xmin) & (x <= xmax) & (y >= ymin) & (y <= ymax) & (abs(nw) < 1e300))


@njit(cache=True)
def _stops(i0, i1, D, xmin, xmax, ymin, ymax, dbits, flagged):
    """After a loop over discs i0 ≤ i < i1: (the largest squared displacement, from its bits
    ``dbits``, or −1 − i for the first disc with a non-finite position or spin; the first disc
    outside the working space, or −1).  Where the loop flagged a disc (:func:`_bad`) the discs
    are looked at again, in the loop's order."""
    if flagged:
        for i in range(i0, i1):
            if not (abs(D[X, i]) + abs(D[Y, i]) + abs(D[SPIN, i]) < 1e300):
                return -1.0 - i, -1
        for i in range(i0, i1):
            x = D[X, i]
            y = D[Y, i]
            if not (x >= xmin and x <= xmax and y >= ymin and y <= ymax):
                return float_of_bits(dbits), i
    return float_of_bits(dbits), -1


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath=_FAST)
def box_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, track_energy, xmin, xmax,
               ymin, ymax):
    """The motion of discs i0 ≤ i < i1 outside a periodic cell (its own compiled function, so
    that the cell's loops do not change how the box's is compiled).  Returns (the largest
    squared displacement since the last neighbour build, or −1 − i at a non-finite value of
    disc i; the energy terms: global damping, applied work, gravity work; the first disc
    whose new centre lies outside the working space xmin ≤ x ≤ xmax, ymin ≤ y ≤ ymax, −1:
    none; and the cell's sums of :func:`cell_motion`, here zero).  Every disc is updated
    either way, so the cycle completes."""
    if track_energy:
        return _summing_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, True, xmin, xmax,
                               ymin, ymax, False, _NO_CELL, _NO_CELL, _NO_CELL, 0, True)
    return _strip_for_threads(i0, i1, D, fix, F, nt, dt, c1, c2, local_damping, gx, gy, xmin, xmax, ymin, ymax, False,
                              _NO_CELL, _NO_CELL, _NO_CELL, 0)


@njit(cache=True, boundscheck=False, error_model="numpy", fastmath=_FAST)
def cell_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, energy, track_energy, xmin, xmax,
                ymin, ymax, Lc, Fc, Lp, disc_stress, store_u):
    """:func:`box_motion` in a periodic cell: the discs also follow the cell's mean field,
    x ← x + (u + L·x)Δt (``Lc``: the L of this step), their reference positions with it
    (F·x_ref, ``Fc`` the cell's deformation since the build: the rebuild test sees the
    fluctuations alone).  The state read and stored is the total velocity w = u + L·x
    (u = w − L_p·x read with ``Lp``, the L of the last step, the contact pass's); u itself
    is stored only with ``store_u`` (for the compiled history, which reads it).  Returned
    last, the discs' shares of the cell's sums (:func:`~balldem.kernels.cell2d.cell_pairs_range`
    sums the image pairs' shares; x_i the positions of this cycle's contact pass, F_i the
    forces): with energy tracking the mean field's power Σ_i F_i·(L_p·x_i), and with
    ``disc_stress`` Σ_i x_i ⊗ F_i (xx, xy, yx, yy)."""
    if track_energy or store_u:
        return _summing_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, track_energy, xmin,
                               xmax, ymin, ymax, True, Lc, Fc, Lp, disc_stress, store_u)
    return _strip_for_threads(i0, i1, D, fix, F, nt, dt, c1, c2, local_damping, gx, gy, xmin, xmax, ymin, ymax, True,
                              Lc, Fc, Lp, disc_stress)


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _strip_for_threads(i0, i1, D, fix, F, nt, dt, c1, c2, local_damping, gx, gy, xmin, xmax, ymin, ymax, periodic, Lc,
                       Fc, Lp, disc_stress):
    """:func:`_strip_motion` compiled for the number of force buffers: one and two summed
    inline (constants), more in a loop."""
    if nt == 1:
        return _strip_motion(i0, i1, D, fix, F, 1, dt, c1, c2, local_damping, gx, gy, xmin, xmax, ymin, ymax,
                             periodic, Lc, Fc, Lp, disc_stress, 1)
    if nt == 2:
        return _strip_motion(i0, i1, D, fix, F, 2, dt, c1, c2, local_damping, gx, gy, xmin, xmax, ymin, ymax,
                             periodic, Lc, Fc, Lp, disc_stress, 2)
    return _strip_motion(i0, i1, D, fix, F, nt, dt, c1, c2, local_damping, gx, gy, xmin, xmax, ymin, ymax, periodic,
                         Lc, Fc, Lp, disc_stress, -1)


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _block_velocities(b0, b1, D, fix, F, nt, nforce, c1, c2, local_damping, gx, gy, periodic, p00, p01, p10, p11,
                      su, sv):
    """The velocities of discs b0 ≤ i < b1: in a box into the rows VX, VY, in the cell into
    the block's scratch ``su``, ``sv`` (the fluctuations, which the positions' loop reads)."""
    for i in range(np.uint64(b0), np.uint64(b1)):
        fx, fy, mz = _forces(i, D, F, nt, nforce)
        if periodic:
            vx, vy = fluctuation(D[VX_TOTAL, i], D[VY_TOTAL, i], D[X, i], D[Y, i], p00, p01, p10, p11)
        else:
            vx = D[VX, i]
            vy = D[VY, i]
        nvx, nvy, nw = _new_velocity(fx, fy, mz, vx, vy, D[SPIN, i], D[INV_MASS, i], D[INV_INERTIA, i], fix[i], c1,
                                     c2, local_damping, gx, gy)
        D[SPIN, i] = nw
        if periodic:
            su[i - np.uint64(b0)] = nvx
            sv[i - np.uint64(b0)] = nvy
        else:
            D[VX, i] = nvx
            D[VY, i] = nvy


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _block_positions(b0, b1, D, dt, periodic, l00, l01, l10, l11, f00, f01, f10, f11, xmin, xmax, ymin, ymax, su, sv,
                     dbits, flagged):
    """The positions of discs b0 ≤ i < b1 from the velocities :func:`_block_velocities` left
    (in the cell also the total velocities w = u + L·x), the largest squared displacement
    since the build (``dbits``: an integer maximum of the squares' bits, which are ordered
    as the numbers for non-negative ones, and which the compiler vectorises where a
    floating-point maximum needs the no-NaN assumption) and the flag of the stops."""
    for i in range(np.uint64(b0), np.uint64(b1)):
        xo = D[X, i]
        yo = D[Y, i]
        nw = D[SPIN, i]
        if periodic:
            nvx = su[i - np.uint64(b0)]
            nvy = sv[i - np.uint64(b0)]
            x, y = _cell_position(xo, yo, nvx, nvy, dt, l00, l01, l10, l11)
            D[VX_TOTAL, i], D[VY_TOTAL, i] = total_velocity(nvx, nvy, x, y, l00, l01, l10, l11)
        else:
            x = xo + D[VX, i] * dt
            y = yo + D[VY, i] * dt
        D[X, i] = x
        D[Y, i] = y
        D[ROT, i] += nw * dt
        flagged |= _bad(x, y, nw, xmin, xmax, ymin, ymax)
        dbits = max(dbits, _moved_bits(i, x, y, D, periodic, f00, f01, f10, f11))
    return dbits, flagged


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _strip_motion(i0, i1, D, fix, F, nt, dt, c1, c2, local_damping, gx, gy, xmin, xmax, ymin, ymax, periodic, Lc, Fc,
                  Lp, disc_stress, nforce):
    """The vectorised form (module docstring), ``periodic`` and ``nforce`` constants; with
    ``disc_stress`` each block's Σ x_i ⊗ F_i is summed between its two loops, disc after
    disc (scalar, the order of :func:`_summing_motion`).  With three threads and more
    (``nforce`` −1) the velocities' loop sums the buffers in a loop and stays scalar (a
    pass a buffer beforehand, vectorised, was slower: 11.2 against 7.4 ns a disc at three
    buffers); the positions' loop is vectorised still."""
    l00, l01, l10, l11, p00, p01, p10, p11, f00, f01, f10, f11 = _cell_matrices(Lc, Lp, Fc)
    su = np.empty(BLOCK)
    sv = np.empty(BLOCK)
    dbits = np.int64(0)
    flagged = False
    sxx = 0.0
    sxy = 0.0
    syx = 0.0
    syy = 0.0
    for b0 in range(i0, i1, BLOCK):
        b1 = min(b0 + BLOCK, i1)
        _block_velocities(b0, b1, D, fix, F, nt, nforce, c1, c2, local_damping, gx, gy, periodic, p00, p01, p10, p11,
                          su, sv)
        if periodic and disc_stress:
            for i in range(np.uint64(b0), np.uint64(b1)):
                xo = D[X, i]
                yo = D[Y, i]
                sxx += xo * D[FX, i]
                sxy += xo * D[FY, i]
                syx += yo * D[FX, i]
                syy += yo * D[FY, i]
        dbits, flagged = _block_positions(b0, b1, D, dt, periodic, l00, l01, l10, l11, f00, f01, f10, f11, xmin, xmax,
                                          ymin, ymax, su, sv, dbits, flagged)
    dmax, outside = _stops(i0, i1, D, xmin, xmax, ymin, ymax, dbits, flagged)
    return dmax, 0.0, 0.0, 0.0, outside, 0.0, sxx, sxy, syx, syy


@njit(cache=True, inline="always", boundscheck=False, error_model="numpy", fastmath=_FAST)
def _summing_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, gx, gy, track_energy, xmin, xmax, ymin,
                    ymax, periodic, Lc, Fc, Lp, disc_stress, store_u):
    """The scalar form (module docstring): one loop, the energy terms and the cell's sums
    taken disc after disc, u stored with ``store_u``."""
    dbits = np.int64(0)
    flagged = False
    power = 0.0
    sxx = 0.0
    sxy = 0.0
    syx = 0.0
    syy = 0.0
    l00, l01, l10, l11, p00, p01, p10, p11, f00, f01, f10, f11 = _cell_matrices(Lc, Lp, Fc)
    e_glob = 0.0
    e_app = 0.0
    e_grav = 0.0
    for i in range(np.uint64(i0), np.uint64(i1)):
        fx, fy, mz = _forces(i, D, F, nt, -1)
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
        nvx, nvy, nw = _new_velocity(fx, fy, mz, vx, vy, w, im, ii, fix[i], c1, c2, local_damping, gx, gy)
        if store_u or not periodic:
            D[VX, i] = nvx
            D[VY, i] = nvy
        D[SPIN, i] = nw
        if periodic:
            x, y = _cell_position(xo, yo, nvx, nvy, dt, l00, l01, l10, l11)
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
        flagged |= _bad(x, y, nw, xmin, xmax, ymin, ymax)
        dbits = max(dbits, _moved_bits(i, x, y, D, periodic, f00, f01, f10, f11))
        if track_energy and im > 0.0:
            mx = 0.5 * (vx + nvx)
            my = 0.5 * (vy + nvy)
            mw = 0.5 * (w + nw)
            m = 1.0 / im
            inertia = 1.0 / ii
            # global damping: the α-terms of the update, power α m v² (v at mid-step)
            e_glob += alpha * (m * (mx * mx + my * my) + inertia * mw * mw) * dt
            if local_damping > 0.0:
                e_glob += local_damping * (abs((D[FX, i] + m * gx) * mx) + abs((D[FY, i] + m * gy) * my)
                                           + abs(D[MOMENT, i] * mw)) * dt
            e_app += (D[APPLIED_FX, i] * mx + D[APPLIED_FY, i] * my + D[APPLIED_MOMENT, i] * mw) * dt
            e_grav += m * (gx * mx + gy * my) * dt
    dmax, outside = _stops(i0, i1, D, xmin, xmax, ymin, ymax, dbits, flagged)
    return dmax, e_glob, e_app, e_grav, outside, power, sxx, sxy, syx, syy
