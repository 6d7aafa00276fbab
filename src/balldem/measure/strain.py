"""Strains of a biaxial sample (thesis 7.3.3, 8.1), compression positive, in per
cent, from the sample dimensions now (W, H) and at the reference (W₀, H₀):

engineering (the thesis's)
    axial 100·(H₀ − H)/H₀, lateral 100·(W₀ − W)/W₀, volumetric (area)
    100·(1 − W·H/(W₀·H₀));
natural (logarithmic)
    axial 100·ln(H₀/H), lateral 100·ln(W₀/W), volumetric 100·ln(W₀H₀/(W·H)).

H is the platen gap once platens exist (thesis 7.3.3: "the longitudinal strain
(in the direction concurrent with platten movement)"), W the stress-boundary
width (:func:`balldem.measure.boundary.packing_dimensions`).

These are the strains of a sample between platens and a boundary; they use no disc
positions.  A periodic cell's strains (of its matrix h against the reference,
engineering, compression positive, shear included) are
:meth:`balldem.Model.cell_strain` (:meth:`balldem.model.cell.PeriodicCell.strain`);
``strains_from(w, h, w0, h0)`` applies to a rectangular cell's side lengths too.
"""

from __future__ import annotations

import numpy as np

from balldem.errors import InputError

KINDS = ("engineering", "natural")


def strains_from(w, h, w0, h0, kind="engineering"):
    """(axial, lateral, volumetric) strains in per cent; arrays or numbers."""
    if kind == "engineering":
        return 100.0 * (1.0 - h / h0), 100.0 * (1.0 - w / w0), 100.0 * (1.0 - (w * h) / (w0 * h0))
    if kind == "natural":
        return 100.0 * np.log(h0 / h), 100.0 * np.log(w0 / w), 100.0 * np.log((w0 * h0) / (w * h))
    raise InputError(f"strain kind must be one of {', '.join(KINDS)}, got {kind!r}")
