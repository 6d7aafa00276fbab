"""Contact counts, coordination and sliding (thesis 7.3.4: "the total number of
non-zero contacts").

A *contact* is a listed pair whose stored normal force — the force of the last
cycle — is positive (:meth:`balldem.model.contacts.ContactLists.count`, exposed as
:meth:`balldem.Model.contact_count`).  :attr:`balldem.Model.contacts` lists the same
pairs, with their geometry (normal, overlap) from the current positions, so
``len(model.contacts) == contact_count(model)[0]`` always; the overlap of a pair
that opened during the last motion step can be ≤ 0 there.
"""

from __future__ import annotations

import numpy as np

from balldem.kernels.measure2d import contact_stress_sum


def contact_stress_and_counts(model):
    """(Σ l_i f_j as 2×2, disc–disc contacts, disc–wall contacts) from the stored forces."""
    model.ensure_lists()
    s = model.state
    p, w = s.contacts.pairs(), s.contacts.wall_contacts()
    return contact_stress_sum(s.discs.n, s.discs.D, p.start, p.pj, p.image, model.cell.h, p.fs, p.fn, w.disc,
                              w.wall, w.fs, w.fn, s.walls.data)


def contact_count(model):
    """(disc–disc, disc–wall) contacts: listed pairs with a positive stored normal force
    (:meth:`balldem.Model.contact_count`, the one definition)."""
    return model.contact_count()


def coordination_number(model, walls=True):
    """Mean coordination Z = (2·C_dd + C_dw)/N (with ``walls``) or 2·C_dd/N: contacts
    per disc, each disc–disc contact counted for both discs."""
    ndd, ndw = contact_count(model)
    n = model.n
    return (2 * ndd + (ndw if walls else 0)) / n if n else float("nan")


def contacts_per_disc(model, walls=False):
    """(N,) the number of contacts carrying force of each disc (by number − 1): its
    disc–disc contacts and, with ``walls``, its disc–wall contacts."""
    k = np.zeros(model.n, np.int64)
    c = model.contacts
    c = c[c["fn"] > 0]
    np.add.at(k, c["disc1"] - 1, 1)
    np.add.at(k, c["disc2"] - 1, 1)
    if walls:
        w = model.wall_contacts
        np.add.at(k, w["disc"][w["fn"] > 0] - 1, 1)
    return k


def sliding_fraction(model):
    """Fraction of the disc–disc contacts (overlap > 0 now) at the Coulomb limit."""
    c = model.contacts
    return float(np.mean(c["sliding"])) if c.size else 0.0


def pair_gaps(model, pairs):
    """Gap of each pair of disc numbers (``pairs``: (P, 2)): centre distance − r₁ − r₂
    (negative: overlap; thesis 8.2's gaps at the original horizontal contacts); in a
    periodic cell the distance to the nearest image."""
    from balldem.kernels import layout as L

    d = model.state.discs
    i, j = d.slots_of(pairs[:, 0]), d.slots_of(pairs[:, 1])
    D = d.D
    dx, dy = D[L.X, j] - D[L.X, i], D[L.Y, j] - D[L.Y, i]
    if model.periodic:  # the nearest image through the cell
        from balldem.measure.particle_stress import minimum_image

        dx, dy = minimum_image(dx, dy, model.cell.h)
    return np.hypot(dx, dy) - D[L.RADIUS, i] - D[L.RADIUS, j]
