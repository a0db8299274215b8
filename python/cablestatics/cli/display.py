"""How the commands print equilibria: the table of equilibria, their families, the console.

A table fits the terminal: its width is ``COLUMNS`` when set, else the terminal's, else 100
columns (output to a file or a pipe). To fit, it first narrows the gaps between columns, then
leaves out the least needed columns (a line under the table names them), and if that is not
enough, wraps the tensions (and lengths) of the cables into one column instead. No number is
ever cut. ``--wide`` prints every column at full width.
"""

from __future__ import annotations

import math
import os
import shutil
import sys
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from ..equilibrium import Equilibrium
from ..orientation import axis_angle, roll_pitch_yaw, tilt
from ..robot import Robot

__all__ = [
    "NOT_A_TERMINAL_WIDTH",
    "Column",
    "make_console",
    "print_equilibria",
    "print_families",
    "table_width",
]

#: Width of a table printed to a file or a pipe, when ``COLUMNS`` is not set.
NOT_A_TERMINAL_WIDTH = 100

#: What the orientation columns mean, by header, printed under a table when they are shown.
_CONVENTIONS = {
    "tilt": "tilt: angle between the platform's vertical and the vertical",
    "rotation": "rotation: angle about the axis (base frame) from the rest attitude q = 1",
    "(roll, pitch, yaw)": "roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll) about the base axes",
    "(w, x, y, z)": "(w, x, y, z): unit quaternion of the rotation from the rest attitude, w >= 0",
}


@dataclass(frozen=True)
class Column:
    """One column of a table: a header and a unit (its two header lines, plain text), the
    cells (rich markup), how it is justified, and when it may go.

    ``drop`` is 0 for a column that always stays; otherwise larger numbers go first when the
    table does not fit. Columns of one ``group`` (the tensions, the lengths) may be wrapped
    into one column of ``name value`` pairs; ``name`` is the cable's name there.
    """

    header: str
    cells: list[str]
    unit: str = ""
    justify: str = "right"
    drop: int = 0
    group: str | None = None
    name: str = ""

    @property
    def width(self) -> int:
        """The widest line of the header or of a cell, in terminal cells."""
        cells = [Text.from_markup(line).cell_len for c in self.cells for line in c.split("\n")]
        return max([Text(self.header).cell_len, Text(self.unit).cell_len, *cells])


def table_width() -> int:
    """The width tables fit: ``COLUMNS`` when it is a positive integer, else the terminal's
    width, else :data:`NOT_A_TERMINAL_WIDTH`."""
    value = os.environ.get("COLUMNS", "")
    if value.isdigit() and int(value) > 0:
        return int(value)
    if sys.stdout.isatty():
        return shutil.get_terminal_size((NOT_A_TERMINAL_WIDTH, 24)).columns
    return NOT_A_TERMINAL_WIDTH


def _decimals(scale: float, at_one: int) -> int:
    """Decimals for values of size ``scale``: ``at_one`` for a scale of 1, one fewer per
    factor of 10 above it, one more per factor below (0 to 8)."""
    if not (math.isfinite(scale) and scale > 0):
        return at_one
    return min(8, max(0, round(at_one - math.log10(scale))))


def _vector(values: Sequence[float] | np.ndarray, decimals: int) -> str:
    return "(" + ", ".join(f"{round(float(v), decimals) + 0.0:+.{decimals}f}" for v in values) + ")"


def _status(eq: Equilibrium) -> str:
    if eq.stable:
        return "[bold green]stable[/bold green]"
    if eq.feasible:
        return "feasible"
    return "[dim]infeasible[/dim]"


def _theta(theta: float | None) -> str:
    """Theta with 4 decimals in [0, 2 pi): an angle a hair below 2 pi prints as 0."""
    if theta is None:
        return "-"
    turn = 2.0 * math.pi
    value = theta % turn
    if value >= turn - 0.5e-4:
        value = 0.0
    return f"{value:.4f}"


def _orientation_columns(
    robot: Robot, equilibria: Sequence[Equilibrium], form: str
) -> list[Column]:
    quaternions = [eq.quaternion for eq in equilibria]
    tilts = Column("tilt", [f"{tilt(q, robot.gravity):.1f}" for q in quaternions], "[deg]", drop=3)
    if form == "quaternion":
        return [tilts, Column("(w, x, y, z)", [_vector(q, 6) for q in quaternions])]
    if form == "rpy":
        rpy = [_vector(roll_pitch_yaw(q), 1) for q in quaternions]
        return [tilts, Column("(roll, pitch, yaw)", rpy, "[deg]")]
    angles, axes = [], []
    for q in quaternions:
        angle, axis = axis_angle(q)
        angles.append(f"{angle:.1f}")
        axes.append("-" if axis is None else _vector(axis, 2))
    return [tilts, Column("rotation", angles, "[deg]"), Column("axis", axes, "(base frame)")]


def _columns(
    robot: Robot, equilibria: Sequence[Equilibrium], lengths: bool, orientation: str
) -> list[Column]:
    plane = all(eq.plane_position is not None for eq in equilibria)
    unit = f"[{robot.units}]"
    anchors = robot.anchors
    span = float(np.ptp(anchors, axis=0).max()) if len(anchors) else 0.0
    # Four decimals for a robot about 10 across, as in the paper; two for a weight of 10.
    place = _decimals(max(span, robot.characteristic_length) / 10.0, 4)
    force = _decimals(robot.weight / 10.0, 2)
    columns = [Column("#", [str(k) for k in range(1, len(equilibria) + 1)])]
    if plane:
        positions = [_vector(eq.plane_position, place) for eq in equilibria]  # type: ignore[arg-type]
        columns += [
            Column("mode", [eq.mode or "-" for eq in equilibria], justify="left"),
            Column("G (x, z)", positions, unit),
            Column("theta", [_theta(eq.theta) for eq in equilibria], "[rad]"),
        ]
    else:
        columns += _orientation_columns(robot, equilibria, orientation)
        positions = [_vector(eq.position, place) for eq in equilibria]
        # One G in every row (the position the inverse problem was given) may go first.
        alike = 4 if lengths and len(set(positions)) == 1 else 0
        columns.append(Column("G (x, y, z)", positions, unit, drop=alike))
    if lengths:
        for i, name in enumerate(robot.names):
            cells = [f"{eq.cable_lengths[i]:.{place}f}" for eq in equilibria]
            columns.append(Column(f"rho {name}", cells, unit, group="length", name=name))
    for i, name in enumerate(robot.names):
        cells = [
            f"{round(float(eq.tensions[i]), force) + 0.0:+.{force}f}" if i in eq.taut else "slack"
            for eq in equilibria
        ]
        columns.append(Column(f"tau {name}", cells, "[N]", group="tension", name=name))
    if plane:
        planar = [escape(eq.planar_stability or "n/a") for eq in equilibria]
        columns.append(Column("planar H_r", planar, justify="left", drop=2))
        columns.append(
            Column("spatial H_r", [escape(eq.stability) for eq in equilibria], justify="left")
        )
    else:
        columns.append(Column("H_r", [escape(eq.stability) for eq in equilibria], justify="left"))
    if any(eq.multiplicity != 1 for eq in equilibria):
        columns.append(Column("mult.", [str(eq.multiplicity) for eq in equilibria], drop=1))
    columns.append(Column("", [_status(eq) for eq in equilibria], justify="left"))
    return columns


def _total(columns: Sequence[Column], gap: int) -> int:
    return sum(c.width for c in columns) + gap * (len(columns) - 1)


def _wrapped(columns: list[Column], group: str, room: int) -> list[Column]:
    """``columns`` with those of ``group`` wrapped into one column at most ``room`` wide
    (or one pair per line), as ``name value`` pairs: names to the left, values to the right."""
    members = [c for c in columns if c.group == group]
    if len(members) < 2:
        return columns
    first = columns.index(members[0])
    unit = members[0].unit
    name_width = max(Text(c.name).cell_len for c in members)
    value_width = max(Text.from_markup(cell).cell_len for c in members for cell in c.cells)
    wide = name_width + 1 + value_width
    per_line = max(1, (room + 2) // (wide + 2))
    cells = []
    for row in zip(*(c.cells for c in members), strict=True):
        padded = [
            escape(c.name)
            + " " * (name_width - Text(c.name).cell_len + 1)
            + " " * (value_width - Text.from_markup(cell).cell_len)
            + cell
            for c, cell in zip(members, row, strict=True)
        ]
        lines = ["  ".join(padded[k : k + per_line]) for k in range(0, len(padded), per_line)]
        cells.append("\n".join(lines))
    header = {"tension": "tensions", "length": "lengths"}[group]
    merged = Column(header, cells, unit, justify="left", group=f"{group} wrapped")
    rest = [c for c in columns if c.group != group]
    rest.insert(first, merged)
    return rest


def _fit(columns: list[Column], width: int) -> tuple[list[Column], int, list[str]]:
    """The columns, the gap between them and the headers left out, so the table fits."""
    for gap in (2, 1):
        if _total(columns, gap) <= width:
            return columns, gap, []
    gap = 1
    fewer, hidden = _dropped(columns, gap, width)
    if _total(fewer, gap) <= width:
        return fewer, gap, hidden
    for group in ("tension", "length"):
        members = [c for c in columns if c.group == group]
        if len(members) > 1 and _total(columns, gap) > width:
            others = [c for c in columns if c.group != group]
            room = width - _total(others, gap) - gap
            columns = _wrapped(columns, group, room)
    columns, hidden = _dropped(columns, gap, width)
    return columns, gap, hidden


def _dropped(columns: list[Column], gap: int, width: int) -> tuple[list[Column], list[str]]:
    """``columns`` without the optional ones, most optional first, until the table fits (or
    none is left to drop), and the headers of those left out."""
    hidden: list[str] = []
    while _total(columns, gap) > width:
        droppable = [c for c in columns if c.drop > 0]
        if not droppable:
            break
        gone = max(droppable, key=lambda c: c.drop)
        columns = [c for c in columns if c is not gone]
        hidden.append(gone.header)
    return columns, hidden


def fitted_columns(
    robot: Robot,
    equilibria: Sequence[Equilibrium],
    lengths: bool,
    orientation: str,
    width: int | None,
) -> tuple[list[Column], int, list[str]]:
    """The columns of the table, fitted to ``width`` (None: all), the gap between them, and
    the headers of those left out."""
    columns = _columns(robot, equilibria, lengths, orientation)
    if width is None:
        return columns, 2, []
    return _fit(columns, width)


def _table(columns: Sequence[Column], gap: int) -> Table:
    wrapped = any(c.group is not None and c.group.endswith("wrapped") for c in columns)
    table = Table(
        box=box.SIMPLE_HEAD,
        pad_edge=False,
        show_edge=False,
        padding=(0, gap - 1, 0, 0),
        collapse_padding=True,
        leading=1 if wrapped else 0,
    )
    for column in columns:
        header = escape(column.header) + "\n" + escape(column.unit)
        table.add_column(
            header,
            justify="left" if column.justify == "left" else "right",
            no_wrap=True,
            min_width=column.width,
        )
    for row in zip(*(c.cells for c in columns), strict=True):
        table.add_row(*row)
    return table


def print_equilibria(
    console: Console,
    robot: Robot,
    equilibria: Sequence[Equilibrium],
    *,
    lengths: bool = False,
    orientation: str = "axis-angle",
    wide: bool = False,
) -> None:
    """Print the table of equilibria, fitted to :func:`table_width` unless ``wide``, then the
    columns it left out and, for spatial robots, what the orientation columns mean."""
    width = None if wide else table_width()
    columns, gap, hidden = fitted_columns(robot, equilibria, lengths, orientation, width)
    console.print(_table(columns, gap))
    shown = [_CONVENTIONS[c.header] for c in columns if c.header in _CONVENTIONS]
    if hidden:
        console.print(
            f"left out to fit {width} columns: {', '.join(hidden)} (--wide shows every column)",
            soft_wrap=True,
        )
    for line in shown:
        console.print(line, soft_wrap=True, markup=False)


def print_families(console: Console, equilibria: Sequence[Equilibrium]) -> None:
    """One line per kind of family: which equilibria are not isolated, and why."""
    members: dict[str, list[int]] = {}
    for number, eq in enumerate(equilibria, start=1):
        if eq.family is not None:
            members.setdefault(eq.family, []).append(number)
    for family, numbers in members.items():
        which = (
            "every equilibrium"
            if len(numbers) == len(equilibria) > 1
            else ", ".join(f"#{k}" for k in numbers)
        )
        console.print(f"not isolated ({escape(family)}): {which}", soft_wrap=True)
    for number, eq in enumerate(equilibria, start=1):
        arcs = eq.family_arcs
        if arcs is None or arcs == [(-math.pi, math.pi)]:
            continue
        text = (
            ", ".join(f"[{math.degrees(lo):.4g}, {math.degrees(hi):.4g}]" for lo, hi in arcs)
            or "none"
        )
        console.print(
            f"#{number} feasible for rotation angles (degrees, from the listed pose): {text}",
            soft_wrap=True,
        )


def make_console() -> Console:
    """A rich console that never wraps or cuts a line: tables fit themselves
    (:func:`print_equilibria`); colour only on a terminal."""
    return Console(highlight=False, width=100_000)
