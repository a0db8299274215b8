"""The ``track`` command: follow an equilibrium along a cable-length trajectory.

Registered on the command group by :mod:`cablestatics.cli`, which turns errors into one line on
stderr and exit code 2 for bad input.
"""

from __future__ import annotations

import json
from pathlib import Path

import click
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .._shared.atomic import atomic_path
from ..errors import InputError
from ..track import TrackResult, track
from ..trajectory import example_trajectories, example_trajectory, read_trajectory
from .common import dpi_option, load_robot_argument

__all__ = ["track_command"]


def _print(console: Console, res: TrackResult) -> None:
    names = res.robot.names
    table = Table(title=f"Events: {escape(res.robot.name)}", box=box.SIMPLE_HEAD)
    stiffness = f"margin [N/{res.robot.units}]"
    for col in ("t", "event", "cable", "taut after", "stability", stiffness, "then"):
        table.add_column(escape(col))
    falls = []
    for e in res.events:
        row = e.row
        taut = ",".join(n for n, on in zip(names, res.taut[row], strict=True) if on)
        then = "-"
        if e.fall is not None:
            then = "falls" if e.fall.decided else "undecided"
            text = e.fall.note
            if e.fall.landed is not None:
                eq = e.fall.landed
                mode = f", mode {eq.mode}" if eq.mode else ""
                pos = ", ".join(f"{v:.4g}" for v in eq.position)
                text = (
                    f"falls into taut {','.join(names[i] for i in eq.taut)} at ({pos}){mode}, "
                    f"{len(e.fall.candidates)} stable candidates, settled "
                    f"{e.fall.distance:.2g} away"
                )
            falls.append(f"{e.kind} at t = {e.time:.6g}: {text}")
        table.add_row(
            f"{e.time:.6g}",
            e.kind,
            ",".join(names[i] for i in e.cables) or "-",
            taut,
            res.stability[row],
            f"{res.margin[row]:.4g}",
            then,
        )
    if res.events:
        console.print(table)
    else:
        console.print("No events.")
    for line in falls:
        console.print(escape(line), soft_wrap=True)
    end = "reached the end" if res.completed else f"stopped: {res.stopped}"
    console.print(
        f"{len(res)} rows, t from {res.times[0]:.6g} to {res.times[-1]:.6g}, "
        f"{len(res.events)} events, {res.report['steps']} substeps, "
        f"{res.report['seconds']:.3g} s; {end}"
    )


@click.command("track")
@click.argument("robot")
@click.argument("lengths", metavar="LENGTHS.csv")
@click.option(
    "--start",
    type=click.IntRange(min=0),
    help="Index of the start among the places the platform can rest at the first lengths: "
    "the feasible stable equilibria, then the members of free-rotation families. Without it: "
    "the only one, else the one nearest to where the robot rests at its own lengths (when that "
    "is one pose and one place is clearly nearest), else the error lists them.",
)
@click.option(
    "--fall-delay",
    type=click.FloatRange(min=0.0),
    default=0.0,
    show_default=True,
    help="Time after a stability loss or a fold at whose lengths the fall is simulated (the "
    "platform lingers at an unstable equilibrium while the winches move on); 0: a thousandth "
    "of the duration.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False),
    help="Write the tracked series to this .csv or .json file.",
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False),
    help="Save a figure of the tensions, the stability margin and G over time, drawn through "
    "every substep (with or without --substeps), the events labelled.",
)
@click.option(
    "--substeps",
    is_flag=True,
    help="Record every substep of the continuation in the series and the figure, not only the "
    "samples and the events.",
)
@dpi_option
def track_command(
    robot: str,
    lengths: str,
    start: int | None,
    fall_delay: float,
    as_json: bool,
    output: str | None,
    plot_path: str | None,
    substeps: bool,
    dpi: int,
) -> None:
    """Follow the equilibrium of ROBOT along the cable lengths of LENGTHS.csv.

    LENGTHS.csv has a header row: t, then one column per cable named by the cable names (any
    order). The lengths vary linearly between rows. LENGTHS.csv may also name a built-in example
    trajectory (such as table3-slack-fold). Prints the events (a cable going slack or taut, a
    loss or gain of stability, a fold, and where the platform falls) and a summary.
    """
    model = load_robot_argument(robot, "table3")
    if not Path(lengths).exists() and lengths in example_trajectories():
        _, times, rho = example_trajectory(lengths)
    else:
        try:
            times, rho = read_trajectory(lengths, model)
        except InputError as err:
            if Path(lengths).exists():
                raise
            listed = ", ".join(example_trajectories())
            raise InputError(f"{err}; nor is it a built-in trajectory ({listed})") from None
    suffix = None if output is None else Path(output).suffix.lower()
    if suffix not in (None, ".csv", ".json"):
        raise InputError(f"-o {output}: the series file must end in .csv or .json")
    res = track(model, rho, times, start=start, fall_delay=fall_delay, substeps=substeps)
    if output is not None:
        with atomic_path(output) as tmp:
            if suffix == ".csv":
                res.to_csv(tmp)
            else:
                res.to_json(tmp)
    if plot_path is not None:
        # The figure draws every substep, so that the dips between rows show.
        fine = (
            res
            if substeps
            else track(model, rho, times, start=start, fall_delay=fall_delay, substeps=True)
        )
        with atomic_path(plot_path) as tmp:
            fine.plot(tmp, dpi=dpi)
    if as_json:
        click.echo(json.dumps(res.to_dict(), indent=1))
    else:
        _print(Console(highlight=False), res)
