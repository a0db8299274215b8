"""Exceptions raised by cablestatics.

Every error the package raises on purpose derives from :class:`CablestaticsError`.
Bad input raises :class:`InputError` (also a :class:`ValueError`), with the more specific
:class:`RobotError` for an invalid robot model, :class:`PoseError` for an invalid pose,
:class:`RobotFileError` for a robot file that cannot be read and :class:`MethodError` for a robot
that a solution method cannot handle (e.g. the closed form of a robot without 2 cables).
"""

from __future__ import annotations

from pathlib import Path

from ._core import CablestaticsError, InputError, MethodError, PoseError, RobotError

__all__ = [
    "CablestaticsError",
    "InputError",
    "MethodError",
    "PoseError",
    "RobotError",
    "RobotFileError",
]


class RobotFileError(RobotError):
    """A robot file is missing, malformed or describes an invalid robot.

    Parameters
    ----------
    path : str or Path
        The file that was read.
    problem : str
        One line saying what is wrong, naming the key or field.
    line : int, optional
        1-based line number in the file, when it is known.

    Attributes
    ----------
    path : str
        The file, as given.
    line : int or None
        1-based line number, or None.
    problem : str
        The problem without the location.

    Examples
    --------
    >>> err = RobotFileError("robot.toml", 'unknown key "lenght" in cable 2', line=12)
    >>> str(err)
    'robot.toml:12: unknown key "lenght" in cable 2'
    >>> str(RobotFileError("robot.toml", "file not found"))
    'robot.toml: file not found'
    """

    def __init__(self, path: str | Path, problem: str, line: int | None = None) -> None:
        self.path = str(path)
        self.line = line
        self.problem = " ".join(str(problem).splitlines())
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {self.problem}")

    def __reduce__(self) -> tuple[type[RobotFileError], tuple[str, str, int | None]]:
        return (type(self), (self.path, self.problem, self.line))
