"""A frictional gas without damping: linear momentum is conserved to rounding (the pair
forces are equal and opposite); angular momentum too in open space (the pair's moments
cancel the forces' moment exactly, d = a_i + a_j, and central differences conserve
Σ m x × v + I ω for such forces); the kinetic plus spring energy plus the friction
dissipation stays constant but for the integration error, bounded and O(Δt)."""

import numpy as np

from balldem.spheres import measure
from tests.spheres.scenes import gas


def _energy(m):
    return measure.kinetic_energy(m) + measure.strain_energy(m) + m.energy_accumulators[:, 0].sum()


def _run(friction, fraction, cycles_at_01=6000, seed=3):
    """Worst relative energy error over the run, the dissipated fraction, and the model."""
    m = gas(n=300, box=11.0, friction=friction, seed=seed)
    m.track_energy = True
    m.fraction = fraction
    p0 = measure.linear_momentum(m)
    scale = float((m.spheres["mass"] * np.abs(m.spheres["vx"])).sum())
    e0 = _energy(m)
    worst = 0.0
    for _ in range(20):
        m.cycle(int(round(cycles_at_01 / 20 * 0.1 / fraction)))
        worst = max(worst, abs(_energy(m) - e0) / e0)
        assert np.all(np.abs(measure.linear_momentum(m) - p0) < 1e-12 * scale)
    assert m.rebuilds > 3  # the spheres moved through the box (wrapping, rebuilds)
    return worst, m.energy_accumulators[:, 0].sum() / e0


def test_elastic_gas_conserves_momentum_and_energy():
    worst, _ = _run(0.0, 0.1)
    assert worst < 1e-3


def test_frictional_gas_energy_balance_converges_at_first_order():
    """With sliding, the friction dissipation of a step, μF_n (|F_trial| − μF_n)/k_s (as the
    2-D engine), is exact only as Δt → 0: the balance error is first order in Δt (measured:
    4 % of the dissipation at FRACTION 0.1, 2 % at 0.05)."""
    worst1, dissipated1 = _run(0.3, 0.1)
    worst2, dissipated2 = _run(0.3, 0.05)
    assert dissipated1 > 0.2 and dissipated2 > 0.2  # the gas did slide: the test is not vacuous
    assert worst1 < 0.05 * dissipated1
    assert 0.35 < worst2 / worst1 < 0.65


def test_open_gas_conserves_angular_momentum():
    m = gas(n=200, box=12.0, friction=0.5, periodic=False, bounded=False, seed=5)
    L0 = measure.angular_momentum(m)
    s = m.spheres
    scale = float((s["mass"] * np.hypot(s["x"], s["y"]) * np.abs(s["vx"])).sum())
    m.cycle(4000)
    assert m.contacts_state.rebuilds > 3
    assert np.all(np.abs(measure.angular_momentum(m) - L0) < 1e-12 * scale)
