"""Argument checks shared by the value types: each names the argument, the rule and the value."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


def finite(name: str, value: object, error: type[Exception]) -> float:
    """``value`` as a finite float, or ``error`` naming ``name``."""
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise error(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number):
        raise error(f"{name} must be finite, got {value!r}")
    return number


def positive(name: str, value: object, error: type[Exception]) -> float:
    """``value`` as a finite float > 0, or ``error`` naming ``name``."""
    number = finite(name, value, error)
    if number <= 0:
        raise error(f"{name} must be positive, got {value!r}")
    return number


def angle(name: str, value: object, error: type[Exception]) -> float:
    """``value`` as a finite angle in radians, refusing one beyond ``2 pi`` as surely given in degrees."""
    number = finite(name, value, error)
    if abs(number) > 2 * math.pi:
        raise error(
            f"{name} {value!r} is more than 2 pi rad: it looks like degrees, but angles here are radians "
            f"(use numpy.radians({value!r}) = {math.radians(number):.6g})"
        )
    return number


def finite_array(name: str, value: object, shape_tail: tuple[int, ...], error: type[Exception]) -> np.ndarray:
    """``value`` as a float array whose trailing axes are ``shape_tail`` and whose entries are finite."""
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise error(f"{name} must be an array of numbers, got {value!r}") from None
    tail = array.shape[array.ndim - len(shape_tail) :] if array.ndim >= len(shape_tail) else None
    if tail != shape_tail:
        want = "(..., " + ", ".join(map(str, shape_tail)) + ")"
        raise error(f"{name} must have shape {want}, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        bad = float(array[~np.isfinite(array)].ravel()[0])
        raise error(f"{name} must be finite, got {bad!r} in {value!r}")
    return array


def whole(name: str, value: object, error: type[Exception], low: int, high: int | None = None) -> int:
    """``value`` as an int from ``low`` to ``high`` (no upper limit if ``None``), refusing booleans and
    floats, or ``error`` naming ``name`` and the range."""
    if (
        isinstance(value, bool)
        or not isinstance(value, (int, np.integer))
        or value < low
        or (high is not None and value > high)
    ):
        where = f">= {low:,}" if high is None else f"from {low:,} to {high:,}"
        raise error(f"{name} must be a whole number {where}, got {value!r}")
    return int(value)


def choice(name: str, value: object, options: Sequence[str], error: type[Exception]) -> str:
    """``value`` if it is one of ``options``, else ``error`` listing them."""
    if value not in options:
        listed = ", ".join(repr(o) for o in options)
        raise error(f"{name} must be one of {listed}, got {value!r}")
    return str(value)
