"""The package's exception family, declared in one place.

Bad user input raises a subclass of ``ValueError`` (so ``except ValueError`` keeps working);
numerical trouble that is not the user's fault raises ``NumericalError``.
"""

import math


class StripTheoryError(Exception):
    """Base class of every error raised by striptheory."""


class InputError(StripTheoryError, ValueError):
    """Input that cannot be used: names the file, station or field, the value, and what was expected."""


class GeometryError(InputError):
    """A section or hull geometry that cannot be solved (non-finite, self-intersecting, ...)."""


class NumericalError(StripTheoryError, RuntimeError):
    """A solve that did not produce a finite answer for valid input."""


class ResolutionWarning(UserWarning):
    """A result that was answered but is flagged: the panels do not resolve it (a twin hull's gap
    resonance narrower than the panelling resolves at a fixed frequency), named by station and
    frequency; the flag is in the results too (``resolved`` False)."""


def check_positive(name: str, value, unit: str = "") -> float:
    """``value`` as a float if it is finite and > 0, else an InputError naming ``name``, the value
    and what was expected (``unit``: the expected unit, e.g. "m", for the message)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} = {value!r}: expected a number > 0{' ' + unit if unit else ''}") from None
    if not (math.isfinite(v) and v > 0.0):
        raise InputError(f"{name} = {value!r}: expected a finite number > 0{' ' + unit if unit else ''}")
    return v
