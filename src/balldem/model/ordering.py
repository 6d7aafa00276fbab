"""Spatial ordering of the disc arrays, with stable user numbers.

The kernels are fastest when discs that touch sit near each other in memory:
a FORM packing, made row by row, is; discs created in random order (AUTO, a file)
are not, and ran 2.2× slower at 10⁵ discs and 4× slower at 10⁶ (measured here).
So the model keeps its arrays in the order of a cell grid (row-major cells of
side 2·r_max, like BALL's boxes), re-sorting when discs have been created and
every ``REORDER_EVERY`` neighbour builds, and maps user disc numbers to array
slots.  Re-sorting changes only the order of summation (results stay
deterministic for the same input); it is part of the checkpointed state.

Moving the arrays is the state's own business (:meth:`balldem.model.state.State.permute`).
"""

from __future__ import annotations

import numpy as np

from balldem.kernels import layout as L


def spatial_permutation(D, n):
    """Slots in row-major cell order (new slot -> old slot), stable within a cell."""
    x, y, r = D[L.X, :n], D[L.Y, :n], D[L.RADIUS, :n]
    cell = 2.0 * float(r.max())
    cx = np.floor((x - x.min()) / cell).astype(np.int64)
    cy = np.floor((y - y.min()) / cell).astype(np.int64)
    return np.lexsort((cx, cy))
