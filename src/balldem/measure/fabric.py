"""Contact-normal fabric (Satake 1982; Oda 1982; in 2D Rothenburg & Bathurst 1989).

    φ_ij = (1/N_c) Σ_c n_i n_j        (trace 1)

over the disc–disc contacts carrying force (overlap > 0).  Its principal values
φ₁ ≥ φ₂ give the anisotropy a = 2(φ₁ − φ₂) of the Fourier approximation
E(θ) = (1/2π)[1 + a cos 2(θ − θ_a)] of the distribution of contact normals, θ_a the
direction of φ₁.  A hexagonal packing has φ = ½·I, a = 0 (thesis fig 7.1: normals
at 0°, ±60°).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Fabric:
    tensor: np.ndarray  # (2, 2)
    anisotropy: float  # a = 2(φ₁ − φ₂)
    direction_deg: float  # θ_a, the direction of φ₁, in [−90, 90)
    contacts: int


def fabric_tensor(model):
    """The contact-normal fabric of the disc–disc contacts (see the module docstring)."""
    c = model.contacts
    c = c[c["fn"] > 0]
    if c.size == 0:
        return Fabric(np.full((2, 2), np.nan), float("nan"), float("nan"), 0)
    nx, ny = c["nx"], c["ny"]
    phi = np.array([[np.mean(nx * nx), np.mean(nx * ny)], [np.mean(nx * ny), np.mean(ny * ny)]])
    values, vectors = np.linalg.eigh(phi)
    v = vectors[:, 1]
    angle = math.degrees(math.atan2(v[1], v[0]))
    angle = (angle + 90.0) % 180.0 - 90.0
    return Fabric(phi, float(2.0 * (values[1] - values[0])), angle, int(c.size))
