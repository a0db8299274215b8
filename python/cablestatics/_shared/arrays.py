"""Read-only arrays and plain JSON data, as every result type stores and writes them."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["jsonable", "readonly"]


def readonly(value: Any) -> np.ndarray:
    """A float64 copy of ``value`` that cannot be written to.

    Examples
    --------
    >>> arr = readonly([1, 2])
    >>> arr.dtype, arr.flags.writeable
    (dtype('float64'), False)
    """
    arr = np.array(value, dtype=np.float64)
    arr.flags.writeable = False
    return arr


def jsonable(value: Any) -> Any:
    """Plain Python data for :func:`json.dumps`: arrays to lists, NumPy scalars to Python ones
    and non-finite floats to ``None``.

    Examples
    --------
    >>> jsonable({"a": 1}), jsonable(np.array([1.0, np.inf])), jsonable(np.int64(3))
    ({'a': 1}, [1.0, None], 3)
    """
    if isinstance(value, np.ndarray):
        return jsonable(value.tolist())
    if isinstance(value, list | tuple):
        return [jsonable(v) for v in value]
    if isinstance(value, np.bool_ | bool):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    return value
