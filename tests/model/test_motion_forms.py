"""The motion's two compiled forms (balldem.kernels.motion2d): the vectorised one in blocks
and the scalar one with the energy sums make the same arithmetic on every disc, so a run
is the same bit for bit with energy tracking or the compiled history on or off; and the
stops the vectorised loop only flags are found again in the loop's order."""

import numpy as np
import pytest

from balldem.kernels import layout as L
from balldem.kernels.motion2d import BLOCK, box_motion, cell_motion

N = 3 * BLOCK + 37  # blocks and a remainder


def discs(seed=1):
    """A disc array of N discs with every term of the update in use: contact forces in
    three thread buffers, applied forces, fixities of each kind, spins, reference positions."""
    rng = np.random.default_rng(seed)
    D = np.zeros((L.NFIELDS, N + 5))  # capacity beyond n, as the model's
    D[L.X] = rng.uniform(0.0, 100.0, N + 5)
    D[L.Y] = rng.uniform(0.0, 100.0, N + 5)
    D[L.X_REF] = D[L.X] + rng.normal(0.0, 0.01, N + 5)
    D[L.Y_REF] = D[L.Y] + rng.normal(0.0, 0.01, N + 5)
    for row in (L.VX, L.VY, L.SPIN, L.VX_TOTAL, L.VY_TOTAL):
        D[row] = rng.normal(0.0, 1.0, N + 5)
    D[L.APPLIED_FX, ::7] = rng.normal(0.0, 5.0, D[L.APPLIED_FX, ::7].shape)
    D[L.APPLIED_MOMENT, ::11] = 2.0
    D[L.INV_MASS] = rng.uniform(0.5, 2.0, N + 5)
    D[L.INV_INERTIA] = rng.uniform(1.0, 4.0, N + 5)
    fix = np.zeros(N + 5, np.int8)
    fix[::13] = L.FIX_X
    fix[5::17] = L.FIX_Y | L.FIX_SPIN
    F = rng.normal(0.0, 10.0, (3, 3, N + 5))
    return D, fix, F


BOUNDS = (-1e300, 1e300, -1e300, 1e300)


def run(kind, nt, local_damping, summing, i0=0, i1=N, D=None):
    D0, fix, F0 = discs()
    D = D0 if D is None else D
    F = np.ascontiguousarray(F0[:nt])
    energy = np.zeros(L.NENERGY)
    dt, c1, c2, alpha = 1e-3, 0.99, 1e-3 / 1.01, 0.2
    if kind == "box":
        r = box_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, 0.0, -9.81, energy, summing, *BOUNDS)
    else:
        Lc = np.array([[-1e-2, 3e-3], [3e-3, 2e-2]])
        Lp = np.array([[-1.1e-2, 2e-3], [2e-3, 1.9e-2]])
        Fc = np.array([[1.001, 2e-4], [1e-4, 0.998]])
        r = cell_motion(i0, i1, D, fix, F, nt, dt, c1, c2, alpha, local_damping, 0.0, 0.0, energy, summing, *BOUNDS,
                        Lc, Fc, Lp, 4, False)
    return D, F, r


@pytest.mark.parametrize("kind", ["box", "cell"])
@pytest.mark.parametrize("nt", [1, 2, 3])
@pytest.mark.parametrize("local_damping", [0.0, 0.7])
def test_the_vectorised_and_the_summing_form_agree_bit_for_bit(kind, nt, local_damping):
    D1, F1, r1 = run(kind, nt, local_damping, summing=False)
    D2, F2, r2 = run(kind, nt, local_damping, summing=True)
    rows = [k for k in range(L.NFIELDS) if not (kind == "cell" and k in (L.VX, L.VY))]  # u: written at the call's end
    np.testing.assert_array_equal(D1[rows], D2[rows])
    np.testing.assert_array_equal(F1[:, :, :N], 0.0)  # the thread buffers zeroed for the next pass
    np.testing.assert_array_equal(F2[:, :, :N], 0.0)
    assert r1[0] == r2[0] > 0.0  # the largest squared displacement
    assert r1[4] == r2[4] == -1
    if kind == "cell":
        assert r1[6:] == r2[6:] and all(s != 0.0 for s in r1[6:])  # Σ x ⊗ F, summed in the same order
    else:
        assert r2[1] > 0.0  # the summing form's energy terms (global damping), which the other leaves out
    # what the motion did: x ← x + v Δt with the new velocity, the thread buffers summed
    D0, fix, F0 = discs()
    free = (fix[:N] & L.FIX_X) == 0
    if kind == "box":
        np.testing.assert_allclose(D1[L.X, :N], D0[L.X, :N] + D1[L.VX, :N] * 1e-3, rtol=0, atol=1e-12)
        assert np.all(D1[L.VX, :N][~free] == 0.0)
    np.testing.assert_allclose(D1[L.FX, :N], D0[L.APPLIED_FX, :N] + F0[:nt, 0, :N].sum(axis=0), rtol=1e-12, atol=1e-9)
    # discs beyond n untouched
    np.testing.assert_array_equal(D1[:, N:], D0[:, N:])


def test_a_range_of_discs_moves_those_alone():
    D0, _, _ = discs()
    D, _, _ = run("box", 2, 0.0, False, i0=100, i1=700)
    changed = np.any(D != D0, axis=0)
    assert np.all(changed[100:700]) and not np.any(changed[:100]) and not np.any(changed[700:])


@pytest.mark.parametrize("kind", ["box", "cell"])
@pytest.mark.parametrize("summing", [False, True])
def test_the_stops_are_found_in_the_loops_order(kind, summing):
    """Two discs outside the working space: the first is named; a non-finite disc after
    them is named before either (it stops the run as unstable); every disc is moved."""
    D, _, _ = discs()
    D[L.VX, [300, 600]] = -1e9  # thrown out of 0 ≤ x ≤ 100 in one step
    D0 = D.copy()
    bounds = (0.0, 100.0, 0.0, 100.0)
    _, fix, F0 = discs()

    def motion(D):
        F = np.ascontiguousarray(F0[:1])
        e = np.zeros(L.NENERGY)
        D[L.VX_TOTAL, [300, 600]] = -1e9
        if kind == "box":
            return box_motion(0, N, D, fix, F, 1, 1e-3, 1.0, 1e-3, 0.0, 0.0, 0.0, 0.0, e, summing, *bounds)
        z = np.zeros((2, 2))
        return cell_motion(0, N, D, fix, F, 1, 1e-3, 1.0, 1e-3, 0.0, 0.0, 0.0, 0.0, e, summing, *bounds, z, np.eye(2),
                           z, 0, False)

    r = motion(D)
    assert not (fix[300] & L.FIX_X or fix[600] & L.FIX_X)
    assert r[4] == 300 and r[0] >= 0.0
    assert np.all(np.any(D[:, :N] != D0[:, :N], axis=0))  # the cycle completed
    D = D0.copy()
    D[L.SPIN, 700] = np.inf
    r = motion(D)
    assert r[0] == -1.0 - 700
