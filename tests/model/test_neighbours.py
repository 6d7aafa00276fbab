"""The neighbour list finds every contact: compared with brute force for discs of
radius ratio 10, and for moving, rotating walls (issue 2, neighbour search)."""

import numpy as np

from balldem import Model
from balldem.kernels.contact2d import closest_point_on_wall


def brute_force_pairs(m):
    d = m.discs
    x, y, r = d["x"], d["y"], d["radius"]
    dist = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    over = (r[:, None] + r[None, :]) - dist
    i, j = np.nonzero(np.triu(over > 0, 1))
    return set(zip(i + 1, j + 1))


def listed_overlapping_pairs(m):
    """The pairs of the Verlet list (model.state.contacts) that overlap now, as disc numbers."""
    d, c = m.state.discs, m.state.contacts
    i = np.repeat(np.arange(d.n), np.diff(c.start))
    j = c.pj.astype(np.int64)
    over = d.radius[i] + d.radius[j] - np.hypot(d.x[j] - d.x[i], d.y[j] - d.y[i]) > 0
    a, b = d.order[i[over]] + 1, d.order[j[over]] + 1
    return {(int(min(p, q)), int(max(p, q))) for p, q in zip(a, b)}


def dense_polydisperse():
    """Discs of radius 1 on a square lattice with gaps of 0.05 and discs of radius 0.1
    (ratio 10) rattling in the holes, in a box of walls, under gravity."""
    m = Model(40, 40, threads=1)
    for t, r in ((1, 1.0), (2, 0.1)):
        m.set_type(t, radius=r, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.3)
    m.set_type(3, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.3)
    s = 2.05
    g = 5 + s * np.arange(12)
    x, y = np.meshgrid(g, g)
    m.create_discs(x.ravel(), y.ravel(), 1)
    x, y = np.meshgrid(g[:-1] + s / 2, g[:-1] + s / 2)
    m.create_discs(x.ravel(), y.ravel(), 2)
    rng = np.random.default_rng(5)
    for k in range(m.n):
        m.set_velocity(k + 1, vx=rng.normal(0, 0.5), vy=rng.normal(0, 0.5))
    lo, hi = 4.0, g[-1] + 1.0
    c, half = 0.5 * (lo + hi), 0.5 * (hi - lo) + 1
    for name, args in (("BOT", (c, lo, 0)), ("TOP", (c, hi, 0)), ("LEFT", (lo, c, 90)), ("RIGH", (hi, c, 90))):
        m.define_wall(name, *args, half, half, type=3)
    m.set_gravity(0, -5.0)
    m.fraction = 0.1
    return m


def test_pairs_match_brute_force_polydisperse():
    m = dense_polydisperse()
    seen = mixed = 0
    r = m.discs["radius"]
    for _ in range(30):
        m.cycle(400)
        found = listed_overlapping_pairs(m)
        assert found == brute_force_pairs(m)  # every pair that overlaps now is in the list
        seen += len(found)
        mixed += sum(int(r[a - 1] != r[b - 1]) for a, b in found)
        # and the contacts (stored force > 0) are the pairs that overlapped at the last force update
        assert len(m.contacts) == m.contact_count()[0]
    # measured: 2418 contacts seen over the samples, 59 of them between a large and a small disc
    assert seen > 1000 and mixed > 20
    assert m.rebuilds > 100


def test_walls_moving_and_rotating_contacts_found():
    m = Model(60, 60, threads=1, bounded=False)  # discs fall off the sweeping wall's ends and out of the space
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.2)
    rng = np.random.default_rng(1)
    gx, gy = np.meshgrid(np.arange(20, 40, 1.5), np.arange(20, 40, 1.5))
    m.create_discs(gx.ravel() + rng.uniform(-0.2, 0.2, gx.size), gy.ravel() + rng.uniform(-0.2, 0.2, gx.size), 1)
    m.define_wall("SWEE", 30, 15, 0, 12, 12, vy=1.0, spin_deg=20.0, type=1)
    m.set_gravity(0, -5.0)  # the discs fall onto the rising, turning wall
    m.fraction = 0.1
    wl = m.walls_table.data
    touched = 0
    for _ in range(120):
        m.cycle(100)
        d = m.discs
        expect = set()
        for k in range(m.n):
            px, py = closest_point_on_wall(wl, 0, d["x"][k], d["y"][k])
            if np.hypot(d["x"][k] - px, d["y"][k] - py) < d["radius"][k]:
                expect.add(k + 1)
        c = m.state.contacts
        dd = m.state.discs
        listed = set()
        for k, slot in enumerate(c.wall_disc):
            px, py = closest_point_on_wall(wl, int(c.wall_index[k]), dd.x[slot], dd.y[slot])
            if np.hypot(dd.x[slot] - px, dd.y[slot] - py) < dd.radius[slot]:
                listed.add(dd.number(slot))
        assert listed == expect  # every disc the wall overlaps now is a listed candidate
        got = set(int(v) for v in m.wall_contacts["disc"])
        assert len(got) == m.contact_count()[1]
        touched += len(got)
    assert touched > 20  # the sweeping wall met discs (measured: 45 contacts over the samples)
    assert m.walls["angle_deg"][0] > 10  # it did rotate
