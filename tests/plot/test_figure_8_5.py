"""Fig 8.5 (the § 8.1.2 theory beside a run): the numbers, the notes and the picture (issue 10)."""

import io
import math
from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.figure import Figure

from balldem.experiments import pictures as P
from balldem.experiments.result import RECORD_DTYPE, BiaxialResult, Snapshot
from balldem.model.packing import hexagonal_rows
from balldem.theory import hexagonal_discs as hx
from balldem.theory.figures_appendix import figure_8_5

R = 50.0
OFFSET = 0.1  # axial strain (%) of the isotropic point after PLATTEN
PEAK = 1.1  # axial strain (%, after PLATTEN) of the peaks
PEAKS = {"stress_ratio": 2.4, "stress_ratio_contacts": 2.8, "stress_ratio_interior": 2.9}
PARAMS = {"stiffness": 1.5e6, "cell_stress": 4000.0, "friction": 0.0, "radius": R,
          "lateral_loading": "some-loading", "lateral_shares": "some-shares"}


def strained_lattice_snapshot(axial_pct, lateral_pct, cycle, strain_pct):
    """A 9 × 11 FORM lattice strained affinely (per cent, compression +), every touching pair a contact."""
    x, y = hexagonal_rows(9, 11, R)
    xc, yc = x.mean(), y.mean()
    x = xc + (x - xc) * (1 - lateral_pct / 100)
    y = yc + (y - yc) * (1 - axial_pct / 100)
    d = np.hypot(x[:, None] - x[None, :], y[:, None] - y[None, :])
    i, j = np.nonzero(np.triu(d < 2.05 * R, 1))
    pairs = np.c_[i, j] + 1
    return Snapshot(cycle, strain_pct, x, y, np.zeros_like(x), (y.min() - R, y.max() + R), pairs,
                    np.ones(len(pairs)))


def synthetic_run():
    """A record with tent-shaped ratios peaking at PEAK and a snapshot at the peak whose
    lattice is strained as the record's strains from the isotropic point say."""
    e = np.round(np.arange(0.0, 2.0001, 0.01), 10)
    rec = np.zeros(e.size, RECORD_DTYPE)
    rec["cycle"] = np.arange(e.size) * 10
    rec["axial_strain_pct"] = e
    rec["axial_strain_iso_pct"] = e - OFFSET
    rec["lateral_strain_pct"] = -0.4 * e
    rec["volumetric_strain_pct"] = 100 * (1 - (1 - e / 100) * (1 + 0.4 * e / 100))
    for col, top in PEAKS.items():
        rec[col] = np.where(e <= PEAK, 1 + (top - 1) * e / PEAK, top - 0.5 * (e - PEAK))
    k = int(np.argmin(np.abs(e - PEAK)))
    a, lat, _, _ = P.isotropic_point_strains(rec)
    snap = strained_lattice_snapshot(a[k], lat[k], int(rec["cycle"][k]), PEAK)
    return BiaxialResult(record=rec, horizontal_pairs=np.zeros((0, 2), int), horizontal_gap=np.zeros((e.size, 0)),
                         horizontal_fn=np.zeros((e.size, 0)), radius=np.full(99, R), initial_x=snap.x,
                         initial_y=snap.y, snapshots=[snap], parameters=dict(PARAMS))


class Data:
    def __init__(self, result):
        self.r = result

    def record(self, tid):
        return self.r.record

    def result(self, tid):
        return self.r


SPEC = SimpleNamespace(number="8.5", kind="theory", tests=("size-124",))


def test_isotropic_point_strains_are_referred_to_the_sample_there():
    rec = synthetic_run().record
    a, lat, vol, offset = P.isotropic_point_strains(rec)
    assert offset == pytest.approx(OFFSET)
    k = int(np.argmin(np.abs(rec["axial_strain_pct"] - OFFSET)))
    assert a[k] == pytest.approx(0.0, abs=1e-12) and lat[k] == pytest.approx(0.0, abs=1e-12)
    assert vol[k] == pytest.approx(0.0, abs=1e-12)
    # engineering strain from the gap there: 1 − (1 − e)/(1 − e_iso)
    np.testing.assert_allclose(a, 100 * (1 - (1 - rec["axial_strain_pct"] / 100) / (1 - OFFSET / 100)), atol=1e-12)


def test_inclined_contact_angle_of_an_affine_lattice_is_the_formula():
    for ea, el in ((0.0, 0.0), (1.0, -0.4), (2.2, -1.0)):
        s = strained_lattice_snapshot(ea, el, 0, ea)
        expected = math.degrees(hx.deformed_contact_angle(ea / 100, el / 100))
        assert P.inclined_contact_angle(s) == pytest.approx(expected, abs=1e-9)
        assert P.inclined_contact_angle(s, depth=4 * R) == pytest.approx(expected, abs=1e-9)
    empty = Snapshot(0, 0.0, np.zeros(2), np.zeros(2), np.zeros(2), (0.0, 1.0), np.zeros((0, 2), int), np.zeros(0))
    assert math.isnan(P.inclined_contact_angle(empty))


def test_theory_comparison_numbers():
    r = synthetic_run()
    n = P.theory_comparison(r.record, r.parameters, r.snapshots)
    assert {c: v["value"] for c, v in n["peaks"].items()} == pytest.approx(PEAKS)
    ref = n["peaks"]["stress_ratio_interior"]
    assert n["reference"] == "stress_ratio_interior"
    assert ref["axial"] == pytest.approx(100 * (1 - (1 - PEAK / 100) / (1 - OFFSET / 100)))
    assert n["corrected"] == pytest.approx(hx.peak_stress_ratio_deformed(0.0, ref["axial"] / 100,
                                                                        ref["lateral"] / 100))
    assert n["theory_peak"] == 3.0 and n["theory_axial"] == pytest.approx(0.92376, rel=1e-4)
    m = n["angle_measured"]
    assert m["angle"] == pytest.approx(n["angle_affine"], abs=1e-9)  # the snapshot is the affine lattice
    assert m["ratio"] == pytest.approx(n["corrected"], rel=1e-9)


def test_figure_notes_for_fig_8_5_only():
    data = Data(synthetic_run())
    text = P.figure_notes(SPEC, data)
    n = P.theory_comparison(data.r.record, data.r.parameters, data.r.snapshots)
    rc = n["corrected"]
    assert "The boundary ratio peaks at 2.4 " in text
    assert f"{100 * (1 - 2.4 / 3):.1f} % below 8.35's 3" in text
    assert f"{100 * (1 - 2.9 / rc):.1f} % below the finite-strain-corrected {rc:.3g}" in text
    assert f"{n['angle_affine']:.2f}°" in text and "interior branch vectors" in text
    free = P.boundary_free(data.r.parameters, float(np.nanmax(n["axial"])))  # the same test without boundaries
    assert f"The same test without boundaries (the lattice in a periodic cell" in text
    assert f"peak {free.peak_stress_ratio:.4g}" in text and free.theory["friction"] == data.r.parameters["friction"]
    assert abs(free.theory["difference_from_corrected"]) < 0.01  # 8.35 at its deformed angle (issue 12, point 2)
    assert P.figure_notes("8.5", data) == text  # by number
    assert P.figure_notes(SimpleNamespace(number="8.28", kind="comparison", tests=()), data) is None
    assert P.figure_notes("8.10", data) is None


def test_draw_theory_draws_the_three_ratios_theory_and_the_corrected_peak():
    data = Data(synthetic_run())
    fig = P.DRAW["theory"](SPEC, data)
    assert isinstance(fig, Figure)
    ax_r, ax_v = fig.axes[:2]
    labels = [line.get_label() for line in ax_r.lines]
    assert any(lb.startswith("theory: elastic (8.42)") for lb in labels)
    assert any(lb.startswith("peak (8.35) = 3") for lb in labels)
    for short in ("DEM boundary", "DEM contacts", "DEM interior"):
        assert any(lb.startswith(short) for lb in labels), short
    assert any(lb.startswith("the same test in a periodic cell") for lb in labels)
    star = [line for line in ax_r.lines if line.get_label().startswith("8.35 at the deformed contact angle")]
    n = P.theory_comparison(data.r.record, data.r.parameters)
    assert len(star) == 1 and star[0].get_ydata()[0] == pytest.approx(n["corrected"])
    assert star[0].get_xdata()[0] == pytest.approx(n["peaks"]["stress_ratio_interior"]["axial"])
    assert "%" in ax_v.get_xlabel() and "%" in ax_v.get_ylabel()
    assert ax_r.get_legend() is not None and ax_v.get_legend() is not None
    assert fig._suptitle.get_text().startswith("Fig 8.5")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    assert buf.getvalue().startswith(b"\x89PNG")


def test_figure_8_5_keeps_the_tuple_form():
    eps = np.linspace(0, 0.02, 50)
    fig = figure_8_5(simulated=(eps, 1 + 100 * eps, 0.5 * eps), corrected_peak=(0.009, 2.93))
    labels = [line.get_label() for line in fig.axes[0].lines]
    assert "simulation" in labels and any(lb.startswith("8.35 at the deformed") for lb in labels)
