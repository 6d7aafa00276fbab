"""Signals at random moments during ``balldem run`` (issue 9): SIGINT, SIGTERM, two
SIGINTs within 20 ms, SIGTERM then SIGINT.  Every case: no traceback, the exit
status of the signal, no temporary file left, and a restart file that loads and
continues — the new one after a graceful stop, the previous one after a stop at once.

Two SIGINTs within ~20 ms gave a SystemError traceback (2 of 6 tries, and here 1 in 8):
the second Ctrl-C's handler raised KeyboardInterrupt, which surfaces as a SystemError
when it lands inside numba's call back into Python during a neighbour rebuild; the
handler now ends the process itself (``balldem.atomic.abort_process``)."""

import random
import shutil
import signal
import subprocess
import sys
import time

import pytest

from tests.fault.common import BOX, FOREVER, assert_loads, balldem, no_traceback, temporaries, wait_for_log

INT, TERM = signal.SIGINT, signal.SIGTERM
#: the default suite's cases (signals, in order); the slow test runs SLOW_CASES random ones
CASES = [(INT,), (TERM,), (INT, INT), (INT, INT), (INT, INT), (TERM, INT)]
SLOW_CASES = 40
FIRST_CYCLES = 300


@pytest.fixture(scope="module")
def first_run(tmp_path_factory):
    """A run folder whose restart file is at cycle 300."""
    base = tmp_path_factory.mktemp("first")
    deck = base / "box.ball"
    deck.write_text(BOX + f"CYCLE\n{FIRST_CYCLES}\n")
    p = balldem("run", deck, "--out", base / "run", "-q")
    _, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    return base / "run"


def one_case(first_run, tmp, signals, rng):
    out = tmp / "run"
    shutil.copytree(first_run, out)
    deck = tmp / "more.ball"
    deck.write_text("RESTART\n" + FOREVER)
    p = balldem("run", deck, "--out", out, "-q")
    try:
        wait_for_log(out, "CYCLE 100000000", p)
        time.sleep(rng.uniform(0.0, 0.6))  # somewhere in the cycling, the rebuilds, the checks
        for k, sig in enumerate(signals):
            if k:
                time.sleep(rng.uniform(0.0, 0.02))
            p.send_signal(sig)
        _, err = p.communicate(timeout=90)
    finally:
        if p.poll() is None:
            p.kill()
    no_traceback(err)
    if signals == (INT,):
        assert p.returncode == 130, err
    elif signals == (TERM,):
        assert p.returncode == 143, err
    else:  # stopped at once (killed by SIGINT), or the first stop finished before the second signal
        assert p.returncode in (-INT, 130, 143), (p.returncode, err)
    assert not temporaries(out), temporaries(out)
    cycles = assert_loads(out / "restart.npz", min_cycles=FIRST_CYCLES)
    return "at once" if p.returncode == -INT else "graceful", cycles


def run_cases(first_run, tmp_path, cases, seed):
    rng = random.Random(seed)
    outcomes = {"graceful": 0, "at once": 0}
    for k, signals in enumerate(cases):
        kind, _ = one_case(first_run, tmp_path / f"case{k}", signals, rng)
        outcomes[kind] += 1
    print(f"\nsignal faults: {len(cases)} cases (seed {seed}): {outcomes['graceful']} graceful stops with a new "
          f"restart file, {outcomes['at once']} stops at once keeping the previous one; no traceback")
    return outcomes


def test_signals_at_random_moments(first_run, tmp_path):
    outcomes = run_cases(first_run, tmp_path, CASES, seed=9)
    assert sum(outcomes.values()) == len(CASES)


@pytest.mark.slow
def test_many_signals_at_random_moments(first_run, tmp_path):
    rng = random.Random(19)
    cases = [rng.choice([(INT,), (TERM,), (INT, INT), (INT, INT), (TERM, INT), (INT, INT, INT)])
             for _ in range(SLOW_CASES)]
    outcomes = run_cases(first_run, tmp_path, cases, seed=91)
    assert sum(outcomes.values()) == SLOW_CASES


#: two SIGINTs that land exactly where the SystemError came from: SIGALRM goes off while
#: the first neighbour build of a 9950-disc packing runs in compiled code, and its
#: handler, run by numba's call back into Python at the end of that build, sends them
IN_REBUILD = """
import os, signal, sys
import balldem.model.contacts as contacts
from balldem import Model
from balldem.deck import run_deck

warm = Model(10, 10)  # the compiled kernels loaded (from numba's cache) beforehand
warm.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
warm.form_packing(3, 2, 1)
warm.cycle(2)
real, armed = contacts.build_disc_pairs, [True]

def alarm(signum, frame):
    os.kill(os.getpid(), signal.SIGINT)
    os.kill(os.getpid(), signal.SIGINT)

def build(*args):
    if armed[0]:
        armed[0] = False
        signal.setitimer(signal.ITIMER_REAL, 0.0005)
    return real(*args)

signal.signal(signal.SIGALRM, alarm)
contacts.build_disc_pairs = build
run_deck("START\\n220 220 4 20000 0\\nBIG\\nRADIUS 1.0 1\\nDENSITY 1000 1\\nNORM 1e6 1\\nSHEA 1e6 1\\n"
         "FORM\\n100 100 1 1.0\\nCYCLE\\n1000000\\n", out=sys.argv[1], progress=False)
"""


def test_two_sigints_inside_a_neighbour_rebuild(tmp_path):
    """Deterministic: before the fix this gave the SystemError traceback every time
    (4 of 4 tries); now the run stops at once, killed by SIGINT, with its message."""
    out = tmp_path / "run"
    p = subprocess.run([sys.executable, "-c", IN_REBUILD, str(out)], capture_output=True, text=True, timeout=120)
    no_traceback(p.stderr)
    assert p.returncode == -INT, (p.returncode, p.stderr[-2000:])
    assert "stopped at once" in p.stderr and not temporaries(out)
