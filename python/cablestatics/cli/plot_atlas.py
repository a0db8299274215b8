"""The ``plot-atlas`` command: maps of the stable workspace of an atlas store, as an image.

Registered on the command group by :mod:`cablestatics.cli.app`, which also turns errors into one
line on stderr and the exit code (2 for bad input).
"""

from __future__ import annotations

from pathlib import Path

import click

from ..errors import InputError
from .common import dpi_option
from .plot import save_figure

__all__ = ["plot_atlas_command"]


@click.command("plot-atlas")
@click.argument("store", type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Image file to write (.png, .pdf, .svg, ...).",
)
@click.option(
    "--slices",
    type=click.IntRange(min=1, max=24),
    default=6,
    show_default=True,
    help="Slices (columns) of a grid with three varied dimensions, evenly spaced.",
)
@dpi_option
def plot_atlas_command(store: Path, output: Path, slices: int, dpi: int) -> None:
    """Maps of the stable equilibria of the atlas in STORE (from `cablestatics atlas -o`).

    One column per slice; rows: the number of stable equilibria, with the points where two or
    more share the lengths (orange) and those with failed paths (a red cross), and the smallest
    tension of the first stable equilibrium.
    """
    try:
        import xarray as xr
    except ImportError:
        raise InputError(
            "plot-atlas needs xarray and zarr: pip install 'cablestatics[atlas]'"
        ) from None
    from ..viz.atlas import plot_atlas
    from ..viz.style import plt

    if not store.is_dir():
        raise InputError(f"{store}: no atlas store there")
    try:
        dataset = xr.open_zarr(store, consolidated=False)
    except Exception as err:  # any failure to read is the same problem to the user
        raise InputError(f"{store}: not an atlas store ({type(err).__name__})") from None
    fig = plot_atlas(dataset, max_slices=slices)
    try:
        save_figure(fig, output, dpi)
    finally:
        plt.close(fig)
    click.echo(f"wrote {output}")
