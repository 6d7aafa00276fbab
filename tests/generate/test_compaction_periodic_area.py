"""expand_radii in a periodic model measures over the cell's area (det h) by default,
also once the cell has deformed (the addition for the deck's COMPACT in a cell)."""

import math

import numpy as np

import balldem
from balldem.generate import UniformArea, expand_radii, random_placement


def test_expand_radii_in_a_deformed_periodic_cell_uses_the_cell_area():
    m = balldem.Model(12.0, 12.0, periodic=True, threads=1)
    m.set_type(1, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.3)
    m.fraction = 0.2
    random_placement(m, UniformArea(0.3, 0.6), solid_fraction=0.4, seed=2, type=1)
    m.set_cell_control(strain_rate={"xx": 1e-1, "yy": -5e-2})  # the cell deforms, its area changes
    m.cycle(500)
    m.set_cell_control()  # every strain rate 0: the cell holds its new shape
    area = abs(float(np.linalg.det(m.cell_matrix)))
    assert abs(area - 144.0) > 0.5
    res = expand_radii(m, target_solid_fraction=0.6, relax_cycles=20)
    r = m.discs["radius"]
    assert abs(float(np.linalg.det(m.cell_matrix))) == area
    assert res.reached
    assert abs(math.pi * float(np.sum(r * r)) / area - 0.6) <= 1e-4
