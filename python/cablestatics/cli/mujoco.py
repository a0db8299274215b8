"""The ``export mujoco`` and ``simulate`` commands of the ``cablestatics`` command line.

Registered on the command group by :mod:`cablestatics.cli`, which also turns errors into one
line on stderr and the exit code (2 for bad input).
"""

from __future__ import annotations

import json
import math
from collections.abc import Sequence

import click
from rich import box
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from .._shared.atomic import atomic_write_text
from ..equilibrium import Equilibrium
from ..errors import InputError
from ..pose import Pose
from ..robot import Robot
from ..sim.mujoco import (
    DEFAULT_IMPEDANCE,
    DEFAULT_TIMECONST,
    DEFAULT_TIMESTEP,
    SimulationResult,
    perturb,
    require_mujoco,
    simulate,
    to_mjcf,
)
from ..solve import solve
from .common import Numbers, lengths_option, load_robot_argument, with_lengths

__all__ = ["export_group", "simulate_command"]


def _pose(
    pose: tuple[float, ...] | None,
    position: tuple[float, ...] | None,
    quaternion: tuple[float, ...] | None,
    what: str = "--pose",
) -> Pose | None:
    """The pose of ``--pose x,y,z,qw,qx,qy,qz`` or of ``--position`` [``--quaternion``]."""
    if pose is not None and (position is not None or quaternion is not None):
        raise InputError(f"give the pose either with {what} or with --position/--quaternion")
    if pose is not None:
        return Pose(pose[:3], pose[3:])
    if quaternion is not None and position is None:
        raise InputError("--quaternion needs --position")
    if position is None:
        return None
    return Pose(position, quaternion if quaternion is not None else (1.0, 0.0, 0.0, 0.0))


def _damping(values: tuple[float, ...] | None) -> float | tuple[float, float] | None:
    if values is None:
        return None
    if len(values) == 1:
        return values[0]
    if len(values) == 2:
        return values[0], values[1]
    raise InputError(f"--damping: expected 1 or 2 numbers (linear[,angular]), got {len(values)}")


def _load(robot: str, lengths: tuple[float, ...] | None) -> Robot:
    model = with_lengths(load_robot_argument(robot, "table3"), lengths)
    if model.lengths is None:
        raise InputError(f"{robot}: the robot has no cable lengths: give --lengths")
    return model


def _settings(func: click.decorators.FC) -> click.decorators.FC:
    """The options shared by both commands: lengths, damping and the limits' softness."""
    options = [
        lengths_option,
        click.option(
            "--damping",
            type=Numbers(None, "linear[,angular]"),
            help="Viscous damping, N s/m and N m s/rad (one number: both). "
            "Default: critical for a pendulum of the mean cable length.",
        ),
        click.option(
            "--timestep",
            type=float,
            default=DEFAULT_TIMESTEP,
            show_default=True,
            help="Integration time step (s).",
        ),
        click.option(
            "--timeconst",
            type=float,
            default=DEFAULT_TIMECONST,
            show_default=True,
            help="Time constant of the cables' length limits (s), >= 2 timesteps.",
        ),
        click.option(
            "--impedance",
            type=float,
            default=DEFAULT_IMPEDANCE,
            show_default=True,
            help="Impedance of the length limits, in (0, 1); closer to 1 is stiffer.",
        ),
    ]
    for option in reversed(options):
        func = option(func)
    return func


@click.group("export")
def export_group() -> None:
    """Write a robot as a model for another program."""


@export_group.command("mujoco")
@click.argument("robot")
@click.option("--pose", type=Numbers(7, "x,y,z,qw,qx,qy,qz"), help="Initial pose.")
@click.option("--position", type=Numbers(3, "x,y,z"), help="Initial position of G.")
@click.option("--quaternion", type=Numbers(4, "w,x,y,z"), help="Initial orientation.")
@_settings
@click.option(
    "-o", "--output", type=click.Path(dir_okay=False), help="Write to FILE (default: stdout)."
)
def export_mujoco_command(
    robot: str,
    pose: tuple[float, ...] | None,
    position: tuple[float, ...] | None,
    quaternion: tuple[float, ...] | None,
    lengths: tuple[float, ...] | None,
    damping: tuple[float, ...] | None,
    timestep: float,
    timeconst: float,
    impedance: float,
    output: str | None,
) -> None:
    """Write ROBOT as a MuJoCo model (MJCF).

    The platform is a free body with the robot's weight, each cable a spatial tendon limited
    to its length. Without a pose, the platform starts at the first stable equilibrium.
    """
    model = _load(robot, lengths)
    xml = to_mjcf(
        model,
        _pose(pose, position, quaternion),
        damping=_damping(damping),
        timestep=timestep,
        timeconst=timeconst,
        impedance=impedance,
    )
    if output is None:
        click.echo(xml, nl=False)
        return
    try:
        atomic_write_text(output, xml)
    except OSError as err:
        raise InputError(f"{output}: cannot write: {err.strerror or err}") from None


def _start(
    start: str | None,
    position: tuple[float, ...] | None,
    quaternion: tuple[float, ...] | None,
    equilibria: Sequence[Equilibrium],
) -> Pose:
    """The start pose of ``--from`` (an equilibrium number or a pose) or ``--position``."""
    if start is not None and "," not in start:
        if position is not None or quaternion is not None:
            raise InputError("give the start either with --from or with --position/--quaternion")
        try:
            number = int(start)
        except ValueError:
            raise InputError(
                f'--from: "{start}" is neither an equilibrium number nor a pose x,y,z,qw,qx,qy,qz'
            ) from None
        if not 1 <= number <= len(equilibria):
            listed = f"1 to {len(equilibria)}" if equilibria else "none"
            raise InputError(
                f"--from: no equilibrium #{number} (the listed equilibria are {listed};"
                " --all lists every real one)"
            )
        return equilibria[number - 1].pose
    pose = None
    if start is not None:
        pose = Numbers(7, "x,y,z,qw,qx,qy,qz").convert(start, None, None)
    the_pose = _pose(pose, position, quaternion, what="--from")
    if the_pose is None:
        raise InputError("give the start with --from N|x,y,z,qw,qx,qy,qz or --position")
    return the_pose


def _perturbation(values: tuple[float, ...] | None) -> tuple[float, float] | None:
    if values is None:
        return None
    if len(values) > 2:
        raise InputError(
            f"--perturb: expected 1 or 2 numbers (distance[,angle]), got {len(values)}"
        )
    return values[0], values[-1]


def _print(console: Console, model: Robot, res: SimulationResult, number: int | None) -> None:
    status = "came to rest" if res.at_rest else "still moving at the time limit"
    console.print(
        f"[bold]{escape(model.name)}[/bold]  {status} after {res.time:.4g} s (simulated)",
        soft_wrap=True,
    )
    table = Table(box=box.SIMPLE_HEAD, pad_edge=False, show_edge=False)
    for column in ("", "G (x, y, z)", "quaternion (w, x, y, z)"):
        table.add_column(column, justify="left" if not column else "right", no_wrap=True)
    for pose, label in ((res.start, "start"), (res.rest, "rest")):
        table.add_row(
            label,
            "(" + ", ".join(f"{v:+.6f}" for v in pose.position) + ")",
            "(" + ", ".join(f"{v:+.6f}" for v in pose.quaternion) + ")",
        )
    console.print(table)
    tensions = ", ".join(
        f"{escape(n)}: {t:.4f}" if t > 0 else f"{escape(n)}: slack"
        for n, t in zip(model.names, res.tensions, strict=True)
    )
    console.print(f"tensions at rest: {tensions}", soft_wrap=True)
    if res.nearest is None:
        console.print("nearest predicted equilibrium: none was predicted")
        return
    eq = res.nearest
    kind = "stable" if eq.stable else ("feasible" if eq.feasible else "infeasible")
    console.print(
        f"nearest predicted equilibrium: #{number} ({kind}, H_r {escape(eq.stability)}), "
        f"G {res.position_error:.3g} away, rotated {res.angle_error:.3g} rad",
        soft_wrap=True,
    )
    predicted = ", ".join(
        f"{escape(n)}: {t:.4f}" if i in eq.taut else f"{escape(n)}: slack"
        for i, (n, t) in enumerate(zip(model.names, eq.tensions, strict=True))
    )
    console.print(f"predicted tensions: {predicted}", soft_wrap=True)


@click.command("simulate")
@click.argument("robot")
@click.option(
    "--from",
    "start",
    metavar="N|x,y,z,qw,qx,qy,qz",
    help="Start at equilibrium #N of `cablestatics solve` (with --all: of `solve --all`), "
    "or at a pose.",
)
@click.option("--position", type=Numbers(3, "x,y,z"), help="Start position of G.")
@click.option("--quaternion", type=Numbers(4, "w,x,y,z"), help="Start orientation.")
@click.option(
    "--perturb",
    "shake_values",
    type=Numbers(None, "distance[,angle]"),
    help="Move G by DISTANCE in a random direction and turn by ANGLE radians about a random "
    "axis (one number: both), then pull stretched cables back to their length.",
)
@click.option("--seed", type=click.IntRange(min=0), default=0, show_default=True, help="Seed.")
@click.option("--all", "show_all", is_flag=True, help="Number and compare every real equilibrium.")
@_settings
@click.option(
    "--max-time", type=float, default=600.0, show_default=True, help="Longest simulated time (s)."
)
@click.option(
    "--tol",
    type=float,
    default=1e-10,
    show_default=True,
    help="Relative motion per window below which the platform is at rest.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the result as JSON.")
def simulate_command(
    robot: str,
    start: str | None,
    position: tuple[float, ...] | None,
    quaternion: tuple[float, ...] | None,
    shake_values: tuple[float, ...] | None,
    seed: int,
    show_all: bool,
    lengths: tuple[float, ...] | None,
    damping: tuple[float, ...] | None,
    timestep: float,
    timeconst: float,
    impedance: float,
    max_time: float,
    tol: float,
    as_json: bool,
) -> None:
    """Let ROBOT's platform settle in MuJoCo and compare where it rests with the equilibria.

    The platform is released at rest from the start pose, under gravity and viscous damping,
    and the pose where it comes to rest is compared with the equilibria `cablestatics solve`
    predicts (the feasible ones; with --all every real one). Needs MuJoCo
    (pip install 'cablestatics[mujoco]').
    """
    try:
        require_mujoco()
    except ImportError as err:
        raise InputError(str(err)) from None
    model = _load(robot, lengths)
    shake = _perturbation(shake_values)
    equilibria = solve(model, all=show_all, progress=False).equilibria
    pose = _start(start, position, quaternion, equilibria)
    if shake is not None:
        pose = _perturb(model, pose, shake, seed)
    res = simulate(
        model,
        pose,
        damping=_damping(damping),
        max_time=max_time,
        tol=tol,
        timestep=timestep,
        timeconst=timeconst,
        impedance=impedance,
        equilibria=equilibria,
    )
    number = None if res.nearest_index is None else res.nearest_index + 1
    if as_json:
        data = res.to_dict()
        if data["nearest"] is not None:
            data["nearest"]["number"] = number
        click.echo(json.dumps(data, indent=2))
    else:
        _print(Console(highlight=False, width=200), model, res, number)


def _perturb(model: Robot, pose: Pose, shake: tuple[float, float], seed: int) -> Pose:
    distance, angle = shake
    if not (distance >= 0 and angle >= 0 and math.isfinite(distance + angle)):
        raise InputError(f"--perturb: distance and angle must be >= 0, got {distance}, {angle}")
    return perturb(model, pose, distance, angle, seed=seed)
