"""The sphere engine against LAMMPS on the same scene, in the same run (issue 13, point 6).

Usage::

    .venv/bin/python benchmarks/bench_spheres_lammps.py [--sizes 10000 100000] [--repeats 3]
        [--steps 200] [--lmp PATH] [--json FILE]

The scene is that of ``benchmarks/bench_spheres.py`` (its ``build``):

- an FCC lattice of radius-0.5 spheres, nearest-neighbour spacing 0.999 diameters, so every
  sphere has 12 slightly overlapping neighbours;
- kn = ks = 1.5·10⁶, μ = 0.3, density 1, small random velocities, a periodic box.

balldem runs it on one thread. LAMMPS (``lmp``, Debian package ``lammps``) runs the same
positions, velocities, stiffnesses, friction and time step on one process, with this set-up:

- ``pair_style gran/hooke/history`` with Kn = Kt = 1.5·10⁶ (force/length) and no dashpots;
- ``fix nve/sphere``, ``neighbor`` skin 0.125 (balldem's default, a quarter of the radius),
  checked every step.

Each code is timed ``--repeats`` times, alternately. The figure is the best run in sphere-steps
per second: LAMMPS's own "Loop time", and for balldem the cycles over the wall time of
``Model.cycle``, both after a warm-up.

The damping differs: balldem has the benchmark's Rayleigh damping and LAMMPS none. Damping
costs a few multiplications per sphere, next to about 6 contacts per sphere in the half list.
LAMMPS is never a dependency of balldem nor part of ``make test``; without the binary this
script says how to install it and exits with status 2.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_spheres import RADIUS, build  # noqa: E402

LOOP = re.compile(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def lammps_input(m, steps, data_name):
    """The LAMMPS input of the scene of model ``m`` (its time step, box, materials)."""
    dt = m.timestep
    dt = float(dt)
    return f"""# balldem bench_spheres scene (benchmarks/bench_spheres_lammps.py)
units lj
atom_style sphere
boundary p p p
comm_modify vel yes
read_data {data_name}
pair_style gran/hooke/history 1.5e6 1.5e6 0.0 0.0 0.3 0
pair_coeff * *
neighbor {0.25 * RADIUS} bin
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere
timestep {dt!r}
thermo {steps}
run 20
run {steps}
"""


def lammps_data(m):
    """A data file with the model's spheres: positions, diameters, densities, velocities."""
    s = m.spheres
    lo = np.zeros(3)
    hi = np.array(m.box if hasattr(m, "box") else (m.lx, m.ly, m.lz), float)
    lines = ["balldem spheres", "", f"{s.size} atoms", "1 atom types", ""]
    for k, ax in enumerate("xyz"):
        lines.append(f"{float(lo[k])!r} {float(hi[k])!r} {ax}lo {ax}hi")
    lines += ["", "Atoms # sphere", ""]
    for k in range(s.size):
        lines.append(f"{k + 1} 1 {2 * float(s['radius'][k])!r} 1.0 {float(s['x'][k])!r} {float(s['y'][k])!r} "
                     f"{float(s['z'][k])!r}")
    lines += ["", "Velocities", ""]
    for k in range(s.size):
        lines.append(f"{k + 1} {float(s['vx'][k])!r} {float(s['vy'][k])!r} {float(s['vz'][k])!r} 0 0 0")
    return "\n".join(lines) + "\n"


def time_lammps(lmp, m, steps, folder):
    data = os.path.join(folder, "scene.data")
    with open(data, "w") as fh:
        fh.write(lammps_data(m))
    inp = os.path.join(folder, "in.bench")
    with open(inp, "w") as fh:
        fh.write(lammps_input(m, steps, "scene.data"))
    env = dict(os.environ, OMP_NUM_THREADS="1")
    out = subprocess.run([lmp, "-in", "in.bench", "-log", "log.lammps", "-screen", "none"], cwd=folder,
                         capture_output=True, text=True, env=env)
    log = open(os.path.join(folder, "log.lammps")).read() if os.path.exists(os.path.join(folder, "log.lammps")) \
        else out.stdout + out.stderr
    loops = LOOP.findall(log)
    if out.returncode != 0 or len(loops) < 2:
        raise RuntimeError(f"LAMMPS failed (status {out.returncode}):\n{log[-2000:]}")
    seconds, procs, nsteps, atoms = loops[-1]
    return int(nsteps) * int(atoms) / float(seconds)


def time_balldem(m, steps):
    t0 = time.perf_counter()
    m.cycle(steps)
    return steps * m.n / (time.perf_counter() - t0)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[100_000])
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--steps", type=int, default=200)
    p.add_argument("--lmp", default=shutil.which("lmp") or "lmp")
    p.add_argument("--json")
    args = p.parse_args(argv)
    if not shutil.which(args.lmp):
        print(f"bench_spheres_lammps: no LAMMPS binary {args.lmp!r}; install it with `apt-get install lammps`",
              file=sys.stderr)
        return 2
    if any(n < 100 for n in args.sizes) or args.repeats < 1 or args.steps < 1:
        print("bench_spheres_lammps: sizes ≥ 100, repeats ≥ 1, steps ≥ 1", file=sys.stderr)
        return 2
    rows = []
    print(f"{'N':>9} {'balldem':>12} {'LAMMPS':>12} {'ratio':>6}   (sphere-steps/s, one thread each, best of "
          f"{args.repeats})")
    for n in args.sizes:
        m = build(n, 1)
        with tempfile.TemporaryDirectory() as folder:
            scene = build(n, 1)  # the state LAMMPS starts from (the model m runs on)
            m.cycle(5)
            best_b = best_l = 0.0
            for _ in range(args.repeats):
                best_b = max(best_b, time_balldem(m, args.steps))
                best_l = max(best_l, time_lammps(args.lmp, scene, args.steps, folder))
        rows.append({"n": int(m.n), "balldem": best_b, "lammps": best_l, "ratio": best_b / best_l})
        print(f"{m.n:>9} {best_b:>12.3e} {best_l:>12.3e} {best_b / best_l:>6.2f}", flush=True)
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores; LAMMPS {args.lmp}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump({"machine": platform.platform(), "rows": rows}, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
