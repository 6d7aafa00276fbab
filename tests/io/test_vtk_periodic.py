"""VTK output of a periodic model (issue 12, point 1): the cell as a part of its own
(outline and matrix), the cell matrix in every file, and contacts across the
cell's edge drawn from disc1 to the image of disc2 (disc1 + l), never across the
cell; read back with VTK's own XML readers."""

import xml.etree.ElementTree as ET

import numpy as np
import pytest

from balldem import measure
from balldem.io.vtk import MODEL_PARTS, PERIODIC_PARTS, VtkSeries, model_parts, write_model_vtk
from tests.measure.test_measure_periodic import ROW, SPACING, crossing, periodic_lattice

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
    return vtk_to_numpy(a)


def points(data):
    return vtk_to_numpy(data.GetPoints().GetData())


def lines(data):
    return vtk_to_numpy(data.GetLines().GetConnectivityArray()).reshape(-1, 2)


@pytest.fixture(scope="module")
def model():
    """A lattice translated through the cell (contacts across every side), sheared a little."""
    return periodic_lattice(shift=(0.37 * 10 * SPACING, 0.41 * 12 * ROW), shear=300)


def test_periodic_model_writes_the_cell_part(model, tmp_path):
    written = write_model_vtk(model, tmp_path / "state")
    assert [p.name for p in written] == ["state.vtm"] + [f"state_{p}.vtp" for p in PERIODIC_PARTS]
    h = model.cell_matrix
    assert abs(h[0, 1]) > 0  # a parallelogram, not a rectangle
    cell = read_vtp(tmp_path / "state_cell.vtp")
    np.testing.assert_array_equal(points(cell)[:, :2], [[0, 0], h[:, 0], h[:, 0] + h[:, 1], h[:, 1]])
    np.testing.assert_array_equal(lines(cell), [[0, 1], [1, 2], [2, 3], [3, 0]])  # a closed outline
    np.testing.assert_array_equal(arr(cell, "side"), [1, 2, 3, 4])
    np.testing.assert_array_equal(arr(cell, "cell_area", "field"), [model.cell.area])
    strain = model.cell_strain()
    np.testing.assert_array_equal(arr(cell, "cell_strain", "field"),
                                  [[strain["xx"], strain["yy"], strain["xy"], strain["volumetric"]]])
    np.testing.assert_allclose(arr(cell, "cell_stress", "field").reshape(2, 2), measure.stress_tensor(model),
                               rtol=1e-15)
    for part in PERIODIC_PARTS:  # the cell matrix, row by row, in every file
        data = read_vtp(tmp_path / f"state_{part}.vtp")
        np.testing.assert_array_equal(arr(data, "cell_matrix", "field"), h.reshape(1, 4))

    reader = vtk.vtkXMLMultiBlockDataReader()
    reader.SetFileName(str(written[0]))
    reader.Update()
    mb = reader.GetOutput()
    assert mb.GetNumberOfBlocks() == len(PERIODIC_PARTS)
    names = [mb.GetMetaData(k).Get(vtk.vtkCompositeDataSet.NAME()) for k in range(len(PERIODIC_PARTS))]
    assert names == list(PERIODIC_PARTS)
    assert mb.GetBlock(4).GetNumberOfCells() == 4


def test_contacts_across_the_edge_end_at_the_image_of_disc2(model, tmp_path):
    model.write_vtk(tmp_path / "s")  # Model.write_vtk: the same files
    data = read_vtp(tmp_path / "s_contacts.vtp")
    c, d = model.contacts, model.discs
    cross = crossing(model)
    assert cross.sum() >= 20
    pts, ln = points(data), lines(data)
    n = model.n
    assert data.GetNumberOfCells() == c.size and pts.shape[0] == n + cross.sum()
    np.testing.assert_array_equal(pts[:n, 0], d["x"])
    np.testing.assert_array_equal(ln[:, 0], c["disc1"] - 1)  # every line starts at disc1's centre ...
    seg = pts[ln[:, 1], :2] - pts[ln[:, 0], :2]
    np.testing.assert_allclose(seg, np.c_[c["lx"], c["ly"]], atol=1e-12)  # ... and runs along the branch vector
    assert np.hypot(*seg.T).max() < 2.0  # no line across the cell
    np.testing.assert_array_equal(ln[~cross, 1], c["disc2"][~cross] - 1)  # inside the cell: disc2's centre
    assert np.all(ln[cross, 1] >= n)  # across the edge: the image point
    number, image = arr(data, "number", "point"), arr(data, "image", "point")
    np.testing.assert_array_equal(number[ln[:, 1]], c["disc2"])
    np.testing.assert_array_equal(image, np.r_[np.zeros(n), np.ones(cross.sum())])
    np.testing.assert_array_equal(arr(data, "branch")[:, :2], np.c_[c["lx"], c["ly"]])


def test_series_of_a_periodic_model_lists_the_cell(model, tmp_path):
    series = VtkSeries(tmp_path / "vtk", "cell")
    series(model)
    model.cycle(5)
    series(model)
    entries = [e.attrib for e in ET.parse(series.pvd).getroot().iter("DataSet")]
    assert [e["name"] for e in entries] == list(PERIODIC_PARTS) * 2
    assert [int(e["part"]) for e in entries] == list(range(5)) * 2
    last = read_vtp(series.pvd.parent / entries[-1]["file"])
    np.testing.assert_array_equal(arr(last, "cell_matrix", "field"), model.cell_matrix.reshape(1, 4))
    assert last.GetNumberOfCells() == 4


def test_bounded_models_have_no_cell_part():
    from tests.io.test_vtk import boxed_model

    parts = model_parts(boxed_model())
    assert tuple(parts) == MODEL_PARTS
    assert all("cell_matrix" not in kw["field_data"] for kw in parts.values())
    assert "image" not in parts["contacts"]["point_data"] and "branch" not in parts["contacts"]["cell_data"]
