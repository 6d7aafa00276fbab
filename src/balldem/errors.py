"""Errors raised by balldem.

Every error a user can provoke with bad input is a :class:`BallDemError`
(or subclass); the CLI turns these into a one-line message and a non-zero
exit status instead of a traceback.
"""


class BallDemError(Exception):
    """Base class of all errors caused by bad input or an unusable state."""


class InputError(BallDemError, ValueError):
    """An argument has an invalid value. The message names the argument and the value.

    Besides the message, the error carries what a front end (the deck) needs to
    word it in its own terms, each field ``None`` or empty where it does not apply:

    argument, reason
        the name of the argument at fault and the rest of the message:
        the message is ``f"{argument} {reason}"`` (``"radius must be positive, got -1.0"``).
    problem, use
        for a call that cannot do what was asked where another call can: the
        message is ``f"{problem}; use {use} to change it"``, ``use`` the name of a
        :class:`balldem.Model` method.
    type_number, missing, used_by, defined_types
        for a disc or wall type that lacks properties: the type, the names of its
        missing properties (:class:`balldem.model.materials.DiscType` fields), what
        needs them (``"disc"``, ``"wall BOT"``, …) and the types defined at the time
        (the type itself is not among them when it is not defined at all).
    """

    def __init__(self, message=None, *, argument=None, reason=None, problem=None, use=None,
                 type_number=None, missing=(), used_by=None, defined_types=()):
        if message is None:
            if argument is not None and reason is not None:
                message = f"{argument} {reason}"
            elif problem is not None and use is not None:
                message = f"{problem}; use {use} to change it"
            else:
                message = problem or ""
        super().__init__(message)
        self.argument = argument
        self.reason = reason
        self.problem = problem
        self.use = use
        self.type_number = type_number
        self.missing = tuple(missing)
        self.used_by = used_by
        self.defined_types = tuple(defined_types)


class InstabilityError(BallDemError, RuntimeError):
    """The simulation went unstable (excessive overlap or non-finite numbers)."""


class DeckError(BallDemError):
    """A deck could not be parsed or run; the message names file, line and command."""


class RestartError(BallDemError):
    """A restart file is missing, damaged or of an incompatible format version."""


class BoundaryCollapsedError(InstabilityError):
    """Opposite sides of a stress-controlled boundary have met or crossed: the
    sample has failed (for example by sliding along a shear band)."""


class WorkingSpaceError(InstabilityError):
    """A disc centre left the working space 0 ≤ x ≤ W, 0 ≤ y ≤ H of the model
    (BALL's START W H, a bound).  ``disc``, ``cycle``, ``x`` and ``y`` say which
    disc, at which cycle and where."""

    def __init__(self, message, *, disc=None, cycle=None, x=None, y=None):
        super().__init__(message)
        self.disc = disc
        self.cycle = cycle
        self.x = x
        self.y = y


class EnergyGrowthError(InstabilityError):
    """The kinetic plus strain energy grew beyond the work put in by more than the
    energy guard's margin (:mod:`balldem.model.guard`): the integration created
    energy.  ``cycle`` is the cycle of the check that found it, ``since`` the cycle of
    the check before, ``energy`` the energy then, ``bound`` what it was allowed."""

    def __init__(self, message, *, cycle=None, since=None, energy=None, bound=None):
        super().__init__(message)
        self.cycle = cycle
        self.since = since
        self.energy = energy
        self.bound = bound


class ConsolidationError(InstabilityError):
    """An experiment's isotropic consolidation did not reach its target stress within
    its cycle budget (not bad input: the control did not converge).  ``cycles`` is the
    number of cycles run, ``stresses`` the stresses reached then, ``target`` the target."""

    def __init__(self, message, *, cycles=None, stresses=None, target=None):
        super().__init__(message)
        self.cycles = cycles
        self.stresses = stresses
        self.target = target
