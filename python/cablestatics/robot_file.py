"""The robot file format (TOML): its keys, their validation, and where a problem is.

The format is described in :mod:`cablestatics.io`. This module knows nothing of the
:class:`~cablestatics.Robot` class: each reader takes ``build``, the callable that makes a
robot from the validated fields (the keyword arguments of ``Robot``), so that both the class
(:meth:`Robot.from_toml <cablestatics.Robot.from_toml>`) and :mod:`cablestatics.io` use it.
"""

from __future__ import annotations

import difflib
import math
import numbers
import re
import tomllib
from collections.abc import Callable, Mapping
from os import PathLike
from pathlib import Path
from typing import Any, TypeVar

import numpy as np

from .errors import RobotError, RobotFileError

__all__ = ["GRAVITY_UNIT_TOL", "load", "loads", "parse"]

T = TypeVar("T")

_TOP_KEYS = (
    "name",
    "description",
    "source",
    "units",
    "gravity",
    "weight",
    "center_of_mass",
    "cable",
)
_CABLE_KEYS = ("name", "anchor", "attach", "length")
_DEFAULT_GRAVITY = (0.0, 0.0, -1.0)
#: Largest relative deviation of ``|gravity|`` from 1 in a robot file (7 significant digits).
GRAVITY_UNIT_TOL = 1e-6

# (section, key): section None is the top level, an int is the index of a [[cable]] table.
_Where = tuple[int | None, str | None]


class _FieldError(Exception):
    """A problem in the parsed data, with where it is (section, key) for line lookup."""

    def __init__(self, problem: str, section: int | None = None, key: str | None = None):
        super().__init__(problem)
        self.problem = problem
        self.where: _Where = (section, key)


def _type_name(value: Any) -> str:
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, list | tuple):
        return "an array"
    if isinstance(value, numbers.Number):
        return "a number"
    return type(value).__name__


def _is_number(value: Any) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool | np.bool_)


def _float(value: Any, field: str, section: int | None, key: str) -> float:
    try:
        return float(value)
    except OverflowError:
        raise _FieldError(f"{field}: {value} is too large for a number", section, key) from None


def _number(value: Any, field: str, section: int | None, key: str) -> float:
    if not _is_number(value):
        raise _FieldError(f"{field} must be a number, got {_type_name(value)}", section, key)
    return _float(value, field, section, key)


def _vector3(value: Any, field: str, section: int | None, key: str) -> list[float]:
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if not isinstance(value, list | tuple):
        raise _FieldError(
            f"{field} must be an array of 3 numbers, got {_type_name(value)}", section, key
        )
    if len(value) != 3:
        raise _FieldError(f"{field} must be an array of 3 numbers, got {len(value)}", section, key)
    for item in value:
        if not _is_number(item):
            raise _FieldError(f"{field} must contain numbers, got {_type_name(item)}", section, key)
    return [_float(v, field, section, key) for v in value]


def _text(data: Mapping[str, Any], key: str) -> str | None:
    """The optional top-level string ``key`` (``description`` is one line), or None."""
    if key not in data:
        return None
    value = data[key]
    if not isinstance(value, str):
        raise _FieldError(f"{key} must be a string, got {_type_name(value)}", None, key)
    if key == "description" and ("\n" in value or "\r" in value):
        raise _FieldError("description must be one line", None, key)
    return value


def _check_unit(gravity: list[float]) -> None:
    """A robot file's gravity is the unit direction of the weight, not an acceleration.

    A zero or non-finite vector is left to the model, which names that problem.
    """
    norm = math.hypot(*gravity)  # no overflow warning for huge components
    if norm > 0 and np.isfinite(norm) and abs(norm - 1.0) > GRAVITY_UNIT_TOL:
        raise _FieldError(
            f"gravity must be a unit vector (the direction of the weight, whose magnitude is "
            f"weight), got length {norm:.7g}",
            None,
            "gravity",
        )


def _check_keys(table: Mapping[str, Any], allowed: tuple[str, ...], section: int | None) -> None:
    for key in table:
        if key not in allowed:
            where = "" if section is None else f" in cable {section + 1}"
            close = difflib.get_close_matches(str(key), allowed, n=1, cutoff=0.75)
            hint = f' (did you mean "{close[0]}"?)' if close else ""
            raise _FieldError(f'unknown key "{key}"{where}{hint}', section, str(key))


def _parse(data: Mapping[str, Any], default_name: str, build: Callable[..., T]) -> T:
    """Validate the mapping of a robot file and build the robot with ``build``, which takes
    the keyword arguments of :class:`~cablestatics.Robot` (raises _FieldError)."""
    if not isinstance(data, Mapping):
        raise _FieldError(f"a robot must be a table, got {_type_name(data)}")
    _check_keys(data, _TOP_KEYS, None)

    name = data.get("name", default_name)
    if not isinstance(name, str):
        raise _FieldError(f"name must be a string, got {_type_name(name)}", None, "name")
    description = _text(data, "description")
    source = _text(data, "source")
    units = _text(data, "units")
    gravity = _vector3(data.get("gravity", _DEFAULT_GRAVITY), "gravity", None, "gravity")
    _check_unit(gravity)
    com = _vector3(data.get("center_of_mass", (0, 0, 0)), "center_of_mass", None, "center_of_mass")

    if "cable" not in data:
        raise _FieldError("no cables: add at least one [[cable]] table")
    tables = data["cable"]
    if not isinstance(tables, list | tuple):
        raise _FieldError(
            "cable must be an array of tables: write [[cable]], not [cable]", None, "cable"
        )
    if not tables:
        raise _FieldError("no cables: add at least one [[cable]] table", None, "cable")

    anchors, attach, names, lengths = [], [], [], []
    for i, table in enumerate(tables):
        label = f"cable {i + 1}"
        if not isinstance(table, Mapping):
            raise _FieldError(
                f"{label} must be a table with anchor and attach, got {_type_name(table)}",
                None,
                "cable",
            )
        _check_keys(table, _CABLE_KEYS, i)
        for key in ("anchor", "attach"):
            if key not in table:
                raise _FieldError(f'{label}: missing "{key}"', i, None)
        anchors.append(_vector3(table["anchor"], f"{label}: anchor", i, "anchor"))
        attach.append(_vector3(table["attach"], f"{label}: attach", i, "attach"))
        cable_name = table.get("name", str(i + 1))
        if not isinstance(cable_name, str):
            raise _FieldError(
                f"{label}: name must be a string, got {_type_name(cable_name)}", i, "name"
            )
        names.append(cable_name)
        if "length" in table:
            lengths.append(_number(table["length"], f"{label}: length", i, "length"))
        else:
            lengths.append(None)

    given = [i for i, length in enumerate(lengths) if length is not None]
    missing = [i for i, length in enumerate(lengths) if length is None]
    if given and missing:
        first = missing[0]
        has = ", ".join(str(i + 1) for i in given[:3]) + (", ..." if len(given) > 3 else "")
        plural = len(given) > 1
        raise _FieldError(
            f"cable {first + 1} has no length but cable{'s' if plural else ''} {has} "
            f"{'have' if plural else 'has'} one: give every cable a length or none",
            first,
            None,
        )

    if "weight" not in data:
        raise _FieldError('missing key "weight": the magnitude of the platform\'s weight (> 0)')
    weight = _number(data["weight"], "weight", None, "weight")
    try:
        return build(
            anchors,
            attach,
            weight=weight,
            gravity=gravity,
            center_of_mass=com,
            lengths=[float(x) for x in lengths if x is not None] if given else None,
            names=names,
            name=name,
            description=description,
            source=source,
            units=units,
        )
    except RobotError as err:
        raise _FieldError(str(err), *_locate_model_error(str(err), names)) from None


def _locate_model_error(message: str, names: list[str]) -> _Where:
    """Guess which key a message of the native model is about, for the line number."""
    match = re.match(r'cables? "(.*?)"(?: and "(.*?)")?(?::\s*(\w+))?', message)
    if match:
        cable = match.group(2) if match.group(2) is not None else match.group(1)
        if cable in names:
            return names.index(cable), match.group(3)
        return None, None
    word = re.match(r"(\w+)", message)
    if word and word.group(1) in _TOP_KEYS:
        return None, word.group(1)
    return None, None


_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]*?)\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r"""^\s*(?:"([^"]*)"|'([^']*)'|([A-Za-z0-9_-]+))\s*=""")


def _line_of(text: str, where: _Where) -> int | None:
    """1-based line of ``where`` (section, key) in the TOML text, or None if not found."""
    section, key = where
    current: int | str | None = None  # None top level, int cable index, str another table
    cables = -1
    header_line: int | None = None
    for number, line in enumerate(text.splitlines(), start=1):
        header = _HEADER.match(line)
        if header:
            if header.group(1) == "[[" and header.group(2).strip("\"' ") == "cable":
                cables += 1
                current = cables
            else:
                current = header.group(2)
                if section is None and current.strip("\"' ") == key:
                    return number
            if section is not None and current == section:
                header_line = number
                if key is None:
                    return number
            continue
        found = _KEY.match(line)
        if found and key is not None and current == section:
            name = next(g for g in found.groups() if g is not None)
            if name == key:
                return number
    return header_line


def _syntax_line(err: tomllib.TOMLDecodeError, text: str) -> tuple[str, int | None]:
    message = str(err)
    line = getattr(err, "lineno", None)
    match = re.search(r"\s*\(at line (\d+), column (\d+)\)\s*$", message)
    if match:
        line = line or int(match.group(1))
        message = message[: match.start()] + f" (column {match.group(2)})"
    elif message.endswith("(at end of document)"):
        message = message.removesuffix("(at end of document)").rstrip() + " (at end of file)"
        line = line or max(1, len(text.splitlines()))
    return message, line


def loads(text: str, path: str, default_name: str, build: Callable[..., T]) -> T:
    """A robot from TOML text (see :func:`cablestatics.io.loads_robot`).

    Raises
    ------
    RobotFileError
        On a TOML syntax error (with its line), an unknown key, a wrong type, shape or value.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        problem, line = _syntax_line(err, text)
        raise RobotFileError(path, f"invalid TOML: {problem}", line) from None
    try:
        return _parse(data, default_name, build)
    except _FieldError as err:
        raise RobotFileError(path, err.problem, _line_of(text, err.where)) from None


def load(path: str | PathLike[str], build: Callable[..., T]) -> T:
    """A robot from a TOML file (see :func:`cablestatics.io.load_robot`).

    Raises
    ------
    RobotFileError
        If the file cannot be read or is invalid.
    """
    file = Path(path)
    try:
        raw = file.read_bytes()
    except FileNotFoundError:
        raise RobotFileError(path, "file not found") from None
    except IsADirectoryError:
        raise RobotFileError(path, "is a directory, not a robot file") from None
    except OSError as err:
        raise RobotFileError(path, f"cannot read file: {err.strerror or err}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise RobotFileError(path, f"not UTF-8 text (byte {err.start})") from None
    return loads(text, str(path), file.stem, build)


def parse(data: Mapping[str, Any], build: Callable[..., T]) -> T:
    """A robot from the mapping of a robot file (see :func:`cablestatics.io.robot_from_dict`).

    Raises
    ------
    RobotError
        If a key is unknown or a field has the wrong type, shape or value.
    """
    try:
        return _parse(data, "robot", build)
    except _FieldError as err:
        raise RobotError(err.problem) from None
