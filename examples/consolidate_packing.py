"""Consolidate a FORM packing isotropically with the Python API, then print the
stress tensor and compare the strain with the elastic theory (thesis eq. 8.21).

Run:  .venv/bin/python examples/consolidate_packing.py
"""

import balldem
from balldem.experiments.consolidation import boundary_discs
from balldem.theory import hexagonal_discs
from balldem import measure

K, SIGMA = 1.5e6, 4000.0

m = balldem.Model(60, 60)
m.set_type(1, radius=1.0, density=1.0, normal_stiffness=K, shear_stiffness=K, friction=0.0)
discs = m.form_packing(15, 21, 1, x0=5, y0=5)           # FORM 15 21 1 1.0
sides, top_bottom, corners = boundary_discs(m, discs)
m.constrain_horizontally(sides)                          # HORIZONTALLY CONSTRAINED DISCS
m.constrain_vertically(top_bottom)                       # VERTICALLY CONSTRAINED DISCS
m.set_boundary_stress(SIGMA, SIGMA)
m.set_damping(0.5, 20.0, 0, 1)                           # global damping near the packing's modes
m.fraction = 0.2

w0, h0 = measure.packing_dimensions(m)
m.cycle(20_000)
w, h = measure.packing_dimensions(m)
print("stress tensor:\n", measure.stress_tensor(m))
print(f"strain x {1 - w / w0:.5f}, y {1 - h / h0:.5f}; "
      f"theory (8.21, infinite packing) {hexagonal_discs.consolidation_strain(SIGMA, K):.5f}")
print("contacts carrying force:", measure.contact_count(m))
