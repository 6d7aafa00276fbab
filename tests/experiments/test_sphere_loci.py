"""Yield loci of sphere arrays by stress probing against chapter 4 (issue 13, point 4):
one fcc locus point at μ = 0.3 against 4.25 within 1 %, the flow of bcc normal to its
circular locus off the symmetry axes (normality holds there, 4.10 with 4.25), and the
fcc's lateral-contact segment where the 4.10 flow is not normal; the theory's curves
against their closed forms; bad input named.  Figs 4.4–4.6, 4.9, 4.10 (the chapter-4
series): bcc at μ = 0.5 and fcc at μ = 0 on their loci, the D′ = 2/3 limit's completed
locus and its non-normal segment flow, the fcc's μ = 0.5 transient overshoot, the 3-D
increment perpendicular to the cone axis (4.10); the whole fig 4.6 loci marked slow."""

import math

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.experiments import sphere_loci as sl


def test_theory_curves_against_closed_forms():
    # bcc: a circle of radius μ about the origin (§4.3.1), every ray
    for w in (0.0, 0.4, 1.0, 2.5):
        assert sl.theory_at_ray("bcc", 0.3, w)["r"] == pytest.approx(0.3, rel=1e-5)
    # fcc on the z axis: the top of the 4.25 ellipse, centre (2l² − m² − n²)/√2 = 1/√8 plus the axial
    # semi-axis μ√(18/(4/l² + 2/n²)) = μ√(18/16) (docs/theory/chapter4.md)
    top = 1 / math.sqrt(8) + 0.3 * math.sqrt(18 / 16)
    assert sl.theory_at_ray("fcc", 0.3, 0.0)["r"] == pytest.approx(top, rel=1e-6)
    # ... which is Dantu's 3.28: σz/σx = 2(1 + μ)/(1 − μ) ↔ Y = √2 (R − 1)/(R + 2)
    R = 2 * 1.3 / 0.7
    assert top == pytest.approx(math.sqrt(2) * (R - 1) / (R + 2), rel=1e-9)
    # the fcc segment: the 4.10 flow of the end mechanism θ = 30° is not normal to it (e·(e_y − σ/I₁) = −μF)
    seg = sl.theory_at_ray("fcc", 0.3, math.radians(60))
    assert seg["part"].startswith("lateral")
    assert abs(seg["flow_theory_angle_deg"]) > 5
    # beyond the corner e_y the ray meets the tension cut-off: no failure
    assert sl.theory_at_ray("fcc", 0.3, math.radians(150))["r"] == math.inf


def test_fcc_locus_point_mu_03_within_one_percent():
    r = sl.probe("fcc", 0.3, 0.0)
    assert r.peaked
    assert abs(r.theory["difference"]) < 0.01
    assert r.point["mean_over_s0"] == pytest.approx(1.0, abs=2e-3)  # the mean stress held
    assert abs(r.point["omega_deg"]) < 0.5  # the Lode angle held
    assert r.point["sliding_fraction"] == 1.0  # every inclined contact slides
    assert r.point["max_shear_over_s0"] < 1e-6  # principal axes on the cell's


def test_bcc_flow_is_normal_to_its_locus_off_the_axes():
    r = sl.probe("bcc", 0.3, 30.0, rate_check=True)
    assert abs(r.theory["difference"]) < 0.01
    assert abs(r.flow["angle_to_normal_deg"]) < 1.0
    assert r.flow["noncoaxiality"] < 1e-6
    assert abs(r.flow["volumetric_over_norm"]) < 0.01  # bcc: no volume change (4.10 at l² = m² = n²)
    assert r.rate_check["converged"]  # quasi-static: half the rate changes r by less than 0.5 %
    assert abs(r.rate_check["half_rate_flow_angle_deg"] - r.flow["angle_to_normal_deg"]) < 0.5


def test_bad_input_is_named():
    with pytest.raises(InputError, match="packing"):
        sl.probe("sc")
    with pytest.raises(InputError, match="omega_deg"):
        sl.probe("bcc", 0.3, float("nan"))
    with pytest.raises(InputError, match="update"):
        sl.probe("bcc", 0.3, 0.0, update=0)
    with pytest.raises(InputError, match="speed"):
        sl.probe("bcc", speed=1)
    with pytest.raises(InputError, match="friction"):
        sl.probe("bcc", -0.1)


def test_completed_locus_of_the_d23_limit_closed_form():
    # D′ = 2/3 (4.26, printed 0.6): l² = 1/4, n² = 3/8; the gap V closed, z rigid: the 4.25 ellipse on
    # θ ∈ [90°, 270°], then segments from its ends θ = ±90° to σ/I₁ = e_z = (0, √2)
    l2, n2, mu = 0.25, 0.375, 0.3
    y0 = (2 * l2 - 2 * n2) / math.sqrt(2)  # the cone axis's trace (locus.cone_axis_trace)
    x90 = math.sqrt(3) * mu * math.sqrt(n2)  # the X semi-axis √3 μ n (locus.locus_ellipse)
    # the ray ω = 90° (Y = 0) meets the segment from (x90, y0) to (0, √2) where Y = 0
    t = -y0 / (math.sqrt(2) - y0)
    th = sl.theory_at_ray("bct", mu, math.radians(90), 2 / 3)
    assert th["part"].startswith("z contacts")
    assert th["r"] == pytest.approx(x90 * (1 - t), rel=1e-9)
    # on the segment the end mechanism's flow is not normal (e·(e_z − σ/I₁) = −μF); on the arc it is
    assert abs(th["flow_theory_angle_deg"]) > 5
    assert abs(sl.theory_at_ray("bct", mu, math.pi, 2 / 3)["flow_theory_angle_deg"]) < 0.1
    # ω = 0 ends at the vertex e_z: uniaxial σz with σx = σy = 0 (r = √2), no failure in compression
    assert sl.theory_at_ray("bct", mu, 0.0, 2 / 3)["r"] == pytest.approx(math.sqrt(2), rel=1e-9)
    # every 4.10 increment is perpendicular to the cone's axis L (a + b + c = 0)
    assert th["flow_theory_to_cone_axis_deg"] == pytest.approx(90.0, abs=1e-9)


def test_fcc_at_mu_0_is_a_triangle_with_normal_segment_flow():
    # μ = 0: the arc shrinks to the axis's trace (0, 1/√8), a vertex; the segments to e_y, e_x; there the
    # end mechanism is normal (e·(e_y − σ/I₁) = −μF = 0)
    top = sl.theory_at_ray("fcc", 0.0, 0.0)
    assert top["r"] == pytest.approx(1 / math.sqrt(8), rel=1e-9) and "vertex" in top["part"]
    assert sl.flow_to_normal(top, 0.0, 1.0) == 0.0  # axial compression's flow lies in the vertex's normal cone
    assert abs(sl.theory_at_ray("fcc", 0.0, math.radians(60))["flow_theory_angle_deg"]) < 1e-6


def test_bcc_locus_point_at_mu_05_and_its_normal_flow():
    # fig 4.5: bcc's circle r = μ at μ = 0.5 (measured −0.024 %, flow 0.05° off the normal)
    r = sl.probe("bcc", 0.5, 30.0)
    assert r.peaked and abs(r.theory["difference"]) < 0.01
    assert abs(r.flow["angle_to_normal_deg"]) < 1.0
    # fig 4.10: the 3-D increment perpendicular to the cone axis, and not normal to the cone (26.57° at μ = 0.5)
    assert r.flow["to_cone_axis_deg"] == pytest.approx(90.0, abs=0.5)
    assert r.flow["to_cone_normal_deg"] == pytest.approx(r.theory["flow_theory_to_cone_normal_deg"], abs=0.5)
    assert r.theory["flow_theory_to_cone_normal_deg"] == pytest.approx(math.degrees(math.atan(0.5)), abs=0.01)


def test_fcc_mu_0_segment_point_and_normal_flow():
    # fig 4.5 at μ = 0: on the lateral-contact segment (measured −0.031 %, flow 0.02° off the normal)
    r = sl.probe("fcc", 0.0, 60.0)
    assert r.peaked and r.theory["part"].startswith("lateral")
    assert abs(r.theory["difference"]) < 0.01
    assert abs(r.flow["angle_to_normal_deg"]) < 1.0


def test_d23_limit_segment_point_and_its_non_normal_flow():
    # fig 4.4's lower limit D′ = 2/3 at ω = 90°: on the z-contact segment, 16 % above the raw ellipse
    # (measured −0.32 % from the completed locus; the flow −11.40° off the normal, the theory's −11.31°)
    r = sl.probe("bct", 0.3, 90.0, 2 / 3)
    assert r.peaked and r.theory["part"].startswith("z contacts")
    assert abs(r.theory["difference"]) < 0.01
    assert r.point["r"] > 1.1 * r.theory["raw_ellipse_r"]
    assert abs(r.flow["angle_to_normal_deg"] - r.theory["flow_theory_angle_deg"]) < 1.0
    assert abs(r.flow["angle_to_normal_deg"]) > 5


def test_fcc_mu_05_segment_peak_overshoots_then_settles_on_the_theory():
    # fig 4.5, fcc at μ = 0.5, ω = 60°: the peak is 2.1 % above the segment, a transient of the friction
    # forces (their direction set on the elastic path; the same at half the rate and at 10× the stiffness,
    # where it decays 10× faster); 0.05 % later r is on the theory (−0.065 %) with the theory's flow
    r = sl.probe("fcc", 0.5, 60.0)
    assert 0.015 < r.theory["difference"] < 0.03
    assert abs(r.theory["steady_difference"]) < 0.003
    assert abs(r.flow["steady_angle_to_normal_deg"] - r.theory["flow_theory_angle_deg"]) < 0.5


@pytest.mark.slow
def test_fig_4_6_loci_within_one_percent():
    # every probe of D′ = 1.2 and 0.8 (fig 4.6, μ = 0.3) on the 4.25 ellipse within 1 %, flow normal within 1°
    for d in (1.2, 0.8):
        for r in sl.locus("bct", 0.3, dprime=d):
            assert r.peaked
            assert abs(r.theory["difference"]) < 0.01, (d, r.parameters["omega_deg"], r.theory["difference"])
            assert abs(r.flow["angle_to_normal_deg"]) < 1.0
            assert r.flow["to_cone_axis_deg"] == pytest.approx(90.0, abs=0.5)


@pytest.mark.slow
def test_d23_segment_point_is_quasi_static():
    r = sl.probe("bct", 0.3, 90.0, 2 / 3, rate_check=True)
    assert r.rate_check["converged"]  # measured −0.16 % at half the rate
    assert abs(r.rate_check["half_rate_flow_angle_deg"] - r.flow["angle_to_normal_deg"]) < 0.5
    assert np.isfinite(r.flow["axis_view_angle_to_normal_deg"])


def test_cph_has_only_dantus_point():
    # the thesis gives no cph locus: the one theory point is Dantu's 3.30 on ω = 0 (hexad axis z), r =
    # √2 (R − 1)/(R + 2) with R = 4(√2 + μ)/(√2 − 2μ) (measured −0.018 % at μ = 0.3); elsewhere no theory
    R = 4 * (math.sqrt(2) + 0.3) / (math.sqrt(2) - 0.6)
    assert sl.theory_at_ray("cph", 0.3, 0.0)["r"] == pytest.approx(math.sqrt(2) * (R - 1) / (R + 2), rel=1e-12)
    assert math.isnan(sl.theory_at_ray("cph", 0.3, math.radians(90))["r"])
    r = sl.probe("cph", 0.3, 0.0)
    assert r.peaked and abs(r.theory["difference"]) < 0.01


def test_a_probe_whose_cell_collapses_after_the_peak_records_the_peak():
    """bcc at μ = 0.5 on ω = 0: the peak on the 4.25 ellipse, then the rolling mode and the
    collapse of the cell (BoundaryCollapsedError), which ends the probe as a result."""
    from balldem.experiments.sphere_loci import probe

    r = probe("bcc", 0.5, 0.0, None, rate_check=False)
    assert r.peaked and "collapsed" in r.point["end"]
    assert abs(r.theory["difference"]) < 1e-3
