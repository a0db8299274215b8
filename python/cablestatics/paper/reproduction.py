"""The paper's Tables I-IV recomputed from the robots' cable lengths and compared with the print.

:func:`reproduce` solves the built-in examples ``fig4``, ``fig5``, ``table3`` and ``table4``
(the robots of the paper's Tables I-IV, see :mod:`cablestatics.paper.data`) from their cable
lengths alone with :func:`cablestatics.solve`, pairs each printed row with the computed
equilibrium with the same taut cables nearest to the printed pose, and compares them column by
column to the printed digits: one unit in the last printed digit (0.01 for tensions), and equal
modes and stability classes. It also lists the computed equilibria a table should print but
does not (every real one for Table I, the feasible ones for Tables II-IV), the printed rows that
were not found, and where the built-in robots differ from the printed ones. The one known
disagreement with the paper, Table I row 13's planar class, is in :data:`KNOWN_DISAGREEMENTS`
with its reason. ``cablestatics paper`` prints the comparison.

The printed data and how rows are read (:class:`PaperRow`, :func:`table_rows`, ...) are
in :mod:`cablestatics.paper.data`; the package :mod:`cablestatics.paper` exports both.

Examples
--------
>>> from cablestatics import paper
>>> rep = paper.reproduce(tables=[1])
>>> rep.ok, [d.where for d in rep.disagreements]
(True, ['Table I row 13 planar H_r'])
>>> cell = rep.tables[0].rows[0].cell("tau1")
>>> cell.printed, round(cell.computed, 2), cell.status
(4.4, 4.4, 'match')
"""

from __future__ import annotations

import dataclasses
import json
from collections.abc import Iterable
from typing import Any

import numpy as np

from ..equilibrium import Equilibrium
from ..errors import InputError
from ..io import example
from ..robot import Robot
from ..solve import SolveResult, solve
from .cells import KNOWN_DISAGREEMENTS, Cell, Disagreement, row_cells
from .data import (
    CITATION,
    GRAVITY,
    TABLE_INFO,
    PaperRow,
    TableInfo,
    robot_data,
    table_number,
    table_rows,
)

__all__ = [
    "KNOWN_DISAGREEMENTS",
    "MATCH_RADIUS",
    "Cell",
    "Disagreement",
    "Reproduction",
    "RowComparison",
    "TableComparison",
    "compare_table",
    "reproduce",
]

#: Largest pose distance (``|dG| + L |dR|_F``, L the platform radius) at which a computed
#: equilibrium is paired with a printed row. Far above the printed precision, far below the
#: distance between two equilibria of one table, so a drifting value is reported as a drift
#: of that row rather than as a row that was not found.
MATCH_RADIUS = 0.25


@dataclasses.dataclass(frozen=True)
class RowComparison:
    """One printed row and the computed equilibrium paired with it.

    Attributes
    ----------
    printed : PaperRow
        The printed row.
    equilibrium : Equilibrium or None
        The computed equilibrium with the printed taut cables nearest to the printed pose,
        within :data:`MATCH_RADIUS`; None if there is none (the row was not found).
    number : int or None
        Its 1-based number in ``cablestatics solve --all`` (``solve(robot, all=True)``).
    cells : tuple of Cell
        The printed columns, in the paper's order (empty if not found).
    """

    printed: PaperRow
    equilibrium: Equilibrium | None
    number: int | None
    cells: tuple[Cell, ...]

    @property
    def table(self) -> int:
        """Table number."""
        return self.printed.table

    @property
    def row(self) -> int:
        """Row ("Conf.") number."""
        return self.printed.row

    @property
    def status(self) -> str:
        """``"missing"``, ``"drift"``, ``"disagreement"`` (only documented ones) or ``"match"``."""
        if self.equilibrium is None:
            return "missing"
        for status in ("drift", "disagreement"):
            if any(cell.status == status for cell in self.cells):
                return status
        return "match"

    def cell(self, column: str) -> Cell:
        """The cell of a column key such as ``"tau1"``.

        Raises
        ------
        KeyError
            If the table has no such column.
        """
        for cell in self.cells:
            if cell.column == column:
                return cell
        raise KeyError(column)

    def to_dict(self) -> dict[str, Any]:
        """Plain data: ``table``, ``row``, ``status``, ``number``, ``taut`` and ``cells``."""
        return {
            "table": self.table,
            "row": self.row,
            "status": self.status,
            "number": self.number,
            "taut": list(self.printed.taut),
            "cells": [cell.to_dict() for cell in self.cells],
        }


@dataclasses.dataclass(frozen=True)
class TableComparison:
    """One table recomputed from the cable lengths and compared with the print.

    Attributes
    ----------
    info : TableInfo
        Which table.
    robot : Robot
        The built-in example that was solved.
    result : SolveResult
        Every real equilibrium (``solve(robot, all=True)``).
    rows : tuple of RowComparison
        One per printed row.
    unlisted : tuple of (int, Equilibrium)
        Computed equilibria, with their numbers, that the table should print (every real one
        for Table I, the feasible ones otherwise) but that no printed row is paired with.
    robot_differences : tuple of str
        Where the example robot differs from the robot the paper prints (empty if nowhere).
    """

    info: TableInfo
    robot: Robot
    result: SolveResult
    rows: tuple[RowComparison, ...]
    unlisted: tuple[tuple[int, Equilibrium], ...]
    robot_differences: tuple[str, ...]

    @property
    def number(self) -> int:
        """Table number."""
        return self.info.number

    @property
    def unprinted(self) -> int:
        """Computed equilibria the table rightly leaves out (infeasible, Tables II-IV)."""
        paired = sum(row.equilibrium is not None for row in self.rows)
        return len(self.result) - paired - len(self.unlisted)

    def drifts(self) -> list[str]:
        """One line per difference from the print beyond its precision (empty if none)."""
        name = f"Table {self.info.numeral}"
        lines = [f"{name}: {text}" for text in self.robot_differences]
        for row in self.rows:
            if row.equilibrium is None:
                taut = ", ".join(self.robot.names[i] for i in row.printed.taut)
                lines.append(
                    f"{name} row {row.row}: not found (no computed equilibrium with taut "
                    f"cables {taut} within {MATCH_RADIUS:g} of the printed pose)"
                )
            for cell in row.cells:
                if cell.status == "drift":
                    lines.append(f"{name} row {row.row} {cell.label}: {_drift_text(cell)}")
        for number, eq in self.unlisted:
            lines.append(f"{name}: computed {_describe(self.info, eq, number)} is not printed")
        return lines

    def to_dict(self) -> dict[str, Any]:
        """Plain data for ``cablestatics paper --json``."""
        return {
            "table": self.number,
            "numeral": self.info.numeral,
            "caption": self.info.caption,
            "example": self.info.example,
            "robot": self.robot.name,
            "lengths": self.result.lengths.tolist(),
            "listed": self.info.listed,
            "computed": {
                "equilibria": len(self.result),
                "feasible": len(self.result.feasible()),
                "stable": len(self.result.stable()),
            },
            "printed_rows": len(self.rows),
            "matched": sum(row.status in ("match", "disagreement") for row in self.rows),
            "rows": [row.to_dict() for row in self.rows],
            "unlisted": [{"number": k, **eq.to_dict()} for k, eq in self.unlisted],
            "unprinted": self.unprinted,
            "robot_differences": list(self.robot_differences),
            "drifts": self.drifts(),
        }


def _drift_text(cell: Cell) -> str:
    text = f"computed {cell.computed_text()}, printed {cell.printed_text()}"
    if cell.expected != cell.printed:
        text += f" (read as {cell.expected})"
    delta = cell.difference
    if delta is not None and cell.tolerance is not None:
        text += f" (difference {delta:+.2g}, tolerance {cell.tolerance:g})"
    return text


def _describe(info: TableInfo, eq: Equilibrium, number: int) -> str:
    """E.g. ``equilibrium #7 (feasible, taut 1, 2, G (2.5, 0, 6.3), H_r >)``."""
    names = ", ".join(eq.cable_names[i] for i in eq.taut)
    where = ", ".join(f"{v:.4f}" for v in eq.position)
    state = "feasible" if eq.feasible else "infeasible"
    return f"equilibrium #{number} ({state}, taut {names}, G ({where}), H_r {eq.stability})"


def _robot_differences(robot: Robot, data: dict[str, Any]) -> list[str]:
    """Where ``robot`` is not the robot of ``data`` (anchors, attach, lengths, weight, ...)."""
    lines = []
    pairs = {
        "anchors": (robot.anchors, data["anchors"]),
        "attach points": (robot.attach, data["attach"]),
        "cable lengths": (robot.lengths, data["lengths"]),
        "weight": (robot.weight, data["weight"]),
        "gravity": (robot.gravity, GRAVITY),
        "centre of mass": (robot.center_of_mass, (0.0, 0.0, 0.0)),
    }
    for what, (ours, printed) in pairs.items():
        if (
            ours is None
            or np.shape(ours) != np.shape(printed)
            or not np.allclose(ours, printed, rtol=1e-12, atol=1e-12)
        ):
            lines.append(
                f"the built-in robot has {what} {_plain(ours)}, the paper {_plain(printed)}"
            )
    return lines


def _plain(value: Any) -> str:
    return "none" if value is None else json.dumps(np.asarray(value, dtype=float).tolist())


def _pose_distance(robot: Robot, printed: PaperRow, eq: Equilibrium) -> float:
    rotation = np.asarray(eq.pose.rotation_matrix)
    return float(
        np.linalg.norm(eq.position - printed.position)
        + robot.characteristic_length * np.linalg.norm(rotation - printed.rotation)
    )


def _pair(robot: Robot, printed: list[PaperRow], computed: list[Equilibrium]) -> dict[int, int]:
    """Printed row index -> computed index: nearest pairs first, same taut set, within
    :data:`MATCH_RADIUS`, each used once."""
    candidates = sorted(
        (_pose_distance(robot, row, eq), i, j)
        for i, row in enumerate(printed)
        for j, eq in enumerate(computed)
        if tuple(eq.taut) == tuple(row.taut)
    )
    pairs: dict[int, int] = {}
    used: set[int] = set()
    for distance, i, j in candidates:
        if distance <= MATCH_RADIUS and i not in pairs and j not in used:
            pairs[i] = j
            used.add(j)
    return pairs


def compare_table(table: int | str, *, seed: int = 0) -> TableComparison:
    """Solve the robot of one table from its cable lengths and compare with the print.

    Examples
    --------
    >>> cmp = compare_table(2)
    >>> [row.status for row in cmp.rows], len(cmp.unlisted), cmp.unprinted
    (['match', 'match', 'match', 'match', 'match', 'match'], 0, 6)
    """
    info = TABLE_INFO[table_number(table)]
    robot = example(info.example)
    result = solve(robot, all=True, seed=seed, progress=False)
    printed = table_rows(info.number)
    computed = list(result.equilibria)
    pairs = _pair(robot, printed, computed)
    rows = []
    for i, row in enumerate(printed):
        j = pairs.get(i)
        if j is None:
            rows.append(RowComparison(row, None, None, ()))
        else:
            eq = computed[j]
            rows.append(RowComparison(row, eq, j + 1, tuple(row_cells(info, row, eq))))
    paired = set(pairs.values())
    unlisted = tuple(
        (j + 1, eq)
        for j, eq in enumerate(computed)
        if j not in paired and (info.listed == "all" or eq.feasible)
    )
    return TableComparison(
        info=info,
        robot=robot,
        result=result,
        rows=tuple(rows),
        unlisted=unlisted,
        robot_differences=tuple(_robot_differences(robot, robot_data(info.example))),
    )


@dataclasses.dataclass(frozen=True)
class Reproduction:
    """Tables recomputed from the cable lengths and compared with the print.

    Attributes
    ----------
    tables : tuple of TableComparison
        The compared tables, in order.
    seed : int
        Seed given to :func:`cablestatics.solve`.
    """

    tables: tuple[TableComparison, ...]
    seed: int

    @property
    def disagreements(self) -> list[Disagreement]:
        """The :data:`KNOWN_DISAGREEMENTS` that were observed exactly as documented."""
        seen = []
        for known in KNOWN_DISAGREEMENTS:
            for table in self.tables:
                for row in table.rows:
                    if (row.table, row.row) != (known.table, known.row):
                        continue
                    cells = [c for c in row.cells if c.column == known.column]
                    if cells and cells[0].status == "disagreement":
                        seen.append(known)
        return seen

    def drifts(self) -> list[str]:
        """Every difference from the print beyond its precision, one line each; a documented
        disagreement that no longer shows counts too (the documentation would be wrong)."""
        lines = [line for table in self.tables for line in table.drifts()]
        seen = self.disagreements
        for known in KNOWN_DISAGREEMENTS:
            compared = any(
                row.equilibrium is not None and (row.table, row.row) == (known.table, known.row)
                for table in self.tables
                for row in table.rows
            )
            if compared and known not in seen:
                lines.append(
                    f"{known.where}: the documented disagreement (computed {known.computed}, "
                    f"printed {known.printed}) does not show"
                )
        return lines

    @property
    def ok(self) -> bool:
        """True if everything matches the print except the documented disagreements."""
        return not self.drifts()

    def to_dict(self) -> dict[str, Any]:
        """Plain data, the JSON of ``cablestatics paper --json``."""
        return {
            "paper": CITATION,
            "seed": self.seed,
            "ok": self.ok,
            "tables": [table.to_dict() for table in self.tables],
            "disagreements": [
                {
                    "table": d.table,
                    "row": d.row,
                    "column": d.column,
                    "printed": d.printed,
                    "computed": d.computed,
                    "reason": d.reason,
                }
                for d in self.disagreements
            ],
            "drifts": self.drifts(),
        }


def reproduce(tables: Iterable[int | str] | None = None, *, seed: int = 0) -> Reproduction:
    """Recompute the paper's tables from the robots' cable lengths and compare with the print.

    Parameters
    ----------
    tables : iterable of int or str, optional
        Table numbers (``1``-``4`` or ``"I"``-``"IV"``); all four by default.
    seed : int, default 0
        Seed of :func:`cablestatics.solve`.

    Returns
    -------
    Reproduction

    Raises
    ------
    InputError
        On an unknown table or an invalid seed.

    Examples
    --------
    >>> rep = reproduce(tables=["II"])
    >>> rep.ok, rep.drifts(), [t.info.example for t in rep.tables]
    (True, [], ['fig5'])
    """
    numbers = sorted({table_number(t) for t in ((1, 2, 3, 4) if tables is None else tables)})
    if not numbers:
        raise InputError("no table to reproduce")
    return Reproduction(tuple(compare_table(n, seed=seed) for n in numbers), seed)
