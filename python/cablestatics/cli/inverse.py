"""The ``inverse`` command (also ``ik``): every pose, length and tension from some pose coordinates.

Registered on the command group by :mod:`cablestatics.cli.app`, which also turns errors into one
line on stderr and the exit code (2 for bad input).
"""

from __future__ import annotations

import copy
import json
from typing import Any

import click
from rich.console import Console
from rich.markup import escape

from ..errors import InputError
from ..inverse import inverse
from ..robot import Robot
from ..twocable.inverse import InverseResult, inverse_two_cable
from .common import (
    DEFAULT_TWO_CABLE_EXAMPLE,
    Numbers,
    load_robot_argument,
    table_options,
    tolerance_options,
    tolerances_of,
)
from .display import make_console, print_equilibria

__all__ = ["ik_alias", "inverse_command"]


def _print_inverse(
    console: Console, result: InverseResult, orientation: str = "axis-angle", wide: bool = False
) -> None:
    names = result.robot.names

    def shown(key: str, value: Any) -> str:
        if key == "taut":  # cables by name, as the command line takes them
            return "taut cables " + ",".join(names[i] for i in value)
        if key == "position":
            return "position (" + ", ".join(f"{v:g}" for v in value) + f") {result.robot.units}"
        if key == "fix":
            return "fix " + ", ".join(value)
        return f"{key} {value}"

    given = ", ".join(shown(k, v) for k, v in result.query.items() if v is not None and v != [])
    console.print(f"[bold]{escape(result.robot.name)}[/bold]  given {escape(given)}")
    if len(result):
        print_equilibria(
            console,
            result.robot,
            result.solutions,
            lengths=True,
            orientation=orientation,
            wide=wide,
        )
    for family in result.families:
        where = f"x = {family.x:g}" if family.x is not None else f"z = {family.z:g}"
        console.print(
            f"family: {family.kind} {where} (mode {family.mode}, theta {family.theta:.4f}): "
            f"{escape(family.description)}",
            soft_wrap=True,
        )
    if not len(result) and not result.families:
        console.print("no solution")
    else:
        console.print(
            f"{len(result)} solution{'' if len(result) == 1 else 's'}, "
            f"{len(result.feasible())} feasible, "
            f"{len(result.stable())} stable"
            + (f"; {len(result.families)} families" if result.families else "")
        )


def _taut_names(robot: Robot, names: str | None) -> list[int] | None:
    """Cable indices of the comma-separated cable names of --taut."""
    if names is None:
        return None
    indices = []
    for name in (part.strip() for part in names.split(",")):
        if not name:
            raise InputError(f"--taut: empty cable name in {names!r}")
        try:
            indices.append(robot.cable_index(name))
        except InputError as err:
            raise InputError(f"--taut: {err}") from None
    return indices


def _print_report(console: Console, report: dict[str, Any]) -> None:
    console.print(
        f"paths {report['paths']}: {report['finite']} finite, {report['real']} real, "
        f"{report['singular']} singular, {report['at_infinity']} at infinity, "
        f"{report['failed']} failed ({1000 * report['seconds']:.1f} ms)",
        markup=False,
        soft_wrap=True,
    )


@click.command("inverse")
@click.argument("robot")
@click.option("--position", type=Numbers(3, "x,y,z"), help="Position of G (base frame): x,y,z.")
@click.option(
    "--fix",
    "fix",
    multiple=True,
    metavar="EI/EJ=R",
    help="Quaternion ratio, e.g. e1/e0=0.2 or e1=0.2 (for e1/e0); m - 3 of them. Repeatable.",
)
@click.option("--taut", metavar="NAMES", help="Taut cables by name, e.g. 1,2,3 (with --position).")
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@click.option("--mode", metavar="I|II", help="Operation mode, I or II.")
@click.option("--theta", type=float, help="Angle theta of the platform, radians.")
@click.option("--x", "x", type=float, help="x of G in the paper's frame.")
@click.option("--z", "z", type=float, help="z of G in the paper's frame (along the weight).")
@click.option("--target", type=Numbers(2, "xd,zd"), help="Desired position of G: xd,zd.")
@tolerance_options
@table_options
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def inverse_command(
    robot: str,
    position: tuple[float, float, float] | None,
    fix: tuple[str, ...],
    taut: str | None,
    seed: int,
    mode: str | None,
    theta: float | None,
    x: float | None,
    z: float | None,
    target: tuple[float, float] | None,
    orientation: str,
    wide: bool,
    as_json: bool,
    **tolerances: float,
) -> None:
    """Poses, cable lengths and tensions of ROBOT from assigned coordinates.

    With --position x,y,z (base frame): every orientation that holds G there with 3 to 5 taut
    cables (all of them by default, or --taut), and the lengths that put it there. With m taut
    cables give m - 3 quaternion ratios by --fix, e.g. --fix e1/e0=0.2 (e1=0.2 is short for
    it; the linear condition e1 - 0.2 e0 = 0 also admits e0 = e1 = 0).

    For a 2-cable ROBOT, without --position: the orientation (--mode, --theta) and one of
    --x, --z or --target, or the position (--x and --z, optionally --mode). These coordinates
    are in the paper's frame: origin at the first anchor, z along the weight, x horizontal
    towards the second anchor.
    """
    model = load_robot_argument(robot, DEFAULT_TWO_CABLE_EXAMPLE)
    tol = tolerances_of(tolerances)
    if position is not None:
        planar = [
            f"--{name}"
            for name, value in (
                ("mode", mode),
                ("theta", theta),
                ("x", x),
                ("z", z),
                ("target", target),
            )
            if value is not None
        ]
        if planar:
            raise InputError(
                f"--position cannot be combined with {', '.join(planar)} (the 2-cable "
                "coordinates of the paper's frame)"
            )
        taut_set = _taut_names(model, taut)
        result = inverse(model, position, fix=list(fix), taut=taut_set, seed=seed, tol=tol)
    else:
        if fix or taut is not None:
            raise InputError("--fix and --taut go with --position x,y,z")
        result = inverse_two_cable(
            model,
            mode=mode,
            theta=theta,
            x=x,
            z=z,
            target=target,
            tol=tol,
        )
    if as_json:
        click.echo(json.dumps(result.to_dict(), indent=2))
    else:
        console = make_console()
        _print_inverse(console, result, orientation, wide)
        if result.report is not None:
            _print_report(console, result.report)


#: ``ik``: the earlier name of ``inverse``, still accepted and hidden from the help.
ik_alias = copy.copy(inverse_command)
ik_alias.name = "ik"
ik_alias.hidden = True
