"""Robot files (TOML) and the built-in example robots.

A robot file has the top-level keys ``name``, ``description`` (one line), ``source`` (where
the design comes from), ``units`` (the length unit: ``"m"``, the default, ``"cm"`` or ``"mm"``;
it labels tables and plots and converts nothing), ``gravity`` (a unit vector, the direction of
the weight), ``center_of_mass`` (all optional) and ``weight`` (a force, in newtons), and one
``[[cable]]`` table per cable with ``anchor``, ``attach`` (required), ``name`` and ``length``
(optional; all cables have a length or none)::

    name = "Table III 3-3 robot"
    description = "the 3-3 robot of the paper's Table III"
    source = "M. Carricato and J.-P. Merlet, IEEE Transactions on Robotics 29(1), 2013"
    gravity = [0, 0, 1]
    weight = 10.0

    [[cable]]
    anchor = [0, 0, 0]
    attach = [1, 0, 0]
    length = 7.5

Numbers must lie in the supported range: coordinates and lengths at most ``1e20`` in magnitude,
lengths and ``weight`` at least ``1e-20``, and a robot at least ``1e-20`` across (or of no extent
at all); the computations square lengths and stiffnesses in the robot's own units. Outside it
the message names the field and asks for another unit.

Problems are reported as :class:`~cablestatics.RobotFileError`, one line naming the file, the
line when it is known, and the key or field.
"""

from __future__ import annotations

from collections.abc import Mapping
from importlib import resources
from os import PathLike
from typing import Any

from . import robot_file
from .errors import InputError
from .robot import Robot
from .robot_file import GRAVITY_UNIT_TOL

__all__ = [
    "GRAVITY_UNIT_TOL",
    "example",
    "examples",
    "load_robot",
    "loads_robot",
    "robot_from_dict",
]


def loads_robot(text: str, path: str = "<string>", *, default_name: str = "robot") -> Robot:
    """Read a robot from TOML text.

    Parameters
    ----------
    text : str
        The TOML document.
    path : str, default "<string>"
        Shown in error messages in place of a file name.
    default_name : str, default "robot"
        Robot name when the document has no ``name``.

    Raises
    ------
    RobotFileError
        On a TOML syntax error (with its line), an unknown key, a wrong type, shape or value.

    Examples
    --------
    >>> robot = loads_robot('''
    ... weight = 2.0
    ... [[cable]]
    ... anchor = [0, 0, 3]
    ... attach = [0, 0, 0]
    ... length = 2.5
    ... ''')
    >>> robot.weight, robot.lengths
    (2.0, array([2.5]))
    >>> from cablestatics import RobotFileError
    >>> try:
    ...     loads_robot('[[cable]]\\nanchor = [0, 0, 3]\\nattach = [0, 0, 0]\\nlenght = 2')
    ... except RobotFileError as err:
    ...     print(err)
    <string>:4: unknown key "lenght" in cable 1 (did you mean "length"?)
    """
    return robot_file.loads(text, path, default_name, Robot)


def load_robot(path: str | PathLike[str]) -> Robot:
    """Read a robot file (TOML).

    Parameters
    ----------
    path : str or path-like
        The file. The robot's name defaults to the file name without its suffix.

    Raises
    ------
    RobotFileError
        If the file cannot be read or is invalid; ``str()`` is one line
        ``"<path>:<line>: <problem>"`` or ``"<path>: <problem>"``.

    Examples
    --------
    >>> from importlib.resources import files
    >>> robot = load_robot(files("cablestatics") / "robots" / "table3.toml")
    >>> robot.n_cables, robot.weight
    (3, 10.0)
    """
    return robot_file.load(path, Robot)


def robot_from_dict(data: Mapping[str, Any]) -> Robot:
    """Build a robot from the mapping of a robot file (as :meth:`Robot.to_dict` returns it).

    Raises
    ------
    RobotError
        If a key is unknown or a field has the wrong type, shape or value.

    Examples
    --------
    >>> cable = {"anchor": [0, 0, 1], "attach": [0, 0, 0]}
    >>> robot = robot_from_dict({"weight": 3, "cable": [cable]})
    >>> robot.weight
    3.0
    """
    return robot_file.parse(data, Robot)


def _robots_dir() -> Any:
    return resources.files("cablestatics") / "robots"


def examples() -> list[str]:
    """Names of the built-in example robots.

    Examples
    --------
    >>> "table3" in examples()
    True
    """
    folder = _robots_dir()
    if not folder.is_dir():
        return []
    return sorted(
        entry.name.removesuffix(".toml")
        for entry in folder.iterdir()
        if entry.name.endswith(".toml") and entry.is_file()
    )


def example(name: str) -> Robot:
    """A built-in example robot, such as ``"table3"`` (the paper's Table III 3-3 robot).

    Raises
    ------
    InputError
        If there is no example of that name.

    Examples
    --------
    >>> robot = example("table3")
    >>> robot.lengths
    array([ 7.5, 10. ,  9.5])
    """
    available = examples()
    if name not in available:
        listed = ", ".join(available) or "none installed"
        raise InputError(f'unknown example "{name}" (examples: {listed})')
    with resources.as_file(_robots_dir() / f"{name}.toml") as file:
        return load_robot(file)
