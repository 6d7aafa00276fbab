"""Output folders that cannot be written (issue 9): a clear error naming the path, no
traceback, nothing half-written — through the API (``Model.save``) and through
``balldem run``.  A folder without write permission is a chmod-ed folder, or, when
the tests run as root (whom permissions do not stop), /sys/kernel."""

import os
import tempfile
from pathlib import Path

import pytest

from balldem import Model
from tests.fault.common import BOX, balldem, no_traceback, temporaries


def small_model():
    m = Model(10, 10)
    m.set_type(1, radius=0.5, density=1.0, normal_stiffness=1e5, shear_stiffness=1e5)
    m.form_packing(4, 3, 1, x0=2.0, y0=2.0)
    m.cycle(5)
    return m


@pytest.fixture
def readonly_folder(tmp_path):
    if os.geteuid() != 0:
        d = tmp_path / "readonly"
        d.mkdir()
        d.chmod(0o555)
        yield d
        d.chmod(0o755)
        return
    d = Path("/sys/kernel")
    try:
        fd, name = tempfile.mkstemp(dir=d)
    except OSError:
        yield d
        return
    os.close(fd)
    os.unlink(name)
    pytest.skip("running as root and /sys/kernel is writable here: no folder to refuse writes")


def test_save_into_a_folder_without_write_permission(readonly_folder):
    path = readonly_folder / "restart.npz"
    with pytest.raises(PermissionError, match=str(path)):
        small_model().save(path)
    assert not path.exists()


def test_save_over_a_folder(tmp_path):
    path = tmp_path / "restart.npz"
    path.mkdir()
    (path / "keep").write_text("x")
    with pytest.raises(IsADirectoryError, match=str(path)):
        small_model().save(path)
    assert (path / "keep").read_text() == "x" and not temporaries(tmp_path)


def test_save_below_a_file(tmp_path):
    (tmp_path / "afile").write_text("x")
    with pytest.raises(OSError, match="afile"):
        small_model().save(tmp_path / "afile" / "restart.npz")
    assert (tmp_path / "afile").read_text() == "x"


def run(deck_text, out, tmp_path):
    deck = tmp_path / "d.ball"
    deck.write_text(deck_text)
    p = balldem("run", deck, "--out", out, "-q")
    _, err = p.communicate(timeout=120)
    return p.returncode, err


def test_balldem_run_into_folders_that_cannot_be_written(readonly_folder, tmp_path):
    cases = 0
    # an output folder inside a folder without write permission
    code, err = run(BOX + "CYCLE\n5\n", readonly_folder / "run", tmp_path)
    no_traceback(err)
    assert code == 2 and str(readonly_folder / "run") in err, err
    cases += 1
    # an output folder that is a file
    (tmp_path / "plainfile").write_text("x")
    code, err = run(BOX + "CYCLE\n5\n", tmp_path / "plainfile", tmp_path)
    no_traceback(err)
    assert code == 2 and "plainfile" in err, err
    assert (tmp_path / "plainfile").read_text() == "x"
    cases += 1
    print(f"\nunwritable output folders: {cases} balldem run cases, each exit status 2 naming the path")


def test_balldem_run_whose_restart_file_is_a_folder(tmp_path):
    """The run's outputs are written, then STOP cannot replace restart.npz (a folder
    there): exit status 2 with the message, no traceback, no temporary file."""
    out = tmp_path / "run"
    code, err = run(BOX + "CYCLE\n5\n", out, tmp_path)
    assert code == 0, err
    (out / "restart.npz").unlink()
    (out / "restart.npz").mkdir()
    code, err = run(BOX + "CYCLE\n5\nSTOP\n", out, tmp_path)  # refused (a used folder) or STOP fails
    no_traceback(err)
    assert code == 2, err
    assert not temporaries(out)
    assert (out / "restart.npz").is_dir()
