"""Sphere engine benchmark (issue 13, point 6): sphere-steps per second on an FCC lattice.

Scene: spheres of radius 0.5, density 1, kn = ks = 1.5·10⁶, μ = 0.3, on a face-centred
cubic lattice of nearest-neighbour spacing 0.999 diameters in a periodic box (every
sphere has 12 slightly overlapping neighbours), with small random velocities and
Rayleigh global damping (DAMPING 0.5 0.5 0 1, as the 2-D bench), FRACTION 0.1.
Timings exclude compilation and the first neighbour build; each figure is the best of
three timed runs of about a second (:func:`balldem.experiments.benchmark.time_cycles`).

The periodic box is the periodic cell at rest (:mod:`balldem.spheres.cell`); ``--moving``
times the cell deforming instead (σxx = σyy = σzz held at the lattice's stress, a small
shear rate ε̇xy), the cost of the cell's kernel: the mean field in every contact, the
stress and stiffness sums, the controller.

Usage:  python benchmarks/bench_spheres.py [--sizes 1000 10000 100000] [--threads 1 2] [--million] [--moving] [--json FILE]
"""

from __future__ import annotations

import argparse
import json
import platform
import sys

import numpy as np

from balldem.experiments.benchmark import time_cycles
from balldem.spheres.arrays import fcc_lattice

RADIUS = 0.5
SPACING = 0.999  # nearest-neighbour distance in diameters


def build(n_target, threads, moving=False):
    from balldem.spheres import Model

    cells = max(3, int(round((n_target / 4) ** (1 / 3))))
    x, y, z, box = fcc_lattice(cells, cells, cells, SPACING * 2 * RADIUS)
    m = Model(*box, periodic=True, threads=threads)
    m.PARALLEL_MIN_SPHERES = 0  # measure the threads asked for at every size
    m.set_type(1, radius=RADIUS, density=1.0, normal_stiffness=1.5e6, shear_stiffness=1.5e6, friction=0.3)
    m.create_spheres(x, y, z, 1)
    m.set_damping(0.5, 0.5, 0, 1)
    m.fraction = 0.1
    rng = np.random.default_rng(1)
    m.set_velocities(velocity=1e-3 * rng.standard_normal((m.n, 3)))
    if moving:
        from balldem.spheres import measure

        m.cycle(1)
        p = float(np.trace(measure.stress_tensor(m))) / 3.0
        m.set_cell_control(stress={"xx": p, "yy": p, "zz": p}, strain_rate={"xy": 1e-9 / m.timestep})
    return m


def run_one(n_target, threads, min_seconds=1.0, repeats=3, moving=False):
    m = build(n_target, threads, moving)
    m.cycle(5)  # compile (cached), first build and re-sorting
    cycles, best, rebuilds = time_cycles(m, min_seconds, repeats)
    npairs, _ = m.contact_count()
    return {
        "n": int(m.n), "threads": threads, "cycles": cycles, "seconds": best, "repeats": repeats,
        "cycles_per_s": cycles / best, "sphere_steps_per_s": cycles * m.n / best,
        "bytes_per_sphere": m.nbytes / m.n, "contacts_per_sphere": 2 * npairs / m.n,
        "rebuilds_during_timing": sum(rebuilds), "cell": "moving" if moving else "at rest",
    }


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[1_000, 10_000, 100_000])
    p.add_argument("--million", action="store_true", help="also 10⁶ spheres")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--moving", action="store_true", help="the periodic cell deforming under a stress control")
    p.add_argument("--json", help="also write the results to this JSON file")
    args = p.parse_args(argv)
    import numba

    sizes = list(args.sizes) + ([1_000_000] if args.million else [])
    results = []
    print(f"{'N':>9} {'thr':>3} {'sphere-steps/s':>15} {'cycles/s':>10} {'B/sphere':>9} {'contacts/sph':>12} "
          f"{'rebuilds':>8}")
    for threads in args.threads:
        if threads > numba.config.NUMBA_NUM_THREADS:
            print(f"skipping {threads} threads: numba sees {numba.config.NUMBA_NUM_THREADS} cores", file=sys.stderr)
            continue
        for n in sizes:
            r = run_one(n, threads, moving=args.moving)
            results.append(r)
            print(f"{r['n']:>9} {threads:>3} {r['sphere_steps_per_s']:>15.3e} {r['cycles_per_s']:>10.1f} "
                  f"{r['bytes_per_sphere']:>9.0f} {r['contacts_per_sphere']:>12.2f} {r['rebuilds_during_timing']:>8}")
            sys.stdout.flush()
    meta = {"machine": platform.machine(), "processor": platform.processor(), "python": platform.python_version(),
            "numba": numba.__version__, "threading_layer": numba.threading_layer(),
            "cores": numba.config.NUMBA_NUM_THREADS, "scene": "fcc periodic, r 0.5, spacing 0.999 d"}
    print(f"machine: {meta['machine']}, {meta['cores']} cores seen by numba, numba {meta['numba']} "
          f"({meta['threading_layer']} threading); best of three timings each")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"meta": meta, "results": results}, fh, indent=1)


if __name__ == "__main__":
    main()
