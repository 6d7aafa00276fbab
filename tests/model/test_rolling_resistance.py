"""Rolling resistance (issue 12 point 5): the elastic–plastic contact moment of
Iwashita & Oda (1998) / Ai et al. (2011) type C without its dashpot, against the
closed-form cases of a disc on a plane, its energy, its state and its deck command."""

import math

import numpy as np
import pytest

from balldem import Model, measure
from balldem.errors import InputError
from tests.model.gas import gas_model
from tests.model.statecmp import state_difference

R = 1.0
MASS = math.pi  # density 1, unit thickness
G = 10.0
KN = 1e6  # each body; the disc–wall contact has kn/2
FN = MASS * G
KR = 1000.0  # each body: the contact has k_r = 500 (series)
KR_CONTACT = KR / 2
MUR = 0.1
M_LIMIT = MUR * R * FN  # R_eff = r on a wall


def disc_on_plane(mur=MUR, kr=KR, friction=0.5):
    m = Model(100, 100, threads=1)
    m.set_type(1, radius=R, density=1.0, normal_stiffness=KN, shear_stiffness=KN, friction=friction,
               rolling_friction=mur, rolling_stiffness=kr)
    m.define_wall("BOT", 50, 10, 0.0, 40, 40, type=1)
    m.create_disc(50.0, 10.0 + R - FN / (KN / 2), 1)  # at its static overlap
    m.set_gravity(gy=-G)
    return m


def test_elastic_rotation_below_the_limit():
    m = disc_on_plane()
    moment = 0.5 * M_LIMIT
    m.set_local_damping(0.3)
    m.apply_force(1, moment=moment)
    m.cycle(30000)
    d = m.discs
    c = m.state.contacts
    # static: the rolling spring holds the moment (the shear force vanishes), θ = M / k_r
    assert c.wall_mr[0] == pytest.approx(-moment, rel=1e-6)
    assert d["rotation"][0] == pytest.approx(moment / KR_CONTACT, rel=1e-6)
    assert abs(d["spin"][0]) < 1e-9
    # the disc rolled without slip: x = −R θ
    assert d["x"][0] - 50.0 == pytest.approx(-R * d["rotation"][0], rel=1e-3)


def test_rolling_at_the_limit_above_it():
    m = disc_on_plane()
    moment = 1.6 * M_LIMIT
    m.apply_force(1, moment=moment)
    m.cycle(5000)
    c = m.state.contacts
    # saturated: exactly μ_r R F_n of the present elastic normal force (static: m g)
    assert c.wall_mr[0] == -(MUR * R * c.wall_fn[0])
    assert c.wall_mr[0] == pytest.approx(-M_LIMIT, rel=1e-9)
    t0, w0 = m.time, m.discs["spin"][0]
    m.cycle(20000)
    t1, w1 = m.time, m.discs["spin"][0]
    # rolling without slip: (I + m R²) α = M − M_limit
    alpha = (moment - M_LIMIT) / (1.5 * MASS * R * R)
    assert (w1 - w0) / (t1 - t0) == pytest.approx(alpha, rel=2e-3)
    assert c.wall_mr[0] == pytest.approx(-M_LIMIT, rel=1e-9)


def rolling_down(fraction, duration=2.0, v0=2.0):
    """A disc rolling on the plane without an applied moment: the moment at the limit
    decelerates it; returns (model, v0, energy balance)."""
    m = disc_on_plane()
    m.fraction = fraction
    m.set_velocity(1, vx=v0, spin=-v0 / R)  # rolling without slip
    m.cycle(1)  # (so that the contact's normal force is stored when the baseline is taken)
    measure.start_energy_tracking(m)
    m.cycle(int(duration / m.timestep))
    return m, measure.energy_balance(m)


def test_rolling_disc_slows_down_and_the_energy_balance_closes():
    m, b = rolling_down(0.1)
    v0 = 2.0
    t = m.time
    v = m.discs["vx"][0]
    # the moment at the limit decelerates the rolling disc: dv/dt = −M_limit / (1.5 m R)
    assert v == pytest.approx(v0 - M_LIMIT / (1.5 * MASS * R) * t, rel=3e-3)
    assert m.state.contacts.wall_mr[0] == pytest.approx(M_LIMIT, rel=1e-9)
    assert b["rolling"] == pytest.approx(0.75 * MASS * (v0 * v0 - v * v), rel=2e-3)
    assert abs(b["relative_residual"]) < 1e-4, b
    # the balance closes to O(Δt): half the step, about half the residual (0.64 measured)
    _, b2 = rolling_down(0.05)
    assert abs(b2["residual"]) < 0.7 * abs(b["residual"])


def test_energy_balance_of_a_gas_with_rolling_resistance():
    m = gas_model(n_side=5, friction=0.3)
    for t in (1, 2, 3):
        m.set_type(t, rolling_friction=0.2)
    m.set_gravity(gy=-10.0)
    measure.start_energy_tracking(m)
    m.cycle(4000)
    b = measure.energy_balance(m)
    assert b["rolling"] > 0.1 * b["friction"]
    assert abs(b["relative_residual"]) < 1e-2, b  # as without rolling resistance (test_conservation)


def test_off_by_default_and_arrays_empty():
    m = gas_model(n_side=4)
    m.cycle(200)
    assert m.state.contacts.pmr.shape == (0,) and m.state.contacts.wall_mr.shape == (0,)
    # a rolling stiffness alone (μ_r = 0) is no rolling resistance: the same numbers
    a = gas_model(n_side=4)
    for t in (1, 2, 3):
        a.set_type(t, rolling_stiffness=5.0)
    a.cycle(200)
    assert np.array_equal(a.discs["x"], m.discs["x"]) and np.array_equal(a.discs["spin"], m.discs["spin"])


def rolling_gas(threads=1):
    m = gas_model(n_side=6, friction=0.3, threads=threads)
    for t in (1, 2, 3):
        m.set_type(t, rolling_friction=0.1)
    m.set_type(1, rolling_stiffness=20.0)  # the 1–1 pairs: series; with walls (none): k_s R_eff²
    m.set_gravity(gy=-10.0)
    return m


def test_rolling_moments_carried_over_at_rebuilds():
    a = rolling_gas()
    a.cycle(3000)
    b = rolling_gas()
    b.cycle(1500)
    assert np.count_nonzero(b.state.contacts.pmr) and np.count_nonzero(b.state.contacts.wall_mr)
    b.state.contacts.stale = True  # an extra rebuild: carrying every moment over changes nothing
    b.cycle(1500)
    for key in ("x", "y", "rotation", "spin"):  # (the lists themselves differ: one more rebuild)
        assert np.array_equal(a.discs[key], b.discs[key]), key


def test_checkpoint_restart_exact(tmp_path):
    a = rolling_gas()
    a.cycle(1500)
    assert np.count_nonzero(a.state.contacts.pmr)
    path = tmp_path / "c.npz"
    a.save(path)
    b = Model.load(path)
    a.cycle(1500)
    b.cycle(1500)
    assert state_difference(a.state_dict(), b.state_dict()) is None


def test_old_state_loads_with_zero_rolling_moments():
    a = gas_model(n_side=4)
    a.cycle(300)
    arrays, meta = a.state_dict()
    arrays = {k: v for k, v in arrays.items() if k not in ("contacts_pmr", "contacts_wall_mr")}
    for props in meta["types"].values():
        del props["rolling_friction"], props["rolling_stiffness"]
    b = Model.from_state_dict((arrays, meta))
    assert b.state.contacts.pmr.shape == (0,)
    assert b.types.get(1).rolling_friction == 0.0 and b.types.get(1).rolling_stiffness is None
    a.cycle(300)
    b.cycle(300)
    assert np.array_equal(a.discs["x"], b.discs["x"])


@pytest.mark.parametrize("arg, value", [("rolling_friction", -0.1), ("rolling_stiffness", -1.0),
                                        ("rolling_stiffness", 0.0), ("rolling_friction", float("nan"))])
def test_bad_input_names_the_argument(arg, value):
    m = Model(10, 10)
    with pytest.raises(InputError, match=arg):
        m.set_type(1, **{arg: value})
    assert 1 not in m.types.types


def test_deck_command_equals_the_api(tmp_path):
    from balldem.deck import parse_deck
    from balldem.deck.commands import lookup

    cmd = lookup("ROLLING")
    assert cmd.name == "ROLLING" and "set_type" in cmd.python
    deck = parse_deck("START\n20 20 100 50 4\nTEST\nROLLING\n0.2 1 30.0\nROLL 0.1 2\nSTOP\n")
    lines = [s for s in deck.statements if s.command.name == "ROLLING"]
    assert len(lines) == 2
    from balldem.deck import run_deck

    res = run_deck("START\n20 20 100 50 4\nTEST\nROLLING\n0.2 1 30.0\nROLL 0.1 2\nSTOP\n", out=tmp_path / "r")
    m = Model(20, 20)
    m.set_type(1, rolling_friction=0.2, rolling_stiffness=30.0)
    m.set_type(2, rolling_friction=0.1)
    for t in (1, 2):
        assert vars(res.model.types.get(t)) == vars(m.types.get(t))


def test_energy_guard_counts_the_rolling_springs():
    """The energy guard's stored energy includes the rolling springs' M_r²/(2k_r), as
    measure.strain_energy does (otherwise energy returning from them would look created and
    could stop a sound run)."""
    from balldem.kernels.guard2d import energy_state
    from balldem.kernels.measure2d import strain_energy as spring_energy

    m = rolling_gas()
    m.cycle(3000)
    s, t = m.state, m._stepper._tables
    d, c = s.discs, s.contacts
    wt = m._stepper.wall_type_index()
    assert c.pmr.size and np.any(c.pmr != 0)
    ke, se, *_ = energy_state(d.n, d.D, d.type_index, c.start, c.pj, c.image, m.cell.h, c.pfs, s.walls.data, c.wall_disc,
                              c.wall_index, c.wall_fs, wt, t.kn, t.ks)
    KN, KS, _, _ = m.types.pair_tables()
    p, w = c.pairs(), c.wall_contacts()
    rolling = measure.strain_energy(m) - spring_energy(d.n, d.type_index, p.start, p.pj, p.fs, p.fn, w.disc,
                                                       w.wall, wt, w.fs, w.fn, KN, KS)
    assert rolling > 0
    point = m._guard._point(m, t, wt)
    assert point.energy - (ke + se) == pytest.approx(rolling, rel=1e-9)
