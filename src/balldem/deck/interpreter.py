"""Execution of a parsed BALL deck: every command is a call of the public
:class:`balldem.Model` API (the table in :mod:`balldem.deck.commands` gives the
call), so a deck and a script saying the same thing give bit-identical runs.
The interpreter adds no physics; it holds the run's own settings (history, plot
and record intervals, plot window, the GO strain reference and the plattens)
and writes the outputs (:mod:`balldem.deck.outputs`).

Stress and strain of GO, RECORD and the summary (thesis 7.3.3, fig 7.3, 8.1) are
:func:`balldem.measure.sample_row`, the same definitions ``biaxial()`` records
(``docs/measurements.md``; each file has a ``.columns.json`` beside it naming
them): σx the average contact stress over the stress-boundary area, σy the mean
platen force over W + D̄ once platens exist (before: the contact stress), width W
between the side centre lines of the stress-controlled boundary, height the
platen gap (before platens: the boundary height), engineering strains against the
dimensions the first GO takes when the cycle counter is zero (after START or
RETURN), so that the axial strain after PLATTEN and RETURN is the change of the
platen gap against the gap at RETURN (thesis 7.3.3).  GO's corner discs N1–N4 are
checked; the dimensions come from the boundary lists, as the boundary forces do.
"""

from __future__ import annotations

import math
import os
import time
from pathlib import Path

import numpy as np

from balldem.deck.commands import COMMANDS, PROPERTY_COMMANDS, missing_properties  # noqa: F401 (PROPERTY_COMMANDS: re-exported)
from balldem.deck.outputs import RESTART_NAME, RunFolder, format_table, os_message
from balldem.deck.writers import DeckOutputs, InterruptRequested
from balldem.deck.check import (BYTES_PER_DISC, CELL_NEEDS_PERIODIC, GO_NEEDS_BOUNDARY,  # noqa: F401
                                 PLATTEN_NEEDS_DISCS, REACH_NEEDS_CONTROL, memory_refusal)
from balldem.deck.parser import SPIN_ALL, Deck, Statement
from balldem.errors import BallDemError, DeckError, InputError, RestartError

STATE_KEY = "balldem_deck"
STATE_VERSION = 1
PLATEN_NAMES = ("BOT", "TOP")


def _command_of(method):
    """The command that is the API call ``method`` (ALTWALL for alter_wall), or None."""
    for c in COMMANDS:
        if c.call is not None and c.call.method == method:
            return c
    return None




def deck_message(exc: BallDemError, statement: Statement) -> str:
    """The message of a model error as a deck user needs it: the command's own
    parameter names and the commands to use, built from the error's fields
    (:class:`balldem.errors.InputError`) and the command table."""
    if not isinstance(exc, InputError):
        return str(exc)
    if exc.type_number is not None:
        text = missing_properties(exc.type_number, exc.missing, exc.used_by, exc.defined_types)
        if text is not None:
            return text
    if exc.use is not None and exc.problem is not None:
        command = _command_of(exc.use)
        if command is not None:
            return f"{exc.problem}; use {command.name} to change it"
    call = statement.command.call
    if exc.argument is not None and exc.reason is not None and call is not None:
        param = call.parameter(exc.argument)
        if param is not None:
            return f"{param} {exc.reason}"
    return str(exc)


Interrupted = InterruptRequested  # the name run_deck catches


def form_origin(width, height, ncols, nrows, radius):
    """Lower-left corner that centres a FORM packing in the working space."""
    w0 = 2.0 * radius * ncols
    h0 = 2.0 * radius + (nrows - 1) * math.sqrt(3.0) * radius
    return (width - w0) / 2.0, (height - h0) / 2.0


class RunState:
    """The deck interpreter's own settings; JSON-able, stored in the restart file."""

    FIELDS = ("heading", "nbox", "history_interval", "plot_interval", "plot_format", "window",
              "record_interval", "reference", "corners", "platens", "go_count", "plot_count", "dump_count", "rose_count")

    def __init__(self):
        self.heading = ""
        self.nbox = 0
        self.history_interval = 0
        self.plot_interval = 0
        self.plot_format = "png"
        self.window = None
        self.record_interval = 0
        self.reference = None  # [W0, H0]
        self.corners = None
        self.platens = None
        self.go_count = 0
        self.plot_count = 0
        self.dump_count = 0
        self.rose_count = 0  # ROSE pictures (restart files written before ROSE have none: 0)

    def to_json(self):
        return {"version": STATE_VERSION, **{k: getattr(self, k) for k in self.FIELDS}}

    @classmethod
    def from_json(cls, data):
        s = cls()
        if data.get("version") != STATE_VERSION:
            raise RestartError(f"the deck state in the restart file has version {data.get('version')}, "
                               f"this balldem reads version {STATE_VERSION}")
        for k in cls.FIELDS:
            if k in data:
                setattr(s, k, data[k])
        return s


class Interpreter:
    def __init__(self, folder: RunFolder, *, deck_dir=None, threads=None, progress=None, restart_override=None):
        self.out = folder
        self.deck_dir = Path(deck_dir) if deck_dir else Path.cwd()
        self.threads = threads
        self.progress = progress
        self.restart_override = restart_override
        self.model = None
        self.state = RunState()
        self.outputs = DeckOutputs(self)
        self.interrupt = None
        self.stopped = False
        self.restart_written = None
        self.current = None  # the statement running
        self.preloaded = None  # (path, model, state) of the first RESTART, read before the run
        self.started = None  # START's values
        self.end = None  # where the deck ends: "file:line"

    # ------------------------------------------------------------------ running
    def run(self, deck) -> str:
        """Run the statements of ``deck`` (a :class:`Deck`, or a
        :class:`balldem.deck.parser.DeckSource`, whose statements are read as they run)."""
        stream = deck.stream(check=False) if hasattr(deck, "stream") else deck.statements
        for k, st in enumerate(stream):
            if self.interrupt is not None:
                raise Interrupted(self.interrupt)
            self.current = st
            self.out.log(f"{st.where}  {st.echo()}")
            try:
                self.execute(st, first=(k == 0))
            except DeckError:
                raise
            except BallDemError as exc:
                raise DeckError(f"{st.where}: {st.name}: {deck_message(exc, st)}") from None
            except MemoryError:
                raise DeckError(f"{st.where}: {st.name}: out of memory (the model has {self.model.n if self.model else 0} "
                                "discs); use fewer discs") from None
            except OSError as exc:
                raise DeckError(f"{st.where}: {st.name}: {os_message(exc)}") from None
            self.end = f"{st.line.file}:{st.last_line}"
        if not self.stopped:
            self.out.log("end of deck: stopping as STOP does")
            self.stop(f"{self.end}: STOP (end of deck)" if self.end else None)
        return "stopped"

    def execute(self, st: Statement, first=False):
        """A command with logic of its own runs its ``do_*`` method; any other is the
        API call its table entry gives (:class:`balldem.deck.commands.Call`)."""
        if self.model is None and st.name not in ("START", "RESTART"):
            raise DeckError(f"{st.where}: {st.name} before START")
        handler = getattr(self, "do_" + st.name.lower(), None)
        if handler is not None:
            handler(st, first) if st.name in ("RESTART",) else handler(st)
        elif st.command.call is not None:
            self.apply(st)
        else:  # pragma: no cover - tests/deck/test_deck_table.py checks that every command has one or the other
            raise DeckError(f"{st.where}: {st.name}: no way to run this command (an error in balldem)")

    def apply(self, st: Statement):
        """Make the statement's API call on the model; log its report; return its result."""
        call = st.command.call
        result = call.apply(self.model, st.values)
        if call.report is not None:
            self.say(call.report(self.model, st.values, result))
        return result

    def say(self, text):
        self.out.log("    " + str(text).replace("\n", "\n    "))

    def cycle(self, n):
        self.model.cycle(n, progress=self.progress)

    def write_record(self):
        if self.model.periodic:  # RECORD in a periodic cell: the cell's row (sample_row measures a boundary)
            self.cell_row("RECORD")
            return
        self.out.record.write(self.measure())

    def cell_row(self, source) -> dict:
        """A row of ``cell.csv``: the periodic cell's strains since its reference
        (compression positive, percent), its stress (``balldem.measure.stress_tensor``
        over the cell, compression positive) and matrix h; written and returned."""
        from balldem.measure import contact_count, stress_tensor

        m = self.model
        e = m.cell_strain()
        s = stress_tensor(m) if m.n else np.zeros((2, 2))
        h = m.cell_matrix
        ndd, _ = contact_count(m) if m.n else (0, 0)
        row = {"cycle": m.cycles, "time": m.time, "source": source,
               "strain_xx_pct": 100.0 * float(e["xx"]), "strain_yy_pct": 100.0 * float(e["yy"]),
               "strain_xy_pct": 100.0 * float(e["xy"]), "volumetric_strain_pct": 100.0 * float(e["volumetric"]),
               "sigma_xx": float(s[0, 0]), "sigma_yy": float(s[1, 1]), "sigma_xy": 0.5 * float(s[0, 1] + s[1, 0]),
               "stress_ratio": float(s[1, 1] / s[0, 0]) if s[0, 0] != 0 else math.nan,
               "h11": float(h[0, 0]), "h12": float(h[0, 1]), "h21": float(h[1, 0]), "h22": float(h[1, 1]),
               "reached": int(m.cell_reached), "contacts": int(ndd)}
        self.out.cell.write(row)
        return row

    def say_cell(self, row):
        self.say(f"cell: sigma_xx {row['sigma_xx']:.6g}, sigma_yy {row['sigma_yy']:.6g}, sigma_xy "
                 f"{row['sigma_xy']:.6g}; strains xx {row['strain_xx_pct']:.5g} %, yy {row['strain_yy_pct']:.5g} %, "
                 f"volumetric {row['volumetric_strain_pct']:.5g} %; "
                 f"{'reached' if row['reached'] else 'not reached'}")

    def measure(self) -> dict:
        """A record row: :func:`balldem.measure.sample_row`, the definitions ``biaxial()``
        uses, with the strains against the reference dimensions of the first GO."""
        from balldem import measure

        return measure.sample_row(self.model, self.state.reference)

    def contacts_row(self, source):
        from balldem.measure import contact_count

        ndd, ndw = contact_count(self.model)
        self.out.contacts.write({"cycle": self.model.cycles, "time": self.model.time, "source": source,
                                 "disc_contacts": ndd, "wall_contacts": ndw, "total_contacts": ndd + ndw})
        return ndd, ndw

    def write_history(self):
        m = self.model
        for w in m.walls:
            self.out.history.write({"cycle": m.cycles, "time": m.time, "wall": str(w["name"]),
                                    **{k: (int(w[k]) if k == "type" else float(w[k])) for k in
                                       ("xc", "yc", "angle_deg", "vx", "vy", "spin_deg", "type", "fx", "fy", "moment")}})

    def plot(self):
        from balldem.plot.assembly import grid_shape, save_assembly_picture

        s = self.state
        s.plot_count += 1
        path = self.out.plots / f"plot-{s.plot_count:04d}-c{self.model.cycles:07d}.{s.plot_format}"
        grid = grid_shape(self.model.width, self.model.height, s.nbox) if s.nbox else None
        save_assembly_picture(self.model, path, window=s.window, grid=grid, heading=s.heading)
        return path

    def check_discs(self, st, discs, what="disc"):
        n = self.model.n
        for d in discs:
            if not 1 <= d <= n:
                raise DeckError(f"{st.where}: {st.name}: {what} {d} does not exist; "
                                f"discs are numbered 1 to {n}" if n else
                                f"{st.where}: {st.name}: {what} {d} does not exist; there are no discs yet")

    # ------------------------------------------------------------------ restart
    def stop(self, where=None):
        """Write the restart file (STOP, the end of the deck, an interruption); ``where``
        ("file:line: COMMAND") names the cause in an error (default: the statement running)."""
        from balldem.io.checkpoint import save_checkpoint

        if where is None:
            st = self.current
            where = f"{st.where}: {st.name}" if st is not None else "STOP"
        path = self.out.restart_path
        try:
            save_checkpoint(self.model, path, extra={STATE_KEY: self.state.to_json()})
        except OSError as exc:
            raise DeckError(f"{where}: cannot write the restart file {path} ({exc.strerror or exc}); "
                            "the previous restart file is kept") from None
        self.out.same_mode(path)
        self.restart_written = path
        self.stopped = True
        self.out.log(f"    restart file written: {path} (cycle {self.model.cycles}); continue with RESTART")

    @staticmethod
    def read(path):
        """The model and deck settings of restart file ``path`` (None for a plain
        checkpoint), or :class:`RestartError`."""
        from balldem.io.checkpoint import read_checkpoint
        from balldem.model.model import Model

        arrays, meta, extra = read_checkpoint(path)
        try:
            model = Model.from_state_dict((arrays, meta))
        except (KeyError, ValueError, TypeError, IndexError, AttributeError) as exc:
            raise RestartError(f"{path}: damaged restart file ({exc})") from None
        state = RunState.from_json(extra[STATE_KEY]) if isinstance(extra, dict) and STATE_KEY in extra else None
        return model, state

    def preload(self, st, path):
        """Read the first RESTART's file before the run touches its output folder; a
        file that cannot be read stops the run here, with nothing written."""
        try:
            model, state = self.read(path)
        except BallDemError as exc:
            raise DeckError(f"{st.where}: {st.name}: {exc}") from None
        except MemoryError:
            raise DeckError(f"{st.where}: {st.name}: {path}: out of memory reading the restart file") from None
        except OSError as exc:
            raise DeckError(f"{st.where}: {st.name}: cannot read the restart file: {os_message(exc)}") from None
        except Exception as exc:  # a damaged file that the reader does not name: no traceback for the user
            raise DeckError(f"{st.where}: {st.name}: {path}: damaged restart file "
                            f"({type(exc).__name__}: {exc})") from None
        self.preloaded = (Path(path), model, state)

    def load(self, st, path):
        """Continue from restart file ``path`` (read before the run when it is the first
        RESTART's, see :meth:`preload`)."""
        if self.preloaded is None or Path(path) != self.preloaded[0]:
            self.preload(st, path)
        _, model, state = self.preloaded
        self.preloaded = None
        if state is not None:
            self.state = state
        else:
            self.state = RunState()
            self.say("(a plain checkpoint: the deck settings start from their defaults)")
        self.outputs.detach()
        self.model = model
        self.outputs.attach(model)

    # ------------------------------------------------------------------ commands
    def do_start(self, st):
        from balldem.model.model import Model

        v = st.values
        for name in ("NBOX", "NBALL", "NWALL"):
            if v[name] < 0:
                raise DeckError(f"{st.where}: START: {name} must not be negative, got {v[name]}")
        self.model = Model(v["W"], v["H"], max_discs=v["NBALL"], max_walls=v["NWALL"], threads=self.threads)
        self.started = dict(v)  # PERIODIC makes the model again, periodic
        self.state = RunState()
        self.state.heading = st.heading
        self.state.nbox = v["NBOX"]
        self.out.log(f"    heading: {st.heading}")
        from balldem.deck.commands import lookup

        if st.heading and lookup(st.heading.split()[0]) is not None:
            self.say(f"note: the heading {st.heading!r} looks like a command; the line after START's values "
                     "is always the heading")
        self.say(f"working space {v['W']} x {v['H']}; limits {v['NBALL']} discs, {v['NWALL']} walls; "
                 f"NBOX = {v['NBOX']} sets the plotted grid only (the neighbour grid is chosen automatically)")
        self.outputs.attach(self.model)

    def restart_file(self, st, first, out_path) -> Path:
        """The file a RESTART statement loads: ``--restart`` for the first, else its
        FILE (relative to the deck), else the restart file of the output folder."""
        name = st.values.get("FILE")
        if first and self.restart_override is not None:
            return Path(self.restart_override)
        if name:
            path = Path(name)
            return path if path.is_absolute() else self.deck_dir / path
        return Path(out_path) / RESTART_NAME

    def do_restart(self, st, first):
        path = self.restart_file(st, first, self.out.path)
        self.load(st, path)
        self.stopped = False
        self.say(f"restarted from {path} at cycle {self.model.cycles} ({self.model.n} discs, "
                 f"{len(self.model.walls)} walls)")

    def do_stop(self, st):
        self.stop(f"{st.where}: STOP")

    def do_cycle(self, st):
        n = st.values["N"]
        if n < 0:
            raise DeckError(f"{st.where}: CYCLE: N must not be negative, got {n}")
        t0 = time.perf_counter()
        self.cycle(n)
        ndd, ndw = self.contacts_row("CYCLE")
        self.say(f"{n} cycles in {time.perf_counter() - t0:.3g} s; cycle {self.model.cycles}, "
                 f"time {self.model.time:.6g}; {ndd + ndw} non-zero contacts")
        if self.model.periodic:
            self.say_cell(self.cell_row("CYCLE"))

    def do_auto(self, st):
        v = st.values
        m = self.model
        note = None
        if m.max_discs is not None and v["N"] > m.max_discs - m.n:  # the model stops at NBALL; say so
            note = f"NBALL = {m.max_discs} allows only {max(m.max_discs - m.n, 0)} more discs"
        made = self.apply(st)
        if note:
            self.say(note)
        msg = f"{len(made)} of {v['N']} discs placed in {v['NTRY']} tries"
        if len(made):
            msg += f" (discs {made[0]} to {made[-1]})"
        self.say(msg)

    def do_form(self, st):
        v = st.values
        if v["NCOLS"] < 2 or v["NROWS"] < 1:
            raise DeckError(f"{st.where}: FORM: NCOLS must be at least 2 and NROWS at least 1, "
                            f"got {v['NCOLS']} and {v['NROWS']}")
        if v["RAD"] <= 0:
            raise DeckError(f"{st.where}: FORM: RAD must be positive, got {v['RAD']}")
        from balldem.model.packing import form_count

        count = form_count(v["NCOLS"], v["NROWS"])
        limit = self.model.max_discs
        if limit is not None and self.model.n + count > limit:  # checked before any array is made
            raise DeckError(f"{st.where}: FORM: {v['NCOLS']} x {v['NROWS']} makes {count} discs, but the limit "
                            f"NBALL = {limit} allows {limit - self.model.n} more ({self.model.n} exist)")
        too_many = memory_refusal(self.model.n + count)
        if too_many:  # after a RESTART the deck check did not know how many discs there are
            raise DeckError(f"{st.where}: FORM: {v['NCOLS']} x {v['NROWS']} makes {count} discs; {too_many}")
        if v["X0"] is None:
            x0, y0 = form_origin(self.model.width, self.model.height, v["NCOLS"], v["NROWS"], v["RAD"])
        else:
            x0, y0 = v["X0"], v["Y0"]
        made = self.model.form_packing(v["NCOLS"], v["NROWS"], v["ITYPE"], v["RAD"], x0=x0, y0=y0)
        self.say(f"{len(made)} discs created (discs {made[0]} to {made[-1]}), lower-left corner "
                 f"({x0:.6g}, {y0:.6g})")

    def do_return(self, st):
        self.model.reset_cycles()
        self.say("cycle counter set to zero; the next GO takes the original packing dimensions")

    def do_history(self, st):
        if st.values["ACTION"] == "RESET":
            self.out.history.rewind()
            self.say("history file rewound")
        else:
            self.state.history_interval = st.values["N"]
            self.outputs.attach(self.model)

    def _in_area(self, x, y, area):
        xl, xu, yl, yu = area
        if xl == xu == yl == yu == 0.0:
            return np.ones(np.shape(x), bool)
        return (x >= xl) & (x <= xu) & (y >= yl) & (y <= yu)

    def do_print(self, st):
        v = st.values
        area = (v["XL"], v["XU"], v["YL"], v["YU"])
        m = self.model
        if v["WHAT"] == "WALL":
            w = m.walls
            w = w[self._in_area(w["xc"], w["yc"], area)] if w.size else w
            cols = ("name", "xc", "yc", "angle_deg", "h1", "h2", "vx", "vy", "spin_deg", "type", "fx", "fy", "moment")
            rows = [[str(r["name"])] + [float(r[c]) if c != "type" else int(r[c]) for c in cols[1:]] for r in w]
            self.say(f"{len(rows)} walls")
        elif v["WHAT"] == "BALL":
            d = m.discs
            d = d[self._in_area(d["x"], d["y"], area)]
            cols = ("disc", "type", "x", "y", "radius", "rotation", "vx", "vy", "spin", "fx", "fy", "moment", "fixed")
            rows = []
            for r in d:
                fixed = "".join(f for f, k in (("x", "fix_x"), ("y", "fix_y"), ("s", "fix_spin")) if r[k]) or "-"
                rows.append([int(r["number"]), int(r["type"])] + [float(r[c]) for c in
                            ("x", "y", "radius", "rotation", "vx", "vy", "spin", "fx", "fy", "moment")] + [fixed])
            self.say(f"{len(rows)} discs at cycle {m.cycles}")
        else:
            c = m.contacts
            c = c[self._in_area(c["x"], c["y"], area)]
            wc = m.wall_contacts
            wc = wc[self._in_area(wc["x"], wc["y"], area)] if wc.size else wc
            cols = ("body1", "body2", "x", "y", "fn", "fs", "overlap", "sliding")
            rows = [[int(r["disc1"]), int(r["disc2"]), float(r["x"]), float(r["y"]), float(r["fn"]),
                     float(r["fs"]), float(r["overlap"]), bool(r["sliding"])] for r in c]
            rows += [[int(r["disc"]), "wall " + str(r["wall"]), float(r["x"]), float(r["y"]), float(r["fn"]),
                      float(r["fs"]), float(r["overlap"]), bool(r["sliding"])] for r in wc]
            nz = sum(1 for r in rows if r[4] != 0.0)
            self.say(f"{nz} non-zero contacts ({len(c)} disc-disc, {len(wc)} disc-wall in the area) at cycle {m.cycles}")
            self.contacts_row("PRINT CONT")
        if rows:
            self.say(format_table(cols, rows).rstrip())

    def do_dump(self, st):
        n1, n2 = st.values["N1"], st.values["N2"]
        n = self.model.n
        if not (1 <= n1 <= n2 <= n):
            raise DeckError(f"{st.where}: DUMP: needs 1 <= N1 <= N2 <= {n} (the number of discs), got {n1} {n2}")
        d = self.model.discs[n1 - 1:n2]
        cols = d.dtype.names
        rows = [[r[c].item() for c in cols] for r in d]
        self.state.dump_count += 1
        path = self.out.path / f"dump-{self.state.dump_count:03d}-c{self.model.cycles:07d}.csv"
        import csv

        with open(path, "w", newline="", encoding="utf-8") as fh:
            w = csv.writer(fh)
            w.writerow(cols)
            for r in rows:
                w.writerow([repr(x) if isinstance(x, float) else int(x) if isinstance(x, bool) else x for x in r])
        self.say(f"state of discs {n1} to {n2} at cycle {self.model.cycles} (also in {path.name})")
        self.say(format_table(cols, rows).rstrip())

    def do_plot(self, st):
        v = st.values
        if v["NCYCLES"] < 0:
            raise DeckError(f"{st.where}: PLOT: NCYCLES must not be negative, got {v['NCYCLES']}")
        self.state.plot_format = v["MEDIA"]
        self.state.plot_interval = v["NCYCLES"]
        path = self.plot()
        self.say(f"picture {path.relative_to(self.out.path)}" +
                 (f"; then every {v['NCYCLES']} cycles" if v["NCYCLES"] else ""))
        self.outputs.attach(self.model)

    def do_window(self, st):
        v = st.values
        win = (v["XL"], v["XU"], v["YL"], v["YU"])
        if win == (0.0, 0.0, 0.0, 0.0):
            self.state.window = None
        elif not (win[1] > win[0] and win[3] > win[2]):
            raise DeckError(f"{st.where}: WINDOW: needs XL < XU and YL < YU (or all zero), got "
                            f"{' '.join(map(str, win))}")
        else:
            self.state.window = list(win)

    def do_check(self, st):
        from balldem.measure import kinetic_energy, momentum

        ke = kinetic_energy(self.model) if self.model.n else 0.0
        px, py, lz = momentum(self.model) if self.model.n else (0.0, 0.0, 0.0)
        self.say(f"kinetic energy {ke:.6g}; momentum px {px:.6g}, py {py:.6g}; angular momentum {lz:.6g}")

    def do_go(self, st):
        v = st.values
        corners = [v["N1"], v["N2"], v["N3"], v["N4"]]
        if v["NCYCLES"] < 0:
            raise DeckError(f"{st.where}: GO: NCYCLES must not be negative, got {v['NCYCLES']}")
        self.check_discs(st, corners, "corner disc")
        m = self.model
        self.state.corners = corners
        if not m.boundary.has_box:
            raise DeckError(f"{st.where}: GO: {GO_NEEDS_BOUNDARY}")
        if m.cycles == 0 or self.state.reference is None:
            from balldem import measure

            w0, h0 = measure.sample_dimensions(m)
            how = "W between the side centre lines of the stress-controlled boundary"
            how += ", H between the plattens" if measure.boundary.platen_walls(m) is not None else ", H likewise"
            self.state.reference = [w0, h0]
            self.say(f"original packing {w0:.6g} wide, {h0:.6g} high ({how})")
        m.set_boundary_stress(v["HSTRESS"], v["VSTRESS"])
        self.cycle(v["NCYCLES"])
        self.state.go_count += 1
        row = self.measure()
        self.out.summary.write({"go": self.state.go_count, "ncycles": v["NCYCLES"], "hstress": v["HSTRESS"],
                                "vstress": v["VSTRESS"], **row})
        self.contacts_row("GO")
        self.say(f"cycle {m.cycles}: axial strain {row.get('axial_strain_pct', math.nan):.4f} %, "
                 f"stress ratio {row['stress_ratio']:.5g} (sigma_x {row['sigma_x']:.6g}, sigma_y {row['sigma_y']:.6g}), "
                 f"{row['disc_contacts'] + row['wall_contacts']} contacts")

    def _disc_list(self, st):
        if st.values["NUMBER"] == SPIN_ALL and st.name == "SPIN":
            return "all"
        self.check_discs(st, st.discs)
        return st.discs

    def do_horizontally(self, st):
        self.model.constrain_horizontally(self._disc_list(st))

    def do_vertically(self, st):
        self.model.constrain_vertically(self._disc_list(st))

    def do_spin(self, st):
        discs = self._disc_list(st)
        self.model.spin_constrain(discs)
        self.say("all discs held irrotational" if discs == "all" else f"{len(discs)} discs held irrotational")

    def do_platten(self, st):
        v = st.values
        corners = [v["I1"], v["I2"], v["I3"], v["I4"]]
        self.check_discs(st, corners, "corner disc")
        m = self.model
        if not m.boundary.horizontal.size:
            raise DeckError(f"{st.where}: PLATTEN: {PLATTEN_NEEDS_DISCS}")
        d = m.discs
        idx = np.asarray(corners) - 1
        itype = v["ITYPE"] if v["ITYPE"] is not None else int(d["type"][idx[0]])
        existing = set(m.walls["name"])
        for name in PLATEN_NAMES:
            if name in existing:
                raise DeckError(f"{st.where}: PLATTEN: a wall named {name} exists already")
        m.introduce_platens(v["CONSTS"], corners, itype, PLATEN_NAMES)
        w = m.walls
        yb, yt = float(w["yc"][-2]), float(w["yc"][-1])
        xc, half = float(w["xc"][-1]), float(w["h1"][-1])
        self.state.platens = list(PLATEN_NAMES)
        self.state.corners = corners
        self.say(f"plattens BOT at y = {yb:.6g} and TOP at y = {yt:.6g} (gap {yt - yb:.6g}), from x = "
                 f"{xc - half:.6g} to {xc + half:.6g}, type {itype}; they replace the vertically constrained "
                 f"discs; cell stress {v['CONSTS']} on the horizontally constrained discs")

    def do_record(self, st):
        n = st.values["N"]
        if n < 0:
            raise DeckError(f"{st.where}: RECORD: N must not be negative, got {n}")
        self.state.record_interval = n
        if n:
            self.out.record  # create the file now
        self.outputs.attach(self.model)

    # ------------------------------------------------------------------ balldem additions (issue 12)
    def refusal(self, st, exc, params) -> DeckError:
        """A model or generator error of a command without a table call, as the deck's
        message: the argument named by the error (``params``: API argument -> deck
        parameters), else :func:`deck_message`."""
        if isinstance(exc, InputError) and exc.argument in params and exc.reason is not None:
            text = f"{params[exc.argument]} {exc.reason}"
        else:
            text = deck_message(exc, st)
        return DeckError(f"{st.where}: {st.name}: {text}")

    def do_periodic(self, st):
        from balldem.model.model import Model

        v = self.started
        if v is None or self.model.n or len(self.model.walls):  # the deck check refuses it before the run
            raise DeckError(f"{st.where}: PERIODIC: must follow START directly")
        self.outputs.detach()
        self.model = Model(v["W"], v["H"], max_discs=v["NBALL"], max_walls=v["NWALL"], threads=self.threads,
                           periodic=True)
        self.outputs.attach(self.model)
        self.say(f"the working space is a periodic cell, {v['W']} x {v['H']} at the origin; it holds its shape "
                 "until CELL")

    CELL_COMPONENTS = (("xx", "CXX", "XX"), ("yy", "CYY", "YY"), ("xy", "CXY", "XY"))
    CELL_OPTIONS = (("GAIN", "gain"), ("TOLERANCE", "tolerance"), ("NWINDOW", "window"),
                    ("EMAX", "max_strain_rate"), ("SCALE", "stress_scale"))

    @classmethod
    def cell_arguments(cls, values) -> dict:
        """The keyword arguments of ``Model.set_cell_control`` that CELL's ``values`` are."""
        stress, rate = {}, {}
        for comp, mode, value in cls.CELL_COMPONENTS:
            if values.get(mode) is not None:
                (stress if values[mode] == "STRESS" else rate)[comp] = values[value]
        kw = {"stress": stress, "strain_rate": rate}
        for param, arg in cls.CELL_OPTIONS:
            if values.get(param) is not None:
                kw[arg] = values[param]
        return kw

    def do_cell(self, st):
        if not self.model.periodic:
            raise DeckError(f"{st.where}: CELL: {CELL_NEEDS_PERIODIC}")
        kw = self.cell_arguments(st.values)
        params = {arg: p for p, arg in self.CELL_OPTIONS}
        params.update({f"stress[{c!r}]": v for c, _, v in self.CELL_COMPONENTS})
        params.update({f"strain_rate[{c!r}]": v for c, _, v in self.CELL_COMPONENTS})
        try:
            self.model.set_cell_control(**kw)
        except InputError as exc:
            raise self.refusal(st, exc, params) from None
        c = self.model.cell.control()
        parts = [f"{k} stress {c['stress'][k]:.6g}" if k in c["stress"] else f"{k} strain rate {c['strain_rate'][k]:.6g}"
                 for k, _, _ in self.CELL_COMPONENTS]
        cap = "the default cap" if c["max_strain_rate"] is None else f"cap {c['max_strain_rate']:.6g}"
        self.say(f"cell control: {', '.join(parts)}; gain {c['gain']:.6g}, tolerance {c['tolerance']:.6g} for "
                 f"{c['window']} cycles, {cap}")

    def do_reach(self, st):
        v = st.values
        nmax, ncheck = v["NMAX"], v["NCHECK"] if v["NCHECK"] is not None else 100
        m = self.model
        if m.periodic:
            what, reached = "the cell's held stresses", (lambda: m.cell_reached)
        elif m.servo.active:
            what, reached = "the servo walls' stresses", m.servo_reached
        else:
            raise DeckError(f"{st.where}: REACH: {REACH_NEEDS_CONTROL}")
        if m.periodic and not m.cell.control()["stress"]:
            self.say("the cell holds no stress (every component of CELL is a strain rate, or there was no CELL): "
                     "there is no target to reach; no cycles run")
            return
        t0 = time.perf_counter()
        done = 0
        while not reached() and done < nmax:
            k = min(ncheck, nmax - done)
            self.cycle(k)
            done += k
        ndd, ndw = self.contacts_row("REACH")
        ok = reached()
        self.say(f"{what} {'reached their targets' if ok else 'did NOT reach their targets'} after {done} cycles "
                 f"({time.perf_counter() - t0:.3g} s); cycle {m.cycles}, time {m.time:.6g}; {ndd + ndw} non-zero "
                 "contacts" + ("" if ok else f" (at most NMAX = {nmax} cycles)"))
        if m.periodic:
            self.say_cell(self.cell_row("REACH"))
        else:
            stress = m.servo_stress()
            self.say("servo walls: " + ", ".join(f"{nm} {stress[nm]:.6g} (target {t:.6g})" for nm, t in zip(
                m.servo.names, m.servo.target)))

    def distribution(self, v, st=None):
        """GENERATE's radius distribution (:mod:`balldem.generate.distributions`); GRADING
        from the statement's table (:func:`balldem.deck.commands.grading_of`)."""
        from balldem.generate import LogNormal, UniformArea, UniformRadius

        if v["DIST"] == "GRADING":
            from balldem.deck.commands import grading_of

            return grading_of(st)
        return {"UNIFORM": UniformRadius, "AREA": UniformArea, "LOGNORMAL": LogNormal}[v["DIST"]](v["A"], v["B"])

    @staticmethod
    def generate_arguments(v) -> dict:
        """``random_placement``'s keyword arguments that GENERATE's values are (but the
        distribution)."""
        amount = v["AMOUNT"]
        kw = {"n": int(amount)} if amount >= 1 else {"solid_fraction": amount}
        kw.update(seed=v["ISEED"], type=v["ITYPE"])
        if v["XL"] is not None:
            kw["box"] = (v["XL"], v["YL"], v["XU"], v["YU"])
        if v["NTRY"] is not None:
            kw["max_tries"] = v["NTRY"]
        return kw

    def do_generate(self, st):
        from balldem.generate import PlacementShortfall, random_placement

        v = st.values
        m = self.model
        kw = self.generate_arguments(v)
        if "n" in kw:
            too_many = memory_refusal(m.n + kw["n"])
            if too_many:
                raise DeckError(f"{st.where}: GENERATE: AMOUNT = {kw['n']} discs; {too_many}")
        params = {"n": "AMOUNT", "solid_fraction": "AMOUNT", "seed": "ISEED", "type": "ITYPE",
                  "box": "XL XU YL YU", "distribution": "DIST A B", "rmin": "A", "rmax": "B", "median": "A",
                  "sigma": "B"}
        try:
            dist = self.distribution(v, st)
            placed = random_placement(m, dist, **kw)
        except PlacementShortfall as exc:
            raise DeckError(
                f"{st.where}: GENERATE: random placement stopped: disc {exc.placed + 1} of {exc.requested} "
                f"(radius {exc.radius:.6g}, largest first) found no room in NTRY = {exc.max_tries} tries; "
                f"{exc.placed} discs would fit, solid fraction {exc.solid_fraction:.4f} of the "
                f"{exc.target_solid_fraction:.4f} asked for; nothing was created.  Random placement jams near "
                "0.55: ask for less (a smaller AMOUNT) and compact (COMPACT), or raise NTRY") from None
        except InputError as exc:
            raise self.refusal(st, exc, params) from None
        except (ValueError, MemoryError):  # the placement's grid, cells of the largest diameter over the region
            raise DeckError(f"{st.where}: GENERATE: the discs (radii {dist.rmin:.6g} to {dist.rmax:.6g}) are too small "
                            "for the region: the placement's grid of cells one largest diameter wide does not fit "
                            "in memory; use larger discs or a smaller region") from None
        x0, y0, x1, y1 = placed.box
        self.say(f"{placed.n} discs placed (discs {placed.numbers[0]} to {placed.numbers[-1]}) in "
                 f"{x0:.6g} <= x <= {x1:.6g}, {y0:.6g} <= y <= {y1:.6g}: {dist.describe()}; radii "
                 f"{placed.r.min():.6g} to {placed.r.max():.6g}, solid fraction {placed.solid_fraction:.4f}, "
                 f"{placed.tries} tries" if placed.n else "no discs placed")

    def do_compact(self, st):
        from balldem.generate import expand_radii

        v = st.values
        kw = {"target_solid_fraction" if v["TARGET"] == "FRACTION" else "target_stress": v["VALUE"]}
        if v["MUC"] is not None:
            kw["compaction_friction"] = v["MUC"]
        if v["NRELAX"] is not None:
            kw["relax_cycles"] = v["NRELAX"]
        if v["TOL"] is not None:
            kw["tolerance"] = v["TOL"]
        params = {"target_solid_fraction": "VALUE", "target_stress": "VALUE", "compaction_friction": "MUC",
                  "relax_cycles": "NRELAX", "tolerance": "TOL"}
        t0 = time.perf_counter()
        try:
            res = expand_radii(self.model, **kw)
        except InputError as exc:
            raise self.refusal(st, exc, params) from None
        ndd, ndw = self.contacts_row("COMPACT")
        self.say(f"{res.message}{'' if res.reached else ' (NOT reached)'}: solid fraction {res.solid_fraction:.5g}, "
                 f"mean stress {res.mean_stress:.6g}, radii x {res.factor:.6g} in {res.steps} steps and "
                 f"{res.cycles} cycles ({time.perf_counter() - t0:.3g} s); unbalanced force ratio "
                 f"{res.unbalanced_ratio:.3g}; cycle {self.model.cycles}; {ndd + ndw} non-zero contacts")
        if self.model.periodic:
            self.cell_row("COMPACT")

    def do_fabric(self, st):
        from balldem.measure import fabric_tensor
        from balldem.measure.fabric import microstructure

        walls = bool(st.values["IWALL"])
        m = self.model
        ms = microstructure(m, walls=walls)
        fw = fabric_tensor(m, walls=walls, weighted=True)
        f, fa = ms.fabric, ms.forces
        row = {"cycle": m.cycles, "time": m.time, "walls": int(walls), "contacts": ms.contacts,
               "coordination": ms.coordination, "mechanical_coordination": ms.mechanical_coordination,
               "rattlers": ms.rattlers, "sliding_fraction": ms.sliding_fraction,
               "phi_xx": float(f.tensor[0, 0]), "phi_yy": float(f.tensor[1, 1]), "phi_xy": float(f.tensor[0, 1]),
               "anisotropy": f.anisotropy, "direction_deg": f.direction_deg,
               "weighted_anisotropy": fw.anisotropy, "weighted_direction_deg": fw.direction_deg,
               "a_n": fa.a_n, "theta_n_deg": fa.theta_n_deg, "a_t": fa.a_t, "theta_t_deg": fa.theta_t_deg,
               "stress_ratio_estimate": fa.stress_ratio_estimate, "force_chains": ms.force_chains,
               "force_chain_fraction": ms.force_chain_fraction}
        self.out.fabric.write(row)
        kind = "disc-disc and disc-wall" if walls else "disc-disc"
        self.say(f"fabric at cycle {m.cycles}: {ms.contacts} {kind} contacts carrying force, coordination "
                 f"{ms.coordination:.5g}, mechanical coordination {ms.mechanical_coordination:.5g} "
                 f"({ms.rattlers} rattlers), sliding fraction {ms.sliding_fraction:.4g}")
        self.say(format_table(("", "phi_xx", "phi_yy", "phi_xy", "anisotropy a", "direction_deg"), [
            ["contact normals", row["phi_xx"], row["phi_yy"], row["phi_xy"], f.anisotropy, f.direction_deg],
            ["force-weighted", float(fw.tensor[0, 0]), float(fw.tensor[1, 1]), float(fw.tensor[0, 1]),
             fw.anisotropy, fw.direction_deg]]).rstrip())
        self.say(f"force anisotropies a_n {fa.a_n:.5g} ({fa.theta_n_deg:.4g} deg), a_t {fa.a_t:.5g} "
                 f"({fa.theta_t_deg:.4g} deg); (s1 - s2)/(s1 + s2) from a, a_n, a_t: "
                 f"{fa.stress_ratio_estimate:.5g}; {ms.force_chains} force chains "
                 f"({ms.force_chain_fraction:.3g} of the discs)")


    def do_rose(self, st):
        from balldem.plot.rose import rose_diagram

        v = st.values
        s = self.state
        s.rose_count += 1
        path = self.out.plots / f"rose-{s.rose_count:04d}-c{self.model.cycles:07d}.{v['MEDIA']}"
        fig = rose_diagram(self.model, weighted=bool(v["IWEIGHT"]), walls=bool(v["IWALL"]))
        path.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(path, format=v["MEDIA"])
        self.say(f"rose diagram {path.relative_to(self.out.path)}")
