"""The energy guard of the sphere engine (balldem.spheres.guard): unstable runs stop with
its message, work put in is not growth, it does not change the run, and a restart
checks at the same cycles."""

import math

import numpy as np
import pytest

from balldem.errors import EnergyGrowthError, InputError, InstabilityError
from balldem.spheres import Model, measure
from balldem.spheres.arrays import fcc_lattice
from balldem.spheres.guard import FIRST_INTERVAL, SphereEnergyGuard
from tests.spheres.scenes import gas


def two_overlapping_spheres(fraction=1.0, stiffness=1e12, overlap=0.01, **kwargs):
    m = Model(40, 40, 40, **kwargs)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=stiffness, shear_stiffness=stiffness)
    m.create_spheres([19.0, 21.0 - overlap], [20.0, 20.0], [20.0, 20.0], 1)
    m.fraction = fraction
    return m


def state_bytes(m):
    sp = m.spheres
    return b"".join(sp[f].tobytes() for f in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz",
                                              "mx", "my", "mz")) + m.contacts["fn"].tobytes()


def test_two_overlapping_spheres_at_fraction_1_stop_with_the_cycles_named():
    """The disc engine's issue 9 in 3-D: at ω Δt = 2 the pair flies apart with four
    times the energy stored in its spring."""
    m = two_overlapping_spheres()
    stored = 0.5 * (1e12 / 2) * 0.01 ** 2  # ½ k U², the two springs in series
    with pytest.raises(EnergyGrowthError, match=r"between cycles 0 and 10: the kinetic plus strain energy of the "
                                                r"spheres grew from 2\.5e\+07 to 1e\+08") as info:
        m.cycle(1000)
    assert info.value.since == 0 and info.value.cycle == m.cycles == FIRST_INTERVAL
    assert info.value.energy == pytest.approx(4 * stored, rel=1e-6)
    assert isinstance(info.value, InstabilityError)


def test_the_same_spheres_at_a_sound_step_are_not_stopped():
    m = two_overlapping_spheres(fraction=0.3)
    m.cycle(2000)
    assert m.energy_guard.checks == 2
    assert measure.kinetic_energy(m) <= 0.5 * (1e12 / 2) * 0.01 ** 2 * 1.1


def test_the_guard_can_be_switched_off():
    m = two_overlapping_spheres(energy_margin=None)
    m.cycle(100)  # flies apart unchecked
    assert m.cycles == 100 and m.energy_guard.checks == 0
    assert "energy_margin=None" in SphereEnergyGuard.blind(m)


def test_energy_injected_outside_the_accounts_is_caught():
    m = two_overlapping_spheres(fraction=0.2, stiffness=1e5, bounded=False)
    m.cycle(50)
    m.state.D[3:6, :2] *= 10.0  # vx, vy, vz ×10 behind the API's back: the kinetic energy ×100
    with pytest.raises(EnergyGrowthError, match="the integration created energy"):
        m.cycle(2000)


def test_gravity_and_walls_at_rest_are_not_growth():
    """An elastic, frictionless gas falling on a floor in a box periodic in x and y:
    gravity's work turns into kinetic and strain energy (several times what there was),
    the spheres cross the periodic faces."""
    m = gas(n=150, box=8.0, periodic=(True, True, False), friction=0.0, seed=2, speed=0.5, bounded=False)
    m.define_wall("floor", (0, 0, 0), (0, 0, 1))
    m.set_gravity(gz=-20.0)
    e0 = measure.kinetic_energy(m)
    m.cycle(6000)
    assert m.energy_guard.checks >= 6
    assert measure.kinetic_energy(m) + measure.strain_energy(m) > 5 * e0  # the work mattered


def test_an_applied_force_across_periodic_faces_is_not_growth():
    """A sphere driven along x through a periodic box: Σ F·Δx must follow it through the
    wraps (three times round the box) and through speeds at which it crosses more than
    half the box between two checks."""
    m = Model(4, 4, 4, periodic=True)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
    m.create_spheres([2.0], [2.0], [2.0], 1)
    m.apply_force([1], (2.0, 0.0, 0.0))
    m.cycle(14_000)
    sp = m.spheres
    travelled = 0.5 * sp["vx"][0] * m.time
    assert travelled > 12 and sp["vx"][0] * 1000 * m.timestep > 2.0  # > half the box between checks
    assert m.energy_guard.checks >= 13
    assert measure.kinetic_energy(m) == pytest.approx(2.0 * travelled, rel=1e-3)


def lidded_lattice(velocity=-0.5, **kwargs):
    x, y, z, box = fcc_lattice(3, 3, 3, 1.0001)
    lx, ly, lz = box
    m = Model(lx + 0.4, ly + 0.4, lz + 0.4, **kwargs)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=8e4, friction=0.3)
    m.create_spheres(x + 0.35, y + 0.35, z + 0.35, 1)
    for name, p, nrm in (("x0", (0, 0, 0), (1, 0, 0)), ("x1", (lx + 0.4, 0, 0), (-1, 0, 0)),
                         ("y0", (0, 0, 0), (0, 1, 0)), ("y1", (0, ly + 0.4, 0), (0, -1, 0)),
                         ("floor", (0, 0, 0), (0, 0, 1))):
        m.define_wall(name, p, nrm)
    m.define_wall("lid", (0, 0, float(z.max()) + 0.35 + 0.5 + 0.01), (0, 0, -1), velocity=(0, 0, velocity))
    return m


def test_a_moving_wall_is_checked_with_energy_tracking_and_without():
    m = lidded_lattice()
    measure.start_energy_tracking(m)
    m.cycle(2000)  # the lid compresses the lattice: its work goes in, no error
    assert m.energy_guard.checks >= 2
    tracked = measure.energy_balance(m)["wall_work"]
    assert tracked > 10 * m.energy_baseline
    # without tracking the compiled loop sums the walls' work for the guard, -F_w.v_w dt every cycle:
    # the same run checks, and the sum is the tracked account's work (to rounding: other sums, same terms)
    plain = lidded_lattice()
    assert SphereEnergyGuard.blind(plain) is None
    plain.cycle(2000)
    assert plain.energy_guard.checks >= 2 and not plain.track_energy


def test_the_walls_work_summed_for_the_guard_is_the_tracked_work():
    """The guard's sum of −F_w·v_w Δt over the cycles equals the tracked account's Σ f·v_w Δt
    over the contacts (the same terms summed in another order; tracking changes no number of
    the run here: no dashpots, no local damping's energy)."""
    a = lidded_lattice(energy_margin=None)  # (no checks: nothing resets the sum)
    b = lidded_lattice()
    measure.start_energy_tracking(b)
    for m in (a, b):
        m.cycle(400)  # the lid reaches the lattice
    a.energy_guard.wall_work[0] = 0.0
    before = measure.energy_balance(b)["wall_work"]
    a.cycle(300)
    b.cycle(300)
    after = measure.energy_balance(b)["wall_work"]
    assert after - before > 0
    assert float(a.energy_guard.wall_work[0]) == pytest.approx(after - before, rel=1e-9)


def test_the_lid_that_creates_energy_is_caught_with_and_without_tracking():
    """The same compression at FRACTION 1 (12 contacts a sphere): the integration
    creates energy faster than the lid works."""
    for track in (True, False):
        m = lidded_lattice()
        if track:
            measure.start_energy_tracking(m)
        m.fraction = 1.0
        with pytest.raises(InstabilityError, match="went unstable"):
            m.cycle(2000)


def test_the_boundarys_work_is_estimated_without_tracking():
    """Four spheres at rest with gaps, pushed together by the stress-controlled boundary
    (no damping): all their energy is the boundary's work, which the guard estimates
    from the boundary's dimensions (−σ3 H̄ ΔA)."""
    m = Model(4, 4, 4)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e4, shear_stiffness=1e4, friction=0.3)
    c, h = 2.0, 0.5 + 0.05
    nums = m.create_spheres([c - h, c + h, c - h, c + h], [c - h, c - h, c + h, c + h], [2.0] * 4, 1)
    m.set_boundary(nums, 10.0, axis="z")
    m.cycle(5000)
    assert m.energy_guard.checks >= 5
    assert measure.kinetic_energy(m) + measure.strain_energy(m) > 1e-3  # from nothing at the reference


@pytest.mark.parametrize("threads", [1, 2])
def test_the_guard_does_not_change_the_run(threads):
    def scene(margin):
        m = gas(n=300, box=8.0, periodic=(True, True, False), friction=0.4, seed=5, threads=threads, bounded=False)
        m.PARALLEL_MIN_SPHERES = 0
        m.energy_margin = margin
        m.define_wall("floor", (0, 0, 0), (0, 0, 1))
        m.set_gravity(gz=-2.0)
        m.set_local_damping(0.05)
        return m

    a, b = scene(1.0), scene(None)
    a.cycle(1500)
    b.cycle(1500)
    assert a.energy_guard.checks >= 2 and b.energy_guard.checks == 0
    assert state_bytes(a) == state_bytes(b) and a.rebuilds == b.rebuilds


def test_a_restart_checks_at_the_same_cycles_and_stops_at_the_same_one(tmp_path):
    """The guard's last check and schedule are in the checkpoint: energy injected after a
    restart is caught at the same cycle, with the same message, as without it."""
    def run():
        m = two_overlapping_spheres(fraction=0.2, stiffness=1e5, bounded=False)
        m.set_gravity(gz=-1.0)
        m.cycle(1234)
        return m

    whole = run()
    part = run()
    part.save(tmp_path / "g.npz")
    part = Model.load(tmp_path / "g.npz")
    assert part.energy_guard.last == whole.energy_guard.last and part.energy_guard.checks == whole.energy_guard.checks
    np.testing.assert_array_equal(part.energy_guard.positions, whole.energy_guard.positions)
    whole.cycle(700)
    part.cycle(700)
    assert state_bytes(part) == state_bytes(whole) and part.energy_guard.last == whole.energy_guard.last
    messages = []
    for m in (whole, part):
        m.state.D[3:6, :2] *= 10.0
        with pytest.raises(EnergyGrowthError) as info:
            m.cycle(3000)
        messages.append((str(info.value), info.value.cycle))
    assert messages[0] == messages[1] and messages[0][1] == 2010  # checks at 10, 1010, 2010, …


def test_the_check_interval():
    assert SphereEnergyGuard.interval(2, 1) == 1000
    assert SphereEnergyGuard.interval(2000, 6000) == 125
    assert SphereEnergyGuard.interval(100_000, 600_000) == 100


@pytest.mark.parametrize("bad", [0, -1.0, "a", math.nan, True])
def test_bad_margins_are_named(bad):
    with pytest.raises(InputError, match="energy_margin"):
        Model(4, 4, 4, energy_margin=bad)


def test_bad_tracking_flag_is_named():
    m = Model(4, 4, 4)
    with pytest.raises(InputError, match="track_energy must be True or False"):
        m.track_energy = "yes"


def test_the_margin_is_checked_when_set_too():
    m = two_overlapping_spheres()
    with pytest.raises(InputError, match="energy_margin must be positive"):
        m.energy_margin = -2
    assert m.energy_margin == 1.0
    m.energy_margin = None
    m.cycle(20)
    assert m.energy_guard.checks == 0


def test_a_version_2_checkpoint_loads_with_a_new_reference_and_the_translational_rule(tmp_path):
    import json

    m = two_overlapping_spheres(fraction=0.2, stiffness=1e5)
    m.cycle(30)
    m.save(tmp_path / "v3.npz")
    with np.load(tmp_path / "v3.npz") as z:
        payload = {k: z[k] for k in z.files if k != "a_guard_positions"}
    header = json.loads(bytes(payload["header"]).decode())
    header["format_version"] = 2
    for key in ("energy_margin", "timestep_rule", "guard"):
        del header["model"][key]
    payload["header"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
    np.savez(tmp_path / "v2.npz", **payload)
    old = Model.load(tmp_path / "v2.npz")
    assert old.energy_margin == 1.0 and old.timestep_rule == "translational" and old.energy_guard.last is None
    new = Model.load(tmp_path / "v3.npz")
    old.cycle(100)
    new.cycle(100)
    assert state_bytes(old) == state_bytes(new)


@pytest.mark.parametrize("tracked", [False, True])
def test_the_deforming_cells_work_is_not_growth(tracked):
    """A gas compacted by the periodic cell to a held stress and then sheared: the cell's
    work goes in (exact with tracking, the controller's estimate without) and the guard
    checks throughout without error."""
    m = gas(n=300, box=8.0, friction=0.3, seed=4, speed=0.2)
    m.set_local_damping(0.3)
    if tracked:
        measure.start_energy_tracking(m)
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "zz": 100.0})
    e0 = measure.kinetic_energy(m)
    m.cycle(3000)
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0}, strain_rate={"xy": 1e-3 / m.timestep / 1e3})
    m.cycle(2000)
    assert SphereEnergyGuard.blind(m) is None and m.energy_guard.checks >= 5
    work = measure.energy_balance(m)["cell_work"] if tracked else m.cell.work_estimate
    assert work > 10 * e0  # the cell's work mattered
