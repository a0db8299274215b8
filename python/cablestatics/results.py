"""Reading saved results back: :func:`load_result` turns the output of any ``--json`` command
(or a result's ``to_dict()``) into the result type that wrote it.

Every result dictionary names its type in ``"kind"``:

- ``"solve"``: :class:`~cablestatics.SolveResult` (``cablestatics solve --json``, ``cs.solve``);
- ``"solves"``: :class:`~cablestatics.SolveResults` (``cs.solve`` of several length vectors);
- ``"check"``: :class:`~cablestatics.CheckResult` (``cablestatics check --json``, ``cs.check``);
- ``"inverse"``: :class:`~cablestatics.InverseResult` (``cablestatics inverse --json``,
  ``cs.inverse``, ``cs.inverse_two_cable``);
- ``"track"``: :class:`~cablestatics.TrackResult` (``cablestatics track --json``, ``cs.track``).

The results that hold a robot store the whole robot (:meth:`Robot.to_dict`), so that a saved
result reloads without the robot's file. Reading is exact: the arrays of the result read back
are bit for bit those of the result written (JSON keeps every float), and its ``to_dict()`` is
the dictionary it was read from.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

from ._shared.documents import reading
from .errors import InputError
from .solve import SolveResult, SolveResults
from .statics import CheckResult
from .track import TrackResult
from .twocable.inverse import InverseResult

__all__ = ["RESULT_KINDS", "load_result"]

Result = SolveResult | SolveResults | CheckResult | InverseResult | TrackResult


def _solves(data: Mapping[str, Any]) -> SolveResults:
    with reading("list of solve results"):
        return SolveResults(SolveResult.from_dict(result) for result in data["results"])


_READERS: dict[str, Callable[[Mapping[str, Any]], Result]] = {
    "solve": SolveResult.from_dict,
    "solves": _solves,
    "check": CheckResult.from_dict,
    "inverse": InverseResult.from_dict,
    "track": TrackResult.from_dict,
}

#: The values of ``"kind"`` that :func:`load_result` reads.
RESULT_KINDS: tuple[str, ...] = tuple(_READERS)


def _document(source: Mapping[str, Any] | str | os.PathLike[str]) -> Mapping[str, Any]:
    if isinstance(source, Mapping):
        return source
    if not isinstance(source, str | os.PathLike):
        raise InputError(
            "load_result takes a result dictionary or the path of a JSON file, got "
            f"{type(source).__name__}"
        )
    path = Path(source)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: file not found") from None
    except (OSError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot be read ({type(err).__name__})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise InputError(f"{path}:{err.lineno}: not JSON ({err.msg})") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: not a result (a JSON {type(data).__name__}, not an object)")
    return data


def load_result(
    source: Mapping[str, Any] | str | os.PathLike[str],
) -> SolveResult | SolveResults | CheckResult | InverseResult | TrackResult:
    """The result that a ``--json`` command printed, or a result's ``to_dict()``, read back.

    Parameters
    ----------
    source : dict, str or path-like
        The result as a dictionary (``result.to_dict()``, or ``json.load`` of a saved output),
        or the path of a JSON file holding it.

    Returns
    -------
    SolveResult, SolveResults, CheckResult, InverseResult or TrackResult
        As the document's ``"kind"`` says (see :data:`RESULT_KINDS`).

    Raises
    ------
    InputError
        If the file cannot be read or is not JSON, or the document is not a result (no or an
        unknown ``"kind"``) or is malformed; the message is one line.

    Examples
    --------
    >>> import json
    >>> import cablestatics as cs
    >>> res = cs.solve(cs.example("fig4"))
    >>> text = json.dumps(res.to_dict())               # what `cablestatics solve --json` prints
    >>> back = cs.load_result(json.loads(text))
    >>> type(back).__name__, len(back), back.to_dict() == res.to_dict()
    ('SolveResult', 6, True)
    >>> bool((back[0].tensions == res[0].tensions).all())
    True
    >>> try:
    ...     cs.load_result({"kind": "sovle"})
    ... except cs.InputError as err:
    ...     print(err)
    not a result: unknown "kind" "sovle" (kinds: solve, solves, check, inverse, track)
    """
    document = _document(source)
    kind = document.get("kind")
    listed = ", ".join(RESULT_KINDS)
    if kind is None:
        raise InputError(f'not a result: it has no "kind" (kinds: {listed})')
    reader = _READERS.get(kind) if isinstance(kind, str) else None
    if reader is None:
        shown = f'"{kind}"' if isinstance(kind, str) else repr(kind)
        raise InputError(f'not a result: unknown "kind" {shown} (kinds: {listed})')
    return reader(document)
