"""The model's complete state as plain arrays and JSON-able metadata, and back.

Each component writes its own part (``state_arrays`` / ``state_meta`` /
``from_state``): the discs, the contact lists with their persistent forces, the
walls, the boundary controllers; the model adds materials, controls, the clock,
energy accumulators and the thread-chunk count, so that a model restored from its
state continues bit-identically.  Writers (Python callables) are not state;
whoever attached them attaches them again.

:func:`model_from_state` checks the state field by field before it builds anything
(:func:`check_state`; each component checks its own part), so that a damaged or
forged state — a restart file — is refused with a
:class:`~balldem.errors.RestartError` naming the field, never loaded half-way or
into a model that fails later.
"""

from __future__ import annotations

import numpy as np

from balldem.errors import InputError, RestartError
from balldem.kernels import layout as L
from balldem.model import statecheck as sc
from balldem.model.boundary import StressBoundary
from balldem.model.cell import PeriodicCell
from balldem.model.contacts import ContactLists
from balldem.model.damping import RayleighDamping
from balldem.model.discs import DiscArrays
from balldem.model.materials import LATER_PROPERTY_NAMES, PROPERTY_NAMES, DiscType
from balldem.model.servo import ServoWalls
from balldem.model.walls import WallTable


def model_state(model):
    s = model.state
    arrays = {**s.discs.state_arrays(), **s.contacts.state_arrays(), **s.walls.state_arrays(),
              **model.boundary.state_arrays(), **model.servo.state_arrays(), **model.cell.state_arrays(), "energy": model._energy.copy(), "info": model._info.copy()}
    d = model.damping
    meta = {
        "width": model.width, "height": model.height, "threads": model.threads, "skin": model.skin,
        "overlap_limit": model.overlap_limit,
        "discs": s.discs.state_meta(), "contacts": s.contacts.state_meta(), "walls": s.walls.state_meta(),
        "boundary": model.boundary.state_meta(), "servo": model.servo.state_meta(),
        "cell": model.cell.state_meta(), "periodic": model.periodic,
        "fraction": model._fraction, "damping": [d.lmin, d.fmin, d.im, d.ik], "local_damping": model._local_damping,
        "gravity": list(model._gravity), "time_base": model._time_base, "steps_at_base": model._steps_at_base,
        "steps": model._steps, "dt_base": model._dt_base, "cycles": model.cycles,
        "track_energy": model.track_energy, "energy_baseline": model.energy_baseline,
        "types": {str(k): vars(v) for k, v in model.types.types.items()},
        "type_order": [int(k) for k in model.types._index],
        "timestep": model._timestep, "energy_margin": model.energy_margin, "bounded": model.bounded,
    }
    return arrays, meta


def check_state(state):
    """Check a saved state (``(arrays, meta)``) field by field: types, shapes,
    finiteness, physical ranges, indices in range, the disc order a permutation,
    the lists consistent with the counts.  Raises :class:`RestartError` naming the
    first field at fault; returns None when the state is sound."""
    if not isinstance(state, (tuple, list)) or len(state) != 2:
        raise RestartError("restart state: must be a pair (arrays, metadata)")
    arrays, meta = state
    sc.mapping(arrays, "arrays")
    sc.mapping(meta, "model")
    g = lambda key: sc.get(meta, key, "")  # noqa: E731
    sc.real(g("width"), "width", positive=True)
    sc.real(g("height"), "height", positive=True)
    threads = sc.integer(g("threads"), "threads", minimum=1)
    sc.real(g("skin"), "skin", positive=True, optional=True)
    sc.real(g("overlap_limit"), "overlap_limit", positive=True)
    if "bounded" in meta:
        sc.boolean(meta["bounded"], "bounded")
    if meta.get("energy_margin") is not None:
        sc.real(meta["energy_margin"], "energy_margin", positive=True)
    fraction = sc.real(g("fraction"), "fraction", positive=True)
    if fraction > 1.0:
        sc.fail("fraction", f"must not exceed 1, got {fraction!r}")
    damping = sc.sequence(g("damping"), "damping", 4)
    sc.real(damping[0], "damping[0] (lmin)", nonnegative=True)
    sc.real(damping[1], "damping[1] (fmin)", nonnegative=True)
    sc.integer(damping[2], "damping[2] (im)", minimum=0, maximum=1)
    sc.integer(damping[3], "damping[3] (ik)", minimum=0, maximum=1)
    try:
        RayleighDamping.from_ball(*damping)
    except InputError as exc:
        sc.fail("damping", f"is not valid: {exc}")
    local = sc.real(g("local_damping"), "local_damping", nonnegative=True)
    if local >= 1.0:
        sc.fail("local_damping", f"must be below 1, got {local!r}")
    for k, v in enumerate(sc.sequence(g("gravity"), "gravity", 2)):
        sc.real(v, f"gravity[{k}]")
    sc.real(g("time_base"), "time_base")
    at_base = sc.integer(g("steps_at_base"), "steps_at_base", minimum=0)
    sc.integer(g("steps"), "steps", minimum=at_base)
    sc.real(g("dt_base"), "dt_base", positive=True, optional=True)
    sc.integer(g("cycles"), "cycles", minimum=0)
    sc.boolean(g("track_energy"), "track_energy")
    sc.real(g("energy_baseline"), "energy_baseline")
    sc.real(g("timestep"), "timestep", positive=True, optional=True)
    types = sc.mapping(g("types"), "types")
    order = sc.sequence(g("type_order"), "type_order")
    for k, t in enumerate(order):
        sc.integer(t, f"type_order[{k}]", minimum=1)
    if len(set(order)) != len(order) or set(map(str, order)) != set(types):
        sc.fail("type_order", f"must list each type of 'types' once, got {order} for types {sorted(types)}")
    for key, props in types.items():
        sc.mapping(props, f"types[{key}]")
        # restart files written before rolling resistance have no rolling properties (the defaults: off)
        if set(props) != set(PROPERTY_NAMES) and set(props) != set(PROPERTY_NAMES) - set(LATER_PROPERTY_NAMES):
            sc.fail(f"types[{key}]", f"must have exactly the properties {', '.join(PROPERTY_NAMES)}, "
                    f"got {', '.join(map(str, props))}")
        for name in ("radius", "density", "normal_stiffness", "shear_stiffness", "rolling_stiffness"):
            if name in props:
                sc.real(props[name], f"types[{key}].{name}", positive=True, optional=True)
        for name in ("friction", "cohesion", "rolling_friction"):
            if name in props:
                sc.real(props[name], f"types[{key}].{name}", nonnegative=True)
    n = DiscArrays.check_state(arrays, g("discs"))
    D = arrays["discs_D"]
    for row, name in ((L.X, "x"), (L.Y, "y")):
        if n and not (np.abs(D[row]) < 1e300).all():  # the kernels' finiteness bound
            sc.fail(f"discs_D {name} row", "holds a coordinate beyond ±1e300")
    # (a disc outside the working space is not refused: a model that stopped because one
    # left it may be saved and loaded to be looked at; its next cycle stops again)
    used = np.unique(arrays["discs_type_number"])
    for t in used.tolist():
        if str(t) not in types or types[str(t)]["radius"] is None:
            sc.fail("discs_type_number", f"holds type {t}, which is not a defined type with a radius")
    nw = WallTable.check_state(arrays, g("walls"))
    ContactLists.check_state(arrays, g("contacts"), n, nw)
    StressBoundary.check_state(arrays, g("boundary"), n, nw)
    if "servo" in meta:  # restart files written before servo walls existed have none: the servo is off
        ServoWalls.check_state(arrays, meta["servo"], list(g("walls")["names"]))
    if "cell" in meta:  # restart files written before the periodic cell have none: not periodic
        PeriodicCell.check_state(arrays, meta["cell"])
        if sc.boolean(sc.get(meta, "periodic", ""), "periodic") != bool(meta["cell"]["active"]):
            sc.fail("periodic", "must agree with cell.active")
    sc.array(arrays, "energy", np.float64, (threads, L.NENERGY))
    sc.array(arrays, "info", np.float64, (3,))


def model_from_state(cls, state):
    """The model of a saved state, after :func:`check_state`."""
    check_state(state)
    arrays, meta = state
    try:
        return _build(cls, arrays, meta)
    except InputError as exc:  # pragma: no cover - check_state refuses what the constructors would
        raise RestartError(f"restart state: {exc}") from None


def _build(cls, arrays, meta):
    m = cls(meta["width"], meta["height"], threads=meta["threads"], skin=meta["skin"],
            overlap_limit=meta["overlap_limit"], energy_margin=meta.get("energy_margin", 1.0),
            bounded=meta.get("bounded", True), periodic=meta.get("periodic", False))
    for number in meta["type_order"]:
        m.types.set(number)
        m.types.types[number] = DiscType(**meta["types"][str(number)])
    m.state.discs = DiscArrays.from_state(arrays, meta["discs"])
    m.state.contacts = ContactLists.from_state(arrays, meta["contacts"], m.threads)
    m.state.walls = WallTable.from_state(arrays, meta["walls"])
    m.boundary = StressBoundary.from_state(arrays, meta["boundary"])
    m.servo = ServoWalls.from_state(arrays, meta.get("servo"))
    if "cell" in meta:
        m.cell = PeriodicCell.from_state(arrays, meta["cell"])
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
