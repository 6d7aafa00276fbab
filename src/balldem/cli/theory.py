"""balldem theory: the analytical results of the thesis from the command line.

* ``balldem theory figures --out DIR [--only N ...]`` draws the thesis figures that
  balldem.theory reproduces (PNG and SVG, titled with the thesis number and caption).
* ``balldem theory strength --packing P --loading L --mu MU [--dprime D] [--digits N]``
  prints the yield stress ratio of a regular packing (to N significant figures,
  default 6; ``--digits full``: every digit of the double) and the equations used.

Argument values are checked here and rejected with :class:`InputError` (one line on
stderr, exit status 2), never with a traceback.
"""

from __future__ import annotations

import argparse
import math

from balldem.errors import InputError

PACKINGS = ("fcc", "cph", "bcc", "hex-discs", "bct")
LOADINGS = ("axisymmetric", "plane-strain")

_DESCRIPTIONS = {
    "fcc": "face-centred cubic array of rigid spheres (ch. 3)",
    "cph": "close-packed hexagonal array of rigid spheres (ch. 3)",
    "bcc": "body-centred cubic array of rigid spheres, D' = 1 (ch. 4)",
    "bct": "body-centred tetragonal array of rigid spheres (ch. 4)",
    "hex-discs": "regular array of discs (2-D), § 8.1.2 and appendix A",
}


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "theory",
        help="analytical mechanics of regular packings (thesis ch. 3, 4, 8.1.2, app. A)",
        description=__doc__.splitlines()[0],
    )
    parser.set_defaults(func=lambda args: _usage(parser))
    sub = parser.add_subparsers(dest="theory_command", metavar="SUBCOMMAND")

    figs = sub.add_parser("figures", help="draw the thesis figures (PNG and SVG)")
    figs.add_argument("--out", required=True, metavar="DIR", help="output directory (created if needed)")
    figs.add_argument("--only", nargs="+", metavar="N", help="figure numbers to draw, e.g. 4.4 A.1 (default: all)")
    figs.set_defaults(func=run_figures)

    strength = sub.add_parser("strength", help="yield stress ratio of a regular packing")
    strength.add_argument("--packing", required=True, metavar="P", help=" | ".join(PACKINGS))
    strength.add_argument("--loading", metavar="L", help=" | ".join(LOADINGS) + "; required for the sphere packings "
                          "(fcc, cph, bcc, bct), optional for hex-discs (plane-strain, the only one)")
    strength.add_argument("--mu", required=True, metavar="MU", help="coefficient of interparticle friction (>= 0)")
    strength.add_argument(
        "--dprime", metavar="D",
        help="packing factor D' = l²/n²: bct (2/3..2, 4.27); hex-discs (1/3..3, default 3 = close packing)",
    )
    strength.add_argument("--digits", metavar="N", default="6",
                          help="significant figures of the ratio, 1 to 17 (default 6), or 'full': the double "
                               "exactly as stored (Python repr, which reads back to the same number)")
    strength.set_defaults(func=run_strength)


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


# --- figures ----------------------------------------------------------------------------

def run_figures(args) -> int:
    from balldem.theory.figures import FIGURES, write_figures

    report = write_figures(args.out, numbers=args.only)
    for path in report.written:
        print(f"wrote {path}")
    for number, reason in report.skipped:
        print(f"skipped Fig {number} ({FIGURES[number][1]}): {reason}")
    for number, error in report.failed:
        print(f"FAILED Fig {number}: {error}")
    drawn = len(report.written) // 2
    print(f"{drawn} figure(s) drawn, {len(report.skipped)} skipped, {len(report.failed)} failed")
    return 1 if report.failed else 0


# --- strength -------------------------------------------------------------------------------

def _number(name: str, text: str | None) -> float | None:
    if text is None:
        return None
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"--{name} must be a number, got {text!r}") from None
    if not math.isfinite(value):
        raise InputError(f"--{name} must be finite, got {text!r}")
    return value


def _choice(name: str, text: str | None, choices: tuple[str, ...]) -> str | None:
    if text is None:
        return None
    value = text.strip().lower()
    if value not in choices:
        raise InputError(f"--{name} must be one of {', '.join(choices)}; got {text!r}")
    return value


def hex_discs_strength(loading: str | None, mu: float, dprime: float | None):
    """Yield stress ratio of the disc array: (8.35) at the close packing, (A.7) otherwise.

    Discs are two-dimensional: the array of discs (rods) is loaded in plane strain
    (biaxial test of ch. 8); axisymmetric loading has no meaning for it.
    """
    from balldem.theory import hexagonal_discs, rigid_discs

    if loading not in (None, "plane-strain"):
        raise InputError(
            f"--loading {loading} is meaningless for hex-discs: discs are two-dimensional, "
            "an array of discs (rods) is loaded in plane strain (biaxial) only; use --loading plane-strain"
        )
    if dprime is None or dprime == 3.0:
        ratio = hexagonal_discs.peak_stress_ratio(mu)
        equations = [
            "(8.35) σ1/σ2 = √3(√3 + μ)/(1 − √3μ)   [close packing, T contacts open, P and Q slip]",
            "(A.7)  σ1/σ2 = (l² + μln)/(n² − μln) at l = √3/2, n = 1/2 (the same value)",
        ]
        where = "close packing, l = √3/2"
    else:
        if not 1.0 / 3.0 - 1e-12 <= dprime <= 3.0 + 1e-12:
            raise InputError(f"--dprime for hex-discs must lie in [1/3, 3] (l from 1/2 to √3/2, app. A); got {dprime:g}")
        l = math.sqrt(dprime / (1.0 + dprime))
        l = min(max(l, rigid_discs.L_LIMIT), rigid_discs.L_CLOSE)
        ratio = rigid_discs.yield_stress_ratio(l, mu)
        equations = [
            "(A.7)  σ1/σ2 = (l² + μ c/F)/(n² + μ a/F) = (l² + μln)/(n² − μln)   [slip mechanism A.3, a = −c]",
            "(A.6)  F = √(c²/l² + a²/n²)   (corrected: the thesis prints a factor D/2)",
            f"        D' = l²/n² = {dprime:g}  →  l = {l:.6g}, n = {math.sqrt(1 - l * l):.6g}",
        ]
        where = f"deformed array, D' = {dprime:g}"
    return float(ratio), equations, where


def _digits(text) -> int | None:
    """Significant figures from ``--digits`` (None: full)."""
    if text is None:
        return 6
    if str(text).strip().lower() == "full":
        return None
    try:
        n = int(text)
    except ValueError:
        n = 0
    if not 1 <= n <= 17:
        raise InputError(f"--digits must be an integer from 1 to 17 or 'full', got {text!r}")
    return n


#: the formula of each equation the sphere packings' strengths use (as implemented in
#: balldem.theory; docs/theory/chapter3.md and chapter4.md give them with their derivations)
EQUATION_TEXT = {
    "3.28": "σ1/σ3 = 2(1 + μ)/(1 − μ)   [Dantu 1961, fcc, σ1 along a cube axis]",
    "3.30": "σ1/σ3 = 4(√2 + μ)/(√2 − 2μ)   [Dantu 1961, cph, σ1 along the hexad axis]",
    "3.36": "σ1/σ3 = (2/3)t(t + tanφ)/(1 − t·tanφ) + (4/3)t(t + tanφ/s)/(1 − 4t·tanφ/s),"
            " t = tan j0, s = √(1 + 3 sin²j0), j0 = arctan √2, tanφ = μ   [Leussink & Wittke 1963]",
    "3.46": "σ1/σ3 = (3s + 1 + 4μ√(2/3))/(3s − 1 − 4μ√(2/3)), s = √(1 + 4μ²/3)   [Rennie 1959, critical]",
    "4.10": "dε = diag(c/l², b/m², a/n²), a + b + c = 0   [strain increment of the slip mechanism]",
    "4.19": "F² = c²/l² + b²/m² + a²/n²   [tangential force directions]",
    "4.25": "σ/I₁ = diag(l² + μc/F, m² + μb/F, n² + μa/F)   [average stress at yield; the ratio σz/σx]",
    "4.26": "2/3 ≤ D' ≤ 2   [the body-centred tetragonal family]",
    "4.27": "D' = l²/n², n² = m² = 1/(D' + 2), l² = D'/(D' + 2)   [packing factor]",
}


def _ratio_text(ratio: float, digits: int | None) -> str:
    return repr(ratio) if digits is None else f"{ratio:.{digits}g}"


def run_strength(args) -> int:
    digits = _digits(getattr(args, "digits", None))
    packing = _choice("packing", args.packing, PACKINGS)
    loading = _choice("loading", args.loading, LOADINGS)
    mu = _number("mu", args.mu)
    if mu < 0:
        raise InputError(f"--mu must be >= 0, got {args.mu!r}")
    dprime = _number("dprime", args.dprime)
    if dprime is not None and dprime <= 0:
        raise InputError(f"--dprime must be > 0, got {args.dprime!r}")

    if packing == "hex-discs":
        ratio, equations, where = hex_discs_strength(loading, mu, dprime)
        loading_text = "plane strain (biaxial; discs are 2-D)"
        label = "σ1/σ2"
    else:
        if loading is None:
            raise InputError(f"--loading is required for --packing {packing}: one of {', '.join(LOADINGS)}")
        if packing in ("fcc", "cph"):
            if dprime is not None:
                raise InputError(f"--dprime does not apply to --packing {packing} (only bct and hex-discs)")
            from balldem.theory import classical

            ratio, equations = classical.strength(packing, loading, mu)
        elif packing == "bcc":
            if dprime is not None and dprime != 1.0:
                raise InputError(f"--dprime must be omitted (or 1) for --packing bcc, got {args.dprime!r}")
            from balldem.theory import orthorhombic

            ratio, equations = orthorhombic.strength(packing, loading, mu, dprime=None)
        else:  # bct
            if dprime is None:
                raise InputError("--packing bct needs --dprime D (packing factor D' = l²/n², 2/3 <= D' <= 2, eq. 4.27)")
            from balldem.theory import orthorhombic

            ratio, equations = orthorhombic.strength(packing, loading, mu, dprime=dprime)
        where = f"D' = {dprime:g}" if dprime is not None else ""
        loading_text = loading
        label = "σ1/σ3"
        ratio = float(ratio)

    print(f"packing: {packing} — {_DESCRIPTIONS[packing]}" + (f", {where}" if where else ""))
    print(f"loading: {loading_text}")
    print(f"mu: {mu:g}")
    if math.isinf(ratio):
        print(f"yield stress ratio {label}: infinite (friction locks the packing: no slip mechanism)")
    else:
        print(f"yield stress ratio {label}: {_ratio_text(ratio, digits)}")
    print("equations:")
    for eq in equations:
        text = str(eq)
        if text[0].isdigit():
            text = f"({text})" + (f" {EQUATION_TEXT[text]}" if text in EQUATION_TEXT else "")
        print(f"  {text}")
    return 0
