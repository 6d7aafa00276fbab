"""The engine against the elastic theory of a hexagonal disc packing (thesis
§8.1.2; issue 2, validation item 5)."""

import math

import numpy as np
import pytest

from balldem import Model
from balldem.theory import hexagonal_discs as hexa
from tests.validation.hexagonal import K, SIGMA, consolidated, platen_test
from balldem import measure


def test_affine_strain_reproduces_8_21():
    """Discs held fixed on a uniformly strained lattice: the stress carried per
    lattice cell (one contact of each orientation per disc, cell area √3D²/2)
    equals 8.21, σ = (3√3K/8)[[1, 1/3], [1/3, 1]]·ε, axis 1 vertical (the thesis's
    loading axis, normal to the rows)."""
    m = Model(100, 100, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=K, shear_stiffness=K, friction=0.0)
    m.form_packing(15, 15, 1, x0=20, y0=20)
    eps_y, eps_x = 2e-4, 5e-5  # compression positive
    d = m.discs
    xc, yc = d["x"].mean(), d["y"].mean()
    discs = m.state.discs  # FORM order: slot k is disc k + 1
    discs.x[:] = xc + (d["x"] - xc) * (1 - eps_x)
    discs.y[:] = yc + (d["y"] - yc) * (1 - eps_y)
    m.fix(np.arange(1, m.n + 1), x=True, y=True, spin=True)
    m.cycle(1)
    c = m.contacts
    angle = np.degrees(np.arctan2(c["ny"], c["nx"])) % 180.0
    cell = np.zeros((2, 2))
    for target in (0.0, 60.0, 120.0):
        sel = np.abs(angle - target) < 1.0
        assert sel.sum() > 50
        branch = 2.0 * (1.0 - c["overlap"][sel] / 2.0)  # centre distance
        f = c["fn"][sel]
        nx, ny = c["nx"][sel], c["ny"][sel]
        # one contact of this orientation: l ⊗ f with l = d·n, f = F·n
        cell += np.mean(branch * f) * np.array([[np.mean(nx * nx), np.mean(nx * ny)], [np.mean(ny * nx), np.mean(ny * ny)]])
    area = math.sqrt(3.0) * 4.0 / 2.0 * (1 - eps_x) * (1 - eps_y)
    sigma = cell / area
    s1, s2 = hexa.elastic_stresses(eps_y, eps_x, K)
    # second-order geometric terms O(ε) ≈ 2e-4 relative
    assert sigma[1, 1] == pytest.approx(s1, rel=1e-3)
    assert sigma[0, 0] == pytest.approx(s2, rel=1e-3)
    assert abs(sigma[0, 1]) < 1e-6 * s1


def interior_strain(m, x0, y0, half=5.0):
    """Mean strain of the discs within ``half`` of the centre, by a least-squares
    affine fit of their displacements (compression positive)."""
    d = m.discs
    inner = (np.abs(x0 - x0.mean()) < half) & (np.abs(y0 - y0.mean()) < half)
    a = np.c_[x0[inner] - x0.mean(), y0[inner] - y0.mean(), np.ones(inner.sum())]
    gx = np.linalg.lstsq(a, d["x"][inner] - x0[inner], rcond=None)[0]
    gy = np.linalg.lstsq(a, d["y"][inner] - y0[inner], rcond=None)[0]
    return -gx[0], -gy[1]


def test_isotropic_consolidation_stress_ratio_exactly_one():
    m = consolidated(9, 11)
    s = measure.stress_tensor(m)  # over the area W·H of the boundary definition
    assert s[0, 0] / s[1, 1] == pytest.approx(1.0, abs=1e-9)
    assert s[0, 0] == pytest.approx(SIGMA, rel=1e-9)
    assert s[1, 1] == pytest.approx(SIGMA, rel=1e-9)
    assert abs(s[0, 1]) < 1e-9 * SIGMA


def test_consolidation_strain_approaches_8_21_with_size():
    """Isotropic σ gives ε = 2σ/(√3K) by 8.21.  A finite FORM packing differs near its
    sides: the row ends sit alternately at r and 2r, so the lattice would need
    alternately t + p and t on them where the boundary applies equal forces; the
    mean interior strain converges as the packing grows."""
    expected = hexa.consolidation_strain(SIGMA, K)
    assert expected == pytest.approx(2 * SIGMA / (math.sqrt(3) * K))
    errors = []
    for ncols, nrows in ((9, 11), (17, 21)):
        from balldem import Model  # noqa: F401

        m0 = consolidated(ncols, nrows, cycles=0)
        x0, y0 = m0.discs["x"].copy(), m0.discs["y"].copy()
        m0.cycle(4000)
        ex, ey = interior_strain(m0, x0, y0)
        errors.append(abs(0.5 * (ex + ey) / expected - 1.0))
    # measured: 3.7 % at 9×11, 2.0 % at 17×21 (1.2 % at 33×41)
    assert errors[0] < 0.05
    assert errors[1] < 0.6 * errors[0]


def peak(ncols, nrows, **kw):
    strain, ratio, horizontal = platen_test(ncols, nrows, **kw)
    k = int(np.argmax(ratio))
    return ratio[k], strain[k], horizontal


def test_frictionless_peak_ratio_approaches_3():
    """8.35 at μ = 0: the horizontal contacts open at σ1/σ2 = 3.  A finite packing
    fails earlier at its sides (the same boundary effect as above) and its peak
    rises towards 3 as it grows; measured 2.42 (9×11), 2.66 (17×21), 2.79 (33×41,
    slow test)."""
    theory = hexa.peak_stress_ratio(0.0)
    assert theory == pytest.approx(3.0)
    small, _, hz_small = peak(9, 11)
    large, _, _ = peak(17, 21)
    assert small < large < theory
    assert theory - large < 0.7 * (theory - small)
    assert hz_small[-1] < hz_small[0]  # the horizontal contacts opened at failure


@pytest.mark.slow
def test_frictionless_peak_ratio_large_sample():
    value, _, _ = peak(33, 41, velocity=0.01)
    assert 2.7 < value < 3.0


def test_frictional_peak_below_8_35_and_raised_by_spin_restraint():
    """With μ = 0.3, 8.35 gives √3(√3+μ)/(1−√3μ) = 7.33 for discs that cannot turn
    (the lattice solution has no rotation by symmetry).  A finite packing with
    free discs fails by rolling at its boundaries, well below; holding every disc
    irrotational (thesis 8.3.2) raises the peak towards the theory.  Measured on
    17×21: 5.23 free, 6.12 spin-restrained."""
    theory = hexa.peak_stress_ratio(0.3)
    assert theory == pytest.approx(math.sqrt(3) * (math.sqrt(3) + 0.3) / (1 - math.sqrt(3) * 0.3))
    free, _, _ = peak(17, 21, mu=0.3, max_strain=0.03)
    fixed, _, _ = peak(17, 21, mu=0.3, spin_fixed=True, max_strain=0.03)
    assert 3.0 < free < fixed < theory
