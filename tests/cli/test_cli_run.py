"""`balldem run` and `balldem theory strength` on bad input (issue 9): every message is
`file:line: COMMAND: what was given, what was expected`, exit status 2, no traceback."""

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from balldem.cli.main import main
from balldem.deck import lexer

DECK = """\
START
20 20 100 50 4
CLI TEST
RADIUS 1.0 1
DENSITY 1000.0 1
NORMALSTIFFNESS 1.5E6 1
SHEARSTIFFNESS 1.5E6 1
FRICTION 0.3 1
DAMPING 0.5 0.5 0 1
FORM 4 5 1 1.0
"""


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    assert "Traceback" not in err
    return rc, out, err


def test_missing_deck_or_folder_said_so(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    rc, _, err = run(capsys, "run", "mydeck", "-q")
    assert rc == 2 and "balldem: error: mydeck: no such deck file" in err
    (tmp_path / "decks").mkdir()
    rc, _, err = run(capsys, "run", "decks", "-q")
    assert rc == 2 and "decks: is a folder, not a deck file" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["decks"]  # no run folder made


def test_bad_arguments_refused_before_the_folder(tmp_path, capsys):
    deck = tmp_path / "d.ball"
    deck.write_text(DECK + "CYCLE 5\n")
    rc, _, err = run(capsys, "run", str(deck), "-q", "--out", str(tmp_path / "o"), "--threads", "0")
    assert rc == 2 and "threads (--threads) must be a positive integer, got 0" in err
    assert not (tmp_path / "o").exists()
    rc, _, err = run(capsys, "run", "bad\0name", "-q", "--out", str(tmp_path / "o"))
    assert rc == 2 and "not a file name" in err


def test_byte_order_mark_accepted(tmp_path, capsys):
    deck = tmp_path / "bom.ball"
    deck.write_bytes(b"\xef\xbb\xbf" + (DECK + "CYCLE 5\n").encode())
    rc, out, _ = run(capsys, "run", str(deck), "--out", str(tmp_path / "o"))
    assert rc == 0 and "bom.ball:1  START" in out


def test_restart_file_on_the_next_line_as_the_reference_shows(tmp_path, capsys):
    first = tmp_path / "first.ball"
    first.write_text(DECK + "CYCLE 5\n")
    assert run(capsys, "run", str(first), "--out", str(tmp_path / "a"), "-q")[0] == 0
    again = tmp_path / "again.ball"
    again.write_text("RESTART\na/restart.npz\nCYCLE 5\n")
    rc, out, _ = run(capsys, "run", str(again), "--out", str(tmp_path / "b"))
    assert rc == 0
    assert "RESTART a/restart.npz" in out and "restarted from" in out and "cycle 10" in out
    doc = (lexer.__file__.rsplit("src", 1)[0] + "docs/deck/commands.md")
    with open(doc, encoding="utf-8") as fh:
        assert "RESTART\n[FILE]\n" in fh.read()


def test_empty_deck_names_a_line(tmp_path, capsys):
    deck = tmp_path / "empty.ball"
    deck.write_text("* only a comment\n\n")
    rc, _, err = run(capsys, "run", str(deck), "-q", "--out", str(tmp_path / "o"))
    assert rc == 2 and "empty.ball:2: the deck is empty (no command in its 2 lines)" in err
    deck.write_text("")
    assert "empty.ball:1: the deck is empty" in run(capsys, "run", str(deck), "-q")[2]


def test_missing_value_before_a_misspelled_command(tmp_path, capsys):
    deck = tmp_path / "d.ball"
    deck.write_text(DECK + "FORM\n4 5 1\nCYCEL 10\n")
    rc, _, err = run(capsys, "run", str(deck), "-q", "--out", str(tmp_path / "o"))
    assert rc == 2
    assert ("d.ball:11: FORM: expects NCOLS NROWS ITYPE RAD [X0 Y0], got 3 values (line 13 begins with the "
            "word 'CYCEL', not a number)") in err


@pytest.mark.parametrize("tail,message", [
    ("CREATE\n1 2\n", "d.ball:11: CREATE: expects X Y ITYPE, got 2 values"),
    ("CYCLE\n" + "9" * 5000 + "\n", "d.ball:12: CYCLE: N = '9999999999999999999999999999999999999999'... "
     "(5,000 characters) is out of range"),
    ("RADIUS\n" + "x" * 5000 + " 1\n", "d.ball:12: RADIUS: R must be a real number, got "
     "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx'... (5,000 characters)"),
    ("Q" * 5000 + "\n", "d.ball:11: unknown command 'QQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQQ'... (5,000 characters)"),
    ("GO 99999999999999999999 1 1 1 2 3 4\n", "d.ball:11: GO: NCYCLES = '99999999999999999999' is out of range"),
])
def test_messages_name_command_and_cap_values(tmp_path, capsys, tail, message):
    deck = tmp_path / "d.ball"
    deck.write_text(DECK + tail)
    rc, _, err = run(capsys, "run", str(deck), "-q", "--out", str(tmp_path / "o"))
    assert rc == 2 and message in err, err
    assert len(err) < 400


def test_long_line_refused_in_bounded_memory(tmp_path, capsys):
    deck = tmp_path / "d.ball"
    with open(deck, "w") as fh:
        fh.write(DECK)
        fh.write("X" * (3 * lexer.MAX_LINE) + "\n")
    rc, _, err = run(capsys, "run", str(deck), "-q", "--out", str(tmp_path / "o"))
    assert rc == 2 and f"d.ball:11: the line is longer than {lexer.MAX_LINE:,} characters" in err
    assert not (tmp_path / "o").exists()


def test_overwrite_option(tmp_path, capsys):
    deck = tmp_path / "d.ball"
    deck.write_text(DECK + "CYCLE 5\n")
    out = str(tmp_path / "o")
    assert run(capsys, "run", str(deck), "-q", "--out", out)[0] == 0
    rc, _, err = run(capsys, "run", str(deck), "-q", "--out", out)
    assert rc == 2 and "the output folder is not empty" in err and "--overwrite" in err
    assert run(capsys, "run", str(deck), "-q", "--out", out, "--overwrite")[0] == 0


@pytest.mark.skipif(os.geteuid() != 0 or shutil.which("setpriv") is None,
                    reason="needs root and setpriv to run as another user")
def test_unwritable_output_folder_as_another_user():
    """Permission denied for real: run as nobody in a folder only root may write."""
    base = Path(tempfile.mkdtemp(prefix="balldem-perm-"))  # not under pytest's private (0700) folder
    try:
        os.chmod(base, 0o755)
        deck = base / "d.ball"
        deck.write_text(DECK + "CYCLE 5\n")
        secret = base / "secret.ball"
        secret.write_text(DECK)
        os.chmod(secret, 0o600)
        locked = base / "locked"
        locked.mkdir(mode=0o555)
        os.chmod(locked, 0o555)
        cases = ((deck, locked / "run", f"{locked / 'run'}: cannot create the output folder: {locked} is not "
                                        "writable (permission denied)"),
                 (deck, locked, f"{locked}: the output folder is not writable (permission denied)"),
                 (secret, base / "o", f"{secret}: cannot read the deck (Permission denied)"))
        for source, out, message in cases:
            proc = subprocess.run(["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups", sys.executable,
                                   "-m", "balldem", "run", str(source), "--out", str(out), "-q"],
                                  capture_output=True, text=True, timeout=120, env={**os.environ, "HOME": "/tmp"})
            if "balldem: error" not in proc.stderr:
                pytest.skip(f"nobody cannot run balldem here: {proc.stderr[-300:]}")
            assert proc.returncode == 2, proc.stderr
            assert message in proc.stderr and "Traceback" not in proc.stderr
        assert list(locked.iterdir()) == [] and not (base / "o").exists()
    finally:
        shutil.rmtree(base)
