"""The periodic cell's mixed controller against its own theory and the physics it must
hold (issue 13; :func:`balldem.spheres.cellkernels.cell_control`):

* on a lattice, whose stress answers the cell affinely (s = 1), the error of a held
  stress decays per control step by the dominant root of z² − (2 − (1 + γ)g) z + (1 − g),
  the characteristic polynomial of the proportional-integral control in the docstring,
  with one overshoot at most (no sustained oscillation), for real and complex roots;
  (with ``integral="always"``); under stress alone with the default ("driven") the control
  is proportional, e₊ = (1 − g) e;
* an array with a mechanism whose stress ratio its geometry fixes (bct D′ = 1.5, μ = 0)
  consolidates under stress alone with the default (an integral term would wind up);
* on a random packing the held stresses stay within the tolerance once reached;
* a held pair of faces following the dilatancy of a dense packing compressed at a
  prescribed axial rate holds its stress with no steady error, which proportional
  control alone leaves (the integral term supplies the lateral rate the loading needs);
* the integral terms survive a new control of the same components, and restart with a
  component that changes mode.

Exact continuation across calls and checkpoints: tests/spheres/test_determinism_restart.py.
"""

import numpy as np
import pytest

from balldem.spheres import Model, measure
from balldem.spheres.arrays import fcc_lattice
from balldem.spheres.cellkernels import CONTROL_EVERY, INTEGRAL_GAIN
from tests.spheres.scenes import gas


def _lattice(friction=0.3):
    x, y, z, box = fcc_lattice(3, 3, 3, 0.999)
    m = Model(*box, periodic=True)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1.5e6, shear_stiffness=1.5e6, friction=friction)
    m.create_spheres(x, y, z, 1)
    m.fraction = 0.1
    m.set_local_damping(0.7)
    return m


def _dominant_root(a, gamma=INTEGRAL_GAIN):
    """The larger root (in modulus) of z² − (2 − (1 + γ)a) z + (1 − a)."""
    return max(abs(np.roots([1.0, -(2.0 - (1.0 + gamma) * a), 1.0 - a])))


@pytest.fixture(scope="module")
def dense_packing(tmp_path_factory):
    """300 spheres compacted frictionless to σ = 100 (solid fraction about 0.64), then
    given friction 0.5: a dense packing, which dilates when sheared."""
    m = gas(n=300, box=8.0, friction=0.0, seed=4, speed=0.2)
    m.fraction = 0.1
    m.set_local_damping(0.3)
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "zz": 100.0})
    for _ in range(80):
        m.cycle(500)
        if m.cell_reached:
            break
    assert m.cell_reached
    m.set_type(1, friction=0.5)
    assert m.n * 4 / 3 * np.pi * 0.5 ** 3 / m.volume > 0.62
    path = tmp_path_factory.mktemp("controller") / "dense.npz"
    m.save(path)
    return path


@pytest.mark.parametrize("gain", [0.5, 0.9, 0.3])
def test_the_lattice_error_decays_at_the_predicted_rate_without_sustained_oscillation(gain):
    """The lattice follows the cell affinely (k_s = k_n: no coupling of the normal
    components), so a = g: the error per control step must fall by the dominant root of
    the characteristic polynomial, 0.885 for the default gain (two real roots: after the
    one overshoot the integral term's start gives, it decays monotonically), 0.899 for
    0.9, and for 0.3, whose roots are complex, oscillate no faster than their angle
    with an envelope of their modulus 0.837."""
    m = _lattice()
    m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0, "zz": 2000.0}, gain=gain, integral="always")
    err = []
    for _ in range(200):
        m.cycle(CONTROL_EVERY)
        s = m.cell.measured_stress()
        err.append(np.trace(s) / 3.0 - 2000.0)
    err = np.array(err)
    # the error obeys the recurrence of the polynomial, e₊ = (2 − (1 + γ)g) e − (1 − g) e₋
    n = np.arange(5, 80)
    assert np.all(np.abs(err[n]) > 1e-8 * 2000.0) or gain < 0.4  # far above round-off (a crossing aside)
    coef = np.linalg.lstsq(np.stack([err[n], err[n - 1]], axis=1), err[n + 1], rcond=None)[0]
    np.testing.assert_allclose(coef, [2.0 - (1.0 + INTEGRAL_GAIN) * gain, -(1.0 - gain)], atol=5e-3)
    changes = np.count_nonzero(np.sign(err[1:]) != np.sign(err[:-1]))
    if gain >= 4 * INTEGRAL_GAIN / (1 + INTEGRAL_GAIN) ** 2:  # real roots: the decay rate is the larger
        k = np.arange(20, 80)
        factor = np.exp(np.polyfit(k, np.log(np.abs(err[k])), 1)[0])
        assert factor == pytest.approx(_dominant_root(gain), rel=5e-3)
        assert changes <= 1
    else:
        theta = np.angle(np.roots([1.0, -(2.0 - (1.0 + INTEGRAL_GAIN) * gain), 1.0 - gain])[0])
        assert changes <= 1 + err.size * abs(theta) / np.pi
    assert np.all(np.abs(err[150:]) < 1e-3 * 2000.0 * 1e-3)  # far inside the tolerance
    assert m.cell_reached


def test_under_stress_alone_the_default_control_is_proportional():
    """No strain rate prescribed non-zero: the integral term does not act (``integral`` =
    "driven"), and the lattice's error falls by 1 − g per control step exactly, with no
    overshoot; the integral terms stay 0."""
    m = _lattice()
    assert m.cell.integral == "driven"
    m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0, "zz": 2000.0}, gain=0.5)
    err = []
    for _ in range(40):
        m.cycle(CONTROL_EVERY)
        err.append(np.trace(m.cell.measured_stress()) / 3.0 - 2000.0)
    err = np.array(err)
    k = np.arange(2, 25)
    np.testing.assert_allclose(err[k + 1] / err[k], 0.5, atol=5e-3)
    assert np.all(np.sign(err[:25]) == np.sign(err[0]))
    assert not m.cell.integral_rates().any()


def test_an_array_with_a_mechanism_consolidates_under_stress_alone():
    """The body-centred tetragonal array D′ = 1.5 at μ = 0 carries the isotropic stress only
    after a finite deformation along its mechanism (its stress ratio is fixed by the contact
    angles until new contacts form); with the default the consolidation reaches σ₀. (With
    ``integral="always"`` the integral term winds up along the mechanism and the cell ends
    in a limit cycle at its cap, which the energy guard stops: the reason for the default.)"""
    from balldem.experiments import sphere_arrays

    p = sphere_arrays.ArrayParameters(packing="bct", dprime=1.5, friction=0.0)
    m, cycles, _ = sphere_arrays.build(p)
    assert m.cell_reached
    s = m.cell.measured_stress().diagonal()
    np.testing.assert_allclose(s, 100.0, rtol=2e-4)


def test_integral_is_a_checked_setting():
    from balldem.errors import InputError

    m = _lattice()
    m.set_cell_control(stress={"xx": 900.0}, integral="always")
    assert m.cell.integral == "always"
    with pytest.raises(InputError, match="integral"):
        m.set_cell_control(stress={"xx": 900.0}, integral="sometimes")
    assert m.cell.integral == "always"


def test_a_random_packing_holds_all_six_components_within_the_tolerance(dense_packing):
    m = Model.load(dense_packing)
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0, "zz": 100.0, "xy": 0.0, "xz": 0.0, "yz": 0.0})
    start = m.cycles
    m.cycle(CONTROL_EVERY)
    while not m.cell_reached:  # the friction given after the frictionless compaction: a short transient
        m.cycle(CONTROL_EVERY)
    assert m.cycles - start < 3000
    worst = []
    for _ in range(1000):
        m.cycle(CONTROL_EVERY)
        s = m.cell.measured_stress()
        s = 0.5 * (s + s.T)
        worst.append(np.abs(s - 100.0 * np.eye(3)).max())
    worst = np.array(worst)
    assert m.cell_reached
    # within the tolerance (1e-3 of the target) on every control step after it was reached
    assert np.all(worst < 1e-3 * 100.0)
    np.testing.assert_allclose(0.5 * (measure.stress_tensor(m) + measure.stress_tensor(m).T), 100.0 * np.eye(3),
                               atol=1e-3 * 100.0)


def _axial(path, integral_gain, rate=1e-5, strain=0.05):
    """σxx = σyy = 100 held, ε̇zz prescribed: the lateral stress errors and volumetric
    strain every 100 cycles."""
    m = Model.load(path)
    m.cell.integral_gain = integral_gain
    m.reset_cell_strain()
    m.set_cell_control(stress={"xx": 100.0, "yy": 100.0}, strain_rate={"zz": rate / m.timestep})
    rows = []
    for _ in range(int(strain / rate) // 100):
        m.cycle(100)
        s = measure.stress_tensor(m)
        rows.append((s[0, 0] - 100.0, s[1, 1] - 100.0, m.cell_strain()["volumetric"], np.log(m.cell_matrix[0, 0])))
    return m, np.array(rows)


def test_a_held_side_follows_dilatancy_with_no_steady_error(dense_packing):
    """The dense packing compressed axially to 5 % at ε̇ = 10⁻⁵/Δt dilates (its volume grows
    by about 2 %), so the held faces must move out at a steady rate, about 0.9 of the
    axial one.  Proportional control alone needs a steady error to make that rate
    (about 2.5 % of σ here, as e = drift/(g s)); with the integral term the mean lateral
    stress over the last two thirds is within the tolerance (10⁻³ of σ, measured about
    10⁻⁴) and the integral term is the lateral strain rate itself."""
    m, rows = _axial(dense_packing, INTEGRAL_GAIN)
    _, p_only = _axial(dense_packing, 0.0)
    third = len(rows) // 3
    late, late_p = rows[third:], p_only[third:]
    assert rows[-1, 2] < rows[third, 2] - 0.01 and p_only[-1, 2] < p_only[third, 2] - 0.01  # dilating
    for c in (0, 1):
        assert abs(late[:, c].mean()) < 1e-3 * 100.0
        assert late_p[:, c].mean() > 1e-2 * 100.0  # proportional alone: a steady error above 1 %
    # the integral term carries the lateral rate: d ln h_xx / dt over the last third
    dt = m.timestep
    lateral_rate = (rows[-1, 3] - rows[2 * len(rows) // 3, 3]) / ((len(rows) - 1 - 2 * len(rows) // 3) * 100 * dt)
    assert lateral_rate > 0.5e-5 / dt
    assert m.cell.integral_rates()[0] == pytest.approx(lateral_rate, rel=0.25)


def test_the_integral_terms_survive_a_new_control_of_the_same_components():
    m = _lattice()
    m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0}, strain_rate={"zz": 1e-6 / m.timestep})
    m.cycle(400)
    i = m.cell.integral_rates()
    assert i[0] != 0.0 and i[1] != 0.0 and i[2] == 0.0
    m.set_cell_control(stress={"xx": 2100.0, "yy": 2000.0}, strain_rate={"zz": 1e-6 / m.timestep})
    np.testing.assert_array_equal(m.cell.integral_rates(), i)  # the same components held: kept
    m.set_cell_control(stress={"xx": 2100.0}, strain_rate={"zz": 1e-6 / m.timestep})
    j = m.cell.integral_rates()
    assert j[0] == i[0] and j[1] == 0.0  # yy now prescribed (rate 0): its term starts again


def test_without_energy_tracking_the_cells_work_is_estimated_from_the_control_steps():
    """−M Δt V σ:L from the control steps (the 2-D energy guard's estimate) against the
    exact work of the same run with the energy tracked."""
    runs = []
    for track in (True, False):
        m = _lattice()
        m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0, "zz": 2000.0})
        m.cycle(800)
        m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0}, strain_rate={"zz": 2e-6 / m.timestep})
        if track:
            measure.start_energy_tracking(m)
        before = m.cell.work_estimate
        m.cycle(2000)
        runs.append(measure.energy_balance(m)["cell_work"] if track else m.cell.work_estimate - before)
    exact, estimate = runs
    assert exact > 0
    assert estimate == pytest.approx(exact, rel=5e-3)  # measured 1e-3


def test_the_control_interval_is_a_setting_that_restarts_exactly(tmp_path):
    """``cell.control_every`` (M): the controller acts every M cycles from the model's first
    (the sphere-locus probes set 1); a run split into calls of lengths prime to M, and one
    restarted from a checkpoint, equal an uninterrupted one bit for bit; bad values are named."""
    from balldem.errors import InputError

    def start():
        m = _lattice()
        m.cell.control_every = 3
        m.set_cell_control(stress={"xx": 900.0, "yy": 900.0}, strain_rate={"zz": 1e-5 / m.timestep})
        return m

    whole = start()
    whole.cycle(700)
    split = start()
    for n in (101, 199, 400):
        split.cycle(n)
    half = start()
    half.cycle(301)
    half.save(tmp_path / "m.npz")
    resumed = Model.load(tmp_path / "m.npz")
    assert resumed.cell.control_every == 3
    resumed.cycle(399)
    for m in (split, resumed):
        np.testing.assert_array_equal(m.spheres["x"], whole.spheres["x"])
        np.testing.assert_array_equal(m.cell_matrix, whole.cell_matrix)
    every = start()
    every.cell.control_every = CONTROL_EVERY
    every.cycle(700)
    assert not np.array_equal(every.cell_matrix, whole.cell_matrix)  # the interval is used
    for bad in (0, 2.5, True, "4"):
        with pytest.raises(InputError, match="control_every"):
            whole.cell.control_every = bad


def test_set_cell_control_takes_the_controllers_settings():
    from balldem.errors import InputError

    m = _lattice()
    m.set_cell_control(stress={"xx": 900.0}, control_every=2, integral_gain=0.0)
    assert m.cell.control_every == 2 and m.cell.integral_gain == 0.0
    with pytest.raises(InputError, match="integral_gain"):
        m.set_cell_control(stress={"xx": 900.0}, control_every=5, integral_gain=-1.0)
    assert m.cell.control_every == 2  # nothing changed by a refused call
    with pytest.raises(InputError, match="control_every"):
        m.set_cell_control(stress={"xx": 900.0}, control_every=0)


def test_no_integral_term_is_carried_into_a_control_without_it_even_at_the_cap():
    """After a driven loading has built integral terms, a control under stress alone (the
    default "driven": proportional) sets them to 0, also when the rate is held at a cap so
    small that the proportional term saturates against the carried term's direction."""
    m = _lattice()
    m.set_cell_control(stress={"xx": 2000.0, "yy": 2000.0}, strain_rate={"zz": 1e-6 / m.timestep})
    m.cycle(400)
    carried = m.cell.integral_rates()[:2]
    assert np.all(carried != 0.0)
    s = np.diag(m.cell.measured_stress())
    # targets that make the proportional term push against the carried one, at a tiny cap
    targets = {c: float(s[k] + np.sign(carried[k]) * 1000.0) for k, c in enumerate(("xx", "yy"))}
    m.set_cell_control(stress=targets, max_strain_rate=1e-12)
    m.cycle(CONTROL_EVERY)
    assert not m.cell.integral_rates().any()
