"""Shared pieces of the fault suite: a deck that runs as long as it is let, runs of
``balldem run`` in a subprocess, and the checks every fault case makes."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

from balldem import Model

#: discs bouncing in a box of four walls, no damping: neighbour rebuilds all the time
BOX = """\
START
40 40 2000 10 4
DISCS BOUNCING IN A BOX (FAULT SUITE)
RADIUS
0.5 1
DENSITY
1000.0 1
NORMALSTIFFNESS
1.0E6 1
SHEARSTIFFNESS
1.0E6 1
FRICTION
0.3 1
NORM 1.0E6 2
SHEA 1.0E6 2
DEFWALL
FLOR 20 1 0 20 20 0 0 0 2
DEFWALL
ROOF 20 39 0 20 20 0 0 0 2
DEFWALL
LEFT 1 20 90 20 20 0 0 0 2
DEFWALL
RIGH 39 20 90 20 20 0 0 0 2
AUTO
2 38 2 38 400 4000 42
YGRAVITY
-0.2
"""

FOREVER = "CYCLE\n100000000\n"


def balldem(*args, **kwargs):
    """A ``balldem`` command line as a subprocess (Popen), stdout and stderr piped."""
    return subprocess.Popen([sys.executable, "-m", "balldem", *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kwargs)


def wait_for_log(out: Path, text: str, proc, timeout=60.0):
    """Wait until the run's log.txt holds ``text`` (the run is inside that command)."""
    deadline = time.time() + timeout
    log = out / "log.txt"
    while time.time() < deadline:
        if log.exists() and text in log.read_text(errors="replace"):
            return
        if proc.poll() is not None:
            raise AssertionError(f"the run ended before {text!r}: {proc.communicate()[1][-2000:]}")
        time.sleep(0.02)
    raise AssertionError(f"no {text!r} in {log} after {timeout} s")


def temporaries(folder: Path):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def assert_loads(path: Path, min_cycles=0):
    """The checkpoint at ``path`` loads and continues; returns its cycle count."""
    m = Model.load(path)
    assert m.cycles >= min_cycles, (m.cycles, min_cycles)
    m.cycle(3, progress=False)
    return m.cycles - 3


def no_traceback(err: str):
    assert "Traceback" not in err and "SystemError" not in err, err[-3000:]


def nonroot_or_sys():
    return os.geteuid() != 0
