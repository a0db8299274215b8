"""The ``plot`` command: a figure of a robot and its equilibria, written to a file.

Registered on the command group by :mod:`cablestatics.cli.app`, which also turns errors into one
line on stderr and the exit code (2 for bad input).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from .._shared.atomic import atomic_path
from ..errors import InputError
from ..solve import SolveResult, solve
from .common import (
    DEFAULT_TWO_CABLE_EXAMPLE,
    dpi_option,
    lengths_option,
    load_robot_argument,
    with_lengths,
)

__all__ = ["plot_command", "save_figure"]


def _default_index(result: SolveResult) -> int:
    for wanted in (lambda eq: eq.stable, lambda eq: eq.feasible):
        for number, eq in enumerate(result.equilibria, start=1):
            if wanted(eq):
                return number
    return 1


def save_figure(fig: Any, output: Path, dpi: int, **options: Any) -> None:
    """Write ``fig`` to ``output`` atomically in the format of its extension (``options`` go
    to ``savefig``)."""
    formats = fig.canvas.get_supported_filetypes()
    suffix = output.suffix.lower().lstrip(".")
    if suffix not in formats:
        listed = ", ".join(f".{f}" for f in sorted(formats))
        raise InputError(f'-o: unknown image format "{output.suffix}" (use one of {listed})')
    if not output.parent.is_dir():
        raise InputError(f"-o: directory {output.parent} does not exist")
    try:
        with atomic_path(output) as temporary:
            fig.savefig(temporary, dpi=dpi, **options)
    except OSError as err:
        raise InputError(f"-o: cannot write {output}: {err.strerror or err}") from None


@click.command("plot")
@click.argument("robot", required=False)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Image file to write (.png, .pdf, .svg, ...).",
)
@click.option(
    "--kind",
    type=click.Choice(["coupler", "configuration"]),
    default="coupler",
    show_default=True,
    help="Coupler curves with the equilibria, or one configuration.",
)
@click.option(
    "--index",
    type=click.IntRange(min=1),
    help="Configuration to draw: its # in `cablestatics solve --all` (default: the first "
    "stable one, else the first feasible one).",
)
@lengths_option
@dpi_option
def plot_command(
    robot: str | None,
    output: Path,
    kind: str,
    index: int | None,
    lengths: tuple[float, ...] | None,
    dpi: int,
) -> None:
    """Draw the coupler curves and equilibria of a 2-cable ROBOT, or one configuration.

    ROBOT is a robot file (TOML) or the name of a built-in example; without it, the paper's
    Fig. 4 robot. The equilibria are those of `cablestatics solve ROBOT --all`, numbered alike.
    """
    model = with_lengths(load_robot_argument(robot, DEFAULT_TWO_CABLE_EXAMPLE), lengths)
    if kind == "coupler" and index is not None:
        raise InputError("--index applies to --kind configuration")
    if kind == "coupler" and model.n_cables != 2:
        raise InputError(
            f"coupler curves are for 2-cable robots (this one has {model.n_cables}); "
            "use --kind configuration"
        )
    result = solve(model, method="auto", all=True)
    from ..viz import plot2d as plot

    if kind == "coupler":
        fig = plot.plot_coupler_curves(model, result)
    else:
        if not len(result):
            raise InputError("the robot has no equilibrium to draw for these lengths")
        number = _default_index(result) if index is None else index
        if not 1 <= number <= len(result):
            raise InputError(f"--index: {number} is out of range (1 to {len(result)})")
        fig = plot.plot_configuration(model, result[number - 1], number=number)
    try:
        save_figure(fig, output, dpi)
    finally:
        plot.plt.close(fig)
    click.echo(f"wrote {output}")
