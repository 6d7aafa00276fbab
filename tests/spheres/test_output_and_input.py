"""VTK output read back, and bad input refused with the argument named."""

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.spheres import Model
from tests.spheres.scenes import gas


def test_vtk_round_trip(tmp_path):
    pytest.importorskip("vtk")
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    m = gas(n=100, box=6.0, seed=2)
    m.cycle(300)
    index = m.write_vtk(tmp_path / "frame")
    assert index.exists()
    r = vtkXMLPolyDataReader()
    r.SetFileName(str(tmp_path / "frame_spheres.vtp"))
    r.Update()
    out = r.GetOutput()
    s = m.spheres
    assert out.GetNumberOfPoints() == m.n
    assert np.array_equal(vtk_to_numpy(out.GetPointData().GetArray("radius")), s["radius"])
    assert np.array_equal(vtk_to_numpy(out.GetPointData().GetArray("spin"))[:, 2], s["wz"])
    r2 = vtkXMLPolyDataReader()
    r2.SetFileName(str(tmp_path / "frame_contacts.vtp"))
    r2.Update()
    c = m.contacts
    assert r2.GetOutput().GetNumberOfCells() == len(c)
    if len(c):
        assert np.array_equal(vtk_to_numpy(r2.GetOutput().GetCellData().GetArray("normal_force")), c["fn"])


@pytest.mark.parametrize("call, argument", [
    (lambda: Model(-1, 1, 1), "lx"),
    (lambda: Model(1, 1, 1, periodic="yes"), "periodic"),
    (lambda: Model(1, 1, 1, threads=0), "threads"),
])
def test_bad_model_arguments(call, argument):
    with pytest.raises(InputError) as e:
        call()
    assert e.value.argument == argument


def test_bad_spheres_and_types():
    m = Model(5, 5, 5)
    with pytest.raises(InputError, match="radius must be positive, got -0.5"):
        m.set_type(1, radius=-0.5)
    with pytest.raises(InputError, match="type 2 is not defined"):
        m.create_spheres([1], [1], [1], 2)
    m.set_type(1, radius=0.5)
    with pytest.raises(InputError, match=r"0 ≤ z ≤ 5.0, got 7.0"):
        m.create_spheres([1], [1], [7.0], 1)
    with pytest.raises(InputError, match="equal-length"):
        m.create_spheres([1, 2], [1], [1], 1)
    m.create_spheres([1], [1], [1], 1)
    with pytest.raises(InputError, match="has no density, normal_stiffness, shear_stiffness"):
        m.cycle(1)
    with pytest.raises(InputError, match=r"velocity must have shape \(3,\) or \(1, 3\)"):
        m.set_velocities(velocity=[1, 2])
    with pytest.raises(InputError, match="sphere numbers 1..1, got 5"):
        m.fix([5], x=True)
    with pytest.raises(InputError, match="normal must not be the zero vector"):
        m.define_wall("w", (0, 0, 0), (0, 0, 0))


def test_a_periodic_box_too_small_for_the_neighbour_search_is_refused():
    m = Model(1.5, 10, 10, periodic=True)
    m.set_type(1, radius=0.5, density=1, normal_stiffness=1, shear_stiffness=1)
    m.create_spheres([0.7], [5], [5], 1)
    with pytest.raises(InputError, match=r"lx \(periodic\) must exceed twice the reach"):
        m.cycle(1)


def test_picture_of_a_section_with_its_force_network(tmp_path):
    from balldem.spheres.picture import sphere_picture

    m = gas(n=100, box=6.0, seed=2)
    m.cycle(100)
    p = sphere_picture(m, tmp_path / "p.png", view="z", colour="speed", section=(1.0, 5.0))
    assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(InputError, match="view must be 'x', 'y' or 'z'"):
        sphere_picture(m, tmp_path / "q.png", view="w")
