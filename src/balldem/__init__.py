"""balldem: the distinct element method for two-dimensional disc assemblies
(successor of P. A. Cundall's BALL, 1978) and the analytical mechanics of regular
packings of discs and spheres (D. J. Blackburn, PhD thesis, Aston, 1983)."""

from balldem._version import __version__  # noqa: F401

from balldem.errors import BallDemError, DeckError, InputError, InstabilityError, RestartError  # noqa: F401


def __getattr__(name):
    # the engine is imported lazily so that `balldem.theory` needs no numba compilation
    if name == "Model":
        from balldem.model.model import Model

        return Model
    if name == "run_deck":
        from balldem.deck import run_deck

        return run_deck
    if name == "sweep":
        from balldem.experiments.sweep import sweep

        return sweep
    raise AttributeError(f"module 'balldem' has no attribute {name!r}")
