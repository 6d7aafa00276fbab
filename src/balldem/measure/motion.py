"""Kinetic energy and momentum of the discs (BALL's CHECK, thesis appendix B)."""

from __future__ import annotations

import numpy as np

from balldem.kernels import layout as L


def kinetic_energy(model):
    """Σ ½ m v² + ½ I ω² over the discs (velocities of the last half step)."""
    d = model.state.discs
    D = d.D[:, :d.n]
    m = 1.0 / D[L.INV_MASS]
    inertia = 1.0 / D[L.INV_INERTIA]
    return float(0.5 * np.sum(m * (D[L.VX] ** 2 + D[L.VY] ** 2) + inertia * D[L.SPIN] ** 2))


def momentum(model):
    """(p_x, p_y, L_z): linear momentum and angular momentum about the origin
    (orbital plus spin)."""
    d = model.state.discs
    D = d.D[:, :d.n]
    m = 1.0 / D[L.INV_MASS]
    inertia = 1.0 / D[L.INV_INERTIA]
    px = float(np.sum(m * D[L.VX]))
    py = float(np.sum(m * D[L.VY]))
    lz = float(np.sum(m * (D[L.X] * D[L.VY] - D[L.Y] * D[L.VX]) + inertia * D[L.SPIN]))
    return px, py, lz
