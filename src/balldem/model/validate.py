"""Argument checks shared by the model: each failure names the argument and the value
(an :class:`~balldem.errors.InputError` whose ``argument`` is the name and whose
``reason`` the rest of the message, so that a front end can name the argument its way)."""

import math
import numbers

from balldem.errors import InputError


def real(name, value, *, positive=False, nonnegative=False):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InputError(argument=name, reason=f"must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise InputError(argument=name, reason=f"must be finite, got {value!r}")
    if positive and value <= 0.0:
        raise InputError(argument=name, reason=f"must be positive, got {value!r}")
    if nonnegative and value < 0.0:
        raise InputError(argument=name, reason=f"must not be negative, got {value!r}")
    return value


def integer(name, value, *, minimum=None):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, numbers.Real) and float(value).is_integer():
            value = int(value)
        else:
            raise InputError(argument=name, reason=f"must be an integer, got {value!r}")
    value = int(value)
    if minimum is not None and value < minimum:
        raise InputError(argument=name, reason=f"must be at least {minimum}, got {value}")
    return value
