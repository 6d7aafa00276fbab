"""The output folder of a deck run (thesis 7.3.7, the output channels of BALL).

================  ================================  ======================================================
file              BALL channel                      contents
================  ================================  ======================================================
``log.txt``       2 output file                     echo of every command and what it did; PRINT/DUMP/CHECK tables
``contacts.csv``  3 total contacts                  non-zero contacts after each CYCLE, GO and PRINT CONT
``history.csv``   4 history                         every HISTORY REPEAT cycles: each wall's variables and forces
``summary.csv``   5 stress-ratio/strain summary     one row per GO
``plots/``        7 plot file                       the pictures of PLOT
``record.csv``    9 full record                     one row every RECORD cycles
``restart.npz``   10 restart                        exact restart file (STOP, end of deck, interruption)
``dump-*.csv``    —                                 DUMP: full state of discs
================  ================================  ======================================================

Channel 8 (wall force history) was an empty dummy file in BALL and is not written.
Columns, units and definitions: ``docs/deck/outputs.md``.  Every CSV row is
flushed when written, so the files are consistent whenever the run stops.
"""

from __future__ import annotations

import csv
import io
import json
import math
from pathlib import Path

RESTART_NAME = "restart.npz"

CONTACT_COLUMNS = ("cycle", "time", "source", "disc_contacts", "wall_contacts", "total_contacts")
HISTORY_COLUMNS = ("cycle", "time", "wall", "xc", "yc", "angle_deg", "vx", "vy", "spin_deg", "type",
                   "fx", "fy", "moment")
RECORD_COLUMNS = ("cycle", "time", "axial_strain_pct", "lateral_strain_pct", "volumetric_strain_pct",
                  "width", "height", "sigma_x", "sigma_y", "stress_ratio", "platen_force",
                  "disc_contacts", "wall_contacts", "contacts", "kinetic_energy")
SUMMARY_COLUMNS = ("go", "ncycles", "hstress", "vstress") + RECORD_COLUMNS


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


class RunFolder:
    """The files of one run; ``append`` continues the files of an earlier run (RESTART)."""

    def __init__(self, path, append=False, echo=None):
        self.path = Path(path)
        try:
            self.path.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            from balldem.errors import DeckError

            raise DeckError(f"{self.path}: cannot create the output folder ({exc.strerror or exc})") from None
        self.echo = echo
        self._log = open(self.path / "log.txt", "a" if append else "w", encoding="utf-8")
        self.contacts = CsvTable(self.path / "contacts.csv", CONTACT_COLUMNS, append)
        self.history = CsvTable(self.path / "history.csv", HISTORY_COLUMNS, append)
        self.summary = CsvTable(self.path / "summary.csv", SUMMARY_COLUMNS, append)
        self._write_definitions("summary", SUMMARY_COLUMNS)
        self._record = None
        self._append = append
        self.plots = self.path / "plots"

    @property
    def restart_path(self) -> Path:
        return self.path / RESTART_NAME

    @property
    def record(self) -> CsvTable:
        if self._record is None:  # only created when asked for (RECORD)
            self._record = CsvTable(self.path / "record.csv", RECORD_COLUMNS, self._append)
            self._write_definitions("record", RECORD_COLUMNS)
        return self._record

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

    def close(self):
        for t in (self.contacts, self.history, self.summary, self._record):
            if t is not None:
                t.close()
        if not self._log.closed:
            self._log.close()
