"""One output folder holds one run (issue 9, point 1): a non-empty folder is refused
unless overwrite (or the deck continues, with RESTART, the run there); temporary
restart files never stay; the restart file has the mode of the other outputs; an
output folder that cannot be written is a DeckError naming the path."""

import os
import stat

import numpy as np
import pytest

from balldem import Model
from balldem.deck import outputs, run_deck
from balldem.errors import DeckError

from deck_texts import HEAD

GOOD = HEAD + "GO 20 4000 4000 1 4 15 18\n"


def files(folder):
    return {p.relative_to(folder).as_posix(): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_second_run_into_a_used_folder_refused(tmp_path):
    out = tmp_path / "R"
    run_deck(GOOD, out=out)
    before = files(out)
    with pytest.raises(DeckError, match=r"R: the output folder is not empty \(it holds contacts.csv, history.csv, "
                                        r"log.txt, restart.npz, .*--overwrite"):
        run_deck(HEAD + "CYCLE 5\n", out=out)
    assert files(out) == before  # nothing touched


def test_overwrite_replaces_the_earlier_run_and_leaves_no_stale_restart(tmp_path):
    out = tmp_path / "R"
    run_deck(GOOD.replace("GO 20", "PLOT 1 0\nDUMP 1 2\nRECORD 5\nGO 20"), out=out)
    (out / "notes.txt").write_text("mine")
    assert (out / "restart.npz").exists() and (out / "record.csv").exists()
    # the new run fails when it runs: none of the old run's files may remain beside it
    with pytest.raises(DeckError, match="FORM: disc centre"):
        run_deck(HEAD + "CYCLE 5\nFORM\n4 5 1 1.0 15 15\n", out=out, overwrite=True)
    names = sorted(p.name for p in out.iterdir())
    assert names == ["contacts.csv", "history.csv", "log.txt", "notes.txt", "summary.columns.json", "summary.csv"]
    assert (out / "notes.txt").read_text() == "mine"  # not a balldem output: kept
    assert len((out / "contacts.csv").read_text().splitlines()) == 2  # the new run's one CYCLE
    assert "ERROR: <deck>:28: FORM" in (out / "log.txt").read_text()


def test_restart_continues_its_own_folder_but_not_another(tmp_path):
    a, b = tmp_path / "A", tmp_path / "B"
    run_deck(GOOD, out=a)
    run_deck(GOOD, out=b)
    run_deck("RESTART\nCYCLE 5\n", out=a)  # its own restart file: appends
    assert "restarted from" in (a / "log.txt").read_text()
    assert (a / "log.txt").read_text().count("balldem ") == 2
    before = files(b)
    with pytest.raises(DeckError, match="B: the output folder is not empty"):
        run_deck(f"RESTART {a / 'restart.npz'}\nCYCLE 5\n", out=b)  # another run's file into B
    with pytest.raises(DeckError, match="B: the output folder is not empty"):
        run_deck("RESTART\nCYCLE 5\n", out=b, restart=a / "restart.npz")
    assert files(b) == before
    run_deck(f"RESTART {a / 'restart.npz'}\nCYCLE 5\n", out=tmp_path / "C")  # into a new folder: fine
    assert Model.load(tmp_path / "C" / "restart.npz").cycles == Model.load(a / "restart.npz").cycles + 5


def test_unreadable_restart_file_writes_nothing(tmp_path):
    (tmp_path / "empty.npz").write_bytes(b"")
    deck = tmp_path / "d.ball"
    deck.write_text("RESTART empty.npz\nCYCLE 5\n")
    with pytest.raises(DeckError, match=r"d.ball:1: RESTART: .*empty.npz"):
        run_deck(deck, out=tmp_path / "out")
    assert not (tmp_path / "out").exists()


def test_damaged_restart_file_after_stop_is_a_deck_error(tmp_path):
    # a RESTART after STOP reads its file when it runs: a damaged one stops the run there
    (tmp_path / "empty.npz").write_bytes(b"")
    deck = tmp_path / "d.ball"
    deck.write_text(HEAD + "CYCLE 5\nSTOP\nRESTART empty.npz\nCYCLE 5\n")
    out = tmp_path / "out"
    with pytest.raises(DeckError, match=r"d.ball:29: RESTART: .*empty.npz"):
        run_deck(deck, out=out)
    assert "ERROR: " in (out / "log.txt").read_text() and Model.load(out / "restart.npz").cycles == 5


def test_stale_temporary_files_are_removed_at_start(tmp_path):
    out = tmp_path / "R"
    out.mkdir()
    stale = out / ".restart.npz.k1ll3d.tmp"  # left by a run killed while writing
    stale.write_bytes(b"PK partial")
    run_deck(HEAD + "CYCLE 5\n", out=out)  # a folder holding only such a file counts as empty
    assert not stale.exists()
    stale.write_bytes(b"PK partial")
    run_deck("RESTART\nCYCLE 5\n", out=out)
    assert [p.name for p in out.iterdir() if p.name.endswith(".tmp")] == []


@pytest.mark.parametrize("exc", [KeyboardInterrupt, SystemExit])
def test_interrupt_inside_the_restart_write_leaves_no_temporary(tmp_path, monkeypatch, exc):
    out = tmp_path / "R"
    run_deck(HEAD + "CYCLE 5\n", out=out)
    before = (out / "restart.npz").read_bytes()

    def interrupted_savez(fh, **arrays):
        fh.write(b"PK\x03\x04 partial")
        raise exc

    monkeypatch.setattr(np, "savez", interrupted_savez)
    with pytest.raises(exc):
        run_deck("RESTART\nCYCLE 5\n", out=out)
    monkeypatch.undo()
    assert [p.name for p in out.iterdir() if p.name.startswith(".")] == []
    assert (out / "restart.npz").read_bytes() == before


def test_restart_file_has_the_mode_of_the_other_outputs(tmp_path):
    old = os.umask(0o027)
    try:
        run_deck(HEAD + "CYCLE 5\n", out=tmp_path / "a")
    finally:
        os.umask(old)
    mode = {p.name: stat.S_IMODE(p.stat().st_mode) for p in (tmp_path / "a").iterdir()}
    assert mode["restart.npz"] == mode["log.txt"] == mode["contacts.csv"] == 0o640
    run_deck(HEAD + "CYCLE 5\n", out=tmp_path / "b")
    mode = {p.name: stat.S_IMODE(p.stat().st_mode) for p in (tmp_path / "b").iterdir()}
    assert mode["restart.npz"] == mode["log.txt"] == 0o666 & ~old


def test_output_folder_that_cannot_be_used(tmp_path):
    (tmp_path / "file").write_text("x")
    with pytest.raises(DeckError, match="file/sub: cannot create the output folder: .*file is a file, not a folder"):
        run_deck(GOOD, out=tmp_path / "file" / "sub")
    with pytest.raises(DeckError, match="file: the output folder is a file, not a folder"):
        run_deck(GOOD, out=tmp_path / "file")
    for name in ("log.txt", "contacts.csv", "restart.npz"):
        out = tmp_path / name.replace(".", "_")
        (out / name).mkdir(parents=True)
        with pytest.raises(DeckError, match=f"{name}: is a folder; the run writes its {name} there"):
            run_deck(GOOD, out=out, overwrite=True)
        assert (out / name).is_dir() and len(list(out.iterdir())) == 1


def test_open_failures_after_the_check_name_the_path(tmp_path, monkeypatch):
    # the check is the first line of defence; opening the files is the second
    monkeypatch.setattr(outputs.RunFolder, "check", staticmethod(lambda *a, **k: None))
    out = tmp_path / "R"
    (out / "log.txt").mkdir(parents=True)
    with pytest.raises(DeckError, match=r"R/log.txt: Is a directory: the run cannot write its output folder"):
        run_deck(GOOD, out=out)


def test_write_failure_during_the_run_names_command_and_path(tmp_path):
    out = tmp_path / "R"
    out.mkdir()
    (out / "plots").write_text("not a folder")
    with pytest.raises(DeckError, match=r"<deck>:27: PLOT: .*plots"):
        run_deck(HEAD + "PLOT 1 0\n", out=out, overwrite=True)
    assert "ERROR: <deck>:27: PLOT" in (out / "log.txt").read_text()


def test_failed_restart_write_names_file_and_line(tmp_path, monkeypatch):
    def broken_savez(fh, **arrays):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(np, "savez", broken_savez)
    with pytest.raises(DeckError, match=r"^<deck>:28: STOP: cannot write the restart file .*No space left"):
        run_deck(HEAD + "CYCLE 5\nSTOP\n", out=tmp_path / "a")
    with pytest.raises(DeckError, match=r"^<deck>:27: STOP \(end of deck\): cannot write the restart file"):
        run_deck(HEAD + "CYCLE 5\n", out=tmp_path / "b")
