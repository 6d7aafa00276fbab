"""Yield loci of sphere arrays by stress probing against chapter 4 (issue 13, point 4):
one fcc locus point at μ = 0.3 against 4.25 within 1 %, the flow of bcc normal to its
circular locus off the symmetry axes (normality holds there, 4.10 with 4.25), and the
fcc's lateral-contact segment where the 4.10 flow is not normal; the theory's curves
against their closed forms; bad input named."""

import math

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
