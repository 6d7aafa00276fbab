"""The energy guard and the working-space bound (issue 9)."""

import math

import numpy as np
import pytest

from balldem import InstabilityError, Model, measure
from balldem.errors import EnergyGrowthError, WorkingSpaceError
from balldem.model.guard import EnergyGuard


def two_overlapping_discs(fraction=1.0, stiffness=1e12, overlap=0.01, **kwargs):
    m = Model(40, 40, **kwargs)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=stiffness, shear_stiffness=stiffness)
    m.create_disc(19.0, 20.0, 1)
    m.create_disc(21.0 - overlap, 20.0, 1)
    m.fraction = fraction
    return m


def test_two_overlapping_discs_at_fraction_1_stop_with_the_cycle_named():
    """Issue 9: they flew apart with four times the stored energy and no error."""
    m = two_overlapping_discs()
    stored = 0.5 * (1e12 / 2) * 0.01 ** 2  # ½ k U², the two discs' springs in series
    with pytest.raises(EnergyGrowthError, match=r"between cycles 0 and \d+: the kinetic plus strain energy grew from "
                                                r"2\.5e\+07 to 1e\+08") as info:
        m.cycle(1000)
    # found at the first return of the compiled loop (the first neighbour rebuild)
    assert info.value.since == 0 and info.value.cycle == m.cycles <= 10
    assert info.value.energy == pytest.approx(4 * stored, rel=1e-6)
    assert isinstance(info.value, InstabilityError)


def test_the_same_discs_at_a_sound_step_are_not_stopped():
    m = two_overlapping_discs(fraction=0.3)
    m.cycle(1000)
    assert measure.kinetic_energy(m) <= 0.5 * (1e12 / 2) * 0.01 ** 2 * 1.1  # the spring's energy, as motion


def test_the_guard_can_be_switched_off():
    m = two_overlapping_discs(energy_margin=None)
    m.cycle(100)  # flies apart unchecked, as before
    assert m.cycles == 100


def test_work_of_walls_gravity_and_applied_forces_is_not_growth():
    """A wall pushing a packing, gravity and an applied force all put energy in: no error."""
    m = Model(30, 30)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.3)
    m.set_type(2, normal_stiffness=1e5, shear_stiffness=1e5)
    m.form_packing(10, 6, 1, x0=10.0, y0=5.0)
    m.define_wall("FLOR", 15, 5, 0, 10, 10, type=2)
    m.define_wall("PUSH", 9.9, 8, 90, 5, 5, vx=0.05, type=2)
    m.define_wall("STOP", 20.1, 8, 90, 5, 5, type=2)
    m.set_gravity(0, -10.0)
    m.apply_force(3, fx=50.0)
    m.fraction = 0.5
    m.cycle(3000)
    assert m._guard.checks > 20


def test_energy_injected_outside_the_accounts_is_caught():
    """A check compares with the work it knows about: energy that appears from
    nowhere (velocities multiplied behind the API's back) is caught at the next check."""
    m = two_overlapping_discs(fraction=0.2, stiffness=1e5)
    m.cycle(50)
    m.state.discs.D[3:5, :2] *= 10.0  # vx, vy ×10: the kinetic energy ×100
    with pytest.raises(EnergyGrowthError, match="the integration created energy"):
        m.cycle(50)


def test_check_interval_scales_with_the_model():
    assert EnergyGuard.interval(2, 1) == 1
    assert EnergyGuard.interval(20, 30) == 5
    assert EnergyGuard.interval(250, 750) == 100
    assert EnergyGuard.interval(100_000, 300_000) == 100


# ------------------------------------------------------------------ working space
def falling_disc(**kwargs):
    m = Model(10, 10, **kwargs)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
    m.create_disc(5.0, 1.0, 1)
    m.set_gravity(0, -10.0)
    return m


def test_a_disc_leaving_the_working_space_stops_the_run():
    """Issue 9: a disc found at y = -155 in a 40 x 40 space had continued silently."""
    m = falling_disc()
    with pytest.raises(WorkingSpaceError, match=r"at cycle (\d+): disc 1 left the working space "
                                                r"0 ≤ x ≤ 10.0, 0 ≤ y ≤ 10.0") as info:
        m.cycle(100_000)
    e = info.value
    assert e.disc == 1 and e.cycle == m.cycles and e.y < 0.0 and isinstance(e, InstabilityError)
    # stopped at the first cycle outside: the cycle before, it was inside
    v, dt = m.discs["vy"][0], m.timestep
    assert e.y - v * dt >= 0.0
    # the error is raised after the cycle completed: the state is consistent
    assert m.discs["y"][0] == e.y


def test_unbounded_model_lets_discs_go():
    m = falling_disc(bounded=False)
    m.cycle(5000)
    assert m.discs["y"][0] < -20.0


def test_bounded_flag_is_kept_in_the_restart(tmp_path):
    m = falling_disc(bounded=False)
    m.save(tmp_path / "r.npz")
    assert Model.load(tmp_path / "r.npz").bounded is False


def test_a_disc_very_far_away_does_not_break_the_neighbour_grid():
    """The cell grid's counts overflowed (undefined behaviour, a crash) for a disc
    1e200 away; they are enlarged in floating point first now."""
    m = Model(1e250, 1e250, bounded=False)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
    m.create_discs([1.0, 1.8, 1e200], [1.0, 1.0, 1e200], 1)
    m.cycle(3)
    assert len(m.contacts) == 1  # discs 1 and 2 overlap
    assert math.isfinite(float(np.sum(m.discs["x"])))


@pytest.mark.parametrize("bounded", [True, False])
def test_non_finite_still_named_as_such(bounded):
    """The working-space test and the finiteness test are one comparison chain in the
    motion loop: a disc driven to infinity is reported as non-finite either way."""
    m = falling_disc(bounded=bounded)
    m.apply_force(1, fx=1e308)
    m.set_velocity(1, vx=1e300)
    with pytest.raises(InstabilityError, match="disc 1 has a non-finite position or velocity"):
        m.cycle(10)


def test_a_model_stopped_outside_the_space_saves_and_loads(tmp_path):
    m = falling_disc()
    with pytest.raises(WorkingSpaceError):
        m.cycle(100_000)
    m.save(tmp_path / "r.npz")
    again = Model.load(tmp_path / "r.npz")  # to be looked at: not refused
    assert again.discs["y"][0] < 0.0
    with pytest.raises(WorkingSpaceError, match="disc 1 left the working space"):
        again.cycle(1)
