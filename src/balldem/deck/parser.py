"""BALL deck parser: lines to typed statements (thesis 7.3.6, fig 7.6; appendix B).

The whole deck is parsed and checked (:mod:`balldem.deck.check`) before anything
runs, so an error that needs no simulation never leaves a half-run behind.  The
parse streams: :func:`iter_statements` reads one line at a time and yields one
statement at a time, so a deck of any length is parsed in bounded memory.  Rules:

* a command is recognised by the first four letters of its word (GO by its two);
  a longer word must be the beginning of the command word (``CYCL``, ``CYCLE``; ``CYCLONE`` is
  not); case does not matter;
* its parameters follow on the next line(s), free format; as a convenience they
  may also follow the word on the same line;  values are read line by line until
  the command has its required values; optional trailing values must be on the
  same line as the last required one;
* START is followed by its values and then the heading line;
* RESTART's file name may follow on the same line or on the next one;
* comments: lines starting with ``*``, ``!`` or ``#``; blank lines are skipped.

Every error is a :class:`balldem.errors.DeckError` whose message starts with
``file:line: COMMAND:`` and says what was given and what was expected; values are
echoed at most 40 characters long.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from balldem.deck import commands as C
from balldem.deck.check import DeckCheck
from balldem.deck.lexer import SHOWN, Line, is_number, parse_int, parse_real, read_lines, shown, text_lines
from balldem.errors import DeckError

MEDIA_WORDS = {"PNG": "png", "PDF": "pdf", "SVG": "svg"}
MEDIA_CODES = {0: "png", 1: "png", 2: "pdf", 3: "svg", 16: "png", 35: "png"}
CHOICE_SYNONYMS = {"DISC": "BALL", "DISCS": "BALL"}
CHOICE_LONG = {"WALL": "WALLS", "BALL": "BALLS", "CONT": "CONTACTS"}  # words that may be written out
SPIN_ALL = C.SPIN_ALL


@dataclass(slots=True)
class Statement:
    command: C.Command
    line: Line  # the line of the command word
    values: dict = field(default_factory=dict)
    discs: list = field(default_factory=list)  # constrained-disc lists
    heading: str | None = None  # START
    table: list = field(default_factory=list)  # rows of a table on the lines after (GENERATE GRADING)
    table_line: int = 0  # the line of the table's first row
    last_line: int = 0

    @property
    def name(self) -> str:
        return self.command.name

    @property
    def where(self) -> str:
        return self.line.where

    def echo(self) -> str:
        parts = [self.name]
        if self.command.form == "list":
            parts = [self.name, *self.command.title_words]
        for p in self.command.params:
            if p.name in self.values and self.values[p.name] is not None:
                parts.append(_fmt(self.values[p.name]))
        if self.discs:
            parts += [str(d) for d in self.discs]
        return " ".join(parts)


def _fmt(v):
    if isinstance(v, float):
        return repr(v)
    text = str(v)
    return text if len(text) <= SHOWN else text[:SHOWN] + "..."


@dataclass
class Deck:
    file: str
    statements: list[Statement]
    path: Path | None = None


def deck_error(where, message):
    return DeckError(f"{where}: {message}")


def _title_word(token: str, words) -> bool:
    t = token.upper()
    for w in words:
        if t == w or (len(t) >= 4 and w.startswith(t)) or (len(w) >= 4 and len(t) >= 4 and t[:4] == w[:4]):
            return True
    return False


class _Reader:
    """The content lines of a deck (blank and comment lines skipped), read from an
    iterator of lines one at a time with one line of look-ahead."""

    def __init__(self, lines):
        self.lines = iter(lines)
        self.pending = None
        self.last = 0  # number of the last physical line read

    def _fetch(self):
        for ln in self.lines:
            self.last = ln.number
            if ln.is_content:
                return ln
        return None

    def next_content(self):
        """The next non-blank, non-comment line (advancing past it), or None."""
        if self.pending is not None:
            ln, self.pending = self.pending, None
            return ln
        return self._fetch()

    def peek_content(self):
        if self.pending is None:
            self.pending = self._fetch()
        return self.pending


def _expects(cmd, got, extra=False):
    sig = cmd.signature()
    what = f"{cmd.name}: expects {sig}" if sig else f"{cmd.name}: takes no values"
    if cmd.form == "list":
        what = f"{cmd.name}: expects NUMBER and then NUMBER disc numbers"
    if cmd.form == "history":
        what = f"{cmd.name}: expects RESET, or REPEAT N"
    if extra:
        return f"{what}, got {got} values (too many)"
    return f"{what}, got {got} value{'s' if got != 1 else ''}"


def _gather(reader, cmd, values, need, kinds_at, line, maximum=None):
    """Read values (token, Line) until there are ``need``; ``kinds_at(k)`` is the kind
    of value k (for deciding whether a following line is the next command)."""
    while len(values) < need:
        nxt = reader.peek_content()
        if nxt is None:
            raise deck_error(line.where, _expects(cmd, len(values)) + " (end of deck)")
        toks = nxt.tokens()
        kind = kinds_at(len(values))
        if kind in ("int", "real", "media") and not is_number(toks[0]):
            other = C.lookup(toks[0])
            if other is not None:
                raise deck_error(line.where, _expects(cmd, len(values)) + f" (line {nxt.number} is the command "
                                                                          f"{other.name})")
            if values and kind != "media":  # a value is missing and the next line is a word: a misspelled command?
                raise deck_error(line.where, _expects(cmd, len(values)) + f" (line {nxt.number} begins with the "
                                                                          f"word {shown(toks[0])}, not a number)")
        reader.next_content()
        values += [(t, nxt) for t in toks]
    if maximum is not None and len(values) > maximum:
        raise deck_error(values[maximum][1].where, _expects(cmd, len(values), extra=True))
    return values


def _convert(cmd, param, token, src):
    try:
        if param.kind == "int":
            return parse_int(token)
        if param.kind == "real":
            return parse_real(token)
    except OverflowError:
        limit = " (integers must lie within ±9223372036854775807, a 64-bit integer)" if param.kind == "int" else ""
        raise deck_error(src.where, f"{cmd.name}: {param.name} = {shown(token)} is out of range{limit}") from None
    except ValueError:
        word = "an integer" if param.kind == "int" else "a real number"
        hint = " (integers are written without a decimal point)" if param.kind == "int" and is_number(token) else ""
        raise deck_error(src.where, f"{cmd.name}: {param.name} must be {word}, got {shown(token)}{hint}") from None
    if param.kind == "media":
        up = token.upper()
        if up in MEDIA_WORDS:
            return MEDIA_WORDS[up]
        try:
            code = parse_int(token)
        except ValueError:
            code = None
        if code in MEDIA_CODES:
            return MEDIA_CODES[code]
        raise deck_error(src.where, f"{cmd.name}: MEDIA must be 1 (PNG), 2 (PDF), 3 (SVG), 16 or 35 (PNG), "
                                    f"or one of the words PNG, PDF, SVG; got {shown(token)}")
    if param.kind == "word" and param.choices:
        up = token.upper()
        up = CHOICE_SYNONYMS.get(up, up)
        for choice in param.choices:
            if up == choice or (len(up) >= 4 and CHOICE_LONG.get(choice, choice).startswith(up)):
                return choice
        raise deck_error(src.where, f"{cmd.name}: {param.name} must be {' or '.join(param.choices)}, "
                                    f"got {shown(token)}")
    return token


def _value(cmd, param, token, src, ranges=True):
    """The value of ``token`` for ``param``, converted and checked against its range."""
    value = _convert(cmd, param, token, src)
    if ranges and param.check:
        why = param.refusal(value)
        if why is not None:
            raise deck_error(src.where, f"{cmd.name}: {param.name} {why}")
    return value


def iter_statements(lines, file: str = "<deck>", check: bool = True):
    """The statements of a deck, one at a time, from an iterable of :class:`Line`
    (read lazily: the deck is never held in memory whole).  With ``check`` each
    value is checked against its range (:attr:`balldem.deck.commands.Param.check`,
    :attr:`balldem.deck.commands.Command.check`) and each statement against what
    the deck set up before it (:class:`balldem.deck.check.DeckCheck`); without,
    only the syntax and the kinds of the values are.  Raises :class:`DeckError` at
    the first error."""
    reader = _Reader(lines)
    checker = DeckCheck(file) if check else None
    previous = None
    count = 0
    while True:
        line = reader.next_content()
        if line is None:
            break
        st = _statement(reader, line, previous, count, check)
        if checker is not None:
            checker(st)
        yield st
        previous = st
        count += 1
    if not count:
        raise DeckError(f"{file}:{max(reader.last, 1)}: the deck is empty (no command"
                        f"{' in its ' + str(reader.last) + ' lines' if reader.last else ''}); "
                        "it must begin with START or RESTART")


def _statement(reader, line, previous, count, ranges=True) -> Statement:
    toks = line.tokens()
    word = toks[0]
    cmd = C.lookup(word)
    if cmd is None:
        if is_number(word):
            if previous is not None:
                raise deck_error(line.where, f"{previous.command.name}: (line {previous.line.number}) expects "
                                             f"{previous.command.signature() or 'no values'}, got more values "
                                             f"({shown(line.text.strip())} is not a command word)")
            raise deck_error(line.where, f"expected a command word, got the value {shown(word)}")
        hint = C.suggest(word)
        raise deck_error(line.where, f"unknown command {shown(word)}" + (f"; did you mean {hint}?" if hint else ""))
    rest = toks[1:]
    if cmd.title_words:
        while rest and _title_word(rest[0], cmd.title_words):
            rest = rest[1:]
    if not count and cmd.name not in ("START", "RESTART"):
        raise deck_error(line.where, f"{cmd.name}: comes before START; the first command must be START or "
                                     "RESTART")
    if count and cmd.name == "START":
        raise deck_error(line.where, "START: must be the first command (a deck is one run)")
    if previous is not None and previous.name == "STOP" and cmd.name != "RESTART":
        raise deck_error(line.where, f"{cmd.name}: comes after STOP; only RESTART may follow STOP")
    if count and cmd.name == "RESTART" and previous.name != "STOP":
        raise deck_error(line.where, "RESTART: must be the first command, or follow STOP")
    if cmd.name in ("ISET", "RSET"):
        raise deck_error(line.where, f"{cmd.name}: refused: it set a word of BALL's single dynamic "
                                     "array, which balldem does not have (its state is named arrays, "
                                     "not memory locations). Use the command for the quantity you mean "
                                     "(CREATE, RADIUS, DENSITY, ALTWALL, ...) or a Python script with "
                                     "balldem.Model")
    st = Statement(cmd, line)
    values = [(t, line) for t in rest]
    if cmd.form in ("fixed", "start", "print"):
        if len(values) < cmd.required:
            kinds = [p.kind for p in cmd.params]
            _gather(reader, cmd, values, cmd.required, lambda k: kinds[k] if k < len(kinds) else "real", line)
        if len(values) > len(cmd.params):
            raise deck_error(values[len(cmd.params)][1].where, _expects(cmd, len(values), extra=True))
        if cmd.counts and len(values) not in cmd.counts:
            raise deck_error(line.where, _expects(cmd, len(values)) + f" (give {' or '.join(map(str, cmd.counts))} values)")
        for p, (tok, src) in zip(cmd.params, values):
            st.values[p.name] = _value(cmd, p, tok, src, ranges)
        for p in cmd.params[len(values):]:
            st.values[p.name] = None
        if ranges and cmd.check is not None:
            why = cmd.check(st.values)
            if why is not None:
                raise deck_error(line.where, f"{cmd.name}: {why}")
        spec = cmd.table(st.values) if cmd.table is not None else None
        if spec is not None:
            _table(reader, st, *spec, ranges)
    elif cmd.form == "restart":
        if not values:  # the file name on the next line, as the reference shows it
            nxt = reader.peek_content()
            if nxt is not None:
                toks = nxt.tokens()
                if len(toks) == 1 and C.lookup(toks[0]) is None and not is_number(toks[0]):
                    reader.next_content()
                    values = [(toks[0], nxt)]
        if len(values) > 1:
            raise deck_error(line.where, _expects(cmd, len(values), extra=True))
        st.values["FILE"] = values[0][0] if values else None
    elif cmd.form == "history":
        _gather(reader, cmd, values, 1, lambda k: "word", line)
        action = _convert(cmd, cmd.params[0], *values[0])
        st.values["ACTION"] = action
        if action == "REPEAT":
            _gather(reader, cmd, values, 2, lambda k: "int", line)
            if len(values) > 2:
                raise deck_error(values[2][1].where, _expects(cmd, len(values), extra=True))
            st.values["N"] = _convert(cmd, cmd.params[1], *values[1])
            if st.values["N"] < 0:
                raise deck_error(values[1][1].where, f"{cmd.name}: REPEAT N must not be negative, "
                                                     f"got {st.values['N']}")
        else:
            if len(values) > 1:
                raise deck_error(values[1][1].where, "HISTORY: RESET takes no values, got "
                                                     f"{len(values) - 1} more")
            st.values["N"] = None
    elif cmd.form == "list":
        _gather(reader, cmd, values, 1, lambda k: "int", line)
        count_param = cmd.params[0]
        number = _convert(cmd, count_param, *values[0])
        if number < 0:
            raise deck_error(values[0][1].where, f"{cmd.name}: NUMBER must not be negative, got {number}")
        st.values["NUMBER"] = number
        if cmd.name == "SPIN" and number == SPIN_ALL:
            need = 1
        else:
            if number > 1_000_000:
                raise deck_error(values[0][1].where, f"{cmd.name}: NUMBER = {number} is too large "
                                                     "(at most 1000000 discs in one list)")
            need = 1 + number
        _gather(reader, cmd, values, need, lambda k: "int", line)
        if len(values) > need:
            raise deck_error(values[need][1].where,
                             f"{cmd.name}: expects NUMBER = {number} disc numbers, got {len(values) - 1}")
        item = cmd.params[1]
        st.discs = [_convert(cmd, item, *v) for v in values[1:]]
    if cmd.name == "START":
        heading = reader.next_content()
        if heading is None:
            raise deck_error(line.where, "START: must be followed by a heading line")
        st.heading = heading.text.strip()
    st.last_line = max(line.number, values[-1][1].number) if values else line.number  # values come in order
    if st.table:
        st.last_line = max(st.last_line, st.table_line + len(st.table) - 1)
    return st


def _table(reader, st, rows, columns, ranges=True):
    """Read the ``rows`` lines of a table after a command's values, one row a line of
    ``columns`` numbers (GENERATE GRADING), into ``st.table``; with ``ranges`` the
    table is checked as the command's (``_check_table``)."""
    cmd, line = st.command, st.line
    what = f"{cmd.name}: {st.values.get('DIST', '')} expects {rows} rows of {' '.join(columns)} on the lines after"
    last = None
    for k in range(rows):
        nxt = reader.peek_content()
        if nxt is None:
            raise deck_error(line.where, f"{what}, got {k} (end of deck)")
        toks = nxt.tokens()
        if not is_number(toks[0]):
            other = C.lookup(toks[0])
            found = f"the command {other.name}" if other is not None else f"the word {shown(toks[0])}"
            raise deck_error(line.where, f"{what}, got {k} (line {nxt.number} is {found})")
        if len(toks) != len(columns):
            raise deck_error(nxt.where, f"{cmd.name}: table row {k + 1} must be {len(columns)} numbers "
                                        f"{' '.join(columns)}, got {len(toks)} values")
        reader.next_content()
        row = []
        for name, tok in zip(columns, toks):
            try:
                row.append(parse_real(tok))
            except (ValueError, OverflowError):
                raise deck_error(nxt.where, f"{cmd.name}: table row {k + 1}: {name} must be a real number, "
                                            f"got {shown(tok)}") from None
        if not st.table:
            st.table_line = nxt.number
        st.table.append(tuple(row))
        last = nxt
    if ranges:
        why = _check_table(st)
        if why is not None:
            raise deck_error(line.where, f"{cmd.name}: {why}")
    return last


def _check_table(st):
    """Why a command's table is refused (GENERATE GRADING: the grading curve's own
    checks, :class:`balldem.generate.Grading`), or None."""
    from balldem.errors import InputError

    if st.name == "GENERATE":
        rows = st.table
        for k, (size, passing) in enumerate(rows):
            where = f"row {k + 1} (line {st.table_line + k})"
            if not size > 0 or size == float("inf"):
                return f"GRADING table {where}: SIZE must be positive, got {size!r}"
            if not 0.0 <= passing <= 100.0:
                return f"GRADING table {where}: PASSING must be a percentage from 0 to 100, got {passing!r}"
            if k and not size > rows[k - 1][0]:
                return (f"GRADING table {where}: SIZE must increase strictly down the table, got {size!r} after "
                        f"{rows[k - 1][0]!r}")
            if k and passing < rows[k - 1][1]:
                return (f"GRADING table {where}: PASSING must not decrease down the table (a cumulative curve), got "
                        f"{passing!r} after {rows[k - 1][1]!r}")
        if rows[0][1] != 0.0 or rows[-1][1] != 100.0:
            return (f"GRADING table (lines {st.table_line} to {st.table_line + len(rows) - 1}): PASSING must run "
                    f"from 0 at the first row to 100 at the last (the end points of the curve), got "
                    f"{rows[0][1]!r} to {rows[-1][1]!r}")
        try:
            C.grading_of(st)
        except InputError as exc:
            what = {"sizes": "SIZE", "passing": "PASSING"}.get(exc.argument, exc.argument)
            return (f"GRADING table (lines {st.table_line} to {st.table_line + len(st.table) - 1}): {what} "
                    f"{exc.reason}" if exc.reason else f"GRADING table: {exc}")
    return None


def parse_lines(lines, file: str = "<deck>", check: bool = True) -> Deck:
    """The whole deck as a :class:`Deck` (its statements in a list); ``check=False``
    checks the syntax only (no ranges, no :mod:`balldem.deck.check`)."""
    return Deck(file, list(iter_statements(lines, file, check)))


def parse_text(text: str, file: str = "<deck>", check: bool = True) -> Deck:
    return parse_lines(read_lines(text_lines(text), file), file, check)


def open_deck(path):
    """The deck file ``path`` opened for reading its lines (raises DeckError when it
    is missing, a folder or unreadable)."""
    path = Path(path)
    try:
        return open(path, encoding="utf-8", errors="replace", newline=None)
    except FileNotFoundError:
        raise DeckError(f"{path}: no such deck file") from None
    except IsADirectoryError:
        raise DeckError(f"{path}: is a folder, not a deck file") from None
    except OSError as exc:
        raise DeckError(f"{path}: cannot read the deck ({exc.strerror or exc})") from None
    except ValueError as exc:  # a NUL character in the name
        raise DeckError(f"{str(path)!r}: not a file name ({exc})") from None


def file_lines(path):
    """The lines of the deck file ``path``, read one at a time (the file is closed
    when they are exhausted or the iterator is closed)."""
    with open_deck(path) as fh:
        try:
            yield from read_lines(fh, str(path))
        except OSError as exc:  # a read error after opening (an I/O error, a folder on some systems)
            raise DeckError(f"{path}: cannot read the deck ({exc.strerror or exc})") from None


class DeckSource:
    """A deck to read — a file (``path``) or a text — as often as needed, one line
    and one statement at a time: :meth:`check` parses and checks it whole before
    a run, :meth:`stream` gives its statements again as the run goes, so that
    not even a deck of millions of lines is ever held in memory."""

    def __init__(self, *, path=None, text=None):
        self.path = Path(path) if path is not None else None
        self.text = text
        self.file = str(self.path) if self.path is not None else "<deck>"

    def lines(self):
        return file_lines(self.path) if self.path is not None else read_lines(text_lines(self.text), self.file)

    def stream(self, check: bool = True):
        """The statements, one at a time (checked with ``check``)."""
        return iter_statements(self.lines(), self.file, check)

    def check(self) -> Statement:
        """Parse and check the whole deck, keeping nothing; returns its first statement."""
        first = None
        for st in self.stream(check=True):
            if first is None:
                first = st
        return first


def parse_file(path, check: bool = True) -> Deck:
    path = Path(path)
    deck = parse_lines(file_lines(path), str(path), check)
    deck.path = path
    return deck
