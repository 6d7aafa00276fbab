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
(thesis eq. 4.13), summed per thread in the contact pass (:func:`balldem.spheres.contact.cell_pairs_blocked`)
on the controller's steps, every :data:`CONTROL_EVERY` steps (and on every step while the
energy is tracked, for the cell's work); the controller (:func:`cell_control`, a
proportional-integral control of each held component with the gain of PFC's servo and
the stiffness estimate of YADE's PeriTriaxController) then sets L for the steps until the
next, component by component (xx, yy, zz, xy, xz, yz).  The design is the 2-D cell's
(:func:`balldem.kernels.cell2d.cell_control`).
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
#: the cell's status vector: cycles within tolerance (counted on the control steps), the
#: Σ d_a f_b / det h (9, row-major) of the last control step, the stiffnesses used (6), the
#: integral terms of the held components' rates (6), and the cell's work estimated from the
#: control steps while the energy is not tracked (the 2-D energy guard's estimate)
C_WITHIN = 0
C_S0 = 1
C_K0 = 10
C_I0 = 16
C_WORK_ESTIMATE = 22
NSTATUS = 23
#: the status vector of checkpoints written before the integral terms (those of the
#: controller that acted every step; :meth:`balldem.spheres.cell.SphereCell.from_state`)
NSTATUS_V1 = 16
#: the controller acts (and the contact pass sums the cell's stress) every this many steps by
#: default (``SphereCell.control_every``, M: a probe that must hold its stress through a
#: sudden change of stiffness, as at a lattice's yield, sets 1) ...
CONTROL_EVERY = 4
#: ... with an integral term of this fraction of its proportional term per control step ...
INTEGRAL_GAIN = 0.1
#: ... and sums the affine stiffness of its gain every this many control steps
STIFFNESS_EVERY_CONTROL = 4
#: (the steps of the default schedule: every 16)
STIFFNESS_EVERY = STIFFNESS_EVERY_CONTROL * CONTROL_EVERY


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
def cell_control(cell, nt, dt, sample, new_stiffness, track_energy):
    """The mixed controller, every step of a moving cell (after the contact pass, before
    the motion).  On its control steps (``sample``: every :data:`CONTROL_EVERY` = M
    steps, counted from the model's first step, so that a run split into calls or
    restarted from a checkpoint controls on the same steps) it reads the cell's stress
    from the per-thread sums of the contact pass and sets the velocity gradient L of the
    held components, which then acts until the next control step; on every step it sets
    the prescribed components, moves the cell (ḣ = L·h over the step, the image table
    with it) and returns the work the cell does on the spheres:

    * with the energy tracked (``track_energy``; the contact pass then sums the stress
      every step), −V σ:L Δt of this step, exact to the first order in Δt as the rest of
      the energy balance;
    * without, on the control steps the estimate −M Δt V σ:L for the M steps that L acts
      (the 2-D energy guard's estimate, :func:`balldem.kernels.cell2d.cell_control`), 0
      on the others.

    σ is the Love–Weber stress Σ_c d ⊗ f / det h (thesis eq. 4.13) of this step's
    elastic contact forces, compression positive
    (:func:`balldem.spheres.contact.cell_pairs_blocked`; that of
    :func:`balldem.spheres.measure.stress_tensor` to round-off).  For a component c of
    xx, yy, zz, xy, xz, yz:

    * **strain rate prescribed:** L_c = −ε̇_c (compression positive, ε_ab tensorial and
      L symmetric, so the cell does not spin);
    * **stress held:** L_c = p + i, abs(L_c) at most the cap.  The proportional term is
      p = g·(σ_c − σ*_c)/(K_c M Δt), K_c the affine stiffness of the contacts for that
      component, (1/V) Σ w (k_n a_n² + k_s ‖a_t‖²), a = E_c·d the affine displacement of
      the branch under the unit strain E_c (w = 1, or ½ for a shear), a_n = n·a,
      a_t = a − a_n n: over the M steps it acts, the strain that removes the error if
      the spheres followed the cell, times the gain g < 1.  This is the derivation of
      PFC's servo gain (the PFC manual's servo-controlled wall, velocity
      g·ΔF/(k_n N_c Δt), applied per component of the cell) with the stiffness estimate
      of YADE's PeriTriaxController (Šmilauer et al., *Yade documentation*, "Periodic
      boundary conditions"), as :func:`balldem.kernels.cell2d.cell_control`.  K = 0 (no
      contact) moves at the cap.  The integral term, i ← i + γ p on each control step
      (γ the cell's ``integral_gain``, default :data:`INTEGRAL_GAIN`), bounded by the
      cap, supplies the rate a steady loading needs (a held face following the
      dilatancy of a prescribed one), so that no steady error is needed to make it: a
      proportional-integral control in velocity form.  It is not added to while the
      rate is held at the cap in the direction it would push (no wind-up during a
      compaction from a loose gas, whose rate stays at the cap until the packing jams).

    **Stability.**  The spheres move with the cell (the mean field), so the stress
    answers an affine step at once; the non-affine relaxation only softens the answer,
    by a factor 0 < s ≤ 1.  The controller sits before the motion, so the rate set from a
    control step's stress acts on the next M steps and the next control step's stress
    has seen all of them (the 2-D cycle's controller runs after the motion, one step
    later).  In units of the error, u = K M Δt L, one control interval is e₊ = e − s u,
    u = g e + I, I ← I + γ g e: with a = s g the characteristic polynomial is
    z² − (2 − (1 + γ) a) z + (1 − a), whose roots lie inside the unit circle for
    0 < a < 4/(2 + γ) = 1.90 (Jury's test: P(1) = γ a, P(−1) = 4 − (2 + γ) a) and are
    real and positive, the error decaying without overshoot, for
    4γ/(1 + γ)² ≈ 0.33 ≤ a < 1.  Without the integral term (γ = 0) e₊ = (1 − a) e.
    The components are coupled through the affine stiffness tensor C (a normal strain
    also loads the other normal stresses), so a is g·s times an eigenvalue of
    D^(−½) C D^(−½), D the diagonal of C (the K_c used): at most 5k_n/(3k_n + 2k_s) ≤ 5/3
    for an isotropic packing (the isotropic mode), 2 for a face-centred cubic lattice
    of normal springs alone, 1 for it with k_s = k_n.  The default g = 0.5 is therefore
    stable with margin, and every g < 1 on an isotropic packing.

    K is summed every :data:`STIFFNESS_EVERY` steps (``new_stiffness``, on a control
    step; counted from the model's first step) and kept in between: it only sets the
    gain.  The status vector holds the counter of cycles within tolerance (M added on
    a control step with every held component within it, 0 otherwise), the stress and
    the stiffnesses read last, the integral terms and the work estimate, so that a
    checkpoint restarts the controller exactly.
    """
    h = cell.h
    L = cell.vel
    vol = det3(h)
    for c in range(NCOMP):
        if cell.mode[c] == STRAIN_RATE:
            L[COMPONENT_A[c], COMPONENT_B[c]] = -cell.target[c]
            L[COMPONENT_B[c], COMPONENT_A[c]] = -cell.target[c]
    work = 0.0
    if sample or track_energy:
        sums = cell.sums
        acc = np.zeros(NSUMS)
        for t in range(nt):
            for q in range(NSUMS):
                acc[q] += sums[t, q]
                sums[t, q] = 0.0
        if sample:
            _control_step(cell, acc, vol, dt, new_stiffness)
        for c in range(NCOMP):
            a = COMPONENT_A[c]
            b = COMPONENT_B[c]
            sigma = 0.5 * (acc[S0 + 3 * a + b] + acc[S0 + 3 * b + a]) / vol
            work -= (1.0 if a == b else 2.0) * sigma * L[a, b]
        work *= vol * dt
        if not track_energy:
            work *= cell.control_every
    hn = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            hn[a, b] = h[a, b] + (L[a, 0] * h[0, b] + L[a, 1] * h[1, b] + L[a, 2] * h[2, b]) * dt
    for a in range(3):
        for b in range(3):
            h[a, b] = hn[a, b]
    update_shift(h, cell.shift)
    return work


@njit(cache=True)
def _control_step(cell, acc, vol, dt, new_stiffness):
    """A control step of :func:`cell_control`: the stress (and on its steps the
    stiffnesses) into the status vector, the rates of the held components into L, the
    counter of cycles within tolerance."""
    h = cell.h
    L = cell.vel
    st = cell.status
    for q in range(9):
        st[C_S0 + q] = acc[S0 + q] / vol
    if new_stiffness:
        for c in range(NCOMP):
            st[C_K0 + c] = acc[K0 + c] / vol
    cap = cell.max_rate
    if cap == 0.0:
        # the default cap, from the present cell (a function of the state alone, so that a run
        # split into calls or restarted goes on as one)
        size = 0.0
        for b in range(3):
            size = max(size, np.sqrt(h[0, b] ** 2 + h[1, b] ** 2 + h[2, b] ** 2))
        cap = max(cell.cap_speed / size, cell.rate_floor)
    within = True
    for c in range(NCOMP):
        if cell.mode[c] != STRESS:
            continue
        a = COMPONENT_A[c]
        b = COMPONENT_B[c]
        err = 0.5 * (st[C_S0 + 3 * a + b] + st[C_S0 + 3 * b + a]) - cell.target[c]
        if abs(err) > cell.tolerance * cell.scale:
            within = False
        k = st[C_K0 + c]
        if k > 0.0:
            p = cell.gain * err / (k * dt * cell.control_every)
            # the integral term: the rate a steady loading needs, bounded by the cap, and not
            # wound up while the rate is at the cap in the direction it pushes
            # (γ = 0, proportional control, the term is 0: none is carried into a control without it)
            i = 0.0
            if cell.integral_gain > 0.0:
                i0 = st[C_I0 + c]
                i = min(max(i0 + cell.integral_gain * p, -cap), cap)
                if abs(p + i) > cap and (i - i0) * (p + i) > 0.0:
                    i = i0
            st[C_I0 + c] = i
            r = p + i
        else:
            r = cap if err > 0.0 else -cap
        if r > cap:
            r = cap
        elif r < -cap:
            r = -cap
        L[a, b] = r
        L[b, a] = r
    st[C_WITHIN] = st[C_WITHIN] + cell.control_every if within else 0.0

assert NPAIR == 4
