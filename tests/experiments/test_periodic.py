"""The biaxial test in a periodic cell (issue 12, point 7): a small random assembly, the
record's conventions, the files and the command."""

import json
import math

import numpy as np
import pytest

from balldem.cli.main import main
from balldem.errors import InputError
from balldem.experiments.periodic import COLUMNS, biaxial


@pytest.fixture(scope="module")
def small():
    return biaxial(packing="random", n_discs=120, max_axial_strain=6.0, inertial_number=1e-3, seed=2)


def test_lateral_stress_is_held_and_the_record_says_what_it_is(small):
    rec = small.record
    assert set(rec.dtype.names) == set(COLUMNS)
    assert rec["axial_strain_pct"][-1] == pytest.approx(6.0, abs=0.05)  # the engineering strain asked for
    np.testing.assert_allclose(rec["sxx"], 4000.0, rtol=0.02)  # constant lateral stress
    np.testing.assert_allclose(rec["stress_ratio"], rec["syy"] / rec["sxx"])
    c, r = 0.5 * (rec["sxx"] + rec["syy"]), np.hypot(0.5 * (rec["sxx"] - rec["syy"]), rec["sxy"])
    s1, s3 = c + r, c - r  # the principal stresses
    k = int(np.argmax(rec["stress_ratio"]))
    assert math.sin(math.radians(small.peak_friction_angle_deg)) == pytest.approx(
        (s1[k] - s3[k]) / (s1[k] + s3[k]), rel=1e-9)
    assert rec["stress_ratio"][k] > 1.5 and small.peak_stress_ratio == rec["stress_ratio"][k]
    assert rec["volumetric_strain_pct"][-1] < rec["volumetric_strain_pct"][k]  # dilates after the peak
    d = small.model.discs
    assert rec["solid_fraction"][-1] == pytest.approx(np.sum(np.pi * d["radius"] ** 2) / small.model.cell.area)
    assert small.theory == {}  # the lattice theory belongs to the hexagonal packing


def test_files_and_pictures(small, tmp_path):
    small.save(tmp_path)
    for name in ("record.csv", "record.columns.json", "summary.json", "curves.png", "assembly.png", "rose.png"):
        assert (tmp_path / name).stat().st_size > 0
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["peak_stress_ratio"] == pytest.approx(small.peak_stress_ratio)
    rows = (tmp_path / "record.csv").read_text().splitlines()
    assert rows[0].split(",") == list(small.record.dtype.names) and len(rows) == len(small.record) + 1


def test_bad_parameters_are_named():
    with pytest.raises(InputError, match="packing"):
        biaxial(packing="square")
    with pytest.raises(InputError, match="nrows"):
        biaxial(packing="hexagonal", nrows=7)
    with pytest.raises(InputError, match="not a parameter"):
        biaxial(packing="hexagonal", platen_velocity=1.0)


def test_reproduce_periodic_quick(tmp_path, capsys):
    assert main(["reproduce", "periodic", "--quick", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "hexagonal-mu0.3: peak" in out and "at the deformed angle" in out
    page = (tmp_path / "index.html").read_text()
    for name in ("random", "hexagonal-mu0", "hexagonal-mu0.3"):
        assert (tmp_path / name / "curves.png").is_file() and f"{name}/curves.png" in page
