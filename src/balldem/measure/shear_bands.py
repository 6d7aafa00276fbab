"""Shear bands read from gaps at the original horizontal contacts (thesis 8.2, 8.3,
8.4; figs 8.10–8.45, 8.47, 8.48, 8.57).

The thesis reads its shear bands off the deformation pictures: "the discrete shear
band patterns, shown in this chapter, are based on observations of gaps created
at horizontal contacts" (8.4).  In a FORM packing (thesis 7.3.1) every disc
touches its two row neighbours along a horizontal contact; the sample fails by
"gap creation along inclined discrete shear bands" (8.3.1), and "maximum stress
ratio occurs when there is a continuous (though not necessarily straight) line of
gaps between the two platten boundaries" (8.3.1).  This module makes those
observations numbers.

Definitions (all on the *original* horizontal contacts of
:class:`~balldem.experiments.result.BiaxialResult`, i.e. those horizontal and
carrying force when the platens were introduced):

opened
    a contact is open at a recorded cycle when its gap (centre distance − r₁ − r₂)
    exceeds ``gap_threshold`` × r̄ₚ, r̄ₚ = (r₁ + r₂)/2 the pair's mean radius.
    The default 1e-3 (a thousandth of a radius) is well below the consolidation
    overlap of the thesis tests (force ≈ 2rσ = 8000 on k = 1.5e6: overlap ≈ 5e-3 r)
    and well above round-off, so "open" means the discs have separated, not that
    they merely stopped pressing (that state, force zero without a gap, is the
    *unloaded* state of fig 8.57, :func:`horizontal_force_state`).

lattice of horizontal contacts
    each contact sits at the midpoint of its pair's *initial* centres.  Its row is
    round((y_mid − y_min)/(√3 r̄)), y_min the lowest initial disc centre and r̄ the
    mean radius (rows of a FORM packing are √3 r apart).  In the hexagonal packing
    the contacts of adjacent rows are offset by r laterally, so each contact has two
    "diagonal" neighbours in the row above (at Δx = ±r) and two in the row below;
    the segment joining diagonal neighbours is inclined at 60° to the horizontal —
    the direction of the close-packed lines along which the discs slip.
    Two contacts are *linked* when their rows differ by one and ``|Δx| ≤ 1.5 r̄``
    (only the diagonal neighbours qualify; the next contact is 3 r̄ away).  With
    ``same_row=True`` contacts of the same row with ``|Δx| ≤ 2.5 r̄`` (the row
    neighbours, 2 r̄ apart) are linked as well, which lets a band step sideways.

band
    a connected component of the graph of *open* contacts and their links.

connected path from one platen to the other
    a band containing an open contact of the lowest row of horizontal contacts
    (the row of discs on the bottom platen) and one of the highest row (the row on
    the top platen).  The band may zig-zag, be reflected (a "V"), or branch — the
    thesis' "not necessarily straight" line of gaps.

initiation strain
    the axial strain at which the first gap opens: at the first recorded row
    where some contact is open, the strain at which each newly opened contact's
    gap crossed the threshold, interpolated linearly between that row and the row
    before; the smallest of those.  If a contact is open at the first recorded row
    the initiation strain is that row's strain (``open_at_start`` counts these).

path strain
    the strain at which the first platen-to-platen band forms: at the first row
    with such a band, the contacts open in both that row and the row before are
    taken as open, and the newly opened ones are added in the order of their
    interpolated crossing strains; the crossing strain of the one that completes
    the band is the path strain.

peak
    the largest recorded stress ratio σ_y/σ_x (thesis 8.1) and its strain.

Not for periodic cells: every definition here is that of a sample between
platens (a band from one platen to the other; rows counted from the bottom one;
gaps and midpoints from the differences of the centres).  A result marked
periodic (``result.periodic`` true, a ``result.cell`` matrix, or a periodic
``result.model``, as :class:`balldem.experiments.periodic.PeriodicResult` holds) is refused with
:class:`InputError` by :func:`check_result`, so by every analysis of this module
and the biaxial pictures and VTK series built on it.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import asdict, dataclass, field

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from balldem.errors import InputError
from balldem.measure.particle_stress import periodic_result
from balldem.model.snapshot import Snapshot
from balldem.model.validate import real

DEFAULT_GAP_THRESHOLD = 1e-3

#: a gap one could see on a plot (thesis 7.3.4: small gaps "cannot always be observed from the
#: graph-plots"): 0.05 r̄ₚ, 2.5 % of a diameter, about 0.2 mm on a disc drawn 8 mm across.  The
#: chapter-8 report gives the gap counts at both thresholds (issue 10).
VISIBLE_GAP_THRESHOLD = 0.05
DEFAULT_FORCE_TOLERANCE = 1e-3

#: codes of :attr:`HorizontalForceState.state` (fig 8.57)
LOADED, UNLOADED, OPEN = 0, 1, 2
STATE_NAMES = ("loaded", "unloaded", "open")


# ---------------------------------------------------------------------- input checks
def _array(name, value, ndim, dtype=float):
    try:
        a = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a numeric array, got {value!r}") from None
    if a.ndim != ndim:
        raise InputError(f"{name} must be a {ndim}-D array, got shape {a.shape}")
    return a


def check_result(result, name="result"):
    """Check the parts of a :class:`BiaxialResult` the analyses use; raise
    :class:`InputError` naming the offending attribute and its value or shape.
    Returns (record, pairs (H, 2) int, gap (T, H), fn (T, H), radius, x0, y0).
    A periodic result is refused (module docstring)."""
    if periodic_result(result):
        raise InputError(f"{name} is a test in a periodic cell: the shear-band analysis of the original "
                         "horizontal contacts is defined between platens (thesis 8.2–8.4: bands from one platen "
                         "to the other, gaps from centre differences) and has no meaning in a cell; use "
                         "balldem.measure.force_chains and the fabric of balldem.measure.fabric instead")
    for attr in ("record", "horizontal_pairs", "horizontal_gap", "horizontal_fn", "radius",
                 "initial_x", "initial_y"):
        if not hasattr(result, attr):
            raise InputError(f"{name} must be a BiaxialResult (it has no attribute {attr!r}), got {result!r}")
    record = np.asarray(result.record)
    if record.dtype.names is None or not {"axial_strain_pct", "stress_ratio", "cycle"} <= set(record.dtype.names):
        raise InputError(f"{name}.record must be a record array with axial_strain_pct, stress_ratio and cycle, "
                         f"got dtype {record.dtype}")
    if record.ndim != 1 or record.shape[0] == 0:
        raise InputError(f"{name}.record must hold at least one recorded row, got shape {record.shape}")
    radius = _array(f"{name}.radius", result.radius, 1)
    n = radius.shape[0]
    if n == 0 or not np.all(np.isfinite(radius)) or np.any(radius <= 0):
        raise InputError(f"{name}.radius must hold positive finite radii, got {result.radius!r}")
    x0 = _array(f"{name}.initial_x", result.initial_x, 1)
    y0 = _array(f"{name}.initial_y", result.initial_y, 1)
    if x0.shape != (n,) or y0.shape != (n,):
        raise InputError(f"{name}.initial_x and initial_y must have shape ({n},) like radius, "
                         f"got {x0.shape} and {y0.shape}")
    pairs = np.asarray(result.horizontal_pairs)
    if pairs.size == 0:
        pairs = pairs.reshape(0, 2)
    if pairs.ndim != 2 or pairs.shape[1] != 2 or (pairs.size and not np.issubdtype(pairs.dtype, np.integer)):
        raise InputError(f"{name}.horizontal_pairs must be an (H, 2) integer array of disc numbers, "
                         f"got {result.horizontal_pairs!r}")
    pairs = pairs.astype(np.int64)
    if pairs.size and (pairs.min() < 1 or pairs.max() > n):
        bad = pairs[(pairs < 1) | (pairs > n)][0]
        raise InputError(f"{name}.horizontal_pairs names disc {int(bad)}, discs are numbered 1 to {n}")
    t, h = record.shape[0], pairs.shape[0]
    gap = _array(f"{name}.horizontal_gap", result.horizontal_gap, 2) if h else np.zeros((t, 0))
    fn = _array(f"{name}.horizontal_fn", result.horizontal_fn, 2) if h else np.zeros((t, 0))
    if gap.shape != (t, h):
        raise InputError(f"{name}.horizontal_gap must have shape ({t}, {h}) (rows of record, horizontal pairs), "
                         f"got {gap.shape}")
    if fn.shape != (t, h):
        raise InputError(f"{name}.horizontal_fn must have shape ({t}, {h}) (rows of record, horizontal pairs), "
                         f"got {fn.shape}")
    return record, pairs, gap, fn, radius, x0, y0


def _threshold(gap_threshold):
    return real("gap_threshold", gap_threshold, nonnegative=True)


def initial_snapshot(result):
    """The consolidated state as a :class:`Snapshot` (strain 0, the first recorded
    cycle): initial positions, rotation markers at 0, platens touching the top and
    bottom rows, the original horizontal contacts with their first recorded
    forces (thesis 8.1: platens introduced touching, no overlap)."""
    record, pairs, _, fn, radius, x0, y0 = check_result(result)
    return Snapshot(cycle=int(record["cycle"][0]), axial_strain_pct=0.0, x=x0.copy(), y=y0.copy(),
                    rotation=np.zeros_like(x0),
                    platen_y=(float((y0 - radius).min()), float((y0 + radius).max())),
                    contact_pairs=pairs.copy(), contact_fn=np.abs(fn[0]).astype(float))


# ---------------------------------------------------------------------- lattice
@dataclass
class HorizontalLattice:
    """The original horizontal contacts as a lattice (module docstring, thesis 8.2).

    pairs: (H, 2) disc numbers; x, y: (H,) initial contact midpoints; row: (H,)
    row index (0 = the lowest disc row of the packing); radius: (H,) pair mean
    radius; spacing: the mean disc radius r̄ used for rows and links;
    bottom_row/top_row: the lowest and highest row holding a horizontal contact;
    edges: (E, 2) indices of linked contacts; same_row: whether row neighbours are
    linked."""

    pairs: np.ndarray
    x: np.ndarray
    y: np.ndarray
    row: np.ndarray
    radius: np.ndarray
    spacing: float
    bottom_row: int
    top_row: int
    edges: np.ndarray
    same_row: bool = False
    neighbours: list = field(default_factory=list, repr=False)

    @property
    def size(self):
        return int(self.pairs.shape[0])


def horizontal_lattice(result, *, same_row=False):
    """Build the lattice of original horizontal contacts of ``result`` (thesis 8.2,
    the rows of FORM 7.3.1): rows from the initial midpoints, links between
    diagonal neighbours in adjacent rows (``|Δrow| = 1``, ``|Δx| ≤ 1.5 r̄``) and, with
    ``same_row``, between row neighbours (``Δrow = 0``, ``|Δx| ≤ 2.5 r̄``)."""
    if not isinstance(same_row, (bool, np.bool_)):
        raise InputError(f"same_row must be True or False, got {same_row!r}")
    _, pairs, _, _, radius, x0, y0 = check_result(result)
    rbar = float(radius.mean())
    i, j = pairs[:, 0] - 1, pairs[:, 1] - 1
    xm, ym = 0.5 * (x0[i] + x0[j]), 0.5 * (y0[i] + y0[j])
    row = np.rint((ym - float(y0.min())) / (math.sqrt(3.0) * rbar)).astype(np.int64)
    h = pairs.shape[0]
    if h:
        drow = np.abs(row[:, None] - row[None, :])
        dx = np.abs(xm[:, None] - xm[None, :])
        link = (drow == 1) & (dx <= 1.5 * rbar)
        if same_row:
            link |= (drow == 0) & (dx <= 2.5 * rbar) & ~np.eye(h, dtype=bool)
        a, b = np.nonzero(np.triu(link, 1))
        edges = np.stack([a, b], 1)
        bottom, top = int(row.min()), int(row.max())
    else:
        edges = np.zeros((0, 2), np.int64)
        bottom = top = 0
    neighbours = [[] for _ in range(h)]
    for a, b in edges:
        neighbours[a].append(int(b))
        neighbours[b].append(int(a))
    return HorizontalLattice(pairs=pairs, x=xm, y=ym, row=row, radius=0.5 * (radius[i] + radius[j]),
                             spacing=rbar, bottom_row=bottom, top_row=top, edges=edges,
                             same_row=bool(same_row), neighbours=neighbours)


def open_mask(result, gap_threshold=DEFAULT_GAP_THRESHOLD):
    """(T, H) booleans: original horizontal contact h open at record row t, i.e.
    gap > ``gap_threshold`` × pair mean radius (module docstring, thesis 8.2)."""
    thr = _threshold(gap_threshold)
    _, pairs, gap, _, radius, _, _ = check_result(result)
    rp = 0.5 * (radius[pairs[:, 0] - 1] + radius[pairs[:, 1] - 1])
    return gap > thr * rp[None, :]


def bands(lattice, is_open):
    """The bands (thesis 8.2): connected components of the open contacts of
    ``lattice`` (``is_open``: (H,) booleans).  Returns a list of index arrays,
    largest first."""
    is_open = np.asarray(is_open, dtype=bool)
    if is_open.shape != (lattice.size,):
        raise InputError(f"is_open must have shape ({lattice.size},), got {is_open.shape}")
    idx = np.flatnonzero(is_open)
    if idx.size == 0:
        return []
    labels = _labels(lattice, is_open)
    out = [idx[labels[idx] == k] for k in np.unique(labels[idx])]
    out.sort(key=lambda a: (-a.size, int(a[0])))
    return out


def _labels(lattice, is_open):
    h = lattice.size
    e = lattice.edges
    keep = is_open[e[:, 0]] & is_open[e[:, 1]] if e.size else np.zeros(0, bool)
    e = e[keep]
    g = coo_matrix((np.ones(e.shape[0]), (e[:, 0], e[:, 1])), shape=(h, h))
    _, labels = connected_components(g, directed=False)
    return labels


def _spans(lattice, is_open):
    """(spanning, max rows spanned by one band) for one open set."""
    if not is_open.any():
        return False, 0
    labels = _labels(lattice, is_open)
    idx = np.flatnonzero(is_open)
    lab = labels[idx]
    rows = lattice.row[idx]
    best, spanning = 0, False
    for k in np.unique(lab):
        r = rows[lab == k]
        lo, hi = int(r.min()), int(r.max())
        best = max(best, hi - lo + 1)
        if lo == lattice.bottom_row and hi == lattice.top_row:
            spanning = True
    return spanning, best


def spanning_path(lattice, is_open):
    """One shortest chain of linked open contacts from the bottom row to the top
    row (thesis 8.3.1: "a continuous line of gaps between the two platten
    boundaries"), as contact indices from bottom to top; [] if there is none."""
    is_open = np.asarray(is_open, dtype=bool)
    start = [int(k) for k in np.flatnonzero(is_open & (lattice.row == lattice.bottom_row))]
    prev = {k: -1 for k in start}
    queue = deque(start)
    while queue:
        k = queue.popleft()
        if lattice.row[k] == lattice.top_row:
            path = []
            while k != -1:
                path.append(k)
                k = prev[k]
            return path[::-1]
        for nb in lattice.neighbours[k]:
            if is_open[nb] and nb not in prev:
                prev[nb] = k
                queue.append(nb)
    return []


# ---------------------------------------------------------------------- histories
def _crossing_strains(e0, e1, g0, g1):
    """Linear interpolation of the strain at which gap − threshold crosses zero."""
    denom = g1 - g0
    frac = np.where(denom > 0, -g0 / np.where(denom > 0, denom, 1.0), 1.0)
    return e0 + np.clip(frac, 0.0, 1.0) * (e1 - e0)


def opening_strains(result, gap_threshold=DEFAULT_GAP_THRESHOLD):
    """(H,) axial strain (%) at which each original horizontal contact first
    opened (gap crossed ``gap_threshold`` × pair mean radius, interpolated
    linearly between recorded rows); NaN for contacts that never opened, the
    first row's strain for contacts open from the start (thesis 8.2)."""
    thr = _threshold(gap_threshold)
    record, pairs, gap, _, radius, _, _ = check_result(result)
    rp = 0.5 * (radius[pairs[:, 0] - 1] + radius[pairs[:, 1] - 1])
    excess = gap - thr * rp[None, :]
    is_open = excess > 0
    strain = np.asarray(record["axial_strain_pct"], float)
    out = np.full(pairs.shape[0], np.nan)
    ever = is_open.any(axis=0)
    first = np.argmax(is_open, axis=0)
    for h in np.flatnonzero(ever):
        t = int(first[h])
        if t == 0:
            out[h] = strain[0]
        else:
            out[h] = _crossing_strains(strain[t - 1], strain[t], excess[t - 1, h], excess[t, h])
    return out


def opening_history(result, gap_threshold=DEFAULT_GAP_THRESHOLD, *, same_row=False, lattice=None):
    """Per recorded row: ``n_open`` (open original horizontal contacts),
    ``spanning`` (a platen-to-platen band exists) and ``band_rows`` (rows spanned
    by the tallest band), with ``axial_strain_pct`` and ``cycle`` (thesis 8.3.1,
    figs 8.47/8.48).  The band analysis is repeated only where the open set
    changes."""
    lattice = lattice or horizontal_lattice(result, same_row=same_row)
    mask = open_mask(result, gap_threshold)
    record = np.asarray(result.record)
    t = mask.shape[0]
    spanning = np.zeros(t, bool)
    band_rows = np.zeros(t, np.int64)
    last = None
    for k in range(t):
        if last is not None and np.array_equal(mask[k], mask[k - 1]):
            spanning[k], band_rows[k] = last
            continue
        last = _spans(lattice, mask[k])
        spanning[k], band_rows[k] = last
    return {"axial_strain_pct": np.asarray(record["axial_strain_pct"], float),
            "cycle": np.asarray(record["cycle"]), "n_open": mask.sum(axis=1),
            "spanning": spanning, "band_rows": band_rows}


# ---------------------------------------------------------------------- report
@dataclass
class ShearBandReport:
    """The shear-band numbers of one biaxial test (thesis 8.2, 8.3.1; see the
    module docstring for the definitions).  Strains are axial strains in per cent;
    a quantity that did not occur in the test is None."""

    gap_threshold: float
    same_row_links: bool
    n_horizontal: int
    n_rows: int
    open_at_start: int
    initiation_strain_pct: float | None
    initiation_cycle: int | None
    initiation_stress_ratio: float | None
    first_opened: list
    path_strain_pct: float | None
    path_cycle: int | None
    path: list
    peak_stress_ratio: float
    peak_strain_pct: float
    peak_cycle: int
    path_minus_peak_pct: float | None
    opened_at_path: int | None
    opened_at_peak: int
    opened_at_end: int
    band_rows_at_peak: int
    contacts_at_start: int | None
    contacts_at_peak: int | None
    contacts_at_end: int | None
    final_strain_pct: float

    def as_dict(self):
        """Plain JSON-ready dict (lists of [disc, disc] pairs, None for 'never')."""
        d = asdict(self)
        d["first_opened"] = [[int(a), int(b)] for a, b in self.first_opened]
        d["path"] = [[int(a), int(b)] for a, b in self.path]
        return d

    def summary(self):
        """Two lines of text for a report."""
        def s(v):
            return "never" if v is None else f"{v:.3f} %"
        return (f"horizontal contacts {self.n_horizontal} in {self.n_rows} rows, gap threshold "
                f"{self.gap_threshold:g} r; first gap at {s(self.initiation_strain_pct)}, platen-to-platen band at "
                f"{s(self.path_strain_pct)}, peak stress ratio {self.peak_stress_ratio:.4g} at "
                f"{self.peak_strain_pct:.3f} %\nopen at peak {self.opened_at_peak}, at end {self.opened_at_end} "
                f"({self.final_strain_pct:.3f} %)")


def _interp(x, xp, fp):
    return float(np.interp(x, xp, fp)) if np.all(np.diff(xp) >= 0) else float(fp[np.argmin(np.abs(xp - x))])


def shear_band_report(result, gap_threshold=DEFAULT_GAP_THRESHOLD, *, same_row=False):
    """Analyse one biaxial test's original horizontal contacts (thesis 8.2, 8.3.1):
    initiation strain, the strain at which a platen-to-platen band of gaps first
    forms, and how both compare with the peak stress ratio.  Returns a
    :class:`ShearBandReport`."""
    thr = _threshold(gap_threshold)
    record, pairs, gap, _, radius, _, _ = check_result(result)
    lattice = horizontal_lattice(result, same_row=same_row)
    if lattice.size and lattice.bottom_row == lattice.top_row:
        raise InputError(f"result.horizontal_pairs must span at least two rows of discs to define a "
                         f"platen-to-platen band, got all {lattice.size} in row {lattice.bottom_row}")
    strain = np.asarray(record["axial_strain_pct"], float)
    ratio = np.asarray(record["stress_ratio"], float)
    cycles = np.asarray(record["cycle"])
    contacts = np.asarray(record["contacts"]) if "contacts" in record.dtype.names else None
    rp = lattice.radius
    excess = gap - thr * rp[None, :]
    mask = excess > 0
    hist = opening_history(result, thr, lattice=lattice)
    n_open = hist["n_open"]

    if not np.any(np.isfinite(ratio)):
        raise InputError("result.record stress_ratio holds no finite value")
    ipk = int(np.nanargmax(ratio))

    # initiation
    init_strain = init_cycle = init_ratio = None
    first_opened = []
    any_open = mask.any(axis=1)
    if any_open.any():
        t = int(np.argmax(any_open))
        newly = np.flatnonzero(mask[t])
        if t == 0:
            s = np.full(newly.size, strain[0])
        else:
            s = _crossing_strains(strain[t - 1], strain[t], excess[t - 1, newly], excess[t, newly])
        init_strain = float(s.min())
        init_cycle = int(cycles[t])
        first_opened = [tuple(int(v) for v in pairs[h]) for h in newly[np.argsort(s, kind="stable")]]
        init_ratio = float(ratio[t]) if t == 0 else _interp(init_strain, strain[t - 1:t + 1], ratio[t - 1:t + 1])

    # first platen-to-platen band
    path_strain = path_cycle = opened_at_path = None
    path = []
    if hist["spanning"].any():
        t = int(np.argmax(hist["spanning"]))
        path_cycle = int(cycles[t])
        opened_at_path = int(n_open[t])
        if t == 0:
            path_strain = float(strain[0])
            path_idx = spanning_path(lattice, mask[0])
        else:
            current = mask[t - 1] & mask[t]
            newly = np.flatnonzero(mask[t] & ~mask[t - 1])
            s = _crossing_strains(strain[t - 1], strain[t], excess[t - 1, newly], excess[t, newly])
            path_strain = float(strain[t])
            for k in np.argsort(s, kind="stable"):
                current[newly[k]] = True
                if _spans(lattice, current)[0]:
                    path_strain = float(s[k])
                    break
            path_idx = spanning_path(lattice, current)
        path = [tuple(int(v) for v in pairs[h]) for h in path_idx]

    return ShearBandReport(
        gap_threshold=thr, same_row_links=bool(same_row), n_horizontal=lattice.size,
        n_rows=(lattice.top_row - lattice.bottom_row + 1) if lattice.size else 0,
        open_at_start=int(mask[0].sum()),
        initiation_strain_pct=init_strain, initiation_cycle=init_cycle, initiation_stress_ratio=init_ratio,
        first_opened=first_opened, path_strain_pct=path_strain, path_cycle=path_cycle, path=path,
        peak_stress_ratio=float(ratio[ipk]), peak_strain_pct=float(strain[ipk]), peak_cycle=int(cycles[ipk]),
        path_minus_peak_pct=None if path_strain is None else path_strain - float(strain[ipk]),
        opened_at_path=opened_at_path, opened_at_peak=int(n_open[ipk]), opened_at_end=int(n_open[-1]),
        band_rows_at_peak=int(hist["band_rows"][ipk]),
        contacts_at_start=None if contacts is None else int(contacts[0]),
        contacts_at_peak=None if contacts is None else int(contacts[ipk]),
        contacts_at_end=None if contacts is None else int(contacts[-1]),
        final_strain_pct=float(strain[-1]))


# ---------------------------------------------------------------------- fig 8.57
@dataclass
class HorizontalForceState:
    """The state of the original horizontal contacts at one recorded row (thesis
    8.4, fig 8.57): each is *open* (a gap above the threshold), *unloaded* (no gap
    but no force either — the "metastable" contacts of 8.4) or *loaded* (normal
    force above ``force_tolerance`` × the mean horizontal normal force at the start
    of shearing).  ``state`` holds the codes LOADED = 0, UNLOADED = 1, OPEN = 2."""

    strain_pct: float
    cycle: int
    row_index: int
    pairs: np.ndarray
    gap: np.ndarray
    fn: np.ndarray
    state: np.ndarray
    reference_force: float

    def counts(self):
        return {name: int(np.sum(self.state == k)) for k, name in enumerate(STATE_NAMES)}

    def pairs_in(self, name):
        """(k, 2) disc numbers of the contacts in state ``name`` (loaded, unloaded, open)."""
        if name not in STATE_NAMES:
            raise InputError(f"state name must be one of {', '.join(STATE_NAMES)}, got {name!r}")
        return self.pairs[self.state == STATE_NAMES.index(name)]

    def as_dict(self):
        return {"strain_pct": self.strain_pct, "cycle": self.cycle, "reference_force": self.reference_force,
                "counts": self.counts(),
                **{name: self.pairs_in(name).tolist() for name in STATE_NAMES}}


def record_row_at(result, strain_pct, name="strain_pct"):
    """Index of the record row whose axial strain is nearest ``strain_pct``;
    InputError if the strain lies outside the recorded range (by more than one
    row's step)."""
    s = real(name, strain_pct)
    strain = np.asarray(result.record["axial_strain_pct"], float)
    step = float(np.max(np.abs(np.diff(strain)))) if strain.size > 1 else 0.0
    lo, hi = float(np.nanmin(strain)), float(np.nanmax(strain))
    if s < lo - step - 1e-12 or s > hi + step + 1e-12:
        raise InputError(f"{name} must lie within the recorded strains {lo:g} to {hi:g} %, got {strain_pct!r}")
    return int(np.nanargmin(np.abs(strain - s)))


def horizontal_force_state(result, strain_pct, gap_threshold=DEFAULT_GAP_THRESHOLD,
                           force_tolerance=DEFAULT_FORCE_TOLERANCE):
    """The fig 8.57 picture as numbers: which original horizontal contacts carry
    force, which touch without force and which are open at the recorded row
    nearest ``strain_pct`` (thesis 8.4).  Returns a :class:`HorizontalForceState`."""
    thr = _threshold(gap_threshold)
    tol = real("force_tolerance", force_tolerance, nonnegative=True)
    record, pairs, gap, fn, radius, _, _ = check_result(result)
    t = record_row_at(result, strain_pct)
    rp = 0.5 * (radius[pairs[:, 0] - 1] + radius[pairs[:, 1] - 1])
    ref = float(np.mean(np.abs(fn[0]))) if pairs.shape[0] else 0.0
    state = np.full(pairs.shape[0], LOADED, np.int8)
    state[np.abs(fn[t]) <= tol * ref] = UNLOADED
    state[gap[t] > thr * rp] = OPEN
    return HorizontalForceState(strain_pct=float(record["axial_strain_pct"][t]), cycle=int(record["cycle"][t]),
                                row_index=t, pairs=pairs.copy(), gap=gap[t].copy(), fn=fn[t].copy(),
                                state=state, reference_force=ref)
