"""Field types of the configuration model, whose checks word their errors for the person who wrote the file.

Each factory returns an ``Annotated`` pydantic type: the ``Field`` part gives the JSON Schema (type,
bounds, choices, the description with its unit), the ``BeforeValidator`` part checks what the file
holds and raises :func:`invalid` with a message that follows the field's dotted path
(``boom.mass must be > 0 (got -270)``).  Booleans are not numbers, integers are not floats, and
nothing is coerced from a string.
"""

from __future__ import annotations

import difflib
import functools
import math
import numbers
import re
from typing import Annotated, Literal

import numpy as np
from pydantic import BeforeValidator, Field
from pydantic_core import PydanticCustomError

IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_MAX_VALUE_TEXT = 80


def invalid(problem, *at):
    """The error of a check: ``problem`` follows the field's path; ``at`` is a sub-path below the value checked."""
    return PydanticCustomError("orbiflex", problem, {"at": at})  # pydantic fills only "{at}" in problem


def describe(value):
    """Short text of a value for an error message (``repr``, truncated)."""
    text = repr(value)
    return text if len(text) <= _MAX_VALUE_TEXT else text[: _MAX_VALUE_TEXT - 3] + "..."


def nearest_hint(value, choices):
    """``"did you mean 'x'? "`` for the choice closest to ``value``, or ``""``."""
    nearest = difflib.get_close_matches(value, list(choices), n=1) if isinstance(value, str) else []
    return f"did you mean {nearest[0]!r}? " if nearest else ""


def is_number(value):
    """Whether ``value`` is a real number; ``bool`` is not a number."""
    return isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))


def bounds_text(*, gt=None, ge=None, lt=None, le=None):
    """Human text of an interval: ``> 0``, ``>= 0``, ``in [0, 1)`` ..."""
    lower, upper = (gt if gt is not None else ge), (lt if lt is not None else le)
    if lower is not None and upper is not None:
        return f"in {'(' if gt is not None else '['}{lower:g}, {upper:g}{')' if lt is not None else ']'}"
    if lower is not None:
        return f"{'>' if gt is not None else '>='} {lower:g}"
    return f"{'<' if lt is not None else '<='} {upper:g}"


def check_number(value, *at, gt=None, ge=None, lt=None, le=None):
    """``value`` as a finite float within the bounds."""
    if not is_number(value):
        raise invalid(f"must be a number (got {describe(value)})", *at)
    number = float(value)
    if not math.isfinite(number):
        raise invalid(f"must be finite (got {describe(value)})", *at)
    if ((gt is not None and number <= gt) or (ge is not None and number < ge)
            or (lt is not None and number >= lt) or (le is not None and number > le)):
        raise invalid(f"must be {bounds_text(gt=gt, ge=ge, lt=lt, le=le)} (got {describe(value)})", *at)
    return number


def check_vector(value, *at, length=3, **bounds):
    """``value`` as a list of ``length`` finite floats within the bounds."""
    if not isinstance(value, (list, tuple)) or len(value) != length:
        raise invalid(f"must be a list of {length} numbers (got {describe(value)})", *at)
    return [check_number(item, *at, i, **bounds) for i, item in enumerate(value)]


def check_string(value, *at):
    if not isinstance(value, str):
        raise invalid(f"must be a string (got {describe(value)})", *at)
    return value


def check_choice(value, choices, *at):
    """``value`` if it is one of ``choices`` (strings), suggesting the nearest otherwise."""
    if check_string(value, *at) not in choices:
        listed = ", ".join(repr(choice) for choice in choices)
        raise invalid(f"must be one of {listed} ({nearest_hint(value, choices)}got {describe(value)})", *at)
    return value


def check_integer(value, *at, minimum=1):
    if not isinstance(value, numbers.Integral) or isinstance(value, (bool, np.bool_)):
        raise invalid(f"must be an integer (got {describe(value)})", *at)
    if value < minimum:
        raise invalid(f"must be >= {minimum} (got {describe(value)})", *at)
    return int(value)


def _check_bool(value):
    if not isinstance(value, bool):
        raise invalid(f"must be true or false (got {describe(value)})")
    return value


def _check_identifier(value):
    if not IDENTIFIER.match(check_string(value)):
        raise invalid(f"must be an identifier (letters, digits, '_'; not starting with a digit) (got {value!r})")
    return value


def number_type(**bounds):
    """A finite float within ``bounds`` (``gt``, ``ge``, ``lt``, ``le``)."""
    return Annotated[float, Field(**bounds), BeforeValidator(functools.partial(check_number, **bounds))]


def vector_type(length=3, **bounds):
    """A list of ``length`` finite floats within ``bounds``."""
    return Annotated[list[Annotated[float, Field(**bounds)]], Field(min_length=length, max_length=length),
                     BeforeValidator(functools.partial(check_vector, length=length, **bounds))]


def choice_type(choices):
    """One of the strings ``choices``."""
    return Annotated[Literal[choices], BeforeValidator(lambda value: check_choice(value, choices))]


def zeros():
    """Default of a vector: zeros."""
    return [0.0, 0.0, 0.0]


Number = number_type()
Positive = number_type(gt=0.0)
NonNegative = number_type(ge=0.0)
Fraction = number_type(gt=0.0, le=1.0)
Vector = vector_type()
Text = Annotated[str, BeforeValidator(check_string)]
Name = Annotated[str, Field(pattern="^" + IDENTIFIER.pattern.removesuffix(r"\Z") + "$"),
                 BeforeValidator(_check_identifier)]
Flag = Annotated[bool, BeforeValidator(_check_bool)]
