"""``kill -9`` while checkpoints are being written (issue 9): the checkpoint on disk
always loads — the last one written completely, never a torn one — whatever the
moment of the kill.  The temporary file of the write that was killed stays (nothing
can run after SIGKILL); it is counted, and it does not disturb a later load or save."""

import random
import signal
import subprocess
import sys
import time

import pytest

from tests.fault.common import assert_loads

#: kills in the default suite; the slow test makes SLOW_CASES
CASES = 5
SLOW_CASES = 30

WRITER = """
import sys
from balldem import Model
m = Model(400.0, 400.0, threads=1)
m.set_type(1, radius=1.0, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
m.form_packing(150, 120, 1, x0=2.0, y0=2.0)  # 17 940 discs: a checkpoint of a few MB
path = sys.argv[1]
while True:
    m.cycle(1)
    m.save(path)
    print(m.cycles, flush=True)
"""


def kill_during_writes(tmp_path, rng):
    path = tmp_path / "restart.npz"
    p = subprocess.Popen([sys.executable, "-c", WRITER, str(path)], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    try:
        first = p.stdout.readline()  # the first checkpoint is complete
        assert first.strip(), p.stderr.read()
        time.sleep(rng.uniform(0.0, 0.5))
        p.send_signal(signal.SIGKILL)
        rest, _ = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
    written = [int(first)] + [int(x) for x in rest.split()]
    cycles = assert_loads(path, min_cycles=written[-1])
    assert cycles in (written[-1], written[-1] + 1)  # the last reported, or one written but not yet reported
    return len(list(tmp_path.glob(".restart.npz.*.tmp"))), len(written)


def run_kills(tmp_path, n, seed):
    rng = random.Random(seed)
    orphans = saves = 0
    for k in range(n):
        case = tmp_path / f"kill{k}"
        case.mkdir()
        o, s = kill_during_writes(case, rng)
        orphans += o
        saves += s
    print(f"\nkill -9 during checkpoint writes: {n} kills after {saves} saves; the checkpoint loaded every time; "
          f"{orphans} killed writes left their temporary file")
    return orphans


def test_kill_9_during_checkpoint_writes(tmp_path):
    run_kills(tmp_path, CASES, seed=5)


@pytest.mark.slow
def test_many_kills_during_checkpoint_writes(tmp_path):
    run_kills(tmp_path, SLOW_CASES, seed=55)
