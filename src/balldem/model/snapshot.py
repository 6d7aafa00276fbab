"""A snapshot of an assembly at one moment: what pictures, animations, VTK files
and the shear-band analysis read (positions, rotations, the platen lines and the
contacts carrying force).  Plain arrays, disc numbers 1-based (index = number − 1)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Snapshot:
    """Positions at one recorded moment (for pictures, animations and VTK)."""

    cycle: int
    axial_strain_pct: float
    x: np.ndarray
    y: np.ndarray
    rotation: np.ndarray
    platen_y: tuple  # (bottom, top) centre-line y of the platens (consolidation: the packing's extent)
    contact_pairs: np.ndarray  # (C, 2) disc numbers of the contacts carrying force
    contact_fn: np.ndarray  # (C,) their normal forces
