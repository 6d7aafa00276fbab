"""The finite FCC triaxial sample (:mod:`balldem.experiments.sphere_triaxial`): the
peak R = σ1/σ3 against Rowe's and Dantu's 2(1 + μ)/(1 − μ) (thesis 3.28), the rate
check, the free-surface rolling that lowers it, the picture, bad input named."""

import numpy as np
import pytest

from balldem.errors import InputError
from balldem.experiments.sphere_triaxial import finite_sample


@pytest.mark.parametrize("mu", [0.1, 0.3])
def test_peak_with_spins_held_is_dantus_ratio(mu):
    """With the spheres' spins held (the theory's kinematics: sliding without rolling,
    which the infinite lattice has by symmetry) and tributary shares the peak is within
    0.5 % of 2(1 + μ)/(1 − μ) (measured −0.13 % at μ = 0.1, −0.32 % at μ = 0.3; the
    periodic cell's −0.07 %, −0.09 % are the finite strain to the peak; the rest is the
    finite sample's edges).  The lateral Love–Weber stress of the contacts over the
    boundary's prism stays the applied σ3 within 0.5 % while loading (measured 0.3 %: the
    transient as the platen starts at full speed, and the dynamic response as σ1 rises
    to the peak in 0.05 % strain)."""
    r = finite_sample(mu, fix_spin=True, max_axial_strain=0.3, records=60)
    theory = 2 * (1 + mu) / (1 - mu)
    assert r.theory == pytest.approx(theory, rel=1e-12)
    assert abs(r.difference) < 0.005, r.summary()
    np.testing.assert_allclose(r.consolidated_love_weber, 1.0, rtol=1e-4)
    rec = r.record
    kp = int(np.argmax(rec["ratio"]))
    np.testing.assert_allclose(rec["lw_xx"][:kp + 1], 1.0, rtol=5e-3)
    np.testing.assert_allclose(rec["lw_yy"][:kp + 1], 1.0, rtol=5e-3)
    # σ1 (the contacts' Love–Weber stress) and the platen force over the cross-section agree
    assert rec["platen_ratio"][kp] == pytest.approx(rec["ratio"][kp], rel=1e-3)


def test_equal_shares_lower_the_peak_by_the_edges():
    """BALL's equal shares give a face's edge and end spheres as much as its middle ones:
    the peak is then 0.95 % low at μ = 0.3 (measured), still within 1.5 %."""
    r = finite_sample(0.3, fix_spin=True, shares="equal", max_axial_strain=0.3, records=60)
    assert -0.015 < r.difference < -0.005, r.summary()


def test_half_rate_changes_the_peak_little():
    """Quasi-static: the peak at half the rate (I = 5·10⁻⁵) is within 0.2 % of the peak at
    I = 10⁻⁴ (measured 0.08 %)."""
    a = finite_sample(0.3, fix_spin=True, max_axial_strain=0.3, records=60, rate_check=True)
    b = finite_sample(0.3, fix_spin=True, max_axial_strain=0.3, records=60, inertial_number=5e-5)
    assert b.peak_stress_ratio == pytest.approx(a.peak_stress_ratio, rel=2e-3)
    assert a.rate_check["peak_stress_ratio"] == b.peak_stress_ratio
    assert abs(a.rate_check["change"]) < 2e-3


def test_free_spheres_roll_and_fail_below_the_theory(tmp_path):
    """With free spins the sample fails by rolling at its free surfaces and frictionless
    ends, a mechanism the theory (sliding only) does not have: the peak is 16 % below
    2(1 + μ)/(1 − μ) at μ = 0.3 (measured −16.0 %; at μ = 0 there is no friction to
    escape and the peak is the theory's 2 within 0.5 %).  The picture (a section through
    the sample) is written."""
    r = finite_sample(0.3, max_axial_strain=0.3, records=60, picture=tmp_path / "s.png")
    assert -0.20 < r.difference < -0.12, r.summary()
    assert (tmp_path / "s.png").stat().st_size > 1000
    r0 = finite_sample(0.0, max_axial_strain=0.3, records=60)
    assert abs(r0.difference) < 0.005, r0.summary()


@pytest.mark.parametrize("kwargs, argument", [
    ({"friction": -0.1}, "friction"), ({"friction": 1.0}, "friction"), ({"n": 2}, "n"), ({"layers": 8}, "layers"),
    ({"stress": 0.0}, "stress"), ({"platen_friction": -1.0}, "platen_friction"),
    ({"inertial_number": float("nan")}, "inertial_number"), ({"shares": "area"}, "shares"),
])
def test_bad_input_is_named(kwargs, argument):
    args = {"friction": 0.3}
    args.update(kwargs)
    with pytest.raises(InputError) as exc:
        finite_sample(**args)
    assert str(exc.value).startswith(argument)
