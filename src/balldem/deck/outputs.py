"""The output folder of a deck run (thesis 7.3.7, the output channels of BALL).

================  ================================  ======================================================
file              BALL channel                      contents
================  ================================  ======================================================
``log.txt``       2 output file                     echo of every command and what it did; PRINT/DUMP/CHECK tables
``contacts.csv``  3 total contacts                  non-zero contacts after each CYCLE, GO and PRINT CONT
``history.csv``   4 history                         every HISTORY REPEAT cycles: each wall's variables and forces
``summary.csv``   5 stress-ratio/strain summary     one row per GO
``plots/``        7 plot file                       the pictures of PLOT (and of ROSE)
``record.csv``    9 full record                     one row every RECORD cycles
``cell.csv``      —                                 periodic cell: after each CYCLE and REACH, every RECORD cycles
``fabric.csv``    —                                 one row per FABRIC
``restart.npz``   10 restart                        exact restart file (STOP, end of deck, interruption)
``dump-*.csv``    —                                 DUMP: full state of discs
================  ================================  ======================================================

Channel 8 (wall force history) was an empty dummy file in BALL and is not written.
Columns, units and definitions: ``docs/deck/outputs.md``.  Every CSV row is
flushed when written, so the files are consistent whenever the run stops.

One folder holds one run: :meth:`RunFolder.check` refuses a folder that is not
empty (unless ``overwrite``, which removes the earlier run's files first), except
for a run that continues, with RESTART, the run whose restart file the folder
holds (it appends).  The check changes nothing; the folder is written only when
:class:`RunFolder` is made, after the whole deck has been checked.  Temporary
files of an interrupted restart write (``.restart.npz.*.tmp``) are removed when a
run begins and ends.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
import stat
from pathlib import Path

from balldem.errors import DeckError

RESTART_NAME = "restart.npz"
TEMP_PATTERN = f".{RESTART_NAME}.*.tmp"  # balldem.atomic's temporary files of the restart file
LOG_NAME = "log.txt"
#: the files a run writes (removed by ``overwrite``), and the patterns of the numbered ones
OUTPUT_NAMES = (LOG_NAME, "contacts.csv", "history.csv", "summary.csv", "record.csv", "summary.columns.json",
                "record.columns.json", "cell.csv", "fabric.csv", RESTART_NAME)
OUTPUT_PATTERNS = ("dump-*.csv", "*.previous.csv")
PLOT_PATTERNS = ("plot-*.png", "plot-*.pdf", "plot-*.svg", "rose-*.png", "rose-*.pdf", "rose-*.svg")


def os_message(exc: OSError) -> str:
    """An OSError as a message naming the path: ``'R/log.txt: Is a directory'``."""
    text = exc.strerror or str(exc)
    return f"{exc.filename}: {text}" if exc.filename else text

CONTACT_COLUMNS = ("cycle", "time", "source", "disc_contacts", "wall_contacts", "total_contacts")
HISTORY_COLUMNS = ("cycle", "time", "wall", "xc", "yc", "angle_deg", "vx", "vy", "spin_deg", "type",
                   "fx", "fy", "moment")
RECORD_COLUMNS = ("cycle", "time", "axial_strain_pct", "lateral_strain_pct", "volumetric_strain_pct",
                  "width", "height", "sigma_x", "sigma_y", "stress_ratio", "stress_ratio_measured",
                  "stress_ratio_contacts", "stress_ratio_interior", "platen_force", "drag_ratio",
                  "disc_contacts", "wall_contacts", "contacts", "kinetic_energy")
SUMMARY_COLUMNS = ("go", "ncycles", "hstress", "vstress") + RECORD_COLUMNS
#: the periodic cell (PERIODIC, CELL): strains since the reference cell, the cell stress, the matrix h
CELL_COLUMNS = ("cycle", "time", "source", "strain_xx_pct", "strain_yy_pct", "strain_xy_pct", "volumetric_strain_pct",
                "sigma_xx", "sigma_yy", "sigma_xy", "stress_ratio", "h11", "h12", "h21", "h22", "reached",
                "contacts")
#: FABRIC: balldem.measure.fabric.microstructure and the force-weighted fabric
FABRIC_COLUMNS = ("cycle", "time", "walls", "contacts", "coordination", "mechanical_coordination", "rattlers",
                  "sliding_fraction", "phi_xx", "phi_yy", "phi_xy", "anisotropy", "direction_deg",
                  "weighted_anisotropy", "weighted_direction_deg", "a_n", "theta_n_deg", "a_t", "theta_t_deg",
                  "stress_ratio_estimate", "force_chains", "force_chain_fraction")


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ("nan" if math.isnan(v) else repr(v))
    return str(v)


class CsvTable:
    """A CSV file with a header row; appends to an existing file with the same header."""

    def __init__(self, path: Path, columns, append=False):
        self.path = Path(path)
        self.columns = tuple(columns)
        header = ",".join(self.columns)
        if append and self.path.is_file():
            with open(self.path, encoding="utf-8") as fh:
                first = fh.readline().rstrip("\r\n")
            if first == header:
                self._fh = open(self.path, "a", encoding="utf-8", newline="")
                self._writer = csv.writer(self._fh)
                return
            # another layout (another balldem version): keep the old rows under another name
            self.path.replace(self.path.with_name(self.path.stem + ".previous" + self.path.suffix))
        self._fh = open(self.path, "w", encoding="utf-8", newline="")
        self._writer = csv.writer(self._fh)
        self._writer.writerow(self.columns)
        self._fh.flush()

    def write(self, row: dict):
        self._writer.writerow([_cell(row.get(c)) for c in self.columns])
        self._fh.flush()

    def rewind(self):
        """Erase the rows, keep the header (HISTORY RESET)."""
        self._fh.seek(0)
        self._fh.truncate()
        self._writer.writerow(self.columns)
        self._fh.flush()

    def close(self):
        if not self._fh.closed:
            self._fh.close()


def format_table(columns, rows, floatfmt="{:.6g}") -> str:
    """An aligned text table (right-aligned numbers)."""
    def fmt(v):
        if isinstance(v, float):
            return floatfmt.format(v)
        if isinstance(v, (bool,)):
            return "yes" if v else "no"
        return str(v)

    cells = [[fmt(v) for v in r] for r in rows]
    widths = [max([len(str(c))] + [len(r[k]) for r in cells]) for k, c in enumerate(columns)]
    out = io.StringIO()
    out.write("  ".join(str(c).rjust(w) for c, w in zip(columns, widths)).rstrip() + "\n")
    for r in cells:
        out.write("  ".join(v.rjust(w) for v, w in zip(r, widths)).rstrip() + "\n")
    return out.getvalue()


def _is_temp(name: str) -> bool:
    return name.startswith(f".{RESTART_NAME}.") and name.endswith(".tmp")


def _earlier_outputs(path: Path):
    """The files of an earlier run in folder ``path`` (what ``overwrite`` removes)."""
    found = [path / n for n in OUTPUT_NAMES if os.path.lexists(path / n)]
    for pattern in OUTPUT_PATTERNS:
        found += sorted(path.glob(pattern))
    plots = path / "plots"
    if plots.is_dir():
        for pattern in PLOT_PATTERNS:
            found += sorted(plots.glob(pattern))
    return found


class RunFolder:
    """The files of one run; ``append`` continues the files of an earlier run (RESTART);
    ``overwrite`` removes an earlier run's files first (see :meth:`check`)."""

    def __init__(self, path, append=False, echo=None, overwrite=False):
        self.path = Path(path)
        self.check(self.path, append, overwrite)
        self.echo = echo
        self._log = None
        self._tables = []
        self._record = None
        self._cell = None
        self._fabric = None
        self._append = append
        self.plots = self.path / "plots"
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise DeckError(f"{self.path}: cannot create the output folder ({exc.strerror or exc})") from None
        self.remove_temporary()
        try:
            if overwrite and not append:
                for f in _earlier_outputs(self.path):
                    f.unlink()
                if self.plots.is_dir() and not any(self.plots.iterdir()):
                    self.plots.rmdir()
            self._log = open(self.path / LOG_NAME, "a" if append else "w", encoding="utf-8")
            self.contacts = self._table("contacts.csv", CONTACT_COLUMNS)
            self.history = self._table("history.csv", HISTORY_COLUMNS)
            self.summary = self._table("summary.csv", SUMMARY_COLUMNS)
            self._write_definitions("summary", SUMMARY_COLUMNS)
        except OSError as exc:
            self.close()
            raise DeckError(f"{os_message(exc)}: the run cannot write its output folder") from None

    @staticmethod
    def check(path, append=False, overwrite=False):
        """Refuse, changing nothing, an output folder that this run cannot use: one
        that cannot be made or written, whose outputs are folders, or that holds
        files while the run neither continues the run there (``append``) nor may
        replace it (``overwrite``).  Raises :class:`DeckError` naming the path."""
        path = Path(path)
        if os.path.lexists(path) and not path.is_dir():
            raise DeckError(f"{path}: the output folder is a file, not a folder")
        if not path.exists():
            parent = path.parent
            while not parent.exists() and parent != parent.parent:
                parent = parent.parent
            if not parent.is_dir():
                raise DeckError(f"{path}: cannot create the output folder: {parent} is a file, not a folder")
            if not os.access(parent, os.W_OK | os.X_OK):
                raise DeckError(f"{path}: cannot create the output folder: {parent} is not writable "
                                "(permission denied)")
            return
        if not os.access(path, os.W_OK | os.X_OK):
            raise DeckError(f"{path}: the output folder is not writable (permission denied)")
        for name in OUTPUT_NAMES:
            f = path / name
            if f.is_dir():
                raise DeckError(f"{f}: is a folder; the run writes its {name} there: remove it or give another --out")
        if append:
            return
        entries = sorted(e.name for e in os.scandir(path) if not _is_temp(e.name))
        if entries and not overwrite:
            names = ", ".join(entries[:5]) + (f" and {len(entries) - 5} more" if len(entries) > 5 else "")
            raise DeckError(f"{path}: the output folder is not empty (it holds {names}); it may hold another run, "
                            "whose outputs this run would mix with or destroy: give a new folder (--out), or "
                            "--overwrite (run_deck(..., overwrite=True)) to replace the earlier run's files")

    def _table(self, name, columns):
        t = CsvTable(self.path / name, columns, self._append)
        self._tables.append(t)
        return t

    def remove_temporary(self):
        """Remove temporary restart files left by an interrupted or killed write."""
        try:
            for e in os.scandir(self.path):
                if _is_temp(e.name) and e.is_file(follow_symlinks=False):
                    try:
                        os.unlink(e.path)
                    except FileNotFoundError:
                        pass
        except OSError:  # pragma: no cover - the folder is gone or unreadable: nothing to clean
            pass

    def same_mode(self, path):
        """Give ``path`` the permissions of the log (the mode files get under the
        umask: the restart file's temporary file was created private)."""
        try:
            mode = stat.S_IMODE(os.stat(self.path / LOG_NAME).st_mode)
            os.chmod(path, mode)
        except OSError:  # pragma: no cover - permissions we cannot change are not an error of the run
            pass

    @property
    def restart_path(self) -> Path:
        return self.path / RESTART_NAME

    @property
    def record(self) -> CsvTable:
        if self._record is None:  # only created when asked for (RECORD)
            self._record = self._table("record.csv", RECORD_COLUMNS)
            self._write_definitions("record", RECORD_COLUMNS)
        return self._record

    @property
    def cell(self) -> CsvTable:
        if self._cell is None:  # only in a periodic run
            self._cell = self._table("cell.csv", CELL_COLUMNS)
        return self._cell

    @property
    def fabric(self) -> CsvTable:
        if self._fabric is None:  # only created when asked for (FABRIC)
            self._fabric = self._table("fabric.csv", FABRIC_COLUMNS)
        return self._fabric

    def _write_definitions(self, name, columns):
        """``NAME.columns.json`` beside ``NAME.csv``: each column's definition and the
        conventions (:mod:`balldem.measure.record`)."""
        from balldem.measure.record import definitions

        extra = {"go": "GO number", "ncycles": "NCYCLES of the GO", "hstress": "HSTRESS of the GO",
                 "vstress": "VSTRESS of the GO"}
        text = definitions(columns, file=f"{name}.csv")
        data = json.loads(text)
        for k, v in extra.items():
            if k in data["columns"]:
                data["columns"][k] = v
        (self.path / f"{name}.columns.json").write_text(json.dumps(data, indent=1, ensure_ascii=False) + "\n",
                                                        encoding="utf-8")

    def log(self, text=""):
        for line in str(text).splitlines() or [""]:
            self._log.write(line + "\n")
            if self.echo is not None:
                self.echo(line)
        self._log.flush()

    def error(self, text):
        """Log an error line; a log that cannot be written does not hide the error."""
        try:
            self.log(text)
        except (OSError, ValueError):
            if self.echo is not None:
                self.echo(text)

    def close(self):
        """Close the files (every row is flushed already) and remove temporary files."""
        for f in [*self._tables, self._log]:
            if f is not None:
                try:
                    f.close()
                except OSError:  # pragma: no cover - nothing is buffered
                    pass
        self.remove_temporary()
