"""The model's complete state as plain arrays and JSON-able metadata, and back.

Each component writes its own part (``state_arrays`` / ``state_meta`` /
``from_state``): the discs, the contact lists with their persistent forces, the
walls, the boundary controllers; the model adds materials, controls, the clock,
energy accumulators and the thread-chunk count, so that a model restored from its
state continues bit-identically.  Writers (Python callables) are not state;
whoever attached them attaches them again.
"""

from __future__ import annotations

import numpy as np

from balldem.model.boundary import StressBoundary
from balldem.model.contacts import ContactLists
from balldem.model.damping import RayleighDamping
from balldem.model.discs import DiscArrays
from balldem.model.materials import DiscType
from balldem.model.walls import WallTable


def model_state(model):
    s = model.state
    arrays = {**s.discs.state_arrays(), **s.contacts.state_arrays(), **s.walls.state_arrays(),
              **model.boundary.state_arrays(), "energy": model._energy.copy(), "info": model._info.copy()}
    d = model.damping
    meta = {
        "width": model.width, "height": model.height, "threads": model.threads, "skin": model.skin,
        "overlap_limit": model.overlap_limit,
        "discs": s.discs.state_meta(), "contacts": s.contacts.state_meta(), "walls": s.walls.state_meta(),
        "boundary": model.boundary.state_meta(),
        "fraction": model._fraction, "damping": [d.lmin, d.fmin, d.im, d.ik], "local_damping": model._local_damping,
        "gravity": list(model._gravity), "time_base": model._time_base, "steps_at_base": model._steps_at_base,
        "steps": model._steps, "dt_base": model._dt_base, "cycles": model.cycles,
        "track_energy": model.track_energy, "energy_baseline": model.energy_baseline,
        "types": {str(k): vars(v) for k, v in model.types.types.items()},
        "type_order": [int(k) for k in model.types._index],
        "timestep": model._timestep,
    }
    return arrays, meta


def model_from_state(cls, state):
    arrays, meta = state
    m = cls(meta["width"], meta["height"], threads=meta["threads"], skin=meta["skin"],
            overlap_limit=meta["overlap_limit"])
    for number in meta["type_order"]:
        m.types.set(number)
        m.types.types[number] = DiscType(**meta["types"][str(number)])
    m.state.discs = DiscArrays.from_state(arrays, meta["discs"])
    m.state.contacts = ContactLists.from_state(arrays, meta["contacts"], m.threads)
    m.state.walls = WallTable.from_state(arrays, meta["walls"])
    m.boundary = StressBoundary.from_state(arrays, meta["boundary"])
    m._energy = np.array(arrays["energy"])
    m._info = np.array(arrays["info"])
    m._fraction = meta["fraction"]
    m._damping = RayleighDamping(*meta["damping"])
    m._local_damping = meta["local_damping"]
    m._gravity = tuple(meta["gravity"])
    m._time_base = meta["time_base"]
    m._steps_at_base = meta["steps_at_base"]
    m._steps = meta["steps"]
    m._dt_base = meta["dt_base"]
    m.cycles = meta["cycles"]
    m.track_energy = meta["track_energy"]
    m.energy_baseline = meta["energy_baseline"]
    m._timestep = meta["timestep"]
    m._materials_version = m.types.version if meta["timestep"] is not None else None
    return m
