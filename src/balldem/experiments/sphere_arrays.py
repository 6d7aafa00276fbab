"""The strength of regular sphere arrays in the periodic cell (issue 13, point 4, first
bullet; docs/experiments/sphere_arrays.md): the test the thesis could not run (§8.4).

A perfect array fills the periodic cell of :mod:`balldem.spheres.cell` in the
orientation the theory assumes, the major principal stress σ1 along z:

``"fcc"``
    face-centred cubic with z along a cube axis, x and y along face diagonals: the
    body-centred tetragonal array of D′ = 2 (:func:`balldem.spheres.arrays.bct_array`),
    eight inclined contacts D(±n, ±m, ±l) and four lateral ones along ±x, ±y.  Theory:
    axisymmetric, Dantu 3.28, 2(1 + μ)/(1 − μ) (= 4.25 at D′ = 2); plane strain (ε_yy = 0),
    the co-axial solution (l²F + μ)/(n²F − μ) of 4.25 at D′ = 2 (= Rennie's co-axial
    3.43 at φ = 0 = Thurston & Deresiewicz 3.26 = Thornton's co-axial 3.59 at a = 1),
    with Rennie's critical non-coaxial 3.46 beside it;
``"bcc"``, ``"bct"``
    body-centred cubic (D′ = 1) and tetragonal (D′ = ``dprime``, 2/3 … 2) with the
    tetragonal axis along z: eight contacts D(±n, ±m, ±l); theory 4.25
    (:func:`balldem.theory.orthorhombic.strength`);
``"cph"``
    close-packed hexagonal with the hexad axis along z (:func:`balldem.spheres.arrays.cph_lattice`);
    theory, axisymmetric, Dantu 3.30, 4(√2 + μ)/(√2 − 2μ); plane strain is not run (the
    orientation of Leussink & Wittke's 3.36 is not pinned down by the thesis);
``"sc"``
    simple cubic along the cube axes: every contact on a principal axis, no tangential
    force and no mechanism; the rigid-sphere theory has no finite strength (the DEM
    ratio rises elastically without a peak, reported as such).

The test: the array, built with a diameter 10⁻⁵ short of touching, is consolidated
isotropically by the cell to σ₀ (``cell_stress``) with friction; then the cell strain
is reset and the array is loaded at a constant axial strain rate ε̇_zz (compression
positive, the cell's true rate) with

* ``"axisymmetric"``: σ_xx = σ_yy = σ₀ held;
* ``"plane-strain"``: σ_xx = σ₀ held, ε̇_yy = 0;

the shears xz, yz at strain rate 0 (rigid platens), and σ_xy = 0 held in axisymmetric
compression (``lateral_shear="stress"``: a membrane-like lateral boundary, so that σ_xx,
σ_yy stay principal; the cell may shear in the xy-plane) or ε̇_xy = 0 in plane strain
(``lateral_shear="strain"``: rigid plates normal to y; the cell stays orthorhombic).  With ε̇_xy = 0 the cph array develops
a lateral shear stress σ_xy of up to 0.3 σ₀ at μ = 0.2–0.3 through a spin mode, and
σ1/σ3 then exceeds Dantu's 3.30 by 11–18 % (σ_zz/σ_xx stays at it): the axisymmetric
test needs the membrane.  The rate follows from the
inertial number I = ε̇·D·√(ρ/σ₀) (default 10⁻⁴); local damping 0.7 damps the
fluctuations.  The contact stiffness is k_n = κ σ₀ D (``stiffness_ratio`` κ, default
10⁴: overlaps of about 10⁻⁴ D, near-rigid spheres).

Conventions: stresses are the Love–Weber stress over the cell volume (thesis 4.13),
compression positive; the peak is that of the principal stress ratio σ1/σ3 (the
theory's quantity), which is σ_zz/σ_xx while the stress stays co-axial with the cell
(the cell is kept orthorhombic, but a shear stress may develop: then σ1 tilts from z,
``principal_tilt_deg``); ``stress_ratio`` is σ_zz/σ_xx; strains are engineering strains of
the cell from the isotropic point, compression positive, in per cent; the strain-increment
direction is the cell's increment between records, dε = −sym(h_{k+1} h_k⁻¹ − I),
given as dε_xx/dε_zz, dε_yy/dε_zz and dε_v/dε_zz.

**Finite strain.**  The theory is for the undeformed array.  At the DEM peak the array
has deformed (elastically: overlaps, and the affine strain to the peak), so the theory
is also evaluated at the deformed geometry: the direction cosines (l, m, n) of the
inclined contacts measured at the peak (mean abs components of their unit normals),
put into 4.25 (:func:`balldem.theory.orthorhombic.axisymmetric_ratio`,
:func:`~balldem.theory.orthorhombic.plane_strain_ratio`; for cph, Dantu's 3.30 with
tan j₀ from the measured inclination of the inter-layer contacts, in the general
form 2 tan j₀ tan(j₀ + ρ) of Leussink & Wittke 3.34): ``theory["corrected"]``, the analogue of the 2-D lattice's correction
(:func:`balldem.theory.hexagonal_discs.peak_stress_ratio_deformed`).
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from balldem.errors import BoundaryCollapsedError, ConsolidationError, InputError

PACKINGS = ("fcc", "cph", "bcc", "bct", "sc")
LOADINGS = ("axisymmetric", "plane-strain")
#: the record's columns
COLUMNS = {
    "cycle": "cycles since the start of the loading",
    "axial_strain_pct": "ε_zz of the cell since the isotropic point, compression positive (%)",
    "lateral_strain_x_pct": "ε_xx (%)",
    "lateral_strain_y_pct": "ε_yy (%)",
    "volumetric_strain_pct": "1 − det F (%)",
    "sxx": "σ_xx, Love–Weber over the cell volume, compression positive",
    "syy": "σ_yy",
    "szz": "σ_zz",
    "max_shear": "the largest abs of σ_xy, σ_xz, σ_yz",
    "stress_ratio": "σ_zz/σ_xx",
    "principal_ratio": "the principal stress nearest z over the smallest other one: σ1/σ3 (= σ_zz/σ_xx while "
                       "the stress is co-axial with the cell)",
    "principal_tilt_deg": "angle between that principal axis and z",
    "contacts": "sphere–sphere contacts carrying force",
    "lateral_contacts": "contacts whose normal is within 30° of the xy-plane and of x or y (the gaps T, U of ch. 4)",
    "sliding": "contacts at the Coulomb limit",
    "inclined_sliding_fraction": "fraction of the inclined contacts (abs(n_z) > 0.3) at the Coulomb limit",
    "dexx_dezz": "strain-increment direction dε_xx/dε_zz over the last interval",
    "deyy_dezz": "dε_yy/dε_zz",
    "dev_dezz": "dε_v/dε_zz (negative: dilatant)",
    "kinetic_energy": "kinetic energy of the fluctuations",
    "spin": "the largest abs of a sphere's spin component (the theory's spheres do not rotate)",
}
RECORD_DTYPE = np.dtype([(name, "i8" if name in ("cycle", "contacts", "lateral_contacts", "sliding") else "f8")
                         for name in COLUMNS])
#: a collapsing cell's records count while its held stresses are within this fraction of σ₀
HELD_TOLERANCE = 0.01
#: halving the rate changes a converged peak by less than this (as chapter 8)
RATE_TOLERANCE = 0.005
#: the diameter the array is built with, short of touching by this fraction
BUILD_GAP = 1e-5


@dataclass
class ArrayParameters:
    """Parameters of :func:`strength` (see the module docstring)."""

    packing: str = "fcc"
    loading: str = "axisymmetric"
    friction: float = 0.3
    dprime: float | None = None
    cells: tuple | None = None  # unit cells along x, y, z (default: the fewest the cell allows)
    diameter: float = 1.0
    density: float = 1.0
    stiffness_ratio: float = 1e4  # κ = k_n/(σ₀ D)
    shear_ratio: float = 1.0  # k_s/k_n
    cell_stress: float = 100.0
    max_axial_strain: float = 0.5  # per cent
    inertial_number: float = 1e-4
    strain_rate: float | None = None  # 1/time; overrides inertial_number
    local_damping: float = 0.7
    fraction: float = 0.1
    tolerance: float = 1e-4
    window: int = 200
    max_consolidation_cycles: int = 200_000
    records: int = 400
    threads: int = 1
    fix_spin: bool = False  # hold every sphere's spin at 0 (the theory's kinematics: no rotation)
    # "stress": σxy = 0 held (a membrane: σ2, σ3 principal); "strain": ε̇xy = 0 (rigid sides); None: "stress"
    # in axisymmetric compression, "strain" in plane strain
    lateral_shear: str | None = None

    def resolved(self):
        p = self
        if p.packing not in PACKINGS:
            raise InputError(argument="packing", reason=f"must be one of {', '.join(PACKINGS)}, got {p.packing!r}")
        if p.loading not in LOADINGS:
            raise InputError(argument="loading", reason=f"must be one of {', '.join(LOADINGS)}, got {p.loading!r}")
        if p.packing == "cph" and p.loading == "plane-strain":
            raise InputError(argument="loading", reason="plane strain of the cph array is not run: the thesis does "
                             "not pin down the orientation of Leussink & Wittke's 3.36")
        for name in ("diameter", "density", "stiffness_ratio", "shear_ratio", "cell_stress", "max_axial_strain",
                     "inertial_number", "fraction", "tolerance"):
            v = getattr(p, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not v > 0:
                raise InputError(argument=name, reason=f"must be a positive number, got {v!r}")
        if isinstance(p.friction, bool) or not isinstance(p.friction, (int, float)) or not p.friction >= 0 \
                or not math.isfinite(p.friction):
            raise InputError(argument="friction", reason=f"must be a number ≥ 0, got {p.friction!r}")
        if p.packing == "bct":
            if p.dprime is None:
                raise InputError(argument="dprime", reason="packing='bct' needs the packing factor D′ (2/3 … 2, "
                                 "thesis 4.26–4.27)")
            from balldem.theory.orthorhombic.geometry import bct_cosines

            bct_cosines(p.dprime)  # the admissible range, named
        elif p.dprime is not None and not (p.packing == "bcc" and p.dprime == 1.0) and \
                not (p.packing == "fcc" and p.dprime == 2.0):
            raise InputError(argument="dprime", reason=f"is only for packing='bct' (got {p.dprime!r} for "
                             f"{p.packing!r})")
        if p.strain_rate is not None and not p.strain_rate > 0:
            raise InputError(argument="strain_rate", reason=f"must be positive, got {p.strain_rate!r}")
        if p.lateral_shear is None:
            p = replace(p, lateral_shear="stress" if p.loading == "axisymmetric" else "strain")
        if p.lateral_shear not in ("strain", "stress"):
            raise InputError(argument="lateral_shear", reason=f"must be 'strain' or 'stress', got {p.lateral_shear!r}")
        if not 0 <= p.local_damping < 1:
            raise InputError(argument="local_damping", reason=f"must be in [0, 1), got {p.local_damping!r}")
        if not p.max_axial_strain < 50:
            raise InputError(argument="max_axial_strain", reason=f"must be below 50 (per cent), got "
                             f"{p.max_axial_strain!r}")
        return p

    @property
    def dprime_used(self):
        return {"fcc": 2.0, "bcc": 1.0}.get(self.packing, self.dprime)


@dataclass
class ArrayResult:
    """The outcome of :func:`strength`: the record (:data:`RECORD_DTYPE`), the peak, the
    theory beside it, the mechanism observed, the rate check, the final model."""

    parameters: dict
    record: np.ndarray
    peak_stress_ratio: float
    peak_axial_strain_pct: float
    consolidation_cycles: int
    strain_rate: float
    seconds: float
    theory: dict = field(default_factory=dict)
    mechanism: dict = field(default_factory=dict)
    rate_check: dict = field(default_factory=dict)
    model: object = None

    def summary(self):
        return {k: v for k, v in asdict(self).items() if k not in ("record", "model")}


# ---------------------------------------------------------------- building
def _array(p):
    """Centres, the box and the number of spheres per unit cell of the packing, built
    with the diameter a fraction :data:`BUILD_GAP` short (a tiny overlap to start)."""
    from balldem.spheres import arrays

    d = p.diameter * (1.0 - BUILD_GAP)
    reach = 2.25 * p.diameter  # 2 (D + skin), the skin a quarter radius: the cell must be wider than twice this
    if p.packing in ("fcc", "bcc", "bct"):
        from balldem.theory.orthorhombic.geometry import bct_cosines

        l, m, n = (float(v) for v in bct_cosines(p.dprime_used))
        unit = np.array([2 * n, 2 * m, 2 * l]) * d
        gen = lambda nx, ny, nz: arrays.body_centred_orthorhombic(l, m, n, nx, ny, nz, diameter=d)  # noqa: E731
    elif p.packing == "cph":
        unit = np.array([1.0, math.sqrt(3.0), math.sqrt(8.0 / 3.0)]) * d
        gen = lambda nx, ny, nz: arrays.cph_lattice(nx, ny, nz, d)  # noqa: E731
    else:
        unit = np.array([d, d, d])
        gen = lambda nx, ny, nz: arrays.simple_cubic_lattice(nx, ny, nz, d)  # noqa: E731
    cells = p.cells if p.cells is not None else tuple(int(math.floor(reach / u)) + 1 for u in unit)
    return gen(*cells), cells


def build(p: ArrayParameters):
    """The consolidated array of ``p``: (model, cycles of the consolidation)."""
    from balldem.spheres import Model

    p = p.resolved()
    (x, y, z, box), cells = _array(p)
    m = Model(*box, periodic=True, threads=p.threads)
    kn = p.stiffness_ratio * p.cell_stress * p.diameter
    m.set_type(1, radius=0.5 * p.diameter, density=p.density, normal_stiffness=kn,
               shear_stiffness=p.shear_ratio * kn, friction=p.friction)
    numbers = m.create_spheres(x, y, z, 1)
    if p.fix_spin:
        m.fix(numbers, spin=True)
    m.fraction = p.fraction
    m.set_local_damping(p.local_damping)
    s0 = p.cell_stress
    # under stress alone the cell's control is proportional (SphereCell.integral = "driven"): an
    # isotropic consolidation needs no steady rate, and where the array has a mechanism (bct
    # D' = 1.5 at mu = 0, 0.1) an integral term would wind up (balldem.spheres.cell)
    m.set_cell_control(stress={"xx": s0, "yy": s0, "zz": s0}, tolerance=p.tolerance, window=p.window)
    done = 0
    while done < p.max_consolidation_cycles:
        m.cycle(500)
        done += 500
        if m.cell_reached:
            return m, done, cells
    raise ConsolidationError(f"the isotropic consolidation of the {p.packing} array did not reach σ₀ = {s0} within "
                     f"{p.tolerance:g} in {p.max_consolidation_cycles} cycles")


# ---------------------------------------------------------------- measuring
def _sliding(m, c):
    mu = m.types.get(1).friction or 0.0
    fs = np.sqrt(c["fsx"] ** 2 + c["fsy"] ** 2 + c["fsz"] ** 2)
    return (fs >= mu * c["fn"] * (1 - 1e-9)) & (mu > 0)


def _row(m, cycle, h_prev):
    from balldem.spheres import measure

    s = measure.stress_tensor(m)
    st = m.cell_strain()
    c = m.contacts
    lateral = np.abs(c["nz"]) < 0.5
    inclined = np.abs(c["nz"]) > 0.3
    sl = _sliding(m, c)
    de = -(m.cell_matrix @ np.linalg.inv(h_prev) - np.eye(3))
    de = 0.5 * (de + de.T)
    dz = de[2, 2]
    ratio = lambda v: v / dz if dz else float("nan")  # noqa: E731
    return (cycle, 100 * st["zz"], 100 * st["xx"], 100 * st["yy"], 100 * st["volumetric"], s[0, 0], s[1, 1],
            s[2, 2], float(max(abs(0.5 * (s[0, 1] + s[1, 0])), abs(0.5 * (s[0, 2] + s[2, 0])),
                               abs(0.5 * (s[1, 2] + s[2, 1])))),
            s[2, 2] / s[0, 0] if s[0, 0] else float("nan"), *_principal(s), int(c.size), int(lateral.sum()), int(sl.sum()),
            float(sl[inclined].mean()) if inclined.any() and (m.types.get(1).friction or 0) > 0 else float("nan"),
            ratio(de[0, 0]), ratio(de[1, 1]), ratio(np.trace(de)), measure.kinetic_energy(m),
            float(max(np.abs(m.spheres[k]).max() for k in ("wx", "wy", "wz"))))


def _principal(s):
    """The principal ratio of the axial loading and the tilt of its axis from z (degrees):
    the principal stress whose axis is nearest z over the smallest of the other two (σ1/σ3
    while the axial stress is the major one; below 1 once the array has softened past
    the isotropic state)."""
    w, v = np.linalg.eigh(0.5 * (s + s.T))
    k = int(np.argmax(np.abs(v[2, :])))
    lateral = min(w[q] for q in range(3) if q != k)
    ratio = w[k] / lateral if lateral > 0 else float("inf")
    return float(ratio), float(np.degrees(np.arccos(min(1.0, abs(v[2, k])))))


def _cosines(m):
    """(l, m, n) = mean abs(n_z), abs(n_y), abs(n_x) of the inclined contacts (abs(n_z) > 0.3),
    renormalised; the geometry of the deformed array."""
    c = m.contacts
    c = c[np.abs(c["nz"]) > 0.3]
    if not c.size:
        return float("nan"), float("nan"), float("nan")
    v = np.array([np.mean(np.abs(c["nz"])), np.mean(np.abs(c["ny"])), np.mean(np.abs(c["nx"]))])
    v /= np.linalg.norm(v)
    return tuple(float(a) for a in v)


def _mean_abs_nz(m):
    c = m.contacts
    c = c[np.abs(c["nz"]) > 0.3]
    return float(np.mean(np.abs(c["nz"]))) if c.size else float("nan")


# ---------------------------------------------------------------- the theory
def theory_values(packing, loading, mu, dprime=None):
    """The chapter-3/4 peak stress ratios σ1/σ3 of the array: a dict of name → value
    (the first is the one for the simulated mechanism, ``"exact"``)."""
    from balldem.theory import classical
    from balldem.theory import orthorhombic as ortho

    if packing == "sc":
        return {"exact": math.inf, "exact_name": "no mechanism (contacts on the principal axes): rigid"}
    if packing == "cph":
        return {"exact": float(classical.dantu_cph(mu)), "exact_name": "Dantu 3.30"}
    l, mm, n = ortho.bct_cosines({"fcc": 2.0, "bcc": 1.0}.get(packing, dprime))
    if loading == "axisymmetric":
        out = {"exact": float(ortho.axisymmetric_ratio(l, mm, n, mu)), "exact_name": "4.25 (axisymmetric)"}
        if packing == "fcc":
            out["dantu_3.28"] = float(classical.dantu_fcc(mu))
    else:
        out = {"exact": float(ortho.plane_strain_ratio(l, mm, n, mu)), "exact_name": "4.25 (plane strain, co-axial)"}
        if packing == "fcc":
            out["rennie_coaxial_3.43"] = float(classical.rennie_coaxial_strength(mu))
            out["thurston_deresiewicz_3.26"] = float(classical.thurston_deresiewicz_fcc(mu))
            out["rennie_critical_3.46"] = float(classical.rennie_strength(mu))
    return out


def theory_at(packing, loading, mu, l, m, n):
    """The peak ratio of the simulated mechanism at the deformed geometry (l, m, n)."""
    from balldem.theory import orthorhombic as ortho

    if not all(math.isfinite(v) for v in (l, m, n)):
        return float("nan")
    if packing == "cph":
        # the inter-layer contacts at j0 from the horizontal, l = n_z = sin j0: Leussink & Wittke 3.34,
        # 2 tan j0 tan(j0 + ρ), which is Dantu's 3.30 at tan j0 = √2
        from balldem.theory.classical import leussink_wittke_axisymmetric

        return float(leussink_wittke_axisymmetric(math.asin(min(l, 1.0)), mu))
    lo, hi = 0.5, math.sqrt(0.5)
    v = np.clip([l, m, n], lo, hi)
    v = v / np.linalg.norm(v)
    v = np.clip(v, lo, hi)
    fn = ortho.axisymmetric_ratio if loading == "axisymmetric" else ortho.plane_strain_ratio
    return float(fn(v[0], v[1], v[2], mu))


# ---------------------------------------------------------------- the test
def strength(packing="fcc", loading="axisymmetric", friction=0.3, dprime=None, *, rate_check=True,
             keep_model=False, **kwargs) -> ArrayResult:
    """The peak stress ratio of a regular array in the periodic cell against the theory
    (module docstring).  Keywords: the fields of :class:`ArrayParameters`.  ``rate_check``
    (default True): also run at half the strain rate; ``result.rate_check`` compares the
    peaks (converged below :data:`RATE_TOLERANCE`)."""
    for key in kwargs:
        if key not in ArrayParameters.__dataclass_fields__:
            raise InputError(argument=key, reason="is not a parameter of the sphere-array test; expected one of "
                             + ", ".join(ArrayParameters.__dataclass_fields__))
    p = ArrayParameters(packing=packing, loading=loading, friction=friction, dprime=dprime, **kwargs).resolved()
    result = _run(p, keep_model)
    if rate_check:
        half = _run(replace(p, strain_rate=0.5 * result.strain_rate), False)
        change = half.peak_stress_ratio / result.peak_stress_ratio - 1.0
        result.rate_check = {"strain_rate": result.strain_rate, "half_rate_peak_stress_ratio": half.peak_stress_ratio,
                             "relative_change": change, "converged": abs(change) < RATE_TOLERANCE,
                             "tolerance": RATE_TOLERANCE, "half_rate_collapsed": half.mechanism["collapsed"] is not None}
    return result


def _run(p, keep_model):
    t0 = time.perf_counter()
    m, consolidation_cycles, cells = build(p)
    s0 = p.cell_stress
    rate = p.strain_rate if p.strain_rate is not None else (
        p.inertial_number / (p.diameter * math.sqrt(p.density / s0)))
    m.reset_cell_strain()
    consolidated = _cosines(m)
    held = {"xx": s0, "yy": s0} if p.loading == "axisymmetric" else {"xx": s0}
    if p.lateral_shear == "stress":
        held["xy"] = 0.0
    rates = {"zz": rate} if p.loading == "axisymmetric" else {"zz": rate, "yy": 0.0}
    from balldem.spheres.cellkernels import INTEGRAL_GAIN

    m.set_cell_control(stress=held, strain_rate=rates, tolerance=p.tolerance, window=p.window, stress_scale=s0,
                       integral_gain=INTEGRAL_GAIN)
    total = int(math.ceil(-math.log(1.0 - p.max_axial_strain / 100.0) / (rate * m.timestep)))
    every = max(1, total // p.records)
    h_prev = m.cell_matrix
    rows = [_row(m, 0, h_prev)]
    best = (-np.inf, None)
    done = 0
    collapsed = None
    while done < total:
        k = min(every, total - done)
        try:
            m.cycle(k)
        except BoundaryCollapsedError as exc:
            # the array deforms without bound at the held stresses (a mechanism with no strength
            # beyond its yield: frictionless bcc in axisymmetric compression) until the cell is too
            # thin for the neighbour search: the loading ends there, a result, not a failure
            collapsed = {"cycle": int(m.cycles), "axial_strain_pct": 100.0 * m.cell_strain()["zz"],
                         "message": str(exc)}
            break
        done += k
        rows.append(_row(m, done, h_prev))
        h_prev = m.cell_matrix
        if rows[-1][10] > best[0]:
            best = (rows[-1][10], _cosines(m), _mean_abs_nz(m))
    record = np.array(rows, RECORD_DTYPE)
    ratio = record["principal_ratio"]
    if collapsed is not None:
        # a collapsing cell loses the held stresses before it stops: the peak of the test is that
        # of the records while they were held (within HELD_TOLERANCE of σ₀)
        off = np.abs(record["sxx"] - s0) > HELD_TOLERANCE * s0
        if p.loading == "axisymmetric":
            off |= np.abs(record["syy"] - s0) > HELD_TOLERANCE * s0
        lost = int(np.argmax(off)) if off.any() else len(record)
        collapsed["control_lost_at_axial_strain_pct"] = float(record["axial_strain_pct"][lost]) \
            if lost < len(record) else None
        ratio = np.where(np.arange(len(record)) < max(lost, 1), ratio, np.nan)
    kp = int(np.nanargmax(ratio))
    peak = float(record["principal_ratio"][kp])
    mu = p.friction
    th = theory_values(p.packing, p.loading, mu, p.dprime)
    l, mm, n = best[1]
    if p.packing == "cph":
        l = best[2]  # sin j0 of the inter-layer contacts
    corrected = theory_at(p.packing, p.loading, mu, l, mm, n) if p.packing != "sc" else math.inf
    th.update({
        "friction": mu, "dem_peak": peak, "difference_from_exact": peak / th["exact"] - 1.0,
        "corrected": corrected, "cosines_at_peak": {"l": l, "m": mm, "n": n},
        "difference_from_corrected": peak / corrected - 1.0 if math.isfinite(corrected) else float("nan"),
        "peak_is_last_record": kp == len(record) - 1,
        "dem_peak_szz_over_sxx": float(np.nanmax(record["stress_ratio"])),
        "principal_tilt_deg_at_peak": float(record["principal_tilt_deg"][kp]),
    })
    after = min(kp + max(1, len(record) // 50), len(record) - 1)
    # the theory's strain-increment direction (4.10) at the undeformed geometry
    flow = {}
    if p.packing in ("fcc", "bcc", "bct"):
        from balldem.theory.orthorhombic import bct_cosines, strain_increment

        lt, mt, nt = bct_cosines(p.dprime_used)
        abc = (-0.5, -0.5, 1.0) if p.loading == "axisymmetric" else (-1.0, 0.0, 1.0)
        de = np.diag(strain_increment(lt, mt, nt, *abc))
        flow = {"dexx_dezz": float(de[2] / de[0]), "deyy_dezz": float(de[1] / de[0]),
                "dev_dezz": float(de.sum() / de[0])}
    mech = {
        "contacts_before": int(record["contacts"][0]), "contacts_after_peak": int(record["contacts"][after]),
        "lateral_contacts_before": int(record["lateral_contacts"][0]),
        "lateral_contacts_at_peak": int(record["lateral_contacts"][kp]),
        "lateral_contacts_after_peak": int(record["lateral_contacts"][after]),
        "inclined_sliding_after_peak": float(record["inclined_sliding_fraction"][after]),
        "flow_after_peak": {k: float(record[k][after]) for k in ("dexx_dezz", "deyy_dezz", "dev_dezz")},
        "flow_theory": flow, "max_shear_over_s0": float(record["max_shear"].max() / s0),
        "cells": list(cells), "spheres": int(m.n),
        "spin_at_peak_times_d_over_rate": float(record["spin"][kp] * p.diameter / max(rate, 1e-300)),
        "cosines_after_consolidation": {"l": consolidated[0], "m": consolidated[1], "n": consolidated[2]},
        "collapsed": collapsed,
    }
    if p.packing in ("fcc", "bcc", "bct"):
        from balldem.theory.orthorhombic import bct_cosines

        built = np.array([float(v) for v in bct_cosines(p.dprime_used)])
        # the array held its shape under the isotropic stress (a frictionless bct of D′ ≠ 1, 2 does not:
        # its yield ratio l²/n² ≠ 1, so it moves towards D′ = 1)
        mech["shape_held_in_consolidation"] = bool(np.abs(np.array(consolidated) - built).max() < 1e-3)
    res = ArrayResult(parameters=asdict(p), record=record, peak_stress_ratio=peak,
                      peak_axial_strain_pct=float(record["axial_strain_pct"][kp]),
                      consolidation_cycles=consolidation_cycles, strain_rate=rate, seconds=0.0, theory=th,
                      mechanism=mech, model=m if keep_model else None)
    res.seconds = time.perf_counter() - t0
    return res
