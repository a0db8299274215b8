"""Reading back the plain data that the result types write (``to_dict``, ``--json``)."""

from __future__ import annotations

import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

from ..errors import CablestaticsError, InputError

__all__ = ["number", "reading", "require_kind", "with_taut_names"]


def number(value: Any) -> float:
    """A float from plain data, where None stands for a non-finite number (read as nan).

    Examples
    --------
    >>> number(2), number(None)
    (2.0, nan)
    """
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"expected a number, got {type(value).__name__}")
    return float(value)


def with_taut_names(
    data: Mapping[str, Any], names: list[str], key: str = "taut", named: str = "taut_names"
) -> dict[str, Any]:
    """A copy of ``data`` with ``named``, the cables' names, right after ``key``, their 0-based
    indices (if ``data`` has ``key``).

    Examples
    --------
    >>> with_taut_names({"taut": [0, 2], "paths": 24}, ["left", "mid", "right"])
    {'taut': [0, 2], 'taut_names': ['left', 'right'], 'paths': 24}
    """
    out: dict[str, Any] = {}
    for k, value in data.items():
        out[k] = value
        if k == key:
            out[named] = [names[i] for i in value]
    return out


@contextmanager
def reading(what: str) -> Iterator[None]:
    """Turn the errors of reading a malformed ``what`` document into one :class:`InputError`.

    A missing key, a value of the wrong type or shape becomes ``InputError("not a valid
    <what>: ...")``, with the cause on the same line; the package's own errors pass through.

    Examples
    --------
    >>> try:
    ...     with reading("solve result"):
    ...         {}["report"]
    ... except InputError as err:
    ...     print(err)
    not a valid solve result: missing key 'report'
    """
    try:
        yield
    except CablestaticsError:
        raise
    except KeyError as err:
        raise InputError(f"not a valid {what}: missing key {err.args[0]!r}") from None
    except (TypeError, ValueError, IndexError, AttributeError) as err:
        detail = " ".join(str(err).split()) or type(err).__name__
        raise InputError(f"not a valid {what}: {detail}") from None


def require_kind(data: Any, kind: str, what: str) -> Mapping[str, Any]:
    """``data`` itself if it is a mapping whose ``"kind"`` is ``kind``.

    Raises
    ------
    InputError
        If ``data`` is not a mapping, or is the document of another kind.

    Examples
    --------
    >>> require_kind({"kind": "solve"}, "solve", "solve result")
    {'kind': 'solve'}
    >>> try:
    ...     require_kind({"kind": "check"}, "solve", "solve result")
    ... except InputError as err:
    ...     print(err)
    not a solve result: its "kind" is "check", not "solve"
    """
    article = "an" if what[:1] in tuple("aeiou") else "a"
    if not isinstance(data, Mapping):
        raise InputError(f"not {article} {what}: expected a JSON object, got {type(data).__name__}")
    found = data.get("kind")
    if found is None:
        raise InputError(f'not {article} {what}: it has no "kind" (expected "{kind}")')
    if found != kind:
        raise InputError(f'not {article} {what}: its "kind" is {_quoted(found)}, not "{kind}"')
    return data


def _quoted(value: Any) -> str:
    return f'"{value}"' if isinstance(value, str) else repr(value)
