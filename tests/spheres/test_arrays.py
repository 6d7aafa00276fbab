"""The regular arrays of ch. 4 generated in the periodic cell, with their geometry
measured by the engine (the contacts found by the neighbour search and the contact
law) against :mod:`balldem.theory.orthorhombic.geometry`: the contact directions
D(±n, ±m, ±l) (theory's (z, y, x) order), the contacts per sphere, the volume per
sphere 4lmnD³ and the solid fraction π/(24 lmn)."""

import numpy as np
import pytest

from balldem.spheres import Model
from balldem.spheres.arrays import bct_array, fcc_lattice
from balldem.theory.orthorhombic import geometry as geo

D = 1.0


def _engine_contacts(x, y, z, box):
    m = Model(*box, periodic=True)
    # radius a hair above D/2: every touching pair overlaps by 2e-9 D
    m.set_type(1, radius=0.5 * D * (1 + 2e-9), density=1.0, normal_stiffness=1e6, shear_stiffness=1e6)
    m.create_spheres(x, y, z, 1)
    m.cycle(1)
    return m, m.contacts


def _directions(c):
    """The distinct contact normals, sign-folded (first nonzero component positive)."""
    nrm = np.stack([c["nx"], c["ny"], c["nz"]], axis=1)
    flip = np.where(np.abs(nrm[:, 0]) > 1e-9, np.sign(nrm[:, 0]),
                    np.where(np.abs(nrm[:, 1]) > 1e-9, np.sign(nrm[:, 1]), np.sign(nrm[:, 2])))
    return np.unique(np.round(nrm * flip[:, None], 9), axis=0)


@pytest.mark.parametrize("dprime", [2 / 3, 0.8, 1.0, 1.5, 2.0])
def test_bct_array_geometry_against_the_theory(dprime):
    x, y, z, box = bct_array(dprime, 3, 3, 3, D)
    m, c = _engine_contacts(x, y, z, box)
    l, mm, n = (float(v) for v in geo.bct_cosines(dprime))
    # the eight contacts D(±n, ±m, ±l) of fig 4.1 (theory's P, Q, R, S and their opposites) ...
    theory = geo.contact_directions(l, mm, n)[:, ::-1]  # (z, y, x) → (x, y, z)
    expected = {tuple(np.round(v * np.sign(v[0]), 9)) for v in theory}
    # ... and, where a gap closes (2n = 1, 2m = 1: D' = 2; 2l = 1: D' = 2/3), the neighbours along the axis
    if abs(2 * n - 1) < 1e-12:
        expected |= {(1.0, 0.0, 0.0)}
    if abs(2 * mm - 1) < 1e-12:
        expected |= {(0.0, 1.0, 0.0)}
    if abs(2 * l - 1) < 1e-12:
        expected |= {(0.0, 0.0, 1.0)}
    found = {tuple(v) for v in _directions(c)}
    assert found == {tuple(np.round(v, 9)) for v in expected}
    assert len(c) == m.n * len(expected)  # every sphere has 2 × (directions) contacts, half each
    assert m.volume / m.n == pytest.approx(float(geo.volume_per_sphere(l, mm, n, D)), rel=1e-12)
    assert m.n * np.pi * D ** 3 / 6 / m.volume == pytest.approx(float(geo.solid_fraction(l, mm, n)), rel=1e-12)
    # the measured direction cosines
    nz = np.abs(c["nz"][np.abs(c["nx"]) > 1e-9])
    assert np.allclose(np.unique(np.round(nz, 9)), [round(l, 9)]) or abs(2 * n - 1) < 1e-12


def test_fcc_cubic_and_tetragonal_orientations_are_the_same_array():
    """The cubic-cell FCC array and the BCT array with D′ = 2: 12 contacts each, the same
    volume per sphere D³/√2 (theory's face-centred cubic limit)."""
    for x, y, z, box in (fcc_lattice(3, 3, 3, D), bct_array(2.0, 4, 4, 3, D)):
        m, c = _engine_contacts(x, y, z, box)
        assert 2 * len(c) == 12 * m.n
        assert m.volume / m.n == pytest.approx(D ** 3 / np.sqrt(2), rel=1e-12)
