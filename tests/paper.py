"""The robots and published equilibria of Tables I-IV of the paper, as test data.

M. Carricato and J.-P. Merlet, "Stability Analysis of Underconstrained Cable-Driven Parallel
Robots", IEEE Transactions on Robotics 29(1), 2013. The printed tables are transcribed in
``tests/data/paper_tables.json``; this module turns every row into a robot, a pose, the set of
taut cables and the printed tensions and stability classes.

Tables I and II give the pose of a 2-2 robot by its operation mode and the angle theta: the
rotation matrix is the paper's ``R_I`` (eq. 21) or ``R_II`` (eq. 22) and ``G = (Gx, 0, Gz)``.
Tables III and IV give the Euler parameters ``(e0, e1, e2, e3)`` (the unnormalised quaternion)
and ``(x, y, z)``.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import cablestatics as cs

DATA_FILE = Path(__file__).parent / "data" / "paper_tables.json"
TABLES: dict = json.loads(DATA_FILE.read_text())

#: The paper's z axis points along the weight.
GRAVITY = (0.0, 0.0, 1.0)
WEIGHT = 10.0

#: Robot of each table, by the key of ``paper_tables.json`` and the built-in example name.
ROBOT_KEYS = {name: f"{name}_robot" for name in ("fig4", "fig5", "table3", "table4")}
TABLE_ROBOT = {1: "fig4", 2: "fig5", 3: "table3", 4: "table4"}

#: Tensions are printed with two decimals; the poses with four (Tables I-II) or six digits.
TENSION_ABS = 0.01


def robot_data(example: str) -> dict:
    """The published geometry of a robot (``anchors``, ``attach``, ``lengths``, ``weight``)."""
    return TABLES[ROBOT_KEYS[example]]


def paper_robot(example: str) -> cs.Robot:
    """Build one of the paper's robots from the transcribed table data."""
    data = robot_data(example)
    return cs.Robot(
        data["anchors"],
        data["attach"],
        weight=float(data["weight"]),
        gravity=GRAVITY,
        lengths=data["lengths"],
        name=example,
    )


def rotation_mode_i(theta: float) -> np.ndarray:
    """Rotation matrix of operation mode I, the paper's eq. (21)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rotation_mode_ii(theta: float) -> np.ndarray:
    """Rotation matrix of operation mode II, the paper's eq. (22).

    The y' axis points opposite to y; every such matrix is a half-turn (trace -1).
    """
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0.0, s], [0.0, -1.0, 0.0], [s, 0.0, -c]])


@dataclass(frozen=True)
class PaperRow:
    """One printed equilibrium.

    Attributes
    ----------
    table, row:
        Table number (1-4) and 1-based row ("Conf.") number.
    position, rotation:
        ``G`` in the base frame and the rotation matrix of the platform.
    taut:
        0-based indices of the cables the paper has in tension.
    tensions:
        Printed tensions of all cables (0 for slack ones).
    spatial:
        Printed class of the spatial reduced Hessian.
    planar:
        Expected class of the planar reduced Hessian (eqs. 30-32), ``None`` where the paper
        prints none. Equal to ``planar_printed`` except at Table I row 13, see
        :data:`TABLE1_ROW13_PLANAR_PRINTED`.
    planar_printed:
        The planar class as printed.
    euler_parameters:
        Printed ``(e0, e1, e2, e3)`` for Tables III-IV, ``None`` for Tables I-II.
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

    @property
    def id(self) -> str:
        """Test id such as ``"table1-row3"``."""
        return f"table{self.table}-row{self.row}"

    @property
    def example(self) -> str:
        """Name of the robot of this row among the built-in examples."""
        return TABLE_ROBOT[self.table]

    def robot(self) -> cs.Robot:
        """The robot of this row, built from the transcribed data."""
        return paper_robot(self.example)

    def pose(self) -> cs.Pose:
        """The printed pose (from the Euler parameters or from ``R_I``/``R_II``)."""
        if self.euler_parameters is not None:
            return cs.Pose.from_euler_parameters(self.position, self.euler_parameters)
        return cs.Pose.from_matrix(self.position, self.rotation)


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


def table1_rows() -> list[PaperRow]:
    """Table I: the Fig. 4 robot, 12 two-cable equilibria and one with cable 2 alone."""
    rows = []
    for k, (mode, gx, gz, theta, tau1, tau2, planar, spatial) in enumerate(
        TABLES["table1"]["rows"], start=1
    ):
        if mode == "-":
            # Row 13 prints no mode: cable 2 hangs vertically with G below B2, which is
            # operation mode II with theta = pi/2.
            mode, taut, expected_planar = "II", (1,), TABLE1_ROW13_PLANAR
        else:
            taut, expected_planar = (0, 1), planar
        rotation = rotation_mode_i(theta) if mode == "I" else rotation_mode_ii(theta)
        rows.append(
            PaperRow(
                table=1,
                row=k,
                position=np.array([gx, 0.0, gz]),
                rotation=rotation,
                taut=taut,
                tensions=np.array([tau1, tau2]),
                spatial=spatial,
                planar=expected_planar,
                planar_printed=planar,
            )
        )
    return rows


def table2_rows() -> list[PaperRow]:
    """Table II: the Fig. 5 robot (operation mode I), both cables taut."""
    return [
        PaperRow(
            table=2,
            row=k,
            position=np.array([gx, 0.0, gz]),
            rotation=rotation_mode_i(theta),
            taut=(0, 1),
            tensions=np.array([tau1, tau2]),
            spatial=spatial,
            planar=planar,
            planar_printed=planar,
        )
        for k, (gx, gz, theta, tau1, tau2, planar, spatial) in enumerate(
            TABLES["table2"]["rows"], start=1
        )
    ]


def _euler_rows(table: int, n: int) -> list[PaperRow]:
    rows = []
    for k, values in enumerate(TABLES[f"table{table}"]["rows"], start=1):
        e = tuple(float(v) for v in values[:4])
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


def all_rows() -> list[PaperRow]:
    """Every printed row of Tables I-IV."""
    return table1_rows() + table2_rows() + table3_rows() + table4_rows()
