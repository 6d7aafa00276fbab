"""``balldem run DECK [--out DIR] [--overwrite] [--restart FILE]``: run a BALL deck (thesis appendix B).

The output folder must be new or empty (``--overwrite`` replaces an earlier run's
files), unless the deck begins with RESTART and continues the run whose restart
file the folder holds: then the run appends to its files.
"""

from __future__ import annotations

import signal
import sys
from pathlib import Path


def register(subparsers):
    p = subparsers.add_parser("run", help="run a BALL deck",
                              description="Run a BALL deck (thesis appendix B); see docs/deck/commands.md.")
    p.add_argument("deck", metavar="DECK", help="the deck file")
    p.add_argument("--out", metavar="DIR", help="output folder of the run (default: <deck name>_run); it must be new "
                                                "or empty, unless the deck continues with RESTART the run there")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the files of an earlier run in the output folder")
    p.add_argument("--restart", metavar="FILE", help="continue from this restart file (the deck begins with RESTART)")
    p.add_argument("--threads", type=int, metavar="N", help="force chunks / threads of the model")
    p.add_argument("--quiet", "-q", action="store_true", help="do not print the log on stdout")
    p.set_defaults(func=run)


def run(args) -> int:
    from balldem.deck import run_deck

    echo = None if args.quiet else (lambda line: print(line, flush=True))
    result = run_deck(Path(args.deck), out=args.out, restart=args.restart, threads=args.threads, echo=echo,
                      overwrite=args.overwrite)
    if result.status == "interrupted":
        print(f"balldem: interrupted; restart file {result.restart_file}", file=sys.stderr)
        return 143 if result.signal == signal.SIGTERM else 130
    return 0
