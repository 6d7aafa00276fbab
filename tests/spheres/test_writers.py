"""Writers on triggers and progress in the sphere engine (the disc engine's
balldem.model.triggers and balldem.model.progress, shared): when they run, that they do
not change the run, and that what they write is the measurement at those cycles."""

import io
import json

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.model.history import CompiledHistory
from balldem.model.triggers import After, Periodic
from balldem.spheres import Model, measure
from balldem.spheres.record import COLUMNS, SphereRecord, available_columns, sphere_row
from balldem.spheres.vtk import SphereVtkSeries
from tests.spheres.scenes import gas

vtk = pytest.importorskip("vtk")


def lidded_gas(threads=1):
    """A frictional gas on a floor under a moving lid, periodic in x and y: collisions,
    sliding, wall contacts, rebuilds and (above 2000 spheres only) re-sorting."""
    m = gas(n=300, box=8.0, periodic=(True, True, False), friction=0.4, seed=7, threads=threads)
    m.PARALLEL_MIN_SPHERES = 0
    m.define_wall("floor", (0, 0, 0), (0, 0, 1))
    m.define_wall("lid", (0, 0, 8.0), (0, 0, -1), velocity=(0, 0, -0.5))
    m.set_gravity(gz=-2.0)
    m.set_local_damping(0.05)
    return m


def state_bytes(m):
    sp = m.spheres
    c = m.contacts
    return (b"".join(sp[f].tobytes() for f in ("x", "y", "z", "vx", "vy", "vz", "wx", "wy", "wz", "fx", "fy", "fz",
                                               "mx", "my", "mz"))
            + b"".join(c[f].tobytes() for f in ("sphere1", "sphere2", "fn", "fsx", "fsy", "fsz"))
            + m.walls_table.data.tobytes())


def test_writers_run_when_due_in_attach_order():
    m = gas(n=20, box=6.0)
    seen = []
    m.attach(lambda mm: seen.append(("a", mm.cycles)), 7)
    m.attach(lambda mm: seen.append(("b", mm.cycles)), Periodic(5))
    m.attach(lambda mm: seen.append(("c", mm.cycles)), After(3, 35))
    m.cycle(35)
    assert seen == [("c", 3), ("b", 5), ("a", 7), ("b", 10), ("a", 14), ("b", 15), ("b", 20), ("a", 21),
                    ("b", 25), ("a", 28), ("b", 30), ("a", 35), ("b", 35), ("c", 35)]


def test_an_interval_counts_from_the_cycle_of_attach_and_detach_stops_it():
    m = gas(n=20, box=6.0)
    m.cycle(4)
    seen = []
    h = m.attach(lambda mm: seen.append(mm.cycles), 10)
    m.cycle(25)
    m.detach(h)
    m.cycle(20)
    assert seen == [14, 24]


@pytest.mark.parametrize("threads", [1, 2])
def test_writers_do_not_change_the_run(threads, tmp_path):
    """Bit for bit: a run with writers (splitting the compiled loop at 7, 13 and 50
    cycles, a VTK series and a record among them) and one without."""
    a, b = lidded_gas(threads), lidded_gas(threads)
    calls = []
    b.attach(lambda mm: calls.append(mm.cycles), 7)
    b.attach(lambda mm: None, Periodic(13))
    b.attach(SphereVtkSeries(tmp_path / "vtk"), 50)
    b.attach(SphereRecord(), 50)
    a.cycle(600)
    b.cycle(600)
    assert len(calls) == 85 and a.rebuilds == b.rebuilds >= 2
    assert state_bytes(a) == state_bytes(b) and a.time == b.time


def test_the_record_is_the_measurement_at_those_cycles():
    """A record every 40 cycles against the direct measurements of a twin model cycled
    40 at a time: the same numbers, bit for bit."""
    a, b = lidded_gas(), lidded_gas()
    rec = SphereRecord()
    a.attach(rec, 40)
    a.cycle(400)
    rows = rec.array()
    assert list(rows["cycle"]) == list(range(40, 401, 40))
    for k in range(10):
        b.cycle(40)
        s = measure.stress_tensor(b)
        r = rows[k]
        assert (r["sxx"], r["syy"], r["szz"]) == (s[0, 0], s[1, 1], s[2, 2])
        assert r["sxz"] == 0.5 * (s[0, 2] + s[2, 0]) and r["mean_stress"] == np.trace(s) / 3
        assert (r["sphere_contacts"], r["wall_contacts"]) == b.contact_count()
        assert r["kinetic_energy"] == measure.kinetic_energy(b) and r["strain_energy"] == measure.strain_energy(b)
        assert r["time"] == b.time and r["volume"] == b.volume
        phi = measure.fabric_tensor(b)
        assert (r["fabric_xx"], r["fabric_yz"]) == (phi[0, 0], phi[1, 2])
        assert r["sliding_fraction"] == measure.sliding_fraction(b) or np.isnan(r["sliding_fraction"])
    assert rows["wall_contacts"].max() > 0 and rows["sphere_contacts"].max() > 0
    assert np.any(rows["szz"] != 0)


def test_record_columns_of_the_cell_the_walls_and_the_boundary(tmp_path):
    m = lidded_gas()
    cols = ("cycle", "LID_fz", "FLOOR_fz", "szz")
    rec = SphereRecord(cols)
    m.attach(rec, 100)
    m.cycle(400)
    w = m.walls
    assert rec.rows[-1]["LID_fz"] == w[w["name"] == "LID"]["fz"][0]
    path = rec.write_csv(tmp_path / "rec.csv")
    text = path.read_text().splitlines()
    assert text[0] == ",".join(cols) and len(text) == 5
    assert float(text[-1].split(",")[1]) == rec.rows[-1]["LID_fz"]  # exact (repr)
    side = json.loads((tmp_path / "rec.csv.json").read_text())
    assert side["columns"]["szz"] == COLUMNS["szz"]
    cell = gas(n=100, box=8.0)
    assert "cell_strain_zz" in available_columns(cell) and "boundary_height" not in available_columns(cell)
    cell.set_cell_control(strain_rate={"zz": 1e-3})
    r = sphere_row(cell, ("cell_strain_zz", "volume"))
    cell.cycle(100)
    r2 = sphere_row(cell, ("cell_strain_zz", "volume"))
    assert r["cell_strain_zz"] == 0.0 and r2["cell_strain_zz"] == cell.cell_strain()["zz"] > 0
    assert r2["volume"] == cell.volume < r["volume"]


def test_the_fabric_of_an_fcc_lattice_is_isotropic():
    """Twelve contacts along the ⟨110⟩ directions: φ = I/3 (Satake's fabric of the FCC
    lattice), and the record's coordination is 12."""
    from balldem.spheres.arrays import fcc_lattice

    x, y, z, box = fcc_lattice(4, 4, 4, 0.999)
    m = Model(*box, periodic=True)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.3)
    m.create_spheres(x, y, z, 1)
    rec = SphereRecord(("coordination", "fabric_xx", "fabric_yy", "fabric_zz", "fabric_xy", "fabric_xz",
                        "fabric_yz", "sliding_fraction"))
    m.attach(rec, 1)
    m.cycle(1)
    r = rec.rows[0]
    assert r["coordination"] == 12.0 and r["sliding_fraction"] == 0.0
    for c in ("xx", "yy", "zz"):
        assert r[f"fabric_{c}"] == pytest.approx(1 / 3, abs=1e-12)
    for c in ("xy", "xz", "yz"):
        assert abs(r[f"fabric_{c}"]) < 1e-12


def read_vtp(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    return reader.GetOutput()


def test_the_vtk_series_holds_the_state_of_each_frame(tmp_path):
    from vtk.util.numpy_support import vtk_to_numpy

    m = lidded_gas()
    series = SphereVtkSeries(tmp_path / "out", time="cycle")
    m.attach(series, 100)
    snaps = []
    m.attach(lambda mm: snaps.append((mm.spheres, mm.contacts)), 100)
    m.cycle(300)
    assert series.times == [100, 200, 300] and len(series) == 3
    pvd = (tmp_path / "out" / "model.pvd").read_text()
    assert pvd.count("<DataSet") == 6 and 'timestep="300"' in pvd
    for k, (sp, c) in enumerate(snaps):
        s = read_vtp(tmp_path / "out" / f"model_spheres_{k:06d}.vtp")
        np.testing.assert_array_equal(vtk_to_numpy(s.GetPoints().GetData())[:, 2], sp["z"])
        np.testing.assert_array_equal(vtk_to_numpy(s.GetPointData().GetArray("velocity"))[:, 0], sp["vx"])
        cc = read_vtp(tmp_path / "out" / f"model_contacts_{k:06d}.vtp")
        assert cc.GetNumberOfCells() == len(c) > 0
        np.testing.assert_array_equal(vtk_to_numpy(cc.GetCellData().GetArray("normal_force")), c["fn"])
        assert vtk_to_numpy(s.GetFieldData().GetArray("cycle"))[0] == 100 * (k + 1)


def test_progress_bar_when_asked_and_no_effect_on_the_run(capsys):
    a, b = lidded_gas(), lidded_gas()
    a.cycle(300, progress=True)
    b.cycle(300, progress=False)
    assert "cycles" in capsys.readouterr().err
    assert state_bytes(a) == state_bytes(b)


def test_progress_reports_sphere_steps():
    from balldem.model.progress import Progress

    out = io.StringIO()
    p = Progress(1000, 50, enabled=True, stream=out, unit="sphere")
    for done in (250, 500, 1000):
        p.update(done)
    p.finish()
    assert "/1000" in out.getvalue() and p.unit == "sphere"


def test_a_writer_may_change_the_model_through_the_api():
    """A writer that stops the lid: the guard, which checked while the lid moved, takes a
    new reference after the change and goes on checking with the lid at rest."""
    m = lidded_gas()
    m.attach(lambda mm: mm.set_wall_velocity("LID", (0, 0, 0)), After(200))
    m.cycle(200)
    early = m.energy_guard.checks
    assert early >= 1 and m.energy_guard.last is None
    m.cycle(1500)
    assert m.energy_guard.checks >= early + 2 and m.walls[m.walls["name"] == "LID"]["vz"][0] == 0.0


def test_bad_writers_triggers_and_arguments_are_named():
    m = gas(n=20, box=6.0)
    with pytest.raises(InputError, match="interval must be at least 1"):
        m.attach(lambda mm: None, 0)
    with pytest.raises(InputError, match="a writer must be callable"):
        m.attach("record.csv", 10)
    with pytest.raises(InputError, match="trigger must be a balldem Trigger|interval must be an integer"):
        m.attach(lambda mm: None, 2.5)
    with pytest.raises(InputError, match="writer is a compiled writer of the disc engine"):
        m.attach(CompiledHistory(None), Periodic(1))
    with pytest.raises(InputError, match="handle must be a handle that attach returned"):
        m.detach(99)
    h = m.attach(lambda mm: None, 5)
    m.detach(h)
    with pytest.raises(InputError, match="handle must be"):
        m.detach(h)
    with pytest.raises(InputError, match="progress must be True, False or None"):
        m.cycle(10, progress="yes")
    with pytest.raises(InputError, match="n must be"):
        m.cycle(-1)
    with pytest.raises(InputError, match="columns names 'cell_strain_zz', which this model has not"):
        sphere_row(lidded_gas(), ("cycle", "cell_strain_zz"))
    with pytest.raises(InputError, match="columns must be one or more column names"):
        SphereRecord([])
    with pytest.raises(InputError, match="model must be a balldem.spheres.Model"):
        SphereVtkSeries("out").write(object())
    with pytest.raises(InputError, match="time must be one of"):
        SphereVtkSeries("out", time="step")
    assert m.cycles == 0


def test_a_periodic_cell_has_its_part_in_the_series(tmp_path):
    from vtk.util.numpy_support import vtk_to_numpy

    m = gas(n=100, box=8.0)
    m.set_cell_control(strain_rate={"zz": 1e-5 / m.timestep, "xy": 1e-6 / m.timestep})
    series = SphereVtkSeries(tmp_path / "cell")
    m.attach(series, 200)
    m.cycle(400)
    h = m.cell_matrix
    cell = read_vtp(tmp_path / "cell" / "model_cell_000001.vtp")
    corners = vtk_to_numpy(cell.GetPoints().GetData())
    np.testing.assert_array_equal(corners[[1, 2, 4, 7]], np.stack([h[:, 0], h[:, 1], h[:, 2], h.sum(axis=1)]))
    assert cell.GetNumberOfCells() == 12
    np.testing.assert_array_equal(vtk_to_numpy(cell.GetFieldData().GetArray("cell_matrix"))[0], h.ravel())
    strain = vtk_to_numpy(cell.GetFieldData().GetArray("cell_strain"))[0]
    assert strain[2] == m.cell_strain()["zz"] > 0
    assert (tmp_path / "cell" / "model.pvd").read_text().count("<DataSet") == 6
