"""The whole deck is checked before anything runs or is written (issue 9, point 1):
value ranges, disc numbers, counts against NBALL/NWALL and memory, types, walls and
the stress-controlled boundary; a deck refused by the check would fail when run."""

import tempfile

import pytest
from hypothesis import HealthCheck, given, settings

from balldem.cli.main import main
from balldem.deck import check as check_module
from balldem.deck import run_deck
from balldem.deck.interpreter import Interpreter
from balldem.deck.outputs import RunFolder
from balldem.deck.parser import DeckSource, parse_text
from balldem.errors import DeckError

from deck_texts import BIAXIAL, HEAD
from test_deck_fuzz import value_mutated

# (tail after HEAD, the message): each fails on the line given, before the run starts
REFUSED = [
    ("RADIUS -1 1\n", "deck.ball:27: RADIUS: R must be positive, got -1.0"),
    ("GO 20 4000 4000 1 4 15 18\nRADIUS -1 1\n", "deck.ball:28: RADIUS: R must be positive, got -1.0"),
    ("DENSITY 0 1\n", "deck.ball:27: DENSITY: RHO must be positive, got 0.0"),
    ("FRACTION 1.5\n", "deck.ball:27: FRACTION: F must not exceed 1 (a fraction of the critical step), got 1.5"),
    ("DAMPING 0.5 0 0 1\n", "deck.ball:27: DAMPING: FMIN must be positive when damping is on"),
    ("DAMPING 0.5 0.5 2 1\n", "deck.ball:27: DAMPING: IM must be 0 or 1, got 2"),
    ("FORM 1 5 1 1.0\n", "deck.ball:27: FORM: NCOLS must be at least 2, got 1"),
    ("FORM 4 5 1 -1.0\n", "deck.ball:27: FORM: RAD must be positive, got -1.0"),
    ("FORM 4 5 1 1.0\nFORM 4 5 1 1.0\n", "deck.ball:28: FORM: 4 x 5 makes 18 discs, but the limit NBALL = 50 "
     "allows 14 more (36 exist)"),
    ("CREATE 25 2 1\n", "deck.ball:27: CREATE: disc centre (25.0, 2.0) is outside the working space"),
    ("CREATE 5 5 7\n", "deck.ball:27: CREATE: type 7 is not defined (defined types: 1, 2); a disc needs its radius"),
    ("CREATE 3 3 1\n" * 33, "deck.ball:59: CREATE: cannot create 1 more disc(s): the limit NBALL = 50 discs would "
     "be exceeded (50 exist)"),
    ("VERTICALLY CONSTRAINED DISCS\n2 1 19\n", "deck.ball:27: VERTICALLY: disc 19 does not exist; discs are "
     "numbered 1 to 18"),
    ("SPIN CONSTRAINED DISCS\n1 0\n", "deck.ball:27: SPIN: disc 0 does not exist; discs are numbered from 1"),
    ("AUTO 1 19 1 19 5 50 7\nHORI 2 1 24\n", "deck.ball:28: HORIZONTALLY: disc 24 does not exist; there are at "
     "most 23 discs"),
    ("GO 10 1 1 1 2 3 99\n", "deck.ball:27: GO: corner disc 99 does not exist"),
    ("HORI 0\nGO 10 1 1 1 4 15 18\n", "deck.ball:28: GO: there is no stress-controlled boundary to load"),
    ("DUMP 5 2\n", "deck.ball:27: DUMP: needs 1 <= N1 <= N2 <= 18 (the number of discs), got 5 2"),
    ("DUMP 1 19\n", "deck.ball:27: DUMP: needs 1 <= N1 <= N2 <= 18"),
    ("WINDOW 5 1 0 1\n", "deck.ball:27: WINDOW: needs XL < XU and YL < YU (or all zero), got 5.0 1.0 0.0 1.0"),
    ("AUTO 5 1 1 19 5 50 7\n", "deck.ball:27: AUTO: XU must be greater than the left edge of the box (5.0), got 1.0"),
    ("AUTO 1 19 1 19 5 50 7 4\n", "deck.ball:27: AUTO: type 4 is not defined (defined types: 1, 2)"),
    ("DEFWALL A 1 1 0 0 0 0 0 0 2\n", "deck.ball:27: DEFWALL: wall 'A' has zero length (H1 = 0.0, H2 = 0.0)"),
    ("DEFWALL\nA 1 1 0 1 1 0 0 0 2\n" * 2, "deck.ball:29: DEFWALL: a wall named 'A' already exists; use ALTWALL"),
    ("".join(f"DEFWALL\n{n} 1 1 0 1 1 0 0 0 2\n" for n in "ABCDE"),
     "deck.ball:35: DEFWALL: cannot define wall 'E': the limit NWALL = 4 walls is reached"),
    ("ALTWALL\nNONE 0 0 0 1\n", "deck.ball:27: ALTWALL: no wall named 'NONE'; walls defined: none"),
    ("RADIUS 1 5\nCREATE 2 2 5\nCYCLE 1\n", "deck.ball:29: CYCLE: type 5 (used by a disc) has no density, "
     "normal_stiffness, shear_stiffness defined; define them with DENSITY RHO 5, NORMALSTIFFNESS K 5, "
     "SHEARSTIFFNESS K 5"),
    ("DEFWALL A 1 1 0 1 1 0 0 0 3\nGO 5 1 1 1 4 15 18\n", "deck.ball:28: GO: type 3 is not defined (defined types: "
     "1, 2); a wall A needs its normal_stiffness, shear_stiffness"),
    ("PLATTEN 4000 1 4 15 18 7\n", "deck.ball:27: PLATTEN: type 7 is not defined (defined types: 1, 2); a platen "
     "needs its normal_stiffness, shear_stiffness"),
    ("DEFWALL\nA 1 1 0 1 1 0 0 0 2\nDEFWALL\nB 1 1 0 1 1 0 0 0 2\nDEFWALL\nC 1 1 0 1 1 0 0 0 2\n"
     "PLATTEN 4000 1 4 15 18 2\n", "deck.ball:33: PLATTEN: cannot define wall 'TOP': the limit NWALL = 4 walls"),
    ("HORI 0\nPLATTEN 4000 1 4 15 18 2\n", "deck.ball:28: PLATTEN: there are no horizontally constrained discs"),
    ("CYCLE 99999999999999999999\n", "deck.ball:27: CYCLE: N = '99999999999999999999' is out of range "
     "(integers must lie within ±9223372036854775807, a 64-bit integer)"),
    ("GO 9223372036854775808 4000 4000 1 4 15 18\n", "deck.ball:27: GO: NCYCLES = '9223372036854775808' is out "
     "of range"),
]


@pytest.mark.parametrize("tail,message", REFUSED)
def test_refused_before_the_folder_is_touched(tmp_path, capsys, tail, message):
    deck = tmp_path / "deck.ball"
    deck.write_text(HEAD + tail)
    out = tmp_path / "out"
    assert main(["run", str(deck), "--out", str(out), "-q"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert message in err, err
    assert not out.exists()  # nothing was written


def test_a_deck_refused_late_keeps_the_earlier_run(tmp_path):
    # the case: a good run into R, then a deck with a negative radius into R
    out = tmp_path / "R"
    run_deck(HEAD + "GO 20 4000 4000 1 4 15 18\n", out=out)
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    with pytest.raises(DeckError, match="R must be positive"):
        run_deck(HEAD + "GO 20 4000 4000 1 4 15 18\nRADIUS -1 1\n", out=out, overwrite=True)
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_after_restart_only_the_values_are_checked(tmp_path):
    # the state comes from the file: disc 60 may exist, ALTWALL X may name a wall there
    deck = parse_text("RESTART\nHORI 2 1 60\nALTWALL X 0 0 0 1\nCYCLE 5\n", "t.ball")
    assert [s.name for s in deck.statements] == ["RESTART", "HORIZONTALLY", "ALTWALL", "CYCLE"]
    with pytest.raises(DeckError, match="t.ball:2: HORIZONTALLY: disc 0 does not exist"):
        parse_text("RESTART\nHORI 2 0 60\n", "t.ball")
    with pytest.raises(DeckError, match="t.ball:2: RADIUS: R must be positive"):
        parse_text("RESTART\nRADIUS -1 1\n", "t.ball")
    # a RESTART after STOP reloads the state just written, which the check still knows
    with pytest.raises(DeckError, match="t.ball:29: HORIZONTALLY: disc 19 does not exist"):
        parse_text(HEAD + "STOP\nRESTART\nHORI 2 1 19\n", "t.ball")


def test_counts_beyond_memory_refused(tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(check_module, "available_memory", lambda: 9_800)  # room for 32 discs
    text = "START\n1e6 1e6 10 9223372036854775807 4\nhuge\n"
    with pytest.raises(DeckError, match=r"<deck>:4: FORM: 10 x 10 makes 95 discs; 95 discs in all would need "
                                        r"about 28.5 kB of memory \(300 bytes per disc\), more than the 9.8 kB"):
        run_deck(text + "FORM 10 10 1 1.0\n", out=tmp_path / "a")
    with pytest.raises(DeckError, match="<deck>:6: CREATE: 33 discs in all would need"):
        run_deck(text + "RADIUS 1 1\nFORM 4 9 1 1.0\nCREATE 1 1 1\n", out=tmp_path / "b")
    with pytest.raises(DeckError, match="<deck>:5: AUTO: AUTO may place up to 100 discs; 100 discs in all"):
        run_deck(text + "RADIUS 1 1\nAUTO 0 100 0 100 100 1000 7\n", out=tmp_path / "c")
    assert not any((tmp_path / x).exists() for x in "abc")


def test_form_beyond_memory_after_restart_is_an_error_in_the_log(tmp_path, monkeypatch):
    # after RESTART the check cannot know how many discs there are: FORM checks when it runs
    out = tmp_path / "R"
    run_deck(HEAD + "CYCLE 2\n", out=out)
    monkeypatch.setattr(check_module, "available_memory", lambda: 18 * 300 + 100)
    import balldem.deck.interpreter as interp_module

    monkeypatch.setattr(interp_module, "memory_refusal", check_module.memory_refusal)
    with pytest.raises(DeckError, match=r"<deck>:2: FORM: 2 x 1 makes 2 discs; 20 discs in all would need"):
        run_deck("RESTART\nFORM 2 1 1 0.5 1 1\n", out=out)
    assert "ERROR: <deck>:2: FORM: 2 x 1 makes 2 discs" in (out / "log.txt").read_text()


def test_memory_error_is_a_deck_error_in_the_log(tmp_path, monkeypatch):
    from balldem import Model

    def no_memory(self, *args, **kwargs):
        raise MemoryError

    monkeypatch.setattr(Model, "form_packing", no_memory)
    out = tmp_path / "R"
    with pytest.raises(DeckError, match=r"<deck>:19: FORM: out of memory"):
        run_deck(HEAD, out=out)
    assert "ERROR: <deck>:19: FORM: out of memory" in (out / "log.txt").read_text()


def test_platten_without_horizontal_discs_refused_when_run(tmp_path):
    # after a RESTART the check does not know the lists: PLATTEN refuses when it runs
    out = tmp_path / "R"
    run_deck(HEAD.split("HORIZONTALLY")[0] + "CYCLE 2\n", out=out)
    with pytest.raises(DeckError, match=r"<deck>:2: PLATTEN: there are no horizontally constrained discs to keep "
                                        r"the cell stress CONSTS on"):
        run_deck("RESTART\nPLATTEN 4000 1 4 15 18 2\n", out=out)
    assert "walls" not in (out / "log.txt").read_text().split("PLATTEN")[-1]


def test_examples_and_test_decks_pass_the_check():
    for text in (HEAD, BIAXIAL, HEAD + "AUTO 1 19 1 19 5 50 7\nPLATTEN 4000 1 4 15 18\nCYCLE 5\n"):
        DeckSource(text=text).check()


RUN = settings(max_examples=100, deadline=None, derandomize=True, database=None,
               suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])


def run_unchecked(text):
    """Run a deck statement by statement with no check beforehand."""
    with tempfile.TemporaryDirectory() as out:
        folder = RunFolder(out)
        interp = Interpreter(folder)
        try:
            interp.run(DeckSource(text=text))
        finally:
            folder.close()


@RUN
@given(value_mutated())
def test_what_the_check_refuses_fails_when_run(text):
    """No false alarms: a deck that the check refuses also fails when it is run unchecked."""
    try:
        DeckSource(text=text).check()
    except DeckError:
        pass
    else:
        return
    try:
        parse_text(text, check=False)
    except DeckError:
        return  # a syntax error: nothing to run
    with pytest.raises(DeckError):
        run_unchecked(text)
