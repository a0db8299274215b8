"""The paper's printed Tables I-IV and robots, and how each printed row is read.

M. Carricato and J.-P. Merlet, "Stability Analysis of Underconstrained Cable-Driven Parallel
Robots", IEEE Transactions on Robotics 29(1), 2013, prints the equilibria of four robots:
Table I every real equilibrium of the 2-2 robot of Fig. 4, Table II the equilibria with positive
tensions of the 2-2 robot of Fig. 5, Tables III and IV those with nonnegative tensions of a 3-3
and a 4-4 robot. The printed values are transcribed in ``data/paper_tables.json`` of this
package (:func:`printed_tables`); :func:`table_rows` reads each printed row as a pose, a taut
set, tensions and stability classes.

Tables I and II give the pose of a 2-2 robot by its operation mode and the angle theta: the
rotation matrix is the paper's ``R_I`` (eq. 21) or ``R_II`` (eq. 22) and ``G = (Gx, 0, Gz)``.
Tables III and IV give the Euler parameters ``(e0, e1, e2, e3)`` (the unnormalised quaternion)
and ``(x, y, z)``. :mod:`cablestatics.paper` compares them with what cablestatics computes.

Examples
--------
>>> from cablestatics.paper import data as paper_data
>>> row = paper_data.table_rows("III")[0]
>>> row.taut, row.tensions.tolist(), row.spatial
((0, 1, 2), [5.26, 5.11, 5.81], '>')
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
from importlib import resources
from typing import Any

import numpy as np

from ..errors import InputError
from ..pose import Pose
from ..robot import Robot

__all__ = [
    "CITATION",
    "GRAVITY",
    "ROBOT_KEYS",
    "ROMAN",
    "TABLE1_ROW13_PLANAR",
    "TABLE1_ROW13_PLANAR_PRINTED",
    "TABLES",
    "TABLE_INFO",
    "TABLE_ROBOT",
    "TENSION_ABS",
    "WEIGHT",
    "PaperRow",
    "TableInfo",
    "all_rows",
    "paper_robot",
    "printed_tables",
    "robot_data",
    "rotation_mode_i",
    "rotation_mode_ii",
    "table1_rows",
    "table2_rows",
    "table3_rows",
    "table4_rows",
    "table_number",
    "table_rows",
]

CITATION = (
    'M. Carricato and J.-P. Merlet, "Stability Analysis of Underconstrained Cable-Driven '
    'Parallel Robots", IEEE Transactions on Robotics 29(1), 2013'
)

#: The paper's z axis points along the weight.
GRAVITY = (0.0, 0.0, 1.0)
#: The weight Q of every platform in the paper.
WEIGHT = 10.0
#: Tensions are printed with two decimals.
TENSION_ABS = 0.01

ROMAN = ("I", "II", "III", "IV")


@dataclasses.dataclass(frozen=True)
class TableInfo:
    """What a printed table is about.

    Attributes
    ----------
    number : int
        1 to 4.
    caption : str
        The paper's caption, shortened.
    example : str
        The built-in example robot of the table.
    listed : {"all", "feasible"}
        Which equilibria the paper prints: every real one (Table I) or only those with
        nonnegative tensions (Tables II-IV).
    position_decimals, angle_decimals : int
        Printed decimals of G (and of the Euler parameters) and of theta.
    figure : int or None
        The figure that draws the table's robot (4 or 5), if any.
    """

    number: int
    caption: str
    example: str
    listed: str
    position_decimals: int
    angle_decimals: int
    figure: int | None

    @property
    def numeral(self) -> str:
        """The table's Roman numeral, as the paper numbers it."""
        return ROMAN[self.number - 1]

    @property
    def planar(self) -> bool:
        """Whether the table gives poses by mode and theta (a 2-2 robot)."""
        return self.number in (1, 2)


TABLE_INFO: dict[int, TableInfo] = {
    1: TableInfo(
        1, "Real equilibrium configurations of the robot of Fig. 4", "fig4", "all", 4, 4, 4
    ),
    2: TableInfo(
        2, "Equilibrium configurations of the 2-2 robot of Fig. 5", "fig5", "feasible", 5, 4, 5
    ),
    3: TableInfo(3, "Stability analysis of a 3-3 robot", "table3", "feasible", 6, 6, None),
    4: TableInfo(4, "Stability analysis of a 4-4 robot", "table4", "feasible", 6, 6, None),
}

#: Robot of each table, by the key of ``paper_tables.json`` and the built-in example name.
ROBOT_KEYS = {info.example: f"{info.example}_robot" for info in TABLE_INFO.values()}
TABLE_ROBOT = {number: info.example for number, info in TABLE_INFO.items()}


@functools.cache
def _data_text() -> str:
    return (resources.files("cablestatics") / "data" / "paper_tables.json").read_text("utf-8")


def printed_tables() -> dict[str, Any]:
    """The transcription of the paper's robots and Tables I-IV, a fresh copy on every call.

    Keys ``table1`` to ``table4`` (``columns`` and ``rows`` as printed) and ``fig4_robot``,
    ``fig5_robot``, ``table3_robot``, ``table4_robot`` (``anchors``, ``attach``, ``lengths``,
    ``weight``).

    Examples
    --------
    >>> printed_tables()["table3"]["rows"][0][-1]
    '>'
    """
    return json.loads(_data_text())


#: The transcription as loaded when the module was imported (see :func:`printed_tables`).
TABLES: dict[str, Any] = printed_tables()


def table_number(value: int | str) -> int:
    """A table number from ``1``-``4`` or ``"I"``-``"IV"``.

    Raises
    ------
    InputError
        If there is no such table.

    Examples
    --------
    >>> table_number("III"), table_number("2"), table_number(4)
    (3, 2, 4)
    """
    text = str(value).strip()
    if text.upper() in ROMAN:
        return ROMAN.index(text.upper()) + 1
    if text in {"1", "2", "3", "4"} and not isinstance(value, bool):
        return int(text)
    raise InputError(f'unknown table "{value}": the paper has Tables 1-4 (I-IV)')


def robot_data(example_name: str) -> dict[str, Any]:
    """The published geometry of a robot (``anchors``, ``attach``, ``lengths``, ``weight``).

    Examples
    --------
    >>> robot_data("fig4")["lengths"]
    [6.5, 6.5]
    """
    return printed_tables()[ROBOT_KEYS[example_name]]


def paper_robot(example_name: str) -> Robot:
    """One of the paper's robots, built from the transcribed data (not from the example file).

    Examples
    --------
    >>> paper_robot("table3").lengths
    array([ 7.5, 10. ,  9.5])
    """
    data = robot_data(example_name)
    return Robot(
        data["anchors"],
        data["attach"],
        weight=float(data["weight"]),
        gravity=GRAVITY,
        lengths=data["lengths"],
        name=example_name,
    )


def rotation_mode_i(theta: float) -> np.ndarray:
    """Rotation matrix of operation mode I, the paper's eq. (21).

    Examples
    --------
    >>> rotation_mode_i(0.0).tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [-0.0, 0.0, 1.0]]
    """
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_mode_ii(theta: float) -> np.ndarray:
    """Rotation matrix of operation mode II, the paper's eq. (22).

    The y' axis points opposite to y; every such matrix is a half-turn (trace -1).

    Examples
    --------
    >>> float(np.trace(rotation_mode_ii(0.3)))
    -1.0
    """
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, -1.0, 0.0], [s, 0.0, -c]])


@dataclasses.dataclass(frozen=True)
class PaperRow:
    """One printed equilibrium, read as a pose, a taut set, tensions and classes.

    Attributes
    ----------
    table, row : int
        Table number (1-4) and 1-based row ("Conf.") number.
    position, rotation : ndarray
        ``G`` in the base frame and the rotation matrix of the platform.
    taut : tuple of int
        0-based indices of the cables the paper has in tension.
    tensions : ndarray
        Printed tensions of all cables (0 for slack ones).
    spatial : str
        Printed class of the spatial reduced Hessian.
    planar : str or None
        Expected class of the planar reduced Hessian (eqs. 30-32), None where the paper
        prints none. Equal to ``planar_printed`` except at Table I row 13, see
        :data:`TABLE1_ROW13_PLANAR_PRINTED`.
    planar_printed : str or None
        The planar class as printed.
    euler_parameters : tuple of 4 floats or None
        Printed ``(e0, e1, e2, e3)`` for Tables III-IV, None for Tables I-II.
    mode, mode_printed : str or None
        Operation mode of Tables I-II: as read (``"I"`` or ``"II"``) and as printed (Table I
        row 13 prints ``"-"``: it is mode II); None for Tables III-IV.
    theta : float or None
        Printed theta of Tables I-II, else None.
    """

    table: int
    row: int
    position: np.ndarray
    rotation: np.ndarray
    taut: tuple[int, ...]
    tensions: np.ndarray
    spatial: str
    planar: str | None
    planar_printed: str | None
    euler_parameters: tuple[float, float, float, float] | None = None
    mode: str | None = None
    mode_printed: str | None = None
    theta: float | None = None

    @property
    def id(self) -> str:
        """Test id such as ``"table1-row3"``."""
        return f"table{self.table}-row{self.row}"

    @property
    def example(self) -> str:
        """Name of the robot of this row among the built-in examples."""
        return TABLE_ROBOT[self.table]

    def robot(self) -> Robot:
        """The robot of this row, built from the transcribed data."""
        return paper_robot(self.example)

    def pose(self) -> Pose:
        """The printed pose (from the Euler parameters or from ``R_I``/``R_II``)."""
        if self.euler_parameters is not None:
            return Pose.from_euler_parameters(self.position, self.euler_parameters)
        return Pose.from_matrix(self.position, self.rotation)


#: Table I row 13 has one taut cable (cable 2, vertical, carrying the whole weight) and cable 1
#: slack. The paper prints the planar class "<", which is what one gets by wrongly keeping the
#: slack cable 1 as a constraint. With the taut cable alone the planar reduced Hessian (2x2, on
#: dx and dtheta_y) is indefinite: swinging about A2 raises G, tipping about B2 lowers it.
TABLE1_ROW13_PLANAR_PRINTED = "<"
TABLE1_ROW13_PLANAR = "<>"


def _quaternion_matrix(e: tuple[float, float, float, float]) -> np.ndarray:
    """Rotation matrix of unnormalised Euler parameters (scalar first, Hamilton)."""
    w, x, y, z = np.asarray(e, dtype=float) / np.linalg.norm(e)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _mode_rotation(mode: str, theta: float) -> np.ndarray:
    return rotation_mode_i(theta) if mode == "I" else rotation_mode_ii(theta)


def table1_rows() -> list[PaperRow]:
    """Table I: the Fig. 4 robot, 12 two-cable equilibria and one with cable 2 alone.

    Examples
    --------
    >>> row = table1_rows()[12]
    >>> row.mode_printed, row.mode, row.taut, row.planar_printed, row.planar
    ('-', 'II', (1,), '<', '<>')
    """
    rows = []
    for k, (mode, gx, gz, theta, tau1, tau2, planar, spatial) in enumerate(
        printed_tables()["table1"]["rows"], start=1
    ):
        if mode == "-":
            # Row 13 prints no mode: cable 2 hangs vertically with G below B2, which is
            # operation mode II with theta = pi/2.
            read, taut, expected_planar = "II", (1,), TABLE1_ROW13_PLANAR
        else:
            read, taut, expected_planar = mode, (0, 1), planar
        rows.append(
            PaperRow(
                table=1,
                row=k,
                position=np.array([gx, 0.0, gz], dtype=float),
                rotation=_mode_rotation(read, theta),
                taut=taut,
                tensions=np.array([tau1, tau2], dtype=float),
                spatial=spatial,
                planar=expected_planar,
                planar_printed=planar,
                mode=read,
                mode_printed=mode,
                theta=float(theta),
            )
        )
    return rows


def table2_rows() -> list[PaperRow]:
    """Table II: the Fig. 5 robot (operation mode I), both cables taut."""
    return [
        PaperRow(
            table=2,
            row=k,
            position=np.array([gx, 0.0, gz], dtype=float),
            rotation=rotation_mode_i(theta),
            taut=(0, 1),
            tensions=np.array([tau1, tau2], dtype=float),
            spatial=spatial,
            planar=planar,
            planar_printed=planar,
            mode="I",
            theta=float(theta),
        )
        for k, (gx, gz, theta, tau1, tau2, planar, spatial) in enumerate(
            printed_tables()["table2"]["rows"], start=1
        )
    ]


def _euler_rows(table: int, n: int) -> list[PaperRow]:
    rows = []
    for k, values in enumerate(printed_tables()[f"table{table}"]["rows"], start=1):
        e = (float(values[0]), float(values[1]), float(values[2]), float(values[3]))
        position = np.array(values[4:7], dtype=float)
        tensions = np.array(values[7 : 7 + n], dtype=float)
        taut = tuple(i for i in range(n) if tensions[i] != 0.0)
        rows.append(
            PaperRow(
                table=table,
                row=k,
                position=position,
                rotation=_quaternion_matrix(e),
                taut=taut,
                tensions=tensions,
                spatial=values[-1],
                planar=None,
                planar_printed=None,
                euler_parameters=e,
            )
        )
    return rows


def table3_rows() -> list[PaperRow]:
    """Table III: the 3-3 robot, all cables taut in all six rows."""
    return _euler_rows(3, 3)


def table4_rows() -> list[PaperRow]:
    """Table IV: the 4-4 robot; rows 1-2 all taut, row 3 with cables 2 and 4 slack."""
    return _euler_rows(4, 4)


def table_rows(table: int | str) -> list[PaperRow]:
    """The printed rows of one table (``1``-``4`` or ``"I"``-``"IV"``).

    Examples
    --------
    >>> [len(table_rows(k)) for k in ("I", "II", "III", "IV")]
    [13, 6, 6, 3]
    """
    readers = {1: table1_rows, 2: table2_rows, 3: table3_rows, 4: table4_rows}
    return readers[table_number(table)]()


def all_rows() -> list[PaperRow]:
    """Every printed row of Tables I-IV."""
    return table1_rows() + table2_rows() + table3_rows() + table4_rows()
