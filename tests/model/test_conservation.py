"""Conservation laws and the energy balance (issue 2, validation items 4 and 6)."""

import numpy as np
import pytest

from tests.model.gas import gas_model
from balldem import measure


def total_energy(m):
    return measure.kinetic_energy(m) + measure.strain_energy(m)


def energy_error(seed, fraction, cycles):
    m = gas_model(n_side=6, walls=True, friction=0.0, seed=seed)
    m.fraction = fraction
    e0 = total_energy(m)
    m.cycle(cycles)
    assert m.rebuilds > 100  # the neighbour list really was rebuilt as discs moved
    return abs(total_energy(m) - e0) / e0


def test_energy_conserved_in_box_without_damping():
    """10^5 cycles of an elastic frictionless gas in a box of walls: the energy
    error is that of the integration (impacts resolved by ~30 steps at FRACTION
    0.05) and shrinks with the step; the trajectories are chaotic, so three seeds.
    Measured: at FRACTION 0.05 at most 2.5e-3; at 0.1 (half the steps per impact)
    about ten times more on average."""
    fine = [energy_error(seed, 0.05, 100_000) for seed in (1, 2, 3)]
    coarse = [energy_error(seed, 0.1, 50_000) for seed in (1, 2, 3)]
    assert max(fine) < 5e-3
    assert np.mean(coarse) > 2.5 * np.mean(fine)


def test_momentum_conserved_without_walls():
    m = gas_model(n_side=6, walls=False, friction=0.5, radius_ratio=3.0)
    # an implosion: every disc heads for the centre, so they collide many times
    d = m.discs
    xc, yc = d["x"].mean(), d["y"].mean()
    rng = np.random.default_rng(7)
    for k in range(m.n):
        m.set_velocity(k + 1, vx=-(d["x"][k] - xc) + rng.normal(0, 1), vy=-(d["y"][k] - yc) + rng.normal(0, 1),
                       spin=rng.normal(0, 2))
    p0 = np.array(measure.momentum(m))
    touching = []
    m.attach(lambda mm: touching.append(sum(measure.contact_count(mm))), 10)
    m.cycle(20000)
    assert sum(touching) > 200  # the discs really collided (with friction, so spins changed)
    d = m.discs
    assert np.any(d["spin"] != 0)
    p1 = np.array(measure.momentum(m))
    scale = np.sum(d["mass"] * np.hypot(d["vx"], d["vy"]))
    # linear momentum: pair forces are equal and opposite, summed exactly -> round-off
    assert np.all(np.abs(p1[:2] - p0[:2]) < 1e-10 * scale)
    # angular momentum (orbital + spin): contact forces act at one point on both
    # discs; the leapfrog update conserves it to round-off as well (lever ~40)
    assert abs(p1[2] - p0[2]) < 1e-12 * scale * 40.0  # measured 3.5e-10 against 1.5e-8 here


def test_collisions_happen_in_gas():
    m = gas_model(n_side=6, walls=True, friction=0.3)
    seen = 0
    for _ in range(40):
        m.cycle(250)
        seen += sum(measure.contact_count(m))
    assert seen > 0


@pytest.mark.parametrize("friction,damping", [(0.0, None), (0.4, None), (0.4, (0.05, 5.0, 0, 0))])
def test_energy_balance_closes(friction, damping):
    """Work done by walls and gravity = Δ(stored + kinetic) + friction + damping."""
    m = gas_model(n_side=6, walls=True, friction=friction, radius_ratio=2.0)
    m.fraction = 0.05
    if damping:
        m.set_damping(*damping)
    m.set_gravity(0.0, -2.0)
    m.alter_wall("TOP", vy=-0.2)  # a moving wall does work
    measure.start_energy_tracking(m)
    m.cycle(60000)
    e = measure.energy_balance(m)
    assert e["work_in"] != 0.0
    if friction:
        assert e["friction"] > 0
    if damping:
        assert e["global_damping"] > 0 and e["contact_damping"] > 0
    # bookkeeping of a leapfrog scheme over many impacts (friction and wall work
    # are first order in dt): measured below 0.35 % at FRACTION 0.05 over four seeds
    assert abs(e["relative_residual"]) < 1e-2, e
