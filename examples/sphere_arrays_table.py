"""The strength of regular sphere arrays in the periodic cell against chapters 3–4 (issue 13,
point 4): array × loading × μ with the DEM peak, the theory and the difference, written
as the table of docs/experiments/sphere_arrays.md (between its table markers) and to
stdout.  About two minutes on one core.

Usage:  python examples/sphere_arrays_table.py [--quick] [--no-write]
"""

from __future__ import annotations

import argparse
import json
import math
import re
import sys
import time
from pathlib import Path

from balldem.experiments.chapter4 import mechanism_note
from balldem.experiments.sphere_arrays import strength

SERIES = [("fcc", "axisymmetric", None), ("fcc", "plane-strain", None), ("bcc", "axisymmetric", None),
          ("bcc", "plane-strain", None), ("bct", "axisymmetric", 1.5), ("bct", "plane-strain", 1.5),
          ("cph", "axisymmetric", None), ("sc", "axisymmetric", None), ("sc", "plane-strain", None)]
FRICTIONS = (0.0, 0.1, 0.2, 0.3, 0.5)
DOC = Path(__file__).resolve().parents[1] / "docs" / "experiments" / "sphere_arrays.md"


def fmt(v, spec=".4f"):
    return "∞" if v == math.inf else ("—" if v is None or (isinstance(v, float) and math.isnan(v)) else format(v, spec))


def run(quick=False):
    rows = []
    frictions = (0.0, 0.3) if quick else FRICTIONS
    for packing, loading, dprime in SERIES:
        for mu in frictions:
            t0 = time.perf_counter()
            r = strength(packing, loading, friction=mu, dprime=dprime, rate_check=True)
            th, me = r.theory, r.mechanism
            name = packing + (f" D′={dprime:g}" if dprime else "")
            note = [mechanism_note(r)]  # the series report's own naming of the mechanism
            if math.isfinite(th["difference_from_corrected"]) and abs(th["difference_from_corrected"]) > 0.01:
                held = strength(packing, loading, friction=mu, dprime=dprime, rate_check=False, fix_spin=True)
                note.append(f"spins held: {held.peak_stress_ratio:.4f} ({100 * held.theory['difference_from_corrected']:+.2f} % "
                            f"from its corrected {held.theory['corrected']:.4f})")
            fl, ft = me["flow_after_peak"], me["flow_theory"]
            flow = f"{fl['dexx_dezz']:+.3f}/{fl['deyy_dezz']:+.3f}"
            if ft:
                flow += f" ({ft['dexx_dezz']:+.3f}/{ft['deyy_dezz']:+.3f})"
            others = ", ".join(f"{k} {fmt(v)}" for k, v in th.items()
                               if k not in ("exact", "exact_name", "friction", "dem_peak", "difference_from_exact",
                                            "corrected", "cosines_at_peak", "difference_from_corrected",
                                            "peak_is_last_record", "dem_peak_szz_over_sxx",
                                            "principal_tilt_deg_at_peak")
                               and isinstance(v, float))
            row = {"array": name, "loading": loading, "mu": mu, "dem": r.peak_stress_ratio,
                   "szz_sxx": th["dem_peak_szz_over_sxx"],
                   "at_strain_pct": r.peak_axial_strain_pct, "theory": th["exact"], "theory_name": th["exact_name"],
                   "diff_raw": th["difference_from_exact"], "corrected": th["corrected"],
                   "diff_corrected": th["difference_from_corrected"], "half_rate": r.rate_check["relative_change"],
                   "flow": flow, "others": others, "note": "; ".join(n for n in note if n), "seconds": time.perf_counter() - t0}
            rows.append(row)
            print(json.dumps(row, ensure_ascii=False), flush=True)
    return rows


def table(rows):
    out = ["| array | loading | μ | DEM peak σ1/σ3 | its σzz/σxx peak | at εzz (%) | theory (eq.) | DEM − theory | theory at the "
           "deformed geometry | DEM − corrected | half rate | dεxx/dεzz / dεyy/dεzz after the peak (theory 4.10) | "
           "other solutions | mechanism |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        pct = lambda v: "—" if not math.isfinite(v) else f"{100 * v:+.3f} %"  # noqa: E731
        raw = pct(r["diff_raw"]) if math.isfinite(r["theory"]) else "—"
        out.append(f"| {r['array']} | {r['loading']} | {r['mu']:g} | {r['dem']:.4f} | {r['szz_sxx']:.4f} | "
                   f"{r['at_strain_pct']:.3f} | "
                   f"{fmt(r['theory'])} ({r['theory_name']}) | {raw} | {fmt(r['corrected'])} | "
                   f"{pct(r['diff_corrected'])} | {pct(r['half_rate'])} | {r['flow']} | {r['others']} | "
                   f"{r['note']} |")
    return "\n".join(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="μ = 0 and 0.3 only")
    ap.add_argument("--no-write", action="store_true", help="do not rewrite the table in the docs")
    args = ap.parse_args(argv)
    rows = run(args.quick)
    text = table(rows)
    print(text)
    if not args.no_write:
        doc = DOC.read_text()
        if "<!-- table: start -->" not in doc or "<!-- table: end -->" not in doc:
            sys.exit(f"{DOC} has no table markers")
        new = re.sub(r"<!-- table: start -->.*?<!-- table: end -->",
                     lambda m: "<!-- table: start -->\n" + text + "\n<!-- table: end -->", doc, flags=re.S)
        DOC.write_text(new)


if __name__ == "__main__":
    main()
