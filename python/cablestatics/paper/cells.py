"""One printed cell of the paper's tables against its computed value, and the known
disagreements with the print.

A :class:`Cell` compares one column of one row to the printed digits: one unit in the last
printed digit (0.01 for tensions), and equal modes and stability classes. The one known
disagreement, Table I row 13's planar class, is in :data:`KNOWN_DISAGREEMENTS` with its reason.
"""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction
from typing import Any

from ..equilibrium import Equilibrium
from .data import (
    ROMAN,
    TABLE1_ROW13_PLANAR,
    TABLE1_ROW13_PLANAR_PRINTED,
    PaperRow,
    TableInfo,
)

__all__ = ["COLUMN_LABELS", "KNOWN_DISAGREEMENTS", "Cell", "Disagreement", "row_cells"]


@dataclasses.dataclass(frozen=True)
class Disagreement:
    """A printed value that cablestatics knowingly does not reproduce, and why.

    Attributes
    ----------
    table, row : int
        Where it is printed.
    column : str
        The column key (see :class:`Cell`).
    printed, computed : str
        The printed value and the value cablestatics gives.
    reason : str
        Why the computed value is the right one, in two sentences.
    """

    table: int
    row: int
    column: str
    printed: str
    computed: str
    reason: str

    @property
    def where(self) -> str:
        """E.g. ``"Table I row 13 planar H_r"``."""
        return f"Table {ROMAN[self.table - 1]} row {self.row} {COLUMN_LABELS[self.column]}"


KNOWN_DISAGREEMENTS: tuple[Disagreement, ...] = (
    Disagreement(
        table=1,
        row=13,
        column="planar",
        printed=TABLE1_ROW13_PLANAR_PRINTED,
        computed=TABLE1_ROW13_PLANAR,
        reason=(
            "Only cable 2 is taut and a slack cable imposes no constraint: with cable 2 alone "
            "the planar reduced Hessian is indefinite (swinging about A2 raises G, turning "
            "about B2 lowers it). The printed < is what keeping the slack cable 1 as a "
            "constraint gives (docs/stability.md)."
        ),
    ),
)

#: How each column key is shown.
COLUMN_LABELS = {
    "mode": "mode",
    "Gx": "Gx",
    "Gz": "Gz",
    "theta": "theta",
    "e1": "e1",
    "e2": "e2",
    "e3": "e3",
    "x": "x",
    "y": "y",
    "z": "z",
    "planar": "planar H_r",
    "spatial": "spatial H_r",
    **{f"tau{i}": f"tau{i}" for i in range(1, 7)},
}


@dataclasses.dataclass(frozen=True)
class Cell:
    """One printed value beside the computed one.

    Attributes
    ----------
    column : str
        Column key: ``mode``, ``Gx``, ``Gz``, ``theta`` (Tables I-II), ``e1``-``e3``, ``x``,
        ``y``, ``z`` (Tables III-IV), ``tau1``..``taun``, ``planar`` (Tables I-II) and
        ``spatial`` (the class of the spatial reduced Hessian).
    printed : float or str
        The value as printed (``e0 = 1`` scaling for Euler parameters).
    computed : float or str or None
        The value cablestatics computes (None if no class is computed).
    expected : float or str
        What the printed value means, where it differs from the print: ``"II"`` for the
        mode ``"-"`` of Table I row 13; else equal to ``printed``.
    tolerance : float or None
        Largest difference that counts as a match, for numbers: one unit in the last printed
        digit. None for the mode and the classes, which must be equal.
    decimals : int or None
        Printed decimals of a number.
    status : {"match", "drift", "disagreement"}
        ``"disagreement"`` only for a :data:`KNOWN_DISAGREEMENTS` entry, exactly as documented.
    """

    column: str
    printed: float | str
    computed: float | str | None
    expected: float | str
    tolerance: float | None
    decimals: int | None
    status: str

    @property
    def label(self) -> str:
        """The column as shown, e.g. ``"planar H_r"``."""
        return COLUMN_LABELS[self.column]

    @property
    def difference(self) -> float | None:
        """``computed - printed`` for numbers (angles wrapped to ``(-pi, pi]``), else None."""
        if not isinstance(self.computed, float) or not isinstance(self.printed, float):
            return None
        delta = self.computed - self.printed
        if self.column == "theta":
            delta = math.remainder(delta, 2.0 * math.pi)
        return delta

    def printed_text(self) -> str:
        """The value as the paper prints it (angles that are multiples of pi/6 as such).

        Examples
        --------
        >>> from cablestatics.paper import reproduce
        >>> cell = reproduce([2]).tables[0].rows[1].cell("theta")
        >>> cell.printed_text(), cell.computed_text()
        ('2pi/3', '2.094395')
        """
        if isinstance(self.printed, str):
            return self.printed
        if self.column == "theta":
            symbolic = _pi_fraction(self.printed)
            if symbolic is not None:
                return symbolic
        return _number(self.printed, self.decimals)

    def computed_text(self, extra: int = 2) -> str:
        """The computed value, numbers with ``extra`` more decimals than printed; angles in
        ``[0, 2 pi)``."""
        if self.computed is None:
            return "none"
        if isinstance(self.computed, str):
            return self.computed
        value = self.computed
        if self.column == "theta":
            value %= 2.0 * math.pi
            if self.decimals is not None and value >= 2.0 * math.pi - 0.5 * 10.0**-self.decimals:
                value = 0.0
        return _number(value, None if self.decimals is None else self.decimals + extra)

    def to_dict(self) -> dict[str, Any]:
        """Plain data: the attributes and the ``difference``."""
        return {
            "column": self.column,
            "printed": self.printed,
            "computed": _finite(self.computed),
            "expected": self.expected,
            "difference": _finite(self.difference),
            "tolerance": self.tolerance,
            "status": self.status,
        }


def _finite(value: float | str | None) -> float | str | None:
    """None for a number that is not finite (JSON has no NaN)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _number(value: float, decimals: int | None) -> str:
    if not math.isfinite(value):
        return "none"
    return f"{value + 0.0:.{6 if decimals is None else decimals}f}"


def _pi_fraction(value: float) -> str | None:
    """``"0"``, ``"pi/2"``, ``"2pi/3"``, ... if ``value`` is k pi / 6 to round-off, else None."""
    for k in range(12):
        if abs(value - k * math.pi / 6.0) <= 1e-12:
            fraction = Fraction(k, 6)
            if k == 0:
                return "0"
            top = "pi" if fraction.numerator == 1 else f"{fraction.numerator}pi"
            return top if fraction.denominator == 1 else f"{top}/{fraction.denominator}"
    return None


def _known(table: int, row: int, column: str) -> Disagreement | None:
    for known in KNOWN_DISAGREEMENTS:
        if (known.table, known.row, known.column) == (table, row, column):
            return known
    return None


def _number_cell(column: str, printed: float, computed: float, decimals: int) -> Cell:
    tolerance = 10.0**-decimals
    cell = Cell(column, float(printed), float(computed), float(printed), tolerance, decimals, "")
    delta = cell.difference
    ok = delta is not None and abs(delta) <= tolerance * (1.0 + 1e-9)
    return dataclasses.replace(cell, status="match" if ok else "drift")


def _text_cell(
    table: int, row: int, column: str, printed: str, computed: str | None, expected: str
) -> Cell:
    known = _known(table, row, column)
    if known is not None and (printed, computed) == (known.printed, known.computed):
        status = "disagreement"
    else:
        status = "match" if computed == expected else "drift"
    return Cell(column, printed, computed, expected, None, None, status)


def row_cells(info: TableInfo, printed: PaperRow, eq: Equilibrium) -> list[Cell]:
    """Every printed column of ``printed`` beside the computed equilibrium ``eq``."""
    table, row = printed.table, printed.row
    cells = []
    if info.planar:
        if printed.mode_printed is not None:
            cells.append(
                _text_cell(table, row, "mode", printed.mode_printed, eq.mode, printed.mode or "")
            )
        plane = eq.plane_position
        gx, gz = (eq.position[0], eq.position[2]) if plane is None else plane
        digits = info.position_decimals
        cells.append(_number_cell("Gx", printed.position[0], gx, digits))
        cells.append(_number_cell("Gz", printed.position[2], gz, digits))
        theta = math.nan if eq.theta is None else eq.theta
        assert printed.theta is not None
        cells.append(_number_cell("theta", printed.theta, theta, info.angle_decimals))
    else:
        assert printed.euler_parameters is not None
        euler = eq.pose.euler_parameters
        for k in (1, 2, 3):
            cells.append(
                _number_cell(f"e{k}", printed.euler_parameters[k], euler[k], info.position_decimals)
            )
        for k, axis in enumerate("xyz"):
            cells.append(
                _number_cell(axis, printed.position[k], eq.position[k], info.position_decimals)
            )
    for i, tau in enumerate(printed.tensions):
        cells.append(_number_cell(f"tau{i + 1}", tau, eq.tensions[i], 2))
    if info.planar:
        assert printed.planar_printed is not None
        cells.append(
            _text_cell(
                table,
                row,
                "planar",
                printed.planar_printed,
                eq.planar_stability,
                printed.planar_printed,
            )
        )
    cells.append(_text_cell(table, row, "spatial", printed.spatial, eq.stability, printed.spatial))
    return cells
