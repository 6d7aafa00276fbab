"""Getting a deck run ready (:func:`balldem.deck.run_deck`): the whole deck is
parsed and checked, the output folder checked, and the first RESTART's file
read, all before anything is written; only then is the output folder made."""

from __future__ import annotations

import os
from pathlib import Path

from balldem.deck import commands as C
from balldem.deck.lexer import tokenize
from balldem.deck.outputs import RESTART_NAME, RunFolder
from balldem.deck.parser import DeckSource
from balldem.errors import DeckError


def looks_like_path(source) -> bool:
    """Is ``source`` (a :class:`~pathlib.Path` or a string) the path of a deck rather
    than its text?  A string of one line is a path unless it is a command
    (``RESTART``, ``RESTART file.npz``), so that a mistyped file name is reported as
    a missing file, not as an unknown command."""
    if isinstance(source, Path):
        return True
    s = str(source)
    if "\n" in s or "\r" in s:
        return False
    try:
        if Path(s).exists():
            return True
    except (OSError, ValueError):  # a name too long, a NUL character: text, not a path
        return False
    words = tokenize(s.lstrip("\ufeff"))
    return not (words and C.lookup(words[0]) is not None)


def deck_source(source) -> DeckSource:
    if isinstance(source, DeckSource):
        return source
    if looks_like_path(source):
        return DeckSource(path=source)
    return DeckSource(text=str(source))


def _same_file(a: Path, b: Path) -> bool:
    return os.path.abspath(a) == os.path.abspath(b) or (a.exists() and b.exists() and os.path.samefile(a, b))


def prepare(source, out=None, *, restart=None, overwrite=False, threads=None, progress=None, echo=None):
    """The interpreter, its output folder and the deck of a run, ready to run.

    In this order, and raising :class:`DeckError` at the first problem with nothing
    written: the whole deck is parsed and checked (:mod:`balldem.deck.check`); the
    output folder is checked (:meth:`RunFolder.check`: a START deck needs an empty
    or new folder, or ``overwrite``; a RESTART deck continuing the restart file of
    its folder appends to it); the first RESTART's file is read.  Then the folder
    is made and its files opened.
    """
    from balldem.deck.interpreter import Interpreter

    if threads is not None and (isinstance(threads, bool) or not isinstance(threads, int) or threads < 1):
        raise DeckError(f"threads (--threads) must be a positive integer, got {threads!r}")
    deck = deck_source(source)
    first = deck.check()
    if restart is not None and first.name != "RESTART":
        raise DeckError(f"{first.where}: {first.name}: the deck begins with {first.name}; --restart needs a deck "
                        "that begins with RESTART")
    if out is None:
        stem = deck.path.stem if deck.path else "deck"
        out = Path.cwd() / f"{stem}_run"
    out = Path(out)
    interp = Interpreter(None, deck_dir=deck.path.parent if deck.path else None, threads=threads,
                         progress=progress, restart_override=restart)
    append = False
    if first.name == "RESTART":
        path = interp.restart_file(first, True, out)
        append = _same_file(path, out / RESTART_NAME)  # continuing the run in its own folder
        RunFolder.check(out, append, overwrite)
        interp.preload(first, path)
    else:
        RunFolder.check(out, False, overwrite)
    folder = RunFolder(out, append=append, echo=echo, overwrite=overwrite)
    interp.out = folder
    return interp, folder, deck
