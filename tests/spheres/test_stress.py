"""The Love–Weber stress (thesis eq. 4.13) of a face-centred cubic array under a small
affine strain, against the lattice sum: every sphere has 12 contacts along the face
diagonals d₀ = (a/2)(±1, ±1, 0)…; strained, d = (I + ε)d₀ and the contact force is
k_n (2r − |d|) d/|d| (k_n of the pair: the two springs in series), so
σ = (N/V) Σ_{6 contacts} k_n (2r − |d|) d ⊗ d/|d|, V = det(I + ε) V₀."""

import itertools

import numpy as np
import pytest

from balldem.spheres import Model, measure
from balldem.spheres.arrays import fcc_lattice

R = 0.5
KN = 1.5e6


def _lattice_sum(eps, spacing, n):
    a = np.sqrt(2.0) * spacing
    F = np.eye(3) + np.diag(eps)
    dirs = []
    for i, j in itertools.combinations(range(3), 2):
        for s in (1, -1):
            d = np.zeros(3)
            d[i], d[j] = 1.0, s
            dirs.append(0.5 * a * d)
    sigma = np.zeros((3, 3))
    for d0 in dirs:
        d = F @ d0
        length = np.linalg.norm(d)
        sigma += (KN / 2) * (2 * R - length) * np.outer(d, d) / length
    volume = np.linalg.det(F) * (a ** 3 / 4) * n
    return n * sigma / volume


@pytest.mark.parametrize("eps", [(-1e-3, -1e-3, -1e-3), (-2e-3, -0.5e-3, -1e-3)])
def test_fcc_affine_strain_stress_against_the_lattice_sum(eps):
    spacing = 2 * R
    x, y, z, box = fcc_lattice(4, 4, 4, spacing)
    f = 1.0 + np.array(eps)
    m = Model(*(np.array(box) * f), periodic=True)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN, friction=0.3)
    m.create_spheres(x * f[0], y * f[1], z * f[2], 1)
    m.cycle(1)
    assert m.contact_count() == (6 * m.n, 0)
    sigma = measure.stress_tensor(m)
    expected = _lattice_sum(np.array(eps), spacing, m.n)
    assert np.allclose(sigma, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
    assert np.allclose(sigma, sigma.T, atol=1e-12 * np.abs(expected).max())
    # the lattice is in equilibrium: nothing moves
    assert np.abs(m.spheres["fx"]).max() < 1e-9 * KN * R


def test_wall_contacts_carry_the_stress_of_a_compressed_column():
    """A simple cubic column between two walls pressed by a force P: the wall contacts'
    part of the stress sum equals the pair part along the column (σ_zz V = P × height)."""
    m = Model(4, 4, 10)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN)
    u = 1e-3
    z = R - u + np.arange(5) * (2 * R - u)  # every overlap u, walls included: in equilibrium
    m.define_wall("bottom", (0, 0, 0), (0, 0, 1))
    m.define_wall("top", (0, 0, z[-1] + R - u), (0, 0, -1))
    m.create_spheres(np.full(5, 2.0), np.full(5, 2.0), z, 1)
    m.cycle(1)
    assert m.contact_count() == (4, 2)
    V = 1.0
    pairs = measure.stress_tensor(m, volume=V, walls=False)
    both = measure.stress_tensor(m, volume=V)
    P = KN / 2 * u  # each contact, series stiffness
    assert pairs[2, 2] == pytest.approx(4 * P * (2 * R - u), rel=1e-9)
    assert both[2, 2] == pytest.approx(4 * P * (2 * R - u) + 2 * P * (R - u / 2), rel=1e-9)
    assert both[2, 2] == pytest.approx(P * (z[-1] - z[0] + 2 * (R - u / 2)), rel=1e-9)  # P × the wall gap
