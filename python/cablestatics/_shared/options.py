"""Validation of the options shared by the solvers (seed, threads, timeout, progress)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import InputError
from .progress import DelayedBar

__all__ = [
    "MAX_THREADS",
    "finite_numbers",
    "progress",
    "seed",
    "threads",
    "timeout",
    "tolerance",
    "tolerances",
]

#: Most worker threads a solver starts (each one is an OS thread).
MAX_THREADS = 256


def tolerance(value: float, name: str) -> float:
    """A tolerance: a finite number > 0."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a number, got {value!r}") from None
    if not number > 0 or not np.isfinite(number):
        raise InputError(f"{name} must be finite and > 0 (got {value!r})")
    return number


def tolerances(
    length_tol: float, residual_tol: float, tension_tol: float, eig_tol: float
) -> dict[str, float]:
    """The four tolerances of an equilibrium test, each checked by :func:`tolerance`, as the
    keyword arguments of the native solvers.

    Examples
    --------
    >>> tolerances(1e-4, 1e-6, 1e-6, 1e-9)["residual_tol"]
    1e-06
    """
    return {
        "length_tol": tolerance(length_tol, "length_tol"),
        "residual_tol": tolerance(residual_tol, "residual_tol"),
        "tension_tol": tolerance(tension_tol, "tension_tol"),
        "eig_tol": tolerance(eig_tol, "eig_tol"),
    }


_COUNTS = {2: "two", 3: "three", 4: "four"}


def finite_numbers(value: Any, name: str, labels: tuple[str, ...]) -> np.ndarray:
    """``value`` as finite float64 numbers, one per label (such as ``("x", "y", "z")``).

    Examples
    --------
    >>> finite_numbers([1, 2], "target", ("xd", "zd"))
    array([1., 2.])
    >>> finite_numbers([1, 2], "position", ("x", "y", "z"))
    Traceback (most recent call last):
    ...
    cablestatics.InputError: position must be three numbers (x, y, z), got shape (2,)
    """
    what = f"{_COUNTS.get(len(labels), len(labels))} numbers ({', '.join(labels)})"
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{name} must be {what}") from None
    if arr.shape != (len(labels),):
        raise InputError(f"{name} must be {what}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise InputError(f"{name} must be finite numbers, got {arr.tolist()}")
    return arr


def seed(value: int) -> int:
    """A seed: an integer from 0 to 2**64 - 1."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InputError(f"seed must be an integer, got {value!r}")
    if not 0 <= int(value) < 2**64:
        raise InputError(f"seed must be between 0 and 2**64 - 1, got {value}")
    return int(value)


def threads(value: int) -> int:
    """A number of worker threads: 0 (every core) to :data:`MAX_THREADS`."""
    if (
        isinstance(value, bool)
        or not isinstance(value, int | np.integer)
        or not 0 <= value <= MAX_THREADS
    ):
        raise InputError(
            f"threads must be an integer from 0 to {MAX_THREADS} (0: every core), got {value!r}"
        )
    return int(value)


def timeout(value: float | None) -> float | None:
    """A wall-clock budget in seconds: None (no limit), or finite and > 0."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(f"timeout must be a number of seconds, got {value!r}")
    number = float(value)
    if not (np.isfinite(number) and number > 0):
        raise InputError(f"timeout must be a finite number of seconds > 0, got {value!r}")
    return number


def progress(
    value: Any, description: str = "solving", unit: str = "paths"
) -> tuple[Callable[[int, int], None] | None, DelayedBar | None]:
    """The native progress callback for a ``progress`` option, and the bar to close: a bar
    shown after a second (None), at once (True), nothing (False), or the user's callable."""
    if value is None or value is True:
        bar = DelayedBar(description, delay=1.0 if value is None else 0.0, unit=unit)
        return bar, bar
    if value is False:
        return None, None
    if callable(value):
        return value, None
    raise InputError(f"progress must be None, True, False or a callable, got {value!r}")
