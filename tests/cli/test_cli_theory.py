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
