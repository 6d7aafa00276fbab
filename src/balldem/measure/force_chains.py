"""Force chains (issue 12, point 6; ``docs/measurements.md``, "Fabric and force chains").

The criterion of Peters, Muthuswamy, Wibowo & Tordesillas (2005, "Characterization
of force chains in granular material", Phys. Rev. E 72, 041307), as this module
states and applies it:

1. Each disc's particle stress σ^p (:mod:`balldem.measure.particle_stress`, disc
   area, disc–wall contacts counted) has its major (most compressive) principal
   value σ₁^p and direction d_p.
2. A disc is *highly stressed* when σ₁^p > ``stress_factor`` × the mean of σ₁^p
   over all the discs (Peters et al.: above the average; ``stress_factor=1``).
3. A contact (p, q) between two highly stressed discs is a *candidate link* when
   its branch direction b (centre to centre) is within ``angle_deg`` of both
   discs' major directions: abs(b·d_p) ≥ cos α and abs(b·d_q) ≥ cos α (α = 45° by
   default, a choice of this module: Peters et al. leave the threshold angle as a
   parameter).
4. Chains are quasi-linear: on each side of its major direction (sign of b·d_p) a
   disc keeps only its best-aligned candidate link (largest abs(b·d_p)), and a link
   is a *chain link* when both its discs keep it.  Every disc thus has at most two
   chain links, one forward and one back, and the connected sets are paths (a
   closed ring, which needs each disc to bend its chain by ≥ 90°, would be opened
   at its lowest disc).
5. A *force chain* is such a path of at least ``min_length`` discs (3, Peters et
   al.'s "three or more particles").

In a periodic cell the branch direction b of step 3 is that of the contact's
branch vector (``model.contacts["lx"], ["ly"]``: disc1 to the image of disc2 that
touches it), not of the difference of the centres, and the particle stresses are
the periodic ones (:mod:`balldem.measure.particle_stress`), so the chains are the
same wherever the assembly lies in the cell; a chain may run through the cell's
sides (its discs, listed in order, then lie on both sides of the cell).

The same criterion reads a biaxial snapshot (:func:`snapshot_force_chains`): the
snapshot keeps normal forces only, so the shear forces are taken as 0 there and
the walls (platens) are not counted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from balldem.errors import InputError
from balldem.measure.particle_stress import (
    ParticleStress, particle_stress, particle_stress_from_arrays, periodic_result,
)

STRESS_FACTOR = 1.0
ANGLE_DEG = 45.0
MIN_LENGTH = 3


@dataclass(frozen=True)
class ForceChains:
    """The force chains of an assembly (module docstring); discs by number − 1 in the
    per-disc arrays, disc numbers (1-based) in ``chains`` and ``links``."""

    chains: list  # of (L,) int arrays: the disc numbers of each chain, in order along it
    mask: np.ndarray  # (N,) bool: disc in a force chain
    chain_id: np.ndarray  # (N,) int: 1 + index of the disc's chain in ``chains``, 0 for none
    high_stress: np.ndarray  # (N,) bool: σ₁^p > stress_factor × mean σ₁^p
    links: np.ndarray  # (K, 2) disc numbers (smaller first) of the links of the force chains
    stress: ParticleStress
    threshold: float  # stress_factor × mean σ₁^p
    parameters: dict = field(default_factory=dict)

    @property
    def fraction(self):
        """The fraction of the discs in a force chain."""
        return float(self.mask.mean()) if self.mask.size else float("nan")

    @property
    def lengths(self):
        """(number of chains,) discs in each chain."""
        return np.array([len(ch) for ch in self.chains], np.int64)

    def contact_mask(self, pairs):
        """(C,) bool: which of the pairs (C, 2) of disc numbers are force-chain links
        (either order), e.g. for ``np.c_[model.contacts["disc1"], model.contacts["disc2"]]``."""
        pairs = np.asarray(pairs, np.int64).reshape(-1, 2)
        n = self.mask.size + 1
        if self.links.size == 0 or pairs.size == 0:
            return np.zeros(pairs.shape[0], bool)
        key = lambda a, b: np.minimum(a, b) * n + np.maximum(a, b)  # noqa: E731
        return np.isin(key(pairs[:, 0], pairs[:, 1]), key(self.links[:, 0], self.links[:, 1]))


def _check(stress_factor, angle_deg, min_length):
    try:
        sf, ang, ml = float(stress_factor), float(angle_deg), int(min_length)
    except (TypeError, ValueError):
        raise InputError("stress_factor and angle_deg must be numbers, min_length an integer") from None
    if not (math.isfinite(sf) and sf >= 0):
        raise InputError(f"stress_factor must be a non-negative number, got {stress_factor!r}")
    if not 0 < ang <= 90:
        raise InputError(f"angle_deg must be in (0, 90], got {angle_deg!r}")
    if ml < 2 or ml != min_length:
        raise InputError(f"min_length must be an integer of at least 2, got {min_length!r}")
    return sf, ang, ml


def chains_from_stress(x, y, stress, pairs, *, stress_factor=STRESS_FACTOR, angle_deg=ANGLE_DEG,
                       min_length=MIN_LENGTH, branch=None):
    """The force chains (module docstring, steps 2–5) from centres ``x``, ``y`` (N,),
    the :class:`ParticleStress` of the discs and the contact pairs (C, 2) of disc
    numbers.  ``branch`` (C, 2): the branch vectors from the first disc of each pair
    to the second (in a periodic cell to the touching image; default the difference
    of the centres).  Returns :class:`ForceChains`."""
    sf, ang, ml = _check(stress_factor, angle_deg, min_length)
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    n = x.size
    pairs = np.asarray(pairs, np.int64).reshape(-1, 2)
    major = stress.major
    threshold = sf * float(np.mean(major)) if n else float("nan")
    high = (major > threshold) & (major > 0) & (stress.contacts > 0)
    params = {"stress_factor": sf, "angle_deg": ang, "min_length": ml}
    none = ForceChains([], np.zeros(n, bool), np.zeros(n, np.int64), high, np.zeros((0, 2), np.int64), stress,
                       threshold, params)
    if pairs.size == 0:
        return none
    i, j = pairs[:, 0] - 1, pairs[:, 1] - 1
    sel = high[i] & high[j]
    if branch is not None:
        branch = np.asarray(branch, float).reshape(-1, 2)
        if branch.shape[0] != pairs.shape[0]:
            raise InputError(f"branch must be ({pairs.shape[0]}, 2), one branch vector per contact pair")
        bx, by = branch[sel, 0], branch[sel, 1]
    i, j = i[sel], j[sel]
    if branch is None:
        bx, by = x[j] - x[i], y[j] - y[i]
    b = np.hypot(bx, by)
    bx, by = bx / b, by / b
    d = stress.direction
    ci = bx * d[i, 0] + by * d[i, 1]  # b·d_i, b from i to j
    cj = bx * d[j, 0] + by * d[j, 1]  # b·d_j
    cos_a = math.cos(math.radians(ang)) - 1e-12
    ok = (np.abs(ci) >= cos_a) & (np.abs(cj) >= cos_a)
    i, j, ci, cj = i[ok], j[ok], ci[ok], cj[ok]
    m = i.size
    if m == 0:
        return none
    # directed candidates: (disc, side of its major direction, alignment, link); from j the branch is −b
    disc = np.r_[i, j]
    side = np.r_[ci > 0, -cj > 0]
    score = np.r_[np.abs(ci), np.abs(cj)]
    link = np.r_[np.arange(m), np.arange(m)]
    order = np.lexsort((-score, side, disc))
    disc, side, link = disc[order], side[order], link[order]
    first = np.ones(order.size, bool)
    first[1:] = (disc[1:] != disc[:-1]) | (side[1:] != side[:-1])
    kept = np.bincount(link[first], minlength=m) == 2  # kept by both of its discs
    li, lj = i[kept], j[kept]
    # walk the paths: every disc has at most two chain links
    nbrs = [[] for _ in range(n)]
    for a, c in zip(li.tolist(), lj.tolist()):
        nbrs[a].append(c)
        nbrs[c].append(a)
    seen = np.zeros(n, bool)
    paths = []
    nodes = np.unique(np.r_[li, lj])
    for start in sorted(nodes.tolist(), key=lambda v: (len(nbrs[v]) != 1, v)):  # ends first, then rings
        if seen[start]:
            continue
        path, prev, cur = [start], -1, start
        seen[start] = True
        while True:
            nxt = [v for v in nbrs[cur] if v != prev and not seen[v]]
            if not nxt:
                break
            prev, cur = cur, nxt[0]
            seen[cur] = True
            path.append(cur)
        paths.append(path)
    chains = [np.array(p, np.int64) + 1 for p in paths if len(p) >= ml]
    mask = np.zeros(n, bool)
    chain_id = np.zeros(n, np.int64)
    links = []
    for k, ch in enumerate(chains):
        mask[ch - 1] = True
        chain_id[ch - 1] = k + 1
        links += [(min(a, b), max(a, b)) for a, b in zip(ch[:-1].tolist(), ch[1:].tolist())]
    links = np.array(sorted(links), np.int64).reshape(-1, 2)
    return ForceChains(chains, mask, chain_id, high, links, stress, threshold, params)


def force_chains(model, *, stress_factor=STRESS_FACTOR, angle_deg=ANGLE_DEG, min_length=MIN_LENGTH, walls=True):
    """The force chains of ``model`` by the criterion of Peters et al. (2005) as stated
    in the module docstring: discs whose major principal particle stress exceeds
    ``stress_factor`` × the mean over the discs, linked where the branch vector is
    within ``angle_deg`` of both discs' major principal directions, in paths of at
    least ``min_length`` discs.  ``walls``: the disc–wall contacts count in the
    particle stresses (default True).  In a periodic cell the branch vectors are the
    contacts' ``lx``, ``ly`` (module docstring).  Returns :class:`ForceChains`."""
    d = model.discs
    c = model.contacts
    c = c[c["fn"] > 0]
    ps = particle_stress(model, walls=walls)
    branch = np.c_[c["lx"], c["ly"]] if getattr(model, "periodic", False) else None
    return chains_from_stress(d["x"], d["y"], ps, np.c_[c["disc1"], c["disc2"]], stress_factor=stress_factor,
                              angle_deg=angle_deg, min_length=min_length, branch=branch)


def force_chain_mask(model, **kwargs):
    """(N,) bool by disc number − 1: the discs in a force chain (:func:`force_chains`)."""
    return force_chains(model, **kwargs).mask


def force_chain_contacts(model, **kwargs):
    """(C,) bool, one per row of ``model.contacts``: the force-chain links (:func:`force_chains`)."""
    c = model.contacts
    return force_chains(model, **kwargs).contact_mask(np.c_[c["disc1"], c["disc2"]])


def snapshot_force_chains(result, snapshot, *, stress_factor=STRESS_FACTOR, angle_deg=ANGLE_DEG,
                          min_length=MIN_LENGTH):
    """The force chains of one snapshot of a biaxial result (positions, contact pairs
    and normal forces; ``result.radius``): the particle stresses from the normal
    forces alone, the platens not counted (module docstring).  A snapshot of a test
    in a periodic cell has no branch vectors and is refused (use
    :func:`force_chains` on the model)."""
    if periodic_result(result):
        raise InputError("result is a test in a periodic cell: its snapshots keep centres but no branch vectors, "
                         "so contacts across the cell's edge have no direction; use force_chains(model)")
    radius = np.asarray(result.radius, float)
    x, y = np.asarray(snapshot.x, float), np.asarray(snapshot.y, float)
    pairs = np.asarray(snapshot.contact_pairs, np.int64).reshape(-1, 2)
    fn = np.abs(np.asarray(snapshot.contact_fn, float).ravel())
    ps = particle_stress_from_arrays(x, y, radius, pairs, fn)
    return chains_from_stress(x, y, ps, pairs, stress_factor=stress_factor, angle_deg=angle_deg,
                              min_length=min_length)
