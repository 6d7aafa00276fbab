"""The command table of the BALL deck language (thesis appendix B, ch. 7.3).

One entry per command: its word, its parameters with their Fortran types
(names beginning with I–N are integers, the others reals, as appendix B says),
the thesis section, a description and an example.  The parser reads decks with
this table and ``docs/deck/commands.md`` is generated from it
(``python -m balldem.deck.reference``), so the two cannot drift apart.

A command that is one call of the :class:`balldem.Model` API has a :class:`Call`:
which method (or property) and which of its arguments each deck parameter is.
The interpreter applies it as it stands (``Call.apply``); only commands with
logic of their own have a ``do_*`` method in :mod:`balldem.deck.interpreter`.
The same mapping names a deck parameter in the deck's messages when the model
refuses an argument (:attr:`balldem.errors.InputError.argument`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Call:
    """A command as one call of the :class:`balldem.Model` API.

    method: the method name, or the property name when ``attribute`` is true
    (then the one argument is assigned to it); args: (deck parameter, API
    argument) pairs, in the order of the call; a value left out of the deck (an
    optional parameter, ``None``) is not passed, so the API's default applies.
    report: ``report(model, values, result)`` gives a line for the run's log after
    the call, or is ``None``.
    """

    method: str
    args: tuple[tuple[str, str], ...] = ()
    attribute: bool = False
    report: Callable | None = None

    def groups(self) -> dict:
        """API argument -> the deck parameters passed as it, in order: one parameter
        passes its value; several (``stress`` from SX and SY) pass the tuple of
        their values."""
        out: dict[str, list[str]] = {}
        for param, arg in self.args:
            out.setdefault(arg, []).append(param)
        return out

    def keywords(self, values) -> dict:
        kw = {}
        for arg, params in self.groups().items():
            given = [values.get(p) for p in params]
            if all(v is None for v in given):
                continue
            kw[arg] = given[0] if len(params) == 1 else tuple(given)
        return kw

    def apply(self, model, values):
        """Make the call on ``model`` with the deck's ``values``; returns its result."""
        kw = self.keywords(values)
        if self.attribute:
            (value,) = kw.values()
            setattr(model, self.method, value)
            return value
        return getattr(model, self.method)(**kw)

    def parameter(self, argument: str) -> str | None:
        """The deck parameter passed as API argument ``argument`` (None if none is)."""
        params = self.groups().get(argument)
        return None if params is None else " ".join(params)

    def python(self) -> str:
        if self.attribute:
            return f"model.{self.method} = {self.args[0][0]}"
        args = (f"{arg}={ps[0]}" if len(ps) == 1 else f"{arg}=({', '.join(ps)})" for arg, ps in self.groups().items())
        return f"model.{self.method}({', '.join(args)})"


def _call(method, *, attribute=False, report=None, **args):
    """``_call("set_type", ITYPE="type", R="radius")``: deck parameter=API argument."""
    return Call(method, tuple(args.items()), attribute, report)


#: the ranges a parameter may be restricted to (Param.check): the text in the
#: reference, the test, and the reason of the message when the value is outside
CHECKS = {
    "positive": ("> 0", lambda v: v > 0, "must be positive"),
    "nonnegative": ("≥ 0", lambda v: v >= 0, "must not be negative"),
    "min0": ("≥ 0", lambda v: v >= 0, "must be at least 0"),
    "min1": ("≥ 1", lambda v: v >= 1, "must be at least 1"),
    "min2": ("≥ 2", lambda v: v >= 2, "must be at least 2"),
    "flag": ("0 or 1", lambda v: v in (0, 1), "must be 0 or 1"),
    "below1": ("0 < G < 1", lambda v: 0 < v < 1, "must be between 0 and 1 (both excluded)"),
    "fraction": ("0 < F ≤ 1", lambda v: 0 < v <= 1,
                 lambda v: "must be positive" if v <= 0 else "must not exceed 1 (a fraction of the critical step)"),
}


@dataclass(frozen=True)
class Param:
    """One parameter: its name, its kind (``int``, ``real``, ``name``, ``media``,
    ``word``), its description, the words it may be (``choices``) and the range of
    values allowed (``check``, a key of :data:`CHECKS`), which the parser checks
    before anything runs."""

    name: str
    kind: str  # "int", "real", "name", "media", "word"
    doc: str = ""
    choices: tuple[str, ...] = ()
    check: str = ""

    @property
    def type_word(self) -> str:
        word = {"int": "integer", "real": "real", "name": "name", "media": "integer or word",
                "word": "word"}[self.kind]
        return f"{word} {CHECKS[self.check][0]}" if self.check else word

    def refusal(self, value) -> str | None:
        """Why ``value`` is not allowed (``"must be positive, got -1.0"``), or None."""
        if not self.check or value is None:
            return None
        _, ok, reason = CHECKS[self.check]
        if ok(value):
            return None
        return f"{reason(value) if callable(reason) else reason}, got {value!r}"


@dataclass(frozen=True)
class Command:
    name: str  # canonical word
    summary: str
    section: str
    params: tuple[Param, ...] = ()
    optional: int = 0  # how many trailing params may be left out
    form: str = "fixed"  # fixed | start | restart | list | history | print
    aliases: tuple[str, ...] = ()
    title_words: tuple[str, ...] = ()  # words allowed after the command word on its line
    doc: str = ""
    example: str = ""
    python: str = ""
    extension: bool = False  # not in BALL: a balldem addition
    counts: tuple[int, ...] = ()  # allowed numbers of values, when not every count in between is
    call: Call | None = None  # the API call the command is, when it is one (python is then derived from it)
    check: Callable | None = None  # check(values) -> why the values do not go together, or None
    table: Callable | None = None  # table(values) -> (rows, column names) of a table on the lines after, or None

    def __post_init__(self):
        if self.call is not None:
            if self.python:
                raise ValueError(f"{self.name}: give call or python, not both (python is derived from call)")
            object.__setattr__(self, "python", self.call.python())

    @property
    def key(self) -> str:
        return self.name[:4]

    @property
    def words(self) -> tuple[str, ...]:
        return (self.name,) + self.aliases

    def signature(self) -> str:
        names = [p.name for p in self.params]
        if self.optional:
            req = names[: len(names) - self.optional]
            opt = names[len(names) - self.optional:]
            return " ".join(req + [f"[{' '.join(opt)}]"])
        return " ".join(names)

    @property
    def required(self) -> int:
        return len(self.params) - self.optional

    def matches(self, word: str) -> bool:
        """BALL compared the first four letters; a longer word must still spell the command."""
        w = word.upper()
        if len(self.name) < 4:  # GO
            return w == self.name
        if len(w) < 4 or w[:4] != self.key:
            return False
        return any(full.startswith(w) for full in self.words)


def _p(name, kind, doc="", choices=(), check=""):
    return Param(name, kind, doc, tuple(choices), check)


ITYPE = _p("ITYPE", "int", "type number (any positive integer)", check="min1")
SPIN_ALL = 9999  # SPIN CONSTRAINED DISCS 9999: every disc


def _box(v):
    if not v["XU"] > v["XL"]:
        return f"XU must be greater than the left edge of the box ({v['XL']!r}), got {v['XU']!r}"
    if not v["YU"] > v["YL"]:
        return f"YU must be greater than the bottom edge of the box ({v['YL']!r}), got {v['YU']!r}"
    return None


def _wall_length(v):
    if v["H1"] + v["H2"] <= 0:
        return (f"wall {str(v['NAME']).strip().upper()!r} has zero length (H1 = {v['H1']!r}, H2 = {v['H2']!r}); "
                "H1 + H2 must be positive")
    return None


def _damping(v):
    if v["LMIN"] > 0 and v["FMIN"] == 0 and (v["IM"] == 0 or v["IK"] == 0):
        return "FMIN must be positive when damping is on (LMIN > 0 and IM or IK 0)"
    return None


def _window(v):
    win = (v["XL"], v["XU"], v["YL"], v["YU"])
    if win != (0.0, 0.0, 0.0, 0.0) and not (win[1] > win[0] and win[3] > win[2]):
        return f"needs XL < XU and YL < YU (or all zero), got {' '.join(map(str, win))}"
    return None

_CELL_MODES = ("STRESS", "RATE")
#: GENERATE's distributions: the word and the class of balldem.generate that it is
_DISTRIBUTIONS = ("UNIFORM", "AREA", "LOGNORMAL", "GRADING")
#: the most rows of GENERATE GRADING's table
GRADING_MAX_ROWS = 10_000
#: GENERATE GRADING's table: one row a line
GRADING_COLUMNS = ("SIZE", "PASSING")


def _cell_values(v):
    held = [v[k] for c, k in (("CXX", "XX"), ("CYY", "YY"), ("CXY", "XY")) if v.get(c) == "STRESS"]
    if held and all(h == 0 for h in held) and v.get("SCALE") is None:
        return ("every held stress is 0: give SCALE, the stress TOLERANCE is a fraction of (CXX XX CYY YY "
                "CXY XY GAIN TOLERANCE NWINDOW EMAX SCALE)")
    return None


def _grading_table(v):
    """GENERATE GRADING: A rows of SIZE PASSING follow, one a line."""
    if v.get("DIST") != "GRADING":
        return None
    return int(v["A"]), GRADING_COLUMNS


def grading_of(st):
    """GENERATE GRADING's distribution: :class:`balldem.generate.Grading` of the
    statement's table (percent passing; sizes radii for B = 1, diameters for B = 2)."""
    from balldem.generate import Grading

    sizes = [row[0] for row in st.table]
    passing = [row[1] for row in st.table]
    return Grading(sizes, passing, size="radius" if st.values["B"] == 1 else "diameter", percent=True)


def _generate_values(v):
    if v["DIST"] == "GRADING":
        if v["A"] != int(v["A"]) or not 2 <= v["A"] <= GRADING_MAX_ROWS:
            return (f"GRADING: A (the number of rows of the table) must be a whole number from 2 to "
                    f"{GRADING_MAX_ROWS}, got {v['A']!r}")
        if v["B"] not in (1, 2):
            return f"GRADING: B must be 1 (the table's sizes are radii) or 2 (diameters), got {v['B']!r}"
    if v["DIST"] in ("UNIFORM", "AREA") and not v["B"] > v["A"]:
        return f"{v['DIST']}: B (the largest radius) must be greater than A (the smallest), got A = {v['A']!r}, " \
               f"B = {v['B']!r}"
    amount = v["AMOUNT"]
    if amount >= 1 and amount != int(amount):
        return f"AMOUNT must be a whole number of discs (1 or more) or a solid fraction below 1, got {amount!r}"
    if amount >= 1 and amount > 100_000_000:
        return f"AMOUNT = {amount!r} discs is too many (at most 100000000 in one GENERATE)"
    if v["XL"] is not None:
        box = _box(v)
        if box:
            return box
    return None


def _compact_values(v):
    if v["TARGET"] == "FRACTION" and not v["VALUE"] < 1:
        return f"a solid fraction must be below 1, got VALUE = {v['VALUE']!r}"
    if v["TOL"] is not None and v["TARGET"] == "STRESS" and not v["TOL"] < 1:
        return f"TOL is relative for STRESS and must be below 1, got {v['TOL']!r}"
    return None


COMMANDS: tuple[Command, ...] = (
    Command(
        "START", "begin a new run: the working space and the limits", "appendix B; 6.2",
        (_p("W", "real", "width of the working space (x)", check="positive"),
         _p("H", "real", "height of the working space (y)", check="positive"),
         _p("NBOX", "int", "number of grid boxes BALL would use (see below)", check="min0"),
         _p("NBALL", "int", "maximum number of discs", check="min0"),
         _p("NWALL", "int", "maximum number of walls", check="min0")),
        form="start",
        doc="Must be the first command (or RESTART).  The line after the parameters is the heading "
            "of the run (any characters), echoed in the log and in plot titles.  NBALL and NWALL are "
            "kept as limits: creating more discs or walls stops the run with a message naming the "
            "limit.  NBOX is BALL's grid size; balldem chooses its neighbour grid automatically "
            "(cells of 2·r_max + skin, which is always sensible for speed), so NBOX only sets the "
            "grid drawn on plots (about NBOX square boxes over the working space).",
        example="START\n20.0 20.0 100 50 4\n18 DISC VALIDATION TEST",
        python="model = balldem.Model(W, H, max_discs=NBALL, max_walls=NWALL)"),
    Command(
        "RESTART", "continue a run from a restart file", "appendix B; 7.2.2; 7.3.7",
        (_p("FILE", "word", "restart file (default: restart.npz in the run's output folder)"),),
        optional=1, form="restart",
        doc="Instead of START.  Loads the exact state written by STOP (or at the end or interruption "
            "of a run): the model and the deck's own settings (history and plot intervals, window, "
            "GO strain reference, platens, record interval).  The run continues bit-identically to "
            "one that never stopped.  FILE may follow on the same line or on the next one (one word "
            "that is not a command); a relative FILE is taken relative to the deck; "
            "`balldem run DECK --restart FILE` overrides it.  Files of another format version are "
            "refused.  RESTART may also follow a STOP inside one deck: the run is reloaded from the "
            "restart file just written (like BALL's sequence of jobs).",
        example="RESTART\nrun1/restart.npz",
        python="model = balldem.Model.load(path)"),
    Command(
        "STOP", "end the run and write the restart file", "appendix B; 7.3.7",
        doc="Writes `restart.npz` into the run's output folder (atomically, so a crash while writing "
            "leaves the previous one intact) and ends the run; the log says so.  Only RESTART may "
            "follow.  A deck that ends without STOP is stopped the same way.",
        example="STOP", python="model.save(out / 'restart.npz')"),
    Command(
        "RADIUS", "radius of a type", "appendix B",
        (_p("R", "real", "radius (length)", check="positive"), ITYPE),
        doc="Discs of this type created later get this radius; existing discs of the type change too.",
        example="RADIUS\n1.0 1", call=_call("set_type", ITYPE="type", R="radius")),
    Command(
        "SHEARSTIFFNESS", "shear stiffness of a type", "appendix B; 6.3",
        (_p("K", "real", "shear spring stiffness (force/length)", check="positive"), ITYPE),
        doc="Contact stiffness of a pair is the two bodies' stiffnesses in series.",
        example="SHEARSTIFFNESS\n1.5E6 1", call=_call("set_type", ITYPE="type", K="shear_stiffness")),
    Command(
        "NORMALSTIFFNESS", "normal stiffness of a type", "appendix B; 6.3",
        (_p("K", "real", "normal spring stiffness (force/length)", check="positive"), ITYPE),
        doc="Contact stiffness of a pair is the two bodies' stiffnesses in series.",
        example="NORMALSTIFFNESS\n1.5E6 1", call=_call("set_type", ITYPE="type", K="normal_stiffness")),
    Command(
        "DENSITY", "density of a type", "appendix B",
        (_p("RHO", "real", "mass per unit area (discs have unit thickness)", check="positive"), ITYPE),
        example="DENSITY\n1000.0 1", call=_call("set_type", ITYPE="type", RHO="density")),
    Command(
        "FRICTION", "coefficient of friction of a type", "appendix B; 6.3",
        (_p("U", "real", "Coulomb coefficient μ", check="nonnegative"), ITYPE), aliases=("FRICITION",),
        doc="The smaller coefficient of the two bodies in contact is used.  The thesis spells the "
            "word FRICITION once; both spellings are accepted.",
        example="FRICTION\n0.3 1", call=_call("set_type", ITYPE="type", U="friction")),
    Command(
        "COHESION", "cohesion of a type", "appendix B; 6.3",
        (_p("C", "real", "shear strength of a contact (force)", check="nonnegative"), ITYPE),
        example="COHESION\n0.0 1", call=_call("set_type", ITYPE="type", C="cohesion")),
    Command(
        "ROLLING", "rolling resistance of a type", "none (issue 12; Iwashita & Oda 1998, Ai et al. 2011)",
        (_p("MUR", "real", "rolling friction coefficient μ_r (the rolling moment is at most μ_r R_eff F_n)",
            check="nonnegative"), ITYPE,
         _p("KR", "real", "rolling stiffness k_r (moment per radian); left out: k_s R_eff² per contact",
            check="positive")),
        optional=1, extension=True,
        doc="A balldem addition: an elastic–plastic contact moment resisting the relative rolling of the "
            "bodies (docs/engine.md, 'Rolling resistance').  The smaller μ_r of the two bodies in contact "
            "is used and their k_r in series; MUR = 0 for every type (the default) is no rolling "
            "resistance.",
        example="ROLLING\n0.1 1",
        call=_call("set_type", ITYPE="type", MUR="rolling_friction", KR="rolling_stiffness")),
    Command(
        "DAMPING", "Rayleigh damping parameters", "appendix B; 8.1.1 (eq 8.1)",
        (_p("LMIN", "real", "fraction of critical damping at FMIN", check="nonnegative"),
         _p("FMIN", "real", "frequency of minimum damping (1/time)", check="nonnegative"),
         _p("IM", "int", "1: mass-proportional (global) damping off", check="flag"),
         _p("IK", "int", "1: stiffness-proportional (contact) damping off", check="flag")), check=_damping,
        doc="[C] = α[M] + β[K]; IM = IK = 0 is full Rayleigh damping.  The thesis used 0.5 0.5 0 1 "
            "(global damping only).",
        example="DAMPING\n0.5 0.5 0 1",
        call=_call("set_damping", LMIN="lmin", FMIN="fmin", IM="im", IK="ik",
                   report=lambda m, v, r: f"Rayleigh damping alpha = {m.damping.alpha:.6g}, beta = {m.damping.beta:.6g}")),
    Command(
        "CYCLE", "run calculation cycles", "appendix B; 6.3",
        (_p("N", "int", "number of cycles", check="min0"),),
        doc="N cycles under the current boundary conditions (including a boundary stress set by an "
            "earlier GO or PLATTEN).  A row is added to the total contacts file.  Long runs show "
            "progress on a terminal.",
        example="CYCLE\n1000", python="model.cycle(N)"),
    Command(
        "FRACTION", "time step as a fraction of the critical step", "appendix B",
        (_p("F", "real", "fraction of the critical time step", check="fraction"),),
        doc="Recommended 0.2–0.5 for loose packings, 0.1 (the default) for dense ones.",
        example="FRACTION\n0.1", call=_call("fraction", attribute=True, F="fraction")),
    Command(
        "XGRAVITY", "gravitational acceleration in x", "appendix B",
        (_p("XG", "real", "acceleration (length/time²)"),),
        example="XGRAVITY\n0.0", call=_call("set_gravity", XG="gx")),
    Command(
        "YGRAVITY", "gravitational acceleration in y", "appendix B",
        (_p("YG", "real", "acceleration (length/time²)"),),
        example="YGRAVITY\n-9.81", call=_call("set_gravity", YG="gy")),
    Command(
        "CREATE", "create one disc", "appendix B; 7.3.1",
        (_p("X", "real", "centre x"), _p("Y", "real", "centre y"), ITYPE),
        doc="The type must have a radius (RADIUS) already; discs are numbered 1, 2, … in order of "
            "creation.",
        example="CREATE\n5.0 5.0 1",
        call=_call("create_disc", X="x", Y="y", ITYPE="type", report=lambda m, v, r: f"disc {r} created")),
    Command(
        "AUTO", "random generation of discs in a box", "appendix B",
        (_p("XL", "real", "box left"), _p("XU", "real", "box right"), _p("YL", "real", "box bottom"),
         _p("YU", "real", "box top"), _p("N", "int", "number of discs wanted", check="min0"),
         _p("NTRY", "int", "number of random positions to try", check="min0"),
         _p("SEED", "real", "seed of the random number generator"),
         _p("ITYPE", "int", "type of the discs (default 1; a balldem addition)", check="min1")),
        optional=1, check=_box,
        doc="Tries up to NTRY uniformly random centres in XL ≤ X ≤ XU, YL ≤ Y ≤ YU and keeps those "
            "that overlap no existing disc, until N are placed; the log says how many were placed.  "
            "The generator is NumPy's PCG64 seeded with SEED (an integral SEED is used as the "
            "integer, otherwise its 64-bit pattern), so a deck always generates the same discs.",
        example="AUTO\n1.0 19.0 1.0 19.0 50 5000 12345",
        call=_call("auto_discs", XL="xl", XU="xu", YL="yl", YU="yu", N="n", NTRY="ntry", SEED="seed",
                   ITYPE="type")),
    Command(
        "FORM", "a tight (hexagonal) packing of rows of discs", "appendix B; 7.3.1 (fig 7.1)",
        (_p("NCOLS", "int", "discs in the long rows", check="min2"),
         _p("NROWS", "int", "number of rows", check="min1"),
         ITYPE, _p("RAD", "real", "disc radius", check="positive"),
         _p("X0", "real", "left edge of the packing (default: centred)"),
         _p("Y0", "real", "bottom edge of the packing (default: centred)")),
        optional=2, counts=(4, 6),
        doc="Rows alternately NCOLS and NCOLS − 1 discs long, the bottom row long, every disc touching "
            "its neighbours exactly.  RAD becomes the radius of type ITYPE.  Discs are numbered row by "
            "row from the bottom, left to right.  BALL put the packing at 'a suitable position on "
            "the working space': balldem centres it, W0 = 2·RAD·NCOLS wide and "
            "H0 = 2·RAD + (NROWS − 1)·√3·RAD high, unless X0 Y0 (a balldem addition) are given.",
        example="FORM\n4 5 1 1.0",
        python="model.form_packing(NCOLS, NROWS, ITYPE, RAD, x0=(W - W0) / 2, y0=(H - H0) / 2)"),
    Command(
        "DEFWALL", "define a wall", "appendix B; 6.2",
        (_p("NAME", "name", "wall name (up to 4 characters in BALL)"), _p("XC", "real", "centre x"),
         _p("YC", "real", "centre y"), _p("THETAC", "real", "angle of the wall (degrees)"),
         _p("H1", "real", "extent behind the centre", check="nonnegative"),
         _p("H2", "real", "extent ahead of the centre", check="nonnegative"),
         _p("XV", "real", "velocity x (length/time)"), _p("YV", "real", "velocity y (length/time)"),
         _p("THETAV", "real", "rotational velocity (degrees/time)"), ITYPE),
        doc="A straight wall from the centre H1 back and H2 forward along (cos θ, sin θ), moving with "
            "the given velocities whatever the forces on it.  Its type gives the contact stiffness "
            "and friction.  Velocities are per unit time (not per cycle).",
        example="DEFWALL\nBOTT 10.0 2.0 0.0 8.0 8.0 0.0 0.005 0.0 2", check=_wall_length,
        call=_call("define_wall", NAME="name", XC="xc", YC="yc", THETAC="angle_deg", H1="h1", H2="h2", XV="vx",
                   YV="vy", THETAV="spin_deg", ITYPE="type",
                   report=lambda m, v, r: f"wall {m.walls['name'][r]} defined")),
    Command(
        "ALTWALL", "alter the velocities or type of a wall", "appendix B",
        (_p("NAME", "name", "name of an existing wall"), _p("XV", "real", "velocity x"),
         _p("YV", "real", "velocity y"), _p("THETAV", "real", "rotational velocity (degrees/time)"), ITYPE),
        example="ALTWALL\nTOP 0.0 -0.005 0.0 2",
        call=_call("alter_wall", NAME="name", XV="vx", YV="vy", THETAV="spin_deg", ITYPE="type")),
    Command("ZERO", "set all disc velocities and spins to zero", "appendix B",
            example="ZERO", call=_call("zero_velocities")),
    Command("RESET", "set the rotation of every disc to zero", "appendix B",
            doc="BALL's 'radius vectors' (the marked radius that shows a disc's rotation).",
            example="RESET", call=_call("reset_rotations")),
    Command("RETURN", "zero the cycle counter", "appendix B; 7.3.3 (fig 7.3)",
            doc="Time is kept.  The next GO takes the current packing height as the original height of "
                "its strain (fig 7.3: 'if the total number of previous cycles is zero').  Periodic "
                "outputs (HISTORY REPEAT, PLOT, RECORD) fall at multiples of their interval of the "
                "new count.",
            example="RETURN", python="model.reset_cycles()"),
    Command(
        "HISTORY", "the history file: RESET erases it, REPEAT N sets its interval", "appendix B; 7.3.7",
        (_p("ACTION", "word", "RESET or REPEAT", ("RESET", "REPEAT")), _p("N", "int", "interval in cycles (REPEAT)", check="min0")),
        form="history",
        doc="HISTORY RESET rewinds `history.csv` to its header.  HISTORY REPEAT N writes a row per "
            "wall (position, velocities, force and moment on it) every time the cycle counter is a "
            "multiple of N; N = 0 stops it.",
        example="HISTORY REPEAT\n100", python="(an observer: model.attach(write_history, N))"),
    Command(
        "PRINT", "print walls, discs or contacts in an area", "appendix B; 7.3.4 (fig 7.4)",
        (_p("WHAT", "word", "WALL, BALL or CONT", ("WALL", "BALL", "CONT")),
         _p("XL", "real", "area left"), _p("XU", "real", "area right"),
         _p("YL", "real", "area bottom"), _p("YU", "real", "area top")),
        form="print",
        doc="An aligned table in the log of the walls (by centre), discs (by centre) or contacts (by "
            "contact point) in XL ≤ X ≤ XU, YL ≤ Y ≤ YU; all of them when XL = XU = YL = YU = 0.  "
            "CONT lists the normal and shear forces of each contact and the number of non-zero "
            "contacts, which is also added to the total contacts file.",
        example="PRINT\nCONT 0 0 0 0", python="model.walls / model.discs / model.contacts, model.wall_contacts"),
    Command(
        "DUMP", "write the full state of discs N1 to N2", "appendix B",
        (_p("N1", "int", "first disc", check="min1"), _p("N2", "int", "last disc", check="min1")),
        doc="BALL dumped words N1..N2 of its single dynamic array.  balldem has no such array, so "
            "DUMP writes the complete state of discs N1..N2 (every field of `model.discs`) to the log "
            "as a table and to `dump-<k>-c<cycle>.csv`.",
        example="DUMP\n1 18", python="model.discs[N1 - 1:N2]"),
    Command(
        "PLOT", "pictures of the assembly every NCYCLES cycles", "appendix B; 7.3.5 (fig 7.5)",
        (_p("MEDIA", "media", "output format: 1 PNG, 2 PDF, 3 SVG (or the word); BALL's 35 and 16 give PNG"),
         _p("NCYCLES", "int", "interval in cycles (0: this picture only)", check="min0")),
        doc="Draws the assembly now and then whenever the cycle counter is a multiple of NCYCLES: the "
            "discs with their numbers, the walls, the working-space grid, the WINDOW in force and "
            "the cycle number in the title (fig 7.5), into `plots/`.",
        example="PLOT\n1 1000", python="balldem.plot.assembly.save_assembly_picture(model, path, window=...)"),
    Command(
        "WINDOW", "the area drawn by PLOT", "appendix B",
        (_p("XL", "real", "left"), _p("XU", "real", "right"), _p("YL", "real", "bottom"), _p("YU", "real", "top")),
        check=_window,
        doc="Initially the whole working space; XL = XU = YL = YU = 0 restores that.",
        example="WINDOW\n0 20 0 20"),
    Command("CHECK", "print kinetic energy and momentum sums", "appendix B",
            example="CHECK", python="model.kinetic_energy(), model.momentum()"),
    Command(
        "ISET", "refused: set a word of BALL's dynamic array", "appendix B",
        (_p("IL1", "int"), _p("IL2", "int"), _p("ILOC", "int")),
        doc="Refused with a message: BALL's single dynamic array does not exist in balldem, so there "
            "is no location ILOC to set.  Use the command for the quantity meant (CREATE, RADIUS, "
            "ALTWALL, …) or a Python script with `balldem.Model`.",
        example="ISET\n1 2 100"),
    Command(
        "RSET", "refused: set a real word of BALL's dynamic array", "appendix B",
        (_p("RV", "real"), _p("ILOC", "int")),
        doc="Refused with a message, for the reason given under ISET.",
        example="RSET\n1.0 100"),
    Command(
        "GO", "cycle under stress-controlled boundaries, recording stress ratio and strain",
        "appendix B; 7.3.3 (fig 7.3); 8.1",
        (_p("NCYCLES", "int", "number of cycles", check="min0"),
         _p("HSTRESS", "real", "horizontal stress σx on the horizontally constrained discs"),
         _p("VSTRESS", "real", "vertical stress σy on the vertically constrained discs"),
         _p("N1", "int", "corner disc", check="min1"), _p("N2", "int", "corner disc", check="min1"),
         _p("N3", "int", "corner disc", check="min1"), _p("N4", "int", "corner disc", check="min1")),
        title_words=("BACK", "OVER", "A", "SERIES", "OF", "COMMANDS"),
        doc="Sets the boundary stresses (compression positive) and runs NCYCLES cycles; before every "
            "cycle the forces on the constrained discs are recomputed from the current packing "
            "dimensions (see `balldem.model.boundary`); GO needs such a boundary (both lists, or the "
            "horizontal list and plattens).  If the cycle counter is zero, the original width and "
            "height are taken: W between the side centre lines of the stress-controlled boundary, H "
            "likewise or, once plattens exist, their gap (`balldem.measure.sample_dimensions`).  After "
            "the GO a row is added to `summary.csv` (and, with RECORD, a row every RECORD cycles to "
            "`record.csv`): strains against the original dimensions, σx (contact stress), σy (the "
            "platten force over W + D̄ once plattens exist), stress ratio σy/σx and contacts, by "
            "`balldem.measure.sample_row`, the definitions `biaxial()` records "
            "(`docs/measurements.md`).  The corner discs are checked and may be given in any order.",
        example="GO\n2000 4000.0 4000.0 1 4 15 18",
        python="model.set_boundary_stress(HSTRESS, VSTRESS); model.cycle(NCYCLES)"),
    Command(
        "HORIZONTALLY", "the discs carrying the horizontal boundary stress", "appendix B; 7.3.2",
        (_p("NUMBER", "int", "how many discs follow", check="min0"), _p("I1 … IN", "int", "disc numbers", check="min1")),
        form="list", title_words=("CONSTRAINED", "DISCS"),
        doc="Written HORIZONTALLY CONSTRAINED DISCS.  'Constrained' means stress-controlled: the "
            "discs stay free and receive the force of HSTRESS (GO).  They must lie on the left and "
            "right sides of the packing.  The numbers may be on one or several lines.",
        example="HORIZONTALLY CONSTRAINED DISCS\n4\n1\n4\n15\n18",
        python="model.constrain_horizontally([I1, …, IN])"),
    Command(
        "VERTICALLY", "the discs carrying the vertical boundary stress", "appendix B; 7.3.2",
        (_p("NUMBER", "int", "how many discs follow", check="min0"), _p("I1 … IN", "int", "disc numbers", check="min1")),
        form="list", title_words=("CONSTRAINED", "DISCS"),
        doc="Written VERTICALLY CONSTRAINED DISCS; as HORIZONTALLY, for the top and bottom sides and "
            "VSTRESS.",
        example="VERTICALLY CONSTRAINED DISCS\n8 1 2 3 4 15 16 17 18",
        python="model.constrain_vertically([I1, …, IN])"),
    Command(
        "SPIN", "discs held irrotational", "appendix B; 7.3.2",
        (_p("NUMBER", "int", "how many discs follow; 9999: all discs", check="min0"),
         _p("I1 … IN", "int", "disc numbers", check="min1")),
        form="list", title_words=("CONSTRAINED", "DISCS"),
        doc="Written SPIN CONSTRAINED DISCS.  NUMBER = 9999 (BALL: any value over 1000 … the thesis "
            "says 9999) holds every existing disc irrotational and needs no list.",
        example="SPIN CONSTRAINED DISCS\n9999", python="model.spin_constrain([I1, …]) or model.spin_constrain('all')"),
    Command(
        "PLATTEN", "plattens along the top and bottom of the packing", "appendix B; 7.3.2 (fig 7.2); 8.1",
        (_p("CONSTS", "real", "cell stress kept on the horizontally constrained discs"),
         _p("I1", "int", "corner disc", check="min1"), _p("I2", "int", "corner disc", check="min1"),
         _p("I3", "int", "corner disc", check="min1"), _p("I4", "int", "corner disc", check="min1"),
         _p("ITYPE", "int", "type of the plattens (default: the type of disc I1)", check="min1")),
        optional=1, title_words=("PACKING", "AND", "AUTOMATIC", "DEFINITION"),
        doc="Defines two horizontal walls, BOT just under the lowest disc and TOP just over the highest "
            "(touching, no overlap, thesis 8.1), centred on the corner discs and twice the width of "
            "the packing long (room for lateral expansion), at rest (give their velocities with "
            "ALTWALL), and makes them the plattens of the stress-controlled boundary: they replace "
            "the vertically constrained discs, which no longer receive a force, and the height used "
            "for the horizontal boundary forces becomes the platen gap (less one mean diameter; see "
            "`Model.set_platens`).  The cell stress CONSTS is kept on the horizontally constrained "
            "discs (σx = CONSTS, σy = 0 is set, as `balldem.experiments.biaxial` does: the plattens carry the vertical load).  From now on GO "
            "measures the height as the gap between the plattens.",
        example="PLATTEN\n4000.0 1 4 15 18",
        python="model.define_wall('BOT', …); model.define_wall('TOP', …); model.set_platens('BOT', 'TOP'); "
               "model.set_boundary_stress(CONSTS, 0)"),
    Command(
        "SHARES", "how a side's boundary force is shared among its constrained discs", "7.3.2; 7.3.3 (fig 7.3)",
        (_p("RULE", "word", "EQUAL or TRIBUTARY", ("EQUAL", "TRIBUTARY")),),
        extension=True,
        doc="A balldem addition naming a choice the thesis leaves to the program.  EQUAL is fig 7.3 "
            "as written: the force that corresponds to the cell pressure is calculated from the outer "
            "dimension of the packing (the distance between the walls, or between the end discs' centres "
            "plus one diameter) and the same force is added to each constrained disc of a side. "
            "TRIBUTARY gives each disc the stress over its own length of the side (half the distance to "
            "its neighbours, corner discs half) with the centre-line dimensions, so that the interior of "
            "a regular packing carries the applied stress exactly.  Applies to both lists "
            "(HORIZONTALLY and VERTICALLY CONSTRAINED DISCS) from the next cycle; see "
            "`balldem.model.boundary` and `docs/experiments/chapter8.md` for what each does to a test.",
        example="SHARES EQUAL", call=_call("set_boundary_shares", RULE="rule")),
    Command(
        "RECORD", "the full stress-ratio/strain record every N cycles", "7.3.3; 7.3.7 (channel 9)",
        (_p("N", "int", "interval in cycles (0: off)", check="min0"),),
        extension=True,
        doc="A balldem addition that switches on BALL's 'complete stress-ratio/strain record file': "
            "`record.csv` gets the row of `summary.csv` whenever the cycle counter is a multiple of "
            "N (N = 1: every cycle, as BALL), during CYCLE and GO alike.  Off by default (the "
            "thesis: 'normally unused').",
        example="RECORD\n10"),
    Command(
        "SERVO", "servo-controlled walls LEFT, RIGHT, BOT and TOP holding target stresses",
        "none (PFC2D's servo-controlled walls; issue 12)",
        (_p("SX", "real", "target stress on the walls pressing along x (LEFT, RIGHT)", check="positive"),
         _p("SY", "real", "target stress on the walls pressing along y (BOT, TOP)", check="positive"),
         _p("GAIN", "real", "relaxation factor α of the servo (default 0.5)", check="below1"),
         _p("VMAX", "real", "velocity cap, length per unit time (default 0.001 of the smallest disc radius "
                            "per time step)", check="positive")),
        optional=2, extension=True,
        doc="A balldem addition: from the next cycle the four walls LEFT, RIGHT, BOT and TOP (defined with "
            "DEFWALL; or LEFT, RIGHT, BOTTOM, TOP) are servo-controlled, PFC's servo mechanism: every "
            "cycle each wall moves along its normal with u = G·(σ − σ_target), G = GAIN·A/(k_n·N_c·Δt) "
            "(k_n·N_c the normal stiffness of its N_c contacts, Δt the step), capped at VMAX, σ the "
            "wall's stress from the last cycle's contact forces over A, the current distance between "
            "the two walls perpendicular to it.  Each wall presses the discs with the face towards "
            "their centroid; the walls' own velocities (DEFWALL, ALTWALL) are replaced.  Use it to "
            "consolidate a packing inside four walls to a stress (isotropic when SX = SY) and hold it "
            "there, as CYCLE runs; see `docs/servo.md` and `balldem.model.servo`.  The servo is kept "
            "in the restart file.",
        example="SERVO\n1000.0 1000.0 0.5",
        call=_call("set_servo", SX="stress", SY="stress", GAIN="gain", VMAX="max_velocity",
                   report=lambda m, v, r: "servo walls " + ", ".join(
                       f"{nm} {t:.6g}" for nm, t in zip(m.servo.names, m.servo.target)))),
    Command(
        "PERIODIC", "make the working space a periodic cell", "none (issue 12; YADE's periodic cell)",
        extension=True,
        doc="A balldem addition, with no values; it must follow START directly (the command after "
            "START's heading line).  The working space W × H of START becomes a periodic cell, first the "
            "rectangle 0 ≤ x ≤ W, 0 ≤ y ≤ H: a disc leaving it through one side enters through the other "
            "and discs touch across its sides (the minimum image), so the sample has no boundary at all.  "
            "The cell deforms homogeneously under the control of CELL (held at its shape until then).  "
            "Walls (DEFWALL, PLATTEN), stress-controlled boundary discs (HORIZONTALLY, VERTICALLY "
            "CONSTRAINED DISCS, GO), SERVO and gravity do not exist in a periodic cell and are refused "
            "before the deck runs.  Why a command of its own rather than a sixth value of START: START "
            "stays appendix B's, so that every BALL deck keeps its meaning, and a cell is decided once, "
            "before anything is in it, exactly as `Model(..., periodic=True)` is — hence 'directly after "
            "START'.  In a periodic run `cell.csv` gets a row after every CYCLE and REACH (and every "
            "RECORD N cycles): the cell's strains, stress and matrix (docs/deck/outputs.md).  See "
            "`balldem.model.cell` and docs/periodic.md.",
        example="PERIODIC",
        python="model = balldem.Model(W, H, max_discs=NBALL, max_walls=NWALL, periodic=True)"),
    Command(
        "CELL", "the periodic cell's control: each of xx, yy, xy held at a stress or at a strain rate",
        "none (issue 12; YADE's PeriTriaxController)",
        (_p("CXX", "word", "what xx is given: STRESS (held at a stress) or RATE (a strain rate)", _CELL_MODES),
         _p("XX", "real", "σxx to hold (compression positive), or the strain rate ε̇xx (compression positive, "
                          "1/time)"),
         _p("CYY", "word", "what yy is given: STRESS or RATE", _CELL_MODES),
         _p("YY", "real", "σyy to hold or ε̇yy, as XX"),
         _p("CXY", "word", "what xy is given: STRESS or RATE (default RATE 0: no shear)", _CELL_MODES),
         _p("XY", "real", "σxy to hold or the shear strain rate ε̇xy (tensorial), as XX"),
         _p("GAIN", "real", "fraction of the stress error removed per step (default 0.5)", check="below1"),
         _p("TOLERANCE", "real", "a held stress is within tolerance when |σ − target| ≤ TOLERANCE × the "
                                 "largest target magnitude (default 0.001)", check="positive"),
         _p("NWINDOW", "int", "cycles every held stress must stay within tolerance to be reached (default "
                              "100)", check="min1"),
         _p("EMAX", "real", "cap on the cell's strain rate, 1/time (default: opposite sides approach by 0.001 "
                            "of the smallest radius per step)", check="positive"),
         _p("SCALE", "real", "the stress TOLERANCE is a fraction of, instead of the largest target (needed "
                             "when every held stress is 0)", check="positive")),
        optional=7, counts=(4, 6, 7, 8, 9, 10, 11), extension=True, check=_cell_values,
        doc="A balldem addition: the mixed control of the periodic cell (PERIODIC), component by component "
            "as YADE's PeriTriaxController: each of xx, yy and xy either holds a stress (STRESS) or has its "
            "strain rate prescribed (RATE), compression positive for both; xy left out is RATE 0.  A held "
            "component moves the cell at L = GAIN·(σ − σ_target)/(K Δt), K the affine stiffness of the "
            "contacts for that component, so the control is stable for any packing without tuning, and "
            "capped at EMAX.  The stress is the Love–Weber average over the cell area (thesis eq. 4.13; "
            "`balldem.measure.stress_tensor`).  The control acts from the next cycle, as CYCLE and REACH "
            "run; REACH cycles until every held stress has been within tolerance for NWINDOW cycles.  Each "
            "CELL replaces the whole control (a component not given a stress again has strain rate 0).  "
            "Examples: isotropic consolidation `CELL STRESS 4000 STRESS 4000`; compression at constant "
            "lateral stress `CELL STRESS 4000 RATE 1E-3`; simple shear at constant volume rate "
            "`CELL RATE 0 RATE 0 RATE 1E-3`.  The control is kept in the restart file; see "
            "`balldem.model.cell`.",
        example="CELL\nSTRESS 4000.0 STRESS 4000.0",
        python="model.set_cell_control(stress={'xx': XX, ...}, strain_rate={...}, gain=GAIN, "
               "tolerance=TOLERANCE, window=NWINDOW, max_strain_rate=EMAX, stress_scale=SCALE) "
               "(each component in stress when its word is STRESS, in strain_rate when RATE)"),
    Command(
        "REACH", "cycle until the boundary control has reached its target", "none (issue 12)",
        (_p("NMAX", "int", "most cycles to run", check="min0"),
         _p("NCHECK", "int", "cycles between checks of the control (default 100)", check="min1")),
        optional=1, extension=True,
        doc="A balldem addition: runs cycles in chunks of NCHECK (the last one shorter, so at most NMAX in "
            "all) until the control says its target is reached: in a periodic cell CELL's (every held "
            "stress within its tolerance for NWINDOW cycles, `Model.cell_reached`), otherwise SERVO's "
            "(every servo wall within its tolerance, `Model.servo_reached()`).  Checked before every chunk, "
            "so REACH runs no cycle when the target is reached already (nor when CELL holds no stress).  The log says whether it was "
            "reached and after how many cycles; a target not reached in NMAX cycles is not an error (the "
            "log says so and the deck goes on).  A row is added to the total contacts file (and, in a "
            "periodic cell, to `cell.csv`).  It needs CELL or SERVO before it.",
        example="REACH\n100000 100",
        python="while not model.cell_reached and done < NMAX: model.cycle(min(NCHECK, NMAX - done)); "
               "done += ... (model.servo_reached() for SERVO)"),
    Command(
        "GENERATE", "a polydisperse assembly placed at random without overlap",
        "none (issue 12; PFC's ball generate, random sequential addition)",
        (_p("DIST", "word", "the radius distribution: UNIFORM (by radius), AREA (uniform by area fraction), "
                            "LOGNORMAL, or GRADING (a grading curve: a table on the lines after)", _DISTRIBUTIONS),
         _p("A", "real", "UNIFORM, AREA: the smallest radius; LOGNORMAL: the median radius; GRADING: the number "
                         "of rows of the table (2 or more)", check="positive"),
         _p("B", "real", "UNIFORM, AREA: the largest radius; LOGNORMAL: σ of ln r; GRADING: 1 if the table's "
                         "sizes are radii, 2 if diameters (sieve sizes)", check="positive"),
         _p("AMOUNT", "real", "the number of discs (1 or more, a whole number) or, below 1, the solid "
                              "fraction Σπr²/area to fill", check="positive"),
         _p("ISEED", "int", "seed of the random number generator", check="min0"),
         ITYPE,
         _p("XL", "real", "region left (default: the whole working space or cell)"),
         _p("XU", "real", "region right"), _p("YL", "real", "region bottom"), _p("YU", "real", "region top"),
         _p("NTRY", "int", "tries of one disc before the placement gives up (default 10000)", check="min1")),
        optional=5, counts=(6, 10, 11), check=_generate_values, table=_grading_table, extension=True,
        doc="A balldem addition (BALL's AUTO stays as it was): radii drawn from the distribution — "
            "uniform by radius, uniform by area fraction (a straight grading curve: Voivret et al. 2007), "
            "lognormal truncated at its 0.1 % and 99.9 % quantiles, or a grading curve — sorted largest first "
            "and placed at uniformly random centres until each overlaps nothing, wholly inside the region "
            "XL ≤ x ≤ XU, YL ≤ y ≤ YU (default the working space), avoiding the discs that exist.  In a "
            "periodic cell with no region the centres are uniform over the whole cell as it is now (deformed "
            "by CELL or not, any shape), discs cross its sides "
            "and overlaps are tested against every periodic image, so the assembly has no gaps along the "
            "sides; a region must lie inside the cell.  AMOUNT discs are placed, or as many as fill the solid "
            "fraction AMOUNT of the region (of the cell).  "
            "GRADING: the A lines after the values are the table, one row a line, `SIZE PASSING`: a size "
            "(radius if B = 1, diameter if B = 2) and the percentage by mass (in 2-D by area) of the discs "
            "smaller than it, sizes increasing strictly, the percentages not decreasing from 0 at the first "
            "row to 100 at the last; between rows the curve is linear in the size "
            "(`balldem.generate.Grading`).  "
            "The type needs a density and no discs yet: its radius becomes the smallest radius placed, each "
            "disc keeps its own radius and mass; do not give the type a RADIUS or DENSITY afterwards.  The "
            "same ISEED gives the same discs bit for bit (NumPy's PCG64).  Random placement jams near a "
            "solid fraction of 0.55: place loosely (0.3–0.5) and compact (COMPACT, or CELL and REACH, or "
            "SERVO and REACH).  If a disc finds no room in NTRY tries the run stops, having created "
            "nothing, with a message saying how many discs fitted.  See `balldem.generate` and "
            "docs/generate.md.",
        example="GENERATE\nAREA 0.5 1.0 0.5 7 1\nGENERATE\nGRADING 4 2 0.45 7 2\n0.5 0.0\n0.8 20.0\n1.2 70.0\n2.0 100.0",
        python="balldem.generate.random_placement(model, UniformArea(A, B), n=AMOUNT or "
               "solid_fraction=AMOUNT, seed=ISEED, type=ITYPE, box=(XL, YL, XU, YU), max_tries=NTRY); "
               "GRADING: Grading(sizes, passing, size='radius' (B = 1) or 'diameter' (B = 2), percent=True)"),
    Command(
        "COMPACT", "compact the assembly by radius expansion to a solid fraction or a mean stress",
        "none (issue 12; PFC's radius expansion, Potyondy & Cundall 2004)",
        (_p("TARGET", "word", "FRACTION (a solid fraction) or STRESS (a mean stress)", ("FRACTION", "STRESS")),
         _p("VALUE", "real", "the solid fraction Σπr²/area (below 1) or the mean stress (σxx + σyy)/2, "
                             "compression positive", check="positive"),
         _p("MUC", "real", "friction of every type during the compaction, restored after (default: the "
                           "friction is left as it is)", check="nonnegative"),
         _p("NRELAX", "int", "cycles after each growth step (default 100)", check="min1"),
         _p("TOL", "real", "tolerance: absolute for FRACTION (default 0.0001), relative for STRESS (default "
                           "0.02)", check="positive")),
        optional=3, check=_compact_values, extension=True,
        doc="A balldem addition: PFC's radius expansion — every disc's radius is multiplied by a common "
            "factor in steps of at most 0.5 %, with NRELAX cycles between steps, until the solid fraction or "
            "the mean stress over the working space (in a periodic cell, over the cell) reaches VALUE; then "
            "the assembly is settled.  With MUC every type's friction is MUC during the compaction and "
            "restored after, and the assembly is brought back to the target with its own friction (the "
            "standard route to dense states).  Local damping 0.7 acts during the compaction only.  The "
            "discs need walls around them (DEFWALL, along the edges of the working space, whose area the "
            "measurements are over) or a periodic cell.  The log gives what was reached, the cycles and "
            "steps; a target not reached (jammed, too many steps) is said in the log, not an error.  "
            "To compact by moving the boundary instead: SERVO (walls) or CELL (periodic cell) and REACH.  "
            "See `balldem.generate.expand_radii` and docs/generate.md.",
        example="COMPACT\nSTRESS 1000.0 0.0",
        python="balldem.generate.expand_radii(model, target_solid_fraction=VALUE or target_stress=VALUE, "
               "compaction_friction=MUC, relax_cycles=NRELAX, tolerance=TOL)"),
    Command(
        "FABRIC", "print the fabric: fabric tensor, anisotropies, coordination, sliding fraction",
        "none (issue 12; Satake 1982, Rothenburg & Bathurst 1989, Thornton 2000)",
        (_p("IWALL", "int", "1: count the disc–wall contacts too (default 0: disc–disc contacts only)",
            check="flag"),),
        optional=1, extension=True,
        doc="A balldem addition, like PRINT: writes to the log, and as a row of `fabric.csv`, the "
            "microstructure of the contacts carrying force (`balldem.measure.fabric.microstructure`): their "
            "number, the mean coordination Z = 2C/N and Thornton's mechanical coordination (rattlers, the "
            "discs with fewer than two contacts, left out), the rattlers, the sliding fraction, the "
            "contact-normal fabric tensor φ = <n n> with its anisotropy a = 2(φ₁ − φ₂) and direction "
            "(Satake 1982; Rothenburg & Bathurst 1989: 0 isotropic, 2 all normals along one line), the "
            "normal-force-weighted fabric's anisotropy, Rothenburg & Bathurst's force anisotropies a_n and "
            "a_t with their estimate of (σ₁ − σ₂)/(σ₁ + σ₂), and the number of force chains "
            "(`balldem.measure.force_chains`).  A hexagonal packing in a periodic cell has φ = ½ I, a = 0.  "
            "Definitions: docs/measurements.md, 'Fabric and force chains'.",
        example="FABRIC",
        python="balldem.measure.fabric.microstructure(model, walls=bool(IWALL)); "
               "balldem.measure.fabric_tensor(model, weighted=True)"),
    Command(
        "ROSE", "a rose diagram of the contact normals", "none (issue 12; Rothenburg & Bathurst 1989)",
        (_p("MEDIA", "media", "output format: 1 PNG, 2 PDF, 3 SVG (or the word), as PLOT"),
         _p("IWEIGHT", "int", "1: weight each contact by its normal force (default 0)", check="flag"),
         _p("IWALL", "int", "1: count the disc–wall contacts too (default 0)", check="flag")),
        optional=2, extension=True,
        doc="A balldem addition beside FABRIC: draws now the polar histogram of the directions of the "
            "contact normals carrying force (each contact half at θ and half at θ + π, 36 bins of 10°, as a "
            "density per radian) with the second-order Fourier approximation (1/2π)[1 + a cos 2(θ − θa)] "
            "of the fabric tensor over it and the isotropic density dashed, into "
            "`plots/rose-KKKK-cCCCCCCC.EXT` (picture KKKK at cycle CCCCCCC).  See `balldem.plot.rose`.",
        example="ROSE\n1 1",
        python="balldem.plot.rose.rose_diagram(model, weighted=bool(IWEIGHT), walls=bool(IWALL)).savefig(path)"),
)

BY_NAME = {c.name: c for c in COMMANDS}


def _property_commands():
    """Type property -> the words that set it, from the table: radius -> "RADIUS R"."""
    out = {}
    for c in COMMANDS:
        if c.call is not None and c.call.method == "set_type":
            for param, arg in c.call.args:
                if arg != "type":
                    out[arg] = f"{c.name} {param}"
    return out


PROPERTY_COMMANDS = _property_commands()


def missing_properties(type_number, missing, used_by, defined_types) -> str | None:
    """The deck's message for a type that lacks properties: which, what needs them and
    the commands that define them (None when a property has no command)."""
    if not missing or not all(p in PROPERTY_COMMANDS for p in missing):
        return None
    t = type_number
    cmds = ", ".join(f"{PROPERTY_COMMANDS[p]} {t}" for p in missing)
    pronoun = "it" if len(missing) == 1 else "them"
    if t in defined_types:
        return (f"type {t} (used by a {used_by}) has no {', '.join(missing)} defined; "
                f"define {pronoun} with {cmds}")
    return (f"type {t} is not defined (defined types: {', '.join(map(str, defined_types)) or 'none'}); "
            f"a {used_by} needs its {', '.join(missing)}: define {pronoun} with {cmds}")


_BY_KEY: dict[str, list[Command]] = {}
for _c in COMMANDS:
    _BY_KEY.setdefault(_c.key, []).append(_c)


_LOOKED_UP: dict[str, Command | None] = {}  # words seen (a deck repeats its few words)


def lookup(word: str) -> Command | None:
    """The command that ``word`` names, or None (see :meth:`Command.matches`)."""
    try:
        return _LOOKED_UP[word]
    except KeyError:
        pass
    found = None
    for c in _BY_KEY.get(word[:4].upper(), ()):
        if c.matches(word):
            found = c
            break
    if len(word) <= 20 and len(_LOOKED_UP) < 10_000:
        _LOOKED_UP[word] = found
    return found


def suggest(word: str) -> str | None:
    import difflib

    w = word[:20].upper()  # a long word cannot be a command; difflib on it would be slow
    candidates = {c.name: c.name for c in COMMANDS}
    candidates.update({c.key: c.name for c in COMMANDS})
    for alias_cmd in COMMANDS:
        for a in alias_cmd.aliases:
            candidates[a] = alias_cmd.name
    best = difflib.get_close_matches(w, list(candidates), n=1, cutoff=0.5)
    if best:
        return candidates[best[0]]
    best = difflib.get_close_matches(w[:4], [c.key for c in COMMANDS], n=1, cutoff=0.5)
    return BY_NAME_KEY.get(best[0]) if best else None


BY_NAME_KEY = {c.key: c.name for c in COMMANDS}
