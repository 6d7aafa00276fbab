"""The biaxial test in a periodic cell (issue 12, points 2 and 7; docs/experiments/periodic.md).

No boundary discs, no platens: the assembly fills a periodic cell
(:mod:`balldem.model.cell`), is consolidated isotropically by the cell's stress
control to the cell stress σ_c, then compressed along y at a constant strain rate
with σ_xx held at σ_c and the cell kept rectangular (ε̇_xy = 0).  Two packings:

``"hexagonal"``
    the thesis's lattice (horizontal rows of touching discs, ``ncols`` × ``nrows``,
    ``nrows`` even so that the rows repeat across the cell): the test of §8.1.2's
    lattice theory with nothing in the way.  Its peak stress ratio is 8.35,
    σ1/σ2 = √3(√3 + μ)/(1 − √3μ) — 3.0 at μ = 0, 7.33 at μ = 0.3 — at the 60° contact
    angle; at the deformed angle θ of the peak it is tan θ (tan θ + μ)/(1 − μ tan θ)
    (:func:`balldem.theory.hexagonal_discs.peak_stress_ratio_deformed`), the
    finite-strain correction.  θ is computed two ways: from the cell's deformation
    relative to the touching lattice (the lattice deforms affinely) and from the
    branch vectors of the inclined contacts at the peak.  The failure mode of the
    theory — the horizontal contacts open, the inclined ones slide — is measured in
    the record (``horizontal_contacts``, ``inclined_sliding``).
``"random"``
    a dense polydisperse assembly: ``n_discs`` radii uniform by radius in
    [``radius``, ``radius_ratio`` × ``radius``], placed at random without overlap
    (seeded) at a solid fraction of 0.5 in the cell (a margin of r_max left at its
    sides, so that no disc overlaps an image), compacted by the cell's isotropic
    stress control with friction ``compaction_friction`` (default 0: the standard
    protocol for a dense state), then the friction restored and consolidated again.

Conventions: stresses are the Love–Weber stress over the cell area, compression
positive; strains engineering strains of the cell from the isotropic point (the end
of consolidation), compression positive, in per cent; ``stress_ratio`` is σ_yy/σ_xx;
friction angles sin φ = (σ1 − σ3)/(σ1 + σ3) of the principal stresses; the
critical-state angle is the mean over the last fifth of the strain.  The strain
rate is the cell's true (logarithmic) rate −L_yy, constant; it follows from the inertial number I = ε̇·d̄·√(ρ/σ_c) (da Cruz et al. 2005)
asked for (``inertial_number``, default 10⁻⁴); local damping 0.7 (PFC's and YADE's
default for quasi-static tests) damps the fluctuations, not the cell's motion.
``rate_check=True`` reruns the test at half the strain rate and reports how much
the peak changed, as the chapter-8 tests do.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from balldem import measure
from balldem.errors import ConsolidationError, InputError
from balldem.model.model import Model
from balldem.theory import hexagonal_discs as hexd

PACKINGS = ("hexagonal", "random")
#: the record's columns (the definitions are in the module docstring and :data:`COLUMNS`)
COLUMNS = {
    "cycle": "cycles since the start of the compression",
    "axial_strain_pct": "ε_yy of the cell since the isotropic point, compression positive (%)",
    "lateral_strain_pct": "ε_xx of the cell since the isotropic point, compression positive (%)",
    "volumetric_strain_pct": "1 − det F since the isotropic point, compression positive (%)",
    "sxx": "σ_xx, Love–Weber over the cell area, compression positive",
    "syy": "σ_yy",
    "sxy": "σ_xy (symmetric part)",
    "stress_ratio": "σ_yy/σ_xx",
    "friction_angle_deg": "mobilised angle, sin φ = (σ1 − σ3)/(σ1 + σ3) of the principal stresses",
    "contacts": "disc–disc contacts carrying force",
    "coordination": "Z = 2C/N",
    "mechanical_coordination": "Z_m (Thornton 2000: rattlers and their contacts left out)",
    "sliding_fraction": "contacts at the Coulomb limit / contacts",
    "fabric_anisotropy": "a = 2(φ1 − φ2) of the contact-normal fabric (Rothenburg & Bathurst 1989)",
    "fabric_direction_deg": "direction of φ1 from x",
    "solid_fraction": "Σπr² / cell area",
    "inertial_number": "ε̇·d̄·√(ρ/p), p the mean stress",
    "kinetic_energy": "kinetic energy of the fluctuations",
    "horizontal_contacts": "contacts with a branch within 30° of x carrying force (the lattice's T contacts)",
    "inclined_sliding": "fraction of the inclined contacts (branch beyond 30° of x) at the Coulomb limit",
}
RECORD_DTYPE = np.dtype([(name, "i8" if name in ("cycle", "contacts", "horizontal_contacts") else "f8")
                         for name in COLUMNS])
#: the peak of the rate check is converged when halving the rate changes it by less than this (as chapter 8)
RATE_TOLERANCE = 0.005


@dataclass
class PeriodicParameters:
    """Parameters of :func:`biaxial` (see the module docstring); None: the packing's default."""

    packing: str = "hexagonal"
    ncols: int = 10
    nrows: int = 12
    n_discs: int = 2000
    radius: float = 1.0
    radius_ratio: float = 2.0
    density: float = 1.0
    friction: float | None = None  # 0.3 hexagonal, 0.5 random
    stiffness: float = 1.5e6
    shear_stiffness: float | None = None
    cell_stress: float = 4000.0
    max_axial_strain: float | None = None  # per cent: 3 hexagonal, 30 random
    inertial_number: float = 1e-4
    strain_rate: float | None = None  # 1/time; overrides inertial_number
    local_damping: float = 0.7
    fraction: float = 0.2
    compaction_friction: float = 0.0
    tolerance: float = 1e-3
    window: int = 200
    max_consolidation_cycles: int = 400_000
    records: int = 300
    seed: int = 1
    threads: int = 1
    extra: dict = field(default_factory=dict)

    def resolved(self):
        p = self
        if p.packing not in PACKINGS:
            raise InputError(argument="packing", reason=f"must be one of {', '.join(PACKINGS)}, got {p.packing!r}")
        hexagonal = p.packing == "hexagonal"
        p = replace(p, friction=(0.3 if hexagonal else 0.5) if p.friction is None else p.friction,
                    max_axial_strain=(3.0 if hexagonal else 30.0) if p.max_axial_strain is None
                    else p.max_axial_strain)
        for name in ("radius", "density", "stiffness", "cell_stress", "max_axial_strain", "inertial_number",
                     "fraction", "tolerance"):
            v = getattr(p, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or not v > 0:
                raise InputError(argument=name, reason=f"must be a positive number, got {v!r}")
        if not p.friction >= 0 or not p.compaction_friction >= 0:
            raise InputError(argument="friction", reason=f"must not be negative, got {p.friction!r}")
        if p.strain_rate is not None and not p.strain_rate > 0:
            raise InputError(argument="strain_rate", reason=f"must be positive, got {p.strain_rate!r}")
        if hexagonal:
            if p.ncols < 3 or p.nrows < 4 or p.nrows % 2:
                raise InputError(argument="nrows", reason=f"a periodic hexagonal lattice needs ncols ≥ 3 and an even "
                                 f"nrows ≥ 4 (the rows alternate), got {p.ncols} × {p.nrows}")
        elif p.n_discs < 20:
            raise InputError(argument="n_discs", reason=f"must be at least 20, got {p.n_discs!r}")
        if not p.radius_ratio >= 1:
            raise InputError(argument="radius_ratio", reason=f"must be at least 1, got {p.radius_ratio!r}")
        if not p.max_axial_strain < 100:
            raise InputError(argument="max_axial_strain", reason=f"must be below 100 (per cent), got {p.max_axial_strain!r}")
        if not 0 <= p.local_damping < 1:
            raise InputError(argument="local_damping", reason=f"must be in [0, 1), got {p.local_damping!r}")
        return p

    @property
    def mean_diameter(self):
        return 2.0 * self.radius if self.packing == "hexagonal" else self.radius * (1.0 + self.radius_ratio)


@dataclass
class PeriodicResult:
    """The outcome of :func:`biaxial`: the record (:data:`RECORD_DTYPE`), the peak and
    critical-state numbers, the lattice theory beside them (hexagonal), the final model."""

    parameters: dict
    record: np.ndarray
    peak_stress_ratio: float
    peak_axial_strain_pct: float
    peak_friction_angle_deg: float
    critical_state_friction_angle_deg: float
    consolidation_cycles: int
    strain_rate: float
    seconds: float
    theory: dict = field(default_factory=dict)
    failure: dict = field(default_factory=dict)
    rate_check: dict = field(default_factory=dict)
    model: Model | None = None

    def summary(self):
        return {k: v for k, v in asdict(self).items() if k not in ("record", "model")}

    def save(self, out, pictures=True):
        """record.csv, record.columns.json, summary.json and (``pictures``) the curves,
        the assembly with its force chains and the rose diagram, in folder ``out``."""
        from balldem.atomic import atomic_write_bytes

        def write_text(path, text):
            atomic_write_bytes(path, lambda fh: fh.write(text.encode()))

        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        names = self.record.dtype.names
        lines = [",".join(names)] + [",".join(repr(float(r[n])) if self.record.dtype[n].kind == "f" else str(int(r[n]))
                                              for n in names) for r in self.record]
        write_text(out / "record.csv", "\n".join(lines) + "\n")
        write_text(out / "record.columns.json", json.dumps(COLUMNS, indent=1, ensure_ascii=False) + "\n")
        write_text(out / "summary.json", json.dumps(_jsonable(self.summary()), indent=1) + "\n")
        if pictures:
            from balldem.experiments.periodic_pictures import save_pictures

            save_pictures(self, out)
        return out


def _jsonable(v):
    if isinstance(v, dict):
        return {k: _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.floating, float)):
        return None if not math.isfinite(v) else float(v)
    if isinstance(v, np.integer):
        return int(v)
    return v


# ---------------------------------------------------------------- building
def _hexagonal(p):
    """The touching lattice of thesis fig 7.1 in a cell that repeats it: rows 2r apart
    along x and √3r apart along y, every other row shifted by r."""
    r = p.radius
    width, height = 2.0 * r * p.ncols, math.sqrt(3.0) * r * p.nrows
    m = Model(width, height, periodic=True, threads=p.threads)
    m.set_type(1, radius=r, density=p.density, normal_stiffness=p.stiffness,
               shear_stiffness=p.stiffness if p.shear_stiffness is None else p.shear_stiffness,
               friction=p.friction)
    rows, cols = np.meshgrid(np.arange(p.nrows), np.arange(p.ncols), indexing="ij")
    x = r * (1.0 + 2.0 * cols + (rows % 2))
    y = r * (0.5 + math.sqrt(3.0) * rows)
    m.create_discs(x.ravel(), y.ravel(), 1)
    return m, np.diag([width, height])


def _random(p):
    from balldem.generate import UniformRadius, random_placement

    rmin, rmax = p.radius, p.radius * p.radius_ratio
    mean_area = math.pi * (rmax ** 3 - rmin ** 3) / (3.0 * (rmax - rmin)) if rmax > rmin else math.pi * rmin ** 2
    side = math.sqrt(p.n_discs * mean_area / 0.5)
    m = Model(side, side, periodic=True, threads=p.threads)
    m.set_type(1, radius=rmin, density=p.density, normal_stiffness=p.stiffness,
               shear_stiffness=p.stiffness if p.shear_stiffness is None else p.shear_stiffness,
               friction=p.compaction_friction)
    # a margin of r_max inside the cell's sides: no disc overlaps an image of another
    random_placement(m, UniformRadius(rmin, rmax) if rmax > rmin else UniformRadius(rmin, rmin * (1 + 1e-9)),
                     n=p.n_discs, seed=p.seed, box=(rmax, rmax, side - rmax, side - rmax))
    return m, None


def _consolidate(m, p, log):
    """Isotropic stress control to the cell stress until reached; returns the cycles."""
    m.set_cell_control(stress={"xx": p.cell_stress, "yy": p.cell_stress}, strain_rate={"xy": 0.0},
                       tolerance=p.tolerance, window=p.window)
    done = 0
    chunk = 2000
    while done < p.max_consolidation_cycles:
        m.cycle(chunk)
        done += chunk
        if m.cell_reached and measure.kinetic_energy(m) < 1e-6 * measure.strain_energy(m):
            return done
    raise ConsolidationError(f"the periodic consolidation did not reach σ = {p.cell_stress} within {p.tolerance:g} in "
                     f"{p.max_consolidation_cycles} cycles (stress {m.cell.measured_stress().tolist()})")


def build(p: PeriodicParameters, log=None):
    """The consolidated assembly of ``p``: (model, touching-lattice cell or None, cycles)."""
    p = p.resolved()
    m, h_ideal = _hexagonal(p) if p.packing == "hexagonal" else _random(p)
    m.fraction = p.fraction
    m.set_local_damping(p.local_damping)
    cycles = _consolidate(m, p, log)
    if p.packing == "random" and p.compaction_friction != p.friction:
        m.set_type(1, friction=p.friction)
        cycles += _consolidate(m, p, log)
    return m, h_ideal, cycles


# ---------------------------------------------------------------- measuring
def _principal(sxx, syy, sxy):
    c = 0.5 * (sxx + syy)
    r = math.hypot(0.5 * (sxx - syy), sxy)
    return c + r, c - r


def _row(m, p, cycle, strain_rate):
    s = measure.stress_tensor(m)
    sxx, syy, sxy = float(s[0, 0]), float(s[1, 1]), 0.5 * float(s[0, 1] + s[1, 0])
    s1, s3 = _principal(sxx, syy, sxy)
    st = m.cell_strain()
    c = m.contacts
    carrying = c[c["fn"] > 0]
    fab = measure.fabric.fabric_tensor(m)
    horizontal = np.abs(carrying["ly"]) < 0.5 * np.hypot(carrying["lx"], carrying["ly"])
    inclined = carrying[~horizontal]
    mu = p.friction
    sliding = (np.abs(inclined["fs"]) >= mu * inclined["fn"] * (1 - 1e-9)).mean() if inclined.size and mu > 0 else (
        float("nan"))
    d = m.discs
    pressure = 0.5 * (sxx + syy)
    return (cycle, 100 * st["yy"], 100 * st["xx"], 100 * st["volumetric"], sxx, syy, sxy,
            syy / sxx if sxx else float("nan"),
            math.degrees(math.asin(max(-1.0, min(1.0, (s1 - s3) / (s1 + s3))))) if s1 + s3 > 0 else float("nan"),
            int(carrying.size), measure.coordination_number(m), measure.mechanical_coordination(m),
            measure.sliding_fraction(m), fab.anisotropy, fab.direction_deg,
            float(np.sum(np.pi * d["radius"] ** 2)) / m.cell.area,
            measure.inertial_number(strain_rate, p.mean_diameter, p.density, pressure),
            measure.kinetic_energy(m), int(horizontal.sum()), sliding)


def _inclined_angle(m):
    """Mean angle of the inclined contacts' branch vectors from the lateral axis x
    (radians; the θ of 8.35, measured from axis 2)."""
    c = m.contacts
    c = c[np.abs(c["ly"]) >= 0.5 * np.hypot(c["lx"], c["ly"])]
    if not c.size:
        return float("nan")
    return float(np.mean(np.arctan2(np.abs(c["ly"]), np.abs(c["lx"]))))


# ---------------------------------------------------------------- the test
def biaxial(params: PeriodicParameters | None = None, *, rate_check=False, keep_model=True, log=None,
            **kwargs) -> PeriodicResult:
    """The biaxial test in the periodic cell (module docstring).  ``params`` or the
    fields of :class:`PeriodicParameters` as keywords, e.g.
    ``biaxial(packing="hexagonal", friction=0.0)``,
    ``biaxial(packing="random", n_discs=2000, friction=0.5, max_axial_strain=30)``.
    ``rate_check``: also run at half the strain rate; the result's ``rate_check``
    compares the peaks (converged below :data:`RATE_TOLERANCE`)."""
    if params is None:
        params = PeriodicParameters()
    for key in kwargs:
        if key not in PeriodicParameters.__dataclass_fields__:
            raise InputError(argument=key, reason="is not a parameter of the periodic biaxial test; expected one of "
                             + ", ".join(PeriodicParameters.__dataclass_fields__))
    p = replace(params, **kwargs).resolved()
    result = _run(p, keep_model, log)
    if rate_check:
        rate = result.strain_rate
        half = _run(replace(p, strain_rate=0.5 * rate), False, log)
        change = half.peak_stress_ratio / result.peak_stress_ratio - 1.0
        result.rate_check = {"strain_rate": rate, "half_rate_peak_stress_ratio": half.peak_stress_ratio,
                             "half_rate_peak_axial_strain_pct": half.peak_axial_strain_pct,
                             "relative_change": change, "converged": abs(change) < RATE_TOLERANCE,
                             "tolerance": RATE_TOLERANCE}
    return result


def _run(p, keep_model, log):
    t0 = time.perf_counter()
    m, h_ideal, consolidation_cycles = build(p, log)
    rate = p.strain_rate if p.strain_rate is not None else (
        p.inertial_number / (p.mean_diameter * math.sqrt(p.density / p.cell_stress)))
    m.reset_cell_strain()
    m.set_cell_control(stress={"xx": p.cell_stress}, strain_rate={"yy": rate, "xy": 0.0}, tolerance=p.tolerance,
                       window=p.window)
    # the cell shrinks at the true (logarithmic) rate ε̇ = −L_yy: h_yy = h₀ exp(−ε̇t), so the engineering
    # strain e is reached at t = −ln(1 − e)/ε̇
    total = int(math.ceil(-math.log(1.0 - p.max_axial_strain / 100.0) / (rate * m.timestep)))
    every = max(1, total // p.records)
    rows = [_row(m, p, 0, rate)]
    best = (-np.inf, None)
    done = 0
    while done < total:
        n = min(every, total - done)
        m.cycle(n)
        done += n
        rows.append(_row(m, p, done, rate))
        if rows[-1][7] > best[0]:
            best = (rows[-1][7], {"angle": _inclined_angle(m), "h": m.cell_matrix})
    record = np.array(rows, RECORD_DTYPE)
    k = int(np.nanargmax(record["stress_ratio"]))
    peak = float(record["stress_ratio"][k])
    last = record["axial_strain_pct"] >= 0.8 * record["axial_strain_pct"][-1]
    s1 = np.maximum(record["syy"][last], record["sxx"][last])
    s3 = np.minimum(record["syy"][last], record["sxx"][last])
    phi_cs = math.degrees(math.asin(float(np.mean((s1 - s3) / (s1 + s3)))))
    res = PeriodicResult(
        parameters=asdict(p), record=record, peak_stress_ratio=peak,
        peak_axial_strain_pct=float(record["axial_strain_pct"][k]),
        peak_friction_angle_deg=float(record["friction_angle_deg"][k]), critical_state_friction_angle_deg=phi_cs,
        consolidation_cycles=consolidation_cycles, strain_rate=rate, seconds=0.0,
        model=m if keep_model else None)
    if p.packing == "hexagonal":
        res.theory, res.failure = _lattice_theory(p, record, k, h_ideal, best[1])
    res.seconds = time.perf_counter() - t0
    return res


def _lattice_theory(p, record, k, h_ideal, at_peak):
    """8.35 beside the DEM peak: undeformed, at the deformed angle from the cell
    (strains from the touching lattice), at the angle of the measured branch vectors;
    and the failure mode just after the peak."""
    mu = p.friction
    f = at_peak["h"] @ np.linalg.inv(h_ideal)
    axial, lateral = 1.0 - f[1, 1], 1.0 - f[0, 0]
    theta_cell = math.atan(math.sqrt(3.0) * (1.0 - axial) / (1.0 - lateral))
    raw = float(hexd.peak_stress_ratio(mu))
    corrected = float(hexd.peak_stress_ratio_deformed(mu, axial, lateral))
    measured = float(hexd.peak_stress_ratio_at_angle(mu, at_peak["angle"]))
    peak = float(record["stress_ratio"][k])
    theory = {
        "equation": "8.35", "friction": mu, "undeformed": raw, "corrected": corrected,
        "corrected_from_branches": measured, "contact_angle_deg_cell": math.degrees(theta_cell),
        "contact_angle_deg_branches": math.degrees(at_peak["angle"]),
        "strain_from_lattice_axial_pct": 100 * axial, "strain_from_lattice_lateral_pct": 100 * lateral,
        "dem_peak": peak, "difference_from_undeformed": peak / raw - 1.0,
        "difference_from_corrected": peak / corrected - 1.0,
    }
    after = min(k + 1, len(record) - 1)
    horizontal0 = int(record["horizontal_contacts"][0])
    failure = {
        "horizontal_contacts_before": horizontal0,
        "horizontal_contacts_at_peak": int(record["horizontal_contacts"][k]),
        "horizontal_contacts_after_peak": int(record["horizontal_contacts"][after]),
        "inclined_sliding_at_peak": float(record["inclined_sliding"][k]),
        "inclined_sliding_after_peak": float(record["inclined_sliding"][after]),
        "contacts_before": int(record["contacts"][0]), "contacts_after_peak": int(record["contacts"][after]),
    }
    return theory, failure


# ---------------------------------------------------------------- the series of ``balldem reproduce periodic``
def standard_series(quick=False):
    """(name, parameters) of the standard experiment: the random assembly of point 7
    (2000 discs, radius ratio 2, μ = 0.5, to 30 %) and the boundary-free lattice of
    point 2 at μ = 0 and 0.3; ``quick``: 300 discs to 10 % at I = 10⁻³ (about 30 s)."""
    if quick:
        random = PeriodicParameters(packing="random", n_discs=300, max_axial_strain=10.0, inertial_number=1e-3)
    else:
        random = PeriodicParameters(packing="random", n_discs=2000, max_axial_strain=30.0)
    return [("random", random),
            ("hexagonal-mu0", PeriodicParameters(packing="hexagonal", friction=0.0, max_axial_strain=2.0)),
            ("hexagonal-mu0.3", PeriodicParameters(packing="hexagonal", friction=0.3, max_axial_strain=4.0))]


def run_series(out, quick=False, rate_check=False, log=print):
    """Run :func:`standard_series` into folder ``out`` (one folder a test, index.html);
    returns {name: result}."""
    import html

    out = Path(out)
    results = {}
    for name, p in standard_series(quick):
        t0 = time.perf_counter()
        r = biaxial(p, rate_check=rate_check)
        r.save(out / name)
        results[name] = r
        if log:
            line = (f"{name}: peak σyy/σxx {r.peak_stress_ratio:.4f} at {r.peak_axial_strain_pct:.3f} %, "
                    f"φ_peak {r.peak_friction_angle_deg:.1f}°, φ_cs {r.critical_state_friction_angle_deg:.1f}°")
            if r.theory:
                line += (f"; 8.35 {r.theory['undeformed']:.4f} ({100 * r.theory['difference_from_undeformed']:+.2f} %), "
                         f"at the deformed angle {r.theory['corrected']:.4f} "
                         f"({100 * r.theory['difference_from_corrected']:+.2g} %)")
            if r.rate_check:
                line += f"; half rate {100 * r.rate_check['relative_change']:+.2f} %"
            log(line + f" ({time.perf_counter() - t0:.1f} s)")
    rows = []
    for name, r in results.items():
        th = r.theory
        rc = r.rate_check
        rows.append(
            f"<tr><td><a href='{name}/summary.json'>{html.escape(name)}</a></td><td>{r.parameters['friction']}</td>"
            f"<td>{r.peak_stress_ratio:.4f}</td><td>{r.peak_axial_strain_pct:.3f}</td>"
            f"<td>{r.peak_friction_angle_deg:.1f}</td><td>{r.critical_state_friction_angle_deg:.1f}</td>"
            f"<td>{'' if not th else format(th['undeformed'], '.4f')}</td>"
            f"<td>{'' if not th else format(th['corrected'], '.4f') + ' (θ = ' + format(th['contact_angle_deg_cell'], '.2f') + '°)'}</td>"
            f"<td>{'' if not th else format(100 * th['difference_from_corrected'], '+.2g') + ' %'}</td>"
            f"<td>{'' if not rc else format(100 * rc['relative_change'], '+.2f') + ' %'}</td></tr>")
    pictures = "".join(f"<h2>{html.escape(n)}</h2><img src='{n}/curves.png' width='900'><br>"
                       f"<img src='{n}/assembly.png' width='420'><img src='{n}/rose.png' width='380'>"
                       for n in results)
    page = ("<!doctype html><meta charset='utf-8'><title>balldem: the biaxial test in a periodic cell</title>"
            "<h1>The biaxial test in a periodic cell</h1><p>Constant lateral stress σxx = σc, constant axial "
            "strain rate, no boundary (balldem.experiments.periodic; docs/experiments/periodic.md). The "
            "hexagonal lattice is the test of thesis §8.1.2 with nothing in the way: 8.35 at the undeformed "
            "60° contacts and at the deformed angle θ of the peak.</p><table border='1' cellpadding='4'>"
            "<tr><th>test</th><th>μ</th><th>peak σyy/σxx</th><th>at ε (%)</th><th>φ_peak (°)</th>"
            "<th>φ_cs (°)</th><th>8.35</th><th>8.35 at θ</th><th>DEM − 8.35 at θ</th><th>half rate</th></tr>"
            + "".join(rows) + "</table>" + pictures)
    out.mkdir(parents=True, exist_ok=True)
    from balldem.atomic import atomic_write_bytes

    atomic_write_bytes(out / "index.html", lambda fh: fh.write(page.encode()))
    return results
