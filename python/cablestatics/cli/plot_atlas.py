"""The ``plot-atlas`` command: maps of the stable workspace of an atlas store, as an image, or
its stable volume in 3D as an HTML page (``-o FILE.html``).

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

#: Output suffixes that get the interactive 3D page instead of an image.
HTML_SUFFIXES = (".html", ".htm")


@click.command("plot-atlas")
@click.argument("store", type=click.Path(path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="File to write: an image (.png, .pdf, .svg, ...) or an interactive 3D page (.html).",
)
@click.option(
    "--slices",
    type=click.IntRange(min=1, max=24),
    default=6,
    show_default=True,
    help="Slices (columns) of an image of a grid with three varied dimensions, evenly spaced.",
)
@dpi_option
def plot_atlas_command(store: Path, output: Path, slices: int, dpi: int) -> None:
    """Maps of the stable equilibria of the atlas in STORE (from `cablestatics atlas -o`).

    An image has one column per slice; rows: the number of stable equilibria, with the points
    where two or more share the lengths (orange) and those with failed paths (a red cross), and
    the smallest tension of the first stable equilibrium. With -o FILE.html, an interactive 3D
    page of the grid instead: the points with a stable equilibrium coloured by that tension,
    orange rings where two or more are stable, red crosses where paths failed, and those with
    none (hidden at first); it loads plotly.js from the file beside it and opens offline.
    """
    try:
        import xarray as xr
    except ImportError:
        raise InputError(
            "plot-atlas needs xarray and zarr: pip install 'cablestatics[atlas]'"
        ) from None
    html = output.suffix.lower() in HTML_SUFFIXES
    if html and not output.parent.is_dir():
        raise InputError(f"-o: directory {output.parent} does not exist")
    if not store.is_dir():
        raise InputError(f"{store}: no atlas store there")
    try:
        dataset = xr.open_zarr(store, consolidated=False)
    except Exception as err:  # any failure to read is the same problem to the user
        raise InputError(f"{store}: not an atlas store ({type(err).__name__})") from None
    if "grid" not in dataset.attrs:
        raise InputError(f"{store}: not an atlas store (no grid attribute)")
    if html:
        from ..viz.atlas_html import write_atlas_html

        write_atlas_html(dataset, output)
        click.echo(f"wrote {output}")
        return
    from ..viz.atlas import plot_atlas
    from ..viz.style import plt

    fig = plot_atlas(dataset, max_slices=slices)
    try:
        save_figure(fig, output, dpi)
    finally:
        plt.close(fig)
    click.echo(f"wrote {output}")
