"""The record of a biaxial sample, one row per recorded cycle: the one definition
that the deck's GO, RECORD and summary, ``biaxial()`` and its per-cycle record, and
consolidation all use (thesis 7.3.3, fig 7.3, 8.1).

Every column is defined in :data:`COLUMNS` (name → definition); writers put these
definitions beside the data (:func:`definitions`, a sidecar JSON).  The conventions
are arguments: the platen width (:mod:`balldem.measure.boundary`), the stress area
(:mod:`balldem.measure.stress`) and the kind of strain (:mod:`balldem.measure.strain`).
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass

from balldem.measure import boundary as B
from balldem.measure.contacts import contact_stress_and_counts
from balldem.measure.motion import kinetic_energy
from balldem.measure.strain import strains_from
from balldem.measure.stress import stress_area

COLUMNS = {
    "cycle": "cycles since the start or the last RETURN",
    "time": "model time",
    "axial_strain_pct": "100·(1 − H/H₀), H the platen gap once platens exist (thesis 7.3.3), else the "
                        "stress-boundary height; compression positive",
    "lateral_strain_pct": "100·(1 − W/W₀), W the stress-boundary width between the share-weighted side "
                          "centre lines (balldem.model.boundary)",
    "volumetric_strain_pct": "100·(1 − W·H/(W₀·H₀)) (area strain)",
    "width": "W: the stress-boundary width (measure.boundary.packing_dimensions)",
    "height": "H: the platen gap once platens exist, else the stress-boundary height",
    "sigma_x": "σxx of the average contact stress (eq. 4.13) over the stress-boundary area W·H_b "
               "(H_b: the boundary height, with platens the gap less one mean diameter); the measured "
               "cell stress",
    "sigma_y": "with platens: the mean platen force ½(f_top − f_bottom) over the platen width "
               "(convention in sidecar, default W + D̄, fig 7.3); before platens: σyy of the average "
               "contact stress over W·H_b",
    "stress_ratio": "σ_y/σ_x (thesis 8.1)",
    "platen_force": "½(f_y(top) − f_y(bottom)), compression positive; empty without platens",
    "disc_contacts": "disc–disc contacts with a positive stored normal force (measure.contacts)",
    "wall_contacts": "disc–wall contacts with a positive stored normal force",
    "contacts": "disc_contacts + wall_contacts (thesis 7.3.4: non-zero contacts)",
    "kinetic_energy": "Σ ½mv² + ½Iω² (half-step velocities)",
    "inertial_number": "I = ε̇·d̄·√(ρ/σ_x), ε̇ the axial strain rate (da Cruz et al. 2005)",
}


@dataclass
class Conventions:
    """The conventions of a record (each a named option, see the module docstring)."""

    platen_width: str = "W+D"
    strain: str = "engineering"

    def as_dict(self):
        return {"platen_width": self.platen_width, "strain": self.strain}


def sample_dimensions(model):
    """(W, H) as the record defines them: H is the platen gap once platens exist."""
    w, h = B.packing_dimensions(model)
    if B.platen_walls(model) is not None:
        h = B.platen_gap(model)
    return w, h


def sample_row(model, reference=None, conventions=None):
    """One record row (a dict with the keys of :data:`COLUMNS` that apply): strains
    need ``reference`` = (W₀, H₀) of :func:`sample_dimensions` at the start."""
    cv = conventions or Conventions()
    row = {"cycle": model.cycles, "time": model.time}
    s, ndd, ndw = contact_stress_and_counts(model)
    s = s / stress_area(model)
    row["disc_contacts"], row["wall_contacts"] = int(ndd), int(ndw)
    row["contacts"] = int(ndd + ndw)
    sx = float(s[0, 0])
    sy = float(s[1, 1])
    if B.has_boundary_box(model):
        w, h = sample_dimensions(model)
        row["width"], row["height"] = w, h
        if B.platen_walls(model) is not None:
            row["platen_force"] = float(B.platen_force(model))
            d = B.mean_side_diameter(model) if cv.platen_width == "W+D" else 0.0
            sy = float(B.platen_stress_from(row["platen_force"], w, d))
        if reference is not None:
            ax, lat, vol = strains_from(w, h, reference[0], reference[1], cv.strain)
            row["axial_strain_pct"], row["lateral_strain_pct"], row["volumetric_strain_pct"] = (
                float(ax), float(lat), float(vol))
    row["sigma_x"], row["sigma_y"] = sx, sy
    row["stress_ratio"] = sy / sx if sx != 0.0 else math.nan
    row["kinetic_energy"] = kinetic_energy(model)
    return row


def definitions(columns, conventions=None, **extra):
    """The sidecar of a record: each column's definition and the conventions, as JSON text."""
    cv = conventions or Conventions()
    return json.dumps({"columns": {c: COLUMNS.get(c, "") for c in columns}, "conventions": cv.as_dict(),
                       **extra}, indent=1, ensure_ascii=False)
