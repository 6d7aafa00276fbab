"""BALL decks: the command language of Cundall's BALL as extended by Blackburn
(thesis appendix B, ch. 7.3).  ``run_deck(path_or_text, out=DIR)`` parses a deck
and runs it; ``balldem run DECK`` is the same from the shell.  Command
reference: ``docs/deck/commands.md``; output files: ``docs/deck/outputs.md``.
"""

from __future__ import annotations

import signal
import threading
from dataclasses import dataclass
from pathlib import Path

from balldem._version import __version__
from balldem.deck.parser import Deck, parse_file, parse_text
from balldem.errors import BallDemError, DeckError

__all__ = ["run_deck", "parse_deck", "RunResult"]


@dataclass
class RunResult:
    """What a run left: the model at its end, the output folder, how it ended
    (``"stopped"`` or ``"interrupted"``), the restart file and, when interrupted,
    the signal number."""

    model: object
    out: Path
    status: str
    restart_file: Path | None
    signal: int | None = None

    @property
    def log(self) -> Path:
        return self.out / "log.txt"


def _looks_like_path(source) -> bool:
    from balldem.deck.runner import looks_like_path

    return looks_like_path(source)


def parse_deck(source) -> Deck:
    """Parse a deck given as a path or as the text itself (raises DeckError)."""
    if _looks_like_path(source):
        return parse_file(source)
    return parse_text(str(source), "<deck>")


def run_deck(source, out=None, *, restart=None, threads=None, progress=None, echo=None,
             handle_signals=True, overwrite=False) -> RunResult:
    """Run a BALL deck (a path, or the deck's text).

    out: the run's output folder (default ``<deck name>_run`` in the current
    folder), which must be new or empty unless the deck continues with RESTART the
    run whose restart file is there (it appends to its files); overwrite: replace
    an earlier run's files in ``out``; restart: a restart file to continue from
    (the deck must begin with RESTART); threads: force chunks of the model (see :class:`balldem.Model`);
    progress: True/False/None (None: on a terminal only); echo: a callable that
    receives every log line (the CLI prints them).  SIGINT (Ctrl-C) and SIGTERM
    make the run write its restart file and return with status "interrupted"
    (only when called from the main thread).
    Errors in the deck raise :class:`balldem.errors.DeckError` naming file and line;
    the whole deck is checked, and the output folder and the first RESTART's file
    too, before anything is written (:func:`balldem.deck.runner.prepare`).
    """
    from balldem.deck.interpreter import Interrupted
    from balldem.deck.runner import prepare

    interp, folder, deck = prepare(source, out, restart=restart, overwrite=overwrite, threads=threads,
                                   progress=progress, echo=echo)
    out = folder.path
    folder.log(f"balldem {__version__}: run of {deck.file}")
    old = {}
    if handle_signals and threading.current_thread() is threading.main_thread():
        from balldem.atomic import abort_process

        def request(signum, frame):
            # The first SIGINT or SIGTERM asks the run to stop at the next check (the
            # restart file is written); a second Ctrl-C stops it at once, without one.
            # Raising KeyboardInterrupt here would not be safe: the handler runs between
            # any two bytecodes, also inside numba's calls back into Python, which turn
            # the exception into a SystemError traceback.  So the process ends itself:
            # temporary files of writes in progress removed (the previous restart file
            # is untouched), killed by SIGINT as by the default action (status 130).
            if interp.interrupt is not None and signum == signal.SIGINT:
                abort_process(signum, "\nballdem: interrupted again: stopped at once; no restart file written "
                                      "for this stop (the last one written is intact)\n")
            interp.interrupt = signum

        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                old[sig] = signal.signal(sig, request)
            except (ValueError, OSError):  # pragma: no cover - not the main interpreter
                pass
    try:
        try:
            status = interp.run(deck)
            signum = None
        except Interrupted as exc:
            signum = exc.signum
            name = signal.Signals(signum).name if signum in iter(signal.Signals) else str(signum)
            folder.log(f"interrupted by {name} at cycle {interp.model.cycles if interp.model else 0}")
            if interp.model is not None:
                interp.stop()
            status = "interrupted"
        except BallDemError as exc:
            folder.error(f"ERROR: {exc}")
            if not isinstance(exc, DeckError):
                raise DeckError(f"{deck.file}: {exc}") from None
            raise
    finally:
        for sig, handler in old.items():
            signal.signal(sig, handler)
        folder.close()
    return RunResult(interp.model, Path(out), status, interp.restart_written, signum)
