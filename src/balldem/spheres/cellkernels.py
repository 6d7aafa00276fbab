"""The deforming periodic cell of the sphere engine, compiled (issue 13, point 1): the
3-D sibling of :mod:`balldem.kernels.cell2d`, the same formulation with a 3 × 3 cell
matrix (docs/spheres.md, "The periodic cell").

The cell is the parallelepiped spanned by the columns a₁, a₂, a₃ of the cell matrix h
(x = h·s, s the fractional coordinates in [0, 1)³).  It deforms homogeneously with a
velocity gradient L, ḣ = L·h (the formulation of YADE's periodic cell: Šmilauer et al.,
*Yade documentation*, "Periodic boundary conditions", and its PeriTriaxController;
Thornton 2000's periodic cell):

* sphere velocities are **fluctuations** u about the mean field L·x: a sphere moves by
  x ← x + (u + L·x)Δt, so every contact sees the relative velocity Δu + L·d (d the
  branch vector, image included), and the damping acts on the fluctuation only;
* a pair is listed with the **image** k ∈ {−1, 0, 1}³ of its second sphere (the code
  9(k₁+1) + 3(k₂+1) + (k₃+1) of :mod:`balldem.spheres.layout`), so that its branch vector
  is d = x_j + h·k − x_i; the shift table h·k of the 27 codes is refreshed whenever h
  changes, so the pair kernel of the fixed box (:func:`balldem.spheres.contact.sphere_pairs_range`)
  serves the cell at rest unchanged.  The image is the minimum one, found on a grid in
  fractional coordinates by rounding the fractional difference s_j − s_i (exact for any
  shape of cell whose face-to-face widths exceed twice the reach 2 r_max + skin: the
  image within reach then has every abs(Δs_a) below ½);
* spheres are wrapped into the cell (s ← s − ⌊s⌋) when the list is rebuilt, and only
  then, so that the images of listed pairs stay valid between builds.

The stress the controller reads is the Love–Weber average over the cell volume det h
(thesis eq. 4.13), summed per thread in the contact pass (:func:`balldem.spheres.contact.cell_pairs_blocked`);
the controller (:func:`cell_control`) then sets L for the next step, component by
component (xx, yy, zz, xy, xz, yz).
"""

import numpy as np
from numba import njit

from balldem.kernels.neighbours2d import bin_order
from balldem.spheres.layout import NPAIR, RADIUS, X, X_REF, Y, Y_REF, Z, Z_REF
from balldem.spheres.neighbours import carry_pair_records, sort_row

#: the component modes of the mixed control
STRAIN_RATE, STRESS = 0, 1
#: the controlled components, in the kernels' order, and their (row, column) in the tensors
COMPONENTS = ("xx", "yy", "zz", "xy", "xz", "yz")
COMPONENT_A = (0, 1, 2, 0, 0, 1)
COMPONENT_B = (0, 1, 2, 1, 2, 2)
NCOMP = 6
#: per-thread sums of the contact pass: Σ d_a f_b (row-major, 9), then the affine
#: stiffness sums of the six components
S0 = 0
K0 = 9
NSUMS = 15
#: the cell's status vector: consecutive cycles within tolerance, the last measured
#: Σ d_a f_b / det h (9, row-major), the stiffnesses used (6)
C_WITHIN = 0
C_S0 = 1
C_K0 = 10
NSTATUS = 16
#: the affine stiffness of the controller's gain is summed every this many steps
STIFFNESS_EVERY = 16


@njit(cache=True)
def det3(h):
    return (h[0, 0] * (h[1, 1] * h[2, 2] - h[1, 2] * h[2, 1]) - h[0, 1] * (h[1, 0] * h[2, 2] - h[1, 2] * h[2, 0])
            + h[0, 2] * (h[1, 0] * h[2, 1] - h[1, 1] * h[2, 0]))


@njit(cache=True)
def inverse3(h):
    """h⁻¹ by the adjugate."""
    d = det3(h)
    r = np.empty((3, 3))
    r[0, 0] = (h[1, 1] * h[2, 2] - h[1, 2] * h[2, 1]) / d
    r[0, 1] = (h[0, 2] * h[2, 1] - h[0, 1] * h[2, 2]) / d
    r[0, 2] = (h[0, 1] * h[1, 2] - h[0, 2] * h[1, 1]) / d
    r[1, 0] = (h[1, 2] * h[2, 0] - h[1, 0] * h[2, 2]) / d
    r[1, 1] = (h[0, 0] * h[2, 2] - h[0, 2] * h[2, 0]) / d
    r[1, 2] = (h[0, 2] * h[1, 0] - h[0, 0] * h[1, 2]) / d
    r[2, 0] = (h[1, 0] * h[2, 1] - h[1, 1] * h[2, 0]) / d
    r[2, 1] = (h[0, 1] * h[2, 0] - h[0, 0] * h[2, 1]) / d
    r[2, 2] = (h[0, 0] * h[1, 1] - h[0, 1] * h[1, 0]) / d
    return r


@njit(cache=True)
def face_widths(h):
    """(3,) the distances between the opposite faces of the cell: width_a = abs(det h) /
    ‖a_b × a_c‖ (the faces of constant s_a are spanned by the other two columns)."""
    out = np.empty(3)
    vol = abs(det3(h))
    for a in range(3):
        b = (a + 1) % 3
        c = (a + 2) % 3
        cx = h[1, b] * h[2, c] - h[2, b] * h[1, c]
        cy = h[2, b] * h[0, c] - h[0, b] * h[2, c]
        cz = h[0, b] * h[1, c] - h[1, b] * h[0, c]
        out[a] = vol / np.sqrt(cx * cx + cy * cy + cz * cz)
    return out


@njit(cache=True)
def update_shift(h, shift):
    """The image table: shift[code] = h·k for the 27 codes 9(k₁+1) + 3(k₂+1) + (k₃+1)."""
    for code in range(27):
        k1 = code // 9 - 1
        k2 = (code // 3) % 3 - 1
        k3 = code % 3 - 1
        for a in range(3):
            shift[code, a] = h[a, 0] * k1 + h[a, 1] * k2 + h[a, 2] * k3


@njit(cache=True)
def wrap_into_cell(n, D, h):
    """Moves every sphere centre into the cell (s ← s − ⌊s⌋)."""
    hi = inverse3(h)
    for i in range(n):
        x = D[X, i]
        y = D[Y, i]
        z = D[Z, i]
        f1 = np.floor(hi[0, 0] * x + hi[0, 1] * y + hi[0, 2] * z)
        f2 = np.floor(hi[1, 0] * x + hi[1, 1] * y + hi[1, 2] * z)
        f3 = np.floor(hi[2, 0] * x + hi[2, 1] * y + hi[2, 2] * z)
        if f1 != 0.0 or f2 != 0.0 or f3 != 0.0:
            D[X, i] = x - h[0, 0] * f1 - h[0, 1] * f2 - h[0, 2] * f3
            D[Y, i] = y - h[1, 0] * f1 - h[1, 1] * f2 - h[1, 2] * f3
            D[Z, i] = z - h[2, 0] * f1 - h[2, 1] * f2 - h[2, 2] * f3


@njit(cache=True)
def _offsets(nb):
    """The distinct neighbour-bin offsets along one direction (with one or two bins
    the neighbours are the same bins)."""
    if nb == 1:
        return np.array([0])
    if nb == 2:
        return np.array([0, 1])
    return np.array([-1, 0, 1])


@njit(cache=True)
def _scan(n, D, h, S, skin, nb, cell_of, cell_start, order, start, pj, img, fill):
    o1 = _offsets(nb[0])
    o2 = _offsets(nb[1])
    o3 = _offsets(nb[2])
    for i in range(n):
        xi = D[X, i]
        yi = D[Y, i]
        zi = D[Z, i]
        ri = D[RADIUS, i]
        c = cell_of[i]
        c3 = c % nb[2]
        c2 = (c // nb[2]) % nb[1]
        c1 = c // (nb[2] * nb[1])
        m = start[i] if fill else 0
        for a in o1:
            g1 = (c1 + a) % nb[0]
            for b in o2:
                g2 = (c2 + b) % nb[1]
                for e in o3:
                    g3 = (c3 + e) % nb[2]
                    g = (g1 * nb[1] + g2) * nb[2] + g3
                    for q in range(cell_start[g], cell_start[g + 1]):
                        j = order[q]
                        if j <= i:
                            continue
                        # the minimum image: the fractional difference rounded away
                        k1 = -np.floor(S[0, j] - S[0, i] + 0.5)
                        k2 = -np.floor(S[1, j] - S[1, i] + 0.5)
                        k3 = -np.floor(S[2, j] - S[2, i] + 0.5)
                        dx = D[X, j] + h[0, 0] * k1 + h[0, 1] * k2 + h[0, 2] * k3 - xi
                        dy = D[Y, j] + h[1, 0] * k1 + h[1, 1] * k2 + h[1, 2] * k3 - yi
                        dz = D[Z, j] + h[2, 0] * k1 + h[2, 1] * k2 + h[2, 2] * k3 - zi
                        reach = ri + D[RADIUS, j] + skin
                        if dx * dx + dy * dy + dz * dz < reach * reach:
                            if fill:
                                pj[m] = j
                                img[m] = 9 * (int(k1) + 1) + 3 * (int(k2) + 1) + (int(k3) + 1)
                            m += 1
        if fill:
            sort_row(pj, img, start[i], m)
        else:
            start[i + 1] = m


@njit(cache=True)
def build_cell_pairs(n, D, h, skin, old_start, old_pj, old_P):
    """The CSR neighbour list of the periodic cell with the image code of each pair
    (after wrapping the spheres into the cell), the records of pairs in the old list
    carried over, the reference positions set.  The grid has bins at least
    2 r_max + skin wide across each pair of faces, capped near 4N bins."""
    wrap_into_cell(n, D, h)
    hi = inverse3(h)
    S = np.empty((3, n))
    rmax = 0.0
    for i in range(n):
        rmax = max(rmax, D[RADIUS, i])
        for a in range(3):
            S[a, i] = hi[a, 0] * D[X, i] + hi[a, 1] * D[Y, i] + hi[a, 2] * D[Z, i]
    widths = face_widths(h)
    size = 2.0 * rmax + skin
    nb = np.ones(3, np.int64)
    while True:
        for a in range(3):
            nb[a] = max(1, int(widths[a] / size))
        if nb[0] * nb[1] * nb[2] <= 4 * n + 64:
            break
        size *= 1.5
    ncell = nb[0] * nb[1] * nb[2]
    cell_of = np.empty(n, np.int64)
    for i in range(n):
        c = 0
        for a in range(3):
            k = int(S[a, i] * nb[a])
            k = min(max(k, 0), nb[a] - 1)
            c = c * nb[a] + k
        cell_of[i] = c
    counts, order = bin_order(cell_of, ncell)
    start = np.zeros(n + 1, np.int64)
    pj = np.empty(0, np.int32)
    img = np.empty(0, np.int8)
    _scan(n, D, h, S, skin, nb, cell_of, counts, order, start, pj, img, False)
    for i in range(n):
        start[i + 1] += start[i]
    pj = np.empty(start[n], np.int32)
    img = np.full(start[n], 13, np.int8)
    _scan(n, D, h, S, skin, nb, cell_of, counts, order, start, pj, img, True)
    P = carry_pair_records(n, old_start, old_pj, old_P, start, pj)
    for i in range(n):
        D[X_REF, i] = D[X, i]
        D[Y_REF, i] = D[Y, i]
        D[Z_REF, i] = D[Z, i]
    return start, pj, img, P


@njit(cache=True)
def affine_since_build(cell):
    """The largest relative displacement the cell's deformation since the last build can
    give two spheres a reach apart: ‖h·h_ref⁻¹ − I‖ × reach (the Frobenius norm bounds the
    operator norm)."""
    ri = inverse3(cell.h_ref)
    h = cell.h
    s = 0.0
    for a in range(3):
        for b in range(3):
            f = h[a, 0] * ri[0, b] + h[a, 1] * ri[1, b] + h[a, 2] * ri[2, b] - (1.0 if a == b else 0.0)
            s += f * f
    return np.sqrt(s) * cell.reach


@njit(cache=True)
def cell_control(cell, nt, dt, new_stiffness):
    """The mixed controller (after the contact pass, before the motion): reads the
    per-thread sums, sets the velocity gradient L of the coming step component by
    component, moves the cell (ḣ = L·h over the step, the image table with it) and
    returns the work the cell does on the spheres in this step.

    For a component c of xx, yy, zz, xy, xz, yz:

    * strain rate prescribed: L_c = −ε̇_c (compression positive, ε_ab tensorial and L
      symmetric, so the cell does not spin);
    * stress held: L_c = g·(σ_c − σ*_c)/(K_c Δt), abs(L_c) at most the cap, with K_c the
      affine stiffness of the contacts for that component,
      (1/V) Σ w (k_n a_n² + k_s ‖a_t‖²), a = E_c·d the affine displacement of the branch
      under the unit strain E_c (w = 1, or ½ for a shear), a_n = n·a, a_t = a − a_n n:
      the strain that removes the error if the spheres followed the cell, times the gain
      g < 1 (the derivation of PFC's servo gain, per component of the cell; YADE's
      PeriTriaxController uses the same stiffness estimate; as
      :func:`balldem.kernels.cell2d.cell_control`).  K = 0 (no contact) moves at the cap.

    K is summed every :data:`STIFFNESS_EVERY` steps (counted from the model's first
    step, so a restarted run sums on the same steps) and kept in between.  σ is the
    stress of this cycle's elastic forces, compression positive; the work is
    −V σ:L Δt.
    """
    h = cell.h
    L = cell.vel
    sums = cell.sums
    st = cell.status
    vol = det3(h)
    acc = np.zeros(NSUMS)
    for t in range(nt):
        for q in range(NSUMS):
            acc[q] += sums[t, q]
            sums[t, q] = 0.0
    for q in range(9):
        st[C_S0 + q] = acc[S0 + q] / vol
    if new_stiffness:
        for c in range(NCOMP):
            st[C_K0 + c] = acc[K0 + c] / vol
    cap = cell.max_rate
    if cap == 0.0:
        # the default cap, from the present cell (a function of the state alone)
        size = 0.0
        for b in range(3):
            size = max(size, np.sqrt(h[0, b] ** 2 + h[1, b] ** 2 + h[2, b] ** 2))
        cap = max(cell.cap_speed / size, cell.rate_floor)
    within = True
    work = 0.0
    for c in range(NCOMP):
        a = COMPONENT_A[c]
        b = COMPONENT_B[c]
        sigma = 0.5 * (st[C_S0 + 3 * a + b] + st[C_S0 + 3 * b + a])
        if cell.mode[c] == STRAIN_RATE:
            r = -cell.target[c]
        else:
            err = sigma - cell.target[c]
            if abs(err) > cell.tolerance * cell.scale:
                within = False
            k = st[C_K0 + c]
            if k > 0.0:
                r = cell.gain * err / (k * dt)
            else:
                r = cap if err > 0.0 else -cap
            if r > cap:
                r = cap
            elif r < -cap:
                r = -cap
        L[a, b] = r
        L[b, a] = r
        work -= (1.0 if a == b else 2.0) * sigma * r
    st[C_WITHIN] = st[C_WITHIN] + 1.0 if within else 0.0
    work *= vol * dt
    hn = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            hn[a, b] = h[a, b] + (L[a, 0] * h[0, b] + L[a, 1] * h[1, b] + L[a, 2] * h[2, b]) * dt
    for a in range(3):
        for b in range(3):
            h[a, b] = hn[a, b]
    update_shift(h, cell.shift)
    return work


assert NPAIR == 4
