"""The compiled per-cycle history (Model.start_history) against the Python
measurements it stands for, and it does not disturb the run."""

import numpy as np

from tests.model.gas import gas_model
from balldem import measure


def run(with_history):
    m = gas_model(n_side=6, walls=True, friction=0.3, radius_ratio=2.0)
    m.set_gravity(0, -3.0)
    m.alter_wall("TOP", vy=-0.3)
    rows = []
    m.attach(lambda mm: rows.append((mm.cycles, mm.time, *measure.stress_sum(mm).ravel(), *measure.contact_count(mm),
                                     measure.kinetic_energy(mm), *mm.walls["fy"], *mm.walls["yc"])), 1)
    if with_history:
        m.start_history()
    m.cycle(4000)
    return m, np.array(rows)


def test_history_equals_python_measurements_every_cycle():
    m, rows = run(True)
    h = m.history()
    assert len(h) == 4000
    names = ["cycle", "time", "sum_xx", "sum_xy", "sum_yx", "sum_yy", "disc_contacts", "wall_contacts"]
    for j, name in enumerate(names):
        assert np.array_equal(h[name], rows[:, j]), name
    assert h["disc_contacts"].sum() + h["wall_contacts"].sum() > 1000  # there were contacts to count
    assert np.allclose(h["kinetic_energy"], rows[:, 8], rtol=1e-12)  # summed in another order
    for k, w in enumerate(m.walls["name"]):
        assert np.array_equal(h[f"{w}_fy"], rows[:, 9 + k])
        assert np.array_equal(h[f"{w}_yc"], rows[:, 13 + k])
    assert np.all(np.isnan(h["width"]))  # no stress boundary here


def test_history_does_not_change_the_run():
    a, _ = run(True)
    b, _ = run(False)
    for key, value in a.state_dict()[0].items():
        assert np.array_equal(value, b.state_dict()[0][key]), key
