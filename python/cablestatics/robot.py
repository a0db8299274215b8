"""The robot model: anchors, attach points, weight, gravity and optional cable lengths."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from os import PathLike
from typing import Any

import numpy as np
import numpy.typing as npt

from . import _core, robot_file
from ._shared.arrays import readonly
from .errors import InputError, RobotError

__all__ = [
    "DEFAULT_UNITS",
    "LENGTH_UNITS",
    "STANDARD_GRAVITY",
    "Robot",
    "require_robot",
    "robot_with_lengths",
]

#: Acceleration of gravity (m/s^2) wherever a mass is needed (simulations): the platform's
#: mass is ``weight / STANDARD_GRAVITY``. The statics need none.
STANDARD_GRAVITY = 9.81

#: Length units a robot may state (``units`` in a robot file); only labels, nothing converts.
LENGTH_UNITS: tuple[str, ...] = ("m", "cm", "mm")
#: The length unit of a robot that states none.
DEFAULT_UNITS = "m"


def _not_numbers(value: Any) -> bool:
    """Whether ``value`` holds booleans, complex numbers or strings (refused, not read)."""
    try:
        return np.asarray(value).dtype.kind in "bcUS"
    except (TypeError, ValueError, OverflowError):
        return False


def _float_array(value: Any, field: str, expected: str) -> np.ndarray:
    """Convert ``value`` to a float64 array or raise a RobotError naming ``field``."""
    if _not_numbers(value):
        raise RobotError(f"{field} must be numbers with shape {expected}")
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise RobotError(f"{field} must be numbers with shape {expected}") from None


def _shape(shape: tuple[int, ...]) -> str:
    return "(" + ", ".join(str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"


def _vector(value: Any, field: str) -> np.ndarray:
    arr = _float_array(value, field, "(3,)")
    if arr.shape != (3,):
        raise RobotError(f"{field} must have shape (3,), got {_shape(arr.shape)}")
    return np.ascontiguousarray(arr)


def _points(value: Any, field: str, n: int | None) -> np.ndarray:
    expected = "(n, 3)" if n is None else f"({n}, 3)"
    arr = _float_array(value, field, expected)
    if n is None:
        if arr.ndim != 2 or arr.shape[1] != 3:
            raise RobotError(f"{field} must have shape (n, 3), got {_shape(arr.shape)}")
        if arr.shape[0] == 0:
            raise RobotError(f"{field} must have at least one row (one per cable)")
    elif arr.shape != (n, 3):
        raise RobotError(f"{field} must have shape ({n}, 3) like anchors, got {_shape(arr.shape)}")
    return np.ascontiguousarray(arr)


def _lengths(value: Any, n: int) -> np.ndarray:
    arr = _float_array(value, "lengths", f"({n},)")
    if arr.shape != (n,):
        raise RobotError(f"lengths must have shape ({n},), one per cable, got {_shape(arr.shape)}")
    return np.ascontiguousarray(arr)


def _scalar(value: Any, field: str) -> float:
    if _not_numbers(value):
        raise RobotError(f"{field} must be a number")
    try:
        arr = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError):
        raise RobotError(f"{field} must be a number") from None
    if arr.shape != ():
        raise RobotError(f"{field} must be a single number, got shape {_shape(arr.shape)}")
    return float(arr)


def _names(value: Iterable[str] | None, n: int) -> list[str]:
    if value is None:
        return [str(i + 1) for i in range(n)]
    if isinstance(value, str):
        raise RobotError(f"names must be a list of {n} strings, got one string")
    names = list(value)
    if len(names) != n:
        raise RobotError(f"names must be a list of {n} strings (one per cable), got {len(names)}")
    for name in names:
        if not isinstance(name, str):
            raise RobotError(f"names must be strings, got {type(name).__name__} {name!r}")
    return names


def _metadata(value: Any, field: str) -> str | None:
    """A description or source: None, or a string; a description is one line."""
    if value is None:
        return None
    if not isinstance(value, str):
        raise RobotError(f"{field} must be a string, got {type(value).__name__}")
    if field == "description" and ("\n" in value or "\r" in value):
        raise RobotError("description must be one line")
    return value


def _units(value: Any) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str) or value not in LENGTH_UNITS:
        allowed = ", ".join(f'"{unit}"' for unit in LENGTH_UNITS)
        raise RobotError(f"units must be one of {allowed}, got {value!r}")
    return value


def _fmt_vec(values: Iterable[float]) -> str:
    return "(" + ", ".join(f"{v:g}" for v in values) + ")"


class Robot:
    """A crane-type (suspended) cable-driven parallel robot.

    Cable ``i`` runs from the anchor ``a_i`` (base frame) to the attach point ``b_i``
    (platform frame). The platform's weight ``weight`` acts along ``gravity`` at its centre of
    mass, given in the platform frame. Inputs are converted with ``np.asarray(..., float)``
    (booleans and strings are refused);
    shapes are checked here and values (finite numbers, ``weight > 0``, ``lengths > 0``,
    non-zero gravity, distinct cables) by the native model, which also holds them to the
    supported range: coordinates and lengths at most ``1e20`` in magnitude, lengths and weight at
    least ``1e-20``, a robot at least ``1e-20`` across (or of no extent at all).

    Parameters
    ----------
    anchors : array_like, shape (n, 3)
        Cable exit points on the base, base frame.
    attach : array_like, shape (n, 3)
        Cable attach points on the platform, platform frame.
    weight : float
        Magnitude ``Q > 0`` of the platform's weight (required: tensions scale with it).
    gravity : array_like, shape (3,), default (0, 0, -1)
        Direction in which the weight acts; normalised (any non-zero scale).
    center_of_mass : array_like, shape (3,), default (0, 0, 0)
        Centre of mass in the platform frame.
    lengths : array_like, shape (n,), optional
        Cable lengths ``rho_i > 0``.
    names : sequence of str, optional
        Cable names, unique; default ``"1"``, ..., ``"n"``.
    name : str, default "robot"
        Name of the robot.
    description : str, optional
        One line saying what the robot is; None when absent.
    source : str, optional
        Where the design comes from (a citation); None when absent.
    units : {"m", "cm", "mm"}, optional
        The length unit of the coordinates and lengths; ``"m"`` when not given. It labels
        tables and plots; nothing is converted. The weight is a force, in newtons.

    Raises
    ------
    RobotError
        If a field has the wrong shape or an invalid value; the message names the field.

    Examples
    --------
    >>> robot = Robot([[0, 0, 0], [10, 0, 0], [0, 12, 0]], [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
    ...               weight=10, gravity=(0, 0, 1), lengths=[7.5, 10, 9.5], name="table3")
    >>> robot.n_cables, robot.names
    (3, ['1', '2', '3'])
    >>> robot
    Robot('table3', 3 cables, weight=10, gravity=(0, 0, 1), lengths=(7.5, 10, 9.5))
    >>> try:
    ...     Robot([[0, 0, 0], [1, 0, 0]], [[0, 0, 0]], weight=10)
    ... except RobotError as err:
    ...     print(err)
    attach must have shape (2, 3) like anchors, got (1, 3)
    """

    __slots__ = ("_description", "_native", "_source", "_units")

    _native: _core.NativeRobot
    _description: str | None
    _source: str | None
    _units: str | None

    def __init__(
        self,
        anchors: npt.ArrayLike,
        attach: npt.ArrayLike,
        weight: float,
        gravity: npt.ArrayLike = (0.0, 0.0, -1.0),
        center_of_mass: npt.ArrayLike = (0.0, 0.0, 0.0),
        lengths: npt.ArrayLike | None = None,
        names: Sequence[str] | None = None,
        name: str = "robot",
        description: str | None = None,
        source: str | None = None,
        units: str | None = None,
    ) -> None:
        anchors_arr = _points(anchors, "anchors", None)
        n = anchors_arr.shape[0]
        attach_arr = _points(attach, "attach", n)
        weight_f = _scalar(weight, "weight")
        gravity_arr = _vector(gravity, "gravity")
        com_arr = _vector(center_of_mass, "center_of_mass")
        lengths_arr = None if lengths is None else _lengths(lengths, n)
        names_list = _names(names, n)
        if not isinstance(name, str):
            raise RobotError(f"name must be a string, got {type(name).__name__}")
        self._description = _metadata(description, "description")
        self._source = _metadata(source, "source")
        self._units = _units(units)
        self._native = _core.NativeRobot(
            anchors_arr, attach_arr, weight_f, gravity_arr, com_arr, lengths_arr, names_list, name
        )

    @classmethod
    def _from_native(
        cls,
        native: _core.NativeRobot,
        description: str | None = None,
        source: str | None = None,
        units: str | None = None,
    ) -> Robot:
        robot = object.__new__(cls)
        robot._native = native
        robot._description = description
        robot._source = source
        robot._units = units
        return robot

    @classmethod
    def from_toml(cls, path: str | PathLike[str]) -> Robot:
        """Read a robot file (TOML); see :func:`cablestatics.load_robot`.

        Raises
        ------
        RobotFileError
            If the file is missing, malformed or describes an invalid robot.

        Examples
        --------
        >>> from importlib.resources import files
        >>> Robot.from_toml(files("cablestatics") / "robots" / "table3.toml").n_cables
        3
        """
        return robot_file.load(path, cls)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Robot:
        """Build a robot from the mapping of a robot file (the shape :meth:`to_dict` returns).

        Raises
        ------
        RobotError
            If a key is unknown or a field has the wrong type, shape or value.

        Examples
        --------
        >>> cable = {"anchor": [0, 0, 1], "attach": [0, 0, 0]}
        >>> robot = Robot.from_dict({"weight": 2.5, "cable": [cable]})
        >>> robot.n_cables, robot.weight
        (1, 2.5)
        """
        return robot_file.parse(data, cls)

    @property
    def n_cables(self) -> int:
        """Number of cables ``n``."""
        return int(self._native.n_cables)

    @property
    def name(self) -> str:
        """Name of the robot."""
        return str(self._native.name)

    @property
    def description(self) -> str | None:
        """One line saying what the robot is, or None.

        Examples
        --------
        >>> Robot([[0, 0, 2]], [[0, 0, 0]], weight=5, description="a hoist").description
        'a hoist'
        """
        return self._description

    @property
    def source(self) -> str | None:
        """Where the design comes from (a citation), or None."""
        return self._source

    @property
    def units(self) -> str:
        """The length unit of coordinates and lengths: ``"m"`` (the default), ``"cm"`` or
        ``"mm"``. Tensions are in newtons; stiffnesses in newtons per length unit.

        Examples
        --------
        >>> Robot([[0, 0, 2000]], [[0, 0, 0]], weight=5, units="mm").units
        'mm'
        >>> Robot([[0, 0, 2]], [[0, 0, 0]], weight=5).units
        'm'
        """
        return self._units or DEFAULT_UNITS

    @property
    def units_given(self) -> bool:
        """Whether the unit was stated (in the file or to the constructor), not defaulted."""
        return self._units is not None

    @property
    def names(self) -> list[str]:
        """Cable names, in cable order."""
        return list(self._native.names)

    @property
    def anchors(self) -> np.ndarray:
        """Anchors ``a_i``, shape (n, 3), base frame (read-only copy)."""
        return readonly(self._native.anchors)

    @property
    def attach(self) -> np.ndarray:
        """Attach points ``b_i`` as given, shape (n, 3), platform frame (read-only copy)."""
        return readonly(self._native.attach)

    @property
    def center_of_mass(self) -> np.ndarray:
        """Centre of mass, shape (3,), platform frame (read-only copy)."""
        return readonly(self._native.center_of_mass)

    @property
    def lengths(self) -> np.ndarray | None:
        """Cable lengths, shape (n,), or None when the robot has none."""
        lengths = self._native.lengths
        return None if lengths is None else readonly(lengths)

    @property
    def weight(self) -> float:
        """Magnitude ``Q`` of the weight."""
        return float(self._native.weight)

    @property
    def gravity(self) -> np.ndarray:
        """Unit direction of the weight, shape (3,)."""
        return readonly(self._native.gravity)

    @property
    def characteristic_length(self) -> float:
        """Length scale of the design, used for relative tolerances."""
        return float(self._native.characteristic_length)

    def cable_index(self, name: str) -> int:
        """Index (0-based) of the cable called ``name``.

        Raises
        ------
        InputError
            If no cable has that name.

        Examples
        --------
        >>> robot = Robot([[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [1, 0, 1]], weight=10,
        ...               names=["left", "right"])
        >>> robot.cable_index("right")
        1
        """
        names = self.names
        try:
            return names.index(name)
        except ValueError:
            listed = ", ".join(names)
            raise _core.InputError(f'no cable named "{name}" (cables: {listed})') from None

    def with_lengths(self, lengths: npt.ArrayLike) -> Robot:
        """Return a copy of the robot with the given cable lengths.

        Parameters
        ----------
        lengths : array_like, shape (n,)
            New lengths, all ``> 0``.

        Examples
        --------
        >>> robot = Robot([[0, 0, 0], [1, 0, 0]], [[0, 0, 0], [1, 0, 1]], weight=10)
        >>> robot.lengths is None
        True
        >>> robot.with_lengths([2, 3]).lengths
        array([2., 3.])
        """
        native = self._native.with_lengths(_lengths(lengths, self.n_cables))
        return Robot._from_native(native, self._description, self._source, self._units)

    def to_dict(self) -> dict[str, Any]:
        """The robot as plain Python data, in the layout of a robot file.

        :meth:`from_dict` rebuilds the same robot. Gravity is the normalised direction.
        ``description`` and ``source`` are present only when the robot has them.

        Examples
        --------
        >>> robot = Robot([[0, 0, 2]], [[0, 0, 0]], weight=5, lengths=[1.5], name="crane")
        >>> robot.to_dict()["cable"]
        [{'name': '1', 'anchor': [0.0, 0.0, 2.0], 'attach': [0.0, 0.0, 0.0], 'length': 1.5}]
        """
        lengths = self.lengths
        cables: list[dict[str, Any]] = []
        for i, (cable, anchor, attach) in enumerate(
            zip(self.names, self.anchors, self.attach, strict=True)
        ):
            entry: dict[str, Any] = {
                "name": cable,
                "anchor": anchor.tolist(),
                "attach": attach.tolist(),
            }
            if lengths is not None:
                entry["length"] = float(lengths[i])
            cables.append(entry)
        data: dict[str, Any] = {"name": self.name}
        if self._description is not None:
            data["description"] = self._description
        if self._source is not None:
            data["source"] = self._source
        if self._units is not None:
            data["units"] = self._units
        data.update(
            gravity=self.gravity.tolist(),
            weight=self.weight,
            center_of_mass=self.center_of_mass.tolist(),
            cable=cables,
        )
        return data

    def __reduce__(self) -> tuple[Any, tuple[dict[str, Any]]]:
        return (Robot.from_dict, (self.to_dict(),))

    def __repr__(self) -> str:
        parts = [
            repr(self.name),
            f"{self.n_cables} cable" + ("s" if self.n_cables != 1 else ""),
            f"weight={self.weight:g}",
            f"gravity={_fmt_vec(self.gravity)}",
        ]
        com = self.center_of_mass
        if np.any(com != 0):
            parts.append(f"center_of_mass={_fmt_vec(com)}")
        lengths = self.lengths
        if lengths is not None:
            parts.append(f"lengths={_fmt_vec(lengths)}")
        return "Robot(" + ", ".join(parts) + ")"


def require_robot(robot: Any) -> Robot:
    """``robot`` itself if it is a :class:`Robot`.

    Raises
    ------
    InputError
        Naming the type that was given instead.
    """
    if not isinstance(robot, Robot):
        raise InputError(f"robot must be a cablestatics.Robot, got {type(robot).__name__}")
    return robot


def robot_with_lengths(robot: Any, lengths: npt.ArrayLike | None) -> Robot:
    """The robot to solve: ``robot`` with ``lengths``, or as it is when ``lengths`` is None.

    Raises
    ------
    InputError
        If ``robot`` is not a :class:`Robot`.
    RobotError
        If the lengths are invalid, or None while the robot has no lengths.
    """
    require_robot(robot)
    if lengths is not None:
        return robot.with_lengths(lengths)
    if robot.lengths is None:
        raise RobotError("robot has no cable lengths: give lengths")
    return robot
