"""Model.set_radii: discs with radii of their own, masses m = ρπr² and I = mr²/2 of
their type's density, the time step FRACTION × the critical step of the smallest
(lightest) disc, exact restarts, and bad input named before anything changes."""

import math

import numpy as np
import pytest

import balldem
from balldem.errors import InputError
from balldem.kernels import layout as L


def model(bounded=True):
    m = balldem.Model(20.0, 20.0, threads=1, bounded=bounded)
    m.set_type(1, radius=1.0, density=2.0, normal_stiffness=1e6, shear_stiffness=4e5, friction=0.3)
    m.set_type(2, radius=0.8, density=1.0, normal_stiffness=1e6, shear_stiffness=1e6, friction=0.3)
    m.create_discs([3.0, 7.0, 11.0], [5.0, 5.0, 5.0], 1)
    m.create_discs([3.0, 7.0], [10.0, 10.0], 2)
    m.fraction = 0.3
    return m


def critical(rho, r, k):
    """Cundall & Strack's 2√(m/k) of one disc of radius r (no damping)."""
    return 2.0 * math.sqrt(rho * math.pi * r * r / k)


def test_masses_inertias_and_the_step_of_the_smallest_disc():
    m = model()
    before = m.timestep
    assert before == pytest.approx(0.3 * min(critical(2.0, 1.0, 1e6), critical(1.0, 0.8, 1e6)), rel=1e-14)
    m.set_radii([1, 2, 3], [1.5, 0.4, 1.2])
    d = m.discs
    assert d["radius"].tolist() == [1.5, 0.4, 1.2, 0.8, 0.8]
    assert np.allclose(d["mass"][:3], 2.0 * math.pi * np.array([1.5, 0.4, 1.2]) ** 2, rtol=1e-15)
    slots = m.state.discs.slots_of([1, 2, 3])
    inertia = 1.0 / m.state.discs.D[L.INV_INERTIA, slots]
    assert np.allclose(inertia, 0.5 * d["mass"][:3] * np.array([1.5, 0.4, 1.2]) ** 2, rtol=1e-15)
    # the smallest disc (0.4, type 1) now sets the step; the type's radius (1.0) no longer does
    assert m.timestep == pytest.approx(0.3 * critical(2.0, 0.4, 1e6), rel=1e-14)
    assert m.timestep < before
    assert m.types.get(1).radius == 1.0  # the type is left alone
    # growing every disc of type 1 past the others: type 2's discs set it again
    m.set_radii([1, 2, 3], 3.0)
    assert m.timestep == pytest.approx(0.3 * min(critical(2.0, 3.0, 1e6), critical(1.0, 0.8, 1e6)), rel=1e-14)


def test_the_step_with_damping_is_the_damped_limit_of_the_smallest_disc():
    m = model()
    m.set_damping(0.05, 10.0)
    m.set_radii([4], 0.3)
    dt0 = critical(1.0, 0.3, 1e6)
    omega = 2.0 / dt0
    xi = m.damping.fraction_of_critical(omega)
    assert m.timestep == pytest.approx(0.3 * dt0 * (math.sqrt(1 + xi * xi) - xi), rel=1e-14)


def test_unchanged_radii_give_the_step_bit_for_bit():
    m = model()
    dt = m.timestep
    m.set_radii([1, 2, 3, 4, 5], [1.0, 1.0, 1.0, 0.8, 0.8])
    assert m.timestep == dt


def test_a_restart_keeps_the_radii_and_continues_bit_for_bit(tmp_path):
    def run():
        m = model(bounded=False)
        m.set_radii([1, 2, 3, 4, 5], [2.2, 2.2, 1.3, 0.5, 3.6])  # discs 1, 2, 4 and 5 overlap: they push apart
        m.cycle(200)
        return m

    a = run()
    a.save(tmp_path / "a.ckpt")
    b = balldem.Model.load(tmp_path / "a.ckpt")
    assert b.discs["radius"].tobytes() == a.discs["radius"].tobytes()
    assert b.discs["mass"].tobytes() == a.discs["mass"].tobytes()
    assert b.timestep == a.timestep
    a.cycle(300)
    b.cycle(300)
    assert b.discs.tobytes() == a.discs.tobytes()
    assert a.discs["vx"].any()  # something moved


@pytest.mark.parametrize("discs, radii, argument", [
    ([1, 9], [1.0, 1.0], "discs"),
    ([1, 1], [1.0, 2.0], "discs"),
    ("1", [1.0], "discs"),
    ([[1, 2]], [1.0, 1.0], "discs"),
    ([1, 2], [1.0], "radii"),
    ([1, 2], [1.0, -2.0], "radii"),
    ([1, 2], [1.0, float("nan")], "radii"),
    ([1, 2], ["a", "b"], "radii"),
])
def test_bad_input_is_named_and_changes_nothing(discs, radii, argument):
    m = model()
    before, dt = m.discs.tobytes(), m.timestep
    with pytest.raises(InputError) as err:
        m.set_radii(discs, radii)
    assert err.value.argument == argument
    assert m.discs.tobytes() == before and m.timestep == dt


def test_a_type_without_density_is_refused():
    m = balldem.Model(10.0, 10.0)
    m.set_type(1, radius=1.0)
    m.create_discs([5.0], [5.0], 1)
    with pytest.raises(InputError) as err:
        m.set_radii([1], [0.5])
    assert err.value.argument == "discs" and "density" in str(err.value)
    assert m.discs["radius"][0] == 1.0


def test_generate_places_with_it():
    from balldem.generate import UniformRadius, random_placement

    m = balldem.Model(30.0, 30.0)
    m.set_type(1, density=1.5, normal_stiffness=1e6, shear_stiffness=1e6)
    m.fraction = 0.25
    p = random_placement(m, UniformRadius(0.3, 0.9), n=200, seed=8)
    rmin = float(p.r.min())
    assert m.timestep == pytest.approx(0.25 * critical(1.5, rmin, 1e6), rel=1e-14)
    assert np.array_equal(m.discs["radius"], p.r)


def test_a_new_density_keeps_each_disc_its_own_radius():
    """set_type(density=...) after set_radii: each disc the mass ρπr² of its own radius."""
    m = balldem.Model(20, 20)
    m.set_type(1, radius=1.0, density=2.0, normal_stiffness=1e6, shear_stiffness=1e6)
    m.create_discs(np.array([3.0, 8.0, 14.0]), np.array([5.0, 5.0, 5.0]), 1)
    m.set_radii([1, 2], [0.5, 1.5])
    m.set_type(1, density=3.0)
    d = m.discs
    np.testing.assert_allclose(d["radius"], [0.5, 1.5, 1.0])
    np.testing.assert_allclose(d["mass"], 3.0 * np.pi * np.array([0.5, 1.5, 1.0]) ** 2, rtol=1e-15)
    m.set_type(1, radius=1.2)  # a new type radius: every disc of the type has it again
    np.testing.assert_allclose(m.discs["mass"], 3.0 * np.pi * 1.2 ** 2, rtol=1e-15)
