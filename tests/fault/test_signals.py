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
