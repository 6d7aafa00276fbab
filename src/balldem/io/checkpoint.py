"""Exact checkpoints (the model layer owns their format: :mod:`balldem.model.checkpoint`)."""

from balldem.atomic import atomic_write_bytes  # noqa: F401
from balldem.model.checkpoint import (  # noqa: F401
    FORMAT, FORMAT_VERSION, read_checkpoint, save_checkpoint,
)


def load_checkpoint(path, cls=None):
    """The model continuing exactly from the checkpoint ``path`` (a :class:`balldem.Model`
    unless ``cls`` says otherwise)."""
    from balldem.model.checkpoint import load_checkpoint as load
    from balldem.model.model import Model

    return load(path, cls or Model)
