"""The ``prepare`` command: compute and store a robot's own start system.

Registered on the command group by :mod:`cablestatics.cli`, which also turns errors into one
line on stderr and the exit code (2 for bad input).
"""

from __future__ import annotations

import json
from pathlib import Path

import click
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .. import _core
from .._shared import options as _options
from ..errors import InputError
from ..start_system import VERSION, StartSystem, cache_dir, preparation_estimate, prepare
from .common import load_robot_argument, threads_option

__all__ = ["LONG_RUN_PATHS", "announce", "prepare_command"]

#: Runs of more paths than this are announced with their path count and a time estimate.
LONG_RUN_PATHS = 20_000


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


def announce(what: str, subsets: int, paths: int, seconds: float) -> None:
    """Say on stderr, before a long run starts, how many paths it tracks and how long it may
    take (only for more than :data:`LONG_RUN_PATHS` paths)."""
    if paths > LONG_RUN_PATHS:
        click.echo(
            f"{what}: {paths:,} paths in {subsets} taut subsets, about {_duration(seconds)}"
            " (a rough estimate; Ctrl-C stops)",
            err=True,
        )


def _table(start: StartSystem) -> Table:
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
    columns = ("taut", "roots", "generic", "finite", "inf", "sing", "fail", "loops", "s")
    for column in columns:
        table.add_column(column, justify="left" if column == "taut" else "right", no_wrap=True)
    for sub in start.subsets:
        g = sub["generic"]
        table.add_row(
            "{" + ",".join(str(i + 1) for i in sub["taut"]) + "}",
            str(sub["solutions"]),
            str(g["paths"]),
            str(g["finite"]),
            str(g["at_infinity"]),
            str(g["singular"]),
            str(g["failed"]),
            str(sub["loops"]),
            f"{sub['seconds']:.2f}",
        )
    return table


@click.command("prepare")
@click.argument("robot", required=False)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    help="Write the start system to this file (default: the cache, where solve finds it).",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@threads_option("Worker threads; 0 uses every core. The start system does not depend on it.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
def prepare_command(
    robot: str | None, output: Path | None, seed: int, threads: int, as_json: bool
) -> None:
    """Compute the start system of ROBOT's geometry and print the root count per subset.

    For every taut subset solved by homotopy, the isolated solutions of its system at a random
    complex point of this robot's own parameter space (only the lengths vary), found by
    monodromy in the lengths from the generic start solutions. Every later `cablestatics solve`
    of a robot with this geometry, at any lengths, tracks only those paths. By default the
    start system goes to the cache (`$XDG_CACHE_HOME/cablestatics/start-systems`); with -o it
    is written to FILE, for `cablestatics solve ROBOT --start-system FILE`.
    """
    threads = _options.threads(threads)
    model = load_robot_argument(robot, "table3")
    if output is not None and not output.parent.is_dir():
        raise InputError(f"-o: directory {output.parent} does not exist")
    announce("preparing", *preparation_estimate(model, threads))
    start = prepare(model, seed=seed, threads=threads, cache=output is None)
    if output is not None:
        try:
            start.save(output)
        except OSError as err:
            raise InputError(f"-o: cannot write {output}: {err.strerror or err}") from None
    where = str(output) if output is not None else str(cache_dir())
    own = {tuple(sub["taut"]) for sub in start.subsets}
    # Subsets of nearly degenerate geometry keep the generic start (docs/dgp.md).
    generic = [list(t) for t in _core.homotopy_subsets(model._native) if tuple(t) not in own]
    if as_json:
        data = start.to_dict()
        data["robot"] = model.name
        data["written"] = where
        data["generic_subsets"] = generic
        click.echo(json.dumps(data, indent=2))
        return
    console = Console(highlight=False)
    seconds = sum(sub["seconds"] for sub in start.subsets)
    console.print(
        f"[bold]{escape(model.name)}[/bold]  start system {start.key} (version {VERSION}): "
        f"{start.paths} paths in {len(start.subsets)} taut subsets",
        soft_wrap=True,
    )
    if start.subsets:
        console.print(_table(start))
    if generic:
        names = ", ".join("{" + ",".join(str(i + 1) for i in t) + "}" for t in generic)
        console.print(
            f"{len(generic)} subset(s) of nearly degenerate geometry keep the generic start"
            f" solutions: {names}",
            soft_wrap=True,
            markup=False,
        )
    console.print(
        "roots: per subset, by monodromy in the lengths from the generic start solutions"
        " (generic: their paths to the robot's base point, ending finite, at infinity,"
        f" singular or failed); {seconds:.3g} s of subset work; written to {escape(where)}",
        soft_wrap=True,
    )
