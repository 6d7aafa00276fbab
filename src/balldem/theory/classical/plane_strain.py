"""Regular arrays of rigid spheres in plane strain — thesis §3.3.3, eqs (3.35)–(3.48).

Conventions
-----------
* Compression positive; the stress ratio is sigma1/sigma3 (major/minor principal).
* Friction enters as ``mu`` (rho = arctan mu); angles in **radians**.
* Leussink & Wittke's ``j0`` as in :mod:`.axisymmetric` (45° fcc, arctan sqrt2 cph).
* Rennie's frame (3.40)–(3.42): axis 1 = a face diagonal along which contacts open
  (minor stress), axis 2 = a cube axis (major stress), axis 3 = the other face diagonal,
  the plane-strain (intermediate) direction. His 12 neighbours are +-e1, +-e3 and
  (1, +-sqrt2, +-1)/2.
* Rennie's ``phi`` enters (3.42) as the shear-stress component in the 1-2 plane (with the
  normal stresses summing to 3); the thesis calls it "the angle between the principal
  axes of stress and strain", which is true only to first order — the actual rotation
  is :func:`rennie_principal_axis_rotation`.

Closed forms are returned as formulas; their poles are where the mechanism locks.

Transcription corrections (docs/theory/chapter3.md): (3.42) sigma33 "1+t" -> 1;
(3.45) garbled -> phi = (sqrt3 mu + 4 sqrt2 mu^2)/(3 + 4 mu^2).  (3.47), Rennie's own
series, is wrong as the thesis says; (3.48) is right.

(3.36) is singular at mu = sqrt(1 + 3 sin^2 j0)/(4 tan j0) = sqrt6/8 = 0.3062 for the
cph array: the second contact group locks. That is in Leussink & Wittke's formula
(its series 3.38, with the large 36 mu^2 term, confirms it) — not a typo.
"""

import numpy as np

from balldem.theory.classical._util import arr, ret, friction_angle

_R2, _R3 = np.sqrt(2.0), np.sqrt(3.0)
_S23 = np.sqrt(2.0 / 3.0)


def leussink_wittke_fcc_plane_strain(j0, mu):
    """Leussink & Wittke (1963) plane-strain strength, fcc, eq (3.35):

    sigma1/sigma3 = 2 tan j0 (tan j0 + tan rho / s) / (1 - 2 tan rho tan j0 / s),
    s = (1 + sin^2 j0)^(1/2).   Series at j0 = 45°: (3.37).
    """
    j0 = arr(j0)
    t, m = np.tan(j0), np.tan(friction_angle(mu))
    s = np.sqrt(1.0 + np.sin(j0) ** 2)
    return ret(2.0 * t * (t + m / s) / (1.0 - 2.0 * m * t / s))


def leussink_wittke_cph_plane_strain(j0, mu):
    """Leussink & Wittke (1963) plane-strain strength, cph, eq (3.36)::

        sigma1/sigma3 = (2/3) tan j0 (tan j0 + tan rho)/(1 - tan rho tan j0)
                      + (4/3) tan j0 (tan j0 + tan rho / s)/(1 - 4 tan rho tan j0 / s),
        s = (1 + 3 sin^2 j0)^(1/2).

    Series at j0 = arctan sqrt2: (3.38).
    Singular at :func:`leussink_wittke_cph_pole` (mu = 0.306 for cph).
    """
    j0 = arr(j0)
    t, m = np.tan(j0), np.tan(friction_angle(mu))
    s = np.sqrt(1.0 + 3.0 * np.sin(j0) ** 2)
    first = 2.0 / 3.0 * t * (t + m) / (1.0 - m * t)
    second = 4.0 / 3.0 * t * (t + m / s) / (1.0 - 4.0 * m * t / s)
    return ret(first + second)


def leussink_wittke_cph_pole(j0):
    """Friction coefficient at which the second term of (3.36) is singular (locks):
    mu_c = (1 + 3 sin^2 j0)^(1/2) / (4 tan j0); sqrt6/8 = 0.30619 at j0 = arctan sqrt2."""
    j0 = arr(j0)
    return ret(np.sqrt(1.0 + 3.0 * np.sin(j0) ** 2) / (4.0 * np.tan(j0)))


def rennie_neighbours():
    """The six neighbour directions x (one of each +-pair) behind (3.40), unit length."""
    h = 0.5
    return np.array([[1.0, 0.0, 0.0], [h, h * _R2, -h], [h, h * _R2, h], [0.0, 0.0, 1.0],
                     [h, -h * _R2, -h], [h, -h * _R2, h]])


def rennie_inequalities(S):
    """The six expressions of (3.40), each a positive multiple of x'Sx (3.39), for a
    strain tensor S (..., 3, 3), extension positive; all must be >= 0."""
    S = arr(S)
    s11, s12, s13 = S[..., 0, 0], S[..., 0, 1], S[..., 0, 2]
    s22, s23, s33 = S[..., 1, 1], S[..., 1, 2], S[..., 2, 2]
    base = s11 + 2.0 * s22 + s33
    return ret(np.stack([
        s11,
        base + 2 * _R2 * s12 - 2 * s13 - 2 * _R2 * s23,
        base + 2 * _R2 * s12 + 2 * s13 + 2 * _R2 * s23,
        s33,
        base - 2 * _R2 * s12 - 2 * s13 + 2 * _R2 * s23,
        base - 2 * _R2 * s12 + 2 * s13 - 2 * _R2 * s23,
    ], axis=-1))


def rennie_failure_strain():
    """Rennie's failure strain increment, eq (3.41): diag(2, -1, 0) (extension positive)."""
    return np.diag([2.0, -1.0, 0.0])


def rennie_stress_tensor(phi, mu):
    """Rennie's stress tensor, eq (3.42) with sigma33 corrected to 1 (compression
    positive, up to a positive factor), shape (..., 3, 3)."""
    phi, mu = np.broadcast_arrays(*arr(phi, mu))
    out = np.zeros(phi.shape + (3, 3), dtype=np.result_type(phi, mu))
    out[..., 0, 0] = (_R3 - 2 * mu * _R2 + 2 * mu * phi) / _R3
    out[..., 1, 1] = (2 * _R3 + 2 * mu * _R2 - 2 * mu * phi) / _R3
    out[..., 0, 1] = out[..., 1, 0] = phi
    out[..., 2, 2] = 1.0
    return out


def rennie_ratio(phi, mu):
    """(sigma1 + sigma3)/(sigma1 - sigma3) of (3.42), eq (3.43):
    3 {(1 + 4 mu sqrt(2/3) - 4 mu phi/sqrt3)^2 + 4 phi^2}^(-1/2)."""
    phi, mu = arr(phi, mu)
    return ret(3.0 / np.sqrt((1.0 + 4 * mu * _S23 - 4 * mu * phi / _R3) ** 2 + 4 * phi**2))


def rennie_critical_phi(mu):
    """The phi that maximises (3.43), eq (3.45) corrected:
    phi = (sqrt3 mu + 4 sqrt2 mu^2)/(3 + 4 mu^2)."""
    mu = arr(mu)
    return ret((_R3 * mu + 4 * _R2 * mu**2) / (3.0 + 4.0 * mu**2))


def rennie_max_ratio(mu):
    """Maximum of (3.43) over phi, eq (3.44): 3 sqrt(1 + 4mu^2/3) / (1 + 4 mu sqrt(2/3))."""
    mu = arr(mu)
    return ret(3.0 * np.sqrt(1.0 + 4 * mu**2 / 3) / (1.0 + 4 * mu * _S23))


def rennie_strength(mu):
    """Rennie's (1959) critical (non-coaxial) plane-strain strength of the fcc array,
    eq (3.46): sigma1/sigma3 = (3 s + 1 + 4 mu sqrt(2/3)) / (3 s - 1 - 4 mu sqrt(2/3)),
    s = sqrt(1 + 4 mu^2/3).  Series (3.48): 2 + 2 sqrt6 mu + 7 mu^2 + 8 sqrt6 mu^3/3 + ...
    (not Rennie's (3.47)). Locks at mu = sqrt6."""
    mu = arr(mu)
    s = 3.0 * np.sqrt(1.0 + 4 * mu**2 / 3)
    c = 1.0 + 4 * mu * _S23
    return ret((s + c) / (s - c))


def rennie_coaxial_strength(mu):
    """(3.43) at phi = 0 (principal stress and strain axes coincide), as sigma1/sigma3:
    2(1 + mu sqrt(2/3))/(1 - 2 mu sqrt(2/3)). Identical to (3.26) and to (3.35) at 45°."""
    mu = arr(mu)
    return ret(2.0 * (1.0 + mu * _S23) / (1.0 - 2.0 * mu * _S23))


def rennie_principal_axis_rotation(phi, mu):
    """Actual angle (radians) between the principal stress axes of (3.42) and Rennie's
    (principal strain) axes: (1/2) arctan(2 phi / (sigma22 - sigma11))."""
    phi, mu = arr(phi, mu)
    diff = 1.0 + 4 * mu * _S23 - 4 * mu * phi / _R3
    return ret(0.5 * np.arctan2(2.0 * phi, diff))
