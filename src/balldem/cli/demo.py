"""``balldem demo``: the built-in example (isotropic consolidation of a FORM packing)."""

from __future__ import annotations


def register(sub):
    p = sub.add_parser("demo", help="the consolidation example: FORM packing consolidated isotropically, history and pictures")
    p.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    p.add_argument("--ncols", type=int, default=15, help="discs in the long rows of the FORM packing (default 15)")
    p.add_argument("--nrows", type=int, default=21, help="rows of the FORM packing (default 21)")
    p.add_argument("--friction", type=float, default=0.3, help="disc friction coefficient μ (default 0.3)")
    p.add_argument("--cell-stress", type=float, default=4000.0,
                   help="isotropic stress on the stress-controlled boundary (default 4000, thesis 8.1.2)")
    p.set_defaults(func=run)


def run(args):
    from balldem.experiments.consolidation import ConsolidationParameters, run_demo
    from balldem.model.validate import integer, real

    p = ConsolidationParameters(ncols=integer("--ncols", args.ncols, minimum=2),
                                nrows=integer("--nrows", args.nrows, minimum=3),
                                friction=real("--friction", args.friction, nonnegative=True),
                                cell_stress=real("--cell-stress", args.cell_stress, positive=True))
    run_demo(args.out, p)
    return 0
