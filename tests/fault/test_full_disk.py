"""A full disk, simulated with RLIMIT_FSIZE in a subprocess (issue 9): the checkpoint
write fails with a clear error naming the file, the previous checkpoint is intact
and loads, and no temporary file is left — through the API (``Model.save``) and
through ``balldem run`` (the deck's STOP)."""

import errno
import resource
import subprocess
import sys

import pytest

from tests.fault.common import BOX, assert_loads, balldem, no_traceback, temporaries


def limited(limit):
    def preexec():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))
    return preexec


@pytest.fixture(scope="module")
def run_folder(tmp_path_factory):
    base = tmp_path_factory.mktemp("disk")
    deck = base / "box.ball"
    deck.write_text(BOX + "CYCLE\n200\n")
    p = balldem("run", deck, "--out", base / "run", "-q")
    _, err = p.communicate(timeout=120)
    assert p.returncode == 0, err
    return base / "run"


SAVE = """
import sys
from balldem import Model
m = Model.load(sys.argv[1])
m.cycle(10)
try:
    m.save(sys.argv[1])
except OSError as exc:
    print(f"{exc.errno} {exc}")
"""


def test_full_disk_during_save(run_folder, tmp_path):
    path = tmp_path / "restart.npz"
    path.write_bytes((run_folder / "restart.npz").read_bytes())
    before = path.read_bytes()
    p = subprocess.run([sys.executable, "-c", SAVE, str(path)], capture_output=True, text=True, timeout=120,
                       preexec_fn=limited(len(before) // 2))
    no_traceback(p.stderr)
    code, message = p.stdout.split(" ", 1)
    assert int(code) == errno.EFBIG and str(path) in message and "File too large" in message, p.stdout
    assert path.read_bytes() == before and not temporaries(tmp_path)
    assert_loads(path, min_cycles=200)
    print("\nfull disk: 1 case through Model.save: OSError naming the file, the previous checkpoint intact")


def test_full_disk_during_the_decks_stop(run_folder, tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    for f in run_folder.iterdir():
        (out / f.name).write_bytes(f.read_bytes())
    before = (out / "restart.npz").read_bytes()
    assert all(f.stat().st_size < len(before) // 2 for f in out.iterdir() if f.name != "restart.npz")
    deck = tmp_path / "more.ball"
    deck.write_text("RESTART\nCYCLE\n10\nSTOP\n")
    p = balldem("run", deck, "--out", out, "-q", preexec_fn=limited(len(before) // 2))
    _, err = p.communicate(timeout=120)
    no_traceback(err)
    assert p.returncode == 2, err
    assert "cannot write the restart file" in err and "File too large" in err and "previous restart file is kept" \
        in err, err
    assert (out / "restart.npz").read_bytes() == before and not temporaries(out)
    assert_loads(out / "restart.npz", min_cycles=200)
    print("\nfull disk: 1 case through balldem run: exit status 2 with a message, the previous restart intact")
