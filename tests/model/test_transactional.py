"""Every public Model method checks everything before it changes anything (issue 9):
a call that raises a balldem error leaves ``model.state_dict()`` as it was, bit for bit.

A hypothesis test drives random sequences of valid and invalid calls of every public
method that changes the model (and of ``cycle``'s argument checks); the example-based
tests below pin the cases that were half-done before the fix."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from balldem import BallDemError, InputError, InstabilityError, Model
from tests.model.statecmp import state_difference

#: examples of the property test in the default suite (each a sequence of up to 30 calls)
EXAMPLES = 1000

NAN, INF = math.nan, math.inf
BAD_REALS = [NAN, INF, -INF, "x", None, True, [1.0]]


def base_model():
    m = Model(20.0, 20.0, max_discs=40, max_walls=4, threads=2)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e4, shear_stiffness=1e4, friction=0.3)
    m.set_type(2, normal_stiffness=1e4, shear_stiffness=1e4)
    m.set_type(3, radius=0.4)  # no density nor stiffness: cycling with it is refused
    m.form_packing(4, 3, 1, x0=6.0, y0=6.0)  # 11 discs
    m.define_wall("FLOR", 10.0, 5.5, 0.0, 5.0, 5.0, type=2)
    return m


def reals(good):
    return st.sampled_from(list(good) + BAD_REALS)


discs_lists = st.one_of(
    st.lists(st.integers(-2, 45), max_size=6),
    st.sampled_from([[1, 4, 5, 8], [1, 2, 3, 4, 9, 10, 11], [2], [1.5], ["a"], [1, 1], [], "all", None]),
)
disc = st.one_of(st.integers(-1, 45), st.sampled_from([1.0, 2.5, "3", None]))
type_no = st.sampled_from([1, 2, 3, 4, 0, -1, 1.0, 1.5, "1", None])
coordinate = st.one_of(st.floats(-2, 22), st.sampled_from([NAN, INF]))
wall_name = st.sampled_from(["FLOR", "LEFT", "TOP", "BOT", "", "  ", "X" * 40, 7, None])

CALLS = {
    "set_type": st.fixed_dictionaries({"type": type_no}, optional={
        "radius": reals([0.5, 0.3, 1.0, 0.0, -1.0]), "density": reals([1.0, 2.0, -1.0]),
        "normal_stiffness": reals([1e4, 2e4, 0.0]), "shear_stiffness": reals([1e4, -5.0]),
        "friction": reals([0.0, 0.5, -0.1]), "cohesion": reals([0.0, 1.0, -1.0])}),
    "create_discs": st.fixed_dictionaries({
        "x": st.one_of(st.lists(coordinate, max_size=4), st.sampled_from(["ab", [[1.0]], None])),
        "y": st.one_of(st.lists(coordinate, max_size=4), st.sampled_from(["ab", None])),
        "type": type_no}),
    "create_disc": st.fixed_dictionaries({"x": reals([2.0, 15.0, 25.0]), "y": reals([2.0, 15.0, -1.0]),
                                          "type": type_no}),
    "form_packing": st.fixed_dictionaries({
        "ncols": st.sampled_from([2, 3, 1, 0, 1000, 2.5, "3"]), "nrows": st.sampled_from([1, 2, 0, -1, 10 ** 6]),
        "type": type_no}, optional={"radius": reals([0.3, 0.5, 30.0, -1.0]), "x0": reals([0.0, 1.0, 30.0]),
                                   "y0": reals([0.0, 12.0, -5.0])}),
    "auto_discs": st.fixed_dictionaries({
        "xl": reals([1.0, 5.0]), "xu": reals([8.0, 4.0, 30.0]), "yl": reals([12.0]), "yu": reals([18.0, 11.0]),
        "n": st.sampled_from([0, 3, -1, 2.5]), "ntry": st.sampled_from([10, 0, -5]),
        "seed": st.sampled_from([1, 2.5, -7, NAN, "s"]), "type": type_no}),
    "fix": st.fixed_dictionaries({"discs": discs_lists}, optional={"x": st.booleans(), "y": st.booleans(),
                                                                   "spin": st.booleans()}),
    "free": st.fixed_dictionaries({"discs": discs_lists}, optional={"x": st.booleans(), "spin": st.booleans()}),
    "spin_constrain": st.fixed_dictionaries({"discs": st.one_of(discs_lists, st.sampled_from(["ALL", "some"]))}),
    "set_velocity": st.fixed_dictionaries({"disc": disc}, optional={
        "vx": reals([0.0, 0.1, -0.2]), "vy": reals([0.05]), "spin": reals([0.0, 0.3])}),
    "apply_force": st.fixed_dictionaries({"disc": disc}, optional={
        "fx": reals([0.0, 1.0]), "fy": reals([-1.0]), "moment": reals([0.0, 0.1])}),
    "zero_velocities": st.just({}),
    "reset_rotations": st.just({}),
    "reset_cycles": st.just({}),
    "define_wall": st.fixed_dictionaries({
        "name": wall_name, "xc": reals([10.0, 3.0]), "yc": reals([15.0, 18.0]), "angle_deg": reals([0.0, 90.0]),
        "h1": reals([2.0, 0.0, -1.0]), "h2": reals([2.0, 0.0])}, optional={
        "vx": reals([0.0, 0.01]), "vy": reals([0.0]), "spin_deg": reals([0.0, 1.0]), "type": type_no}),
    "alter_wall": st.fixed_dictionaries({"name": wall_name}, optional={
        "vx": reals([0.0, 0.01]), "vy": reals([-0.01]), "spin_deg": reals([0.0]), "type": type_no,
        "xc": reals([10.0]), "yc": reals([5.0, 5.6]), "angle": reals([0.0, 5.0]), "h1": reals([4.0, 0.0, -2.0]),
        "h2": reals([4.0, 0.0]), "spin": reals([0.0, 2.0])}),
    "delete_wall": st.fixed_dictionaries({"name": wall_name}),
    "set_damping": st.fixed_dictionaries({"lmin": reals([0.0, 0.5, -0.5]), "fmin": reals([0.0, 0.5, -1.0])},
                                         optional={"im": st.sampled_from([0, 1, 2, -1, 0.5]),
                                                   "ik": st.sampled_from([0, 1, 3])}),
    "set_local_damping": st.fixed_dictionaries({"coefficient": reals([0.0, 0.7, 1.0, 1.5, -0.1])}),
    "fraction": st.fixed_dictionaries({"value": reals([0.1, 0.2, 1.0, 0.0, 1.5, -0.1])}),
    "gravity": st.fixed_dictionaries({"value": st.sampled_from([(0.0, -1.0), (0.0, 0.0), (1.0,), (NAN, 0.0),
                                                                ("a", 1.0), 3.0, None, (0.0, INF)])}),
    "set_gravity": st.fixed_dictionaries({}, optional={"gx": reals([0.0, 0.5]), "gy": reals([-0.5])}),
    "constrain_horizontally": st.fixed_dictionaries({"discs": discs_lists}),
    "constrain_vertically": st.fixed_dictionaries({"discs": discs_lists}),
    "set_boundary_stress": st.fixed_dictionaries({"sx": reals([0.0, 10.0]), "sy": reals([10.0, -5.0])}),
    "clear_boundary_stress": st.just({}),
    "set_platens": st.fixed_dictionaries({"bottom": wall_name, "top": wall_name}),
    "introduce_platens": st.fixed_dictionaries({
        "cell_stress": reals([10.0, 0.0]),
        "corners": st.sampled_from([[1, 4, 11, 8], [1, 4, 11], [1, 4, 11, 99], [1, 1, 1, 1], "abcd"]),
        "type": type_no}, optional={"names": st.sampled_from([("BOT", "TOP"), ("FLOR", "TOP"), ("A", "A"),
                                                              ("P", ""), ("ONE",), "XY", (1, 2)])}),
    "attach": st.fixed_dictionaries({"trigger": st.sampled_from([1, 10, 0, -3, 2.5, "x", None])}),
    "cycle": st.fixed_dictionaries({"n": st.sampled_from([1, 3, 10, 0, -1, 2.5, "5", None, 2 ** 62 + 1, 2 ** 70])}),
}

def apply(m, name, args):
    if name in ("fraction", "gravity"):
        setattr(m, name, args["value"])
    elif name == "attach":
        m.attach(lambda model: None, args["trigger"])
    elif name == "cycle":
        m.cycle(args["n"], progress=False)
    else:
        getattr(m, name)(**args)


@settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(sorted(CALLS)), min_size=1, max_size=30), st.data())
def random_calls(stats, names, data):
    m = base_model()
    stats["examples"] += 1
    for name in names:
        args = data.draw(CALLS[name], label=name)
        before = m.state_dict()
        stats["calls"] += 1
        try:
            apply(m, name, args)
        except InstabilityError:
            assert name == "cycle"  # the cycles ran and went unstable: not a rejected call
            return
        except BallDemError as exc:
            stats["rejected"] += 1
            diff = state_difference(before, m.state_dict())
            assert diff is None, f"{name}({args!r}) raised {exc!r} but changed the state: {diff}"
        except Exception as exc:  # noqa: BLE001 - any other exception is a bug of the API
            raise AssertionError(f"{name}({args!r}) raised {type(exc).__name__}: {exc} "
                                 "instead of a balldem error") from exc


def test_rejected_calls_leave_the_state_unchanged():
    """EXAMPLES random sequences of up to 30 calls; prints how many examples, calls and
    rejected calls ran (``pytest -s`` or ``-rP`` shows it)."""
    stats = {"examples": 0, "calls": 0, "rejected": 0}
    random_calls(stats)
    print(f"\ntransactional API: {stats['examples']} examples, {stats['calls']} calls, "
          f"{stats['rejected']} rejected calls, each leaving the state bit-identical")
    assert stats["examples"] >= EXAMPLES and stats["rejected"] > stats["examples"]


# ---------------------------------------------------------------- the cases of issue 9
def same_after_error(m, call, match):
    before = m.state_dict()
    with pytest.raises(InputError, match=match):
        call()
    assert state_difference(before, m.state_dict()) is None


def test_define_wall_with_type_zero_defines_nothing():
    m = base_model()
    same_after_error(m, lambda: m.define_wall("W", 5, 5, 0, 1, 1, type=0), "type must be at least 1")
    assert len(m.walls) == 1 and m.walls_table.data.shape[1] == 1
    m.define_wall("W", 5, 15, 0, 1, 1, type=2)  # the same name is free
    assert list(m.walls["name"]) == ["FLOR", "W"]


def test_set_type_checks_every_property_first():
    m = base_model()
    same_after_error(m, lambda: m.set_type(1, radius=0.7, density=-1.0), "density must be positive")
    assert m.types.get(1).radius == 0.5
    same_after_error(m, lambda: m.set_type(9, radius=-1.0), "radius must be positive")
    assert 9 not in m.types.types  # no half-defined type


def test_set_velocity_and_apply_force_check_all_components_first():
    m = base_model()
    same_after_error(m, lambda: m.set_velocity(1, vx=1.0, vy=math.nan), "vy must be finite")
    same_after_error(m, lambda: m.apply_force(1, fx=1.0, fy="a"), "fy must be a real number")


def test_form_packing_outside_the_space_keeps_the_radius():
    m = base_model()
    same_after_error(m, lambda: m.form_packing(8, 2, 1, radius=1.0, x0=6.0), "outside the working space")
    assert m.types.get(1).radius == 0.5


def test_introduce_platens_beyond_the_wall_limit_defines_no_wall():
    m = base_model()
    m.define_wall("A", 10, 19, 0, 1, 1, type=2)
    m.define_wall("B", 10, 18, 0, 1, 1, type=2)  # 3 of 4 walls
    same_after_error(m, lambda: m.introduce_platens(10.0, [1, 4, 11, 8], 2), "NWALL = 4")
    same_after_error(m, lambda: m.introduce_platens(math.nan, [1, 4, 11, 8], 2), "cell_stress must be finite")


def test_boundary_lists_checked_when_given_and_before_cycling():
    m = base_model()
    same_after_error(m, lambda: m.constrain_horizontally([1]), "at least two discs")
    m.boundary.set_lists(horizontal=np.array([0], np.int64))  # a list the API would refuse
    same_after_error(m, lambda: m.cycle(5), "at least two discs")  # refused before the lists are rebuilt


def test_cycle_count_beyond_64_bits_refused():
    m = base_model()
    same_after_error(m, lambda: m.cycle(2 ** 64), "n must be at most")
