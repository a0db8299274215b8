"""JSON Schemas of the documents cablestatics emits, shipped with the package.

``"solve"``, ``"check"``, ``"inverse"`` and ``"track"`` describe the output of ``cablestatics
solve --json``, ``check --json``, ``inverse --json`` and ``track --json`` (the ``to_dict()`` of
:class:`SolveResult`, :class:`CheckResult`, :class:`InverseResult` and :class:`TrackResult`),
and ``"robot"`` the mapping of
:meth:`Robot.to_dict` (the layout of a robot file). All are JSON Schema draft 2020-12 and
strict: an unknown, renamed or missing field does not validate.

A schema file refers to another by its file name (the robot of a solve is
``{"$ref": "robot.schema.json"}``, an equilibrium of an inverse result
``{"$ref": "solve.schema.json#/$defs/equilibrium"}``), which tools reading the files from this
folder resolve; :func:`load` returns the schema with those references replaced by what they
name, so that it stands alone.

Examples
--------
>>> from cablestatics import schema
>>> schema.names()
['check', 'inverse', 'robot', 'solve', 'track']
>>> solve_schema = schema.load("solve")
>>> solve_schema["required"]
['kind', 'robot', 'lengths', 'all', 'equilibria', 'report']
"""

from __future__ import annotations

import json
from importlib import resources
from typing import Any

from ..errors import InputError

__all__ = ["load", "names", "validate"]

_SUFFIX = ".schema.json"


def names() -> list[str]:
    """Names of the shipped schemas, for :func:`load`."""
    folder = resources.files(__name__)
    return sorted(
        entry.name.removesuffix(_SUFFIX)
        for entry in folder.iterdir()
        if entry.name.endswith(_SUFFIX)
    )


def load(name: str) -> dict[str, Any]:
    """The JSON Schema called ``name`` (see :func:`names`), standing alone, as a new dict.

    Raises
    ------
    InputError
        If there is no schema of that name.

    Examples
    --------
    >>> load("robot")["properties"]["weight"]["minimum"]
    1e-20
    """
    available = names()
    if name not in available:
        raise InputError(f'unknown schema "{name}" (schemas: {", ".join(available)})')
    return dict(_inline(_read(name)))


def _read(name: str) -> Any:
    return json.loads((resources.files(__name__) / f"{name}{_SUFFIX}").read_text(encoding="utf-8"))


def _inline(node: Any, home: Any = None) -> Any:
    """``node`` with every reference to another schema file (``"robot.schema.json"``, or a
    part of one: ``"solve.schema.json#/$defs/equilibrium"``) replaced by what it names, with
    any keywords beside the reference kept. ``home`` is the other file ``node`` comes from,
    whose own references (``"#/..."``) are replaced too; None for the schema being loaded."""
    if isinstance(node, list):
        return [_inline(item, home) for item in node]
    if not isinstance(node, dict):
        return node
    ref = node.get("$ref")
    beside = {k: _inline(v, home) for k, v in node.items() if k != "$ref"}
    if isinstance(ref, str):
        file, _, pointer = ref.partition("#")
        if file.endswith(_SUFFIX) or (file == "" and home is not None):
            document = _read(file.removesuffix(_SUFFIX)) if file else home
            target = document
            for part in [p for p in pointer.split("/") if p]:
                target = target[part.replace("~1", "/").replace("~0", "~")]
            named = _inline(target, document)
            if isinstance(named, dict):
                named.pop("$schema", None)
                if pointer:  # a part: the rest of its file is not there
                    named.pop("$defs", None)
                return {**named, **beside}
            return named
    return {k: _inline(v, home) for k, v in node.items()}


def validate(document: Any, name: str) -> None:
    """Check ``document`` (plain JSON data) against the schema ``name``.

    Needs the ``jsonschema`` package (``pip install 'cablestatics[schema]'``).

    Raises
    ------
    jsonschema.ValidationError
        If the document does not follow the schema; the message names the field.
    ImportError
        If jsonschema is not installed.
    InputError
        If there is no schema of that name.
    """
    try:
        import jsonschema
    except ImportError:
        raise ImportError(
            "validating needs jsonschema: pip install 'cablestatics[schema]'"
        ) from None
    jsonschema.validate(document, load(name), cls=jsonschema.Draft202012Validator)
