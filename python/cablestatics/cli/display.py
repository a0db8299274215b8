"""How the commands print equilibria: the table of equilibria, their families, the console."""

from __future__ import annotations

import math
from collections.abc import Sequence

from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from ..equilibrium import Equilibrium
from ..robot import Robot

__all__ = ["equilibria_table", "make_console", "print_families"]


def _position(eq: Equilibrium) -> str:
    if eq.plane_position is not None:
        x, z = eq.plane_position
        return f"({x:+.4f}, {z:+.4f})"
    return "(" + ", ".join(f"{v:+.4f}" for v in eq.position) + ")"


def _angle(theta: float | None) -> str:
    """Theta with 4 decimals in [0, 2 pi): an angle a hair below 2 pi prints as 0."""
    if theta is None:
        return "-"
    turn = 2.0 * math.pi
    value = theta % turn
    if value >= turn - 0.5e-4:
        value = 0.0
    return f"{value:.4f}"


def _status(eq: Equilibrium) -> str:
    if eq.stable:
        return "[bold green]stable[/bold green]"
    if eq.feasible:
        return "feasible"
    return "[dim]infeasible[/dim]"


def _euler(eq: Equilibrium) -> str:
    """The paper's Euler parameters (e0 = 1 unless a half-turn) of an equilibrium."""
    return "(" + ", ".join(f"{v:+.6f}" for v in eq.pose.euler_parameters) + ")"


def equilibria_table(
    robot: Robot, equilibria: Sequence[Equilibrium], *, lengths: bool = False
) -> Table:
    """The paper's layouts: Table I for 2-cable robots (number, mode, G, theta, tensions, both
    classes, status), Tables III-IV otherwise (number, Euler parameters, G, tensions, class)."""
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
    plane = all(eq.plane_position is not None for eq in equilibria)
    if plane:
        columns = ["#", "mode", "G (x, z)", "theta"]
    else:
        columns = ["#", "(e0, e1, e2, e3)", "G (x, y, z)"]
    if lengths:
        columns += [f"rho {escape(name)}" for name in robot.names]
    columns += [f"tau {escape(name)}" for name in robot.names]
    columns += ["planar H_r", "spatial H_r"] if plane else ["H_r"]
    multiple = any(eq.multiplicity != 1 for eq in equilibria)
    if multiple:
        columns.append("mult.")
    left = {"mode", "planar H_r", "spatial H_r", "H_r"}
    for column in columns:
        table.add_column(column, justify="left" if column in left else "right", no_wrap=True)
    table.add_column("", no_wrap=True)
    for number, eq in enumerate(equilibria, start=1):
        taut = set(eq.taut)
        if plane:
            row = [str(number), eq.mode or "-", _position(eq), _angle(eq.theta)]
        else:
            row = [str(number), _euler(eq), _position(eq)]
        if lengths:
            row += [f"{rho:.4f}" for rho in eq.cable_lengths]
        row += [
            f"{round(float(t), 2) + 0.0:+.2f}" if i in taut else "slack"
            for i, t in enumerate(eq.tensions)
        ]
        if plane:
            row += [escape(eq.planar_stability or "n/a"), escape(eq.stability)]
        else:
            row.append(escape(eq.stability))
        if multiple:
            row.append(str(eq.multiplicity))
        row.append(_status(eq))
        table.add_row(*row)
    return table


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
    """Rich console; wide when the output is not a terminal, so table rows never wrap."""
    console = Console(highlight=False)
    if not console.is_terminal:
        console = Console(highlight=False, width=200)
    return console
