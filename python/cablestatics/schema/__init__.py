"""JSON Schemas of the documents cablestatics emits, shipped with the package.

``"solve"`` describes the output of ``cablestatics solve --json`` (:meth:`SolveResult.to_dict`)
and ``"robot"`` the mapping of :meth:`Robot.to_dict` (the layout of a robot file). Both are
JSON Schema draft 2020-12 and strict: an unknown, renamed or missing field does not validate.

A schema file refers to another by its file name (the robot of a solve is
``{"$ref": "robot.schema.json"}``), which tools reading the files from this folder resolve;
:func:`load` returns the schema with those references replaced by the schemas they name, so
that it stands alone.

Examples
--------
>>> from cablestatics import schema
>>> schema.names()
['robot', 'solve']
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
    """The JSON Schema called ``name`` (``"solve"`` or ``"robot"``), as a new dict.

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


def _inline(node: Any) -> Any:
    """``node`` with every reference to a whole schema file replaced by that schema (without
    its ``$schema``), and any keywords beside the reference kept."""
    if isinstance(node, list):
        return [_inline(item) for item in node]
    if not isinstance(node, dict):
        return node
    ref = node.get("$ref")
    if isinstance(ref, str) and ref.endswith(_SUFFIX) and "#" not in ref:
        named = _inline(_read(ref.removesuffix(_SUFFIX)))
        named.pop("$schema", None)
        return {**named, **{k: _inline(v) for k, v in node.items() if k != "$ref"}}
    return {k: _inline(v) for k, v in node.items()}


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
