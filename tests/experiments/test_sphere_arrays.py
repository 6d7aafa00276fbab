"""The face-centred cubic array in the periodic cell against chapters 3–4 (issue 13,
point 4): axisymmetric compression along a cube axis, Dantu's 3.28 = 4.25 at D′ = 2,
2(1 + μ)/(1 − μ).  The DEM peak is asserted within 1 % of the theory at the deformed
geometry of the peak (the finite-strain correction: 4.25 at the measured contact
cosines) and of the raw value, the correction being below 0.1 % at these stiffnesses;
the mechanism of the theory (the lateral contacts open, the inclined ones slide, the
strain increment of 4.10) is checked in the record."""

import math

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.experiments.sphere_arrays import strength


@pytest.mark.parametrize("mu", [0.0, 0.3])
def test_fcc_axisymmetric_peak_is_dantu_at_the_deformed_geometry(mu):
    r = strength("fcc", "axisymmetric", friction=mu, rate_check=(mu > 0))
    th = r.theory
    raw = 2.0 * (1.0 + mu) / (1.0 - mu)
    assert th["exact"] == pytest.approx(raw, rel=1e-12)
    assert th["dantu_3.28"] == pytest.approx(raw, rel=1e-12)
    assert abs(th["difference_from_corrected"]) < 0.01
    assert abs(th["difference_from_exact"]) < 0.01
    assert abs(th["corrected"] / th["exact"] - 1.0) < 1e-3  # the correction is small: near-rigid spheres
    assert r.peak_stress_ratio < raw  # and lowers the peak, as in 2-D
    assert not th["peak_is_last_record"]
    mech = r.mechanism
    assert mech["lateral_contacts_before"] == 2 * mech["spheres"] and mech["lateral_contacts_after_peak"] == 0
    if mu > 0:
        assert mech["inclined_sliding_after_peak"] == 1.0
        assert r.rate_check["converged"]
    flow = mech["flow_after_peak"]
    assert flow["dexx_dezz"] == pytest.approx(mech["flow_theory"]["dexx_dezz"], rel=0.01)
    assert flow["deyy_dezz"] == pytest.approx(mech["flow_theory"]["deyy_dezz"], rel=0.01)
    rec = r.record
    assert rec["max_shear"].max() < 1e-6 * r.parameters["cell_stress"]  # the cell stays co-axial
    # the held lateral stresses lag the moving cell by a proportional controller's error (0.2 %)
    k = int(rec["stress_ratio"].argmax())
    assert math.isclose(rec["sxx"][k], r.parameters["cell_stress"], rel_tol=5e-3)
    assert rec["syy"][k] == pytest.approx(rec["sxx"][k], rel=1e-9)


def test_frictionless_bcc_has_no_strength_beyond_the_isotropic_state():
    """4.25 at μ = 0 for bcc: the locus is the isotropic point, σ1/σ3 = 1. In axisymmetric
    compression the array then deforms along its mechanism (σxx, σyy lose their stiffness in
    the xx − yy mode), and at half the rate the cell collapses until it is too thin for the
    neighbour search. That ends the loading as a result (``mechanism["collapsed"]``), the peak
    taken while the held stresses were held, not as an error."""
    from balldem.experiments.chapter4 import mechanism_note
    from balldem.experiments.sphere_arrays import HELD_TOLERANCE

    r = strength("bcc", "axisymmetric", friction=0.0)
    assert r.theory["exact"] == pytest.approx(1.0, rel=1e-12)
    assert r.peak_stress_ratio == pytest.approx(1.0, abs=1e-3)
    assert r.rate_check["half_rate_peak_stress_ratio"] == pytest.approx(1.0, abs=1e-3)
    assert r.rate_check["half_rate_collapsed"] and r.rate_check["converged"]
    assert "collapses" in mechanism_note(r)
    half = strength("bcc", "axisymmetric", friction=0.0, rate_check=False, strain_rate=0.5 * r.strain_rate)
    c = half.mechanism["collapsed"]
    assert c is not None and "collapsed" in c["message"]
    assert c["control_lost_at_axial_strain_pct"] <= c["axial_strain_pct"]
    k = int(np.nanargmax(np.where(half.record["axial_strain_pct"] < c["control_lost_at_axial_strain_pct"],
                                  half.record["principal_ratio"], np.nan)))
    assert half.peak_stress_ratio == half.record["principal_ratio"][k]
    assert abs(half.record["sxx"][k] / half.parameters["cell_stress"] - 1.0) <= HELD_TOLERANCE


def test_bad_input_is_named():
    with pytest.raises(InputError, match="packing"):
        strength("hcp")
    with pytest.raises(InputError, match="loading"):
        strength("fcc", "triaxial")
    with pytest.raises(InputError, match="dprime"):
        strength("bct", "axisymmetric", 0.1)
    with pytest.raises(InputError, match="dprime"):
        strength("bct", "axisymmetric", 0.1, dprime=3.0)
    with pytest.raises(InputError, match="friction"):
        strength("fcc", "axisymmetric", -0.1)
    with pytest.raises(InputError, match="speed"):
        strength("fcc", speed=2)
