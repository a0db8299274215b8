"""Pieces shared by the commands of the ``cablestatics`` command line."""

from __future__ import annotations

import math
import sys
from pathlib import Path
from typing import Any, NoReturn

import click

from ..errors import InputError, RobotFileError
from ..io import example, examples, load_robot
from ..robot import Robot

__all__ = ["Numbers", "load_robot_argument", "with_lengths"]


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


def load_robot_argument(robot: str | None, default: str) -> Robot:
    """A robot file, or the name of a built-in example; the example ``default`` if None."""
    if robot is None:
        return example(default)
    path = Path(robot)
    if path.exists() or robot.endswith(".toml") or any(sep in robot for sep in "/\\"):
        return load_robot(path)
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
