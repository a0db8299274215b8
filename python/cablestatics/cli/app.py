"""The ``cablestatics`` command group, with ``check``, ``examples`` and ``bench``; the other
commands are added from their modules in this package.

Exit codes: 0 success, 2 bad input (one line ``error: ...`` on stderr), 1 internal error,
130 interrupted (Ctrl-C); ``paper`` exits with 3 when a recomputed value drifts from the print.
Set the environment variable ``CABLESTATICS_TRACEBACK=1`` to see the traceback of an
internal error.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from typing import Any, NoReturn

import click
import numpy as np
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .._core import __version__
from ..batch import classify_batch
from ..errors import CablestaticsError, InputError
from ..io import example, examples
from ..pose import Pose
from ..robot import Robot
from ..statics import CheckResult, check
from .common import (
    Numbers,
    fail,
    fmt,
    lengths_option,
    load_robot_argument,
    tolerance_options,
    tolerances_of,
    with_lengths,
)
from .inverse import ik_alias, inverse_command
from .mujoco import export_group, simulate_command
from .paper import paper_command
from .plot import plot_command
from .prepare import prepare_command
from .solve import solve_command
from .track import track_command
from .view import view_command

__all__ = ["Numbers", "cli", "main"]

DEFAULT_EXAMPLE = "table3"
# Table III, row 1 of the paper: the stable equilibrium of the 3-3 robot.
DEFAULT_POSITION = (2.931333, 4.076890, 6.045191)
DEFAULT_QUATERNION = (1.0, -3.355398, 0.542536, 1.711023)


def _load(robot: str | None) -> Robot:
    """A robot file, or the name of a built-in example; the Table III robot by default."""
    return load_robot_argument(robot, DEFAULT_EXAMPLE)


def _taut(robot: Robot, names: str | None) -> list[int] | None:
    if names is None:
        return None
    indices = []
    for name in (part.strip() for part in names.split(",")):
        if not name:
            continue
        try:
            indices.append(robot.cable_index(name))
        except InputError as err:
            raise InputError(f"--taut: {err}") from None
    return sorted(set(indices))


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"


def _print_check(console: Console, robot: Robot, res: CheckResult) -> None:
    console.print(
        f"[bold]{escape(robot.name)}[/bold]  position ({fmt(res.position, '.7g')}) "
        f"{escape(robot.units)}  "
        f"quaternion ({fmt(res.quaternion, '.6g')})",
        soft_wrap=True,
    )
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
    unit = escape(f"[{robot.units}]")
    table.add_column("cable")
    for column in ("distance", "length"):
        table.add_column(f"{column} {unit}", justify="right")
    table.add_column("taut")
    table.add_column(escape("tension [N]"), justify="right")
    taut = set(res.taut)
    for i, name in enumerate(robot.names):
        state = "yes" if i in taut else "no"
        if i in res.stretched:
            state += " (stretched)"
        elif i in res.short:
            state += " (short)"
        table.add_row(
            escape(name),
            f"{res.distances[i]:.6f}",
            f"{res.cable_lengths[i]:.6f}",
            state,
            f"{res.tensions[i]:.4f}",
        )
    console.print(table)

    console.print(f"residual: {res.residual:.3g} (relative)", highlight=False)
    if res.equilibrium:
        console.print("equilibrium: yes", highlight=False)
    else:
        console.print(
            "equilibrium: no (the taut cables cannot balance the weight here)",
            highlight=False,
            soft_wrap=True,
        )
    stiffness = f"N/{robot.units}"
    eigen = f"  (eigenvalues {fmt(res.eigenvalues)} {stiffness})" if res.eigenvalues.size else ""
    console.print(f"spatial: {res.stability}{eigen}", highlight=False, markup=False)
    if res.planar_stability is None:
        console.print("planar: n/a", highlight=False)
    else:
        planar = res.planar_eigenvalues if res.planar_eigenvalues is not None else []
        console.print(
            f"planar: {res.planar_stability}  (eigenvalues {fmt(planar)} {stiffness})",
            highlight=False,
            markup=False,
        )
    reasons = [f"cable {robot.names[i]} pushes" for i in res.pushing]
    reasons += [f"cable {robot.names[i]} stretched" for i in res.stretched]
    reasons += [f"cable {robot.names[i]} shorter than its length" for i in res.short]
    why = f" ({'; '.join(reasons)})" if reasons and not res.feasible else ""
    if res.feasible and not res.equilibrium:
        why, feasible = " (not an equilibrium)", False
    else:
        feasible = res.feasible
    console.print(f"feasible: {_yes(feasible)}{why}", highlight=False, markup=False)
    console.print(f"stable: {_yes(res.stable)}", highlight=False)


class CablestaticsGroup(click.Group):
    """Command group whose standalone ``main`` turns every failure into one stderr line.

    Bad input (a :class:`CablestaticsError` or wrong command syntax) exits with 2; an
    unexpected exception exits with 1; Ctrl-C exits with 130 (``error: interrupted``).
    """

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            fail("interrupted", 130)

    def main(  # type: ignore[override]
        self,
        args: Any = None,
        prog_name: str | None = None,
        complete_var: str | None = None,
        standalone_mode: bool = True,
        **extra: Any,
    ) -> Any:
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            code = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.exceptions.NoArgsIsHelpError as err:
            click.echo(err.ctx.get_help())
            sys.exit(0)
        except click.UsageError as err:
            fail(err.format_message(), 2)
        except click.ClickException as err:
            fail(err.format_message(), err.exit_code)
        except click.Abort:
            fail("aborted", 1)
        except CablestaticsError as err:
            fail(str(err), 2)
        except Exception as err:
            if os.environ.get("CABLESTATICS_TRACEBACK"):
                raise
            fail(f"internal error: {type(err).__name__}: {err}", 1)
        sys.exit(code if isinstance(code, int) else 0)


@click.group(cls=CablestaticsGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="cablestatics")
def cli() -> None:
    """Statics and stability of crane-type (suspended) cable-driven parallel robots."""


@cli.command("check")
@click.argument("robot", required=False)
@click.option("--position", type=Numbers(3, "x,y,z"), help="Position of the centre of mass: x,y,z.")
@click.option(
    "--quaternion",
    type=Numbers(4, "w,x,y,z"),
    help="Orientation w,x,y,z (any scale; the paper's Euler parameters). Default 1,0,0,0.",
)
@click.option("--taut", metavar="NAMES", help="Taut cables by name, e.g. 1,3 (default: by length).")
@lengths_option
@tolerance_options
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def check_command(
    robot: str | None,
    position: tuple[float, ...] | None,
    quaternion: tuple[float, ...] | None,
    taut: str | None,
    lengths: tuple[float, ...] | None,
    as_json: bool,
    **tolerances: float,
) -> None:
    """Statics and stability of ROBOT at a pose.

    ROBOT is a robot file (TOML) or the name of a built-in example; without it, the paper's
    Table III robot at its published stable pose.
    """
    model = _load(robot)
    if robot is None and position is None and quaternion is None:
        position, quaternion = DEFAULT_POSITION, DEFAULT_QUATERNION
    if position is None:
        raise InputError("give the pose with --position x,y,z [--quaternion w,x,y,z]")
    model = with_lengths(model, lengths)
    pose = Pose(position, quaternion if quaternion is not None else (1.0, 0.0, 0.0, 0.0))
    res = check(
        model,
        pose,
        _taut(model, taut),
        tol=tolerances_of(tolerances),
    )
    if as_json:
        click.echo(json.dumps(res.to_dict(), indent=2))
    else:
        _print_check(Console(highlight=False), model, res)


cli.add_command(solve_command)
cli.add_command(prepare_command)
cli.add_command(inverse_command)
cli.add_command(ik_alias)
cli.add_command(plot_command)
cli.add_command(paper_command)
cli.add_command(export_group)
cli.add_command(simulate_command)
cli.add_command(view_command)
cli.add_command(track_command)


@cli.command("examples")
@click.option("--json", "as_json", is_flag=True, help="Print the list as JSON.")
def examples_command(as_json: bool) -> None:
    """List the built-in example robots: cables, default lengths, description and source."""
    rows = []
    for name in examples():
        robot = example(name)
        rows.append(
            {
                "name": name,
                "robot": robot.name,
                "cables": robot.n_cables,
                "lengths": robot.lengths is not None,
                "description": robot.description,
                "source": robot.source,
            }
        )
    if as_json:
        click.echo(json.dumps(rows, indent=2))
        return
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
    table.add_column("example", no_wrap=True)
    table.add_column("cables", justify="right", no_wrap=True)
    table.add_column("lengths", no_wrap=True)
    table.add_column("description", ratio=1)
    table.add_column("source", ratio=1)
    for row in rows:
        table.add_row(
            escape(row["name"]),
            str(row["cables"]),
            _yes(row["lengths"]),
            escape(row["description"] or row["robot"]),
            escape(row["source"] or "-"),
        )
    Console(highlight=False).print(table)


@cli.command("bench")
@click.option(
    "--n",
    "count",
    type=click.IntRange(min=1),
    default=200_000,
    show_default=True,
    help="Number of configurations.",
)
@click.option(
    "--repeat",
    type=click.IntRange(min=1),
    default=7,
    show_default=True,
    help="Timed runs; the median and the spread are reported.",
)
@click.option("--seed", type=int, default=0, show_default=True, help="Random seed.")
@click.option(
    "--robot",
    "robot_arg",
    metavar="ROBOT",
    default=None,
    help="Robot file or example name (default table3).",
)
@click.option(
    "--random-taut",
    is_flag=True,
    help="Draw a random non-empty taut set per configuration instead of all cables taut.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the timing as JSON.")
def bench_command(
    count: int, repeat: int, seed: int, robot_arg: str | None, random_taut: bool, as_json: bool
) -> None:
    """Time classify_batch on random configurations and print configurations per second.

    Positions are drawn around the anchors' centroid and orientations uniformly; with all cables
    taut (the default) each configuration is one 6-(n) reduced Hessian and its class.
    """
    robot = _load(robot_arg)
    rng = np.random.default_rng(seed)
    scale = robot.characteristic_length
    positions = robot.anchors.mean(axis=0) + rng.uniform(-scale, scale, size=(count, 3))
    quaternions = rng.normal(size=(count, 4))
    if random_taut:
        taut = rng.random((count, robot.n_cables)) < 0.7
        taut[np.arange(count), rng.integers(robot.n_cables, size=count)] = True
    else:
        taut = np.ones(robot.n_cables, dtype=bool)
    warm = min(count, 1000)
    classify_batch(
        robot, positions[:warm], quaternions[:warm], taut[:warm] if random_taut else taut
    )
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = classify_batch(robot, positions, quaternions, taut)
        times.append(time.perf_counter() - start)
    median = float(np.median(times))
    rate = count / median if median > 0 else math.inf
    if as_json:
        report = {
            "robot": robot.name,
            "configurations": count,
            "taut": "random" if random_taut else "all",
            "repeat": repeat,
            "median_seconds": median,
            "min_seconds": min(times),
            "max_seconds": max(times),
            "per_second": rate,
            "classes": result.counts(),
        }
        click.echo(json.dumps(report, indent=2))
    else:
        click.echo(
            f"classify_batch: {count} configurations of {robot.name} "
            f"({robot.n_cables} cables, {'random' if random_taut else 'all'} taut), "
            f"median of {repeat} runs {median:.4g} s (min {min(times):.4g}, "
            f"max {max(times):.4g}): {rate:.3g} configurations/second"
        )


def main(argv: list[str] | None = None) -> NoReturn:
    """Entry point of the ``cablestatics`` command (see :class:`CablestaticsGroup`)."""
    cli.main(args=argv, prog_name="cablestatics")
    sys.exit(0)
