"""Contact-normal fabric, its anisotropies and the coordination of a disc assembly
(issue 12, point 6; ``docs/measurements.md``, "Fabric and force chains").

The contacts are the project's one definition (:mod:`balldem.measure.contacts`):
the listed pairs whose stored normal force is positive, ``model.contacts``;
disc–wall contacts (``model.wall_contacts``, normal from the wall to the disc)
only with ``walls=True``.  n is the unit contact normal, t = (−n_y, n_x), f_n and
f_s the normal and shear force on the second disc along n and t.

Fabric tensor (Satake 1982, Oda 1982)
    φ_ij = Σ_c w_c n_i n_j / Σ_c w_c, trace 1.  Unweighted (w = 1) it is the
    contact-normal fabric; ``weighted=True`` takes w = f_n, the normal-force-weighted
    fabric (e.g. Majmudar & Behringer 2005, Nature 435, 1079).  With ``discs`` each
    contact has w = ½ × (how many of its two discs are selected): the sum over the
    selected discs of their own contacts, each seen from both sides (the particle
    average of Bagi 1996, as :func:`balldem.measure.stress_ratio_interior` weights).

Anisotropy (Rothenburg & Bathurst 1989, Géotechnique 39(4), 601–614)
    The second-order Fourier approximation of the distribution of contact normals,
    E(θ) = (1/2π)[1 + a cos 2(θ − θ_a)], has exactly the fabric tensor
    φ = ∫ E n⊗n dθ = ½ I + (a/4) [[cos 2θ_a, sin 2θ_a], [sin 2θ_a, −cos 2θ_a]], so
    a = 2(φ₁ − φ₂) (for the unit trace; 2(φ₁ − φ₂)/(φ₁ + φ₂) in general) and θ_a
    is the direction of the major principal value φ₁.  a runs from 0 (isotropic)
    to 2 (every normal along one line).  In tensor form E(θ) = (1/2π)(1 + a_ij n_i
    n_j) with a_ij = 4 φ'_ij, φ' the deviator of φ.

Force anisotropies (Rothenburg & Bathurst 1989)
    In the tensor form of Ouadfel & Rothenburg (2001, Comput. Geotech. 28, 111–126),
    written for 2D: the direction-averaged normal and shear forces f̄_n(θ) = f₀[1 + a_n cos 2(θ − θ_n)]
    and f̄_t(θ) = −f₀ a_t sin 2(θ − θ_t) follow from the moment tensors::

        F^n_ij = (1/N_c) Σ_c f_n n_i n_j / (1 + a_kl n_k n_l),
        F^t_ij = (1/N_c) Σ_c f_s ½(n_i t_j + t_i n_j) / (1 + a_kl n_k n_l),

    whose expectation is (1/2π)∫ f̄ … dθ: f₀ = tr F^n, a_n = 2(F^n₁ − F^n₂)/f₀ in
    the direction θ_n of F^n₁, a_t = 2(F^t₁ − F^t₂)/f₀ in the direction θ_t of
    F^t₁.  The division by 2πE(θ) needs a second-order E that is a distribution,
    a ≤ 1 (and 1 + a_kl n_k n_l > 0 at every contact); otherwise a_n and a_t are
    NaN.

Stress-force-fabric relation (Rothenburg & Bathurst 1989)
    For equal branch lengths l̄, σ_ij = (N_c l̄/A) <f_n n_i n_j + f_s n_i t_j>; with
    the three second-order distributions above this is exactly::

        σ_ij = (N_c l̄ f₀/2A) [(1 + ¼ a_kl a^n_kl) δ_ij + ½ (a_ij + a^n_ij + a^t_ij)],

    (a^n_ij = 4F^n'_ij/f₀, a^t_ij = 4F^t'_ij/f₀, as a_ij = 4φ'_ij), so
    (σ₁ − σ₂)/(σ₁ + σ₂) = ½ amp(a + a^n + a^t) / (1 + ¼ a:a^n), amp(·) the
    amplitude ½(λ₁ − λ₂) of a 2D deviator: :attr:`ForceAnisotropy.stress_ratio_estimate`.
    With the directions coinciding and the product a·a_n neglected it is
    Rothenburg & Bathurst's ½(a + a_n + a_t).

Coordination
    Mean coordination Z = 2C/N (:func:`balldem.measure.coordination_number`, with or
    without the disc–wall contacts).  Mechanical coordination (Thornton 2000,
    Géotechnique 50(1), 43–53): Z_m = (2C − N₁)/(N − N₀ − N₁), N₀ and N₁ the discs
    with no and with one contact — exactly the mean number of contacts of the discs
    with at least two, the rattlers (fewer than two contacts) left out with their own
    ends of their contacts (:func:`mechanical_coordination`; ``recursive=True``
    removes rattlers until none is left, the jamming literature's variant).  The
    sliding fraction is :func:`balldem.measure.sliding_fraction`.

A hexagonal packing has φ = ½ I, a = 0 (thesis fig 7.1: normals at 0°, ±60°).

Periodic cells: every measurement here reads only the contact normals (``nx``,
``ny``, from disc1 to disc2 — in a periodic cell to the image of disc2 that
touches disc1, i.e. along the branch vector ``lx``, ``ly``), the forces and the
contacts per disc, never a difference of disc centres, so it holds as it is in a
periodic cell and does not change when the assembly is translated through it; a
periodic hexagonal lattice, having no boundary, has φ = ½ I over all its contacts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from balldem.errors import InputError
from balldem.measure.contacts import contacts_per_disc  # noqa: F401  (also part of this module's API)


@dataclass(frozen=True)
class Fabric:
    """A fabric tensor φ (trace 1) and its Fourier anisotropy (module docstring)."""

    tensor: np.ndarray  # (2, 2)
    anisotropy: float  # a = 2(φ₁ − φ₂)
    direction_deg: float  # θ_a, the direction of φ₁, in [−90, 90)
    contacts: int

    @property
    def deviator(self):
        """φ' = φ − ½ tr φ · I."""
        return self.tensor - 0.5 * np.trace(self.tensor) * np.eye(2)

    @property
    def principal(self):
        """(φ₁, φ₂), φ₁ ≥ φ₂."""
        v = np.linalg.eigvalsh(self.tensor)
        return float(v[1]), float(v[0])

    @property
    def anisotropy_tensor(self):
        """a_ij = 4 φ'_ij / tr φ: E(θ) = (1/2π)(1 + a_ij n_i n_j)."""
        return 4.0 * self.deviator / np.trace(self.tensor)


@dataclass(frozen=True)
class ForceAnisotropy:
    """Rothenburg & Bathurst's (1989) anisotropies of contact normals (a, θ_a), normal
    forces (a_n, θ_n) and shear forces (a_t, θ_t), f₀ the mean normal force, and
    their stress-force-fabric estimate of (σ₁ − σ₂)/(σ₁ + σ₂) (module docstring)."""

    a: float
    theta_a_deg: float
    a_n: float
    theta_n_deg: float
    a_t: float
    theta_t_deg: float
    f0: float
    contacts: int
    stress_ratio_estimate: float  # (σ₁ − σ₂)/(σ₁ + σ₂) from a, a_n, a_t; ≈ ½(a + a_n + a_t)


def principal_anisotropy(tensor):
    """(2(λ₁ − λ₂)/(λ₁ + λ₂), direction of λ₁ in degrees in [−90, 90)) of a symmetric
    2×2 tensor (its symmetric part): the Fourier anisotropy of Rothenburg & Bathurst
    (1989) for a fabric or force moment tensor; NaN for a zero trace."""
    t = np.asarray(tensor, float)
    t = 0.5 * (t + t.T)
    values, vectors = np.linalg.eigh(t)
    v = vectors[:, 1]
    angle = (math.degrees(math.atan2(v[1], v[0])) + 90.0) % 180.0 - 90.0
    tr = values[0] + values[1]
    return (float(2.0 * (values[1] - values[0]) / tr) if tr != 0 else float("nan")), angle


def _deviator_amplitude(tensor):
    """½(λ₁ − λ₂) of the symmetric part of a 2×2 tensor and the direction of λ₁ (degrees)."""
    t = 0.5 * (np.asarray(tensor, float) + np.asarray(tensor, float).T)
    values, vectors = np.linalg.eigh(t)
    v = vectors[:, 1]
    return 0.5 * float(values[1] - values[0]), (math.degrees(math.atan2(v[1], v[0])) + 90.0) % 180.0 - 90.0


def fabric_from_normals(nx, ny, weights=None):
    """The fabric φ_ij = Σ w n_i n_j / Σ w of unit normals (nx, ny) (Satake 1982; Oda
    1982), weights ``weights`` (default 1 each), with its anisotropy a = 2(φ₁ − φ₂)
    and direction θ_a (Rothenburg & Bathurst 1989).  ``contacts``: the normals with a
    positive weight.  NaN for no normals."""
    nx, ny = np.asarray(nx, float).ravel(), np.asarray(ny, float).ravel()
    if nx.shape != ny.shape:
        raise InputError(f"nx and ny must have the same shape, got {nx.shape} and {ny.shape}")
    w = np.ones_like(nx) if weights is None else np.asarray(weights, float).ravel()
    if w.shape != nx.shape:
        raise InputError(f"weights must have one value per normal ({nx.size}), got shape {w.shape}")
    if np.any(w < 0) or not np.all(np.isfinite(w)):
        raise InputError("weights must be finite and non-negative")
    total = float(w.sum())
    if nx.size == 0 or total <= 0:
        return Fabric(np.full((2, 2), np.nan), float("nan"), float("nan"), 0)
    phi = np.array([[np.sum(w * nx * nx), np.sum(w * nx * ny)], [np.sum(w * nx * ny), np.sum(w * ny * ny)]]) / total
    a, angle = principal_anisotropy(phi)
    return Fabric(phi, a, angle, int(np.count_nonzero(w > 0)))


def _disc_mask(model, discs):
    """A boolean mask by disc number − 1 from a mask or a list of disc numbers."""
    n = model.n
    arr = np.asarray(discs)
    if arr.dtype == bool:
        if arr.shape != (n,):
            raise InputError(f"a disc mask must have one entry per disc ({n}), got shape {arr.shape}")
        return arr
    nums = arr.astype(np.int64).ravel()
    if nums.size and (nums.min() < 1 or nums.max() > n):
        raise InputError(f"disc numbers run from 1 to {n}, got {int(nums.min())}..{int(nums.max())}")
    mask = np.zeros(n, bool)
    mask[nums - 1] = True
    return mask


def contact_normals(model, walls=False, discs=None):
    """(nx, ny, fn, fs, w) of the contacts carrying force: disc–disc (``model.contacts``)
    and, with ``walls``, disc–wall (normal from the wall to the disc); w the contact's
    weight, 1, or with ``discs`` (a mask by number − 1 or disc numbers) ½ × the number
    of its discs selected (module docstring)."""
    c = model.contacts
    c = c[c["fn"] > 0]
    parts = [(c["nx"], c["ny"], c["fn"], c["fs"])]
    sel = None if discs is None else _disc_mask(model, discs)
    ws = [np.ones(c.size) if sel is None else 0.5 * (sel[c["disc1"] - 1].astype(float) + sel[c["disc2"] - 1])]
    if walls:
        w = model.wall_contacts
        w = w[w["fn"] > 0]
        parts.append((w["nx"], w["ny"], w["fn"], w["fs"]))
        ws.append(np.ones(w.size) if sel is None else 0.5 * sel[w["disc"] - 1].astype(float))
    nx, ny, fn, fs = (np.concatenate([p[k] for p in parts]).astype(float) for k in range(4))
    return nx, ny, fn, fs, np.concatenate(ws)


def fabric_tensor(model, *, walls=False, weighted=False, discs=None):
    """The contact-normal fabric of ``model`` (module docstring): φ_ij = <n_i n_j> over
    the disc–disc contacts carrying force (Satake 1982; Oda 1982), a = 2(φ₁ − φ₂) and
    θ_a (Rothenburg & Bathurst 1989).

    walls : bool
        Count the disc–wall contacts too (default False).
    weighted : bool
        The normal-force-weighted fabric Σ f_n n_i n_j / Σ f_n (default False).
    discs : array, optional
        A mask (by disc number − 1) or disc numbers: each contact weighted by half the
        number of its discs selected (the particle average; e.g. the interior).
    """
    nx, ny, fn, _, w = contact_normals(model, walls, discs)
    if weighted:
        w = w * fn
    return fabric_from_normals(nx, ny, w)


def force_anisotropy_from_arrays(nx, ny, fn, fs=None, weights=None):
    """Rothenburg & Bathurst's (1989) a, a_n, a_t from per-contact normals and forces
    (module docstring; tensor form of Ouadfel & Rothenburg 2001 in 2D).  ``weights``
    count contacts (default 1 each, as in :func:`fabric_from_normals`)."""
    nx, ny, fn = (np.asarray(v, float).ravel() for v in (nx, ny, fn))
    fs = np.zeros_like(fn) if fs is None else np.asarray(fs, float).ravel()
    w = np.ones_like(fn) if weights is None else np.asarray(weights, float).ravel()
    if not (nx.shape == ny.shape == fn.shape == fs.shape == w.shape):
        raise InputError("nx, ny, fn, fs and weights must have one value per contact")
    fab = fabric_from_normals(nx, ny, w)
    nan = float("nan")
    if fab.contacts == 0:
        return ForceAnisotropy(nan, nan, nan, nan, nan, nan, nan, 0, nan)
    A = fab.anisotropy_tensor
    e = 1.0 + A[0, 0] * nx * nx + 2.0 * A[0, 1] * nx * ny + A[1, 1] * ny * ny  # 2π E(θ_c)
    total = float(w.sum())
    if fab.anisotropy > 1.0 or np.any(e[w > 0] <= 1e-12):  # E(θ) < 0 somewhere: no distribution
        return ForceAnisotropy(fab.anisotropy, fab.direction_deg, nan, nan, nan, nan,
                               float(np.sum(w * fn) / total), fab.contacts, nan)
    tx, ty = -ny, nx
    g = w / e / total
    Fn = np.array([[np.sum(g * fn * nx * nx), np.sum(g * fn * nx * ny)],
                   [np.sum(g * fn * nx * ny), np.sum(g * fn * ny * ny)]])
    sxy = 0.5 * (nx * ty + tx * ny)
    Ft = np.array([[np.sum(g * fs * nx * tx), np.sum(g * fs * sxy)], [np.sum(g * fs * sxy), np.sum(g * fs * ny * ty)]])
    f0 = float(np.trace(Fn))
    if not f0 > 0:
        return ForceAnisotropy(fab.anisotropy, fab.direction_deg, nan, nan, nan, nan, f0, fab.contacts, nan)
    half_n, th_n = _deviator_amplitude(Fn)
    half_t, th_t = _deviator_amplitude(Ft)
    An = 4.0 * (Fn - 0.5 * f0 * np.eye(2)) / f0
    At = 4.0 * (0.5 * (Ft + Ft.T) - 0.5 * np.trace(Ft) * np.eye(2)) / f0
    total_dev, _ = _deviator_amplitude(A + An + At)  # ½(λ₁ − λ₂) of a deviator with eigenvalues ±a: a
    estimate = 0.5 * total_dev / (1.0 + 0.25 * float(np.sum(A * An)))
    return ForceAnisotropy(fab.anisotropy, fab.direction_deg, 4.0 * half_n / f0, th_n, 4.0 * half_t / f0, th_t,
                           f0, fab.contacts, estimate)


def force_anisotropy(model, *, walls=False, discs=None):
    """Rothenburg & Bathurst's (1989) anisotropies of ``model``'s contacts: normals (a,
    θ_a), normal forces (a_n, θ_n), shear forces (a_t, θ_t), and the estimate ≈ ½(a +
    a_n + a_t) of (σ₁ − σ₂)/(σ₁ + σ₂) (module docstring).  ``walls``, ``discs`` as in
    :func:`fabric_tensor`."""
    nx, ny, fn, fs, w = contact_normals(model, walls, discs)
    return force_anisotropy_from_arrays(nx, ny, fn, fs, w)


def fourier_density(theta, anisotropy, direction_deg):
    """E(θ) = (1/2π)[1 + a cos 2(θ − θ_a)] (Rothenburg & Bathurst 1989), θ in radians."""
    return (1.0 + anisotropy * np.cos(2.0 * (np.asarray(theta, float) - math.radians(direction_deg)))) / (2.0 * math.pi)


def rattlers(model, walls=False, recursive=False):
    """(N,) mask of the rattlers: discs with fewer than two contacts (Thornton 2000).
    ``recursive``: also the discs left with fewer than two contacts among the
    non-rattlers, repeated until none is left."""
    k = contacts_per_disc(model, walls)
    out = k < 2
    if not recursive:
        return out
    c = model.contacts
    c = c[c["fn"] > 0]
    i, j = c["disc1"] - 1, c["disc2"] - 1
    kw = np.zeros(model.n, np.int64)
    if walls:
        w = model.wall_contacts
        np.add.at(kw, w["disc"][w["fn"] > 0] - 1, 1)
    while True:
        keep = ~out[i] & ~out[j]
        k2 = kw.copy()
        np.add.at(k2, i[keep], 1)
        np.add.at(k2, j[keep], 1)
        new = out | (k2 < 2)
        if np.array_equal(new, out):
            return out
        out = new


def mechanical_coordination(model, walls=False, recursive=False):
    """Thornton's (2000) mechanical coordination Z_m = (2C − N₁)/(N − N₀ − N₁): the mean
    number of contacts of the discs with at least two (module docstring).  ``walls``:
    count disc–wall contacts as contacts of their disc.  ``recursive``: remove
    rattlers (and their contacts, from both ends) until none is left, and average
    the contacts left.  NaN when every disc is a rattler."""
    k = contacts_per_disc(model, walls)
    if not recursive:
        keep = k >= 2
        return float(k[keep].mean()) if keep.any() else float("nan")
    out = rattlers(model, walls, recursive=True)
    if out.all():
        return float("nan")
    c = model.contacts
    c = c[c["fn"] > 0]
    i, j = c["disc1"] - 1, c["disc2"] - 1
    both = ~out[i] & ~out[j]
    total = 2 * int(both.sum())
    if walls:
        w = model.wall_contacts
        total += int(np.count_nonzero(~out[w["disc"][w["fn"] > 0] - 1]))
    return total / int(np.count_nonzero(~out))


@dataclass(frozen=True)
class Microstructure:
    """One row of microstructure numbers (:func:`microstructure`)."""

    contacts: int
    coordination: float  # Z = 2C/N (+ C_w/N with walls)
    mechanical_coordination: float  # Thornton 2000
    rattlers: int
    sliding_fraction: float
    fabric: Fabric
    forces: ForceAnisotropy
    force_chains: int
    force_chain_fraction: float  # discs in chains / N


def microstructure(model, *, walls=False, chains=True):
    """Z, Z_m, rattlers, sliding fraction (:func:`balldem.measure.sliding_fraction`),
    fabric and force anisotropies and, with ``chains``, the force chains of
    :func:`balldem.measure.force_chains.force_chains` (default parameters)."""
    from balldem.measure.contacts import coordination_number, sliding_fraction

    n_chains, frac = 0, float("nan")
    if chains:
        from balldem.measure.force_chains import force_chains

        fc = force_chains(model)
        n_chains, frac = len(fc.chains), float(fc.mask.mean()) if model.n else float("nan")
    fab = fabric_tensor(model, walls=walls)
    return Microstructure(fab.contacts, coordination_number(model, walls=walls),
                          mechanical_coordination(model, walls), int(rattlers(model, walls).sum()),
                          sliding_fraction(model), fab, force_anisotropy(model, walls=walls), n_chains, frac)
