"""The ``view`` command of the ``cablestatics`` command line: 3D pictures of the equilibria.

``cablestatics view ROBOT -o FILE.png`` draws every feasible equilibrium in a grid (``--grid``,
the default) or one of them (``--3d --index K``); ``--html OUT.html`` writes the interactive
view. Registered on the command group by :mod:`cablestatics.cli`.
"""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError
from ..solve import solve
from .common import dpi_option, lengths_option, load_robot_argument, with_lengths
from .plot import save_figure
from .solve import DEFAULT_SOLVE_EXAMPLE

__all__ = ["view_command"]


def _check_image_path(path: Path) -> None:
    from ..viz.plot3d import plt

    formats = plt.figure().canvas.get_supported_filetypes()
    plt.close("all")
    if path.suffix.lower().lstrip(".") not in formats:
        listed = ", ".join(f".{f}" for f in sorted(formats))
        raise InputError(f'-o: unknown image format "{path.suffix}" (use one of {listed})')
    if not path.parent.is_dir():
        raise InputError(f"-o: directory {path.parent} does not exist")


def _check_html_path(path: Path) -> None:
    if path.suffix.lower() not in (".html", ".htm"):
        raise InputError(f'--html: "{path}" should end in .html')
    if not path.parent.is_dir():
        raise InputError(f"--html: directory {path.parent} does not exist")


@click.command("view")
@click.argument("robot", required=False)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Image file to write; the format follows the extension (.png, .svg, .pdf, ...).",
)
@click.option("--3d", "one", is_flag=True, help="Draw one equilibrium (see --index).")
@click.option("--grid", is_flag=True, help="Draw every feasible equilibrium, one panel each.")
@click.option(
    "--html",
    "html_path",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Also write an interactive view of the equilibria to this self-contained HTML file.",
)
@click.option(
    "--index",
    type=click.IntRange(min=1),
    help="With --3d: the equilibrium's # in `cablestatics solve` (`--all`: in `solve --all`); "
    "default the first stable one, else the first.",
)
@click.option("--all", "show_all", is_flag=True, help="Every real equilibrium, not only feasible.")
@lengths_option
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@click.option("--elev", type=float, help="View elevation, degrees.")
@click.option("--azim", type=float, help="View azimuth, degrees.")
@dpi_option
def view_command(
    robot: str | None,
    output: Path | None,
    one: bool,
    grid: bool,
    html_path: Path | None,
    index: int | None,
    show_all: bool,
    lengths: tuple[float, ...] | None,
    seed: int,
    elev: float | None,
    azim: float | None,
    dpi: int,
) -> None:
    """3D pictures of the equilibria of ROBOT for its cable lengths.

    ROBOT is a robot file (TOML) or the name of a built-in example; without it, the paper's
    Table III robot. The equilibria are those of `cablestatics solve ROBOT` (with --all, of
    `cablestatics solve ROBOT --all`), numbered alike. With -o, a grid of all of them (--grid,
    the default) or one (--3d); with --html, an interactive page that a browser opens offline.
    """
    if one and grid:
        raise InputError("--3d and --grid exclude each other: give one")
    if output is None and (one or grid):
        raise InputError(f"{'--3d' if one else '--grid'} needs -o FILE")
    if output is None and html_path is None:
        raise InputError("nothing to write: give -o FILE (with --3d or --grid) or --html OUT.html")
    if index is not None and not one:
        raise InputError("--index applies to --3d")
    if html_path is not None:
        _check_html_path(html_path)
    if output is not None:
        _check_image_path(output)
    model = with_lengths(load_robot_argument(robot, DEFAULT_SOLVE_EXAMPLE), lengths)
    result = solve(model, all=show_all, seed=seed)
    if not len(result):
        raise InputError(
            "the robot has no "
            + ("" if show_all else "feasible ")
            + "equilibrium to draw for these lengths"
        )
    if html_path is not None:
        from ..viz.html import write_html

        write_html(model, result, html_path)
        click.echo(f"wrote {html_path}")
    if output is None:
        return
    from ..viz import plot3d

    if one:
        number = index
        if number is None:
            number = next((k for k, eq in enumerate(result, start=1) if eq.stable), 1)
        if not 1 <= number <= len(result):
            raise InputError(f"--index: {number} is out of range (1 to {len(result)})")
        fig = plot3d.plot_equilibrium(
            model, result[number - 1], number=number, elev=elev, azim=azim
        )
    else:
        fig = plot3d.plot_equilibria(
            result, "all" if show_all else "feasible", elev=elev, azim=azim
        )
    try:
        save_figure(fig, output, dpi)
    finally:
        plot3d.plt.close(fig)
    click.echo(f"wrote {output}")
