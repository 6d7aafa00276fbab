"""Jupyter shows a model and a biaxial result as pictures (issue 11 point 7)."""

from balldem import Model
from tests.measure.biaxial_fixtures import synthetic_result

PNG = b"\x89PNG\r\n\x1a\n"


def test_model_repr_png():
    m = Model(10, 10, threads=1)
    assert m._repr_png_() is None  # nothing to draw yet
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
    m.form_packing(4, 3, 1, x0=1, y0=1)
    png = m._repr_png_()
    assert png.startswith(PNG) and len(png) > 5000


def test_biaxial_result_repr_png_and_text():
    r = synthetic_result()
    assert r._repr_png_().startswith(PNG)
    text = repr(r)
    assert text.startswith("BiaxialResult(") and "peak stress ratio" in text and len(text) < 200
