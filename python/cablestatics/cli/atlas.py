"""The ``atlas`` command: every equilibrium over a grid of positions or lengths, on Dask, into
a Zarr store (:func:`cablestatics.atlas`).

Registered on the command group by :mod:`cablestatics.cli.app`, which also turns errors into one
line on stderr and the exit code (2 for bad input, 130 for Ctrl-C).
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import click
import numpy as np

from ..errors import InputError
from ..start_system import plan
from ..workspace import atlas
from .common import load_robot_argument

__all__ = ["atlas_command", "summary"]


def summary(dataset: Any, seconds: float, store: Path | None) -> dict[str, Any]:
    """What an atlas found, as plain data: points, and how many have solutions, stable ones,
    several stable ones (ambiguous lengths) or failed paths."""
    stable = np.asarray(dataset["n_stable"].values)
    solutions = np.asarray(dataset["n_solutions"].values)
    failed = np.asarray(dataset["n_failed"].values)
    done = np.asarray(dataset["chunk_done"].values)
    points = int(stable.size)
    return {
        "kind": json.loads(dataset.attrs["grid"])["kind"],
        "dims": {d: int(dataset.sizes[d]) for d in json.loads(dataset.attrs["grid"])["dims"]},
        "points": points,
        "chunks": int(done.size),
        "chunks_done": int((done == 1).sum()),
        "points_with_solutions": int((solutions > 0).sum()),
        "points_with_stable": int((stable > 0).sum()),
        "points_with_several_stable": int((stable > 1).sum()),
        "points_with_failed_paths": int((failed > 0).sum()),
        "max_solutions": int(solutions.max()) if points else 0,
        **(
            {"stable_not_unique": int((dataset["stable_unique"].values == 0).sum())}
            if "stable_unique" in dataset
            else {}
        ),
        **(
            {"points_warm_started": int((dataset["warm_started"].values == 1).sum())}
            if "warm_started" in dataset
            else {}
        ),
        "seconds": seconds,
        "store": None if store is None else str(store),
    }


@click.command("atlas")
@click.argument("robot")
@click.option(
    "--positions",
    metavar="X0:X1:NX,Y0:Y1:NY,Z0:Z1:NZ",
    help="Grid of positions of G (base frame; each may be one number): every orientation "
    "from the inverse problem at each.",
)
@click.option(
    "--lengths",
    metavar="SPEC1,SPEC2,...",
    help="Grid of cable lengths, one spec per cable, A:B:N or a fixed length: every "
    "equilibrium of the direct problem at each.",
)
@click.option("--taut", metavar="NAMES", help="With --positions: taut cables by name.")
@click.option(
    "--fix", multiple=True, metavar="COND", help="With --positions: a quaternion condition."
)
@click.option(
    "-o",
    "--output",
    type=click.Path(path_type=Path),
    help="The Zarr store to write (xarray.open_zarr reads it).",
)
@click.option("--resume", is_flag=True, help="Continue the atlas in --output where it stopped.")
@click.option(
    "--workers", type=click.IntRange(min=1), default=2, show_default=True, help="Local workers."
)
@click.option("--scheduler", metavar="ADDRESS", help="A running Dask scheduler to use instead.")
@click.option(
    "--chunk-points",
    type=click.IntRange(min=1),
    help="Grid points per task (default: four tasks per worker at least, 512 points at most).",
)
@click.option(
    "--max-stable",
    type=click.IntRange(min=1),
    default=4,
    show_default=True,
    help="Stable equilibria recorded per point.",
)
@click.option(
    "--unique",
    is_flag=True,
    help="With --positions: solve the direct problem at each stable solution's lengths and "
    "record whether the platform could hang stably anywhere else (stable_unique).",
)
@click.option(
    "--cold",
    is_flag=True,
    help="Solve every point from the start solutions, not warm from its neighbour (the same "
    "equilibria, slower; for comparison).",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
def atlas_command(
    robot: str,
    positions: str | None,
    lengths: str | None,
    taut: str | None,
    fix: tuple[str, ...],
    output: Path | None,
    resume: bool,
    workers: int,
    scheduler: str | None,
    chunk_points: int | None,
    max_stable: int,
    unique: bool,
    cold: bool,
    seed: int,
    as_json: bool,
) -> None:
    """Every equilibrium of ROBOT over a grid of positions of G or of cable lengths.

    Chunks of the grid run as tasks on a local Dask cluster (--workers) or a running one
    (--scheduler); each writes its region of the store and marks itself done, so --resume
    continues an atlas that was stopped (Ctrl-C leaves a store that resumes). Prints a summary:
    points with solutions, with a stable equilibrium, with several (lengths that do not decide
    the pose), and with failed paths.
    """
    model = load_robot_argument(robot, "")
    if resume and output is None:
        raise InputError("--resume needs --output, the store to continue")
    taut_set = None
    if taut is not None:
        taut_set = [model.cable_index(name.strip()) for name in taut.split(",")]
    began = time.monotonic()
    dataset = atlas(
        model,
        positions=positions,
        lengths=lengths,
        taut=taut_set,
        fix=list(fix),
        store=output,
        resume=resume,
        chunk_points=chunk_points,
        workers=workers,
        scheduler=scheduler,
        max_stable=max_stable,
        unique=unique,
        warm=not cold,
        seed=seed,
    )
    found = summary(dataset, time.monotonic() - began, output)
    if as_json:
        click.echo(json.dumps(found, indent=2))
        return
    dims = " x ".join(f"{n} ({d})" for d, n in found["dims"].items())
    click.echo(f"{model.name}: atlas over {found['kind']}, {dims} = {found['points']} points")
    click.echo(
        f"with solutions {found['points_with_solutions']}, with a stable equilibrium "
        f"{found['points_with_stable']}, with several stable {found['points_with_several_stable']}"
        f", with failed paths {found['points_with_failed_paths']}; at most "
        f"{found['max_solutions']} solutions at a point; {found['seconds']:.3g} s"
    )
    tracked = found["kind"] == "positions" or plan(model, None, 1)[1] > 0
    if "points_warm_started" in found and tracked:
        click.echo(
            f"warm-started from a neighbour: {found['points_warm_started']} of "
            f"{found['points']} points"
        )
    if output is not None:
        click.echo(f"store: {output} (xarray.open_zarr)")
