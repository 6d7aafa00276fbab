"""The cost of the periodic cell (issue 12, point 9): the same compressed hexagonal packing
in a box (the static benchmark's scene, `balldem.experiments.benchmark.build`: the outer ring
of discs fixed) and filling a periodic cell (`balldem.Model(..., periodic=True)`, every disc
free, contacts across the cell's sides, the cell's stress control running every cycle and
holding the isotropic stress of the packing; ``--cell rest``: no control), timed in the same
process, alternately for ``--rounds`` rounds, each code's best run (of three runs of at least
``--seconds`` a round).  The target: the
periodic cell costs at most 10 % more per disc-step.

Usage:  python benchmarks/bench_periodic.py [--sizes 100000] [--threads 1 2] [--seconds 1.0] [--rounds 4]
        [--damping rayleigh|dashpots|local] [--cell held|rest] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys

import numpy as np

from balldem import Model, measure
from balldem.experiments.benchmark import build as build_box
from balldem.experiments.benchmark import time_cycles

SPACING = 1.0 - 1e-3  # as the static benchmark: every contact overlaps 2e-3


def build_cell(n_target, threads, held=True):
    """The lattice of the static benchmark (radius 1, spacing 2·SPACING, the same
    materials, damping and FRACTION) filling a periodic cell (an even number of rows)."""
    side = max(int(math.sqrt(n_target)), 4)
    ncols, nrows = side, max(int(round(n_target / side)), 4)
    nrows += nrows % 2
    w, h = 2.0 * SPACING * ncols, math.sqrt(3.0) * SPACING * nrows
    m = Model(w, h, periodic=True, threads=threads)
    m.PARALLEL_MIN_DISCS = 0
    m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1.5e6, shear_stiffness=1.5e6, friction=0.3)
    r, c = np.meshgrid(np.arange(nrows), np.arange(ncols), indexing="ij")
    m.create_discs((SPACING * (1.0 + 2.0 * c + r % 2)).ravel(), (SPACING * (0.5 + math.sqrt(3.0) * r)).ravel(), 1)
    m.set_damping(0.5, 0.5, 0, 1)
    m.fraction = 0.1
    m.cycle(1)
    s = measure.stress_tensor(m)  # hold the stress the lattice has: the controller works every cycle
    if held:
        m.set_cell_control(stress={"xx": float(s[0, 0]), "yy": float(s[1, 1])})
    return m


def timed(m, seconds):
    m.cycle(5)  # compile (cached), first build
    cycles, best, rebuilds = time_cycles(m, seconds, 3)
    return {"n": int(m.n), "cycles": cycles, "seconds": best, "disc_steps_per_s": cycles * m.n / best,
            "rebuilds_during_timing": rebuilds, "contacts_per_disc": 2 * m.contact_count()[0] / m.n}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[100_000])
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--seconds", type=float, default=1.0)
    p.add_argument("--rounds", type=int, default=4,
                   help="rounds of box then cell (each the best of three runs of --seconds); the figure is each "
                        "code's best over the rounds")
    p.add_argument("--damping", choices=("rayleigh", "dashpots", "local"), default="rayleigh",
                   help="rayleigh: the static benchmark's DAMPING 0.5 0.5 0 1 (mass-proportional only: ik = 1 "
                        "turns the contact dashpots off, so the cell's stress is summed by the discs); dashpots: "
                        "contact dashpots alone, DAMPING 0.5 f 1 0 with f = 1/(pi dt0) the highest frequency (the "
                        "cell's stress summed pair by pair on the control steps); local: local damping 0.7 and no Rayleigh damping, as the periodic "
                        "experiments")
    p.add_argument("--cell", choices=("held", "rest"), default="held",
                   help="held: the cell's stress control holds the lattice's stress every cycle (its sums and "
                        "controller timed too); rest: the cell without control, the box's boundary work (none)")
    p.add_argument("--json", help="also write the results to this JSON file")
    args = p.parse_args(argv)
    if any(n < 100 for n in args.sizes) or any(t < 1 for t in args.threads) or not args.seconds > 0 or args.rounds < 1:
        print("bench_periodic: sizes must be at least 100, threads and rounds at least 1, seconds positive",
              file=sys.stderr)
        return 2
    rows = []
    print(f"{'N':>9} {'threads':>7} {'box':>12} {'periodic':>12} {'cost':>7}")
    for n in args.sizes:
        for t in args.threads:
            box, cell = build_box(n, t), build_cell(n, t, held=args.cell == "held")
            if args.damping == "local":
                for m in (box, cell):
                    m.set_damping(0.0, 0.0, 0, 0)
                    m.set_local_damping(0.7)
            elif args.damping == "dashpots":
                for m in (box, cell):
                    # stiffness-proportional only, half of critical at the highest frequency 2/Δt₀
                    m.set_damping(0.0, 0.0, 0, 0)
                    m.set_damping(0.5, 1.0 / (math.pi * m.critical_timestep), 1, 0)
            # alternately, round after round: each code's best over every round (the least disturbed
            # run of each on a shared machine), and the spread of the per-round costs beside it
            rounds_b, rounds_c = [], []
            for _ in range(args.rounds):
                rounds_b.append(timed(box, args.seconds))
                rounds_c.append(timed(cell, args.seconds))
            b = max(rounds_b, key=lambda r: r["disc_steps_per_s"])
            c = max(rounds_c, key=lambda r: r["disc_steps_per_s"])
            per_round = [rb["disc_steps_per_s"] / rc["disc_steps_per_s"] - 1.0 for rb, rc in zip(rounds_b, rounds_c)]
            cost = b["disc_steps_per_s"] / c["disc_steps_per_s"] - 1.0
            rows.append({"threads": t, "box": b, "periodic": c, "extra_cost": cost, "extra_cost_per_round": per_round})
            print(f"{c['n']:>9} {t:>7} {b['disc_steps_per_s']:>12.3e} {c['disc_steps_per_s']:>12.3e} "
                  f"{100 * cost:>+6.1f}%   rounds {' '.join(f'{100 * x:+.1f}' for x in per_round)}", flush=True)
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"machine": platform.platform(), "python": sys.version.split()[0], "rows": rows}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
