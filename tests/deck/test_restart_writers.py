"""The deck's writers (HISTORY, RECORD) resume from a restart file as they were
(issue 11 point 11): a run stopped and restarted writes the same rows as one that
never stopped."""

from balldem.deck import run_deck
from deck_texts import BIAXIAL

OUTPUTS = "RETURN\nHISTORY REPEAT\n25\nRECORD 10\n"


def rows(path):
    return path.read_text().splitlines()


def test_record_and_history_resume_after_restart(tmp_path):
    text = BIAXIAL.replace("RETURN\n", OUTPUTS) if "RETURN\n" in BIAXIAL else BIAXIAL + OUTPUTS
    whole = tmp_path / "whole"
    run_deck(text + "CYCLE 120\nSTOP\n", out=whole, threads=1, progress=False)
    split = tmp_path / "split"
    run_deck(text + "CYCLE 50\nSTOP\n", out=split, threads=1, progress=False)
    run_deck("RESTART\nCYCLE 70\nSTOP\n", out=split, restart=split / "restart.npz", threads=1, progress=False)
    for name in ("record.csv", "history.csv"):
        a, b = rows(whole / name), rows(split / name)
        assert len(a) > 5 and a == b, name
