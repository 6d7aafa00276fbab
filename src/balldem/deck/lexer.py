"""Lines of a BALL deck to tokens, each carrying its file and line (thesis 7.3.6,
appendix B).

Free format as BALL's modified reader: values are separated by blanks or commas;
a line whose first non-blank character is ``*``, ``!`` or ``#`` is a comment.
Numbers follow the Fortran convention: integers ``12``, ``-3``; reals ``1.5``,
``.5``, ``5.``, ``1.5E6``, ``1.5D6`` (the D exponent of double precision).
Integers must fit a signed 64-bit integer.

Lines are read one at a time (:func:`read_lines`), so a deck of any length is
parsed in bounded memory; a line longer than :data:`MAX_LINE` characters is
refused, and a UTF-8 byte-order mark at the start of a deck is skipped.
"""

from __future__ import annotations

import io
import math
import re
from typing import NamedTuple

from balldem.errors import DeckError

COMMENT_CHARS = ("*", "!", "#")
MAX_LINE = 1_000_000  # characters in one line of a deck
INT64_MAX = 2 ** 63 - 1
SHOWN = 40  # characters of a value echoed in a message
BOM = "\ufeff"

_INT = re.compile(r"[+-]?\d+\Z")
_REAL = re.compile(r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][+-]?\d+)?\Z")


class Line(NamedTuple):
    """One physical line of a deck (a named tuple: cheap to make, as a deck may have
    millions)."""

    file: str
    number: int  # 1-based
    text: str

    @property
    def where(self) -> str:
        return f"{self.file}:{self.number}"

    @property
    def is_comment(self) -> bool:
        s = self.text.lstrip()
        return s.startswith(COMMENT_CHARS)

    @property
    def is_blank(self) -> bool:
        return not self.text.strip()

    @property
    def is_content(self) -> bool:
        """Neither blank nor a comment."""
        s = self.text.lstrip()
        return bool(s) and s[0] not in COMMENT_CHARS

    def tokens(self) -> list[str]:
        return tokenize(self.text)


def tokenize(text: str) -> list[str]:
    """Split a line into values at blanks and commas (empty fields are dropped)."""
    return text.replace(",", " ").split()


def split_lines(text: str, file: str = "<deck>") -> list[Line]:
    # keep every physical line (numbering must match the user's editor)
    return list(read_lines(text_lines(text), file))


def text_lines(text: str):
    """A deck's text as a file of lines: the line ends of a file read as text (\\n,
    \\r\\n, \\r), so that a deck given as text numbers its lines as the same deck in a file."""
    return io.StringIO(text, newline=None)


def read_lines(source, file: str = "<deck>"):
    """The lines of a deck, one :class:`Line` at a time, from a file opened as text
    (or :func:`text_lines`), read with a limit so that one huge line is never read
    whole, or from any iterable of lines.  A byte-order mark before the first line is dropped; a line longer
    than :data:`MAX_LINE` characters raises :class:`DeckError` naming it."""
    readline = getattr(source, "readline", None)
    if readline is not None:
        limit = MAX_LINE + 2
        source = iter(lambda: readline(limit), "")
    number = 0
    for raw in source:
        number += 1
        text = raw.rstrip("\r\n")
        if len(text) > MAX_LINE:
            raise DeckError(f"{file}:{number}: the line is longer than {MAX_LINE:,} characters "
                            f"(it begins {text.strip()[:SHOWN]!r}...); a deck's values may be spread over "
                            "several lines")
        if number == 1 and text.startswith(BOM):
            text = text[1:]
        yield Line(file, number, text)


def shown(value) -> str:
    """A value as echoed in a message: its ``repr``, at most :data:`SHOWN` characters
    of it (then an ellipsis and the length)."""
    text = str(value)
    if len(text) <= SHOWN:
        return repr(text) if isinstance(value, str) else text
    cut = text[:SHOWN]
    return (repr(cut) if isinstance(value, str) else cut) + f"... ({len(text):,} characters)"


def is_int(token: str) -> bool:
    return bool(_INT.match(token))


def is_number(token: str) -> bool:
    return bool(_INT.match(token) or _REAL.match(token))


def parse_int(token: str) -> int:
    """A Fortran integer; raises ValueError for anything else (also for ``4.0``),
    OverflowError for one beyond a signed 64-bit integer."""
    if not _INT.match(token):
        raise ValueError(token)
    digits = token.lstrip("+-").lstrip("0")
    if len(digits) > 19:  # beyond any 64-bit integer (and int() of thousands of digits is slow)
        raise OverflowError(token)
    value = int(token)
    if not -INT64_MAX - 1 <= value <= INT64_MAX:
        raise OverflowError(token)
    return value


def parse_real(token: str) -> float:
    """A Fortran real (or integer); ``D`` exponents accepted; must be finite."""
    if not _REAL.match(token):
        raise ValueError(token)
    value = float(token.replace("D", "E").replace("d", "e"))
    if not math.isfinite(value):
        raise OverflowError(token)
    return value
