"""`balldem theory strength --digits` (issue 9): the ratio to N significant figures, or
every digit of the double."""

from balldem.cli.main import main


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return rc, out, err


def test_theory_strength_digits(capsys):
    rc, out, _ = run(capsys, "theory", "strength", "--packing", "hex-discs", "--mu", "0.3")
    assert rc == 0 and "σ1/σ2: 7.32666\n" in out  # 6 significant figures by default
    rc, out, _ = run(capsys, "theory", "strength", "--packing", "hex-discs", "--mu", "0.3", "--digits", "full")
    from balldem.theory import hexagonal_discs

    full = float(hexagonal_discs.peak_stress_ratio(0.3))
    assert rc == 0 and f"σ1/σ2: {full!r}\n" in out and float(repr(full)) == full
    rc, out, _ = run(capsys, "theory", "strength", "--packing", "hex-discs", "--mu", "0.3", "--digits", "12")
    assert rc == 0 and f"σ1/σ2: {full:.12g}\n" in out
    for bad in ("0", "18", "x"):
        rc, out, err = run(capsys, "theory", "strength", "--packing", "hex-discs", "--mu", "0.3", "--digits", bad)
        assert rc == 2 and "--digits must be" in err and out == ""


def test_every_packing_prints_its_formulas(capsys):
    """fcc, cph, bcc and bct print each equation's formula, as hex-discs does (issue 11
    point 10), and the fcc plane-strain formula printed gives the printed ratio."""
    import math
    import re

    cases = [("fcc", "axisymmetric", ()), ("fcc", "plane-strain", ()), ("cph", "axisymmetric", ()),
             ("cph", "plane-strain", ()), ("bcc", "axisymmetric", ()), ("bct", "plane-strain", ("--dprime", "1.5"))]
    for packing, loading, extra in cases:
        rc, out, _ = run(capsys, "theory", "strength", "--packing", packing, "--loading", loading, "--mu", "0.2",
                         *extra)
        eqs = [line for line in out.splitlines() if re.match(r"\s+\(\d\.\d+\)", line)]
        assert rc == 0 and eqs and all("=" in line or "≤" in line for line in eqs), (packing, loading, out)
    rc, out, _ = run(capsys, "theory", "strength", "--packing", "fcc", "--loading", "plane-strain", "--mu", "0.3",
                     "--digits", "full")
    mu = 0.3
    s = math.sqrt(1 + 4 * mu * mu / 3)
    k = 4 * mu * math.sqrt(2 / 3)
    printed = float(re.search(r"σ1/σ3: (\S+)", out).group(1))
    assert printed == __import__("pytest").approx((3 * s + 1 + k) / (3 * s - 1 - k), rel=1e-14)
