"""The command table is what runs: each command is either its table entry's API call
or a ``do_*`` method of the interpreter; AUTO in a deck is ``Model.auto_discs``."""

import inspect

import numpy as np
import pytest

from balldem import Model
from balldem.deck import run_deck
from balldem.deck.commands import COMMANDS
from balldem.deck.interpreter import PROPERTY_COMMANDS, Interpreter
from balldem.errors import InputError
from balldem.model.materials import PROPERTY_NAMES
from balldem.model.packing import auto_positions, auto_seed

REFUSED = {"ISET", "RSET"}  # refused by the parser


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: c.name)
def test_every_command_is_a_call_or_a_method(command):
    handler = getattr(Interpreter, "do_" + command.name.lower(), None)
    assert command.name in REFUSED or handler is not None or command.call is not None
    call = command.call
    if call is None:
        return
    params = {p.name for p in command.params}
    assert {param for param, _ in call.args} <= params
    target = getattr(Model, call.method)
    if call.attribute:
        assert isinstance(target, property) and target.fset is not None and len(call.args) == 1
    else:
        accepted = set(inspect.signature(target).parameters)
        assert {arg for _, arg in call.args} <= accepted, (command.name, accepted)
    assert command.python == call.python()


def test_simple_commands_have_no_shims():
    for name in ("RADIUS", "SHEARSTIFFNESS", "NORMALSTIFFNESS", "DENSITY", "FRICTION", "COHESION", "DAMPING",
                 "FRACTION", "XGRAVITY", "YGRAVITY", "CREATE", "DEFWALL", "ALTWALL", "ZERO", "RESET"):
        assert not hasattr(Interpreter, "do_" + name.lower()), name


def test_every_type_property_has_a_command():
    assert set(PROPERTY_COMMANDS) == set(PROPERTY_NAMES)
    assert PROPERTY_COMMANDS["radius"] == "RADIUS R"


@pytest.mark.parametrize("seed", [42, 42.0, -42.0, 12345.678, -0.125])
def test_deck_auto_is_model_auto_discs(tmp_path, seed):
    text = (f"START\n10 10 16 60 0\nauto\nRADIUS 0.5 1\nRADIUS 0.3 2\nCREATE 5 5 2\n"
            f"AUTO\n0.5 9.5 0.5 9.5 80 2000 {seed!r} 1\n")
    deck = run_deck(text, out=tmp_path / "d", handle_signals=False).model
    m = Model(10, 10, max_discs=60)
    m.set_type(1, radius=0.5)
    m.set_type(2, radius=0.3)
    m.create_disc(5, 5, 2)
    made = m.auto_discs(0.5, 9.5, 0.5, 9.5, 80, 2000, seed, 1)
    assert 0 < len(made) <= 59
    assert deck.discs.tobytes() == m.discs.tobytes()


def test_auto_seed_rule():
    assert auto_seed(42) == auto_seed(42.0) == auto_seed(-42) == 42
    assert auto_seed(2**70) == 2**70
    assert auto_seed(0.5) == 0x3FE0000000000000  # the bit pattern of 0.5
    assert auto_seed(-0.5) == 2**64 - 0xBFE0000000000000  # |pattern of -0.5 as a signed integer|
    with pytest.raises(InputError) as e:
        auto_seed(float("nan"))
    assert e.value.argument == "seed"


def test_auto_positions_plain_arrays():
    a = auto_positions(0, 10, 0, 10, 30, 500, 7, 0.5, [5.0], [5.0], [1.0])
    b = auto_positions(0, 10, 0, 10, 30, 500, 7.0, 0.5, np.array([5.0]), np.array([5.0]), np.array([1.0]), room=100)
    assert a.shape[1] == 2 and a.tobytes() == b.tobytes()
    assert np.all(np.hypot(a[:, 0] - 5, a[:, 1] - 5) >= 1.5)
    assert len(auto_positions(0, 10, 0, 10, 30, 500, 7, 0.5, room=3)) == 3
    with pytest.raises(InputError) as e:
        auto_positions(0, 10, 0, 10, -1, 500, 7, 0.5)
    assert (e.value.argument, e.value.reason) == ("n", "must be at least 0, got -1")


def test_model_errors_carry_their_fields():
    m = Model(10, 10)
    with pytest.raises(InputError) as e:
        m.set_type(1, radius=-1.0)
    assert (e.value.argument, e.value.reason) == ("radius", "must be positive, got -1.0")
    assert str(e.value) == "radius must be positive, got -1.0"
    m.set_type(1, radius=1.0)
    m.create_disc(5, 5, 1)
    with pytest.raises(InputError) as e:
        m.cycle(1)
    assert (e.value.type_number, e.value.missing, e.value.used_by) == (
        1, ("density", "normal_stiffness", "shear_stiffness"), "disc")
    assert "set it with set_type(1, density=...)" in str(e.value)
    with pytest.raises(InputError) as e:
        m.create_disc(1, 1, 9)
    assert e.value.type_number == 9 and e.value.missing == ("radius",) and e.value.defined_types == (1,)
    assert str(e.value) == "type 9 is not defined; defined types: [1]"
    m.define_wall("A", 5, 1, 0, 1, 1)
    with pytest.raises(InputError) as e:
        m.define_wall("a", 5, 1, 0, 1, 1)
    assert (e.value.problem, e.value.use) == ("a wall named 'A' already exists", "alter_wall")
    assert str(e.value) == "a wall named 'A' already exists; use alter_wall to change it"
