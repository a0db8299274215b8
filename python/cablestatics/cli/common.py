"""Pieces shared by the commands of the ``cablestatics`` command line."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any, NoReturn

import click
import numpy as np

from ..errors import InputError, RobotFileError
from ..io import example, examples, load_robot
from ..orientation import ORIENTATION_FORMS
from ..robot import Robot
from ..tolerances import DEFAULTS, Tolerances

__all__ = [
    "DEFAULT_TWO_CABLE_EXAMPLE",
    "Numbers",
    "load_robot_argument",
    "threads_option",
    "tolerance_options",
    "tolerances_of",
    "with_lengths",
]

#: ``inverse`` and ``plot`` are for 2-cable robots: the paper's Fig. 4 robot by default.
DEFAULT_TWO_CABLE_EXAMPLE = "fig4"


class Numbers(click.ParamType):
    """Comma-separated finite numbers, optionally exactly ``count`` of them."""

    name = "numbers"

    def __init__(self, count: int | None = None, what: str = "") -> None:
        self.count = count
        self.what = what

    def get_metavar(self, param: click.Parameter, ctx: click.Context) -> str:
        return self.what.upper().replace(" ", "") if self.what else "A,B,..."

    def convert(
        self, value: Any, param: click.Parameter | None, ctx: click.Context | None
    ) -> tuple[float, ...]:
        if isinstance(value, tuple):
            return value
        parts = [part.strip() for part in str(value).split(",")]
        if self.count is not None and len(parts) != self.count:
            what = f" ({self.what})" if self.what else ""
            self.fail(
                f"expected {self.count} comma-separated numbers{what}, got {len(parts)}",
                param,
                ctx,
            )
        numbers = []
        for part in parts:
            # float() also reads "1_0" as 10 and non-ASCII digits; only plain decimals here.
            if not part.isascii() or "_" in part:
                self.fail(f'"{part}" is not a number', param, ctx)
            try:
                number = float(part)
            except ValueError:
                self.fail(f'"{part}" is not a number', param, ctx)
            if not math.isfinite(number):
                self.fail(f'"{part}" is not a finite number', param, ctx)
            numbers.append(number)
        return tuple(numbers)


#: The ``--lengths`` option: cable lengths overriding the robot file's.
lengths_option = click.option(
    "--lengths", type=Numbers(None, "a,b,..."), help="Cable lengths, one per cable."
)

#: The ``--dpi`` option of the commands that write figures.
dpi_option = click.option(
    "--dpi",
    type=click.IntRange(min=20, max=1200),
    default=150,
    show_default=True,
    help="Resolution of raster images (dots per inch).",
)


#: Anchors farther apart than this, in a robot that states no unit, suggest millimetres.
MILLIMETRE_HINT_SPAN = 200.0


def units_hint(robot: Robot) -> str | None:
    """A one-line hint when a robot that states no unit is so large that its numbers are
    probably millimetres, else None."""
    if robot.units_given or robot.n_cables < 2:
        return None
    anchors = robot.anchors
    span = float(np.max(np.linalg.norm(anchors[:, None, :] - anchors[None, :, :], axis=-1)))
    if span <= MILLIMETRE_HINT_SPAN:
        return None
    return (
        f"hint: {robot.name}'s anchors are up to {span:.4g} apart and read as metres; if the "
        'file is in millimetres, add units = "mm" to it (units = "m" silences this hint)'
    )


def load_robot_argument(robot: str | None, default: str) -> Robot:
    """A robot file, or the name of a built-in example; the example ``default`` if None.

    A robot file that states no unit and looks like millimetres gets a hint on stderr."""
    if robot is None:
        return example(default)
    path = Path(robot)
    if path.exists() or robot.endswith(".toml") or any(sep in robot for sep in "/\\"):
        loaded = load_robot(path)
        hint = units_hint(loaded)
        if hint is not None:
            click.echo(hint, err=True)
        return loaded
    if robot in examples():
        return example(robot)
    listed = ", ".join(examples())
    raise RobotFileError(robot, f"file not found, and no built-in example has that name ({listed})")


def with_lengths(robot: Robot, lengths: tuple[float, ...] | None) -> Robot:
    """``robot`` with the lengths of a ``--lengths`` option, if it was given."""
    if lengths is None:
        return robot
    if len(lengths) != robot.n_cables:
        raise InputError(
            f"--lengths: expected {robot.n_cables} numbers (one per cable), got {len(lengths)}"
        )
    return robot.with_lengths(lengths)


def fmt(values: Any, spec: str = ".4g") -> str:
    return ", ".join(format(float(v), spec) for v in values)


def fail(message: str, code: int) -> NoReturn:
    line = " ".join(str(message).splitlines()).strip()
    click.echo(f"error: {line}", err=True)
    sys.exit(code)


_TOLERANCE_HELP = {
    "length_tol": "Relative tolerance on cable lengths (taut, stretched).",
    "residual_tol": "Largest relative residual counted as an equilibrium.",
    "tension_tol": "A cable pushes below -tension_tol * weight.",
    "eig_tol": "Relative threshold for zero eigenvalues.",
}


def tolerance_options(command: Any) -> Any:
    """The four tolerances of an equilibrium test (``--length-tol`` ... ``--eig-tol``), as one
    option group; :func:`tolerances_of` makes them one :class:`~cablestatics.Tolerances`."""
    for name in reversed(list(_TOLERANCE_HELP)):
        command = click.option(
            "--" + name.replace("_", "-"),
            name,
            type=float,
            default=DEFAULTS[name],
            show_default=True,
            help=_TOLERANCE_HELP[name],
        )(command)
    return command


def tolerances_of(options: dict[str, Any]) -> Tolerances:
    """The :class:`~cablestatics.Tolerances` of the options of :func:`tolerance_options`,
    removed from ``options``."""
    return Tolerances(**{name: options.pop(name) for name in _TOLERANCE_HELP})


def threads_option(text: str) -> Any:
    """``--threads N``: worker threads, 0 for every core; checked by the solvers."""
    return click.option(
        "--threads",
        type=click.IntRange(min=0),
        default=0,
        show_default=True,
        help=text,
    )


def table_options(command: Any) -> Any:
    """``--orientation FORM`` and ``--wide``: how a table of equilibria shows orientations,
    and whether it prints every column instead of fitting the terminal."""
    command = click.option(
        "--wide",
        is_flag=True,
        help="Print every column at full width instead of fitting the table to the terminal "
        "(COLUMNS, else the terminal's width, else 100).",
    )(command)
    return click.option(
        "--orientation",
        type=click.Choice(list(ORIENTATION_FORMS)),
        default="axis-angle",
        show_default=True,
        help="How tables show orientations, in degrees: the tilt from the vertical and the "
        "rotation angle about an axis, or roll-pitch-yaw (R = Rz Ry Rx about the base axes), "
        "or the unit quaternion. JSON always has the quaternion.",
    )(command)
