"""The deck parser: tokens, Fortran numbers, command words, parameter lines, errors."""

import pytest

from balldem.deck.commands import COMMANDS, lookup
from balldem.deck.lexer import parse_int, parse_real, tokenize
from balldem.deck.parser import parse_text
from balldem.errors import DeckError


def parse(body, head="START\n10 10 4 100 2\nheading\n", check=False):
    """The statements of a deck: syntax only (the checks of what the deck set up are
    tested in test_deck_check.py)."""
    return parse_text(head + body, "t.ball", check=check).statements


def err(body, head="START\n10 10 4 100 2\nheading\n", check=False):
    with pytest.raises(DeckError) as e:
        parse(body, head, check)
    return str(e.value)


def test_tokens_blanks_and_commas():
    assert tokenize("  1.0, 2 ,,3\t4 ") == ["1.0", "2", "3", "4"]


@pytest.mark.parametrize("text,value", [("1.5", 1.5), ("1.5E6", 1.5e6), ("1.5D6", 1.5e6), ("1.5d-3", 1.5e-3),
                                        (".5", 0.5), ("5.", 5.0), ("-2", -2.0), ("+3E+2", 300.0), ("7", 7.0)])
def test_fortran_reals(text, value):
    assert parse_real(text) == value


@pytest.mark.parametrize("text", ["1.5.2", "E6", "1.5F6", "abc", "", "1e", "0x10", "nan", "inf"])
def test_not_reals(text):
    with pytest.raises(ValueError):
        parse_real(text)


def test_fortran_integers():
    assert parse_int("12") == 12 and parse_int("-3") == -3 and parse_int("+4") == 4
    for bad in ("4.0", "1E3", "x"):
        with pytest.raises(ValueError):
            parse_int(bad)
    assert parse_int("9223372036854775807") == 2 ** 63 - 1 and parse_int("-9223372036854775808") == -2 ** 63
    assert parse_int("000000000000000000000000042") == 42
    for big in ("9223372036854775808", "-9223372036854775809", "9" * 5000):
        with pytest.raises(OverflowError):
            parse_int(big)


def test_integer_beyond_64_bits_refused_with_the_command():
    assert err("CYCLE\n" + "9" * 5000 + "\n").startswith("t.ball:5: CYCLE: N = '99999")
    assert "is out of range (integers must lie within ±9223372036854775807" in err("CYCLE 9223372036854775808\n")


def test_byte_order_mark_and_line_ends():
    st = parse_text("\ufeffSTART\r\n10 10 4 100 2\r\nh\rCYCLE 1\n", "t.ball", check=False).statements
    assert [s.name for s in st] == ["START", "CYCLE"] and st[1].line.number == 4


def test_echo_is_capped():
    st = parse("DEFWALL " + "W" * 300 + " 1 1 0 1 1 0 0 0 2\n")[1]
    assert st.echo().startswith("DEFWALL " + "W" * 40 + "... 1.0") and len(st.echo()) < 120


def test_overflowing_real_refused():
    assert "out of range" in err("FRACTION\n1D999\n")


def test_first_four_letters_and_full_words():
    assert lookup("CYCL").name == "CYCLE"
    assert lookup("cycle").name == "CYCLE"
    assert lookup("CYCLES") is None
    assert lookup("Cycle").name == "CYCLE"
    assert lookup("CYCLONE") is None
    assert lookup("FRICITION").name == "FRICTION"
    assert lookup("FRIC").name == "FRICTION"
    assert lookup("GO").name == "GO"
    assert lookup("GOO") is None
    assert lookup("RESE").name == "RESET" and lookup("REST").name == "RESTART"
    assert lookup("RAD") is None


def test_every_command_has_a_unique_key():
    keys = [c.key for c in COMMANDS]
    assert len(keys) == len(set(keys))


def test_parameters_on_following_lines_or_same_line():
    a = parse("FORM\n4 5\n1 1.0\n")[1]
    b = parse("FORM 4 5 1 1.0\n")[1]
    c = parse("FORM 4\n5 1\n1.0\n")[1]
    assert a.values == b.values == c.values
    assert a.values["NCOLS"] == 4 and a.values["RAD"] == 1.0 and a.values["X0"] is None


def test_comments_and_blank_lines_and_case():
    st = parse("* a comment\n\n! another\n# third\nradius\n  1.0 1\n")
    assert [s.name for s in st] == ["START", "RADIUS"]
    assert st[1].values == {"R": 1.0, "ITYPE": 1}


def test_start_heading_and_values():
    st = parse_text("* deck\nSTART 10 20 4 10 2\n\nMy heading, with commas\nCYCLE 1\n", "t.ball", check=False).statements
    assert st[0].values == {"W": 10.0, "H": 20.0, "NBOX": 4, "NBALL": 10, "NWALL": 2}
    assert st[0].heading == "My heading, with commas"
    assert st[1].name == "CYCLE"


def test_lists_of_discs_over_several_lines():
    st = parse("HORIZONTALLY CONSTRAINED DISCS\n4\n1\n2\n3\n4\nVERT\n2 5 6\nSPIN CONSTRAINED DISCS\n9999\n")
    assert st[1].discs == [1, 2, 3, 4]
    assert st[2].discs == [5, 6]
    assert st[3].values["NUMBER"] == 9999 and st[3].discs == []


def test_history_print_plot_forms():
    st = parse("HISTORY RESET\nHISTORY REPEAT\n10\nHIST\nREPEAT 5\nPRINT\nCONT 0 0 0 0\nPRINT DISC 0 1 0 1\n"
               "PLOT\n1 100\nPLOT SVG 0\n")
    assert st[1].values["ACTION"] == "RESET"
    assert st[2].values == {"ACTION": "REPEAT", "N": 10}
    assert st[3].values["N"] == 5
    assert st[4].values["WHAT"] == "CONT"
    assert st[5].values["WHAT"] == "BALL"
    assert st[6].values["MEDIA"] == "png" and st[7].values["MEDIA"] == "svg"


def test_title_words_of_go_and_platten():
    st = parse("GO BACK OVER A SERIES OF COMMANDS\n10 1 1 1 2 3 4\nPLATTEN PACKING AND AUTOMATIC DEFINITION\n"
               "100 1 2 3 4\n")
    assert st[1].values["NCYCLES"] == 10 and st[1].values["N4"] == 4
    assert st[2].values["CONSTS"] == 100.0 and st[2].values["ITYPE"] is None


def test_optional_parameters():
    st = parse("AUTO\n0 1 0 1 5 10 7 2\nAUTO\n0 1 0 1 5 10 7.5\nFORM 4 5 1 1.0 2.0 3.0\n")
    assert st[1].values["ITYPE"] == 2 and st[2].values["ITYPE"] is None and st[2].values["SEED"] == 7.5
    assert st[3].values["X0"] == 2.0 and st[3].values["Y0"] == 3.0


def test_restart_first_and_after_stop():
    st = parse_text("RESTART\nCYCLE 5\nSTOP\nRESTART\nCYCLE 5\n", "t.ball").statements
    assert [s.name for s in st] == ["RESTART", "CYCLE", "STOP", "RESTART", "CYCLE"]
    st = parse_text("RESTART other.npz\n", "t.ball").statements
    assert st[0].values["FILE"] == "other.npz"


def test_restart_file_on_the_next_line():
    # as the command reference shows it: RESTART, then [FILE] on the next line
    st = parse_text("RESTART\n* the file\nrun1/restart.npz\nCYCLE 5\n", "t.ball").statements
    assert [s.name for s in st] == ["RESTART", "CYCLE"] and st[0].values["FILE"] == "run1/restart.npz"
    assert st[0].last_line == 3
    # the next line is a command, or more than one word: RESTART has no file
    for text in ("RESTART\nCYCLE 5\n", "RESTART\nZERO\n", "RESTART\nCYCL\n10\n"):
        st = parse_text(text, "t.ball").statements
        assert st[0].values["FILE"] is None and st[1].name in ("CYCLE", "ZERO"), text
    st = parse_text("START\n10 10 4 100 2\nh\nSTOP\nRESTART\nsaved.npz\nZERO\n", "t.ball").statements
    assert st[2].values["FILE"] == "saved.npz" and st[3].name == "ZERO"


def test_every_example_of_the_reference_parses():
    """The reference (docs/deck/commands.md) and the parser agree on every command's syntax."""
    for c in COMMANDS:
        if c.name in ("ISET", "RSET"):
            continue
        head = "" if c.name in ("START", "RESTART") else "START\n10 10 4 100 2\nheading\n"
        after = "RESTART" if c.name == "STOP" else "ZERO"  # the example takes all its lines, no more
        st = parse_text(head + c.example + "\n" + after + "\n", "t.ball", check=False).statements
        assert [s.name for s in st[-2:]] == [c.name, after], c.name
        assert st[-1].line.number == len((head + c.example).splitlines()) + 1, c.name


# ----------------------------------------------------------------------------- errors

def test_missing_values_named():
    msg = err("FORM\n4 5 1\nCYCLE 10\n")
    assert msg.startswith("t.ball:4: FORM: expects NCOLS NROWS ITYPE RAD [X0 Y0], got 3 values")
    assert "line 6 is the command CYCLE" in msg


def test_missing_values_at_end_of_deck():
    assert err("CYCLE\n").startswith("t.ball:4: CYCLE: expects N, got 0 values")


def test_extra_values():
    assert err("CYCLE\n100 200\n").startswith("t.ball:5: CYCLE: expects N, got 2 values (too many)")
    assert err("ZERO 3\n").startswith("t.ball:4: ZERO: takes no values, got 1 values (too many)")
    assert "FORM: expects" in err("FORM 4 5 1 1.0 2.0\n")


def test_stray_values_after_a_command():
    msg = err("CYCLE\n100\n200\n")
    assert msg.startswith("t.ball:6: CYCLE: (line 4) expects N, got more values")


def test_wrong_types():
    assert err("CYCLE\n1.5\n") == "t.ball:5: CYCLE: N must be an integer, got '1.5' (integers are written without a decimal point)"
    assert err("RADIUS\nbig 1\n") == "t.ball:5: RADIUS: R must be a real number, got 'big'"
    assert "PRINT: WHAT must be WALL or BALL or CONT, got 'WALLS2'" in err("PRINT\nWALLS2 0 0 0 0\n")
    assert "MEDIA must be" in err("PLOT 7 10\n")
    assert "must not be negative" in err("HISTORY REPEAT -1\n")


def test_unknown_command_suggests():
    assert err("CYCEL\n10\n") == "t.ball:4: unknown command 'CYCEL'; did you mean CYCLE?"
    assert "did you mean NORMALSTIFFNESS" in err("NORMSTIFF 1 1\n")
    assert "unknown command 'RAD'; did you mean RADIUS?" in err("RAD 1 1\n")


def test_commands_before_start():
    with pytest.raises(DeckError, match=r"^t.ball:2: RADIUS: comes before START; the first command must be START or RESTART"):
        parse_text("* x\nRADIUS\n1 1\n", "t.ball")
    with pytest.raises(DeckError, match="empty"):
        parse_text("* nothing\n\n", "t.ball")
    with pytest.raises(DeckError, match="START: must be the first command"):
        parse("START\n1 1 1 1 1\nh\n")


def test_start_needs_heading():
    with pytest.raises(DeckError, match="t.ball:1: START: must be followed by a heading line"):
        parse_text("START\n10 10 4 10 2\n", "t.ball")


def test_only_restart_after_stop():
    assert err("STOP\nCYCLE 10\n").startswith("t.ball:5: CYCLE: comes after STOP")
    assert "RESTART: must be the first command" in err("RESTART\n")


@pytest.mark.parametrize("cmd", ["ISET\n1 2 3\n", "RSET\n1.0 3\n"])
def test_iset_rset_refused(cmd):
    msg = err(cmd)
    assert "dynamic array" in msg and "balldem.Model" in msg and msg.startswith("t.ball:4:")


def test_list_count_mismatch():
    assert "HORIZONTALLY: expects NUMBER = 2 disc numbers, got 3" in err("HORI\n2 1 2 3\n")
    assert "got 2 values" in err("VERT\n3 1\nCYCLE 5\n")
