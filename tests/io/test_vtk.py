"""VTK output (balldem.io.vtk), read back with VTK's own XML readers: a biaxial
series (thesis ch. 8), any model's state with walls, and a series on a trigger."""

import copy
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from balldem import Model
from balldem.errors import InputError
from balldem.io.vtk import MODEL_PARTS, PARTS, VtkSeries, write_model_vtk, write_polydata, write_vtk_series
from balldem.measure import shear_bands as sb
from tests.measure.biaxial_fixtures import real_result, synthetic_result

vtk = pytest.importorskip("vtk")
from vtk.util.numpy_support import vtk_to_numpy  # noqa: E402


def read_vtp(path):
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(path))
    reader.Update()
    assert reader.GetErrorCode() == 0
    return reader.GetOutput()


def arr(data, name, where="cell"):
    fd = data.GetCellData() if where == "cell" else data.GetPointData() if where == "point" else data.GetFieldData()
    a = fd.GetAbstractArray(name)
    assert a is not None, f"no {where} array {name!r}"
    if isinstance(a, vtk.vtkStringArray):
        return [a.GetValue(i) for i in range(a.GetNumberOfValues())]
    return vtk_to_numpy(a)


def pvd_entries(pvd):
    root = ET.parse(pvd).getroot()
    assert root.get("type") == "Collection"
    return [e.attrib for e in root.iter("DataSet")]


def assert_unique_increasing_times(entries, parts):
    """One time per frame, strictly increasing; each frame has every part once."""
    times = [float(e["timestep"]) for e in entries]
    frames = [times[k] for k in range(0, len(times), len(parts))]
    assert all(b > a for a, b in zip(frames, frames[1:])), frames
    for k, e in enumerate(entries):
        assert float(e["timestep"]) == frames[k // len(parts)]
        assert (int(e["part"]), e["name"]) == (k % len(parts), parts[k % len(parts)])
    return frames


# ---------------------------------------------------------------------- biaxial series
def test_series_reads_back_with_vtk(tmp_path):
    res = real_result()
    written = write_vtk_series(res, tmp_path, stem="run")
    pvd = written[0]
    assert pvd.name == "run.pvd" and len(written) == 1 + len(PARTS) * len(res.snapshots)
    entries = pvd_entries(pvd)
    assert {tmp_path / e["file"] for e in entries} == set(written[1:])
    snaps = res.snapshots  # the first snapshot is at 0 % strain: no extra initial frame
    times = assert_unique_increasing_times(entries, PARTS)
    assert times == [s.cycle for s in snaps]  # default time: the cycle
    n = len(res.radius)
    last = snaps[-1]
    files = {e["name"]: tmp_path / e["file"] for e in entries if float(e["timestep"]) == times[-1]}

    discs = read_vtp(files["discs"])
    # binary, appended, compressed (not ASCII)
    head = files["discs"].read_bytes()[:400].decode("latin-1")
    assert 'compressor="vtkZLibDataCompressor"' in head and 'format="appended"' in head
    assert discs.GetNumberOfPoints() == n and discs.GetNumberOfVerts() == n
    np.testing.assert_allclose(arr(discs, "axial_strain_pct", "field"), [last.axial_strain_pct], rtol=0)
    np.testing.assert_array_equal(arr(discs, "cycle", "field"), [last.cycle])
    pts = vtk_to_numpy(discs.GetPoints().GetData())
    np.testing.assert_array_equal(pts[:, 0], last.x)
    np.testing.assert_array_equal(pts[:, 1], last.y)
    np.testing.assert_array_equal(arr(discs, "number", "point"), np.arange(1, n + 1))
    np.testing.assert_array_equal(arr(discs, "radius", "point"), res.radius)
    np.testing.assert_array_equal(arr(discs, "rotation", "point"), last.rotation)
    disp = arr(discs, "displacement", "point")
    np.testing.assert_allclose(disp[:, 0], last.x - res.initial_x, atol=1e-12)
    np.testing.assert_allclose(disp[:, 1], last.y - res.initial_y, atol=1e-12)

    contacts = read_vtp(files["contacts"])
    assert contacts.GetNumberOfLines() == len(last.contact_pairs)
    np.testing.assert_array_equal(arr(contacts, "normal_force"), last.contact_fn)
    conn = vtk_to_numpy(contacts.GetLines().GetConnectivityArray()).reshape(-1, 2)
    np.testing.assert_array_equal(conn + 1, last.contact_pairs)
    hset = {tuple(sorted(p)) for p in res.horizontal_pairs.tolist()}
    np.testing.assert_array_equal(arr(contacts, "horizontal"),
                                  [tuple(sorted(p)) in hset for p in last.contact_pairs.tolist()])

    horizontal = read_vtp(files["horizontal"])
    assert horizontal.GetNumberOfLines() == len(res.horizontal_pairs)
    # the gaps written are those recorded at the same cycle, and 'open' follows the threshold
    row = int(np.flatnonzero(res.record["cycle"] == last.cycle)[0])
    np.testing.assert_allclose(arr(horizontal, "gap"), res.horizontal_gap[row], atol=1e-10)
    np.testing.assert_array_equal(arr(horizontal, "open").astype(bool), sb.open_mask(res)[row])

    platens = read_vtp(files["platens"])
    py = vtk_to_numpy(platens.GetPoints().GetData())[:, 1]
    np.testing.assert_allclose(py, [last.platen_y[0]] * 2 + [last.platen_y[1]] * 2)

    # time="strain" where the strains increase strictly
    entries = pvd_entries(write_vtk_series(res, tmp_path / "strain", time="strain")[0])
    np.testing.assert_allclose(assert_unique_increasing_times(entries, PARTS), [s.axial_strain_pct for s in snaps],
                               rtol=1e-15)


def test_initial_state_and_cycle_timesteps(tmp_path):
    res = synthetic_result(4, 3, openings=[((3, 1), 0.5)], snapshots=[1.0, 2.0])
    pvd = write_vtk_series(res, tmp_path, time="cycle")[0]
    entries = pvd_entries(pvd)
    assert assert_unique_increasing_times(entries, PARTS) == [0, 1000, 2000]  # the consolidated state, then two
    first = [e for e in entries if e["timestep"] == "0" and e["name"] == "discs"][0]
    d = read_vtp(tmp_path / first["file"])
    np.testing.assert_allclose(arr(d, "displacement", "point"), 0.0)


def test_consolidation_frames_get_their_own_times(tmp_path):
    """Issue 11: the consolidation frames (strain 0, negative cycles) each get a
    time of their own; a frame repeated at one cycle is written once."""
    res = synthetic_result(4, 3, snapshots=[0.0, 1.0, 2.0])
    consolidation = []
    for c in (-300, -200, -100, 0):  # as BiaxialTest leaves them: cycles before shearing, strain 0
        s = copy.deepcopy(res.snapshots[0])
        s.cycle, s.axial_strain_pct = c, 0.0
        consolidation.append(s)
    res.snapshots = res.snapshots + consolidation  # the order BiaxialTest returns them in
    written = write_vtk_series(res, tmp_path)
    entries = pvd_entries(written[0])
    times = assert_unique_increasing_times(entries, PARTS)
    assert times == [-300, -200, -100, 0, 1000, 2000]
    assert len(entries) == len(PARTS) * len(times) and len(written) == 1 + len(entries)
    strains = [float(arr(read_vtp(tmp_path / e["file"]), "axial_strain_pct", "field")[0])
               for e in entries if e["name"] == "discs"]
    assert strains == [0.0, 0.0, 0.0, 0.0, 1.0, 2.0]
    with pytest.raises(InputError, match=r"time='strain' needs strictly increasing strains.*use time='cycle'"):
        write_vtk_series(res, tmp_path / "s", time="strain")


def test_bad_arguments(tmp_path):
    res = synthetic_result(4, 3, snapshots=[1.0])
    with pytest.raises(InputError, match=r"time must be one of cycle, strain, got 'seconds'"):
        write_vtk_series(res, tmp_path, time="seconds")
    with pytest.raises(InputError, match=r"stem.*'a/b'"):
        write_vtk_series(res, tmp_path, stem="a/b")
    with pytest.raises(InputError, match=r"compression must be one of zlib, lz4, lzma, None, got 'gzip'"):
        write_vtk_series(res, tmp_path, compression="gzip")
    res.snapshots[0].x = res.snapshots[0].x[:-1]
    with pytest.raises(InputError, match=r"snapshot.x must have shape \(11,\).*\(10,\)"):
        write_vtk_series(res, tmp_path)
    empty = synthetic_result(4, 3)
    with pytest.raises(InputError, match=r"snapshots is empty"):
        write_vtk_series(empty, tmp_path, include_initial=False)
    assert not list(tmp_path.glob("*.vtp"))  # nothing written by a refused call


# ---------------------------------------------------------------------- any model
def boxed_model():
    """Four overlapping discs on the floor and against a moving wall, under gravity:
    disc–disc and disc–wall contacts carry force after the first cycles."""
    m = Model(20, 20, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.5)
    m.set_type(2, radius=0.8, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.5)
    m.set_type(3, normal_stiffness=1e5, shear_stiffness=1e5, friction=0.3)
    m.create_discs([5.0, 6.95, 8.9], [1.0, 1.0, 1.0], 1)
    m.create_discs([6.0], [2.4], 2)
    m.define_wall("FLOOR", 10, 0.01, 0, 10, 10, type=3)
    m.define_wall("LEFT", 4.01, 10, 90, 10, 10, vx=0.1, type=3)
    m.set_gravity(0.0, -10.0)
    m.set_velocity(4, vx=0.5, spin=1.0)
    m.cycle(2)
    return m


def test_model_vtk_with_walls(tmp_path):
    m = boxed_model()
    d, c, wc, w = m.discs, m.contacts, m.wall_contacts, m.walls
    assert len(c) >= 2 and len(wc) >= 3 and len(w) == 2  # the model exercises every part
    written = write_model_vtk(m, tmp_path / "state")
    assert [p.name for p in written] == ["state.vtm"] + [f"state_{p}.vtp" for p in MODEL_PARTS]
    assert write_model_vtk(m, tmp_path / "again.vtm")[0].name == "again.vtm"

    discs = read_vtp(tmp_path / "state_discs.vtp")
    assert discs.GetNumberOfPoints() == m.n == discs.GetNumberOfVerts()
    pts = vtk_to_numpy(discs.GetPoints().GetData())
    np.testing.assert_array_equal(pts, np.c_[d["x"], d["y"], np.zeros(m.n)])
    for name, field in (("number", "number"), ("type", "type"), ("radius", "radius"), ("rotation", "rotation"),
                        ("spin", "spin"), ("moment", "moment")):
        np.testing.assert_array_equal(arr(discs, name, "point"), d[field])
    np.testing.assert_array_equal(arr(discs, "velocity", "point"), np.c_[d["vx"], d["vy"], np.zeros(m.n)])
    np.testing.assert_array_equal(arr(discs, "force", "point"), np.c_[d["fx"], d["fy"], np.zeros(m.n)])
    np.testing.assert_array_equal(arr(discs, "TimeValue", "field"), [m.time])
    np.testing.assert_array_equal(arr(discs, "cycle", "field"), [m.cycles])

    contacts = read_vtp(tmp_path / "state_contacts.vtp")
    assert contacts.GetNumberOfLines() == len(c)
    conn = vtk_to_numpy(contacts.GetLines().GetConnectivityArray()).reshape(-1, 2)
    np.testing.assert_array_equal(conn + 1, np.c_[c["disc1"], c["disc2"]])
    np.testing.assert_array_equal(arr(contacts, "normal_force"), c["fn"])
    np.testing.assert_array_equal(arr(contacts, "shear_force"), c["fs"])
    np.testing.assert_array_equal(arr(contacts, "overlap"), c["overlap"])
    np.testing.assert_array_equal(arr(contacts, "sliding"), c["sliding"].astype(np.uint8))
    np.testing.assert_array_equal(arr(contacts, "normal")[:, :2], np.c_[c["nx"], c["ny"]])

    wcp = read_vtp(tmp_path / "state_wall_contacts.vtp")
    assert wcp.GetNumberOfLines() == len(wc)
    np.testing.assert_array_equal(arr(wcp, "disc"), wc["disc"])
    np.testing.assert_array_equal(arr(wcp, "wall"), [list(w["name"]).index(nm) + 1 for nm in wc["wall"]])
    np.testing.assert_array_equal(arr(wcp, "normal_force"), wc["fn"])
    np.testing.assert_array_equal(arr(wcp, "shear_force"), wc["fs"])
    p = vtk_to_numpy(wcp.GetPoints().GetData())
    np.testing.assert_array_equal(p[1::2, :2], np.c_[wc["x"], wc["y"]])  # line: disc centre -> contact point
    np.testing.assert_array_equal(p[0::2, 0], d["x"][wc["disc"] - 1])

    walls = read_vtp(tmp_path / "state_walls.vtp")
    assert walls.GetNumberOfLines() == 2
    assert arr(walls, "name") == ["FLOOR", "LEFT"]
    ends = vtk_to_numpy(walls.GetPoints().GetData())
    np.testing.assert_array_equal(ends[:, :2], np.c_[w["x1"], w["y1"], w["x2"], w["y2"]].reshape(-1, 2))
    np.testing.assert_array_equal(arr(walls, "force")[:, :2], np.c_[w["fx"], w["fy"]])
    np.testing.assert_array_equal(arr(walls, "velocity")[:, :2], np.c_[w["vx"], w["vy"]])
    np.testing.assert_array_equal(arr(walls, "type"), w["type"])
    assert abs(w["fy"][0]) > 0  # the floor carries the discs' weight

    # the .vtm index opens the four parts as one multiblock data set
    reader = vtk.vtkXMLMultiBlockDataReader()
    reader.SetFileName(str(written[0]))
    reader.Update()
    mb = reader.GetOutput()
    assert mb.GetNumberOfBlocks() == len(MODEL_PARTS)
    assert [mb.GetMetaData(k).Get(vtk.vtkCompositeDataSet.NAME()) for k in range(4)] == list(MODEL_PARTS)
    assert [mb.GetBlock(k).GetNumberOfCells() for k in range(4)] == [m.n, len(c), len(wc), len(w)]


def test_model_without_contacts_or_walls(tmp_path):
    m = Model(10, 10, threads=1)
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
    m.create_discs([2.0, 6.0], [2.0, 2.0], 1)
    write_model_vtk(m, tmp_path / "s", compression=None)
    assert read_vtp(tmp_path / "s_discs.vtp").GetNumberOfPoints() == 2
    for part in ("contacts", "wall_contacts", "walls"):
        assert read_vtp(tmp_path / f"s_{part}.vtp").GetNumberOfCells() == 0


def test_series_on_a_trigger(tmp_path):
    m = boxed_model()
    series = VtkSeries(tmp_path / "vtk", "box")
    m.attach(series, 10)
    m.cycle(40)
    assert len(series) == 4
    assert series(m) == []  # same time as the last frame: nothing new
    entries = pvd_entries(series.pvd)
    times = assert_unique_increasing_times(entries, MODEL_PARTS)
    assert len(times) == 4 and times[-1] == m.time
    last = {e["name"]: series.pvd.parent / e["file"] for e in entries[-4:]}
    discs = read_vtp(last["discs"])
    np.testing.assert_array_equal(vtk_to_numpy(discs.GetPoints().GetData())[:, 0], m.discs["x"])
    np.testing.assert_array_equal(arr(discs, "cycle", "field"), [m.cycles])
    assert read_vtp(last["walls"]).GetNumberOfLines() == 2
    assert not list((tmp_path / "vtk").glob(".*.tmp"))  # the atomic rewrites left no temporary files

    by_cycle = VtkSeries(tmp_path / "c", time="cycle")
    by_cycle(m)
    m.reset_cycles()
    m.cycle(5)
    with pytest.raises(InputError, match=r"earlier than the last frame's.*RETURN.*time='time'"):
        by_cycle(m)


def test_bad_model_arguments(tmp_path):
    m = boxed_model()
    with pytest.raises(InputError, match=r"model must be a balldem Model \(it has no attribute 'discs'\)"):
        write_model_vtk(object(), tmp_path / "x")
    with pytest.raises(InputError, match=r"path is the stem of several files.*drop the \.vtp"):
        write_model_vtk(m, tmp_path / "x.vtp")
    with pytest.raises(InputError, match=r"compression must be one of"):
        write_model_vtk(m, tmp_path / "x", compression="zip")
    with pytest.raises(InputError, match=r"path must be a file path"):
        write_model_vtk(m, 3)
    with pytest.raises(InputError, match=r"time must be one of time, cycle, got 'strain'"):
        VtkSeries(tmp_path, time="strain")
    with pytest.raises(InputError, match=r"stem must be a plain file-name stem.*'a/b'"):
        VtkSeries(tmp_path, stem="a/b")
    with pytest.raises(InputError, match=r"model must be a balldem Model"):
        VtkSeries(tmp_path)(None)
    with pytest.raises(InputError, match=r"point data array 'radius' must have 3 rows, got shape \(2,\)"):
        write_polydata(tmp_path / "p.vtp", np.zeros((3, 2)), point_data={"radius": np.ones(2)})
    with pytest.raises(InputError, match=r"lines names point 3; the points are numbered 0 to 2"):
        write_polydata(tmp_path / "p.vtp", np.zeros((3, 2)), lines=[[0, 3]])
    with pytest.raises(InputError, match=r"points must be a \(P, 2\) or \(P, 3\) array"):
        write_polydata(tmp_path / "p.vtp", np.zeros((3, 4)))
    assert not list(tmp_path.glob("*"))


def test_model_write_vtk_entry_point(tmp_path):
    """Model.write_vtk(path) (issue 11's entry point) writes what write_model_vtk writes,
    readable by VTK's XML readers."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    from tests.model.gas import gas_model

    m = gas_model(friction=0.3)
    m.cycle(300)
    m.write_vtk(tmp_path / "frame")
    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(str(tmp_path / "frame_discs.vtp"))
    reader.Update()
    out = reader.GetOutput()
    assert out.GetNumberOfPoints() == m.n
    np.testing.assert_array_equal(vtk_to_numpy(out.GetPointData().GetArray("radius")), m.discs["radius"])
    assert (tmp_path / "frame.vtm").is_file()
