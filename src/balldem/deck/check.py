"""The checks of a deck that need no simulation, made while it is parsed, before
anything runs or any output is written.

Each statement's values are checked against their ranges where it is read
(:attr:`balldem.deck.commands.Param.check`, :attr:`balldem.deck.commands.Command.check`);
:class:`DeckCheck` follows what the deck has set up so far — the working space and
the limits of START, the number of discs (exact after FORM and CREATE, a range
after AUTO), the types and their properties, the walls, the stress-controlled
boundary — and refuses a statement that must fail when it runs: a disc number that
cannot exist, more discs or walls than NBALL or NWALL allow, a packing that cannot
fit in memory, a disc outside the working space, a type without the properties its
use needs, GO or PLATTEN without the constrained discs they load, ALTWALL of a wall
never defined.  Only certain failures are refused here (the run would stop there
anyway); what depends on positions — a corner that is not a corner, discs that
leave the working space, instability — is found when the deck runs.

A deck that begins with RESTART continues a state this check does not know, so
only the values of each statement are checked until START-like knowledge returns
(a RESTART after STOP in the same deck reloads the state just written, which the
check still knows).
"""

from __future__ import annotations

import os

from balldem.deck import commands as C
from balldem.errors import DeckError

#: memory one disc needs in the model: its arrays, its share of the contact lists
#: and force buffers (``Model.nbytes`` per disc of a packing is about 280 bytes)
BYTES_PER_DISC = 300
PLATEN_NAMES = ("BOT", "TOP")
CYCLE_PROPERTIES = ("radius", "density", "normal_stiffness", "shear_stiffness")
WALL_PROPERTIES = ("normal_stiffness", "shear_stiffness")


def available_memory() -> int | None:
    """Bytes this process may use at most: the physical memory, or less when an
    address-space limit (``ulimit -v``) is set; None where neither is known."""
    sizes = []
    try:
        sizes.append(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        pass
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
        if soft not in (resource.RLIM_INFINITY, -1) and soft > 0:
            sizes.append(soft)
    except (ImportError, ValueError, OSError):  # pragma: no cover - not POSIX
        pass
    return min(sizes) if sizes else None


def _bytes(n: float) -> str:
    for unit in ("bytes", "kB", "MB", "GB", "TB", "PB"):
        if n < 1000 or unit == "PB":
            return f"{n:.3g} {unit}" if unit != "bytes" else f"{int(n)} bytes"
        n /= 1000.0
    return f"{n:.3g} PB"  # pragma: no cover


def memory_refusal(discs: int) -> str | None:
    """Why ``discs`` discs in all cannot be held in memory (None when they can)."""
    memory = available_memory()
    need = discs * BYTES_PER_DISC
    if memory is None or need <= memory:
        return None
    return (f"{discs} discs in all would need about {_bytes(need)} of memory ({BYTES_PER_DISC} bytes per "
            f"disc), more than the {_bytes(memory)} this machine allows")


class DeckCheck:
    """Follows a deck statement by statement (``check(statement)``) and raises
    :class:`DeckError` at the first statement that cannot run."""

    def __init__(self, file: str = "<deck>"):
        self.file = file
        self.known = False  # is the state below known (after START), or not (after RESTART)?
        self.previous = None

    # ------------------------------------------------------------------ state
    def _start(self, v):
        self.known = True
        self.width, self.height = v["W"], v["H"]
        self.nball, self.nwall = v["NBALL"], v["NWALL"]
        self.lo = self.hi = 0  # the number of discs lies in lo..hi (equal unless AUTO ran)
        self.types: dict[int, set] = {}  # type -> the properties defined
        self.disc_types: set[int] = set()  # types certainly used by discs
        self.walls: list[str] = []
        self.wall_types: list[int | None] = []  # None: not known here (PLATTEN without ITYPE)
        self.horizontal = self.vertical = self.platens = False
        self.periodic = self.servo = False

    def fail(self, st, message):
        raise DeckError(f"{st.where}: {st.name}: {message}")

    @property
    def exact(self) -> bool:
        return self.known and self.lo == self.hi

    def _disc(self, st, d, what="disc"):
        if d < 1:
            self.fail(st, f"{what} {d} does not exist; discs are numbered from 1")
        if not self.known:
            return
        if self.exact and d > self.lo:
            self.fail(st, f"{what} {d} does not exist; discs are numbered 1 to {self.lo}" if self.lo else
                      f"{what} {d} does not exist; there are no discs yet")
        if d > self.hi:
            self.fail(st, f"{what} {d} does not exist; there are at most {self.hi} discs (AUTO places up to "
                          "N discs)")

    def _require(self, st, t, names, used_by):
        """The type-property check of :meth:`balldem.model.materials.TypeTable.require`."""
        if t is None or not self.known:
            return
        defined = tuple(sorted(self.types))
        have = self.types.get(t)
        missing = list(names) if have is None else [n for n in names if n not in have]
        if missing:
            self.fail(st, C.missing_properties(t, missing, used_by, defined)
                      or f"type {t} lacks {', '.join(missing)}")

    def _room(self, st, extra):
        if self.known and self.nball is not None and self.lo + extra > self.nball:
            exist = f"{self.lo} exist" if self.exact else f"at least {self.lo} exist"
            self.fail(st, f"cannot create {extra} more disc(s): the limit NBALL = {self.nball} discs would be "
                          f"exceeded ({exist})")

    def _memory(self, st, extra, lead=""):
        text = memory_refusal((self.lo if self.known else 0) + extra)
        if text:
            self.fail(st, lead + text)

    def _cycling(self, st):
        """What the model checks before the first cycle (``Stepper.prepare``)."""
        if not self.known:
            return
        if self.hi == 0:
            self.fail(st, "there are no discs to cycle")
        for t in sorted(self.disc_types):
            self._require(st, t, CYCLE_PROPERTIES, "disc")
        for name, t in zip(self.walls, self.wall_types):
            self._require(st, t, WALL_PROPERTIES, f"wall {name}")

    def _new_wall(self, st, name, t):
        key = str(name).strip().upper()
        if key in self.walls:
            self.fail(st, f"a wall named {key!r} already exists; use ALTWALL to change it")
        if self.nwall is not None and len(self.walls) >= self.nwall:
            self.fail(st, f"cannot define wall {key!r}: the limit NWALL = {self.nwall} walls is reached")
        self.walls.append(key)
        self.wall_types.append(t)

    # ------------------------------------------------------------------ statements
    def __call__(self, st):
        if st.name == "PERIODIC" and (self.previous is None or self.previous.name != "START"):
            after = f"it follows {self.previous.name}" if self.previous is not None else "it comes first"
            self.fail(st, f"must follow START directly (the cell is decided before anything is in it); {after}")
        if self.known and self.periodic and st.name in PERIODIC_REFUSED:
            if not (st.name in ("XGRAVITY", "YGRAVITY") and not st.values[st.command.params[0].name]) and not (
                    st.command.form == "list" and not st.values["NUMBER"]):
                self.fail(st, f"a periodic cell has no {PERIODIC_REFUSED[st.name]} (PERIODIC): its sides are "
                              "periodic and its stress is held by CELL")
        handler = getattr(self, "do_" + st.name.lower(), None)
        if handler is not None and (self.known or st.name in ("START", "RESTART")):
            handler(st, st.values)
        elif handler is not None:
            self.unknown(st, st.values)
        self.previous = st

    def unknown(self, st, v):
        """After a RESTART from a file: only what needs no knowledge of the state."""
        if st.command.form == "list" and not (st.name == "SPIN" and v["NUMBER"] == C.SPIN_ALL):
            for d in st.discs:
                self._disc(st, d)
        if st.name == "FORM":
            self._memory(st, _form_count(v), _form_lead(v))
        if st.name == "DUMP":
            self.do_dump(st, v)

    def do_start(self, st, v):
        self._start(v)

    def do_restart(self, st, v):
        # after STOP without a file: the state just written, which is still the one followed here
        if not (self.previous is not None and self.previous.name == "STOP" and not v.get("FILE")):
            self.known = False

    def do_radius(self, st, v):
        self.types.setdefault(v["ITYPE"], set()).add("radius")

    def _property(prop):
        def do(self, st, v):
            self.types.setdefault(v["ITYPE"], set()).add(prop)
        return do

    do_density = _property("density")
    do_normalstiffness = _property("normal_stiffness")
    do_shearstiffness = _property("shear_stiffness")
    do_friction = _property("friction")
    do_cohesion = _property("cohesion")

    def do_create(self, st, v):
        t = v["ITYPE"]
        self._require(st, t, ("radius",), "disc")
        x, y = v["X"], v["Y"]
        if not (0 <= x <= self.width and 0 <= y <= self.height):
            self.fail(st, f"disc centre ({x!r}, {y!r}) is outside the working space "
                          f"0 ≤ x ≤ {self.width}, 0 ≤ y ≤ {self.height}")
        self._room(st, 1)
        self._memory(st, 1)
        self.lo += 1
        self.hi += 1
        self.disc_types.add(t)

    def do_form(self, st, v):
        count = _form_count(v)
        if self.nball is not None and self.lo + count > self.nball:
            n = self.lo
            exist = f"({n} exist)" if self.exact else f"(at least {n} exist)"
            self.fail(st, f"{v['NCOLS']} x {v['NROWS']} makes {count} discs, but the limit NBALL = {self.nball} "
                          f"allows {self.nball - n} more {exist}")
        self._memory(st, count, _form_lead(v))
        self.types.setdefault(v["ITYPE"], set()).add("radius")
        self.lo += count
        self.hi += count
        self.disc_types.add(v["ITYPE"])

    def do_auto(self, st, v):
        t = v["ITYPE"] if v["ITYPE"] is not None else 1
        self._require(st, t, ("radius",), "disc")
        most = min(v["N"], v["NTRY"])
        if self.nball is not None:
            most = min(most, max(self.nball - self.lo, 0))
        self._memory(st, most, f"AUTO may place up to {most} discs; ")
        self.hi = self.hi + most if self.nball is None else min(self.hi + most, self.nball)

    def do_defwall(self, st, v):
        self._new_wall(st, v["NAME"], v["ITYPE"])

    def do_altwall(self, st, v):
        key = str(v["NAME"]).strip().upper()
        if key not in self.walls:
            self.fail(st, f"no wall named {v['NAME']!r}; walls defined: {', '.join(self.walls) or 'none'}")
        self.wall_types[self.walls.index(key)] = v["ITYPE"]

    def do_periodic(self, st, v):
        self.periodic = True

    def do_cell(self, st, v):
        if not self.periodic:
            self.fail(st, CELL_NEEDS_PERIODIC)

    def do_reach(self, st, v):
        if not (self.periodic or self.servo):
            self.fail(st, REACH_NEEDS_CONTROL)
        if v["NMAX"] > 0:
            self._cycling(st)

    def do_generate(self, st, v):
        t = v["ITYPE"]
        self._require(st, t, ("density",), "disc")
        if t in self.disc_types:
            self.fail(st, f"type {t} has discs already; GENERATE gives its type the smallest radius placed, so it "
                          "needs a type of its own (another ITYPE)")
        if v["XL"] is not None and not (0 <= v["XL"] and v["XU"] <= self.width and 0 <= v["YL"]
                                        and v["YU"] <= self.height):
            self.fail(st, f"the region {v['XL']!r} <= x <= {v['XU']!r}, {v['YL']!r} <= y <= {v['YU']!r} must lie in "
                          f"the working space 0 <= x <= {self.width}, 0 <= y <= {self.height}")
        amount = v["AMOUNT"]
        if amount >= 1:
            count = int(amount)
            self._room(st, count)
            self._memory(st, count, f"AMOUNT = {count} discs; ")
            self.lo += count
            self.hi += count
        else:  # as many as fill the fraction: at most its area over the smallest disc's
            from balldem.errors import InputError
            from balldem.generate import LogNormal

            try:
                if v["DIST"] == "GRADING":
                    rmin = C.grading_of(st).rmin
                else:
                    rmin = LogNormal(v["A"], v["B"]).rmin if v["DIST"] == "LOGNORMAL" else v["A"]
            except InputError as exc:
                self.fail(st, f"DIST A B: {exc}")
            w = (v["XU"] - v["XL"]) if v["XL"] is not None else self.width
            h = (v["YU"] - v["YL"]) if v["XL"] is not None else self.height
            most = int(amount * w * h / (3.141592653589793 * rmin * rmin)) + 1
            self._memory(st, most, f"AMOUNT = {amount!r} of the region may need up to {most} discs; ")
            self.hi = self.hi + most if self.nball is None else min(self.hi + most, self.nball)
            if self.nball is not None and self.lo >= self.nball:
                self._room(st, 1)
        self.types.setdefault(t, set()).add("radius")
        self.disc_types.add(t)

    def do_compact(self, st, v):
        self._cycling(st)

    def do_servo(self, st, v):
        from balldem.model.servo import DEFAULT_WALLS

        self.servo = True
        if not self.known:  # after RESTART from a file: its walls are not followed here
            return
        if not any(all(n in self.walls for n in names) for names in DEFAULT_WALLS):
            sets = " or ".join(" ".join(names) for names in DEFAULT_WALLS)
            self.fail(st, f"needs the four walls {sets} (defined by DEFWALL before it); walls defined: "
                          f"{', '.join(self.walls) or 'none'}")

    def _list(self, st, v):
        for d in st.discs:
            self._disc(st, d)
        return v["NUMBER"] > 0

    def do_horizontally(self, st, v):
        self.horizontal = self._list(st, v)

    def do_vertically(self, st, v):
        self.vertical = self._list(st, v)

    def do_spin(self, st, v):
        if v["NUMBER"] != C.SPIN_ALL:
            self._list(st, v)

    def do_dump(self, st, v):
        n1, n2 = v["N1"], v["N2"]
        if self.exact and not n1 <= n2 <= self.lo:
            self.fail(st, f"needs 1 <= N1 <= N2 <= {self.lo} (the number of discs), got {n1} {n2}")
        if not n1 <= n2:
            self.fail(st, f"needs 1 <= N1 <= N2, got {n1} {n2}")
        if self.known and n2 > self.hi:
            self.fail(st, f"needs N2 <= {self.hi} (there are at most {self.hi} discs), got {n2}")

    def do_cycle(self, st, v):
        if v["N"] > 0:
            self._cycling(st)

    def do_go(self, st, v):
        for k in ("N1", "N2", "N3", "N4"):
            self._disc(st, v[k], "corner disc")
        if not (self.horizontal and (self.vertical or self.platens)):
            self.fail(st, GO_NEEDS_BOUNDARY)
        if v["NCYCLES"] > 0:
            self._cycling(st)

    def do_platten(self, st, v):
        for k in ("I1", "I2", "I3", "I4"):
            self._disc(st, v[k], "corner disc")
        if not self.horizontal:
            self.fail(st, PLATTEN_NEEDS_DISCS)
        for name in PLATEN_NAMES:
            if name in self.walls:
                self.fail(st, f"a wall named {name} exists already")
        self._require(st, v["ITYPE"], WALL_PROPERTIES, "platen")
        for name in PLATEN_NAMES:
            self._new_wall(st, name, v["ITYPE"])
        self.platens = True
        self.vertical = False


def _form_lead(v) -> str:
    return f"{v['NCOLS']} x {v['NROWS']} makes {_form_count(v)} discs; "


def _form_count(v) -> int:
    from balldem.model.packing import form_count

    return form_count(v["NCOLS"], v["NROWS"])


GO_NEEDS_BOUNDARY = ("there is no stress-controlled boundary to load: GO needs HORIZONTALLY CONSTRAINED DISCS and "
                     "VERTICALLY CONSTRAINED DISCS (or PLATTEN) first (thesis 7.3.2)")
CELL_NEEDS_PERIODIC = "there is no periodic cell to control: CELL needs PERIODIC directly after START"
REACH_NEEDS_CONTROL = ("there is no control with a target to reach: REACH needs CELL (in a periodic cell) or SERVO "
                       "before it")
#: commands refused in a periodic cell, with what the cell has not
PERIODIC_REFUSED = {"DEFWALL": "walls", "PLATTEN": "platens", "SERVO": "servo-controlled walls",
                    "HORIZONTALLY": "stress-controlled boundary discs", "VERTICALLY": "stress-controlled boundary discs",
                    "GO": "stress-controlled boundary (GO loads constrained discs; use CELL and CYCLE)",
                    "XGRAVITY": "gravity", "YGRAVITY": "gravity"}
PLATTEN_NEEDS_DISCS = ("there are no horizontally constrained discs to keep the cell stress CONSTS on: PLATTEN "
                       "needs HORIZONTALLY CONSTRAINED DISCS first (thesis 7.3.2)")
