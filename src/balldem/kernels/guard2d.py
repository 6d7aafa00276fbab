"""The energy guard's one pass over the state (see :mod:`balldem.model.guard`)."""

import numpy as np
from numba import njit

from balldem.kernels.contact2d import closest_point_on_wall
from balldem.kernels.layout import (
    APPLIED_FX, APPLIED_FY, APPLIED_MOMENT, INV_INERTIA, INV_MASS, RADIUS, ROT, SPIN, VX, VY, X, Y,
)


@njit(cache=True, boundscheck=False, error_model="numpy")
def energy_state(n, D, type_index, start, pj, image, h, pfs, WL, wc_disc, wc_wall, wc_fs, wall_type, KN, KS):
    """Returns (kinetic, strain, Σ m x, Σ m y, Σ applied force·position + moment·rotation).

    Kinetic: Σ ½ m v² + ½ I ω² with the velocities of the last half step.  Strain:
    the normal springs from the present overlaps, ½ k_n U², and the shear springs
    from the shear forces carried, F_s²/(2 k_s), over the listed disc pairs and
    disc–wall candidates that overlap now.  The two sums over positions give the
    work of gravity and of the (constant) applied loads between two passes exactly:
    g·Δ(Σ m x) and Δ(Σ F·x + M·θ).  In a periodic cell a pair's branch reaches the
    image of j (``image``, see :mod:`balldem.kernels.cell2d`)."""
    periodic = image.shape[1] > 0
    ke = 0.0
    mx = 0.0
    my = 0.0
    sa = 0.0
    for i in range(n):
        im = D[INV_MASS, i]
        if im > 0.0:
            m = 1.0 / im
            ke += m * (D[VX, i] * D[VX, i] + D[VY, i] * D[VY, i])
            mx += m * D[X, i]
            my += m * D[Y, i]
        ii = D[INV_INERTIA, i]
        if ii > 0.0:
            ke += D[SPIN, i] * D[SPIN, i] / ii
        sa += D[APPLIED_FX, i] * D[X, i] + D[APPLIED_FY, i] * D[Y, i] + D[APPLIED_MOMENT, i] * D[ROT, i]
    se = 0.0
    for i in range(n):
        xi = D[X, i]
        yi = D[Y, i]
        ri = D[RADIUS, i]
        ti = type_index[i]
        for k in range(start[i], start[i + 1]):
            j = pj[k]
            dx = D[X, j] - xi
            dy = D[Y, j] - yi
            if periodic:
                dx += h[0, 0] * image[0, k] + h[0, 1] * image[1, k]
                dy += h[1, 0] * image[0, k] + h[1, 1] * image[1, k]
            rs = ri + D[RADIUS, j]
            d2 = dx * dx + dy * dy
            if d2 >= rs * rs:
                continue
            u = rs - np.sqrt(d2)
            tj = type_index[j]
            se += KN[ti, tj] * u * u
            ks = KS[ti, tj]
            if ks > 0.0:
                se += pfs[k] * pfs[k] / ks
    for k in range(wc_disc.shape[0]):
        i = wc_disc[k]
        w = wc_wall[k]
        px, py = closest_point_on_wall(WL, w, D[X, i], D[Y, i])
        dx = D[X, i] - px
        dy = D[Y, i] - py
        d2 = dx * dx + dy * dy
        ri = D[RADIUS, i]
        if d2 >= ri * ri:
            continue
        u = ri - np.sqrt(d2)
        ti = type_index[i]
        tw = wall_type[w]
        se += KN[ti, tw] * u * u
        ks = KS[ti, tw]
        if ks > 0.0:
            se += wc_fs[k] * wc_fs[k] / ks
    return 0.5 * ke, 0.5 * se, mx, my, sa
