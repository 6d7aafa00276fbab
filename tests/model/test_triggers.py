"""Writers on triggers (balldem.model.triggers): when they fire, and that they do
not change the run."""

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.model.triggers import After, Periodic
from tests.model.gas import gas_model


def gas():
    return gas_model(friction=0.3)


def test_periodic_fires_at_its_multiples():
    t = Periodic(10, phase=3)
    assert [c for c in range(0, 40) if t(c)] == [13, 23, 33]
    assert t.next_after(13) == 23 and t.next_after(0) == 13
    t.shift(-13)
    assert t.next_after(0) == 10
    fixed = Periodic(10, follows_reset=False)
    fixed.shift(-7)
    assert fixed.next_after(0) == 10


def test_after_fires_once_at_each_cycle_given():
    t = After(5, 2)
    assert [c for c in range(10) if t(c)] == [2, 5]
    assert t.next_after(5) > 10 ** 15


def test_writers_run_when_due_in_attach_order():
    m = gas()
    seen = []
    m.attach(lambda mm: seen.append(("a", mm.cycles)), 7)
    m.attach(lambda mm: seen.append(("b", mm.cycles)), Periodic(5))
    m.attach(lambda mm: seen.append(("c", mm.cycles)), After(3, 35))
    m.cycle(35)
    assert seen == [("c", 3), ("b", 5), ("a", 7), ("b", 10), ("a", 14), ("b", 15), ("b", 20), ("a", 21),
                    ("b", 25), ("a", 28), ("b", 30), ("a", 35), ("b", 35), ("c", 35)]


def test_writers_do_not_change_the_run():
    a, b = gas(), gas()
    calls = []
    b.attach(lambda mm: calls.append(mm.cycles), 3)
    b.attach(lambda mm: None, Periodic(11))
    a.cycle(500)
    b.cycle(500)
    assert len(calls) == 166
    np.testing.assert_array_equal(a.state.discs.D[:, :a.n], b.state.discs.D[:, :b.n])
    assert a.time == b.time


def test_return_keeps_attached_schedules_relative():
    m = gas()
    seen = []
    m.cycle(4)
    m.attach(lambda mm: seen.append(mm.cycles), 10)  # due at 14
    m.cycle(6)
    m.reset_cycles()  # at 10: the writer is due 4 cycles later, now cycle 4
    m.cycle(5)
    assert seen == [4]


def test_bad_writers_and_triggers():
    m = gas()
    with pytest.raises(InputError, match="interval must be at least 1"):
        m.attach(lambda mm: None, 0)
    with pytest.raises(InputError, match="period must be a positive integer"):
        Periodic(2.5)
    with pytest.raises(InputError, match="a writer must be callable"):
        m.attach("record.csv", 10)
