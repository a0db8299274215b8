"""The ``view`` command of the ``cablestatics`` command line: 3D pictures of the equilibria.

``cablestatics view ROBOT -o FILE.png`` draws every feasible equilibrium in a grid (``--grid``,
the default) or one of them (``--3d --index K``); ``--html OUT.html`` writes the interactive
view. A grid of more than :data:`~cablestatics.viz.plot3d.PAGE_PANELS` equilibria is drawn on
pages: one PDF with a page each, or in other formats one file a page, ``FILE-1.png``,
``FILE-2.png``, ... Registered on the command group by :mod:`cablestatics.cli`.
"""

from __future__ import annotations

from pathlib import Path

import click

from .._shared.atomic import atomic_path
from ..errors import InputError
from ..solve import SolveResult, solve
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


#: The largest side of a page of the grid, pixels (at most; about, for a vector format).
MAX_PIXELS = 4000


def page_paths(output: Path, pages: int) -> list[Path]:
    """The files of a grid of ``pages`` pages: ``output`` itself for one page or a PDF, else
    ``output`` with ``-1``, ``-2``, ... before the extension."""
    if pages == 1 or output.suffix.lower() == ".pdf":
        return [output]
    return [output.with_name(f"{output.stem}-{k}{output.suffix}") for k in range(1, pages + 1)]


def _write_grid(
    result: SolveResult,
    which: str,
    output: Path,
    dpi: int,
    elev: float | None,
    azim: float | None,
) -> list[Path]:
    """Draw the grid of ``result`` on pages of at most MAX_PIXELS a side; return the files."""
    from ..viz import plot3d

    pages = plot3d.page_count(result, which)
    panel = max(1.5, min(4.0, (MAX_PIXELS / dpi - 1.1) / 4))  # 4 columns at most
    figures = plot3d.equilibria_pages(result, which, elev=elev, azim=azim, panel_size=panel)
    paths = page_paths(output, pages)
    if len(paths) == 1 and pages > 1:
        from matplotlib.backends.backend_pdf import PdfPages

        try:
            with atomic_path(output) as temporary, PdfPages(temporary) as pdf:
                for fig in figures:
                    pdf.savefig(fig, dpi=dpi)
                    plot3d.plt.close(fig)
        except OSError as err:
            raise InputError(f"-o: cannot write {output}: {err.strerror or err}") from None
        return paths
    # Pages of PNG compressed lightly: a quarter faster to write, a fifth larger.
    fast = {"pil_kwargs": {"compress_level": 1}} if output.suffix.lower() == ".png" else {}
    for fig, path in zip(figures, paths, strict=True):
        try:
            save_figure(fig, path, dpi, **fast)
        finally:
            plot3d.plt.close(fig)
    return paths


@click.command("view")
@click.argument("robot", required=False)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Image file to write; the format follows the extension (.png, .svg, .pdf, ...).",
)
@click.option("--3d", "one", is_flag=True, help="Draw one equilibrium (see --index).")
@click.option(
    "--grid",
    is_flag=True,
    help="Draw every feasible equilibrium, one panel each, 12 a page: more pages go to one "
    "PDF (-o FILE.pdf) or to FILE-1.png, FILE-2.png, ... (other formats).",
)
@click.option(
    "--html",
    "html_path",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Also write an interactive view of the equilibria to this HTML page, which opens "
    "offline: it loads plotly.js from plotly-<version>.min.js, written beside it once.",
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

    A grid of more than 12 equilibria is drawn on pages of 12 (no side larger than 4000
    pixels): in a PDF one page each; in other formats one file a page, FILE-1.png, FILE-2.png,
    and so on.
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

    if not one:
        which = "all" if show_all else "feasible"
        for path in _write_grid(result, which, output, dpi, elev, azim):
            click.echo(f"wrote {path}")
        return
    number = index
    if number is None:
        number = next((k for k, eq in enumerate(result, start=1) if eq.stable), 1)
    if not 1 <= number <= len(result):
        raise InputError(f"--index: {number} is out of range (1 to {len(result)})")
    fig = plot3d.plot_equilibrium(model, result[number - 1], number=number, elev=elev, azim=azim)
    try:
        save_figure(fig, output, dpi)
    finally:
        plot3d.plt.close(fig)
    click.echo(f"wrote {output}")
